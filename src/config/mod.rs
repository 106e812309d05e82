//! `pipeline.yaml`: parsing, defaults and validation.
//!
//! The file declares the pipeline seed, the sweep (value lists whose Cartesian product gives the
//! simulations) and each stage's parameters; anything left out takes the paper's value. Unknown
//! keys are errors, and every error names `file:line:column`, the key, the value and the allowed
//! range. Everything is validated before any work starts.

mod messages;
mod sections;
mod source_map;

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_saphyr::Spanned;

pub use sections::{
    AnalysisSection, DiagramsSection, EnrichmentSection, FeaturesSection, LabelsSection, ScatterSection, SectionError, SpatialstatsSection, SvmSection,
    family_features,
};
use source_map::{Node, SourceMap, collect_positions};

use crate::features::FeatureError;
use crate::features::curves::CurveParams;
use crate::features::images::{ImageParams, image_shape};
use crate::features::orderparams::{OrderParams, radial_grid};
use crate::model::{ModelError, ModelParams};
use crate::stage::diagrams::{Subset, default_subset_names, resolve_subsets};
use crate::stage::features::GraphParams;
use crate::stage::labels::LabelSource;

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: cannot read the pipeline file: {source}")]
    Read { path: PathBuf, source: std::io::Error },
    /// Malformed YAML, an unknown key or a value of the wrong type.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax { file: String, line: u64, column: u64, message: String },
    /// A value of the right type outside its allowed range.
    #[error("{file}:{location}: `{key}` = {value}: allowed {allowed}")]
    Invalid { file: String, location: String, key: String, value: String, allowed: String },
}

/// The sweep: value lists whose Cartesian product, times the replicates, gives the simulations.
/// An axis left out takes its single value from the `simulate` section.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Blue–blue adhesion values (two cell types only).
    pub j_bb: Option<Vec<f64>>,
    /// Orange–orange adhesion values (two cell types only).
    pub j_oo: Option<Vec<f64>>,
    /// Blue–orange adhesion values (two cell types only).
    pub j_bo: Option<Vec<f64>>,
    /// Full K×K adhesion matrices, for K ≠ 2 (instead of j_bb/j_oo/j_bo).
    pub adhesion: Option<Vec<Vec<Vec<f64>>>>,
    /// Independent replicates per condition (different seeds).
    #[serde(default = "one")]
    pub replicates: u32,
    pub n_cells: Option<Vec<usize>>,
    pub half_width: Option<Vec<f64>>,
    pub fractions: Option<Vec<Vec<f64>>>,
    /// Proliferation off/on; "on" uses `simulate.proliferation` (or its defaults when null).
    pub proliferation: Option<Vec<bool>>,
    /// Cell-cycle lengths in steps (the authors' proliferation-rate study: 40,000 … 320,000):
    /// each value is a proliferating run with `simulate.proliferation`'s other settings. With
    /// `sweep.proliferation` the values multiply its "on" entry only, so `[false, true]` adds
    /// one run without proliferation, not one per cycle length.
    pub cycle_steps: Option<Vec<u64>>,
}

fn one() -> u32 {
    1
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPipeline {
    /// Name of the pipeline (default: the file's stem); keys the "previous run" state used by
    /// `plan --explain`.
    name: Option<String>,
    seed: u64,
    sweep: Sweep,
    /// Names of the cell types, in type-index order (default blue, orange, green, …).
    cell_types: Option<Vec<String>>,
    #[serde(default)]
    simulate: ModelParams,
    #[serde(default)]
    diagrams: DiagramsSection,
    #[serde(default)]
    features: FeaturesSection,
    #[serde(default)]
    images: ImageParams,
    #[serde(default)]
    curves: CurveParams,
    #[serde(default)]
    orderparams: OrderParams,
    #[serde(default)]
    spatialstats: SpatialstatsSection,
    #[serde(default)]
    enrichment: EnrichmentSection,
    #[serde(default)]
    phases: crate::phases::PhaseParams,
    #[serde(default)]
    steady: crate::steady::SteadyParams,
    #[serde(default)]
    labels: LabelsSection,
    #[serde(default)]
    analysis: AnalysisSection,
}

/// A validated pipeline.
#[derive(Clone, Debug, PartialEq)]
pub struct Pipeline {
    pub name: String,
    pub seed: u64,
    pub sweep: Sweep,
    pub cell_types: Vec<String>,
    /// The `simulate` section with defaults filled in (the base of every sweep point).
    pub simulate: ModelParams,
    /// One entry per simulation, in sweep order.
    pub points: Vec<SweepPoint>,
    pub diagrams: DiagramsSection,
    /// The diagrams' subsets, resolved against `cell_types`.
    pub subsets: Vec<Subset>,
    pub features: FeaturesSection,
    pub images: ImageParams,
    pub curves: CurveParams,
    pub orderparams: OrderParams,
    pub spatialstats: SpatialstatsSection,
    pub enrichment: EnrichmentSection,
    /// The phase annotator's thresholds; the annotator runs on two-type sweeps only.
    pub phases: crate::phases::PhaseParams,
    /// The steady-state test (`steady:`).
    pub steady: crate::steady::SteadyParams,
    pub labels: LabelsSection,
    /// The label file, resolved against the pipeline file's directory.
    pub label_file: Option<PathBuf>,
    pub analysis: AnalysisSection,
}

/// The swept coordinates of one simulation (only the axes the sweep declares).
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// (axis name, value) pairs, e.g. ("j_bb", 0.25); used for labels and the catalog.
    pub coordinates: Vec<(String, Coordinate)>,
    pub replicate: u32,
    /// The fully resolved model parameters of this simulation.
    pub model: ModelParams,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Coordinate {
    Number(f64),
    Integer(u64),
    Flag(bool),
    Numbers(Vec<f64>),
    Matrix(Vec<Vec<f64>>),
}

impl fmt::Display for Coordinate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Coordinate::Number(v) => write!(f, "{v}"),
            Coordinate::Integer(v) => write!(f, "{v}"),
            Coordinate::Flag(v) => write!(f, "{v}"),
            Coordinate::Numbers(v) => write!(f, "{v:?}"),
            Coordinate::Matrix(v) => write!(f, "{v:?}"),
        }
    }
}

/// The sweep axes `analysis.group_by` accepts: the ones that change the population or the box
/// rather than the adhesion (a group per adhesion value would hold too few phases to cluster).
pub const GROUP_AXES: [&str; 5] = ["half_width", "n_cells", "fractions", "cycle_steps", "proliferation"];

impl SweepPoint {
    /// This point's group under `analysis.group_by = axis`, e.g. `half_width=10`
    /// (`cycle_steps=none` for the run without proliferation of a cycle-length sweep).
    pub fn group(&self, axis: &str) -> String {
        match self.coordinates.iter().find(|(name, _)| name == axis) {
            Some((_, value)) => format!("{axis}={value}"),
            None => format!("{axis}=none"),
        }
    }

    /// A stable human label, e.g. `j_bb=0.25,j_oo=0.01,j_bo=0,rep=1`.
    pub fn label(&self) -> String {
        let mut parts: Vec<String> = self.coordinates.iter().map(|(axis, value)| format!("{axis}={value}")).collect();
        parts.push(format!("rep={}", self.replicate));
        parts.join(",")
    }
}

/// A value of the wrong type (`n_cells: -5`, `dt: .nan`) as a located `Invalid` error that names
/// its key, its value and what is allowed, like every range error; `None` for other errors. The
/// key is found by the error's position in the document read as a tree of positions.
fn wrong_scalar(error: &serde_saphyr::Error, text: &str, file: &str) -> Option<ConfigError> {
    let allowed = match error.without_snippet() {
        serde_saphyr::Error::InvalidScalar { ty, .. } => messages::scalar_kind(ty),
        serde_saphyr::Error::NonFiniteFloat { .. } => "a finite number".to_string(),
        // A scalar where a list or a section belongs (`j_bb: 0.1`).
        serde_saphyr::Error::Unexpected { expected: "sequence start", .. } => "a list, e.g. [0.1, 0.25]".to_string(),
        serde_saphyr::Error::Unexpected { expected: "mapping start", .. } => "a section of keys, e.g. {n_cells: 200}".to_string(),
        _ => return None,
    };
    let location = error.location()?;
    let (line, column) = (location.line(), location.column());
    let tree: Spanned<Node> = serde_saphyr::from_str_with_options(text, positions_only()).ok()?;
    let mut positions = HashMap::new();
    collect_positions(&tree, "", &mut positions);
    let key = positions.into_iter().filter(|(key, at)| *at == (line, column) && !key.is_empty()).map(|(key, _)| key).max_by_key(String::len)?;
    Some(ConfigError::Invalid { file: file.into(), location: format!("{line}:{column}"), key, value: messages::scalar_at(text, line, column)?, allowed })
}

/// Parser options for reading the document as a tree of positions: a non-finite value passes as
/// a string, since the typed parse and validation (not the position map) judge values.
fn positions_only() -> serde_saphyr::Options {
    let mut options = serde_saphyr::Options::default();
    options.non_finite_float_policy = serde_saphyr::NonFiniteFloatPolicy::AsString;
    options
}

/// Largest number of simulations one pipeline may declare; a typo such as a 10^4-long list is
/// caught here rather than after hours of work. The task graph is held in memory whole: measured
/// ~54 KB per simulation (`celltopo plan` peak RSS, 400 and 10,000 simulations: 31 and 547 MB),
/// so this cap keeps planning near 5.4 GB and under a minute. (The paper's sweep is 1,536.)
pub const MAX_SIMULATIONS: usize = 100_000;

impl Pipeline {
    /// The parts of the sweep the analysis runs on: `[(None, every point)]`, or with
    /// `analysis.group_by` one `(Some(group), its points)` per value, in sweep order.
    pub fn analysis_groups(&self) -> Vec<(Option<String>, Vec<usize>)> {
        let Some(axis) = &self.analysis.group_by else {
            return vec![(None, (0..self.points.len()).collect())];
        };
        let mut groups: Vec<(Option<String>, Vec<usize>)> = Vec::new();
        for (index, point) in self.points.iter().enumerate() {
            let group = Some(point.group(axis));
            match groups.iter_mut().find(|(g, _)| *g == group) {
                Some((_, members)) => members.push(index),
                None => groups.push((group, vec![index])),
            }
        }
        groups
    }

    pub fn load(path: &Path) -> Result<Pipeline, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read { path: path.to_path_buf(), source })?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("pipeline").to_string();
        let mut pipeline = Pipeline::parse(&text, &path.display().to_string(), &stem)?;
        if let Some(file) = &pipeline.labels.file {
            let resolved = path.parent().unwrap_or(Path::new(".")).join(file);
            if !resolved.is_file() {
                return Err(ConfigError::Invalid {
                    file: path.display().to_string(),
                    location: "(labels.file)".into(),
                    key: "labels.file".into(),
                    value: format!("{:?}", file.display().to_string()),
                    allowed: format!("an existing CSV or Parquet file ({} does not exist)", resolved.display()),
                });
            }
            // Its contents too, so that a missing or mistyped column stops the run before the
            // simulations, not at the labels stage after them.
            if let Err(error) = crate::labels::read_label_file(&resolved) {
                return Err(ConfigError::Invalid {
                    file: path.display().to_string(),
                    location: "(labels.file)".into(),
                    key: "labels.file".into(),
                    value: format!("{:?}", file.display().to_string()),
                    allowed: format!("a label file of columns `sim, phase` or `j_bb, j_oo, j_bo, [proliferation], phase` ({error})"),
                });
            }
            pipeline.label_file = Some(resolved);
        }
        Ok(pipeline)
    }

    /// Parses and validates `text`; `file` is used in messages, `default_name` names the pipeline
    /// when the file does not.
    pub fn parse(text: &str, file: &str, default_name: &str) -> Result<Pipeline, ConfigError> {
        let syntax = |e: serde_saphyr::Error| {
            let (line, column) = e.location().map(|l| (l.line(), l.column())).unwrap_or((0, 0));
            let rendered = e.render_with_formatter(&messages::PipelineMessages).replace("<input>", file);
            let first = rendered.lines().next().unwrap_or_default();
            // serde-saphyr's first line reads "error: line L column C: message"; keep the message.
            let message = first.split_once(&format!("line {line} column {column}: ")).map(|(_, m)| m).unwrap_or(first);
            let snippet: Vec<&str> = rendered.lines().skip(1).collect();
            ConfigError::Syntax { file: file.into(), line, column, message: format!("{message}\n{}", snippet.join("\n")) }
        };
        let raw: RawPipeline = match serde_saphyr::from_str(text) {
            Ok(raw) => raw,
            Err(e) => return Err(wrong_scalar(&e, text, file).unwrap_or_else(|| syntax(e))),
        };
        let tree: Spanned<Node> = serde_saphyr::from_str_with_options(text, positions_only()).map_err(syntax)?;
        let mut positions = HashMap::new();
        collect_positions(&tree, "", &mut positions);
        let map = SourceMap { file: file.into(), positions };
        let name = raw.name.clone().unwrap_or_else(|| default_name.to_string());
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)) || name.starts_with('.') {
            return Err(map.invalid("name", format!("{name:?}"), "a non-empty name of letters, digits, '-', '_' and '.', not starting with '.'"));
        }
        let points = expand(&raw, &map)?;
        // The number of cell types is the simulations' own: `sweep.fractions` or `sweep.adhesion`
        // may set it instead of `simulate.fractions`. It is the same in every point: the sweep is
        // a product of its axes, and each point's adhesion matrix must match its fractions.
        let k = points.first().map_or(raw.simulate.fractions.len(), |p| p.model.fractions.len()).max(1);
        let cell_types = match &raw.cell_types {
            Some(names) => {
                if names.len() != k {
                    return Err(map.invalid("cell_types", format!("{} names", names.len()), format!("{k} names, one per cell type")));
                }
                for (index, type_name) in names.iter().enumerate() {
                    if !valid_identifier(type_name) || type_name == "all" || names[..index].contains(type_name) {
                        return Err(map.invalid(
                            format!("cell_types[{index}]"),
                            format!("{type_name:?}"),
                            "distinct names of letters, digits and '_', other than \"all\"",
                        ));
                    }
                }
                names.clone()
            }
            None => default_type_names(k),
        };
        raw.diagrams.validate().map_err(|e| map.invalid(e.key, e.value, e.allowed))?;
        if let (Some(step), Some(point)) = (raw.diagrams.frame_step, points.first()) {
            // Steps and snapshots are not sweep axes, so every simulation records the same steps.
            let model = &point.model;
            if !model.records_step(step) {
                return Err(map.invalid(
                    "diagrams.frame_step",
                    step,
                    format!(
                        "a recorded step: 0, a multiple of simulate.snapshot_every ({}) up to simulate.steps ({}), or steps itself",
                        model.snapshot_every, model.steps
                    ),
                ));
            }
        }
        let diagrams = &raw.diagrams;
        let subset_names = diagrams.subsets.clone().unwrap_or_else(|| default_subset_names(&cell_types));
        if subset_names.is_empty() {
            return Err(map.invalid("diagrams.subsets", "[]", "at least one subset (\"all\", a type name, or types joined by '+')"));
        }
        let subsets = resolve_subsets(&subset_names, &cell_types).map_err(|e| {
            map.invalid(
                format!("diagrams.subsets[{}]", e.index),
                format!("{:?}: {}", e.name, e.problem),
                "\"all\", a cell type name, or cell type names joined by '+'",
            )
        })?;
        validate_features(&raw, &map)?;
        raw.phases.validate().map_err(|e| match e {
            crate::phases::PhasesError::InvalidParameter { name, value, allowed } => map.invalid(format!("phases.{name}"), value, allowed),
            other => map.invalid("phases", "these thresholds", other.to_string()),
        })?;
        raw.steady.validate().map_err(|e| match e {
            crate::steady::SteadyError::InvalidParameter { name, value, allowed } => map.invalid(format!("steady.{name}"), value, allowed),
            other => map.invalid("steady", "these parameters", other.to_string()),
        })?;
        let mut raw = raw;
        // The paper's phase map is the default ground truth of two-type sweeps only.
        if cell_types.len() != 2 && !map.positions.contains_key("labels.source") {
            raw.labels.source = LabelSource::None;
        }
        // The default cell types of the analysis are the paper's (both, blue, orange) in the
        // names of this sweep: both, and each type alone.
        if !map.positions.contains_key("analysis.cell_types") {
            raw.analysis.cell_types =
                std::iter::once("both".to_string()).chain(subsets.iter().filter(|s| s.types.len() == 1).map(|s| s.name.clone())).collect();
        }
        raw.analysis.validate(&raw.labels, &cell_types, &subsets).map_err(|e| map.invalid(e.key, e.value, e.allowed))?;
        if raw.analysis.families.iter().any(|f| f == "spatialstats") {
            let smallest = points.iter().map(|p| p.model.half_width).fold(f64::INFINITY, f64::min);
            if raw.spatialstats.r_max > smallest {
                return Err(map.invalid(
                    "spatialstats.r_max",
                    raw.spatialstats.r_max,
                    format!("at most the smallest box's half-width, {smallest} (beyond it a disc wraps onto itself)"),
                ));
            }
        }
        if let Some(axis) = &raw.analysis.group_by {
            let swept: Vec<&str> = GROUP_AXES.iter().copied().filter(|a| points.iter().any(|p| p.coordinates.iter().any(|(name, _)| name == a))).collect();
            if !swept.contains(&axis.as_str()) {
                let allowed = if swept.is_empty() {
                    format!("null: this sweep has none of the axes an analysis can be grouped by ({})", GROUP_AXES.join(", "))
                } else {
                    format!("null or an axis of this sweep: {}", swept.join(", "))
                };
                return Err(map.invalid("analysis.group_by", format!("{axis:?}"), allowed));
            }
        }
        let pipeline = Pipeline {
            name,
            seed: raw.seed,
            sweep: raw.sweep,
            cell_types,
            simulate: raw.simulate,
            points,
            diagrams: raw.diagrams,
            subsets,
            features: raw.features,
            images: raw.images,
            curves: raw.curves,
            orderparams: raw.orderparams,
            spatialstats: raw.spatialstats,
            enrichment: raw.enrichment,
            phases: raw.phases,
            steady: raw.steady,
            labels: raw.labels,
            label_file: None,
            analysis: raw.analysis,
        };
        pipeline.check_reductions(&map)?;
        pipeline.check_clusters(&map)?;
        Ok(pipeline)
    }

    /// Refuses `analysis.clusters` above the simulations of the smallest analysis group: Ward
    /// cannot cut there, and the cluster tasks would refuse it only after the simulations.
    /// (Under `cluster_on: scored` the labelled ones may be fewer still; the task names that.)
    fn check_clusters(&self, map: &SourceMap) -> Result<(), ConfigError> {
        let Some(k) = self.analysis.clusters else { return Ok(()) };
        let smallest = self.analysis_groups().iter().map(|(_, members)| members.len()).min().unwrap_or(0);
        if k > smallest {
            let group = if self.analysis.group_by.is_some() { "the smallest analysis group's" } else { "the sweep's" };
            return Err(map.invalid("analysis.clusters", k, format!("2 ..= {smallest}, {group} simulations, or null for the number of phases")));
        }
        Ok(())
    }

    /// Refuses a reduction that `embed` would refuse for the number of simulations it gets (the
    /// smallest analysis group at `analysis.dims`; the whole sweep at 2 for the report's
    /// scatter), so that e.g. `n_neighbors: 50` on 40 simulations stops the run before them.
    fn check_reductions(&self, map: &SourceMap) -> Result<(), ConfigError> {
        let smallest = self.analysis_groups().iter().map(|(_, members)| members.len()).min().unwrap_or(0);
        // Enrichment's types × types matrix is clustered unreduced, so its reductions never run.
        let mut checks = Vec::new();
        if self.analysis.families.iter().any(|f| f != "enrichment") {
            checks.push((smallest, self.analysis.dims, "analysis.dims"));
        }
        if !self.analysis.scatter.is_empty() {
            checks.push((self.points.len(), 2, "analysis.scatter (the report's 2-d embeddings)"));
        }
        for (index, method) in self.analysis.reductions.iter().enumerate() {
            for &(rows, dims, dims_key) in &checks {
                if let Err(crate::embed::EmbedError::InvalidParam { field, value, allowed }) = method.check_rows(rows, dims) {
                    let key = if field == "dims" { dims_key.to_string() } else { format!("analysis.reductions[{index}].{field}") };
                    return Err(map.invalid(key, value, format!("{allowed}, for {} on {rows} simulations", method.name())));
                }
            }
        }
        Ok(())
    }
}

/// Points a feature module's parameter error at `section.field`.
fn feature_error(map: &SourceMap, section: &str, error: FeatureError) -> ConfigError {
    match error {
        FeatureError::InvalidParameter { field, value, allowed } => map.invalid(format!("{section}.{field}"), value, allowed),
        other => map.invalid(section, "these parameters", other.to_string()),
    }
}

fn validate_features(raw: &RawPipeline, map: &SourceMap) -> Result<(), ConfigError> {
    raw.features.validate(raw.diagrams.max_dim).map_err(|e| map.invalid(e.key, e.value, e.allowed))?;
    image_shape(1, &raw.images).map_err(|e| feature_error(map, "images", e))?;
    raw.curves.validate().map_err(|e| feature_error(map, "curves", e))?;
    if raw.orderparams.periodic.is_some() {
        return Err(map.invalid("orderparams.periodic", "a half-width", "unset: `features.periodic: true` uses each simulation's own box"));
    }
    radial_grid(&raw.orderparams).map_err(|e| feature_error(map, "orderparams", e))?;
    let stats = &raw.spatialstats;
    if !(stats.r_max.is_finite() && stats.r_max > 0.0) {
        return Err(map.invalid("spatialstats.r_max", stats.r_max, "a finite radius > 0"));
    }
    if !(1..=SpatialstatsSection::MAX_RADII).contains(&stats.n_r) {
        return Err(map.invalid("spatialstats.n_r", stats.n_r, format!("1 ..= {}", SpatialstatsSection::MAX_RADII)));
    }
    match raw.enrichment.graph {
        GraphParams::Radius { radius } if !(radius.is_finite() && radius > 0.0) => {
            return Err(map.invalid("enrichment.graph.radius.radius", radius, "a finite radius > 0"));
        }
        GraphParams::Nearest { k: 0 } => return Err(map.invalid("enrichment.graph.nearest.k", 0, ">= 1")),
        _ => {}
    }
    if raw.enrichment.permutations == 0 {
        return Err(map.invalid("enrichment.permutations", 0, ">= 1"));
    }
    Ok(())
}

fn valid_identifier(text: &str) -> bool {
    !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// blue, orange, green, then type3, type4, …
pub fn default_type_names(k: usize) -> Vec<String> {
    (0..k).map(|t| ["blue", "orange", "green"].get(t).map_or_else(|| format!("type{t}"), |s| s.to_string())).collect()
}

fn check_list<T>(map: &SourceMap, key: &str, list: &Option<Vec<T>>) -> Result<(), ConfigError> {
    match list {
        Some(values) if values.is_empty() => Err(map.invalid(key, "[]", "a non-empty list (leave the key out to use the simulate value)")),
        _ => Ok(()),
    }
}

fn check_adhesion_values(map: &SourceMap, key: &str, values: &[f64]) -> Result<(), ConfigError> {
    for (index, &value) in values.iter().enumerate() {
        if !value.is_finite() || value < 0.0 {
            return Err(map.invalid(format!("{key}[{index}]"), value, "a finite adhesion strength >= 0"));
        }
    }
    Ok(())
}

/// Expands the sweep into simulations, validating each against the model's rules.
fn expand(raw: &RawPipeline, map: &SourceMap) -> Result<Vec<SweepPoint>, ConfigError> {
    let sweep = &raw.sweep;
    for (key, list) in [("sweep.j_bb", &sweep.j_bb), ("sweep.j_oo", &sweep.j_oo), ("sweep.j_bo", &sweep.j_bo), ("sweep.half_width", &sweep.half_width)] {
        check_list(map, key, list)?;
    }
    check_list(map, "sweep.adhesion", &sweep.adhesion)?;
    check_list(map, "sweep.n_cells", &sweep.n_cells)?;
    check_list(map, "sweep.fractions", &sweep.fractions)?;
    check_list(map, "sweep.proliferation", &sweep.proliferation)?;
    check_list(map, "sweep.cycle_steps", &sweep.cycle_steps)?;
    if sweep.proliferation.as_ref().is_some_and(|flags| !flags.contains(&true)) && sweep.cycle_steps.is_some() {
        return Err(map.invalid("sweep.cycle_steps", "a list", "unset when sweep.proliferation has no `true` (the cycle lengths are proliferating runs)"));
    }
    if sweep.cycle_steps.is_some() && raw_has_simulate_key(map, "simulate.proliferation.cycle_steps") {
        return Err(map.invalid("simulate.proliferation.cycle_steps", "a value", "unset: sweep.cycle_steps sets it"));
    }
    if sweep.replicates == 0 || sweep.replicates > 10_000 {
        return Err(map.invalid("sweep.replicates", sweep.replicates, "1 ..= 10000"));
    }
    let pairwise = [&sweep.j_bb, &sweep.j_oo, &sweep.j_bo];
    let uses_pairs = pairwise.iter().any(|l| l.is_some());
    if uses_pairs && sweep.adhesion.is_some() {
        return Err(map.invalid("sweep.adhesion", "a list of matrices", "either sweep.adhesion or sweep.j_bb/j_oo/j_bo, not both"));
    }
    if sweep.adhesion.is_some() && raw_has_simulate_key(map, "simulate.adhesion") {
        return Err(map.invalid("simulate.adhesion", "a matrix", "unset: sweep.adhesion sets the whole matrix"));
    }
    for (key, list) in [("sweep.j_bb", &sweep.j_bb), ("sweep.j_oo", &sweep.j_oo), ("sweep.j_bo", &sweep.j_bo)] {
        if let Some(values) = list {
            check_adhesion_values(map, key, values)?;
        }
    }
    for (axis, swept) in [("n_cells", sweep.n_cells.is_some()), ("half_width", sweep.half_width.is_some()), ("fractions", sweep.fractions.is_some())] {
        if swept && raw_has_simulate_key(map, &format!("simulate.{axis}")) {
            return Err(map.invalid(format!("simulate.{axis}"), "a value", format!("unset: sweep.{axis} sets it")));
        }
    }

    // Axes in a fixed nesting order: outermost first, replicates innermost.
    let base = &raw.simulate;
    let proliferation_axis = proliferation_axis(sweep);
    let n_axis: Vec<Option<usize>> = sweep.n_cells.clone().map_or(vec![None], |v| v.into_iter().map(Some).collect());
    let width_axis: Vec<Option<f64>> = sweep.half_width.clone().map_or(vec![None], |v| v.into_iter().map(Some).collect());
    let fraction_axis: Vec<Option<(usize, Vec<f64>)>> = sweep.fractions.clone().map_or(vec![None], |v| v.into_iter().enumerate().map(Some).collect());
    // The size is checked before the adhesion product is built, which would itself be huge.
    let total = [proliferation_axis.len(), n_axis.len(), width_axis.len(), fraction_axis.len(), adhesion_axis_len(sweep), sweep.replicates as usize]
        .into_iter()
        .try_fold(1usize, |acc, n| acc.checked_mul(n))
        .unwrap_or(usize::MAX);
    if total > MAX_SIMULATIONS {
        return Err(map.invalid(
            "sweep",
            format!("{total} simulations"),
            format!(
                "at most {MAX_SIMULATIONS} (the task graph is held in memory, ~54 KB per simulation; split the sweep into several pipelines sharing one store)"
            ),
        ));
    }
    let adhesion_axis = adhesion_axis(sweep);
    let mut points = Vec::with_capacity(total);
    for proliferation in &proliferation_axis {
        for n_cells in &n_axis {
            for half_width in &width_axis {
                for fractions in &fraction_axis {
                    for (adhesion_coordinates, adhesion, adhesion_key) in &adhesion_axis {
                        let mut model = base.clone();
                        let mut coordinates = Vec::new();
                        if let Some(ProliferationPoint { on, cycle_steps }) = proliferation {
                            model.proliferation = on.then(|| base.proliferation.clone().unwrap_or_default());
                            if sweep.proliferation.is_some() {
                                coordinates.push(("proliferation".to_string(), Coordinate::Flag(*on)));
                            }
                            if let (Some(cycle), Some(settings)) = (cycle_steps, model.proliferation.as_mut()) {
                                settings.cycle_steps = *cycle;
                                coordinates.push(("cycle_steps".to_string(), Coordinate::Integer(*cycle)));
                            }
                        }
                        if let Some(n) = n_cells {
                            model.n_cells = *n;
                            coordinates.push(("n_cells".into(), Coordinate::Integer(*n as u64)));
                        }
                        if let Some(width) = half_width {
                            model.half_width = *width;
                            coordinates.push(("half_width".into(), Coordinate::Number(*width)));
                        }
                        if let Some((_, list)) = fractions {
                            model.fractions = list.clone();
                            coordinates.push(("fractions".into(), Coordinate::Numbers(list.clone())));
                        }
                        let k = model.fractions.len();
                        if uses_pairs && k < 2 {
                            return Err(map.invalid("sweep.j_bb", format!("a sweep with {k} cell type"), "at least 2 cell types for j_bb/j_oo/j_bo"));
                        }
                        if uses_pairs && (model.adhesion.len() != k || model.adhesion.iter().any(|row| row.len() != k)) {
                            let given = if raw_has_simulate_key(map, "simulate.adhesion") { "a matrix of another size" } else { "the paper's 2×2 (unset)" };
                            return Err(map.invalid(
                                "simulate.adhesion",
                                given,
                                format!("a {k}×{k} matrix: sweep.j_bb/j_oo/j_bo set the first two types' entries, it gives the other types'"),
                            ));
                        }
                        adhesion.apply(&mut model.adhesion);
                        coordinates.extend(adhesion_coordinates.iter().cloned());
                        model.validate().map_err(|e| model_error(map, e, sweep, fractions.as_ref().map(|f| f.0), adhesion_key))?;
                        for replicate in 0..sweep.replicates {
                            points.push(SweepPoint { coordinates: coordinates.clone(), replicate, model: model.clone() });
                        }
                    }
                }
            }
        }
    }
    Ok(points)
}

/// One value of the proliferation axis: on or off, and the swept cycle length if any.
struct ProliferationPoint {
    on: bool,
    cycle_steps: Option<u64>,
}

/// The proliferation axis from `sweep.proliferation` and `sweep.cycle_steps` (`[None]` when
/// neither is swept): each flag, with every cycle length standing in for the "on" flag.
fn proliferation_axis(sweep: &Sweep) -> Vec<Option<ProliferationPoint>> {
    let flags = sweep.proliferation.clone().unwrap_or_else(|| if sweep.cycle_steps.is_some() { vec![true] } else { Vec::new() });
    if flags.is_empty() {
        return vec![None];
    }
    let cycles: Vec<Option<u64>> = sweep.cycle_steps.clone().map_or(vec![None], |c| c.into_iter().map(Some).collect());
    flags
        .into_iter()
        .flat_map(|on| {
            let cycles = if on { cycles.clone() } else { vec![None] };
            cycles.into_iter().map(move |cycle_steps| Some(ProliferationPoint { on, cycle_steps }))
        })
        .collect()
}

/// The length of [`adhesion_axis`], without building it (saturating).
fn adhesion_axis_len(sweep: &Sweep) -> usize {
    if let Some(matrices) = &sweep.adhesion {
        return matrices.len();
    }
    let len = |list: &Option<Vec<f64>>| list.as_ref().map_or(1, Vec::len);
    len(&sweep.j_bo).saturating_mul(len(&sweep.j_bb)).saturating_mul(len(&sweep.j_oo))
}

/// What one value of the adhesion axis sets in a point's model.
#[derive(Clone, Debug)]
enum AdhesionValue {
    /// Nothing: `simulate.adhesion` as given.
    Base,
    /// A whole K×K matrix (`sweep.adhesion`).
    Matrix(Vec<Vec<f64>>),
    /// The first two types' entries (`sweep.j_bb/j_oo/j_bo`); `None` keeps `simulate.adhesion`'s.
    Pairs { j_bb: Option<f64>, j_oo: Option<f64>, j_bo: Option<f64> },
}

impl AdhesionValue {
    /// Applies the value to `adhesion` (at least 2×2 for `Pairs`, checked by the caller).
    fn apply(&self, adhesion: &mut Vec<Vec<f64>>) {
        match self {
            AdhesionValue::Base => {}
            AdhesionValue::Matrix(m) => adhesion.clone_from(m),
            AdhesionValue::Pairs { j_bb, j_oo, j_bo } => {
                if let Some(v) = j_bb {
                    adhesion[0][0] = *v;
                }
                if let Some(v) = j_oo {
                    adhesion[1][1] = *v;
                }
                if let Some(v) = j_bo {
                    adhesion[0][1] = *v;
                    adhesion[1][0] = *v;
                }
            }
        }
    }
}

/// One value of the adhesion axis: its coordinates, what it sets, and the key an error points at.
type AdhesionPoint = (Vec<(String, Coordinate)>, AdhesionValue, String);

/// The adhesion axis, one [`AdhesionPoint`] per value.
fn adhesion_axis(sweep: &Sweep) -> Vec<AdhesionPoint> {
    if let Some(matrices) = &sweep.adhesion {
        return matrices
            .iter()
            .enumerate()
            .map(|(i, m)| (vec![("adhesion".into(), Coordinate::Matrix(m.clone()))], AdhesionValue::Matrix(m.clone()), format!("sweep.adhesion[{i}]")))
            .collect();
    }
    if sweep.j_bb.is_none() && sweep.j_oo.is_none() && sweep.j_bo.is_none() {
        return vec![(vec![], AdhesionValue::Base, "simulate.adhesion".into())];
    }
    // An unswept pair keeps simulate.adhesion's entry (the paper's default matrix unless set),
    // and so do the entries of any further cell type.
    let values = |list: &Option<Vec<f64>>| list.clone().map_or(vec![None], |v| v.into_iter().map(Some).collect());
    let mut axis = Vec::new();
    for &j_bo in &values(&sweep.j_bo) {
        for &j_bb in &values(&sweep.j_bb) {
            for &j_oo in &values(&sweep.j_oo) {
                let coordinates = [("j_bb", j_bb), ("j_oo", j_oo), ("j_bo", j_bo)]
                    .into_iter()
                    .filter_map(|(axis_name, value)| value.map(|v| (axis_name.to_string(), Coordinate::Number(v))))
                    .collect();
                axis.push((coordinates, AdhesionValue::Pairs { j_bb, j_oo, j_bo }, "sweep".into()));
            }
        }
    }
    axis
}

fn raw_has_simulate_key(map: &SourceMap, key: &str) -> bool {
    map.positions.contains_key(key)
}

/// Points a model validation error at the YAML key that set the value.
fn model_error(map: &SourceMap, error: ModelError, sweep: &Sweep, fraction_index: Option<usize>, adhesion_key: &str) -> ConfigError {
    match error {
        ModelError::Invalid { field, value, allowed } => {
            let root = field.split(['.', '[']).next().unwrap_or(&field);
            let key = match root {
                "n_cells" if sweep.n_cells.is_some() => "sweep.n_cells".to_string(),
                "half_width" if sweep.half_width.is_some() => "sweep.half_width".to_string(),
                "proliferation" if field == "proliferation.cycle_steps" && sweep.cycle_steps.is_some() => "sweep.cycle_steps".to_string(),
                "fractions" if sweep.fractions.is_some() => {
                    format!("sweep.fractions[{}]{}", fraction_index.unwrap_or(0), &field["fractions".len()..])
                }
                "adhesion" if adhesion_key != "simulate.adhesion" => format!("{adhesion_key}{}", &field["adhesion".len()..]),
                _ => format!("simulate.{field}"),
            };
            map.invalid(key, value, allowed)
        }
        other => map.invalid("simulate", "these parameters", other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Pipeline, ConfigError> {
        Pipeline::parse(text, "p.yaml", "p")
    }

    #[test]
    fn the_division_order_is_read_from_the_proliferation_settings() {
        let order = |line: &str| {
            let text = format!("seed: 1\nsweep:\n  j_bb: [0.1]\nsimulate:\n  proliferation:\n    cycle_steps: 80000\n{line}");
            parse(&text).map(|p| p.points[0].model.proliferation.as_ref().unwrap().division_order)
        };
        assert_eq!(order("").unwrap(), crate::model::DivisionOrder::Sequential);
        assert_eq!(order("    division_order: synchronous\n").unwrap(), crate::model::DivisionOrder::Synchronous);
        let message = order("    division_order: sequentail\n").unwrap_err().to_string();
        assert!(message.contains("p.yaml:7") && message.contains("unknown variant `sequentail`, expected one of sequential, synchronous"), "{message}");
    }

    #[test]
    fn cycle_lengths_are_proliferating_runs_and_multiply_only_the_on_flag() {
        let sweep = |axes: &str| parse(&format!("seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\n{axes}")).unwrap();
        // Alone: every run proliferates, one per cycle length (and adhesion value).
        let alone = sweep("  cycle_steps: [40000, 320000]\n");
        let cycles: Vec<Option<u64>> = alone.points.iter().map(|p| p.model.proliferation.as_ref().map(|q| q.cycle_steps)).collect();
        assert_eq!(cycles, [Some(40000), Some(40000), Some(320000), Some(320000)]);
        assert_eq!(alone.points[2].label(), "cycle_steps=320000,j_bb=0,rep=0");
        let defaults = crate::model::Proliferation::default();
        assert!(alone.points.iter().all(|p| p.model.proliferation.as_ref().unwrap().max_neighbours == defaults.max_neighbours));
        // With the on/off flag: one run without proliferation, then one per cycle length.
        let both = sweep("  proliferation: [false, true]\n  cycle_steps: [40000, 320000]\n");
        let cycles: Vec<Option<u64>> = both.points.iter().map(|p| p.model.proliferation.as_ref().map(|q| q.cycle_steps)).collect();
        assert_eq!(cycles, [None, None, Some(40000), Some(40000), Some(320000), Some(320000)]);
        assert_eq!(both.points[0].label(), "proliferation=false,j_bb=0,rep=0");
        assert_eq!(both.points[2].label(), "proliferation=true,cycle_steps=40000,j_bb=0,rep=0");
        let error = parse("seed: 1\nsweep:\n  proliferation: [false]\n  cycle_steps: [40000]\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.cycle_steps`") && error.contains("no `true`"), "{error}");
        let error = parse("seed: 1\nsweep:\n  cycle_steps: [40000, 0]\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.cycle_steps` = 0: allowed >= 1"), "{error}");
        assert!(parse("seed: 1\nsweep:\n  cycle_steps: []\n").unwrap_err().to_string().contains("non-empty"));
        let twice = "seed: 1\nsweep:\n  cycle_steps: [1000]\nsimulate:\n  proliferation:\n    cycle_steps: 5000\n";
        assert!(parse(twice).unwrap_err().to_string().contains("`simulate.proliferation.cycle_steps` = a value: allowed unset: sweep.cycle_steps sets it"));
    }

    #[test]
    fn sweep_expands_in_order_with_defaults() {
        let pipeline = parse("seed: 7\nsweep:\n  j_bb: [0.0, 0.25]\n  j_oo: [0.01]\n  j_bo: [0.0, 0.05]\n  replicates: 2\n").unwrap();
        assert_eq!(pipeline.points.len(), 8);
        assert_eq!(pipeline.points[0].label(), "j_bb=0,j_oo=0.01,j_bo=0,rep=0");
        assert_eq!(pipeline.points[1].label(), "j_bb=0,j_oo=0.01,j_bo=0,rep=1");
        assert_eq!(pipeline.points[2].label(), "j_bb=0.25,j_oo=0.01,j_bo=0,rep=0");
        assert_eq!(pipeline.points[7].model.adhesion, vec![vec![0.25, 0.05], vec![0.05, 0.01]]);
        assert_eq!(pipeline.points[0].model.dt, 0.02);
        assert_eq!(pipeline.cell_types, ["blue", "orange"]);
    }

    #[test]
    fn scatter_features_must_exist_in_their_family() {
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: {family: orderparams, feature: h0}\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:"), "{error}");
        assert!(error.contains("`analysis.scatter[0].feature` = \"h0\": allowed one of rdf, adf, rdf+adf (for orderparams)"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: {cell_types: green}\n").unwrap_err().to_string();
        assert!(error.contains("`analysis.scatter[0].cell_types` = \"green\": allowed both, blue, orange"), "{error}");
        assert!(parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: null\n").unwrap().analysis.scatter.is_empty());
        assert!(parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: []\n").unwrap().analysis.scatter.is_empty());
    }

    #[test]
    fn scatter_takes_one_feature_set_or_a_list_and_defaults_to_the_papers_three() {
        let sets = |text: &str| parse(text).unwrap().analysis.scatter.iter().map(|s| s.label()).collect::<Vec<_>>();
        assert_eq!(sets("seed: 1\nsweep: {}\n"), ["images, both types, h0", "images, both types, h1", "images, both types, h0+h1"]);
        assert_eq!(sets("seed: 1\nsweep: {}\nanalysis:\n  scatter: {family: curves, cell_types: blue, feature: h1}\n"), ["curves, blue, h1"]);
        let list = "seed: 1\nsweep: {}\nanalysis:\n  scatter:\n    - {feature: h0}\n    - {family: orderparams, feature: rdf}\n";
        assert_eq!(sets(list), ["images, both types, h0", "orderparams, both types, rdf"]);
        // Errors inside a list point at the entry; an unknown key keeps the parser's own words.
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  scatter:\n    - {feature: h0}\n    - {feature: rdf}\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:6:") && error.contains("`analysis.scatter[1].feature` = \"rdf\""), "{error}");
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  scatter:\n    - {feature: h0}\n    - {feature: h0}\n").unwrap_err().to_string();
        assert!(error.contains("`analysis.scatter[1]` = images, both types, h0: allowed each feature set once"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: {feature: h0, colour: red}\n").unwrap_err().to_string();
        assert!(error.contains("colour"), "{error}");
        assert!(parse("seed: 1\nsweep: {}\nanalysis:\n  scatter: 3\n").is_err());
    }

    #[test]
    fn an_oversized_sweep_is_refused_before_it_is_expanded() {
        // 2,000³ = 8·10⁹ adhesion points: building that product first would exhaust memory.
        let values = format!("[{}]", (0..2000).map(|i| format!("{}", i as f64 * 1e-4)).collect::<Vec<_>>().join(", "));
        let text = format!("seed: 1\nsweep:\n  j_bb: {values}\n  j_oo: {values}\n  j_bo: {values}\n");
        let error = parse(&text).unwrap_err().to_string();
        assert!(error.contains("`sweep` = 8000000000 simulations: allowed at most 100000"), "{error}");
        // The cap itself: 1,000 × 100 × 1 points fit, twice that does not.
        let list = |n: usize| format!("[{}]", (0..n).map(|i| format!("{}", i as f64 * 1e-4)).collect::<Vec<_>>().join(", "));
        assert_eq!(parse(&format!("seed: 1\nsweep:\n  j_bb: {}\n  j_oo: {}\n  j_bo: [0]\n", list(1000), list(100))).unwrap().points.len(), 100_000);
        let error = parse(&format!("seed: 1\nsweep:\n  j_bb: {}\n  j_oo: {}\n  j_bo: [0, 0.1]\n", list(1000), list(100))).unwrap_err().to_string();
        assert!(error.contains("`sweep` = 200000 simulations: allowed at most 100000 (the task graph is held in memory"), "{error}");
    }

    #[test]
    fn unknown_keys_are_located() {
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.1]\n  jbo: [0.1]\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:3: unknown field `jbo`"), "{error}");
    }

    #[test]
    fn a_stray_key_under_any_reduction_is_refused_none_included() {
        for method in ["none", "pca"] {
            let error =
                parse(&format!("seed: 1\nsweep: {{}}\nanalysis:\n  reductions:\n    - method: {method}\n      whitenn: true\n")).unwrap_err().to_string();
            assert!(error.contains("unknown field `whitenn`"), "{method}: {error}");
        }
    }

    #[test]
    fn malformed_yaml_is_located() {
        let error = parse("seed: 1\nsweep: [j_bb: 0.1\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:"), "{error}");
    }

    #[test]
    fn out_of_range_values_name_key_value_and_range() {
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.1, -0.5]\n").unwrap_err().to_string();
        assert_eq!(error, "p.yaml:3:15: `sweep.j_bb[1]` = -0.5: allowed a finite adhesion strength >= 0");
        let error = parse("seed: 1\nsweep: {replicates: 0}\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.replicates` = 0: allowed 1 ..= 10000"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nsimulate:\n  dt: -0.1\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:7: `simulate.dt` = -0.1: allowed"), "{error}");
        let error = parse("seed: 1\nsweep:\n  n_cells: [10, 0]\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.n_cells` = 0"), "{error}");
        let error = parse("seed: 1\nsweep:\n  fractions: [[0.5, 0.4]]\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.fractions[0]`") && error.contains("sum"), "{error}");
        let error = parse("seed: 1\nsweep:\n  j_bb: []\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.j_bb` = []: allowed a non-empty list"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nsimulate:\n  dt: .nan\n").unwrap_err().to_string();
        assert_eq!(error, "p.yaml:4:7: `simulate.dt` = NaN: allowed finite and > 0");
    }

    #[test]
    fn parser_errors_speak_of_the_pipeline_not_of_the_parser() {
        // A value of the wrong type: key, value and what is allowed, like a range error.
        let error = parse("seed: 1\nsweep: {}\nsimulate:\n  n_cells: -5\n").unwrap_err().to_string();
        assert_eq!(error, "p.yaml:4:12: `simulate.n_cells` = -5: allowed a whole number from 0 to 18446744073709551615");
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.25, wide]\n").unwrap_err().to_string();
        assert_eq!(error, "p.yaml:3:16: `sweep.j_bb[1]` = wide: allowed a number");
        // No parser advice, no debug output.
        let error = parse("seed: 1\nsweep: {}\nseed: 2\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:3:1: `seed` is set twice in the same section; keep one"), "{error}");
        let values = vec!["0.1"; 300_000].join(",");
        let error = parse(&format!("seed: 1\nsweep:\n  j_bb: [{values}]\n")).unwrap_err().to_string();
        assert!(error.contains("larger or more deeply nested than any pipeline needs"), "{error}");
        for advice in ["DuplicateKeyPolicy", "Options", "Nodes {", "budget breached", "configured policy"] {
            assert!(!error.contains(advice), "{error}");
        }
        let error = parse("seed: 1\nsweep: {}\nanalysis:\n  reductions:\n    - method: none\n      dims: 3\n").unwrap_err().to_string();
        assert!(error.contains("unknown field `dims`: this takes no options"), "{error}");
    }

    #[test]
    fn conflicting_axes_are_refused() {
        // sweep.adhesion sets whole matrices; the j axes set entries of simulate.adhesion's
        // (three_types_sweep_the_first_two_types_on_the_papers_grid).
        let error = parse("seed: 1\nsweep:\n  adhesion: [[[0.1, 0], [0, 0.1]]]\nsimulate:\n  adhesion: [[0, 0], [0, 0]]\n").unwrap_err().to_string();
        assert!(error.contains("`simulate.adhesion`") && error.contains("sweep.adhesion sets the whole matrix"), "{error}");
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.1]\nsimulate:\n  fractions: [0.5, 0.3, 0.2]\n  adhesion: null\n").unwrap_err().to_string();
        assert!(error.contains("adhesion"), "{error}");
    }

    #[test]
    fn group_by_takes_a_swept_population_or_box_axis_and_splits_the_points_by_it() {
        let text = "seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\n  half_width: [10, 12]\nanalysis:\n  group_by: half_width\n";
        let pipeline = parse(text).unwrap();
        let groups = pipeline.analysis_groups();
        let named: Vec<(Option<&str>, usize)> = groups.iter().map(|(g, members)| (g.as_deref(), members.len())).collect();
        assert_eq!(named, [(Some("half_width=10"), 2), (Some("half_width=12"), 2)]);
        for (group, members) in &groups {
            let width = if group.as_deref() == Some("half_width=10") { 10.0 } else { 12.0 };
            assert!(members.iter().all(|&p| pipeline.points[p].model.half_width == width), "{group:?}");
        }
        assert_eq!(parse("seed: 1\nsweep:\n  j_bb: [0.0]\n").unwrap().analysis_groups(), [(None, vec![0])]);
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\n  half_width: [10, 12]\nanalysis:\n  group_by: n_cells\n").unwrap_err().to_string();
        assert!(error.contains("`analysis.group_by` = \"n_cells\": allowed null or an axis of this sweep: half_width"), "{error}");
        let error = parse("seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\nanalysis:\n  group_by: j_bb\n").unwrap_err().to_string();
        assert!(error.contains("this sweep has none of the axes an analysis can be grouped by"), "{error}");
    }

    #[test]
    fn diagram_subsets_are_resolved_and_checked() {
        let pipeline = parse("seed: 1\nsweep: {}\n").unwrap();
        assert_eq!(pipeline.subsets.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(), ["all", "blue", "orange"]);
        let error = parse("seed: 1\nsweep: {}\ndiagrams:\n  subsets: [all, purple]\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:18: `diagrams.subsets[1]` = \"purple\": unknown cell type"), "{error}");
        let error = parse("seed: 1\nsweep: {}\ndiagrams:\n  threshold: -1\n").unwrap_err().to_string();
        assert!(error.contains("`diagrams.threshold` = -1"), "{error}");
    }

    #[test]
    fn feature_parameters_are_validated_with_locations() {
        let error = parse("seed: 1\nsweep: {}\nimages:\n  pixel_size: 0.3\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:15: `images.pixel_size` = 0.3"), "{error}");
        let error = parse("seed: 1\nsweep: {}\ncurves:\n  sigma: -1\n  step: 0\n").unwrap_err().to_string();
        assert!(error.contains("`curves.step` = 0"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nfeatures:\n  dims: [0, 2]\n").unwrap_err().to_string();
        assert!(error.contains("`features.dims[1]` = 2"), "{error}");
        // Ripley's L on the torus needs discs that do not wrap onto themselves.
        let error = parse("seed: 1\nsweep:\n  half_width: [20, 15]\nspatialstats:\n  r_max: 16\n").unwrap_err().to_string();
        assert!(error.contains("`spatialstats.r_max` = 16: allowed at most the smallest box's half-width, 15"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nspatialstats:\n  n_r: 0\n").unwrap_err().to_string();
        assert!(error.contains("`spatialstats.n_r` = 0: allowed 1 ..= 1000000"), "{error}");
        // The upper bound: usize::MAX radii would abort on allocation, not give an error.
        let error = parse("seed: 1\nsweep: {}\nspatialstats:\n  n_r: 18446744073709551615\n").unwrap_err().to_string();
        assert!(error.contains("`spatialstats.n_r` = 18446744073709551615: allowed 1 ..= 1000000"), "{error}");
        assert!(parse("seed: 1\nsweep:\n  half_width: [20, 15]\nspatialstats:\n  r_max: 16\nanalysis:\n  families: [images]\n").is_ok(), "unused, not checked");
        let error = parse("seed: 1\nsweep: {}\norderparams:\n  n_r: 1\n").unwrap_err().to_string();
        assert!(error.contains("`orderparams.n_r` = 1"), "{error}");
        let error = parse("seed: 1\nsweep: {}\nimages:\n  kernel_sigma: 1\n").unwrap_err().to_string();
        assert!(error.starts_with("p.yaml:4:3: unknown field `kernel_sigma`"), "{error}");
    }

    #[test]
    fn three_types_sweep_full_matrices() {
        let text = "seed: 1\nsweep:\n  adhesion: [[[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]]\nsimulate:\n  fractions: [0.5, 0.3, 0.2]\n";
        let pipeline = parse(text).unwrap();
        assert_eq!(pipeline.cell_types, ["blue", "orange", "green"]);
        let asymmetric = "seed: 1\nsweep:\n  adhesion: [[[0.1, 0.2, 0], [0, 0.1, 0], [0, 0, 0.1]]]\nsimulate:\n  fractions: [0.5, 0.3, 0.2]\n";
        let error = parse(asymmetric).unwrap_err().to_string();
        assert!(error.contains("`sweep.adhesion[0][1][0]`") && error.contains("symmetric"), "{error}");
    }

    /// Three types on the paper's grid: the j axes set blue and orange's entries, the base
    /// matrix gives green's (the SI's three-type study scored against the blue–orange map).
    const THREE_TYPES: &str = "seed: 1\ncell_types: [blue, orange, green]\nsweep:\n  j_bb: [0.0, 0.25]\n  j_bo: [0.05]\nsimulate:\n  fractions: [0.5, 0.3, 0.2]\n  adhesion: [[0.1, 0.1, 0.03], [0.1, 0.01, 0.04], [0.03, 0.04, 0.09]]\n";

    #[test]
    fn three_types_sweep_the_first_two_types_on_the_papers_grid() {
        let pipeline = parse(THREE_TYPES).unwrap();
        let matrices: Vec<&Vec<Vec<f64>>> = pipeline.points.iter().map(|p| &p.model.adhesion).collect();
        assert_eq!(
            matrices,
            [
                &vec![vec![0.0, 0.05, 0.03], vec![0.05, 0.01, 0.04], vec![0.03, 0.04, 0.09]],
                &vec![vec![0.25, 0.05, 0.03], vec![0.05, 0.01, 0.04], vec![0.03, 0.04, 0.09]]
            ]
        );
        let unset = THREE_TYPES.replace("  adhesion: [[0.1, 0.1, 0.03], [0.1, 0.01, 0.04], [0.03, 0.04, 0.09]]\n", "");
        let error = parse(&unset).unwrap_err().to_string();
        assert!(error.contains("`simulate.adhesion` = the paper's 2×2 (unset): allowed a 3×3 matrix"), "{error}");
        // Two types keep their old meaning: an unswept pair takes the paper's default entry.
        let two = parse("seed: 1\nsweep:\n  j_bb: [0.25]\n").unwrap();
        let default = ModelParams::default().adhesion;
        assert_eq!(two.points[0].model.adhesion, vec![vec![0.25, default[0][1]], vec![default[1][0], default[1][1]]]);
    }

    #[test]
    fn three_types_are_analysed_by_pairs_of_types_and_labelled_by_the_papers_map() {
        let text = format!("{THREE_TYPES}labels:\n  source: paper\nanalysis:\n  cell_types: [blue+orange, orange+green, both, green]\n");
        let pipeline = parse(&text).unwrap();
        assert_eq!(pipeline.labels.source, LabelSource::Paper);
        assert_eq!(pipeline.analysis.cell_types, ["blue+orange", "orange+green", "both", "green"]);
        for (cells, allowed) in [("all", "both, blue, orange, green, blue+orange, blue+green, orange+green"), ("blue+purple", "distinct entries among both")] {
            let error = parse(&format!("{THREE_TYPES}analysis:\n  cell_types: [{cells}]\n")).unwrap_err().to_string();
            assert!(error.contains(&format!("`analysis.cell_types[0]` = \"{cells}\"")) && error.contains(allowed), "{error}");
        }
        // A pair's blocks include each of its types', so those subsets must exist.
        let without_singles = format!("{THREE_TYPES}diagrams:\n  subsets: [all, blue+orange]\nanalysis:\n  cell_types: [blue+orange]\n");
        let error = parse(&without_singles).unwrap_err().to_string();
        assert!(error.contains("`analysis.cell_types[0]` = \"blue+orange\": allowed distinct entries among both"), "{error}");
        // The annotator names the blue–orange pattern of a three-type frame.
        assert_eq!(parse(&format!("{THREE_TYPES}labels:\n  source: phases\n")).unwrap().labels.source, LabelSource::Phases);
        // One type has none of the paper's phases: only labels of the user's own, or none.
        let one =
            "seed: 1\ncell_types: [blue]\nsweep:\n  n_cells: [100]\nsimulate:\n  fractions: [1.0]\n  adhesion: [[0.1]]\nanalysis:\n  cell_types: [both]\n";
        assert_eq!(parse(&format!("{one}labels:\n  source: none\n")).unwrap().labels.source, LabelSource::None);
        for source in ["paper", "grid", "phases"] {
            let error = parse(&format!("{one}labels:\n  source: {source}\n")).unwrap_err().to_string();
            assert!(error.contains(&format!("`labels.source` = {source}: allowed file or none")), "{error}");
        }
    }

    #[test]
    fn the_sweep_may_set_the_number_of_cell_types() {
        // sweep.fractions / sweep.adhesion with three types: the pipeline has three types (its
        // names, subsets and analysis follow), not simulate.fractions' two.
        let text = "seed: 1\ncell_types: [a, b, c]\nsweep:\n  fractions: [[0.2, 0.3, 0.5]]\n  adhesion: [[[0, 0, 0], [0, 0, 0], [0, 0, 0]]]\ndiagrams:\n  subsets: [all, c, a+c]\n";
        let pipeline = parse(text).unwrap();
        assert_eq!(pipeline.cell_types, ["a", "b", "c"]);
        let all = pipeline.subsets.iter().find(|s| s.name == "all").unwrap();
        assert_eq!(all.types, [0, 1, 2]);
        // The default analysis cell types are both and each type, in the sweep's own names.
        assert_eq!(pipeline.analysis.cell_types, ["both", "c"]);
        let named = parse("seed: 1\nsweep: {}\ncell_types: [tumour, immune]\n").unwrap();
        assert_eq!(named.analysis.cell_types, ["both", "tumour", "immune"]);
        assert_eq!(parse("seed: 1\nsweep: {}\n").unwrap().analysis.cell_types, ["both", "blue", "orange"]);
    }

    #[test]
    fn values_a_stage_would_refuse_are_refused_before_any_simulation() {
        for (yaml, expected) in [
            ("curves:\n  sigma: -1\n", "`curves.sigma` = -1: allowed a finite number > 0"),
            ("simulate:\n  steps: 1000\n  snapshot_every: 100\ndiagrams:\n  frame_step: 150\n", "`diagrams.frame_step` = 150: allowed a recorded step"),
            ("analysis:\n  cell_types: []\n", "`analysis.cell_types` = []: allowed a non-empty list"),
            ("analysis:\n  families: []\n", "`analysis.families` = []: allowed a non-empty list"),
            ("analysis:\n  features: []\n", "`analysis.features` = []: allowed a non-empty list"),
            ("analysis:\n  svm:\n    c: []\n", "`analysis.svm.c` = []: allowed a non-empty list"),
            ("labels:\n  adjacent: [[iv, V]]\n", "`labels.adjacent[0]` = \"V\": allowed the paper's phase names"),
            (
                "analysis:\n  families: [orderparams]\n  features: [h0]\n",
                "`analysis.features[0]` = \"h0\": allowed a feature of analysis.families: rdf, adf, rdf+adf (orderparams)",
            ),
        ] {
            let error = parse(&format!("seed: 1\nsweep: {{}}\n{yaml}")).unwrap_err().to_string();
            assert!(error.contains(expected), "{yaml}: {error}");
        }
        // Recorded steps are accepted: a multiple of the snapshot interval, and the last step.
        for step in [0, 300, 1000] {
            assert!(parse(&format!("seed: 1\nsweep: {{}}\nsimulate:\n  steps: 1000\n  snapshot_every: 100\ndiagrams:\n  frame_step: {step}\n")).is_ok());
        }
    }

    #[test]
    fn a_reduction_that_cannot_embed_this_many_simulations_is_refused_at_load() {
        let two = "seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\nanalysis:\n  svm: null\n  scatter: null\n";
        let error = parse(&format!("{two}  reductions: [{{method: umap, n_neighbors: 50}}]\n")).unwrap_err().to_string();
        assert!(error.contains("`analysis.reductions[0].n_neighbors` = 50: allowed 2..=2 (the number of rows), for umap on 2 simulations"), "{error}");
        let error = parse(&format!("{two}  reductions: [{{method: pca}}]\n")).unwrap_err().to_string();
        assert!(error.contains("`analysis.dims` = 20: allowed 1..=2 (min of rows and cols), for pca on 2 simulations"), "{error}");
        assert!(parse(&format!("{two}  dims: 2\n  reductions: [{{method: pca}}]\n")).is_ok());
    }

    #[test]
    fn more_clusters_than_a_group_has_simulations_is_refused_at_load() {
        // Two J_BB values at two populations: four simulations, two per population.
        let sweep = "seed: 1\nsweep:\n  j_bb: [0.0, 0.25]\n  n_cells: [100, 200]\nanalysis:\n  svm: null\n  scatter: null\n  reductions: [{method: none}]\n";
        let error = parse(&format!("{sweep}  clusters: 5\n")).unwrap_err().to_string();
        assert!(error.contains("`analysis.clusters` = 5: allowed 2 ..= 4, the sweep's simulations, or null"), "{error}");
        assert!(parse(&format!("{sweep}  clusters: 4\n")).is_ok());
        let error = parse(&format!("{sweep}  clusters: 3\n  group_by: n_cells\n")).unwrap_err().to_string();
        assert!(error.contains("`analysis.clusters` = 3: allowed 2 ..= 2, the smallest analysis group's simulations"), "{error}");
        assert!(parse(&format!("{sweep}  clusters: 2\n  group_by: n_cells\n")).is_ok());
    }

    #[test]
    fn a_scalar_where_a_list_belongs_names_its_key() {
        let error = parse("seed: 1\nsweep: {j_bb: 0.1}\n").unwrap_err().to_string();
        assert!(error.contains("`sweep.j_bb` = 0.1: allowed a list, e.g. [0.1, 0.25]"), "{error}");
    }

    #[test]
    fn a_label_file_is_read_when_the_pipeline_is_loaded() {
        let dir = tempfile::tempdir().unwrap();
        let pipeline = dir.path().join("p.yaml");
        std::fs::write(&pipeline, "seed: 1\nsweep: {}\nlabels:\n  source: file\n  file: labels.csv\n").unwrap();
        std::fs::write(dir.path().join("labels.csv"), "sim,phase\nabc,iv\n").unwrap();
        assert!(Pipeline::load(&pipeline).is_ok());
        // A misspelt column: refused at load, naming the key, the file and the column.
        std::fs::write(dir.path().join("labels.csv"), "sim,phse\nabc,iv\n").unwrap();
        let error = Pipeline::load(&pipeline).unwrap_err().to_string();
        assert!(error.contains("`labels.file` = \"labels.csv\": allowed a label file of columns") && error.contains("phase"), "{error}");
    }
}
