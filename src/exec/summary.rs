//! The end-of-run summary: how the ground truth matched the sweep, the results table, the
//! annotator's agreement and the steady-state test, as the Markdown of `results.md`.

use crate::pipeline::Graph;
use crate::stage::labels::{LabelSource, META_DROPPED, META_OUTSIDE_CAPTIONS, META_UNMATCHED};
use crate::stage::phases::agreement;
use crate::stage::results::format_results;
use crate::stage::steady::summary as steady_summary;
use crate::stage::{StageError, StageKind};
use crate::store::Store;
use crate::table::Table;

/// What a finished run reports about its ground truth and scores: how many simulations were
/// labelled, which label rows matched nothing, and the results table. `None` when the pipeline
/// has no analysis.
pub(super) fn run_summary(graph: &Graph, store: &Store) -> Result<Option<String>, StageError> {
    let Some(results) = graph.results else { return Ok(None) };
    let labels_task = graph.tasks.iter().find(|t| t.stage == StageKind::Labels).expect("a graph with results has labels");
    let labels = Table::read(&store.artifact_path(&labels_task.key))?;
    let phases = labels.nullable_string_column("phase")?;
    let labelled = phases.iter().filter(|p| p.is_some()).count();
    let unmatched: Vec<String> = labels.metadata.get(META_UNMATCHED).and_then(|m| serde_json::from_str(m).ok()).unwrap_or_default();
    let dropped: Vec<String> = labels.metadata.get(META_DROPPED).and_then(|m| serde_json::from_str(m).ok()).unwrap_or_default();
    let outside: Vec<String> = labels.metadata.get(META_OUTSIDE_CAPTIONS).and_then(|m| serde_json::from_str(m).ok()).unwrap_or_default();
    let mut out = format!(
        "labels: {labelled} of {} simulations labelled; {} label rows match no simulation; {} conflicting points left unlabelled; {} grid points labelled with a phase their slice's SI caption does not list\n\n",
        phases.len(),
        unmatched.len(),
        dropped.len(),
        outside.len()
    );
    out.push_str(&format_results(&Table::read(&store.artifact_path(&graph.tasks[results].key))?)?);
    let phases: Vec<std::path::PathBuf> = graph.tasks.iter().filter(|t| t.stage == StageKind::Phases).map(|t| store.artifact_path(&t.key)).collect();
    if !phases.is_empty() && graph.pipeline.labels.source != LabelSource::Phases {
        let catalog = Table::read(&store.artifact_path(&graph.catalog().key))?;
        let agreement = agreement(&phases.iter().map(std::path::PathBuf::as_path).collect::<Vec<_>>(), &catalog)?;
        out.push_str("\nThe phase annotator (`phases`) against the paper's non-conflicting claims:\n\n");
        out.push_str(&agreement.markdown());
    }
    let steady: Vec<std::path::PathBuf> = graph.tasks.iter().filter(|t| t.stage == StageKind::Steady).map(|t| store.artifact_path(&t.key)).collect();
    if !steady.is_empty() {
        let catalog = Table::read(&store.artifact_path(&graph.catalog().key))?;
        let summary = steady_summary(&steady.iter().map(std::path::PathBuf::as_path).collect::<Vec<_>>(), &catalog)?;
        out.push_str("\nSteady state (`steady`): every frame's summaries tested for drift over windows of 20 % of the run:\n\n");
        out.push_str(&summary.markdown());
    }
    Ok(Some(out))
}
