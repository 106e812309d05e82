//! Hand-built configurations shared by the phases tests.
#![allow(dead_code)] // each test file uses a different subset of the builders

pub const BLUE: u8 = 0;
pub const ORANGE: u8 = 1;

/// A frame under construction: cells and types in the box [-L, L)².
#[derive(Clone, Debug, Default)]
pub struct Frame {
    pub points: Vec<[f64; 2]>,
    pub types: Vec<u8>,
}

impl Frame {
    pub fn push(&mut self, p: [f64; 2], t: u8) {
        self.points.push(p);
        self.types.push(t);
    }

    /// Shifts every cell by `d` and wraps it back into [-L, L)².
    pub fn translated(&self, d: [f64; 2], half_width: f64) -> Frame {
        let wrap = |v: f64| (v + half_width).rem_euclid(2.0 * half_width) - half_width;
        Frame { points: self.points.iter().map(|p| [wrap(p[0] + d[0]), wrap(p[1] + d[1])]).collect(), types: self.types.clone() }
    }
}

/// Site (i, j) of a triangular (hexagonal close-packed) lattice with spacing `a` around `centre`.
pub fn hex_site(centre: [f64; 2], a: f64, i: i32, j: i32) -> [f64; 2] {
    [centre[0] + a * (i as f64 + 0.5 * j as f64), centre[1] + a * (3f64.sqrt() / 2.0) * j as f64]
}

/// All lattice indices (i, j) of a triangular lattice within distance `radius` (in units of
/// the spacing) of the origin, in a fixed order.
pub fn hex_disc(radius: f64) -> Vec<(i32, i32)> {
    let r = radius.ceil() as i32 * 2;
    let mut sites = Vec::new();
    for j in -r..=r {
        for i in -r..=r {
            let p = hex_site([0.0, 0.0], 1.0, i, j);
            if p[0] * p[0] + p[1] * p[1] <= radius * radius + 1e-9 {
                sites.push((i, j));
            }
        }
    }
    sites
}

/// A hexagonal disc-shaped cluster of spacing 1.0 (≈ the model's equilibrium separation 1.009)
/// with each site's type chosen by `type_of(i, j)`.
pub fn hex_cluster(frame: &mut Frame, centre: [f64; 2], radius: f64, mut type_of: impl FnMut(i32, i32) -> u8) {
    for (i, j) in hex_disc(radius) {
        frame.push(hex_site(centre, 1.0, i, j), type_of(i, j));
    }
}

/// Single cells on a square grid of spacing `spacing` (> contact distance: no contacts),
/// starting at `origin`, `count` of them, row by row, `per_row` per row.
pub fn dispersed(frame: &mut Frame, origin: [f64; 2], spacing: f64, per_row: usize, count: usize, t: u8) {
    for k in 0..count {
        let (col, row) = (k % per_row, k / per_row);
        frame.push([origin[0] + spacing * col as f64, origin[1] + spacing * row as f64], t);
    }
}

/// A deterministic pseudo-random stream (64-bit LCG, Knuth's constants) for reproducible
/// "random" type assignments without a dependency.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}
