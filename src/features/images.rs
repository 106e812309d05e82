//! Persistence images (Adams et al. 2017) with persim 0.4.1's semantics, as the authors used it.
//!
//! # Definition
//!
//! Each (birth b, death d) pair becomes a point (b, p = d − b). A Gaussian with *variance*
//! [`ImageParams::kernel_variance`] (persim's `kernel_params={'sigma': 0.05}` is a variance:
//! persim takes its square root before dividing, so the std dev is √0.05 ≈ 0.224) is centred on
//! it, weighted by pⁿ ([`ImageParams::weight_power`]) taken *at the point* (not integrated over
//! the pixel). A pixel holds the Gaussian's mass over that pixel — products of differences of
//! normal CDFs, because an isotropic Gaussian separates into birth-axis × persistence-axis
//! factors — summed over points. Mass falling outside the grid is lost, not renormalised.
//! (The Methods text weights by the distance to the diagonal, (d − b)/√2: a constant factor
//! 1/√2 away; persim, and so the authors' results, use d − b.)
//!
//! # Grids (pixel edges)
//!
//! * **H1** (and any dimension ≥ 1, [`h1_image`]): birth edges `k · max_eps / n_birth`,
//!   `k = 0..=n_birth`, with `n_birth = max_eps / pixel_size`; persistence edges
//!   `k · (max_eps/2) / n_pers`, `n_pers = (max_eps/2) / pixel_size`. At the defaults
//!   (`max_eps = 20`, `pixel_size = 0.1`) that is 200 × 100 pixels of width 0.1, pixel `(i, j)`
//!   covering birth `[0.1 i, 0.1 (i+1)]` × persistence `[0.1 j, 0.1 (j+1)]`. The output is
//!   row-major `[birth][persistence]`: value `(i, j)` is at `i * n_pers + j` — the layout of
//!   persim's `transform(...)` array flattened in C order.
//! * **H0** ([`h0_image`]): births are all 0, so the image is 1-D over persistence, edges
//!   `k · max_eps / n`, `n = max_eps / pixel_size` (200 pixels at the defaults).
//!
//! persim itself places its edges at `lo + k · (range + pixel)/(n + 1)`; that equals ours up
//! to rounding in the last bits (~1e-15), invisible at the tested 1e-6 relative tolerance.
//!
//! # H0 and the authors' 2-D construction
//!
//! The authors computed H0 images with persim as 2-D images over birth ∈ [0, 1] (10 pixels of
//! 0.1) × persistence ∈ [0, max_eps], then averaged over the birth axis. Since every H0 birth
//! is 0, a point's birth-axis mass over [0, 1] is Φ(1/std) − Φ(0): half of the Gaussian is
//! below birth 0 and lost. Their 1-D image is therefore ours times the constant
//! (Φ(1/std) − 1/2)/10 ≈ 0.0499996 at variance 0.05 — the same for every diagram. It does
//! not change anything invariant to a per-block scale (max-normalised images, standardised
//! features, H0-only feature sets), but it does set the weight of the H0 block against the H1
//! block in an unscaled H0+H1 concatenation, so [`H0Variant::AuthorsBirthAveraged`]
//! reproduces it exactly.
//!
//! # Accuracy and speed
//!
//! Each point touches only the pixels within [`normal::WINDOW_STD_DEVS`] (9) std devs of it:
//! about 37 × 37 of the 200 × 100 pixels at the defaults, with one `erfc` per pixel edge per
//! axis. What the window drops is below 4·Φ(−9) ≈ 5e-19 of the point's weight — many orders
//! below the 1e-6 relative agreement with persim that the tests require (measured: ≤ 5e-8 of
//! the image maximum, which is the f32 rounding of the output).

use serde::{Deserialize, Serialize};

use super::normal::{self, windowed_cell_masses};
use super::{FeatureError, check_pair, require_positive, whole_steps};

/// What to do with pairs whose death is +inf (essential classes still alive at the Rips
/// threshold). Never turned silently into NaN, as persim would.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InfiniteDeaths {
    /// Replace the death by `max_eps` (or by the birth if that is later, giving weight 0).
    Clip,
    /// Leave the pair out. This is what the authors did for H0's one infinite bar.
    Drop,
}

/// Which H0 image to compute; see the module documentation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum H0Variant {
    /// The Gaussian's mass per persistence pixel, weighted by pⁿ.
    PersistenceMass,
    /// The authors' construction: a 2-D image over birth ∈ [0, 1] × persistence ∈ [0, max_eps],
    /// averaged over its birth pixels (`1 / pixel_size` of them).
    AuthorsBirthAveraged,
}

/// Parameters of persistence images. Defaults are the paper's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImageParams {
    /// Upper end of the birth axis (H1) and of the persistence axis (H0); the H1 persistence
    /// axis ends at `max_eps / 2`. Default 20.
    pub max_eps: f64,
    /// Pixel width on both axes; must divide `max_eps / 2` into a whole number. Default 0.1.
    pub pixel_size: f64,
    /// The Gaussian kernel's **variance** (persim's `sigma`); its std dev is the square root.
    /// Default 0.05 (std ≈ 0.224), the authors' value.
    pub kernel_variance: f64,
    /// Exponent n of the weight pⁿ (p = persistence). Default 1 (linear in persistence).
    pub weight_power: f64,
    /// Handling of infinite deaths. Default [`InfiniteDeaths::Drop`].
    pub infinite_deaths: InfiniteDeaths,
    /// Divide each image by its maximum pixel (the paper's fix for proliferating runs); an
    /// all-zero image stays zero. Default false.
    pub normalise_max: bool,
    /// Which H0 construction [`h0_image`] computes. Default
    /// [`H0Variant::AuthorsBirthAveraged`], the authors' (1/20 of
    /// [`H0Variant::PersistenceMass`], so H1 weighs 20× more in an unscaled H0+H1 feature). Why:
    /// measured on the four text-labelled J_BO slices (docs/results.md, "Where the 0.2 goes"),
    /// Ward on both types' H0+H1 images rises from 0.72 to 0.83 with the text's labels and from
    /// 0.59 to 0.67 under the paper's protocol; H0 alone and H1 alone do not change (a scale).
    pub h0_variant: H0Variant,
}

impl Default for ImageParams {
    fn default() -> Self {
        Self {
            max_eps: 20.0,
            pixel_size: 0.1,
            kernel_variance: 0.05,
            weight_power: 1.0,
            infinite_deaths: InfiniteDeaths::Drop,
            normalise_max: false,
            h0_variant: H0Variant::AuthorsBirthAveraged,
        }
    }
}

/// Largest H1 image accepted (800 MB of f64 while it is accumulated).
const MAX_PIXELS: usize = 100_000_000;

/// The validated grid and kernel derived from [`ImageParams`].
struct Grid {
    n_birth: usize,
    n_pers_h1: usize,
    n_pers_h0: usize,
    birth_width: f64,
    pers_width_h1: f64,
    pers_width_h0: f64,
    std: f64,
}

impl Grid {
    fn new(p: &ImageParams) -> Result<Self, FeatureError> {
        require_positive("max_eps", p.max_eps)?;
        require_positive("pixel_size", p.pixel_size)?;
        require_positive("kernel_variance", p.kernel_variance)?;
        if !(p.weight_power.is_finite() && p.weight_power >= 0.0) {
            return Err(FeatureError::InvalidParameter { field: "weight_power", value: p.weight_power.to_string(), allowed: "a finite number >= 0".into() });
        }
        let n_birth = whole_steps("pixel_size", p.max_eps, p.pixel_size)?;
        let n_pers_h1 = whole_steps("pixel_size", p.max_eps / 2.0, p.pixel_size)?;
        // Refuse grids whose image would not fit in memory rather than abort allocating it.
        if n_birth.saturating_mul(n_pers_h1) > MAX_PIXELS {
            return Err(FeatureError::InvalidParameter {
                field: "pixel_size",
                value: p.pixel_size.to_string(),
                allowed: format!("a pixel size giving at most {MAX_PIXELS} pixels for max_eps {}", p.max_eps),
            });
        }
        Ok(Self {
            n_birth,
            n_pers_h1,
            n_pers_h0: n_birth,
            birth_width: p.max_eps / n_birth as f64,
            pers_width_h1: p.max_eps / 2.0 / n_pers_h1 as f64,
            pers_width_h0: p.max_eps / n_birth as f64,
            std: p.kernel_variance.sqrt(),
        })
    }
}

/// Shape of the image of homology dimension `dim`: `[n_pers]` for H0, `[n_birth, n_pers]` for
/// dimension ≥ 1 (`[200]` and `[200, 100]` at the defaults). The vectors returned by
/// [`h0_image`] / [`h1_image`] have the product of these as length.
pub fn image_shape(dim: u8, p: &ImageParams) -> Result<Vec<usize>, FeatureError> {
    let grid = Grid::new(p)?;
    Ok(if dim == 0 { vec![grid.n_pers_h0] } else { vec![grid.n_birth, grid.n_pers_h1] })
}

/// The image of a diagram of homology dimension `dim`: [`h0_image`] for 0, [`h1_image`] otherwise
/// (its length is the product of [`image_shape`]).
pub fn image(dim: u8, pairs: &[(f64, f64)], p: &ImageParams) -> Result<Vec<f32>, FeatureError> {
    if dim == 0 { h0_image(pairs, p) } else { h1_image(pairs, p) }
}

/// Validates the pairs and yields (birth, persistence) of those that enter the image.
fn points(pairs: &[(f64, f64)], p: &ImageParams) -> impl Iterator<Item = Result<(f64, f64), FeatureError>> {
    let max_eps = p.max_eps;
    let infinite = p.infinite_deaths;
    pairs.iter().enumerate().filter_map(move |(index, &(birth, death))| {
        if let Err(e) = check_pair(index, birth, death) {
            return Some(Err(e));
        }
        let death = if death.is_finite() {
            death
        } else {
            match infinite {
                InfiniteDeaths::Drop => return None,
                InfiniteDeaths::Clip => max_eps.max(birth),
            }
        };
        Some(Ok((birth, death - birth)))
    })
}

/// p^n, with 0^0 = 1 as in numpy (`pers ** n`).
fn weight(persistence: f64, power: f64) -> f64 {
    if power == 1.0 { persistence } else { persistence.powf(power) }
}

fn finish(image: Vec<f64>, normalise_max: bool) -> Vec<f32> {
    let scale = if normalise_max {
        let max = image.iter().copied().fold(0.0_f64, f64::max);
        if max > 0.0 { 1.0 / max } else { 1.0 }
    } else {
        1.0
    };
    image.into_iter().map(|v| (v * scale) as f32).collect()
}

/// The persistence image of a diagram of dimension ≥ 1 (the paper's H1 image).
///
/// `pairs` are (birth, death); deaths may be +inf (see [`ImageParams::infinite_deaths`]).
/// Returns `n_birth * n_pers` values, row-major `[birth][persistence]` (see the module docs
/// for the grid). Errors on invalid parameters or on a pair with NaN / non-finite birth /
/// death below birth.
pub fn h1_image(pairs: &[(f64, f64)], p: &ImageParams) -> Result<Vec<f32>, FeatureError> {
    let grid = Grid::new(p)?;
    let n_pers = grid.n_pers_h1;
    let mut image = vec![0.0_f64; grid.n_birth * n_pers];
    let (mut birth_mass, mut pers_mass) = (Vec::new(), Vec::new());
    for point in points(pairs, p) {
        let (birth, persistence) = point?;
        let w = weight(persistence, p.weight_power);
        if w == 0.0 {
            continue;
        }
        let first_birth = windowed_cell_masses(birth, grid.std, 0.0, grid.birth_width, grid.n_birth, &mut birth_mass);
        let first_pers = windowed_cell_masses(persistence, grid.std, 0.0, grid.pers_width_h1, n_pers, &mut pers_mass);
        for (i, &mb) in birth_mass.iter().enumerate() {
            let row_start = (first_birth + i) * n_pers + first_pers;
            let row = &mut image[row_start..row_start + pers_mass.len()];
            let scaled = w * mb;
            for (pixel, &mp) in row.iter_mut().zip(&pers_mass) {
                *pixel += scaled * mp;
            }
        }
    }
    Ok(finish(image, p.normalise_max))
}

/// The 1-D persistence image of an H0 diagram (over persistence; see the module docs).
///
/// Each pair contributes at its persistence `death − birth` (= death for Rips H0, whose births
/// are 0). Infinite deaths follow [`ImageParams::infinite_deaths`]; the authors drop H0's one
/// infinite bar, which is the default. Returns `max_eps / pixel_size` values.
pub fn h0_image(pairs: &[(f64, f64)], p: &ImageParams) -> Result<Vec<f32>, FeatureError> {
    let grid = Grid::new(p)?;
    // The authors' birth axis is [0, 1] in `1 / pixel_size` pixels.
    let authors_birth_pixels = match p.h0_variant {
        H0Variant::PersistenceMass => None,
        H0Variant::AuthorsBirthAveraged => Some(whole_steps("pixel_size", 1.0, p.pixel_size)? as f64),
    };
    let mut image = vec![0.0_f64; grid.n_pers_h0];
    let mut pers_mass = Vec::new();
    for point in points(pairs, p) {
        let (birth, persistence) = point?;
        let mut w = weight(persistence, p.weight_power);
        if let Some(n_birth_pixels) = authors_birth_pixels {
            // Birth-axis mass over [0, 1], averaged over the birth pixels.
            let below_one = normal::norm_cdf((1.0 - birth) / grid.std);
            let below_zero = normal::norm_cdf(-birth / grid.std);
            w *= (below_one - below_zero) / n_birth_pixels;
        }
        if w == 0.0 {
            continue;
        }
        let first = windowed_cell_masses(persistence, grid.std, 0.0, grid.pers_width_h0, grid.n_pers_h0, &mut pers_mass);
        for (pixel, &m) in image[first..first + pers_mass.len()].iter_mut().zip(&pers_mass) {
            *pixel += w * m;
        }
    }
    Ok(finish(image, p.normalise_max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_give_the_paper_sizes() {
        let p = ImageParams::default();
        assert_eq!(image_shape(1, &p).unwrap(), vec![200, 100]);
        assert_eq!(image_shape(0, &p).unwrap(), vec![200]);
        assert_eq!(h1_image(&[], &p).unwrap().len(), 20_000);
        assert_eq!(h0_image(&[], &p).unwrap().len(), 200);
        assert_eq!(image(2, &[], &p).unwrap().len(), 20_000);
    }

    #[test]
    fn single_point_is_a_product_of_pixel_masses() {
        // Point (1.05, 0.45) on a 2 × 1 grid of 0.1 pixels, variance 0.01 (std 0.1): pixel
        // (10, 4) is centred on the point and holds (Φ(0.5) − Φ(−0.5))² = 0.3829249225480262²
        // (tables: Φ(0.5) = 0.6914624612740131), times the weight 0.45.
        let p = ImageParams { max_eps: 2.0, kernel_variance: 0.01, ..ImageParams::default() };
        let img = h1_image(&[(1.05, 1.5)], &p).unwrap();
        let expected = 0.45 * 0.382_924_922_548_026_2_f64.powi(2);
        assert!((img[10 * 10 + 4] as f64 - expected).abs() < 1e-7 * expected);
    }
}
