//! Downstream check: Ward clustering (kodama) of each method's 20-d embedding of structured
//! synthetic data (12 clusters in a 4-d latent space mapped nonlinearly to 600 features) must
//! recover the clusters. One floor for all methods, below the measured scores (printed
//! with `--nocapture`); the raw features give the baseline.

use crate::embed_common::*;
use celltopo::embed::{Method, embed};

/// Measured here: raw 0.885, PCA 0.885, UMAP 0.915, PHATE 0.871, AE 0.881 with the default 50
/// epochs (0.890 with the earlier 100) (the clusters overlap a little
/// by construction, so no method reaches 1).
const FLOOR: f64 = 0.85;

fn ward_ari(method: &Method) -> f64 {
    let (x, labels) = synthetic(360, 12, 600, 11);
    let e = embed(&x, method, 20, 0).unwrap();
    let ari = adjusted_rand_index(&ward_labels(&e.data, e.dims, 12), &labels);
    println!("Ward ARI, {method:?}: {ari:.4}");
    ari
}

#[test]
fn raw_features() {
    assert!(ward_ari(&Method::None {}) > FLOOR);
}

#[test]
fn pca() {
    assert!(ward_ari(&Method::Pca(Default::default())) > FLOOR);
}

#[test]
fn umap() {
    assert!(ward_ari(&Method::Umap(Default::default())) > FLOOR);
}

#[test]
fn phate() {
    assert!(ward_ari(&Method::Phate(Default::default())) > FLOOR);
}

#[test]
fn autoencoder() {
    assert!(ward_ari(&Method::Autoencoder(Default::default())) > FLOOR);
}
