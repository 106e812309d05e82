//! `celltopo`: the pipeline driver. Parses arguments and calls the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

use celltopo::config::Pipeline;
use celltopo::exec::{self, RunOptions};
use celltopo::export::Workflow;
use celltopo::pipeline::{Graph, TaskState, plan};
use celltopo::stage::{StageKind, run_task_file};
use celltopo::store::{Durability, Store};
use celltopo::{archive, catalog, gc};

/// Simulations of mixed cell populations → persistent homology → unsupervised classification.
///
/// Every intermediate is a Parquet file in a content-addressed store (default `data/`), keyed by
/// blake3 over the stage, its version, its parameters and its inputs; `run` computes only what
/// is missing and can be interrupted at any moment without losing finished work.
#[derive(Parser)]
#[command(name = "celltopo", version, about, long_about, after_long_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXAMPLES: &str = "Examples:
  celltopo run                                  # pipeline.yaml into data/, as many tasks as cores
  celltopo run pipelines/paper-constant.yaml --store runs/paper --jobs 2
  celltopo plan pipeline.yaml --explain         # what would run, and why
  celltopo status pipeline.yaml                 # what the store holds of it
  celltopo archive run.tar pipeline.yaml        # one file with the records and artifacts
  celltopo export snakemake pipeline.yaml --out workflow/";

#[derive(clap::Args)]
struct Target {
    /// The pipeline file.
    #[arg(default_value = "pipeline.yaml")]
    pipeline: PathBuf,
    /// The artifact store directory.
    #[arg(long, default_value = "data")]
    store: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Run what is missing, in parallel, with a progress bar; skip what is cached.
    #[command(
        after_long_help = "Examples:\n  celltopo run\n  celltopo run pipelines/paper-constant.yaml --store runs/paper --jobs 2\n  celltopo run pipeline.yaml --shard 3/10     # one SLURM array task; then a run without --shard"
    )]
    Run {
        #[command(flatten)]
        target: Target,
        /// Tasks to run at once (default: the number of cores).
        #[arg(long, short)]
        jobs: Option<usize>,
        /// Run only the per-simulation tasks of shard I of N (0 <= I < N), e.g. for a SLURM array;
        /// a final run without --shard gathers.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Print a line per finished task.
        #[arg(long, short)]
        verbose: bool,
        /// Never draw the progress bar.
        #[arg(long)]
        no_progress: bool,
        /// How publishing guards against power loss: `strict` fsyncs every artifact and record
        /// as it is published; `batch` does one syncfs at the end of the run (2.6 ms less per
        /// task on the development machine's disk, BENCHMARKS.md; a power loss mid-run costs
        /// that run's work, never a wrong artifact; a killed run loses nothing in either mode).
        #[arg(long, value_enum, default_value_t = Durability::Strict)]
        durability: Durability,
    },
    /// Show what would run, and (with --explain) why.
    #[command(after_long_help = "Example:\n  celltopo plan pipeline.yaml --store data --explain")]
    Plan {
        #[command(flatten)]
        target: Target,
        /// Give the reason for each task that would run.
        #[arg(long)]
        explain: bool,
    },
    /// Summarise the store's state for a pipeline.
    #[command(after_long_help = "Example:\n  celltopo status pipelines/paper-constant.yaml --store runs/paper")]
    Status {
        #[command(flatten)]
        target: Target,
    },
    /// Remove artifacts no pipeline references any more.
    #[command(after_long_help = "Example:\n  celltopo gc pipeline.yaml --dry-run")]
    Gc {
        #[command(flatten)]
        target: Target,
        /// Only list what would be removed.
        #[arg(long)]
        dry_run: bool,
    },
    /// Write one tar file with the pipeline file, its records, artifacts and checksums.
    #[command(after_long_help = "Example:\n  celltopo archive run.tar pipeline.yaml --store data")]
    Archive {
        /// The archive to write.
        out: PathBuf,
        #[command(flatten)]
        target: Target,
    },
    /// Re-hash an archive or a whole store; exits non-zero on any mismatch.
    #[command(after_long_help = "Examples:\n  celltopo verify run.tar\n  celltopo verify --store data")]
    Verify {
        /// An archive written by `celltopo archive` (default: verify the store).
        archive: Option<PathBuf>,
        /// The store to verify when no archive is given.
        #[arg(long, default_value = "data")]
        store: PathBuf,
    },
    /// Verify an archive and copy its artifacts into a store.
    #[command(after_long_help = "Example:\n  celltopo restore run.tar --store data")]
    Restore {
        archive: PathBuf,
        #[arg(long, default_value = "data")]
        store: PathBuf,
    },
    /// Compute one task, given by its key, into the store; for workflow managers that schedule tasks
    /// themselves (the workflow `export snakemake` writes calls this). Its inputs must be there.
    #[command(after_long_help = "Example (the key from the task table `export` writes):\n  celltopo task pipeline.yaml --store data --key 3f…(64 hex digits)")]
    Task {
        #[command(flatten)]
        target: Target,
        /// The task's key (64 hex digits).
        #[arg(long)]
        key: String,
        /// Write this file (containing the key) once the artifact is in the store.
        #[arg(long)]
        receipt: Option<PathBuf>,
    },
    /// Write a workflow that runs this pipeline on a workflow manager, into the same store.
    #[command(after_long_help = "Examples:\n  celltopo export snakemake pipeline.yaml --out workflow/\n  celltopo export slurm pipeline.yaml --out slurm/")]
    Export {
        #[command(subcommand)]
        manager: WorkflowManager,
    },
    /// Run one stage on a task file (what `run` spawns for each task).
    #[command(hide = true)]
    Stage {
        name: String,
        #[arg(long)]
        task: PathBuf,
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum WorkflowManager {
    /// A Snakefile (one rule per stage), its task table, and local and SLURM profiles.
    Snakemake {
        #[command(flatten)]
        target: Target,
        /// The folder to write (run Snakemake from there).
        #[arg(long, default_value = "workflow")]
        out: PathBuf,
    },
    /// sbatch scripts: a job array of `run --shard I/N`, then the gather step.
    Slurm {
        #[command(flatten)]
        target: Target,
        /// The folder to write.
        #[arg(long, default_value = "slurm")]
        out: PathBuf,
        /// Array tasks (shards of the simulations).
        #[arg(long, default_value_t = 64)]
        shards: usize,
        /// At most this many array tasks at once.
        #[arg(long)]
        throttle: Option<usize>,
        /// Cores per array task.
        #[arg(long, default_value_t = 1)]
        cpus_per_task: usize,
        /// SLURM partition.
        #[arg(long)]
        partition: Option<String>,
        /// SLURM account.
        #[arg(long)]
        account: Option<String>,
    },
}

fn print_finished(finished: &exec::Finished) {
    if let Some((text, path)) = &finished.results {
        println!("\n{text}\nresults: {}", path.display());
    }
    println!("report: {}", finished.report.display());
}

fn load(target: &Target) -> Result<(Graph, Store)> {
    let pipeline = Pipeline::load(&target.pipeline)?;
    let graph = Graph::build(&pipeline)?;
    let store = Store::open(&target.store)?;
    Ok((graph, store))
}

fn parse_shard(text: &str, points: usize) -> Result<Vec<usize>> {
    let (i, n) = text.split_once('/').context("--shard takes I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) = (i.trim().parse().context("--shard: I is not a number")?, n.trim().parse().context("--shard: N is not a number")?);
    if n == 0 || i >= n {
        bail!("--shard {text}: need 0 <= I < N");
    }
    Ok((0..points).filter(|p| p % n == i).collect())
}

fn main() -> ExitCode {
    celltopo::cli::run(run)
}

fn run() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { target, jobs, shard, verbose, no_progress, durability } => {
            let (graph, store) = load(&target)?;
            let store = store.with_durability(durability);
            let only_points = shard.as_deref().map(|s| parse_shard(s, graph.pipeline.points.len())).transpose()?;
            let options = RunOptions {
                jobs: jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
                driver: std::env::current_exe().context("cannot find the celltopo executable")?,
                progress: !no_progress,
                verbose,
                only_points,
            };
            let summary = exec::run(&graph, &store, &options)?;
            println!(
                "{} tasks: {} ran, {} cached, {} done by another run{} in {:.2} s",
                summary.total,
                summary.ran.len(),
                summary.cached,
                summary.done_elsewhere,
                if summary.skipped > 0 { format!(", {} outside this shard", summary.skipped) } else { String::new() },
                summary.wall_seconds
            );
            if summary.skipped == 0 {
                println!("catalog: {}", catalog::view_path(&store, &graph.pipeline).display());
                print_finished(&exec::finish(&graph, &store)?);
            }
        }
        Command::Plan { target, explain } => {
            let (graph, store) = load(&target)?;
            let states = plan(&graph, &store)?;
            let mut would_run = 0;
            for (task, state) in graph.tasks.iter().zip(&states) {
                if let TaskState::Run(reason) = state {
                    would_run += 1;
                    if explain {
                        println!("run {}: {reason}", task.id);
                    } else {
                        println!("run {}", task.id);
                    }
                }
            }
            println!("{would_run} of {} tasks would run, {} cached", graph.tasks.len(), graph.tasks.len() - would_run);
        }
        Command::Status { target } => {
            let (graph, store) = load(&target)?;
            let states = plan(&graph, &store)?;
            let mut per_stage: std::collections::BTreeMap<&str, (usize, usize)> = Default::default();
            for (task, state) in graph.tasks.iter().zip(&states) {
                let entry = per_stage.entry(task.stage.name()).or_default();
                entry.1 += 1;
                if *state == TaskState::Cached {
                    entry.0 += 1;
                }
            }
            println!("pipeline {} ({} simulations), store {}", graph.pipeline.name, graph.pipeline.points.len(), store.root().display());
            for (stage, (done, total)) in per_stage {
                println!("  {stage:<12} {done:>7} / {total:<7} complete");
            }
            let view = catalog::view_path(&store, &graph.pipeline);
            if view.exists() {
                println!("catalog: {}", view.display());
            }
        }
        Command::Gc { target, dry_run } => {
            let (graph, store) = load(&target)?;
            let report = gc::collect(&store, &graph, dry_run)?;
            let verb = if dry_run { "would remove" } else { "removed" };
            for key in &report.artifacts {
                println!("{verb} {}", store.relative_artifact_path(key));
            }
            println!("{verb} {} artifacts ({:.1} MB) and {} leftover files", report.artifacts.len(), report.bytes as f64 / 1e6, report.leftovers.len());
        }
        Command::Archive { out, target } => {
            let (graph, store) = load(&target)?;
            let members = archive::create(&store, &graph, &target.pipeline, &out)?;
            println!("wrote {} ({members} files)", out.display());
        }
        Command::Verify { archive: Some(path), .. } => {
            let members = archive::verify(&path)?;
            println!("{}: all {members} members match their checksums", path.display());
        }
        Command::Verify { archive: None, store } => {
            if !store.join("objects").is_dir() {
                bail!("{}: not a celltopo store (no objects/ directory)", store.display());
            }
            let store = Store::open(&store)?;
            let failures = store.verify_all()?;
            let checked = store.recorded_keys()?.len();
            for (key, reason) in &failures {
                eprintln!("{}: {reason}", store.relative_artifact_path(key));
            }
            if !failures.is_empty() {
                eprintln!("{} of {checked} artifacts failed verification", failures.len());
                return Ok(ExitCode::FAILURE);
            }
            println!("all {checked} artifacts match their records");
        }
        Command::Restore { archive, store } => {
            let store = Store::open(&store)?;
            let restored = archive::restore(&archive, &store)?;
            println!("restored {} files into {}", restored.files, store.root().display());
            if restored.kept > 0 {
                println!("kept {} objects the store already held and verified (a restore never replaces a valid artifact)", restored.kept);
            }
        }
        Command::Task { target, key, receipt } => {
            let (graph, store) = load(&target)?;
            let key: celltopo::canonical::Key = key.parse().map_err(|e| anyhow::anyhow!("--key {key}: {e}"))?;
            let driver = std::env::current_exe().context("cannot find the celltopo executable")?;
            let (outcome, finished) = exec::run_single(&graph, &store, &driver, &key)?;
            let task = graph.tasks.iter().find(|t| t.key == key).expect("run_single found it");
            match outcome {
                exec::SingleOutcome::Ran => eprintln!("{}: computed {}", task.id, store.relative_artifact_path(&key)),
                exec::SingleOutcome::Present => eprintln!("{}: already in the store", task.id),
            }
            if let Some(finished) = finished {
                print_finished(&finished);
            }
            if let Some(receipt) = receipt {
                if let Some(parent) = receipt.parent().filter(|p| !p.as_os_str().is_empty()) {
                    std::fs::create_dir_all(parent).with_context(|| format!("{}", parent.display()))?;
                }
                celltopo::store::write_atomically(&receipt, format!("{key}\n").as_bytes(), false)?;
            }
        }
        Command::Export { manager: WorkflowManager::Snakemake { target, out } } => {
            let (graph, store) = load(&target)?;
            let executable = std::env::current_exe().context("cannot find the celltopo executable")?;
            let workflow = Workflow { graph: &graph, store: &store, pipeline_file: &target.pipeline, executable: &executable, out: &out };
            celltopo::export::snakemake::export(&workflow)?;
            println!(
                "wrote {}/Snakefile ({} tasks); run it with: cd {} && snakemake --profile profiles/local",
                out.display(),
                graph.tasks.len(),
                celltopo::export::shell_quote(&out)
            );
        }
        Command::Export { manager: WorkflowManager::Slurm { target, out, shards, throttle, cpus_per_task, partition, account } } => {
            let (graph, store) = load(&target)?;
            let executable = std::env::current_exe().context("cannot find the celltopo executable")?;
            let spec = celltopo::export::slurm::SlurmExport {
                workflow: Workflow { graph: &graph, store: &store, pipeline_file: &target.pipeline, executable: &executable, out: &out },
                shards,
                throttle,
                cpus_per_task,
                partition,
                account,
            };
            celltopo::export::slurm::export(&spec)?;
            println!(
                "wrote {0}/shards.sbatch, {0}/gather.sbatch; submit both with: bash {1}",
                out.display(),
                celltopo::export::shell_quote(&out.join("submit.sh"))
            );
        }
        Command::Stage { name, task, out } => {
            let stage = StageKind::from_name(&name).with_context(|| format!("unknown stage `{name}`"))?;
            run_task_file(stage, &task, &out).with_context(|| format!("stage {name}, task {}", display(&task)))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn display(path: &Path) -> String {
    path.display().to_string()
}
