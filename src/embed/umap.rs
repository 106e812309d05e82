//! UMAP, following umap-learn's classic pipeline (its `compatibility_layout=True` path, the 0.5.x
//! algorithm and still its default in 0.6): exact kNN (umap-learn also searches exactly below
//! 4,096 rows), smooth kNN distances, fuzzy simplicial set union, spectral initialisation of the
//! normalised Laplacian, then SGD with negative sampling on `1 / (1 + a d^{2b})`.
//!
//! Written here rather than taken from a crate: `manifolds-rs`' default optimiser follows uwot, not
//! umap-learn, and the algorithm is short. The SGD runs sequentially on one seeded ChaCha stream
//! (umap-learn with a `random_state` is sequential as well), so the output is bit-identical across
//! thread counts; it is not bit-identical to umap-learn, whose random streams differ.

use super::linalg::{knn, pairwise_sq_dists, sym_eigen};
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::Mat;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// UMAP options; defaults are umap-learn's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UmapParams {
    /// Neighbours per point, the point itself included (default 15, at least 2).
    pub n_neighbors: usize,
    /// Smallest distance between embedded points (default 0.1, in [0, spread]).
    pub min_dist: f64,
    /// Scale of the embedded points (default 1.0, > 0).
    pub spread: f64,
    /// SGD epochs; `None` (default) means umap-learn's choice: 500 up to 10,000 rows, else 200.
    pub n_epochs: Option<usize>,
    /// Initial SGD step, decayed linearly to 0 (default 1.0).
    pub learning_rate: f64,
    /// Negative samples per positive sample (default 5).
    pub negative_sample_rate: usize,
    /// Weight of the negative samples (umap-learn's `repulsion_strength`, default 1.0).
    pub repulsion_strength: f64,
}

impl Default for UmapParams {
    fn default() -> Self {
        Self { n_neighbors: 15, min_dist: 0.1, spread: 1.0, n_epochs: None, learning_rate: 1.0, negative_sample_rate: 5, repulsion_strength: 1.0 }
    }
}

/// umap-learn's tolerance on the smooth-kNN bandwidth search.
const SMOOTH_K_TOLERANCE: f64 = 1e-5;
/// umap-learn's floor on a bandwidth, as a share of the mean neighbour distance.
const MIN_K_DIST_SCALE: f64 = 1e-3;

/// Embeds `x` into `dims` dimensions with UMAP.
pub fn umap(x: &Matrix, dims: usize, params: &UmapParams, seed: u64) -> Result<Embedding, EmbedError> {
    x.validate()?;
    let n = x.rows;
    check_params(params, n, dims)?;
    let n_epochs = params.n_epochs.unwrap_or(if n <= 10_000 { 500 } else { 200 });
    let (a, b) = find_ab_params(params.spread, params.min_dist)?;

    let sq = pairwise_sq_dists(x);
    let k = params.n_neighbors;
    let (knn_idx, knn_dist) = knn(&sq, k);
    drop(sq);
    let mut edges = fuzzy_simplicial_set(n, k, &knn_idx, &knn_dist);
    // umap-learn drops edges too weak to be sampled even once in `n_epochs`.
    let max_w = edges.iter().map(|e| e.weight).fold(0.0f64, f64::max);
    edges.retain(|e| e.weight >= max_w / n_epochs as f64);

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (init, n_graph_components) = spectral_init(n, dims, &edges, x, &mut rng)?;
    let mut embedding = noisy_rescale(init, n, dims, &mut rng);
    optimise_layout(&mut embedding, n, dims, &edges, n_epochs, a, b, params, &mut rng);

    Ok(Embedding {
        rows: n,
        dims,
        data: embedding.iter().map(|&v| v as f32).collect(),
        info: serde_json::json!({
            "a": a, "b": b, "n_epochs": n_epochs, "n_edges": edges.len(),
            "graph_components": n_graph_components,
        }),
    })
}

pub(super) fn check_params(p: &UmapParams, n: usize, dims: usize) -> Result<(), EmbedError> {
    if p.n_neighbors < 2 || p.n_neighbors > n {
        return Err(invalid("n_neighbors", p.n_neighbors, format!("2..={n} (the number of rows)")));
    }
    if !(p.spread > 0.0 && p.spread.is_finite()) {
        return Err(invalid("spread", p.spread, "> 0"));
    }
    if !(p.min_dist >= 0.0 && p.min_dist <= p.spread) {
        return Err(invalid("min_dist", p.min_dist, format!("[0, spread = {}]", p.spread)));
    }
    if !(p.learning_rate > 0.0 && p.learning_rate.is_finite()) {
        return Err(invalid("learning_rate", p.learning_rate, "> 0"));
    }
    if !(p.repulsion_strength >= 0.0 && p.repulsion_strength.is_finite()) {
        return Err(invalid("repulsion_strength", p.repulsion_strength, "≥ 0"));
    }
    if p.n_epochs == Some(0) {
        return Err(invalid("n_epochs", 0, "≥ 1 or null for the default"));
    }
    if dims + 1 >= n {
        return Err(invalid("dims", dims, format!("1..={} (rows - 2, for the spectral initialisation)", n.saturating_sub(2))));
    }
    Ok(())
}

/// Fits `a`, `b` of `1 / (1 + a x^{2b})` to umap-learn's target curve (1 below `min_dist`, then
/// `exp(-(x - min_dist) / spread)`) on 300 points of `[0, 3 spread]`, by Levenberg–Marquardt least
/// squares from (1, 1), as umap-learn's `find_ab_params` does with scipy's `curve_fit`.
pub fn find_ab_params(spread: f64, min_dist: f64) -> Result<(f64, f64), EmbedError> {
    let xs: Vec<f64> = (0..300).map(|i| 3.0 * spread * i as f64 / 299.0).collect();
    let ys: Vec<f64> = xs.iter().map(|&x| if x < min_dist { 1.0 } else { (-(x - min_dist) / spread).exp() }).collect();
    let sse = |a: f64, b: f64| -> f64 { xs.iter().zip(&ys).map(|(&x, &y)| (1.0 / (1.0 + a * x.powf(2.0 * b)) - y).powi(2)).sum() };
    let (mut a, mut b) = (1.0f64, 1.0f64);
    let mut lambda = 1e-3;
    let mut current = sse(a, b);
    for _ in 0..500 {
        // Normal equations J^T J δ = -J^T r of the residuals r = f - y.
        let (mut jaa, mut jab, mut jbb, mut ga, mut gb) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (&x, &y) in xs.iter().zip(&ys) {
            if x <= 0.0 {
                continue; // f(0) = 1 whatever a, b: no gradient
            }
            let p = x.powf(2.0 * b);
            let denom = 1.0 + a * p;
            let r = 1.0 / denom - y;
            let da = -p / (denom * denom);
            let db = -a * p * 2.0 * x.ln() / (denom * denom);
            jaa += da * da;
            jab += da * db;
            jbb += db * db;
            ga += da * r;
            gb += db * r;
        }
        let mut improved = false;
        for _ in 0..50 {
            let (m11, m22) = (jaa * (1.0 + lambda), jbb * (1.0 + lambda));
            let det = m11 * m22 - jab * jab;
            if det == 0.0 {
                lambda *= 10.0;
                continue;
            }
            let step_a = -(m22 * ga - jab * gb) / det;
            let step_b = -(m11 * gb - jab * ga) / det;
            let trial = sse(a + step_a, b + step_b);
            if trial.is_finite() && trial <= current {
                let converged = (current - trial) <= 1e-15 * current.max(1e-300);
                a += step_a;
                b += step_b;
                current = trial;
                lambda = (lambda / 10.0).max(1e-12);
                improved = !converged;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
        return Err(EmbedError::Decomposition { context: "UMAP a/b curve fit", message: format!("did not converge (a = {a}, b = {b})") });
    }
    Ok((a, b))
}

/// One edge of the symmetric fuzzy graph, stored in both directions as umap-learn's COO matrix is.
#[derive(Clone, Copy, Debug)]
struct Edge {
    head: usize,
    tail: usize,
    weight: f64,
}

/// umap-learn's `smooth_knn_dist`, `compute_membership_strengths` and fuzzy union
/// (`set_op_mix_ratio = 1`, `local_connectivity = 1`). Edges come sorted by (head, tail).
fn fuzzy_simplicial_set(n: usize, k: usize, idx: &[usize], dist: &[f64]) -> Vec<Edge> {
    let target = (k as f64).log2();
    let global_mean = dist.iter().sum::<f64>() / dist.len() as f64;
    let mut directed: Vec<(usize, usize, f64)> = Vec::with_capacity(n * (k - 1));
    for i in 0..n {
        let d = &dist[i * k..(i + 1) * k];
        // local_connectivity = 1: rho is the distance to the nearest neighbour at a positive distance.
        let rho = d.iter().copied().find(|&v| v > 0.0).unwrap_or(0.0);
        let (mut lo, mut hi, mut mid) = (0.0f64, f64::INFINITY, 1.0f64);
        for _ in 0..64 {
            let psum: f64 = d[1..].iter().map(|&v| if v - rho > 0.0 { (-(v - rho) / mid).exp() } else { 1.0 }).sum();
            if (psum - target).abs() < SMOOTH_K_TOLERANCE {
                break;
            }
            if psum > target {
                hi = mid;
                mid = (lo + hi) / 2.0;
            } else {
                lo = mid;
                mid = if hi.is_infinite() { mid * 2.0 } else { (lo + hi) / 2.0 };
            }
        }
        let floor_mean = if rho > 0.0 { d.iter().sum::<f64>() / k as f64 } else { global_mean };
        let sigma = mid.max(MIN_K_DIST_SCALE * floor_mean);
        for (&j, &v) in idx[i * k..(i + 1) * k].iter().zip(d) {
            if j == i {
                continue;
            }
            let w = if v - rho <= 0.0 || sigma == 0.0 { 1.0 } else { (-(v - rho) / sigma).exp() };
            directed.push((i, j, w));
        }
    }
    // P = A + A^T - A ∘ A^T: pair each directed weight with its reverse.
    let mut both: Vec<(usize, usize, f64, bool)> = Vec::with_capacity(2 * directed.len());
    for &(i, j, w) in &directed {
        both.push((i, j, w, true));
        both.push((j, i, w, false));
    }
    both.sort_by_key(|e| (e.0, e.1));
    let mut edges = Vec::with_capacity(both.len());
    let mut s = 0;
    while s < both.len() {
        let (i, j) = (both[s].0, both[s].1);
        let (mut fwd, mut rev) = (0.0, 0.0);
        while s < both.len() && both[s].0 == i && both[s].1 == j {
            if both[s].3 {
                fwd = both[s].2
            } else {
                rev = both[s].2
            }
            s += 1;
        }
        let weight = fwd + rev - fwd * rev;
        if weight > 0.0 {
            edges.push(Edge { head: i, tail: j, weight });
        }
    }
    edges
}

/// Connected-component label of every vertex (labels in order of first appearance).
fn components(n: usize, edges: &[Edge]) -> (Vec<usize>, usize) {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut v: usize) -> usize {
        while parent[v] != v {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        v
    }
    for e in edges {
        let (a, b) = (find(&mut parent, e.head), find(&mut parent, e.tail));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut label = vec![usize::MAX; n];
    let mut root_label = vec![usize::MAX; n];
    let mut count = 0;
    for (v, slot) in label.iter_mut().enumerate() {
        let r = find(&mut parent, v);
        if root_label[r] == usize::MAX {
            root_label[r] = count;
            count += 1;
        }
        *slot = root_label[r];
    }
    (label, count)
}

/// Eigenvectors 2..=dims+1 (by ascending eigenvalue) of the normalised Laplacian
/// `I - D^{-1/2} W D^{-1/2}` of a dense symmetric weight matrix; rows × dims.
fn laplacian_eigenmap(w: &Mat<f64>, dims: usize) -> Result<Mat<f64>, EmbedError> {
    let m = w.nrows();
    let inv_sqrt_deg: Vec<f64> = (0..m)
        .map(|i| {
            let d: f64 = (0..m).map(|j| w[(i, j)]).sum();
            if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 }
        })
        .collect();
    let lap = Mat::from_fn(m, m, |i, j| {
        let off = -inv_sqrt_deg[i] * w[(i, j)] * inv_sqrt_deg[j];
        if i == j { 1.0 + off } else { off }
    });
    let (_, vectors) = sym_eigen(lap.as_ref(), "UMAP spectral initialisation")?;
    Ok(Mat::from_fn(m, dims, |i, k| vectors[(i, k + 1)]))
}

/// umap-learn's spectral layout, including its `multi_component_layout` for disconnected graphs:
/// component positions from a meta-layout, each component's own eigenmap scaled into half the
/// distance to the nearest other component. Returns the layout and the number of components.
fn spectral_init(n: usize, dims: usize, edges: &[Edge], x: &Matrix, rng: &mut ChaCha8Rng) -> Result<(Vec<f64>, usize), EmbedError> {
    let (label, n_comp) = components(n, edges);
    let dense_weights = |members: &[usize]| {
        let mut pos = vec![usize::MAX; n];
        members.iter().enumerate().for_each(|(p, &v)| pos[v] = p);
        let mut w = Mat::<f64>::zeros(members.len(), members.len());
        for e in edges {
            if pos[e.head] != usize::MAX && pos[e.tail] != usize::MAX {
                w[(pos[e.head], pos[e.tail])] = e.weight;
            }
        }
        w
    };
    let mut out = vec![0.0f64; n * dims];
    if n_comp == 1 {
        let all: Vec<usize> = (0..n).collect();
        let layout = laplacian_eigenmap(&dense_weights(&all), dims)?;
        for i in 0..n {
            for k in 0..dims {
                out[i * dims + k] = layout[(i, k)];
            }
        }
        return Ok((out, 1));
    }
    let meta = meta_layout(x, &label, n_comp, dims)?;
    for c in 0..n_comp {
        let members: Vec<usize> = (0..n).filter(|&v| label[v] == c).collect();
        let nearest = (0..n_comp)
            .filter(|&o| o != c)
            .map(|o| (0..dims).map(|k| (meta[c * dims + k] - meta[o * dims + k]).powi(2)).sum::<f64>().sqrt())
            .filter(|&d| d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let data_range = if nearest.is_finite() { nearest / 2.0 } else { 1.0 };
        if members.len() < 2 * dims || members.len() <= dims + 1 {
            for &v in &members {
                for k in 0..dims {
                    out[v * dims + k] = rng.random_range(-data_range..data_range) + meta[c * dims + k];
                }
            }
        } else {
            let layout = laplacian_eigenmap(&dense_weights(&members), dims)?;
            let max_abs = (0..members.len()).flat_map(|i| (0..dims).map(move |k| (i, k))).fold(0.0f64, |m, (i, k)| m.max(layout[(i, k)].abs()));
            let expansion = if max_abs > 0.0 { data_range / max_abs } else { 0.0 };
            for (p, &v) in members.iter().enumerate() {
                for k in 0..dims {
                    out[v * dims + k] = layout[(p, k)] * expansion + meta[c * dims + k];
                }
            }
        }
    }
    Ok((out, n_comp))
}

/// Positions of the graph components (n_comp × dims). Up to `2 dims` components sit at ± the unit
/// axes, as in umap-learn; more are laid out by a Laplacian eigenmap of the centroid affinities
/// `exp(-d²)`, scaled to a maximum coordinate of 1 (umap-learn uses sklearn's SpectralEmbedding
/// there, which differs from this by a per-point scaling).
fn meta_layout(x: &Matrix, label: &[usize], n_comp: usize, dims: usize) -> Result<Vec<f64>, EmbedError> {
    let mut meta = vec![0.0f64; n_comp * dims];
    if n_comp <= 2 * dims {
        let half = n_comp.div_ceil(2);
        for c in 0..n_comp {
            let axis = c % half;
            meta[c * dims + axis] = if c < half { 1.0 } else { -1.0 };
        }
        return Ok(meta);
    }
    let mut centroids = vec![0.0f64; n_comp * x.cols];
    let mut counts = vec![0usize; n_comp];
    for (i, &c) in label.iter().enumerate() {
        counts[c] += 1;
        for (s, &v) in centroids[c * x.cols..(c + 1) * x.cols].iter_mut().zip(x.row(i)) {
            *s += v as f64;
        }
    }
    for c in 0..n_comp {
        centroids[c * x.cols..(c + 1) * x.cols].iter_mut().for_each(|s| *s /= counts[c] as f64);
    }
    let affinity = Mat::from_fn(n_comp, n_comp, |a, b| {
        let d2: f64 = (0..x.cols).map(|j| (centroids[a * x.cols + j] - centroids[b * x.cols + j]).powi(2)).sum();
        (-d2).exp()
    });
    let layout = laplacian_eigenmap(&affinity, dims)?;
    let max = (0..n_comp).flat_map(|c| (0..dims).map(move |k| (c, k))).fold(0.0f64, |m, (c, k)| m.max(layout[(c, k)]));
    let scale = if max > 0.0 { 1.0 / max } else { 1.0 };
    for c in 0..n_comp {
        for k in 0..dims {
            meta[c * dims + k] = layout[(c, k)] * scale;
        }
    }
    Ok(meta)
}

/// umap-learn's `noisy_scale_coords` (largest |coordinate| 10, then N(0, 1e-4) noise) followed by
/// its per-column rescale to [0, 10].
fn noisy_rescale(mut coords: Vec<f64>, n: usize, dims: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let max_abs = coords.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let expansion = if max_abs > 0.0 { 10.0 / max_abs } else { 1.0 };
    for v in coords.iter_mut() {
        *v = *v * expansion + 1e-4 * standard_normal(rng);
    }
    for k in 0..dims {
        let (lo, hi) = (0..n).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| (lo.min(coords[i * dims + k]), hi.max(coords[i * dims + k])));
        let range = hi - lo;
        for i in 0..n {
            coords[i * dims + k] = if range > 0.0 { 10.0 * (coords[i * dims + k] - lo) / range } else { 0.0 };
        }
    }
    coords
}

/// Box–Muller from the seeded stream (rand's normal distribution lives in another crate).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1], so ln is finite
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// umap-learn's `optimize_layout_euclidean` with `move_other = True`: each edge is sampled every
/// `max_w / w` epochs, pulls its ends together, and pushes its head away from
/// `negative_sample_rate` random vertices; gradients are clipped to ±4 and the step decays linearly.
#[allow(clippy::too_many_arguments)]
fn optimise_layout(emb: &mut [f64], n: usize, dims: usize, edges: &[Edge], n_epochs: usize, a: f64, b: f64, params: &UmapParams, rng: &mut ChaCha8Rng) {
    let max_w = edges.iter().map(|e| e.weight).fold(0.0f64, f64::max);
    let epochs_per_sample: Vec<f64> = edges.iter().map(|e| max_w / e.weight).collect();
    let neg_rate = params.negative_sample_rate as f64;
    let epochs_per_negative: Vec<f64> = epochs_per_sample.iter().map(|e| e / neg_rate).collect();
    let mut next_sample = epochs_per_sample.clone();
    let mut next_negative = epochs_per_negative.clone();
    let gamma = params.repulsion_strength;
    let clip = |v: f64| v.clamp(-4.0, 4.0);
    let mut current = vec![0.0f64; dims];
    for epoch in 0..n_epochs {
        let alpha = params.learning_rate * (1.0 - epoch as f64 / n_epochs as f64);
        let now = epoch as f64;
        for (e, edge) in edges.iter().enumerate() {
            if next_sample[e] > now {
                continue;
            }
            let (j, k) = (edge.head, edge.tail);
            current.copy_from_slice(&emb[j * dims..(j + 1) * dims]);
            let d2: f64 = (0..dims).map(|d| (current[d] - emb[k * dims + d]).powi(2)).sum();
            let coeff = if d2 > 0.0 { -2.0 * a * b * d2.powf(b - 1.0) / (a * d2.powf(b) + 1.0) } else { 0.0 };
            for d in 0..dims {
                let grad = clip(coeff * (current[d] - emb[k * dims + d]));
                current[d] += grad * alpha;
                emb[k * dims + d] -= grad * alpha;
            }
            next_sample[e] += epochs_per_sample[e];

            let n_neg = if neg_rate > 0.0 { ((now - next_negative[e]) / epochs_per_negative[e]).max(0.0) as usize } else { 0 };
            for _ in 0..n_neg {
                let other = rng.random_range(0..n);
                if other == j {
                    continue; // umap-learn skips a negative sample that hits the head itself
                }
                let d2: f64 = (0..dims).map(|d| (current[d] - emb[other * dims + d]).powi(2)).sum();
                // Coincident distinct points get no force, as in umap-learn.
                let coeff = if d2 > 0.0 { 2.0 * gamma * b / ((0.001 + d2) * (a * d2.powf(b) + 1.0)) } else { 0.0 };
                if coeff > 0.0 {
                    for d in 0..dims {
                        current[d] += clip(coeff * (current[d] - emb[other * dims + d])) * alpha;
                    }
                }
            }
            if neg_rate > 0.0 {
                next_negative[e] += n_neg as f64 * epochs_per_negative[e];
            }
            emb[j * dims..(j + 1) * dims].copy_from_slice(&current);
        }
    }
}
