//! H1 by persistent cohomology of the Rips flag complex, with clearing, apparent pairs and an
//! implicit, *lazy* coboundary.
//!
//! Written here (not taken from a crate) because the speed target needs three things together
//! that no Rust crate offered: exact ripser-compatible pairs, a triangle order chosen so that
//! apparent pairs can be recognised geometrically, and coboundaries that are enumerated in
//! order and on demand instead of being pushed whole into a heap.
//!
//! * **Triangle order.** A triangle is keyed by (rank of its longest edge, rank of its second
//!   longest edge); two edges fix a triangle, so the key is a total order, and it refines the
//!   diameter order. With it, the smallest coface of an edge `e` has `e` as its longest edge as
//!   soon as some vertex `k` has both `ik` and `jk` ranked below `e`; `e` and that coface are
//!   then an apparent pair of zero persistence. Such a witness `k` is looked for near the
//!   midpoint of `e` (a fine grid) and verified exactly on the filtration order, so almost
//!   every long edge is settled in O(1) without touching its coboundary.
//! * **Lazy coboundary.** The cofaces `(i, j, k)` of an edge `ij` are split by which of `ik`,
//!   `jk` is ranked higher; walking `i`'s neighbour list in rank order yields the cofaces with
//!   `ik` higher in strictly increasing key order, and likewise for `j`. A column is thus a
//!   merge of sorted streams that only advance as far as the pivot search needs, and adding a
//!   reduced column past a known pivot is a binary search per stream.
//! * **Clearing.** Edges that merged components in H0 have zero reduced coboundary columns and
//!   are skipped, as in Ripser.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::collections::binary_heap::PeekMut;

use rustc_hash::FxHashMap;

use super::PersistencePair;
use super::graph::{RankTable, RankedEdge, edge_length, filtration_key};
use super::grid::PointGrid;
use super::metric::Metric;

/// (rank of the longest edge) << 32 | (rank of the second longest edge).
type TriangleKey = u64;

#[inline]
fn triangle_key(longest: u32, second: u32) -> TriangleKey {
    (u64::from(longest) << 32) | u64::from(second)
}

#[inline]
fn longest_edge(key: TriangleKey) -> u32 {
    (key >> 32) as u32
}

/// The cofaces `{walk, other, k}` of the edge `{walk, other}` in which edge `{walk, k}` outranks
/// edge `{other, k}`, in increasing key order (a cursor into `walk`'s neighbour list).
#[derive(Clone, Copy)]
struct CofaceStream {
    other: u32,
    edge_rank: u32,
    position: usize,
    end: usize,
}

impl CofaceStream {
    fn new(table: &RankTable, walk: u32, other: u32, edge_rank: u32) -> Self {
        let (position, end) = table.neighbour_range(walk);
        CofaceStream { other, edge_rank, position, end }
    }

    fn next(&mut self, table: &RankTable) -> Option<TriangleKey> {
        let neighbours = table.all_neighbours();
        while self.position < self.end {
            let (walk_rank, k) = neighbours[self.position];
            self.position += 1;
            // NO_EDGE is u32::MAX, so a missing edge {other, k} (or k == other) never passes.
            let other_rank = table.rank(self.other, k);
            if other_rank < walk_rank {
                return Some(if walk_rank < self.edge_rank {
                    triangle_key(self.edge_rank, walk_rank)
                } else {
                    triangle_key(walk_rank, other_rank.max(self.edge_rank))
                });
            }
        }
        None
    }

    /// Moves past every coface with key `<= floor`; returns the next key.
    fn next_after(&mut self, table: &RankTable, floor: TriangleKey) -> Option<TriangleKey> {
        let (floor_longest, floor_second) = (longest_edge(floor), floor as u32);
        // Smallest rank of {walk, k} whose coface can exceed `floor` (keys grow with it).
        let min_walk_rank = match floor_longest.cmp(&self.edge_rank) {
            std::cmp::Ordering::Less => 0,
            std::cmp::Ordering::Equal => floor_second + 1,
            std::cmp::Ordering::Greater => floor_longest,
        };
        let remaining = &table.all_neighbours()[self.position..self.end];
        self.position += remaining.partition_point(|&(rank, _)| rank < min_walk_rank);
        loop {
            let key = self.next(table)?;
            if key > floor {
                return Some(key);
            }
        }
    }
}

/// A sum (mod 2) of coboundary columns, kept as a heap of stream heads.
#[derive(Default)]
struct WorkingColumn {
    heads: BinaryHeap<Reverse<(TriangleKey, u32)>>,
    streams: Vec<CofaceStream>,
    /// Per stream slot: false once its edge was added a second time (the copies cancel).
    live: Vec<bool>,
    /// Edges currently in the sum -> the first of their two stream slots (a map: the cocycle
    /// of a long-lived class can hold thousands of edges).
    members: FxHashMap<u32, u32>,
}

impl WorkingColumn {
    fn clear(&mut self) {
        self.heads.clear();
        self.streams.clear();
        self.live.clear();
        self.members.clear();
    }

    /// Adds the coboundary of edge `rank`; with `after`, only its cofaces with larger keys
    /// (the caller has accounted for the rest).
    fn add_coboundary(&mut self, table: &RankTable, edges: &[RankedEdge], rank: u32, after: Option<TriangleKey>) {
        // Everything up to `after` has been consumed, so an edge already in the sum has exactly
        // the same cofaces left as its new copy would: the two cancel, and both are dropped.
        // Without this, each repeat would be enumerated twice only to cancel entry by entry.
        if let Some(first_slot) = self.members.remove(&rank) {
            self.live[first_slot as usize] = false;
            self.live[first_slot as usize + 1] = false;
            return;
        }
        self.members.insert(rank, self.streams.len() as u32);
        let (_, a, b) = edges[rank as usize];
        for (walk, other) in [(a, b), (b, a)] {
            let mut stream = CofaceStream::new(table, walk, other, rank);
            let head = match after {
                None => stream.next(table),
                Some(floor) => stream.next_after(table, floor),
            };
            let slot = self.streams.len() as u32;
            self.streams.push(stream);
            self.live.push(true);
            if let Some(key) = head {
                self.heads.push(Reverse((key, slot)));
            }
        }
    }

    /// Removes and returns the smallest key with an odd coefficient (None: the column is zero).
    fn pop_pivot(&mut self, table: &RankTable) -> Option<TriangleKey> {
        loop {
            let Reverse((key, _)) = *self.heads.peek()?;
            let mut multiplicity = 0u32;
            // Each stream holding `key` moves on; its new head replaces the old one in place
            // (one sift instead of a pop and a push).
            while let Some(mut top) = self.heads.peek_mut() {
                let Reverse((top_key, slot)) = *top;
                if top_key != key {
                    break;
                }
                if !self.live[slot as usize] {
                    PeekMut::pop(top);
                    continue;
                }
                multiplicity += 1;
                match self.streams[slot as usize].next(table) {
                    Some(next_key) => *top = Reverse((next_key, slot)),
                    None => {
                        PeekMut::pop(top);
                    }
                }
            }
            if multiplicity % 2 == 1 {
                return Some(key);
            }
        }
    }
}

/// What the reduction knows about an edge.
#[derive(Clone, Copy, PartialEq)]
enum EdgeRole {
    /// Merged two components in H0: its column is cleared.
    Merge,
    /// Verified to have a coface with itself as longest edge, so it forms an apparent pair of
    /// zero persistence with its smallest coface; its column was not built.
    Apparent,
    /// Reduced explicitly.
    Reduced,
}

/// H1 pairs of the Rips filtration on `edges` (sorted, all within the threshold). `merges`
/// marks the H0 merge edges; `dense_budget_bytes` picks the rank lookup (see [`RankTable`]).
pub(crate) fn one_dimensional(points: &[[f64; 2]], metric: &Metric, edges: &[RankedEdge], merges: &[bool], dense_budget_bytes: usize) -> Vec<PersistencePair> {
    let table = RankTable::build(points.len(), edges, dense_budget_bytes);
    let witness_grid = PointGrid::build(points, metric, typical_spacing(points, metric));
    // Columns only ever look up edges that outrank them, which the loop below has already
    // visited, so the initial value is only ever read for merge edges.
    let mut roles = vec![EdgeRole::Merge; edges.len()];
    // Pivot -> reduction column (`(start, len)` into `reduction_entries`) of the edge it pairs.
    let mut pivot_owner: FxHashMap<TriangleKey, (u32, u32)> = FxHashMap::default();
    let mut reduction_entries: Vec<u32> = Vec::new();
    let mut apparent_pivots: FxHashMap<u32, TriangleKey> = FxHashMap::default();
    let mut column = WorkingColumn::default();
    let mut reduction: Vec<u32> = Vec::new();
    let mut cells = Vec::new();
    let mut pairs = Vec::new();

    // Cohomology reduces columns from the end of the filtration backwards.
    for rank in (0..edges.len() as u32).rev() {
        if merges[rank as usize] {
            continue;
        }
        if has_lune_witness(points, metric, &witness_grid, edges, rank, &mut cells) {
            roles[rank as usize] = EdgeRole::Apparent;
            continue;
        }
        roles[rank as usize] = EdgeRole::Reduced;
        let birth = edge_length(&edges[rank as usize]);
        column.clear();
        reduction.clear();
        reduction.push(rank);
        column.add_coboundary(&table, edges, rank, None);
        loop {
            let Some(pivot) = column.pop_pivot(&table) else {
                pairs.push(PersistencePair { dim: 1, birth, death: f64::INFINITY });
                break;
            };
            if let Some(&(start, len)) = pivot_owner.get(&pivot) {
                for &added in &reduction_entries[start as usize..(start + len) as usize] {
                    column.add_coboundary(&table, edges, added, Some(pivot));
                    reduction.push(added);
                }
                continue;
            }
            let owner = longest_edge(pivot);
            if roles[owner as usize] == EdgeRole::Apparent && *apparent_pivots.entry(owner).or_insert_with(|| smallest_coface(&table, edges, owner)) == pivot {
                column.add_coboundary(&table, edges, owner, Some(pivot));
                reduction.push(owner);
                continue;
            }
            // A pivot nobody owns yet: `rank` pairs with the triangle `pivot`.
            cancel_repeats(&mut reduction);
            pivot_owner.insert(pivot, (reduction_entries.len() as u32, reduction.len() as u32));
            reduction_entries.extend_from_slice(&reduction);
            let death = edge_length(&edges[owner as usize]);
            if death > birth {
                pairs.push(PersistencePair { dim: 1, birth, death });
            }
            break;
        }
    }
    pairs
}

/// The smallest coface key of an edge that has one (an apparent edge always does).
fn smallest_coface(table: &RankTable, edges: &[RankedEdge], rank: u32) -> TriangleKey {
    let (_, a, b) = edges[rank as usize];
    let first_a = CofaceStream::new(table, a, b, rank).next(table);
    let first_b = CofaceStream::new(table, b, a, rank).next(table);
    match (first_a, first_b) {
        (Some(x), Some(y)) => x.min(y),
        (Some(x), None) | (None, Some(x)) => x,
        // Unreachable for apparent edges (their witness is a coface); a key above every real
        // one keeps the comparison at the call site false rather than panicking.
        (None, None) => TriangleKey::MAX,
    }
}

/// Whether some vertex `k` has both `{a, k}` and `{b, k}` ranked below edge `rank = {a, b}`.
/// Candidates are the points near the midpoint (inside the disc of radius |ab|/2 around it the
/// triangle inequality makes both edges shorter); each candidate is checked exactly on the
/// filtration order, so a `false` only means "not found cheaply" and the edge is then reduced
/// explicitly. The check uses the coordinates instead of the rank table: the points stay in
/// cache, random table rows would not.
fn has_lune_witness(points: &[[f64; 2]], metric: &Metric, grid: &PointGrid, edges: &[RankedEdge], rank: u32, cells: &mut Vec<usize>) -> bool {
    let edge = edges[rank as usize];
    let (_, a, b) = edge;
    let (pa, pb) = (points[a as usize], points[b as usize]);
    let edge_squared = metric.squared_distance(pa, pb);
    // Squared lengths this far below (above) the edge's are certainly shorter (longer) after
    // the square root: the margin is many roundings wide. Only near-ties pay for the exact,
    // square-rooted comparison.
    let surely_shorter = edge_squared * (1.0 - 1e-12);
    let surely_longer = edge_squared * (1.0 + 1e-12);
    let precedes_edge = |end: u32, k: u32| {
        let squared = metric.squared_distance(points[end as usize], points[k as usize]);
        if squared < surely_shorter {
            true
        } else if squared > surely_longer {
            false
        } else {
            filtration_key(points, metric, end, k) < edge
        }
    };
    let witnesses = |cell: usize| grid.members(cell).iter().any(|&k| k != a && k != b && precedes_edge(a, k) && precedes_edge(b, k));
    let middle = grid.cell_coords(metric.midpoint(pa, pb));
    if witnesses(grid.index_of(middle)) {
        return true;
    }
    // Rings outward from the midpoint's cell until the disc of radius |ab|/2 is covered.
    for ring in 1..=grid.rings_for_radius(0.5 * edge_length(&edge)) {
        grid.ring(middle, ring, cells);
        if cells.iter().any(|&cell| witnesses(cell)) {
            return true;
        }
    }
    false
}

/// Side of a grid cell holding about one point: sqrt(area / n) over the bounding box.
fn typical_spacing(points: &[[f64; 2]], metric: &Metric) -> f64 {
    let n = points.len().max(1) as f64;
    let (width, height) = match *metric {
        Metric::Torus { half_width } => (2.0 * half_width, 2.0 * half_width),
        Metric::Euclidean => {
            let span = |axis: usize| {
                let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[axis]), hi.max(p[axis])));
                if hi > lo { hi - lo } else { 0.0 }
            };
            (span(0), span(1))
        }
    };
    // Degenerate (collinear) clouds fall back to the length per point along the longer side.
    let spacing = (width * height / n).sqrt().max(width.max(height) / n);
    if spacing > 0.0 { spacing } else { 1.0 }
}

/// Reduces a multiset of edge ranks mod 2 (pairs of equal entries cancel).
fn cancel_repeats(ranks: &mut Vec<u32>) {
    ranks.sort_unstable();
    let mut kept = 0;
    let mut index = 0;
    while index < ranks.len() {
        let value = ranks[index];
        let mut run = 0;
        while index < ranks.len() && ranks[index] == value {
            run += 1;
            index += 1;
        }
        if run % 2 == 1 {
            ranks[kept] = value;
            kept += 1;
        }
    }
    ranks.truncate(kept);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cancel_repeats_keeps_odd_multiplicities() {
        let mut ranks = vec![5, 3, 5, 7, 3, 3, 9, 9, 9, 9];
        cancel_repeats(&mut ranks);
        assert_eq!(ranks, vec![3, 7]);
    }
}
