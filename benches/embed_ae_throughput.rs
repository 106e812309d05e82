//! The autoencoder's throughput against the machine's floors, measured in the same run:
//!
//! 1. the core's f32 FMA peak (AVX-512 and AVX2, one thread, 12 independent accumulators);
//! 2. its streaming bandwidth (one thread, a read-modify-write sweep the size of Adam's state);
//! 3. the five matrix products of one training step that grow with the width, each alone;
//! 4. training epochs of `embed::autoencoder` (default architecture) on rows × cols, reported as
//!    s/epoch and as achieved GFLOP/s of its products (fwd, weight gradient, input gradient).
//!
//! Usage:
//!
//! ```text
//! cargo bench --bench embed_ae_throughput                      # 1,536 × 60,000, 3 epochs
//! AE_BENCH_COLS=20000 AE_BENCH_EPOCHS=5 cargo bench --bench embed_ae_throughput
//! RAYON_NUM_THREADS=1 cargo bench --bench embed_ae_throughput  # one core
//! ```
//!
//! The input is written to `$TMPDIR/celltopo_ae_bench_<cols>.f32` (row-major f32) so that
//! benches/peers/ae_torch.py can train PyTorch's equivalent on identical data right after; both
//! print the per-epoch training loss so the curves can be compared.

use celltopo::embed::{AeParams, Matrix, autoencoder};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use rand::{RngExt, SeedableRng};
use std::time::Instant;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name).ok().map(|v| v.parse().unwrap_or_else(|_| panic!("{name}: an integer"))).unwrap_or(default)
}

/// FMA throughput of one thread in GFLOP/s (2 flops per lane per FMA), or None without the ISA.
fn fma_peak_gflops(avx512: bool) -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        const ITERS: usize = 50_000_000;
        const CHAINS: usize = 12;
        // 12 independent chains hide the FMA latency (4 cycles) on two ports and, with the two
        // constants, stay in registers.
        #[target_feature(enable = "avx512f")]
        unsafe fn run512() -> f32 {
            let mut acc = [_mm512_set1_ps(0.0); CHAINS];
            let (a, b) = (_mm512_set1_ps(0.999_999), _mm512_set1_ps(1e-7));
            for _ in 0..ITERS {
                for v in &mut acc {
                    *v = _mm512_fmadd_ps(*v, a, b);
                }
            }
            acc.iter().map(|&v| _mm512_reduce_add_ps(v)).sum()
        }
        #[target_feature(enable = "avx2,fma")]
        unsafe fn run256() -> f32 {
            let mut acc = [_mm256_set1_ps(0.0); CHAINS];
            let (a, b) = (_mm256_set1_ps(0.999_999), _mm256_set1_ps(1e-7));
            for _ in 0..ITERS {
                for v in &mut acc {
                    *v = _mm256_fmadd_ps(*v, a, b);
                }
            }
            let total = acc.iter().fold(_mm256_setzero_ps(), |s, &v| _mm256_add_ps(s, v));
            let mut lanes = [0.0f32; 8];
            // SAFETY: `lanes` holds the 8 floats the store writes.
            unsafe { _mm256_storeu_ps(lanes.as_mut_ptr(), total) };
            lanes.iter().sum()
        }
        let (lanes, available) =
            if avx512 { (16, is_x86_feature_detected!("avx512f")) } else { (8, is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) };
        if !available {
            return None;
        }
        let start = Instant::now();
        // SAFETY: the instruction set was detected just above.
        let sink = unsafe { if avx512 { run512() } else { run256() } };
        let secs = start.elapsed().as_secs_f64();
        std::hint::black_box(sink);
        Some((ITERS * CHAINS * lanes * 2) as f64 / secs / 1e9)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = avx512;
        None
    }
}

/// One thread's bandwidth in GB/s over a sweep that reads four f32 arrays and writes three, as
/// Adam does for its weights, two moments and the gradient.
fn adam_stream_gbps(len: usize) -> f64 {
    let (mut w, mut m, mut v) = (vec![0.5f32; len], vec![0.0f32; len], vec![0.0f32; len]);
    let g = vec![1e-3f32; len];
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        for (((w, m), v), &g) in w.iter_mut().zip(&mut m).zip(&mut v).zip(&g) {
            *m = 0.9 * *m + 0.1 * g;
            *v = 0.999 * *v + 0.001 * g * g;
            *w -= 1e-3 * *m / (v.sqrt() + 1e-8);
        }
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box((&w, &m, &v));
    }
    (len * 7 * 4) as f64 / best / 1e9
}

/// Clustered rows: 12 centres in a 6-d latent space, mapped linearly to `cols` features, plus noise.
fn clustered_rows(rows: usize, cols: usize) -> Matrix {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let latent = 6;
    let centres: Vec<f32> = (0..12 * latent).map(|_| rng.random_range(-2.0..2.0)).collect();
    let loadings: Vec<f32> = (0..latent * cols).map(|_| rng.random_range(-0.5..0.5)).collect();
    let mut data = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        let z: Vec<f32> = (0..latent).map(|d| centres[(i % 12) * latent + d] + rng.random_range(-0.3..0.3)).collect();
        for f in 0..cols {
            let s: f32 = (0..latent).map(|d| z[d] * loadings[d * cols + f]).sum();
            data.push(s.max(0.0) + rng.random_range(0.0..0.05));
        }
    }
    Matrix::new(rows, cols, data).expect("shape")
}

/// Seconds of the best of three runs of `dst = lhs · rhs` (m × k times k × n), and its GFLOP/s.
fn time_product(m: usize, k: usize, n: usize, lhs_transposed: bool) -> (f64, f64) {
    let lhs = if lhs_transposed { Mat::<f32>::from_fn(k, m, |i, j| ((i + j) % 7) as f32) } else { Mat::<f32>::from_fn(m, k, |i, j| ((i + j) % 7) as f32) };
    let rhs = Mat::<f32>::from_fn(k, n, |i, j| ((i * j) % 5) as f32);
    let mut dst = Mat::<f32>::zeros(m, n);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        let l = if lhs_transposed { lhs.transpose() } else { lhs.as_ref() };
        matmul(dst.as_mut(), Accum::Replace, l, rhs.as_ref(), 1.0, Par::rayon(0));
        best = best.min(start.elapsed().as_secs_f64());
    }
    std::hint::black_box(&dst);
    (best, 2.0 * (m * k * n) as f64 / best / 1e9)
}

fn main() {
    let rows = env_usize("AE_BENCH_ROWS", 1536);
    let cols = env_usize("AE_BENCH_COLS", 60_000);
    let epochs = env_usize("AE_BENCH_EPOCHS", 3);
    let params = AeParams { epochs, ..AeParams::default() };
    let (hidden, dims, batch) = (params.hidden[0], 20, params.batch_size);
    let threads = rayon::current_num_threads();
    println!("threads: {threads}; {rows} × {cols} → {hidden} → {dims}, batch {batch}, {epochs} epochs");

    let peak512 = fma_peak_gflops(true);
    let peak256 = fma_peak_gflops(false);
    let fmt = |p: Option<f64>| p.map_or("n/a".to_string(), |g| format!("{g:.1}"));
    println!("f32 FMA peak, one thread: AVX-512 {} GFLOP/s, AVX2 {} GFLOP/s", fmt(peak512), fmt(peak256));
    let peak = peak512.or(peak256).unwrap_or(f64::NAN);
    let stream = adam_stream_gbps(hidden * cols);
    println!("Adam-like sweep over {} parameters, one thread: {stream:.1} GB/s", hidden * cols);

    // The products of one step whose cost grows with cols: the first and last layers'.
    println!("| product of one step (m × k · k × n) | ms | GFLOP/s | % of {threads}-thread peak |");
    println!("|---|---|---|---|");
    let step_products = [
        ("layer 1 forward: batch × cols · cols × hidden", batch, cols, hidden, false),
        ("layer 1 weight gradient: hidden × batch · batch × cols", hidden, batch, cols, true),
        ("layer 4 forward: batch × hidden · hidden × cols", batch, hidden, cols, false),
        ("layer 4 weight gradient: cols × batch · batch × hidden", cols, batch, hidden, true),
        ("layer 4 input gradient: batch × cols · cols × hidden", batch, cols, hidden, false),
    ];
    let mut step_product_secs = 0.0;
    for (name, m, k, n, t) in step_products {
        let (secs, gflops) = time_product(m, k, n, t);
        step_product_secs += secs;
        println!("| {name} ({m} × {k} · {k} × {n}) | {:.2} | {gflops:.1} | {:.0} % |", secs * 1e3, 100.0 * gflops / (peak * threads as f64));
    }

    let x = clustered_rows(rows, cols);
    let path = std::env::temp_dir().join(format!("celltopo_ae_bench_{cols}.f32"));
    std::fs::write(&path, x.data.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>()).expect("write bench input");

    // Products per row and epoch: every layer's forward and weight gradient, and every layer's
    // input gradient but the first's.
    let widths = [cols, hidden, dims, hidden, cols];
    let flops_per_row: f64 = (0..4).map(|l| 2.0 * (widths[l] * widths[l + 1]) as f64 * if l == 0 { 2.0 } else { 3.0 }).sum();
    let start = Instant::now();
    let embedding = autoencoder(&x, dims, &params, 0).expect("autoencoder");
    let secs = start.elapsed().as_secs_f64();
    let per_epoch = secs / epochs as f64;
    let gflops = flops_per_row * rows as f64 / per_epoch / 1e9;
    let steps = rows.div_ceil(batch) as f64;
    let adam_floor = steps * (2 * hidden * cols * 7 * 4) as f64 / (stream * threads as f64 * 1e9);
    println!(
        "autoencoder: {per_epoch:.3} s/epoch, products {gflops:.1} GFLOP/s ({:.0} % of the {threads}-thread FMA peak); per epoch the step products alone take {:.3} s, an Adam sweep at the measured bandwidth {adam_floor:.3} s",
        100.0 * gflops / (peak * threads as f64),
        step_product_secs * steps,
    );
    let losses: Vec<String> = embedding.info["train_loss"].as_array().expect("curve").iter().map(|v| format!("{:.6}", v.as_f64().expect("loss"))).collect();
    println!("train loss per epoch: {}", losses.join(" "));
    println!("input written to {}", path.display());
}
