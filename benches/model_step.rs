//! Benchmark of the agent-based model: steps/s, ns per particle-step and per pair evaluation,
//! for N = 200 in both boxes and N = 2,000, and the projected wall time of the paper's sweeps.
//!
//! `cargo bench --bench model_step` prints the table. `MODEL_BENCH_SCALE=0.1` runs every case
//! for a tenth of its steps (quick look); `MODEL_BENCH_PARTS=n200,n2000,grid,prolif` (any
//! subset, default all) picks the sections. Two other modes serve `benches/peers/model_lammps.py`:
//! `-- --state L J_BB J_OO J_BO SEED STEPS [WARMUP]` prints the state after WARMUP steps and
//! STEPS steps later as JSON, and `-- --time L J_BB J_OO J_BO SEED STEPS [WARMUP]` prints the
//! timing of STEPS steps after an untimed warm-up as JSON (`MODEL_KERNEL=scalar|avx2`
//! picks the pair kernel, default the fastest this CPU has), with the core's clock measured
//! right after (`clock_ghz`, a dependent-addition chain) and the CPU time per pair in cycles.
//!
//! Times are the thread's CPU time (from /proc/thread-self/schedstat, wall time where that is
//! missing), so a shared machine inflates them less than wall time would.

use celltopo::model::kernel::KernelKind;
use celltopo::model::{Engine, ModelParams, Proliferation};
use std::time::Instant;

/// Seconds of CPU time used by this thread so far.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

struct Measurement {
    label: String,
    n_start: usize,
    n_end: usize,
    half_width: f64,
    steps: u64,
    wall_s: f64,
    cpu_s: f64,
    particle_steps: f64,
    pair_evaluations: u64,
    rebuilds: u64,
    kernel: KernelKind,
}

impl Measurement {
    fn ns_per_particle_step(&self) -> f64 {
        self.cpu_s * 1e9 / self.particle_steps
    }
}

fn params(half_width: f64, n_cells: usize, j_bb: f64, j_oo: f64, j_bo: f64, steps: u64) -> ModelParams {
    ModelParams { n_cells, half_width, adhesion: vec![vec![j_bb, j_bo], vec![j_bo, j_oo]], steps, snapshot_every: 0, ..ModelParams::default() }
}

fn measure(label: &str, p: &ModelParams, seed: u64, kernel: Option<KernelKind>) -> Measurement {
    measure_after(label, p, seed, kernel, 0)
}

/// Times steps `warmup..p.steps` of a run (the warm-up is not timed).
fn measure_after(label: &str, p: &ModelParams, seed: u64, kernel: Option<KernelKind>, warmup: u64) -> Measurement {
    let mut engine = Engine::new(p, seed).expect("valid benchmark parameters");
    if let Some(k) = kernel {
        engine.set_kernel(k).expect("kernel available");
    }
    engine.advance(warmup).expect("warm-up run");
    let pairs_before = engine.pair_evaluations();
    let rebuilds_before = engine.rebuild_count();
    let n_start = engine.n_cells();
    let wall = Instant::now();
    let cpu = cpu_seconds();
    let mut particle_steps = 0.0;
    while engine.step_count() < p.steps {
        let chunk = 10_000.min(p.steps - engine.step_count());
        let before = engine.n_cells();
        engine.advance(chunk).expect("benchmark run");
        particle_steps += 0.5 * (before + engine.n_cells()) as f64 * chunk as f64;
    }
    let wall_s = wall.elapsed().as_secs_f64();
    // schedstat advances at scheduler ticks: for runs shorter than ~0.1 s use the wall time.
    let cpu_s = match (cpu, cpu_seconds()) {
        (Some(a), Some(b)) if wall_s > 0.1 => b - a,
        _ => wall_s,
    };
    Measurement {
        label: label.to_string(),
        n_start,
        n_end: engine.n_cells(),
        half_width: p.half_width,
        steps: p.steps - warmup,
        wall_s,
        cpu_s,
        particle_steps,
        pair_evaluations: engine.pair_evaluations() - pairs_before,
        rebuilds: engine.rebuild_count() - rebuilds_before,
        kernel: engine.kernel(),
    }
}

fn print_header() {
    println!("| case | kernel | N (start→end) | L | steps | wall s | CPU s | steps/s | ns/particle-step | ns/pair | pairs/cell | steps/rebuild |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
}

fn print_row(m: &Measurement) {
    let mean_n = m.particle_steps / m.steps as f64;
    println!(
        "| {} | {:?} | {}→{} | {:.2} | {} | {:.2} | {:.2} | {:.0} | {:.2} | {:.2} | {:.2} | {:.0} |",
        m.label,
        m.kernel,
        m.n_start,
        m.n_end,
        m.half_width,
        m.steps,
        m.wall_s,
        m.cpu_s,
        m.steps as f64 / m.cpu_s,
        m.ns_per_particle_step(),
        m.cpu_s * 1e9 / m.pair_evaluations.max(1) as f64,
        m.pair_evaluations as f64 / m.steps as f64 / mean_n,
        m.steps as f64 / m.rebuilds.max(1) as f64,
    );
}

fn scaled(steps: u64, scale: f64) -> u64 {
    ((steps as f64 * scale).round() as u64).max(1_000)
}

fn table(scale: f64, parts: &str) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let wanted = |part: &str| parts == "all" || parts.split(',').any(|p| p == part);
    println!("Machine: {cores} logical CPUs; one simulation per core. Step-count scale {scale}; parts {parts}.\n");
    print_header();
    let full = scaled(5_000_000, scale);
    let mut paper_box = Vec::new();
    if wanted("n200") {
        let adhesion_sets = [("weak 0.01/0.01/0.01", 0.01, 0.01, 0.01), ("sorting 0.25/0.25/0", 0.25, 0.25, 0.0), ("strong 0.25/0.25/0.25", 0.25, 0.25, 0.25)];
        for &half_width in &[20.0, 10.0] {
            for &(name, bb, oo, bo) in &adhesion_sets {
                let m = measure(&format!("N=200 {name}"), &params(half_width, 200, bb, oo, bo, full), 1, None);
                print_row(&m);
                if half_width == 20.0 {
                    paper_box.push(m);
                }
            }
        }
        // The portable kernel on the densest case, for comparison.
        print_row(&measure("N=200 strong 0.25/0.25/0.25", &params(10.0, 200, 0.25, 0.25, 0.25, scaled(1_000_000, scale)), 1, Some(KernelKind::Scalar)));
    }
    if wanted("n2000") {
        // N = 2,000 at the paper's density (L = 20·√10) and at the reference code's (L = 10·√10).
        for &half_width in &[63.245_553_203_367_59, 31.622_776_601_683_793] {
            print_row(&measure("N=2000 strong 0.25/0.25/0.25", &params(half_width, 2_000, 0.25, 0.25, 0.25, scaled(500_000, scale)), 1, None));
        }
    }
    let mut sample = Vec::new();
    if wanted("grid") {
        // Six points spread over the paper's grid {0, 0.01, 0.05, …, 0.25}³ (each J takes six
        // different values), L = 20, full-length runs.
        let picks = [(0.0, 0.25, 0.13), (0.05, 0.09, 0.21), (0.13, 0.01, 0.05), (0.17, 0.21, 0.0), (0.21, 0.05, 0.17), (0.25, 0.13, 0.09)];
        for (k, &(bb, oo, bo)) in picks.iter().enumerate() {
            let m = measure(&format!("grid J_BB={bb} J_OO={oo} J_BO={bo}"), &params(20.0, 200, bb, oo, bo, full), 1 + k as u64, None);
            print_row(&m);
            sample.push(m);
        }
    }
    let mut prolif = None;
    if wanted("prolif") {
        // Proliferation (J = 0.13 all round, L = 20, cycle 80,000 steps), the full run.
        let mut proliferating = params(20.0, 200, 0.13, 0.13, 0.13, full);
        proliferating.proliferation = Some(Proliferation::default());
        let m = measure("proliferating J=0.13", &proliferating, 1, None);
        print_row(&m);
        prolif = Some(m);
    }
    println!();
    println!("Projected wall time of the paper's sweeps on this machine ({cores} cores, one simulation per core):");
    println!("| sweep | runs | CPU s per run (5,000,000 steps) | wall time |");
    println!("|---|---|---|---|");
    let constant: Vec<&Measurement> = sample.iter().chain(&paper_box).collect();
    if !constant.is_empty() {
        let per_run = constant.iter().map(|m| m.cpu_s / m.steps as f64 * 5e6).sum::<f64>() / constant.len() as f64;
        println!(
            "| constant population, L = 20 (512 × 3), mean of {} runs above | 1536 | {per_run:.1} | {:.2} h |",
            constant.len(),
            1536.0 * per_run / cores as f64 / 3600.0
        );
    }
    if let Some(m) = prolif {
        let per_run = m.cpu_s / m.steps as f64 * 5e6;
        println!("| proliferating, L = 20 (216 × 3), one run | 648 | {per_run:.1} | {:.2} h |", 648.0 * per_run / cores as f64 / 3600.0);
    }
}

/// The kernel named by `MODEL_KERNEL` (scalar, avx2), or None for the detected one.
fn kernel_from_env() -> Option<KernelKind> {
    let name = std::env::var("MODEL_KERNEL").ok()?;
    let kind = match name.as_str() {
        "scalar" => KernelKind::Scalar,
        "avx2" => KernelKind::Avx2,
        other => panic!("MODEL_KERNEL={other}: expected scalar or avx2"),
    };
    Some(kind)
}

/// Parses `L J_BB J_OO J_BO SEED STEPS [WARMUP]` into (parameters for WARMUP + STEPS steps, seed, warm-up).
fn case_args(args: &[String]) -> (ModelParams, u64, u64) {
    let v: Vec<f64> = args.iter().map(|a| a.parse().expect("numeric argument")).collect();
    assert!(v.len() == 6 || v.len() == 7, "expected L J_BB J_OO J_BO SEED STEPS [WARMUP]");
    let warmup = v.get(6).map_or(0, |&w| w as u64);
    (params(v[0], 200, v[1], v[2], v[3], warmup + v[5] as u64), v[4] as u64, warmup)
}

/// The clock this thread's core runs at, measured as a chain of 10^9 dependent integer additions
/// (one cycle each on every x86-64 core; written in asm so that the compiler cannot fold it) per
/// second of CPU time. Turns a measured time into cycles without hardware counters, which this
/// VM does not expose.
fn core_clock_hz() -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        let iterations: u64 = 100_000_000;
        let before = cpu_seconds();
        let wall = Instant::now();
        let mut additions: u64 = 0;
        // SAFETY: register arithmetic only.
        unsafe {
            std::arch::asm!(
                "2:",
                "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1", "add {a}, 1",
                "dec {n}",
                "jnz 2b",
                a = inout(reg) additions,
                n = inout(reg) iterations => _,
                options(nomem, nostack),
            );
        }
        let seconds = match (before, cpu_seconds()) {
            (Some(a), Some(b)) => b - a,
            _ => wall.elapsed().as_secs_f64(),
        };
        additions as f64 / seconds
    }
    #[cfg(not(target_arch = "x86_64"))]
    f64::NAN
}

fn json_list(values: &[f64]) -> String {
    serde_json::to_string(values).expect("finite values")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    match args.first().map(String::as_str) {
        Some("--state") => {
            let (p, seed, warmup) = case_args(&args[1..]);
            let mut engine = Engine::new(&p, seed).expect("valid parameters");
            engine.advance(warmup).expect("warm-up run");
            let start = engine.frame().expect("finite");
            let (px, py) = engine.polarity();
            let (px, py) = (px.to_vec(), py.to_vec());
            engine.advance(p.steps - warmup).expect("run");
            let end = engine.frame().expect("finite");
            println!(
                "{{\"x\": {}, \"y\": {}, \"type\": {:?}, \"px\": {}, \"py\": {}, \"steps\": {}, \"x_end\": {}, \"y_end\": {}}}",
                json_list(&start.x),
                json_list(&start.y),
                start.cell_type,
                json_list(&px),
                json_list(&py),
                p.steps - warmup,
                json_list(&end.x),
                json_list(&end.y)
            );
        }
        Some("--time") => {
            let (p, seed, warmup) = case_args(&args[1..]);
            let m = measure_after("", &p, seed, kernel_from_env(), warmup);
            let clock_hz = core_clock_hz();
            println!(
                "{{\"cpu_s\": {}, \"wall_s\": {}, \"steps\": {}, \"n\": {}, \"pairs_per_step\": {}, \"kernel\": \"{:?}\", \"clock_ghz\": {:.3}, \"cycles_per_pair\": {:.2}}}",
                m.cpu_s,
                m.wall_s,
                m.steps,
                m.n_end,
                m.pair_evaluations as f64 / m.steps as f64,
                m.kernel,
                clock_hz * 1e-9,
                m.cpu_s * clock_hz / m.pair_evaluations.max(1) as f64,
            );
        }
        _ => {
            let scale = std::env::var("MODEL_BENCH_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
            let parts = std::env::var("MODEL_BENCH_PARTS").unwrap_or_else(|_| "all".to_string());
            table(scale, &parts);
        }
    }
}
