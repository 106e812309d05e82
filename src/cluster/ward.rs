//! Ward linkage, written here rather than taken from `kodama` (the fastcluster
//! port): kodama squares the dissimilarities before running Ward and takes square
//! roots at the end (`chain.rs`: `method.square(dis)` … `method.sqrt(steps)`), so its
//! heights differ from scipy's in the last bits and merges of (nearly) equal height
//! can come out in another order. Checked once on tests/fixtures/cluster: kodama 0.3
//! differs from scipy in the last bits of 1–52 heights per fixture and, on
//! `line_duplicates` (ties), in the ids of 4 of 11 merges. Matching scipy merge for merge, ties included,
//! needs scipy's own sequence of floating-point operations, which is what this file
//! follows: `pdist` (sequential sum of squared differences, then `sqrt`), the
//! nearest-neighbour chain of `scipy/cluster/_hierarchy.pyx::nn_chain` with its
//! tie-breaking (first index wins, the previous chain element is preferred), the
//! unsquared Lance–Williams Ward update, a stable sort by height and the union-find
//! relabelling. Memory is the condensed distance matrix, n(n-1)/2 doubles
//! (100 MB at n = 5,000); time is O(n²) after the O(n² d) distances.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::ClusterError;
use crate::lanes::{LANES, LanePacked};

/// A dendrogram in scipy's linkage-matrix format.
///
/// Row `i` is the merge that creates cluster `n + i` (n = number of points):
/// `[a, b, height, size]`, where `a < b` are the ids of the merged clusters
/// (ids below n are single points, in input order), `height` is the Ward
/// distance between them and `size` the number of points in the new cluster.
/// Rows are sorted by height (stable for ties), exactly as scipy returns them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Linkage {
    /// The `n - 1` merges, in scipy's row format `(a, b, height, size)`.
    pub merges: Vec<[f64; 4]>,
}

impl Linkage {
    /// Number of clustered points (`merges.len() + 1`).
    pub fn n_points(&self) -> usize {
        self.merges.len() + 1
    }
}

/// Ward linkage of `points` (n rows of equal dimension, all finite), with the
/// semantics of `scipy.cluster.hierarchy.linkage(points, method="ward")`.
pub fn ward_linkage(points: &[Vec<f64>]) -> Result<Linkage, ClusterError> {
    super::point_dimension(points, 2)?;
    let n = points.len();
    let mut distances = condensed_euclidean(points);
    let chain_merges = nearest_neighbour_chain(&mut distances, n);
    Ok(Linkage { merges: sort_and_relabel(chain_merges, n) })
}

/// Position of the pair (i, j), i != j, in a condensed n × n distance matrix.
#[inline]
fn condensed_index(n: usize, i: usize, j: usize) -> usize {
    let (low, high) = if i < j { (i, j) } else { (j, i) };
    n * low - low * (low + 1) / 2 + (high - low - 1)
}

/// Condensed Euclidean distances, each summed in coordinate order like scipy's
/// `pdist` (bit-identical to it). Rows are filled in parallel, and within a row
/// [`LANES`] pairs are summed side by side from a lane-interleaved copy of the
/// points: every pair keeps its own sequential sum (so the bits do not change), but
/// the independent sums vectorise and hide the latency of the additions. Each entry
/// depends only on its two points, so the result does not depend on thread count.
fn condensed_euclidean(points: &[Vec<f64>]) -> Vec<f64> {
    let n = points.len();
    let packed = LanePacked::new(points);
    let mut distances = vec![0.0; n * (n - 1) / 2];
    let mut rows: Vec<(usize, &mut [f64])> = Vec::with_capacity(n - 1);
    let mut rest = distances.as_mut_slice();
    for i in 0..n - 1 {
        let (row, tail) = rest.split_at_mut(n - i - 1);
        rows.push((i, row));
        rest = tail;
    }
    // Rows go in tiles of TILE so that each block of LANES points is reused from
    // cache by all rows of the tile.
    rows.par_chunks_mut(TILE).for_each(|tile| {
        let first_row = tile[0].0;
        for block in (first_row + 1) / LANES..packed.blocks {
            for (i, row) in tile.iter_mut() {
                let i = *i;
                if (block + 1) * LANES <= i + 1 {
                    continue;
                }
                let sums = packed.squared_distances(&points[i], block);
                for (lane, sum) in sums.iter().enumerate() {
                    let j = block * LANES + lane;
                    if j > i && j < n {
                        row[j - i - 1] = sum.sqrt();
                    }
                }
            }
        }
    });
    distances
}

/// Rows of the distance matrix sharing one pass over the packed points.
const TILE: usize = 16;

/// Lance–Williams update for Ward, in scipy's operation order (`_ward` in
/// `_hierarchy_distance_update.pxi`) so that results are bit-identical.
#[inline]
fn ward_update(d_xi: f64, d_yi: f64, d_xy: f64, size_x: usize, size_y: usize, size_i: usize) -> f64 {
    let t = 1.0 / (size_x + size_y + size_i) as f64;
    ((size_i + size_x) as f64 * t * d_xi * d_xi + (size_i + size_y) as f64 * t * d_yi * d_yi - size_i as f64 * t * d_xy * d_xy).sqrt()
}

/// One merge as found by the chain: two slot indices (a slot is the index of the
/// point that represents an active cluster), the height and the merged size.
struct ChainMerge {
    low_slot: usize,
    high_slot: usize,
    height: f64,
    size: usize,
}

/// The nearest-neighbour-chain algorithm on the condensed `distances` (overwritten).
/// Merges come out in chain order, not sorted by height.
fn nearest_neighbour_chain(distances: &mut [f64], n: usize) -> Vec<ChainMerge> {
    let index = CondensedIndex::new(n);
    // size[s] == 0 marks a slot whose cluster was merged into another slot;
    // `active` lists the live slots in ascending order, the order scipy scans them
    // in (the first of several equally near clusters wins).
    let mut size = vec![1usize; n];
    let mut active: Vec<usize> = (0..n).collect();
    let mut chain: Vec<usize> = Vec::with_capacity(n);
    let mut merges = Vec::with_capacity(n - 1);

    for _ in 0..n - 1 {
        if chain.is_empty() {
            chain.push(active[0]);
        }
        let (x, y, height) = loop {
            let x = chain[chain.len() - 1];
            // Starting from the previous chain element, and replacing it only by a
            // strictly closer cluster, prevents cycles among equidistant clusters.
            let previous = (chain.len() > 1).then(|| chain[chain.len() - 2]);
            let (mut nearest, mut nearest_distance) = match previous {
                Some(p) => (p, distances[index.of(x, p)]),
                None => (usize::MAX, f64::INFINITY),
            };
            for &i in &active {
                if i == x {
                    continue;
                }
                let distance = distances[index.of(x, i)];
                if distance < nearest_distance {
                    nearest_distance = distance;
                    nearest = i;
                }
            }
            if previous == Some(nearest) {
                break (x, nearest, nearest_distance);
            }
            chain.push(nearest);
        };
        chain.truncate(chain.len() - 2);

        // fastcluster's convention, kept by scipy: the merged cluster lives in the
        // higher slot.
        let (x, y) = if x > y { (y, x) } else { (x, y) };
        let (size_x, size_y) = (size[x], size[y]);
        merges.push(ChainMerge { low_slot: x, high_slot: y, height, size: size_x + size_y });
        size[x] = 0;
        size[y] = size_x + size_y;
        if let Ok(position) = active.binary_search(&x) {
            active.remove(position);
        }

        for &i in &active {
            if i == y {
                continue;
            }
            let (to_x, to_y) = (index.of(i, x), index.of(i, y));
            distances[to_y] = ward_update(distances[to_x], distances[to_y], height, size_x, size_y, size[i]);
        }
    }
    merges
}

/// Positions in the condensed matrix, with the row offsets precomputed.
struct CondensedIndex {
    /// `row_start[i]`: position of the pair (i, i + 1).
    row_start: Vec<usize>,
}

impl CondensedIndex {
    fn new(n: usize) -> Self {
        Self { row_start: (0..n).map(|i| if i + 1 < n { condensed_index(n, i, i + 1) } else { 0 }).collect() }
    }

    /// Position of the pair (i, j), i != j.
    #[inline]
    fn of(&self, i: usize, j: usize) -> usize {
        let (low, high) = if i < j { (i, j) } else { (j, i) };
        self.row_start[low] + (high - low - 1)
    }
}

/// Stable sort by height (numpy's `argsort(kind="mergesort")`: equal heights keep
/// chain order, NaN last), then scipy's union-find relabelling of slots to cluster
/// ids in the sorted order.
fn sort_and_relabel(mut merges: Vec<ChainMerge>, n: usize) -> Vec<[f64; 4]> {
    merges.sort_by(|a, b| a.height.partial_cmp(&b.height).unwrap_or_else(|| a.height.is_nan().cmp(&b.height.is_nan())));
    let mut union_find = LinkageUnionFind::new(n);
    merges
        .iter()
        .map(|merge| {
            let root_a = union_find.find(merge.low_slot);
            let root_b = union_find.find(merge.high_slot);
            let (a, b) = if root_a < root_b { (root_a, root_b) } else { (root_b, root_a) };
            let size = union_find.merge(a, b);
            debug_assert_eq!(size, merge.size);
            [a as f64, b as f64, merge.height, size as f64]
        })
        .collect()
}

/// Union-find over the 2n - 1 dendrogram nodes: merging two roots creates the
/// next node id (n, n + 1, …), as scipy's `LinkageUnionFind`.
struct LinkageUnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
    next_id: usize,
}

impl LinkageUnionFind {
    fn new(n: usize) -> Self {
        Self { parent: (0..2 * n - 1).collect(), size: vec![1; 2 * n - 1], next_id: n }
    }

    fn find(&mut self, node: usize) -> usize {
        let mut root = node;
        while self.parent[root] != root {
            root = self.parent[root];
        }
        let mut current = node;
        while self.parent[current] != root {
            let next = self.parent[current];
            self.parent[current] = root;
            current = next;
        }
        root
    }

    fn merge(&mut self, root_a: usize, root_b: usize) -> usize {
        let id = self.next_id;
        self.parent[root_a] = id;
        self.parent[root_b] = id;
        self.size[id] = self.size[root_a] + self.size[root_b];
        self.next_id += 1;
        self.size[id]
    }
}
