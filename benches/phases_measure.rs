//! Time per frame of `measure` + `classify` against the number of cells, to check the O(N)
//! scaling (cell list) that a 1,536-simulation sweep needs. Prints a table; run once with
//! `cargo bench --bench phases_measure` (single-threaded: the module has no parallelism).
//!
//! Frames: N cells in the paper's box L = 20 at the density of N, half in a randomly typed
//! hexagonal cluster (the expensive part: many contacts, mixed domains) and half dispersed.

use std::hint::black_box;
use std::time::Instant;

use celltopo::phases::{PhaseParams, classify, measure};

/// 64-bit LCG (Knuth's constants): reproducible frames without a dependency.
struct Lcg(u64);
impl Lcg {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn frame(n: usize, half_width: f64, rng: &mut Lcg) -> (Vec<[f64; 2]>, Vec<u8>) {
    let mut points = Vec::with_capacity(n);
    let mut types = Vec::with_capacity(n);
    // Hexagonal patch of n/2 cells (spacing 1.0), row by row from the lower left.
    let per_row = ((n / 2) as f64).sqrt().ceil() as usize;
    for k in 0..n / 2 {
        let (i, j) = ((k % per_row) as f64, (k / per_row) as f64);
        let x = -half_width + 0.5 + i + 0.5 * (j % 2.0);
        let y = -half_width + 0.5 + j * 3f64.sqrt() / 2.0;
        points.push([x, y]);
        types.push(if rng.next_f64() < 0.6 { 0 } else { 1 });
    }
    while points.len() < n {
        let p = [half_width * (2.0 * rng.next_f64() - 1.0), half_width * (2.0 * rng.next_f64() - 1.0)];
        points.push(p);
        types.push(if rng.next_f64() < 0.6 { 0 } else { 1 });
    }
    (points, types)
}

fn main() {
    let params = PhaseParams::default();
    println!("| N | frames | µs per frame | ns per cell |");
    println!("|---|---|---|---|");
    let mut rng = Lcg(1);
    for &n in &[200usize, 1_000, 2_000, 5_000, 10_000] {
        let half_width = if n <= 2_000 { 20.0 } else { 20.0 * (n as f64 / 2_000.0).sqrt() };
        let (points, types) = frame(n, half_width, &mut rng);
        let repeats = (200_000 / n).max(5);
        let start = Instant::now();
        for _ in 0..repeats {
            let m = measure(black_box(&points), black_box(&types), half_width, &params).expect("valid frame");
            black_box(classify(&m, &params, None));
        }
        let per_frame = start.elapsed().as_secs_f64() / repeats as f64;
        println!("| {n} | {repeats} | {:.1} | {:.0} |", per_frame * 1e6, per_frame * 1e9 / n as f64);
    }
}
