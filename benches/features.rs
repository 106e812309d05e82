//! Timing table for the three feature families at the paper's parameters.
//!
//! `cargo bench --bench features` times synthetic inputs made here; `benches/peers/features_vs_persim.py`
//! passes a JSON file of inputs (`cargo bench --bench features -- INPUT.json`) so that persim,
//! scipy and numpy are timed on exactly the same diagrams and cells in the same run. Besides the
//! Markdown table, each row is printed as `RESULT <name> <CPU microseconds>` for that script.
//! Times are medians of the calling thread's CPU time (see `thread_cpu_time`), wall time beside.

use std::hint::black_box;
use std::time::{Duration, Instant};

use celltopo::features::curves::{CurveParams, curve};
use celltopo::features::images::{ImageParams, h0_image, h1_image};
use celltopo::features::orderparams::{OrderParams, Subset, angular_blocks, radial_blocks};
use serde_json::Value;

struct Cells {
    x: Vec<f64>,
    y: Vec<f64>,
    cell_type: Vec<u8>,
}

struct Inputs {
    h1: Vec<(f64, f64)>,
    h0: Vec<(f64, f64)>,
    cells: Vec<(String, Cells)>,
}

/// xorshift64* uniforms in [0, 1): reproducible inputs without an RNG dependency.
fn uniforms(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn synthetic() -> Inputs {
    let mut u = uniforms(42);
    // 821 H1 bars (the size quoted in the issue): births over [0, 16], persistence mostly small.
    let h1 = (0..821)
        .map(|_| {
            let birth = 16.0 * u();
            (birth, birth + 3.0 * u() * u())
        })
        .collect();
    let h0 = (0..199).map(|_| (0.0, 4.0 * u())).collect();
    let cells = [200usize, 3000]
        .iter()
        .map(|&n| {
            let half_width = 10.0 * (n as f64 / 200.0).sqrt(); // the paper's density at every N
            let mut c = Cells { x: vec![], y: vec![], cell_type: vec![] };
            for _ in 0..n {
                c.x.push((2.0 * u() - 1.0) * half_width);
                c.y.push((2.0 * u() - 1.0) * half_width);
                c.cell_type.push(u8::from(u() < 0.4));
            }
            (format!("N{n}"), c)
        })
        .collect();
    Inputs { h1, h0, cells }
}

fn from_json(path: &str) -> Inputs {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let v: Value = serde_json::from_str(&text).expect("bench input is JSON");
    let pairs = |key: &str| -> Vec<(f64, f64)> { v[key].as_array().expect("pairs").iter().map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())).collect() };
    let floats = |c: &Value, key: &str| -> Vec<f64> { c[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    let cells = v["cells"]
        .as_array()
        .expect("cells")
        .iter()
        .map(|c| {
            let cell_type = c["cell_type"].as_array().unwrap().iter().map(|t| t.as_u64().unwrap() as u8).collect();
            (c["name"].as_str().unwrap().to_string(), Cells { x: floats(c, "x"), y: floats(c, "y"), cell_type })
        })
        .collect();
    Inputs { h1: pairs("h1"), h0: pairs("h0"), cells }
}

/// CPU time consumed so far by the calling thread. The machine these benchmarks run on is shared
/// (2 cores, several sessions), so wall time mostly measures the neighbours; thread CPU time
/// does not count the time this thread spends waiting for a core.
fn thread_cpu_time() -> Duration {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec it is given a valid pointer to.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "CLOCK_THREAD_CPUTIME_ID unavailable");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Median (wall, thread CPU) time of one call, over repeats filling ~0.3 s (at least 5).
fn time<T>(mut f: impl FnMut() -> T) -> (Duration, Duration) {
    black_box(f()); // warm-up
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    let start = Instant::now();
    while wall.len() < 5 || (start.elapsed() < Duration::from_millis(300) && wall.len() < 10_000) {
        let (t, c) = (Instant::now(), thread_cpu_time());
        black_box(f());
        cpu.push(thread_cpu_time() - c);
        wall.push(t.elapsed());
    }
    wall.sort();
    cpu.sort();
    (wall[wall.len() / 2], cpu[cpu.len() / 2])
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument is the input file.
    let path = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let inputs = path.as_deref().map_or_else(synthetic, from_json);
    let image = ImageParams::default();
    let curve_params = CurveParams::default();
    let op = OrderParams::default();
    let subsets = [Subset::All, Subset::Type(0), Subset::Type(1)];

    // (key for benches/peers/features_vs_persim.py, description, median (wall, CPU) time)
    let mut rows: Vec<(String, String, (Duration, Duration))> = vec![
        ("h1_image".into(), format!("H1 image, {} bars, 200x100", inputs.h1.len()), time(|| h1_image(&inputs.h1, &image).unwrap())),
        ("h0_image".into(), format!("H0 image, {} bars, 200", inputs.h0.len()), time(|| h0_image(&inputs.h0, &image).unwrap())),
        ("curve_h1".into(), format!("Gaussian curve, {} bars, 200 t", inputs.h1.len()), time(|| curve(&inputs.h1, &curve_params).unwrap())),
        ("curve_h0".into(), format!("Gaussian curve, {} bars, 200 t", inputs.h0.len()), time(|| curve(&inputs.h0, &curve_params).unwrap())),
    ];
    for (name, c) in &inputs.cells {
        rows.push((
            format!("radial_{name}"),
            format!("RDF all+B+O (3 x 200), {name}"),
            time(|| radial_blocks(&c.x, &c.y, &c.cell_type, &subsets, &op).unwrap()),
        ));
        rows.push((
            format!("angular_{name}"),
            format!("ADF all+B+O (3 x 100), {name}"),
            time(|| angular_blocks(&c.x, &c.y, &c.cell_type, &subsets, &op).unwrap()),
        ));
    }

    println!("| computation | celltopo, thread CPU (median) | wall (median) |");
    println!("|---|---|---|");
    for (_, label, (wall, cpu)) in &rows {
        println!("| {label} | {:.1} µs | {:.1} µs |", cpu.as_secs_f64() * 1e6, wall.as_secs_f64() * 1e6);
    }
    for (key, _, (_, cpu)) in &rows {
        println!("RESULT {key} {:.3}", cpu.as_secs_f64() * 1e6);
    }
}
