//! The stages the driver computes itself, in its own process: the catalog, the labels (which
//! check a label file against the hash it was planned with) and the results table.

use std::path::{Path, PathBuf};

use crate::catalog;
use crate::pipeline::{Graph, Task};
use crate::stage::labels::{self as labels_stage, LabelsParams, labels};
use crate::stage::results::{ResultsParams, results};
use crate::stage::{StageError, StageKind, footer};
use crate::store::{Store, hash_file};
use crate::table::{self, Table};

/// Runs a stage the driver computes itself (catalog, labels, results), writing to `out`.
pub(super) fn run_in_process(graph: &Graph, store: &Store, task: &Task, out: &Path) -> Result<(), StageError> {
    let input_paths =
        |role: &str| -> Vec<PathBuf> { task.inputs.iter().filter(|(r, _)| r == role).map(|(_, i)| store.artifact_path(&graph.tasks[*i].key)).collect() };
    let mut footer = footer(&task.preimage, Some(task.key));
    let batch = match task.stage {
        StageKind::Catalog => return Ok(catalog::write(graph, store, task, out)?),
        StageKind::Labels => {
            let params: LabelsParams = serde_json::from_value(task.params.clone()).map_err(|source| StageError::Params { stage: "labels", source })?;
            let catalog = Table::read(&input_paths("catalog")[0])?;
            let file = task.external.iter().find(|(role, _)| role == "label_file").map(|(_, path)| path.as_path());
            if let Some(path) = file {
                // The key holds the file's hash from planning; refuse a file edited since.
                let now = hash_file(path).map_err(|source| StageError::Hash { path: path.into(), source })?.0.blake3;
                let planned = task.preimage.inputs.iter().find(|i| i.role == "label_file").map(|i| i.key);
                if planned != Some(now) {
                    return Err(StageError::Input { path: path.into(), message: "changed since the run was planned; run again".into() });
                }
            }
            let phases = input_paths("phases");
            let (batch, notes) = labels(&catalog, &params, file, &phases.iter().map(PathBuf::as_path).collect::<Vec<_>>())?;
            for (key, lines) in [
                (labels_stage::META_UNMATCHED, &notes.unmatched),
                (labels_stage::META_DROPPED, &notes.dropped),
                (labels_stage::META_OUTSIDE_CAPTIONS, &notes.outside_captions),
            ] {
                footer.insert(key.into(), serde_json::to_string(lines).expect("strings serialise"));
            }
            batch
        }
        StageKind::Results => {
            let (scores, svms) = (input_paths("scores"), input_paths("svm"));
            let params: ResultsParams = serde_json::from_value(task.params.clone()).map_err(|source| StageError::Params { stage: "results", source })?;
            results(&scores.iter().map(PathBuf::as_path).collect::<Vec<_>>(), &svms.iter().map(PathBuf::as_path).collect::<Vec<_>>(), &params)?
        }
        other => unreachable!("stage `{}` runs as its own process", other.name()),
    };
    table::write_parquet(out, &batch, &footer)?;
    Ok(())
}
