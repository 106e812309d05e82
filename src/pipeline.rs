//! The task graph of a pipeline, and planning: what is cached, what must run, and why.
//!
//! Keys are Merkle-style: a task's key hashes its stage, version, resolved parameters and the
//! keys of its inputs (themselves content keys all the way down to the pipeline file). Every
//! key is therefore known before anything runs, so planning is O(number of tasks), needs no
//! artifact to be read, and the same paths can be handed to Snakemake or a SLURM array.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::{Value, json};

use crate::canonical::Key;
use crate::config::family_features;
use crate::config::{Pipeline, SweepPoint};
use crate::labels::Population;
use crate::stage::StageKind;
use crate::stage::cluster::ClusterParams;
use crate::stage::diagrams::{DiagramsParams, FrameSelection, Subset};
use crate::stage::embed::{Block, EmbedParams};
use crate::stage::features::{CurvesParams, EnrichmentParams, GraphParams, ImagesParams, OrderparamsParams, SpatialstatsParams, StatsWindow};
use crate::stage::labels::{LabelSource, LabelsParams};
use crate::stage::phases::PhasesParams;
use crate::stage::report::ReportParams;
use crate::stage::results::{PaperScope, ResultsParams};
use crate::stage::score::{Combination, ScoreParams};
use crate::stage::simulate::{SimulateParams, derive_seed};
use crate::stage::steady::SteadyTaskParams;
use crate::stage::svm::SvmTaskParams;
use crate::store::{InputRef, Lookup, Preimage, Store, StoreError};
use crate::topology::RipsMethod;

/// One unit of work.
#[derive(Clone, Debug)]
pub struct Task {
    /// Logical identity, stable across parameter changes, e.g. `simulate[j_bb=0.25,…,rep=0]`;
    /// used to explain what changed since the previous run.
    pub id: String,
    pub stage: StageKind,
    pub params: Value,
    /// (role, index of the upstream task) pairs.
    pub inputs: Vec<(String, usize)>,
    pub preimage: Preimage,
    pub key: Key,
    /// The sweep point a per-simulation task belongs to.
    pub point: Option<usize>,
    /// Files from outside the store (e.g. a label file), as (role, path); they enter the key by
    /// the blake3 of their bytes.
    pub external: Vec<(String, PathBuf)>,
}

/// All tasks of a pipeline in topological order (inputs before their consumers).
#[derive(Clone, Debug)]
pub struct Graph {
    pub pipeline: Pipeline,
    pub tasks: Vec<Task>,
    /// Index of the catalog task.
    pub catalog: usize,
    /// Index of the results task, when the pipeline scores its sweep.
    pub results: Option<usize>,
    /// Index of the report task.
    pub report: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("cannot compute a key: {0}")]
    Key(#[from] crate::canonical::CanonicalError),
    #[error("{path}: {message}")]
    State { path: PathBuf, message: String },
}

impl Graph {
    pub fn build(pipeline: &Pipeline) -> Result<Graph, PipelineError> {
        let mut graph = Graph { pipeline: pipeline.clone(), tasks: Vec::new(), catalog: 0, results: None, report: 0 };
        let mut per_simulation = Vec::with_capacity(pipeline.points.len() * 2);
        let stats_subsets = spatialstats_subsets(pipeline);
        for (index, point) in pipeline.points.iter().enumerate() {
            let label = point.label();
            let params = SimulateParams { seed: derive_seed(pipeline.seed, &point.model, point.replicate), model: point.model.clone() };
            let params = serde_json::to_value(&params).expect("parameters serialise");
            let simulation = graph.push(format!("simulate[{label}]"), StageKind::Simulate, params, vec![], Some(index))?;
            per_simulation.push(("positions".to_string(), simulation));
            let section = &pipeline.diagrams;
            let frames = section.frame_step.map_or(FrameSelection::Final, FrameSelection::Step);
            let params = DiagramsParams {
                frames: frames.clone(),
                max_dim: section.max_dim,
                threshold: section.threshold,
                torus_half_width: section.periodic.then_some(point.model.half_width),
                subsets: pipeline.subsets.clone(),
                method: RipsMethod::Auto,
                tiles: None,
            };
            let params = serde_json::to_value(&params).expect("parameters serialise");
            let diagrams = graph.push(format!("diagrams[{label}]"), StageKind::Diagrams, params, vec![("positions".into(), simulation)], Some(index))?;
            per_simulation.push(("diagrams".to_string(), diagrams));
            let subset_names: Vec<String> = pipeline.subsets.iter().map(|s| s.name.clone()).collect();
            let dims = pipeline.features.dims.clone();
            let images = ImagesParams { dims: dims.clone(), subsets: Some(subset_names.clone()), image: pipeline.images.clone() };
            let images = graph.push(format!("images[{label}]"), StageKind::Images, to_value(&images), vec![("diagrams".into(), diagrams)], Some(index))?;
            per_simulation.push(("images".to_string(), images));
            let curves = CurvesParams { dims, subsets: Some(subset_names), curve: pipeline.curves.clone() };
            let curves = graph.push(format!("curves[{label}]"), StageKind::Curves, to_value(&curves), vec![("diagrams".into(), diagrams)], Some(index))?;
            per_simulation.push(("curves".to_string(), curves));
            let mut order = pipeline.orderparams.clone();
            order.periodic = pipeline.features.periodic.then_some(point.model.half_width);
            let orderparams =
                OrderparamsParams { frames: frames.clone(), subsets: pipeline.subsets.iter().filter(|s| orderparams_subset(s)).cloned().collect(), order };
            let orderparams = graph.push(
                format!("orderparams[{label}]"),
                StageKind::Orderparams,
                to_value(&orderparams),
                vec![("positions".into(), simulation)],
                Some(index),
            )?;
            per_simulation.push(("orderparams".to_string(), orderparams));
            if pipeline.analysis.families.iter().any(|f| f == "spatialstats") {
                // The model's box is periodic, so the torus is the exact window (no edge correction).
                let stats = SpatialstatsParams {
                    frames: frames.clone(),
                    subsets: stats_subsets.clone(),
                    radii: pipeline.spatialstats.radii(),
                    window: StatsWindow::Torus { half_width: point.model.half_width },
                };
                let stats = graph.push(
                    format!("spatialstats[{label}]"),
                    StageKind::Spatialstats,
                    to_value(&stats),
                    vec![("positions".into(), simulation)],
                    Some(index),
                )?;
                per_simulation.push(("spatialstats".to_string(), stats));
            }
            if pipeline.analysis.families.iter().any(|f| f == "enrichment") {
                let section = &pipeline.enrichment;
                let enrichment = EnrichmentParams {
                    frames: frames.clone(),
                    cell_types: pipeline.cell_types.clone(),
                    graph: section.graph,
                    permutations: section.permutations,
                    seed: pipeline.seed,
                    // A radius graph sees the model's periodic box; the planar graphs cannot.
                    torus_half_width: matches!(section.graph, GraphParams::Radius { .. }).then_some(point.model.half_width),
                    undefined_as_zero: true,
                };
                let enrichment = graph.push(
                    format!("enrichment[{label}]"),
                    StageKind::Enrichment,
                    to_value(&enrichment),
                    vec![("positions".into(), simulation)],
                    Some(index),
                )?;
                per_simulation.push(("enrichment".to_string(), enrichment));
            }
            // The annotator names the paper's two-type phases: with more types, blue and orange's.
            if pipeline.cell_types.len() >= 2 {
                // Blue's share of the blue and orange cells placed at the start (the annotator
                // looks at those two types only).
                let starting_blue_share = point.model.proliferation.is_some().then(|| {
                    let counts = crate::model::type_counts(&point.model.fractions, point.model.n_cells);
                    counts[0] as f64 / (counts[0] + counts[1]) as f64
                });
                let params = PhasesParams { half_width: point.model.half_width, annotator: pipeline.phases.clone(), starting_blue_share };
                let phases =
                    graph.push(format!("phases[{label}]"), StageKind::Phases, to_value(&params), vec![("positions".into(), simulation)], Some(index))?;
                per_simulation.push(("phases".to_string(), phases));
            }
            // A run that records too few frames for a trend (e.g. `snapshot_every: 0`, the final
            // frame only) has no steady-state test; the report and results.md then leave it out.
            if point.model.recorded_frames() >= crate::steady::MIN_FRAMES as u64 {
                let params = SteadyTaskParams { half_width: point.model.half_width, threshold: pipeline.diagrams.threshold, test: pipeline.steady.clone() };
                let steady =
                    graph.push(format!("steady[{label}]"), StageKind::Steady, to_value(&params), vec![("positions".into(), simulation)], Some(index))?;
                per_simulation.push(("steady".to_string(), steady));
            }
        }
        let catalog_params = json!({
            "cell_types": pipeline.cell_types,
            "points": pipeline.points.iter().map(point_json).collect::<Vec<_>>(),
        });
        graph.catalog = graph.push("catalog".into(), StageKind::Catalog, catalog_params, per_simulation.clone(), None)?;
        let labels = graph.add_analysis(&per_simulation)?;
        let scatter = graph.add_scatter(&per_simulation)?;
        graph.add_report(&per_simulation, labels, &scatter)?;
        Ok(graph)
    }

    /// The blocks of `columns` of `family` for `cells`: `both`, every subset's (the paper's B+O
    /// layout: all, blue, orange); a type, its own; several types joined by '+', theirs and each
    /// type's (blue+orange, blue, orange: the B+O layout of two of three types). Order
    /// parameters exist for `all` and single types only (`orderparams_subset`), so a
    /// combination of several types uses their single types' there; spatial statistics have
    /// every pair of types besides (`spatialstats_subsets`), so `both` includes the cross-type L.
    fn blocks(&self, family: &str, cells: &str, columns: &[&str]) -> Vec<Block> {
        if family == "enrichment" {
            // One matrix over all cells; a single type or a pair has none of its own.
            return if cells == "both" { columns.iter().map(|c| Block { subset: "all".into(), column: c.to_string() }).collect() } else { Vec::new() };
        }
        let stats_subsets;
        let subsets = if family == "spatialstats" {
            stats_subsets = spatialstats_subsets(&self.pipeline);
            &stats_subsets
        } else {
            &self.pipeline.subsets
        };
        let chosen: Vec<&Subset> = match subsets.iter().find(|s| s.name == cells) {
            _ if cells == "both" => subsets.iter().collect(),
            Some(subset) if subset.types.len() > 1 => {
                std::iter::once(subset).chain(subset.types.iter().filter_map(|t| subsets.iter().find(|s| s.types == [*t]))).collect()
            }
            Some(subset) => vec![subset],
            None => Vec::new(),
        };
        chosen
            .into_iter()
            .filter(|s| family != "orderparams" || orderparams_subset(s))
            .flat_map(|subset| columns.iter().map(move |column| Block { subset: subset.name.clone(), column: column.to_string() }))
            .collect()
    }

    /// The report's 2-d embeddings: per `analysis.scatter` feature set, one joint embedding per
    /// reduction (`none` has no 2-d form), in that order; each task with its set's label.
    fn add_scatter(&mut self, per_simulation: &[(String, usize)]) -> Result<Vec<(usize, String)>, PipelineError> {
        let analysis = self.pipeline.analysis.clone();
        let mut tasks = Vec::new();
        for scatter in &analysis.scatter {
            let columns =
                family_features(&scatter.family).expect("validated family").iter().find(|(name, _)| *name == scatter.feature).expect("validated feature").1;
            let blocks = self.blocks(&scatter.family, &scatter.cell_types, columns);
            let inputs: Vec<(String, usize)> =
                per_simulation.iter().filter(|(role, _)| *role == scatter.family).map(|(_, task)| ("features".to_string(), *task)).collect();
            for reduction in analysis.reductions.iter().filter(|r| !matches!(r, crate::embed::Method::None {})) {
                let params = EmbedParams {
                    blocks: blocks.clone(),
                    reduction: reduction.clone(),
                    preprocess: analysis.preprocess,
                    dims: 2,
                    seed: self.pipeline.seed,
                    joint: true,
                };
                let id = format!("embed2d[{},{},{},{}]", scatter.family, scatter.cell_types, scatter.feature, reduction.name());
                tasks.push((self.push(id, StageKind::Embed, to_value(&params), inputs.clone(), None)?, scatter.label()));
            }
        }
        Ok(tasks)
    }

    /// Labels, and for every combination of the experiment grid: embed → cluster → score; then
    /// the results table.
    fn add_analysis(&mut self, per_simulation: &[(String, usize)]) -> Result<Option<usize>, PipelineError> {
        let pipeline = self.pipeline.clone();
        if pipeline.labels.source == LabelSource::None {
            return Ok(None);
        }
        let proliferating = pipeline.points.iter().any(|p| p.model.proliferation.is_some());
        let population = pipeline.labels.population.unwrap_or(if proliferating { Population::Proliferating } else { Population::Constant });
        let params = LabelsParams { source: pipeline.labels.source, population, conflicts: pipeline.labels.conflicts };
        let external: Vec<(String, PathBuf)> = pipeline.label_file.iter().map(|f| ("label_file".to_string(), f.clone())).collect();
        let mut inputs = vec![("catalog".to_string(), self.catalog)];
        if pipeline.labels.source == LabelSource::Phases {
            inputs.extend(per_simulation.iter().filter(|(role, _)| role == "phases").cloned());
        }
        let labels = self.push_with("labels".into(), StageKind::Labels, to_value(&params), inputs, None, external)?;
        let population_name = match population {
            Population::Constant => "constant",
            Population::Proliferating => "proliferating",
        };
        let analysis = &pipeline.analysis;
        let mut scores = Vec::new();
        for (group, members) in pipeline.analysis_groups() {
            let mut in_group = vec![false; pipeline.points.len()];
            members.iter().for_each(|&p| in_group[p] = true);
            for family in &analysis.families {
                let features_of_family: Vec<(String, usize)> =
                    per_simulation.iter().filter(|(role, task)| role == family && self.tasks[*task].point.is_some_and(|p| in_group[p])).cloned().collect();
                let offered = family_features(family).expect("validated family");
                for cells in &analysis.cell_types {
                    for (feature, columns) in offered {
                        if analysis.features.as_ref().is_some_and(|wanted| !wanted.iter().any(|w| w == feature)) {
                            continue;
                        }
                        let combination = Combination {
                            population: population_name.into(),
                            family: family.clone(),
                            cell_types: cells.clone(),
                            feature: feature.to_string(),
                            // Set per reduction by add_combination.
                            reduction: String::new(),
                            group: group.clone(),
                        };
                        self.add_combination(combination, columns, &features_of_family, labels, &mut scores)?;
                    }
                }
            }
        }
        if !scores.is_empty() {
            let scopes = pipeline
                .analysis_groups()
                .into_iter()
                .map(|(group, members)| PaperScope::of_models(group, members.iter().map(|&p| &pipeline.points[p].model), population))
                .collect();
            let params = ResultsParams { scopes };
            self.results = Some(self.push("results".into(), StageKind::Results, to_value(&params), scores, None)?);
        }
        Ok(Some(labels))
    }

    /// embed → cluster → score (and svm) of one combination for every reduction, on the
    /// feature tasks given; pushes the score and svm tasks onto `scores`.
    fn add_combination(
        &mut self,
        combination: Combination,
        columns: &[&str],
        features: &[(String, usize)],
        labels: usize,
        scores: &mut Vec<(String, usize)>,
    ) -> Result<(), PipelineError> {
        let pipeline = self.pipeline.clone();
        let analysis = &pipeline.analysis;
        let blocks = self.blocks(&combination.family, &combination.cell_types, columns);
        if blocks.is_empty() {
            // Enrichment of one type (documented at `analysis.features`): nothing to embed.
            return Ok(());
        }
        // A types × types matrix (4 values for two types) is clustered as it is: a reduction to
        // `analysis.dims` dimensions would have more dimensions than values.
        let only_none = [crate::embed::Method::None {}];
        let reductions = if combination.family == "enrichment" { &only_none[..] } else { &analysis.reductions[..] };
        for reduction in reductions {
            let combination = Combination { reduction: reduction.name().to_string(), ..combination.clone() };
            let group = combination.group.as_ref().map(|g| format!(",{g}")).unwrap_or_default();
            let id = format!("{},{},{},{}{group}", combination.family, combination.cell_types, combination.feature, reduction.name());
            let embed = EmbedParams {
                blocks: blocks.clone(),
                reduction: reduction.clone(),
                preprocess: analysis.preprocess,
                dims: analysis.dims,
                seed: pipeline.seed,
                joint: false,
            };
            let inputs = features.iter().map(|(_, task)| ("features".to_string(), *task)).collect();
            let embed = self.push(format!("embed[{id}]"), StageKind::Embed, to_value(&embed), inputs, None)?;
            let cluster = ClusterParams { k: analysis.clusters, on: analysis.cluster_on };
            let cluster = self.push(
                format!("cluster[{id}]"),
                StageKind::Cluster,
                to_value(&cluster),
                vec![("embedding".into(), embed), ("labels".into(), labels)],
                None,
            )?;
            if let Some(svm) = analysis.svm.as_ref().filter(|svm| svm.families.contains(&combination.family)) {
                let params = SvmTaskParams {
                    combination: combination.clone(),
                    c: svm.c.clone(),
                    folds: svm.folds,
                    seed: pipeline.seed,
                    adjacent: pipeline.labels.adjacent.clone(),
                };
                let task =
                    self.push(format!("svm[{id}]"), StageKind::Svm, to_value(&params), vec![("embedding".into(), embed), ("labels".into(), labels)], None)?;
                scores.push(("svm".to_string(), task));
            }
            let score = ScoreParams { combination, cluster_on: analysis.cluster_on };
            let inputs = vec![("clusters".into(), cluster), ("labels".into(), labels), ("catalog".into(), self.catalog)];
            let score = self.push(format!("score[{id}]"), StageKind::Score, to_value(&score), inputs, None)?;
            scores.push(("scores".to_string(), score));
        }
        Ok(())
    }

    /// The report: every final frame, a few representative simulations in detail, the scores.
    fn add_report(&mut self, per_simulation: &[(String, usize)], labels: Option<usize>, scatter: &[(usize, String)]) -> Result<(), PipelineError> {
        const REPRESENTATIVES: usize = 4;
        let first_replicates: Vec<usize> = (0..self.pipeline.points.len()).filter(|&p| self.pipeline.points[p].replicate == 0).collect();
        let step = first_replicates.len().div_ceil(REPRESENTATIVES).max(1);
        let chosen: Vec<usize> = first_replicates.iter().step_by(step).copied().collect();
        let mut inputs = vec![("catalog".to_string(), self.catalog)];
        inputs.extend(labels.map(|l| ("labels".to_string(), l)));
        inputs.extend(self.results.map(|r| ("results".to_string(), r)));
        inputs.extend(scatter.iter().map(|&(task, _)| ("scatter".to_string(), task)));
        let mut representatives = Vec::new();
        for (role, task) in per_simulation {
            let point = self.tasks[*task].point.expect("per-simulation tasks have a point");
            if role == "phases" || role == "steady" {
                inputs.push((role.clone(), *task));
            } else if role == "positions" {
                inputs.push((role.clone(), *task));
                if chosen.contains(&point) {
                    let params: SimulateParams = serde_json::from_value(self.tasks[*task].params.clone()).expect("simulate parameters");
                    representatives.push(params.sim_id());
                }
            } else if chosen.contains(&point) {
                inputs.push((role.clone(), *task));
            }
        }
        let params = ReportParams {
            pipeline: self.pipeline.name.clone(),
            representatives,
            max_eps: self.pipeline.diagrams.threshold,
            scatter: scatter.iter().map(|(_, label)| label.clone()).collect(),
        };
        self.report = self.push("report".into(), StageKind::Report, to_value(&params), inputs, None)?;
        Ok(())
    }

    fn push(&mut self, id: String, stage: StageKind, params: Value, inputs: Vec<(String, usize)>, point: Option<usize>) -> Result<usize, PipelineError> {
        self.push_with(id, stage, params, inputs, point, Vec::new())
    }

    fn push_with(
        &mut self,
        id: String,
        stage: StageKind,
        params: Value,
        inputs: Vec<(String, usize)>,
        point: Option<usize>,
        external: Vec<(String, PathBuf)>,
    ) -> Result<usize, PipelineError> {
        let mut refs: Vec<InputRef> = inputs.iter().map(|(role, index)| InputRef { role: role.clone(), key: self.tasks[*index].key }).collect();
        for (role, path) in &external {
            refs.push(InputRef { role: role.clone(), key: crate::store::hash_file(path)?.0.blake3 });
        }
        let preimage = Preimage { stage: stage.name().into(), version: stage.version(), params: params.clone(), inputs: refs };
        let key = preimage.key()?;
        self.tasks.push(Task { id, stage, params, inputs, preimage, key, point, external });
        Ok(self.tasks.len() - 1)
    }

    pub fn keys(&self) -> impl Iterator<Item = Key> + '_ {
        self.tasks.iter().map(|t| t.key)
    }

    /// The catalog task.
    pub fn catalog(&self) -> &Task {
        &self.tasks[self.catalog]
    }
}

fn to_value<T: serde::Serialize>(params: &T) -> Value {
    serde_json::to_value(params).expect("parameters serialise")
}

/// A sweep point's coordinates as JSON, for the catalog.
fn point_json(point: &SweepPoint) -> Value {
    let mut map = serde_json::Map::new();
    for (axis, value) in &point.coordinates {
        let value = match value {
            crate::config::Coordinate::Number(v) => json!(v),
            crate::config::Coordinate::Integer(v) => json!(v),
            crate::config::Coordinate::Flag(v) => json!(v),
            crate::config::Coordinate::Numbers(v) => json!(v),
            crate::config::Coordinate::Matrix(v) => json!(v),
        };
        map.insert(axis.clone(), value);
    }
    map.insert("replicate".into(), json!(point.replicate));
    Value::Object(map)
}

/// Why a task must run.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// No run of this task is known on this store.
    New,
    /// Same key as recorded, but the artifact is unusable.
    Corrupt(String),
    /// The previous run of this task had another key; what differs, field by field.
    Changed(Vec<String>),
    /// The previous run's key is known but its record is gone (e.g. removed by `gc`).
    Missing,
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reason::New => f.write_str("new"),
            Reason::Corrupt(why) => write!(f, "artifact corrupt: {why}"),
            Reason::Changed(diffs) => f.write_str(&diffs.join("; ")),
            Reason::Missing => f.write_str("artifact missing from the store"),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum TaskState {
    Cached,
    Run(Reason),
}

/// The subsets order parameters are computed for: all cells and each single type (the RDF and
/// ADF of one population; a pair's are its two types').
fn orderparams_subset(subset: &Subset) -> bool {
    subset.name == "all" || subset.types.len() == 1
}

/// The subsets spatial statistics are computed for: all cells, each single-type and pair subset
/// of the diagrams, and every pair of types besides (the cross-type L counts the pairs of
/// different types, where sorted and mixed cells differ most).
fn spatialstats_subsets(pipeline: &Pipeline) -> Vec<Subset> {
    let mut subsets: Vec<Subset> = pipeline.subsets.iter().filter(|s| s.name == "all" || s.types.len() <= 2).cloned().collect();
    let types = pipeline.cell_types.len() as u8;
    for a in 0..types {
        for b in a + 1..types {
            if !subsets.iter().any(|s| s.name != "all" && s.types == [a, b]) {
                let name = format!("{}+{}", pipeline.cell_types[a as usize], pipeline.cell_types[b as usize]);
                subsets.push(Subset { name, types: vec![a, b] });
            }
        }
    }
    subsets
}

/// The previous successful run of a pipeline on a store: task id → key. Written at the end of
/// every run; only used to explain reruns, never to decide them (keys decide).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct RunState {
    pub tasks: BTreeMap<String, Key>,
}

pub fn pipeline_dir(store: &Store, pipeline: &Pipeline) -> PathBuf {
    store.root().join("pipelines").join(&pipeline.name)
}

/// Locks the pipeline's directory in the store (state, catalog view, results, report folder),
/// clearing leftovers of writes a killed run left there; released when the file drops.
pub fn lock_pipeline_dir(store: &Store, pipeline: &Pipeline) -> Result<std::fs::File, StoreError> {
    let dir = pipeline_dir(store, pipeline);
    let io = |source| StoreError::Io { path: dir.clone(), source };
    std::fs::create_dir_all(&dir).map_err(io)?;
    let lock = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(dir.join(".lock")).map_err(io)?;
    lock.lock().map_err(io)?;
    for entry in std::fs::read_dir(&dir).map_err(io)?.filter_map(Result::ok) {
        let path = entry.path();
        if entry.file_name().to_string_lossy().starts_with(".tmp-") {
            let _ = if path.is_dir() { std::fs::remove_dir_all(&path) } else { std::fs::remove_file(&path) };
        }
    }
    Ok(lock)
}

fn state_path(store: &Store, pipeline: &Pipeline) -> PathBuf {
    pipeline_dir(store, pipeline).join("state.json")
}

impl RunState {
    pub fn load(store: &Store, pipeline: &Pipeline) -> Result<RunState, PipelineError> {
        Self::load_path(&state_path(store, pipeline))
    }

    pub fn load_path(path: &Path) -> Result<RunState, PipelineError> {
        match std::fs::read(path) {
            // The state only explains reruns; a damaged one must not block work.
            Ok(bytes) => Ok(serde_json::from_slice(&bytes).unwrap_or_else(|e| {
                eprintln!("warning: {}: ignoring unreadable run state ({e}); reruns will be explained as new", path.display());
                RunState::default()
            })),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(RunState::default()),
            Err(e) => Err(PipelineError::State { path: path.into(), message: e.to_string() }),
        }
    }

    pub fn save(&self, store: &Store, pipeline: &Pipeline) -> Result<(), PipelineError> {
        let mut text = serde_json::to_vec_pretty(self).expect("run state serialises");
        text.push(b'\n');
        crate::store::write_atomically(&state_path(store, pipeline), &text, true)?;
        Ok(())
    }
}

/// Checks every task against the store (in parallel: it is stat calls and small reads).
pub fn plan(graph: &Graph, store: &Store) -> Result<Vec<TaskState>, PipelineError> {
    let previous = RunState::load(store, &graph.pipeline)?;
    let lookups: Vec<Lookup> = graph.tasks.par_iter().map(|task| store.lookup(&task.key)).collect::<Result<_, _>>()?;
    let by_key: HashMap<Key, usize> = graph.tasks.iter().enumerate().map(|(i, t)| (t.key, i)).collect();
    let mut states = Vec::with_capacity(graph.tasks.len());
    for (task, lookup) in graph.tasks.iter().zip(lookups) {
        let state = match lookup {
            Lookup::Valid => TaskState::Cached,
            Lookup::Corrupt { reason } => TaskState::Run(Reason::Corrupt(reason)),
            Lookup::Missing => TaskState::Run(explain(graph, store, &previous, task, &by_key)?),
        };
        states.push(state);
    }
    Ok(states)
}

fn explain(graph: &Graph, store: &Store, previous: &RunState, task: &Task, by_key: &HashMap<Key, usize>) -> Result<Reason, PipelineError> {
    let Some(old_key) = previous.tasks.get(&task.id) else { return Ok(Reason::New) };
    if *old_key == task.key {
        return Ok(Reason::Missing);
    }
    let Ok(Some(old)) = store.record(old_key) else {
        return Ok(Reason::Changed(vec![format!("key changed from {} (its record is gone or unreadable)", old_key.short(12))]));
    };
    let mut diffs = Vec::new();
    if old.preimage.version != task.preimage.version {
        diffs.push(format!("stage version bumped from {} to {}", old.preimage.version, task.preimage.version));
    }
    diff_values("", &old.preimage.params, &task.preimage.params, &mut diffs);
    // Inputs are compared as multisets per role: a gathering stage has many inputs per role.
    let mut old_inputs: HashMap<(&str, Key), usize> = HashMap::new();
    for input in &old.preimage.inputs {
        *old_inputs.entry((input.role.as_str(), input.key)).or_default() += 1;
    }
    let mut changed_roles: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for input in &task.preimage.inputs {
        match old_inputs.get_mut(&(input.role.as_str(), input.key)) {
            Some(count) if *count > 0 => *count -= 1,
            _ => {
                let upstream = by_key.get(&input.key).map(|&i| graph.tasks[i].id.as_str()).unwrap_or("?");
                changed_roles.entry(input.role.as_str()).or_default().push(upstream);
            }
        }
    }
    for (role, upstream) in changed_roles {
        if upstream.len() == 1 {
            diffs.push(format!("input {role} changed ({} reruns)", upstream[0]));
        } else {
            diffs.push(format!("{} {role} inputs changed", upstream.len()));
        }
    }
    if diffs.is_empty() {
        diffs.push("inputs changed".into());
    }
    Ok(Reason::Changed(diffs))
}

/// Lists the differences between two parameter trees as `path: old -> new`.
fn diff_values(path: &str, old: &Value, new: &Value, out: &mut Vec<String>) {
    const MAX_DIFFS: usize = 8;
    if out.len() >= MAX_DIFFS || old == new {
        return;
    }
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            let mut names: Vec<&String> = a.keys().chain(b.keys()).collect();
            names.sort();
            names.dedup();
            for name in names {
                let child = if path.is_empty() { name.clone() } else { format!("{path}.{name}") };
                diff_values(&child, a.get(name).unwrap_or(&Value::Null), b.get(name).unwrap_or(&Value::Null), out);
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (index, (x, y)) in a.iter().zip(b).enumerate() {
                diff_values(&format!("{path}[{index}]"), x, y, out);
            }
        }
        _ => {
            let show = |v: &Value| {
                let text = v.to_string();
                if text.chars().count() > 60 { format!("{}…", text.chars().take(57).collect::<String>()) } else { text }
            };
            out.push(format!("parameter {path} changed from {} to {}", show(old), show(new)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_reduction_but_none_gets_a_joint_2d_embedding_for_the_report() {
        // Four simulations: the fewest a 2-d UMAP (spectral initialisation: rows − 2) embeds.
        let text = "seed: 3\nsweep:\n  j_bb: [0.0, 0.05, 0.1, 0.25]\nanalysis:\n  families: [curves]\n  svm: null\n  dims: 2\n  reductions:\n    - method: none\n    - method: pca\n    - method: umap\n      n_neighbors: 3\n";
        let graph = Graph::build(&Pipeline::parse(text, "p.yaml", "p").unwrap()).unwrap();
        let joint: Vec<&Task> = graph.tasks.iter().filter(|t| t.id.starts_with("embed2d[")).collect();
        let ids: Vec<&str> = joint.iter().map(|t| t.id.as_str()).collect();
        // The default feature sets, the paper's GMM figures': both types' images H0, H1, H0+H1.
        let expected: Vec<String> = ["h0", "h1", "h0+h1"].iter().flat_map(|f| ["pca", "umap"].map(|r| format!("embed2d[images,both,{f},{r}]"))).collect();
        assert_eq!(ids, expected);
        for task in &joint {
            assert_eq!(task.params["dims"], 2);
            assert_eq!(task.params["joint"], true);
            let blocks = if task.id.contains("h0+h1") { 6 } else { 3 };
            assert_eq!(task.params["blocks"].as_array().unwrap().len(), blocks, "all, blue, orange × the set's diagrams: {}", task.id);
            assert!(task.inputs.iter().all(|(role, i)| role == "features" && graph.tasks[*i].stage == StageKind::Images));
        }
        let report = &graph.tasks[graph.report];
        let scatter: Vec<usize> = report.inputs.iter().filter(|(role, _)| role == "scatter").map(|(_, i)| *i).collect();
        assert_eq!(scatter.iter().map(|&i| graph.tasks[i].id.as_str()).collect::<Vec<_>>(), ids, "the report gets them in order");
        let params: ReportParams = serde_json::from_value(report.params.clone()).unwrap();
        let sets: Vec<String> = ["h0", "h1", "h0+h1"].iter().flat_map(|f| [format!("images, both types, {f}"), format!("images, both types, {f}")]).collect();
        assert_eq!(params.scatter, sets, "each scatter input's feature set");
        // The per-block embeddings do not carry the flag, so their keys did not change with it.
        let per_block = graph.tasks.iter().find(|t| t.id == "embed[curves,both,h0,pca]").unwrap();
        assert!(per_block.params.get("joint").is_none(), "{}", per_block.params);
    }

    #[test]
    fn a_pair_of_three_types_is_embedded_from_its_own_and_each_of_its_types_blocks() {
        let text = "seed: 3\ncell_types: [blue, orange, green]\nsweep:\n  j_bb: [0.0, 0.25]\nsimulate:\n  fractions: [0.5, 0.3, 0.2]\n  adhesion: [[0.1, 0.1, 0.03], [0.1, 0.01, 0.04], [0.03, 0.04, 0.09]]\nlabels:\n  source: paper\nanalysis:\n  families: [images, orderparams]\n  cell_types: [orange+green, both]\n  features: [h0, rdf]\n  svm: null\n";
        let graph = Graph::build(&Pipeline::parse(text, "p.yaml", "p").unwrap()).unwrap();
        let subsets_of = |id: &str| -> Vec<String> {
            let task = graph.tasks.iter().find(|t| t.id == id).unwrap_or_else(|| panic!("no task {id}"));
            task.params["blocks"].as_array().unwrap().iter().map(|b| b["subset"].as_str().unwrap().to_string()).collect()
        };
        assert_eq!(subsets_of("embed[images,orange+green,h0,none]"), ["orange+green", "orange", "green"]);
        // Order parameters exist for all cells and single types: a pair uses its two types'.
        assert_eq!(subsets_of("embed[orderparams,orange+green,rdf,none]"), ["orange", "green"]);
        assert_eq!(subsets_of("embed[images,both,h0,none]"), ["all", "blue", "orange", "green", "blue+orange", "blue+green", "orange+green"]);
        assert_eq!(subsets_of("embed[orderparams,both,rdf,none]"), ["all", "blue", "orange", "green"]);
        // The paper's tables hold two-type results: a three-type sweep is none of its sweep.
        let scopes = serde_json::json!({"scopes": [{"group": null, "points": 0, "of": 512, "others": 2}]});
        assert_eq!(graph.tasks.iter().find(|t| t.id == "results").unwrap().params, scopes);
    }

    #[test]
    fn only_a_proliferating_runs_annotator_is_told_the_starting_composition() {
        // 60:40 of 50 cells is 30 blue; with a third type, blue's share of blue and orange.
        let three_types = ("cell_types: [blue, orange, green]\n", "  adhesion: [[0.1, 0.1, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0]]\n");
        for ((types, adhesion), fractions, share) in [(("", ""), "[0.6, 0.4]", 0.6), (three_types, "[0.5, 0.3, 0.2]", 0.625)] {
            let text = format!(
                "seed: 3\n{types}sweep:\n  j_bb: [0.1]\n  proliferation: [false, true]\nsimulate:\n  n_cells: 50\n  fractions: {fractions}\n{adhesion}labels:\n  source: none\n"
            );
            let graph = Graph::build(&Pipeline::parse(&text, "p.yaml", "p").unwrap()).unwrap();
            let shares: Vec<Option<f64>> =
                graph.tasks.iter().filter(|t| t.stage == StageKind::Phases).map(|t| t.params.get("starting_blue_share").and_then(Value::as_f64)).collect();
            assert_eq!(shares, [None, Some(share)], "{fractions}");
        }
    }

    #[test]
    fn spatial_statistics_add_the_cross_type_pair_and_run_only_when_analysed() {
        let text = "seed: 3
sweep:
  j_bb: [0.0, 0.25]
simulate:
  half_width: 12
spatialstats:
  r_max: 4
  n_r: 2
analysis:
  families: [spatialstats]
  features: [l]
  svm: null
  scatter: null
";
        let graph = Graph::build(&Pipeline::parse(text, "p.yaml", "p").unwrap()).unwrap();
        let blocks_of = |id: &str| -> Vec<String> {
            let task = graph.tasks.iter().find(|t| t.id == id).unwrap_or_else(|| panic!("no task {id}"));
            task.params["blocks"].as_array().unwrap().iter().map(|b| format!("{}:{}", b["subset"].as_str().unwrap(), b["column"].as_str().unwrap())).collect()
        };
        // The diagrams' subsets are all, blue, orange; the statistics add the pair blue+orange.
        assert_eq!(blocks_of("embed[spatialstats,both,l,none]"), ["all:l", "blue:l", "orange:l", "blue+orange:l"]);
        assert_eq!(blocks_of("embed[spatialstats,blue,l,none]"), ["blue:l"]);
        let stats: Vec<&Task> = graph.tasks.iter().filter(|t| t.stage == StageKind::Spatialstats).collect();
        assert_eq!(stats.len(), 2, "one per simulation");
        assert_eq!(stats[0].params["radii"], serde_json::json!([2.0, 4.0]));
        assert_eq!(stats[0].params["window"], serde_json::json!({"torus": {"half_width": 12.0}}), "the model's periodic box");
        // Not analysed: not computed.
        let without = Graph::build(&Pipeline::parse(&text.replace("[spatialstats]", "[images]").replace("[l]", "[h0]"), "p.yaml", "p").unwrap()).unwrap();
        assert!(without.tasks.iter().all(|t| t.stage != StageKind::Spatialstats));
    }

    #[test]
    fn enrichment_is_of_all_cells_on_the_periodic_box_for_a_radius_graph() {
        let text = "seed: 3\nsweep:\n  j_bb: [0.0, 0.25]\nanalysis:\n  families: [enrichment]\n  cell_types: [both, blue]\n  reductions: [{method: none}, {method: pca}]\n  svm: null\n  scatter: null\n";
        let graph = Graph::build(&Pipeline::parse(text, "p.yaml", "p").unwrap()).unwrap();
        let embed = graph.tasks.iter().find(|t| t.id == "embed[enrichment,both,zscore,none]").expect("both types' combination");
        assert_eq!(embed.params["blocks"], serde_json::json!([{"subset": "all", "column": "zscore"}]));
        assert!(graph.tasks.iter().all(|t| !t.id.contains("enrichment,blue")), "a single type has no enrichment");
        assert!(graph.tasks.iter().all(|t| !t.id.contains("enrichment,both,zscore,pca")), "four values are not reduced to 20");
        let tasks: Vec<&Task> = graph.tasks.iter().filter(|t| t.stage == StageKind::Enrichment).collect();
        assert_eq!(tasks.len(), 2);
        // The model's default box (L = 20) is periodic: the radius graph wraps, finite z only.
        assert_eq!(tasks[0].params["graph"], serde_json::json!({"radius": {"radius": 1.5}}));
        assert_eq!((tasks[0].params["torus_half_width"].as_f64(), tasks[0].params["undefined_as_zero"].as_bool()), (Some(20.0), Some(true)));
        // The k-nearest graph is planar.
        let nearest = text.replace("analysis:", "enrichment:\n  graph: {nearest: {k: 6}}\nanalysis:");
        let graph = Graph::build(&Pipeline::parse(&nearest, "p.yaml", "p").unwrap()).unwrap();
        let task = graph.tasks.iter().find(|t| t.stage == StageKind::Enrichment).unwrap();
        assert!(task.params["torus_half_width"].is_null());
        let error = Pipeline::parse(&text.replace("analysis:", "enrichment:\n  permutations: 0\nanalysis:"), "p.yaml", "p").unwrap_err().to_string();
        assert!(error.contains("`enrichment.permutations` = 0: allowed >= 1"), "{error}");
    }

    #[test]
    fn a_run_with_too_few_frames_for_a_trend_has_no_steady_test() {
        let steady_tasks = |simulate: &str| {
            let text = format!("seed: 3\nsweep:\n  j_bb: [0.0, 0.25]\nsimulate:\n  {simulate}\n");
            let graph = Graph::build(&Pipeline::parse(&text, "p.yaml", "p").unwrap()).unwrap();
            graph.tasks.iter().filter(|t| t.stage == StageKind::Steady).count()
        };
        // Final frame only (and step 0): 2 frames; step 0, 100 and 200: 3.
        assert_eq!(steady_tasks("{steps: 1000, snapshot_every: 0}"), 0);
        assert_eq!(steady_tasks("{steps: 200, snapshot_every: 100}"), 2);
    }
}
