//! The standard normal distribution's CDF and tail, and the Gaussian mass of grid cells.
//!
//! Built on the `libm` crate's `erfc` (a port of musl/FreeBSD's, accurate to about 1 ulp), which
//! keeps *relative* accuracy far into both tails, unlike `1 - erf`.

use std::f64::consts::FRAC_1_SQRT_2;

/// Φ(z) = P(Z ≤ z) for a standard normal Z; relative accuracy ~1e-15 also in the lower tail.
pub fn norm_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z * FRAC_1_SQRT_2)
}

/// 1 − Φ(z) = P(Z > z), computed directly so that it keeps relative accuracy in the upper tail.
pub fn norm_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z * FRAC_1_SQRT_2)
}

/// Beyond this many standard deviations from the mean a grid cell's mass is treated as 0. The
/// mass beyond it, 2·Φ(−9) ≈ 2.3e-19 of a point's total, is far below f64 resolution of any
/// pixel the point reaches, so windowing costs nothing in accuracy (see `images` for the bound
/// relative to the image maximum) while it skips the >90 % of a 200-pixel axis a point misses.
pub const WINDOW_STD_DEVS: f64 = 9.0;

/// Gaussian mass per cell of a uniform 1-D grid, restricted to the window where it is non-zero.
///
/// The grid has `n_cells` cells of width `width` starting at `origin` (cell `k` is
/// `[origin + k·width, origin + (k+1)·width]`). Writes into `mass` (cleared first) the mass of
/// N(`mean`, `std`²) in cells `first..first + mass.len()` and returns `first`; cells outside
/// that range lie wholly beyond [`WINDOW_STD_DEVS`] of the mean. Each cell is computed from the
/// tail nearer to it (Φ below the mean, 1 − Φ above), so no mass is lost to cancellation.
pub(crate) fn windowed_cell_masses(mean: f64, std: f64, origin: f64, width: f64, n_cells: usize, mass: &mut Vec<f64>) -> usize {
    mass.clear();
    let reach = WINDOW_STD_DEVS * std;
    let lo = ((mean - reach - origin) / width).floor();
    let hi = ((mean + reach - origin) / width).ceil();
    let n = n_cells as f64;
    if hi <= 0.0 || lo >= n {
        return 0;
    }
    let first_edge = lo.max(0.0) as usize;
    let last_edge = hi.min(n) as usize;
    // Signed tail at each edge: Φ(z) where z ≤ 0, −(1 − Φ(z)) where z > 0. The mass between
    // two edges is then the difference of like-signed values, or 1 − Φ − (1 − Φ') across the
    // mean, each without subtracting nearly equal numbers.
    let tail = |edge: usize| {
        let z = (origin + edge as f64 * width - mean) / std;
        if z <= 0.0 { (norm_cdf(z), false) } else { (norm_sf(z), true) }
    };
    let mut previous = tail(first_edge);
    for edge in first_edge + 1..=last_edge {
        let current = tail(edge);
        let ((lower, lower_above_mean), (upper, upper_above_mean)) = (previous, current);
        // Edges increase, so once an edge is above the mean every later one is too.
        let cell = if !upper_above_mean {
            upper - lower
        } else if lower_above_mean {
            lower - upper
        } else {
            1.0 - lower - upper
        };
        mass.push(cell);
        previous = current;
    }
    first_edge
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_masses_sum_to_the_covered_probability() {
        // Cells of width 0.1 over [0, 2]; N(1, 0.2²) is cut at ±5 std devs by the grid's ends,
        // so the masses must sum to P(|Z| ≤ 5) = 1 − 2Φ(−5) = 0.999999426697 (tables).
        let mut mass = Vec::new();
        let first = windowed_cell_masses(1.0, 0.2, 0.0, 0.1, 20, &mut mass);
        assert_eq!(first, 0);
        let total: f64 = mass.iter().sum();
        assert!((total - 0.999_999_426_697).abs() < 1e-12, "{total}");
        // Symmetric about the mean: cell 9 ([0.9,1.0]) and cell 10 ([1.0,1.1]) are equal (up to
        // the rounding of the edges 9·0.1 and 11·0.1).
        assert!((mass[9] - mass[10]).abs() < 1e-14);
    }

    #[test]
    fn window_excludes_far_cells() {
        let mut mass = Vec::new();
        // Mean 50.05 with std 0.1 on [0, 100]: only the cells meeting [49.15, 50.95] (9 std
        // devs either side) are computed: cells 491 to 509.
        let first = windowed_cell_masses(50.05, 0.1, 0.0, 0.1, 1000, &mut mass);
        assert_eq!(first, 491);
        assert_eq!(mass.len(), 19);
        // A mean far outside the grid yields no cells at all.
        assert_eq!(windowed_cell_masses(-5.0, 0.1, 0.0, 0.1, 10, &mut mass), 0);
        assert!(mass.is_empty());
    }
}
