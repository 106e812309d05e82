//! The pair force of Eq. 2–3 and its tabulated fast evaluation.
//!
//! The force on cell i from cell j acts along the unit vector from i towards j with magnitude
//! `J · f(r)`, `f(r) = e^(−r/l_A)/l_A − ρ·e^(−r/l_R)/l_R` (positive = attraction), the negative
//! derivative of the Morse-like potential `U(r) = −J [e^(−r/l_A) − ρ e^(−r/l_R)]`, for r < r_max.
//!
//! The step loop needs the force *vector* `J · f(r)/r · (x_j − x_i)`, so the table stores
//! `g(s) = f(√s)/√s` as a function of the squared distance s = r²: no square root and no
//! exponential per pair. The table is a piecewise cubic Hermite interpolant with exact values
//! and derivatives at the knots (written here because no crate offers an allocation-free,
//! branch-light lookup of this shape). Below `r_max / 4`, where `g` grows like 1/r, a second
//! table holds the smooth `f(r)` as a cubic in r, and `g = f(r)/r` costs one square root and one
//! division.

use super::params::ModelParams;

/// The exact, per-unit-adhesion pair force law `f(r)` and its derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceLaw {
    /// l_A.
    pub attraction_length: f64,
    /// l_R.
    pub repulsion_length: f64,
    /// ρ, the repulsive term's weight in the potential.
    pub repulsion_ratio: f64,
}

impl ForceLaw {
    /// The law of the given parameters.
    pub fn new(params: &ModelParams) -> Self {
        ForceLaw { attraction_length: params.attraction_length, repulsion_length: params.repulsion_length, repulsion_ratio: params.repulsion_ratio }
    }

    /// `f(r)` for J = 1: positive pulls the cells together.
    pub fn magnitude(&self, r: f64) -> f64 {
        let (la, lr) = (self.attraction_length, self.repulsion_length);
        (-r / la).exp() / la - self.repulsion_ratio * (-r / lr).exp() / lr
    }

    /// `f'(r)` for J = 1.
    pub fn derivative(&self, r: f64) -> f64 {
        let (la, lr) = (self.attraction_length, self.repulsion_length);
        -(-r / la).exp() / (la * la) + self.repulsion_ratio * (-r / lr).exp() / (lr * lr)
    }

    /// `g(s) = f(√s)/√s`, the factor that turns the separation vector into the force vector.
    /// Returns 0 for coincident cells (s = 0), whose direction is undefined.
    pub fn over_distance(&self, s: f64) -> f64 {
        if s <= 0.0 {
            return 0.0;
        }
        let r = s.sqrt();
        self.magnitude(r) / r
    }

    /// `dg/ds`.
    fn over_distance_slope(&self, s: f64) -> f64 {
        let r = s.sqrt();
        (self.derivative(r) / r - self.magnitude(r) / (r * r)) / (2.0 * r)
    }
}

/// Number of table intervals: 512 cubic pieces (16 KiB, fits the L1 cache with the cell
/// arrays) keep the interpolation error below 3e-8 relative (measured in the unit tests).
pub(crate) const TABLE_INTERVALS: usize = 512;

/// Number of intervals of the near-field table (r < r_max/4): 64 cubic pieces in r (2 KiB) keep
/// its error below 1e-9 relative (measured in the unit tests).
pub(crate) const NEAR_INTERVALS: usize = 64;

/// Tabulated `g(s)`: on `[s_lo, r_max²)` as a cubic in s, below `s_lo` through `f(r)` as a cubic
/// in r, zero beyond the cutoff.
#[derive(Clone, Debug)]
pub struct ForceTable {
    law: ForceLaw,
    s_lo: f64,
    inv_h: f64,
    /// Polynomial coefficients per interval in the local variable u ∈ [0, 1); one extra,
    /// all-zero entry absorbs every s ≥ r_max² without a branch.
    coefficients: Vec<Piece>,
    /// 1 / (the near-field table's interval in r).
    near_inv_h: f64,
    /// Cubic pieces of `f(r)` on `[0, r_max/4]`.
    near: Vec<Piece>,
}

/// A [`ForceTable`] as the SIMD kernel reads it: the coefficient arrays hold 4 values per
/// interval, each row 32-byte aligned; `coefficients` has TABLE_INTERVALS + 1 rows (the last all
/// zero), `near` NEAR_INTERVALS.
pub(crate) struct RawTable {
    pub s_lo: f64,
    pub inv_h: f64,
    pub coefficients: *const f64,
    pub near_inv_h: f64,
    pub near: *const f64,
}

/// One cubic piece, aligned so that it never straddles two cache lines.
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
struct Piece([f64; 4]);

impl Piece {
    /// c0 + u·(c1 + u·(c2 + u·c3)) in three fused multiply-adds, as the AVX2 kernel's `vfmadd`
    /// (each rounded once, exactly, so the two kernels' bits agree).
    #[inline(always)]
    fn at(&self, u: f64) -> f64 {
        let c = &self.0;
        u.mul_add(u.mul_add(u.mul_add(c[3], c[2]), c[1]), c[0])
    }
}

/// The cubic Hermite pieces of a function on `intervals` equal intervals of width `h` from
/// `start`: exact values and slopes at every knot, each piece a cubic in u ∈ [0, 1].
fn hermite_pieces(start: f64, h: f64, intervals: usize, value: impl Fn(f64) -> f64, slope: impl Fn(f64) -> f64) -> Vec<Piece> {
    let knot = |k: usize| start + k as f64 * h;
    (0..intervals)
        .map(|k| {
            let (a, b) = (knot(k), knot(k + 1));
            let (v0, v1) = (value(a), value(b));
            let (d0, d1) = (h * slope(a), h * slope(b));
            Piece([v0, d0, 3.0 * (v1 - v0) - 2.0 * d0 - d1, 2.0 * (v0 - v1) + d0 + d1])
        })
        .collect()
}

impl ForceTable {
    /// Builds the table for `law` with cutoff `r_max`.
    pub fn new(law: ForceLaw, r_max: f64) -> Self {
        let r_lo = r_max / 4.0;
        let s_lo = r_lo * r_lo;
        let h = (r_max * r_max - s_lo) / TABLE_INTERVALS as f64;
        let mut coefficients = hermite_pieces(s_lo, h, TABLE_INTERVALS, |s| law.over_distance(s), |s| law.over_distance_slope(s));
        coefficients.push(Piece([0.0; 4]));
        // Below r_max/4 g = f(r)/r grows like 1/r, which no cubic in s follows, but f itself is
        // smooth there. Overlapping cells are common in dense clusters (the potential is
        // attractive at every distance, so clusters collapse: 18 % of the listed pairs of an
        // L = 10 run at J = 0.01/0.13/0.17), and two exponentials per such pair were 17 % of
        // the run's time.
        let near_h = r_lo / NEAR_INTERVALS as f64;
        let near = hermite_pieces(0.0, near_h, NEAR_INTERVALS, |r| law.magnitude(r), |r| law.derivative(r));
        ForceTable { law, s_lo, inv_h: 1.0 / h, coefficients, near_inv_h: 1.0 / near_h, near }
    }

    /// `g(s)` for the squared distance `s`: 0 at and beyond the cutoff and for coincident cells
    /// (s = 0, no direction).
    #[inline(always)]
    pub fn over_distance(&self, s: f64) -> f64 {
        let t = (s - self.s_lo) * self.inv_h;
        if t < 0.0 {
            return self.near_over_distance(s);
        }
        // The clamp sends every s ≥ r_max² to the zero entry; `f64::min` also maps a NaN t to
        // TABLE_INTERVALS, so `clamped` is always in [0, TABLE_INTERVALS].
        let clamped = t.min(TABLE_INTERVALS as f64);
        // SAFETY: `clamped` is finite and in [0, TABLE_INTERVALS] (see above), so the cast is exact
        // truncation; the checked `as` cast costs a dozen instructions per pair on x86-64.
        let k = unsafe { clamped.to_int_unchecked::<u32>() } as usize;
        let u = t - k as f64;
        // SAFETY: k ≤ TABLE_INTERVALS and `coefficients` has TABLE_INTERVALS + 1 entries.
        unsafe { self.coefficients.get_unchecked(k) }.at(u)
    }

    /// `g(s)` below `s_lo`: the near-field cubic of f(r), divided by r.
    fn near_over_distance(&self, s: f64) -> f64 {
        if s <= 0.0 {
            return 0.0;
        }
        let r = s.sqrt();
        // r < r_max/4, so t < NEAR_INTERVALS but for rounding; the last piece is valid up to
        // u = 1, so the clamp loses nothing.
        let t = r * self.near_inv_h;
        let k = (t as usize).min(NEAR_INTERVALS - 1);
        let u = t - k as f64;
        self.near[k].at(u) / r
    }

    /// The table's numbers for the SIMD kernel, which must reproduce [`Self::over_distance`].
    pub(crate) fn raw_parts(&self) -> RawTable {
        RawTable {
            s_lo: self.s_lo,
            inv_h: self.inv_h,
            coefficients: self.coefficients.as_ptr() as *const f64,
            near_inv_h: self.near_inv_h,
            near: self.near.as_ptr() as *const f64,
        }
    }

    /// The exact law the table approximates.
    pub fn law(&self) -> &ForceLaw {
        &self.law
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_law() -> ForceLaw {
        ForceLaw::new(&ModelParams::default())
    }

    #[test]
    fn magnitude_matches_the_papers_formula_by_hand() {
        // f(1) = e^(-1/14)/14 - 0.25·e^(-2)/0.5 = 0.931063/14 - 0.5·0.135335 = 0.066504 - 0.067668.
        assert!((paper_law().magnitude(1.0) - (-0.001_163_2)).abs() < 1e-6);
        // f(0.5) = e^(-1/28)/14 - 0.5·e^(-1) = 0.964916/14 - 0.183940 = 0.068923 - 0.183940 (repulsive).
        assert!((paper_law().magnitude(0.5) - (-0.115_017)).abs() < 1e-6);
        // f(1.5) = e^(-3/28)/14 - 0.5·e^(-3) = 0.898397/14 - 0.024894 = 0.064171 - 0.024894 (attractive).
        assert!((paper_law().magnitude(1.5) - 0.039_278).abs() < 1e-6);
    }

    #[test]
    fn zero_crossing_is_near_1_01() {
        // Root of e^(-r/14)/14 = 0.5 e^(-2r): r = ln 7 / (2 - 1/14) = 1.00899...
        let root = 7.0_f64.ln() / (2.0 - 1.0 / 14.0);
        let law = paper_law();
        assert!(law.magnitude(root).abs() < 1e-15);
        assert!(law.magnitude(root - 0.01) < 0.0, "repulsive inside the zero");
        assert!(law.magnitude(root + 0.01) > 0.0, "attractive outside the zero");
        assert!((root - 1.009).abs() < 1e-3);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let law = paper_law();
        for &r in &[0.3, 0.8, 1.0, 1.4] {
            let h = 1e-6;
            let fd = (law.magnitude(r + h) - law.magnitude(r - h)) / (2.0 * h);
            assert!((law.derivative(r) - fd).abs() < 1e-8, "r = {r}");
        }
    }

    #[test]
    fn table_relative_error_below_1e_minus_6() {
        let law = paper_law();
        let table = ForceTable::new(law, 1.5);
        let mut worst = 0.0_f64;
        let mut worst_relative = 0.0_f64;
        let samples = 200_000;
        for i in 0..samples {
            let r = 1e-3 + (1.5 - 1e-3) * (i as f64 + 0.5) / samples as f64;
            let s = r * r;
            let exact = law.magnitude(r) / r;
            // Relative to the size of the two cancelling terms, so the zero crossing at r ≈ 1.01
            // (where |f| → 0) does not make the criterion meaningless.
            let (la, lr) = (14.0, 0.5);
            let scale = ((-r / la).exp() / la + 0.25 * (-r / lr).exp() / lr) / r;
            let err = (table.over_distance(s) - exact).abs() / scale;
            worst = worst.max(err);
            // Away from the zero crossing, also relative to the value itself.
            if (r - 1.009).abs() > 0.01 {
                let relative = (table.over_distance(s) - exact).abs() / exact.abs();
                worst_relative = worst_relative.max(relative);
                assert!(relative <= 1e-6, "r = {r}: relative error {relative}");
            }
        }
        eprintln!("worst table error: {worst:e} of the term scale, {worst_relative:e} of |g| (|r - 1.009| > 0.01)");
        assert!(worst <= 1e-6, "worst scaled error {worst}");
    }

    #[test]
    fn near_field_table_follows_the_formula_to_1e_minus_9() {
        let law = paper_law();
        let table = ForceTable::new(law, 1.5);
        let samples = 100_000;
        let mut worst = 0.0_f64;
        for i in 0..samples {
            // Down to r = 1e-6: f(0) = 1/14 - 0.5 ≠ 0, so g is far from zero everywhere here.
            let r = 1e-6 + (0.375 - 1e-6) * (i as f64 + 0.5) / samples as f64;
            let exact = law.magnitude(r) / r;
            let relative = (table.over_distance(r * r) - exact).abs() / exact.abs();
            worst = worst.max(relative);
        }
        eprintln!("worst near-field error: {worst:e} of |g|");
        assert!(worst <= 1e-9, "worst relative error {worst}");
        // Either side of s_lo the two tables agree with each other as well as with the law.
        let s_lo = 0.375_f64 * 0.375;
        let (below, above) = (table.over_distance(s_lo * (1.0 - 1e-12)), table.over_distance(s_lo));
        assert!((below - above).abs() <= 1e-8 * above.abs(), "{below} vs {above}");
    }

    #[test]
    fn table_is_zero_at_and_beyond_cutoff_and_finite_at_zero() {
        let table = ForceTable::new(paper_law(), 1.5);
        assert_eq!(table.over_distance(2.25), 0.0);
        assert_eq!(table.over_distance(2.2501), 0.0);
        assert_eq!(table.over_distance(1e9), 0.0);
        assert_eq!(table.over_distance(0.0), 0.0);
        assert!(table.over_distance(2.2499) > 0.0, "attractive just inside the cutoff");
    }
}
