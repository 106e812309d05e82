//! A documented, seeded stratified k-fold splitter.
//!
//! sklearn's `StratifiedKFold(shuffle=True, random_state=…)` draws from numpy's
//! RNG, which cannot be reproduced here, so this splitter defines its own
//! deterministic rule (tests against sklearn use folds exported from Python):
//!
//! 1. classes are taken in ascending label order; the sample indices of each class,
//!    in ascending order, are shuffled (rand 0.10's Fisher–Yates `shuffle`) with a
//!    single `ChaCha8Rng::seed_from_u64(seed)` stream shared by all classes in that order;
//! 2. the shuffled lists are concatenated, and the sample at position p of the
//!    concatenation goes to test fold `p mod k`.
//!
//! Each class is spread over the folds as evenly as possible (per-fold counts of a
//! class differ by at most one), fold sizes differ by at most one, and a small class
//! continues where the previous class stopped instead of always starting at fold 0.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::ScoreError;

/// Test-set indices (ascending) of each of `folds` stratified folds of the labels
/// `y`; every sample is in exactly one test set. Needs 2 <= folds <= y.len().
pub fn stratified_folds(y: &[u32], folds: usize, seed: u64) -> Result<Vec<Vec<usize>>, ScoreError> {
    if folds < 2 || folds > y.len() {
        return Err(ScoreError::InvalidFoldCount { folds, samples: y.len() });
    }
    let mut classes = y.to_vec();
    classes.sort_unstable();
    classes.dedup();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut test_sets = vec![Vec::new(); folds];
    let mut position = 0usize;
    for class in classes {
        let mut members: Vec<usize> = (0..y.len()).filter(|&i| y[i] == class).collect();
        members.shuffle(&mut rng);
        for index in members {
            test_sets[position % folds].push(index);
            position += 1;
        }
    }
    for test_set in &mut test_sets {
        test_set.sort_unstable();
    }
    Ok(test_sets)
}
