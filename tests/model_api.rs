//! Public API of `celltopo::model`: validation, frame schedule, determinism, serde.

use celltopo::model::{ModelError, ModelParams, Proliferation, simulate};

fn small() -> ModelParams {
    ModelParams { n_cells: 60, half_width: 8.0, steps: 3_000, snapshot_every: 1_000, ..ModelParams::default() }
}

fn invalid_field(params: &ModelParams) -> String {
    match params.validate() {
        Err(ModelError::Invalid { field, .. }) => field,
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn defaults_are_the_papers_values() {
    let p = ModelParams::default();
    assert_eq!((p.n_cells, p.half_width, p.fractions.clone()), (200, 20.0, vec![0.6, 0.4]));
    assert_eq!((p.dt, p.eta, p.r_max), (0.02, 1.0, 1.5));
    assert_eq!((p.attraction_length, p.repulsion_length, p.repulsion_ratio, p.propulsion), (14.0, 0.5, 0.25, 0.005));
    assert_eq!((p.repolarisation_interval, p.initial_timer_max, p.min_separation), (2_500, 2_000, 1.0));
    assert_eq!((p.steps, p.snapshot_every, p.proliferation.clone()), (5_000_000, 50_000, None));
    let q = Proliferation::default();
    assert_eq!((q.cycle_steps, q.initial_phase_max, q.max_neighbours, q.neighbour_radius, q.daughter_offset), (80_000, 0.8, 4, 1.5, 0.2));
    let r = ModelParams::reference_code();
    assert_eq!((r.half_width, r.edge_margin), (10.0, 1.6));
    p.validate().unwrap();
    r.validate().unwrap();
}

#[test]
fn validation_names_the_field() {
    let cases: Vec<(ModelParams, &str)> = vec![
        (ModelParams { n_cells: 0, ..small() }, "n_cells"),
        (ModelParams { half_width: f64::NAN, ..small() }, "half_width"),
        (ModelParams { fractions: vec![0.6, 0.3], ..small() }, "fractions"),
        (ModelParams { fractions: vec![], adhesion: vec![], ..small() }, "fractions"),
        (ModelParams { fractions: vec![1.2, -0.2], ..small() }, "fractions[1]"),
        (ModelParams { adhesion: vec![vec![0.1, 0.2], vec![0.3, 0.1]], ..small() }, "adhesion[1][0]"),
        (ModelParams { adhesion: vec![vec![0.1, -0.2], vec![-0.2, 0.1]], ..small() }, "adhesion[0][1]"),
        (ModelParams { adhesion: vec![vec![0.1, 0.0]], ..small() }, "adhesion"),
        (ModelParams { adhesion: vec![vec![0.1], vec![0.0, 0.1]], ..small() }, "adhesion[0]"),
        (ModelParams { dt: 0.0, ..small() }, "dt"),
        (ModelParams { eta: -1.0, ..small() }, "eta"),
        (ModelParams { r_max: 9.0, ..small() }, "r_max"),
        (ModelParams { attraction_length: f64::INFINITY, ..small() }, "attraction_length"),
        (ModelParams { repulsion_length: 0.0, ..small() }, "repulsion_length"),
        (ModelParams { repulsion_ratio: -0.1, ..small() }, "repulsion_ratio"),
        (ModelParams { propulsion: f64::NAN, ..small() }, "propulsion"),
        (ModelParams { repolarisation_interval: 0, ..small() }, "repolarisation_interval"),
        (ModelParams { initial_timer_max: 2_500, ..small() }, "initial_timer_max"),
        (ModelParams { min_separation: -1.0, ..small() }, "min_separation"),
        (ModelParams { edge_margin: 8.0, ..small() }, "edge_margin"),
        (ModelParams { proliferation: Some(Proliferation { cycle_steps: 0, ..Proliferation::default() }), ..small() }, "proliferation.cycle_steps"),
        (
            ModelParams { proliferation: Some(Proliferation { initial_phase_max: 1.5, ..Proliferation::default() }), ..small() },
            "proliferation.initial_phase_max",
        ),
        (ModelParams { proliferation: Some(Proliferation { neighbour_radius: 0.0, ..Proliferation::default() }), ..small() }, "proliferation.neighbour_radius"),
        (ModelParams { proliferation: Some(Proliferation { daughter_offset: -0.1, ..Proliferation::default() }), ..small() }, "proliferation.daughter_offset"),
        (ModelParams { proliferation: Some(Proliferation { max_cells: 10, ..Proliferation::default() }), ..small() }, "n_cells"),
    ];
    for (params, field) in cases {
        assert_eq!(invalid_field(&params), field);
        // simulate validates before any work.
        assert!(matches!(simulate(&params, 1, &mut |_| {}), Err(ModelError::Invalid { .. })));
    }
    let message = ModelParams { dt: -0.5, ..small() }.validate().unwrap_err().to_string();
    assert!(message.contains("dt") && message.contains("-0.5") && message.contains("> 0"), "{message}");
}

#[test]
fn placement_failure_is_a_clear_error() {
    // 400 unit-spaced cells fit a 20 × 20 box hexagonally (up to 461) but not by random
    // placement, which jams near 0.547 × 400 / (π/4) ≈ 278 cells.
    let params = ModelParams { n_cells: 400, half_width: 10.0, ..small() };
    let message = simulate(&params, 1, &mut |_| {}).unwrap_err().to_string();
    assert!(message.contains("400 cells") && message.contains("[-10, 10)"), "{message}");
}

#[test]
fn more_cells_than_the_box_can_hold_are_refused_before_any_work() {
    // π/(2√3) × 20² / (π/4) = 461.9: the hexagonal packing of unit-spaced cells in a 20 × 20 box.
    let params = ModelParams { n_cells: 2_000, half_width: 10.0, ..small() };
    let message = params.validate().unwrap_err().to_string();
    assert!(message.contains("`n_cells` = 2000") && message.contains("<= 461"), "{message}");
}

#[test]
fn frame_schedule_progress_and_wrapping() {
    let mut reported = Vec::new();
    let params = ModelParams { steps: 25_000, snapshot_every: 10_000, ..small() };
    let t = simulate(&params, 5, &mut |s| reported.push(s)).unwrap();
    assert_eq!(t.frames.iter().map(|f| f.step).collect::<Vec<_>>(), vec![0, 10_000, 20_000, 25_000]);
    assert_eq!(reported, vec![10_000, 20_000, 25_000]);
    for f in &t.frames {
        assert_eq!((f.x.len(), f.y.len(), f.cell_type.len()), (60, 60, 60));
        assert!(f.x.iter().chain(&f.y).all(|v| (-8.0..8.0).contains(v)));
        // 60 % / 40 % of 60 cells exactly.
        assert_eq!(f.cell_type.iter().filter(|&&t| t == 0).count(), 36);
    }
    let final_only = simulate(&ModelParams { snapshot_every: 0, ..params }, 5, &mut |_| {}).unwrap();
    assert_eq!(final_only.frames.len(), 1);
    assert_eq!(final_only.frames[0], t.frames[3], "the snapshot schedule does not change the physics");
}

#[test]
fn initial_frame_satisfies_the_placement_rules() {
    let t = simulate(&ModelParams { steps: 0, ..ModelParams::reference_code() }, 9, &mut |_| {}).unwrap();
    let f = &t.frames[0];
    assert_eq!(f.step, 0);
    assert_eq!(f.cell_type.iter().filter(|&&t| t == 1).count(), 80);
    for i in 0..200 {
        assert!(f.x[i].abs() <= 10.0 - 1.6 && f.y[i].abs() <= 10.0 - 1.6);
        for j in 0..i {
            let dx = (f.x[i] - f.x[j]).abs().min(20.0 - (f.x[i] - f.x[j]).abs());
            let dy = (f.y[i] - f.y[j]).abs().min(20.0 - (f.y[i] - f.y[j]).abs());
            assert!(dx * dx + dy * dy >= 1.0);
        }
    }
}

#[test]
fn same_seed_same_bits_on_any_thread_and_different_seeds_differ() {
    let params = ModelParams { adhesion: vec![vec![0.25, 0.1], vec![0.1, 0.25]], ..small() };
    let reference = simulate(&params, 11, &mut |_| {}).unwrap();
    let threads: Vec<_> = (0..2)
        .map(|_| {
            let p = params.clone();
            std::thread::spawn(move || simulate(&p, 11, &mut |_| {}).unwrap())
        })
        .collect();
    for handle in threads {
        let other = handle.join().unwrap();
        for (a, b) in reference.frames.iter().zip(&other.frames) {
            assert_eq!(a.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
            assert_eq!(a.y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.y.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        }
    }
    let different = simulate(&params, 12, &mut |_| {}).unwrap();
    assert_ne!(reference.frames[0].x, different.frames[0].x);
}

#[test]
fn three_types_and_serde_round_trip() {
    let json = r#"{"n_cells": 50, "half_width": 8.0, "fractions": [0.5, 0.3, 0.2],
        "adhesion": [[0.2, 0.0, 0.1], [0.0, 0.2, 0.0], [0.1, 0.0, 0.2]], "steps": 500, "snapshot_every": 0,
        "proliferation": {"cycle_steps": 2000}}"#;
    let params: ModelParams = serde_json::from_str(json).unwrap();
    assert_eq!(params.proliferation.as_ref().unwrap().max_neighbours, 4, "unset fields take their defaults");
    let t = simulate(&params, 2, &mut |_| {}).unwrap();
    let counts: Vec<usize> = (0..3).map(|k| t.frames[0].cell_type.iter().filter(|&&c| c == k).count()).collect();
    assert!(counts[0] >= 25 && counts[1] >= 15 && counts[2] >= 10, "{counts:?}");
    let back: ModelParams = serde_json::from_str(&serde_json::to_string(&params).unwrap()).unwrap();
    assert_eq!(back, params);
    assert!(serde_json::from_str::<ModelParams>(r#"{"n_cell": 3}"#).is_err(), "unknown fields are rejected");
}

#[test]
fn runaway_positions_are_an_error_not_nan_frames() {
    // Δt/η overflows to infinity although both are finite and positive: the first move sends the
    // cells to ±∞, an infinitely long step.
    let params = ModelParams { eta: 1e-310, ..small() };
    assert!(matches!(simulate(&params, 1, &mut |_| {}), Err(ModelError::Unstable { step: 1, moved, .. }) if moved.is_infinite()));
}

#[test]
fn an_unstable_integration_is_an_error_that_names_dt() {
    // Adhesion 1e300 (finite, so valid): pair forces of ~1e298 throw cells ~1e296 in the first
    // step. Before the check the run published positions near 1e281 in a box of half-width 8.
    let params = ModelParams { adhesion: vec![vec![1e300, 0.0], vec![0.0, 0.01]], ..small() };
    match simulate(&params, 1, &mut |_| {}) {
        Err(ModelError::Unstable { step: 1, moved, limit, dt, .. }) => {
            assert!(moved > 1e200, "{moved}");
            // Half the Verlet skin of 0.1.
            assert_eq!((limit, dt), (0.05, 0.02));
        }
        other => panic!("expected Unstable at step 1, got {other:?}"),
    }
    // dt = 20 (1,000 × the paper's): self-propulsion alone (0.005) moves a cell 20 × 0.005 = 0.1
    // per step, twice the bound.
    let params = ModelParams { dt: 20.0, ..small() };
    let error = simulate(&params, 1, &mut |_| {}).unwrap_err();
    assert!(matches!(error, ModelError::Unstable { step: 1, .. }), "{error:?}");
    assert!(error.to_string().contains("Lower dt (now 20)"), "{error}");
    // dt = 2 (100 ×) moves cells 0.01 per step from propulsion: within the bound, so it runs.
    assert!(simulate(&ModelParams { dt: 2.0, steps: 200, ..small() }, 1, &mut |_| {}).is_ok());
}

#[test]
fn a_run_storing_more_positions_than_the_memory_budget_is_refused_before_any_work() {
    use celltopo::model::MAX_STORED_POSITIONS;
    assert_eq!(MAX_STORED_POSITIONS, 25_000_000);
    // 10^15 steps with the paper's 50,000-step snapshots: 2·10^10 + 1 frames of 200 cells.
    let params = ModelParams { steps: 10u64.pow(15), ..ModelParams::default() };
    match params.validate() {
        Err(error @ ModelError::Invalid { .. }) => {
            let text = error.to_string();
            assert!(text.contains("`snapshot_every` = 50000") && text.contains("would store 4000000000200"), "{text}");
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
    // The budget holds 25,000,000 / 200 = 125,000 frames: step 0 and 124,999 multiples fit, one
    // more does not.
    let at = |multiples: u64| ModelParams { steps: 50_000 * multiples, ..ModelParams::default() };
    assert_eq!(at(124_999).recorded_frames(), 125_000);
    assert!(at(124_999).validate().is_ok());
    assert_eq!(invalid_field(&at(125_000)), "snapshot_every");
    // Only the final frame: the same run length stores one frame and is allowed.
    assert!(ModelParams { steps: 10u64.pow(15), snapshot_every: 0, ..ModelParams::default() }.validate().is_ok());
    // With proliferation the population can grow to max_cells, so that is what is counted.
    let growing =
        ModelParams { steps: 50_000 * 1_250, proliferation: Some(Proliferation { max_cells: 20_000, ..Proliferation::default() }), ..ModelParams::default() };
    assert_eq!(invalid_field(&growing), "snapshot_every");
}

#[test]
fn kernels_are_selectable_and_agree() {
    use celltopo::model::Engine;
    use celltopo::model::kernel::KernelKind;
    let params = ModelParams { half_width: 5.0, adhesion: vec![vec![0.25, 0.1], vec![0.1, 0.2]], ..small() };
    let mut scalar = Engine::new(&params, 3).unwrap();
    scalar.set_kernel(KernelKind::Scalar).unwrap();
    scalar.advance(2_000).unwrap();
    #[cfg(target_arch = "x86_64")]
    let avx2 = std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let avx2 = false;
    if avx2 {
        let mut simd = Engine::new(&params, 3).unwrap();
        simd.set_kernel(KernelKind::Avx2).unwrap();
        simd.advance(2_000).unwrap();
        assert_eq!(scalar.frame().unwrap(), simd.frame().unwrap(), "bit-identical trajectories");
    } else {
        assert!(scalar.set_kernel(KernelKind::Avx2).is_err());
    }
}
