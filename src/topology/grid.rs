//! A uniform bucket grid over the point cloud (counting-sort layout), used twice: with cells at
//! least as wide as the threshold to enumerate the thresholded edges from 3×3 blocks, and with
//! cells of about one point each to find points near an edge's midpoint.
//!
//! Written here rather than taken from a spatial-index crate because both uses need exactly
//! this (fixed cells, periodic wrap for the torus, cell-pair enumeration without repeats) and
//! it is a few dozen lines.

use super::metric::Metric;

pub(crate) struct PointGrid {
    origin: [f64; 2],
    cell_width: [f64; 2],
    dims: [usize; 2],
    periodic: bool,
    /// `members[cell_start[c]..cell_start[c + 1]]` are the points of cell `c` (row-major).
    cell_start: Vec<u32>,
    members: Vec<u32>,
}

impl PointGrid {
    /// Builds a grid whose cells are at least `min_cell_width` wide on both axes (wider where
    /// that keeps the cell count near the point count). An infinite width gives one cell.
    pub(crate) fn build(points: &[[f64; 2]], metric: &Metric, min_cell_width: f64) -> Self {
        let cells_per_axis_cap = (points.len() as f64).sqrt().ceil() as usize + 1;
        let (origin, extent, periodic) = match *metric {
            Metric::Euclidean => {
                let mut lo = [f64::INFINITY; 2];
                let mut hi = [f64::NEG_INFINITY; 2];
                for p in points {
                    for axis in 0..2 {
                        lo[axis] = lo[axis].min(p[axis]);
                        hi[axis] = hi[axis].max(p[axis]);
                    }
                }
                if points.is_empty() { ([0.0; 2], [0.0; 2], false) } else { (lo, [hi[0] - lo[0], hi[1] - lo[1]], false) }
            }
            Metric::Torus { half_width } => ([-half_width; 2], [2.0 * half_width; 2], true),
        };
        let mut dims = [1usize; 2];
        let mut cell_width = [1.0f64; 2];
        for axis in 0..2 {
            let wanted = (extent[axis] / min_cell_width).floor();
            // NaN (0/0) and values below one give a single cell; +inf (zero width) the cap.
            let mut cells = if wanted >= 1.0 { wanted.min(cells_per_axis_cap as f64) as usize } else { 1 };
            // On a periodic axis, cells must tile the period exactly, and with fewer than
            // three cells the 3×3 neighbourhood would visit a cell twice: use one cell then.
            if periodic && cells < 3 {
                cells = 1;
            }
            dims[axis] = cells.max(1);
            cell_width[axis] = if extent[axis] > 0.0 { extent[axis] / dims[axis] as f64 } else { 1.0 };
        }
        let mut grid = PointGrid { origin, cell_width, dims, periodic, cell_start: vec![0; dims[0] * dims[1] + 1], members: vec![0; points.len()] };
        let cell_of_point: Vec<usize> = points.iter().map(|&p| grid.cell_index(p)).collect();
        for &c in &cell_of_point {
            grid.cell_start[c + 1] += 1;
        }
        for c in 0..grid.cell_start.len() - 1 {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let mut fill = grid.cell_start.clone();
        for (point, &c) in cell_of_point.iter().enumerate() {
            grid.members[fill[c] as usize] = point as u32;
            fill[c] += 1;
        }
        grid
    }

    fn axis_cell(&self, x: f64, axis: usize) -> usize {
        let offset = if self.periodic { (x - self.origin[axis]).rem_euclid(self.cell_width[axis] * self.dims[axis] as f64) } else { x - self.origin[axis] };
        let cell = (offset / self.cell_width[axis]).floor();
        if cell <= 0.0 { 0 } else { (cell as usize).min(self.dims[axis] - 1) }
    }

    /// Cell coordinates of a point (points outside a Euclidean grid clamp to the border).
    pub(crate) fn cell_coords(&self, p: [f64; 2]) -> [usize; 2] {
        [self.axis_cell(p[0], 0), self.axis_cell(p[1], 1)]
    }

    fn cell_index(&self, p: [f64; 2]) -> usize {
        self.index_of(self.cell_coords(p))
    }

    /// Row-major index of cell coordinates.
    pub(crate) fn index_of(&self, [cx, cy]: [usize; 2]) -> usize {
        cx * self.dims[1] + cy
    }

    pub(crate) fn cell_count(&self) -> usize {
        self.dims[0] * self.dims[1]
    }

    /// The points in cell `cell` (row-major index).
    pub(crate) fn members(&self, cell: usize) -> &[u32] {
        &self.members[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize]
    }

    /// The distinct cells of the 3×3 block around `[cx, cy]` (wrapped on the torus, clipped
    /// at a Euclidean border), written into `out`.
    pub(crate) fn block_around(&self, [cx, cy]: [usize; 2], out: &mut Vec<usize>) {
        out.clear();
        for dx in -1i64..=1 {
            for dy in -1i64..=1 {
                let Some(x) = self.shift(cx, dx, 0) else {
                    continue;
                };
                let Some(y) = self.shift(cy, dy, 1) else {
                    continue;
                };
                let cell = x * self.dims[1] + y;
                if !out.contains(&cell) {
                    out.push(cell);
                }
            }
        }
    }

    fn shift(&self, c: usize, delta: i64, axis: usize) -> Option<usize> {
        let n = self.dims[axis] as i64;
        let shifted = c as i64 + delta;
        if self.periodic {
            Some(shifted.rem_euclid(n) as usize)
        } else if (0..n).contains(&shifted) {
            Some(shifted as usize)
        } else {
            None
        }
    }

    /// How many rings of cells around a point's cell reach every point within `radius` of it,
    /// capped where rings would wrap onto themselves (torus) or leave the grid (Euclidean).
    pub(crate) fn rings_for_radius(&self, radius: f64) -> usize {
        let narrowest = self.cell_width[0].min(self.cell_width[1]);
        let cap = if self.periodic { (self.dims[0].min(self.dims[1]) - 1) / 2 } else { self.dims[0].max(self.dims[1]) };
        let rings = (radius / narrowest).ceil();
        if rings >= cap as f64 { cap } else { rings as usize }
    }

    /// The cells at Chebyshev distance exactly `ring` from `[cx, cy]`, written into `out`.
    pub(crate) fn ring(&self, [cx, cy]: [usize; 2], ring: usize, out: &mut Vec<usize>) {
        out.clear();
        let r = ring as i64;
        let mut push = |dx: i64, dy: i64| {
            if let (Some(x), Some(y)) = (self.shift(cx, dx, 0), self.shift(cy, dy, 1)) {
                out.push(x * self.dims[1] + y);
            }
        };
        if r == 0 {
            push(0, 0);
            return;
        }
        for d in -r..=r {
            push(d, -r);
            push(d, r);
        }
        for d in -r + 1..r {
            push(-r, d);
            push(r, d);
        }
    }

    /// Row-major index back to cell coordinates.
    pub(crate) fn coords_of(&self, cell: usize) -> [usize; 2] {
        [cell / self.dims[1], cell % self.dims[1]]
    }
}
