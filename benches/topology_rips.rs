//! Timing and peak memory of `rips_persistence` (threshold 20, max_dim 1, Euclidean).
//!
//! `cargo bench --bench topology_rips` runs built-in clouds (clustered and uniform, N = 200,
//! 1000, 2000, 3000) and prints a table. `benches/peers/topology_vs_peers.py` instead calls the built
//! binary once per cloud file, `topology_rips --points FILE.csv --repeat R`, which prints one
//! JSON line, so that peak RSS is measured per cloud in a fresh process. `--torus L` computes the
//! same file's diagrams on the periodic box [-L, L)² instead (the metric of the `steady` stage,
//! which runs one such filtration per stored frame).
//! Peak RSS is the process high-water mark (VmHWM from /proc/self/status). Besides wall time,
//! the process CPU time per run is reported: on a shared machine it is the steadier number.

use std::time::Instant;

use celltopo::topology::{Metric, RipsOptions, rips_persistence};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value_after = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let repeat: usize = value_after("--repeat").and_then(|r| r.parse().ok()).unwrap_or(3);
    if let Some(path) = value_after("--points") {
        let points = read_csv(&path);
        let metric = match value_after("--torus") {
            Some(half_width) => Metric::Torus { half_width: half_width.parse().expect("--torus takes the box half-width") },
            None => Metric::Euclidean,
        };
        let timing = time_cloud(&points, repeat, metric);
        println!(
            "{{\"n\":{},\"median_ms\":{:.3},\"median_cpu_ms\":{:.3},\"peak_rss_kb\":{},\"h0\":{},\"h1\":{}}}",
            points.len(),
            timing.wall_ms,
            timing.cpu_ms,
            peak_rss_kb(),
            timing.h0_bars,
            timing.h1_bars
        );
        return;
    }
    println!("| cloud | N | median wall ms | median CPU ms | H0 bars | H1 bars | peak RSS so far (MB) |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for shape in ["clustered", "uniform"] {
        for n in [200usize, 1000, 2000, 3000] {
            let points = synthetic_cloud(shape, n, 0x5eed_0000 + n as u64);
            let t = time_cloud(&points, repeat, Metric::Euclidean);
            println!("| {shape} | {n} | {:.1} | {:.1} | {} | {} | {:.1} |", t.wall_ms, t.cpu_ms, t.h0_bars, t.h1_bars, peak_rss_kb() as f64 / 1024.0);
        }
    }
}

struct Timing {
    wall_ms: f64,
    cpu_ms: f64,
    h0_bars: usize,
    h1_bars: usize,
}

fn time_cloud(points: &[[f64; 2]], repeat: usize, metric: Metric) -> Timing {
    let options = RipsOptions { metric, ..RipsOptions::default() };
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    let mut counts = (0, 0);
    for _ in 0..repeat.max(1) {
        let (start, start_cpu) = (Instant::now(), process_cpu_ms());
        let pairs = rips_persistence(points, &options).expect("benchmark clouds are valid");
        wall.push(start.elapsed().as_secs_f64() * 1e3);
        cpu.push(process_cpu_ms() - start_cpu);
        counts = (pairs.iter().filter(|p| p.dim == 0).count(), pairs.iter().filter(|p| p.dim == 1).count());
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    Timing { wall_ms: wall[wall.len() / 2], cpu_ms: cpu[cpu.len() / 2], h0_bars: counts.0, h1_bars: counts.1 }
}

/// CPU time of this process (what Python's time.process_time() measures on the peer side).
fn process_cpu_ms() -> f64 {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec we pass.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut now) };
    now.tv_sec as f64 * 1e3 + now.tv_nsec as f64 * 1e-6
}

fn read_csv(path: &str) -> Vec<[f64; 2]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    text.lines()
        .filter(|line| !line.trim().is_empty() && !line.starts_with('x'))
        .map(|line| {
            let mut fields = line.split(',').map(|f| f.trim().parse::<f64>().expect("numeric CSV field"));
            [fields.next().expect("x column"), fields.next().expect("y column")]
        })
        .collect()
}

fn peak_rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| status.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse().ok()))
        .unwrap_or(0)
}

/// Clouds shaped like the simulations: a 40 × 40 box up to N = 1000, the same density beyond;
/// "clustered" fills the hexagonal sites (spacing 1, jitter 0.1) nearest to N/100 random
/// centres, "uniform" scatters N points over the box.
fn synthetic_cloud(shape: &str, n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = SplitMix64(seed);
    let side = 40.0 * (n.max(1000) as f64 / 1000.0).sqrt();
    if shape == "uniform" {
        return (0..n).map(|_| [side * rng.unit(), side * rng.unit()]).collect();
    }
    let centres: Vec<[f64; 2]> = (0..(n / 100).max(2)).map(|_| [side * rng.unit(), side * rng.unit()]).collect();
    let row_height = 3f64.sqrt() / 2.0;
    let mut sites = Vec::new();
    for row in 0..(side / row_height) as usize {
        for col in 0..side as usize {
            let x = col as f64 + if row % 2 == 1 { 0.5 } else { 0.0 };
            let y = row as f64 * row_height;
            let nearest = centres.iter().map(|c| (c[0] - x).hypot(c[1] - y)).fold(f64::INFINITY, f64::min);
            sites.push((nearest, [x + 0.1 * (rng.unit() - 0.5), y + 0.1 * (rng.unit() - 0.5)]));
        }
    }
    sites.sort_by(|a, b| a.0.total_cmp(&b.0));
    sites.into_iter().take(n).map(|(_, p)| p).collect()
}

/// A tiny deterministic generator so the benchmark needs no extra crate.
struct SplitMix64(u64);

impl SplitMix64 {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}
