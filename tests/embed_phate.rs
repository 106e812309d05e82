//! PHATE against the `phate` package on the fixture, and downstream Ward recovery.

use crate::embed_common::*;
use celltopo::embed::{EmbedError, Matrix, Method, PhateParams, embed};

#[test]
fn distance_correlation_helper_matches_numpy() {
    let f = fixture();
    let theirs = floats(&f.json["phate"]["embedding"]);
    let pca2 = celltopo::embed::pca(&f.x, 2, &Default::default(), 0).unwrap();
    let d = distance_correlation(&theirs, 2, &pca2.scores, 2);
    let reference = f.json["phate"]["dcor_phate_vs_pca2"].as_f64().unwrap();
    assert!((d - reference).abs() < 1e-9, "helper {d}, numpy {reference}");
}

#[test]
fn chooses_phates_t_and_correlates_with_its_embedding() {
    let f = fixture();
    let e = embed(&f.x, &Method::Phate(PhateParams::default()), 2, 0).unwrap();
    let t = e.info["t"].as_u64().unwrap();
    assert_eq!(t, f.json["phate"]["optimal_t"].as_u64().unwrap(), "automatic t");
    let ours: Vec<f64> = e.data.iter().map(|&v| v as f64).collect();
    let d = distance_correlation(&ours, 2, &floats(&f.json["phate"]["embedding"]), 2);
    println!("PHATE distance correlation with phate: {d}, t = {t}");
    assert!(d >= 0.9, "distance correlation {d}");
}

#[test]
fn deterministic_across_thread_counts() {
    let f = fixture();
    let method = Method::Phate(PhateParams { mds_max_iter: 20, ..PhateParams::default() });
    let run = |threads: usize| rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| embed(&f.x, &method, 3, 0).unwrap());
    assert_eq!(run(1), run(2));
}

#[test]
fn rejects_bad_parameters() {
    let x = Matrix::new(10, 2, (0..20).map(|v| v as f32).collect()).unwrap();
    let bad = Method::Phate(PhateParams { knn: 10, ..PhateParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "knn", .. })));
    let bad = Method::Phate(PhateParams { decay: 0.0, ..PhateParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "decay", .. })));
    let bad = Method::Phate(PhateParams { t: Some(0), ..PhateParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "t", .. })));
}
