//! The pair-force kernel: the hot loop of the step, in two passes.
//!
//! Pass 1 evaluates the force vector of every listed pair into per-pair buffers; it has no
//! dependencies between pairs, so on x86-64 CPUs with AVX2 it runs four pairs at a time (an
//! AVX-512 kernel of eight pairs measured 1.09–1.20× slower on this project's Skylake-class
//! machine, BENCHMARKS.md). Pass 2 scatters the pair forces onto the cells in list order
//! (Newton's third law: +g on i, −g on j), scalar.
//!
//! Both pass-1 paths perform the same IEEE operations in the same order, so the AVX2 path is
//! bit-identical to the portable one: results do not depend on the CPU's features. The table's
//! cubic is evaluated with three fused multiply-adds in both (`f64::mul_add` and `vfmadd`: an
//! IEEE fma is rounded once, exactly, wherever it runs; measured 0.91× the time of separate
//! multiplies and adds, BENCHMARKS.md); everything else is separate multiplies and adds.
//! Written by hand (std::arch) because no stable portable-SIMD crate offers the table lookups
//! this needs and auto-vectorisation does not produce them.

use super::force::{ForceTable, NEAR_INTERVALS, TABLE_INTERVALS};
use super::neighbours::VerletList;

/// Which pass-1 implementation a simulation uses; chosen once per simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelKind {
    /// Portable scalar code.
    Scalar,
    /// Four pairs per iteration with AVX2 and FMA (x86-64 only, detected at run time).
    Avx2,
}

impl KernelKind {
    /// The fastest kernel this CPU supports. Unoptimised (debug) builds take the portable one:
    /// without optimisation every intrinsic is a function call and the AVX2 path runs at half the
    /// scalar speed. Both give bit-identical results, so this changes speed only.
    pub fn detect() -> Self {
        if cfg!(debug_assertions) {
            return KernelKind::Scalar;
        }
        if KernelKind::Avx2.available() { KernelKind::Avx2 } else { KernelKind::Scalar }
    }

    /// Whether this CPU can run the kernel.
    pub fn available(self) -> bool {
        match self {
            KernelKind::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            KernelKind::Avx2 => std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// Pass 1: `pair_force[p] = J_p · g(s_p) · (dx_p, dy_p)` for every pair p of `list`.
/// Panics if the list refers to cells beyond `x.len()` (an internal invariant, checked once).
pub(crate) fn pair_forces(kind: KernelKind, list: &VerletList, x: &[f64], y: &[f64], table: &ForceTable, pair_force: &mut [[f64; 2]]) {
    let n_pairs = list.len();
    assert!(x.len() == y.len() && pair_force.len() >= n_pairs);
    let columns = [list.second.len(), list.strength.len(), list.shift_x.len(), list.shift_y.len()];
    assert!(columns.iter().all(|&c| c == n_pairs), "pair list columns differ in length");
    // Every pair has first < second ≤ max_index (VerletList::rebuild), so this bounds both indices.
    assert!(list.is_empty() || (list.max_index as usize) < x.len(), "pair list refers to a missing cell");
    let done = match kind {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: Avx2 is only selected after run-time detection of AVX2 and FMA (`KernelKind::available`);
        // the index bounds the unchecked loads rely on were asserted above.
        KernelKind::Avx2 => unsafe { avx2::pair_forces(list, x, y, table, pair_force) },
        _ => 0,
    };
    for (p, out) in pair_force.iter_mut().enumerate().take(n_pairs).skip(done) {
        *out = one_pair_force(list, p, x, y, table);
    }
}

/// The force vector of pair p, portable version (the reference for the AVX2 path).
#[inline(always)]
fn one_pair_force(list: &VerletList, p: usize, x: &[f64], y: &[f64], table: &ForceTable) -> [f64; 2] {
    let (i, j) = (list.first[p] as usize, list.second[p] as usize);
    let dx = x[j] - x[i] + list.shift_x[p];
    let dy = y[j] - y[i] + list.shift_y[p];
    let c = list.strength[p] * table.over_distance(dx * dx + dy * dy);
    [c * dx, c * dy]
}

/// Pass 2: adds the pair forces to the cells, +g on the lower index and −g on the higher one, in
/// list order (a fixed order, so the rounding is reproducible). The (x, y) pairs are interleaved
/// so that each update is one two-lane add.
/// Panics if the list refers to cells beyond `force.len()` (an internal invariant, checked once).
pub(crate) fn accumulate(list: &VerletList, pair_force: &[[f64; 2]], force: &mut [[f64; 2]]) {
    assert!(list.is_empty() || (list.max_index as usize) < force.len(), "pair list refers to a missing cell");
    for ((&i, &j), g) in list.first.iter().zip(&list.second).zip(pair_force) {
        // SAFETY: i < j ≤ list.max_index < force.len() (asserted above). The bounds checks would
        // double the cost of this loop.
        unsafe {
            let fi = force.get_unchecked_mut(i as usize);
            fi[0] += g[0];
            fi[1] += g[1];
            let fj = force.get_unchecked_mut(j as usize);
            fj[0] -= g[0];
            fj[1] -= g[1];
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;
    use std::arch::x86_64::*;

    /// Pass 1 on whole groups of four pairs; returns how many pairs it did (the caller does the rest).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA, every index in `list` must be < `x.len()` = `y.len()`, and
    /// `pair_force` must hold at least `list.len()` values.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn pair_forces(list: &VerletList, x: &[f64], y: &[f64], table: &ForceTable, pair_force: &mut [[f64; 2]]) -> usize {
        let groups = list.len() / 4;
        let table = table.raw_parts();
        let s_lo = _mm256_set1_pd(table.s_lo);
        let inv_h = _mm256_set1_pd(table.inv_h);
        let top = _mm256_set1_pd(TABLE_INTERVALS as f64);
        let near_inv_h = _mm256_set1_pd(table.near_inv_h);
        let near_top = _mm256_set1_pd((NEAR_INTERVALS - 1) as f64);
        let zero = _mm256_setzero_pd();
        let (xs, ys) = (x.as_ptr(), y.as_ptr());
        let (first, second, strength) = (list.first.as_ptr(), list.second.as_ptr(), list.strength.as_ptr());
        let (shift_x, shift_y) = (list.shift_x.as_ptr(), list.shift_y.as_ptr());
        let out = pair_force.as_mut_ptr() as *mut f64;
        for group in 0..groups {
            let p = 4 * group;
            // SAFETY (whole block): p + 3 < list.len() ≤ every buffer's length; cell indices are
            // < x.len() by the caller's contract; table indices are clamped below to the rows
            // that exist (see `RawTable`).
            unsafe {
                // Plain loads and inserts: measured faster here than vgatherdpd.
                let i = [*first.add(p) as usize, *first.add(p + 1) as usize, *first.add(p + 2) as usize, *first.add(p + 3) as usize];
                let j = [*second.add(p) as usize, *second.add(p + 1) as usize, *second.add(p + 2) as usize, *second.add(p + 3) as usize];
                let xi = _mm256_set_pd(*xs.add(i[3]), *xs.add(i[2]), *xs.add(i[1]), *xs.add(i[0]));
                let yi = _mm256_set_pd(*ys.add(i[3]), *ys.add(i[2]), *ys.add(i[1]), *ys.add(i[0]));
                let xj = _mm256_set_pd(*xs.add(j[3]), *xs.add(j[2]), *xs.add(j[1]), *xs.add(j[0]));
                let yj = _mm256_set_pd(*ys.add(j[3]), *ys.add(j[2]), *ys.add(j[1]), *ys.add(j[0]));
                let dx = _mm256_add_pd(_mm256_sub_pd(xj, xi), _mm256_loadu_pd(shift_x.add(p)));
                let dy = _mm256_add_pd(_mm256_sub_pd(yj, yi), _mm256_loadu_pd(shift_y.add(p)));
                let s = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
                let t = _mm256_sub_pd(s, s_lo);
                let t = _mm256_mul_pd(t, inv_h);
                // min(t, top) returns `top` for a NaN t, like f64::min in the scalar path; the max
                // only keeps the index of below-table lanes valid (they are recomputed below).
                let clamped = _mm256_max_pd(_mm256_min_pd(t, top), zero);
                let mut g = cubic(table.coefficients, clamped, t);
                let below = _mm256_cmp_pd::<_CMP_LT_OQ>(t, zero);
                if _mm256_movemask_pd(below) != 0 {
                    // Overlapping cells (r < r_max/4), as `ForceTable::near_over_distance`: the
                    // near-field cubic in r = √s, divided by r, and 0 for coincident cells.
                    let r = _mm256_sqrt_pd(s);
                    let near_t = _mm256_mul_pd(r, near_inv_h);
                    let near = _mm256_div_pd(cubic(table.near, _mm256_min_pd(near_t, near_top), near_t), r);
                    let near = _mm256_blendv_pd(near, zero, _mm256_cmp_pd::<_CMP_LE_OQ>(s, zero));
                    g = _mm256_blendv_pd(g, near, below);
                }
                let c = _mm256_mul_pd(_mm256_loadu_pd(strength.add(p)), g);
                let (gx, gy) = (_mm256_mul_pd(c, dx), _mm256_mul_pd(c, dy));
                // Interleave to [gx0 gy0 gx1 gy1], [gx2 gy2 gx3 gy3].
                let (low, high) = (_mm256_unpacklo_pd(gx, gy), _mm256_unpackhi_pd(gx, gy));
                _mm256_storeu_pd(out.add(2 * p), _mm256_permute2f128_pd::<0x20>(low, high));
                _mm256_storeu_pd(out.add(2 * p + 4), _mm256_permute2f128_pd::<0x31>(low, high));
            }
        }
        4 * groups
    }

    /// The cubic of each lane's table row: row k = trunc(`clamped`) of `coefficients`, evaluated
    /// at u = t − k as fma(u, fma(u, fma(u, c3, c2), c1), c0), the scalar path's operations.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA; every lane of `clamped` must be a non-negative index of a row
    /// of `coefficients` (4 values, 32-byte aligned).
    #[target_feature(enable = "avx2,fma")]
    unsafe fn cubic(coefficients: *const f64, clamped: __m256d, t: __m256d) -> __m256d {
        let k = _mm256_cvttpd_epi32(clamped);
        let u = _mm256_sub_pd(t, _mm256_cvtepi32_pd(k));
        // Each lane's cubic piece is one aligned 32-byte row [c0 c1 c2 c3]; a 4×4 transpose
        // turns the four rows into coefficient vectors (cheaper here than four gathers).
        // SAFETY: the rows exist and are aligned (the caller's contract).
        let (r0, r1, r2, r3) = unsafe {
            (
                _mm256_load_pd(coefficients.add(4 * _mm_extract_epi32::<0>(k) as usize)),
                _mm256_load_pd(coefficients.add(4 * _mm_extract_epi32::<1>(k) as usize)),
                _mm256_load_pd(coefficients.add(4 * _mm_extract_epi32::<2>(k) as usize)),
                _mm256_load_pd(coefficients.add(4 * _mm_extract_epi32::<3>(k) as usize)),
            )
        };
        let (t0, t1) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
        let (t2, t3) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
        let c0 = _mm256_permute2f128_pd::<0x20>(t0, t2);
        let c1 = _mm256_permute2f128_pd::<0x20>(t1, t3);
        let c2 = _mm256_permute2f128_pd::<0x31>(t0, t2);
        let c3 = _mm256_permute2f128_pd::<0x31>(t1, t3);
        _mm256_fmadd_pd(u, _mm256_fmadd_pd(u, _mm256_fmadd_pd(u, c3, c2), c1), c0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelParams;
    use crate::model::force::ForceLaw;

    /// Pairs covering every regime: overlapping (the near-field table), coincident, tabulated,
    /// beyond the cutoff, across the periodic edge, and a group remainder.
    fn sample() -> (VerletList, Vec<f64>, Vec<f64>) {
        let mut x = Vec::new();
        let mut y = Vec::new();
        let mut list = VerletList::default();
        for k in 0..41 {
            // 0.02 … 1.74, but pair 21 (in the sixth group of four) is two coincident cells:
            // no direction, zero force.
            let r = if k == 21 { 0.0 } else { 0.02 + 0.043 * k as f64 };
            let a = 0.3 * k as f64;
            x.extend([0.0, r * a.cos()]);
            y.extend([0.0, r * a.sin()]);
            list.first.push(2 * k);
            list.second.push(2 * k + 1);
            list.strength.push(0.01 + 0.006 * k as f64);
            // Every third pair is stored through a periodic image of a box with L = 20.
            let shift = if k % 3 == 0 { 40.0 } else { 0.0 };
            x[2 * k as usize + 1] -= shift;
            list.shift_x.push(shift);
            list.shift_y.push(0.0);
        }
        list.max_index = *list.second.iter().max().unwrap();
        (list, x, y)
    }

    #[test]
    fn scalar_kernel_matches_the_formula() {
        // The table is accurate to 3e-8 relative (force.rs tests the 1e-6 bound); 1e-7 here.
        let (list, x, y) = sample();
        let law = ForceLaw::new(&ModelParams::default());
        let table = ForceTable::new(law, 1.5);
        let mut forces = vec![[0.0; 2]; list.len()];
        pair_forces(KernelKind::Scalar, &list, &x, &y, &table, &mut forces);
        for p in 0..list.len() {
            let [gx, gy] = forces[p];
            let (dx, dy) = (x[2 * p + 1] - x[2 * p] + list.shift_x[p], y[2 * p + 1] - y[2 * p]);
            let r = dx.hypot(dy);
            if r == 0.0 {
                assert_eq!((gx, gy), (0.0, 0.0), "coincident cells");
                continue;
            }
            let magnitude = if r < 1.5 { list.strength[p] * ((-r / 14.0).exp() / 14.0 - 0.5 * (-2.0 * r).exp()) } else { 0.0 };
            let (ex, ey) = (magnitude * dx / r, magnitude * dy / r);
            assert!(
                (gx - ex).abs() <= 1e-7 * magnitude.abs().max(1e-6) && (gy - ey).abs() <= 1e-7 * magnitude.abs().max(1e-6),
                "pair {p} r {r}: ({gx}, {gy}) vs ({ex}, {ey})"
            );
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_kernel_is_bit_identical_to_scalar() {
        if !KernelKind::Avx2.available() {
            // Nothing to compare on this CPU, so the engine must refuse the kernel rather than
            // fall back to the scalar one in silence.
            let mut engine = crate::model::Engine::new(&ModelParams::default(), 1).unwrap();
            assert!(engine.set_kernel(KernelKind::Avx2).is_err(), "AVX2 kernel accepted on a CPU without AVX2 and FMA");
            return;
        }
        let (list, x, y) = sample();
        let table = ForceTable::new(ForceLaw::new(&ModelParams::default()), 1.5);
        let n = list.len();
        let (mut scalar, mut simd) = (vec![[0.0; 2]; n], vec![[0.0; 2]; n]);
        pair_forces(KernelKind::Scalar, &list, &x, &y, &table, &mut scalar);
        pair_forces(KernelKind::Avx2, &list, &x, &y, &table, &mut simd);
        for p in 0..n {
            assert_eq!(scalar[p].map(f64::to_bits), simd[p].map(f64::to_bits), "pair {p}");
        }
    }

    #[test]
    fn accumulate_applies_newtons_third_law() {
        let mut list = VerletList::default();
        list.first.extend([0, 0, 1]);
        list.second.extend([1, 2, 2]);
        list.max_index = 2;
        let pair_force = [[1.0, 0.5], [2.0, -1.0], [4.0, 0.25]];
        let mut force = vec![[0.0; 2]; 3];
        accumulate(&list, &pair_force, &mut force);
        assert_eq!(force, vec![[3.0, -0.5], [3.0, -0.25], [-6.0, 0.75]]);
    }
}
