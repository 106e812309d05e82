//! The paper's phase behaviour on short runs, measured with classical order parameters.
//!
//! Step counts were chosen by measurement (release runs of 100 cells, seeds 1 and 2, recorded in
//! the comments) so that each criterion holds with a wide margin while the whole file stays at a
//! few seconds in a debug build. Cells are 100 instead of 200, in boxes of the same density.

use celltopo::model::analysis::{cluster_sizes, contact_summary};
use celltopo::model::{Frame, ModelParams, Proliferation, simulate};

/// Box half-width giving the paper's density (200 cells in [-20, 20)², 0.125 per unit area) to 100 cells.
const SPARSE_L: f64 = 14.142_135_623_730_951;
/// Half-width giving the reference code's density (200 cells in [-10, 10)², 0.5) to 100 cells.
const DENSE_L: f64 = 7.071_067_811_865_476;

fn run(half_width: f64, j_bb: f64, j_oo: f64, j_bo: f64, steps: u64, seed: u64) -> Frame {
    let params =
        ModelParams { n_cells: 100, half_width, adhesion: vec![vec![j_bb, j_bo], vec![j_bo, j_oo]], steps, snapshot_every: 0, ..ModelParams::default() };
    simulate(&params, seed, &mut |_| {}).unwrap().frames.pop().unwrap()
}

#[test]
fn weak_adhesion_leaves_cells_dispersed_strong_adhesion_aggregates() {
    // Measured at 100k steps (seeds 1, 2): J = 0.01 gives coordination 0.82–0.90 (ideal gas ≈ 0.8,
    // largest cluster 5–6 cells); J = 0.25 gives 1.9–2.1 and growing. Propulsion (0.005) beats the
    // weak attraction (≤ 6.4e-4) but not the strong one (≤ 0.016).
    let weak = run(SPARSE_L, 0.01, 0.01, 0.01, 100_000, 1);
    let strong = run(SPARSE_L, 0.25, 0.25, 0.25, 100_000, 1);
    let (w, s) = (contact_summary(&weak, SPARSE_L, 1.5), contact_summary(&strong, SPARSE_L, 1.5));
    assert!(w.mean_coordination < 1.3, "weak adhesion coordination {}", w.mean_coordination);
    assert!(s.mean_coordination > 1.5, "strong adhesion coordination {}", s.mean_coordination);
    // Dispersed: most cells in clusters of at most 3.
    let in_small: usize = cluster_sizes(&weak, SPARSE_L, 1.5, None).iter().filter(|&&c| c <= 3).sum();
    assert!(in_small >= 70, "{in_small} of 100 cells in clusters of ≤ 3");
}

#[test]
fn strong_homotypic_zero_heterotypic_adhesion_sorts_the_types() {
    // Measured at 100k steps: heterotypic contact fraction 0.13–0.18 against 0.485 for random
    // mixing, coordination 4.1–4.6 (initially 2.8–2.9).
    let f = run(DENSE_L, 0.25, 0.25, 0.0, 100_000, 2);
    let s = contact_summary(&f, DENSE_L, 1.5);
    assert!(s.heterotypic_fraction < 0.6 * s.random_mixing_fraction, "heterotypic {} vs random {}", s.heterotypic_fraction, s.random_mixing_fraction);
    assert!(s.mean_coordination > 3.6, "coordination {}", s.mean_coordination);
}

#[test]
fn strong_all_round_adhesion_intermixes_the_types() {
    // Measured at 50k steps (seeds 1, 2): heterotypic fraction 0.46–0.51 (random 0.485), one
    // cluster of all 100 cells, coordination 4.0–4.2 (initially 2.8–2.9).
    let f = run(DENSE_L, 0.25, 0.25, 0.25, 50_000, 1);
    let s = contact_summary(&f, DENSE_L, 1.5);
    assert!(s.heterotypic_fraction > 0.85 * s.random_mixing_fraction, "heterotypic {} vs random {}", s.heterotypic_fraction, s.random_mixing_fraction);
    assert!(s.mean_coordination > 3.6, "coordination {}", s.mean_coordination);
    assert!(cluster_sizes(&f, DENSE_L, 1.5, None)[0] >= 90);
}

#[test]
fn contact_inhibited_proliferation_grows_then_stops() {
    // 20 cells in a 10×10 box with a short cycle: the population grows while there is room and
    // (measured, seeds 4 and 5: 20 → 77–80 cells by step 10,000, then flat to step 120,000)
    // contact inhibition (< 4 neighbours within 1.5) caps it far below the hexagonal-packing limit
    // (≈ 115 cells at spacing 1), whatever the exact steady state.
    let params = ModelParams {
        n_cells: 20,
        half_width: 5.0,
        adhesion: vec![vec![0.25, 0.25], vec![0.25, 0.25]],
        steps: 30_000,
        snapshot_every: 10_000,
        proliferation: Some(Proliferation { cycle_steps: 2_000, ..Proliferation::default() }),
        ..ModelParams::default()
    };
    let t = simulate(&params, 4, &mut |_| {}).unwrap();
    let sizes: Vec<usize> = t.frames.iter().map(|f| f.x.len()).collect();
    assert!(sizes.windows(2).all(|w| w[0] <= w[1]), "no cell dies: {sizes:?}");
    assert!(sizes[sizes.len() - 1] >= 40, "population grows: {sizes:?}");
    assert!(sizes[sizes.len() - 1] < 115, "contact inhibition caps growth: {sizes:?}");
    let last = &t.frames[t.frames.len() - 1];
    // Daughters keep the mother's type, so the type counts only grow.
    let first = &t.frames[0];
    for k in 0..2u8 {
        assert!(last.cell_type.iter().filter(|&&c| c == k).count() >= first.cell_type.iter().filter(|&&c| c == k).count());
    }
    // Stable ids: the cells present at step 0 keep their types in later frames.
    assert_eq!(&last.cell_type[..20], &first.cell_type[..]);
}
