//! `svm`: the supervised check (the paper's Note S1) on any embedding, on its own.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::config::SvmSection;
use celltopo::stage::score::Combination;
use celltopo::stage::svm::{SvmTaskParams, svm};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Cross-validated accuracy of an RBF soft-margin SVM (gamma = 1 / (features × variance), as
/// scikit-learn's 'scale') on the labelled rows of an embedding, one row per C: stratified
/// k-fold (leave-one-out when --folds is at least the number of labelled rows), strict and
/// lenient (confusions between --adjacent phases forgiven).
/// Input: --input with an id column (`sim`, or --id) and a vector column (`embedding`, or
/// --column), as `cluster` takes; --labels with `sim, phase` (Parquet or CSV; a null or empty phase = unlabelled).
/// Output: `c, n_scored, folds, strict_accuracy, lenient_accuracy, not_applicable` (and the
/// combination columns population … reduction, "-", and a null `group`). Labels that cannot train a classifier
/// (one phase, or a phase so rare that some fold trains without it) are not an error: the
/// accuracies are null and `not_applicable` says why.
/// Example:
///   svm --input embedding.parquet --labels labels.parquet --c 0.5,1,2 --adjacent iv-v,v-vi --out svm.parquet
#[derive(Parser)]
#[command(name = "svm", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// The embedding table.
    #[arg(long)]
    input: PathBuf,
    /// The labels (`sim, phase`).
    #[arg(long)]
    labels: PathBuf,
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
    /// Soft-margin penalties.
    #[arg(long, value_delimiter = ',', default_values_t = SvmSection::default().c)]
    c: Vec<f64>,
    /// Folds of the stratified cross-validation.
    #[arg(long, default_value_t = SvmSection::default().folds)]
    folds: usize,
    /// Seed of the fold assignment.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Pairs of phases whose confusion the lenient score forgives (`a-b`, comma-separated).
    #[arg(long, value_delimiter = ',')]
    adjacent: Vec<String>,
    /// The id column of the input.
    #[arg(long, default_value = "sim")]
    id: String,
    /// The vector column of the input.
    #[arg(long, default_value = "embedding")]
    column: String,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    celltopo::output::check_file(&args.out, &[args.input.as_path(), args.labels.as_path()])?;
    if args.folds < 2 {
        bail!("--folds {}: allowed >= 2", args.folds);
    }
    if let Some(c) = args.c.iter().find(|c| !(c.is_finite() && **c > 0.0)) {
        bail!("--c {c}: allowed finite values > 0");
    }
    let adjacent = args
        .adjacent
        .iter()
        .map(|pair| match pair.split_once('-') {
            Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.to_string(), b.to_string())),
            _ => bail!("--adjacent {pair:?}: expected two phases joined by '-', e.g. iv-v"),
        })
        .collect::<Result<Vec<_>>>()?;
    let mut embedding = Table::read(&args.input)?;
    embedding.rename_column(&args.id, "sim").with_context(|| format!("--id {}", args.id))?;
    embedding.rename_column(&args.column, "embedding").with_context(|| format!("--column {}", args.column))?;
    let labels = Table::read_any(&args.labels)?;
    let dash = || "-".to_string();
    let params = SvmTaskParams {
        combination: Combination { population: dash(), family: dash(), cell_types: dash(), feature: dash(), reduction: dash(), group: None },
        c: args.c.clone(),
        folds: args.folds,
        seed: args.seed,
        adjacent,
    };
    let batch = svm(&embedding, &labels, &params)?;
    write_standalone(StageKind::Svm, &params, &[("embedding", args.input.as_path()), ("labels", args.labels.as_path())], &batch, &[], &args.out)?;
    eprintln!("wrote {} ({} values of C)", args.out.display(), batch.num_rows());
    let written = Table { path: args.out.clone(), batch, metadata: Default::default() };
    if let Some(reason) = written.nullable_string_column("not_applicable")?.into_iter().flatten().next() {
        eprintln!("the SVM is not applicable to these labels: {reason}");
    }
    Ok(ExitCode::SUCCESS)
}
