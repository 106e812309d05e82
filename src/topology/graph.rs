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
        let edge = filtration_key(points, metric, a, b);
        if edge_length(&edge) <= threshold {
            edges.push(edge);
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

/// The sort key of the vertex pair `{a, b}`: comparing two keys compares the pairs' ranks
/// without looking the ranks up (both come from this one function, so they agree bit for bit).
#[inline]
pub(crate) fn filtration_key(points: &[[f64; 2]], metric: &Metric, a: u32, b: u32) -> RankedEdge {
    let d = metric.distance(points[a as usize], points[b as usize]);
    (d.to_bits(), a.min(b), a.max(b))
}

#[inline]
pub(crate) fn edge_length(edge: &RankedEdge) -> f64 {
    f64::from_bits(edge.0)
}

/// Above this many bytes the vertex-pair → rank lookup is kept sparse (256 MiB: a dense
/// table up to 8192 points).
pub(crate) const DENSE_LOOKUP_BUDGET_BYTES: usize = 256 << 20;

/// Neighbour lists in rank order plus a vertex-pair → rank lookup: the two things the implicit
/// coboundary enumeration of [`super::cohomology`] needs in its inner loop.
///
/// The lookup is a dense n × n table when it fits [`DENSE_LOOKUP_BUDGET_BYTES`] (36 MB at
/// n = 3000): "rank of edge (b, k)" is then one load from a contiguous row, which nothing
/// sparse matches in the hot loop. Larger clouds use per-vertex lists sorted by neighbour and
/// a binary search (8 bytes per edge end).
pub(crate) struct RankTable {
    n: usize,
    lookup: RankLookup,
    neighbour_start: Vec<usize>,
    /// `(rank of edge (v, w), w)` for every neighbour `w` of `v`, increasing in rank.
    neighbours: Vec<(u32, u32)>,
}

enum RankLookup {
    Dense(Vec<u32>),
    /// `(w, rank of edge (v, w))` for the neighbours of `v`, increasing in `w`, laid out with
    /// the same offsets as the rank-ordered neighbour lists.
    Sparse(Vec<(u32, u32)>),
}

impl RankTable {
    pub(crate) fn build(n: usize, edges: &[RankedEdge], dense_budget_bytes: usize) -> Self {
        let mut degree = vec![0usize; n + 1];
        for &(_, a, b) in edges {
            degree[a as usize + 1] += 1;
            degree[b as usize + 1] += 1;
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
        let lookup = if n.saturating_mul(n).saturating_mul(4) <= dense_budget_bytes {
            // Filled row by row from the neighbour lists: writes stay inside one row at a time
            // instead of landing on two random rows per edge.
            let mut ranks = vec![NO_EDGE; n * n];
            for (v, row) in ranks.chunks_exact_mut(n.max(1)).enumerate() {
                for &(rank, w) in &neighbours[neighbour_start[v]..neighbour_start[v + 1]] {
                    row[w as usize] = rank;
                }
            }
            RankLookup::Dense(ranks)
        } else {
            let mut by_vertex: Vec<(u32, u32)> = neighbours.iter().map(|&(rank, w)| (w, rank)).collect();
            for v in 0..n {
                by_vertex[neighbour_start[v]..neighbour_start[v + 1]].sort_unstable();
            }
            RankLookup::Sparse(by_vertex)
        };
        RankTable { n, lookup, neighbour_start, neighbours }
    }

    /// Rank of the edge `{v, w}`, or [`NO_EDGE`] (also for `v == w`).
    #[inline]
    pub(crate) fn rank(&self, v: u32, w: u32) -> u32 {
        match &self.lookup {
            RankLookup::Dense(ranks) => ranks[v as usize * self.n + w as usize],
            RankLookup::Sparse(by_vertex) => {
                let row = &by_vertex[self.neighbour_start[v as usize]..self.neighbour_start[v as usize + 1]];
                match row.binary_search_by_key(&w, |&(neighbour, _)| neighbour) {
                    Ok(index) => row[index].1,
                    Err(_) => NO_EDGE,
                }
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sparse_lookup_agrees_with_dense_lookup() {
        let points: Vec<[f64; 2]> = (0..60u32).map(|i| [(i * 37 % 61) as f64 * 0.3, (i * 11 % 17) as f64]).collect();
        let edges = thresholded_edges(&points, &Metric::Euclidean, 4.0);
        assert!(!edges.is_empty() && edges.len() < 60 * 59 / 2, "the test needs a partial graph");
        let dense = RankTable::build(points.len(), &edges, usize::MAX);
        let sparse = RankTable::build(points.len(), &edges, 0);
        assert!(matches!(dense.lookup, RankLookup::Dense(_)) && matches!(sparse.lookup, RankLookup::Sparse(_)));
        for v in 0..60 {
            for w in 0..60 {
                assert_eq!(dense.rank(v, w), sparse.rank(v, w), "pair ({v}, {w})");
            }
        }
        // Spot-check against the edge list itself.
        let (_, a, b) = edges[edges.len() / 2];
        assert_eq!(sparse.rank(b, a) as usize, edges.len() / 2);
        assert_eq!(sparse.rank(a, a), NO_EDGE);
    }
}
