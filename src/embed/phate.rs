//! PHATE (Moon et al. 2019), following the `phate` package's steps with dense matrices (the
//! pipeline has ~1,500 rows, below phate's 2,000-point landmarking threshold, so the package also
//! works on the full n × n operator there):
//!
//! 1. PCA to `n_pca` (100) dimensions when the data is wider (graphtools' `n_pca`);
//! 2. α-decaying kernel `K_ij = exp(-(d_ij / ε_i)^decay)`, `ε_i` the distance to the `knn`-th
//!    neighbour, entries below 1e-4 dropped, symmetrised as `(K + K^T) / 2`;
//! 3. Markov operator `P = D^{-1} K`;
//! 4. `t` at the knee of the von Neumann entropy of `P`'s singular values for t = 0..t_max
//!    (phate's `find_knee_point`, reproduced exactly), unless given;
//! 5. log potential `-ln(P^t + 1e-7)` and Euclidean distances between its rows;
//! 6. classical MDS, refined by metric MDS (SMACOF).
//!
//! Written here rather than through `manifolds-rs`, whose PHATE is not bit-identical across thread
//! counts. Differences from the package: phate's default metric-MDS solver is SGD (`mds_solver =
//! "sgd"`), this uses SMACOF (the package's other solver, and the paper's), and phate finally
//! Procrustes-aligns and rescales the result to its classical MDS; the output here is the SMACOF
//! layout itself (centred, in potential-distance units). Seed-free, and its parallel parts split
//! independent work, so the output is bit-identical across thread counts.

use super::linalg::{matmul_par, mul, pairwise_sq_dists, pairwise_sq_dists_mat, singular_values, sym_eigen};
use super::pca::{PcaParams, PcaSolver, pca};
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::Mat;
use faer::linalg::matmul::matmul;
use serde::{Deserialize, Serialize};

/// PHATE options; defaults are the `phate` package's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhateParams {
    /// Neighbour whose distance sets each point's kernel bandwidth, self excluded (default 5).
    pub knn: usize,
    /// Exponent α of the kernel (default 40, > 0).
    pub decay: f64,
    /// Diffusion time; `None` (default) picks it at the knee of the von Neumann entropy.
    pub t: Option<usize>,
    /// Largest `t` tried by the automatic choice (default 100, at least 3).
    pub t_max: usize,
    /// Reduce wider data to this many principal components first (default 100); `None` keeps it.
    pub n_pca: Option<usize>,
    /// SMACOF iterations at most (default 300).
    pub mds_max_iter: usize,
    /// SMACOF stops when the stress falls by less than this fraction in one iteration (default 1e-6).
    pub mds_tolerance: f64,
}

impl Default for PhateParams {
    fn default() -> Self {
        Self { knn: 5, decay: 40.0, t: None, t_max: 100, n_pca: Some(100), mds_max_iter: 300, mds_tolerance: 1e-6 }
    }
}

/// graphtools' threshold below which kernel entries are dropped.
const KERNEL_THRESHOLD: f64 = 1e-4;
/// phate's offset inside the log potential, which keeps it finite where `P^t` is 0.
const POTENTIAL_OFFSET: f64 = 1e-7;

/// Embeds `x` into `dims` dimensions with PHATE.
pub fn phate(x: &Matrix, dims: usize, params: &PhateParams) -> Result<Embedding, EmbedError> {
    x.validate()?;
    let n = x.rows;
    check_params(params, n, dims)?;

    let reduced_to = params.n_pca.filter(|&m| m > 0 && m < n.min(x.cols));
    let sq = match reduced_to {
        Some(m) => {
            // Exact, so that PHATE's output does not depend on a seed.
            let fit = pca(x, m, &PcaParams { solver: PcaSolver::Full, ..PcaParams::default() }, 0)?;
            pairwise_sq_dists_mat(Mat::from_fn(n, m, |i, k| fit.scores[i * m + k]).as_ref())
        }
        None => pairwise_sq_dists(x),
    };
    let diffusion = diffusion_operator(&sq, params.knn, params.decay);

    let (t, entropy) = match params.t {
        Some(t) => (t, Vec::new()),
        None => {
            let singular = singular_values(diffusion.as_ref(), "PHATE von Neumann entropy")?;
            let entropy = von_neumann_entropy(&singular, params.t_max);
            // A knee at 0 would mean no diffusion at all (P^0 = I); one step is the least that
            // makes the potential depend on the data.
            (find_knee_point(&entropy).max(1), entropy)
        }
    };
    let diffused = matrix_power(&diffusion, t);
    let potential = Mat::from_fn(n, n, |i, j| -(diffused[(i, j)] + POTENTIAL_OFFSET).ln());
    let target = pairwise_sq_dists_mat(potential.as_ref());
    let target = Mat::from_fn(n, n, |i, j| target[(i, j)].sqrt());

    let init = classical_mds(&target, dims)?;
    let (layout, stress, iterations) = smacof(&target, init, params.mds_max_iter, params.mds_tolerance);
    Ok(Embedding {
        rows: n,
        dims,
        data: (0..n).flat_map(|i| (0..dims).map(move |k| (i, k))).map(|(i, k)| layout[(i, k)] as f32).collect(),
        info: serde_json::json!({
            "t": t, "t_automatic": params.t.is_none(), "von_neumann_entropy": entropy,
            "n_pca": reduced_to, "mds_stress": stress, "mds_iterations": iterations,
        }),
    })
}

pub(super) fn check_params(p: &PhateParams, n: usize, dims: usize) -> Result<(), EmbedError> {
    if p.knn == 0 || p.knn >= n {
        return Err(invalid("knn", p.knn, format!("1..={} (rows - 1)", n.saturating_sub(1))));
    }
    if !(p.decay > 0.0 && p.decay.is_finite()) {
        return Err(invalid("decay", p.decay, "> 0"));
    }
    if p.t == Some(0) {
        return Err(invalid("t", 0, "≥ 1, or null for the automatic choice"));
    }
    if p.t_max < 3 {
        return Err(invalid("t_max", p.t_max, "≥ 3 (the knee needs three points)"));
    }
    if p.mds_max_iter == 0 {
        return Err(invalid("mds_max_iter", 0, "≥ 1"));
    }
    if !(p.mds_tolerance >= 0.0 && p.mds_tolerance.is_finite()) {
        return Err(invalid("mds_tolerance", p.mds_tolerance, "≥ 0"));
    }
    if dims >= n {
        return Err(invalid("dims", dims, format!("1..={} (rows - 1)", n.saturating_sub(1))));
    }
    Ok(())
}

/// Row-stochastic `P = D^{-1} (K + K^T) / 2` of the α-decaying kernel on squared distances `sq`.
fn diffusion_operator(sq: &Mat<f64>, knn: usize, decay: f64) -> Mat<f64> {
    let n = sq.nrows();
    let mut row = Vec::with_capacity(n);
    let bandwidth: Vec<f64> = (0..n)
        .map(|i| {
            row.clear();
            row.extend((0..n).filter(|&j| j != i).map(|j| sq[(i, j)]));
            // knn-th nearest other point (graphtools searches knn + 1 including the point itself).
            let (_, kth, _) = row.select_nth_unstable_by(knn - 1, f64::total_cmp);
            kth.sqrt().max(f64::EPSILON)
        })
        .collect();
    let kernel = |i: usize, j: usize| {
        let k = (-(sq[(i, j)].sqrt() / bandwidth[i]).powf(decay)).exp();
        if k >= KERNEL_THRESHOLD { k } else { 0.0 }
    };
    let mut p = Mat::from_fn(n, n, |i, j| 0.5 * (kernel(i, j) + kernel(j, i)));
    for i in 0..n {
        let total: f64 = (0..n).map(|j| p[(i, j)]).sum();
        (0..n).for_each(|j| p[(i, j)] /= total);
    }
    p
}

/// phate's `compute_von_neumann_entropy`: entry `i` is the Shannon entropy of the normalised
/// singular values raised to the power `i + 1`.
fn von_neumann_entropy(singular: &[f64], t_max: usize) -> Vec<f64> {
    let mut powered = singular.to_vec();
    let mut entropy = Vec::with_capacity(t_max);
    for _ in 0..t_max {
        let total: f64 = powered.iter().sum();
        entropy.push(-powered.iter().map(|v| v / total + f64::EPSILON).map(|p| p * p.ln()).sum::<f64>());
        powered.iter_mut().zip(singular).for_each(|(v, s)| *v *= s);
    }
    entropy
}

/// phate's `find_knee_point` with x = 0..len: the breakpoint minimising the summed absolute
/// residuals of two least-squares lines, one through the points up to it, one from it on.
fn find_knee_point(y: &[f64]) -> usize {
    let len = y.len();
    let x: Vec<f64> = (0..len).map(|i| i as f64).collect();
    // Line through the first (m + 2) points for forward[m], the last (m + 2) for backward.
    let fits = |xs: &[f64], ys: &[f64]| -> Vec<(f64, f64)> {
        let (mut sx, mut sy, mut sxy, mut sxx) = (xs[0], ys[0], xs[0] * ys[0], xs[0] * xs[0]);
        (1..len)
            .map(|m| {
                sx += xs[m];
                sy += ys[m];
                sxy += xs[m] * ys[m];
                sxx += xs[m] * xs[m];
                let count = (m + 1) as f64;
                let det = count * sxx - sx * sx;
                ((count * sxy - sx * sy) / det, -(sx * sxy - sxx * sy) / det)
            })
            .collect()
    };
    let forward = fits(&x, y);
    let (rx, ry): (Vec<f64>, Vec<f64>) = (x.iter().rev().copied().collect(), y.iter().rev().copied().collect());
    let mut backward = fits(&rx, &ry);
    backward.reverse();
    let mut best = (f64::INFINITY, 1);
    for breakpoint in 1..len - 1 {
        let (mf, bf) = forward[breakpoint - 1];
        let (mb, bb) = backward[breakpoint - 1];
        let error: f64 =
            (0..=breakpoint).map(|i| (mf * x[i] + bf - y[i]).abs()).sum::<f64>() + (breakpoint..len).map(|i| (mb * x[i] + bb - y[i]).abs()).sum::<f64>();
        // numpy's argmin keeps the first minimum; NaN errors never win here.
        if error < best.0 {
            best = (error, breakpoint);
        }
    }
    best.1
}

/// `p^t` by repeated squaring.
fn matrix_power(p: &Mat<f64>, mut t: usize) -> Mat<f64> {
    let mut result: Option<Mat<f64>> = None;
    let mut base = p.clone();
    loop {
        if t & 1 == 1 {
            result = Some(match result {
                None => base.clone(),
                Some(r) => mul(r.as_ref(), base.as_ref()),
            });
        }
        t >>= 1;
        if t == 0 {
            break;
        }
        base = mul(base.as_ref(), base.as_ref());
    }
    result.unwrap_or_else(|| Mat::identity(p.nrows(), p.ncols()))
}

/// Classical MDS: the top eigenvectors of `-½ J D² J`, scaled by the square roots of their
/// (non-negative parts of) eigenvalues.
fn classical_mds(dist: &Mat<f64>, dims: usize) -> Result<Mat<f64>, EmbedError> {
    let n = dist.nrows();
    let sq = Mat::from_fn(n, n, |i, j| dist[(i, j)] * dist[(i, j)]);
    let row_mean: Vec<f64> = (0..n).map(|i| (0..n).map(|j| sq[(i, j)]).sum::<f64>() / n as f64).collect();
    let grand = row_mean.iter().sum::<f64>() / n as f64;
    let b = Mat::from_fn(n, n, |i, j| -0.5 * (sq[(i, j)] - row_mean[i] - row_mean[j] + grand));
    let (values, vectors) = sym_eigen(b.as_ref(), "PHATE classical MDS")?;
    Ok(Mat::from_fn(n, dims, |i, k| {
        let top = n - 1 - k;
        vectors[(i, top)] * values[top].max(0.0).sqrt()
    }))
}

/// Metric MDS by SMACOF (Guttman transform, unit weights) from `init`. Returns the layout, its raw
/// stress `Σ_{i<j} (d_ij - δ_ij)²` and the iterations run.
///
/// The n × n update matrix is filled column by column in parallel (each column independently, the
/// per-column stresses summed in order afterwards), so the result does not depend on the thread count.
fn smacof(target: &Mat<f64>, init: Mat<f64>, max_iter: usize, tolerance: f64) -> (Mat<f64>, f64, usize) {
    use rayon::prelude::*;
    let n = target.nrows();
    let mut layout = init;
    let mut previous = f64::INFINITY;
    let mut stress = f64::INFINITY;
    // Column-major n × n Guttman matrix B(X), reused across iterations.
    let mut b = vec![0.0f64; n * n];
    let mut column_stress = vec![0.0f64; n];
    let mut iterations = 0;
    while iterations < max_iter {
        iterations += 1;
        let gram = mul(layout.as_ref(), layout.transpose());
        let norms: Vec<f64> = (0..n).map(|i| gram[(i, i)]).collect();
        b.par_chunks_mut(n).zip(column_stress.par_iter_mut()).enumerate().for_each(|(j, (column, col_stress))| {
            // target and gram are symmetric, so their column j is row j; faer columns are contiguous.
            let (delta_j, gram_j) = (target.col_as_slice(j), gram.col_as_slice(j));
            let mut diagonal = 0.0;
            let mut partial = 0.0;
            for (i, slot) in column.iter_mut().enumerate() {
                if i == j {
                    continue;
                }
                let d = (norms[i] + norms[j] - 2.0 * gram_j[i]).max(0.0).sqrt();
                if i > j {
                    partial += (d - delta_j[i]).powi(2);
                }
                let v = if d > 0.0 { -delta_j[i] / d } else { 0.0 };
                *slot = v;
                diagonal -= v;
            }
            column[j] = diagonal;
            *col_stress = partial;
        });
        stress = column_stress.iter().sum();
        let b_mat = faer::MatRef::from_column_major_slice(&b, n, n);
        let mut next = Mat::<f64>::zeros(n, layout.ncols());
        matmul(next.as_mut(), faer::Accum::Replace, b_mat, layout.as_ref(), 1.0 / n as f64, matmul_par());
        layout = next;
        if previous.is_finite() && previous - stress <= tolerance * previous {
            break;
        }
        previous = stress;
    }
    (layout, stress, iterations)
}
