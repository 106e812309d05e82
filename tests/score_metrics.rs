//! Clustering scores against scipy/sklearn fixtures (tests/fixtures/score/metrics.json,
//! made by make_fixtures.py) and hand-computed cases.

use celltopo::score::{ScoreError, adjusted_rand_index, classification_scores, normalized_mutual_info, score_clustering};
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    name: String,
    truth: Vec<u32>,
    clusters: Vec<u32>,
    matching_unique: bool,
    predicted: Vec<u32>,
    accuracy: f64,
    labels: Vec<u32>,
    confusion: Vec<Vec<u64>>,
    ari: f64,
    nmi: f64,
    precision_macro: f64,
    recall_macro: f64,
    f1_macro: f64,
    precision_weighted: f64,
    recall_weighted: f64,
    f1_weighted: f64,
    majority_predicted: Vec<u32>,
    majority_accuracy: f64,
    majority_precision_macro: f64,
    majority_recall_macro: f64,
}

#[derive(Deserialize)]
struct Fixture {
    cases: Vec<Case>,
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12, "{what}: {a} vs sklearn {b}");
}

#[test]
fn clustering_scores_equal_sklearn() {
    let path = format!("{}/tests/fixtures/score/metrics.json", env!("CARGO_MANIFEST_DIR"));
    let fixture: Fixture = serde_json::from_str(&std::fs::read_to_string(path).expect("readable")).expect("parses");
    let mut per_label_checked = 0;
    for case in &fixture.cases {
        let scores = score_clustering(&case.truth, &case.clusters).expect("valid");
        let name = &case.name;
        // Matching-free or matching-invariant values: always comparable.
        close(scores.metrics.accuracy, case.accuracy, &format!("{name} accuracy"));
        close(scores.ari, case.ari, &format!("{name} ari"));
        close(scores.nmi, case.nmi, &format!("{name} nmi"));
        close(scores.metrics.recall_weighted, case.accuracy, &format!("{name} weighted recall = accuracy"));
        assert_eq!(scores.majority_vote.predicted, case.majority_predicted, "{name} majority vote");
        close(scores.majority_vote.accuracy, case.majority_accuracy, &format!("{name} majority accuracy"));
        close(scores.majority_vote.precision_macro, case.majority_precision_macro, &format!("{name} majority P"));
        close(scores.majority_vote.recall_macro, case.majority_recall_macro, &format!("{name} majority R"));
        if !case.matching_unique {
            continue;
        }
        per_label_checked += 1;
        assert_eq!(scores.predicted, case.predicted, "{name} matched predictions");
        assert_eq!(scores.metrics.labels, case.labels, "{name} labels");
        assert_eq!(scores.metrics.confusion, case.confusion, "{name} confusion");
        close(scores.metrics.precision_macro, case.precision_macro, &format!("{name} precision_macro"));
        close(scores.metrics.recall_macro, case.recall_macro, &format!("{name} recall_macro"));
        close(scores.metrics.f1_macro, case.f1_macro, &format!("{name} f1_macro"));
        close(scores.metrics.precision_weighted, case.precision_weighted, &format!("{name} precision_weighted"));
        close(scores.metrics.recall_weighted, case.recall_weighted, &format!("{name} recall_weighted"));
        close(scores.metrics.f1_weighted, case.f1_weighted, &format!("{name} f1_weighted"));
    }
    assert!(per_label_checked >= 6, "fixture must hold enough uniquely matched cases");
}

#[test]
fn majority_vote_reproduces_the_papers_precision_one_pattern() {
    // 12 phases: phase 0 (200 samples) split into two pure clusters, phase 11 (10)
    // swallowed by phase 10's cluster (90). One-to-one: 100 + 10 samples wrong.
    // Majority vote: precision over the 11 predicted phases = (10 + 90/100) / 11,
    // recall = 11 / 12 (phase 11 never predicted).
    let sizes = [200usize, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 10];
    let truth: Vec<u32> = sizes.iter().enumerate().flat_map(|(p, &s)| std::iter::repeat_n(p as u32, s)).collect();
    let mut clusters = truth.clone();
    clusters[100..200].fill(11);
    for (c, &t) in clusters.iter_mut().zip(&truth) {
        if t == 11 {
            *c = 10;
        }
    }
    let scores = score_clustering(&truth, &clusters).expect("valid");
    assert!((scores.metrics.accuracy - (1.0 - 110.0 / 1110.0)).abs() < 1e-15);
    assert!((scores.majority_vote.precision_macro - (10.0 + 0.9) / 11.0).abs() < 1e-15);
    assert!((scores.majority_vote.recall_macro - 11.0 / 12.0).abs() < 1e-15);
    // Many-to-one accuracy forgives the split: only phase 11's 10 samples are wrong.
    assert!((scores.majority_vote.accuracy - (1.0 - 10.0 / 1110.0)).abs() < 1e-15);
    // Printed to two decimals like the paper: accuracy 0.90, P 0.99, R 0.92, F1 0.95,
    // whereas one-to-one macro precision would print 0.91.
    assert!(scores.metrics.precision_macro < 0.92);
}

#[test]
fn tied_contingency_still_finds_an_optimal_matching() {
    // Clusters 1 and 2 each hold one sample of classes 0 and 1: two optimal
    // matchings, both with 4 of 6 samples right (class 2 = cluster 3 exactly).
    let scores = score_clustering(&[0, 0, 1, 1, 2, 2], &[1, 2, 1, 2, 3, 3]).expect("valid");
    assert_eq!(scores.metrics.accuracy, 4.0 / 6.0);
    assert!(scores.matching.contains(&(3, 2)));
}

#[test]
fn hand_computed_precision_recall_and_paper_f1() {
    // truth [0,0,1,1], predicted [0,1,1,1]: P0 = 1, P1 = 2/3, R0 = 1/2, R1 = 1.
    let scores = classification_scores(&[0, 0, 1, 1], &[0, 1, 1, 1]).expect("valid");
    assert_eq!(scores.accuracy, 0.75);
    assert!((scores.precision_macro - 5.0 / 6.0).abs() < 1e-15);
    assert!((scores.recall_macro - 0.75).abs() < 1e-15);
    // Per-label F1: 2/3 and 4/5.
    assert!((scores.f1_macro - (2.0 / 3.0 + 0.8) / 2.0).abs() < 1e-15);
    // Harmonic mean of macro P and R: 2 (5/6)(3/4) / (5/6 + 3/4) = 15/19.
    assert!((scores.f1_of_macro_means - 15.0 / 19.0).abs() < 1e-15);
    assert_eq!(scores.confusion, vec![vec![1, 1], vec![0, 2]]);
}

#[test]
fn unmatched_clusters_count_as_errors() {
    // Three clusters, two classes: cluster 9 gets no class and a new label 2.
    let scores = score_clustering(&[0, 0, 1, 1, 1], &[5, 5, 7, 7, 9]).expect("valid");
    assert_eq!(scores.matching, vec![(5, 0), (7, 1)]);
    assert_eq!(scores.predicted, vec![0, 0, 1, 1, 2]);
    assert_eq!(scores.metrics.accuracy, 0.8);
    assert_eq!(scores.metrics.labels, vec![0, 1, 2]);
}

#[test]
fn ari_and_nmi_by_hand() {
    // sklearn docstring examples.
    assert_eq!(adjusted_rand_index(&[0, 0, 1, 1], &[0, 1, 0, 1]).expect("valid"), -0.5);
    assert_eq!(adjusted_rand_index(&[0, 0, 1, 1], &[1, 1, 0, 0]).expect("valid"), 1.0);
    assert_eq!(normalized_mutual_info(&[0, 0, 0, 0], &[0, 1, 2, 3]).expect("valid"), 0.0);
    assert_eq!(normalized_mutual_info(&[0, 0, 1, 1], &[1, 1, 0, 0]).expect("valid"), 1.0);
    assert_eq!(normalized_mutual_info(&[3, 3], &[1, 1]).expect("valid"), 1.0);
}

#[test]
fn invalid_inputs_are_errors() {
    assert_eq!(score_clustering(&[], &[]), Err(ScoreError::Empty { field: "truth" }));
    assert_eq!(score_clustering(&[1, 2], &[1]), Err(ScoreError::LengthMismatch { field: "clusters", expected: 2, found: 1 }));
    assert_eq!(score_clustering(&[u32::MAX, 0], &[1, 2]).map(|s| s.metrics.accuracy), Ok(1.0), "two clusters, two classes: no unmatched label needed");
    assert_eq!(score_clustering(&[u32::MAX, u32::MAX], &[1, 2]), Err(ScoreError::LabelOverflow { max_class: u32::MAX }));
}
