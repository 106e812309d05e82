//! `embed`: a reduction of feature vectors, on its own.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use arrow_schema::DataType;
use clap::Parser;

use celltopo::config::AnalysisSection;
use celltopo::embed::{AeParams, Matrix, Method, PcaParams, PhateParams, Preprocess, UmapParams};
use celltopo::stage::embed::{Block, EmbedParams, META_INFO, embed_matrices};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Reduces feature vectors to a few dimensions, each block on its own and the results side by
/// side (the paper's layout: 20 dimensions per block), as the pipeline's `embed` stage does.
/// Input: Parquet (any codec) with one row per sample: an id column (`sim`, or --id) and one or
/// more vector columns (FixedSizeList or equal-length List of Float32 or Float64); --columns
/// picks the blocks (default: every vector column, in table order). Several --input files are
/// read as one table (their rows one after the other; the same columns in each).
/// Output: `sim` (the id), `embedding` (FixedSizeList<Float32>); the reduction's diagnostics
/// (explained variance, final loss, …) as JSON in the footer key `celltopo.info`.
/// Example:
///   embed --input images.parquet --columns h0,h1 --method pca --dims 20 --out embedding.parquet
#[derive(Parser)]
#[command(name = "embed", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// Feature table(s).
    #[arg(long, required = true)]
    input: Vec<PathBuf>,
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
    /// The reduction; `none` concatenates the raw blocks.
    #[arg(long, value_enum)]
    method: MethodArg,
    /// Dimensions per block.
    #[arg(long, default_value_t = AnalysisSection::default().dims)]
    dims: usize,
    /// Seed of the randomised reductions (UMAP, PHATE, the autoencoder).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The id column.
    #[arg(long, default_value = "sim")]
    id: String,
    /// The vector columns to reduce, one block each (comma-separated).
    #[arg(long, value_delimiter = ',')]
    columns: Vec<String>,
    /// Standardise each column of each block before the reduction (sklearn's StandardScaler).
    #[arg(long)]
    standardise: bool,
    /// Divide each row of each block by its largest absolute value first.
    #[arg(long)]
    normalise_max: bool,
}

#[derive(clap::ValueEnum, Clone, Copy)]
enum MethodArg {
    None,
    Pca,
    Umap,
    Phate,
    Autoencoder,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn is_vector(data_type: &DataType) -> bool {
    matches!(data_type, DataType::FixedSizeList(..) | DataType::List(_) | DataType::LargeList(_))
}

fn run(args: Args) -> Result<ExitCode> {
    celltopo::output::check_file(&args.out, &args.input.iter().map(PathBuf::as_path).collect::<Vec<_>>())?;
    if args.dims == 0 {
        bail!("--dims 0: allowed >= 1");
    }
    let tables: Vec<Table> = args.input.iter().map(|p| Table::read(p)).collect::<Result<_, _>>()?;
    let columns: Vec<String> = if args.columns.is_empty() {
        tables[0].batch.schema().fields().iter().filter(|f| f.name() != &args.id && is_vector(f.data_type())).map(|f| f.name().clone()).collect()
    } else {
        args.columns.clone()
    };
    if columns.is_empty() {
        bail!("{}: no vector column (a FixedSizeList or List of floats) besides `{}`", args.input[0].display(), args.id);
    }
    let mut sims = Vec::new();
    let mut blocks: Vec<Matrix> = columns.iter().map(|_| Matrix { rows: 0, cols: 0, data: Vec::new() }).collect();
    for table in &tables {
        sims.extend(table.string_column(&args.id).with_context(|| format!("--id {}", args.id))?);
        for (name, block) in columns.iter().zip(blocks.iter_mut()) {
            let (width, values) = table.finite_vector_column(name)?;
            if block.rows > 0 && block.cols != width {
                bail!("{}: column `{name}` has {width} values per row, {} in the first input", table.path.display(), block.cols);
            }
            block.cols = width;
            block.rows += values.len() / width.max(1);
            block.data.extend(values);
        }
    }
    let reduction = match args.method {
        MethodArg::None => Method::None {},
        MethodArg::Pca => Method::Pca(PcaParams::default()),
        MethodArg::Umap => Method::Umap(UmapParams::default()),
        MethodArg::Phate => Method::Phate(PhateParams::default()),
        MethodArg::Autoencoder => Method::Autoencoder(AeParams::default()),
    };
    let params = EmbedParams {
        blocks: columns.iter().map(|c| Block { subset: "-".into(), column: c.clone() }).collect(),
        reduction,
        preprocess: Preprocess { normalise_max: args.normalise_max, log1p: false, standardise: args.standardise },
        dims: args.dims,
        seed: args.seed,
        joint: false,
    };
    let (batch, info) = embed_matrices(sims, &blocks, &params)?;
    let inputs: Vec<(&str, &std::path::Path)> = args.input.iter().map(|p| ("features", p.as_path())).collect();
    write_standalone(StageKind::Embed, &params, &inputs, &batch, &[(META_INFO, info.to_string())], &args.out)?;
    eprintln!("wrote {} ({} rows, {} blocks)", args.out.display(), batch.num_rows(), columns.len());
    Ok(ExitCode::SUCCESS)
}
