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
