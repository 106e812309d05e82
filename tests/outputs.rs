//! What a name given as an output may be (issue 15, item 1): the stage binaries, `report` and
//! the store write through symbolic links, refuse devices, FIFOs, folders and their own inputs
//! before any work, and create files as the umask says.

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Command;

use crate::common::{Scratch, stderr};
use celltopo::table::Table;

const CELLS: &str = "x,y,cell_type\n0,0,blue\n1,0,blue\n0,1,orange\n1,1,orange\n";

fn diagrams(args: &[&str], scratch: &Scratch) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_diagrams")).args(args).current_dir(scratch.path()).output().expect("diagrams starts")
}

fn refused(output: &std::process::Output, says: &str) {
    assert!(!output.status.success(), "accepted");
    assert!(stderr(output).contains(says), "expected {says:?} in: {}", stderr(output));
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

#[test]
fn a_fifo_a_link_to_a_device_or_a_folder_as_output_is_refused_and_left_as_it_was() {
    let scratch = Scratch::new();
    scratch.write("cells.csv", CELLS);
    mkfifo(&scratch.path().join("pipe"));
    // A link to /dev/null stands in for /dev/null itself: before the fix the rename replaced the
    // name it was given, and the tests run as root on CI.
    std::os::unix::fs::symlink("/dev/null", scratch.path().join("null")).unwrap();
    std::fs::create_dir(scratch.path().join("folder")).unwrap();

    refused(&diagrams(&["--input", "cells.csv", "--out", "pipe"], &scratch), "pipe: refusing to write over a FIFO");
    refused(&diagrams(&["--input", "cells.csv", "--out", "null"], &scratch), "null: refusing to write over a device");
    refused(&diagrams(&["--input", "cells.csv", "--out", "folder"], &scratch), "folder: refusing to write over a directory");

    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(scratch.path().join("pipe")).unwrap().file_type().is_fifo());
    assert_eq!(std::fs::read_link(scratch.path().join("null")).unwrap(), Path::new("/dev/null"));
    assert!(std::fs::symlink_metadata("/dev/null").unwrap().file_type().is_char_device());
    assert!(std::fs::read_dir(scratch.path().join("folder")).unwrap().next().is_none());
    let leftovers: Vec<_> =
        std::fs::read_dir(scratch.path()).unwrap().map(|e| e.unwrap().file_name()).filter(|n| n.to_string_lossy().starts_with(".tmp")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn an_output_link_is_written_through_and_stays_a_link() {
    let scratch = Scratch::new();
    scratch.write("cells.csv", CELLS);
    std::fs::create_dir(scratch.path().join("runs")).unwrap();
    scratch.write("runs/one.parquet", "an older result");
    std::os::unix::fs::symlink("runs/one.parquet", scratch.path().join("latest.parquet")).unwrap();
    let output = diagrams(&["--input", "cells.csv", "--out", "latest.parquet"], &scratch);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(std::fs::read_link(scratch.path().join("latest.parquet")).unwrap(), Path::new("runs/one.parquet"));
    // The unit square of 4 cells: the 'all' subset has 4 H0 bars and 1 loop, each type 2 H0 bars.
    let table = Table::read(&scratch.path().join("runs/one.parquet")).unwrap();
    assert_eq!(table.num_rows(), 4 + 1 + 2 + 2);

    std::os::unix::fs::symlink("runs/nowhere.parquet", scratch.path().join("dangling.parquet")).unwrap();
    refused(&diagrams(&["--input", "cells.csv", "--out", "dangling.parquet"], &scratch), "a symbolic link to runs/nowhere.parquet, which does not exist");
}

#[test]
fn an_output_that_is_an_input_is_refused_before_any_work() {
    let scratch = Scratch::new();
    scratch.write("cells.csv", CELLS);
    refused(&diagrams(&["--input", "cells.csv", "--out", "cells.csv"], &scratch), "cells.csv is the input cells.csv");
    assert_eq!(std::fs::read_to_string(scratch.path().join("cells.csv")).unwrap(), CELLS);
    // Through a link, and for a stage with several inputs.
    assert!(diagrams(&["--input", "cells.csv", "--out", "d.parquet"], &scratch).status.success());
    std::os::unix::fs::symlink("d.parquet", scratch.path().join("same.parquet")).unwrap();
    let images =
        Command::new(env!("CARGO_BIN_EXE_images")).args(["--input", "d.parquet", "--out", "same.parquet"]).current_dir(scratch.path()).output().unwrap();
    refused(&images, "same.parquet is the input d.parquet");
    assert_eq!(Table::read(&scratch.path().join("d.parquet")).unwrap().num_rows(), 9, "the diagrams are intact");
    let score = Command::new(env!("CARGO_BIN_EXE_score"))
        .args(["--clusters", "d.parquet", "--labels", "cells.csv", "--out", "cells.csv"])
        .current_dir(scratch.path())
        .output()
        .unwrap();
    refused(&score, "cells.csv is the input cells.csv");
}

#[test]
fn outputs_and_store_artifacts_are_created_as_the_umask_says() {
    let scratch = Scratch::new();
    scratch.write("cells.csv", CELLS);
    scratch.write("pipeline.yaml", crate::common::SMALL);
    let shell = |line: &str| {
        let output = Command::new("sh").args(["-c", line]).current_dir(scratch.path()).output().unwrap();
        assert!(output.status.success(), "{line}: {}", stderr(&output));
    };
    let mode = |path: &Path| std::fs::metadata(path).unwrap().permissions().mode() & 0o777;
    shell(&format!("umask 022 && exec {} --input cells.csv --out d.parquet", env!("CARGO_BIN_EXE_diagrams")));
    assert_eq!(mode(&scratch.path().join("d.parquet")), 0o644);
    // A store shared by a group: artifacts and records readable and writable by it.
    shell(&format!("umask 002 && exec {} run --no-progress", crate::common::DRIVER));
    let artifacts = crate::common::artifacts(&scratch.path().join("data"));
    assert!(!artifacts.is_empty());
    for artifact in &artifacts {
        assert_eq!(mode(artifact), 0o664, "{}", artifact.display());
        assert_eq!(mode(&artifact.with_extension("json")), 0o664, "{}", artifact.display());
    }
}

#[test]
fn report_refuses_a_folder_that_is_not_an_earlier_report_before_any_work() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", crate::common::SMALL);
    std::fs::create_dir(scratch.path().join("thesis")).unwrap();
    scratch.write("thesis/chapter1.tex", "years of work");
    scratch.write("notes.txt", "notes");
    let report = |out: &str| {
        Command::new(env!("CARGO_BIN_EXE_report"))
            .args(["--store", "data", "--pipeline", "pipeline.yaml", "--out", out])
            .current_dir(scratch.path())
            .output()
            .unwrap()
    };
    // Refused before the store is even opened (there is none here).
    refused(&report("thesis"), "thesis exists and is not a celltopo report folder");
    refused(&report("notes.txt"), "notes.txt is a regular file, not a folder");
    assert_eq!(std::fs::read_to_string(scratch.path().join("thesis/chapter1.tex")).unwrap(), "years of work");
    assert_eq!(std::fs::read_to_string(scratch.path().join("notes.txt")).unwrap(), "notes");

    // An earlier report is replaced, an empty folder filled.
    scratch.ok(&["run", "--no-progress"]);
    std::fs::create_dir(scratch.path().join("empty")).unwrap();
    for out in ["empty", "empty"] {
        let output = report(out);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    assert!(scratch.path().join("empty/index.html").exists());
}
