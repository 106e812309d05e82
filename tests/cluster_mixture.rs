//! Gaussian mixtures against scikit-learn's GaussianMixture (tests/fixtures/mixture, made by
//! make_fixtures.py), plus hand-computed cases and input errors.

use celltopo::cluster::{ClusterError, Component, MixtureParams, components_from_labels, ellipse_2d, fit_mixture};
use serde::Deserialize;

#[derive(Deserialize)]
struct Params {
    max_iter: usize,
    tol: f64,
    reg_covar: f64,
}

#[derive(Deserialize)]
struct Components {
    weights: Vec<f64>,
    means: Vec<Vec<f64>>,
    covariances: Vec<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct Fitted {
    weights: Vec<f64>,
    means: Vec<Vec<f64>>,
    covariances: Vec<Vec<Vec<f64>>>,
    labels: Vec<usize>,
    n_iter: usize,
    converged: bool,
    lower_bound: f64,
}

#[derive(Deserialize)]
struct Fixture {
    params: Params,
    points: Vec<Vec<f64>>,
    labels: Vec<usize>,
    init: Components,
    fitted: Fitted,
}

fn load(name: &str) -> Fixture {
    let path = format!("{}/tests/fixtures/mixture/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture readable")).expect("fixture parses")
}

const FIXTURES: [&str; 3] = ["phases_2d", "small_group_3d", "cut_short_2d"];

fn assert_close(ours: f64, theirs: f64, what: &str) {
    assert!((ours - theirs).abs() <= 1e-9 * theirs.abs().max(1.0), "{what}: ours {ours}, scikit-learn {theirs}");
}

fn assert_components(ours: &[Component], weights: &[f64], means: &[Vec<f64>], covariances: &[Vec<Vec<f64>>], what: &str) {
    assert_eq!(ours.len(), weights.len(), "{what}: component count");
    for (c, component) in ours.iter().enumerate() {
        assert_close(component.weight, weights[c], &format!("{what} weight {c}"));
        for (i, &m) in means[c].iter().enumerate() {
            assert_close(component.mean[i], m, &format!("{what} mean {c}[{i}]"));
        }
        let flat: Vec<f64> = covariances[c].iter().flatten().copied().collect();
        for (i, &v) in flat.iter().enumerate() {
            assert_close(component.covariance[i], v, &format!("{what} covariance {c}[{i}]"));
        }
    }
}

#[test]
fn components_from_labels_match_the_fixture_init() {
    for name in FIXTURES {
        let f = load(name);
        let k = f.init.weights.len();
        let ours = components_from_labels(&f.points, &f.labels, k, f.params.reg_covar).unwrap();
        assert_components(&ours, &f.init.weights, &f.init.means, &f.init.covariances, name);
    }
}

#[test]
fn em_matches_scikit_learn() {
    for name in FIXTURES {
        let f = load(name);
        let init: Vec<Component> = (0..f.init.weights.len())
            .map(|c| Component {
                weight: f.init.weights[c],
                mean: f.init.means[c].clone(),
                covariance: f.init.covariances[c].iter().flatten().copied().collect(),
            })
            .collect();
        let params = MixtureParams { max_iter: f.params.max_iter, tol: f.params.tol, reg_covar: f.params.reg_covar };
        let fit = fit_mixture(&f.points, &init, &params).unwrap();
        assert_eq!(fit.iterations, f.fitted.n_iter, "{name}: iterations");
        assert_eq!(fit.converged, f.fitted.converged, "{name}: converged");
        assert_eq!(fit.labels, f.fitted.labels, "{name}: labels");
        assert_close(fit.lower_bound, f.fitted.lower_bound, &format!("{name} lower bound"));
        assert_components(&fit.components, &f.fitted.weights, &f.fitted.means, &f.fitted.covariances, name);
    }
}

#[test]
fn the_fixtures_exercise_relabelling_and_the_iteration_limit() {
    // Without these the EM test could pass with an EM that never moves.
    let overlapping = load("phases_2d");
    assert!(overlapping.fitted.labels != overlapping.labels && overlapping.fitted.converged);
    assert!(!load("cut_short_2d").fitted.converged);
}

#[test]
fn a_single_component_is_the_sample_mean_and_covariance() {
    // Hand calculation: the points (0,0), (2,0), (0,2), (2,2) have mean (1,1) and covariance
    // diag(1,1) (divided by n); one component fits them in one iteration and stays there.
    let points = vec![vec![0.0, 0.0], vec![2.0, 0.0], vec![0.0, 2.0], vec![2.0, 2.0]];
    let init = components_from_labels(&points, &[0, 0, 0, 0], 1, 0.0).unwrap();
    // (Divided by n + 10ε, as scikit-learn does, so equal to within rounding, not bit for bit.)
    for (ours, hand) in init[0].mean.iter().chain(&init[0].covariance).zip([1.0, 1.0, 1.0, 0.0, 0.0, 1.0]) {
        assert!((ours - hand).abs() < 1e-14, "{ours} against {hand}");
    }
    let fit = fit_mixture(&points, &init, &MixtureParams { reg_covar: 0.0, ..MixtureParams::default() }).unwrap();
    assert!(fit.converged);
    assert_eq!(fit.iterations, 2, "the second iteration sees no change");
    // ln N at distance √2 from the mean with unit covariance: −ln 2π − 1, for every point.
    assert!((fit.lower_bound - (-(2.0 * std::f64::consts::PI).ln() - 1.0)).abs() < 1e-12);
}

#[test]
fn the_unit_ellipse_follows_the_covariance() {
    // Covariance diag(4, 1): semi-axes 2 and 1 along x; rotated by 90° it is diag(1, 4).
    let axis_aligned = Component { weight: 1.0, mean: vec![0.0, 0.0], covariance: vec![4.0, 0.0, 0.0, 1.0] };
    let (major, minor, angle) = ellipse_2d(&axis_aligned, 1.0).unwrap();
    assert!((major - 2.0).abs() < 1e-12 && (minor - 1.0).abs() < 1e-12 && angle.abs() < 1e-12);
    // [[2.5, 1.5], [1.5, 2.5]] has eigenvalues 4 and 1, the first along (1, 1): 45°.
    let diagonal = Component { weight: 1.0, mean: vec![0.0, 0.0], covariance: vec![2.5, 1.5, 1.5, 2.5] };
    let (major, minor, angle) = ellipse_2d(&diagonal, 2.0).unwrap();
    assert!((major - 4.0).abs() < 1e-12 && (minor - 2.0).abs() < 1e-12 && (angle - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    let three_d = Component { weight: 1.0, mean: vec![0.0; 3], covariance: vec![0.0; 9] };
    assert!(ellipse_2d(&three_d, 1.0).is_none());
}

#[test]
fn bad_input_is_named() {
    let points = vec![vec![0.0, 0.0], vec![1.0, 1.0]];
    assert_eq!(components_from_labels(&points, &[0], 1, 0.0), Err(ClusterError::LabelCount { points: 2, labels: 1 }));
    assert_eq!(components_from_labels(&points, &[0, 3], 2, 0.0), Err(ClusterError::LabelOutOfRange { row: 1, label: 3, k: 2 }));
    assert_eq!(components_from_labels(&points, &[0, 0], 2, 0.0), Err(ClusterError::EmptyComponent { component: 1 }));
    let nan = vec![vec![0.0, f64::NAN]];
    assert!(matches!(components_from_labels(&nan, &[0], 1, 0.0), Err(ClusterError::NonFinite { row: 0, column: 1, .. })));
    let flat = Component { weight: 1.0, mean: vec![0.0, 0.0], covariance: vec![1.0, 1.0, 1.0, 1.0] };
    assert_eq!(fit_mixture(&points, &[flat], &MixtureParams::default()), Err(ClusterError::NotPositiveDefinite { component: 0 }));
    let wrong_shape = Component { weight: 1.0, mean: vec![0.0], covariance: vec![1.0] };
    assert_eq!(
        fit_mixture(&points, std::slice::from_ref(&wrong_shape), &MixtureParams::default()),
        Err(ClusterError::ComponentShape { component: 0, dimension: 2 })
    );
    let good = Component { weight: 1.0, mean: vec![0.0, 0.0], covariance: vec![1.0, 0.0, 0.0, 1.0] };
    assert_eq!(
        fit_mixture(&points, &[Component { weight: 0.0, ..good.clone() }], &MixtureParams::default()),
        Err(ClusterError::ComponentWeight { component: 0, weight: 0.0 })
    );
    assert!(matches!(
        fit_mixture(&points, &[good], &MixtureParams { max_iter: 0, ..MixtureParams::default() }),
        Err(ClusterError::InvalidMixtureParams { .. })
    ));
    assert_eq!(fit_mixture(&points, &[], &MixtureParams::default()), Err(ClusterError::ZeroClusters));
    assert_eq!(components_from_labels(&[], &[], 1, 0.0), Err(ClusterError::TooFewPoints { count: 0, needed: 1 }));
}
