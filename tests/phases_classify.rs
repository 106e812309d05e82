//! Hand-built configurations with the phase the paper's description gives them.

use crate::phases_support::*;
use celltopo::phases::{Phase, PhaseParams, classify, measure};

const L: f64 = 20.0;

fn phase_of(frame: &Frame) -> (Phase, String) {
    phase_from(frame, None)
}

/// The phase of a frame of a run that started with this blue share (`None`: constant population).
fn phase_from(frame: &Frame, starting_blue_share: Option<f64>) -> (Phase, String) {
    let params = PhaseParams::default();
    let m = measure(&frame.points, &frame.types, L, &params).expect("valid frame");
    let c = classify(&m, &params, starting_blue_share);
    (c.phase, c.reason)
}

fn assert_phase(frame: &Frame, expected: Phase) {
    let (phase, reason) = phase_of(frame);
    assert_eq!(phase, expected, "reason: {reason}");
}

#[test]
fn uniformly_dispersed_cells_at_low_density_are_i() {
    // 120 blue and 80 orange on a 2.5-spaced grid: no cell within 1.5 of another.
    let mut f = Frame::default();
    for k in 0..200 {
        let t = if k % 5 < 3 { BLUE } else { ORANGE };
        dispersed(&mut f, [-19.0 + 2.5 * (k % 15) as f64, -19.0 + 2.5 * (k / 15) as f64], 1.0, 1, 1, t);
    }
    assert_phase(&f, Phase::I);
}

/// Clusters of `t` (hexagonal discs of radius 2.5: 19 cells each) at four spots, plus the other
/// type dispersed in the remaining half of the box.
fn clusters_plus_dispersed(t: u8) -> Frame {
    let other = 1 - t;
    let mut f = Frame::default();
    for c in [[-12.0, -12.0], [-12.0, -4.0], [-4.0, -12.0], [-4.0, -4.0]] {
        hex_cluster(&mut f, c, 2.5, |_, _| t);
    }
    dispersed(&mut f, [2.0, -18.0], 2.5, 7, 60, other);
    f
}

#[test]
fn blue_clusters_with_dispersed_orange_are_ii() {
    assert_phase(&clusters_plus_dispersed(BLUE), Phase::Ii);
}

#[test]
fn orange_clusters_with_dispersed_blue_are_iii() {
    assert_phase(&clusters_plus_dispersed(ORANGE), Phase::Iii);
}

#[test]
fn separate_blue_and_orange_clusters_are_iv() {
    let mut f = Frame::default();
    hex_cluster(&mut f, [-10.0, -10.0], 6.0, |_, _| BLUE);
    hex_cluster(&mut f, [10.0, 10.0], 5.0, |_, _| ORANGE);
    // Two stray cells of the other type on each cluster's edge do not make it mixed.
    f.push([-10.0 + 7.0, -10.0], ORANGE);
    f.push([10.0 - 6.0, 10.0], BLUE);
    assert_phase(&f, Phase::Iv);
}

/// One hexagonal cluster (≈ 200 cells) of randomly intermixed types, 60 % blue on average.
fn random_cluster(seed: u64) -> Frame {
    let mut f = Frame::default();
    let mut rng = Lcg(seed);
    hex_cluster(&mut f, [0.0, 0.0], 7.5, |_, _| if rng.next_f64() < 0.6 { BLUE } else { ORANGE });
    f
}

#[test]
fn one_cluster_of_randomly_intermixed_types_is_v() {
    for seed in 1..=10 {
        assert_phase(&random_cluster(seed), Phase::V);
    }
}

#[test]
fn an_intermixed_cluster_whose_composition_moved_is_xiv_or_xv_with_proliferation_only() {
    // The same random clusters (blue share 0.6 ± 0.035 each), from three starting shares.
    // Started at 0.35, blue has gained ≈ 0.25 ≥ 0.15: "more blue cells than orange cells"
    // (xiv); started at 0.85, orange has (xv); started at 0.6, nothing moved (v); and a constant
    // population, whose composition cannot move, stays v whatever its share.
    for seed in 1..=10 {
        let f = random_cluster(seed);
        for (start, expected) in [(Some(0.35), Phase::Xiv), (Some(0.85), Phase::Xv), (Some(0.6), Phase::V), (None, Phase::V)] {
            let (phase, reason) = phase_from(&f, start);
            assert_eq!(phase, expected, "seed {seed}, starting share {start:?}: {reason}");
        }
    }
}

#[test]
fn alternating_single_cell_stripes_are_vi() {
    // Alternate lattice rows: every cell has 2 same-type and 4 other-type neighbours.
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 7.5, |_, j| if j.rem_euclid(2) == 0 { BLUE } else { ORANGE });
    assert_phase(&f, Phase::Vi);
}

#[test]
fn two_cell_stripes_are_vi_and_four_cell_fingers_are_xii() {
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 7.5, |_, j| if j.rem_euclid(4) < 2 { BLUE } else { ORANGE });
    assert_phase(&f, Phase::Vi);
    let mut g = Frame::default();
    hex_cluster(&mut g, [0.0, 0.0], 7.5, |_, j| if j.rem_euclid(8) < 4 { BLUE } else { ORANGE });
    // Four rows thick: elongated, but half the cells have no contact with the other type.
    assert_phase(&g, Phase::Xii);
}

#[test]
fn orange_core_with_blue_shell_is_ix() {
    // 40 % of a disc's area inside radius R·√0.4 is orange: "core of orange cells".
    let radius = 7.5;
    let core = radius * 0.4f64.sqrt();
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], radius, |i, j| {
        let p = hex_site([0.0, 0.0], 1.0, i, j);
        if (p[0] * p[0] + p[1] * p[1]).sqrt() <= core { ORANGE } else { BLUE }
    });
    assert_phase(&f, Phase::Ix);
}

#[test]
fn blue_core_with_orange_shell_is_not_ix() {
    let radius = 7.5;
    let core = radius * 0.6f64.sqrt();
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], radius, |i, j| {
        let p = hex_site([0.0, 0.0], 1.0, i, j);
        if (p[0] * p[0] + p[1] * p[1]).sqrt() <= core { BLUE } else { ORANGE }
    });
    assert_ne!(phase_of(&f).0, Phase::Ix);
}

/// √3×√3 sublattice: sites with (i − j) ≡ 0 (mod 3) are a third of the lattice, none adjacent.
fn sublattice(i: i32, j: i32) -> bool {
    (i - j).rem_euclid(3) == 0
}

#[test]
fn single_orange_cells_in_a_packed_blue_lattice_are_xi() {
    // "orange cells dispersed in a hexagonal configuration, surrounded by tightly packed blue".
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 7.5, |i, j| if sublattice(i, j) { ORANGE } else { BLUE });
    assert_phase(&f, Phase::Xi);
}

#[test]
fn single_blue_cells_in_an_orange_lattice_are_viii() {
    // The mirror: "blue cells dispersed in a hexagonal configuration, surrounded by orange".
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 7.5, |i, j| if sublattice(i, j) { BLUE } else { ORANGE });
    assert_phase(&f, Phase::Viii);
}

/// Orange triangles (sites (4a, 4b), (4a + 1, 4b), (4a, 4b + 1)) in a blue hexagonal patch of
/// lattice spacing `spacing`: neighbouring triangles are 3 sites apart, beyond the contact
/// distance for any spacing > 0.5, so each triangle is one orange domain.
fn triangles_in_blue(spacing: f64) -> Frame {
    let triangle = |i: i32, j: i32| {
        let (a, b) = (i.rem_euclid(4), j.rem_euclid(4));
        (a, b) == (0, 0) || (a, b) == (1, 0) || (a, b) == (0, 1)
    };
    let mut f = Frame::default();
    for (i, j) in hex_disc(9.5 / spacing) {
        let t = if triangle(i, j) { ORANGE } else { BLUE };
        f.push(hex_site([0.0, 0.0], spacing, i, j), t);
    }
    f
}

#[test]
fn orange_triangles_in_a_compressed_blue_lattice_are_x() {
    // "tightly packed orange hexagonal arrays/spots surrounded by tightly packed blue cells":
    // at spacing 0.78 the second shell (1.35) is inside the contact distance: 12 contacts per
    // interior cell, above the 6 of an uncompressed packing.
    assert_phase(&triangles_in_blue(0.78), Phase::X);
}

#[test]
fn orange_triangles_in_an_uncompressed_blue_lattice_are_vii() {
    // "spots of orange cells ... surrounded by (slightly sparser) blue cells": spacing 1.0.
    assert_phase(&triangles_in_blue(1.0), Phase::Vii);
}

#[test]
fn stacks_of_orange_cells_on_single_sites_are_xi() {
    // A type with J = 0 does not repel itself: three orange cells stacked within 0.1 of each
    // √3×√3 sublattice site still look like one dispersed orange cell.
    let mut f = Frame::default();
    for (i, j) in hex_disc(7.5) {
        let p = hex_site([0.0, 0.0], 1.0, i, j);
        if sublattice(i, j) {
            for d in [[0.0, 0.0], [0.08, 0.0], [0.0, 0.08]] {
                f.push([p[0] + d[0], p[1] + d[1]], ORANGE);
            }
        } else {
            f.push(p, BLUE);
        }
    }
    assert_phase(&f, Phase::Xi);
}

#[test]
fn labels_are_the_papers_roman_numerals() {
    let expected = ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii", "xiii", "xiv", "xv"];
    let ours: Vec<&str> = Phase::ALL.iter().map(|p| p.as_str()).collect();
    assert_eq!(ours, expected);
    for p in Phase::ALL {
        assert_eq!(Phase::parse(p.as_str()), Some(p));
        assert_eq!(serde_json::to_string(&p).unwrap(), format!("\"{}\"", p.as_str()));
    }
    assert_eq!(Phase::parse("xvi"), None);
}
