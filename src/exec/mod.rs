//! Running a planned graph: what is missing runs in parallel (one process per task), what is
//! cached is skipped, and every result is published atomically.
//!
//! Concurrency with other runs on the same store is by per-key locks: a worker takes the key's
//! lock, re-checks the store (another run may have finished the task meanwhile), runs, publishes
//! and releases. Two runs of one pipeline therefore never compute a task twice at the same time
//! and never fail on each other's locks.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Condvar, Mutex};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::catalog;

mod in_process;
mod summary;

use crate::pipeline::{Graph, PipelineError, Reason, RunState, Task, TaskState, plan};
use crate::stage::{TaskInput, TaskSpec};
use crate::store::{Lookup, RunInfo, Store, StoreError};

#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error(transparent)]
    Stage(#[from] crate::stage::StageError),
    #[error("{count} task(s) failed; first: {task}: {source}")]
    Failed { count: usize, task: String, source: Box<TaskError> },
    #[error("pipeline `{pipeline}` has no task with key {key}: the pipeline file changed since the workflow was exported; export it again")]
    UnknownTask { pipeline: String, key: String },
    #[error("{task}: its input(s) {missing} are not in the store yet; the workflow manager must run them first")]
    InputsMissing { task: String, missing: String },
    #[error("{task} failed: {source}")]
    TaskFailed { task: String, source: Box<TaskError> },
}

/// Why one task failed.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A stage the driver computes in-process failed.
    #[error(transparent)]
    Stage(#[from] crate::stage::StageError),
    #[error("{path}: cannot write the task file: {source}")]
    TaskFile { path: PathBuf, source: std::io::Error },
    #[error("cannot start {driver}: {source}")]
    Spawn { driver: PathBuf, source: std::io::Error },
    #[error("waiting for {driver}: {source}")]
    Wait { driver: PathBuf, source: std::io::Error },
    /// A stage process exited unsuccessfully; `stderr` is the last 20 lines it wrote.
    #[error("stage {stage} exited with {status}:\n{stderr}")]
    Exited { stage: &'static str, status: std::process::ExitStatus, stderr: String },
}

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Tasks run at the same time (each stage process is single-threaded).
    pub jobs: usize,
    /// The driver executable: each stage runs as `DRIVER stage NAME --task … --out …`, the same
    /// code as the standalone stage binary, so a `cargo run` never meets a stale stage binary.
    pub driver: PathBuf,
    /// Show a progress bar on stderr (drawn only when stderr is a terminal).
    pub progress: bool,
    /// Print one line per finished task.
    pub verbose: bool,
    /// Only run tasks of these sweep points (plus nothing downstream that gathers): `--shard`.
    pub only_points: Option<Vec<usize>>,
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct RunSummary {
    pub total: usize,
    pub cached: usize,
    /// Tasks this run computed, by index.
    pub ran: Vec<usize>,
    /// Tasks another concurrent run finished while this one waited for the key.
    pub done_elsewhere: usize,
    /// Tasks recomputed because their artifact was corrupt (each reported on stderr).
    pub recomputed_corrupt: usize,
    /// Tasks left out by `only_points`.
    pub skipped: usize,
    pub wall_seconds: f64,
}

struct Schedule {
    ready: BinaryHeap<Reverse<usize>>,
    waiting_on: Vec<usize>,
    in_flight: usize,
    /// `(task id, why)` of each failed task.
    failures: Vec<(String, TaskError)>,
    ran: Vec<usize>,
    finished_elsewhere: Vec<usize>,
}

enum Outcome {
    Ran,
    DoneElsewhere,
}

pub fn run(graph: &Graph, store: &Store, options: &RunOptions) -> Result<RunSummary, ExecError> {
    let started = Instant::now();
    let _no_gc_meanwhile = store.run_guard()?;
    let states = plan(graph, store)?;
    let selected: Vec<bool> = match &options.only_points {
        None => vec![true; graph.tasks.len()],
        Some(points) => graph.tasks.iter().map(|t| t.point.is_some_and(|p| points.contains(&p))).collect(),
    };
    let to_run: Vec<bool> = states.iter().zip(&selected).map(|(s, &sel)| sel && matches!(s, TaskState::Run(_))).collect();
    let mut summary = RunSummary {
        total: graph.tasks.len(),
        cached: states.iter().filter(|s| **s == TaskState::Cached).count(),
        skipped: selected.iter().zip(&states).filter(|(sel, s)| !**sel && **s != TaskState::Cached).count(),
        ..RunSummary::default()
    };
    for (index, state) in states.iter().enumerate() {
        if to_run[index]
            && let TaskState::Run(Reason::Corrupt(why)) = state
        {
            eprintln!("recomputing {}: artifact {} is corrupt: {why}", graph.tasks[index].id, graph.tasks[index].key.short(12));
            summary.recomputed_corrupt += 1;
        }
    }

    let mut dependents = vec![Vec::new(); graph.tasks.len()];
    let mut waiting_on = vec![0usize; graph.tasks.len()];
    for (index, task) in graph.tasks.iter().enumerate() {
        for (_, upstream) in &task.inputs {
            if to_run[*upstream] {
                dependents[*upstream].push(index);
                waiting_on[index] += 1;
            }
        }
    }
    let ready = (0..graph.tasks.len()).filter(|&i| to_run[i] && waiting_on[i] == 0).map(Reverse).collect();
    let count = to_run.iter().filter(|&&r| r).count();
    let bar = progress_bar(count as u64, options.progress);
    let schedule = Mutex::new(Schedule { ready, waiting_on, in_flight: 0, failures: Vec::new(), ran: Vec::new(), finished_elsewhere: Vec::new() });
    let wake = Condvar::new();

    std::thread::scope(|scope| {
        for _ in 0..options.jobs.max(1).min(count.max(1)) {
            scope.spawn(|| worker(graph, store, options, &to_run, &dependents, &schedule, &wake, &bar));
        }
    });
    bar.finish_and_clear();

    let schedule = schedule.into_inner().expect("no worker panics while holding the schedule");
    // Under `--durability batch`, what this run published becomes durable here, failures or not.
    store.sync_published()?;
    let mut complete: Vec<bool> = states.iter().map(|s| *s == TaskState::Cached).collect();
    for &index in schedule.ran.iter().chain(&schedule.finished_elsewhere) {
        complete[index] = true;
    }
    save_state(graph, store, &complete)?;
    summary.ran = schedule.ran;
    summary.ran.sort_unstable();
    summary.done_elsewhere = schedule.finished_elsewhere.len();
    summary.wall_seconds = started.elapsed().as_secs_f64();
    let count = schedule.failures.len();
    if let Some((task, source)) = schedule.failures.into_iter().next() {
        return Err(ExecError::Failed { count, task, source: Box::new(source) });
    }
    Ok(summary)
}

/// Records which key each task had in this run (for explanations next time), and refreshes the
/// pipeline's catalog view when the catalog exists. Holds the pipeline directory's lock.
fn save_state(graph: &Graph, store: &Store, complete: &[bool]) -> Result<(), ExecError> {
    let _lock = crate::pipeline::lock_pipeline_dir(store, &graph.pipeline)?;
    let previous = RunState::load(store, &graph.pipeline)?;
    let mut state = previous.clone();
    for (task, _) in graph.tasks.iter().zip(complete).filter(|(_, done)| **done) {
        state.tasks.insert(task.id.clone(), task.key);
    }
    if state.tasks != previous.tasks {
        state.save(store, &graph.pipeline)?;
    }
    let catalog = graph.catalog();
    if complete[graph.catalog] {
        let view = catalog::view_path(store, &graph.pipeline);
        let current = store.record(&catalog.key)?.map(|r| r.artifact);
        if crate::store::hash_file(&view).ok().map(|(digest, _)| digest) != current {
            let source = store.artifact_path(&catalog.key);
            let bytes = std::fs::read(&source).map_err(|e| StoreError::Io { path: source, source: e })?;
            crate::store::write_atomically(&view, &bytes, false)?;
        }
    }
    Ok(())
}

/// What running one task for an external workflow manager did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SingleOutcome {
    /// This call computed and published the artifact.
    Ran,
    /// The artifact was already in the store (cached, or finished by a concurrent run).
    Present,
}

/// Runs the task whose key is `key`, exactly as `run` would run it, for a workflow manager that does its
/// own scheduling (Snakemake, SLURM): its inputs must already be in the store. Afterwards the
/// catalog's job writes the catalog view, and the report's job (the last task) writes the run
/// state, the results text and the report folder, so a store filled task by task ends
/// byte-identical to one filled by `run`.
pub fn run_single(graph: &Graph, store: &Store, driver: &Path, key: &crate::canonical::Key) -> Result<(SingleOutcome, Option<Finished>), ExecError> {
    let _no_gc_meanwhile = store.run_guard()?;
    let index =
        graph.tasks.iter().position(|t| t.key == *key).ok_or_else(|| ExecError::UnknownTask { pipeline: graph.pipeline.name.clone(), key: key.to_string() })?;
    let task = &graph.tasks[index];
    let mut missing = Vec::new();
    for (_, upstream) in &task.inputs {
        let upstream = &graph.tasks[*upstream];
        if store.lookup(&upstream.key)? != Lookup::Valid {
            missing.push(upstream.id.clone());
        }
    }
    if !missing.is_empty() {
        return Err(ExecError::InputsMissing { task: task.id.clone(), missing: missing.join(", ") });
    }
    let options = RunOptions { jobs: 1, driver: driver.to_path_buf(), progress: false, verbose: false, only_points: None };
    let outcome = match execute(graph, store, &options, task).map_err(|source| ExecError::TaskFailed { task: task.id.clone(), source: Box::new(source) })? {
        Outcome::Ran => SingleOutcome::Ran,
        Outcome::DoneElsewhere => SingleOutcome::Present,
    };
    // The run state and catalog view are per-pipeline files: rewriting them after every task
    // would make 10^5 workflow-manager jobs queue on one file. The catalog's job writes the view; the
    // report's job (the last task) records every complete task, as the end of `run` does.
    let finished = if index == graph.catalog {
        let mut complete = vec![false; graph.tasks.len()];
        complete[index] = true;
        save_state(graph, store, &complete)?;
        None
    } else if index == graph.report {
        let complete: Vec<bool> = plan(graph, store)?.iter().map(|s| *s == TaskState::Cached).collect();
        save_state(graph, store, &complete)?;
        Some(finish(graph, store)?)
    } else {
        None
    };
    Ok((outcome, finished))
}

/// What a complete pipeline leaves beside its artifacts, for people.
#[derive(Clone, Debug)]
pub struct Finished {
    /// The results table as text, and the file it was written to (pipelines that score).
    pub results: Option<(String, PathBuf)>,
    /// The report's `index.html`.
    pub report: PathBuf,
}

/// Writes `results.md` and the report folder into the pipeline's directory of the store. Call
/// it once every task is complete.
pub fn finish(graph: &Graph, store: &Store) -> Result<Finished, ExecError> {
    let dir = crate::pipeline::pipeline_dir(store, &graph.pipeline);
    let _lock = crate::pipeline::lock_pipeline_dir(store, &graph.pipeline)?;
    let results = match summary::run_summary(graph, store)? {
        Some(text) => {
            let path = dir.join("results.md");
            // Unchanged text is not rewritten, so a no-op rerun keeps the file's mtime.
            if std::fs::read(&path).ok().as_deref() != Some(text.as_bytes()) {
                crate::store::write_atomically(&path, text.as_bytes(), false)?;
            }
            Some((text, path))
        }
        None => None,
    };
    let report = crate::stage::report::materialise(
        &store.artifact_path(&graph.tasks[graph.report].key),
        &dir.join("report"),
        crate::stage::report::ExistingFolder::Replace,
    )?;
    Ok(Finished { results, report })
}

fn progress_bar(len: u64, show: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), if show { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() });
    bar.set_style(ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} tasks, ETA {eta} {msg}").expect("the template is valid"));
    bar
}

#[allow(clippy::too_many_arguments)]
fn worker(
    graph: &Graph,
    store: &Store,
    options: &RunOptions,
    to_run: &[bool],
    dependents: &[Vec<usize>],
    schedule: &Mutex<Schedule>,
    wake: &Condvar,
    bar: &ProgressBar,
) {
    loop {
        let index = {
            let mut s = schedule.lock().expect("schedule lock");
            loop {
                if !s.failures.is_empty() {
                    return;
                }
                if let Some(Reverse(index)) = s.ready.pop() {
                    s.in_flight += 1;
                    break index;
                }
                if s.in_flight == 0 {
                    return;
                }
                s = wake.wait(s).expect("schedule lock");
            }
        };
        let task = &graph.tasks[index];
        bar.set_message(task.id.clone());
        let started = Instant::now();
        let outcome = execute(graph, store, options, task);
        let mut s = schedule.lock().expect("schedule lock");
        s.in_flight -= 1;
        match outcome {
            Ok(outcome) => {
                match outcome {
                    Outcome::Ran => s.ran.push(index),
                    Outcome::DoneElsewhere => s.finished_elsewhere.push(index),
                }
                if options.verbose {
                    bar.println(format!("done {} ({:.2} s)", task.id, started.elapsed().as_secs_f64()));
                }
                for &next in &dependents[index] {
                    s.waiting_on[next] -= 1;
                    if s.waiting_on[next] == 0 && to_run[next] {
                        s.ready.push(Reverse(next));
                    }
                }
                bar.inc(1);
            }
            Err(error) => s.failures.push((task.id.clone(), error)),
        }
        wake.notify_all();
    }
}

fn execute(graph: &Graph, store: &Store, options: &RunOptions, task: &Task) -> Result<Outcome, TaskError> {
    let _lock = store.lock(&task.key)?;
    if let Lookup::Valid = store.lookup(&task.key)? {
        return Ok(Outcome::DoneElsewhere);
    }
    store.remove_leftovers(&task.key)?;
    let started = Instant::now();
    let temporary = store.temporary_path(&task.key)?;
    let result = if task.stage.runs_as_process() {
        run_process(graph, store, &options.driver, task, &temporary)
    } else {
        in_process::run_in_process(graph, store, task, &temporary).map_err(TaskError::from)
    };
    if let Err(error) = result {
        let _ = std::fs::remove_file(&temporary);
        return Err(error);
    }
    let run = RunInfo {
        wall_seconds: started.elapsed().as_secs_f64(),
        finished_unix_seconds: SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0),
    };
    store.publish(&task.preimage, &temporary, &run)?;
    Ok(Outcome::Ran)
}

/// Runs a stage as its own process on a task file; the child dies with the driver (PR_SET_PDEATHSIG), so a
/// killed run leaves no orphan writing into the store.
fn run_process(graph: &Graph, store: &Store, driver: &Path, task: &Task, out: &Path) -> Result<(), TaskError> {
    let spec = TaskSpec {
        key: task.key,
        preimage: task.preimage.clone(),
        inputs: task
            .inputs
            .iter()
            .map(|(role, upstream)| {
                let key = graph.tasks[*upstream].key;
                TaskInput { role: role.clone(), key, path: store.artifact_path(&key) }
            })
            .collect(),
    };
    let spec_path = out.with_extension("task.json");
    std::fs::write(&spec_path, serde_json::to_vec_pretty(&spec).expect("task specs serialise"))
        .map_err(|source| TaskError::TaskFile { path: spec_path.clone(), source })?;
    let mut command = Command::new(driver);
    // Parallelism is across tasks (--jobs); a stage's own thread pool stays at one thread
    // unless the user says otherwise, so N jobs use N cores. Results do not depend on it.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        command.env("RAYON_NUM_THREADS", "1");
    }
    command
        .arg("stage")
        .arg(task.stage.name())
        .arg("--task")
        .arg(&spec_path)
        .arg("--out")
        .arg(out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // SAFETY: prctl is async-signal-safe and touches no memory of the parent.
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(&mut command, || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The driver may have died before prctl took effect: then we are already orphaned.
            if libc::getppid() == 1 {
                return Err(std::io::Error::other("the driver exited before the stage started"));
            }
            Ok(())
        });
    }
    let result = command.spawn().map_err(|source| TaskError::Spawn { driver: driver.to_path_buf(), source }).and_then(|mut child| {
        let mut stderr = String::new();
        if let Some(mut pipe) = child.stderr.take() {
            let _ = pipe.read_to_string(&mut stderr);
        }
        let status = child.wait().map_err(|source| TaskError::Wait { driver: driver.to_path_buf(), source })?;
        if status.success() {
            Ok(())
        } else {
            let tail: Vec<&str> = stderr.lines().rev().take(20).collect::<Vec<_>>().into_iter().rev().collect();
            Err(TaskError::Exited { stage: task.stage.name(), status, stderr: tail.join("\n") })
        }
    });
    let _ = std::fs::remove_file(&spec_path);
    result
}
