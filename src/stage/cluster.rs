//! The `cluster` stage: Ward on the embedding of the simulations `cluster_on` selects, cut at
//! the number of phases.

use std::path::Path;
use std::sync::Arc;

use arrow_array::{RecordBatch, StringArray, UInt32Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::{StageError, StageKind, TaskSpec};
use crate::cluster::{Linkage, cut_maxclust, ward_linkage};
use crate::table::{self, Table};

pub const VERSION: u32 = 3;

/// The footer key holding the linkage, in scipy's layout.
pub const META_LINKAGE: &str = "celltopo.linkage";

/// Which simulations the `cluster` stage clusters (`analysis.cluster_on`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClusterOn {
    /// The labelled simulations only: the ones `score` scores.
    Scored,
    /// Every simulation of the sweep.
    All,
}

impl ClusterOn {
    pub fn as_str(self) -> &'static str {
        match self {
            ClusterOn::Scored => "scored",
            ClusterOn::All => "all",
        }
    }
}

/// Parameters of a `cluster` task; inputs: the embedding and the labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusterParams {
    /// Number of clusters; `None`: the number of distinct phases among labelled simulations.
    pub k: Option<usize>,
    /// Which simulations are clustered.
    pub on: ClusterOn,
}

/// Ward clustering of the simulations `params.on` selects; returns `sim, cluster` (only those
/// simulations) and the linkage (scipy format).
pub fn cluster(embedding: &Table, labels: Option<&Table>, params: &ClusterParams) -> Result<(RecordBatch, String), StageError> {
    let sims = embedding.string_column("sim")?;
    let (width, values) = embedding.finite_vector_column("embedding")?;
    let phase_of = labels.map(crate::stage::labels::phase_of_sims).transpose()?;
    let selected: Vec<usize> = match (params.on, &phase_of) {
        (ClusterOn::All, _) => (0..sims.len()).collect(),
        (ClusterOn::Scored, Some(phase_of)) => (0..sims.len()).filter(|&r| matches!(phase_of.get(&sims[r]), Some(Some(_)))).collect(),
        (ClusterOn::Scored, None) => return Err(StageError::Unsatisfiable { stage: "cluster", message: "on: scored needs labels".into() }),
    };
    if selected.is_empty() {
        let message = match params.on {
            ClusterOn::All => "on: all, but the embedding has no simulation",
            ClusterOn::Scored => "on: scored, but no simulation of the embedding is labelled",
        };
        return Err(StageError::Unsatisfiable { stage: "cluster", message: message.into() });
    }
    let points: Vec<Vec<f64>> = selected.iter().map(|&r| values[r * width..(r + 1) * width].iter().map(|&v| v as f64).collect()).collect();
    let k = match (params.k, &phase_of) {
        (Some(k), _) => k,
        (None, Some(phase_of)) => {
            // The phases of the embedding's simulations, not of the whole sweep: a grouped
            // analysis (`analysis.group_by`) clusters one part of it.
            let mut distinct: Vec<&String> = sims.iter().filter_map(|sim| phase_of.get(sim).and_then(Option::as_ref)).collect();
            distinct.sort();
            distinct.dedup();
            distinct.len().max(1)
        }
        (None, None) => return Err(StageError::Unsatisfiable { stage: "cluster", message: "no k and no labels to count phases from".into() }),
    };
    // Ward cannot cut n points into more than n clusters; a smaller cut than asked for would
    // pass unnoticed into the scores. (Counting the phases never asks for more than n.)
    if k > points.len() {
        let (n, on) = (points.len(), params.on.as_str());
        return Err(StageError::Unsatisfiable { stage: "cluster", message: format!("k = {k}: allowed 1 ..= {n}, the simulations clustered (on: {on})") });
    }
    // One simulation is one cluster (Ward needs two points to merge); score and svm take it.
    let (linkage, clusters) = if points.len() == 1 {
        (Linkage { merges: Vec::new() }, vec![1])
    } else {
        let linkage = ward_linkage(&points)?;
        let clusters = cut_maxclust(&linkage, k.max(1))?;
        (linkage, clusters)
    };
    let kept: Vec<String> = selected.iter().map(|&r| sims[r].clone()).collect();
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("cluster", DataType::UInt32, false)]);
    let batch = RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(kept)), Arc::new(UInt32Array::from(clusters))])?;
    Ok((batch, serde_json::to_string(&linkage.merges).expect("linkages serialise")))
}

/// Runs a `cluster` task file from the driver.
pub fn run_task(task: &TaskSpec, out: &Path) -> Result<(), StageError> {
    let embedding = Table::read(&task.input("embedding")?.path)?;
    let labels = task.inputs.iter().find(|i| i.role == "labels").map(|i| Table::read(&i.path)).transpose()?;
    let (batch, linkage) = cluster(&embedding, labels.as_ref(), &task.params(StageKind::Cluster)?)?;
    let mut footer = task.footer();
    footer.insert(META_LINKAGE.into(), linkage);
    table::write_parquet(out, &batch, &footer)?;
    Ok(())
}
