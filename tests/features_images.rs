//! Persistence images against persim 0.4.1 (fixtures made by tests/fixtures/features/make_fixtures.py).

use celltopo::features::FeatureError;
use celltopo::features::images::{H0Variant, ImageParams, InfiniteDeaths, h0_image, h1_image, image_shape};
use serde_json::Value;

fn fixture() -> Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/features/images_persim.json")).expect("fixture present");
    serde_json::from_str(&text).expect("fixture is JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array().expect("array").iter().map(|p| (p[0].as_f64().expect("birth"), p[1].as_f64().expect("death"))).collect()
}

fn params(case: &Value) -> ImageParams {
    ImageParams {
        max_eps: case["max_eps"].as_f64().unwrap(),
        pixel_size: case["pixel_size"].as_f64().unwrap(),
        kernel_variance: case["kernel_variance"].as_f64().unwrap(),
        weight_power: case["weight_power"].as_f64().unwrap(),
        ..ImageParams::default()
    }
}

/// Largest |ours − reference| relative to the reference image's largest pixel.
fn max_error_relative_to_max(ours: &[f32], reference: &[f64]) -> f64 {
    assert_eq!(ours.len(), reference.len());
    let max = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(max > 0.0);
    ours.iter().zip(reference).map(|(&a, &b)| (a as f64 - b).abs()).fold(0.0, f64::max) / max
}

fn cases(dim: u64) -> Vec<Value> {
    fixture()["cases"].as_array().unwrap().iter().filter(|c| c["dim"].as_u64() == Some(dim)).cloned().collect()
}

#[test]
fn fixture_records_the_peer_versions() {
    let f = fixture();
    assert_eq!(f["versions"]["persim"], "0.4.1");
    assert!(f["versions"]["scipy"].is_string());
}

#[test]
fn h1_images_match_persim() {
    let mut checked = 0;
    for case in cases(1) {
        let name = case["name"].as_str().unwrap();
        let p = params(&case);
        let ours = h1_image(&pairs(&case["pairs"]), &p).unwrap();
        let shape: Vec<usize> = case["shape"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
        assert_eq!(image_shape(1, &p).unwrap(), shape, "{name}");
        let max = case["max_abs"].as_f64().unwrap();
        if let Some(image) = case.get("image") {
            let reference = floats(image);
            let err = max_error_relative_to_max(&ours, &reference);
            eprintln!("{name}: max error {err:e} of the maximum");
            assert!(err <= 1e-6, "{name}: max error {err:e} of the maximum");
            // Pixel by pixel too, wherever the pixel is not negligible.
            for (k, (&a, &b)) in ours.iter().zip(&reference).enumerate() {
                if b.abs() > 1e-4 * max {
                    assert!((a as f64 - b).abs() <= 1e-6 * b.abs(), "{name} pixel {k}: {a} vs {b}");
                }
            }
        } else {
            // Sparse fixture: listed pixels must agree; every other pixel is below 1e-9 of the max.
            let index: Vec<usize> = case["sparse_index"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
            let value = floats(&case["sparse_value"]);
            let mut listed = vec![false; ours.len()];
            for (&k, &b) in index.iter().zip(&value) {
                listed[k] = true;
                assert!((ours[k] as f64 - b).abs() <= 1e-6 * max, "{name} pixel {k}: {} vs {b}", ours[k]);
                if b.abs() > 1e-4 * max {
                    assert!((ours[k] as f64 - b).abs() <= 1e-6 * b.abs(), "{name} pixel {k}: {} vs {b}", ours[k]);
                }
            }
            for (k, &a) in ours.iter().enumerate() {
                if !listed[k] {
                    assert!((a as f64).abs() <= 1.001e-9 * max, "{name} pixel {k}: {a} should be negligible");
                }
            }
            assert_eq!(shape, vec![200, 100], "the sparse case uses the paper's grid");
        }
        checked += 1;
    }
    assert_eq!(checked, 5);
}

#[test]
fn clipped_infinite_death_matches_persim_on_the_clipped_diagram() {
    let case = cases(1).into_iter().find(|c| c["name"] == "h1_inf_clipped_input").unwrap();
    let p = ImageParams { infinite_deaths: InfiniteDeaths::Clip, ..params(&case) };
    let mut input = pairs(&case["pairs"]);
    assert_eq!(input[0].1, p.max_eps, "the fixture was made from the clipped pair");
    input[0].1 = f64::INFINITY;
    let ours = h1_image(&input, &p).unwrap();
    assert!(max_error_relative_to_max(&ours, &floats(&case["image"])) <= 1e-6);
    // Dropping it instead is the same as leaving it out — and never NaN.
    let dropped = h1_image(&input, &ImageParams { infinite_deaths: InfiniteDeaths::Drop, ..p.clone() }).unwrap();
    assert_eq!(dropped, h1_image(&input[1..], &p).unwrap());
    assert!(dropped.iter().chain(&ours).all(|v| v.is_finite()));
}

#[test]
fn h0_images_match_persim_both_variants() {
    let cases = cases(0);
    assert_eq!(cases.len(), 2, "the fixture's H0 cases (make_fixtures.py)");
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let p = params(&case);
        let diagram = pairs(&case["pairs"]);
        let mass = h0_image(&diagram, &ImageParams { h0_variant: H0Variant::PersistenceMass, ..p.clone() }).unwrap();
        let err = max_error_relative_to_max(&mass, &floats(&case["image_mass"]));
        assert!(err <= 1e-6, "{name} (mass): {err:e}");
        let authors = h0_image(&diagram, &ImageParams { h0_variant: H0Variant::AuthorsBirthAveraged, ..p.clone() }).unwrap();
        let err = max_error_relative_to_max(&authors, &floats(&case["image_authors_birth_averaged"]));
        eprintln!("{name}: authors variant max error {err:e} of the maximum");
        assert!(err <= 1e-6, "{name} (authors): {err:e}");
        // The two differ by the constant (Φ(1/√0.05) − 1/2)/10: Φ(4.4721) = 0.99999613 (tables).
        let k = mass.iter().zip(&authors).max_by(|a, b| a.0.total_cmp(b.0)).map(|(m, a)| a / m).unwrap();
        assert!((k as f64 - 0.049_999_613).abs() < 1e-6, "{name}: ratio {k}");
    }
}

#[test]
fn infinite_h0_bar_is_dropped_by_default_and_clipped_on_request() {
    let p = ImageParams { max_eps: 4.0, ..ImageParams::default() };
    let finite = [(0.0, 1.0), (0.0, 2.0)];
    let with_inf = [(0.0, 1.0), (0.0, 2.0), (0.0, f64::INFINITY)];
    assert_eq!(h0_image(&with_inf, &p).unwrap(), h0_image(&finite, &p).unwrap());
    let clipped = h0_image(&with_inf, &ImageParams { infinite_deaths: InfiniteDeaths::Clip, ..p.clone() }).unwrap();
    let explicit = h0_image(&[(0.0, 1.0), (0.0, 2.0), (0.0, 4.0)], &p).unwrap();
    assert_eq!(clipped, explicit);
}

#[test]
fn normalise_max_divides_by_the_largest_pixel() {
    let case = cases(1).into_iter().find(|c| c["name"] == "h1_small_n1").unwrap();
    let p = ImageParams { normalise_max: true, ..params(&case) };
    let ours = h1_image(&pairs(&case["pairs"]), &p).unwrap();
    let reference = floats(&case["image"]);
    let max = case["max_abs"].as_f64().unwrap();
    let scaled: Vec<f64> = reference.iter().map(|v| v / max).collect();
    assert!(max_error_relative_to_max(&ours, &scaled) <= 1e-6);
    assert_eq!(ours.iter().copied().fold(0.0_f32, f32::max), 1.0);
    // An empty diagram stays all zeros rather than 0/0.
    assert!(h1_image(&[], &p).unwrap().iter().all(|&v| v == 0.0));
}

#[test]
fn invalid_input_is_an_error_naming_the_problem() {
    let p = ImageParams::default();
    match h1_image(&[(1.0, f64::NAN)], &p) {
        Err(FeatureError::InvalidPair { index: 0, .. }) => {}
        other => panic!("expected InvalidPair, got {other:?}"),
    }
    assert!(matches!(h1_image(&[(0.0, 1.0), (2.0, 1.0)], &p), Err(FeatureError::InvalidPair { index: 1, .. })));
    let bad_pixel = ImageParams { pixel_size: 0.3, ..p.clone() };
    let err = h1_image(&[], &bad_pixel).unwrap_err();
    assert!(matches!(err, FeatureError::InvalidParameter { field: "pixel_size", .. }));
    assert!(err.to_string().contains("pixel_size") && err.to_string().contains("0.3"), "{err}");
    // 2e6 × 1e6 pixels: refused with an error, not an allocation failure.
    let huge = ImageParams { pixel_size: 1e-5, ..p.clone() };
    assert!(matches!(h1_image(&[], &huge), Err(FeatureError::InvalidParameter { field: "pixel_size", .. })));
    let bad_variance = ImageParams { kernel_variance: -1.0, ..p };
    assert!(matches!(h0_image(&[], &bad_variance), Err(FeatureError::InvalidParameter { field: "kernel_variance", .. })));
}

#[test]
fn params_deserialise_with_defaults_and_reject_unknown_fields() {
    let p: ImageParams = serde_json::from_str(r#"{"kernel_variance": 0.1, "infinite_deaths": "clip", "h0_variant": "persistence_mass"}"#).unwrap();
    assert_eq!(p.kernel_variance, 0.1);
    assert_eq!(p.infinite_deaths, InfiniteDeaths::Clip);
    assert_eq!(p.h0_variant, H0Variant::PersistenceMass);
    assert_eq!(p.max_eps, 20.0);
    assert!(serde_json::from_str::<ImageParams>(r#"{"sigma": 0.05}"#).is_err());
}
