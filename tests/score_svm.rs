//! The RBF SVM and its cross-validation against sklearn.svm.SVC on the same folds
//! (tests/fixtures/score/svm.json, made by make_fixtures.py), the stratified
//! splitter's contract, and the lenient scorer by hand.

use std::collections::BTreeMap;

use celltopo::score::{Gamma, ScoreError, SvmModel, SvmParams, cross_validate_svm, cross_validate_svm_on_folds, lenient_accuracy, stratified_folds};
use serde::Deserialize;

#[derive(Deserialize)]
struct FoldRun {
    gamma: f64,
    intercept: Vec<f64>,
    support: Vec<usize>,
    dual_coef: Vec<Vec<f64>>,
    n_support: Vec<usize>,
    decision: Vec<Vec<f64>>,
    predicted: Vec<u32>,
    default_decision: Vec<Vec<f64>>,
    default_predicted: Vec<u32>,
    strict_accuracy: f64,
    lenient_accuracy: f64,
}

#[derive(Deserialize)]
struct Run {
    c: f64,
    folds: Vec<FoldRun>,
    mean_strict_accuracy: f64,
    mean_lenient_accuracy: f64,
}

#[derive(Deserialize)]
struct Dataset {
    name: String,
    x: Vec<Vec<f64>>,
    y: Vec<u32>,
    adjacent: Vec<(u32, u32)>,
    folds: Vec<Vec<usize>>,
    runs: Vec<Run>,
}

#[derive(Deserialize)]
struct Fixture {
    datasets: Vec<Dataset>,
}

fn load() -> Fixture {
    let path = format!("{}/tests/fixtures/score/svm.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("readable")).expect("parses")
}

fn params(c: f64) -> SvmParams {
    SvmParams { c, gamma: Gamma::Scale, tol: 1e-3 }
}

/// sklearn's dual_coef_ (n_classes - 1 rows, one column per support vector, SVs
/// grouped by class) unpacked to libsvm's per-pair coefficients keyed by the
/// original sample index: the SV of class m has coefficient row `j - 1` in pair
/// (m, j), j > m, and row `i` in pair (i, m), i < m.
fn sklearn_pair_coefficients(run: &FoldRun, classes: usize) -> Vec<BTreeMap<usize, f64>> {
    let mut class_of_sv = Vec::new();
    for (class, &count) in run.n_support.iter().enumerate() {
        class_of_sv.extend(std::iter::repeat_n(class, count));
    }
    let mut pairs = Vec::new();
    for i in 0..classes {
        for j in i + 1..classes {
            let mut coefficients = BTreeMap::new();
            for (sv, &class) in class_of_sv.iter().enumerate() {
                let value = if class == i {
                    run.dual_coef[j - 1][sv]
                } else if class == j {
                    run.dual_coef[i][sv]
                } else {
                    continue;
                };
                if value != 0.0 {
                    coefficients.insert(run.support[sv], value);
                }
            }
            pairs.push(coefficients);
        }
    }
    pairs
}

#[test]
fn svm_without_shrinking_matches_sklearn_fold_by_fold() {
    for dataset in load().datasets {
        let n = dataset.y.len();
        let classes = {
            let mut c = dataset.y.clone();
            c.sort_unstable();
            c.dedup();
            c.len()
        };
        for run in &dataset.runs {
            for (fold, (test, expected)) in dataset.folds.iter().zip(&run.folds).enumerate() {
                let what = format!("{} C={} fold {fold}", dataset.name, run.c);
                let train: Vec<usize> = (0..n).filter(|i| !test.contains(i)).collect();
                let train_x: Vec<Vec<f64>> = train.iter().map(|&i| dataset.x[i].clone()).collect();
                let train_y: Vec<u32> = train.iter().map(|&i| dataset.y[i]).collect();
                let model = SvmModel::fit(&train_x, &train_y, &params(run.c)).expect("fits");
                assert!((model.gamma - expected.gamma).abs() <= 1e-12 * expected.gamma, "{what}: gamma");

                // Same support vectors and dual coefficients per pair. The same SMO
                // path is followed, so differences are rounding only (1e-9 is far
                // below the 1e-3 stopping tolerance).
                let sklearn_pairs = sklearn_pair_coefficients(expected, classes);
                for (pair, (model_pair, theirs)) in model.pairs.iter().zip(&sklearn_pairs).enumerate() {
                    let mine: BTreeMap<usize, f64> = model_pair.dual_coefficients.iter().map(|&(row, value)| (train[row], value)).collect();
                    assert_eq!(mine.keys().collect::<Vec<_>>(), theirs.keys().collect::<Vec<_>>(), "{what}: SVs of pair {pair:?}");
                    for (index, value) in &mine {
                        assert!((value - theirs[index]).abs() <= 1e-9, "{what}: dual coef of {index}: {value} vs {}", theirs[index]);
                    }
                }
                for (pair, (model_pair, intercept)) in model.pairs.iter().zip(&expected.intercept).enumerate() {
                    assert!((-model_pair.rho - intercept).abs() <= 1e-9, "{what}: intercept of pair {pair}");
                }
                for (k, &sample) in test.iter().enumerate() {
                    let decisions = model.decision_values(&dataset.x[sample]).expect("valid point");
                    for (mine, theirs) in decisions.iter().zip(&expected.decision[k]) {
                        assert!((mine - theirs).abs() <= 1e-9, "{what}: decision of sample {sample}: {mine} vs {theirs}");
                    }
                    assert_eq!(model.predict(&dataset.x[sample]).expect("valid"), expected.predicted[k], "{what}: sample {sample}");
                }
            }
        }
    }
}

#[test]
fn predictions_match_sklearn_default_shrinking_svc() {
    // sklearn's default SVC shrinks: another SMO path to the same tolerance. The
    // predictions must agree except where sklearn's own decision value is within
    // the tolerance of 0 (the class is then not determined at tol = 1e-3).
    for dataset in load().datasets {
        let n = dataset.y.len();
        for run in &dataset.runs {
            for (fold, (test, expected)) in dataset.folds.iter().zip(&run.folds).enumerate() {
                let train: Vec<usize> = (0..n).filter(|i| !test.contains(i)).collect();
                let train_x: Vec<Vec<f64>> = train.iter().map(|&i| dataset.x[i].clone()).collect();
                let train_y: Vec<u32> = train.iter().map(|&i| dataset.y[i]).collect();
                let model = SvmModel::fit(&train_x, &train_y, &params(run.c)).expect("fits");
                for (k, &sample) in test.iter().enumerate() {
                    let decisions = model.decision_values(&dataset.x[sample]).expect("valid");
                    let mut max_difference: f64 = 0.0;
                    for (mine, theirs) in decisions.iter().zip(&expected.default_decision[k]) {
                        max_difference = max_difference.max((mine - theirs).abs());
                    }
                    assert!(max_difference <= 1e-2, "{} C={} fold {fold}: decision differs by {max_difference}", dataset.name, run.c);
                    let near_zero = expected.default_decision[k].iter().any(|d| d.abs() <= 1e-3);
                    if !near_zero {
                        assert_eq!(model.predict(&dataset.x[sample]).expect("valid"), expected.default_predicted[k]);
                    }
                }
            }
        }
    }
}

#[test]
fn cross_validation_on_sklearn_folds_gives_sklearn_scores() {
    for dataset in load().datasets {
        for run in &dataset.runs {
            let result = cross_validate_svm_on_folds(&dataset.x, &dataset.y, &params(run.c), &dataset.folds, &dataset.adjacent).expect("valid");
            for (fold, (mine, theirs)) in result.folds.iter().zip(&run.folds).enumerate() {
                assert_eq!(mine.predicted, theirs.predicted, "{} C={} fold {fold}", dataset.name, run.c);
                assert!((mine.strict_accuracy - theirs.strict_accuracy).abs() < 1e-12);
                assert!((mine.lenient_accuracy - theirs.lenient_accuracy).abs() < 1e-12);
            }
            assert!((result.mean_strict_accuracy - run.mean_strict_accuracy).abs() < 1e-12);
            assert!((result.mean_lenient_accuracy - run.mean_lenient_accuracy).abs() < 1e-12);
        }
    }
}

#[test]
fn stratified_folds_partition_and_stratify() {
    let y: Vec<u32> = (0..103).map(|i| [4, 4, 4, 1, 1, 9, 4, 1][i % 8]).collect();
    let folds = stratified_folds(&y, 5, 42).expect("valid");
    let mut seen = vec![0; y.len()];
    for fold in &folds {
        assert!(fold.windows(2).all(|w| w[0] < w[1]), "ascending test indices");
        for &i in fold {
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&count| count == 1), "every sample in exactly one test set");
    let sizes: Vec<usize> = folds.iter().map(Vec::len).collect();
    assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "fold sizes {sizes:?}");
    for class in [1, 4, 9] {
        let per_fold: Vec<usize> = folds.iter().map(|f| f.iter().filter(|&&i| y[i] == class).count()).collect();
        assert!(per_fold.iter().max().unwrap() - per_fold.iter().min().unwrap() <= 1, "class {class}: {per_fold:?}");
    }
    assert_eq!(stratified_folds(&y, 5, 42).expect("valid"), folds, "same seed, same folds");
    assert_ne!(stratified_folds(&y, 5, 43).expect("valid"), folds, "another seed shuffles differently");
    assert_eq!(stratified_folds(&y, 1, 0), Err(ScoreError::InvalidFoldCount { folds: 1, samples: 103 }));
    assert_eq!(stratified_folds(&[1, 2], 3, 0), Err(ScoreError::InvalidFoldCount { folds: 3, samples: 2 }));
}

#[test]
fn seeded_cross_validation_is_deterministic_across_thread_counts() {
    let dataset = load().datasets.into_iter().find(|d| d.name == "four_overlapping_10d").expect("dataset");
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| cross_validate_svm(&dataset.x, &dataset.y, &params(1.0), 5, 7, &dataset.adjacent).expect("valid"))
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn lenient_accuracy_by_hand() {
    // 1→2 adjacent, 2→2 right, 3→4 adjacent (pair given as (4, 3)), 4→1 wrong.
    let accuracy = lenient_accuracy(&[1, 2, 3, 4], &[2, 2, 4, 1], &[(1, 2), (4, 3)]).expect("valid");
    assert_eq!(accuracy, 0.75);
    assert_eq!(lenient_accuracy(&[1, 2, 3, 4], &[2, 2, 4, 1], &[]).expect("valid"), 0.25);
}

#[test]
fn invalid_svm_inputs_are_errors() {
    let x = vec![vec![0.0], vec![1.0], vec![2.0]];
    assert!(matches!(SvmModel::fit(&x, &[1, 2, 1], &SvmParams { c: 0.0, ..SvmParams::default() }), Err(ScoreError::InvalidParameter { name: "c", .. })));
    assert!(matches!(
        SvmModel::fit(&x, &[1, 2, 1], &SvmParams { gamma: Gamma::Value(-1.0), ..SvmParams::default() }),
        Err(ScoreError::InvalidParameter { name: "gamma", .. })
    ));
    assert_eq!(SvmModel::fit(&x, &[3, 3, 3], &SvmParams::default()).err(), Some(ScoreError::SingleClass { class: 3 }));
    assert!(matches!(SvmModel::fit(&x, &[1, 2], &SvmParams::default()), Err(ScoreError::LengthMismatch { .. })));
    let model = SvmModel::fit(&x, &[1, 2, 1], &SvmParams::default()).expect("fits");
    assert!(matches!(model.predict(&[0.0, 1.0]), Err(ScoreError::RaggedRows { .. })));
    let overlapping = vec![vec![0], vec![0, 1]];
    assert!(matches!(cross_validate_svm_on_folds(&x, &[1, 2, 1], &SvmParams::default(), &overlapping, &[]), Err(ScoreError::InvalidFold { fold: 1, .. })));
}

#[test]
fn svm_params_from_configuration() {
    let parsed: SvmParams = serde_json::from_str(r#"{"c": 0.5, "gamma": "scale", "tol": 0.001}"#).expect("parses");
    assert_eq!(parsed, SvmParams { c: 0.5, gamma: Gamma::Scale, tol: 1e-3 });
    let fixed: SvmParams = serde_json::from_str(r#"{"c": 2, "gamma": {"value": 0.25}, "tol": 0.01}"#).expect("parses");
    assert_eq!(fixed.gamma, Gamma::Value(0.25));
    assert!(serde_json::from_str::<SvmParams>(r#"{"c": 1, "gamma": "scale", "tol": 0.001, "kernel": "rbf"}"#).is_err());
}
