//! Periodic geometry: minimum image, the contact graph (cell list), connected components and
//! unwrapping of a connected group of cells across the periodic boundary.
//!
//! Written here rather than taken from a crate: the contact search needs the periodic minimum
//! image and a deterministic pair order, and the whole thing is ~150 lines; the model module has
//! an equivalent grid but it is private to that module and this one must stand alone.

/// The periodic box `[-L, L)²`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PeriodicBox {
    half_width: f64,
}

impl PeriodicBox {
    pub(crate) fn new(half_width: f64) -> Self {
        PeriodicBox { half_width }
    }

    /// Minimum-image displacement `b − a` (both inside the box, so one shift suffices).
    pub(crate) fn displacement(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        let side = 2.0 * self.half_width;
        let wrap = |d: f64| {
            if d >= self.half_width {
                d - side
            } else if d < -self.half_width {
                d + side
            } else {
                d
            }
        };
        [wrap(b[0] - a[0]), wrap(b[1] - a[1])]
    }
}

/// The contact graph: every pair closer than the contact distance, as a symmetric adjacency
/// list in compressed form (neighbours of cell i are `neighbours[start[i]..start[i + 1]]`,
/// ascending), plus each neighbour's distance.
pub(crate) struct ContactGraph {
    start: Vec<usize>,
    neighbours: Vec<usize>,
    distances: Vec<f64>,
}

impl ContactGraph {
    /// Builds the graph with a cell list: O(N) for a bounded density. With fewer than 3 grid
    /// cells per side (a box not much wider than the contact distance) the 3×3 stencil would
    /// visit a grid cell twice, so every pair is tested instead.
    pub(crate) fn build(points: &[[f64; 2]], periodic: &PeriodicBox, contact_distance: f64) -> Self {
        let n = points.len();
        let cutoff_sq = contact_distance * contact_distance;
        let mut pairs: Vec<(usize, usize, f64)> = Vec::new();
        let mut consider = |i: usize, j: usize| {
            let d = periodic.displacement(points[i], points[j]);
            let r_sq = d[0] * d[0] + d[1] * d[1];
            if r_sq < cutoff_sq {
                pairs.push((i, j, r_sq.sqrt()));
            }
        };
        let side = 2.0 * periodic.half_width;
        let per_side = (side / contact_distance).floor() as usize;
        if per_side < 3 {
            for i in 0..n {
                for j in i + 1..n {
                    consider(i, j);
                }
            }
        } else {
            let width = side / per_side as f64;
            // `min` guards x = L − ε rounding up to per_side.
            let grid_index = |v: f64| (((v + periodic.half_width) / width) as usize).min(per_side - 1);
            let cell_of: Vec<(usize, usize)> = points.iter().map(|p| (grid_index(p[0]), grid_index(p[1]))).collect();
            // Counting sort of the cells into grid buckets: deterministic, no hashing.
            let bucket = |(gx, gy): (usize, usize)| gy * per_side + gx;
            let mut bucket_start = vec![0usize; per_side * per_side + 1];
            for &c in &cell_of {
                bucket_start[bucket(c) + 1] += 1;
            }
            for b in 0..per_side * per_side {
                bucket_start[b + 1] += bucket_start[b];
            }
            let mut fill = bucket_start.clone();
            let mut members = vec![0usize; n];
            for (i, &c) in cell_of.iter().enumerate() {
                members[fill[bucket(c)]] = i;
                fill[bucket(c)] += 1;
            }
            for (i, &(gx, gy)) in cell_of.iter().enumerate() {
                for dy in [per_side - 1, 0, 1] {
                    for dx in [per_side - 1, 0, 1] {
                        let b = bucket(((gx + dx) % per_side, (gy + dy) % per_side));
                        for &j in &members[bucket_start[b]..bucket_start[b + 1]] {
                            if j > i {
                                consider(i, j);
                            }
                        }
                    }
                }
            }
        }
        let mut degree = vec![0usize; n + 1];
        for &(i, j, _) in &pairs {
            degree[i + 1] += 1;
            degree[j + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let start = degree;
        let mut fill = start.clone();
        let mut neighbours = vec![0usize; start[n]];
        let mut distances = vec![0.0; start[n]];
        for &(i, j, r) in &pairs {
            for (a, b) in [(i, j), (j, i)] {
                neighbours[fill[a]] = b;
                distances[fill[a]] = r;
                fill[a] += 1;
            }
        }
        // Ascending neighbour order per cell, so every later traversal is independent of the
        // grid's bucket order.
        for i in 0..n {
            let range = start[i]..start[i + 1];
            let mut row: Vec<(usize, f64)> = neighbours[range.clone()].iter().copied().zip(distances[range.clone()].iter().copied()).collect();
            row.sort_unstable_by_key(|&(j, _)| j);
            for (k, (j, r)) in row.into_iter().enumerate() {
                neighbours[start[i] + k] = j;
                distances[start[i] + k] = r;
            }
        }
        ContactGraph { start, neighbours, distances }
    }

    /// The graph with only the contacts `keep(i, j)` accepts (called once per contact, i < j).
    pub(crate) fn retain(&self, keep: impl Fn(usize, usize) -> bool) -> ContactGraph {
        let n = self.start.len() - 1;
        let mut start = vec![0usize; n + 1];
        let (mut neighbours, mut distances) = (Vec::new(), Vec::new());
        for i in 0..n {
            for (j, r) in self.of(i) {
                if keep(i.min(j), i.max(j)) {
                    neighbours.push(j);
                    distances.push(r);
                }
            }
            start[i + 1] = neighbours.len();
        }
        ContactGraph { start, neighbours, distances }
    }

    /// The contacts of cell i (ascending) with their distances.
    pub(crate) fn of(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.start[i]..self.start[i + 1];
        self.neighbours[range.clone()].iter().copied().zip(self.distances[range].iter().copied())
    }

    /// Number of contacts of cell i.
    pub(crate) fn degree(&self, i: usize) -> usize {
        self.start[i + 1] - self.start[i]
    }
}

/// Connected components of the subgraph whose edges pass `keep_edge`: a label per cell (the
/// smallest cell index of its component, so labels do not depend on traversal order) and the
/// size of each cell's component.
pub(crate) struct Components {
    pub(crate) label: Vec<usize>,
    pub(crate) size_of_cell: Vec<usize>,
}

impl Components {
    pub(crate) fn find(graph: &ContactGraph, n: usize, keep_edge: impl Fn(usize, usize) -> bool) -> Self {
        let mut label = vec![usize::MAX; n];
        let mut size_of_root = vec![0usize; n];
        let mut stack = Vec::new();
        // Visiting roots in ascending order makes each label the component's smallest index.
        for root in 0..n {
            if label[root] != usize::MAX {
                continue;
            }
            label[root] = root;
            stack.push(root);
            while let Some(i) = stack.pop() {
                size_of_root[root] += 1;
                for (j, _) in graph.of(i) {
                    if label[j] == usize::MAX && keep_edge(i, j) {
                        label[j] = root;
                        stack.push(j);
                    }
                }
            }
        }
        let size_of_cell = label.iter().map(|&l| size_of_root[l]).collect();
        Components { label, size_of_cell }
    }
}

/// Lays connected groups of cells out without the periodic cut. Keeps one position buffer for
/// all groups of a frame (cleared member by member), so unwrapping every domain of a frame is
/// O(N) in total rather than O(N) per domain.
pub(crate) struct Unwrapper {
    placed: Vec<Option<[f64; 2]>>,
}

impl Unwrapper {
    pub(crate) fn new(n: usize) -> Self {
        Unwrapper { placed: vec![None; n] }
    }

    /// The component of `root` (edges passing `keep_edge`): starting from `root`, each cell is
    /// placed at its neighbour's position plus the minimum-image displacement. Returns the
    /// members (ascending) with their unwrapped positions, or `None` when the component wraps
    /// around the box (some contact's minimum image disagrees with the layout: a cluster
    /// percolating through the periodic boundary has no centroid or shape in the plane).
    pub(crate) fn unwrap(
        &mut self,
        points: &[[f64; 2]],
        periodic: &PeriodicBox,
        graph: &ContactGraph,
        root: usize,
        keep_edge: impl Fn(usize, usize) -> bool,
    ) -> Option<Vec<(usize, [f64; 2])>> {
        let mut members = vec![root];
        self.placed[root] = Some(points[root]);
        // Tolerance for rounding in the accumulated sums; any real wrap is off by a box side 2L.
        let tolerance = 1e-6 * periodic.half_width.max(1.0);
        let mut wraps = false;
        let mut cursor = 0;
        'layout: while cursor < members.len() {
            let i = members[cursor];
            cursor += 1;
            let Some(pi) = self.placed[i] else { break };
            for (j, _) in graph.of(i) {
                if !keep_edge(i, j) {
                    continue;
                }
                let d = periodic.displacement(points[i], points[j]);
                let expected = [pi[0] + d[0], pi[1] + d[1]];
                match self.placed[j] {
                    None => {
                        self.placed[j] = Some(expected);
                        members.push(j);
                    }
                    Some(pj) => {
                        if (pj[0] - expected[0]).abs() > tolerance || (pj[1] - expected[1]).abs() > tolerance {
                            wraps = true;
                            break 'layout;
                        }
                    }
                }
            }
        }
        members.sort_unstable();
        let laid_out: Vec<(usize, [f64; 2])> = members.iter().filter_map(|&i| self.placed[i].map(|p| (i, p))).collect();
        for &i in &members {
            self.placed[i] = None;
        }
        if wraps { None } else { Some(laid_out) }
    }
}
