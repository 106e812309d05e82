//! The catalog: one row per simulation with its sweep coordinates, its key parameters and the
//! store-relative path of each of its artifacts, so that a whole sweep can be joined to its
//! features in Polars (`pl.read_parquet(catalog)` then `pl.read_parquet(store / path)`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, BooleanArray, FixedSizeListArray, Float64Array, RecordBatch, StringArray, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema};

use crate::config::Pipeline;
use crate::pipeline::Graph;
use crate::pipeline::Task;
use crate::stage::StageKind;
use crate::stage::simulate::SimulateParams;
use crate::store::Store;
use crate::table::{self, TableError};

/// Where `run` keeps a copy of the latest catalog of a pipeline, for users to open.
pub fn view_path(store: &Store, pipeline: &Pipeline) -> PathBuf {
    crate::pipeline::pipeline_dir(store, pipeline).join("catalog.parquet")
}

/// Writes the catalog of `graph` (task `catalog`) to `out`.
pub fn write(graph: &Graph, store: &Store, catalog: &Task, out: &Path) -> Result<(), TableError> {
    let pipeline = &graph.pipeline;
    let n = pipeline.points.len();
    let mut sims = vec![String::new(); n];
    let mut seeds = vec![0u64; n];
    // Artifact path columns, one per (stage) role, in role order.
    let mut paths: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (role, upstream) in &catalog.inputs {
        let task = &graph.tasks[*upstream];
        let Some(point) = task.point else { continue };
        if task.stage == StageKind::Simulate {
            let params: SimulateParams = serde_json::from_value(task.params.clone()).expect("the graph holds valid simulate parameters");
            sims[point] = params.sim_id();
            seeds[point] = params.seed;
        }
        paths.entry(role.clone()).or_insert_with(|| vec![String::new(); n])[point] = store.relative_artifact_path(&task.key);
    }
    let mut fields =
        vec![Field::new("sim", DataType::Utf8, false), Field::new("replicate", DataType::UInt32, false), Field::new("seed", DataType::UInt64, false)];
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(sims)),
        Arc::new(UInt32Array::from(pipeline.points.iter().map(|p| p.replicate).collect::<Vec<_>>())),
        Arc::new(UInt64Array::from(seeds)),
    ];
    let models: Vec<_> = pipeline.points.iter().map(|p| &p.model).collect();
    // The first two types' adhesions: the coordinates of the paper's blue–orange phase map,
    // which also labels sweeps of more types (the SI's three-type figure scores against it).
    if pipeline.cell_types.len() >= 2 {
        for (name, (a, b)) in [("j_bb", (0, 0)), ("j_oo", (1, 1)), ("j_bo", (0, 1))] {
            fields.push(Field::new(name, DataType::Float64, false));
            columns.push(table::f64_array(models.iter().map(|m| m.adhesion[a][b]).collect()));
        }
    }
    fields.push(Field::new("n_cells", DataType::UInt64, false));
    columns.push(Arc::new(UInt64Array::from(models.iter().map(|m| m.n_cells as u64).collect::<Vec<_>>())));
    fields.push(Field::new("half_width", DataType::Float64, false));
    columns.push(table::f64_array(models.iter().map(|m| m.half_width).collect()));
    fields.push(Field::new("steps", DataType::UInt64, false));
    columns.push(Arc::new(UInt64Array::from(models.iter().map(|m| m.steps).collect::<Vec<_>>())));
    fields.push(Field::new("proliferation", DataType::Boolean, false));
    columns.push(Arc::new(BooleanArray::from(models.iter().map(|m| m.proliferation.is_some()).collect::<Vec<_>>())));
    // One share per cell type, as a fixed-size vector like every vector column (every point of a
    // pipeline has its K types).
    let types = pipeline.cell_types.len();
    let fractions: Vec<f64> = models.iter().flat_map(|m| m.fractions.iter().copied()).collect();
    let item = Arc::new(Field::new("item", DataType::Float64, false));
    let width = i32::try_from(types).expect("at most 256 cell types");
    let fractions = FixedSizeListArray::try_new(item.clone(), width, Arc::new(Float64Array::from(fractions)), None)
        .map_err(|source| TableError::Arrow { path: out.into(), source })?;
    fields.push(Field::new("fractions", DataType::FixedSizeList(item.clone(), width), false));
    columns.push(Arc::new(fractions));
    // The whole K×K adhesion matrix, row-major: the other types' entries of a K > 2 sweep,
    // which j_bb, j_oo and j_bo do not show.
    let adhesion: Vec<f64> = models.iter().flat_map(|m| m.adhesion.iter().flatten().copied()).collect();
    let adhesion = FixedSizeListArray::try_new(item.clone(), width * width, Arc::new(Float64Array::from(adhesion)), None)
        .map_err(|source| TableError::Arrow { path: out.into(), source })?;
    fields.push(Field::new("adhesion", DataType::FixedSizeList(item, width * width), false));
    columns.push(Arc::new(adhesion));
    // Null where the run does not proliferate.
    fields.push(Field::new("cycle_steps", DataType::UInt64, true));
    columns.push(Arc::new(UInt64Array::from(models.iter().map(|m| m.proliferation.as_ref().map(|p| p.cycle_steps)).collect::<Vec<_>>())));
    fields.push(Field::new("label", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(pipeline.points.iter().map(|p| p.label()).collect::<Vec<_>>())));
    for (role, values) in paths {
        fields.push(Field::new(format!("{role}_path"), DataType::Utf8, false));
        columns.push(Arc::new(StringArray::from(values)));
    }
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns).map_err(|source| TableError::Arrow { path: out.into(), source })?;
    table::write_parquet(out, &batch, &crate::stage::footer(&catalog.preimage, Some(catalog.key)))
}
