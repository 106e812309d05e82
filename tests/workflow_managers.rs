//! The same pipeline on other engines: real Snakemake (from tests/requirements.txt) on the
//! exported workflow, SLURM-style shards as separate processes, and the exported sbatch
//! scripts run as the array tasks would run them. Every route must end in a store byte-identical
//! to `celltopo run`'s, and each must resume the others' partial stores.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::common::*;

/// Tasks of the SMALL pipeline (see tests/driver.rs): 8 simulations × PER_SIM, the catalog, 7 gathering.
const TASKS: usize = 8 * PER_SIM + 1 + 7;
/// simulate, diagrams, images, curves, orderparams, phases, steady.
const PER_SIM: usize = 7;

/// A reference store made by a plain `celltopo run` of `pipeline`.
fn reference(pipeline: &str) -> std::collections::BTreeMap<String, Vec<u8>> {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", pipeline);
    scratch.ok(&["run", "--no-progress"]);
    deterministic_files(&scratch.path().join("data"))
}

/// Runs Snakemake on the exported workflow in `scratch/workflow`; returns its output.
fn snakemake(scratch: &Scratch, extra: &[&str]) -> String {
    let output = Command::new(python())
        .args(["-m", "snakemake", "--profile", "profiles/local", "--cores", "2"])
        .args(extra)
        .current_dir(scratch.path().join("workflow"))
        .output()
        .expect("snakemake starts");
    let text = format!("{}\n{}", stdout(&output), stderr(&output));
    assert!(output.status.success(), "snakemake {extra:?} failed:\n{text}");
    text
}

/// Log files of the workflow whose job computed its task (rather than finding it in the store).
fn computed_jobs(workflow: &Path) -> usize {
    let mut count = 0;
    let mut stack = vec![workflow.join("logs")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if std::fs::read_to_string(&path).unwrap().contains(": computed objects/") {
                count += 1;
            }
        }
    }
    count
}

fn same_store(found: &Path, expected: &std::collections::BTreeMap<String, Vec<u8>>) {
    let found = deterministic_files(found);
    assert_eq!(found.keys().collect::<Vec<_>>(), expected.keys().collect::<Vec<_>>(), "the stores hold different files");
    assert!(&found == expected, "same files, different bytes");
}

#[test]
fn snakemake_fills_the_store_byte_identically_and_then_has_nothing_to_do() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let exported = scratch.ok(&["export", "snakemake", "--out", "workflow"]);
    assert!(exported.contains(&format!("({TASKS} tasks)")), "{exported}");
    snakemake(&scratch, &[]);
    assert_eq!(computed_jobs(&scratch.path().join("workflow")), TASKS, "every task computed exactly once");
    same_store(&scratch.path().join("data"), &reference(SMALL));

    let again = snakemake(&scratch, &[]);
    assert!(again.contains("Nothing to be done"), "{again}");
    let summary = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&summary), (TASKS, 0, TASKS), "celltopo run finds Snakemake's work cached: {summary}");
}

#[test]
fn celltopo_run_resumes_a_partial_snakemake_run() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["export", "snakemake", "--out", "workflow"]);
    snakemake(&scratch, &["--until", "diagrams"]);
    let diagrams_done = computed_jobs(&scratch.path().join("workflow"));
    assert_eq!(diagrams_done, 16, "--until diagrams runs the 8 simulations and their 8 diagrams");
    let summary = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&summary), (TASKS, TASKS - 16, 16), "{summary}");
    same_store(&scratch.path().join("data"), &reference(SMALL));
}

#[test]
fn snakemake_resumes_a_partial_celltopo_run_and_reruns_only_what_a_change_touches() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let first_shard = scratch.ok(&["run", "--no-progress", "--shard", "0/2"]);
    assert_eq!(counts(&first_shard).1, 4 * PER_SIM, "{first_shard}");
    scratch.ok(&["export", "snakemake", "--out", "workflow"]);
    snakemake(&scratch, &[]);
    let workflow = scratch.path().join("workflow");
    assert_eq!(computed_jobs(&workflow), TASKS - 4 * PER_SIM, "Snakemake computes only what the shard left");
    same_store(&scratch.path().join("data"), &reference(SMALL));

    // One sweep value changes: its 4 simulations (× 5 tasks), the catalog and the 7 gathering
    // tasks get new keys, hence new receipts; nothing else reruns.
    let changed = SMALL.replace("j_bo: [0.0, 0.05]", "j_bo: [0.0, 0.09]");
    scratch.write("pipeline.yaml", &changed);
    scratch.ok(&["export", "snakemake", "--out", "workflow"]);
    snakemake(&scratch, &[]);
    assert_eq!(computed_jobs(&workflow), TASKS - 4 * PER_SIM + 4 * PER_SIM + 1 + 7);
    let summary = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&summary).1, 0, "{summary}");
}

#[test]
fn the_slurm_profile_is_accepted_by_snakemake_and_its_slurm_plugin() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["export", "snakemake", "--out", "workflow"]);
    let output = Command::new(python())
        .args(["-m", "snakemake", "--profile", "profiles/slurm", "--dry-run"])
        .current_dir(scratch.path().join("workflow"))
        .output()
        .expect("snakemake starts");
    let text = stdout(&output);
    assert!(output.status.success(), "{text}\n{}", stderr(&output));
    let jobs = |rule: &str| -> usize {
        let line = text.lines().find(|l| l.split_whitespace().next() == Some(rule)).unwrap_or_else(|| panic!("no `{rule}` row in\n{text}"));
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    for (rule, count) in [("simulate", 8), ("diagrams", 8), ("images", 8), ("curves", 8), ("orderparams", 8), ("phases", 8), ("catalog", 1), ("report", 1)] {
        assert_eq!(jobs(rule), count, "{rule}");
    }
    assert_eq!(jobs("total"), TASKS + 1, "every task and the `all` target");
    assert!(artifacts(&scratch.path().join("data")).is_empty(), "a dry run computes nothing");
}

#[test]
fn a_job_for_a_key_the_pipeline_no_longer_has_is_refused() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let output = scratch.celltopo(&["task", "--key", &"ab".repeat(32)]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("has no task with key abab"), "{}", stderr(&output));
    assert!(stderr(&output).contains("export it again"), "{}", stderr(&output));
}

#[test]
fn four_shards_some_concurrent_one_killed_then_the_gather_match_an_unsharded_run() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let spawn = |shard: &str| {
        Command::new(DRIVER)
            .args(["run", "--no-progress", "--jobs", "1", "--shard", shard])
            .current_dir(scratch.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    // Shards 0 and 1 concurrently; shard 2 is killed part-way; shard 3 alone.
    let (a, b) = (spawn("0/4"), spawn("1/4"));
    let mut killed = spawn("2/4");
    std::thread::sleep(std::time::Duration::from_millis(150));
    killed.kill().unwrap(); // SIGKILL
    killed.wait().unwrap();
    for child in [a, b] {
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
        assert_eq!(counts(&stdout(&output)).1, 2 * PER_SIM, "each shard runs its 2 simulations' tasks");
    }
    scratch.ok(&["verify"]);
    let rerun = scratch.ok(&["run", "--no-progress", "--shard", "2/4"]);
    assert!(counts(&rerun).1 <= 2 * PER_SIM, "{rerun}");
    scratch.ok(&["run", "--no-progress", "--shard", "3/4"]);
    let gather = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&gather), (TASKS, 1 + 7, 8 * PER_SIM), "{gather}");
    same_store(&scratch.path().join("data"), &reference(SMALL));
}

#[test]
fn the_exported_sbatch_scripts_run_as_array_tasks_then_gather() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["export", "slurm", "--out", "slurm", "--shards", "3", "--throttle", "2", "--cpus-per-task", "2", "--partition", "short"]);
    let shards = std::fs::read_to_string(scratch.path().join("slurm/shards.sbatch")).unwrap();
    for line in ["#SBATCH --array=0-2%2", "#SBATCH --cpus-per-task=2", "#SBATCH --partition=short", "--shard \"${SLURM_ARRAY_TASK_ID}/3\""] {
        assert!(shards.contains(line), "no `{line}` in\n{shards}");
    }
    let gather = std::fs::read_to_string(scratch.path().join("slurm/gather.sbatch")).unwrap();
    assert!(!gather.contains("--shard"), "{gather}");
    let submit = std::fs::read_to_string(scratch.path().join("slurm/submit.sh")).unwrap();
    assert!(submit.contains("sbatch --dependency=afterok:"), "{submit}");
    // What SLURM would do: each array task runs the script with its index, then the gather job.
    // The working directory is elsewhere on purpose: the scripts must not depend on it.
    let elsewhere = Scratch::new();
    for index in ["0", "1", "2"] {
        let output = Command::new("bash")
            .arg(scratch.path().join("slurm/shards.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", index)
            .env("SLURM_CPUS_PER_TASK", "2")
            .current_dir(elsewhere.path())
            .output()
            .unwrap();
        assert!(output.status.success(), "array task {index}: {}", stderr(&output));
    }
    let output = Command::new("bash").arg(scratch.path().join("slurm/gather.sbatch")).current_dir(elsewhere.path()).output().unwrap();
    assert!(output.status.success(), "gather: {}", stderr(&output));
    assert_eq!(counts(&stdout(&output)), (TASKS, 1 + 7, 8 * PER_SIM), "{}", stdout(&output));
    same_store(&scratch.path().join("data"), &reference(SMALL));
}

#[test]
fn slurm_export_refuses_impossible_arrays() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let output = scratch.celltopo(&["export", "slurm", "--shards", "9"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("--shards = 9: allowed 1 ..= 8 (the number of simulations)"), "{}", stderr(&output));
    assert!(!scratch.path().join("slurm").exists(), "nothing written on a refused export");
}

#[test]
fn export_slurm_refuses_values_that_would_inject_shell_lines_and_quotes_every_path() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    for (flag, value) in [("--account", "lab\nrm -rf ~"), ("--partition", "short;reboot"), ("--account", "")] {
        let output = scratch.celltopo(&["export", "slurm", "--out", "slurm", "--shards", "2", flag, value]);
        assert!(!output.status.success(), "{flag} {value:?} was accepted");
        assert!(stderr(&output).contains(&format!("{flag} = {value:?}: allowed a SLURM name")), "{}", stderr(&output));
    }
    assert!(!scratch.path().join("slurm").exists(), "nothing written");
    // A folder with a space and a quote: the #SBATCH paths are quoted, so is the printed hint.
    let out = "my runs/it's here";
    let printed = scratch.ok(&["export", "slurm", "--out", out, "--shards", "2", "--account", "lab-1"]);
    assert!(printed.contains("submit both with: bash '") && printed.contains(r"my runs/it'\''s here/submit.sh'"), "{printed}");
    let shards = std::fs::read_to_string(scratch.path().join(out).join("shards.sbatch")).unwrap();
    let line = shards.lines().find(|l| l.starts_with("#SBATCH --output=")).unwrap();
    assert!(line.starts_with("#SBATCH --output=\"/") && line.ends_with("my runs/it's here/logs/shard-%A_%a.out\""), "{line}");
    assert!(shards.contains("#SBATCH --account=lab-1"), "{shards}");
    let output = scratch.celltopo(&["export", "slurm", "--out", "bad\"dir", "--shards", "2"]);
    assert!(stderr(&output).contains("allowed a path without control characters or double quotes"), "{}", stderr(&output));
}
