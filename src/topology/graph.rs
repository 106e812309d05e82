//! The thresholded Rips graph in filtration order.
//!
//! Edges are totally ordered by (length, smaller endpoint, larger endpoint); an edge's position
//! in that order is its *rank*. Ranks refine the length order, so any filtration built on them
//! is a valid refinement of the Rips filtration and gives the same persistence multiset once
//! zero-length pairs are dropped: ties between equal lengths cannot change the diagram.

use super::grid::PointGrid;
use super::metric::Metric;

/// Marks a vertex pair farther apart than the threshold in [`RankTable`].
pub(crate) const NO_EDGE: u32 = u32::MAX;

/// An edge as stored: f64 length bits (non-negative floats order like their bits), endpoints
/// with `a < b`. Sorting these tuples gives the filtration order.
pub(crate) type RankedEdge = (u64, u32, u32);

/// All edges of length `<= threshold`, sorted into filtration order (index = rank).
pub(crate) fn thresholded_edges(points: &[[f64; 2]], metric: &Metric, threshold: f64) -> Vec<RankedEdge> {
    let grid = PointGrid::build(points, metric, threshold);
    let mut edges = Vec::new();
    let mut block = Vec::with_capacity(9);
    let push_if_close = |a: u32, b: u32, edges: &mut Vec<RankedEdge>| {
        let d = metric.distance(points[a as usize], points[b as usize]);
        if d <= threshold {
            edges.push((d.to_bits(), a.min(b), a.max(b)));
        }
    };
    for cell in 0..grid.cell_count() {
        let here = grid.members(cell);
        for (index, &a) in here.iter().enumerate() {
            for &b in &here[index + 1..] {
                push_if_close(a, b, &mut edges);
            }
        }
        // Cells are at least `threshold` wide, so every close pair lies in one 3×3 block;
        // visiting only higher-numbered neighbours counts each cell pair once.
        grid.block_around(grid.coords_of(cell), &mut block);
        for &other in block.iter().filter(|&&other| other > cell) {
            for &a in here {
                for &b in grid.members(other) {
                    push_if_close(a, b, &mut edges);
                }
            }
        }
    }
    edges.sort_unstable();
    edges
}

#[inline]
pub(crate) fn edge_length(edge: &RankedEdge) -> f64 {
    f64::from_bits(edge.0)
}

/// Neighbour lists in rank order plus a dense vertex-pair → rank table: the two lookups the
/// implicit coboundary enumeration of [`super::cohomology`] needs in its inner loop.
///
/// The dense table costs 4·n² bytes (36 MB at n = 3000) but answers "rank of edge (b, k)" with
/// one load from a contiguous row, which a sparse structure could not match in the hot loop.
pub(crate) struct RankTable {
    n: usize,
    ranks: Vec<u32>,
    neighbour_start: Vec<usize>,
    /// `(rank of edge (v, w), w)` for every neighbour `w` of `v`, increasing in rank.
    neighbours: Vec<(u32, u32)>,
}

impl RankTable {
    pub(crate) fn build(n: usize, edges: &[RankedEdge]) -> Self {
        let mut ranks = vec![NO_EDGE; n * n];
        let mut degree = vec![0usize; n + 1];
        for (rank, &(_, a, b)) in edges.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            ranks[a * n + b] = rank as u32;
            ranks[b * n + a] = rank as u32;
            degree[a + 1] += 1;
            degree[b + 1] += 1;
        }
        for v in 0..n {
            degree[v + 1] += degree[v];
        }
        let neighbour_start = degree;
        let mut fill = neighbour_start.clone();
        let mut neighbours = vec![(0u32, 0u32); 2 * edges.len()];
        // Edges arrive in rank order, so every list comes out sorted by rank.
        for (rank, &(_, a, b)) in edges.iter().enumerate() {
            neighbours[fill[a as usize]] = (rank as u32, b);
            fill[a as usize] += 1;
            neighbours[fill[b as usize]] = (rank as u32, a);
            fill[b as usize] += 1;
        }
        RankTable { n, ranks, neighbour_start, neighbours }
    }

    /// Rank of the edge `{v, w}`, or [`NO_EDGE`] (also for `v == w`).
    #[inline]
    pub(crate) fn rank(&self, v: u32, w: u32) -> u32 {
        self.ranks[v as usize * self.n + w as usize]
    }

    /// The slice of [`Self::all_neighbours`] holding `v`'s neighbours, as `start..end`.
    #[inline]
    pub(crate) fn neighbour_range(&self, v: u32) -> (usize, usize) {
        (self.neighbour_start[v as usize], self.neighbour_start[v as usize + 1])
    }

    /// Every vertex's neighbour list back to back, each as `(edge rank, neighbour)` increasing
    /// in rank.
    #[inline]
    pub(crate) fn all_neighbours(&self) -> &[(u32, u32)] {
        &self.neighbours
    }
}
