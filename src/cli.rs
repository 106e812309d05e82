//! What every binary shares at its edge.

use std::error::Error;
use std::process::ExitCode;

/// Runs a binary's body and turns its result into the exit status, printing an error as one
/// readable line with its chain of causes instead of a debug dump. SIGPIPE gets its default
/// action first, so `celltopo plan | head` ends quietly instead of panicking on a closed pipe.
pub fn run<E: AsRef<dyn Error>>(body: impl FnOnce() -> Result<ExitCode, E>) -> ExitCode {
    // SAFETY: resetting a signal disposition at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match body() {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {}", message(error.as_ref()));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes joined by `: `. The library's errors already end their message with
/// their cause (`path: No such file or directory`), so a cause whose text the message already
/// ends with is not repeated.
pub fn message(error: &dyn Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(next) = cause {
        let part = next.to_string();
        if !text.ends_with(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        cause = next.source();
    }
    text
}

/// The paths every table-in, table-out stage binary takes. (The driver runs stages through
/// `celltopo stage NAME --task`, never through these binaries.)
#[derive(clap::Args, Debug)]
pub struct StageIo {
    /// Output Parquet file (written atomically).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// The input table (see the description above).
    #[arg(long)]
    pub input: std::path::PathBuf,
}

impl StageIo {
    /// Refuses, before any work, an `--out` that cannot be written (a device, FIFO, folder or
    /// link to nothing) or that is `--input` or one of `others` (see `output`).
    pub fn check(&self, others: &[&std::path::Path]) -> Result<(), crate::output::OutputError> {
        let mut inputs = vec![self.input.as_path()];
        inputs.extend_from_slice(others);
        crate::output::check_file(&self.out, &inputs)
    }
}

#[cfg(test)]
mod tests {
    use super::message;

    #[derive(Debug, thiserror::Error)]
    #[error("{path}: {source}")]
    struct Read {
        path: String,
        source: std::io::Error,
    }

    #[test]
    fn a_cause_already_in_the_message_is_not_repeated() {
        let read = Read { path: "a.parquet".into(), source: std::io::Error::new(std::io::ErrorKind::NotFound, "No such file") };
        assert_eq!(message(&read), "a.parquet: No such file");
        // A context that does not contain its cause still shows it.
        let wrapped = anyhow::Error::new(read).context("reading the catalog");
        assert_eq!(message(wrapped.as_ref()), "reading the catalog: a.parquet: No such file");
    }
}
