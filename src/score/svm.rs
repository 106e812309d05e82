//! RBF soft-margin SVM (C-SVC), one-vs-one, written here because no pure-Rust
//! crate reproduces libsvm (which scikit-learn's `SVC` wraps) closely enough to
//! compare predictions and dual coefficients.
//!
//! What follows libsvm 3.x as bundled in scikit-learn 1.9:
//! * the dual `min ½αᵀQα − eᵀα, 0 ≤ α ≤ C, yᵀα = 0` solved by SMO with the
//!   second-order working-set selection (WSS2, Fan, Chen & Lin 2005), `TAU = 1e-12`,
//!   libsvm's clipping of the two-variable update and its stopping rule
//!   `max violation gap < tol`;
//! * kernel values of the training Gram matrix computed as libsvm does,
//!   `exp(−γ(‖xᵢ‖² + ‖xⱼ‖² − 2xᵢ·xⱼ))`, and stored in single precision (libsvm's
//!   `Qfloat` is `float`), the diagonal kept in double; prediction kernels are
//!   `exp(−γ‖x − s‖²)` in double;
//! * the intercept `b = −ρ`, ρ the mean of `yᵢ∇ᵢ` over free α, or the midpoint of
//!   the feasible interval when no α is free;
//! * one-vs-one over sorted class labels, pair (i, j), i < j, trained on the
//!   samples of class i (+1) then class j (−1) in input order; prediction by votes
//!   (decision > 0 votes for i), ties going to the lowest class index.
//!
//! Deliberate difference: no shrinking heuristic. Shrinking changes only the path,
//! not the optimality condition; tests compare against `SVC(shrinking=False)`
//! (near bit-identical path) and `SVC(shrinking=True)` (sklearn's default: same
//! predictions, dual coefficients within the tolerance).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::ScoreError;

const TAU: f64 = 1e-12;

/// Kernel width of the RBF kernel `exp(−γ‖x − x'‖²)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Gamma {
    /// sklearn's default `gamma="scale"`: `1 / (n_features · Var(X))`, the variance
    /// of all entries of the training matrix (1 if that variance is 0).
    Scale,
    /// A fixed positive γ.
    Value(f64),
}

/// Parameters of the soft-margin RBF SVM.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SvmParams {
    /// Soft-margin penalty C > 0 (the paper uses 0.5, 1 and 2).
    pub c: f64,
    /// RBF kernel width.
    pub gamma: Gamma,
    /// Stopping tolerance on the maximal KKT violation (sklearn's `tol`, 1e-3).
    pub tol: f64,
}

impl Default for SvmParams {
    fn default() -> Self {
        Self { c: 1.0, gamma: Gamma::Scale, tol: 1e-3 }
    }
}

impl SvmParams {
    fn validate(&self) -> Result<(), ScoreError> {
        if !(self.c.is_finite() && self.c > 0.0) {
            return Err(ScoreError::InvalidParameter { name: "c", value: self.c, allowed: "a finite number > 0" });
        }
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(ScoreError::InvalidParameter { name: "tol", value: self.tol, allowed: "a finite number > 0" });
        }
        if let Gamma::Value(gamma) = self.gamma
            && !(gamma.is_finite() && gamma > 0.0)
        {
            return Err(ScoreError::InvalidParameter { name: "gamma", value: gamma, allowed: "a finite number > 0" });
        }
        Ok(())
    }
}

/// One binary sub-model of the one-vs-one scheme.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairModel {
    /// Index into [`SvmModel::classes`] of the positive class (the lower one).
    pub positive: usize,
    /// Index of the negative class.
    pub negative: usize,
    /// Support vectors as (training-row index, αᵢyᵢ), positive class first, each
    /// class in input order: libsvm's dual coefficients for this pair.
    pub dual_coefficients: Vec<(usize, f64)>,
    /// libsvm's ρ; the decision function is `Σ αᵢyᵢK(xᵢ, x) − ρ` (sklearn's
    /// `intercept_` for this pair is −ρ with three or more classes; with two, sklearn negates
    /// both its dual coefficients and its intercept, +ρ).
    pub rho: f64,
}

/// A trained multi-class RBF SVM.
#[derive(Debug, Clone, PartialEq)]
pub struct SvmModel {
    /// Sorted distinct training labels.
    pub classes: Vec<u32>,
    /// The γ used (resolved from [`Gamma::Scale`] on the training data).
    pub gamma: f64,
    /// One sub-model per class pair (i, j), i < j, in the order (0,1), (0,2), …, (1,2), …
    pub pairs: Vec<PairModel>,
    dimension: usize,
    training_rows: LanePacked,
    /// Blocks of `training_rows` holding at least one support vector.
    support_blocks: Vec<usize>,
}

/// Checks a row-major sample matrix: at least one row, equal non-zero dimension,
/// finite values. Returns the dimension.
pub(super) fn validate_matrix(x: &[Vec<f64>]) -> Result<usize, ScoreError> {
    let first = x.first().ok_or(ScoreError::Empty { field: "x" })?;
    let dimension = first.len();
    if dimension == 0 {
        return Err(ScoreError::ZeroDimension);
    }
    for (row, values) in x.iter().enumerate() {
        if values.len() != dimension {
            return Err(ScoreError::RaggedRows { row, expected: dimension, found: values.len() });
        }
        if let Some(column) = values.iter().position(|v| !v.is_finite()) {
            return Err(ScoreError::NonFinite { row, column, value: values[column] });
        }
    }
    Ok(dimension)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |sum, (u, v)| sum + u * v)
}

use crate::lanes::{LANES, LanePacked};

/// Rows (or test points) sharing one pass over the packed training rows.
const TILE: usize = 16;

/// `X.var()` over all entries (population variance, mean first).
fn scale_gamma(x: &[Vec<f64>], dimension: usize) -> f64 {
    let count = (x.len() * dimension) as f64;
    let mean = x.iter().flatten().sum::<f64>() / count;
    let variance = x.iter().flatten().map(|v| (v - mean) * (v - mean)).sum::<f64>() / count;
    if variance == 0.0 { 1.0 } else { 1.0 / (dimension as f64 * variance) }
}

impl SvmModel {
    /// Trains the one-vs-one RBF C-SVC on rows `x` with labels `y` (at least two
    /// distinct labels).
    pub fn fit(x: &[Vec<f64>], y: &[u32], params: &SvmParams) -> Result<Self, ScoreError> {
        Self::fit_with(x, y, params, None)
    }

    /// [`fit`](Self::fit) on rows `rows` (ascending) of the matrix that `products` was computed
    /// from, `x` holding exactly those rows: the Gram matrix comes from the shared products, so
    /// that the folds and penalties of one cross-validation compute them once. The same model,
    /// bit for bit, as `fit(x, y, params)`.
    pub(super) fn fit_rows(products: &PairwiseProducts, rows: &[usize], x: &[Vec<f64>], y: &[u32], params: &SvmParams) -> Result<Self, ScoreError> {
        Self::fit_with(x, y, params, Some((products, rows)))
    }

    fn fit_with(x: &[Vec<f64>], y: &[u32], params: &SvmParams, shared: Option<(&PairwiseProducts, &[usize])>) -> Result<Self, ScoreError> {
        params.validate()?;
        let dimension = validate_matrix(x)?;
        if y.len() != x.len() {
            return Err(ScoreError::LengthMismatch { field: "y", expected: x.len(), found: y.len() });
        }
        let mut classes = y.to_vec();
        classes.sort_unstable();
        classes.dedup();
        if classes.len() < 2 {
            return Err(ScoreError::SingleClass { class: classes[0] });
        }
        let gamma = match params.gamma {
            Gamma::Scale => scale_gamma(x, dimension),
            Gamma::Value(value) => value,
        };
        let gram = match shared {
            Some((products, rows)) => Gram::from_products(products, rows, gamma),
            None => Gram::new(x, gamma),
        };
        let members: Vec<Vec<usize>> = classes.iter().map(|&c| (0..y.len()).filter(|&i| y[i] == c).collect()).collect();

        let class_pairs: Vec<(usize, usize)> = (0..classes.len()).flat_map(|i| (i + 1..classes.len()).map(move |j| (i, j))).collect();
        let pairs = class_pairs
            .par_iter()
            .map(|&(positive, negative)| {
                let rows: Vec<usize> = members[positive].iter().chain(&members[negative]).copied().collect();
                let labels: Vec<f64> = (0..rows.len()).map(|k| if k < members[positive].len() { 1.0 } else { -1.0 }).collect();
                let solution = solve_c_svc(&gram, &rows, &labels, params.c, params.tol)?;
                let dual_coefficients = rows
                    .iter()
                    .zip(&solution.alpha)
                    .zip(&labels)
                    .filter(|&((_, &alpha), _)| alpha > 0.0)
                    .map(|((&row, &alpha), &label)| (row, alpha * label))
                    .collect();
                Ok(PairModel { positive, negative, dual_coefficients, rho: solution.rho })
            })
            .collect::<Result<Vec<_>, ScoreError>>()?;
        let mut support_blocks: Vec<usize> = pairs.iter().flat_map(|p| p.dual_coefficients.iter().map(|&(row, _)| row / LANES)).collect();
        support_blocks.sort_unstable();
        support_blocks.dedup();
        Ok(Self { classes, gamma, pairs, dimension, training_rows: LanePacked::new(x), support_blocks })
    }

    fn check_point(&self, point: &[f64]) -> Result<(), ScoreError> {
        let expected = self.dimension;
        if point.len() != expected {
            return Err(ScoreError::RaggedRows { row: 0, expected, found: point.len() });
        }
        if let Some(column) = point.iter().position(|v| !v.is_finite()) {
            return Err(ScoreError::NonFinite { row: 0, column, value: point[column] });
        }
        Ok(())
    }

    /// One-vs-one decision values of `point`, one per entry of `pairs` (libsvm's
    /// sign: positive favours the pair's lower class; sklearn's
    /// `decision_function_shape="ovo"` for more than two classes).
    pub fn decision_values(&self, point: &[f64]) -> Result<Vec<f64>, ScoreError> {
        Ok(self.decision_values_many(std::slice::from_ref(&point.to_vec()))?.remove(0))
    }

    /// [`decision_values`](Self::decision_values) of many points (parallel over
    /// tiles of points; each tile streams the support vectors once).
    pub fn decision_values_many(&self, points: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, ScoreError> {
        for (row, point) in points.iter().enumerate() {
            self.check_point(point).map_err(|error| match error {
                ScoreError::RaggedRows { expected, found, .. } => ScoreError::RaggedRows { row, expected, found },
                ScoreError::NonFinite { column, value, .. } => ScoreError::NonFinite { row, column, value },
                other => other,
            })?;
        }
        let width = self.training_rows.blocks * LANES;
        let tiles: Vec<Vec<Vec<f64>>> = points
            .par_chunks(TILE)
            .map(|tile| {
                // Kernel values to the support vectors, exp(−γ‖x − s‖²) with each
                // squared distance summed in coordinate order (libsvm's `k_function`).
                let mut kernel = vec![0.0; tile.len() * width];
                for &block in &self.support_blocks {
                    for (p, point) in tile.iter().enumerate() {
                        let sums = self.training_rows.squared_distances(point, block);
                        for (lane, sum) in sums.iter().enumerate() {
                            kernel[p * width + block * LANES + lane] = (-self.gamma * sum).exp();
                        }
                    }
                }
                kernel.chunks(width).map(|kernel_row| self.decisions_from_kernel(kernel_row)).collect()
            })
            .collect();
        Ok(tiles.into_iter().flatten().collect())
    }

    /// Σ αᵢyᵢK(xᵢ, x) − ρ per pair, summed in libsvm's support-vector order.
    fn decisions_from_kernel(&self, kernel: &[f64]) -> Vec<f64> {
        self.pairs
            .iter()
            .map(|pair| {
                let sum = pair.dual_coefficients.iter().fold(0.0, |sum, &(row, coefficient)| sum + coefficient * kernel[row]);
                sum - pair.rho
            })
            .collect()
    }

    /// Predicted labels of rows `test_rows` of the matrix `products` was computed from, for a
    /// model fitted with [`fit_rows`](Self::fit_rows) on `train_rows`: the kernel values come
    /// from the shared squared distances (summed in the same coordinate order as
    /// [`decision_values_many`](Self::decision_values_many) sums them, so the same bits).
    pub(super) fn predict_rows(&self, products: &PairwiseProducts, train_rows: &[usize], test_rows: &[usize]) -> Vec<u32> {
        self.decision_values_rows(products, train_rows, test_rows).iter().map(|decisions| self.vote(decisions)).collect()
    }

    /// The decision values behind [`predict_rows`](Self::predict_rows).
    fn decision_values_rows(&self, products: &PairwiseProducts, train_rows: &[usize], test_rows: &[usize]) -> Vec<Vec<f64>> {
        test_rows
            .par_iter()
            .map(|&test| {
                let distances = &products.squared_distances[test * products.n..(test + 1) * products.n];
                let kernel: Vec<f64> = train_rows.iter().map(|&train| (-self.gamma * distances[train]).exp()).collect();
                self.decisions_from_kernel(&kernel)
            })
            .collect()
    }

    /// Predicted label of `point` by one-vs-one voting (ties: lowest class).
    pub fn predict(&self, point: &[f64]) -> Result<u32, ScoreError> {
        Ok(self.vote(&self.decision_values(point)?))
    }

    /// Predicted labels of many points.
    pub fn predict_many(&self, points: &[Vec<f64>]) -> Result<Vec<u32>, ScoreError> {
        Ok(self.decision_values_many(points)?.iter().map(|decisions| self.vote(decisions)).collect())
    }

    fn vote(&self, decisions: &[f64]) -> u32 {
        let mut votes = vec![0usize; self.classes.len()];
        for (pair, &decision) in self.pairs.iter().zip(decisions) {
            votes[if decision > 0.0 { pair.positive } else { pair.negative }] += 1;
        }
        let mut best = 0;
        for (class, &count) in votes.iter().enumerate() {
            if count > votes[best] {
                best = class;
            }
        }
        self.classes[best]
    }
}

/// The training Gram matrix in single precision, as libsvm's kernel cache holds it,
/// and its diagonal in double.
struct Gram {
    n: usize,
    values: Vec<f32>,
    diagonal: Vec<f64>,
}

impl Gram {
    fn new(x: &[Vec<f64>], gamma: f64) -> Self {
        let n = x.len();
        let squares: Vec<f64> = x.iter().map(|row| dot(row, row)).collect();
        let rbf = |i: usize, j: usize, dot_ij: f64| (-gamma * (squares[i] + squares[j] - 2.0 * dot_ij)).exp();
        // The kernel is exactly symmetric in floating point (the sum of squares and
        // the dot product commute), so only the upper triangle is computed.
        // Rows are processed in tiles of TILE so that each block of LANES columns is
        // reused from cache by all rows of the tile.
        let packed = LanePacked::new(x);
        let mut values = vec![0f32; n * n];
        values.par_chunks_mut(n * TILE).enumerate().for_each(|(tile, rows)| {
            let first_row = tile * TILE;
            for block in first_row / LANES..packed.blocks {
                for (offset, row) in rows.chunks_mut(n).enumerate() {
                    let i = first_row + offset;
                    if (block + 1) * LANES <= i {
                        continue;
                    }
                    let dots = packed.dots(&x[i], block);
                    for (lane, &dot_ij) in dots.iter().enumerate() {
                        let j = block * LANES + lane;
                        if j >= i && j < n {
                            row[j] = rbf(i, j, dot_ij) as f32;
                        }
                    }
                }
            }
        });
        for i in 0..n {
            for j in 0..i {
                values[i * n + j] = values[j * n + i];
            }
        }
        let diagonal = (0..n).map(|i| rbf(i, i, dot(&x[i], &x[i]))).collect();
        Self { n, values, diagonal }
    }

    /// The Gram matrix of rows `rows` (ascending) from shared products: the same values as
    /// [`Gram::new`] on those rows.
    fn from_products(products: &PairwiseProducts, rows: &[usize], gamma: f64) -> Self {
        let n = rows.len();
        let rbf = |a: usize, b: usize| (-gamma * (products.squares[a] + products.squares[b] - 2.0 * products.dots[a * products.n + b])).exp();
        let mut values = vec![0f32; n * n];
        values.par_chunks_mut(n).zip(rows).for_each(|(row, &a)| {
            for (value, &b) in row.iter_mut().zip(rows) {
                *value = rbf(a, b) as f32;
            }
        });
        let diagonal = rows.iter().map(|&a| rbf(a, a)).collect();
        Self { n, values, diagonal }
    }
}

/// Dot products and squared distances of every pair of rows of one matrix, each summed in
/// coordinate order as libsvm sums them (so the same bits as the per-fit computations), and
/// every row's squared norm: what the Gram matrices and prediction kernels of all folds and
/// penalties of a cross-validation are made of, computed once.
pub(super) struct PairwiseProducts {
    n: usize,
    squares: Vec<f64>,
    dots: Vec<f64>,
    squared_distances: Vec<f64>,
}

impl PairwiseProducts {
    pub(super) fn new(x: &[Vec<f64>]) -> Self {
        let n = x.len();
        let squares: Vec<f64> = x.iter().map(|row| dot(row, row)).collect();
        let packed = LanePacked::new(x);
        // Upper triangle by tiles of rows (each block of LANES columns reused by the tile),
        // mirrored below: the products commute exactly, and a − b rounds to −(b − a).
        let mut dots = vec![0.0; n * n];
        let mut squared_distances = vec![0.0; n * n];
        dots.par_chunks_mut(n * TILE).zip(squared_distances.par_chunks_mut(n * TILE)).enumerate().for_each(|(tile, (dot_rows, distance_rows))| {
            let first_row = tile * TILE;
            for block in first_row / LANES..packed.blocks {
                for (offset, (dot_row, distance_row)) in dot_rows.chunks_mut(n).zip(distance_rows.chunks_mut(n)).enumerate() {
                    let i = first_row + offset;
                    if (block + 1) * LANES <= i {
                        continue;
                    }
                    let (block_dots, block_distances) = (packed.dots(&x[i], block), packed.squared_distances(&x[i], block));
                    for lane in 0..LANES {
                        let j = block * LANES + lane;
                        if j >= i && j < n {
                            dot_row[j] = block_dots[lane];
                            distance_row[j] = block_distances[lane];
                        }
                    }
                }
            }
        });
        for i in 0..n {
            for j in 0..i {
                dots[i * n + j] = dots[j * n + i];
                squared_distances[i * n + j] = squared_distances[j * n + i];
            }
        }
        Self { n, squares, dots, squared_distances }
    }
}

struct DualSolution {
    alpha: Vec<f64>,
    rho: f64,
}

/// SMO for the C-SVC dual of one binary sub-problem: `rows` index the Gram
/// matrix, `labels` are ±1.
fn solve_c_svc(gram: &Gram, rows: &[usize], labels: &[f64], c: f64, tol: f64) -> Result<DualSolution, ScoreError> {
    let l = rows.len();
    // Q[k][t] = y_k y_t K(x_k, x_t); the single-precision product, as libsvm.
    let q_row = |k: usize| -> Vec<f64> {
        let base = &gram.values[rows[k] * gram.n..(rows[k] + 1) * gram.n];
        rows.iter().zip(labels).map(|(&row, &label)| f64::from((labels[k] * label) as f32 * base[row])).collect()
    };
    let q_diagonal: Vec<f64> = rows.iter().map(|&row| gram.diagonal[row]).collect();
    let mut alpha = vec![0.0; l];
    let mut gradient = vec![-1.0; l];
    let is_upper = |a: f64| a >= c;
    let is_lower = |a: f64| a <= 0.0;
    let max_iterations = (100 * l).max(10_000_000);

    let mut iterations = 0usize;
    while let Some((i, j)) = select_working_set(&alpha, &gradient, labels, &q_diagonal, &q_row, c, tol) {
        iterations += 1;
        if iterations > max_iterations {
            return Err(ScoreError::NotConverged { iterations: max_iterations });
        }
        let q_i = q_row(i);
        let q_j = q_row(j);
        let (old_i, old_j) = (alpha[i], alpha[j]);
        if labels[i] != labels[j] {
            let mut quadratic = q_diagonal[i] + q_diagonal[j] + 2.0 * q_i[j];
            if quadratic <= 0.0 {
                quadratic = TAU;
            }
            let delta = (-gradient[i] - gradient[j]) / quadratic;
            let difference = alpha[i] - alpha[j];
            alpha[i] += delta;
            alpha[j] += delta;
            if difference > 0.0 {
                if alpha[j] < 0.0 {
                    alpha[j] = 0.0;
                    alpha[i] = difference;
                }
            } else if alpha[i] < 0.0 {
                alpha[i] = 0.0;
                alpha[j] = -difference;
            }
            // C_i - C_j is 0: both classes share the same C.
            if difference > 0.0 {
                if alpha[i] > c {
                    alpha[i] = c;
                    alpha[j] = c - difference;
                }
            } else if alpha[j] > c {
                alpha[j] = c;
                alpha[i] = c + difference;
            }
        } else {
            let mut quadratic = q_diagonal[i] + q_diagonal[j] - 2.0 * q_i[j];
            if quadratic <= 0.0 {
                quadratic = TAU;
            }
            let delta = (gradient[i] - gradient[j]) / quadratic;
            let sum = alpha[i] + alpha[j];
            alpha[i] -= delta;
            alpha[j] += delta;
            if sum > c {
                if alpha[i] > c {
                    alpha[i] = c;
                    alpha[j] = sum - c;
                }
            } else if alpha[j] < 0.0 {
                alpha[j] = 0.0;
                alpha[i] = sum;
            }
            if sum > c {
                if alpha[j] > c {
                    alpha[j] = c;
                    alpha[i] = sum - c;
                }
            } else if alpha[i] < 0.0 {
                alpha[i] = 0.0;
                alpha[j] = sum;
            }
        }
        let (delta_i, delta_j) = (alpha[i] - old_i, alpha[j] - old_j);
        for (k, g) in gradient.iter_mut().enumerate() {
            *g += q_i[k] * delta_i + q_j[k] * delta_j;
        }
    }

    // ρ: mean of y∇ over free variables, else the middle of the feasible range.
    let (mut upper_bound, mut lower_bound) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut free_count, mut free_sum) = (0usize, 0.0);
    for k in 0..l {
        let y_gradient = labels[k] * gradient[k];
        if is_upper(alpha[k]) {
            if labels[k] < 0.0 {
                upper_bound = upper_bound.min(y_gradient);
            } else {
                lower_bound = lower_bound.max(y_gradient);
            }
        } else if is_lower(alpha[k]) {
            if labels[k] > 0.0 {
                upper_bound = upper_bound.min(y_gradient);
            } else {
                lower_bound = lower_bound.max(y_gradient);
            }
        } else {
            free_count += 1;
            free_sum += y_gradient;
        }
    }
    let rho = if free_count > 0 { free_sum / free_count as f64 } else { (upper_bound + lower_bound) / 2.0 };
    Ok(DualSolution { alpha, rho })
}

/// libsvm's WSS2: i maximises the violation −y∇ over the "up" set; j minimises
/// the second-order decrease of the objective over the "low" set. `None` when the
/// maximal violation gap is below `tol` (optimal).
fn select_working_set(
    alpha: &[f64],
    gradient: &[f64],
    labels: &[f64],
    q_diagonal: &[f64],
    q_row: &dyn Fn(usize) -> Vec<f64>,
    c: f64,
    tol: f64,
) -> Option<(usize, usize)> {
    let is_upper = |a: f64| a >= c;
    let is_lower = |a: f64| a <= 0.0;
    let mut gmax = f64::NEG_INFINITY;
    let mut gmax_index = None;
    for t in 0..alpha.len() {
        if labels[t] > 0.0 {
            if !is_upper(alpha[t]) && -gradient[t] >= gmax {
                gmax = -gradient[t];
                gmax_index = Some(t);
            }
        } else if !is_lower(alpha[t]) && gradient[t] >= gmax {
            gmax = gradient[t];
            gmax_index = Some(t);
        }
    }
    let i = gmax_index?;
    let q_i = q_row(i);
    let mut gmax2 = f64::NEG_INFINITY;
    let mut gmin_index = None;
    let mut objective_min = f64::INFINITY;
    for j in 0..alpha.len() {
        let (eligible, violation, gradient_term) =
            if labels[j] > 0.0 { (!is_lower(alpha[j]), gmax + gradient[j], gradient[j]) } else { (!is_upper(alpha[j]), gmax - gradient[j], -gradient[j]) };
        if !eligible {
            continue;
        }
        if gradient_term >= gmax2 {
            gmax2 = gradient_term;
        }
        if violation > 0.0 {
            let quadratic = q_diagonal[i] + q_diagonal[j] - 2.0 * labels[i] * labels[j] * q_i[j];
            let objective = if quadratic > 0.0 { -(violation * violation) / quadratic } else { -(violation * violation) / TAU };
            if objective <= objective_min {
                gmin_index = Some(j);
                objective_min = objective;
            }
        }
    }
    if gmax + gmax2 < tol {
        return None;
    }
    gmin_index.map(|j| (i, j))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The shared products give the per-fit Gram matrix and prediction kernels bit for bit, on
    /// a training subset that is not a prefix and a width that leaves a remainder of lanes.
    #[test]
    fn shared_products_give_the_per_fit_gram_and_decisions() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let x: Vec<Vec<f64>> = (0..37).map(|i| (0..11).map(|k| (i % 3) as f64 + rng.random_range(-1.0..1.0) * (k + 1) as f64).collect()).collect();
        let y: Vec<u32> = (0..37).map(|i| (i % 3) as u32).collect();
        let products = PairwiseProducts::new(&x);
        let train: Vec<usize> = (0..37).filter(|i| i % 5 != 2).collect();
        let test: Vec<usize> = (0..37).filter(|i| i % 5 == 2).collect();
        let train_x: Vec<Vec<f64>> = train.iter().map(|&i| x[i].clone()).collect();
        let train_y: Vec<u32> = train.iter().map(|&i| y[i]).collect();

        let gamma = 0.07;
        let (alone, shared) = (Gram::new(&train_x, gamma), Gram::from_products(&products, &train, gamma));
        let bits32 = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let bits64 = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits32(&alone.values), bits32(&shared.values));
        assert_eq!(bits64(&alone.diagonal), bits64(&shared.diagonal));

        let params = SvmParams::default();
        let model = SvmModel::fit(&train_x, &train_y, &params).expect("fit");
        assert_eq!(model, SvmModel::fit_rows(&products, &train, &train_x, &train_y, &params).expect("fit"));
        let test_x: Vec<Vec<f64>> = test.iter().map(|&i| x[i].clone()).collect();
        let expected = model.decision_values_many(&test_x).expect("decisions");
        let found = model.decision_values_rows(&products, &train, &test);
        assert_eq!(expected.iter().map(|d| bits64(d)).collect::<Vec<_>>(), found.iter().map(|d| bits64(d)).collect::<Vec<_>>());
    }
}
