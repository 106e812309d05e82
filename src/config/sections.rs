//! The sections of `pipeline.yaml` as the user writes them: one type per section (or part of
//! one), each with its defaults. `config` reads them, validates them and resolves them into the
//! stages' task parameters; no stage sees a section.

use serde::{Deserialize, Serialize};

use crate::embed::{Method, Preprocess};
use crate::labels::{Conflicts, Population};
use crate::stage::cluster::ClusterOn;
use crate::stage::labels::LabelSource;

/// The `diagrams:` section of pipeline.yaml.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiagramsSection {
    /// The simulation step to analyse; `null` (default) = the final frame.
    pub frame_step: Option<u64>,
    /// Highest homology dimension: 0 or 1.
    pub max_dim: usize,
    /// Largest edge length of the filtration (the analysis' `max_eps`, paper: 20).
    pub threshold: f64,
    /// Minimum-image (torus) distances in the simulation's periodic box instead of the paper's
    /// Euclidean ones; the torus adds two long-lived H1 classes.
    pub periodic: bool,
    /// Subset names: "all", a type name ("blue"), or types joined by '+' ("blue+green").
    /// Default: all, each type alone, and for K > 2 each pair of types.
    pub subsets: Option<Vec<String>>,
}

impl Default for DiagramsSection {
    fn default() -> Self {
        DiagramsSection { frame_step: None, max_dim: 1, threshold: 20.0, periodic: false, subsets: None }
    }
}

/// The `features:` section of pipeline.yaml: choices shared by the feature stages.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeaturesSection {
    /// Homology dimensions turned into images and curves.
    pub dims: Vec<u8>,
    /// Minimum-image displacements (each simulation's box) for the order parameters; off by
    /// default, as the authors.
    pub periodic: bool,
}

impl Default for FeaturesSection {
    fn default() -> Self {
        FeaturesSection { dims: vec![0, 1], periodic: false }
    }
}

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
