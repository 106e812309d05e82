//! Classification and clustering-agreement metrics with scikit-learn's
//! definitions (sklearn 1.9): `accuracy_score`, `precision_recall_fscore_support`
//! (`average="macro"` / `"weighted"`, `zero_division=0`, labels = sorted union of
//! true and predicted labels), `confusion_matrix`, `adjusted_rand_score` and
//! `normalized_mutual_info_score` (arithmetic normalisation).

use std::collections::BTreeMap;

use serde::Serialize;

use super::ScoreError;

/// Metrics of a labelled prediction against the truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassificationScores {
    /// Fraction of samples whose prediction equals the truth.
    pub accuracy: f64,
    /// Unweighted mean over `labels` of per-label precision tp / (tp + fp)
    /// (0 for a label never predicted), sklearn `average="macro"`.
    pub precision_macro: f64,
    /// Unweighted mean over `labels` of per-label recall tp / (tp + fn)
    /// (0 for a label absent from the truth).
    pub recall_macro: f64,
    /// Unweighted mean over `labels` of per-label F1 = 2tp / (2tp + fp + fn).
    pub f1_macro: f64,
    /// Mean of per-label precision weighted by the label's count in the truth.
    pub precision_weighted: f64,
    /// Mean of per-label recall weighted by true counts (always equals `accuracy`).
    pub recall_weighted: f64,
    /// Mean of per-label F1 weighted by true counts.
    pub f1_weighted: f64,
    /// Harmonic mean 2PR / (P + R) of `precision_macro` and `recall_macro`
    /// (0 when both are 0). This is how the paper's tables S1–S6 relate F1 to P and R
    /// (every printed F1 equals 2PR/(P+R) of the printed P and R within rounding);
    /// it is not sklearn's macro F1, which averages per-label F1 values.
    pub f1_of_macro_means: f64,
    /// Sorted union of true and predicted labels: the order of `confusion`'s rows
    /// (truth) and columns (prediction).
    pub labels: Vec<u32>,
    /// `confusion[i][j]`: samples with truth `labels[i]` predicted as `labels[j]`.
    pub confusion: Vec<Vec<u64>>,
}

fn check_pair(truth: &[u32], predicted: &[u32], predicted_name: &'static str) -> Result<(), ScoreError> {
    if truth.is_empty() {
        return Err(ScoreError::Empty { field: "truth" });
    }
    if truth.len() != predicted.len() {
        return Err(ScoreError::LengthMismatch { field: predicted_name, expected: truth.len(), found: predicted.len() });
    }
    Ok(())
}

/// Accuracy, precision, recall, F1 (macro, weighted and the paper's harmonic
/// mean of the macro means) and the confusion matrix of `predicted` against `truth`.
pub fn classification_scores(truth: &[u32], predicted: &[u32]) -> Result<ClassificationScores, ScoreError> {
    check_pair(truth, predicted, "predicted")?;
    let mut labels: Vec<u32> = truth.iter().chain(predicted).copied().collect();
    labels.sort_unstable();
    labels.dedup();
    let index: BTreeMap<u32, usize> = labels.iter().enumerate().map(|(i, &l)| (l, i)).collect();
    let mut confusion = vec![vec![0u64; labels.len()]; labels.len()];
    for (t, p) in truth.iter().zip(predicted) {
        confusion[index[t]][index[p]] += 1;
    }

    let n = truth.len() as f64;
    let label_count = labels.len() as f64;
    let mut correct = 0u64;
    let (mut precision_sum, mut recall_sum, mut f1_sum) = (0.0, 0.0, 0.0);
    let (mut precision_weighted, mut recall_weighted, mut f1_weighted) = (0.0, 0.0, 0.0);
    for i in 0..labels.len() {
        let true_positive = confusion[i][i];
        let support: u64 = confusion[i].iter().sum();
        let predicted_count: u64 = confusion.iter().map(|row| row[i]).sum();
        correct += true_positive;
        let precision = ratio_or_zero(true_positive, predicted_count);
        let recall = ratio_or_zero(true_positive, support);
        let f1 = ratio_or_zero(2 * true_positive, support + predicted_count);
        precision_sum += precision;
        recall_sum += recall;
        f1_sum += f1;
        let weight = support as f64;
        precision_weighted += weight * precision;
        recall_weighted += weight * recall;
        f1_weighted += weight * f1;
    }
    let precision_macro = precision_sum / label_count;
    let recall_macro = recall_sum / label_count;
    let f1_of_macro_means = if precision_macro + recall_macro > 0.0 { 2.0 * precision_macro * recall_macro / (precision_macro + recall_macro) } else { 0.0 };
    Ok(ClassificationScores {
        accuracy: correct as f64 / n,
        precision_macro,
        recall_macro,
        f1_macro: f1_sum / label_count,
        precision_weighted: precision_weighted / n,
        recall_weighted: recall_weighted / n,
        f1_weighted: f1_weighted / n,
        f1_of_macro_means,
        labels,
        confusion,
    })
}

/// sklearn's `zero_division=0`: an undefined ratio counts as 0.
fn ratio_or_zero(numerator: u64, denominator: u64) -> f64 {
    if denominator == 0 { 0.0 } else { numerator as f64 / denominator as f64 }
}

/// Sparse contingency table of two labelings: counts per (truth, other) pair,
/// plus the marginal counts of each labeling.
struct Contingency {
    cells: BTreeMap<(u32, u32), u64>,
    truth_counts: BTreeMap<u32, u64>,
    other_counts: BTreeMap<u32, u64>,
    n: u64,
}

impl Contingency {
    fn new(truth: &[u32], other: &[u32]) -> Self {
        let mut cells = BTreeMap::new();
        let mut truth_counts = BTreeMap::new();
        let mut other_counts = BTreeMap::new();
        for (&t, &o) in truth.iter().zip(other) {
            *cells.entry((t, o)).or_insert(0) += 1;
            *truth_counts.entry(t).or_insert(0) += 1;
            *other_counts.entry(o).or_insert(0) += 1;
        }
        Self { cells, truth_counts, other_counts, n: truth.len() as u64 }
    }
}

/// Adjusted Rand index of `clusters` against `truth` (sklearn's pair-counting
/// formula, in exact 128-bit integers up to the final division).
pub fn adjusted_rand_index(truth: &[u32], clusters: &[u32]) -> Result<f64, ScoreError> {
    check_pair(truth, clusters, "clusters")?;
    let table = Contingency::new(truth, clusters);
    let squares = |values: &mut dyn Iterator<Item = u64>| -> i128 { values.map(|v| (v as i128) * (v as i128)).sum() };
    let sum_squares = squares(&mut table.cells.values().copied());
    let n = table.n as i128;
    let together_in_truth_only = squares(&mut table.truth_counts.values().copied()) - sum_squares;
    let together_in_clusters_only = squares(&mut table.other_counts.values().copied()) - sum_squares;
    let together_in_both = sum_squares - n;
    let apart_in_both = n * n - together_in_truth_only - together_in_clusters_only - sum_squares;
    let (tn, fp, fn_, tp) = (apart_in_both, together_in_clusters_only, together_in_truth_only, together_in_both);
    if fn_ == 0 && fp == 0 {
        return Ok(1.0);
    }
    let numerator = 2 * (tp * tn - fn_ * fp);
    let denominator = (tp + fn_) * (fn_ + tn) + (tp + fp) * (fp + tn);
    Ok(numerator as f64 / denominator as f64)
}

/// Normalised mutual information of `clusters` and `truth`, normalised by the
/// arithmetic mean of the two entropies (sklearn's default), with sklearn's
/// special cases (both labelings a single cluster: 1; zero MI: 0).
pub fn normalized_mutual_info(truth: &[u32], clusters: &[u32]) -> Result<f64, ScoreError> {
    check_pair(truth, clusters, "clusters")?;
    let table = Contingency::new(truth, clusters);
    if table.truth_counts.len() == 1 && table.other_counts.len() == 1 {
        return Ok(1.0);
    }
    let mutual_information = mutual_information(&table);
    if mutual_information == 0.0 {
        return Ok(0.0);
    }
    let normalizer = (entropy(&table.truth_counts, table.n) + entropy(&table.other_counts, table.n)) / 2.0;
    Ok(mutual_information / normalizer)
}

/// sklearn's `mutual_info_score` from a contingency table (natural log), with its
/// rounding guard: terms below machine epsilon count as 0, the sum is clipped at 0.
fn mutual_information(table: &Contingency) -> f64 {
    if table.truth_counts.len() == 1 || table.other_counts.len() == 1 {
        return 0.0;
    }
    let n = table.n as f64;
    let log_n = n.ln();
    let sum: f64 = table
        .cells
        .iter()
        .map(|(&(t, o), &count)| {
            let probability = count as f64 / n;
            let outer = (table.truth_counts[&t] as f64) * (table.other_counts[&o] as f64);
            let term = probability * ((count as f64).ln() - log_n) + probability * (-outer.ln() + log_n + log_n);
            if term.abs() < f64::EPSILON { 0.0 } else { term }
        })
        .sum();
    sum.max(0.0)
}

fn entropy(counts: &BTreeMap<u32, u64>, n: u64) -> f64 {
    let n = n as f64;
    let log_n = n.ln();
    -counts.values().map(|&c| (c as f64 / n) * ((c as f64).ln() - log_n)).sum::<f64>()
}
