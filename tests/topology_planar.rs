//! The planar H0 method (Delaunay minimum spanning forest) against the dense engine: the same
//! diagram, bit for bit, on clouds that stress a triangulation — uniform and clustered points,
//! lattices full of equal distances, duplicates, collinear points, an annulus — at finite and
//! infinite thresholds. (Against ripser.py on the stored fixtures: `topology_vs_ripser.rs`.)

use celltopo::topology::{Metric, PersistencePair, RipsMethod, RipsOptions, TopologyError, rips_persistence};

/// A small deterministic generator (no dependency; the clouds only need to be reproducible).
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn h0(points: &[[f64; 2]], threshold: f64, method: RipsMethod) -> Vec<(u64, u64)> {
    let options = RipsOptions { max_dim: 0, threshold, method, ..RipsOptions::default() };
    let pairs: Vec<PersistencePair> = rips_persistence(points, &options).expect("valid cloud");
    assert!(pairs.iter().all(|p| p.dim == 0 && p.birth == 0.0));
    pairs.iter().map(|p| (p.birth.to_bits(), p.death.to_bits())).collect()
}

fn clouds() -> Vec<(&'static str, Vec<[f64; 2]>)> {
    let mut rng = Lcg(20261218);
    let uniform: Vec<[f64; 2]> = (0..3000).map(|_| [40.0 * rng.unit() - 20.0, 40.0 * rng.unit() - 20.0]).collect();
    // Clumps of σ ≈ 0.7 around 30 centres, as cells in clusters (Box–Muller).
    let centres: Vec<[f64; 2]> = (0..30).map(|_| [40.0 * rng.unit(), 40.0 * rng.unit()]).collect();
    let clustered: Vec<[f64; 2]> = (0..2400)
        .map(|i| {
            let (u, v) = (rng.unit().max(1e-12), rng.unit());
            let r = 0.7 * (-2.0 * u.ln()).sqrt();
            let c = centres[i % centres.len()];
            [c[0] + r * (std::f64::consts::TAU * v).cos(), c[1] + r * (std::f64::consts::TAU * v).sin()]
        })
        .collect();
    // A square lattice (every tree edge the same length, four ties per vertex) and a
    // triangular one (cocircular sextuples everywhere).
    let square: Vec<[f64; 2]> = (0..40 * 40).map(|i| [(i % 40) as f64, (i / 40) as f64]).collect();
    let triangular: Vec<[f64; 2]> = (0..30 * 30).map(|i| [(i % 30) as f64 + 0.5 * ((i / 30) % 2) as f64, (i / 30) as f64 * 3f64.sqrt() / 2.0]).collect();
    // Duplicates: every point of a random cloud three times.
    let base: Vec<[f64; 2]> = (0..500).map(|_| [10.0 * rng.unit(), 10.0 * rng.unit()]).collect();
    let duplicated: Vec<[f64; 2]> = base.iter().flat_map(|&p| [p, p, p]).collect();
    // All collinear (a degenerate triangulation), unevenly spaced.
    let collinear: Vec<[f64; 2]> = (0..800).map(|_| rng.unit() * 50.0).map(|t| [t, 0.5 * t - 3.0]).collect();
    // An annulus: one long loop of points, radius 10 ± 0.3.
    let annulus: Vec<[f64; 2]> = (0..1500)
        .map(|_| {
            let (a, r) = (std::f64::consts::TAU * rng.unit(), 10.0 + 0.6 * (rng.unit() - 0.5));
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    vec![
        ("uniform", uniform),
        ("clustered", clustered),
        ("square lattice", square),
        ("triangular lattice", triangular),
        ("duplicates", duplicated),
        ("collinear", collinear),
        ("annulus", annulus),
        ("one point", vec![[1.0, 2.0]]),
        ("two coincident points", vec![[1.0, 2.0], [1.0, 2.0]]),
        ("empty", vec![]),
    ]
}

#[test]
fn planar_h0_is_the_dense_engines_bar_for_bar() {
    for (name, cloud) in clouds() {
        // 0.3 leaves most points alone, 1.0 cuts the clouds into many components (lattice
        // edges are exactly 1.0, so ties sit on the threshold), 20 and ∞ join almost all.
        for threshold in [0.3, 1.0, 20.0, f64::INFINITY] {
            let dense = h0(&cloud, threshold, RipsMethod::Dense);
            let planar = h0(&cloud, threshold, RipsMethod::Planar);
            assert_eq!(planar, dense, "{name}, threshold {threshold}");
        }
    }
}

#[test]
fn the_clouds_exercise_ties_components_and_duplicates() {
    // Guards the test above against clouds that would pass trivially.
    let clouds = clouds();
    let get = |wanted: &str| &clouds.iter().find(|(name, _)| *name == wanted).unwrap().1;
    let square = h0(get("square lattice"), 1.0, RipsMethod::Dense);
    assert_eq!(square.len(), 1600, "1599 bars of length 1 and one essential class");
    assert_eq!(square.iter().filter(|(_, d)| f64::from_bits(*d) == 1.0).count(), 1599);
    let split = h0(get("uniform"), 0.3, RipsMethod::Dense);
    assert!(split.iter().filter(|(_, d)| f64::from_bits(*d).is_infinite()).count() > 100, "many components at 0.3");
    // 1,500 input points, 500 positions: the duplicates leave no bar.
    assert_eq!(h0(get("duplicates"), f64::INFINITY, RipsMethod::Dense).len(), 500);
}

#[test]
fn auto_takes_the_planar_method_only_where_it_applies() {
    let mut rng = Lcg(7);
    let cloud: Vec<[f64; 2]> = (0..2500).map(|_| [40.0 * rng.unit(), 40.0 * rng.unit()]).collect();
    // Above the crossover, H0 alone: the same diagram as both explicit methods.
    assert_eq!(h0(&cloud, 20.0, RipsMethod::Auto), h0(&cloud, 20.0, RipsMethod::Dense));
    // H1 and the torus stay dense under auto, and refuse the planar method by name.
    let with_h1 = RipsOptions { max_dim: 1, method: RipsMethod::Planar, ..RipsOptions::default() };
    let error = rips_persistence(&cloud[..50], &with_h1).unwrap_err();
    assert_eq!(error.to_string(), "method planar does not support H1 (max_dim 1); use method dense");
    let torus = RipsOptions { max_dim: 0, metric: Metric::Torus { half_width: 20.0 }, method: RipsMethod::Planar, ..RipsOptions::default() };
    assert!(matches!(rips_persistence(&cloud[..50], &torus), Err(TopologyError::UnsupportedMethod { what: "the torus metric", .. })));
    let auto_torus = RipsOptions { metric: Metric::Torus { half_width: 20.0 }, ..with_h1.clone() };
    assert!(rips_persistence(&cloud[..50], &RipsOptions { method: RipsMethod::Auto, ..auto_torus }).is_ok());
}

#[test]
fn coordinates_the_triangulation_cannot_take_are_refused_with_the_point_named() {
    let cloud = [[0.0, 0.0], [1.0, 1e-60], [2.0, 0.0]];
    let options = RipsOptions { max_dim: 0, method: RipsMethod::Planar, ..RipsOptions::default() };
    let error = rips_persistence(&cloud, &options).unwrap_err();
    assert!(matches!(error, TopologyError::PlanarCoordinate { index: 1, .. }), "{error:?}");
    assert!(error.to_string().contains("points[1] = (1, 0.000") && error.to_string().ends_with("use method dense"), "{error}");
    // The dense engine takes it.
    assert!(rips_persistence(&cloud, &RipsOptions { method: RipsMethod::Dense, ..options }).is_ok());
}
