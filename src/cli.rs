//! What every binary shares at its edge.

use std::error::Error;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use crate::table::{Table, TableError};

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

/// How a positions table names its columns and cell types: the flags of every binary that reads
/// cell positions (`diagrams`, `spatialstats`), with their whole story here.
#[derive(clap::Args, Debug)]
pub struct PositionsArgs {
    /// Cell type names in index order; `auto`: the distinct names of a text type column,
    /// sorted (any spatial-omics annotation: "T cell", "tumour", …).
    #[arg(long, value_delimiter = ',', default_value = "blue,orange")]
    pub cell_types: Vec<String>,
    /// The input's x column (a spatial-omics table's `x_centroid`, `X`, …).
    #[arg(long = "x", default_value = "x", value_name = "COLUMN")]
    pub x_column: String,
    /// The input's y column.
    #[arg(long = "y", default_value = "y", value_name = "COLUMN")]
    pub y_column: String,
    /// The input's cell-type column (indices 0, 1, … or names).
    #[arg(long = "type", default_value = "cell_type", value_name = "COLUMN")]
    pub type_column: String,
}

/// Why [`PositionsArgs::read`] refused a positions table; each names the file. (The table errors
/// are boxed: they are large, and every other variant is small.)
#[derive(Debug, thiserror::Error)]
pub enum PositionsError {
    #[error(transparent)]
    Table(Box<TableError>),
    /// A column flag names no column of the table.
    #[error("--{flag} {column}")]
    Column { flag: &'static str, column: String, source: Box<TableError> },
    #[error("--cell-types auto needs a text cell-type column")]
    AutoNeedsNames(#[source] Box<TableError>),
    #[error("{file}: cell type {name:?} contains '+', which joins types in subset names; rename it (e.g. \"CD4 pos\")")]
    PlusInName { file: String, name: String },
    #[error("{file}: {count} cell types ({origin}); at most {max} are allowed", max = crate::model::MAX_TYPES)]
    TooManyTypes { file: String, count: usize, origin: String },
    #[error("{file}: column `cell_type`, row {row}: unknown cell type {name:?} (known: {known}; set --cell-types)")]
    UnknownName { file: String, row: usize, name: String, known: String },
    #[error("{file}: column `cell_type` holds {largest}; cell type indices go up to 255")]
    IndexTooLarge { file: String, largest: u64 },
    #[error("{file}: column `cell_type` holds {largest}, but --cell-types names {count} types ({names}); allowed 0 ..= {}, or name every type with --cell-types", count.saturating_sub(1))]
    IndexWithoutName { file: String, largest: u64, count: usize, names: String },
}

impl From<TableError> for PositionsError {
    fn from(error: TableError) -> Self {
        PositionsError::Table(Box::new(error))
    }
}

impl PositionsArgs {
    /// Reads `input` (Parquet, a folder of parts, or CSV) with its columns renamed to `x`, `y`,
    /// `cell_type` and the types as indices into the returned names. A name not among
    /// --cell-types, or an index without a name, is refused with the row that holds it.
    pub fn read(&self, input: &Path) -> Result<(Table, Vec<String>), PositionsError> {
        let file = input.display().to_string();
        let mut positions = Table::read_any(input)?;
        for (column, standard, flag) in [(&self.x_column, "x", "x"), (&self.y_column, "y", "y"), (&self.type_column, "cell_type", "type")] {
            positions.rename_column(column, standard).map_err(|source| PositionsError::Column { flag, column: column.clone(), source: Box::new(source) })?;
        }
        let auto_types = self.cell_types == ["auto"];
        let cell_types = if auto_types {
            let mut names = positions.string_column("cell_type").map_err(|e| PositionsError::AutoNeedsNames(Box::new(e)))?;
            names.sort();
            names.dedup();
            // '+' joins types in subset names (blue+orange), so a type cannot contain it.
            if let Some(name) = names.iter().find(|n| n.contains('+')) {
                return Err(PositionsError::PlusInName { file, name: name.clone() });
            }
            names
        } else {
            self.cell_types.clone()
        };
        // Types are u8 indices everywhere downstream; more names would wrap around silently.
        if cell_types.len() > crate::model::MAX_TYPES {
            let origin = if auto_types { format!("the distinct names of column `{}`", self.type_column) } else { "--cell-types".to_string() };
            return Err(PositionsError::TooManyTypes { file, count: cell_types.len(), origin });
        }
        if positions.is_text_column("cell_type")? {
            // Names: map them to indices with --cell-types, refusing any other name.
            let names = positions.string_column("cell_type")?;
            let indices = names
                .iter()
                .enumerate()
                .map(|(row, name)| {
                    cell_types.iter().position(|t| t == name).map(|i| i as u8).ok_or_else(|| PositionsError::UnknownName {
                        file: file.clone(),
                        row,
                        name: name.clone(),
                        known: cell_types.join(", "),
                    })
                })
                .collect::<Result<Vec<u8>, _>>()?;
            positions.replace_column("cell_type", Arc::new(arrow_array::UInt8Array::from(indices)))?;
        } else {
            let largest = positions.u64_column("cell_type")?.into_iter().max().unwrap_or(0);
            if largest > u8::MAX as u64 {
                return Err(PositionsError::IndexTooLarge { file, largest });
            }
            // A type index without a name is refused, not given an invented one: a 1-based file or
            // a stray value would otherwise become an extra cell type silently.
            if largest as usize >= cell_types.len() {
                return Err(PositionsError::IndexWithoutName { file, largest, count: cell_types.len(), names: cell_types.join(",") });
            }
        }
        Ok((positions, cell_types))
    }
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
