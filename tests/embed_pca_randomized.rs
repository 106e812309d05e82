//! The randomised PCA solver against sklearn's exact PCA (`svd_solver="full"`) on a matrix with a
//! decaying spectrum (tests/fixtures/embed/randomized.json), and the `auto` policy against the
//! solver sklearn picks.

use crate::embed_common::{floats, randomized_fixture};
use celltopo::embed::{EmbedError, Matrix, Method, PcaFit, PcaParams, PcaSolver, embed, pca};

fn randomized() -> PcaParams {
    PcaParams { solver: PcaSolver::Randomized, ..PcaParams::default() }
}

fn transpose(x: &Matrix) -> Matrix {
    Matrix::new(x.cols, x.rows, (0..x.cols * x.rows).map(|i| x.data[(i % x.rows) * x.cols + i / x.rows]).collect()).unwrap()
}

fn assert_rel(ours: &[f64], theirs: &[f64], tol: f64, what: &str) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    for (k, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!((a - b).abs() <= tol * b.abs(), "{what}[{k}]: ours {a}, sklearn {b}, relative {:e}", (a - b).abs() / b.abs());
    }
}

/// Cosines of the principal angles between the spans of two sets of `k` orthonormal vectors of
/// length `len` (column `c` of each is `v[i * k + c]`): the singular values of `Aᵀ B`.
fn principal_cosines(a: &[f64], b: &[f64], len: usize, k: usize) -> Vec<f64> {
    let m = faer::Mat::<f64>::from_fn(k, k, |r, c| (0..len).map(|i| a[i * k + r] * b[i * k + c]).sum());
    m.singular_values().unwrap()
}

#[test]
fn explained_variance_matches_sklearn_exact_on_wide_data() {
    let (json, x) = randomized_fixture();
    let k = json["n_components"].as_u64().unwrap() as usize;
    let fit = pca(&x, k, &randomized(), 0).unwrap();
    assert_eq!((fit.solver, fit.n_iter), (PcaSolver::Randomized, Some(4)), "k = 20 ≥ 0.1 · 100: sklearn's auto n_iter is 4");
    let reference = &json["wide_full"];
    // The power iterations find the subspace to ~1e-7 (f32 products) and the final f64
    // Rayleigh–Ritz step turns that into O(1e-14) errors in the values: 1e-6 is loose.
    assert_rel(&fit.explained_variance, &floats(&reference["explained_variance"]), 1e-6, "explained_variance");
    assert_rel(&fit.explained_variance_ratio, &floats(&reference["explained_variance_ratio"]), 1e-6, "explained_variance_ratio");
    assert_rel(&fit.singular_values, &floats(&reference["singular_values"]), 1e-6, "singular_values");

    // Subspace: our left singular vectors (scores / s) against sklearn's.
    let ours: Vec<f64> = fit.scores.iter().enumerate().map(|(i, v)| v / fit.singular_values[i % k]).collect();
    let cosines = principal_cosines(&ours, &floats(&reference["left_vectors"]), x.rows, k);
    let worst = cosines.iter().cloned().fold(1.0, f64::min);
    assert!(worst > 1.0 - 1e-9, "largest principal angle: cos = {worst}");
}

#[test]
fn components_match_sklearn_exact_with_signs_on_tall_data() {
    let (json, x) = randomized_fixture();
    let tall = transpose(&x);
    let k = json["n_components"].as_u64().unwrap() as usize;
    let fit = pca(&tall, k, &randomized(), 0).unwrap();
    let reference = &json["tall_full"];
    assert_rel(&fit.explained_variance, &floats(&reference["explained_variance"]), 1e-6, "explained_variance");
    assert_rel(&fit.explained_variance_ratio, &floats(&reference["explained_variance_ratio"]), 1e-6, "explained_variance_ratio");
    // The spectrum decays by 0.8 per component, so every component is determined up to sign,
    // and the sign convention (largest |entry| positive) is sklearn's.
    let theirs = floats(&reference["components"]);
    for (i, (a, b)) in fit.components.iter().zip(&theirs).enumerate() {
        assert!((a - b).abs() < 1e-6, "component {}, feature {}: ours {a}, sklearn {b}", i / tall.cols, i % tall.cols);
    }
    let cosines = principal_cosines(&transposed(&fit.components, k, tall.cols), &transposed(&theirs, k, tall.cols), tall.cols, k);
    assert!(cosines.iter().all(|&c| c > 1.0 - 1e-9), "principal cosines {cosines:?}");
}

/// k × len row-major → len × k row-major.
fn transposed(v: &[f64], k: usize, len: usize) -> Vec<f64> {
    (0..len * k).map(|i| v[(i % k) * len + i / k]).collect()
}

#[test]
fn agrees_with_the_exact_solver_and_centres_the_data() {
    let (_, x) = randomized_fixture();
    let exact = pca(&x, 9, &PcaParams { solver: PcaSolver::Full, ..PcaParams::default() }, 0).unwrap();
    let approx = pca(&x, 9, &randomized(), 0).unwrap();
    assert_eq!(approx.n_iter, Some(7), "k = 9 < 0.1 · 100: sklearn's auto n_iter is 7");
    assert_rel(&approx.explained_variance, &exact.explained_variance, 1e-9, "explained_variance");
    for (i, (a, b)) in approx.scores.iter().zip(&exact.scores).enumerate() {
        assert!((a - b).abs() < 1e-6 * exact.singular_values[0], "score {i}: randomised {a}, exact {b}");
    }
}

fn fit_with_threads(x: &Matrix, threads: usize, seed: u64) -> PcaFit {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| pca(x, 20, &randomized(), seed).unwrap())
}

#[test]
fn deterministic_across_thread_counts_and_seeded() {
    let (_, x) = randomized_fixture();
    // Wider too, so the long products run over thousands of columns.
    let wide = Matrix::new(x.rows / 2, x.cols * 2, x.data.clone()).unwrap();
    for data in [&x, &wide] {
        let one = fit_with_threads(data, 1, 5);
        assert_eq!(one, fit_with_threads(data, 2, 5), "1 against 2 threads");
        let other_seed = fit_with_threads(data, 1, 6);
        assert_ne!(one.scores, other_seed.scores, "the seed changes the test matrix");
    }
}

#[test]
fn auto_chooses_what_sklearn_chooses() {
    let (json, _) = randomized_fixture();
    let cases = json["auto_policy"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for case in cases {
        let (rows, cols, k) =
            (case["rows"].as_u64().unwrap() as usize, case["cols"].as_u64().unwrap() as usize, case["n_components"].as_u64().unwrap() as usize);
        // sklearn's covariance_eigh is an exact solver, as ours is on tall data.
        let expected = match case["sklearn_solver"].as_str().unwrap() {
            "randomized" => PcaSolver::Randomized,
            "full" | "covariance_eigh" => PcaSolver::Full,
            other => panic!("unexpected sklearn solver {other}"),
        };
        assert_eq!(PcaSolver::Auto.resolve(rows, cols, k), expected, "{rows} × {cols}, {k} components");
    }
    assert_eq!(PcaSolver::Full.resolve(1536, 60_000, 20), PcaSolver::Full);
    assert_eq!(PcaSolver::Randomized.resolve(10, 10, 2), PcaSolver::Randomized);
}

#[test]
fn auto_runs_the_chosen_solver_and_reports_it() {
    let (_, x) = randomized_fixture();
    let e = embed(&x, &Method::Pca(PcaParams::default()), 20, 0).unwrap();
    assert_eq!(e.info["solver"], "randomized");
    assert_eq!(e.info["n_iter"], 4);
    let small = Matrix::new(x.rows, 50, (0..x.rows).flat_map(|i| x.row(i)[..50].to_vec()).collect()).unwrap();
    let e = embed(&small, &Method::Pca(PcaParams::default()), 5, 0).unwrap();
    assert_eq!(e.info["solver"], "full");
}

#[test]
fn rank_deficient_input_and_bad_parameters() {
    // Points (0,0), (2,0), (4,0): rank 1. One axis (1, 0) with variance 4 (= (1 + 0 + 1)·4 / 2).
    let x = Matrix::new(3, 2, vec![0.0, 0.0, 2.0, 0.0, 4.0, 0.0]).unwrap();
    let fit = pca(&x, 2, &randomized(), 0).unwrap();
    assert!((fit.explained_variance[0] - 4.0).abs() < 1e-12 && fit.explained_variance[1].abs() < 1e-12);
    assert!((fit.components[0] - 1.0).abs() < 1e-12 && fit.components[1].abs() < 1e-12);
    assert!((fit.scores[0] + 2.0).abs() < 1e-12 && (fit.scores[4] - 2.0).abs() < 1e-12);
    let bad = PcaParams { n_oversamples: 0, ..randomized() };
    assert!(matches!(pca(&x, 1, &bad, 0), Err(EmbedError::InvalidParam { field: "n_oversamples", .. })));
    let m: Method = serde_json::from_str(r#"{"method": "pca", "solver": "randomized", "n_iter": 2}"#).unwrap();
    assert_eq!(m, Method::Pca(PcaParams { n_iter: Some(2), ..randomized() }));
    assert!(serde_json::from_str::<Method>(r#"{"method": "pca", "solver": "arpack"}"#).is_err());
}
