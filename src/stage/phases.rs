//! The `phases` stage: the objective annotator ([`crate::phases`]) on each simulation's final
//! frame. Output: one row per simulation, `sim`, `phase` (the paper's i–xv), `reason` (the
//! decisive measures, in words), then every measure as a Float64 column, so a user can see why
//! a simulation got its name, and re-threshold in Polars.

use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::phases::{PhaseParams, classify, measure};
use crate::stage::diagrams::{FrameSelection, frames};
use crate::table::{self, Table};

/// Bump when the phases of the same positions and parameters change.
pub const VERSION: u32 = 1;

/// Parameters of a `phases` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhasesParams {
    /// Half-width L of the periodic box [-L, L)² the positions live in.
    pub half_width: f64,
    /// The annotator's thresholds (pipeline.yaml's `phases:` section).
    pub annotator: PhaseParams,
}

/// Names the phase of the final frame of every simulation in `positions`.
pub fn phases(positions: &Table, params: &PhasesParams) -> Result<RecordBatch, StageError> {
    let error = |e: crate::phases::PhasesError| StageError::Params { stage: "phases".into(), message: e.to_string() };
    params.annotator.validate().map_err(error)?;
    let (mut sims, mut names, mut reasons) = (Vec::new(), Vec::new(), Vec::new());
    let mut measures: Vec<serde_json::Map<String, serde_json::Value>> = Vec::new();
    for cloud in frames(positions, &FrameSelection::Final)? {
        let points: Vec<[f64; 2]> = cloud.points.iter().map(|p| p.0).collect();
        let types: Vec<u8> = cloud.points.iter().map(|p| p.1).collect();
        let measured = measure(&points, &types, params.half_width, &params.annotator).map_err(|e| StageError::Input { path: positions.path.clone(), message: format!("{}: {e}", cloud.sim) })?;
        let named = classify(&measured, &params.annotator);
        sims.push(cloud.sim);
        names.push(named.phase.as_str().to_string());
        reasons.push(named.reason);
        match serde_json::to_value(&measured).map_err(|e| StageError::Params { stage: "phases".into(), message: e.to_string() })? {
            serde_json::Value::Object(map) => measures.push(map),
            other => return Err(StageError::Params { stage: "phases".into(), message: format!("measures serialise to {other}, not an object") }),
        }
    }
    let mut fields = vec![Field::new("sim", DataType::Utf8, false), Field::new("phase", DataType::Utf8, false), Field::new("reason", DataType::Utf8, false)];
    let mut columns: Vec<ArrayRef> = vec![Arc::new(StringArray::from(sims)), Arc::new(StringArray::from(names)), Arc::new(StringArray::from(reasons))];
    if let Some(first) = measures.first() {
        for name in first.keys() {
            let values: Vec<f64> = measures.iter().map(|m| m.get(name).and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN)).collect();
            fields.push(Field::new(name, DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from(values)));
        }
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// Runs a phases task file from the driver.
pub fn run_task(task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let params: PhasesParams = task.params(super::StageKind::Phases)?;
    let batch = phases(&Table::read(&task.input("positions")?.path)?, &params)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}
