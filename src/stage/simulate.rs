//! The `simulate` stage: one simulation of the agent-based model, all its frames as a table.
//!
//! Output columns: `sim` (Utf8), `frame` (UInt32, frame index), `step` (UInt64), `cell` (UInt32,
//! creation order), `cell_type` (UInt8: 0 = blue, 1 = orange, 2, …), `x`, `y` (Float64, wrapped
//! into the periodic box [-L, L)).

use std::sync::Arc;

use arrow_array::{ArrayRef, RecordBatch, StringArray, UInt8Array, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::canonical::Key;
use crate::model::{ModelParams, simulate};

/// Bump when the model's output for the same parameters and seed changes.
pub const VERSION: u32 = 3;

/// The parameters of one simulation task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateParams {
    pub seed: u64,
    pub model: ModelParams,
}

impl SimulateParams {
    /// The simulation's id: a short hash of exactly what determines its trajectory, so that it is
    /// stable when the sweep around it changes (unlike a position in the sweep).
    pub fn sim_id(&self) -> String {
        let value = serde_json::to_value(self).expect("parameters serialise");
        Key::of_value(&value).map(|k| k.short(16)).unwrap_or_else(|_| "invalid".into())
    }
}

/// Derives a simulation's seed from the pipeline seed, its model parameters and its replicate
/// index, so that replicates differ and any parameter change gives an independent stream.
pub fn derive_seed(pipeline_seed: u64, model: &ModelParams, replicate: u32) -> u64 {
    let value = serde_json::json!({"pipeline_seed": pipeline_seed, "model": model, "replicate": replicate});
    Key::of_value(&value).map(|k| k.prefix_u64()).unwrap_or(pipeline_seed)
}

/// Runs the simulation and returns its frames as one table.
pub fn run(params: &SimulateParams, progress: &mut dyn FnMut(u64)) -> Result<RecordBatch, StageError> {
    let trajectory = simulate(&params.model, params.seed, progress)?;
    let rows: usize = trajectory.frames.iter().map(|f| f.x.len()).sum();
    let (mut frame, mut step, mut cell, mut cell_type, mut x, mut y) = (
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
    );
    for (index, f) in trajectory.frames.iter().enumerate() {
        frame.extend(std::iter::repeat_n(index as u32, f.x.len()));
        step.extend(std::iter::repeat_n(f.step, f.x.len()));
        cell.extend(0..f.x.len() as u32);
        cell_type.extend_from_slice(&f.cell_type);
        x.extend_from_slice(&f.x);
        y.extend_from_slice(&f.y);
    }
    let sim = params.sim_id();
    let schema = Schema::new(vec![
        Field::new("sim", DataType::Utf8, false),
        Field::new("frame", DataType::UInt32, false),
        Field::new("step", DataType::UInt64, false),
        Field::new("cell", DataType::UInt32, false),
        Field::new("cell_type", DataType::UInt8, false),
        Field::new("x", DataType::Float64, false),
        Field::new("y", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(vec![sim.as_str(); rows])),
        Arc::new(UInt32Array::from(frame)),
        Arc::new(UInt64Array::from(step)),
        Arc::new(UInt32Array::from(cell)),
        Arc::new(UInt8Array::from(cell_type)),
        Arc::new(arrow_array::Float64Array::from(x)),
        Arc::new(arrow_array::Float64Array::from(y)),
    ];
    Ok(RecordBatch::try_new(Arc::new(schema), columns)?)
}

/// Runs a task file from the driver and writes the artifact to `out`.
pub fn run_task(task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let params: SimulateParams = task.params(super::StageKind::Simulate)?;
    let batch = run(&params, &mut |_| {})?;
    crate::table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}
