//! The `svm` stage: the paper's supervised check (Note S1, Tables S7–S8), cross-validated
//! RBF SVM accuracy on the labelled simulations.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::score::Combination;
use super::{StageError, StageKind, TaskSpec};
use crate::labels::phase_order;
use crate::table::{self, Table};

pub const VERSION: u32 = 1;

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
    let phase_of: BTreeMap<String, Option<String>> = labels.string_column("sim")?.into_iter().zip(labels.nullable_string_column("phase")?).collect();
    let mut names: Vec<String> = phase_of.values().flatten().cloned().collect();
    names.sort_by_key(|p| phase_order(p));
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
        let result = crate::score::cross_validate_svm(&x, &y, &svm_params, folds, params.seed, &adjacent)?;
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

/// Runs an `svm` task file from the driver.
pub fn run_task(task: &TaskSpec, out: &Path) -> Result<(), StageError> {
    let batch = svm(&Table::read(&task.input("embedding")?.path)?, &Table::read(&task.input("labels")?.path)?, &task.params(StageKind::Svm)?)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}
