//! Scoring of clusterings against ground-truth phases, and the supervised check of
//! the paper's Note S1 (RBF soft-margin SVM, stratified k-fold, lenient accuracy).
//!
//! * [`score_clustering`]: Hungarian matching of clusters to phases on the
//!   contingency table, then sklearn's accuracy, macro and weighted
//!   precision/recall/F1 (`zero_division=0`), the confusion matrix, ARI and NMI
//!   (arithmetic normalisation). [`classification_scores`], [`adjusted_rand_index`]
//!   and [`normalized_mutual_info`] are available on their own.
//! * [`SvmModel`]: a libsvm-compatible one-vs-one RBF C-SVC (see `svm.rs`);
//!   [`cross_validate_svm`] runs it on [`stratified_folds`] and reports strict and
//!   lenient accuracy per fold and their means.
//!
//! # Which averaging reproduces the paper's tables
//!
//! Tables S1–S6 print accuracy, precision, recall and F1. Two facts pin the style:
//! their recall differs from their accuracy (e.g. S1 B+O/H0/PHATE: accuracy 0.91,
//! recall 0.93), and weighted recall always equals accuracy, so **P and R are macro
//! averages**; and every printed F1 equals 2PR/(P+R) of the printed P and R within
//! rounding, so **F1 is the harmonic mean of macro P and macro R**
//! ([`ClassificationScores::f1_of_macro_means`]), not sklearn's `f1_score(average="macro")`.
//! Rows with precision 1.00 but accuracy 0.91–0.99 (S1 B+O rows, S4 B+O/N/A) cannot
//! come from the one-to-one matching with sklearn's macro precision: with k clusters
//! for k phases, if every predicted label were (almost) pure, (almost) every sample
//! would be right. They do fit P and R computed after a **majority-vote** mapping
//! (each cluster to its most frequent phase) while accuracy uses the one-to-one
//! matching; [`Scores::majority_vote`] gives those numbers (see
//! [`MajorityVoteScores`] for the argument). This is a hypothesis about the paper's
//! code that its data would have to confirm; `precision_macro` & co. stay sklearn's
//! numbers on the one-to-one matching.
//!
//! # The lenient scorer (Note S1)
//!
//! The paper says only: "we modified the scoring function to ignore
//! misclassification between adjacent phases in the accuracy computation". Our
//! reading ([`lenient_accuracy`]): a test sample counts as correct when its prediction
//! equals its phase or forms one of the given unordered adjacent pairs with it; the
//! denominator is the number of test samples. The adjacency list is the caller's
//! (which phases touch in the phase diagram is not given in the paper). The strict
//! accuracy is reported beside it.

mod cv;
mod folds;
mod matching;
mod metrics;
mod svm;

pub use cv::{FoldResult, SvmCvResult, cross_validate_svm, cross_validate_svm_on_folds, cross_validate_svm_penalties, lenient_accuracy};
pub use folds::stratified_folds;
pub use matching::{MajorityVoteScores, Scores, score_clustering};
pub use metrics::{ClassificationScores, adjusted_rand_index, classification_scores, normalized_mutual_info};
pub use svm::{Gamma, PairModel, SvmModel, SvmParams};

/// Errors of the `score` module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScoreError {
    /// An input that must not be empty is empty.
    #[error("{field}: empty, at least 1 element is needed")]
    Empty { field: &'static str },
    /// Two inputs that must have the same length do not.
    #[error("{field}: length {found}, expected {expected} (one per sample)")]
    LengthMismatch { field: &'static str, expected: usize, found: usize },
    /// Unmatched clusters need labels above the largest class label.
    #[error("truth: largest class label {max_class} leaves no room for labels of unmatched clusters (must be below u32::MAX - number of clusters)")]
    LabelOverflow { max_class: u32 },
    /// Sample rows have no coordinates.
    #[error("x: row 0 has 0 features, at least 1 is needed")]
    ZeroDimension,
    /// A sample row does not have the expected number of features.
    #[error("x: row {row} has {found} features, expected {expected}")]
    RaggedRows { row: usize, expected: usize, found: usize },
    /// A feature value is NaN or infinite.
    #[error("x: row {row}, column {column} is {value}, only finite values are allowed")]
    NonFinite { row: usize, column: usize, value: f64 },
    /// An SVM parameter is out of range.
    #[error("{name}: {value} is out of range, allowed: {allowed}")]
    InvalidParameter { name: &'static str, value: f64, allowed: &'static str },
    /// Training labels contain a single class.
    #[error("y: all training labels are {class}, at least 2 classes are needed")]
    SingleClass { class: u32 },
    /// The number of folds does not fit the number of samples.
    #[error("folds: {folds} folds for {samples} samples, allowed 2..={samples}")]
    InvalidFoldCount { folds: usize, samples: usize },
    /// Given test sets do not partition the samples.
    #[error("test_sets: fold {fold} invalid: {reason}")]
    InvalidFold { fold: usize, reason: String },
    /// SMO did not reach the tolerance.
    #[error("svm: SMO stopped after {iterations} iterations without reaching tol")]
    NotConverged { iterations: usize },
}
