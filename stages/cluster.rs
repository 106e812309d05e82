//! `cluster`: Ward clustering of an embedding, on its own.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use arrow_array::UInt32Array;
use clap::Parser;

use celltopo::stage::cluster::{ClusterOn, ClusterParams, META_LINKAGE, cluster};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Ward's minimum-variance hierarchical clustering of the rows of an embedding, cut into at
/// most K clusters numbered 1..=K as scipy's `fcluster(linkage(X, 'ward'), K, 'maxclust')`
/// numbers them.
/// Input: Parquet (any codec) with an id column (`sim`, or --id) and a vector column
/// (`embedding`, or --column): a FixedSizeList or equal-length List of Float32 or Float64.
/// Output: `sim` (the input's id), `cluster` (UInt32), and the linkage in scipy's layout (one
/// [a, b, distance, size] row per merge, as JSON) in the footer key `celltopo.linkage`; in
/// Python:
///   json.loads(pl.read_parquet_metadata("clusters.parquet")["celltopo.linkage"])
/// With --labels (`sim, phase`), K defaults to the number of phases among the labelled rows,
/// and --on scored clusters only those (the paper's protocol).
/// Example:
///   cluster --input embedding.parquet --k 12 --out clusters.parquet
#[derive(Parser)]
#[command(name = "cluster", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// The embedding table.
    #[arg(long)]
    input: PathBuf,
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
    /// Number of clusters (default with --labels: their number of phases).
    #[arg(long, required_unless_present = "labels")]
    k: Option<usize>,
    /// The id column of the input.
    #[arg(long, default_value = "sim")]
    id: String,
    /// The vector column of the input.
    #[arg(long, default_value = "embedding")]
    column: String,
    /// Labels `sim, phase` (a null or empty phase = unlabelled; a sim listed twice with different
    /// phases is refused), for K and for --on scored.
    #[arg(long)]
    labels: Option<PathBuf>,
    /// Which rows Ward clusters: every row, or (with --labels) the labelled ones.
    #[arg(long, value_enum, default_value_t = OnArg::All)]
    on: OnArg,
}

#[derive(clap::ValueEnum, Clone, Copy)]
enum OnArg {
    All,
    Scored,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    let mut inputs = vec![args.input.as_path()];
    inputs.extend(args.labels.as_deref());
    celltopo::output::check_file(&args.out, &inputs)?;
    let on = match args.on {
        OnArg::All => ClusterOn::All,
        OnArg::Scored => ClusterOn::Scored,
    };
    if on == ClusterOn::Scored && args.labels.is_none() {
        bail!("--on scored needs --labels");
    }
    if args.k == Some(0) {
        bail!("--k 0: allowed 1 ..= the number of rows");
    }
    let mut embedding = Table::read(&args.input)?;
    embedding.rename_column(&args.id, "sim").with_context(|| format!("--id {}", args.id))?;
    embedding.rename_column(&args.column, "embedding").with_context(|| format!("--column {}", args.column))?;
    let labels = args.labels.as_deref().map(Table::read_any).transpose()?;
    let params = ClusterParams { k: args.k, on };
    let (batch, linkage) = cluster(&embedding, labels.as_ref(), &params).with_context(|| format!("clustering {}", args.input.display()))?;
    let mut inputs = vec![("embedding", args.input.as_path())];
    if let Some(path) = &args.labels {
        inputs.push(("labels", path.as_path()));
    }
    write_standalone(StageKind::Cluster, &params, &inputs, &batch, &[(META_LINKAGE, linkage)], &args.out)?;
    let clusters: BTreeSet<u32> = batch.column(1).as_any().downcast_ref::<UInt32Array>().map(|a| a.values().iter().copied().collect()).unwrap_or_default();
    let clusters = clusters.len();
    eprintln!("wrote {} ({} rows, {clusters} clusters)", args.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
