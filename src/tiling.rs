//! Windows of a tissue section: square tiles of one size, so that a section of 10^4–10^6 cells
//! becomes one small cloud (one diagram, one feature row) per window, and the clusters of those
//! rows map back to space.
//!
//! The grid starts at the section's lowest x and lowest y, so tile (0, 0) holds the corner cell
//! and no tile is left of or below every cell. A cell on a boundary belongs to the tile above
//! and to the right of it (half-open windows `[x0, x0 + size) × [y0, y0 + size)`), so every cell
//! is in exactly one tile.
//!
//! Pure computation: no I/O; deterministic.

use std::collections::BTreeMap;

/// Errors of the `tiling` module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TilingError {
    #[error("tile size: {0} is out of range, allowed a finite value > 0")]
    Size(f64),
    #[error("cell {index}: coordinate ({x}, {y}) is not finite")]
    NonFinite { index: usize, x: f64, y: f64 },
    #[error("tile size {size}: the section spans {span} and would need more than {limit} tiles per side")]
    TooManyTiles { size: f64, span: f64, limit: u64 },
}

/// The most tiles per side: beyond it a tile size is a typo (a pixel size for a micron one),
/// and the tile indices would no longer fit their `u32`.
pub const MAX_TILES_PER_SIDE: u64 = 1 << 20;

/// One window: its column and row in the grid and its lower-left corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tile {
    pub column: u32,
    pub row: u32,
    pub corner: [f64; 2],
}

/// Square tiles of side `size` whose grid starts at `origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tiling {
    pub size: f64,
    pub origin: [f64; 2],
}

impl Tiling {
    /// The tiling of side `size` that starts at the lowest x and lowest y of the points.
    pub fn covering(points: &[[f64; 2]], size: f64) -> Result<Tiling, TilingError> {
        if !(size.is_finite() && size > 0.0) {
            return Err(TilingError::Size(size));
        }
        if let Some(index) = points.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(TilingError::NonFinite { index, x: points[index][0], y: points[index][1] });
        }
        let lowest = |axis: usize| points.iter().map(|p| p[axis]).fold(f64::INFINITY, f64::min);
        let highest = |axis: usize| points.iter().map(|p| p[axis]).fold(f64::NEG_INFINITY, f64::max);
        let origin = if points.is_empty() { [0.0, 0.0] } else { [lowest(0), lowest(1)] };
        for (axis, &start) in origin.iter().enumerate() {
            let span = if points.is_empty() { 0.0 } else { highest(axis) - start };
            if span / size >= MAX_TILES_PER_SIDE as f64 {
                return Err(TilingError::TooManyTiles { size, span, limit: MAX_TILES_PER_SIDE });
            }
        }
        Ok(Tiling { size, origin })
    }

    /// The tile holding point `p` (which must not lie left of or below the origin).
    pub fn tile_of(&self, p: [f64; 2]) -> Tile {
        let index = |axis: usize| ((p[axis] - self.origin[axis]) / self.size).floor().max(0.0) as u32;
        let (column, row) = (index(0), index(1));
        Tile { column, row, corner: self.corner(column, row) }
    }

    /// The lower-left corner of tile (column, row).
    pub fn corner(&self, column: u32, row: u32) -> [f64; 2] {
        [self.origin[0] + column as f64 * self.size, self.origin[1] + row as f64 * self.size]
    }

    /// The indices of the points in each tile that holds at least `min_points` of them, tiles in
    /// (row, column) order, points in input order.
    pub fn assign(&self, points: &[[f64; 2]], min_points: usize) -> Vec<(Tile, Vec<usize>)> {
        let mut tiles: BTreeMap<(u32, u32), Vec<usize>> = BTreeMap::new();
        for (index, &p) in points.iter().enumerate() {
            let tile = self.tile_of(p);
            tiles.entry((tile.row, tile.column)).or_default().push(index);
        }
        tiles
            .into_iter()
            .filter(|(_, members)| members.len() >= min_points.max(1))
            .map(|((row, column), members)| (Tile { column, row, corner: self.corner(column, row) }, members))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_fall_in_half_open_windows_from_the_lowest_corner() {
        // A 3 × 2 section with tile size 1: the corner cell (−1, 5) starts the grid.
        let points = [[-1.0, 5.0], [0.0, 5.0], [-0.5, 5.99], [1.5, 6.5], [1.99, 5.0], [0.0, 6.0]];
        let tiling = Tiling::covering(&points, 1.0).unwrap();
        assert_eq!(tiling.origin, [-1.0, 5.0]);
        let tiles = tiling.assign(&points, 1);
        let summary: Vec<_> = tiles.iter().map(|(t, m)| ((t.column, t.row), t.corner, m.clone())).collect();
        // (0, 5) lies on the boundary x = 0 and goes right: column 1. (0, 6) goes up and right.
        assert_eq!(
            summary,
            vec![
                ((0, 0), [-1.0, 5.0], vec![0, 2]),
                ((1, 0), [0.0, 5.0], vec![1]),
                ((2, 0), [1.0, 5.0], vec![4]),
                ((1, 1), [0.0, 6.0], vec![5]),
                ((2, 1), [1.0, 6.0], vec![3])
            ]
        );
        // Tiles with fewer than two cells are left out.
        assert_eq!(tiling.assign(&points, 2).len(), 1);
    }

    #[test]
    fn bad_sizes_and_coordinates_are_refused() {
        let points = [[0.0, 0.0], [1e9, 0.0]];
        assert_eq!(Tiling::covering(&points, 0.0), Err(TilingError::Size(0.0)));
        assert_eq!(Tiling::covering(&points, f64::NAN).unwrap_err().to_string(), "tile size: NaN is out of range, allowed a finite value > 0");
        assert!(matches!(Tiling::covering(&points, 1.0), Err(TilingError::TooManyTiles { .. })));
        assert_eq!(Tiling::covering(&[[0.0, f64::INFINITY]], 1.0), Err(TilingError::NonFinite { index: 0, x: 0.0, y: f64::INFINITY }));
    }
}
