//! Exact PCA.
//!
//! Written here on faer rather than through a crate: the decomposition is a few lines, and doing it
//! ourselves lets us pick the cheaper of the two equivalent eigenproblems. For `n` rows and `p`
//! columns, the right singular vectors of the centred data `Xc` are the eigenvectors of `Xc^T Xc`
//! (p × p), or, when `p > n` (60,600 features for 1,536 runs), they follow from the eigenvectors
//! `U` of `Xc Xc^T` (n × n) as `V = Xc^T U / s`. Both are exact (no randomisation), unlike
//! sklearn's default randomised solver for this shape; the fixture compares with sklearn's
//! `svd_solver="full"`.
//!
//! Sign convention (sklearn ≥ 1.5, `svd_flip(u_based_decision=False)`): each component's entry of
//! largest absolute value is positive.

use super::linalg::{col_gram, column_means, mul, row_gram, sym_eigen};
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// PCA options.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PcaParams {
    /// Divide each score column by its standard deviation (sklearn's `whiten`); default false.
    pub whiten: bool,
}

/// A fitted PCA: the scores and what sklearn's `PCA` exposes as attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct PcaFit {
    pub rows: usize,
    pub dims: usize,
    /// rows × dims scores, row-major (whitened if asked).
    pub scores: Vec<f64>,
    /// dims × cols principal axes, row-major (sklearn's `components_`).
    pub components: Vec<f64>,
    /// Variance along each axis, denominator `n - 1` (sklearn's `explained_variance_`).
    pub explained_variance: Vec<f64>,
    /// Share of the total variance along each axis (sklearn's `explained_variance_ratio_`).
    pub explained_variance_ratio: Vec<f64>,
    pub singular_values: Vec<f64>,
    /// Column means that were subtracted.
    pub mean: Vec<f64>,
}

impl PcaFit {
    /// The scores as an [`Embedding`], with the variance figures in `info`.
    pub fn into_embedding(self) -> Embedding {
        Embedding {
            rows: self.rows,
            dims: self.dims,
            data: self.scores.iter().map(|&v| v as f32).collect(),
            info: serde_json::json!({
                "explained_variance": self.explained_variance,
                "explained_variance_ratio": self.explained_variance_ratio,
                "singular_values": self.singular_values,
            }),
        }
    }
}

/// Fits PCA with `dims` components (at most `min(rows, cols)`) and returns the scores of `x`.
pub fn pca(x: &Matrix, dims: usize, params: &PcaParams) -> Result<PcaFit, EmbedError> {
    x.validate()?;
    let (n, p) = (x.rows, x.cols);
    let max_dims = n.min(p);
    if dims == 0 || dims > max_dims {
        return Err(invalid("dims", dims, format!("1..={max_dims} (min of rows and cols)")));
    }
    let mean = column_means(x);
    // Both eigenproblems have the same non-zero eigenvalues s², the squared singular values of Xc.
    let use_row_gram = p > n;
    let gram = if use_row_gram { row_gram(x, &mean) } else { col_gram(x, &mean) };
    let total_ss: f64 = (0..gram.nrows()).map(|i| gram[(i, i)]).sum();
    let (values, vectors) = sym_eigen(gram.as_ref(), "PCA eigen-decomposition")?;
    let m = values.len();
    // Eigenvalues come ascending; the components are the last `dims`, largest first.
    let top: Vec<usize> = (0..dims).map(|k| m - 1 - k).collect();
    let singular_values: Vec<f64> = top.iter().map(|&k| values[k].max(0.0).sqrt()).collect();

    // components: dims × p, scores: n × dims.
    let mut components = vec![0.0f64; dims * p];
    let mut scores = vec![0.0f64; n * dims];
    if use_row_gram {
        let u = Mat::from_fn(n, dims, |i, k| vectors[(i, top[k])]);
        // V = Xc^T U / s, accumulated over column chunks of Xc.
        let xt_u = xt_times(x, &mean, &u);
        for k in 0..dims {
            let s = singular_values[k];
            for j in 0..p {
                components[k * p + j] = if s > 0.0 { xt_u[(j, k)] / s } else { 0.0 };
            }
            for i in 0..n {
                scores[i * dims + k] = u[(i, k)] * s;
            }
        }
    } else {
        let v = Mat::from_fn(p, dims, |j, k| vectors[(j, top[k])]);
        for k in 0..dims {
            for j in 0..p {
                components[k * p + j] = v[(j, k)];
            }
        }
        let xc = super::linalg::centred_columns(x, &mean, 0, p);
        let xv = mul(xc.as_ref(), v.as_ref());
        for i in 0..n {
            for k in 0..dims {
                scores[i * dims + k] = xv[(i, k)];
            }
        }
    }

    for k in 0..dims {
        let axis = &components[k * p..(k + 1) * p];
        let largest = axis.iter().copied().fold(0.0f64, |best, v| if v.abs() > best.abs() { v } else { best });
        if largest < 0.0 {
            components[k * p..(k + 1) * p].iter_mut().for_each(|v| *v = -*v);
            (0..n).for_each(|i| scores[i * dims + k] = -scores[i * dims + k]);
        }
    }

    let denom = (n.max(2) - 1) as f64;
    let explained_variance: Vec<f64> = singular_values.iter().map(|s| s * s / denom).collect();
    let total_variance = total_ss / denom;
    let explained_variance_ratio: Vec<f64> = explained_variance
        .iter()
        .map(|v| if total_variance > 0.0 { v / total_variance } else { 0.0 })
        .collect();
    if params.whiten {
        for k in 0..dims {
            let sd = explained_variance[k].sqrt();
            if sd > 0.0 {
                (0..n).for_each(|i| scores[i * dims + k] /= sd);
            }
        }
    }
    Ok(PcaFit { rows: n, dims, scores, components, explained_variance, explained_variance_ratio, singular_values, mean })
}

/// `Xc^T u` (cols × u.ncols()) without materialising `Xc` in f64.
fn xt_times(x: &Matrix, mean: &[f64], u: &Mat<f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(x.cols, u.ncols());
    let mut start = 0;
    while start < x.cols {
        let end = (start + super::linalg::CHUNK_COLS).min(x.cols);
        let chunk = super::linalg::centred_columns(x, mean, start, end);
        let part = mul(chunk.transpose(), u.as_ref());
        for j in 0..end - start {
            for k in 0..u.ncols() {
                out[(start + j, k)] = part[(j, k)];
            }
        }
        start = end;
    }
    out
}
