//! The autoencoder: a linear one must reach PCA's optimal reconstruction error (Eckart–Young,
//! with sklearn's explained variances from the fixture), training is deterministic, early stopping
//! keeps the best held-out epoch.

use crate::embed_common::*;
use celltopo::embed::{AeParams, EmbedError, Matrix, Method, embed};

#[test]
fn linear_autoencoder_reaches_the_pca_optimum() {
    let f = fixture();
    let ev = floats(&f.json["pca"]["explained_variance"]);
    let ratio = floats(&f.json["pca"]["explained_variance_ratio"]);
    let (n, p, d) = (f.x.rows as f64, f.x.cols as f64, 3usize);
    let total = ev[0] / ratio[0];
    // Best rank-3 reconstruction leaves the other components' variance; per entry, population
    // normalised: (total - top 3) (n - 1) / (n p).
    let optimum = (total - ev[..d].iter().sum::<f64>()) * (n - 1.0) / (n * p);
    let params = AeParams { hidden: vec![], epochs: 400, batch_size: 32, learning_rate: 3e-3, ..AeParams::default() };
    let e = embed(&f.x, &Method::Autoencoder(params), d, 1).unwrap();
    let curve = floats(&e.info["train_loss"]);
    let last = *curve.last().unwrap();
    println!("linear AE final MSE {last:.6}, PCA optimum {optimum:.6}, first epoch {:.6}", curve[0]);
    // Minibatch noise keeps SGD slightly above the optimum; it can never go clearly below it.
    assert!(last > optimum * 0.98, "MSE {last} below the optimum {optimum}");
    assert!(last < optimum * 1.05, "MSE {last} not near the optimum {optimum}");
}

#[test]
fn deterministic_across_thread_counts_and_seeded() {
    let f = fixture();
    let method = Method::Autoencoder(AeParams { hidden: vec![32], epochs: 5, ..AeParams::default() });
    let run =
        |threads: usize, seed: u64| rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| embed(&f.x, &method, 4, seed).unwrap());
    let one = run(1, 9);
    assert_eq!(one, run(2, 9));
    assert_ne!(one.data, run(1, 10).data);
}

#[test]
fn early_stopping_keeps_the_best_held_out_epoch() {
    let f = fixture();
    let (epochs, patience) = (300, 5);
    let params = AeParams { hidden: vec![64], epochs, validation_fraction: 0.2, patience, learning_rate: 1e-2, ..AeParams::default() };
    // Snapshots do not change training, so the codes after every epoch show which weights the
    // result holds.
    let every_epoch: Vec<usize> = (1..=epochs).collect();
    let (e, snapshots) = celltopo::embed::autoencoder_with_snapshots(&f.x, 2, &params, 0, &every_epoch).unwrap();
    let val = floats(&e.info["validation_loss"]);
    let kept = e.info["kept_epoch"].as_u64().unwrap() as usize;
    let run = e.info["epochs_run"].as_u64().unwrap() as usize;
    assert_eq!(val.len(), run);
    let best = val.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(val[kept], best);
    // At learning rate 1e-2 the held-out loss stops improving long before 300 epochs.
    assert!(run < epochs, "early stopping never fired ({run} epochs run)");
    assert_eq!(run, kept + patience + 1, "stops `patience` epochs after the best");
    assert_eq!(snapshots.len(), run);
    assert_eq!(e.data, snapshots[kept].1, "the result holds the best epoch's weights");
    assert_ne!(e.data, snapshots[run - 1].1, "not the last epoch's");
}

#[test]
fn rejects_bad_parameters() {
    let x = Matrix::new(4, 2, vec![0.0; 8]).unwrap();
    let bad = Method::Autoencoder(AeParams { batch_size: 0, ..AeParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "batch_size", .. })));
    let bad = Method::Autoencoder(AeParams { validation_fraction: 0.9, ..AeParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "validation_fraction", .. })));
    let bad = Method::Autoencoder(AeParams { hidden: vec![8, 0], ..AeParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "hidden", .. })));
}

#[test]
fn snapshots_equal_shorter_runs() {
    // No epoch-dependent schedule: the codes after 3 of 6 epochs are those of a 3-epoch run.
    let f = fixture();
    let long = AeParams { hidden: vec![16], epochs: 6, ..AeParams::default() };
    let (full, snaps) = celltopo::embed::autoencoder_with_snapshots(&f.x, 3, &long, 4, &[3, 6, 9]).unwrap();
    assert_eq!(snaps.iter().map(|s| s.0).collect::<Vec<_>>(), vec![3, 6], "epoch 9 is never reached");
    let short = embed(&f.x, &Method::Autoencoder(AeParams { epochs: 3, ..long.clone() }), 3, 4).unwrap();
    assert_eq!(snaps[0].1, short.data);
    assert_eq!(snaps[1].1, full.data);
    assert_ne!(snaps[0].1, full.data);
}
