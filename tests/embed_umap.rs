//! UMAP against umap-learn on the fixture, and downstream Ward recovery on synthetic data.

use crate::embed_common::*;
use celltopo::embed::{EmbedError, Matrix, Method, UmapParams, embed, find_ab_params};

fn to_f64(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| x as f64).collect()
}

#[test]
fn ab_params_match_umap_learn() {
    let f = fixture();
    let (a, b) = find_ab_params(1.0, 0.1).unwrap();
    let (ra, rb) = (f.json["umap"]["a"].as_f64().unwrap(), f.json["umap"]["b"].as_f64().unwrap());
    assert!((a - ra).abs() < 1e-4 * ra && (b - rb).abs() < 1e-4 * rb, "ours ({a}, {b}), umap-learn ({ra}, {rb})");
}

#[test]
fn trustworthiness_helper_matches_sklearn() {
    let f = fixture();
    let x = to_f64(&f.x.data);
    let theirs = floats(&f.json["umap"]["embedding_seed0"]);
    let t = trustworthiness(&x, f.x.cols, &theirs, 2, 15);
    let reference = floats(&f.json["umap"]["trustworthiness_k15"])[0];
    assert!((t - reference).abs() < 1e-9, "helper {t}, sklearn {reference}");
}

#[test]
fn trustworthiness_within_001_of_umap_learn() {
    let f = fixture();
    let x = to_f64(&f.x.data);
    let reference = floats(&f.json["umap"]["trustworthiness_k15"]);
    let mean_ref = reference.iter().sum::<f64>() / reference.len() as f64;
    let e = embed(&f.x, &Method::Umap(UmapParams::default()), 2, 0).unwrap();
    let t = trustworthiness(&x, f.x.cols, &to_f64(&e.data), 2, 15);
    println!("trustworthiness: ours {t}, umap-learn {reference:?}");
    assert!((t - mean_ref).abs() <= 0.01, "ours {t}, umap-learn mean {mean_ref} ({reference:?})");
}

#[test]
fn deterministic_for_a_seed_and_across_thread_counts() {
    let f = fixture();
    let method = Method::Umap(UmapParams { n_epochs: Some(50), ..UmapParams::default() });
    let run =
        |threads: usize, seed: u64| rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| embed(&f.x, &method, 2, seed).unwrap());
    let one = run(1, 3);
    assert_eq!(one, run(2, 3));
    assert_eq!(one, run(1, 3));
    assert_ne!(one.data, run(1, 4).data);
}

#[test]
fn rejects_bad_parameters() {
    let x = Matrix::new(10, 2, (0..20).map(|v| v as f32).collect()).unwrap();
    let bad = Method::Umap(UmapParams { n_neighbors: 1, ..UmapParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "n_neighbors", .. })));
    let bad = Method::Umap(UmapParams { n_neighbors: 5, min_dist: 2.0, ..UmapParams::default() });
    assert!(matches!(embed(&x, &bad, 2, 0), Err(EmbedError::InvalidParam { field: "min_dist", .. })));
    let ok = Method::Umap(UmapParams { n_neighbors: 5, ..UmapParams::default() });
    assert!(matches!(embed(&x, &ok, 9, 0), Err(EmbedError::InvalidParam { field: "dims", .. })));
}
