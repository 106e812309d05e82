//! Gaussian mixtures fitted by expectation–maximisation, with scikit-learn's semantics:
//! `sklearn.mixture.GaussianMixture(covariance_type="full", n_init=1)` started from given
//! weights, means and precisions (`weights_init`, `means_init`, `precisions_init`), which makes
//! the fit deterministic and seed-free.
//!
//! The paper draws, on each 2-d embedding, the unit-standard-deviation ellipse of "the Gaussian
//! fit for each cell configuration" and the distance of every simulation to its configuration's
//! centre (its SI figures "GMM fit to low-dimensional embeddings"). [`components_from_labels`]
//! starts one component per phase at that phase's sample mean and covariance; [`fit_mixture`]
//! then runs scikit-learn's EM from there.
//!
//! The steps, as in scikit-learn 1.x (`_base.BaseMixture.fit_predict`, `_gaussian_mixture`):
//! 1. **E-step**: per point and component, `ln w_k + ln N(x | μ_k, Σ_k)` through the Cholesky
//!    factor of Σ_k; their log-sum-exp is the point's log-likelihood, the mean over points the
//!    iteration's lower bound, and the normalised exponentials the responsibilities.
//! 2. **M-step**: `n_k = Σ_i r_ik + 10 ε`, `μ_k = Σ_i r_ik x_i / n_k`,
//!    `Σ_k = Σ_i r_ik (x_i − μ_k)(x_i − μ_k)ᵀ / n_k + reg_covar · I`, `w_k = n_k / Σ n`.
//! 3. Stop when the lower bound changes by less than `tol`, or after `max_iter` iterations.
//! 4. A last E-step gives the responsibilities the labels come from.
//!
//! Written here: no Rust crate fits full-covariance mixtures with scikit-learn's updates and
//! stopping rule, and a d ≤ 20 dense Cholesky per component needs no linear-algebra crate.

use super::ClusterError;

/// EM's settings; the defaults are scikit-learn's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MixtureParams {
    /// Most EM iterations (scikit-learn: 100).
    pub max_iter: usize,
    /// Convergence: the change of the mean log-likelihood per point (scikit-learn: 1e-3).
    pub tol: f64,
    /// Added to every covariance's diagonal, so a component on few or collinear points stays
    /// positive definite (scikit-learn: 1e-6).
    pub reg_covar: f64,
}

impl Default for MixtureParams {
    fn default() -> Self {
        MixtureParams { max_iter: 100, tol: 1e-3, reg_covar: 1e-6 }
    }
}

/// One Gaussian of a mixture.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Mixing weight (the weights of a mixture sum to 1).
    pub weight: f64,
    pub mean: Vec<f64>,
    /// Covariance, d × d, row-major.
    pub covariance: Vec<f64>,
}

/// A fitted mixture.
#[derive(Clone, Debug, PartialEq)]
pub struct Mixture {
    pub components: Vec<Component>,
    /// Per point, the component with the largest responsibility after the last E-step.
    pub labels: Vec<usize>,
    /// Whether the lower bound changed by less than `tol` within `max_iter` iterations.
    pub converged: bool,
    /// EM iterations run.
    pub iterations: usize,
    /// The mean log-likelihood per point at the last iteration's E-step.
    pub lower_bound: f64,
}

/// One component per label in `0..k`, at the sample mean, covariance (divided by the count,
/// plus `reg_covar` on the diagonal) and share of its points: scikit-learn's M-step with
/// responsibilities that are the labels' indicators.
///
/// # Errors
/// Points that are empty, ragged or not finite; a label ≥ `k` or a label with no point.
pub fn components_from_labels(points: &[Vec<f64>], labels: &[usize], k: usize, reg_covar: f64) -> Result<Vec<Component>, ClusterError> {
    let d = super::point_dimension(points, 1)?;
    if labels.len() != points.len() {
        return Err(ClusterError::LabelCount { points: points.len(), labels: labels.len() });
    }
    if let Some((row, &label)) = labels.iter().enumerate().find(|(_, l)| **l >= k) {
        return Err(ClusterError::LabelOutOfRange { row, label, k });
    }
    let responsibilities: Vec<f64> = labels.iter().flat_map(|&l| (0..k).map(move |c| if c == l { 1.0 } else { 0.0 })).collect();
    if let Some(empty) = (0..k).find(|&c| !labels.contains(&c)) {
        return Err(ClusterError::EmptyComponent { component: empty });
    }
    Ok(m_step(points, d, &responsibilities, k, reg_covar))
}

/// Runs scikit-learn's EM from `init` (see the module notes).
///
/// # Errors
/// Points that are empty, ragged or not finite; no component; a component whose mean or
/// covariance does not have the points' dimension, whose covariance is not positive definite, or
/// whose weight is not positive and finite; parameters out of range.
pub fn fit_mixture(points: &[Vec<f64>], init: &[Component], params: &MixtureParams) -> Result<Mixture, ClusterError> {
    let d = super::point_dimension(points, 1)?;
    if init.is_empty() {
        return Err(ClusterError::ZeroClusters);
    }
    if params.max_iter == 0 || !(params.tol.is_finite() && params.tol >= 0.0) || !(params.reg_covar.is_finite() && params.reg_covar >= 0.0) {
        return Err(ClusterError::InvalidMixtureParams { max_iter: params.max_iter, tol: params.tol, reg_covar: params.reg_covar });
    }
    for (c, component) in init.iter().enumerate() {
        if component.mean.len() != d || component.covariance.len() != d * d {
            return Err(ClusterError::ComponentShape { component: c, dimension: d });
        }
        if !(component.weight.is_finite() && component.weight > 0.0) {
            return Err(ClusterError::ComponentWeight { component: c, weight: component.weight });
        }
    }
    let k = init.len();
    let mut factors = init.iter().enumerate().map(|(c, comp)| Factor::new(comp, d, c)).collect::<Result<Vec<_>, _>>()?;
    let mut components = init.to_vec();
    let mut lower_bound = f64::NEG_INFINITY;
    let (mut converged, mut iterations) = (false, 0);
    let mut responsibilities = vec![0.0; points.len() * k];
    for iteration in 1..=params.max_iter {
        let previous = lower_bound;
        lower_bound = e_step(points, &components, &factors, &mut responsibilities);
        components = m_step(points, d, &responsibilities, k, params.reg_covar);
        factors = components.iter().enumerate().map(|(c, comp)| Factor::new(comp, d, c)).collect::<Result<Vec<_>, _>>()?;
        iterations = iteration;
        if (lower_bound - previous).abs() < params.tol {
            converged = true;
            break;
        }
    }
    e_step(points, &components, &factors, &mut responsibilities);
    let labels = responsibilities
        .chunks_exact(k)
        .map(|row| row.iter().enumerate().fold((0, f64::NEG_INFINITY), |best, (c, &r)| if r > best.1 { (c, r) } else { best }).0)
        .collect();
    Ok(Mixture { components, labels, converged, iterations, lower_bound })
}

/// A covariance's lower Cholesky factor L (Σ = L Lᵀ, row-major) and ln det L.
struct Factor {
    lower: Vec<f64>,
    log_det: f64,
}

impl Factor {
    fn new(component: &Component, d: usize, index: usize) -> Result<Factor, ClusterError> {
        let mut lower = vec![0.0; d * d];
        for i in 0..d {
            for j in 0..=i {
                let dot: f64 = (0..j).map(|m| lower[i * d + m] * lower[j * d + m]).sum();
                let value = component.covariance[i * d + j] - dot;
                if i == j {
                    if !(value > 0.0 && value.is_finite()) {
                        return Err(ClusterError::NotPositiveDefinite { component: index });
                    }
                    lower[i * d + i] = value.sqrt();
                } else {
                    lower[i * d + j] = value / lower[j * d + j];
                }
            }
        }
        let log_det = (0..d).map(|i| lower[i * d + i].ln()).sum();
        Ok(Factor { lower, log_det })
    }

    /// ‖L⁻¹ (x − μ)‖², by forward substitution.
    fn mahalanobis_sq(&self, x: &[f64], mean: &[f64], scratch: &mut [f64]) -> f64 {
        let d = mean.len();
        let mut sum = 0.0;
        for i in 0..d {
            let dot: f64 = (0..i).map(|m| self.lower[i * d + m] * scratch[m]).sum();
            scratch[i] = (x[i] - mean[i] - dot) / self.lower[i * d + i];
            sum += scratch[i] * scratch[i];
        }
        sum
    }
}

/// Fills `responsibilities` (n × k, row-major) and returns the mean log-likelihood per point.
fn e_step(points: &[Vec<f64>], components: &[Component], factors: &[Factor], responsibilities: &mut [f64]) -> f64 {
    let k = components.len();
    let d = points[0].len();
    let log_norm = d as f64 * (2.0 * std::f64::consts::PI).ln();
    let mut scratch = vec![0.0; d];
    let mut total = 0.0;
    for (point, row) in points.iter().zip(responsibilities.chunks_exact_mut(k)) {
        for ((component, factor), slot) in components.iter().zip(factors).zip(row.iter_mut()) {
            let quadratic = factor.mahalanobis_sq(point, &component.mean, &mut scratch);
            *slot = component.weight.ln() - 0.5 * (log_norm + quadratic) - factor.log_det;
        }
        let max = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let log_sum = max + row.iter().map(|v| (v - max).exp()).sum::<f64>().ln();
        for slot in row.iter_mut() {
            *slot = (*slot - log_sum).exp();
        }
        total += log_sum;
    }
    total / points.len() as f64
}

/// scikit-learn's `_estimate_gaussian_parameters` (full covariances) and weight normalisation.
fn m_step(points: &[Vec<f64>], d: usize, responsibilities: &[f64], k: usize, reg_covar: f64) -> Vec<Component> {
    let mut counts = vec![10.0 * f64::EPSILON; k];
    for row in responsibilities.chunks_exact(k) {
        for (count, r) in counts.iter_mut().zip(row) {
            *count += r;
        }
    }
    let total: f64 = counts.iter().sum();
    (0..k)
        .map(|c| {
            let mut mean = vec![0.0; d];
            for (point, row) in points.iter().zip(responsibilities.chunks_exact(k)) {
                for (m, x) in mean.iter_mut().zip(point) {
                    *m += row[c] * x;
                }
            }
            mean.iter_mut().for_each(|m| *m /= counts[c]);
            let mut covariance = vec![0.0; d * d];
            for (point, row) in points.iter().zip(responsibilities.chunks_exact(k)) {
                for i in 0..d {
                    for j in 0..d {
                        covariance[i * d + j] += row[c] * (point[i] - mean[i]) * (point[j] - mean[j]);
                    }
                }
            }
            for (index, value) in covariance.iter_mut().enumerate() {
                *value /= counts[c];
                if index % (d + 1) == 0 {
                    *value += reg_covar;
                }
            }
            Component { weight: counts[c] / total, mean, covariance }
        })
        .collect()
}

/// The ellipse at `scale` standard deviations of a 2-d component: semi-axes and the angle of the
/// first (radians from the x axis), from the covariance's eigen-decomposition.
pub fn ellipse_2d(component: &Component, scale: f64) -> Option<(f64, f64, f64)> {
    let [a, b, _, c] = component.covariance[..] else { return None };
    let half_trace = (a + c) / 2.0;
    let radius = (((a - c) / 2.0).powi(2) + b * b).sqrt();
    let (major, minor) = (half_trace + radius, (half_trace - radius).max(0.0));
    let angle = 0.5 * (2.0 * b).atan2(a - c);
    Some((scale * major.sqrt(), scale * minor.sqrt(), angle))
}
