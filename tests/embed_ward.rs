//! Downstream check: Ward clustering (kodama, checked against scipy in cluster_vs_scipy) of each
//! method's 20-d embedding of structured synthetic data (12 clusters in a 4-d latent space mapped
//! nonlinearly to 600 features) must recover the clusters about as well as Ward on the raw
//! features does. The raw features are the reference: a reduction that keeps the clusters loses
//! little of their ARI, one that mixes them loses much.

use crate::embed_common::*;
use celltopo::embed::{Method, embed};

/// How much ARI a reduction may lose against Ward on the raw features. The clusters overlap a
/// little by construction, so the raw ARI is below 1 and a reduction may also land a little
/// above it; with 12 clusters of 30, moving one point costs about 0.006 ARI, so 0.03 is about
/// 5 of the 360 points assigned differently.
const MARGIN: f64 = 0.03;

fn ward_ari(method: &Method) -> f64 {
    let (x, labels) = synthetic(360, 12, 600, 11);
    let e = embed(&x, method, 20, 0).unwrap();
    let ari = adjusted_rand_index(&ward_labels(&e.data, e.dims, 12), &labels);
    println!("Ward ARI, {method:?}: {ari:.4}");
    ari
}

fn keeps_the_clusters(method: Method) {
    let (raw, reduced) = (ward_ari(&Method::None {}), ward_ari(&method));
    assert!(reduced > raw - MARGIN, "{method:?}: ARI {reduced:.3} against the raw features' {raw:.3}");
}

/// The reference must itself show the clusters (chance gives ARI 0), or the comparisons below
/// would say nothing.
#[test]
fn raw_features() {
    assert!(ward_ari(&Method::None {}) > 0.5);
}

#[test]
fn pca() {
    keeps_the_clusters(Method::Pca(Default::default()));
}

#[test]
fn umap() {
    keeps_the_clusters(Method::Umap(Default::default()));
}

#[test]
fn phate() {
    keeps_the_clusters(Method::Phate(Default::default()));
}

#[test]
fn autoencoder() {
    keeps_the_clusters(Method::Autoencoder(Default::default()));
}
