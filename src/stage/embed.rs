//! The `embed` stage: each feature block reduced on its own (or all together for the report's
//! 2-d scatter plots) and the results concatenated, one row per simulation.

use std::path::Path;
use std::sync::Arc;

use arrow_array::{Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::{StageError, StageKind, TaskSpec};
use crate::embed::{Matrix, Method, Preprocess, embed_blocks, preprocess};
use crate::table::{self, Table};

/// Bump when the embedding of the same input and parameters changes. 2: the autoencoder's Adam
/// update in PyTorch's form (one square root, one division) and its sums in 16 partial sums.
pub const VERSION: u32 = 2;

/// The footer key holding the reduction's name and each block's fit diagnostics.
pub const META_INFO: &str = "celltopo.info";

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
                return Err(StageError::Input {
                    path: path.to_path_buf(),
                    message: format!("expected one row of subset {:?}, found {}", block.subset, rows.len()),
                });
            };
            let (width, values) = table.finite_vector_column(&block.column)?;
            if matrix.rows > 0 && matrix.cols != width {
                return Err(StageError::Input {
                    path: path.to_path_buf(),
                    message: format!("{} has width {width}, the other simulations' {}", block.column, matrix.cols),
                });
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
    let mut prepared: Vec<Matrix> = blocks.iter().map(|b| preprocess(b, &params.preprocess)).collect::<Result<_, _>>()?;
    if params.joint {
        prepared = vec![concatenate_columns(&prepared)];
    }
    let embedding = embed_blocks(&prepared, &params.reduction, params.dims, params.seed)?;
    let vectors = table::vector_array(embedding.dims, embedding.data)?;
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("embedding", vectors.data_type().clone(), false)]);
    let info = serde_json::json!({"method": params.reduction.name(), "blocks": embedding.info});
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

/// Runs an `embed` task file from the driver.
pub fn run_task(task: &TaskSpec, out: &Path) -> Result<(), StageError> {
    let inputs: Vec<&Path> = task.inputs.iter().filter(|i| i.role == "features").map(|i| i.path.as_path()).collect();
    let (batch, info) = embed(&inputs, &task.params(StageKind::Embed)?)?;
    let mut footer = task.footer();
    footer.insert(META_INFO.into(), info.to_string());
    table::write_parquet(out, &batch, &footer)?;
    Ok(())
}
