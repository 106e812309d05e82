//! Each measure against a hand calculation, periodic-boundary invariance, and input errors.

use crate::phases_support::*;
use celltopo::phases::{Measures, PhaseParams, PhasesError, measure};

const L: f64 = 20.0;

fn measured(frame: &Frame) -> Measures {
    measure(&frame.points, &frame.types, L, &PhaseParams::default()).expect("valid frame")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn heterotypic_fraction_of_a_chain_by_hand() {
    // B O B B in a row at spacing 1: contacts B-O, O-B, B-B (the 2-apart pairs are beyond 1.5).
    let mut f = Frame::default();
    for (k, t) in [BLUE, ORANGE, BLUE, BLUE].into_iter().enumerate() {
        f.push([k as f64, 0.0], t);
    }
    let m = measured(&f);
    assert_eq!(m.contacts, 3);
    assert!(close(m.heterotypic_fraction, 2.0 / 3.0));
    // h0 = 1 − (3·2 + 1·0)/(4·3) = 1/2, so the index is 1 − (2/3)/(1/2) = −1/3.
    assert!(close(m.random_heterotypic_fraction, 0.5));
    assert!(close(m.segregation, -1.0 / 3.0));
    // Only one orange cell: the chain is a cluster but not a mixed one (needs 3 of each).
    assert_eq!((m.clusters, m.mixed_clusters), (1, 0));
    assert!(close(m.blue_clustered, 1.0) && close(m.orange_clustered, 1.0));
    // Blue same-type components: {0} and {2, 3}: none reaches 3 cells.
    assert!(close(m.blue_self_clustered, 0.0));
}

#[test]
fn heterotypic_fraction_of_a_hexagonal_patch_by_hand() {
    // A centre orange cell and its 6 blue neighbours at distance 1 (ring neighbours are 1 apart
    // too): 6 spokes (heterotypic) + 6 ring contacts (blue-blue) = 12 contacts, h = 1/2.
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 1.0, |i, j| if (i, j) == (0, 0) { ORANGE } else { BLUE });
    let m = measured(&f);
    assert_eq!(m.contacts, 12);
    assert!(close(m.heterotypic_fraction, 0.5));
    // h0 = 1 − 6·5/(7·6) = 2/7.
    assert!(close(m.random_heterotypic_fraction, 2.0 / 7.0));
    assert!(close(m.segregation, 1.0 - 0.5 / (2.0 / 7.0)));
}

#[test]
fn contacts_use_the_minimum_image_across_the_boundary() {
    // x = L − 0.4 and x = −L + 0.5 are 0.9 apart through the boundary.
    let mut f = Frame::default();
    f.push([L - 0.4, 0.0], BLUE);
    f.push([-L + 0.5, 0.0], BLUE);
    f.push([-L + 1.5, 0.0], BLUE);
    let m = measured(&f);
    assert_eq!(m.contacts, 2);
    assert_eq!(m.clusters, 1);
    assert!(close(m.blue_self_clustered, 1.0));
}

/// 7 orange cells (centre + first ring) inside 12 blue (second ring: 6 at distance 2, 6 at √3).
fn core_shell() -> Frame {
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 2.0, |i, j| {
        let p = hex_site([0.0, 0.0], 1.0, i, j);
        if p[0] * p[0] + p[1] * p[1] <= 1.0 + 1e-9 { ORANGE } else { BLUE }
    });
    f
}

#[test]
fn radial_segregation_of_a_core_shell_patch_by_hand() {
    let f = core_shell();
    assert_eq!(f.points.len(), 19);
    let m = measured(&f);
    // Orange mean distance (0 + 6·1)/7, blue (6·2 + 6·√3)/12, all (6 + 12 + 6√3)/19.
    let s3 = 3f64.sqrt();
    let (orange, blue, all) = (6.0 / 7.0, (2.0 + s3) / 2.0, (18.0 + 6.0 * s3) / 19.0);
    assert_eq!(m.radial_clusters, 1);
    assert!(close(m.radial_segregation, (blue - orange) / all), "{}", m.radial_segregation);
    // Orange forms one domain of 7; blue one ring domain of 12.
    assert_eq!((m.orange_domains, m.blue_domains), (1, 1));
    assert!(close(m.orange_domain_size, 7.0) && close(m.blue_domain_size, 12.0));
    // Orange interface: the 6 ring cells touch blue, the centre does not.
    assert!(close(m.orange_interface, 6.0 / 7.0));
    assert!(close(m.blue_interface, 1.0));
    // Coordination: centre 6, first-ring cells 6, second-ring corners (distance 2) 3, edge
    // cells (distance √3) 4: orange (7·6)/7 = 6, blue (6·3 + 6·4)/12 = 3.5.
    assert!(close(m.orange_coordination, 6.0) && close(m.blue_coordination, 3.5));
    assert!(close(m.orange_nearest, 1.0) && close(m.blue_nearest, 1.0));
    // Same-type contacts: the orange centre has 6, each orange ring cell 3 (centre + 2 ring
    // neighbours): 24/7; the blue ring is a closed chain, 2 each.
    assert!(close(m.orange_same_coordination, 24.0 / 7.0));
    assert!(close(m.blue_same_coordination, 2.0));
}

#[test]
fn elongation_of_a_line_and_of_a_hexagon_by_hand() {
    // Alternating rows: each orange and blue row is a straight line: λ₂ = 0, elongation 1.
    let mut f = Frame::default();
    for j in 0..4 {
        for i in 0..6 {
            f.push(hex_site([0.0, 0.0], 1.0, i, j), if j % 2 == 0 { BLUE } else { ORANGE });
        }
    }
    let m = measured(&f);
    assert!(close(m.blue_elongation, 1.0) && close(m.orange_elongation, 1.0));
    assert!(close(m.orange_domain_size, 6.0));
    // A 7-cell orange hexagon has an isotropic gyration tensor (elongation 0).
    let m = measured(&core_shell());
    assert!(m.orange_elongation.abs() < 1e-9, "{}", m.orange_elongation);
}

#[test]
fn spots_and_singles_by_hand() {
    // Orange on the √3×√3 sublattice of a blue hexagonal patch: every orange cell is single.
    let mut f = Frame::default();
    hex_cluster(&mut f, [0.0, 0.0], 4.0, |i, j| if (i - j).rem_euclid(3) == 0 { ORANGE } else { BLUE });
    let m = measured(&f);
    assert!(close(m.orange_single, 1.0) && close(m.orange_domain_size, 1.0));
    assert!(close(m.orange_matrix, 0.0));
    assert!(close(m.orange_interface, 1.0));
    // The blue honeycomb is one connected domain, larger than a spot.
    assert_eq!(m.blue_domains, 1);
    assert!(close(m.blue_matrix, 1.0));
}

#[test]
fn clusters_straddling_the_boundary_measure_as_in_the_middle() {
    let mut centred = Frame::default();
    let mut rng = Lcg(11);
    hex_cluster(&mut centred, [0.0, 0.0], 5.5, |_, _| if rng.next_f64() < 0.6 { BLUE } else { ORANGE });
    hex_cluster(&mut centred, [10.0, 9.0], 2.5, |_, _| ORANGE);
    dispersed(&mut centred, [-15.0, -15.0], 2.0, 5, 20, BLUE);
    let reference = serde_json::to_value(measured(&centred)).unwrap();
    // Shift the big cluster across the corner (x and y both wrap) and by an irregular amount.
    for shift in [[20.0, 20.0], [19.3, -20.7], [-7.25, 13.5]] {
        let moved = serde_json::to_value(measured(&centred.translated(shift, L))).unwrap();
        for (name, value) in reference.as_object().unwrap() {
            let (a, b) = (value.as_f64().unwrap(), moved[name].as_f64().unwrap());
            assert!((a - b).abs() < 1e-9, "{name}: {a} centred vs {b} shifted by {shift:?}");
        }
    }
}

#[test]
fn errors_name_the_problem() {
    let p = PhaseParams::default();
    assert_eq!(measure(&[], &[], L, &p), Err(PhasesError::Empty));
    assert_eq!(measure(&[[0.0, 0.0]], &[0, 1], L, &p), Err(PhasesError::LengthMismatch { points: 1, types: 2 }));
    assert!(matches!(measure(&[[0.0, 0.0], [f64::NAN, 1.0]], &[0, 1], L, &p), Err(PhasesError::NonFinite { index: 1, .. })));
    assert!(matches!(measure(&[[0.0, f64::INFINITY]], &[0], L, &p), Err(PhasesError::NonFinite { index: 0, .. })));
    // The box is half-open: x = L is outside, x = −L inside.
    assert!(matches!(measure(&[[-L, 0.0], [L, 0.0]], &[0, 1], L, &p), Err(PhasesError::OutsideBox { index: 1, .. })));
    assert_eq!(measure(&[[0.0, 0.0]], &[2], L, &p), Err(PhasesError::UnknownType { index: 0, value: 2 }));
    let bad = PhaseParams { contact_distance: -1.0, ..PhaseParams::default() };
    let err = measure(&[[0.0, 0.0]], &[0], L, &bad).unwrap_err();
    assert!(err.to_string().contains("contact_distance = -1"), "{err}");
    let too_wide = PhaseParams { contact_distance: 2.0, ..PhaseParams::default() };
    assert!(matches!(measure(&[[0.0, 0.0]], &[0], 1.5, &too_wide), Err(PhasesError::InvalidParameter { name: "contact_distance", .. })));
    assert!(matches!(measure(&[[0.0, 0.0]], &[0], f64::NAN, &p), Err(PhasesError::InvalidParameter { name: "half_width", .. })));
}

#[test]
fn params_reject_unknown_fields_and_fill_defaults() {
    let parsed: PhaseParams = serde_json::from_str(r#"{"min_cluster_size": 4}"#).unwrap();
    assert_eq!(parsed, PhaseParams { min_cluster_size: 4, ..PhaseParams::default() });
    assert!(serde_json::from_str::<PhaseParams>(r#"{"contact_radius": 1.2}"#).is_err());
}

#[test]
fn measures_do_not_depend_on_the_order_of_the_cells() {
    let mut f = Frame::default();
    let mut rng = Lcg(3);
    hex_cluster(&mut f, [19.0, 0.0], 5.5, |_, _| if rng.next_f64() < 0.6 { BLUE } else { ORANGE });
    let f = f.translated([0.0, 0.0], L);
    let reference = serde_json::to_value(measured(&f)).unwrap();
    // Reverse and interleave the cells.
    let n = f.points.len();
    let order: Vec<usize> = (0..n).rev().step_by(2).chain((0..n).rev().skip(1).step_by(2)).collect();
    let permuted = Frame { points: order.iter().map(|&i| f.points[i]).collect(), types: order.iter().map(|&i| f.types[i]).collect() };
    let again = serde_json::to_value(measured(&permuted)).unwrap();
    for (name, value) in reference.as_object().unwrap() {
        let (a, b) = (value.as_f64().unwrap(), again[name].as_f64().unwrap());
        assert!((a - b).abs() < 1e-9, "{name}: {a} vs {b}");
    }
}
