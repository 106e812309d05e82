//! Ward linkage (n = 1,536 × 60 and × 600) and RBF-SVM 5-fold CV (n = 1,536) timings, and the
//! `svm` stage's widest shape (n = 256 × 40,000, three penalties on the same five folds), each
//! penalty and fold fitted on its own (the stage before 2026-12-18) against one call of
//! `cross_validate_svm_penalties`, which computes the pairwise products once.
//!
//! Run via `benches/peers/cluster_vs_scipy.py` to get scipy/sklearn timings on the same data
//! in the same run (it sets CELLTOPO_BENCH_DATA); on its own (`cargo bench --bench
//! cluster_score`) it generates comparable data itself and skips the peer checks.

use std::time::Instant;

use celltopo::cluster::{cut_maxclust, ward_linkage};
use celltopo::score::{Gamma, SvmModel, SvmParams, cross_validate_svm_on_folds, cross_validate_svm_penalties, stratified_folds};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Deserialize;

const N: usize = 1536;
const CLASSES: u32 = 12;
const REPEATS: usize = 3;

#[derive(Deserialize)]
struct PeerDataset {
    name: String,
    dim: usize,
    labels: Vec<u32>,
    folds: Vec<Vec<usize>>,
    sklearn_predictions: Vec<Vec<u32>>,
    sklearn_accuracy: f64,
}

#[derive(Deserialize)]
struct Manifest {
    datasets: Vec<PeerDataset>,
}

fn read_f64(path: &std::path::Path) -> Vec<f64> {
    let bytes = std::fs::read(path).expect("bench data readable");
    bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes"))).collect()
}

fn best_of<T>(mut work: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..REPEATS {
        let start = Instant::now();
        let value = work();
        best = best.min(start.elapsed().as_secs_f64());
        result = Some(value);
    }
    (best, result.expect("at least one repeat"))
}

/// `n` points in 12 blobs with uniform noise, used only when no peer data is given.
fn generated(n: usize, dim: usize) -> (Vec<Vec<f64>>, Vec<u32>) {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let centres: Vec<Vec<f64>> = (0..CLASSES).map(|_| (0..dim).map(|_| rng.random_range(-1.0..1.0)).collect()).collect();
    let labels: Vec<u32> = (0..n as u32).map(|i| i / (n as u32).div_ceil(CLASSES)).collect();
    let points = labels.iter().map(|&l| centres[l as usize].iter().map(|c| c + rng.random_range(-3.0..3.0)).collect()).collect();
    (points, labels)
}

fn main() {
    let threads = rayon::current_num_threads();
    let params = SvmParams { c: 1.0, gamma: Gamma::Scale, tol: 1e-3 };
    let peer_dir = std::env::var_os("CELLTOPO_BENCH_DATA").map(std::path::PathBuf::from);
    println!("celltopo timings (rayon threads: {threads}, best of {REPEATS})");
    println!("{:<45} {:>10}  check", "what", "seconds");
    for dim in [60usize, 600] {
        let (points, labels, peer) = match &peer_dir {
            Some(dir) => {
                let manifest: Manifest = serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).expect("manifest")).expect("parses");
                let dataset = manifest.datasets.into_iter().find(|d| d.dim == dim).expect("dataset of this dimension");
                let flat = read_f64(&dir.join(format!("{}.f64", dataset.name)));
                let points: Vec<Vec<f64>> = flat.chunks_exact(dim).map(<[f64]>::to_vec).collect();
                (points, dataset.labels.clone(), Some((dataset, dir.clone())))
            }
            None => {
                let (points, labels) = generated(N, dim);
                (points, labels, None)
            }
        };

        let (seconds, linkage) = best_of(|| ward_linkage(&points).expect("valid points"));
        let check = match &peer {
            Some((dataset, dir)) => {
                let scipy = read_f64(&dir.join(format!("{}.linkage.f64", dataset.name)));
                let same = linkage.merges.iter().flatten().zip(&scipy).all(|(a, b)| a == b);
                if same { "== scipy (bit-identical)" } else { "DIFFERS from scipy" }
            }
            None => "",
        };
        println!("{:<45} {:>10.4}  {check}", format!("ward_linkage n={N} d={dim}"), seconds);
        let (seconds, _) = best_of(|| cut_maxclust(&linkage, CLASSES as usize).expect("valid"));
        println!("{:<45} {:>10.4}", format!("cut_maxclust k={CLASSES} n={N}"), seconds);

        let folds = match &peer {
            Some((dataset, _)) => dataset.folds.clone(),
            None => stratified_folds(&labels, 5, 0).expect("valid"),
        };
        let (seconds, result) = best_of(|| cross_validate_svm_on_folds(&points, &labels, &params, &folds, &[]).expect("valid"));
        let check = match &peer {
            Some((dataset, _)) => {
                let disagreements: usize = result
                    .folds
                    .iter()
                    .zip(&dataset.sklearn_predictions)
                    .map(|(fold, theirs)| fold.predicted.iter().zip(theirs).filter(|(a, b)| a != b).count())
                    .sum();
                format!("accuracy {:.4} (sklearn {:.4}), {disagreements} predictions differ", result.mean_strict_accuracy, dataset.sklearn_accuracy)
            }
            None => format!("accuracy {:.4}", result.mean_strict_accuracy),
        };
        println!("{:<45} {:>10.4}  {check}", format!("SVM 5-fold C=1 n={N} d={dim}"), seconds);
    }

    // The box study's widest svm task: 256 labelled simulations, images of both types (2 ×
    // 20,000 features), C ∈ {0.5, 1, 2}, 5 folds.
    let (points, labels) = generated(256, 40_000);
    let folds = stratified_folds(&labels, 5, 0).expect("valid");
    let penalties: Vec<SvmParams> = [0.5, 1.0, 2.0].iter().map(|&c| SvmParams { c, ..params }).collect();
    let (separate, predicted) = best_of(|| {
        penalties
            .iter()
            .map(|p| {
                folds
                    .par_iter()
                    .map(|test| {
                        let train: Vec<usize> = (0..points.len()).filter(|i| !test.contains(i)).collect();
                        let train_x: Vec<Vec<f64>> = train.iter().map(|&i| points[i].clone()).collect();
                        let train_y: Vec<u32> = train.iter().map(|&i| labels[i]).collect();
                        let test_x: Vec<Vec<f64>> = test.iter().map(|&i| points[i].clone()).collect();
                        SvmModel::fit(&train_x, &train_y, p).expect("fit").predict_many(&test_x).expect("predict")
                    })
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    });
    let (shared, results) = best_of(|| cross_validate_svm_penalties(&points, &labels, &penalties, &folds, &[]).expect("valid"));
    let same = results.iter().zip(&predicted).all(|(r, p)| r.folds.iter().map(|f| &f.predicted).eq(p.iter()));
    println!("{:<45} {:>10.4}", "SVM 5-fold × 3 C n=256 d=40000, per fit", separate);
    println!(
        "{:<45} {:>10.4}  {:.1}× faster, {}",
        "SVM 5-fold × 3 C n=256 d=40000, shared",
        shared,
        separate / shared,
        if same { "same predictions" } else { "PREDICTIONS DIFFER" }
    );
    println!();
}
