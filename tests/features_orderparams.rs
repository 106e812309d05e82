//! Order parameters against (a) a numpy brute-force transcription of the definitions
//! (tests/fixtures/features/orderparams_numpy.json), (b) a brute-force O(N² · grid) Rust
//! transcription written here, and (c) their exact r → ∞ limits.

use celltopo::features::FeatureError;
use celltopo::features::orderparams::{AngularBins, OrderParams, Subset, angular, angular_blocks, angular_grid, radial, radial_blocks, radial_grid};
use serde_json::Value;

fn fixture() -> Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/features/orderparams_numpy.json")).expect("fixture present");
    serde_json::from_str(&text).expect("fixture is JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

fn as_f32(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

#[test]
fn matches_numpy_brute_force_exactly() {
    for case in fixture()["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        let types: Vec<u8> = case["cell_type"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as u8).collect();
        let p = OrderParams { periodic: case["periodic_half_width"].as_f64(), ..OrderParams::default() };
        assert_eq!(radial_grid(&p).unwrap(), floats(&case["r"]), "{name}: r grid is numpy's linspace bit for bit");
        for (label, subset) in [("all", Subset::All), ("type0", Subset::Type(0)), ("type1", Subset::Type(1))] {
            let expected = &case["expected"][label];
            let mut rdf = as_f32(&floats(&expected["homotypic"]));
            rdf.extend(as_f32(&floats(&expected["heterotypic"])));
            // Counts over the same normaliser give the same f64, hence the same f32: exact.
            assert_eq!(radial(&x, &y, &types, subset, &p).unwrap(), rdf, "{name} {label} radial");
            assert_eq!(angular(&x, &y, &types, subset, &p).unwrap(), as_f32(&floats(&expected["angular"])), "{name} {label} angular");
        }
    }
}

/// Deterministic pseudo-random positions and types (xorshift64*; no RNG crate needed).
fn cloud(n: usize, half_width: f64, n_types: u8, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<u8>) {
    let mut state = seed;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut t = Vec::new();
    for _ in 0..n {
        x.push((2.0 * next() - 1.0) * half_width);
        y.push((2.0 * next() - 1.0) * half_width);
        t.push((next() * n_types as f64) as u8);
    }
    (x, y, t)
}

/// The definitions transcribed literally: for each grid value, loop over all ordered pairs.
fn brute_force(x: &[f64], y: &[f64], t: &[u8], subset: Subset, p: &OrderParams) -> (Vec<f32>, Vec<f32>) {
    let n = x.len();
    let in_subset = |ty: u8| match subset {
        Subset::All => true,
        Subset::Type(k) => ty == k,
    };
    let wrap = |d: f64| match p.periodic {
        Some(l) => d - 2.0 * l * (d / (2.0 * l)).round_ties_even(),
        None => d,
    };
    let n_k = match subset {
        Subset::All => n,
        Subset::Type(k) => t.iter().filter(|&&ty| ty == k).count(),
    };
    let mut rdf = Vec::new();
    let mut het = Vec::new();
    for &r in &radial_grid(p).unwrap() {
        let (mut hom_count, mut het_count) = (0usize, 0usize);
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let (dx, dy) = (wrap(x[j] - x[i]), wrap(y[j] - y[i]));
                if (dx * dx + dy * dy).sqrt() <= r {
                    hom_count += usize::from(in_subset(t[j]));
                    let heterotypic = match subset {
                        Subset::All => t[i] != t[j],
                        Subset::Type(k) => t[i] == k && t[j] != k,
                    };
                    het_count += usize::from(heterotypic);
                }
            }
        }
        rdf.push((hom_count as f64 / (n * n) as f64) as f32);
        het.push((het_count as f64 / (n * n_k) as f64) as f32);
    }
    rdf.extend(het);
    let tau = std::f64::consts::TAU;
    let centres = angular_grid(p).unwrap();
    let mut ang = Vec::new();
    for (k, &c) in centres.iter().enumerate() {
        let w = match p.angular_bins {
            AngularBins::Centred => tau / p.n_theta as f64,
            AngularBins::AuthorsLinspace => centres[1] - centres[0],
        };
        let mut count = 0usize;
        for i in 0..n {
            for j in 0..n {
                if i == j || !in_subset(t[j]) {
                    continue;
                }
                let mut a = wrap(y[j] - y[i]).atan2(wrap(x[j] - x[i]));
                if a < 0.0 {
                    a += tau;
                }
                let inside = (a >= c - w / 2.0 && a < c + w / 2.0) || (p.angular_bins == AngularBins::Centred && k == 0 && a >= tau - w / 2.0);
                count += usize::from(inside);
            }
        }
        ang.push((count as f64 / (n * n) as f64) as f32);
    }
    (rdf, ang)
}

#[test]
fn matches_rust_brute_force_for_three_types_open_and_periodic() {
    let (mut x, y, t) = cloud(90, 12.0, 3, 7);
    // Some cells given outside the periodic box [−12, 12): the minimum image must still apply.
    for xi in x.iter_mut().step_by(7) {
        *xi += 24.0;
    }
    // r_max 15 > the half period: all pairs are candidates; r_max 5: the sorted sweep, with
    // its wrapped-round run, decides which pairs are visited.
    for (periodic, r_max) in [(None, 15.0), (None, 5.0), (Some(12.0), 15.0), (Some(12.0), 5.0)] {
        for angular_bins in [AngularBins::Centred, AngularBins::AuthorsLinspace] {
            let p = OrderParams { periodic, angular_bins, n_r: 37, r_max, n_theta: 24 };
            for subset in [Subset::All, Subset::Type(0), Subset::Type(1), Subset::Type(2)] {
                let (rdf, ang) = brute_force(&x, &y, &t, subset, &p);
                assert_eq!(radial(&x, &y, &t, subset, &p).unwrap(), rdf, "{p:?} {subset:?}");
                assert_eq!(angular(&x, &y, &t, subset, &p).unwrap(), ang, "{p:?} {subset:?}");
            }
        }
    }
}

#[test]
fn lattice_angles_on_bin_edges_match_brute_force() {
    // A 6 × 6 unit lattice: displacements along axes and diagonals have angles that are exact
    // multiples of π/4, i.e. on (or within an ulp of) the bin edges of 4 centred bins and of
    // the 0 / 2π seam — the cases where the reverse-angle shortcut must defer to atan2.
    let (mut x, mut y, mut t) = (vec![], vec![], vec![]);
    for i in 0..6 {
        for j in 0..6 {
            x.push(f64::from(i));
            y.push(f64::from(j));
            t.push(((i + j) % 2) as u8);
        }
    }
    for n_theta in [4, 8, 12] {
        for angular_bins in [AngularBins::Centred, AngularBins::AuthorsLinspace] {
            for periodic in [None, Some(3.0)] {
                let p = OrderParams { n_theta, angular_bins, periodic, r_max: 5.0, n_r: 11 };
                for subset in [Subset::All, Subset::Type(1)] {
                    let (rdf, ang) = brute_force(&x, &y, &t, subset, &p);
                    assert_eq!(angular(&x, &y, &t, subset, &p).unwrap(), ang, "{p:?} {subset:?}");
                    assert_eq!(radial(&x, &y, &t, subset, &p).unwrap(), rdf, "{p:?} {subset:?}");
                }
            }
        }
    }
}

#[test]
fn coincident_and_aligned_cells_match_brute_force() {
    // Two cells at the same place (displacement +0, +0 both ways: angle 0 each way) and cells
    // sharing an x or a y coordinate (angles exactly 0, π/2, π, 3π/2).
    let x = [0.0, 0.0, 0.0, 2.0, -3.0, 1.5];
    let y = [0.0, 0.0, 1.0, 0.0, 0.0, -2.5];
    let t = [0, 1, 0, 1, 0, 1];
    for angular_bins in [AngularBins::Centred, AngularBins::AuthorsLinspace] {
        for periodic in [None, Some(4.0)] {
            let p = OrderParams { n_theta: 8, angular_bins, periodic, r_max: 4.0, n_r: 9 };
            for subset in [Subset::All, Subset::Type(0), Subset::Type(1)] {
                let (rdf, ang) = brute_force(&x, &y, &t, subset, &p);
                assert_eq!(angular(&x, &y, &t, subset, &p).unwrap(), ang, "{p:?} {subset:?}");
                assert_eq!(radial(&x, &y, &t, subset, &p).unwrap(), rdf, "{p:?} {subset:?}");
            }
        }
    }
}

#[test]
fn blocks_equal_single_subsets_for_sparse_type_labels() {
    // Types labelled 3 and 200 (and a subset for absent type 9) behave as any two types.
    let (x, y, t) = cloud(70, 9.0, 2, 5);
    let t: Vec<u8> = t.iter().map(|&v| if v == 0 { 3 } else { 200 }).collect();
    let p = OrderParams { r_max: 12.0, n_r: 25, n_theta: 16, ..OrderParams::default() };
    let subsets = [Subset::All, Subset::Type(3), Subset::Type(200), Subset::Type(9)];
    let radial_all = radial_blocks(&x, &y, &t, &subsets, &p).unwrap();
    let angular_all = angular_blocks(&x, &y, &t, &subsets, &p).unwrap();
    for (k, &subset) in subsets.iter().enumerate() {
        let (rdf, ang) = brute_force(&x, &y, &t, subset, &p);
        if subset == Subset::Type(9) {
            assert!(radial_all[k].iter().chain(&angular_all[k]).all(|&v| v == 0.0));
            continue;
        }
        assert_eq!(radial_all[k], rdf, "{subset:?}");
        assert_eq!(angular_all[k], ang, "{subset:?}");
    }
}

#[test]
fn limits_at_large_radius() {
    // With j != i excluded (the definitions), the r → ∞ values are exact finite-N counts:
    // R = N(N−1)/N², R_B = N_B(N−1)/N², R̃ = 2 N_B N_O/N², R̃_B = N_O/N; the issue's
    // R → 1, R_B → N_B/N are their large-N limits. All cells lie within r_max = 30 of each other.
    let (x, y, t) = cloud(200, 10.0, 2, 11);
    let n = 200.0_f64;
    let n_b = t.iter().filter(|&&v| v == 0).count() as f64;
    let n_o = n - n_b;
    let p = OrderParams { r_max: 30.0, ..OrderParams::default() };
    let last = |v: &[f32], block: usize| v[block * 100 + 99] as f64;
    let all = radial(&x, &y, &t, Subset::All, &p).unwrap();
    let blue = radial(&x, &y, &t, Subset::Type(0), &p).unwrap();
    let orange = radial(&x, &y, &t, Subset::Type(1), &p).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-7;
    assert!(close(last(&all, 0), (n - 1.0) / n));
    assert!(close(last(&blue, 0), n_b * (n - 1.0) / (n * n)));
    assert!(close(last(&orange, 0), n_o * (n - 1.0) / (n * n)));
    assert!(close(last(&all, 1), 2.0 * n_b * n_o / (n * n)));
    assert!(close(last(&blue, 1), n_o / n));
    assert!(close(last(&orange, 1), n_b / n));
    // At r = 0 nothing is counted (no two cells coincide), and every curve is non-decreasing.
    assert_eq!(all[0], 0.0);
    assert!(all[..100].windows(2).all(|w| w[0] <= w[1]));
    // The angular bins tile the circle: they sum to N(N−1)/N², and to N_B(N−1)/N² for blue.
    let total: f64 = angular(&x, &y, &t, Subset::All, &p).unwrap().iter().map(|&v| v as f64).sum();
    assert!((total - (n - 1.0) / n).abs() < 1e-6);
    let blue_total: f64 = angular(&x, &y, &t, Subset::Type(0), &p).unwrap().iter().map(|&v| v as f64).sum();
    assert!((blue_total - n_b * (n - 1.0) / (n * n)).abs() < 1e-6);
}

#[test]
fn hand_made_square() {
    // Unit square, types [0, 0, 1, 1] at (0,0), (1,0), (0,1), (1,1). Distances: 4 sides of 1
    // (each an ordered pair twice), 2 diagonals of √2. r grid 0, 1, 2 (r_max 2, n_r 3).
    let (x, y, t) = ([0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0], [0u8, 0, 1, 1]);
    let p = OrderParams { r_max: 2.0, n_r: 3, ..OrderParams::default() };
    // All: r=1: 8 ordered pairs /16; r=2: 12/16. Heterotypic (types differ): pairs (0,2), (1,3)
    // are sides, (0,3), (1,2) diagonals: r=1: 4/16, r=2: 8/16.
    assert_eq!(radial(&x, &y, &t, Subset::All, &p).unwrap(), vec![0.0, 0.5, 0.75, 0.0, 0.25, 0.5]);
    // Type 0 (cells 0, 1): homotypic j of type 0: r=1: j∈{0,1} from a side neighbour: 4 /16;
    // r=2: 6/16. Heterotypic i of type 0, j of type 1: r=1: 2/(4·2); r=2: 4/8.
    assert_eq!(radial(&x, &y, &t, Subset::Type(0), &p).unwrap(), vec![0.0, 0.25, 0.375, 0.0, 0.25, 0.5]);
    // Angles, with 8 bins centred at kπ/4 so that every angle sits mid-bin: the sides give
    // 0 (0→1, 2→3), π/2 (0→2, 1→3), π (1→0, 3→2), 3π/2 (2→0, 3→1); the diagonals π/4 (0→3),
    // 3π/4 (1→2), 5π/4 (3→0), 7π/4 (2→1).
    let p8 = OrderParams { n_theta: 8, ..p };
    let ang = angular(&x, &y, &t, Subset::All, &p8).unwrap();
    assert_eq!(ang, vec![0.125, 0.0625, 0.125, 0.0625, 0.125, 0.0625, 0.125, 0.0625]);
    // Type 1 (cells 2, 3) as j: 0→2 (π/2), 1→3 (π/2), 2→3 (0), 3→2 (π), 0→3 (π/4), 1→2 (3π/4).
    let ang = angular(&x, &y, &t, Subset::Type(1), &p8).unwrap();
    assert_eq!(ang, vec![0.0625, 0.0625, 0.125, 0.0625, 0.0625, 0.0, 0.0, 0.0]);
}

#[test]
fn empty_type_and_empty_input_give_zeros_and_bad_input_errors() {
    let (x, y, t) = cloud(20, 5.0, 1, 3);
    let p = OrderParams::default();
    let absent = radial(&x, &y, &t, Subset::Type(1), &p).unwrap();
    assert!(absent.iter().all(|&v| v == 0.0));
    assert!(radial(&[], &[], &[], Subset::All, &p).unwrap().iter().all(|&v| v == 0.0));
    assert!(matches!(radial(&x[..3], &y, &t, Subset::All, &p), Err(FeatureError::LengthMismatch { .. })));
    let mut bad_x = x.clone();
    bad_x[4] = f64::NAN;
    assert!(matches!(angular(&bad_x, &y, &t, Subset::All, &p), Err(FeatureError::InvalidPosition { index: 4, .. })));
    let bad = OrderParams { n_r: 1, ..p.clone() };
    assert!(matches!(radial(&x, &y, &t, Subset::All, &bad), Err(FeatureError::InvalidParameter { field: "n_r", .. })));
    let bad = OrderParams { periodic: Some(-1.0), ..p };
    assert!(matches!(angular(&x, &y, &t, Subset::All, &bad), Err(FeatureError::InvalidParameter { field: "periodic", .. })));
    let parsed: OrderParams = serde_json::from_str(r#"{"periodic": 10.0, "angular_bins": "authors_linspace"}"#).unwrap();
    assert_eq!(parsed.periodic, Some(10.0));
    assert_eq!(serde_json::from_str::<Subset>(r#"{"type": 1}"#).unwrap(), Subset::Type(1));
    assert!(serde_json::from_str::<OrderParams>(r#"{"r_min": 0}"#).is_err());
}
