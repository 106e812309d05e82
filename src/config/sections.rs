//! The sections of `pipeline.yaml` as the user writes them: one type per section (or part of
//! one), each with its defaults and, where its values are constrained, a `validate()` that names
//! the key, the value and what is allowed ([`SectionError`]). Sections whose parameters belong
//! to a science module (`simulate`, `images`, `curves`, `orderparams`, `phases`, `steady`) are
//! that module's parameter types, validated there. `config` reads the sections, locates their
//! errors in the file and resolves them into the stages' task parameters; no stage sees a section.

use serde::{Deserialize, Serialize};

use crate::embed::{Method, Preprocess};
use crate::labels::{Conflicts, Population};
use crate::stage::cluster::ClusterOn;
use crate::stage::diagrams::Subset;
use crate::stage::features::GraphParams;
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

/// Ripley's L and the pair correlation function (`spatialstats:` in pipeline.yaml), in each
/// simulation's periodic box: at r_max·k/n_r for k = 1 … n_r.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpatialstatsSection {
    /// The largest radius; at most the box's half-width (beyond it a disc wraps onto itself).
    /// Default 5: past the cell clusters of the authors' box (the largest hold 80 cells, radius
    /// ≈ 4 at the clusters' packing) and 3⅓ interaction ranges.
    pub r_max: f64,
    pub n_r: usize,
}

impl Default for SpatialstatsSection {
    fn default() -> Self {
        SpatialstatsSection { r_max: 5.0, n_r: 20 }
    }
}

impl SpatialstatsSection {
    /// The most radii allowed: each is a column of every row, per subset (the order parameters'
    /// grid has the same bound).
    pub const MAX_RADII: usize = 1_000_000;

    /// The radii, r_max·k/n_r for k = 1 … n_r.
    pub fn radii(&self) -> Vec<f64> {
        (1..=self.n_r).map(|k| self.r_max * k as f64 / self.n_r as f64).collect()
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
    /// images, curves, orderparams, spatialstats, enrichment (not by default).
    pub families: Vec<String>,
    /// `both`: the blocks of every subset (the paper's B+O: all, blue, orange); a cell type name:
    /// that type's block alone. Default: both, and each type alone (the paper's three for two
    /// types, in the sweep's own type names).
    pub cell_types: Vec<String>,
    /// Features per family (default all three): images and curves `h0`, `h1`, `h0+h1`;
    /// orderparams `rdf`, `adf`, `rdf+adf`; spatialstats `l`, `g`, `l+g`; enrichment `zscore`
    /// (of `both` only: other `cell_types` entries have no enrichment and are left out of it;
    /// with reduction `none` only, whatever `reductions` lists: a types × types matrix has
    /// fewer values than `dims`).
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
    /// A sweep axis whose values split the analysis: every combination is embedded, clustered
    /// and scored once per value (`half_width`: accuracy per box size, the paper's domain-size
    /// figure; `fractions`, `n_cells`, `cycle_steps`, `proliferation`), each group cut at its
    /// own number of phases; the results table gains a `group` column and the report a figure
    /// of accuracy against it. `null` (default): one analysis over the whole sweep.
    pub group_by: Option<String>,
    /// The supervised check of the paper's Note S1 (Tables S7–S8); `null` to skip it.
    pub svm: Option<SvmSection>,
    /// The feature sets of the report's 2-d embeddings (the paper's Figs 4/7 and its SI GMM
    /// figures): per set, one joint 2-d embedding per reduction but `none`. One mapping or a
    /// list of them; `null` or `[]` to skip them. Default: both types' persistence images, H0,
    /// H1 and H0+H1, the three feature sets of the paper's GMM figures.
    #[serde(deserialize_with = "one_or_many")]
    pub scatter: Vec<ScatterSection>,
}

/// `analysis.scatter` as written: `null`, one mapping, or a list of mappings. A hand-written
/// visitor rather than an untagged enum, so that an error inside a mapping (an unknown key, a
/// wrong type) keeps its own message instead of "did not match any variant".
fn one_or_many<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vec<ScatterSection>, D::Error> {
    struct OneOrMany;
    impl<'de> serde::de::Visitor<'de> for OneOrMany {
        type Value = Vec<ScatterSection>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("null, a feature set ({family, cell_types, feature}) or a list of them")
        }
        fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
            Ok(Vec::new())
        }
        fn visit_none<E: serde::de::Error>(self) -> Result<Self::Value, E> {
            Ok(Vec::new())
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            Ok(vec![ScatterSection::deserialize(serde::de::value::MapAccessDeserializer::new(map))?])
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
            Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
        }
    }
    deserializer.deserialize_any(OneOrMany)
}

/// Which features the report's 2-d embeddings reduce.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScatterSection {
    /// images, curves, orderparams or spatialstats.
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

impl ScatterSection {
    /// The feature sets of the paper's SI GMM figures: both types' persistence images, H0, H1
    /// and H0+H1.
    pub fn paper_sets() -> Vec<ScatterSection> {
        ["h0", "h1", "h0+h1"].map(|feature| ScatterSection { feature: feature.into(), ..ScatterSection::default() }).into()
    }

    /// How the report names the set, e.g. "images, both types, h0+h1".
    pub fn label(&self) -> String {
        let cells = if self.cell_types == "both" { "both types".to_string() } else { self.cell_types.clone() };
        format!("{}, {cells}, {}", self.family, self.feature)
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
            families: vec!["images".into(), "curves".into(), "orderparams".into(), "spatialstats".into()],
            cell_types: vec!["both".into(), "blue".into(), "orange".into()],
            features: None,
            reductions: vec![Method::None {}],
            preprocess: Preprocess::default(),
            dims: 20,
            clusters: None,
            cluster_on: ClusterOn::Scored,
            group_by: None,
            svm: Some(SvmSection::default()),
            scatter: ScatterSection::paper_sets(),
        }
    }
}

/// Whether `analysis.cell_types` can name `subset`: one type, or several types (not "all",
/// which is `both`) each of which is a subset too — the pair's blocks are its own and each of
/// its types', as `both` is all types' and each type's (the paper's B+O layout).
fn analysable(subset: &Subset, subsets: &[Subset]) -> bool {
    match subset.types.len() {
        1 => true,
        _ => subset.name != "all" && subset.types.iter().all(|t| subsets.iter().any(|s| s.types == [*t])),
    }
}

/// The features a family offers, as (name, vector columns).
pub fn family_features(family: &str) -> Option<&'static [(&'static str, &'static [&'static str])]> {
    match family {
        "images" | "curves" => Some(&[("h0", &["h0"]), ("h1", &["h1"]), ("h0+h1", &["h0", "h1"])]),
        "orderparams" => Some(&[("rdf", &["rdf"]), ("adf", &["adf"]), ("rdf+adf", &["rdf", "adf"])]),
        "spatialstats" => Some(&[("l", &["l"]), ("g", &["g"]), ("l+g", &["l", "g"])]),
        // Enrichment compares types, so it exists for all cells only: `cell_types: both`.
        "enrichment" => Some(&[("zscore", &["zscore"])]),
        _ => None,
    }
}

/// Neighbourhood enrichment (`enrichment:` in pipeline.yaml) in each simulation's box.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnrichmentSection {
    /// Default: every cell within 1.5, the model's interaction range (the cells that exert a
    /// force on each other), on the periodic box; `{nearest: {k: 6}}` is squidpy's default and
    /// `delaunay` the triangulation's edges (both planar: no edge crosses the box's border).
    pub graph: GraphParams,
    pub permutations: usize,
}

impl Default for EnrichmentSection {
    fn default() -> Self {
        EnrichmentSection { graph: GraphParams::Radius { radius: 1.5 }, permutations: 1000 }
    }
}

/// A value of a section outside its allowed range: the key (as written in pipeline.yaml), the
/// value and what is allowed. `config` adds the key's position in the file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{key}` = {value}: allowed {allowed}")]
pub struct SectionError {
    pub key: String,
    pub value: String,
    pub allowed: String,
}

fn invalid(key: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> SectionError {
    SectionError { key: key.into(), value: value.to_string(), allowed: allowed.into() }
}

impl AnalysisSection {
    /// Checks the section against the ground truth it will be scored on and the sweep's cell
    /// types; an error names the key (`analysis.…` or `labels.…`), the value and what is allowed.
    pub fn validate(&self, labels: &LabelsSection, cell_types: &[String], subsets: &[Subset]) -> Result<(), SectionError> {
        match (labels.source, &labels.file) {
            (LabelSource::File, None) => return Err(invalid("labels.file", "null", "a label file when labels.source is file")),
            (LabelSource::Paper | LabelSource::Grid | LabelSource::Phases | LabelSource::None, Some(_)) => {
                return Err(invalid("labels.file", "a file", "unset unless labels.source is file"));
            }
            _ => {}
        }
        // The paper's map is looked up by the first two types' adhesions, and the annotator
        // names the first two types' pattern, so both label any sweep of two or more types (the
        // paper's three-type figure scores against the blue–orange phases).
        if cell_types.len() < 2 {
            let source = match labels.source {
                LabelSource::Paper => Some("paper"),
                LabelSource::Grid => Some("grid"),
                LabelSource::Phases => Some("phases"),
                LabelSource::File | LabelSource::None => None,
            };
            if let Some(source) = source {
                return Err(invalid("labels.source", source, "file or none: the paper's phases need two cell types"));
            }
        }
        // Names of the paper's phases in `adjacent`: a misspelt one would silently leave its
        // pair out of the lenient score. A label file's names are only known when it is read.
        if labels.source != LabelSource::File {
            for (index, (a, b)) in labels.adjacent.iter().enumerate() {
                if let Some(name) = [a, b].into_iter().find(|name| crate::phases::Phase::parse(name).is_none()) {
                    return Err(invalid(format!("labels.adjacent[{index}]"), format!("{name:?}"), "the paper's phase names, i … xv in lower case"));
                }
            }
        }
        let analysis = self;
        // An empty list would silently leave the analysis out; `svm: null` is how to skip the SVM.
        for (key, empty) in [
            ("analysis.families", analysis.families.is_empty()),
            ("analysis.cell_types", analysis.cell_types.is_empty()),
            ("analysis.features", analysis.features.as_ref().is_some_and(Vec::is_empty)),
            ("analysis.svm.c", analysis.svm.as_ref().is_some_and(|svm| svm.c.is_empty())),
            ("analysis.svm.families", analysis.svm.as_ref().is_some_and(|svm| svm.families.is_empty())),
        ] {
            if empty {
                return Err(invalid(key, "[]", "a non-empty list (analysis.svm: null turns the SVM off)"));
            }
        }
        for (index, family) in analysis.families.iter().enumerate() {
            if family_features(family).is_none() || analysis.families[..index].contains(family) {
                return Err(invalid(
                    format!("analysis.families[{index}]"),
                    format!("{family:?}"),
                    "distinct names among images, curves, orderparams, spatialstats, enrichment",
                ));
            }
        }
        let offered = || {
            let mut names = vec!["both".to_string()];
            names.extend(subsets.iter().filter(|s| analysable(s, subsets)).map(|s| s.name.clone()));
            names.join(", ")
        };
        let known = |cells: &str| cells == "both" || subsets.iter().any(|s| s.name == cells && analysable(s, subsets));
        for (index, cells) in analysis.cell_types.iter().enumerate() {
            if !known(cells) || analysis.cell_types[..index].contains(cells) {
                return Err(invalid(format!("analysis.cell_types[{index}]"), format!("{cells:?}"), format!("distinct entries among {}", offered())));
            }
        }
        if let Some(features) = &analysis.features {
            for (index, feature) in features.iter().enumerate() {
                let known = analysis.families.iter().any(|f| family_features(f).is_some_and(|list| list.iter().any(|(name, _)| name == feature)));
                if !known {
                    // Only the features of the families this analysis declares.
                    let offered: Vec<String> = analysis
                        .families
                        .iter()
                        .filter_map(|f| family_features(f).map(|list| format!("{} ({f})", list.iter().map(|(name, _)| *name).collect::<Vec<_>>().join(", "))))
                        .collect();
                    return Err(invalid(
                        format!("analysis.features[{index}]"),
                        format!("{feature:?}"),
                        format!("a feature of analysis.families: {}", offered.join("; ")),
                    ));
                }
            }
        }
        if analysis.reductions.is_empty() {
            return Err(invalid("analysis.reductions", "[]", "at least one reduction"));
        }
        for (index, method) in analysis.reductions.iter().enumerate() {
            let name = method.name();
            if analysis.reductions[..index].iter().any(|m| m.name() == name) {
                return Err(invalid(format!("analysis.reductions[{index}]"), name, "each method once"));
            }
        }
        if analysis.dims == 0 {
            return Err(invalid("analysis.dims", 0, ">= 1"));
        }
        if let Some(svm) = &analysis.svm {
            for (index, &c) in svm.c.iter().enumerate() {
                if !(c.is_finite() && c > 0.0) {
                    return Err(invalid(format!("analysis.svm.c[{index}]"), c, "a finite penalty > 0"));
                }
            }
            if svm.folds < 2 {
                return Err(invalid("analysis.svm.folds", svm.folds, ">= 2"));
            }
            for (index, family) in svm.families.iter().enumerate() {
                if !analysis.families.contains(family) {
                    return Err(invalid(format!("analysis.svm.families[{index}]"), format!("{family:?}"), "one of analysis.families"));
                }
            }
        }
        if let Some(k) = analysis.clusters
            && k < 2
        {
            return Err(invalid("analysis.clusters", k, ">= 2, or null for the number of phases"));
        }
        for (index, scatter) in analysis.scatter.iter().enumerate() {
            let key = |field: &str| format!("analysis.scatter[{index}].{field}");
            let Some(features) = family_features(&scatter.family) else {
                return Err(invalid(key("family"), format!("{:?}", scatter.family), "images, curves, orderparams, spatialstats or enrichment"));
            };
            if !features.iter().any(|(name, _)| *name == scatter.feature) {
                let names: Vec<&str> = features.iter().map(|(name, _)| *name).collect();
                return Err(invalid(key("feature"), format!("{:?}", scatter.feature), format!("one of {} (for {})", names.join(", "), scatter.family)));
            }
            if !known(&scatter.cell_types) {
                return Err(invalid(key("cell_types"), format!("{:?}", scatter.cell_types), offered()));
            }
            if scatter.family == "enrichment" && scatter.cell_types != "both" {
                return Err(invalid(key("cell_types"), format!("{:?}", scatter.cell_types), "both: enrichment is of all cells"));
            }
            if analysis.scatter[..index].contains(scatter) {
                return Err(invalid(format!("analysis.scatter[{index}]"), scatter.label(), "each feature set once"));
            }
        }
        Ok(())
    }
}

impl DiagramsSection {
    pub fn validate(&self) -> Result<(), SectionError> {
        if self.max_dim > 1 {
            return Err(invalid("diagrams.max_dim", self.max_dim, "0 (components) or 1 (components and loops)"));
        }
        if !self.threshold.is_finite() || self.threshold <= 0.0 {
            return Err(invalid("diagrams.threshold", self.threshold, "a finite filtration threshold > 0"));
        }
        Ok(())
    }
}

impl FeaturesSection {
    /// Checks the homology dimensions against the highest one the diagrams compute.
    pub fn validate(&self, max_dim: usize) -> Result<(), SectionError> {
        let dims = &self.dims;
        if dims.is_empty() {
            return Err(invalid("features.dims", "[]", "a non-empty list of homology dimensions (0, 1)"));
        }
        for (index, &dim) in dims.iter().enumerate() {
            if dim as usize > max_dim || dims[..index].contains(&dim) {
                return Err(invalid(format!("features.dims[{index}]"), dim, format!("distinct dimensions from 0 to diagrams.max_dim = {max_dim}")));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_section_names_the_key_the_value_and_what_is_allowed() {
        let twice = FeaturesSection { dims: vec![0, 0], ..FeaturesSection::default() };
        let error = twice.validate(1).unwrap_err();
        assert_eq!((error.key.as_str(), error.value.as_str()), ("features.dims[1]", "0"));
        assert!(FeaturesSection::default().validate(0).unwrap_err().allowed.contains("diagrams.max_dim = 0"));
        let error = DiagramsSection { threshold: f64::NAN, ..DiagramsSection::default() }.validate().unwrap_err();
        assert_eq!(error.to_string(), "`diagrams.threshold` = NaN: allowed a finite filtration threshold > 0");
        let types = ["blue".to_string(), "orange".to_string()];
        let subsets = crate::stage::diagrams::resolve_subsets(&crate::stage::diagrams::default_subset_names(&types), &types).unwrap();
        let no_reduction = AnalysisSection { reductions: vec![], ..AnalysisSection::default() };
        assert_eq!(no_reduction.validate(&LabelsSection::default(), &types, &subsets).unwrap_err().key, "analysis.reductions");
        assert!(AnalysisSection::default().validate(&LabelsSection::default(), &types, &subsets).is_ok());
    }
}
