//! Ward linkage and maxclust cuts against scipy fixtures (tests/fixtures/cluster,
//! made by make_fixtures.py), plus hand-computed cases and input errors.

use celltopo::cluster::{ClusterError, Linkage, cut_maxclust, ward_linkage};
use serde::Deserialize;

#[derive(Deserialize)]
struct Cut {
    k: usize,
    labels: Vec<u32>,
}

#[derive(Deserialize)]
struct Fixture {
    points: Vec<Vec<f64>>,
    linkage: Vec<[f64; 4]>,
    cuts: Vec<Cut>,
}

fn load(name: &str) -> Fixture {
    let path = format!("{}/tests/fixtures/cluster/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture readable")).expect("fixture parses")
}

const FIXTURES: [&str; 6] = ["blobs_40x3", "grid_5x4", "line_duplicates", "twin_squares", "blobs_150x12", "wide_40x300"];

#[test]
fn ward_linkage_is_bit_identical_to_scipy() {
    for name in FIXTURES {
        let fixture = load(name);
        let ours = ward_linkage(&fixture.points).expect("valid points");
        assert_eq!(ours.merges.len(), fixture.linkage.len(), "{name}");
        for (row, (mine, scipy)) in ours.merges.iter().zip(&fixture.linkage).enumerate() {
            // Exact equality: same merge order (ties included), same ids, same bits.
            assert_eq!(mine, scipy, "{name}: merge {row}");
        }
    }
}

#[test]
fn maxclust_cut_equals_fcluster() {
    for name in FIXTURES {
        let fixture = load(name);
        let scipy_linkage = Linkage { merges: fixture.linkage.clone() };
        for cut in &fixture.cuts {
            let labels = cut_maxclust(&scipy_linkage, cut.k).expect("valid cut");
            assert_eq!(labels, cut.labels, "{name}: k = {}", cut.k);
        }
    }
}

#[test]
fn tied_heights_give_fewer_clusters_than_asked_like_scipy() {
    // On the 5 x 4 unit grid the first 10 merges all have height 1 (scipy), so no
    // cut can leave exactly 15 clusters: fcluster falls back to 10.
    let fixture = load("grid_5x4");
    let cut = fixture.cuts.iter().find(|c| c.k == 15).expect("k = 15 cut in fixture");
    let distinct = cut.labels.iter().collect::<std::collections::BTreeSet<_>>().len();
    assert!(distinct < 15, "scipy itself gives {distinct} clusters");
    let ours = cut_maxclust(&ward_linkage(&fixture.points).expect("valid"), 15).expect("valid");
    assert_eq!(ours, cut.labels);
}

#[test]
fn three_points_on_a_line_by_hand() {
    // Points 0, 1, 3: first merge {0,1} at distance 1; then Ward distance between
    // {0,1} (centroid 0.5) and {3}: sqrt(2 * 2 * 1 / 3) * 2.5 = sqrt(25 / 3).
    let linkage = ward_linkage(&[vec![0.0], vec![1.0], vec![3.0]]).expect("valid");
    assert_eq!(linkage.merges[0], [0.0, 1.0, 1.0, 2.0]);
    assert_eq!(linkage.merges[1][0..2], [2.0, 3.0]);
    assert!((linkage.merges[1][2] - (25.0f64 / 3.0).sqrt()).abs() < 1e-15);
    assert_eq!(linkage.merges[1][3], 3.0);
    // fcluster numbers clusters depth-first; at the root, the merged child (id 3)
    // is descended into before the single point 2 is labelled: [1, 1, 2].
    assert_eq!(cut_maxclust(&linkage, 2).expect("valid"), vec![1, 1, 2]);
    assert_eq!(cut_maxclust(&linkage, 1).expect("valid"), vec![1, 1, 1]);
    assert_eq!(cut_maxclust(&linkage, 5).expect("valid"), vec![1, 2, 3]);
}

#[test]
fn result_does_not_depend_on_thread_count() {
    let fixture = load("blobs_150x12");
    let run =
        |threads: usize| rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool").install(|| ward_linkage(&fixture.points).expect("valid"));
    assert_eq!(run(1), run(4));
}

#[test]
fn invalid_inputs_are_errors() {
    assert_eq!(ward_linkage(&[vec![1.0]]), Err(ClusterError::TooFewPoints { count: 1, needed: 2 }));
    assert_eq!(ward_linkage(&[vec![], vec![]]), Err(ClusterError::ZeroDimension));
    assert_eq!(ward_linkage(&[vec![1.0, 2.0], vec![1.0]]), Err(ClusterError::RaggedRows { row: 1, expected: 2, found: 1 }));
    assert!(matches!(ward_linkage(&[vec![1.0], vec![f64::NAN]]), Err(ClusterError::NonFinite { row: 1, column: 0, .. })));
    // Finite, but their distance squared is 1e400 = inf: refused, where it used to panic.
    assert!(matches!(ward_linkage(&[vec![0.0], vec![1e200]]), Err(ClusterError::NonFinite { row: 1, column: 0, .. })));
    let linkage = ward_linkage(&[vec![0.0], vec![1.0]]).expect("valid");
    assert_eq!(cut_maxclust(&linkage, 0), Err(ClusterError::ZeroClusters));
    let reused = Linkage { merges: vec![[0.0, 1.0, 1.0, 2.0], [0.0, 2.0, 2.0, 3.0]] };
    assert!(matches!(cut_maxclust(&reused, 1), Err(ClusterError::InvalidLinkage { merge: 1, .. })));
    let forward = Linkage { merges: vec![[0.0, 3.0, 1.0, 2.0], [1.0, 2.0, 2.0, 3.0]] };
    assert!(matches!(cut_maxclust(&forward, 1), Err(ClusterError::InvalidLinkage { merge: 0, .. })));
    let bad_size = Linkage { merges: vec![[0.0, 1.0, 1.0, 3.0]] };
    assert!(matches!(cut_maxclust(&bad_size, 1), Err(ClusterError::InvalidLinkage { merge: 0, .. })));
    assert!(matches!(cut_maxclust(&Linkage { merges: vec![] }, 1), Err(ClusterError::InvalidLinkage { .. })));
}
