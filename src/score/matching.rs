//! Hungarian matching of clusters to classes and the scores of the matched
//! clustering.

use std::collections::BTreeMap;

use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;
use serde::Serialize;

use super::ScoreError;
use super::metrics::{ClassificationScores, adjusted_rand_index, classification_scores, normalized_mutual_info};

/// Scores of a clustering against ground-truth classes (phases).
///
/// Clusters are first matched one-to-one to classes by the Hungarian algorithm,
/// maximising the number of samples on the matched pairs of the contingency table.
/// Every sample of a matched cluster is predicted as its class. With more clusters
/// than classes, the unmatched clusters' samples count as wrong: they are predicted
/// as new labels `max(truth) + 1, + 2, …` (unmatched clusters in ascending id), which
/// then appear in `metrics.labels`, `metrics.confusion` and the macro averages (with precision and
/// recall 0), exactly as sklearn treats a predicted label absent from the truth.
/// With fewer clusters than classes, some classes are never predicted (precision 0).
///
/// Which averaging matches the paper's tables (S1–S6)? Their recall is not the
/// weighted recall (that always equals accuracy, and the tables' recall differs
/// from their accuracy), so P and R are macro averages; their F1 column is the
/// harmonic mean of the printed P and R, i.e. [`ClassificationScores::f1_of_macro_means`], not
/// sklearn's macro F1. For the precision-1.00 rows see [`MajorityVoteScores`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scores {
    /// Accuracy, precision, recall, F1 and the confusion matrix of the matched predictions
    /// (flattened into the serialised record).
    #[serde(flatten)]
    pub metrics: ClassificationScores,
    /// Adjusted Rand index of the raw clusters against the truth (matching-free).
    pub ari: f64,
    /// Normalised mutual information (arithmetic normalisation, matching-free).
    pub nmi: f64,
    /// `(cluster, class)` for each matched cluster, in ascending cluster id.
    pub matching: Vec<(u32, u32)>,
    /// The prediction for each sample after matching (input order).
    pub predicted: Vec<u32>,
    /// Precision and recall under a majority-vote mapping, a reading that can
    /// produce the paper's precision-1.00 rows (see [`MajorityVoteScores`]).
    pub majority_vote: MajorityVoteScores,
}

/// Scores when each cluster is mapped to its most frequent class (ties: the
/// lowest class), several clusters possibly to the same class.
///
/// Why it is here: the paper's tables have rows such as accuracy 0.91, precision
/// 1.00, recall 0.93, F1 0.96 (S1 B+O/H0/PHATE). A one-to-one matching cannot give
/// these (a phase split over two clusters sends one of them to a wrong phase, whose
/// precision then drops), but a majority vote can: a split phase keeps both of its
/// pure clusters (precision 1), a small phase swallowed by a bigger cluster gets no
/// prediction (recall 0, pulling macro recall down to about 11/12) and is left out of
/// a precision averaged over the predicted classes, while the one-to-one accuracy
/// still counts the split-off cluster as wrong. This is a hypothesis about the
/// paper's code, not something the paper states.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MajorityVoteScores {
    /// Fraction of samples whose cluster's majority class is their class: the clustering's
    /// purity, the many-to-one accuracy (a phase split over two pure clusters costs nothing).
    pub accuracy: f64,
    /// Macro precision over the classes that receive at least one cluster
    /// (sklearn `precision_score(average="macro", labels=unique(predicted))`).
    pub precision_macro: f64,
    /// Macro recall over all true classes (a class receiving no cluster counts 0).
    pub recall_macro: f64,
    /// 2PR / (P + R) of the two (0 when both are 0).
    pub f1_of_macro_means: f64,
    /// The majority-vote prediction of each sample (input order).
    pub predicted: Vec<u32>,
}

/// Majority-vote mapping of clusters to classes and its precision and recall.
fn majority_vote_scores(truth: &[u32], clusters: &[u32]) -> MajorityVoteScores {
    let mut counts: BTreeMap<u32, BTreeMap<u32, u64>> = BTreeMap::new();
    for (&t, &c) in truth.iter().zip(clusters) {
        *counts.entry(c).or_default().entry(t).or_insert(0) += 1;
    }
    // Iterating classes in ascending order and replacing only on a strictly larger
    // count makes the lowest class win ties (numpy's argmax).
    let class_of: BTreeMap<u32, u32> = counts
        .iter()
        .map(|(&cluster, per_class)| {
            let mut best = (0u64, 0u32);
            for (&class, &count) in per_class {
                if count > best.0 {
                    best = (count, class);
                }
            }
            (cluster, best.1)
        })
        .collect();
    let predicted: Vec<u32> = clusters.iter().map(|c| class_of[c]).collect();

    let mut true_count: BTreeMap<u32, u64> = BTreeMap::new();
    let mut predicted_count: BTreeMap<u32, u64> = BTreeMap::new();
    let mut hits: BTreeMap<u32, u64> = BTreeMap::new();
    for (&t, &p) in truth.iter().zip(&predicted) {
        *true_count.entry(t).or_insert(0) += 1;
        *predicted_count.entry(p).or_insert(0) += 1;
        if t == p {
            *hits.entry(t).or_insert(0) += 1;
        }
    }
    let hits_of = |class: &u32| hits.get(class).copied().unwrap_or(0) as f64;
    let accuracy = hits.values().sum::<u64>() as f64 / truth.len() as f64;
    let precision_macro = predicted_count.iter().map(|(c, &n)| hits_of(c) / n as f64).sum::<f64>() / predicted_count.len() as f64;
    let recall_macro = true_count.iter().map(|(c, &n)| hits_of(c) / n as f64).sum::<f64>() / true_count.len() as f64;
    let f1_of_macro_means = if precision_macro + recall_macro > 0.0 { 2.0 * precision_macro * recall_macro / (precision_macro + recall_macro) } else { 0.0 };
    MajorityVoteScores { accuracy, precision_macro, recall_macro, f1_of_macro_means, predicted }
}

/// Matches `clusters` to `truth` classes (Hungarian algorithm on the contingency
/// table) and scores the result; see [`Scores`].
///
/// Among several optimal matchings (ties in the contingency table) the one found
/// by `pathfinding`'s Kuhn–Munkres is used; accuracy is the same for all of them,
/// the per-class metrics may not be (scipy's `linear_sum_assignment` may pick
/// another one).
pub fn score_clustering(truth: &[u32], clusters: &[u32]) -> Result<Scores, ScoreError> {
    if truth.len() != clusters.len() {
        return Err(ScoreError::LengthMismatch { field: "clusters", expected: truth.len(), found: clusters.len() });
    }
    if truth.is_empty() {
        return Err(ScoreError::Empty { field: "truth" });
    }
    let matching = hungarian_matching(truth, clusters);
    let matched: BTreeMap<u32, u32> = matching.iter().copied().collect();

    let max_class = truth.iter().copied().max().unwrap_or(0);
    let mut cluster_ids: Vec<u32> = clusters.to_vec();
    cluster_ids.sort_unstable();
    cluster_ids.dedup();
    let mut prediction_of: BTreeMap<u32, u32> = BTreeMap::new();
    let mut next_unmatched_label = max_class;
    for &cluster in &cluster_ids {
        let label = match matched.get(&cluster) {
            Some(&class) => class,
            None => {
                next_unmatched_label = next_unmatched_label.checked_add(1).ok_or(ScoreError::LabelOverflow { max_class })?;
                next_unmatched_label
            }
        };
        prediction_of.insert(cluster, label);
    }
    let predicted: Vec<u32> = clusters.iter().map(|c| prediction_of[c]).collect();

    Ok(Scores {
        metrics: classification_scores(truth, &predicted)?,
        ari: adjusted_rand_index(truth, clusters)?,
        nmi: normalized_mutual_info(truth, clusters)?,
        matching,
        predicted,
        majority_vote: majority_vote_scores(truth, clusters),
    })
}

/// Maximum-weight one-to-one matching of cluster ids to class ids on the
/// contingency table, as `(cluster, class)` pairs sorted by cluster.
/// `pathfinding` needs rows <= columns, so the table is transposed when there
/// are more clusters than classes.
fn hungarian_matching(truth: &[u32], clusters: &[u32]) -> Vec<(u32, u32)> {
    let mut classes: Vec<u32> = truth.to_vec();
    classes.sort_unstable();
    classes.dedup();
    let mut cluster_ids: Vec<u32> = clusters.to_vec();
    cluster_ids.sort_unstable();
    cluster_ids.dedup();
    let class_index: BTreeMap<u32, usize> = classes.iter().enumerate().map(|(i, &c)| (c, i)).collect();
    let cluster_index: BTreeMap<u32, usize> = cluster_ids.iter().enumerate().map(|(i, &c)| (c, i)).collect();
    let mut counts = Matrix::new(cluster_ids.len(), classes.len(), 0i64);
    for (t, c) in truth.iter().zip(clusters) {
        counts[(cluster_index[c], class_index[t])] += 1;
    }
    let mut matching: Vec<(u32, u32)> = if cluster_ids.len() <= classes.len() {
        let (_, class_of_cluster) = kuhn_munkres(&counts);
        class_of_cluster.iter().enumerate().map(|(cluster, &class)| (cluster_ids[cluster], classes[class])).collect()
    } else {
        let (_, cluster_of_class) = kuhn_munkres(&counts.transposed());
        cluster_of_class.iter().enumerate().map(|(class, &cluster)| (cluster_ids[cluster], classes[class])).collect()
    };
    matching.sort_unstable();
    matching
}
