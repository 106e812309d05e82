//! PCA against sklearn's `PCA(svd_solver="full")` on the fixture (see tests/fixtures/embed).

use crate::embed_common::{fixture, floats};
use celltopo::embed::{EmbedError, Matrix, Method, PcaParams, embed, embed_blocks, pca};

fn assert_rel(ours: &[f64], theirs: &[f64], tol: f64, what: &str) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    for (k, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!((a - b).abs() <= tol * b.abs(), "{what}[{k}]: ours {a}, sklearn {b}");
    }
}

/// Components whose eigenvalue is separated from its neighbours by more than 5 % are determined
/// (up to sign) by the data; within near-degenerate noise eigenvalues they are not.
fn well_separated(variance: &[f64]) -> Vec<usize> {
    (0..variance.len())
        .filter(|&k| {
            let gap_prev = if k == 0 { f64::INFINITY } else { variance[k - 1] - variance[k] };
            let gap_next = if k + 1 == variance.len() { f64::INFINITY } else { variance[k] - variance[k + 1] };
            gap_prev.min(gap_next) > 0.05 * variance[k]
        })
        .collect()
}

fn check_against(x: &Matrix, reference: &serde_json::Value) {
    let dims = reference["n_components"].as_u64().unwrap() as usize;
    let fit = pca(x, dims, &PcaParams::default(), 0).unwrap();
    let ev = floats(&reference["explained_variance"]);
    assert_rel(&fit.explained_variance, &ev, 1e-6, "explained_variance");
    assert_rel(&fit.explained_variance_ratio, &floats(&reference["explained_variance_ratio"]), 1e-6, "explained_variance_ratio");
    // sklearn ≥ 1.5 uses the same sign rule (largest |entry| of each component positive), so the
    // separated components must match with their sign.
    let theirs = floats(&reference["components"]);
    let checked = well_separated(&ev);
    assert!(checked.len() >= 3, "fixture should have at least 3 well-separated components");
    for k in checked {
        for j in 0..x.cols {
            let (a, b) = (fit.components[k * x.cols + j], theirs[k * x.cols + j]);
            assert!((a - b).abs() < 1e-6, "component {k}, feature {j}: ours {a}, sklearn {b}");
        }
    }
}

#[test]
fn matches_sklearn_on_tall_data() {
    let f = fixture();
    check_against(&f.x, &f.json["pca"]);
    let sv = floats(&f.json["pca"]["singular_values"]);
    let fit = pca(&f.x, 20, &PcaParams::default(), 0).unwrap();
    assert_rel(&fit.singular_values, &sv, 1e-6, "singular_values");
    let first = floats(&f.json["pca"]["scores_first_row"]);
    for (k, &theirs) in first.iter().enumerate().take(3) {
        assert!((fit.scores[k] - theirs).abs() < 1e-5 * theirs.abs().max(1.0), "score[0][{k}]");
    }
}

#[test]
fn matches_sklearn_on_wide_data_via_gram_route() {
    let f = fixture();
    let rows = f.json["pca_wide"]["rows"].as_u64().unwrap() as usize;
    let wide = Matrix::new(rows, f.x.cols, f.x.data[..rows * f.x.cols].to_vec()).unwrap();
    check_against(&wide, &f.json["pca_wide"]);
}

#[test]
fn hand_computed_two_points() {
    // Points (0,0) and (2,0): mean (1,0), one axis along x with variance 2 (n - 1 = 1),
    // scores -1 and +1 for the largest-|entry|-positive axis (1, 0).
    let x = Matrix::new(2, 2, vec![0.0, 0.0, 2.0, 0.0]).unwrap();
    let fit = pca(&x, 1, &PcaParams::default(), 0).unwrap();
    assert!((fit.explained_variance[0] - 2.0).abs() < 1e-12);
    assert!((fit.explained_variance_ratio[0] - 1.0).abs() < 1e-12);
    assert!((fit.components[0] - 1.0).abs() < 1e-12 && fit.components[1].abs() < 1e-12);
    assert!((fit.scores[0] + 1.0).abs() < 1e-12 && (fit.scores[1] - 1.0).abs() < 1e-12);
}

#[test]
fn whitening_gives_unit_variance_scores() {
    let f = fixture();
    let fit = pca(&f.x, 5, &PcaParams { whiten: true, ..PcaParams::default() }, 0).unwrap();
    for k in 0..5 {
        let col: Vec<f64> = (0..f.x.rows).map(|i| fit.scores[i * 5 + k]).collect();
        let var = col.iter().map(|v| v * v).sum::<f64>() / (f.x.rows - 1) as f64;
        assert!((var - 1.0).abs() < 1e-9, "component {k}: variance {var}");
    }
}

#[test]
fn rejects_too_many_dims_and_bad_input() {
    let x = Matrix::new(3, 2, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    assert!(matches!(pca(&x, 3, &PcaParams::default(), 0), Err(EmbedError::InvalidParam { field: "dims", .. })));
    let bad = Matrix { rows: 2, cols: 2, data: vec![0.0, f32::NAN, 1.0, 2.0] };
    assert!(matches!(pca(&bad, 1, &PcaParams::default(), 0), Err(EmbedError::NonFinite { row: 0, col: 1 })));
    assert!(matches!(Matrix::new(2, 2, vec![0.0; 3]), Err(EmbedError::ShapeMismatch { .. })));
}

#[test]
fn blocks_are_reduced_alone_and_concatenated_in_order() {
    let f = fixture();
    let (n, c) = (f.x.rows, f.x.cols);
    let left = Matrix::new(n, 20, (0..n).flat_map(|i| f.x.row(i)[..20].to_vec()).collect()).unwrap();
    let right = Matrix::new(n, c - 20, (0..n).flat_map(|i| f.x.row(i)[20..].to_vec()).collect()).unwrap();
    let method = Method::Pca(PcaParams::default());
    let joint = embed_blocks(&[left.clone(), right.clone()], &method, 3, 0).unwrap();
    let a = embed(&left, &method, 3, 0).unwrap();
    let b = embed(&right, &method, 3, 1).unwrap();
    assert_eq!(joint.dims, 6);
    for i in 0..n {
        assert_eq!(&joint.data[i * 6..i * 6 + 3], &a.data[i * 3..i * 3 + 3]);
        assert_eq!(&joint.data[i * 6 + 3..i * 6 + 6], &b.data[i * 3..i * 3 + 3]);
    }
    assert_eq!(joint.info.as_array().map(|v| v.len()), Some(2));
    let short = Matrix::new(2, 20, vec![0.0; 40]).unwrap();
    assert!(matches!(embed_blocks(&[left, short], &method, 3, 0), Err(EmbedError::BlockRows { block: 1, .. })));
}
