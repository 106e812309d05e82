//! The feature stages — `images`, `curves` (from diagrams), `orderparams`, `spatialstats` and
//! `enrichment` (from positions) — and the table layout they share.
//!
//! Output: one row per (sim, frame, subset), columns `sim` (Utf8), `frame` (UInt32), `step`
//! (UInt64), `subset` (Utf8), then one `FixedSizeList<Float32>` column per block: `h0`, `h1`
//! (images, curves), `rdf`, `adf` (order parameters), `l`, `g` (Ripley's L and the pair
//! correlation function, spatialstats) or `zscore`, `count`, `permuted_mean`, `permuted_std`
//! (neighbourhood enrichment, types × types, subset `all`). A fixed-size list has one width per
//! column, so blocks of different widths (an H0 image has 200 values, an H1 image 200 × 100) are
//! columns, not rows. 2-D blocks are flattened row-major; the footer key `celltopo.shapes`
//! gives each block's shape, e.g. `{"h0":[200],"h1":[200,100]}`.

use std::collections::BTreeMap;
use std::sync::Arc;

use arrow_array::{Array, ArrayRef, RecordBatch, StringArray, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::features::FeatureError;
use crate::features::curves::{CurveParams, curve, curve_grid};
use crate::features::enrichment::{NeighbourGraph, neighbour_graph, neighbourhood_enrichment};
use crate::features::images::{ImageParams, image, image_shape};
use crate::features::orderparams::{OrderParams, Subset as OpSubset, angular_blocks, radial_blocks};
use crate::stage::diagrams::{FrameSelection, Subset};
use crate::table::{self, Table};

/// Bump when the images for the same diagrams and parameters change.
pub const IMAGES_VERSION: u32 = 1;
/// Bump when the curves for the same diagrams and parameters change.
pub const CURVES_VERSION: u32 = 1;
/// Bump when the order parameters for the same positions and parameters change.
pub const ORDERPARAMS_VERSION: u32 = 1;

/// Bump when the spatial statistics for the same positions and parameters change.
pub const SPATIALSTATS_VERSION: u32 = 1;
/// Bump when the neighbourhood enrichment for the same positions and parameters changes.
pub const ENRICHMENT_VERSION: u32 = 1;

/// The footer key holding each block's shape.
pub const META_SHAPES: &str = "celltopo.shapes";

/// Parameters of an `images` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImagesParams {
    pub dims: Vec<u8>,
    /// Subsets to produce (a subset without any pair gets an all-zero image); `None`: every
    /// subset present in the input.
    pub subsets: Option<Vec<String>>,
    pub image: ImageParams,
}

/// Parameters of a `curves` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvesParams {
    pub dims: Vec<u8>,
    pub subsets: Option<Vec<String>>,
    pub curve: CurveParams,
}

/// Parameters of an `orderparams` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrderparamsParams {
    pub frames: FrameSelection,
    /// "all" and single-type subsets (order parameters are defined per type).
    pub subsets: Vec<Subset>,
    pub order: OrderParams,
}

/// Parameters of a `spatialstats` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialstatsParams {
    pub frames: FrameSelection,
    /// "all" or one type: Ripley's L of those cells; two types (`a+b`): the cross-type L.
    pub subsets: Vec<Subset>,
    /// Radii of the L function (strictly increasing, > 0).
    pub radii: Vec<f64>,
    pub window: StatsWindow,
}

/// The window of the spatial statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum StatsWindow {
    /// The periodic box [−L, L)² (the simulations).
    Torus { half_width: f64 },
    /// Each (sim, frame)'s bounding rectangle (a tissue section), translation-corrected or not.
    BoundingBox { translation: bool },
}

/// Parameters of an `enrichment` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnrichmentParams {
    pub frames: FrameSelection,
    /// The type names, in the order of the cell type indices: the matrices' rows and columns.
    pub cell_types: Vec<String>,
    pub graph: GraphParams,
    pub permutations: usize,
    pub seed: u64,
    /// Minimum-image distances in the periodic box [−L, L)² (radius graphs only).
    pub torus_half_width: Option<f64>,
    /// Write 0 where z is undefined (the permuted counts never vary: no edge can join those
    /// types), as the analysis grid needs finite features; otherwise ±inf or NaN, as squidpy.
    pub undefined_as_zero: bool,
}

/// Which cells are neighbours (see [`NeighbourGraph`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum GraphParams {
    Radius { radius: f64 },
    Nearest { k: usize },
    Delaunay,
}

impl From<GraphParams> for NeighbourGraph {
    fn from(graph: GraphParams) -> NeighbourGraph {
        match graph {
            GraphParams::Radius { radius } => NeighbourGraph::Radius { radius },
            GraphParams::Nearest { k } => NeighbourGraph::Nearest { k },
            GraphParams::Delaunay => NeighbourGraph::Delaunay,
        }
    }
}

/// The (sim, frame, subset) a feature row describes.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct RowId {
    sim: String,
    frame: u32,
    step: u64,
    subset: String,
}

/// A diagrams table grouped by (sim, frame) → subset → dim → (birth, death) pairs.
type Grouped = BTreeMap<(String, u32, u64), BTreeMap<String, BTreeMap<u8, Vec<(f64, f64)>>>>;

/// Groups a diagrams table. Only `dim, birth, death` are required: a table from elsewhere (one
/// diagram, or several told apart by `sim`) may lack the identifying columns, which then take
/// their defaults: `sim` the file's stem, `frame` and `step` 0, `subset` "all".
fn group_diagrams(diagrams: &Table) -> Result<Grouped, StageError> {
    let n = diagrams.num_rows();
    let strings = |name: &str, default: &str| if diagrams.has_column(name) { diagrams.string_column(name) } else { Ok(vec![default.to_string(); n]) };
    let numbers = |name: &str| if diagrams.has_column(name) { diagrams.u64_column(name) } else { Ok(vec![0; n]) };
    let stem = diagrams.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let sim = strings("sim", &stem)?;
    let frame = numbers("frame")?;
    let step = numbers("step")?;
    let subset = strings("subset", "all")?;
    let dim = diagrams.u64_column("dim")?;
    let birth = diagrams.f64_column("birth")?;
    let death = diagrams.f64_column("death")?;
    let mut grouped: Grouped = BTreeMap::new();
    for row in 0..diagrams.num_rows() {
        let bad = |column: &str, message: String| table::TableError::BadValue { path: diagrams.path.clone(), column: column.into(), row, message };
        let frame_index = u32::try_from(frame[row]).map_err(|_| bad("frame", format!("{} is too large", frame[row])))?;
        let dim_index = u8::try_from(dim[row]).map_err(|_| bad("dim", format!("{} is not a homology dimension", dim[row])))?;
        grouped
            .entry((sim[row].clone(), frame_index, step[row]))
            .or_default()
            .entry(subset[row].clone())
            .or_default()
            .entry(dim_index)
            .or_default()
            .push((birth[row], death[row]));
    }
    Ok(grouped)
}

/// Maps one diagram (its dimension, its (birth, death) pairs) to a fixed-length vector.
type Vectorise<'a> = dyn Fn(u8, &[(f64, f64)]) -> Result<Vec<f32>, FeatureError> + Sync + 'a;

/// The rows of a feature table, and for each row one vector per feature column.
type FeatureRows = (Vec<RowId>, Vec<Vec<Vec<f32>>>);

/// Refuses homology dimensions that name no diagram column: each of 0 and 1 at most once (a
/// dimension 7 would give an all-zero block, a repeated one two columns of the same name).
fn check_dims(stage: &'static str, dims: &[u8]) -> Result<(), StageError> {
    let repeated = dims.iter().enumerate().any(|(i, d)| dims[..i].contains(d));
    if dims.is_empty() || repeated || dims.iter().any(|&d| d > 1) {
        return Err(StageError::Unsatisfiable { stage, message: format!("dims {dims:?}: allowed distinct homology dimensions among 0 and 1") });
    }
    Ok(())
}

/// Turns each (sim, frame, subset) diagram into one vector per dimension with `vectorise`.
fn diagram_features(diagrams: &Table, dims: &[u8], subsets: Option<&[String]>, vectorise: &Vectorise<'_>) -> Result<FeatureRows, StageError> {
    let grouped = group_diagrams(diagrams)?;
    let mut rows = Vec::new();
    let empty = BTreeMap::new();
    let mut work = Vec::new();
    for ((sim, frame, step), by_subset) in &grouped {
        let names: Vec<String> = match subsets {
            Some(names) => names.to_vec(),
            None => by_subset.keys().cloned().collect(),
        };
        for name in names {
            rows.push(RowId { sim: sim.clone(), frame: *frame, step: *step, subset: name.clone() });
            work.push(by_subset.get(&name).unwrap_or(&empty));
        }
    }
    // A bad pair's message names the file and the diagram it is in (its index counts within
    // that diagram).
    let vectors = work
        .par_iter()
        .zip(&rows)
        .map(|(by_dim, row)| {
            dims.iter()
                .map(|&d| {
                    vectorise(d, by_dim.get(&d).map_or(&[][..], Vec::as_slice)).map_err(|e| StageError::Input {
                        path: diagrams.path.clone(),
                        message: format!("sim {:?}, step {}, subset {:?}, H{d}: {e}", row.sim, row.step, row.subset),
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((rows, vectors))
}

/// Builds the shared layout from rows and their blocks (`names[b]`, `widths[b]`).
fn feature_batch(rows: &[RowId], blocks: Vec<Vec<Vec<f32>>>, names: &[String], widths: &[usize]) -> Result<RecordBatch, StageError> {
    let mut fields = vec![
        Field::new("sim", DataType::Utf8, false),
        Field::new("frame", DataType::UInt32, false),
        Field::new("step", DataType::UInt64, false),
        Field::new("subset", DataType::Utf8, false),
    ];
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(rows.iter().map(|r| r.sim.as_str()).collect::<Vec<_>>())),
        Arc::new(UInt32Array::from(rows.iter().map(|r| r.frame).collect::<Vec<_>>())),
        Arc::new(UInt64Array::from(rows.iter().map(|r| r.step).collect::<Vec<_>>())),
        Arc::new(StringArray::from(rows.iter().map(|r| r.subset.as_str()).collect::<Vec<_>>())),
    ];
    for (b, (name, &width)) in names.iter().zip(widths).enumerate() {
        let mut flat = Vec::with_capacity(rows.len() * width);
        for row in &blocks {
            flat.extend_from_slice(&row[b]);
        }
        let array = table::vector_array(width, flat)?;
        fields.push(Field::new(name, array.data_type().clone(), false));
        columns.push(Arc::new(array));
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

fn shapes_json(names: &[String], shapes: &[Vec<usize>]) -> String {
    let map: BTreeMap<&String, &Vec<usize>> = names.iter().zip(shapes).collect();
    serde_json::to_string(&map).expect("shapes serialise")
}

/// Persistence images of every diagram; returns the table and the block shapes (for the footer).
pub fn images(diagrams: &Table, params: &ImagesParams) -> Result<(RecordBatch, String), StageError> {
    check_dims("images", &params.dims)?;
    let shapes: Vec<Vec<usize>> = params.dims.iter().map(|&d| image_shape(d, &params.image)).collect::<Result<_, _>>()?;
    let (rows, vectors) = diagram_features(diagrams, &params.dims, params.subsets.as_deref(), &|dim, pairs| image(dim, pairs, &params.image))?;
    let names: Vec<String> = params.dims.iter().map(|d| format!("h{d}")).collect();
    let widths: Vec<usize> = shapes.iter().map(|s| s.iter().product()).collect();
    Ok((feature_batch(&rows, vectors, &names, &widths)?, shapes_json(&names, &shapes)))
}

/// Persistence curves of every diagram.
pub fn curves(diagrams: &Table, params: &CurvesParams) -> Result<(RecordBatch, String), StageError> {
    let width = curve_grid(&params.curve)?.len();
    check_dims("curves", &params.dims)?;
    let (rows, vectors) = diagram_features(diagrams, &params.dims, params.subsets.as_deref(), &|_, pairs| curve(pairs, &params.curve))?;
    let names: Vec<String> = params.dims.iter().map(|d| format!("h{d}")).collect();
    let shapes = vec![vec![width]; names.len()];
    Ok((feature_batch(&rows, vectors, &names, &vec![width; names.len()])?, shapes_json(&names, &shapes)))
}

/// Radial (homotypic + heterotypic) and angular distribution functions of every frame selected.
pub fn orderparams(positions: &Table, params: &OrderparamsParams) -> Result<(RecordBatch, String), StageError> {
    let op_subsets: Vec<OpSubset> = params
        .subsets
        .iter()
        .map(|s| match s.types.as_slice() {
            [single] if s.name != "all" => Ok(OpSubset::Type(*single)),
            _ if s.name == "all" => Ok(OpSubset::All),
            _ => Err(StageError::Unsatisfiable {
                stage: "orderparams",
                message: format!("subset {:?}: order parameters are defined for \"all\" or one cell type", s.name),
            }),
        })
        .collect::<Result<_, _>>()?;
    let frames = super::diagrams::frames(positions, &params.frames)?;
    // Per frame: the radial and the angular vectors, one per subset.
    let blocks: Vec<(Vec<Vec<f32>>, Vec<_>)> = frames
        .par_iter()
        .map(|frame| {
            let x: Vec<f64> = frame.points.iter().map(|(p, _)| p[0]).collect();
            let y: Vec<f64> = frame.points.iter().map(|(p, _)| p[1]).collect();
            let t: Vec<u8> = frame.points.iter().map(|(_, t)| *t).collect();
            Ok((radial_blocks(&x, &y, &t, &op_subsets, &params.order)?, angular_blocks(&x, &y, &t, &op_subsets, &params.order)?))
        })
        .collect::<Result<_, FeatureError>>()?;
    let mut rows = Vec::new();
    let mut vectors = Vec::new();
    for (frame, (radial, angular)) in frames.iter().zip(blocks) {
        for ((subset, r), a) in params.subsets.iter().zip(radial).zip(angular) {
            rows.push(RowId { sim: frame.sim.clone(), frame: frame.frame, step: frame.step, subset: subset.name.clone() });
            vectors.push(vec![r, a]);
        }
    }
    let names = vec!["rdf".to_string(), "adf".to_string()];
    let shapes = vec![vec![2, params.order.n_r], vec![params.order.n_theta]];
    Ok((feature_batch(&rows, vectors, &names, &[2 * params.order.n_r, params.order.n_theta])?, shapes_json(&names, &shapes)))
}

/// Ripley's L and the pair correlation function of every frame selected, per subset (see
/// [`SpatialstatsParams`]): blocks `l` (one value per radius) and `g` (one per ring between
/// consecutive radii, the first from 0); NaN where a subset has too few cells for a pair.
pub fn spatialstats(positions: &Table, params: &SpatialstatsParams) -> Result<(RecordBatch, String), StageError> {
    use crate::features::spatialstats::{EdgeCorrection, Window, l_from_k, pair_correlation_from_k, ripley_k};
    let clouds = crate::stage::diagrams::frames(positions, &params.frames)?;
    for subset in &params.subsets {
        if subset.name != "all" && !(1..=2).contains(&subset.types.len()) {
            return Err(StageError::Unsatisfiable {
                stage: "spatialstats",
                message: format!("subset {:?}: Ripley's L is of one type, all cells, or across two types", subset.name),
            });
        }
    }
    let work: Vec<(&crate::stage::diagrams::Cloud, &Subset)> = clouds.iter().flat_map(|c| params.subsets.iter().map(move |s| (c, s))).collect();
    let blocks = work
        .par_iter()
        .map(|(cloud, subset)| {
            let window = match params.window {
                StatsWindow::Torus { half_width } => Window::Torus { half_width },
                StatsWindow::BoundingBox { translation } => {
                    let along = |axis: usize| cloud.points.iter().map(move |(p, _)| p[axis]);
                    let span = |axis: usize| [along(axis).fold(f64::INFINITY, f64::min), along(axis).fold(f64::NEG_INFINITY, f64::max)];
                    let correction = if translation { EdgeCorrection::Translation } else { EdgeCorrection::None };
                    Window::Rectangle { x: span(0), y: span(1), correction }
                }
            };
            let of_types = |types: &[u8]| cloud.points.iter().filter(|(_, t)| types.contains(t)).map(|(p, _)| *p).collect::<Vec<[f64; 2]>>();
            let k = match subset.types.as_slice() {
                [a, b] if subset.name != "all" => ripley_k(&of_types(&[*a]), Some(&of_types(&[*b])), &params.radii, window),
                types => ripley_k(&of_types(types), None, &params.radii, window),
            }
            .map_err(|e| StageError::Unsatisfiable { stage: "spatialstats", message: format!("sim {:?}, subset {:?}: {e}", cloud.sim, subset.name) })?;
            let single = |values: Vec<f64>| values.into_iter().map(|v| v as f32).collect::<Vec<f32>>();
            Ok(vec![single(l_from_k(&k)), single(pair_correlation_from_k(&k, &params.radii))])
        })
        .collect::<Result<Vec<_>, StageError>>()?;
    let rows: Vec<RowId> = work.iter().map(|(c, s)| RowId { sim: c.sim.clone(), frame: c.frame, step: c.step, subset: s.name.clone() }).collect();
    let names = vec!["l".to_string(), "g".to_string()];
    let width = params.radii.len();
    Ok((feature_batch(&rows, blocks, &names, &[width, width])?, shapes_json(&names, &[vec![width], vec![width]])))
}

/// Neighbourhood enrichment of every frame selected, over all its cells: one row per (sim,
/// frame) with subset `all` and four `types × types` blocks (row-major, row = the centre cell's
/// type). Counts are stored as f32, exact up to 2^24 per type pair.
pub fn enrichment(positions: &Table, params: &EnrichmentParams) -> Result<(RecordBatch, String), StageError> {
    let types = params.cell_types.len();
    let clouds = crate::stage::diagrams::frames(positions, &params.frames)?;
    let blocks = clouds
        .par_iter()
        .map(|cloud| {
            let failed =
                |e: FeatureError| StageError::Unsatisfiable { stage: "enrichment", message: format!("sim {:?}, frame {}: {e}", cloud.sim, cloud.frame) };
            let points: Vec<[f64; 2]> = cloud.points.iter().map(|(p, _)| *p).collect();
            let labels: Vec<u8> = cloud.points.iter().map(|(_, t)| *t).collect();
            let graph = neighbour_graph(&points, params.graph.into(), params.torus_half_width).map_err(failed)?;
            let result = neighbourhood_enrichment(&graph, &labels, types, params.permutations, params.seed).map_err(failed)?;
            let single = |values: &[f64]| values.iter().map(|&v| v as f32).collect::<Vec<f32>>();
            let zscore: Vec<f32> = result.zscore.iter().map(|&z| if params.undefined_as_zero && !z.is_finite() { 0.0 } else { z as f32 }).collect();
            Ok(vec![zscore, result.counts.iter().map(|&c| c as f32).collect(), single(&result.permuted_mean), single(&result.permuted_std)])
        })
        .collect::<Result<Vec<_>, StageError>>()?;
    let rows: Vec<RowId> = clouds.iter().map(|c| RowId { sim: c.sim.clone(), frame: c.frame, step: c.step, subset: "all".into() }).collect();
    let names: Vec<String> = ["zscore", "count", "permuted_mean", "permuted_std"].map(String::from).to_vec();
    let shapes = vec![vec![types, types]; names.len()];
    Ok((feature_batch(&rows, blocks, &names, &vec![types * types; names.len()])?, shapes_json(&names, &shapes)))
}

/// Runs an images, curves, orderparams, spatialstats or enrichment task file from the driver.
pub fn run_task(stage: super::StageKind, task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let (batch, shapes) = match stage {
        super::StageKind::Images => images(&Table::read(&task.input("diagrams")?.path)?, &task.params(stage)?)?,
        super::StageKind::Curves => curves(&Table::read(&task.input("diagrams")?.path)?, &task.params(stage)?)?,
        super::StageKind::Spatialstats => spatialstats(&Table::read(&task.input("positions")?.path)?, &task.params(stage)?)?,
        super::StageKind::Enrichment => enrichment(&Table::read(&task.input("positions")?.path)?, &task.params(stage)?)?,
        _ => orderparams(&Table::read(&task.input("positions")?.path)?, &task.params(stage)?)?,
    };
    let mut footer = task.footer();
    footer.insert(META_SHAPES.into(), shapes);
    table::write_parquet(out, &batch, &footer)?;
    Ok(())
}
