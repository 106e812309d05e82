//! Stratified k-fold cross-validation of the RBF SVM with the strict and the
//! paper's lenient accuracy (Note S1).

use std::collections::BTreeSet;

use rayon::prelude::*;
use serde::Serialize;

use super::ScoreError;
use super::folds::stratified_folds;
use super::metrics::{ClassificationScores, classification_scores};
use super::svm::{PairwiseProducts, SvmModel, SvmParams, validate_matrix};

/// Result of one fold.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoldResult {
    /// Test-set sample indices (ascending).
    pub test_indices: Vec<usize>,
    /// Predictions for `test_indices`, in the same order.
    pub predicted: Vec<u32>,
    /// Fraction of test samples predicted exactly right.
    pub strict_accuracy: f64,
    /// Fraction of test samples predicted right or as an adjacent phase.
    pub lenient_accuracy: f64,
    /// Full metrics of the fold's predictions (confusion matrix included, so other
    /// readings of the lenient rule can be recomputed).
    pub metrics: ClassificationScores,
}

/// Cross-validation result: per fold and the unweighted means over folds
/// (as `sklearn.model_selection.cross_val_score(...).mean()`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SvmCvResult {
    /// One entry per fold, in fold order.
    pub folds: Vec<FoldResult>,
    /// Mean of the folds' strict accuracies.
    pub mean_strict_accuracy: f64,
    /// Mean of the folds' lenient accuracies.
    pub mean_lenient_accuracy: f64,
}

/// The paper's lenient accuracy (Note S1: "we modified the scoring function to
/// ignore misclassification between adjacent phases"). Reading used here: a
/// prediction counts as correct when it equals the truth or when {truth, prediction}
/// is one of the unordered `adjacent` pairs; the denominator stays the number of
/// samples. (The other possible reading, dropping those samples from the
/// denominator, can be recomputed from [`FoldResult::metrics`]' confusion matrix.)
pub fn lenient_accuracy(truth: &[u32], predicted: &[u32], adjacent: &[(u32, u32)]) -> Result<f64, ScoreError> {
    if truth.is_empty() {
        return Err(ScoreError::Empty { field: "truth" });
    }
    if truth.len() != predicted.len() {
        return Err(ScoreError::LengthMismatch { field: "predicted", expected: truth.len(), found: predicted.len() });
    }
    let adjacent: BTreeSet<(u32, u32)> = adjacent.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    let accepted = truth.iter().zip(predicted).filter(|&(&t, &p)| t == p || adjacent.contains(&(t.min(p), t.max(p)))).count();
    Ok(accepted as f64 / truth.len() as f64)
}

/// Stratified `folds`-fold cross-validation (splits from
/// [`stratified_folds`](super::stratified_folds) with `seed`) of the RBF SVM.
pub fn cross_validate_svm(x: &[Vec<f64>], y: &[u32], params: &SvmParams, folds: usize, seed: u64, adjacent: &[(u32, u32)]) -> Result<SvmCvResult, ScoreError> {
    if x.len() != y.len() {
        return Err(ScoreError::LengthMismatch { field: "y", expected: x.len(), found: y.len() });
    }
    let test_sets = stratified_folds(y, folds, seed)?;
    cross_validate_svm_on_folds(x, y, params, &test_sets, adjacent)
}

/// Cross-validation on given test sets (each sample in exactly one), e.g. folds
/// exported from sklearn. Each fold trains on all samples outside its test set,
/// in ascending index order.
pub fn cross_validate_svm_on_folds(
    x: &[Vec<f64>],
    y: &[u32],
    params: &SvmParams,
    test_sets: &[Vec<usize>],
    adjacent: &[(u32, u32)],
) -> Result<SvmCvResult, ScoreError> {
    Ok(cross_validate_svm_penalties(x, y, std::slice::from_ref(params), test_sets, adjacent)?.remove(0))
}

/// [`cross_validate_svm_on_folds`] for several parameter sets (the paper's three penalties C)
/// on the same folds, one result per entry of `params`. The pairwise dot products and squared
/// distances that every fold's Gram matrix and prediction kernels are made of are computed once
/// for all folds and parameter sets (the expensive part for wide features: n² · d), and each
/// fit then gives the same bits as fitting its fold on its own.
pub fn cross_validate_svm_penalties(
    x: &[Vec<f64>],
    y: &[u32],
    params: &[SvmParams],
    test_sets: &[Vec<usize>],
    adjacent: &[(u32, u32)],
) -> Result<Vec<SvmCvResult>, ScoreError> {
    validate_matrix(x)?;
    if x.len() != y.len() {
        return Err(ScoreError::LengthMismatch { field: "y", expected: x.len(), found: y.len() });
    }
    let n = x.len();
    if test_sets.len() < 2 {
        return Err(ScoreError::InvalidFoldCount { folds: test_sets.len(), samples: n });
    }
    let mut fold_of = vec![usize::MAX; n];
    for (fold, test_set) in test_sets.iter().enumerate() {
        if test_set.is_empty() {
            return Err(ScoreError::InvalidFold { fold, reason: "empty test set".to_string() });
        }
        for &index in test_set {
            if index >= n {
                return Err(ScoreError::InvalidFold { fold, reason: format!("index {index} >= {n} samples") });
            }
            if fold_of[index] != usize::MAX {
                return Err(ScoreError::InvalidFold { fold, reason: format!("index {index} is in two test sets") });
            }
            fold_of[index] = fold;
        }
    }
    if let Some(missing) = fold_of.iter().position(|&f| f == usize::MAX) {
        return Err(ScoreError::InvalidFold { fold: test_sets.len(), reason: format!("sample {missing} is in no test set") });
    }

    let products = PairwiseProducts::new(x);
    params
        .iter()
        .map(|params| {
            let folds = test_sets
                .par_iter()
                .enumerate()
                .map(|(fold, test_set)| {
                    let train: Vec<usize> = (0..n).filter(|&i| fold_of[i] != fold).collect();
                    let train_x: Vec<Vec<f64>> = train.iter().map(|&i| x[i].clone()).collect();
                    let train_y: Vec<u32> = train.iter().map(|&i| y[i]).collect();
                    let model = SvmModel::fit_rows(&products, &train, &train_x, &train_y, params)?;
                    let predicted = model.predict_rows(&products, &train, test_set);
                    let truth: Vec<u32> = test_set.iter().map(|&i| y[i]).collect();
                    let metrics = classification_scores(&truth, &predicted)?;
                    Ok(FoldResult {
                        test_indices: test_set.clone(),
                        strict_accuracy: metrics.accuracy,
                        lenient_accuracy: lenient_accuracy(&truth, &predicted, adjacent)?,
                        predicted,
                        metrics,
                    })
                })
                .collect::<Result<Vec<FoldResult>, ScoreError>>()?;
            let count = folds.len() as f64;
            Ok(SvmCvResult {
                mean_strict_accuracy: folds.iter().map(|f| f.strict_accuracy).sum::<f64>() / count,
                mean_lenient_accuracy: folds.iter().map(|f| f.lenient_accuracy).sum::<f64>() / count,
                folds,
            })
        })
        .collect()
}
