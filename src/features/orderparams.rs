//! Classical order parameters: radial (homotypic, heterotypic) and angular distributions, as
//! defined in the authors' `Compute OP Features.ipynb` (dbhaskar92/Coculture-ABM-Model).
//!
//! With N cells at x_i of type τ(i), N_k cells of type k, and sums over ordered pairs i ≠ j:
//!
//! | subset      | homotypic R (norm. N²)  | heterotypic R̃                                   | angular Θ (norm. N²) |
//! |-------------|-------------------------|--------------------------------------------------|----------------------|
//! | `All`       | all j                   | τ(i) ≠ τ(j), over N²                             | all j                |
//! | `Type(k)`   | τ(j) = k                | τ(i) = k, τ(j) ≠ k, over N·N_k                   | τ(j) = k             |
//!
//! R(r) counts pairs with |x_j − x_i| ≤ r; Θ(θ) pairs whose displacement x_j − x_i has its
//! angle (atan2, mapped to [0, 2π)) in the bin around θ. As r → ∞ (all pairs within r),
//! R → (N − 1)/N, R_k → N_k (N − 1)/N², R̃ → 2 N_B N_O/N² and R̃_k → (N − N_k)/N, exactly;
//! the Θ bins sum to (N − 1)/N. (The R → 1, R_B → N_B/N are the large-N limits.)
//! With two types `Type(0)`, `Type(1)` are the paper's B and O; more types generalise as above.
//! An empty type gives zero heterotypic curves (its normaliser N·N_k is 0).
//!
//! # Grids
//!
//! * r: `n_r` values from 0 to `r_max` **inclusive**, numpy's `linspace(0, 20, 100)` exactly
//!   (step 20/99): the authors' code, and "100 values over [0, 20]" read as the closed interval.
//! * θ, [`AngularBins::Centred`] (default): centres `θ_k = 2πk/n_theta`, `k = 0..n_theta`,
//!   bins `[θ_k − π/n_theta, θ_k + π/n_theta)`, the bin around 0 wrapping round to just below
//!   2π. The bins tile the circle with equal widths, so every pair falls in exactly one — the
//!   natural reading of "100 values over [0, 2π)" and "the bin around θ".
//! * θ, [`AngularBins::AuthorsLinspace`]: the authors' code, centres `linspace(0, 2π, n)`
//!   (2π included), bins `[c_k − w/2, c_k + w/2)` with `w = 2π/(n − 1)` and no wrapping: the
//!   first and last bins are half-width and hold the angles just above 0 and just below 2π.
//!
//! The authors' code also counts each cell with itself (distance 0 ≤ r; angle atan2(0, 0) = 0),
//! which adds N_k/N² to every R_k value (1/N to R) and 1/N to Θ(0); the definitions above,
//! which we follow, exclude j = i.
//!
//! # Periodic boundaries
//!
//! With `periodic = Some(L)` the domain is the square [−L, L)² and displacements use the
//! minimum image, `dx − 2L · round(dx / 2L)` (ties to even, as numpy). Off by default, as the
//! authors.
//!
//! # Cost
//!
//! Radial: one pass over unordered pairs into a histogram of first-grid-index per pair of
//! types, then cumulative sums — O(N² + n_r) rather than O(N² n_r), and every subset from the
//! same pass ([`radial_blocks`]). Cells are swept in x order (x wrapped into one period when
//! periodic) and pairs more than `r_max` apart along x are never visited. Angular: every
//! ordered pair counts (no radius cut-off), O(N²); bins come from a fast approximate atan2
//! except within 1e-4 rad of a bin edge, where atan2 decides, so they are atan2's bins exactly.
//! Counts are integers, so results are exact and independent of summation order.

use serde::{Deserialize, Serialize};

use std::f64::consts::{FRAC_PI_2, PI};

use super::{FeatureError, require_positive};

/// Which cells an order-parameter curve is about (see the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Subset {
    /// All cells.
    All,
    /// Cells of one type (0 = blue, 1 = orange in the paper's two-type runs).
    Type(u8),
}

/// How the angular bins are laid out (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AngularBins {
    /// `n_theta` equal bins centred at 2πk/n_theta, tiling the circle.
    Centred,
    /// The authors' code: centres `linspace(0, 2π, n_theta)`, half-width end bins.
    AuthorsLinspace,
}

/// Parameters of the order parameters. Defaults are the paper's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrderParams {
    /// Largest radius of the r grid (included). Default 20.
    pub r_max: f64,
    /// Number of r values, ≥ 2. Default 100.
    pub n_r: usize,
    /// Number of angular bins, ≥ 2. Default 100.
    pub n_theta: usize,
    /// `Some(L)`: periodic square domain [−L, L)², minimum-image displacements. Default `None`.
    pub periodic: Option<f64>,
    /// Angular bin layout. Default [`AngularBins::Centred`].
    pub angular_bins: AngularBins,
}

impl Default for OrderParams {
    fn default() -> Self {
        Self { r_max: 20.0, n_r: 100, n_theta: 100, periodic: None, angular_bins: AngularBins::Centred }
    }
}

fn check_params(p: &OrderParams) -> Result<(), FeatureError> {
    require_positive("r_max", p.r_max)?;
    for (field, value) in [("n_r", p.n_r), ("n_theta", p.n_theta)] {
        if !(2..=1_000_000).contains(&value) {
            return Err(FeatureError::InvalidParameter { field, value: value.to_string(), allowed: "an integer from 2 to 1e6".into() });
        }
    }
    if let Some(half_width) = p.periodic {
        require_positive("periodic", half_width)?;
    }
    Ok(())
}

fn check_cells(x: &[f64], y: &[f64], cell_type: &[u8]) -> Result<(), FeatureError> {
    if x.len() != y.len() || x.len() != cell_type.len() {
        return Err(FeatureError::LengthMismatch { x: x.len(), y: y.len(), cell_type: cell_type.len() });
    }
    match x.iter().zip(y).position(|(a, b)| !(a.is_finite() && b.is_finite())) {
        Some(index) => Err(FeatureError::InvalidPosition { index, x: x[index], y: y[index] }),
        None => Ok(()),
    }
}

/// The r values: numpy's `linspace(0, r_max, n_r)` bit for bit (`k · step`, last = `r_max`).
pub fn radial_grid(p: &OrderParams) -> Result<Vec<f64>, FeatureError> {
    check_params(p)?;
    let step = p.r_max / (p.n_r - 1) as f64;
    let mut grid: Vec<f64> = (0..p.n_r).map(|k| k as f64 * step).collect();
    grid[p.n_r - 1] = p.r_max;
    Ok(grid)
}

/// The angular bin centres θ_k (see [`AngularBins`]).
pub fn angular_grid(p: &OrderParams) -> Result<Vec<f64>, FeatureError> {
    check_params(p)?;
    let tau = std::f64::consts::TAU;
    Ok(match p.angular_bins {
        AngularBins::Centred => (0..p.n_theta).map(|k| tau * k as f64 / p.n_theta as f64).collect(),
        AngularBins::AuthorsLinspace => {
            let step = tau / (p.n_theta - 1) as f64;
            let mut grid: Vec<f64> = (0..p.n_theta).map(|k| k as f64 * step).collect();
            grid[p.n_theta - 1] = tau;
            grid
        }
    })
}

/// Displacement x_j − x_i along one axis, wrapped to the minimum image when periodic.
fn displacement(delta: f64, period: Option<f64>) -> f64 {
    match period {
        Some(period) => delta - period * (delta / period).round_ties_even(),
        None => delta,
    }
}

/// The cells with their types mapped to dense indices `0..n_kinds` (in increasing type
/// order), so that per-type-pair histograms stay small whatever `u8` labels are used.
struct Kinds {
    dense: Vec<usize>,
    /// `index_of[t]`: dense index of type `t`, if present.
    index_of: [Option<usize>; 256],
    count: Vec<usize>,
}

impl Kinds {
    fn new(cell_type: &[u8]) -> Self {
        let mut present = [false; 256];
        for &t in cell_type {
            present[usize::from(t)] = true;
        }
        let mut index_of = [None; 256];
        let mut n_kinds = 0;
        for (t, _) in present.iter().enumerate().filter(|(_, p)| **p) {
            index_of[t] = Some(n_kinds);
            n_kinds += 1;
        }
        let dense: Vec<usize> = cell_type
            .iter()
            // Always Some: every label present was numbered just above.
            .map(|&t| index_of[usize::from(t)].unwrap_or(0))
            .collect();
        let mut count = vec![0; n_kinds];
        for &d in &dense {
            count[d] += 1;
        }
        Self { dense, index_of, count }
    }

    fn n_kinds(&self) -> usize {
        self.count.len()
    }
}

/// Largest radial (per type pair) or angular (per type) histogram accepted (800 MB of counts).
const MAX_HISTOGRAM: usize = 100_000_000;

/// The radial block of `subset`: `n_r` homotypic values then `n_r` heterotypic values
/// (2 × 100 = the paper's 200 per subset), on [`radial_grid`].
pub fn radial(x: &[f64], y: &[f64], cell_type: &[u8], subset: Subset, p: &OrderParams) -> Result<Vec<f32>, FeatureError> {
    let mut blocks = radial_blocks(x, y, cell_type, &[subset], p)?;
    Ok(blocks.swap_remove(0))
}

/// [`radial`] for several subsets at once, from a single pass over the pairs (the pass
/// histograms every pair of types, from which each subset's curves are sums).
pub fn radial_blocks(x: &[f64], y: &[f64], cell_type: &[u8], subsets: &[Subset], p: &OrderParams) -> Result<Vec<Vec<f32>>, FeatureError> {
    check_cells(x, y, cell_type)?;
    let r_grid = radial_grid(p)?;
    let n_r = r_grid.len();
    let kinds = Kinds::new(cell_type);
    let n_kinds = kinds.n_kinds();
    // Refuse histograms that would not fit in memory rather than abort allocating them.
    if n_kinds * n_kinds * (n_r + 1) > MAX_HISTOGRAM {
        return Err(FeatureError::InvalidParameter {
            field: "n_r",
            value: n_r.to_string(),
            allowed: format!("(n_r + 1) × (number of cell types)² ≤ {MAX_HISTOGRAM}; there are {n_kinds} types"),
        });
    }
    // first_index[(a * n_kinds + b) * (n_r + 1) + k]: ordered pairs (i, j) with dense types
    // (a, b) whose distance first satisfies d <= r_k at grid index k; slot k = n_r holds the
    // pairs beyond r_max, which no curve counts.
    let first_index = pair_distance_histogram(x, y, &kinds.dense, n_kinds, &r_grid, p);
    let histogram = |a: usize, b: usize| &first_index[(a * n_kinds + b) * (n_r + 1)..][..n_r];

    let n = x.len() as f64;
    Ok(subsets
        .iter()
        .map(|&subset| {
            let mut homotypic = vec![0_u64; n_r];
            let mut heterotypic = vec![0_u64; n_r];
            let add = |target: &mut Vec<u64>, a: usize, b: usize| {
                for (t, &c) in target.iter_mut().zip(histogram(a, b)) {
                    *t += c;
                }
            };
            let het_norm = match subset {
                Subset::All => {
                    for a in 0..n_kinds {
                        for b in 0..n_kinds {
                            add(&mut homotypic, a, b);
                            if a != b {
                                add(&mut heterotypic, a, b);
                            }
                        }
                    }
                    n * n
                }
                Subset::Type(t) => match kinds.index_of[usize::from(t)] {
                    // A type with no cells: nothing to count, and N·N_k = 0.
                    None => 0.0,
                    Some(k) => {
                        for other in 0..n_kinds {
                            add(&mut homotypic, other, k);
                            if other != k {
                                add(&mut heterotypic, k, other);
                            }
                        }
                        n * kinds.count[k] as f64
                    }
                },
            };
            let mut block = cumulative_fraction(&homotypic, n * n);
            block.extend(cumulative_fraction(&heterotypic, het_norm));
            block
        })
        .collect())
}

/// Histogram of ordered pairs by (type of i, type of j, first r index with d <= r).
fn pair_distance_histogram(x: &[f64], y: &[f64], dense_type: &[usize], n_kinds: usize, r_grid: &[f64], p: &OrderParams) -> Vec<u64> {
    let n = x.len();
    let inv_step = 1.0 / r_grid[1];
    let period = p.periodic.map(|half_width| 2.0 * half_width);
    // Sweep key: x, or x wrapped into [0, period). Cells are visited in key order so that the
    // inner loops stop at the first cell too far away along x.
    let keys: Vec<f64> = x
        .iter()
        .map(|&xi| match period {
            Some(period) => xi - period * (xi / period).floor(),
            None => xi,
        })
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
    let ks: Vec<f64> = order.iter().map(|&i| keys[i]).collect();
    let xs: Vec<f64> = order.iter().map(|&i| x[i]).collect();
    let ys: Vec<f64> = order.iter().map(|&i| y[i]).collect();
    let ts: Vec<usize> = order.iter().map(|&i| dense_type[i]).collect();
    // Slack so that the rounding of wrapped keys can never skip a pair within r_max; the extra
    // pairs it lets through are rejected by the exact distance test.
    let reach = p.r_max * (1.0 + 1e-12) + period.map_or(0.0, |period| 1e-12 * period);
    // With a period longer than 2·reach, the cells within reach of cell i along x form two
    // disjoint runs of the sorted order: just after i, and (wrapping round) at the far end.
    // With a shorter one every pair is a candidate.
    let sweep = period.is_none_or(|period| period > 2.0 * reach);

    // One slot per grid value plus one for pairs beyond r_max.
    let stride = r_grid.len() + 1;
    let mut first_index = vec![0_u64; n_kinds * n_kinds * stride];
    // For cell i the candidates are j in i+1..forward_end (key within reach to the right) and
    // j in wrapped_start..n (key within reach of i's, wrapping round). Keys are sorted, so
    // both bounds only move forward as i grows.
    let (mut forward_end, mut wrapped_start) = (0, 0);
    for i in 0..n {
        if sweep {
            forward_end = forward_end.max(i + 1);
            while forward_end < n && ks[forward_end] - ks[i] <= reach {
                forward_end += 1;
            }
        } else {
            forward_end = n;
        }
        wrapped_start = match (sweep, period) {
            (true, Some(period)) => {
                while wrapped_start < n && ks[wrapped_start] - ks[i] < period - reach {
                    wrapped_start += 1;
                }
                wrapped_start.max(forward_end)
            }
            _ => n,
        };
        for j in (i + 1..forward_end).chain(wrapped_start..n) {
            // Displacements from the original coordinates, exactly as the definitions take them.
            let dx = displacement(xs[j] - xs[i], period);
            let dy = displacement(ys[j] - ys[i], period);
            let distance = (dx * dx + dy * dy).sqrt();
            let k = first_radius_at_least(distance, r_grid, inv_step);
            // Both orders of the pair: (i, j) and (j, i).
            first_index[(ts[i] * n_kinds + ts[j]) * stride + k] += 1;
            first_index[(ts[j] * n_kinds + ts[i]) * stride + k] += 1;
        }
    }
    first_index
}

/// Smallest k with `distance <= r_grid[k]`, or `r_grid.len()` beyond the grid. Starts from
/// the arithmetic guess and corrects it against the grid values themselves, so that ties are
/// decided exactly as `distance <= r` would. Branch-light on purpose: pairs beyond r_max are
/// common and unpredictable, so they go to an overflow slot rather than down a branch.
fn first_radius_at_least(distance: f64, r_grid: &[f64], inv_step: f64) -> usize {
    let n_r = r_grid.len();
    // Guess ⌊d/step⌋ + 1 (usually the answer) by truncation through i64 — no libm call,
    // unlike ceil — capped at the overflow slot n_r.
    let mut k = (((distance * inv_step).min(n_r as f64) as i64 + 1) as usize).min(n_r);
    while k > 0 && distance <= r_grid[k - 1] {
        k -= 1;
    }
    while k < n_r && distance > r_grid[k] {
        k += 1;
    }
    k
}

fn cumulative_fraction(first_index_counts: &[u64], normaliser: f64) -> Vec<f32> {
    let mut running = 0_u64;
    first_index_counts
        .iter()
        .map(|&c| {
            running += c;
            if normaliser > 0.0 { (running as f64 / normaliser) as f32 } else { 0.0 }
        })
        .collect()
}

/// The angular distribution of `subset`: `n_theta` values (the paper's 100), one per bin of
/// [`angular_grid`].
pub fn angular(x: &[f64], y: &[f64], cell_type: &[u8], subset: Subset, p: &OrderParams) -> Result<Vec<f32>, FeatureError> {
    let mut blocks = angular_blocks(x, y, cell_type, &[subset], p)?;
    Ok(blocks.swap_remove(0))
}

/// [`angular`] for several subsets at once, from a single pass over the pairs.
pub fn angular_blocks(x: &[f64], y: &[f64], cell_type: &[u8], subsets: &[Subset], p: &OrderParams) -> Result<Vec<Vec<f32>>, FeatureError> {
    check_cells(x, y, cell_type)?;
    let bins = AngleBins::new(p)?;
    let kinds = Kinds::new(cell_type);
    let n_theta = p.n_theta;
    if kinds.n_kinds() * n_theta > MAX_HISTOGRAM {
        return Err(FeatureError::InvalidParameter {
            field: "n_theta",
            value: n_theta.to_string(),
            allowed: format!("n_theta × (number of cell types) ≤ {MAX_HISTOGRAM}; there are {} types", kinds.n_kinds()),
        });
    }
    let period = p.periodic.map(|half_width| 2.0 * half_width);
    let n = x.len();
    // by_target[b * n_theta + bin]: ordered pairs (i, j) with j of dense type b.
    let mut by_target = vec![0_u64; kinds.n_kinds() * n_theta];
    let t = &kinds.dense;
    // Scratch row: approximate angles of x_j − x_i for j > i, filled by a branch-free loop
    // that the compiler vectorises, then binned by a scalar loop.
    let mut approx_row = vec![0.0_f64; n];
    for i in 0..n {
        let (xi, yi) = (x[i], y[i]);
        for ((angle, &xj), &yj) in approx_row[i + 1..].iter_mut().zip(&x[i + 1..]).zip(&y[i + 1..]) {
            *angle = approx_atan2(displacement(yj - yi, period), displacement(xj - xi, period));
        }
        for j in i + 1..n {
            // Bins come from the approximate atan2 wherever it is farther than ANGLE_MARGIN
            // from every bin edge (and from the 0 / 2π seam): there its bin is the exact
            // atan2's. Near an edge — a fraction ~2·ANGLE_MARGIN·n_theta/2π ≈ 0.3 % of pairs
            // at the defaults — atan2 itself decides. The reverse displacement's angle is the
            // forward one ± π. Coincident cells (approximation NaN) always go to atan2, whose
            // signed-zero conventions decide.
            let approx = approx_row[j];
            let opposite = if approx > 0.0 { approx - PI } else { approx + PI };
            let (forward, reverse) = match (bins.clear_index(approx), bins.clear_index(opposite)) {
                (Some(forward), Some(reverse)) => (forward, reverse),
                (forward, reverse) => {
                    // Each direction's displacement computed as the definitions do: x_i − x_j
                    // is −(x_j − x_i) exactly, except that both are +0 for equal coordinates.
                    let exact = |dy: f64, dx: f64| bins.index(displacement(dy, period).atan2(displacement(dx, period)));
                    (forward.unwrap_or_else(|| exact(y[j] - yi, x[j] - xi)), reverse.unwrap_or_else(|| exact(yi - y[j], xi - x[j])))
                }
            };
            by_target[t[j] * n_theta + forward] += 1;
            by_target[t[i] * n_theta + reverse] += 1;
        }
    }
    let norm = (n * n) as f64;
    let fraction = |c: u64| {
        if norm > 0.0 { (c as f64 / norm) as f32 } else { 0.0 }
    };
    Ok(subsets
        .iter()
        .map(|&subset| {
            let included: Vec<usize> = match subset {
                Subset::All => (0..kinds.n_kinds()).collect(),
                Subset::Type(k) => kinds.index_of[usize::from(k)].into_iter().collect(),
            };
            (0..n_theta).map(|bin| fraction(included.iter().map(|&b| by_target[b * n_theta + bin]).sum())).collect()
        })
        .collect())
}

/// Distance (radians) from a bin edge within which the angle is recomputed with atan2: five
/// times the error bound of [`approx_atan2`] (2e-5), which also covers atan2's own few ulp.
const ANGLE_MARGIN: f64 = 1e-4;

/// atan2(dy, dx) in [−π, π] to within 2e-5 (not both arguments 0), several times faster than
/// libm's. Written here because only a bin decision needs it: octant reduction to atan t,
/// t ∈ [0, 1], then the polynomial of Abramowitz & Stegun 4.4.49 (stated error 1e-5; with the
/// printed 7-digit coefficients the measured maximum is 1.15e-5 at t ≈ 0.396 — a test checks
/// 2e-5 on a dense sweep against libm).
fn approx_atan2(dy: f64, dx: f64) -> f64 {
    // Branch-free (selects only) so that loops over it vectorise. For dx = dy = 0 the ratio is
    // NaN and so is the result, which `AngleBins::clear_index` rejects.
    let (ax, ay) = (dx.abs(), dy.abs());
    let ratio = ax.min(ay) / ax.max(ay);
    let r2 = ratio * ratio;
    let atan_ratio = ratio * (0.999_866 + r2 * (-0.330_299_5 + r2 * (0.180_141 + r2 * (-0.085_133 + r2 * 0.020_835_1))));
    let first_quadrant = if ay > ax { FRAC_PI_2 - atan_ratio } else { atan_ratio };
    let half_plane = if dx < 0.0 { PI - first_quadrant } else { first_quadrant };
    if dy < 0.0 { -half_plane } else { half_plane }
}

/// Lower bin edges on [0, 2π) and the rule that maps an angle to its bin.
struct AngleBins {
    /// `lower[k]` = lower edge of bin k (for `Centred`, bin 0's lower edge is the wrapped
    /// 2π − w/2, stored as the edge of a virtual bin n that folds onto 0).
    lower: Vec<f64>,
    /// Number of real bins (`n_theta`).
    n_bins: usize,
    inv_width: f64,
    /// Half a bin width: adding it makes bin k the interval [k, k + 1) in units of the width.
    offset: f64,
    /// [`ANGLE_MARGIN`] in units of the bin width.
    margin_fraction: f64,
    wraps: bool,
}

impl AngleBins {
    fn new(p: &OrderParams) -> Result<Self, FeatureError> {
        let centres = angular_grid(p)?;
        let tau = std::f64::consts::TAU;
        let (width, wraps) = match p.angular_bins {
            AngularBins::Centred => (tau / p.n_theta as f64, true),
            AngularBins::AuthorsLinspace => (centres[1] - centres[0], false),
        };
        // Edges of bins 1..n (plus the virtual bin n for the centred layout), as the
        // comparisons `angle >= centre - width/2` in the definitions compute them.
        let mut lower: Vec<f64> = centres.iter().map(|c| c - width / 2.0).collect();
        if wraps {
            lower.push(tau - width / 2.0);
        }
        Ok(Self { lower, n_bins: p.n_theta, inv_width: 1.0 / width, offset: width / 2.0, margin_fraction: ANGLE_MARGIN / width, wraps })
    }

    /// Bin of an atan2 angle in (−π, π], mapped to [0, 2π) as the definitions do.
    fn index(&self, atan2: f64) -> usize {
        let angle = if atan2 < 0.0 { atan2 + std::f64::consts::TAU } else { atan2 };
        // Arithmetic guess, then correct against the stored edges: bin k holds
        // lower[k] <= angle < lower[k + 1].
        let last = self.lower.len() - 1;
        // `as usize` truncates (= floor here, the operand being >= 0) and saturates; unlike
        // f64::floor it needs no libm call on baseline x86-64.
        let mut k = (((angle + self.offset) * self.inv_width) as usize).min(last);
        while k > 0 && angle < self.lower[k] {
            k -= 1;
        }
        while k < last && angle >= self.lower[k + 1] {
            k += 1;
        }
        if self.wraps && k == last { 0 } else { k }
    }

    /// Bin of an angle in (−π, π] (as [`Self::index`]), or None when it lies within
    /// [`ANGLE_MARGIN`] of its bin's edges or of the 0 / 2π seam. Edges are taken as
    /// (k ∓ 1/2)·width here rather than the stored values: the two differ by ~1e-15, which the
    /// margin dwarfs, and this keeps the hot path to a few flops.
    fn clear_index(&self, angle_pm_pi: f64) -> Option<usize> {
        let tau = std::f64::consts::TAU;
        let angle = if angle_pm_pi < 0.0 { angle_pm_pi + tau } else { angle_pm_pi };
        if !(ANGLE_MARGIN..=tau - ANGLE_MARGIN).contains(&angle) {
            return None;
        }
        let position = (angle + self.offset) * self.inv_width;
        // Truncation is floor for this positive position (and cheaper, see `index`); i64
        // converts to and from f64 in one instruction each, usize does not.
        let bin = position as i64;
        let within = position - bin as f64;
        if within < self.margin_fraction || within > 1.0 - self.margin_fraction {
            return None;
        }
        // Only the centred layout reaches position n: its virtual bin n folds onto bin 0.
        let bin = bin as usize;
        Some(if bin >= self.n_bins { 0 } else { bin })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radial_grid_is_numpy_linspace() {
        let r = radial_grid(&OrderParams::default()).unwrap();
        assert_eq!(r.len(), 100);
        assert_eq!((r[0], r[99]), (0.0, 20.0));
        assert!((r[1] - 20.0 / 99.0).abs() < 1e-15);
    }

    #[test]
    fn angles_land_in_the_bin_around_them() {
        let p = OrderParams { n_theta: 4, ..OrderParams::default() };
        let bins = AngleBins::new(&p).unwrap();
        // Centres 0, π/2, π, 3π/2 with half-width π/4.
        assert_eq!(bins.index(0.1), 0);
        assert_eq!(bins.index(-0.1), 0); // 2π − 0.1 wraps into the bin around 0
        assert_eq!(bins.index(1.0), 1);
        assert_eq!(bins.index(3.0), 2);
        assert_eq!(bins.index(-1.0), 3); // 2π − 1 ≈ 5.28, around 3π/2 ≈ 4.71
        let authors = AngleBins::new(&OrderParams { angular_bins: AngularBins::AuthorsLinspace, ..p.clone() }).unwrap();
        // Centres 0, 2π/3, 4π/3, 2π with half-width π/3: −0.1 → 2π − 0.1 is in the last bin.
        assert_eq!(authors.index(-0.1), 3);
        assert_eq!(authors.index(0.1), 0);
        assert_eq!(authors.index(1.1), 1);
        // Near an edge (π/4 for the centred layout) or the seam there is no clear bin.
        assert_eq!(bins.clear_index(std::f64::consts::FRAC_PI_4 + 1e-5), None);
        assert_eq!(bins.clear_index(1e-5), None);
        assert_eq!(bins.clear_index(1.0), Some(1));
    }

    #[test]
    fn approx_atan2_is_within_its_error_bound() {
        // The bound on the reduced argument, against libm's atan (spacing 5e-6: the error's
        // slope is below 1e-3, so between samples it cannot grow by more than 1e-8).
        for k in 0..=200_000 {
            let t = k as f64 / 200_000.0;
            assert!((approx_atan2(t, 1.0) - libm::atan(t)).abs() <= 2e-5, "t = {t}");
        }
        // All octants and signs, against f64::atan2 (angles compared round the circle).
        for k in 0..100_000 {
            let phi = -PI + std::f64::consts::TAU * (k as f64 + 0.5) / 100_000.0;
            let (dy, dx) = (3.7 * phi.sin(), 3.7 * phi.cos());
            let diff = (approx_atan2(dy, dx) - dy.atan2(dx)).rem_euclid(std::f64::consts::TAU);
            assert!(diff.min(std::f64::consts::TAU - diff) <= 2e-5, "phi = {phi}");
        }
    }
}
