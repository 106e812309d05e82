//! The `svm` stage: the paper's supervised check (Note S1, Tables S7–S8), cross-validated
//! RBF SVM accuracy on the labelled simulations.

use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::score::Combination;
use super::{StageError, StageKind, TaskSpec};
use crate::labels::phase_order;
use crate::table::{self, Table};

pub const VERSION: u32 = 3;

/// Parameters of an `svm` task; inputs: the embedding and the labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SvmTaskParams {
    pub combination: Combination,
    pub c: Vec<f64>,
    pub folds: usize,
    pub seed: u64,
    pub adjacent: Vec<(String, String)>,
}

/// Cross-validated SVM accuracy on the labelled simulations, one row per C.
pub fn svm(embedding: &Table, labels: &Table, params: &SvmTaskParams) -> Result<RecordBatch, StageError> {
    let sims = embedding.string_column("sim")?;
    let (width, values) = embedding.finite_vector_column("embedding")?;
    let phase_of = crate::stage::labels::phase_of_sims(labels)?;
    let mut names: Vec<String> = phase_of.values().flatten().cloned().collect();
    names.sort_by_key(|p| phase_order(p));
    names.dedup();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (row, sim) in sims.iter().enumerate() {
        if let Some(Some(phase)) = phase_of.get(sim) {
            x.push(values[row * width..(row + 1) * width].iter().map(|&v| v as f64).collect::<Vec<f64>>());
            y.push(names.iter().position(|n| n == phase).expect("phase listed") as u32);
        }
    }
    let index = |name: &str| names.iter().position(|n| n == name).map(|i| i as u32);
    // A pair with a phase these simulations lack forgives nothing and is left out; a name that
    // is neither a label here nor one of the paper's phases is a misspelling, refused so that
    // lenient accuracy does not quietly equal strict.
    if let Some(name) = params.adjacent.iter().flat_map(|(a, b)| [a, b]).find(|n| index(n).is_none() && crate::phases::Phase::parse(n).is_none()) {
        return Err(StageError::Unsatisfiable {
            stage: "svm",
            message: format!("adjacent phase {name:?} is neither a phase of {} ({}) nor one of the paper's (i … xv)", labels.path.display(), names.join(", ")),
        });
    }
    let adjacent: Vec<(u32, u32)> = params.adjacent.iter().filter_map(|(a, b)| Some((index(a)?, index(b)?))).collect();
    let c = &params.combination;
    // A sweep with fewer labelled simulations than folds gets leave-one-out instead (recorded
    // in the `folds` column).
    let folds = params.folds.min(x.len());
    let test_sets = if folds >= 2 { crate::score::stratified_folds(&y, folds, params.seed)? } else { Vec::new() };
    let not_applicable = why_not_applicable(&y, &names, &test_sets);
    let cs = params.c.clone();
    let (strict, lenient): (Vec<Option<f64>>, Vec<Option<f64>>) = if not_applicable.is_some() {
        (vec![None; cs.len()], vec![None; cs.len()])
    } else {
        // All penalties on the same folds in one call, which computes the pairwise products once.
        let svm_params: Vec<crate::score::SvmParams> = cs.iter().map(|&c| crate::score::SvmParams { c, ..Default::default() }).collect();
        let results = crate::score::cross_validate_svm_penalties(&x, &y, &svm_params, &test_sets, &adjacent)?;
        results.iter().map(|r| (Some(r.mean_strict_accuracy), Some(r.mean_lenient_accuracy))).unzip()
    };
    let n = cs.len();
    let (mut fields, mut columns) = c.columns(n);
    fields.extend([
        Field::new("c", DataType::Float64, false),
        Field::new("n_scored", DataType::UInt64, false),
        Field::new("folds", DataType::UInt64, false),
        Field::new("strict_accuracy", DataType::Float64, true),
        Field::new("lenient_accuracy", DataType::Float64, true),
        Field::new("not_applicable", DataType::Utf8, true),
    ]);
    columns.extend::<[ArrayRef; 6]>([
        Arc::new(Float64Array::from(cs)),
        Arc::new(UInt64Array::from(vec![x.len() as u64; n])),
        Arc::new(UInt64Array::from(vec![folds as u64; n])),
        Arc::new(Float64Array::from(strict)),
        Arc::new(Float64Array::from(lenient)),
        Arc::new(StringArray::from(vec![not_applicable; n])),
    ]);
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// Why a cross-validated SVM cannot be scored on these labels, if it cannot: a classifier
/// needs two phases in every training set. A sweep slice that holds one phase only (or a phase
/// so rare that a fold's training set misses it) is a fact about the data, not a failure of
/// the run, so it is reported in the table rather than raised.
fn why_not_applicable(y: &[u32], names: &[String], test_sets: &[Vec<usize>]) -> Option<String> {
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    if y.len() < 2 {
        return Some(format!("cross-validation needs 2 labelled simulations, {} labelled simulation{} found", y.len(), plural(y.len())));
    }
    if y.iter().all(|&class| class == y[0]) {
        return Some(format!("all {} labelled simulations are phase {}; an SVM needs two phases", y.len(), names[y[0] as usize]));
    }
    for (fold, test_set) in test_sets.iter().enumerate() {
        let mut training = (0..y.len()).filter(|i| test_set.binary_search(i).is_err()).map(|i| y[i]);
        let first = training.next()?;
        if training.all(|class| class == first) {
            let missing = (0..names.len() as u32).find(|&class| class != first && y.contains(&class)).expect("two phases are labelled");
            let members = y.iter().filter(|&&class| class == missing).count();
            return Some(format!(
                "fold {} of {} trains on phase {} only (phase {} has {members} labelled simulation{}); label more simulations or lower svm.folds",
                fold + 1,
                test_sets.len(),
                names[first as usize],
                names[missing as usize],
                plural(members)
            ));
        }
    }
    None
}

/// Runs an `svm` task file from the driver.
pub fn run_task(task: &TaskSpec, out: &Path) -> Result<(), StageError> {
    let batch = svm(&Table::read(&task.input("embedding")?.path)?, &Table::read(&task.input("labels")?.path)?, &task.params(StageKind::Svm)?)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::test_table as table;

    /// Simulations on a line with the given phases: phase `i` near 0, phase `ii` near 10, so any
    /// RBF SVM that is trained on both separates them.
    fn line(phases: &[&str]) -> (Table, Table) {
        let sims: Vec<String> = (0..phases.len()).map(|i| format!("s{i}")).collect();
        let x: Vec<f32> = phases.iter().enumerate().map(|(i, p)| if *p == "i" { 0.1 * i as f32 } else { 10.0 + 0.1 * i as f32 }).collect();
        let embedding = table(vec![("sim", Arc::new(StringArray::from(sims.clone()))), ("embedding", Arc::new(table::vector_array(1, x).expect("vectors")))]);
        let labels = table(vec![("sim", Arc::new(StringArray::from(sims))), ("phase", Arc::new(StringArray::from(phases.to_vec())))]);
        (embedding, labels)
    }

    fn params(folds: usize) -> SvmTaskParams {
        let combination = Combination::images_h0(None);
        SvmTaskParams { combination, c: vec![1.0, 10.0], folds, seed: 0, adjacent: Vec::new() }
    }

    fn read(batch: RecordBatch) -> Table {
        Table { path: "svm".into(), batch, metadata: Default::default() }
    }

    #[test]
    fn a_slice_of_one_phase_is_reported_not_applicable() {
        let (embedding, labels) = line(&["i"; 6]);
        let t = read(svm(&embedding, &labels, &params(5)).expect("a one-phase slice is not an error"));
        assert_eq!(t.num_rows(), 2);
        let reasons = t.nullable_string_column("not_applicable").unwrap();
        for reason in &reasons {
            let reason = reason.as_deref().expect("a reason on every row");
            assert!(reason.contains("all 6 labelled simulations are phase i"), "{reason}");
        }
        assert!(t.column("strict_accuracy").unwrap().null_count() == 2 && t.column("lenient_accuracy").unwrap().null_count() == 2);
    }

    #[test]
    fn a_fold_that_would_train_on_one_phase_is_reported_not_applicable() {
        // Five folds over five simulations: the fold that holds the only `ii` trains on `i` alone.
        let (embedding, labels) = line(&["i", "i", "i", "i", "ii"]);
        let t = read(svm(&embedding, &labels, &params(5)).expect("not an error"));
        let reasons = t.nullable_string_column("not_applicable").unwrap();
        let reason = reasons[0].as_deref().expect("a reason");
        assert!(reason.contains("trains on phase i only") && reason.contains("phase ii has 1 labelled simulation"), "{reason}");
    }

    #[test]
    fn fewer_than_two_labelled_simulations_are_reported_not_applicable() {
        let (embedding, labels) = line(&["i"]);
        let t = read(svm(&embedding, &labels, &params(5)).expect("not an error"));
        let reason = t.nullable_string_column("not_applicable").unwrap()[0].clone().expect("a reason");
        assert!(reason.contains("1 labelled simulation"), "{reason}");
        assert_eq!(t.u64_column("folds").unwrap(), [1, 1]);
    }

    #[test]
    fn two_separated_phases_are_scored() {
        let (embedding, labels) = line(&["i", "i", "i", "ii", "ii", "ii"]);
        let t = read(svm(&embedding, &labels, &params(3)).expect("scores"));
        assert_eq!(t.nullable_string_column("not_applicable").unwrap(), [None, None]);
        // Three stratified folds each test one `i` and one `ii` and train on two of each, 10
        // apart on a line: every prediction is right.
        assert_eq!(t.f64_column("strict_accuracy").unwrap(), [1.0, 1.0]);
        assert_eq!(t.u64_column("n_scored").unwrap(), [6, 6]);
    }
}
