//! The pipeline engine end to end, through the real `celltopo` binary.

use crate::common::*;

/// Tasks of the SMALL pipeline: 8 simulations × (simulate, diagrams, images, curves,
/// orderparams, phases, steady), the catalog, the analysis (labels, embed, cluster, score, svm, results) and the report.
const TASKS: usize = 8 * PER_SIM + 1 + GATHER;
/// Tasks that gather the whole sweep after the catalog.
const GATHER: usize = 7;
/// Tasks per simulation.
const PER_SIM: usize = 7;

#[test]
fn second_run_executes_nothing() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let first = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&first), (TASKS, TASKS, 0), "{first}");
    let report = scratch.path().join("data/pipelines/pipeline/report");
    let page = report.join("index.html");
    let results = scratch.path().join("data/pipelines/pipeline/results.md");
    let modified = |path: &std::path::Path| std::fs::metadata(path).unwrap().modified().unwrap();
    let (written, results_written) = (modified(&page), modified(&results));
    std::thread::sleep(std::time::Duration::from_millis(20));
    let second = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&second), (TASKS, 0, TASKS), "{second}");
    assert_eq!(modified(&page), written, "a no-op rerun rewrote the report folder");
    assert_eq!(modified(&results), results_written, "a no-op rerun rewrote results.md");
    let plan = scratch.ok(&["plan"]);
    assert!(plan.contains(&format!("0 of {TASKS} tasks would run")), "{plan}");

    // A report folder that no longer matches its artifact is written again, whole.
    let original = std::fs::read(&page).unwrap();
    std::fs::write(&page, "edited").unwrap();
    std::fs::write(report.join("stray.txt"), "not part of the report").unwrap();
    scratch.ok(&["run", "--no-progress"]);
    assert_eq!(std::fs::read(&page).unwrap(), original);
    assert!(!report.join("stray.txt").exists());
}

#[test]
fn changing_one_sweep_value_reruns_exactly_its_simulations() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    // j_bb 0.25 → 0.21: its 2 J_BO values × 2 replicates = 4 simulations, everything computed
    // from them, and the catalog.
    scratch.write("pipeline.yaml", &SMALL.replace("j_bb: [0.0, 0.25]", "j_bb: [0.0, 0.21]"));
    let plan = scratch.ok(&["plan", "--explain"]);
    assert!(plan.contains(&format!("{} of {TASKS} tasks would run", 4 * PER_SIM + 1 + GATHER)), "{plan}");
    assert!(
        plan.contains("4 diagrams inputs changed; 4 images inputs changed; 4 orderparams inputs changed; 4 phases inputs changed; 4 positions inputs changed"),
        "{plan}"
    );
    assert!(plan.contains("parameter points[2].j_bb changed from 0.25 to 0.21"), "{plan}");
    assert_eq!(plan.lines().filter(|l| l.starts_with("run simulate[j_bb=0.21")).count(), 4, "{plan}");
    assert_eq!(plan.lines().filter(|l| l.starts_with("run diagrams[j_bb=0.21")).count(), 4, "{plan}");
    let rerun = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&rerun), (TASKS, 4 * PER_SIM + 1 + GATHER, 4 * PER_SIM), "{rerun}");
}

#[test]
fn a_parameter_change_is_explained_field_by_field() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.write("pipeline.yaml", &SMALL.replace("n_cells: 40", "n_cells: 41"));
    let plan = scratch.ok(&["plan", "--explain"]);
    assert!(plan.contains("run simulate[j_bb=0,j_oo=0.01,j_bo=0,rep=0]: parameter model.n_cells changed from 40 to 41"), "{plan}");
    assert!(plan.contains(&format!("{TASKS} of {TASKS} tasks would run")), "{plan}");
}

#[test]
fn jobs_1_and_jobs_2_give_identical_stores() {
    let one = Scratch::new();
    let two = Scratch::new();
    for scratch in [&one, &two] {
        scratch.write("pipeline.yaml", SMALL);
    }
    // Also different thread counts inside the stages.
    let run = |scratch: &Scratch, jobs: &str, threads: &str| {
        let output = std::process::Command::new(DRIVER)
            .args(["run", "--no-progress", "--jobs", jobs])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(scratch.path())
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
    };
    run(&one, "1", "1");
    run(&two, "2", "3");
    let (a, b) = (deterministic_files(&one.path().join("data")), deterministic_files(&two.path().join("data")));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (path, bytes) in &a {
        assert!(b[path] == *bytes, "{path} differs between --jobs 1 and --jobs 2");
    }
    let outside_objects = a.keys().filter(|p| !p.starts_with("objects/")).count();
    assert_eq!(a.len() - outside_objects, TASKS * 2, "an artifact and a record per task");
    assert!(a.keys().any(|p| p.ends_with("report/index.html")) && a.contains_key("pipelines/pipeline/results.md"));
}

#[test]
fn a_corrupt_artifact_is_detected_reported_and_recomputed() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    let store = scratch.path().join("data");
    let reference = deterministic_files(&store);
    let files = artifacts(&store);
    let (truncated, flipped) = (&files[0], &files[1]);
    let bytes = std::fs::read(truncated).unwrap();
    std::fs::write(truncated, &bytes[..bytes.len() / 2]).unwrap();
    let mut bytes = std::fs::read(flipped).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x10;
    std::fs::write(flipped, &bytes).unwrap();

    let verify = scratch.celltopo(&["verify"]);
    assert!(!verify.status.success(), "verify accepted a corrupt store");
    let report = stderr(&verify);
    assert!(report.contains(&format!("2 of {TASKS} artifacts failed verification")), "{report}");
    assert!(report.contains("bytes differ from the record"), "{report}");

    let plan = scratch.ok(&["plan", "--explain"]);
    assert!(plan.contains("artifact corrupt: truncated or altered"), "{plan}");
    let rerun = scratch.celltopo(&["run", "--no-progress"]);
    assert!(rerun.status.success(), "{}", stderr(&rerun));
    assert_eq!(stderr(&rerun).matches("is corrupt").count(), 2, "{}", stderr(&rerun));
    assert_eq!(counts(&stdout(&rerun)).1, 2);
    assert!(deterministic_files(&store) == reference, "recomputed artifacts differ from the originals");
    scratch.ok(&["verify"]);
}

#[test]
fn two_concurrent_runs_both_succeed_with_identical_results() {
    let shared = Scratch::new();
    shared.write("pipeline.yaml", SMALL);
    let spawn = || {
        std::process::Command::new(DRIVER)
            .args(["run", "--no-progress", "--jobs", "2"])
            .current_dir(shared.path())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (first, second) = (spawn(), spawn());
    let (first, second) = (first.wait_with_output().unwrap(), second.wait_with_output().unwrap());
    assert!(first.status.success() && second.status.success(), "{}\n{}", stderr(&first), stderr(&second));
    let (a, b) = (counts(&stdout(&first)), counts(&stdout(&second)));
    assert_eq!(a.1 + b.1, TASKS, "each task is computed by exactly one of the runs: {a:?} {b:?}");

    let alone = Scratch::new();
    alone.write("pipeline.yaml", SMALL);
    alone.ok(&["run", "--no-progress"]);
    assert!(deterministic_files(&shared.path().join("data")) == deterministic_files(&alone.path().join("data")));
}

#[test]
fn kill_9_at_any_moment_loses_nothing_and_changes_nothing() {
    kills_lose_nothing("strict");
}

/// `--durability batch` leaves fsyncs to the end of the run; a killed process must still lose
/// and change nothing (the page cache survives it), and the artifacts it published unsynced
/// (without stat fingerprints) must verify and be reused.
#[test]
fn kill_9_under_batch_durability_loses_nothing_and_changes_nothing() {
    kills_lose_nothing("batch");
}

/// Files under `dir` (one level of shards) whose names end with `suffix`, temporaries excluded.
fn walkdir_count(dir: &std::path::Path, suffix: &str) -> usize {
    let shards = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir());
    shards
        .flat_map(|shard| std::fs::read_dir(shard).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()))
        .filter(|name| name.ends_with(suffix) && !name.starts_with(".tmp-"))
        .count()
}

fn kills_lose_nothing(durability: &str) {
    let reference = Scratch::new();
    reference.write("pipeline.yaml", SMALL);
    reference.ok(&["run", "--no-progress"]);
    let expected = deterministic_files(&reference.path().join("data"));
    let fingerprints_missing = |scratch: &Scratch| {
        let objects = scratch.path().join("data/objects");
        walkdir_count(&objects, ".parquet") - walkdir_count(&objects, ".stat")
    };

    // Uninterrupted, the mode changes no byte, and a completed run leaves every artifact
    // fingerprinted (batch: at its sync), so the next run's lookups are stat calls.
    let fresh = Scratch::new();
    fresh.write("pipeline.yaml", SMALL);
    fresh.ok(&["run", "--no-progress", "--durability", durability]);
    assert!(deterministic_files(&fresh.path().join("data")) == expected, "{durability}: artifacts differ from a strict run");
    assert_eq!(fingerprints_missing(&fresh), 0, "{durability}: artifacts without a fingerprint after the run");

    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    // Fixed delays spread over the run: before the first publish, mid-run, near the end.
    for delay_ms in [5u64, 40, 90, 150, 230, 330, 460, 620, 800, 1000] {
        let mut child = std::process::Command::new(DRIVER)
            .args(["run", "--no-progress", "--jobs", "2", "--durability", durability])
            .current_dir(scratch.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        // Whatever was published must already be complete and verified.
        if scratch.path().join("data/objects").exists() {
            scratch.ok(&["verify"]);
        }
    }
    scratch.ok(&["run", "--no-progress", "--durability", durability]);
    let found = deterministic_files(&scratch.path().join("data"));
    assert_eq!(found.keys().collect::<Vec<_>>(), expected.keys().collect::<Vec<_>>());
    assert!(found == expected, "{durability}: artifacts after kills differ from an uninterrupted run");
    assert_eq!(fingerprints_missing(&scratch), 0, "{durability}: artifacts without a fingerprint after the runs");
    let leftovers = scratch.ok(&["gc", "--dry-run"]);
    assert!(leftovers.contains("would remove 0 artifacts"), "{leftovers}");
}

#[test]
fn bad_pipelines_get_located_errors_before_any_work() {
    let scratch = Scratch::new();
    let cases = [
        ("seed: 1\nsweep:\n  j_bb: [0.1\n", "pipeline.yaml:"),
        ("seed: 1\nsweep:\n  j_bb: [0.1]\n  jbo: [0.0]\n", "pipeline.yaml:4:3: unknown field `jbo`"),
        ("seed: 1\nsweep:\n  j_bb: [0.1, -0.2]\n", "pipeline.yaml:3:15: `sweep.j_bb[1]` = -0.2: allowed a finite adhesion strength >= 0"),
        ("seed: 1\nsweep: {}\nsimulate:\n  n_cells: 0\n", "pipeline.yaml:4:12: `simulate.n_cells` = 0: allowed 1 ..="),
        ("seed: 1\nsweep: {}\nsimulate:\n  dt: 0\n", "pipeline.yaml:4:7: `simulate.dt` = 0: allowed"),
        ("seed: 1\nsweep:\n  fractions: [[0.7, 0.4]]\n", "`sweep.fractions[0]` = [0.7, 0.4] (sum 1.1"),
        ("seed: 1\nsweep:\n  j_oo: []\n", "`sweep.j_oo` = []: allowed a non-empty list"),
        // π/(2√3) × 10² / (π · 1² / 4) = 115.5: discs of diameter 1 hexagonally packed in a 10 × 10 box.
        (
            "seed: 1\nsweep: {}\nsimulate:\n  n_cells: 100000\n  half_width: 5\n",
            "pipeline.yaml:4:12: `simulate.n_cells` = 100000: allowed <= 115: the box [-5, 5)",
        ),
    ];
    for (text, expected) in cases {
        scratch.write("pipeline.yaml", text);
        let output = scratch.celltopo(&["run", "--no-progress"]);
        assert!(!output.status.success(), "accepted {text:?}");
        let message = stderr(&output);
        assert!(message.starts_with("error: ") && message.contains(expected), "for {text:?} expected {expected:?}, got:\n{message}");
        assert!(!scratch.path().join("data/objects").exists() || artifacts(&scratch.path().join("data")).is_empty(), "work started for {text:?}");
    }
}

#[test]
fn names_that_could_escape_the_store_are_refused() {
    let scratch = Scratch::new();
    for (text, key) in [
        (format!("name: ../escape\n{SMALL}"), "`name`"),
        (format!("name: a/b\n{SMALL}"), "`name`"),
        (format!("name: /abs\n{SMALL}"), "`name`"),
        (format!("cell_types: [blue, ../orange]\n{SMALL}"), "`cell_types[1]`"),
        (format!("cell_types: [blue, all]\n{SMALL}"), "`cell_types[1]`"),
    ] {
        scratch.write("pipeline.yaml", &text);
        let output = scratch.celltopo(&["plan"]);
        assert!(!output.status.success(), "accepted {text:?}");
        assert!(stderr(&output).contains(key), "{}", stderr(&output));
    }
}

#[test]
fn gc_removes_only_unreferenced_artifacts() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.write("pipeline.yaml", &SMALL.replace("replicates: 2", "replicates: 1"));
    let dry = scratch.ok(&["gc", "--dry-run"]);
    // Four replicate-1 simulations, what was computed from them, the old catalog and the old
    // analysis are no longer referenced.
    let unreferenced = 4 * PER_SIM + 1 + GATHER;
    assert!(dry.contains(&format!("would remove {unreferenced} artifacts")), "{dry}");
    let plan = scratch.ok(&["plan"]);
    assert!(plan.contains(&format!("{} of {} tasks would run", 1 + GATHER, 4 * PER_SIM + 1 + GATHER)), "only the gathering tasks change: {plan}");
    scratch.ok(&["gc"]);
    assert_eq!(artifacts(&scratch.path().join("data")).len(), 4 * PER_SIM);
    let rerun = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&rerun), (4 * PER_SIM + 1 + GATHER, 1 + GATHER, 4 * PER_SIM), "{rerun}");
    scratch.ok(&["verify"]);
}

#[test]
fn shards_partition_the_simulations_and_the_gather_finishes() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let mut ran = 0;
    for shard in ["0/3", "1/3", "2/3"] {
        ran += counts(&scratch.ok(&["run", "--no-progress", "--shard", shard])).1;
    }
    assert_eq!(ran, 8 * PER_SIM, "each simulation's tasks run in exactly one shard");
    let gather = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&gather), (TASKS, 1 + GATHER, 8 * PER_SIM), "{gather}");
    let reference = Scratch::new();
    reference.write("pipeline.yaml", SMALL);
    reference.ok(&["run", "--no-progress"]);
    assert!(deterministic_files(&scratch.path().join("data")) == deterministic_files(&reference.path().join("data")));
}

#[test]
fn verify_treats_a_fifo_a_directory_or_a_link_to_dev_zero_as_corrupt_and_run_replaces_them() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    let store = scratch.path().join("data");
    let victims: Vec<_> = artifacts(&store).into_iter().take(3).collect();
    std::fs::remove_file(&victims[0]).unwrap();
    assert!(std::process::Command::new("mkfifo").arg(&victims[0]).status().unwrap().success());
    std::fs::remove_file(&victims[1]).unwrap();
    std::fs::create_dir(&victims[1]).unwrap();
    std::fs::write(victims[1].join("inside"), b"x").unwrap();
    std::fs::remove_file(&victims[2]).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &victims[2]).unwrap();
    // Before the fix verify blocked on the FIFO and read /dev/zero forever: bound it.
    let output = std::process::Command::new("timeout").arg("60").arg(DRIVER).arg("verify").current_dir(scratch.path()).output().unwrap();
    let text = stdout(&output) + &stderr(&output);
    assert_eq!(output.status.code(), Some(1), "verify fails, in time: {text}");
    for kind in ["FIFO", "directory", "symbolic link"] {
        assert!(text.contains(&format!("not a regular file but a {kind}")), "{kind}: {text}");
    }
    let rerun = scratch.ok(&["run", "--no-progress"]);
    assert!(counts(&rerun).1 >= 3, "the three are recomputed: {rerun}");
    assert!(scratch.ok(&["verify"]).contains("all"), "and the store verifies again");
    assert!(victims.iter().all(|v| std::fs::symlink_metadata(v).unwrap().file_type().is_file()));
}

#[test]
fn gc_never_follows_a_symlinked_shard_out_of_the_store() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    // A folder outside the store holding a key-named file, linked in as a shard.
    let outside = scratch.path().join("elsewhere");
    std::fs::create_dir(&outside).unwrap();
    // A shard name no artifact of the run uses (which ones do depends on the keys).
    let shard = (0..=255u8).map(|b| format!("{b:02x}")).find(|s| !scratch.path().join("data/objects").join(s).exists()).expect("a free shard");
    let name = format!("{shard}{}.parquet", "f".repeat(62));
    std::fs::write(outside.join(&name), b"someone else's file").unwrap();
    std::os::unix::fs::symlink(&outside, scratch.path().join("data/objects").join(&shard)).unwrap();
    scratch.ok(&["gc"]);
    scratch.ok(&["verify"]);
    assert_eq!(std::fs::read(outside.join(&name)).unwrap(), b"someone else's file");
    let left: Vec<_> = std::fs::read_dir(&outside).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 1, "nothing written there either (no lock files): {left:?}");
}

#[test]
fn a_sweep_of_one_phase_runs_and_reports_the_svm_as_not_applicable() {
    let scratch = Scratch::new();
    // One grid point, three replicates: every labelled simulation has the same phase.
    scratch.write(
        "pipeline.yaml",
        &SMALL.replace("j_bb: [0.0, 0.25]", "j_bb: [0.0]").replace("j_bo: [0.0, 0.05]", "j_bo: [0.0]").replace("replicates: 2", "replicates: 3"),
    );
    scratch.ok(&["run", "--no-progress"]);
    let results = std::fs::read_to_string(scratch.path().join("data/pipelines/pipeline/results.md")).unwrap();
    assert!(results.contains("| constant | images | both | h0+h1 | none | n/a | n/a | n/a |"), "{results}");
    assert!(results.contains("- constant / images / both / h0+h1 / none: all 3 labelled simulations are phase i; an SVM needs two phases"), "{results}");
    // Three replicates of one point: three pairs of the annotator's names compared.
    assert!(results.contains(celltopo::stage::phases::REPLICATES_CAPTION), "{results}");
    assert!(results.contains("| J_BO | points | pairs | named alike (s) | √s |\n|---|---:|---:|---:|---:|\n| 0.00 | 1 | 3 | "), "{results}");
}

#[test]
fn the_catalog_names_each_runs_cycle_length_and_fractions() {
    let scratch = Scratch::new();
    let pipeline = "seed: 5\nsweep:\n  proliferation: [false, true]\n  cycle_steps: [1000, 3000]\nsimulate:\n  n_cells: 20\n  half_width: 6\n  steps: 2000\n  snapshot_every: 1000\nlabels:\n  source: none\n";
    scratch.write("pipeline.yaml", pipeline);
    scratch.ok(&["run", "--no-progress"]);
    let catalog = scratch.path().join("data/pipelines/pipeline/catalog.parquet");
    let read = "import sys, polars as pl\nc = pl.read_parquet(sys.argv[1])\nprint(c['label'].to_list(), c['proliferation'].to_list(), c['cycle_steps'].to_list(), c['fractions'].to_list())";
    let output = std::process::Command::new(python()).args(["-c", read]).arg(&catalog).output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let expected = "['proliferation=false,rep=0', 'proliferation=true,cycle_steps=1000,rep=0', 'proliferation=true,cycle_steps=3000,rep=0'] [False, True, True] [None, 1000, 3000] [[0.6, 0.4], [0.6, 0.4], [0.6, 0.4]]";
    assert_eq!(stdout(&output).trim(), expected);
}

#[test]
fn a_grouped_analysis_embeds_clusters_and_scores_each_box_on_its_own() {
    let scratch = Scratch::new();
    let pipeline = SMALL
        .replace("  replicates: 2\n", "  half_width: [6, 8]\n  replicates: 2\n")
        .replace("  half_width: 7\n", "")
        .replace("  features: [h0+h1]\n", "  features: [h0+h1]\n  group_by: half_width\n");
    scratch.write("pipeline.yaml", &pipeline);
    let summary = scratch.ok(&["run", "--no-progress"]);
    // 16 simulations, their per-simulation tasks once each; per box its own embed, cluster,
    // score and svm; one labels, results and report.
    assert_eq!(counts(&summary).0, 16 * PER_SIM + 1 + 1 + 2 * 4 + 2, "{summary}");
    let results = std::fs::read_to_string(scratch.path().join("data/pipelines/pipeline/results.md")).unwrap();
    // Each box's Ward ran on its own 8 simulations, not on all 16.
    assert!(results.contains("**Protocol:** Ward on the 8 labelled simulations"), "{results}");
    assert!(!results.contains("Ward on the 16"), "{results}");
    assert!(results.contains("| population | family | cell types | feature | reduction | half_width=6 | half_width=8 |"), "{results}");
    assert!(results.contains("| constant | half_width=6 | images | both | h0+h1 |") && results.contains("| constant | half_width=8 | images | both | h0+h1 |"));
    assert!(results.contains("| half_width=6: constant | images | both | h0+h1 | none |"), "the svm rows name their group: {results}");
    assert!(scratch.path().join("data/pipelines/pipeline/report/figures/accuracy_by_group_00.png").is_file());
}

#[test]
fn a_three_type_sweep_is_scored_from_pairs_of_types_against_the_blue_orange_phases() {
    let scratch = Scratch::new();
    // SMALL's grid with green as a third type (the SI's 50 / 30 / 20 split): the j axes set
    // blue's and orange's entries, simulate.adhesion green's.
    let pipeline = SMALL
        .replace("seed: 11\n", "seed: 11\ncell_types: [blue, orange, green]\nlabels:\n  source: paper\n")
        .replace("  half_width: 7\n", "  half_width: 7\n  fractions: [0.5, 0.3, 0.2]\n  adhesion: [[0.1, 0.1, 0.05], [0.1, 0.01, 0.05], [0.05, 0.05, 0.09]]\n")
        .replace("  cell_types: [both]\n", "  cell_types: [blue+orange, blue+green, orange+green]\n");
    scratch.write("pipeline.yaml", &pipeline);
    scratch.ok(&["run", "--no-progress"]);
    let results = std::fs::read_to_string(scratch.path().join("data/pipelines/pipeline/results.md")).unwrap();
    // The paper's map labels the 8 simulations by their blue–orange adhesions.
    assert!(results.contains("**Protocol:** Ward on the 8 labelled simulations"), "{results}");
    for pair in ["blue+orange", "blue+green", "orange+green"] {
        let row = results.lines().find(|l| l.starts_with(&format!("| constant | images | {pair} | h0+h1 | "))).unwrap_or_else(|| panic!("{pair}: {results}"));
        // One accuracy, with no paper value in brackets: the paper's tables are two-type.
        assert!(!row.contains('('), "{row}");
    }
    // And the caption says why.
    let why = "no paper value: its Tables S1–S6 score its whole two-type sweep, and these rows are 0 of the 512 points of the paper's grid, and 8 simulations outside its sweep.";
    assert!(results.contains(why), "{results}");
    // The catalog names each run's blue–orange coordinates and its whole matrix.
    let catalog = scratch.path().join("data/pipelines/pipeline/catalog.parquet");
    let read = "import sys, polars as pl\nc = pl.read_parquet(sys.argv[1]).sort('label')\nprint(c['label'][0], c['j_bb'][0], c['j_oo'][0], c['j_bo'][0], c['adhesion'][0].to_list())";
    let output = std::process::Command::new(python()).args(["-c", read]).arg(&catalog).output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(stdout(&output).trim(), "j_bb=0,j_oo=0.01,j_bo=0,rep=0 0.0 0.01 0.0 [0.0, 0.0, 0.05, 0.0, 0.01, 0.05, 0.05, 0.05, 0.09]");
}
