//! The autoencoder-defaults study (benches/peers/embed_ae_study.md): a one-factor-at-a-time sweep around
//! the defaults on synthetic blocks shaped like the paper's persistence images, scored by the
//! downstream Ward clustering.
//!
//!     RAYON_NUM_THREADS=1 cargo bench --bench embed_ae_study              # H0 and H1 blocks
//!     EMBED_AE_STUDY_BLOCKS=h0 EMBED_AE_STUDY_CONFIGS=base,hidden64 ...  # a subset
//!     EMBED_AE_STUDY_SEEDS=0,1,2                # seeds per configuration (default 0)
//!     EMBED_AE_STUDY_EPOCHS=25                  # epochs of the non-epoch factors (default: 100;
//!                                               # 2× that as early stopping's maximum)
//!
//! Blocks: 1,536 rows (the paper's runs) × 200 features (an H0 image: 200 persistence bins) or
//! × 20,000 (an H1 image, 200 × 100 pixels). Each row is an image of a few smooth Gaussian bumps
//! whose positions, widths and heights are non-linear functions of a 3-d latent point drawn around
//! one of 12 cluster centres, plus small bumps at random places (the sampling noise of a diagram):
//! non-negative and smooth, like a persistence image. Every configuration reduces a block to 20
//! dims; Ward (kodama) cuts the codes into 12 clusters, scored by the Hungarian-matched accuracy
//! and the ARI against the true clusters. PCA-20 (exact) is printed as a baseline.

#[path = "../tests/embed_common/mod.rs"]
mod embed_common;

use celltopo::embed::{AeParams, Matrix, Method, autoencoder_with_snapshots, embed};
use embed_common::{adjusted_rand_index, ward_labels};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

const ROWS: usize = 1536;
const CLUSTERS: usize = 12;
const LATENT: usize = 3;
const DIMS: usize = 20;
// Cluster geometry in the latent space, set so that PCA-20 + Ward is good but not perfect.
const CENTRE_SD: f64 = 2.0;
const WITHIN_SD: f64 = 0.3;
const MAP_SCALE: f64 = 0.6;

struct Normal(ChaCha8Rng);
impl Normal {
    fn sample(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.0.random::<f64>();
        let u2: f64 = self.0.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
    fn uniform(&mut self) -> f64 {
        self.0.random::<f64>()
    }
}

fn sigmoid(v: f64) -> f64 {
    1.0 / (1.0 + (-v).exp())
}

/// A persistence-image-like block: `width × height` pixels per row (height 1 for H0).
fn image_block(width: usize, height: usize, seed: u64) -> (Matrix, Vec<usize>) {
    let mut rng = Normal(ChaCha8Rng::seed_from_u64(seed));
    let bumps = 3;
    let centres: Vec<f64> = (0..CLUSTERS * LATENT).map(|_| CENTRE_SD * rng.sample()).collect();
    // Per bump: latent → (x position, y position, log height, width) through random linear maps.
    let maps: Vec<f64> = (0..bumps * 4 * (LATENT + 1)).map(|_| MAP_SCALE * rng.sample()).collect();
    let labels: Vec<usize> = (0..ROWS).map(|i| i % CLUSTERS).collect();
    let mut data = vec![0.0f32; ROWS * width * height];
    let mut gx = vec![0.0f64; width];
    let mut gy = vec![0.0f64; height];
    for (i, &c) in labels.iter().enumerate() {
        let z: Vec<f64> = (0..LATENT).map(|d| centres[c * LATENT + d] + WITHIN_SD * rng.sample()).collect();
        let mut shapes: Vec<[f64; 4]> = (0..bumps)
            .map(|b| {
                let f = |k: usize| {
                    let m = &maps[(b * 4 + k) * (LATENT + 1)..(b * 4 + k + 1) * (LATENT + 1)];
                    m[LATENT] + (0..LATENT).map(|d| m[d] * z[d]).sum::<f64>()
                };
                let x = sigmoid(f(0)) * width as f64;
                let y = sigmoid(f(1)) * height as f64;
                let amp = (0.5 * f(2)).exp();
                let sd = 0.03 * width as f64 * (1.0 + sigmoid(f(3)));
                [x, y, amp, sd]
            })
            .collect();
        // Sampling noise: five small bumps at random places.
        for _ in 0..5 {
            let sd = 0.02 * width as f64;
            shapes.push([rng.uniform() * width as f64, rng.uniform() * height as f64, 0.15 * rng.uniform(), sd]);
        }
        let row = &mut data[i * width * height..(i + 1) * width * height];
        for [x, y, amp, sd] in shapes {
            let g = |p: f64, centre: f64| (-0.5 * ((p - centre) / sd).powi(2)).exp();
            gx.iter_mut().enumerate().for_each(|(a, v)| *v = amp * g(a as f64 + 0.5, x));
            if height == 1 {
                gy[0] = 1.0;
            } else {
                gy.iter_mut().enumerate().for_each(|(a, v)| *v = g(a as f64 + 0.5, y));
            }
            for (a, &vx) in gx.iter().enumerate() {
                for (b, &vy) in gy.iter().enumerate() {
                    row[a * height + b] += (vx * vy) as f32;
                }
            }
        }
    }
    (Matrix::new(ROWS, width * height, data).expect("shape"), labels)
}

/// Share of rows whose Ward cluster maps to their true cluster under the best one-to-one matching
/// of cluster ids (Hungarian algorithm, written here for a 12 × 12 table: no crate needed).
fn matched_accuracy(found: &[usize], truth: &[usize]) -> f64 {
    let k = CLUSTERS;
    let mut counts = vec![vec![0i64; k]; k];
    for (&f, &t) in found.iter().zip(truth) {
        counts[f][t] += 1;
    }
    // Minimum-cost assignment on cost = -count (potentials form, rows 1..=k, column 0 a sentinel).
    let (mut u, mut v, mut way) = (vec![0i64; k + 1], vec![0i64; k + 1], vec![0usize; k + 1]);
    let mut owner = vec![0usize; k + 1];
    for r in 1..=k {
        owner[0] = r;
        let mut col = 0;
        let mut min_to = vec![i64::MAX; k + 1];
        let mut used = vec![false; k + 1];
        loop {
            used[col] = true;
            let (row, mut delta, mut next) = (owner[col], i64::MAX, 0);
            for j in 1..=k {
                if !used[j] {
                    let reduced = -counts[row - 1][j - 1] - u[row] - v[j];
                    if reduced < min_to[j] {
                        min_to[j] = reduced;
                        way[j] = col;
                    }
                    if min_to[j] < delta {
                        delta = min_to[j];
                        next = j;
                    }
                }
            }
            for j in 0..=k {
                if used[j] {
                    u[owner[j]] += delta;
                    v[j] -= delta;
                } else {
                    min_to[j] -= delta;
                }
            }
            col = next;
            if owner[col] == 0 {
                break;
            }
        }
        while col != 0 {
            let prev = way[col];
            owner[col] = owner[prev];
            col = prev;
        }
    }
    let matched: i64 = (1..=k).map(|j| counts[owner[j] - 1][j - 1]).sum();
    matched as f64 / found.len() as f64
}

fn score(codes: &[f32], labels: &[usize]) -> (f64, f64) {
    let found = ward_labels(codes, DIMS, CLUSTERS);
    (matched_accuracy(&found, labels), adjusted_rand_index(&found, labels))
}

/// The sweep's centre is the defaults before this study (hidden [256], 100 epochs, batch 64, lr
/// 1e-3, no early stopping), written out so that the table stays reproducible; `defaults` runs the
/// current `AeParams::default()`.
fn configs() -> Vec<(&'static str, AeParams)> {
    let base = AeParams { hidden: vec![256], epochs: 100, batch_size: 64, learning_rate: 1e-3, validation_fraction: 0.0, patience: 10 };
    vec![
        ("base", AeParams { epochs: 200, ..base.clone() }),
        ("hidden64", AeParams { hidden: vec![64], ..base.clone() }),
        ("hidden512", AeParams { hidden: vec![512], ..base.clone() }),
        ("lr3e-4", AeParams { learning_rate: 3e-4, ..base.clone() }),
        ("lr3e-3", AeParams { learning_rate: 3e-3, ..base.clone() }),
        ("batch32", AeParams { batch_size: 32, ..base.clone() }),
        ("batch128", AeParams { batch_size: 128, ..base.clone() }),
        ("val0.1", AeParams { epochs: 200, validation_fraction: 0.1, patience: 10, ..base.clone() }),
        // Confirmation runs (only when named): the candidate defaults with more seeds.
        ("epochs50", AeParams { epochs: 50, ..base.clone() }),
        ("defaults", AeParams::default()),
    ]
}

fn main() {
    let env_list = |name: &str, default: &str| -> Vec<String> {
        std::env::var(name).unwrap_or_else(|_| default.to_string()).split(',').map(|s| s.trim().to_string()).collect()
    };
    let blocks = env_list("EMBED_AE_STUDY_BLOCKS", "h0,h1");
    // "all" is the sweep; the confirmation runs (`epochs50`, `defaults`) only run when named.
    let wanted = env_list("EMBED_AE_STUDY_CONFIGS", "all");
    let epochs_override: Option<usize> = std::env::var("EMBED_AE_STUDY_EPOCHS").ok().map(|v| v.parse().expect("integer"));
    let seeds: Vec<u64> = env_list("EMBED_AE_STUDY_SEEDS", "0").iter().map(|s| s.parse().expect("integer seed")).collect();
    println!("threads: {}", rayon::current_num_threads());
    println!("| block | config | hidden | epochs | batch | lr | val | seed | epochs run (kept) | Ward acc | ARI | final train MSE | wall s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for block in &blocks {
        let (x, labels) = match block.as_str() {
            "h0" => image_block(200, 1, 21),
            "h1" => image_block(200, 100, 22),
            other => panic!("EMBED_AE_STUDY_BLOCKS: unknown block {other} (h0, h1)"),
        };
        let start = Instant::now();
        let pca = embed(&x, &Method::Pca(Default::default()), DIMS, 0).expect("pca");
        let (acc, ari) = score(&pca.data, &labels);
        println!(
            "| {block} {}×{} | PCA-20 (exact) | – | – | – | – | – | – | – | {acc:.4} | {ari:.4} | – | {:.2} |",
            x.rows,
            x.cols,
            start.elapsed().as_secs_f64()
        );
        for (name, mut params) in configs() {
            let confirmation = matches!(name, "defaults" | "epochs50");
            if !((!confirmation && wanted.iter().any(|w| w == "all")) || wanted.iter().any(|w| w == name)) {
                continue;
            }
            // A shorter budget for the factors other than the epochs (the base run keeps its 200
            // epochs and checkpoints); early stopping gets twice that as its maximum.
            if let Some(e) = epochs_override {
                match name {
                    "base" | "defaults" | "epochs50" => {}
                    "val0.1" => params.epochs = 2 * e,
                    _ => params.epochs = e,
                }
            }
            let checkpoints: Vec<usize> = if name == "base" { [25, 50, 100, 200].iter().map(|&e| e * params.epochs / 200).collect() } else { vec![] };
            for &seed in &seeds {
                let start = Instant::now();
                let (e, snaps) = autoencoder_with_snapshots(&x, DIMS, &params, seed, &checkpoints).expect("autoencoder");
                let wall = start.elapsed().as_secs_f64();
                let curve: Vec<f64> = e.info["train_loss"].as_array().expect("curve").iter().map(|v| v.as_f64().expect("loss")).collect();
                let run = curve.len();
                let val = if params.validation_fraction > 0.0 { format!("{} / {}", params.validation_fraction, params.patience) } else { "none".into() };
                let row = |epochs: usize, kept: String, codes: &[f32], loss: f64, secs: f64| {
                    let (acc, ari) = score(codes, &labels);
                    println!(
                        "| {block} | {name} | {:?} | {epochs} | {} | {:e} | {val} | {seed} | {kept} | {acc:.4} | {ari:.4} | {loss:.3e} | {secs:.1} |",
                        params.hidden, params.batch_size, params.learning_rate
                    );
                };
                if snaps.is_empty() {
                    row(params.epochs, format!("{run} ({})", e.info["kept_epoch"].as_u64().expect("kept") + 1), &e.data, curve[run - 1], wall);
                } else {
                    // Time at a checkpoint: the run's time pro rata (each epoch costs the same).
                    for (epoch, codes) in &snaps {
                        row(*epoch, format!("{epoch}"), codes, curve[epoch - 1], wall * *epoch as f64 / run as f64);
                    }
                }
            }
        }
    }
}
