//! Wall time and peak heap of every method at the paper's sizes (1,536 rows × 600 and × 60,000
//! features, 12 synthetic clusters), reduced to 20 dimensions.
//!
//!     cargo bench --bench embed_methods            # both sizes
//!     EMBED_BENCH_COLS=600 cargo bench --bench embed_methods
//!     EMBED_BENCH_AE_EPOCHS=100 ...                # autoencoder epochs (default 100 at ≤ 1,000
//!                                                  # features, 5 above; the table gives s/epoch)
//!     EMBED_BENCH_METHODS=pca ...                  # a subset of pca,umap,phate,autoencoder
//!
//! PCA runs twice, with the exact (`full`) and the randomised solver (what `auto` picks at both
//! sizes, as sklearn's default does).
//!
//! Each input is also written to `$TMPDIR/celltopo_embed_bench_<cols>.f32` (row-major f32) so that
//! benches/peers/embed_reference.py can time sklearn, umap-learn and phate on identical data right after.

use celltopo::embed::{AeParams, Matrix, Method, PcaParams, PcaSolver, embed};
use rand::{RngExt, SeedableRng};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Tracks the live and peak heap so that each method's peak can be reported on its own.
struct PeakAlloc;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for PeakAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: PeakAlloc = PeakAlloc;

/// 12 clusters in a 4-d latent space mapped nonlinearly to `cols` features with noise.
fn synthetic(rows: usize, cols: usize) -> Matrix {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut normal = move || {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    let latent = 4;
    let centres: Vec<f64> = (0..12 * latent).map(|_| 3.0 * normal()).collect();
    let weights: Vec<f64> = (0..latent * cols).map(|_| normal() / 2.0).collect();
    let mut data = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        let z: Vec<f64> = (0..latent).map(|d| centres[(i % 12) * latent + d] + 0.5 * normal()).collect();
        for f in 0..cols {
            let s: f64 = (0..latent).map(|d| z[d] * weights[d * cols + f]).sum();
            data.push((s.tanh() + 0.2 * s + 0.1 * normal()) as f32);
        }
    }
    Matrix::new(rows, cols, data).expect("shape")
}

fn main() {
    let sizes: Vec<usize> = match std::env::var("EMBED_BENCH_COLS") {
        Ok(v) => v.split(',').map(|s| s.trim().parse().expect("EMBED_BENCH_COLS: comma-separated integers")).collect(),
        Err(_) => vec![600, 60_000],
    };
    let wanted: Vec<String> =
        std::env::var("EMBED_BENCH_METHODS").unwrap_or_else(|_| "pca,umap,phate,autoencoder".into()).split(',').map(|s| s.trim().to_string()).collect();
    let rows = 1536;
    // faer's matrix-product kernels allocate per-thread packing buffers sized from the cache
    // sizes on first use (~1 GB on a machine reporting a 480 MiB L3); warm them up so that the
    // per-method peaks below count only what the method itself allocates.
    let before = LIVE.load(Ordering::Relaxed);
    let warm = Matrix::new(64, 64, (0..64 * 64).map(|v| (v % 7) as f32).collect()).expect("shape");
    embed(&warm, &Method::Pca(Default::default()), 2, 0).expect("warm-up");
    println!("threads: {}; heap kept by faer after warm-up: {:.0} MB", rayon::current_num_threads(), (LIVE.load(Ordering::Relaxed) - before) as f64 / 1e6);
    println!("| method | rows × cols | dims | wall s | peak heap MB | note |");
    println!("|---|---|---|---|---|---|");
    for cols in sizes {
        let x = synthetic(rows, cols);
        let path = std::env::temp_dir().join(format!("celltopo_embed_bench_{cols}.f32"));
        let bytes: Vec<u8> = x.data.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(&path, bytes).expect("write bench input");
        let ae_epochs: usize = std::env::var("EMBED_BENCH_AE_EPOCHS")
            .ok()
            .map(|v| v.parse().expect("EMBED_BENCH_AE_EPOCHS: integer"))
            .unwrap_or(if cols <= 1000 { 100 } else { 5 });
        let pca_with = |solver| Method::Pca(PcaParams { solver, ..PcaParams::default() });
        let methods = [
            ("pca (full)", pca_with(PcaSolver::Full)),
            ("pca (randomized)", pca_with(PcaSolver::Randomized)),
            ("umap", Method::Umap(Default::default())),
            ("phate", Method::Phate(Default::default())),
            ("autoencoder", Method::Autoencoder(AeParams { epochs: ae_epochs, ..AeParams::default() })),
        ];
        for (name, method) in methods {
            if !wanted.iter().any(|w| name.starts_with(w.as_str())) {
                continue;
            }
            let base = LIVE.load(Ordering::Relaxed);
            PEAK.store(base, Ordering::Relaxed);
            let start = Instant::now();
            let e = embed(&x, &method, 20, 0).expect("embed");
            let wall = start.elapsed().as_secs_f64();
            let peak_mb = (PEAK.load(Ordering::Relaxed) - base) as f64 / 1e6;
            let note = match name {
                "autoencoder" => format!("{ae_epochs} epochs, {:.2} s/epoch", wall / ae_epochs as f64),
                "phate" => format!("t = {}", e.info["t"]),
                _ => String::new(),
            };
            println!("| {name} | {rows} × {cols} | {} | {wall:.2} | {peak_mb:.0} | {note} |", e.dims);
        }
    }
}
