//! `holos_runner FILE.csv REPEAT [collapse]`: times holos-tda's exact Rips persistence
//! (maxdim 1, threshold 20, Z/2, one thread) on a CSV point cloud and prints one JSON line
//! like celltopo's bench binary (median wall and CPU ms, VmHWM, bar counts).

use std::time::Instant;

use holos_tda::{DistanceMatrix, RipsParams, rips_persistence};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = &args[1];
    let repeat: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(3);
    let collapse = args.get(3).is_some_and(|a| a == "collapse");
    let text = std::fs::read_to_string(path).expect("readable CSV");
    let points: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|f| f.trim().parse().expect("number")).collect())
        .collect();
    let mut params = RipsParams::new(1);
    params.threshold = Some(20.0);
    params.threads = 1;
    params.collapse_edges = collapse;
    let run = || {
        let distances = DistanceMatrix::from_points(&points).expect("valid points");
        rips_persistence(&distances, &params).expect("persistence")
    };
    let mut diagram = run();
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..repeat {
        let (start, start_cpu) = (Instant::now(), cpu_ms());
        diagram = run();
        wall.push(start.elapsed().as_secs_f64() * 1e3);
        cpu.push(cpu_ms() - start_cpu);
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let hwm = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok()))
        .unwrap_or(0);
    println!(
        "{{\"n\":{},\"median_ms\":{:.3},\"median_cpu_ms\":{:.3},\"peak_rss_kb\":{hwm},\"h0\":{},\"h1\":{}}}",
        points.len(),
        wall[wall.len() / 2],
        cpu[cpu.len() / 2],
        diagram.in_dim(0).count(),
        diagram.in_dim(1).count()
    );
}

fn cpu_ms() -> f64 {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec we pass.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut now) };
    now.tv_sec as f64 * 1e3 + now.tv_nsec as f64 * 1e-6
}
