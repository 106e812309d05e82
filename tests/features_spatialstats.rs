//! Ripley's K and L (`features::spatialstats`) against astropy's `RipleysKEstimator` on clouds it
//! was given (tests/fixtures/spatialstats/make_fixtures.py), and against the complete spatial
//! randomness formula K(r) = πr² on the torus.

use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use celltopo::features::spatialstats::{EdgeCorrection, Window, pair_correlation, ripley_k, ripley_l};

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
    // The pair correlation function is 1 on every ring (each holds hundreds of pairs per point
    // pair type: a few per cent of noise at most).
    let g = pair_correlation(&points, None, &[1.0, 2.0, 3.0, 4.0, 6.0], torus).unwrap();
    for (ring, g) in g.iter().enumerate() {
        assert!((g - 1.0).abs() < 0.05, "g on ring {ring} = {g}");
    }
    // Symmetric: K_ab = K_ba (the same pairs, summed in another order: equal to rounding).
    let (ab, ba) = (ripley_k(a, Some(b), &radii, torus).unwrap(), ripley_k(b, Some(a), &radii, torus).unwrap());
    for (x, y) in ab.iter().zip(&ba) {
        assert!((x - y).abs() <= 1e-12 * x, "{x} vs {y}");
    }
}

#[test]
fn the_spatialstats_binary_gives_each_subsets_l_and_g_and_the_cross_type_ones_by_hand() {
    let scratch = crate::common::Scratch::new();
    // A unit square on the torus [−5, 5)² (area 100): blue on one diagonal, orange on the other.
    // All cells: 8 ordered pairs at distance 1, 4 at √2. Blue alone: one pair at √2. Across:
    // each blue has both oranges at distance 1.
    scratch.write("cells.csv", "x,y,cell_type\n0,0,blue\n1,1,blue\n1,0,orange\n0,1,orange\n");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_spatialstats"))
        .args(["--input", "cells.csv", "--periodic", "5", "--r-max", "1.5", "--n-r", "3", "--out", "l.parquet"])
        .current_dir(scratch.path())
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", crate::common::stderr(&output));
    let table = celltopo::table::Table::read(&scratch.path().join("l.parquet")).unwrap();
    assert_eq!(table.string_column("subset").unwrap(), ["all", "blue", "orange", "blue+orange"]);
    let (width, l) = table.vector_column("l").unwrap();
    assert_eq!(width, 3);
    let l_of = |k: f64| (k / std::f64::consts::PI).sqrt() as f32;
    let expected = [
        [0.0, l_of(100.0 / 12.0 * 8.0), l_of(100.0 / 12.0 * 12.0)],
        [0.0, 0.0, l_of(100.0 / 2.0 * 2.0)],
        [0.0, 0.0, l_of(100.0 / 2.0 * 2.0)],
        [0.0, l_of(100.0 / 4.0 * 4.0), l_of(100.0 / 4.0 * 4.0)],
    ];
    for (row, want) in expected.iter().enumerate() {
        for (k, &w) in want.iter().enumerate() {
            let got = l[row * width + k];
            assert!((got - w).abs() <= 1e-6 * w.max(1.0), "row {row} radius {k}: {got} vs {w}");
        }
    }
    // g on the rings (0, 0.5], (0.5, 1], (1, 1.5]: K's increments over the rings' areas.
    let (_, g) = table.vector_column("g").unwrap();
    let ring = |dk: f64, inner: f64, outer: f64| (dk / (std::f64::consts::PI * (outer * outer - inner * inner))) as f32;
    let expected_g = [
        [0.0, ring(100.0 / 12.0 * 8.0, 0.5, 1.0), ring(100.0 / 12.0 * 4.0, 1.0, 1.5)],
        [0.0, 0.0, ring(100.0, 1.0, 1.5)],
        [0.0, 0.0, ring(100.0, 1.0, 1.5)],
        [0.0, ring(100.0, 0.5, 1.0), 0.0],
    ];
    for (row, want) in expected_g.iter().enumerate() {
        for (k, &w) in want.iter().enumerate() {
            let got = g[row * width + k];
            assert!((got - w).abs() <= 1e-5 * w.max(1.0), "g: row {row} ring {k}: {got} vs {w}");
        }
    }
    // A subset of three types is not a Ripley statistic; a radius beyond the torus is refused.
    scratch.write("three.csv", "x,y,cell_type\n0,0,a\n1,1,b\n1,0,c\n");
    let refused = |args: &[&str], says: &str| {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_spatialstats")).args(args).current_dir(scratch.path()).output().unwrap();
        assert!(!output.status.success() && crate::common::stderr(&output).contains(says), "{}", crate::common::stderr(&output));
    };
    refused(
        &["--input", "three.csv", "--cell-types", "auto", "--subsets", "a+b+c", "--out", "bad.parquet"],
        "Ripley's L is of one type, all cells, or across two types",
    );
    refused(&["--input", "cells.csv", "--periodic", "5", "--r-max", "6", "--out", "bad.parquet"], "at most the torus half-width 5");
    assert!(!scratch.path().join("bad.parquet").exists());
}
