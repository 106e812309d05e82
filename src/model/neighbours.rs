//! Neighbour search: a periodic cell grid and a Verlet pair list with a skin.
//!
//! Written here rather than taken from a crate because the step loop needs a list that is
//! rebuilt into preallocated buffers (no allocation per step), stores each pair once with its
//! periodic image shift and adhesion strength, and drops pairs whose adhesion is zero.

use super::periodic::PeriodicBox;

/// A periodic grid of square cells at least `min_cell_size` wide, as head/next linked lists.
#[derive(Clone, Debug)]
pub struct CellGrid {
    per_side: usize,
    cell_size: f64,
    half_width: f64,
    head: Vec<u32>,
    next: Vec<u32>,
    /// Per cell, the distinct cells of its 3×3 periodic neighbourhood.
    stencils: Vec<([u32; 9], u8)>,
}

const EMPTY: u32 = u32::MAX;

impl CellGrid {
    /// A grid over the box with cells no smaller than `min_cell_size` (at least one cell), sized
    /// for about `expected_points` points: never more than ~4 cells per point, so that a tiny
    /// cell size cannot ask for an absurd number of (mostly empty) cells.
    pub fn new(periodic: &PeriodicBox, min_cell_size: f64, expected_points: usize) -> Self {
        let width = periodic.width();
        let most = ((4 * expected_points.max(16)) as f64).sqrt().ceil() as usize;
        let per_side = if min_cell_size > 0.0 { ((width / min_cell_size).floor() as usize).clamp(1, most) } else { 1 };
        let stencils = (0..per_side * per_side).map(|c| Self::stencil_of(per_side, c % per_side, c / per_side)).collect();
        CellGrid {
            stencils,
            per_side,
            cell_size: width / per_side as f64,
            half_width: periodic.half_width(),
            head: vec![EMPTY; per_side * per_side],
            next: Vec::new(),
        }
    }

    /// Removes every point, keeping the buffers.
    pub fn clear(&mut self) {
        self.head.fill(EMPTY);
        self.next.clear();
    }

    #[inline]
    fn axis_cell(&self, v: f64) -> usize {
        // Clamped: wrapped coordinates can round onto the upper edge.
        (((v + self.half_width) / self.cell_size) as usize).min(self.per_side - 1)
    }

    /// Adds point `index` (which must equal the number of points inserted so far) at a wrapped position.
    pub fn insert(&mut self, index: usize, x: f64, y: f64) {
        debug_assert_eq!(index, self.next.len());
        let c = self.axis_cell(y) * self.per_side + self.axis_cell(x);
        self.next.push(self.head[c]);
        self.head[c] = index as u32;
    }

    /// The distinct cells of the 3×3 periodic stencil around cell (cx, cy): fewer than 9 when
    /// the grid has fewer than 3 cells per side.
    fn stencil_of(per_side: usize, cx: usize, cy: usize) -> ([u32; 9], u8) {
        let n = per_side;
        let mut cells = [0u32; 9];
        let mut count = 0;
        for dy in [n - 1, 0, 1] {
            for dx in [n - 1, 0, 1] {
                let c = (((cy + dy) % n) * n + (cx + dx) % n) as u32;
                if !cells[..count].contains(&c) {
                    cells[count] = c;
                    count += 1;
                }
            }
        }
        (cells, count as u8)
    }

    /// Calls `visit(j)` for every inserted point in the cells around the wrapped position (x, y),
    /// i.e. every point within one cell size (and possibly some farther ones).
    #[inline]
    pub fn for_each_near(&self, x: f64, y: f64, mut visit: impl FnMut(usize)) {
        let (cells, count) = &self.stencils[self.axis_cell(y) * self.per_side + self.axis_cell(x)];
        for &c in &cells[..*count as usize] {
            let mut j = self.head[c as usize];
            while j != EMPTY {
                visit(j as usize);
                j = self.next[j as usize];
            }
        }
    }
}

/// Half Verlet list as flat structure-of-arrays: pair p joins cells `first[p] < second[p]`
/// with adhesion `strength[p]`, and `shift_x[p]`, `shift_y[p]` are the multiples of 2L that turn
/// `x_j − x_i`, `y_j − y_i` into the minimum image.
///
/// Order: with each cell's partners sorted by index ("row" of cell i), the list holds the first
/// pair of every row (rows in cell order), then the second pair of every row, and so on. Pairs
/// that share a cell are then rarely adjacent, so the force scatter seldom has to wait for the
/// previous pair's store to the same cell (a store-to-load dependency chain). The order is
/// fixed by the positions alone, so the summation order and the rounding are reproducible.
#[derive(Clone, Debug, Default)]
pub struct VerletList {
    /// Lower cell index i of each pair.
    pub first: Vec<u32>,
    /// Higher cell index j of each pair.
    pub second: Vec<u32>,
    /// J(type_i, type_j) > 0.
    pub strength: Vec<f64>,
    /// Image shift along x.
    pub shift_x: Vec<f64>,
    /// Image shift along y.
    pub shift_y: Vec<f64>,
    /// Largest index in `second` (0 when empty), for one bounds check per step.
    pub max_index: u32,
    row: Vec<(u32, f64, f64, f64)>,
    row_major: Vec<(u32, u32, f64, f64, f64)>,
    row_start: Vec<u32>,
}

impl VerletList {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// Whether the list holds no pair.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// Rebuilds the list for wrapped positions `x`, `y`: every pair i < j closer than `list_radius`
    /// whose adhesion (looked up as `adhesion[type_i * n_types + type_j]`) is non-zero.
    /// `grid` must have cells at least `list_radius` wide; the buffers are reused.
    #[allow(clippy::too_many_arguments)]
    pub fn rebuild(
        &mut self,
        grid: &mut CellGrid,
        periodic: &PeriodicBox,
        list_radius: f64,
        x: &[f64],
        y: &[f64],
        cell_type: &[u8],
        adhesion: &[f64],
        n_types: usize,
    ) {
        let n = x.len();
        grid.clear();
        for i in 0..n {
            grid.insert(i, x[i], y[i]);
        }
        let radius_sq = list_radius * list_radius;
        self.row_major.clear();
        self.row_start.clear();
        for i in 0..n {
            self.row_start.push(self.row_major.len() as u32);
            let (xi, yi) = (x[i], y[i]);
            let type_row = cell_type[i] as usize * n_types;
            let row = &mut self.row;
            row.clear();
            grid.for_each_near(xi, yi, |j| {
                if j <= i {
                    return;
                }
                let strength = adhesion[type_row + cell_type[j] as usize];
                if strength == 0.0 {
                    return;
                }
                let (rx, ry) = (x[j] - xi, y[j] - yi);
                let (shift_x, shift_y) = (periodic.image_shift(rx), periodic.image_shift(ry));
                let (dx, dy) = (rx + shift_x, ry + shift_y);
                if dx * dx + dy * dy < radius_sq {
                    row.push((j as u32, strength, shift_x, shift_y));
                }
            });
            // Sorted partners make the order (and so the force rounding) independent of the
            // grid's internal linked-list order.
            row.sort_unstable_by_key(|e| e.0);
            self.row_major.extend(row.iter().map(|&(j, strength, sx, sy)| (i as u32, j, strength, sx, sy)));
        }
        self.row_start.push(self.row_major.len() as u32);
        self.first.clear();
        self.second.clear();
        self.strength.clear();
        self.shift_x.clear();
        self.shift_y.clear();
        let longest = self.row_start.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0);
        for rank in 0..longest {
            for i in 0..n {
                let p = self.row_start[i] + rank;
                if p < self.row_start[i + 1] {
                    let (a, b, strength, sx, sy) = self.row_major[p as usize];
                    self.first.push(a);
                    self.second.push(b);
                    self.strength.push(strength);
                    self.shift_x.push(sx);
                    self.shift_y.push(sy);
                }
            }
        }
        self.max_index = self.second.iter().copied().max().unwrap_or(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force reference: all pairs with minimum-image distance < radius.
    fn brute_pairs(periodic: &PeriodicBox, radius: f64, x: &[f64], y: &[f64]) -> Vec<(usize, usize)> {
        let mut pairs = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                if periodic.distance_squared(x[i], y[i], x[j], y[j]) < radius * radius {
                    pairs.push((i, j));
                }
            }
        }
        pairs
    }

    fn pseudo_random_points(n: usize, half_width: f64) -> (Vec<f64>, Vec<f64>) {
        // A fixed low-discrepancy sequence: independent of the code under test and of any RNG.
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for k in 0..n {
            let a = (k as f64 * 0.754_877_666_246_692_7).fract();
            let b = (k as f64 * 0.569_840_290_998_053_3).fract();
            x.push(-half_width + 2.0 * half_width * a);
            y.push(-half_width + 2.0 * half_width * b);
        }
        (x, y)
    }

    #[test]
    fn verlet_list_matches_brute_force_for_large_and_small_grids() {
        for &(n, half_width) in &[(400, 10.0), (60, 2.0), (30, 1.2)] {
            let periodic = PeriodicBox::new(half_width);
            let (x, y) = pseudo_random_points(n, half_width);
            let radius = 1.1;
            let mut grid = CellGrid::new(&periodic, radius, n);
            let mut list = VerletList::default();
            list.rebuild(&mut grid, &periodic, radius, &x, &y, &vec![0; n], &[1.0], 1);
            let mut got = Vec::new();
            for p in 0..list.len() {
                let (i, j) = (list.first[p] as usize, list.second[p] as usize);
                let (dx, dy) = (x[j] - x[i] + list.shift_x[p], y[j] - y[i] + list.shift_y[p]);
                let m = (periodic.minimum_image(x[j] - x[i]), periodic.minimum_image(y[j] - y[i]));
                assert!((dx - m.0).abs() < 1e-12 && (dy - m.1).abs() < 1e-12, "shift gives the minimum image");
                got.push((i, j));
            }
            got.sort();
            assert_eq!(got, brute_pairs(&periodic, radius, &x, &y), "n = {n}, L = {half_width}");
        }
    }

    #[test]
    fn zero_adhesion_pairs_are_dropped() {
        let periodic = PeriodicBox::new(5.0);
        let x = [0.0, 0.5, 1.0];
        let y = [0.0, 0.0, 0.0];
        // Types 0, 1, 0; J(0,1) = 0 so only the (0, 2) pair remains.
        let mut grid = CellGrid::new(&periodic, 1.5, 3);
        let mut list = VerletList::default();
        list.rebuild(&mut grid, &periodic, 1.5, &x, &y, &[0, 1, 0], &[0.3, 0.0, 0.0, 0.2], 2);
        assert_eq!((list.first.clone(), list.second.clone(), list.strength.clone()), (vec![0], vec![2], vec![0.3]));
    }
}
