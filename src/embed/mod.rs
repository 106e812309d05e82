//! Dimensionality reduction of feature matrices: none, PCA, UMAP, PHATE and a dense autoencoder.
//!
//! The paper reduces each (cell-type subset × homology dimension) feature block on its own to `d`
//! dimensions (default 20) and concatenates the reduced blocks ("3 × 20 × 2"); [`embed_blocks`]
//! does exactly that, [`embed`] reduces one matrix (e.g. the whole feature set to 2-d for plots).
//!
//! Determinism: every method is a pure function of (input, method, dims, seed). The stochastic
//! parts (UMAP's SGD, the autoencoder's initialisation and shuffling, the randomised PCA solver's
//! Gaussian test matrix) run sequentially on a seeded ChaCha stream, faer's decompositions run sequentially and its matrix products split
//! only the output among threads, so the output is bit-identical whatever the rayon thread count
//! (the tests check 1 against 2 threads).
//!
//! Preprocessing ([`Preprocess`], [`preprocess`]) is a separate step so the pipeline can record
//! it next to the method in the artifact.

mod autoencoder;
mod linalg;
mod pca;
mod phate;
mod umap;

pub use autoencoder::{AeParams, Snapshot, autoencoder, autoencoder_with_snapshots};
pub use pca::{PcaFit, PcaParams, PcaSolver, pca};
pub use phate::{PhateParams, phate};
pub use umap::{UmapParams, find_ab_params, umap};

use serde::{Deserialize, Serialize};

/// A dense row-major matrix: one row per simulation, one column per feature.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    pub rows: usize,
    pub cols: usize,
    /// `rows * cols` values, row after row.
    pub data: Vec<f32>,
}

impl Matrix {
    /// Wraps row-major data, checking that its length is `rows * cols`.
    pub fn new(rows: usize, cols: usize, data: Vec<f32>) -> Result<Self, EmbedError> {
        if rows.checked_mul(cols) != Some(data.len()) {
            return Err(EmbedError::ShapeMismatch { rows, cols, len: data.len() });
        }
        Ok(Self { rows, cols, data })
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[f32] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// Checks the shape and that every value is finite; every method starts with this.
    fn validate(&self) -> Result<(), EmbedError> {
        if self.rows.checked_mul(self.cols) != Some(self.data.len()) {
            return Err(EmbedError::ShapeMismatch { rows: self.rows, cols: self.cols, len: self.data.len() });
        }
        if self.rows == 0 || self.cols == 0 {
            return Err(EmbedError::Empty { rows: self.rows, cols: self.cols });
        }
        if let Some(pos) = self.data.iter().position(|v| !v.is_finite()) {
            return Err(EmbedError::NonFinite { row: pos / self.cols, col: pos % self.cols });
        }
        Ok(())
    }
}

/// The reduction to apply. Serialised with a `method` tag, e.g. `{"method": "umap", "n_neighbors": 30}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum Method {
    /// The raw features, unchanged (the paper's "N/A" rows); `dims` is ignored. A struct variant
    /// with no fields rather than a unit variant, so that `deny_unknown_fields` refuses a stray
    /// key under `- method: none` as it does under every other method (serde ignores extra keys
    /// of a unit variant); it serialises the same, `{"method": "none"}`, so keys do not change.
    None {},
    Pca(PcaParams),
    Umap(UmapParams),
    Phate(PhateParams),
    Autoencoder(AeParams),
}

impl Method {
    /// The checks of `self` that need only the number of rows: what [`embed`] would refuse in any
    /// matrix of `rows` rows (the column count, known only from the features, is checked there).
    /// The pipeline calls this before any simulation runs.
    pub fn check_rows(&self, rows: usize, dims: usize) -> Result<(), EmbedError> {
        if !matches!(self, Method::None {}) && dims == 0 {
            return Err(invalid("dims", dims, "≥ 1"));
        }
        match self {
            Method::None {} => Ok(()),
            Method::Pca(p) => pca::check_params(p, rows, dims),
            Method::Umap(p) => umap::check_params(p, rows, dims),
            Method::Phate(p) => phate::check_params(p, rows, dims),
            Method::Autoencoder(p) => autoencoder::check_params(p, rows),
        }
    }

    /// The method's tag, as results tables and keys name it.
    pub fn name(&self) -> &'static str {
        match self {
            Method::None {} => "none",
            Method::Pca(_) => "pca",
            Method::Umap(_) => "umap",
            Method::Phate(_) => "phate",
            Method::Autoencoder(_) => "autoencoder",
        }
    }
}

/// Per-value preprocessing applied before the reduction, in the order listed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Preprocess {
    /// Divide each row by its largest absolute value (the paper's per-image max normalisation for
    /// proliferating runs; apply it per block so that each row of a block is one image). All-zero
    /// rows are left as they are.
    pub normalise_max: bool,
    /// Replace each value `v` by `ln(1 + v)`; needs every value > -1.
    pub log1p: bool,
    /// Centre each column and divide by its population standard deviation (sklearn's
    /// `StandardScaler`); constant columns are only centred.
    pub standardise: bool,
}

/// The reduced data: `rows × dims`, row-major, plus method-specific information.
#[derive(Clone, Debug, PartialEq)]
pub struct Embedding {
    pub rows: usize,
    pub dims: usize,
    pub data: Vec<f32>,
    /// What the method learnt or chose: PCA's explained variance, PHATE's `t`, the
    /// autoencoder's training curve, UMAP's `a`/`b`…; for [`embed_blocks`] an array, one per block.
    pub info: serde_json::Value,
}

/// Everything that can go wrong in this module; each message names the offending value.
#[derive(Debug, thiserror::Error)]
pub enum EmbedError {
    #[error("matrix data has {len} values but rows × cols = {rows} × {cols}")]
    ShapeMismatch { rows: usize, cols: usize, len: usize },
    #[error("matrix is empty ({rows} rows × {cols} cols); at least one row and one column are needed")]
    Empty { rows: usize, cols: usize },
    #[error("matrix value at row {row}, col {col} is not finite")]
    NonFinite { row: usize, col: usize },
    #[error("log1p needs values > -1, but row {row}, col {col} holds {value}")]
    Log1pDomain { row: usize, col: usize, value: f32 },
    #[error("parameter `{field}` = {value} is out of range: allowed {allowed}")]
    InvalidParam { field: &'static str, value: String, allowed: String },
    #[error("no blocks given to embed_blocks; at least one is needed")]
    NoBlocks,
    #[error("block {block} has {rows} rows but block 0 has {expected}; all blocks must have one row per simulation")]
    BlockRows { block: usize, rows: usize, expected: usize },
    #[error("linear algebra failed in {context}: {message}")]
    Decomposition { context: &'static str, message: String },
}

/// Shorthand for the out-of-range error.
pub(crate) fn invalid(field: &'static str, value: impl std::fmt::Display, allowed: impl Into<String>) -> EmbedError {
    EmbedError::InvalidParam { field, value: value.to_string(), allowed: allowed.into() }
}

/// Applies `p` to a copy of `x` (see [`Preprocess`] for the order).
pub fn preprocess(x: &Matrix, p: &Preprocess) -> Result<Matrix, EmbedError> {
    x.validate()?;
    let mut out = x.clone();
    let cols = out.cols;
    if p.normalise_max {
        for row in out.data.chunks_mut(cols) {
            let max = row.iter().fold(0.0f32, |m, v| m.max(v.abs()));
            if max > 0.0 {
                row.iter_mut().for_each(|v| *v /= max);
            }
        }
    }
    if p.log1p {
        if let Some(pos) = out.data.iter().position(|&v| v <= -1.0) {
            return Err(EmbedError::Log1pDomain { row: pos / cols, col: pos % cols, value: out.data[pos] });
        }
        out.data.iter_mut().for_each(|v| *v = v.ln_1p());
    }
    if p.standardise {
        let means = linalg::column_means(&out);
        let mut var = vec![0.0f64; cols];
        for row in out.data.chunks(cols) {
            for ((s, &v), m) in var.iter_mut().zip(row).zip(&means) {
                let d = v as f64 - m;
                *s += d * d;
            }
        }
        let scale: Vec<f64> = var
            .iter()
            .map(|s| {
                let sd = (s / out.rows as f64).sqrt();
                if sd > 0.0 { 1.0 / sd } else { 1.0 }
            })
            .collect();
        for row in out.data.chunks_mut(cols) {
            for ((v, m), s) in row.iter_mut().zip(&means).zip(&scale) {
                *v = ((*v as f64 - m) * s) as f32;
            }
        }
    }
    Ok(out)
}

/// Reduces `x` to `dims` dimensions with `method`; `seed` drives every random choice.
pub fn embed(x: &Matrix, method: &Method, dims: usize, seed: u64) -> Result<Embedding, EmbedError> {
    x.validate()?;
    method.check_rows(x.rows, dims)?;
    match method {
        Method::None {} => Ok(Embedding { rows: x.rows, dims: x.cols, data: x.data.clone(), info: serde_json::json!({}) }),
        Method::Pca(p) => Ok(pca(x, dims, p, seed)?.into_embedding()),
        Method::Umap(p) => umap(x, dims, p, seed),
        Method::Phate(p) => phate(x, dims, p),
        Method::Autoencoder(p) => autoencoder(x, dims, p, seed),
    }
}

/// Reduces each block alone to `dims_per_block` dimensions and concatenates the results column-wise,
/// in block order. Block `b` uses seed `seed + b` so that identical blocks still get independent
/// random streams. `info` is an array with one entry per block.
pub fn embed_blocks(blocks: &[Matrix], method: &Method, dims_per_block: usize, seed: u64) -> Result<Embedding, EmbedError> {
    let first = blocks.first().ok_or(EmbedError::NoBlocks)?;
    if let Some((block, b)) = blocks.iter().enumerate().find(|(_, b)| b.rows != first.rows) {
        return Err(EmbedError::BlockRows { block, rows: b.rows, expected: first.rows });
    }
    let parts = blocks.iter().enumerate().map(|(b, x)| embed(x, method, dims_per_block, seed.wrapping_add(b as u64))).collect::<Result<Vec<_>, _>>()?;
    let dims: usize = parts.iter().map(|e| e.dims).sum();
    let mut data = Vec::with_capacity(first.rows * dims);
    for i in 0..first.rows {
        for e in &parts {
            data.extend_from_slice(&e.data[i * e.dims..(i + 1) * e.dims]);
        }
    }
    let info = serde_json::Value::Array(parts.into_iter().map(|e| e.info).collect());
    Ok(Embedding { rows: first.rows, dims, data, info })
}
