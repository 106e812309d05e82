//! The collection stages that turn a sweep's features into the paper's classification scores:
//! `labels` (ground truth per simulation), `embed` (reduce each feature block, concatenate),
//! `cluster` (Ward, cut at the number of phases) and `score` (Hungarian-matched metrics), and
//! `results` (every combination in one table, the paper's numbers beside ours).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::cluster::{cut_maxclust, ward_linkage};
use crate::embed::{Matrix, Method, Preprocess, embed_blocks, preprocess};
use crate::labels::{self, Conflicts, Population, SimPoint};
use crate::score::score_clustering;
use crate::table::{self, Table};

pub const LABELS_VERSION: u32 = 2;
pub const EMBED_VERSION: u32 = 1;
pub const CLUSTER_VERSION: u32 = 2;
pub const SCORE_VERSION: u32 = 3;
pub const RESULTS_VERSION: u32 = 1;
pub const SVM_VERSION: u32 = 1;

/// Footer keys of the collection artifacts.
pub const META_UNMATCHED: &str = "celltopo.unmatched_labels";
pub const META_DROPPED: &str = "celltopo.dropped_labels";
pub const META_OUTSIDE_CAPTIONS: &str = "celltopo.labels_outside_si_captions";
pub const META_LINKAGE: &str = "celltopo.linkage";
pub const META_INFO: &str = "celltopo.info";

/// The paper's Tables S1–S6, built into the binary (see `reference/extract_paper_tables.py`).
pub const PAPER_TABLES: &str = include_str!("../../reference/paper_tables_clustering.csv");
/// The paper's Tables S7–S8 (SVM accuracy at C = 0.5, 1, 2; its lenient scorer).
pub const PAPER_SVM_TABLES: &str = include_str!("../../reference/paper_tables_svm.csv");

/// Where the ground truth comes from (`labels:` in pipeline.yaml).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LabelsSection {
    /// `paper`: the paper's phase map (built in: the grid points its Results text pins down);
    /// `grid`: a phase for every point of the constant-population grid (built in; the hand
    /// labels of all 512 points, as preserved by a third-party reproduction:
    /// reference/paper_grid_labels.md); `file`: `file` below; `phases`: the objective
    /// annotator's names of each final frame (no hand labels needed); `none`: no scoring.
    pub source: LabelSource,
    /// Which of the paper's maps; default: `proliferating` if the sweep proliferates, else `constant`.
    pub population: Option<Population>,
    /// Points the paper gives two phases: left unlabelled (`drop`) or the first claim (`first`).
    pub conflicts: Conflicts,
    /// A CSV or Parquet file (`sim, phase` or `j_bb, j_oo, j_bo, [proliferation], phase`),
    /// relative to the pipeline file.
    pub file: Option<std::path::PathBuf>,
    /// Pairs of phases whose confusion the SVM's lenient score forgives (Note S1). The paper
    /// does not list them; with none, the lenient score equals the strict one.
    pub adjacent: Vec<(String, String)>,
}

impl Default for LabelsSection {
    fn default() -> Self {
        LabelsSection { source: LabelSource::Paper, population: None, conflicts: Conflicts::Drop, file: None, adjacent: Vec::new() }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LabelSource {
    Paper,
    /// Every point of the constant-population grid (reference/paper_grid_labels.csv).
    Grid,
    File,
    /// The objective annotator's phases (the `phases` stage) as ground truth.
    Phases,
    None,
}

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

/// The experiment grid (`analysis:` in pipeline.yaml): every combination of feature family,
/// cell types, feature and reduction is embedded, clustered and scored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnalysisSection {
    /// images, curves, orderparams.
    pub families: Vec<String>,
    /// `both`: the blocks of every subset (the paper's B+O: all, blue, orange); a cell type name:
    /// that type's block alone.
    pub cell_types: Vec<String>,
    /// Features per family (default all three): images and curves `h0`, `h1`, `h0+h1`;
    /// orderparams `rdf`, `adf`, `rdf+adf`.
    pub features: Option<Vec<String>>,
    /// Reductions, each `{method: none | pca | umap | phate | autoencoder, …its parameters}`
    /// (see the `embed` module for every parameter and its default).
    pub reductions: Vec<Method>,
    /// Applied to every block before its reduction.
    pub preprocess: Preprocess,
    /// Dimensions per block for the reductions (paper: 20).
    pub dims: usize,
    /// Clusters; `null` = the number of distinct phases among labelled simulations (the paper).
    pub clusters: Option<usize>,
    /// Which simulations Ward clusters: `scored` (default), the labelled ones that are scored,
    /// cut at their number of phases; `all`, every simulation, the unlabelled ones included
    /// (they can take clusters away from the labelled phases; measured in docs/results.md).
    /// With `labels.source: phases` every simulation is labelled and the two agree.
    pub cluster_on: ClusterOn,
    /// The supervised check of the paper's Note S1 (Tables S7–S8); `null` to skip it.
    pub svm: Option<SvmSection>,
    /// The feature set of the report's 2-d embeddings (the paper's Figs 4/7): one joint 2-d
    /// embedding per reduction but `none`; `null` to skip them.
    pub scatter: Option<ScatterSection>,
}

/// Which features the report's 2-d embeddings reduce.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScatterSection {
    /// images, curves or orderparams.
    pub family: String,
    /// `both` or one cell type.
    pub cell_types: String,
    /// One of the family's features (e.g. `h0+h1`, `rdf+adf`).
    pub feature: String,
}

impl Default for ScatterSection {
    /// The paper's best-separating features: both types' H0 and H1 persistence images.
    fn default() -> Self {
        ScatterSection { family: "images".into(), cell_types: "both".into(), feature: "h0+h1".into() }
    }
}

/// RBF soft-margin SVM, stratified k-fold cross-validation, strict and lenient accuracy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SvmSection {
    /// Soft-margin penalties (paper: 0.5, 1, 2).
    pub c: Vec<f64>,
    /// Folds (paper: 5).
    pub folds: usize,
    /// Families the SVM runs on (paper: images).
    pub families: Vec<String>,
}

impl Default for SvmSection {
    fn default() -> Self {
        SvmSection { c: vec![0.5, 1.0, 2.0], folds: 5, families: vec!["images".into()] }
    }
}

impl Default for AnalysisSection {
    fn default() -> Self {
        AnalysisSection {
            families: vec!["images".into(), "curves".into(), "orderparams".into()],
            cell_types: vec!["both".into(), "blue".into(), "orange".into()],
            features: None,
            reductions: vec![Method::None],
            preprocess: Preprocess::default(),
            dims: 20,
            clusters: None,
            cluster_on: ClusterOn::Scored,
            svm: Some(SvmSection::default()),
            scatter: Some(ScatterSection::default()),
        }
    }
}

/// The features a family offers, as (name, vector columns).
pub fn family_features(family: &str) -> Option<[(&'static str, &'static [&'static str]); 3]> {
    match family {
        "images" | "curves" => Some([("h0", &["h0"]), ("h1", &["h1"]), ("h0+h1", &["h0", "h1"])]),
        "orderparams" => Some([("rdf", &["rdf"]), ("adf", &["adf"]), ("rdf+adf", &["rdf", "adf"])]),
        _ => None,
    }
}

/// Parameters of the `labels` task (its inputs: the catalog, and the label file by content).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelsParams {
    pub source: LabelSource,
    pub population: Population,
    pub conflicts: Conflicts,
}

/// Writes `sim, phase` (phase null where unlabelled) for every simulation of the catalog.
/// Each simulation of the catalog as a point of the paper's grid (NaN coordinates for K-type
/// sweeps, which are labelled by `sim`).
pub fn sim_points(catalog: &Table) -> Result<Vec<SimPoint>, StageError> {
    let sims = catalog.string_column("sim")?;
    let grid = |name: &str| if catalog.has_column(name) { catalog.f64_column(name) } else { Ok(vec![f64::NAN; sims.len()]) };
    let (j_bb, j_oo, j_bo) = (grid("j_bb")?, grid("j_oo")?, grid("j_bo")?);
    let proliferation: Vec<bool> = match catalog.column("proliferation")?.as_any().downcast_ref::<arrow_array::BooleanArray>() {
        Some(flags) => flags.values().iter().collect(),
        None => return Err(StageError::Input { path: catalog.path.clone(), message: "proliferation is not a boolean column".into() }),
    };
    Ok((0..sims.len()).map(|i| SimPoint { sim: sims[i].clone(), j_bb: j_bb[i], j_oo: j_oo[i], j_bo: j_bo[i], proliferation: proliferation[i] }).collect())
}

/// What the labels stage found besides the labels: rows matching no simulation, paper claims
/// left out, and labels their slice's SI caption does not list.
pub struct LabelNotes {
    pub unmatched: Vec<String>,
    pub dropped: Vec<String>,
    pub outside_captions: Vec<String>,
}

/// The ground truth of every simulation in `catalog`, from `params.source`: the paper's map, a
/// label file, or the annotator's `phases` artifacts.
pub fn labels(catalog: &Table, params: &LabelsParams, label_file: Option<&Path>, phases: &[&Path]) -> Result<(RecordBatch, LabelNotes), StageError> {
    let points = sim_points(catalog)?;
    let sims: Vec<String> = points.iter().map(|p| p.sim.clone()).collect();
    let label_error = |e: labels::LabelError| StageError::Params { stage: "labels".into(), message: e.to_string() };
    let set = match (params.source, label_file) {
        (LabelSource::Paper, _) => labels::paper_claims(Path::new("paper_phase_claims.csv"), labels::PAPER_CLAIMS.as_bytes(), params.population, params.conflicts).map_err(label_error)?,
        (LabelSource::Grid, _) => labels::paper_grid().map_err(label_error)?,
        (LabelSource::File, Some(path)) => labels::read_label_file(path).map_err(label_error)?,
        (LabelSource::File, None) => return Err(StageError::MissingInput { role: "label_file".into() }),
        (LabelSource::Phases, _) => {
            let mut rows = Vec::new();
            for path in phases {
                let table = Table::read(path)?;
                for (sim, phase) in table.string_column("sim")?.into_iter().zip(table.string_column("phase")?) {
                    rows.push((labels::Target::Sim(sim), phase));
                }
            }
            labels::LabelSet { rows, dropped: vec![] }
        }
        (LabelSource::None, _) => labels::LabelSet { rows: vec![], dropped: vec![] },
    };
    let assignment = labels::assign(&set, &points);
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("phase", DataType::Utf8, true)]);
    let batch = RecordBatch::try_new(
        Arc::new(schema),
        vec![Arc::new(StringArray::from(sims)), Arc::new(StringArray::from(assignment.phase.clone()))],
    )?;
    let outside_captions = labels::caption_disagreements(&points, &assignment.phase);
    Ok((batch, LabelNotes { unmatched: assignment.unmatched, dropped: set.dropped, outside_captions }))
}

/// One block of an embedding's input: a subset's vector column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    pub subset: String,
    pub column: String,
}

/// Parameters of an `embed` task; inputs: one feature artifact per simulation (role `features`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmbedParams {
    pub blocks: Vec<Block>,
    /// The reduction; `none` concatenates the raw blocks.
    pub reduction: Method,
    /// Applied to each block before the reduction.
    pub preprocess: Preprocess,
    /// Dimensions per block.
    pub dims: usize,
    pub seed: u64,
    /// Reduce the blocks together (concatenated after preprocessing) to `dims` in all, instead
    /// of each block on its own: the 2-d embeddings of the report's scatter plots. Left out of
    /// the key when false, so the per-block embeddings keep their keys.
    #[serde(default, skip_serializing_if = "is_false")]
    pub joint: bool,
}

fn is_false(value: &bool) -> bool {
    !*value
}

/// The name of a reduction in results tables: the method's tag.
pub fn reduction_name(method: &Method) -> &'static str {
    match method {
        Method::None => "none",
        Method::Pca(_) => "pca",
        Method::Umap(_) => "umap",
        Method::Phate(_) => "phate",
        Method::Autoencoder(_) => "autoencoder",
    }
}

/// Reads each simulation's blocks: one matrix per block, one row per simulation.
fn feature_blocks(inputs: &[&Path], blocks: &[Block]) -> Result<(Vec<String>, Vec<Matrix>), StageError> {
    let mut sims = Vec::with_capacity(inputs.len());
    let mut matrices: Vec<Matrix> = blocks.iter().map(|_| Matrix { rows: 0, cols: 0, data: Vec::new() }).collect();
    for path in inputs {
        let table = Table::read(path)?;
        let subsets = table.string_column("subset")?;
        for (block, matrix) in blocks.iter().zip(matrices.iter_mut()) {
            let rows: Vec<usize> = (0..subsets.len()).filter(|&r| subsets[r] == block.subset).collect();
            let [row] = rows.as_slice() else {
                return Err(StageError::Input { path: path.to_path_buf(), message: format!("expected one row of subset {:?}, found {}", block.subset, rows.len()) });
            };
            let (width, values) = table.vector_column(&block.column)?;
            if matrix.rows > 0 && matrix.cols != width {
                return Err(StageError::Input { path: path.to_path_buf(), message: format!("{} has width {width}, the other simulations' {}", block.column, matrix.cols) });
            }
            matrix.cols = width;
            matrix.rows += 1;
            matrix.data.extend_from_slice(&values[row * width..(row + 1) * width]);
        }
        sims.push(table.string_column("sim")?.first().cloned().unwrap_or_default());
    }
    Ok((sims, matrices))
}

/// Reduces each block on its own (after `preprocess`) and concatenates the results: the
/// paper's "3 × 20 × 2" layout.
pub fn embed(inputs: &[&Path], params: &EmbedParams) -> Result<(RecordBatch, serde_json::Value), StageError> {
    let (sims, blocks) = feature_blocks(inputs, &params.blocks)?;
    embed_matrices(sims, &blocks, params)
}

/// [`embed`] of blocks already in memory (one matrix per block, one row per sample, `sims` its
/// ids): the standalone `embed` binary's entry, for feature tables from anywhere. `params.blocks`
/// only names them in the key.
pub fn embed_matrices(sims: Vec<String>, blocks: &[Matrix], params: &EmbedParams) -> Result<(RecordBatch, serde_json::Value), StageError> {
    let error = |e: crate::embed::EmbedError| StageError::Params { stage: "embed".into(), message: e.to_string() };
    let mut prepared: Vec<Matrix> = blocks.iter().map(|b| preprocess(b, &params.preprocess)).collect::<Result<_, _>>().map_err(error)?;
    if params.joint {
        prepared = vec![concatenate_columns(&prepared)];
    }
    let embedding = embed_blocks(&prepared, &params.reduction, params.dims, params.seed).map_err(error)?;
    let vectors = table::vector_array(embedding.dims, embedding.data)?;
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("embedding", vectors.data_type().clone(), false)]);
    let info = serde_json::json!({"method": reduction_name(&params.reduction), "blocks": embedding.info});
    Ok((RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(sims)), Arc::new(vectors)])?, info))
}

/// The blocks side by side: row r is every block's row r, in block order.
fn concatenate_columns(blocks: &[Matrix]) -> Matrix {
    let rows = blocks.first().map_or(0, |b| b.rows);
    let cols = blocks.iter().map(|b| b.cols).sum();
    let mut data = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        for block in blocks {
            data.extend_from_slice(&block.data[r * block.cols..(r + 1) * block.cols]);
        }
    }
    Matrix { rows, cols, data }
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
    let (width, values) = embedding.vector_column("embedding")?;
    let phase_of: Option<BTreeMap<String, Option<String>>> = labels.map(|l| Ok::<_, StageError>(l.string_column("sim")?.into_iter().zip(phase_column(l)?).collect())).transpose()?;
    let selected: Vec<usize> = match (params.on, &phase_of) {
        (ClusterOn::All, _) => (0..sims.len()).collect(),
        (ClusterOn::Scored, Some(phase_of)) => (0..sims.len()).filter(|&r| matches!(phase_of.get(&sims[r]), Some(Some(_)))).collect(),
        (ClusterOn::Scored, None) => return Err(StageError::Params { stage: "cluster".into(), message: "on: scored needs labels".into() }),
    };
    if selected.is_empty() {
        return Err(StageError::Params { stage: "cluster".into(), message: "on: scored, but no simulation of the embedding is labelled".into() });
    }
    let points: Vec<Vec<f64>> = selected.iter().map(|&r| values[r * width..(r + 1) * width].iter().map(|&v| v as f64).collect()).collect();
    let k = match (params.k, &phase_of) {
        (Some(k), _) => k,
        (None, Some(phase_of)) => {
            let mut distinct: Vec<&String> = phase_of.values().flatten().collect();
            distinct.sort();
            distinct.dedup();
            distinct.len().max(1)
        }
        (None, None) => return Err(StageError::Params { stage: "cluster".into(), message: "no k and no labels to count phases from".into() }),
    };
    let error = |e: crate::cluster::ClusterError| StageError::Params { stage: "cluster".into(), message: e.to_string() };
    let linkage = ward_linkage(&points).map_err(error)?;
    let clusters = cut_maxclust(&linkage, k.min(points.len()).max(1)).map_err(error)?;
    let kept: Vec<String> = selected.iter().map(|&r| sims[r].clone()).collect();
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("cluster", DataType::UInt32, false)]);
    let batch = RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(kept)), Arc::new(UInt32Array::from(clusters))])?;
    Ok((batch, serde_json::to_string(&linkage.merges).expect("linkages serialise")))
}

fn phase_column(labels: &Table) -> Result<Vec<Option<String>>, StageError> {
    Ok(labels.nullable_string_column("phase")?)
}

/// What one row of the experiment grid is.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Combination {
    pub population: String,
    pub family: String,
    pub cell_types: String,
    pub feature: String,
    pub reduction: String,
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
    let assigned = clusters.u64_column("cluster")?;
    let phase_of: BTreeMap<String, Option<String>> = labels.string_column("sim")?.into_iter().zip(phase_column(labels)?).collect();
    let slice_of: BTreeMap<String, String> = match catalog {
        Some(catalog) if catalog.has_column("j_bo") => catalog.string_column("sim")?.into_iter().zip(catalog.f64_column("j_bo")?).map(|(sim, j)| (sim, if j.is_finite() { format!("{j:.2}") } else { "all".into() })).collect(),
        _ => BTreeMap::new(),
    };
    let mut names: Vec<String> = phase_of.values().flatten().cloned().collect();
    names.sort_by_key(|p| roman(p));
    names.dedup();
    let (mut truth, mut predicted, mut scored_sims) = (Vec::new(), Vec::new(), Vec::new());
    let mut unlabelled_in: BTreeMap<u32, usize> = BTreeMap::new();
    for (sim, cluster) in sims.iter().zip(&assigned) {
        if let Some(Some(phase)) = phase_of.get(sim) {
            truth.push(names.iter().position(|n| n == phase).expect("phase listed") as u32);
            predicted.push(*cluster as u32);
            scored_sims.push(sim.clone());
        } else {
            *unlabelled_in.entry(*cluster as u32).or_default() += 1;
        }
    }
    let k = {
        let mut ids = assigned.clone();
        ids.sort_unstable();
        ids.dedup();
        ids.len()
    };
    let c = &params.combination;
    let mut fields = vec![];
    let mut columns: Vec<ArrayRef> = vec![];
    for (name, value) in [("population", &c.population), ("family", &c.family), ("cell_types", &c.cell_types), ("feature", &c.feature), ("reduction", &c.reduction)] {
        fields.push(Field::new(name, DataType::Utf8, false));
        columns.push(Arc::new(StringArray::from(vec![value.as_str()])));
    }
    fields.push(Field::new("cluster_on", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(vec![params.cluster_on.as_str()])));
    for (name, value) in [("k", k), ("n_sims", sims.len()), ("n_scored", truth.len()), ("n_phases", names.len())] {
        fields.push(Field::new(name, DataType::UInt64, false));
        columns.push(Arc::new(UInt64Array::from(vec![value as u64])));
    }
    let (values, confusion, breakdown): (Vec<f64>, serde_json::Value, Breakdown) = if truth.is_empty() {
        (vec![f64::NAN; SCORE_COLUMNS.len()], serde_json::json!({"phases": [], "counts": []}), Breakdown::default())
    } else {
        let s = score_clustering(&truth, &predicted).map_err(|e| StageError::Params { stage: "score".into(), message: e.to_string() })?;
        // Rows: true phase; columns: the phase each matched cluster stands for ("unmatched"
        // for clusters beyond the number of phases).
        let phases: Vec<String> = s.metrics.labels.iter().map(|&l| names.get(l as usize).cloned().unwrap_or_else(|| "unmatched".into())).collect();
        let confusion = serde_json::json!({"phases": phases, "counts": s.metrics.confusion});
        let breakdown = breakdown(&names, &truth, &predicted, &s, &scored_sims, &slice_of, &unlabelled_in);
        let m = &s.metrics;
        (
            vec![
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
            ],
            confusion,
            breakdown,
        )
    };
    for (name, value) in SCORE_COLUMNS.iter().zip(values) {
        fields.push(Field::new(*name, DataType::Float64, false));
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
        v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| roman(&a.0).cmp(&roman(&b.0))));
        v
    };
    let phases = (0..names.len() as u32)
        .filter(|t| truth.contains(t))
        .map(|t| {
            let n = truth.iter().filter(|&&x| x == t).count();
            let hits = truth.iter().zip(&scores.predicted).filter(|&(&x, &p)| x == t && p == t).count();
            let mut spread: Vec<(u32, usize)> = table.iter().filter(|((tt, _), _)| *tt == t).map(|((_, c), &n)| (*c, n)).collect();
            spread.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            PhaseSpread { phase: names[t as usize].clone(), n, recall: hits as f64 / n as f64, clusters: spread }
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
            let majority = held.iter().max_by(|a, b| a.1.cmp(&b.1).then_with(|| roman(&b.0).cmp(&roman(&a.0)))).map(|(p, _)| p.clone());
            ClusterContent { cluster: c, matched: matched.get(&c).map(|&t| names[t as usize].clone()), majority, phases: held, unlabelled: unlabelled_in.get(&c).copied().unwrap_or(0) }
        })
        .collect();
    Breakdown { slices, phases, clusters }
}

/// Parameters of an `svm` task; inputs: the embedding and the labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SvmTaskParams {
    pub combination: Combination,
    pub c: Vec<f64>,
    pub folds: usize,
    pub seed: u64,
    pub adjacent: Vec<(String, String)>,
}

/// Cross-validated SVM accuracy on the labelled simulations, one row per C.
pub fn svm(embedding: &Table, labels: &Table, params: &SvmTaskParams) -> Result<RecordBatch, StageError> {
    let sims = embedding.string_column("sim")?;
    let (width, values) = embedding.vector_column("embedding")?;
    let phase_of: BTreeMap<String, Option<String>> = labels.string_column("sim")?.into_iter().zip(phase_column(labels)?).collect();
    let mut names: Vec<String> = phase_of.values().flatten().cloned().collect();
    names.sort_by_key(|p| roman(p));
    names.dedup();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (row, sim) in sims.iter().enumerate() {
        if let Some(Some(phase)) = phase_of.get(sim) {
            x.push(values[row * width..(row + 1) * width].iter().map(|&v| v as f64).collect::<Vec<f64>>());
            y.push(names.iter().position(|n| n == phase).expect("phase listed") as u32);
        }
    }
    let index = |name: &str| names.iter().position(|n| n == name).map(|i| i as u32);
    let adjacent: Vec<(u32, u32)> = params.adjacent.iter().filter_map(|(a, b)| Some((index(a)?, index(b)?))).collect();
    let c = &params.combination;
    // A sweep with fewer labelled simulations than folds gets leave-one-out instead (recorded
    // in the `folds` column); fewer than two cannot be cross-validated at all (NaN).
    let folds = params.folds.min(x.len());
    let (mut cs, mut strict, mut lenient) = (Vec::new(), Vec::new(), Vec::new());
    for &penalty in &params.c {
        cs.push(penalty);
        if folds < 2 {
            strict.push(f64::NAN);
            lenient.push(f64::NAN);
            continue;
        }
        let svm_params = crate::score::SvmParams { c: penalty, ..Default::default() };
        let result = crate::score::cross_validate_svm(&x, &y, &svm_params, folds, params.seed, &adjacent)
            .map_err(|e| StageError::Params { stage: "svm".into(), message: e.to_string() })?;
        strict.push(result.mean_strict_accuracy);
        lenient.push(result.mean_lenient_accuracy);
    }
    let n = cs.len();
    let text = |v: &str| -> ArrayRef { Arc::new(StringArray::from(vec![v; n])) };
    let schema = Schema::new(vec![
        Field::new("population", DataType::Utf8, false),
        Field::new("family", DataType::Utf8, false),
        Field::new("cell_types", DataType::Utf8, false),
        Field::new("feature", DataType::Utf8, false),
        Field::new("reduction", DataType::Utf8, false),
        Field::new("c", DataType::Float64, false),
        Field::new("n_scored", DataType::UInt64, false),
        Field::new("folds", DataType::UInt64, false),
        Field::new("strict_accuracy", DataType::Float64, false),
        Field::new("lenient_accuracy", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        text(&c.population),
        text(&c.family),
        text(&c.cell_types),
        text(&c.feature),
        text(&c.reduction),
        Arc::new(Float64Array::from(cs)),
        Arc::new(UInt64Array::from(vec![x.len() as u64; n])),
        Arc::new(UInt64Array::from(vec![folds as u64; n])),
        Arc::new(Float64Array::from(strict)),
        Arc::new(Float64Array::from(lenient)),
    ];
    Ok(RecordBatch::try_new(Arc::new(schema), columns)?)
}

/// Orders phase names i, ii, …, xv numerically (other names after them, alphabetically).
/// Sort key of a phase name: the paper's numerals in order, anything else after them.
pub fn roman(name: &str) -> (usize, String) {
    const NUMERALS: [&str; 15] = ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii", "xiii", "xiv", "xv"];
    (NUMERALS.iter().position(|n| *n == name).unwrap_or(NUMERALS.len()), name.to_string())
}

/// The paper's names for our combination fields.
fn paper_key(c: &Combination) -> Option<(String, String, String, String, String)> {
    let table = match (c.population.as_str(), c.family.as_str()) {
        ("constant", "images") => "S1",
        ("constant", "curves") => "S2",
        ("constant", "orderparams") => "S3",
        ("proliferating", "images") => "S4",
        ("proliferating", "curves") => "S5",
        ("proliferating", "orderparams") => "S6",
        _ => return None,
    };
    let cells = match c.cell_types.as_str() {
        "both" => "B+O",
        "blue" => "B",
        "orange" => "O",
        _ => return None,
    };
    Some((table.into(), c.population.clone(), cells.into(), c.feature.to_uppercase(), reduction_display(&c.reduction)))
}

/// A reduction's name as the paper's tables print it: N/A, PCA, UMAP, PHATE, AE.
pub fn reduction_display(reduction: &str) -> String {
    match reduction {
        "none" => "N/A".to_string(),
        "autoencoder" => "AE".to_string(),
        other => other.to_uppercase(),
    }
}

/// Gathers every score row into one table, with the paper's accuracy, precision, recall and F1
/// beside ours where the paper reports that combination; with SVM rows, one strict and one
/// lenient accuracy column per C (`svm_strict_c0.5`, …) and the paper's (lenient) value beside.
pub fn results(scores: &[&Path], svms: &[&Path]) -> Result<RecordBatch, StageError> {
    let paper = Table::parse_csv(Path::new("paper_tables_clustering.csv"), PAPER_TABLES.as_bytes())?;
    let key = |t: &Table, r: usize| -> Result<(String, String, String, String, String), StageError> {
        Ok((
            t.string_column("table")?[r].clone(),
            t.string_column("population")?[r].clone(),
            t.string_column("cell_types")?[r].clone(),
            t.string_column("feature")?[r].clone(),
            t.string_column("reduction")?[r].clone(),
        ))
    };
    let mut paper_rows = BTreeMap::new();
    for r in 0..paper.num_rows() {
        paper_rows.insert(key(&paper, r)?, r);
    }
    let tables: Vec<Table> = scores.iter().map(|p| Table::read(p)).collect::<Result<_, _>>()?;
    let batches: Vec<RecordBatch> = tables.iter().map(|t| t.batch.clone()).collect();
    let Some(first) = batches.first() else {
        return Err(StageError::Params { stage: "results".into(), message: "no score to gather".into() });
    };
    let ours = arrow_select::concat::concat_batches(&first.schema(), &batches)?;
    let ours = Table { path: "scores".into(), batch: ours, metadata: Default::default() };
    let mut combinations = Vec::new();
    for r in 0..ours.num_rows() {
        combinations.push(Combination {
            population: ours.string_column("population")?[r].clone(),
            family: ours.string_column("family")?[r].clone(),
            cell_types: ours.string_column("cell_types")?[r].clone(),
            feature: ours.string_column("feature")?[r].clone(),
            reduction: ours.string_column("reduction")?[r].clone(),
        });
    }
    let mut fields: Vec<Field> = ours.batch.schema().fields().iter().map(|f| f.as_ref().clone()).collect();
    let mut columns = ours.batch.columns().to_vec();
    for name in ["accuracy", "precision", "recall", "f1"] {
        let values = paper.f64_column(name)?;
        let beside: Vec<Option<f64>> = combinations.iter().map(|c| paper_key(c).and_then(|k| paper_rows.get(&k)).map(|&r| values[r])).collect();
        fields.push(Field::new(format!("paper_{name}"), DataType::Float64, true));
        columns.push(Arc::new(Float64Array::from(beside)));
    }
    if !svms.is_empty() {
        let paper_svm = Table::parse_csv(Path::new("paper_tables_svm.csv"), PAPER_SVM_TABLES.as_bytes())?;
        let mut paper_svm_rows = BTreeMap::new();
        for r in 0..paper_svm.num_rows() {
            paper_svm_rows.insert(key(&paper_svm, r)?, r);
        }
        // (combination, C) → (strict, lenient)
        let mut by_combination: BTreeMap<(Combination, String), (f64, f64)> = BTreeMap::new();
        let mut penalties: Vec<String> = Vec::new();
        for path in svms {
            let t = Table::read(path)?;
            let (c, strict, lenient) = (t.f64_column("c")?, t.f64_column("strict_accuracy")?, t.f64_column("lenient_accuracy")?);
            for r in 0..t.num_rows() {
                let combination = Combination {
                    population: t.string_column("population")?[r].clone(),
                    family: t.string_column("family")?[r].clone(),
                    cell_types: t.string_column("cell_types")?[r].clone(),
                    feature: t.string_column("feature")?[r].clone(),
                    reduction: t.string_column("reduction")?[r].clone(),
                };
                let penalty = format!("{:?}", c[r]);
                if !penalties.contains(&penalty) {
                    penalties.push(penalty.clone());
                }
                by_combination.insert((combination, penalty), (strict[r], lenient[r]));
            }
        }
        for penalty in &penalties {
            let lookup = |c: &Combination| by_combination.get(&(c.clone(), penalty.clone())).copied();
            fields.push(Field::new(format!("svm_strict_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(combinations.iter().map(|c| lookup(c).map(|v| v.0)).collect::<Vec<_>>())));
            fields.push(Field::new(format!("svm_lenient_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(combinations.iter().map(|c| lookup(c).map(|v| v.1)).collect::<Vec<_>>())));
            let paper_column = format!("acc_C{penalty}");
            let paper_values = if paper_svm.has_column(&paper_column) { Some(paper_svm.f64_column(&paper_column)?) } else { None };
            let beside: Vec<Option<f64>> = combinations
                .iter()
                .map(|c| {
                    let mut k = paper_key(c)?;
                    k.0 = if c.population == "constant" { "S7".into() } else { "S8".into() };
                    paper_values.as_ref().zip(paper_svm_rows.get(&k)).map(|(v, &r)| v[r])
                })
                .collect();
            fields.push(Field::new(format!("paper_svm_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(beside)));
        }
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// The sentence above the results table: what was clustered, where Ward was cut, what was
/// scored, against which ground truth; and how that differs from the paper's protocol.
fn protocol_sentence(results: &Table) -> Result<String, StageError> {
    let on = results.string_column("cluster_on")?;
    let (k, n_sims, n_scored, n_phases) = (results.u64_column("k")?, results.u64_column("n_sims")?, results.u64_column("n_scored")?, results.u64_column("n_phases")?);
    let mut protocols: Vec<String> = (0..results.num_rows())
        .map(|r| {
            let clustered = if on[r] == "all" { format!("all {} simulations", n_sims[r]) } else { format!("the {} labelled simulations", n_sims[r]) };
            format!("Ward on {clustered} (`analysis.cluster_on: {}`), cut at k = {} ({} phases among the labelled), scored on the {} labelled", on[r], k[r], n_phases[r], n_scored[r])
        })
        .collect();
    protocols.sort();
    protocols.dedup();
    Ok(format!(
        "**Protocol:** {}. The paper's (brackets): Ward on all 1,536 simulations, every one hand-labelled, cut at its 12 phases; its cluster-to-phase matching is not stated.\n",
        protocols.join("; ")
    ))
}

/// One-to-one / many-to-one accuracy per J_BO slice of every both-types image combination (the
/// paper's best family), from the score rows' breakdowns.
fn slice_table(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, breakdowns) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("breakdown")?);
    let mut rows = Vec::new();
    let mut slices: Vec<String> = Vec::new();
    for r in 0..results.num_rows() {
        if family[r] != "images" || cells[r] != "both" {
            continue;
        }
        let breakdown: Breakdown = serde_json::from_str(&breakdowns[r]).map_err(|e| StageError::Input { path: results.path.clone(), message: format!("breakdown of row {r}: {e}") })?;
        for slice in &breakdown.slices {
            if !slices.contains(&slice.j_bo) {
                slices.push(slice.j_bo.clone());
            }
        }
        rows.push((feature[r].clone(), reduction[r].clone(), breakdown));
    }
    if rows.is_empty() || slices.len() < 2 {
        return Ok(String::new());
    }
    slices.sort();
    rows.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
    let mut out = String::from("\nPer J_BO slice, images of both types: one-to-one / many-to-one accuracy of the slice's labelled simulations (scored n).\n\n");
    out.push_str(&format!("| feature | reduction | {} |\n|---|---|{}\n", slices.iter().map(|s| format!("J_BO = {s}")).collect::<Vec<_>>().join(" | "), "---|".repeat(slices.len())));
    for (feature, reduction, breakdown) in &rows {
        let cells: Vec<String> = slices
            .iter()
            .map(|s| match breakdown.slices.iter().find(|x| &x.j_bo == s) {
                Some(x) => format!("{:.2} / {:.2} ({})", x.accuracy, x.accuracy_many_to_one, x.n_scored),
                None => "–".into(),
            })
            .collect();
        out.push_str(&format!("| {feature} | {reduction} | {} |\n", cells.join(" | ")));
    }
    Ok(out)
}

/// Where the paper's headline row (images of both types, H0+H1, no reduction) loses accuracy:
/// per phase, its one-to-one recall and the clusters its simulations went to; per cluster, the
/// phases and unlabelled simulations it holds.
fn phase_table(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, breakdowns) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("breakdown")?);
    let Some(row) = (0..results.num_rows()).find(|&r| family[r] == "images" && cells[r] == "both" && feature[r] == "h0+h1" && reduction[r] == "none") else {
        return Ok(String::new());
    };
    let breakdown: Breakdown = serde_json::from_str(&breakdowns[row]).map_err(|e| StageError::Input { path: results.path.clone(), message: format!("breakdown of row {row}: {e}") })?;
    if breakdown.phases.is_empty() {
        return Ok(String::new());
    }
    let name_of = |cluster: u32| -> String {
        match breakdown.clusters.iter().find(|c| c.cluster == cluster).and_then(|c| c.matched.clone()) {
            Some(phase) => format!("c{cluster}→{phase}"),
            None => format!("c{cluster}→unmatched"),
        }
    };
    let mut out = String::from("\nThe headline row (images, both types, H0+H1, no reduction) per phase: scored simulations, one-to-one recall, and the clusters they went to (cN→phase: the phase the matching gave cluster N).\n\n| phase | n | recall | clusters |\n|---|---:|---:|---|\n");
    for p in &breakdown.phases {
        let spread: Vec<String> = p.clusters.iter().map(|(c, n)| format!("{} {n}", name_of(*c))).collect();
        out.push_str(&format!("| {} | {} | {:.2} | {} |\n", p.phase, p.n, p.recall, spread.join(", ")));
    }
    out.push_str("\n| cluster | matched | majority | labelled simulations by phase | unlabelled |\n|---|---|---|---|---:|\n");
    for c in &breakdown.clusters {
        let held: Vec<String> = c.phases.iter().map(|(p, n)| format!("{p} {n}")).collect();
        out.push_str(&format!("| c{} | {} | {} | {} | {} |\n", c.cluster, c.matched.as_deref().unwrap_or("–"), c.majority.as_deref().unwrap_or("–"), held.join(", "), c.unlabelled));
    }
    Ok(out)
}

/// The results as a Markdown table in the paper's layout (rows: cell types × feature, one
/// accuracy column per reduction, the paper's value in brackets).
pub fn format_results(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (population, family, cells, feature, reduction) = (get("population")?, get("family")?, get("cell_types")?, get("feature")?, get("reduction")?);
    let paper = results.column("paper_accuracy")?.as_any().downcast_ref::<Float64Array>().map(|a| a.iter().collect::<Vec<_>>()).unwrap_or_default();
    let mut reductions: Vec<String> = reduction.clone();
    reductions.sort();
    reductions.dedup();
    let mut out = protocol_sentence(results)?;
    for (column, title) in [
        ("accuracy", "One-to-one accuracy (clusters matched to phases by the Hungarian algorithm; a phase split over two clusters loses one of them)"),
        ("accuracy_many_to_one", "Many-to-one accuracy (each cluster stands for its majority phase: the clustering's purity; splits cost nothing, merges do)"),
    ] {
        let accuracy = results.f64_column(column)?;
        let mut grid: BTreeMap<(String, String, String, String), BTreeMap<String, String>> = BTreeMap::new();
        for r in 0..results.num_rows() {
            let cell = match paper.get(r).copied().flatten() {
                Some(p) => format!("{:.2} ({p:.2})", accuracy[r]),
                None => format!("{:.2}", accuracy[r]),
            };
            grid.entry((population[r].clone(), family[r].clone(), cells[r].clone(), feature[r].clone())).or_default().insert(reduction[r].clone(), cell);
        }
        out.push_str(&format!("\n{title}; in brackets the paper's accuracy for the same combination (Tables S1–S6).\n\n"));
        out.push_str(&format!("| population | family | cell types | feature | {} |\n|---|---|---|---|{}\n", reductions.join(" | "), "---|".repeat(reductions.len())));
        for ((p, f, c, x), row) in &grid {
            let cells: Vec<String> = reductions.iter().map(|r| row.get(r).cloned().unwrap_or_else(|| "–".into())).collect();
            out.push_str(&format!("| {p} | {f} | {c} | {x} | {} |\n", cells.join(" | ")));
        }
    }
    out.push_str(&slice_table(results)?);
    out.push_str(&phase_table(results)?);
    let svm_columns: Vec<String> = results.batch.schema().fields().iter().map(|f| f.name().clone()).filter(|n| n.starts_with("svm_lenient_c")).collect();
    if !svm_columns.is_empty() {
        let penalties: Vec<String> = svm_columns.iter().map(|n| n.trim_start_matches("svm_lenient_c").to_string()).collect();
        out.push_str(&format!(
            "\n| population | family | cell types | feature | reduction | {} |\n|---|---|---|---|---|{}\n",
            penalties.iter().map(|p| format!("SVM C={p}")).collect::<Vec<_>>().join(" | "),
            "---|".repeat(penalties.len())
        ));
        let column = |name: &str| -> Vec<Option<f64>> {
            results.column(name).ok().and_then(|c| c.as_any().downcast_ref::<Float64Array>().map(|a| a.iter().collect())).unwrap_or_default()
        };
        let lenient: Vec<Vec<Option<f64>>> = penalties.iter().map(|p| column(&format!("svm_lenient_c{p}"))).collect();
        let paper: Vec<Vec<Option<f64>>> = penalties.iter().map(|p| column(&format!("paper_svm_c{p}"))).collect();
        for r in 0..results.num_rows() {
            if lenient.iter().all(|l| l.get(r).copied().flatten().is_none()) {
                continue;
            }
            let accuracies: Vec<String> = (0..penalties.len())
                .map(|k| match (lenient[k].get(r).copied().flatten(), paper[k].get(r).copied().flatten()) {
                    (Some(v), Some(p)) => format!("{v:.2} ({p:.2})"),
                    (Some(v), None) => format!("{v:.2}"),
                    _ => "–".into(),
                })
                .collect();
            out.push_str(&format!("| {} | {} | {} | {} | {} | {} |\n", population[r], family[r], cells[r], feature[r], reduction[r], accuracies.join(" | ")));
        }
        out.push_str("\nSVM: stratified k-fold cross-validated accuracy on the labelled simulations, lenient scoring (confusions between `labels.adjacent` phases forgiven; none listed = strict); the paper's Tables S7–S8 in brackets.\n");
    }
    Ok(out)
}

/// Runs an embed, cluster, score or svm task file from the driver.
pub fn run_task(stage: super::StageKind, task: &super::TaskSpec, out: &Path) -> Result<(), StageError> {
    let mut footer = task.footer();
    let batch = match stage {
        super::StageKind::Embed => {
            let inputs: Vec<&Path> = task.inputs.iter().filter(|i| i.role == "features").map(|i| i.path.as_path()).collect();
            let (batch, info) = embed(&inputs, &task.params(stage)?)?;
            footer.insert(META_INFO.into(), info.to_string());
            batch
        }
        super::StageKind::Cluster => {
            let embedding = Table::read(&task.input("embedding")?.path)?;
            let labels = task.inputs.iter().find(|i| i.role == "labels").map(|i| Table::read(&i.path)).transpose()?;
            let (batch, linkage) = cluster(&embedding, labels.as_ref(), &task.params(stage)?)?;
            footer.insert(META_LINKAGE.into(), linkage);
            batch
        }
        super::StageKind::Svm => svm(&Table::read(&task.input("embedding")?.path)?, &Table::read(&task.input("labels")?.path)?, &task.params(stage)?)?,
        _ => {
            let catalog = task.inputs.iter().find(|i| i.role == "catalog").map(|i| Table::read(&i.path)).transpose()?;
            score(&Table::read(&task.input("clusters")?.path)?, &Table::read(&task.input("labels")?.path)?, catalog.as_ref(), &task.params(stage)?)?
        }
    };
    table::write_parquet(out, &batch, &footer)?;
    Ok(())
}

/// What a finished run reports about its ground truth and scores: how many simulations were
/// labelled, which label rows matched nothing, and the results table. `None` when the pipeline
/// has no analysis.
pub fn run_summary(graph: &crate::pipeline::Graph, store: &crate::store::Store) -> Result<Option<String>, StageError> {
    let Some(results) = graph.results else { return Ok(None) };
    let labels_task = graph.tasks.iter().find(|t| t.stage == super::StageKind::Labels).expect("a graph with results has labels");
    let labels = Table::read(&store.artifact_path(&labels_task.key))?;
    let phases = phase_column(&labels)?;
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
    let phases: Vec<std::path::PathBuf> = graph.tasks.iter().filter(|t| t.stage == super::StageKind::Phases).map(|t| store.artifact_path(&t.key)).collect();
    if !phases.is_empty() && graph.pipeline.labels.source != LabelSource::Phases {
        let catalog = Table::read(&store.artifact_path(&graph.catalog().key))?;
        let agreement = super::phases::agreement(&phases.iter().map(std::path::PathBuf::as_path).collect::<Vec<_>>(), &catalog)?;
        out.push_str("\nThe phase annotator (`phases`) against the paper's non-conflicting claims:\n\n");
        out.push_str(&agreement.markdown());
    }
    let steady: Vec<std::path::PathBuf> = graph.tasks.iter().filter(|t| t.stage == super::StageKind::Steady).map(|t| store.artifact_path(&t.key)).collect();
    if !steady.is_empty() {
        let catalog = Table::read(&store.artifact_path(&graph.catalog().key))?;
        let summary = super::steady::summary(&steady.iter().map(std::path::PathBuf::as_path).collect::<Vec<_>>(), &catalog)?;
        out.push_str("\nSteady state (`steady`): every frame's summaries tested for drift over windows of 20 % of the run:\n\n");
        out.push_str(&summary.markdown());
    }
    Ok(Some(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(columns: Vec<(&str, ArrayRef)>) -> Table {
        let fields: Vec<Field> = columns.iter().map(|(name, array)| Field::new(*name, array.data_type().clone(), true)).collect();
        let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns.into_iter().map(|(_, a)| a).collect()).expect("consistent columns");
        Table { path: "test".into(), batch, metadata: Default::default() }
    }

    fn strings(values: &[&str]) -> ArrayRef {
        Arc::new(StringArray::from(values.to_vec()))
    }

    /// Six simulations on a line: two tight pairs (a, b labelled i; c, d labelled ii) and two
    /// unlabelled outliers (e, f) far apart from everything.
    fn line() -> (Table, Table) {
        let sims = ["a", "b", "c", "d", "e", "f"];
        let x = [0.0f32, 0.1, 1.0, 1.1, 10.0, 30.0];
        let embedding = table(vec![("sim", strings(&sims)), ("embedding", Arc::new(table::vector_array(1, x.to_vec()).expect("vectors")))]);
        let labels = table(vec![("sim", strings(&sims)), ("phase", Arc::new(StringArray::from(vec![Some("i"), Some("i"), Some("ii"), Some("ii"), None, None])))]);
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
        let combination = Combination { population: "constant".into(), family: "images".into(), cell_types: "both".into(), feature: "h0".into(), reduction: "none".into() };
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
    }
}
