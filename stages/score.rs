//! `score`: a clustering against ground-truth phases, on its own.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use arrow_array::Float64Array;
use clap::Parser;

use celltopo::stage::cluster::ClusterOn;
use celltopo::stage::score::{Combination, ScoreParams, score};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Scores a clustering against phase labels: one-to-one accuracy (clusters matched to phases
/// by the Hungarian algorithm), many-to-one accuracy (each cluster its majority phase), macro
/// and weighted precision/recall/F1, ARI, NMI, the confusion matrix (JSON) and a breakdown
/// (JSON: per J_BO slice with --catalog, per phase the clusters it went to, per cluster the
/// phases it holds).
/// Input: --clusters with `sim, cluster` (as `cluster` writes), --labels with `sim, phase`
/// (Parquet or CSV; a null or empty phase, or a sim not listed, is unlabelled: counted, not scored;
/// a sim listed twice with different phases is refused), optional
/// --catalog with `sim, j_bo`.
/// Output: one row; the combination columns (population … reduction) are "-" and `group` null,
/// and `cluster_on` says whether every clustered row was labelled ("scored") or not ("all").
/// Example:
///   score --clusters clusters.parquet --labels labels.csv --out score.parquet
#[derive(Parser)]
#[command(name = "score", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// The clustering (`sim, cluster`).
    #[arg(long)]
    clusters: PathBuf,
    /// The labels (`sim, phase`).
    #[arg(long)]
    labels: PathBuf,
    /// A table with `sim, j_bo`, for accuracy per J_BO slice.
    #[arg(long)]
    catalog: Option<PathBuf>,
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    let mut inputs = vec![args.clusters.as_path(), args.labels.as_path()];
    inputs.extend(args.catalog.as_deref());
    celltopo::output::check_file(&args.out, &inputs)?;
    let clusters = Table::read_any(&args.clusters)?;
    let labels = Table::read_any(&args.labels)?;
    let catalog = args.catalog.as_deref().map(Table::read_any).transpose()?;
    let phase_of = celltopo::stage::labels::phase_of_sims(&labels)?;
    let every_row_labelled = clusters.string_column("sim")?.iter().all(|sim| matches!(phase_of.get(sim), Some(Some(_))));
    let dash = || "-".to_string();
    let params = ScoreParams {
        combination: Combination { population: dash(), family: dash(), cell_types: dash(), feature: dash(), reduction: dash(), group: None },
        cluster_on: if every_row_labelled { ClusterOn::Scored } else { ClusterOn::All },
    };
    let batch = score(&clusters, &labels, catalog.as_ref(), &params)?;
    let mut inputs = vec![("clusters", args.clusters.as_path()), ("labels", args.labels.as_path())];
    if let Some(path) = &args.catalog {
        inputs.push(("catalog", path.as_path()));
    }
    write_standalone(StageKind::Score, &params, &inputs, &batch, &[], &args.out)?;
    let accuracy = batch.column_by_name("accuracy").and_then(|c| c.as_any().downcast_ref::<Float64Array>()).map_or(f64::NAN, |a| a.value(0));
    eprintln!("wrote {} (one-to-one accuracy {accuracy:.3})", args.out.display());
    Ok(ExitCode::SUCCESS)
}
