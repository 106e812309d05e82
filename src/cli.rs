//! What every binary shares at its edge.

use std::fmt::Display;
use std::process::ExitCode;

/// Runs a binary's body and turns its result into the exit status, printing an error as one
/// readable message (with its chain of causes, via the alternate `{:#}` form) instead of a debug
/// dump. SIGPIPE gets its default action first, so `celltopo plan | head` ends quietly instead
/// of panicking on a closed pipe.
pub fn run<E: Display>(body: impl FnOnce() -> Result<ExitCode, E>) -> ExitCode {
    // SAFETY: resetting a signal disposition at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match body() {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// The paths every table-in, table-out stage binary takes: `--out`, and either `--task` (from
/// the driver) or `--input` (standalone).
#[derive(clap::Args, Debug)]
pub struct StageIo {
    /// Output Parquet file (written atomically).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// A task file from the driver.
    #[arg(long, conflicts_with = "input")]
    pub task: Option<std::path::PathBuf>,
    /// The input table (see the description above).
    #[arg(long, required_unless_present = "task")]
    pub input: Option<std::path::PathBuf>,
}

impl StageIo {
    /// Runs the driver's task if one was given (returning `None`), else returns the standalone
    /// input path.
    pub fn dispatch(&self, stage: crate::stage::StageKind) -> Result<Option<&std::path::Path>, crate::stage::StageError> {
        match (&self.task, &self.input) {
            (Some(task), _) => crate::stage::run_task_file(stage, task, &self.out).map(|()| None),
            (None, Some(input)) => Ok(Some(input)),
            (None, None) => Err(crate::stage::StageError::MissingInput { role: "--input or --task".into() }),
        }
    }
}
