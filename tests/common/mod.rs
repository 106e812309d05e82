//! Helpers shared by the integration tests: run the real binaries on a scratch directory.

#![allow(dead_code)] // each test file uses a different subset

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const DRIVER: &str = env!("CARGO_BIN_EXE_celltopo");

/// A small but real sweep: 2 × 1 × 2 adhesion values × 2 replicates = 8 short simulations,
/// scored against the paper's phase map on one combination (images, both types, H0+H1).
pub const SMALL: &str = "\
seed: 11
sweep:
  j_bb: [0.0, 0.25]
  j_oo: [0.01]
  j_bo: [0.0, 0.05]
  replicates: 2
simulate:
  n_cells: 40
  half_width: 7
  steps: 4000
  snapshot_every: 2000
analysis:
  families: [images]
  cell_types: [both]
  features: [h0+h1]
";

pub struct Scratch {
    pub dir: tempfile::TempDir,
}

impl Scratch {
    pub fn new() -> Scratch {
        Scratch { dir: tempfile::tempdir().expect("a temporary directory") }
    }

    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path().join(name);
        std::fs::write(&path, text).expect("write a test file");
        path
    }

    /// Runs the driver in this directory.
    pub fn celltopo(&self, args: &[&str]) -> Output {
        Command::new(DRIVER).args(args).current_dir(self.path()).output().expect("the driver starts")
    }

    /// Runs the driver and requires success.
    pub fn ok(&self, args: &[&str]) -> String {
        let output = self.celltopo(args);
        assert!(output.status.success(), "celltopo {args:?} failed:\n{}\n{}", stdout(&output), stderr(&output));
        stdout(&output)
    }
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// "N tasks: R ran, C cached, …" → (N, R, C).
pub fn counts(summary: &str) -> (usize, usize, usize) {
    let line = summary.lines().find(|l| l.contains(" tasks: ")).unwrap_or_else(|| panic!("no summary in {summary:?}"));
    let number = |before: &str| -> usize {
        let end = line.find(before).unwrap_or_else(|| panic!("no `{before}` in {line:?}"));
        line[..end].rsplit([' ', ',']).find(|w| !w.is_empty()).unwrap().parse().unwrap()
    };
    (number(" tasks:"), number(" ran"), number(" cached"))
}

/// Everything in a store that must be deterministic: artifacts, records, run state and the
/// catalog view, as relative path → bytes. Left out: per-host run timings (`.run.json`), the
/// stat cache (`.stat`) and lock files, which by design describe this host and this run.
pub fn deterministic_files(store: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![store.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("read store dir") {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.ends_with(".run.json") || name.ends_with(".stat") || name.ends_with(".lock") {
                continue;
            }
            // The run info (timings) is written last and without fsync: a kill at that moment
            // leaves its temporary behind, for gc. It is no more deterministic than the file.
            if name.starts_with(".tmp-") && name.contains(".run.json-") {
                continue;
            }
            let relative = path.strip_prefix(store).unwrap().to_string_lossy().into_owned();
            files.insert(relative, std::fs::read(&path).expect("read store file"));
        }
    }
    files
}

/// The store's artifact files (`objects/**.parquet`).
pub fn artifacts(store: &Path) -> Vec<PathBuf> {
    deterministic_files(store).keys().filter(|p| p.starts_with("objects/") && p.ends_with(".parquet")).map(|p| store.join(p)).collect()
}

/// The Python interpreter with the packages of tests/requirements.txt: `$CELLTOPO_PYTHON`, or
/// the repository's `.venv` that `.ci/run` creates. A missing one fails the test loudly.
pub fn python() -> PathBuf {
    let path = std::env::var_os("CELLTOPO_PYTHON").map(PathBuf::from).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    assert!(
        path.exists(),
        "no Python for the reference checks at {}: run `python3 -m venv .venv && .venv/bin/pip install -r tests/requirements.txt` (or .ci/run), or set CELLTOPO_PYTHON",
        path.display()
    );
    path
}

/// Runs a script of tests/python with the reference Python; requires success.
pub fn python_script(script: &str, args: &[&std::ffi::OsStr]) -> String {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python").join(script);
    let output = Command::new(python()).arg(&script).args(args).output().expect("python starts");
    assert!(output.status.success(), "{} failed:\n{}\n{}", script.display(), stdout(&output), stderr(&output));
    stdout(&output)
}
