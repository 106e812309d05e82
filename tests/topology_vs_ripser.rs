//! The engine against ripser.py diagrams stored in tests/fixtures/topology/rips_cases.json
//! (regenerate with tests/fixtures/topology/make_fixtures.py; the file records the versions).

use celltopo::topology::{Metric, PersistencePair, RipsMethod, RipsOptions, rips_persistence};
use serde_json::Value;

struct Case {
    name: String,
    points: Vec<[f64; 2]>,
    options: RipsOptions,
    /// ripser.py's diagram per dimension, `(birth, death)` with death +inf for essential bars.
    expected: Vec<Vec<(f64, f64)>>,
}

fn load_cases() -> Vec<Case> {
    let text = include_str!("fixtures/topology/rips_cases.json");
    let root: Value = serde_json::from_str(text).expect("fixture file is valid JSON");
    assert!(root["ripser_version"].is_string(), "fixture records the ripser version");
    root["cases"]
        .as_array()
        .expect("cases array")
        .iter()
        .map(|case| {
            let points = case["points"].as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect();
            let metric = match case["half_width"].as_f64() {
                Some(half_width) => Metric::Torus { half_width },
                None => Metric::Euclidean,
            };
            let options = RipsOptions {
                max_dim: case["maxdim"].as_u64().unwrap() as usize,
                threshold: case["threshold"].as_f64().unwrap(),
                metric,
                ..RipsOptions::default()
            };
            let expected = case["diagrams"]
                .as_array()
                .unwrap()
                .iter()
                .map(|dgm| dgm.as_array().unwrap().iter().map(|bar| (bar[0].as_f64().unwrap(), bar[1].as_f64().unwrap_or(f64::INFINITY))).collect())
                .collect();
            Case { name: case["name"].as_str().unwrap().to_string(), points, options, expected }
        })
        .collect()
}

/// ripser.py rounds every distance to f32 (relative error <= 2^-24); allow a few ulps of that.
fn close(ours: f64, theirs: f64) -> bool {
    if ours.is_infinite() || theirs.is_infinite() {
        return ours == theirs;
    }
    (ours - theirs).abs() <= 1e-6 * ours.abs().max(1.0)
}

/// Multiset equality up to f32 rounding: a greedy one-to-one matching that must use every bar.
fn same_multiset(ours: &[(f64, f64)], theirs: &[(f64, f64)]) -> Result<(), String> {
    if ours.len() != theirs.len() {
        return Err(format!("{} bars here, {} in ripser.py", ours.len(), theirs.len()));
    }
    let mut used = vec![false; ours.len()];
    for &(birth, death) in theirs {
        let found = (0..ours.len()).find(|&i| !used[i] && close(ours[i].0, birth) && close(ours[i].1, death));
        match found {
            Some(i) => used[i] = true,
            None => {
                return Err(format!("ripser.py bar ({birth}, {death}) has no counterpart"));
            }
        }
    }
    Ok(())
}

fn by_dimension(pairs: &[PersistencePair], dims: usize) -> Vec<Vec<(f64, f64)>> {
    (0..dims).map(|dim| pairs.iter().filter(|p| p.dim as usize == dim).map(|p| (p.birth, p.death)).collect()).collect()
}

#[test]
fn diagrams_match_ripser_py_on_every_fixture() {
    let cases = load_cases();
    assert!(cases.len() >= 25, "fixture file lost cases");
    let mut failures = Vec::new();
    for case in &cases {
        let pairs = rips_persistence(&case.points, &case.options).expect("valid input");
        let ours = by_dimension(&pairs, case.expected.len());
        assert!(pairs.iter().all(|p| (p.dim as usize) < case.expected.len()), "{}: extra dimension", case.name);
        for (dim, (mine, theirs)) in ours.iter().zip(&case.expected).enumerate() {
            if let Err(why) = same_multiset(mine, theirs) {
                failures.push(format!("{} H{dim}: {why}", case.name));
            }
        }
    }
    assert!(failures.is_empty(), "mismatches:\n{}", failures.join("\n"));
}

#[test]
fn the_planar_method_gives_ripser_py_s_diagrams_on_every_euclidean_fixture() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for case in load_cases().iter().filter(|c| c.options.metric == Metric::Euclidean) {
        let options = RipsOptions { method: RipsMethod::Planar, ..case.options.clone() };
        let pairs = rips_persistence(&case.points, &options).expect("valid input");
        for (dim, (mine, theirs)) in by_dimension(&pairs, case.expected.len()).iter().zip(&case.expected).enumerate() {
            if let Err(why) = same_multiset(mine, theirs) {
                failures.push(format!("{} H{dim}: {why}", case.name));
            }
        }
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} Euclidean fixtures");
    assert!(failures.is_empty(), "mismatches:\n{}", failures.join("\n"));
}

#[test]
fn fixtures_exercise_both_dimensions_and_essential_classes() {
    // Guards the fixture set itself: without H1 bars and essential H1 classes the comparison
    // above would not test the reduction.
    let cases = load_cases();
    let h1_bars: usize = cases.iter().filter(|c| c.expected.len() > 1).map(|c| c.expected[1].len()).sum();
    let essential_h1 = cases.iter().filter(|c| c.expected.len() > 1).flat_map(|c| &c.expected[1]).filter(|bar| bar.1.is_infinite()).count();
    assert!(h1_bars > 100, "only {h1_bars} H1 bars in the fixtures");
    assert!(essential_h1 >= 2, "only {essential_h1} essential H1 bars in the fixtures");
}

#[test]
fn point_order_does_not_change_tie_heavy_diagrams() {
    // On lattices many edges tie; the engine breaks ties by vertex index, so relabelling the
    // points changes every tie-break. The diagram must come out bit-for-bit the same.
    let (mut cases, mut relabellings) = (0, 0);
    for case in load_cases().iter().filter(|c| c.name.contains("lattice") || c.name.contains("collinear")) {
        cases += 1;
        let reference = rips_persistence(&case.points, &case.options).unwrap();
        let n = case.points.len();
        for stride in [7usize, 13, 31] {
            if n < 2 || gcd(stride, n) != 1 {
                continue;
            }
            let permuted: Vec<[f64; 2]> = (0..n).map(|i| case.points[(i * stride + 3) % n]).collect();
            let pairs = rips_persistence(&permuted, &case.options).unwrap();
            assert_eq!(pairs, reference, "{} relabelled with stride {stride}", case.name);
            relabellings += 1;
        }
    }
    // The fixture's 12 lattice and collinear cases; each has a size coprime to most strides.
    assert_eq!(cases, 12, "the fixture's lattice and collinear cases (make_fixtures.py)");
    assert!(relabellings >= 2 * cases, "only {relabellings} relabellings of {cases} cases compared");
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[test]
fn rounding_artefacts_of_a_hexagonal_lattice_are_dropped_as_ripser_drops_them() {
    for name in ["hexagonal_lattice_8x8", "hexagonal_lattice_8x8_shifted"] {
        let case = load_cases().into_iter().find(|c| c.name == name).expect("the lattice cases are in the fixture");
        // Keeping every bar of positive length shows the artefacts: H1 bars whose death and
        // birth are equal distances that f64 rounded apart.
        let everything = rips_persistence(&case.points, &RipsOptions { min_relative_persistence: 0.0, ..case.options.clone() }).unwrap();
        let artefacts: Vec<&PersistencePair> = everything.iter().filter(|p| p.dim == 1).collect();
        assert!(!artefacts.is_empty(), "{name}: the lattice no longer produces rounding artefacts; the case tests nothing");
        assert!(artefacts.iter().all(|p| p.death - p.birth < 1e-14 * p.death), "{name}: {artefacts:?}");
        // The default drops exactly those, leaving ripser.py's counts (H1: none).
        let pairs = rips_persistence(&case.points, &case.options).unwrap();
        let counts: Vec<usize> = (0..2).map(|d| pairs.iter().filter(|p| p.dim == d as u8).count()).collect();
        assert_eq!(counts, case.expected.iter().map(Vec::len).collect::<Vec<_>>(), "{name}");
    }
}
