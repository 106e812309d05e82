//! Persistence curves against scipy (fixtures made by tests/fixtures/features/make_fixtures.py):
//! the authors' closed-form formula evaluated with scipy.stats.norm.cdf, and a direct 2-D
//! numerical integration (scipy.integrate.dblquad) of the Gaussian-sum definition.
//! Also the normal CDF itself against scipy.special.ndtr / scipy.stats.norm.sf.

use celltopo::features::FeatureError;
use celltopo::features::curves::{CurveKind, CurveParams, curve, curve_grid};
use celltopo::features::normal::{norm_cdf, norm_sf};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = format!("{}/tests/fixtures/features/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture present")).expect("fixture is JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// Deaths are numbers or the string "inf" (JSON has no infinity).
fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array().expect("array").iter().map(|p| (p[0].as_f64().unwrap(), if p[1] == "inf" { f64::INFINITY } else { p[1].as_f64().unwrap() })).collect()
}

fn assert_close(name: &str, ours: &[f32], reference: &[f64], rel_to_max: f64) {
    assert_eq!(ours.len(), reference.len(), "{name}");
    let max = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (k, (&a, &b)) in ours.iter().zip(reference).enumerate() {
        assert!((a as f64 - b).abs() <= rel_to_max * max, "{name} t[{k}]: {a} vs {b} (max {max})");
    }
}

#[test]
fn normal_cdf_matches_scipy_in_both_tails() {
    let f = load("norm_cdf_scipy.json");
    let (z, cdf, sf) = (floats(&f["z"]), floats(&f["cdf"]), floats(&f["sf"]));
    for ((&z, &c), &s) in z.iter().zip(&cdf).zip(&sf) {
        for (ours, reference, what) in [(norm_cdf(z), c, "cdf"), (norm_sf(z), s, "sf")] {
            if reference == 0.0 {
                assert!(ours < 1e-300, "{what}({z}) = {ours}");
            } else {
                assert!((ours - reference).abs() <= 1e-13 * reference, "{what}({z}): {ours:e} vs {reference:e}");
            }
        }
    }
}

#[test]
fn gaussian_curves_match_the_authors_scipy_formula() {
    let f = load("curves_scipy.json");
    assert!(f["versions"]["scipy"].is_string());
    let cases = f["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 5, "the fixture's curve cases (make_fixtures.py)");
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let p = CurveParams {
            max_eps: case["max_eps"].as_f64().unwrap(),
            step: case["step"].as_f64().unwrap(),
            sigma: case["sigma"].as_f64().unwrap(),
            ..CurveParams::default()
        };
        let grid = curve_grid(&p).unwrap();
        let ts = floats(&case["t"]);
        assert_eq!(grid.len(), ts.len(), "{name}");
        for (a, b) in grid.iter().zip(&ts) {
            assert!((a - b).abs() <= 1e-12, "{name}: t {a} vs numpy arange {b}");
        }
        let ours = curve(&pairs(&case["pairs"]), &p).unwrap();
        let reference = floats(&case["authors_scipy"]);
        if name == "empty" {
            assert!(ours.iter().all(|&v| v == 0.0));
            continue;
        }
        assert_close(name, &ours, &reference, 1e-6);
        if let Some(direct) = case.get("dblquad") {
            assert_close(&format!("{name} (dblquad)"), &ours, &floats(direct), 1e-6);
        }
    }
}

#[test]
fn gaussian_curve_of_one_long_bar_by_hand() {
    // One bar (1, 3), sigma 0.05: at t = 2 both CDF factors are 1 to 1e-300, so PC = 3 − 1 = 2
    // (one bar, normalised by 1); at t = 1 (the birth) the birth factor is exactly 1/2.
    let p = CurveParams { max_eps: 4.0, step: 0.5, ..CurveParams::default() };
    let pc = curve(&[(1.0, 3.0)], &p).unwrap();
    assert_eq!(pc.len(), 8);
    assert!((pc[4] - 2.0).abs() < 1e-6, "{pc:?}");
    assert!((pc[2] - 1.0).abs() < 1e-6, "{pc:?}");
    assert_eq!(pc[0], 0.0); // 20 std devs before the birth
    // An infinite bar is skipped in the sum but counted in the normaliser (as the authors).
    let with_inf = curve(&[(1.0, 3.0), (0.5, f64::INFINITY)], &p).unwrap();
    assert!((with_inf[4] - 1.0).abs() < 1e-6, "{with_inf:?}");
}

#[test]
fn betti_curve_counts_bars_in_the_closed_region() {
    // H0-like diagram: births 0, deaths 0.5, 1.5 and inf; t = 0, 0.5, ..., 2.5.
    // Alive (b <= t <= d): t=0: 3, t=0.5: 3, t=1: 2, t=1.5: 2, t=2: 1, t=2.5: 1.
    let diagram = [(0.0, 0.5), (0.0, 1.5), (0.0, f64::INFINITY)];
    let p = CurveParams { max_eps: 3.0, step: 0.5, kind: CurveKind::Betti, normalise: false, ..CurveParams::default() };
    assert_eq!(curve(&diagram, &p).unwrap(), vec![3.0, 3.0, 2.0, 2.0, 1.0, 1.0]);
    let normalised = curve(&diagram, &CurveParams { normalise: true, ..p.clone() }).unwrap();
    assert_eq!(normalised, vec![1.0, 1.0, 2.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0]);
    // Life: finite lives 0.5 and 1.5 (total 2): t=0, 0.5: 2; t=1, 1.5: 1.5; then 0.
    let life = CurveParams { kind: CurveKind::Life, ..p };
    assert_eq!(curve(&diagram, &life).unwrap(), vec![2.0, 2.0, 1.5, 1.5, 0.0, 0.0]);
    assert_eq!(curve(&diagram, &CurveParams { normalise: true, ..life }).unwrap(), vec![1.0, 1.0, 0.75, 0.75, 0.0, 0.0]);
}

#[test]
fn invalid_curve_input_is_an_error() {
    let p = CurveParams::default();
    assert!(matches!(curve(&[(f64::NAN, 1.0)], &p), Err(FeatureError::InvalidPair { index: 0, .. })));
    let bad = CurveParams { step: 0.15, max_eps: 1.0, ..p.clone() };
    assert!(matches!(curve(&[], &bad), Err(FeatureError::InvalidParameter { field: "step", .. })));
    let bad_sigma = CurveParams { sigma: 0.0, ..p };
    assert!(matches!(curve(&[], &bad_sigma), Err(FeatureError::InvalidParameter { field: "sigma", .. })));
    assert!(serde_json::from_str::<CurveParams>(r#"{"kind": "betti", "normalise": false}"#).is_ok());
    assert!(serde_json::from_str::<CurveParams>(r#"{"scale": 0.05}"#).is_err());
}
