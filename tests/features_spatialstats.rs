//! Ripley's K and L (`features::spatialstats`) against astropy's `RipleysKEstimator` on clouds it
//! was given (tests/fixtures/spatialstats/make_fixtures.py), and against the complete spatial
//! randomness formula K(r) = πr² on the torus.

use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use celltopo::features::spatialstats::{EdgeCorrection, Window, ripley_k, ripley_l};

#[test]
fn ripley_k_in_a_rectangle_matches_astropy_with_and_without_the_translation_correction() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/spatialstats/ripley_astropy.json");
    let fixture: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let numbers = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<f64>>();
    let window = numbers(&fixture["window"]);
    let radii = numbers(&fixture["radii"]);
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let points: Vec<[f64; 2]> = case["points"].as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect();
        let correction = match case["mode"].as_str().unwrap() {
            "none" => EdgeCorrection::None,
            "translation" => EdgeCorrection::Translation,
            other => panic!("mode {other}"),
        };
        let ours = ripley_k(&points, None, &radii, Window::Rectangle { x: [window[0], window[1]], y: [window[2], window[3]], correction }).unwrap();
        let theirs = numbers(&case["k"]);
        for (r, (a, b)) in radii.iter().zip(ours.iter().zip(&theirs)) {
            assert!((a - b).abs() <= 1e-10 * b.abs(), "{} {}: K({r}) = {a}, astropy {b}", case["name"], case["mode"]);
        }
    }
}

#[test]
fn on_the_torus_uniform_points_give_pi_r_squared_and_independent_types_cross_at_it_too() {
    // 4,000 uniform points on [−20, 20)²: K(r)/(πr²) has a relative standard error of about
    // √(2 / (n λ π r²)) ≈ 0.5 % at r = 1 (λ = 2.5), so 3 % cannot fail by chance.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let points: Vec<[f64; 2]> = (0..4000).map(|_| [rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0)]).collect();
    let radii = [1.0, 2.0, 4.0, 8.0];
    let torus = Window::Torus { half_width: 20.0 };
    let k = ripley_k(&points, None, &radii, torus).unwrap();
    for (r, k) in radii.iter().zip(&k) {
        let ratio = k / (std::f64::consts::PI * r * r);
        assert!((ratio - 1.0).abs() < 0.03, "K({r}) / πr² = {ratio}");
    }
    // Two halves of the same uniform cloud are independent patterns: K_ab is πr² too, and L is r.
    let (a, b) = points.split_at(2000);
    let l = ripley_l(a, Some(b), &radii, torus).unwrap();
    for (r, l) in radii.iter().zip(&l) {
        assert!((l / r - 1.0).abs() < 0.03, "L_ab({r}) = {l}");
    }
    // Symmetric: K_ab = K_ba exactly (the same pairs, summed in another order: to rounding).
    let (ab, ba) = (ripley_k(a, Some(b), &radii, torus).unwrap(), ripley_k(b, Some(a), &radii, torus).unwrap());
    for (x, y) in ab.iter().zip(&ba) {
        assert!((x - y).abs() <= 1e-12 * x, "{x} vs {y}");
    }
}
