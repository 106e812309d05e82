//! Persistence curves (Chung & Lawson): functions of t along the diagram's diagonal.
//!
//! # Grid
//!
//! `t_k = k · step` for `k = 0..n`, `n = max_eps / step` — numpy's `arange(0, max_eps, step)`,
//! as the authors used: 0, 0.1, …, 19.9 (200 values) at the defaults; `max_eps` itself is
//! excluded. [`curve_grid`] returns it.
//!
//! # Kinds
//!
//! * [`CurveKind::GaussianPersistence`] (the paper's): the mass, over the region
//!   (−∞, t] × [t, ∞) of the (birth, death) plane, of an isotropic Gaussian of std dev
//!   `sigma` at each finite bar, weighted by d − b:
//!   `PC(t) = Σ (d − b) · Φ((t − b)/σ) · (1 − Φ((t − d)/σ))`. `sigma` is a **standard
//!   deviation** (the authors pass it to `scipy.stats.norm.cdf` as `scale`), unlike the
//!   images' variance. Infinite bars are skipped in the sum.
//! * [`CurveKind::Betti`]: the number of bars with b ≤ t ≤ d (the closed region
//!   [0, t] × [t, ∞) of the Methods; infinite bars are alive from their birth on).
//! * [`CurveKind::Life`]: Σ (d − b) over the finite bars with b ≤ t ≤ d.
//!
//! # Normalisation ([`CurveParams::normalise`], default on)
//!
//! Gaussian and Betti curves are divided by the number of bars, infinite ones included —
//! exactly the authors' `fast_gauss_persistence_curve` (`acc / len(barcode)`); the life curve
//! by the total finite lifespan Σ (d − b) (Chung & Lawson's normalised life curve). An empty
//! diagram (or zero total life) gives zeros.
//!
//! The authors' own Betti and life code (not used in the paper's results) tests a < t < b
//! strictly; we follow the Methods' closed region. The two differ only at t equal to a birth
//! or death: notably at t = 0 for H0, where the closed region counts every bar.

use serde::{Deserialize, Serialize};

use super::normal::{WINDOW_STD_DEVS, norm_cdf, norm_sf};
use super::{FeatureError, check_pair, require_positive, whole_steps};

/// Which persistence curve to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveKind {
    /// Gaussian persistence curve (Chung & Lawson 2022), the paper's.
    GaussianPersistence,
    /// Betti curve: number of bars alive at t.
    Betti,
    /// Life curve: total lifespan of the bars alive at t.
    Life,
}

/// Parameters of persistence curves. Defaults are the paper's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurveParams {
    /// End of the t grid (excluded). Default 20.
    pub max_eps: f64,
    /// Grid step; must divide `max_eps` into a whole number. Default 0.1.
    pub step: f64,
    /// **Standard deviation** of the Gaussian (Gaussian curve only). Default 0.05.
    pub sigma: f64,
    /// Which curve. Default [`CurveKind::GaussianPersistence`].
    pub kind: CurveKind,
    /// Divide by the number of bars (Gaussian, Betti) or the total life (life). Default true.
    pub normalise: bool,
}

impl Default for CurveParams {
    fn default() -> Self {
        Self { max_eps: 20.0, step: 0.1, sigma: 0.05, kind: CurveKind::GaussianPersistence, normalise: true }
    }
}

impl CurveParams {
    /// Checks every field [`curve`] uses: the grid's, and `sigma` for the Gaussian curve.
    pub fn validate(&self) -> Result<(), FeatureError> {
        curve_grid(self)?;
        self.check_sigma()
    }

    fn check_sigma(&self) -> Result<(), FeatureError> {
        if self.kind == CurveKind::GaussianPersistence {
            require_positive("sigma", self.sigma)?;
        }
        Ok(())
    }
}

/// The t values at which [`curve`] is evaluated (see the module docs).
pub fn curve_grid(p: &CurveParams) -> Result<Vec<f64>, FeatureError> {
    require_positive("max_eps", p.max_eps)?;
    require_positive("step", p.step)?;
    let n = whole_steps("step", p.max_eps, p.step)?;
    Ok((0..n).map(|k| k as f64 * p.step).collect())
}

/// The persistence curve of a diagram of (birth, death) pairs; deaths may be +inf.
/// Returns one value per t of [`curve_grid`] (200 at the defaults).
pub fn curve(pairs: &[(f64, f64)], p: &CurveParams) -> Result<Vec<f32>, FeatureError> {
    let ts = curve_grid(p)?;
    p.check_sigma()?;
    for (index, &(birth, death)) in pairs.iter().enumerate() {
        check_pair(index, birth, death)?;
    }
    let mut values = vec![0.0_f64; ts.len()];
    let normaliser = match p.kind {
        CurveKind::GaussianPersistence => {
            for &(birth, death) in pairs.iter().filter(|(_, d)| d.is_finite()) {
                add_gaussian_bar(&ts, birth, death, p.sigma, &mut values);
            }
            pairs.len() as f64
        }
        CurveKind::Betti => {
            for &(birth, death) in pairs {
                for (v, &t) in values.iter_mut().zip(&ts) {
                    if birth <= t && t <= death {
                        *v += 1.0;
                    }
                }
            }
            pairs.len() as f64
        }
        CurveKind::Life => {
            let mut total = 0.0;
            for &(birth, death) in pairs.iter().filter(|(_, d)| d.is_finite()) {
                total += death - birth;
                for (v, &t) in values.iter_mut().zip(&ts) {
                    if birth <= t && t <= death {
                        *v += death - birth;
                    }
                }
            }
            total
        }
    };
    let scale = if p.normalise && normaliser > 0.0 { 1.0 / normaliser } else { 1.0 };
    Ok(values.into_iter().map(|v| (v * scale) as f32).collect())
}

/// Adds (d − b) · Φ((t − b)/σ) · (1 − Φ((t − d)/σ)) at every t. Beyond [`WINDOW_STD_DEVS`]
/// std devs a CDF factor is exactly 0 or 1 to f64 precision (Φ(−9) ≈ 1e-19), so `erfc` is
/// evaluated only near b and d; the bar's term is 0 before b − 9σ and after d + 9σ.
fn add_gaussian_bar(ts: &[f64], birth: f64, death: f64, sigma: f64, values: &mut [f64]) {
    let life = death - birth;
    if life == 0.0 {
        return;
    }
    for (v, &t) in values.iter_mut().zip(ts) {
        let z_birth = (t - birth) / sigma;
        let z_death = (t - death) / sigma;
        if z_birth < -WINDOW_STD_DEVS || z_death > WINDOW_STD_DEVS {
            continue;
        }
        let born = if z_birth > WINDOW_STD_DEVS { 1.0 } else { norm_cdf(z_birth) };
        let alive = if z_death < -WINDOW_STD_DEVS { 1.0 } else { norm_sf(z_death) };
        *v += life * born * alive;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_numpy_arange() {
        let ts = curve_grid(&CurveParams::default()).unwrap();
        assert_eq!(ts.len(), 200);
        assert_eq!(ts[0], 0.0);
        assert!((ts[199] - 19.9).abs() < 1e-12);
    }

    #[test]
    fn betti_and_life_by_hand() {
        // Bars [0, 0.25], [0.1, 0.3], [0.2, inf] on t = 0, 0.1, 0.2, 3·0.1 (max_eps 0.4).
        // Betti (closed b <= t <= d): t=0: bar 1; t=0.1: bars 1, 2; t=0.2: all three.
        let pairs = [(0.0, 0.25), (0.1, 0.3), (0.2, f64::INFINITY)];
        let raw = |kind| CurveParams { max_eps: 0.4, step: 0.1, kind, normalise: false, ..CurveParams::default() };
        let betti = curve(&pairs, &raw(CurveKind::Betti)).unwrap();
        // 3 * 0.1 rounds above 0.3, so bar 2 (death 0.3) is dead at t_3: only bar 3 remains.
        assert_eq!(betti, vec![1.0, 2.0, 3.0, 1.0]);
        let life = curve(&pairs, &raw(CurveKind::Life)).unwrap();
        // Lives 0.25 and 0.2 (the infinite bar is skipped): 0.25, 0.45, 0.45, 0.
        let expected = [0.25_f32, 0.45, 0.45, 0.0];
        for (a, b) in life.iter().zip(expected) {
            assert!((a - b).abs() < 1e-6, "{life:?}");
        }
        let normalised = curve(&pairs, &CurveParams { normalise: true, ..raw(CurveKind::Life) }).unwrap();
        assert!((normalised[1] - 1.0).abs() < 1e-6);
        let betti_norm = curve(&pairs, &CurveParams { normalise: true, ..raw(CurveKind::Betti) }).unwrap();
        assert!((betti_norm[2] - 1.0).abs() < 1e-6);
    }
}
