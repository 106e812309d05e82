//! PCA, exact or randomised.
//!
//! Both solvers are written here on faer rather than through a crate: each is a few products and
//! one small decomposition, and writing them lets us avoid copying wide inputs (1,536 × 60,600)
//! into f64.
//!
//! - **Exact** (`full`): the eigenproblem of `Xc^T Xc` (p × p), or, when `p > n`, of `Xc Xc^T`
//!   (n × n), whose eigenvectors `U` give `V = Xc^T U / s`. Compared with sklearn's
//!   `svd_solver="full"` in the tests.
//! - **Randomised** (`randomized`): the range finder of Halko, Martinsson & Tropp (2011,
//!   algorithms 4.3/4.4), as sklearn's `svd_solver="randomized"` uses it: a Gaussian test matrix
//!   `Ω` (p × (k + oversamples)) from a seeded ChaCha8 stream, `Y = Xc Ω`, then `n_iter` power
//!   iterations `Y ← Xc (Xc^T Y)` with a thin QR after every product (sklearn uses LU inside the
//!   loop; QR costs the same here, m × 30 matrices, and is the more accurate normaliser), a last
//!   QR `Q`, and the SVD of the small `Q^T Xc`.
//!
//!   Precision: the power iterations only have to find the subspace, so their products run in
//!   f32 straight on the input (no f64 or centred copy; the centring is applied as a rank-one
//!   correction, `Xc B = X B - 1 (mean^T B)`), while the QRs run in f64. The final projection
//!   `Q^T Xc` runs in f64 over centred column chunks, so the singular values are the exact
//!   Rayleigh–Ritz values of the subspace found: a subspace error `δ` costs only `O(δ²)` in the
//!   explained variance, which is why the tests can ask for 1e-6 relative agreement with sklearn's
//!   exact values. The one input this suits badly is one whose column means exceed its spread by
//!   many orders of magnitude (offset energy ≳ 1e8 × the centred energy), where the f32
//!   products of the uncentred data lose the signal; centre such data first, or use `full`.
//!
//! Sign convention for both (sklearn ≥ 1.5, `svd_flip(u_based_decision=False)`): each component's
//! entry of largest absolute value is positive.

use super::linalg::{CHUNK_COLS, centred_columns, col_gram, column_means, mul, row_gram, sym_eigen, thin_q, thin_svd};
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which decomposition PCA uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PcaSolver {
    /// sklearn's (≥ 1.5) `svd_solver="auto"` policy, see [`PcaSolver::resolve`] (the default).
    #[default]
    Auto,
    /// Exact: eigen-decomposition of the smaller Gram matrix.
    Full,
    /// Randomised range finder with power iterations (Halko et al. 2011).
    Randomized,
}

impl PcaSolver {
    /// The solver that runs for `rows × cols` data and `dims` components: `Full` or `Randomized`
    /// as asked, or for `Auto` the choice sklearn ≥ 1.5 makes (`PCA._fit`):
    /// 1. at most 1,000 columns and at least 10 times as many rows: exact (sklearn's
    ///    `covariance_eigh`, which is what our exact solver computes on tall data);
    /// 2. else if `max(rows, cols) ≤ 500`: exact (`full`);
    /// 3. else if `dims < 0.8 · min(rows, cols)`: randomised;
    /// 4. else exact.
    pub fn resolve(self, rows: usize, cols: usize, dims: usize) -> PcaSolver {
        match self {
            PcaSolver::Auto => {
                let tall_and_narrow = cols <= 1000 && rows >= 10 * cols;
                let small = rows.max(cols) <= 500;
                if !tall_and_narrow && !small && (dims as f64) < 0.8 * rows.min(cols) as f64 { PcaSolver::Randomized } else { PcaSolver::Full }
            }
            chosen => chosen,
        }
    }
}

/// PCA options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PcaParams {
    /// Divide each score column by its standard deviation (sklearn's `whiten`); default false.
    pub whiten: bool,
    /// `auto` (default), `full` or `randomized`; see [`PcaSolver`].
    pub solver: PcaSolver,
    /// Randomised solver: extra random directions beyond `dims` (default 10, as sklearn).
    pub n_oversamples: usize,
    /// Randomised solver: power iterations; `null` (default) means sklearn's `auto`, 7 when
    /// `dims < 0.1 · min(rows, cols)`, else 4.
    pub n_iter: Option<usize>,
}

impl Default for PcaParams {
    fn default() -> Self {
        Self { whiten: false, solver: PcaSolver::Auto, n_oversamples: 10, n_iter: None }
    }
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
    /// The solver that ran (`Full` or `Randomized`, never `Auto`).
    pub solver: PcaSolver,
    /// Power iterations of the randomised solver; `None` for the exact one.
    pub n_iter: Option<usize>,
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
                "solver": self.solver,
                "n_iter": self.n_iter,
            }),
        }
    }
}

/// The parameter checks of [`pca`] for a matrix whose rows and columns allow `max_dims`
/// components (`usize::MAX` columns when only the rows are known).
pub(super) fn check_params(params: &PcaParams, max_dims: usize, dims: usize) -> Result<(), EmbedError> {
    if dims == 0 || dims > max_dims {
        return Err(invalid("dims", dims, format!("1..={max_dims} (min of rows and cols)")));
    }
    if params.n_oversamples == 0 {
        return Err(invalid("n_oversamples", 0, "≥ 1"));
    }
    Ok(())
}

/// Fits PCA with `dims` components (at most `min(rows, cols)`) and returns the scores of `x`.
/// `seed` drives the randomised solver's test matrix (the exact solver ignores it).
pub fn pca(x: &Matrix, dims: usize, params: &PcaParams, seed: u64) -> Result<PcaFit, EmbedError> {
    x.validate()?;
    let (n, p) = (x.rows, x.cols);
    let max_dims = n.min(p);
    check_params(params, max_dims, dims)?;
    let mean = column_means(x);
    let solver = params.solver.resolve(n, p, dims);
    let (mut truncated, n_iter) = match solver {
        PcaSolver::Randomized => {
            // sklearn's `iterated_power="auto"`.
            let n_iter = params.n_iter.unwrap_or(if (dims as f64) < 0.1 * max_dims as f64 { 7 } else { 4 });
            (randomized(x, &mean, dims, params.n_oversamples, n_iter, seed)?, Some(n_iter))
        }
        _ => (exact(x, &mean, dims)?, None),
    };
    truncated.flip_signs(n, p, dims);
    let Truncated { singular_values, components, mut scores, total_ss } = truncated;

    let denom = (n.max(2) - 1) as f64;
    let explained_variance: Vec<f64> = singular_values.iter().map(|s| s * s / denom).collect();
    let total_variance = total_ss / denom;
    let explained_variance_ratio: Vec<f64> = explained_variance.iter().map(|v| if total_variance > 0.0 { v / total_variance } else { 0.0 }).collect();
    if params.whiten {
        for k in 0..dims {
            let sd = explained_variance[k].sqrt();
            if sd > 0.0 {
                (0..n).for_each(|i| scores[i * dims + k] /= sd);
            }
        }
    }
    Ok(PcaFit { rows: n, dims, scores, components, explained_variance, explained_variance_ratio, singular_values, mean, solver, n_iter })
}

/// The top of an SVD of `Xc`, before the sign convention is applied.
struct Truncated {
    singular_values: Vec<f64>,
    /// dims × cols, row-major.
    components: Vec<f64>,
    /// rows × dims, row-major (`U diag(s)`).
    scores: Vec<f64>,
    /// Sum of squares of all of `Xc` (the total variance times `n - 1`).
    total_ss: f64,
}

impl Truncated {
    /// Makes each component's largest-|entry| positive, flipping its scores with it.
    fn flip_signs(&mut self, n: usize, p: usize, dims: usize) {
        for k in 0..dims {
            let axis = &mut self.components[k * p..(k + 1) * p];
            let largest = axis.iter().copied().fold(0.0f64, |best, v| if v.abs() > best.abs() { v } else { best });
            if largest < 0.0 {
                axis.iter_mut().for_each(|v| *v = -*v);
                (0..n).for_each(|i| self.scores[i * dims + k] = -self.scores[i * dims + k]);
            }
        }
    }
}

/// Exact: eigen-decomposition of the smaller Gram matrix.
fn exact(x: &Matrix, mean: &[f64], dims: usize) -> Result<Truncated, EmbedError> {
    let (n, p) = (x.rows, x.cols);
    // Both eigenproblems have the same non-zero eigenvalues s², the squared singular values of Xc.
    let use_row_gram = p > n;
    let gram = if use_row_gram { row_gram(x, mean) } else { col_gram(x, mean) };
    let total_ss: f64 = (0..gram.nrows()).map(|i| gram[(i, i)]).sum();
    let (values, vectors) = sym_eigen(gram.as_ref(), "PCA eigen-decomposition")?;
    let m = values.len();
    // Eigenvalues come ascending; the components are the last `dims`, largest first.
    let top: Vec<usize> = (0..dims).map(|k| m - 1 - k).collect();
    let singular_values: Vec<f64> = top.iter().map(|&k| values[k].max(0.0).sqrt()).collect();

    let mut components = vec![0.0f64; dims * p];
    let mut scores = vec![0.0f64; n * dims];
    if use_row_gram {
        let u = Mat::from_fn(n, dims, |i, k| vectors[(i, top[k])]);
        // V = Xc^T U / s, accumulated over column chunks of Xc.
        let xt_u = xt_times(x, mean, &u);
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
        let xc = centred_columns(x, mean, 0, p);
        let xv = mul(xc.as_ref(), v.as_ref());
        for i in 0..n {
            for k in 0..dims {
                scores[i * dims + k] = xv[(i, k)];
            }
        }
    }
    Ok(Truncated { singular_values, components, scores, total_ss })
}

/// `Xc^T u` (cols × u.ncols()) without materialising `Xc` in f64.
fn xt_times(x: &Matrix, mean: &[f64], u: &Mat<f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(x.cols, u.ncols());
    let mut start = 0;
    while start < x.cols {
        let end = (start + CHUNK_COLS).min(x.cols);
        let chunk = centred_columns(x, mean, start, end);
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

/// Randomised: range finder with power iterations, then Rayleigh–Ritz on the subspace found
/// (see the module documentation for the precision of each step).
fn randomized(x: &Matrix, mean: &[f64], dims: usize, n_oversamples: usize, n_iter: usize, seed: u64) -> Result<Truncated, EmbedError> {
    let (n, p) = (x.rows, x.cols);
    let width = (dims + n_oversamples).min(n.min(p));
    let data = MatRef::from_row_major_slice(&x.data, n, p);
    let mean32: Vec<f32> = mean.iter().map(|&m| m as f32).collect();

    // Gaussian test matrix, drawn column after column from one sequential stream (Box–Muller).
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let omega = Mat::<f32>::from_fn(p, width, |_, _| {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
    });
    let mut y = centred_times(data, &mean32, &omega);
    for _ in 0..n_iter {
        let q = to_f32(&thin_q(y));
        let z = centred_transpose_times(data, &mean32, &q);
        let qz = to_f32(&thin_q(z));
        y = centred_times(data, &mean32, &qz);
    }
    let q = thin_q(y);

    // B^T = Xc^T Q (p × width) in f64 over centred column chunks, with the total sum of squares.
    let mut bt = Mat::<f64>::zeros(p, width);
    let mut total_ss = 0.0f64;
    let mut start = 0;
    while start < p {
        let end = (start + CHUNK_COLS).min(p);
        let chunk = centred_columns(x, mean, start, end);
        total_ss += (0..end - start).map(|j| chunk.col_as_slice(j).iter().map(|v| v * v).sum::<f64>()).sum::<f64>();
        matmul(bt.as_mut().subrows_mut(start, end - start), Accum::Replace, chunk.transpose(), q.as_ref(), 1.0, super::linalg::matmul_par());
        start = end;
    }
    // B = Q^T Xc = Ũ Σ V^T, so B^T = V Σ Ũ^T: V are the components and the scores are Q Ũ Σ.
    let (v, singular, u_small) = thin_svd(bt.as_ref(), "randomised PCA's small SVD")?;
    let u = mul(q.as_ref(), u_small.as_ref());
    let singular_values = singular[..dims].to_vec();
    let mut components = vec![0.0f64; dims * p];
    let mut scores = vec![0.0f64; n * dims];
    for k in 0..dims {
        for j in 0..p {
            components[k * p + j] = v[(j, k)];
        }
        for i in 0..n {
            scores[i * dims + k] = u[(i, k)] * singular_values[k];
        }
    }
    Ok(Truncated { singular_values, components, scores, total_ss })
}

fn to_f32(a: &Mat<f64>) -> Mat<f32> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] as f32)
}

/// `Xc b` = `X b - 1 (mean^T b)` (rows × b.ncols()), the product in f32 and the result in f64.
fn centred_times(data: MatRef<'_, f32>, mean: &[f32], b: &Mat<f32>) -> Mat<f64> {
    let mut xb = Mat::<f32>::zeros(data.nrows(), b.ncols());
    matmul(xb.as_mut(), Accum::Replace, data, b.as_ref(), 1.0, super::linalg::matmul_par());
    let offsets: Vec<f64> = (0..b.ncols()).map(|c| b.col_as_slice(c).iter().zip(mean).map(|(&v, &m)| v as f64 * m as f64).sum()).collect();
    Mat::from_fn(data.nrows(), b.ncols(), |i, c| xb[(i, c)] as f64 - offsets[c])
}

/// `Xc^T a` = `X^T a - mean (1^T a)` (cols × a.ncols()), the product in f32 and the result in f64.
fn centred_transpose_times(data: MatRef<'_, f32>, mean: &[f32], a: &Mat<f32>) -> Mat<f64> {
    let mut xta = Mat::<f32>::zeros(data.ncols(), a.ncols());
    matmul(xta.as_mut(), Accum::Replace, data.transpose(), a.as_ref(), 1.0, super::linalg::matmul_par());
    let sums: Vec<f64> = (0..a.ncols()).map(|c| a.col_as_slice(c).iter().map(|&v| v as f64).sum()).collect();
    Mat::from_fn(data.ncols(), a.ncols(), |j, c| xta[(j, c)] as f64 - mean[j] as f64 * sums[c])
}
