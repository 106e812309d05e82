//! What every binary shares at its edge.

use std::fmt::Display;
use std::process::ExitCode;

/// Turns a binary's result into its exit status, printing an error as one readable message
/// (with its chain of causes, via the alternate `{:#}` form) instead of a debug dump.
pub fn exit_status<E: Display>(result: Result<ExitCode, E>) -> ExitCode {
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
