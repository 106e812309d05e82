//! celltopo's engine against LAMMPS (an independent integrator of the same model), from the
//! fixture written by `tests/fixtures/model/make_fixtures.py`: 400 steps from the same initial
//! state, before any repolarisation, so both runs are the same deterministic ODE.

use celltopo::model::{ModelParams, simulate};

#[derive(serde::Deserialize)]
struct Reference {
    steps: u64,
    cases: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    half_width: f64,
    adhesion: Vec<Vec<f64>>,
    seed: u64,
    x0: Vec<f64>,
    y0: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
}

#[test]
fn four_hundred_steps_match_lammps() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/model/lammps_reference.json")).unwrap();
    let reference: Reference = serde_json::from_str(&text).unwrap();
    for case in &reference.cases {
        let params = ModelParams {
            half_width: case.half_width,
            adhesion: case.adhesion.clone(),
            steps: reference.steps,
            snapshot_every: reference.steps,
            ..ModelParams::default()
        };
        let t = simulate(&params, case.seed, &mut |_| {}).unwrap();
        let (start, end) = (&t.frames[0], &t.frames[1]);
        // Within 1e-12, not bit-exact, so the test does not depend on serde_json's float_roundtrip feature.
        let same_start = start.x.iter().zip(&case.x0).chain(start.y.iter().zip(&case.y0)).all(|(a, b)| (a - b).abs() < 1e-12);
        assert!(same_start && start.x.len() == case.x0.len(), "{}: the initial state (seeded placement) changed; regenerate the fixture", case.name);
        let width = 2.0 * case.half_width;
        let periodic = |d: f64| d - width * (d / width).round();
        let mut worst: f64 = 0.0;
        let mut moved: f64 = 0.0;
        for i in 0..case.x.len() {
            worst = worst.max(periodic(end.x[i] - case.x[i]).abs()).max(periodic(end.y[i] - case.y[i]).abs());
            moved = moved.max(periodic(end.x[i] - start.x[i]).abs());
        }
        // LAMMPS interpolates a 20,000-point table linearly (≈ 1e-8 relative force error); the
        // measured difference is ~3e-10 against displacements of ~0.1.
        assert!(worst < 1e-8, "{}: largest difference from LAMMPS {worst:e}", case.name);
        assert!(moved > 0.05, "{}: the cells must actually move ({moved})", case.name);
    }
}
