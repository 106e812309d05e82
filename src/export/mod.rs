//! Handing a pipeline to the workflow managers people already run on clusters: a Snakemake workflow
//! (`export snakemake`) and plain SLURM array scripts over `celltopo run --shard`
//! (`export slurm`). Both compute into the same content-addressed store as `celltopo run`, with
//! the same keys, so there is one cache whichever workflow manager filled it, and each can resume
//! the other's partial store.

pub mod resources;
pub mod slurm;
pub mod snakemake;

use std::path::{Path, PathBuf};

use crate::pipeline::{Graph, Task};
use crate::store::StoreError;

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("--{field} = {value}: allowed {allowed}")]
    Invalid { field: &'static str, value: String, allowed: String },
}

/// What every export needs: the pipeline, its store, and what its jobs will call.
pub struct Workflow<'a> {
    pub graph: &'a Graph,
    pub store: &'a crate::store::Store,
    /// The pipeline file the jobs read (it travels by absolute path).
    pub pipeline_file: &'a Path,
    /// The `celltopo` executable the jobs call.
    pub executable: &'a Path,
    /// The folder to write.
    pub out: &'a Path,
}

/// The absolute form of `path` (the exported files run from other directories and hosts).
pub(crate) fn absolute(path: &Path) -> Result<PathBuf, ExportError> {
    std::path::absolute(path).map_err(|source| ExportError::Io { path: path.to_path_buf(), source })
}

/// A path quoted for a POSIX shell.
pub fn shell_quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// How a stage's tasks are told apart in file names and job names: by simulation (per-point
/// stages), by analysis combination, or not at all (one task per pipeline).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Wildcard {
    Simulation,
    Combination,
    None,
}

impl Wildcard {
    pub fn of(task: &Task) -> Wildcard {
        if task.point.is_some() {
            Wildcard::Simulation
        } else if task.id.contains('[') {
            Wildcard::Combination
        } else {
            Wildcard::None
        }
    }

    /// The Snakemake wildcard name.
    pub fn name(self) -> Option<&'static str> {
        match self {
            Wildcard::Simulation => Some("sim"),
            Wildcard::Combination => Some("combination"),
            Wildcard::None => None,
        }
    }
}

/// A task's label as a file-name component: the part of its id in brackets (`j_bb=0.25,…`,
/// `images,both,h0+h1,pca`), with anything but letters, digits and `=,.+_-` replaced by `_`. Two
/// labels may coincide after that; the key beside them in every path keeps files apart.
pub fn file_label(task: &Task) -> Option<String> {
    let inner = task.id.split_once('[')?.1.strip_suffix(']')?;
    Some(inner.chars().map(|c| if c.is_ascii_alphanumeric() || "=,.+_-".contains(c) { c } else { '_' }).collect())
}

/// Tasks no other task consumes: what a workflow must ask for to get everything.
pub fn sinks(graph: &Graph) -> Vec<usize> {
    let mut consumed = vec![false; graph.tasks.len()];
    for task in &graph.tasks {
        for (_, upstream) in &task.inputs {
            consumed[*upstream] = true;
        }
    }
    (0..graph.tasks.len()).filter(|&i| !consumed[i]).collect()
}

/// Writes `bytes` to `dir/name`, creating folders, replacing what was there.
pub(crate) fn write_file(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, ExportError> {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|source| ExportError::Io { path: parent.to_path_buf(), source })?;
    }
    crate::store::write_atomically(&path, bytes, false)?;
    Ok(path)
}
