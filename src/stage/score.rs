//! The `score` stage: a clustering against the ground truth, with where its errors are.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::cluster::ClusterOn;
use super::{StageError, StageKind, TaskSpec};
use crate::labels::phase_order;
use crate::score::score_clustering;
use crate::table::{self, Table, TableError};

pub const VERSION: u32 = 6;

/// What one row of the experiment grid is.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Combination {
    pub population: String,
    pub family: String,
    pub cell_types: String,
    pub feature: String,
    pub reduction: String,
    /// The part of the sweep this row was embedded, clustered and scored on
    /// (`analysis.group_by`), e.g. `half_width=10`; `None`: the whole sweep. Left out of the
    /// parameters when `None`, so the keys of ungrouped tasks do not depend on it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
}

impl Combination {
    /// The six identifying columns of a score or svm table, `n` rows of this combination
    /// (`group` null for the whole sweep).
    pub fn columns(&self, n: usize) -> (Vec<Field>, Vec<ArrayRef>) {
        let mut fields = Vec::new();
        let mut columns: Vec<ArrayRef> = Vec::new();
        for (name, value) in [
            ("population", &self.population),
            ("family", &self.family),
            ("cell_types", &self.cell_types),
            ("feature", &self.feature),
            ("reduction", &self.reduction),
        ] {
            fields.push(Field::new(name, DataType::Utf8, false));
            columns.push(Arc::new(StringArray::from(vec![value.as_str(); n])));
        }
        fields.push(Field::new("group", DataType::Utf8, true));
        columns.push(Arc::new(StringArray::from(vec![self.group.as_deref(); n])));
        (fields, columns)
    }

    /// The combination of every row of a table written with [`Combination::columns`].
    pub fn read_all(table: &Table) -> Result<Vec<Self>, StageError> {
        let text = |name: &str| table.string_column(name);
        let (population, family, cell_types) = (text("population")?, text("family")?, text("cell_types")?);
        let (feature, reduction, group) = (text("feature")?, text("reduction")?, table.nullable_string_column("group")?);
        Ok((0..table.num_rows())
            .map(|r| Combination {
                population: population[r].clone(),
                family: family[r].clone(),
                cell_types: cell_types[r].clone(),
                feature: feature[r].clone(),
                reduction: reduction[r].clone(),
                group: group[r].clone(),
            })
            .collect())
    }
}

#[cfg(test)]
impl Combination {
    /// Both types' H0 images without reduction, the combination the stage tests score.
    pub(crate) fn images_h0(group: Option<&str>) -> Self {
        Combination {
            population: "constant".into(),
            family: "images".into(),
            cell_types: "both".into(),
            feature: "h0".into(),
            reduction: "none".into(),
            group: group.map(String::from),
        }
    }
}

/// Parameters of a `score` task; inputs: the clusters, the labels and the catalog (for the
/// per-slice breakdown).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScoreParams {
    pub combination: Combination,
    /// The clustering protocol, named in every score row.
    pub cluster_on: ClusterOn,
}

const SCORE_COLUMNS: [&str; 12] = [
    "accuracy",
    "accuracy_many_to_one",
    "precision",
    "recall",
    "f1",
    "precision_weighted",
    "recall_weighted",
    "f1_weighted",
    "f1_macro",
    "ari",
    "nmi",
    "majority_precision",
];

/// Where a clustering's errors are: accuracy per J_BO slice, and for each phase the clusters
/// its simulations went to (which phases Ward splits), for each cluster the phases it holds
/// (which it merges) and how many unlabelled simulations it took.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Breakdown {
    pub slices: Vec<SliceScore>,
    pub phases: Vec<PhaseSpread>,
    pub clusters: Vec<ClusterContent>,
    /// Every scored simulation the one-to-one matching gets wrong, in simulation order (the
    /// report shows their snapshots).
    #[serde(default)]
    pub misclassified: Vec<Misclassified>,
}

/// A simulation whose cluster stands for another phase than its own.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Misclassified {
    pub sim: String,
    pub phase: String,
    /// The phase its cluster is matched to, or "unmatched".
    pub predicted: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SliceScore {
    /// The slice's J_BO, two decimals ("all" for sweeps without one).
    pub j_bo: String,
    pub n_scored: usize,
    /// One-to-one (Hungarian, matched on the whole sweep) accuracy of the slice's simulations.
    pub accuracy: f64,
    /// Many-to-one (each cluster its majority phase) accuracy of the slice's simulations.
    pub accuracy_many_to_one: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseSpread {
    pub phase: String,
    pub n: usize,
    /// Fraction predicted as this phase under the one-to-one matching.
    pub recall: f64,
    /// `(cluster, simulations of this phase in it)`, largest first.
    pub clusters: Vec<(u32, usize)>,
    /// The first simulation of this phase (in simulation order) that is classified right.
    #[serde(default)]
    pub correct_example: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterContent {
    pub cluster: u32,
    /// The phase the one-to-one matching gives it (`None`: unmatched, all its samples wrong).
    pub matched: Option<String>,
    /// Its majority phase (the many-to-one mapping).
    pub majority: Option<String>,
    /// `(phase, labelled simulations)`, largest first.
    pub phases: Vec<(String, usize)>,
    /// Clustered simulations without a label (only with `cluster_on: all`).
    pub unlabelled: usize,
}

/// Scores the clustering against the labelled simulations (unlabelled ones are counted, not
/// scored): one-to-one and many-to-one accuracy, macro P/R/F1, ARI, NMI, the confusion matrix
/// and the [`Breakdown`].
pub fn score(clusters: &Table, labels: &Table, catalog: Option<&Table>, params: &ScoreParams) -> Result<RecordBatch, StageError> {
    let sims = clusters.string_column("sim")?;
    let assigned: Vec<u32> = clusters
        .u64_column("cluster")?
        .into_iter()
        .enumerate()
        .map(|(row, id)| {
            u32::try_from(id).map_err(|_| TableError::BadValue {
                path: clusters.path.clone(),
                column: "cluster".into(),
                row,
                message: format!("{id}: allowed 0 ..= {}", u32::MAX),
            })
        })
        .collect::<Result<_, _>>()?;
    // Only the clustered simulations' labels: a grouped analysis (`analysis.group_by`) scores
    // one part of the sweep, whose phases are the ones counted and matched.
    let clustered: std::collections::BTreeSet<&String> = sims.iter().collect();
    let phase_of: BTreeMap<String, Option<String>> =
        crate::stage::labels::phase_of_sims(labels)?.into_iter().filter(|(sim, _)| clustered.contains(sim)).collect();
    let slice_of: BTreeMap<String, String> = match catalog {
        Some(catalog) if catalog.has_column("j_bo") => catalog
            .string_column("sim")?
            .into_iter()
            .zip(catalog.f64_column("j_bo")?)
            .map(|(sim, j)| (sim, if j.is_finite() { format!("{j:.2}") } else { "all".into() }))
            .collect(),
        _ => BTreeMap::new(),
    };
    let mut names: Vec<String> = phase_of.values().flatten().cloned().collect();
    names.sort_by_key(|p| phase_order(p));
    names.dedup();
    let (mut truth, mut predicted, mut scored_sims) = (Vec::new(), Vec::new(), Vec::new());
    let mut unlabelled_in: BTreeMap<u32, usize> = BTreeMap::new();
    for (sim, cluster) in sims.iter().zip(&assigned) {
        if let Some(Some(phase)) = phase_of.get(sim) {
            truth.push(names.iter().position(|n| n == phase).expect("phase listed") as u32);
            predicted.push(*cluster);
            scored_sims.push(sim.clone());
        } else {
            *unlabelled_in.entry(*cluster).or_default() += 1;
        }
    }
    let k = {
        let mut ids = assigned.clone();
        ids.sort_unstable();
        ids.dedup();
        ids.len()
    };
    let (mut fields, mut columns) = params.combination.columns(1);
    fields.push(Field::new("cluster_on", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(vec![params.cluster_on.as_str()])));
    for (name, value) in [("k", k), ("n_sims", sims.len()), ("n_scored", truth.len()), ("n_phases", names.len())] {
        fields.push(Field::new(name, DataType::UInt64, false));
        columns.push(Arc::new(UInt64Array::from(vec![value as u64])));
    }
    // Nothing to score (a clustered group without one labelled simulation, under `cluster_on:
    // all`): the metrics are null, "not measured", as the SVM's where it does not apply, so a
    // reader's mean over rows skips them instead of turning NaN.
    let (values, confusion, breakdown): (Vec<Option<f64>>, serde_json::Value, Breakdown) = if truth.is_empty() {
        (vec![None; SCORE_COLUMNS.len()], serde_json::json!({"phases": [], "counts": []}), Breakdown::default())
    } else {
        let s = score_clustering(&truth, &predicted)?;
        // Rows: true phase; columns: the phase each matched cluster stands for ("unmatched"
        // for clusters beyond the number of phases).
        let phases: Vec<String> = s.metrics.labels.iter().map(|&l| names.get(l as usize).cloned().unwrap_or_else(|| "unmatched".into())).collect();
        let confusion = serde_json::json!({"phases": phases, "counts": s.metrics.confusion});
        let breakdown = breakdown(&names, &truth, &predicted, &s, &scored_sims, &slice_of, &unlabelled_in);
        let m = &s.metrics;
        (
            [
                m.accuracy,
                s.majority_vote.accuracy,
                m.precision_macro,
                m.recall_macro,
                m.f1_of_macro_means,
                m.precision_weighted,
                m.recall_weighted,
                m.f1_weighted,
                m.f1_macro,
                s.ari,
                s.nmi,
                s.majority_vote.precision_macro,
            ]
            .map(Some)
            .to_vec(),
            confusion,
            breakdown,
        )
    };
    for (name, value) in SCORE_COLUMNS.iter().zip(values) {
        fields.push(Field::new(*name, DataType::Float64, true));
        columns.push(Arc::new(Float64Array::from(vec![value])));
    }
    fields.push(Field::new("confusion", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(vec![confusion.to_string()])));
    fields.push(Field::new("breakdown", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(vec![serde_json::to_string(&breakdown).expect("breakdowns serialise")])));
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// The [`Breakdown`] of a scored clustering.
fn breakdown(
    names: &[String],
    truth: &[u32],
    clusters: &[u32],
    scores: &crate::score::Scores,
    sims: &[String],
    slice_of: &BTreeMap<String, String>,
    unlabelled_in: &BTreeMap<u32, usize>,
) -> Breakdown {
    let mut per_slice: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
    for (i, sim) in sims.iter().enumerate() {
        let entry = per_slice.entry(slice_of.get(sim).cloned().unwrap_or_else(|| "all".into())).or_default();
        entry.0 += 1;
        entry.1 += usize::from(scores.predicted[i] == truth[i]);
        entry.2 += usize::from(scores.majority_vote.predicted[i] == truth[i]);
    }
    let slices = per_slice
        .into_iter()
        .map(|(j_bo, (n, one, many))| SliceScore { j_bo, n_scored: n, accuracy: one as f64 / n as f64, accuracy_many_to_one: many as f64 / n as f64 })
        .collect();
    let mut table: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for (&t, &c) in truth.iter().zip(clusters) {
        *table.entry((t, c)).or_default() += 1;
    }
    let largest_first = |mut v: Vec<(String, usize)>| {
        v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| phase_order(&a.0).cmp(&phase_order(&b.0))));
        v
    };
    let phases = (0..names.len() as u32)
        .filter(|t| truth.contains(t))
        .map(|t| {
            let n = truth.iter().filter(|&&x| x == t).count();
            let hits = truth.iter().zip(&scores.predicted).filter(|&(&x, &p)| x == t && p == t).count();
            let mut spread: Vec<(u32, usize)> = table.iter().filter(|((tt, _), _)| *tt == t).map(|((_, c), &n)| (*c, n)).collect();
            spread.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            let correct_example = (0..sims.len()).filter(|&i| truth[i] == t && scores.predicted[i] == t).map(|i| sims[i].clone()).min();
            PhaseSpread { phase: names[t as usize].clone(), n, recall: hits as f64 / n as f64, clusters: spread, correct_example }
        })
        .collect();
    let matched: BTreeMap<u32, u32> = scores.matching.iter().copied().collect();
    let mut ids: Vec<u32> = clusters.iter().chain(unlabelled_in.keys()).copied().collect();
    ids.sort_unstable();
    ids.dedup();
    let clusters = ids
        .into_iter()
        .map(|c| {
            let held = largest_first(table.iter().filter(|((_, cc), _)| *cc == c).map(|((t, _), &n)| (names[*t as usize].clone(), n)).collect());
            let majority = held.iter().max_by(|a, b| a.1.cmp(&b.1).then_with(|| phase_order(&b.0).cmp(&phase_order(&a.0)))).map(|(p, _)| p.clone());
            ClusterContent {
                cluster: c,
                matched: matched.get(&c).map(|&t| names[t as usize].clone()),
                majority,
                phases: held,
                unlabelled: unlabelled_in.get(&c).copied().unwrap_or(0),
            }
        })
        .collect();
    let name = |label: u32| names.get(label as usize).cloned().unwrap_or_else(|| "unmatched".into());
    let mut misclassified: Vec<Misclassified> = (0..sims.len())
        .filter(|&i| scores.predicted[i] != truth[i])
        .map(|i| Misclassified { sim: sims[i].clone(), phase: name(truth[i]), predicted: name(scores.predicted[i]) })
        .collect();
    misclassified.sort_by(|a, b| a.sim.cmp(&b.sim));
    Breakdown { slices, phases, clusters, misclassified }
}

/// Runs a `score` task file from the driver.
pub fn run_task(task: &TaskSpec, out: &Path) -> Result<(), StageError> {
    let catalog = task.inputs.iter().find(|i| i.role == "catalog").map(|i| Table::read(&i.path)).transpose()?;
    let batch =
        score(&Table::read(&task.input("clusters")?.path)?, &Table::read(&task.input("labels")?.path)?, catalog.as_ref(), &task.params(StageKind::Score)?)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stage::cluster::{ClusterParams, cluster};
    use crate::table::test_table as table;

    fn strings(values: &[&str]) -> ArrayRef {
        Arc::new(StringArray::from(values.to_vec()))
    }

    /// Six simulations on a line: two tight pairs (a, b labelled i; c, d labelled ii) and two
    /// unlabelled outliers (e, f) far apart from everything.
    fn line() -> (Table, Table) {
        let sims = ["a", "b", "c", "d", "e", "f"];
        let x = [0.0f32, 0.1, 1.0, 1.1, 10.0, 30.0];
        let embedding = table(vec![("sim", strings(&sims)), ("embedding", Arc::new(table::vector_array(1, x.to_vec()).expect("vectors")))]);
        let labels =
            table(vec![("sim", strings(&sims)), ("phase", Arc::new(StringArray::from(vec![Some("i"), Some("i"), Some("ii"), Some("ii"), None, None])))]);
        (embedding, labels)
    }

    #[test]
    fn cluster_on_scored_clusters_only_the_labelled_simulations() {
        let (embedding, labels) = line();
        let (batch, _) = cluster(&embedding, Some(&labels), &ClusterParams { k: None, on: ClusterOn::Scored }).expect("clusters");
        let t = Table { path: "c".into(), batch, metadata: Default::default() };
        assert_eq!(t.string_column("sim").unwrap(), ["a", "b", "c", "d"]);
        let c = t.u64_column("cluster").unwrap();
        // k = 2 phases: the two pairs.
        assert!(c[0] == c[1] && c[2] == c[3] && c[0] != c[2], "{c:?}");
    }

    #[test]
    fn one_labelled_simulation_is_one_cluster_and_scores() {
        // Ward needs two points; a group with one labelled simulation still gets its cluster
        // (and its score row) instead of failing the task.
        let (embedding, _) = line();
        let labels = table(vec![("sim", strings(&["a", "b"])), ("phase", Arc::new(StringArray::from(vec![Some("i"), None])))]);
        let (batch, linkage) = cluster(&embedding, Some(&labels), &ClusterParams { k: None, on: ClusterOn::Scored }).expect("clusters");
        let clusters = Table { path: "c".into(), batch, metadata: Default::default() };
        assert_eq!(clusters.string_column("sim").unwrap(), ["a"]);
        assert_eq!(clusters.u64_column("cluster").unwrap(), [1]);
        assert_eq!(linkage, "[]");
        let scored =
            score(&clusters, &labels, None, &ScoreParams { combination: Combination::images_h0(None), cluster_on: ClusterOn::Scored }).expect("scores");
        let s = Table { path: "s".into(), batch: scored, metadata: Default::default() };
        assert_eq!(s.f64_column("accuracy").unwrap(), [1.0]);
    }

    #[test]
    fn more_clusters_than_simulations_clustered_is_refused_not_cut_smaller() {
        // Four of the six are labelled: k = 5 is possible on all six but not on the scored four,
        // where a silent cut at 4 would be scored as if it were the k asked for.
        let (embedding, labels) = line();
        let error = cluster(&embedding, Some(&labels), &ClusterParams { k: Some(5), on: ClusterOn::Scored }).unwrap_err().to_string();
        assert_eq!(error, "stage `cluster`: k = 5: allowed 1 ..= 4, the simulations clustered (on: scored)");
        let (batch, _) = cluster(&embedding, Some(&labels), &ClusterParams { k: Some(5), on: ClusterOn::All }).expect("clusters");
        let t = Table { path: "c".into(), batch, metadata: Default::default() };
        let mut distinct = t.u64_column("cluster").unwrap();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 5);
    }

    #[test]
    fn a_group_is_cut_and_scored_at_its_own_phases() {
        // The embedding holds one group (a, b: phase i; c, d: phase ii); the labels name a third
        // phase for simulations of another group (g, h: iii), which must neither raise k nor
        // count among the scored phases.
        let sims = ["a", "b", "c", "d"];
        let embedding = table(vec![("sim", strings(&sims)), ("embedding", Arc::new(table::vector_array(1, vec![0.0f32, 0.1, 1.0, 1.1]).expect("vectors")))]);
        let labels = table(vec![("sim", strings(&["a", "b", "c", "d", "g", "h"])), ("phase", strings(&["i", "i", "ii", "ii", "iii", "iii"]))]);
        let (batch, _) = cluster(&embedding, Some(&labels), &ClusterParams { k: None, on: ClusterOn::Scored }).expect("clusters");
        let clusters = Table { path: "c".into(), batch, metadata: Default::default() };
        let c = clusters.u64_column("cluster").unwrap();
        assert!(c[0] == c[1] && c[2] == c[3] && c[0] != c[2], "k = 2, the group's phases: {c:?}");
        let combination = Combination::images_h0(Some("half_width=6"));
        let scored = score(&clusters, &labels, None, &ScoreParams { combination, cluster_on: ClusterOn::Scored }).expect("scores");
        let s = Table { path: "s".into(), batch: scored, metadata: Default::default() };
        assert_eq!((s.u64_column("k").unwrap()[0], s.u64_column("n_phases").unwrap()[0]), (2, 2));
        assert_eq!(s.f64_column("accuracy").unwrap(), [1.0]);
        assert_eq!(s.nullable_string_column("group").unwrap(), [Some("half_width=6".to_string())]);
    }

    #[test]
    fn an_ungrouped_combination_keeps_its_parameters_and_so_its_keys() {
        // Tasks are keyed by their parameters' JSON: the whole-sweep combination must serialise
        // exactly as before `group` existed, so no stored result is recomputed for it.
        let c = Combination { population: "p".into(), family: "f".into(), cell_types: "c".into(), feature: "x".into(), reduction: "r".into(), group: None };
        assert_eq!(serde_json::to_string(&c).unwrap(), r#"{"population":"p","family":"f","cell_types":"c","feature":"x","reduction":"r"}"#);
        let grouped = Combination { group: Some("n_cells=100".into()), ..c };
        assert!(serde_json::to_string(&grouped).unwrap().ends_with(r#","group":"n_cells=100"}"#));
    }

    #[test]
    fn a_clustering_without_labelled_simulations_scores_null_not_nan() {
        // Under `cluster_on: all` a group may hold no labelled simulation: its row says so with
        // nulls, which Polars' mean skips, where NaN would poison every mean over the rows.
        let (embedding, labels) = line();
        let unlabelled = table(vec![("sim", strings(&["a", "b"])), ("phase", Arc::new(StringArray::from(vec![None::<&str>, None])))]);
        let (batch, _) = cluster(&embedding, Some(&unlabelled), &ClusterParams { k: Some(2), on: ClusterOn::All }).expect("clusters");
        let clusters = Table { path: "c".into(), batch, metadata: Default::default() };
        let params = ScoreParams { combination: Combination::images_h0(None), cluster_on: ClusterOn::All };
        let s = Table { path: "s".into(), batch: score(&clusters, &unlabelled, None, &params).expect("scores"), metadata: Default::default() };
        assert_eq!((s.u64_column("n_sims").unwrap()[0], s.u64_column("n_scored").unwrap()[0]), (6, 0));
        for name in SCORE_COLUMNS {
            assert_eq!(s.nullable_f64_column(name).unwrap(), [None], "{name}");
        }
        assert_eq!(s.string_column("confusion").unwrap(), [r#"{"counts":[],"phases":[]}"#]);

        // Gathered beside a group that scored, the results keep the null and print "–" for it.
        let (batch, _) = cluster(&embedding, Some(&labels), &ClusterParams { k: None, on: ClusterOn::All }).expect("clusters");
        let labelled = Table { path: "c".into(), batch, metadata: Default::default() };
        let dir = tempfile::tempdir().unwrap();
        let mut paths = Vec::new();
        for (group, clusters, labels) in [("half_width=6", &clusters, &unlabelled), ("half_width=10", &labelled, &labels)] {
            let params = ScoreParams { combination: Combination::images_h0(Some(group)), cluster_on: ClusterOn::All };
            let path = dir.path().join(format!("{group}.parquet"));
            table::write_parquet(&path, &score(clusters, labels, None, &params).expect("scores"), &Default::default()).unwrap();
            paths.push(path);
        }
        let paths: Vec<&Path> = paths.iter().map(|p| p.as_path()).collect();
        let scopes = ["half_width=6", "half_width=10"]
            .map(|group| crate::stage::results::PaperScope { group: Some(group.into()), points: 64, of: 512, others: 0 })
            .to_vec();
        let gathered = crate::stage::results::results(&paths, &[], &crate::stage::results::ResultsParams { scopes }).expect("results");
        let gathered = Table { path: "r".into(), batch: gathered, metadata: Default::default() };
        assert_eq!(gathered.nullable_f64_column("accuracy").unwrap(), [None, Some(0.5)]);
        let markdown = crate::stage::results::format_results(&gathered).unwrap();
        assert!(markdown.contains("| constant | half_width=6 | images | both | h0 | – (0.99) |"), "{markdown}");
        // Two slices of the paper's grid are not its whole sweep, and the caption says so.
        let caption = "in brackets the paper's value over its whole sweep (Tables S1–S6), not like for like: these rows are half_width=6: 64 of the 512 points of the paper's grid; half_width=10: 64 of the 512 points of the paper's grid.";
        assert!(markdown.contains(caption), "{markdown}");
        assert_eq!(gathered.string_column("paper_scope").unwrap(), ["64 of the 512 points of the paper's grid"; 2]);
        assert!(markdown.contains("| constant | images | both | h0 | N/A | – | 0.50 |"), "{markdown}");
    }

    #[test]
    fn cluster_on_all_lets_unlabelled_outliers_take_clusters() {
        let (embedding, labels) = line();
        let (batch, _) = cluster(&embedding, Some(&labels), &ClusterParams { k: None, on: ClusterOn::All }).expect("clusters");
        let t = Table { path: "c".into(), batch, metadata: Default::default() };
        assert_eq!(t.num_rows(), 6);
        let c = t.u64_column("cluster").unwrap();
        // Cut at 2: the far outlier f alone, everything else together, so both labelled
        // phases share one cluster.
        assert!(c[0] == c[1] && c[1] == c[2] && c[2] == c[3] && c[3] == c[4] && c[5] != c[0], "{c:?}");
        let catalog = table(vec![("sim", strings(&["a", "b", "c", "d", "e", "f"])), ("j_bo", table::f64_array(vec![0.0, 0.0, 0.05, 0.05, 0.0, 0.05]))]);
        let combination = Combination::images_h0(None);
        let scored = score(&t, &labels, Some(&catalog), &ScoreParams { combination, cluster_on: ClusterOn::All }).expect("scores");
        let s = Table { path: "s".into(), batch: scored, metadata: Default::default() };
        assert_eq!(s.string_column("cluster_on").unwrap(), ["all"]);
        assert_eq!((s.u64_column("k").unwrap()[0], s.u64_column("n_sims").unwrap()[0], s.u64_column("n_scored").unwrap()[0]), (2, 6, 4));
        // One-to-one: the shared cluster is matched to one phase (2 of 4 right); many-to-one:
        // its majority (a tie, the lower phase i) is right for a and b only, too.
        assert_eq!(s.f64_column("accuracy").unwrap(), [0.5]);
        assert_eq!(s.f64_column("accuracy_many_to_one").unwrap(), [0.5]);
        let breakdown: Breakdown = serde_json::from_str(&s.string_column("breakdown").unwrap()[0]).unwrap();
        // Slice 0.00 holds a, b (phase i), slice 0.05 holds c, d (phase ii): one of them is all
        // right, the other all wrong, whichever phase the shared cluster was matched to.
        let per_slice: Vec<f64> = breakdown.slices.iter().map(|x| x.accuracy).collect();
        assert!(per_slice == [1.0, 0.0] || per_slice == [0.0, 1.0], "{per_slice:?}");
        assert_eq!(breakdown.slices.iter().map(|x| x.accuracy_many_to_one).collect::<Vec<_>>(), [1.0, 0.0]);
        let shared = breakdown.clusters.iter().find(|x| x.cluster as u64 == c[0]).unwrap();
        assert_eq!(shared.phases, [("i".to_string(), 2), ("ii".to_string(), 2)]);
        assert_eq!(shared.unlabelled, 1);
        assert_eq!(breakdown.clusters.iter().find(|x| x.cluster as u64 == c[5]).unwrap().unlabelled, 1);
        // The wrong half is listed with what it got, the right half gives each phase's example:
        // if the shared cluster stands for i, c and d (phase ii) are wrong and ii has no correct
        // example; f's cluster is unmatched but f is unlabelled, so it is not listed.
        let (wrong, right) = if per_slice == [1.0, 0.0] { (("ii", ["c", "d"]), ("i", "a")) } else { (("i", ["a", "b"]), ("ii", "c")) };
        let listed: Vec<(&str, &str)> = breakdown.misclassified.iter().map(|m| (m.sim.as_str(), m.phase.as_str())).collect();
        assert_eq!(listed, [(wrong.1[0], wrong.0), (wrong.1[1], wrong.0)]);
        assert!(breakdown.misclassified.iter().all(|m| m.predicted == right.0), "{:?}", breakdown.misclassified);
        let example = |phase: &str| breakdown.phases.iter().find(|p| p.phase == phase).unwrap().correct_example.clone();
        assert_eq!(example(right.0).as_deref(), Some(right.1));
        assert_eq!(example(wrong.0), None);
    }
}
