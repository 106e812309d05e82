//! The contact graph and component measures against scipy (cKDTree with a periodic box and
//! csgraph.connected_components) on a frame with clusters of every size, several across the
//! boundary. Fixture and generator: tests/fixtures/phases/.

use celltopo::phases::{PhaseParams, measure};
use serde_json::Value;

/// Our measures at `gas_tail` and `domain_shell` against the fixture's `reference` block of that
/// name.
fn check(gas_tail: f64, domain_shell: usize, reference: &str) {
    let text = include_str!("fixtures/phases/contact_graph.json");
    let fixture: Value = serde_json::from_str(text).unwrap();
    let points: Vec<[f64; 2]> = fixture["points"].as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect();
    let types: Vec<u8> = fixture["cell_type"].as_array().unwrap().iter().map(|t| t.as_u64().unwrap() as u8).collect();
    let params = PhaseParams { contact_distance: fixture["contact_distance"].as_f64().unwrap(), gas_tail, domain_shell, ..PhaseParams::default() };
    let m = measure(&points, &types, fixture["half_width"].as_f64().unwrap(), &params).unwrap();
    let ours = serde_json::to_value(&m).unwrap();
    for (name, expected) in fixture[reference].as_object().unwrap() {
        let (a, b) = (ours[name].as_f64().unwrap(), expected.as_f64().unwrap());
        assert!((a - b).abs() < 1e-12, "{reference}.{name}: ours {a}, scipy {b}");
    }
}

#[test]
fn component_measures_match_scipy_with_the_packed_filter() {
    // The fixture's density (1/3 per unit area) needs 4 contacts to be packed: the filter cuts.
    let defaults = PhaseParams::default();
    assert_eq!(defaults.domain_shell, 6, "the fixture's reference block is computed with a shell of 6");
    check(defaults.gas_tail, defaults.domain_shell, "reference");
}

#[test]
fn component_measures_match_scipy_on_every_contact() {
    check(0.0, PhaseParams::default().domain_shell, "reference_every_contact");
}

#[test]
fn domains_join_every_same_type_contact_without_the_shell() {
    // The shell rule changes orange_self_clustered on this frame (0.560 against 0.578), so
    // this block and `reference` tell the two rules apart.
    check(PhaseParams::default().gas_tail, 0, "reference_no_shell");
}
