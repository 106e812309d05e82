//! The shipped presets in `pipelines/`: each one loads and plans, has the paper's number of
//! simulations, and the promises their comments make hold — the one- and two-replicate presets
//! are exact slices of the full sweep, so a store that ran a smaller one reuses its simulations.

use std::collections::BTreeSet;
use std::path::Path;

use celltopo::config::{Pipeline, SweepPoint};
use celltopo::pipeline::{Graph, Task};
use celltopo::stage::StageKind;

fn graph(preset: &str) -> Graph {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines").join(preset);
    let pipeline = Pipeline::load(&path).unwrap_or_else(|e| panic!("{preset}: {e}"));
    Graph::build(&pipeline).unwrap_or_else(|e| panic!("{preset}: {e}"))
}

/// The keys of every per-simulation task (simulate and what derives from one simulation).
fn per_simulation_keys(graph: &Graph) -> BTreeSet<String> {
    point_keys(graph, |_| true)
}

/// The keys of the per-simulation tasks that `keep` accepts, given each with its sweep point.
fn task_keys(graph: &Graph, keep: impl Fn(&Task, &SweepPoint) -> bool) -> BTreeSet<String> {
    graph.tasks.iter().filter(|t| t.point.is_some_and(|p| keep(t, &graph.pipeline.points[p]))).map(|t| t.key.to_string()).collect()
}

/// The keys of the per-simulation tasks whose sweep point `keep` accepts.
fn point_keys(graph: &Graph, keep: impl Fn(&SweepPoint) -> bool) -> BTreeSet<String> {
    task_keys(graph, |_, point| keep(point))
}

/// The keys of the `simulate` tasks whose sweep point `keep` accepts.
fn simulation_keys(graph: &Graph, keep: impl Fn(&SweepPoint) -> bool) -> BTreeSet<String> {
    task_keys(graph, |task, point| task.stage == StageKind::Simulate && keep(point))
}

fn simulations(graph: &Graph) -> usize {
    graph.tasks.iter().filter(|t| t.stage == StageKind::Simulate).count()
}

#[test]
fn every_preset_has_the_papers_number_of_simulations() {
    // Methods: 8 J values per axis, 3 replicates (512 × 3 = 1,536); the proliferating sweep drops
    // the two lowest values (6³ × 3 = 648).
    for (preset, expected) in [
        ("paper-constant.yaml", 8 * 8 * 8 * 3),
        ("paper-constant-2rep.yaml", 8 * 8 * 8 * 2),
        ("paper-constant-1rep.yaml", 8 * 8 * 8),
        ("paper-constant-1rep-normalised.yaml", 8 * 8 * 8),
        ("paper-proliferation.yaml", 6 * 6 * 6 * 3),
        ("paper-proliferation-1rep.yaml", 6 * 6 * 6),
        ("paper-reference-box.yaml", 8 * 8 * 8 * 3),
        ("box-L20.yaml", 8 * 8 * 4),
        ("box-L10.yaml", 8 * 8 * 4),
        // The authors' scripts: 8 adhesion points × 5 cycle lengths and off; × 5 ratios.
        ("proliferation-rate.yaml", 8 * 6),
        ("population-ratio.yaml", 8 * 5),
        // The box experiment's four slices in three boxes.
        ("domain-size.yaml", 8 * 8 * 4 * 3),
        // The same with proliferation, on the proliferating sweep's grid.
        ("domain-size-proliferation.yaml", 6 * 6 * 4 * 3),
        // The same slices with a third type, at N = 100 and 200.
        ("three-types.yaml", 8 * 8 * 4 * 2),
        // Its baseline: the same points less green.
        ("two-types.yaml", 8 * 8 * 4 * 2),
        // The same types with proliferation, on four slices of the proliferating grid.
        ("three-types-proliferation.yaml", 6 * 6 * 4),
        // One slice run twice as long, analysed at 5,000,000 steps and at the end.
        ("run-length-slice005-at5M.yaml", 8 * 8),
        ("run-length-slice005-final.yaml", 8 * 8),
    ] {
        assert_eq!(simulations(&graph(preset)), expected, "{preset}");
    }
    let shipped = yaml_files("pipelines");
    assert_eq!(shipped.len(), 18, "a preset was added without a check here: {shipped:?}");
}

/// The `.yaml` files directly in `dir` (relative to the crate).
fn yaml_files(dir: &str) -> BTreeSet<String> {
    std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(dir))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|name| name.ends_with(".yaml"))
        .collect()
}

#[test]
fn the_slice_presets_are_slices_of_the_full_sweeps() {
    // Each promises (in its comment) to be part of a full preset, so that running it
    // first and the whole preset later recomputes nothing.
    let reference_box = graph("paper-reference-box.yaml");
    let reference_keys = per_simulation_keys(&reference_box);
    let expected = [
        ("ref-L10-jbo005.yaml", 0.05, 1u32),
        ("ref-L10-jbo013.yaml", 0.13, 1),
        ("ref-L10-jbo000-r2.yaml", 0.0, 2),
        ("ref-L10-jbo005-r2.yaml", 0.05, 2),
        ("ref-L10-jbo013-r2.yaml", 0.13, 2),
    ];
    for (preset, j_bo, replicates) in expected {
        let slice = graph(&format!("slices/{preset}"));
        assert_eq!(simulations(&slice), 8 * 8 * replicates as usize, "{preset}");
        let keys = per_simulation_keys(&slice);
        assert!(keys.is_subset(&reference_keys), "{preset} has simulations paper-reference-box.yaml does not");
        // Exactly the reference sweep's points of that slice and those replicates.
        let wanted = point_keys(&reference_box, |point| point.model.adhesion[0][1] == j_bo && point.replicate < replicates);
        assert_eq!(keys, wanted, "{preset}");
    }
    // The paper's stated box: two of box-L20.yaml's four slices.
    let paper_box = graph("box-L20.yaml");
    let two_slices = graph("slices/L20-jbo005-jbo013.yaml");
    let wanted = point_keys(&paper_box, |point| [0.05, 0.13].contains(&point.model.adhesion[0][1]));
    assert_eq!((simulations(&two_slices), per_simulation_keys(&two_slices)), (8 * 8 * 2, wanted));
    // The proliferating sweep's J_BO = 0.25 slice, replicate 0, in the preset's image variant
    // (every per-simulation task shared) and with raw images (the simulations shared).
    let proliferating = graph("paper-proliferation.yaml");
    let wanted = simulation_keys(&proliferating, |point| point.model.adhesion[0][1] == 0.25 && point.replicate == 0);
    assert_eq!(wanted.len(), 6 * 6);
    for preset in ["proliferation-jbo025.yaml", "proliferation-jbo025-raw.yaml"] {
        assert_eq!(simulation_keys(&graph(&format!("slices/{preset}")), |_| true), wanted, "{preset}");
    }
    assert!(per_simulation_keys(&graph("slices/proliferation-jbo025.yaml")).is_subset(&per_simulation_keys(&proliferating)));
    // Its first replicate whole: every per-simulation task is the preset's replicate 0.
    let first_replicate = point_keys(&proliferating, |point| point.replicate == 0);
    assert_eq!(per_simulation_keys(&graph("paper-proliferation-1rep.yaml")), first_replicate);
    // Its J_BO = 0.05, 0.09 and 0.13 slices, and 0.13 with 0.25, in the preset's image variant:
    // every per-simulation task is the preset's.
    let cuts = [
        ("proliferation-jbo005.yaml", vec![0.05]),
        ("proliferation-jbo009.yaml", vec![0.09]),
        ("proliferation-jbo013.yaml", vec![0.13]),
        ("proliferation-jbo013-025.yaml", vec![0.13, 0.25]),
    ];
    for (preset, slices) in cuts {
        let cut = graph(&format!("slices/{preset}"));
        let wanted = point_keys(&proliferating, |point| slices.contains(&point.model.adhesion[0][1]) && point.replicate == 0);
        assert_eq!((simulations(&cut), per_simulation_keys(&cut)), (6 * 6 * slices.len(), wanted), "{preset}");
    }
    // The domain-size study's L = 20 box at J_BO = 0.05, grown to two replicates.
    let domain = graph("domain-size.yaml");
    let wanted = simulation_keys(&domain, |point| point.model.half_width == 20.0 && point.model.adhesion[0][1] == 0.05);
    let grown = graph("slices/domain-L20-jbo005-r2.yaml");
    let grown_first = simulation_keys(&grown, |point| point.replicate == 0);
    assert_eq!((simulations(&grown), grown_first), (8 * 8 * 2, wanted));
    // The three-type study's baseline is the same points less green; its N = 100 half, and its
    // N = 200 half on J_BO = 0 alone and on J_BO = 0 and 0.05 together, are each exactly their
    // part of three-types.yaml, and each cut's baseline exactly the same part of two-types.yaml
    // (so running a cut and then the whole study recomputes nothing, and the cuts pair as the
    // whole does).
    let three = graph("three-types.yaml");
    let two = graph("two-types.yaml");
    assert_eq!(two.pipeline.points.len(), three.pipeline.points.len());
    for (two_types, three_types) in two.pipeline.points.iter().zip(&three.pipeline.points) {
        assert_eq!((&two_types.coordinates, two_types.replicate), (&three_types.coordinates, three_types.replicate));
        let blue_orange: Vec<Vec<f64>> = three_types.model.adhesion[..2].iter().map(|row| row[..2].to_vec()).collect();
        assert_eq!((&two_types.model.adhesion, &two_types.model.fractions), (&blue_orange, &vec![0.6, 0.4]));
        let less_green = celltopo::model::ModelParams { adhesion: blue_orange, fractions: vec![0.6, 0.4], ..three_types.model.clone() };
        assert_eq!(two_types.model, less_green, "only green differs");
    }
    for (cut, n_cells, j_bo) in [("n100", 100, &[0.0, 0.05, 0.13, 0.25][..]), ("n200-jbo000", 200, &[0.0]), ("n200-jbo000-005", 200, &[0.0, 0.05])] {
        let in_cut = |point: &SweepPoint| point.model.n_cells == n_cells && j_bo.contains(&point.model.adhesion[0][1]);
        for (preset, whole) in [(format!("three-types-{cut}.yaml"), &three), (format!("two-types-{cut}.yaml"), &two)] {
            let slice = graph(&format!("slices/{preset}"));
            assert_eq!((simulations(&slice), per_simulation_keys(&slice)), (8 * 8 * j_bo.len(), point_keys(whole, in_cut)), "{preset}");
        }
    }
    // The three-type proliferating study grows as the proliferating sweep does, in its box, and
    // has three-types.yaml's types; its J_BO = 0.25 slice is a cut of it.
    let growing_three = graph("three-types-proliferation.yaml");
    let (grown, typed) = (&proliferating.pipeline.points[0].model, &three.pipeline.points[0].model);
    for point in &growing_three.pipeline.points {
        let m = &point.model;
        assert_eq!(
            (&m.proliferation, m.half_width, m.edge_margin, m.steps, m.n_cells),
            (&grown.proliferation, grown.half_width, grown.edge_margin, grown.steps, 200)
        );
        assert_eq!(
            (&m.fractions, &m.adhesion[2], m.adhesion[0][2], m.adhesion[1][2]),
            (&typed.fractions, &typed.adhesion[2], typed.adhesion[0][2], typed.adhesion[1][2])
        );
    }
    let cut = graph("slices/three-types-proliferation-jbo025.yaml");
    let wanted = point_keys(&growing_three, |point| point.model.adhesion[0][1] == 0.25);
    assert_eq!((simulations(&cut), per_simulation_keys(&cut)), (6 * 6, wanted));
    let shipped = yaml_files("pipelines/slices");
    // Besides `expected`: L20, the two proliferating J_BO = 0.25 variants, the four other
    // proliferating cuts, the domain-size one, the three-type cuts with their baselines (6) and
    // the three-type proliferating one.
    assert_eq!(shipped.len(), expected.len() + 15, "a slice preset was added without a check here: {shipped:?}");
}

#[test]
fn smaller_constant_presets_are_slices_of_the_full_sweep() {
    let full = per_simulation_keys(&graph("paper-constant.yaml"));
    let two = per_simulation_keys(&graph("paper-constant-2rep.yaml"));
    let one = per_simulation_keys(&graph("paper-constant-1rep.yaml"));
    let normalised = per_simulation_keys(&graph("paper-constant-1rep-normalised.yaml"));
    assert!(one.is_subset(&two) && two.is_subset(&full));
    assert_eq!((one.len() * 2, one.len() * 3), (two.len(), full.len()));
    // The normalised variant changes only the analysis: its per-simulation work is the same.
    assert_eq!(normalised, one);
    // A different box is a different sweep: nothing is shared.
    let reference_box = per_simulation_keys(&graph("paper-reference-box.yaml"));
    assert!(reference_box.is_disjoint(&full));
    // The box experiment's two presets are four J_BO slices of replicate 0 of each box's sweep.
    assert!(per_simulation_keys(&graph("box-L20.yaml")).is_subset(&one));
    assert!(per_simulation_keys(&graph("box-L10.yaml")).is_subset(&reference_box));
    // The default pipeline (the README's main job) is the J_BO = 0 slice of the authors' box.
    let default = Pipeline::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.yaml")).unwrap();
    let default = per_simulation_keys(&Graph::build(&default).unwrap());
    assert_eq!(default.len(), 64 * 8, "64 simulations, 8 per-simulation tasks each (spatialstats the eighth)");
    assert!(default.is_subset(&reference_box));
    // The domain-size study's L = 10 box is box-L10.yaml's 256 simulations.
    let domain = graph("domain-size.yaml");
    let at_l10 = point_keys(&domain, |point| point.model.half_width == 10.0);
    assert_eq!(at_l10, per_simulation_keys(&graph("box-L10.yaml")));
    // With proliferation, the L = 10 box is replicate 0 of four slices of the proliferating sweep.
    let growing = graph("domain-size-proliferation.yaml");
    let growing_at_l10 = point_keys(&growing, |point| point.model.half_width == 10.0);
    assert_eq!(growing_at_l10.len(), 6 * 6 * 4 * 8, "144 simulations, 8 per-simulation tasks each");
    assert!(growing_at_l10.is_subset(&per_simulation_keys(&graph("paper-proliferation.yaml"))));
}

#[test]
fn the_run_length_presets_share_their_simulations_and_nothing_after() {
    // Their comment's promise: one set of 10,000,000-step runs, two analysed frames.
    let (at_5m, last) = (graph("run-length-slice005-at5M.yaml"), graph("run-length-slice005-final.yaml"));
    let keys = |graph: &Graph, simulate: bool| -> BTreeSet<String> {
        graph.tasks.iter().filter(|t| t.point.is_some() && (t.stage == StageKind::Simulate) == simulate).map(|t| t.key.to_string()).collect()
    };
    assert_eq!(keys(&at_5m, true), keys(&last, true));
    assert_eq!(keys(&at_5m, true).len(), 64);
    // Everything derived from the analysed frame differs; the steady test (every frame) and the
    // phase annotator (always the final frame) are shared.
    let frame_free = |graph: &Graph| -> BTreeSet<String> {
        graph.tasks.iter().filter(|t| matches!(t.stage, StageKind::Steady | StageKind::Phases)).map(|t| t.key.to_string()).collect()
    };
    let (derived_5m, derived_last) = (keys(&at_5m, false), keys(&last, false));
    assert_eq!(frame_free(&at_5m).len(), 128);
    assert_eq!(derived_5m.intersection(&derived_last).cloned().collect::<BTreeSet<_>>(), frame_free(&at_5m));
}

#[test]
fn the_authors_side_studies_expand_as_their_scripts_list_them() {
    // parameter_sweep_proliferate.py: every adhesion point once without proliferation and once
    // per cycle length 0.008…0.064 × 5,000,000 steps; N = 100 in the L = 10 box.
    let rate = Pipeline::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/proliferation-rate.yaml")).unwrap();
    let mut per_point: std::collections::BTreeMap<String, Vec<Option<u64>>> = Default::default();
    for point in &rate.points {
        assert_eq!((point.model.n_cells, point.model.half_width), (100, 10.0));
        per_point.entry(format!("{:?}", point.model.adhesion)).or_default().push(point.model.proliferation.as_ref().map(|p| p.cycle_steps));
    }
    assert_eq!(per_point.len(), 8);
    let expected: Vec<Option<u64>> = [None].into_iter().chain([0.008, 0.012, 0.016, 0.032, 0.064].map(|r: f64| Some((r * 5e6).round() as u64))).collect();
    assert!(per_point.values().all(|cycles| *cycles == expected), "{per_point:?}");
    // parameter_sweep_ratios.py: orange ("red") shares 0.1…0.9 at each point, N = 200.
    let ratio = Pipeline::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/population-ratio.yaml")).unwrap();
    let orange: BTreeSet<String> = ratio.points.iter().map(|p| format!("{}", p.model.fractions[1])).collect();
    assert_eq!(orange, ["0.1", "0.25", "0.5", "0.75", "0.9"].map(String::from).into());
    assert!(ratio.points.iter().all(|p| p.model.n_cells == 200 && p.model.proliferation.is_none()));
    // sim 36 of the scripts' numbering (i = 3, j = 4, k = 0): J_BB 0.09, J_BO 0.13, J_OO 0.
    assert!(ratio.points.iter().any(|p| p.model.adhesion == vec![vec![0.09, 0.13], vec![0.13, 0.0]]));
}
