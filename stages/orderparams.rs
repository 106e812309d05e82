//! `orderparams`: radial and angular distribution functions of cell positions.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;

use celltopo::config::default_type_names;
use celltopo::features::orderparams::{AngularBins, OrderParams};
use celltopo::stage::diagrams::{FrameSelection, resolve_subsets};
use celltopo::stage::features::{META_SHAPES, OrderparamsParams, orderparams};
use celltopo::stage::{StageKind, run_task_file, write_standalone};
use celltopo::table::Table;

/// The authors' classical order parameters of every (sim, frame): per subset, the radial block
/// (homotypic then heterotypic cumulative pair fractions on r = linspace(0, r_max, n_r)) and the
/// angular distribution (n_theta bins over [0, 2π)). Input: positions with `x, y, cell_type`
/// (optional `sim, frame, step`). Output: `sim, frame, step, subset, rdf, adf`. Example:
///   orderparams --input positions.parquet --out op.parquet --frame final
#[derive(Parser)]
#[command(name = "orderparams", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
    /// A task file from the driver.
    #[arg(long, conflicts_with = "input")]
    task: Option<PathBuf>,
    /// Positions (Parquet with `x, y, cell_type` as indices).
    #[arg(long, required_unless_present = "task")]
    input: Option<PathBuf>,
    /// Which frames: `all`, `final` (the last of each sim), or a step number.
    #[arg(long, default_value = "all")]
    frame: String,
    #[arg(long, default_value_t = 20.0)]
    r_max: f64,
    #[arg(long, default_value_t = 100)]
    n_r: usize,
    #[arg(long, default_value_t = 100)]
    n_theta: usize,
    /// Minimum-image displacements in the periodic box [-L, L)^2 of this half-width.
    #[arg(long, value_name = "L")]
    periodic: Option<f64>,
    /// The authors' angular bins (centres linspace(0, 2π, n), half-width end bins).
    #[arg(long)]
    authors_angular_bins: bool,
    /// Number of cell types (subsets: all and each type).
    #[arg(long, default_value_t = 2)]
    types: usize,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    if let Some(task) = &args.task {
        run_task_file(StageKind::Orderparams, task, &args.out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let frames = match args.frame.as_str() {
        "all" => FrameSelection::All,
        "final" => FrameSelection::Final,
        step => FrameSelection::Step(step.parse().map_err(|_| anyhow::anyhow!("--frame {step:?}: expected all, final or a step number"))?),
    };
    let names = default_type_names(args.types);
    let mut subset_names = vec!["all".to_string()];
    subset_names.extend(names.iter().cloned());
    let subsets = resolve_subsets(&subset_names, &names).map_err(|e| anyhow::anyhow!("subsets{e}"))?;
    let order = OrderParams {
        r_max: args.r_max,
        n_r: args.n_r,
        n_theta: args.n_theta,
        periodic: args.periodic,
        angular_bins: if args.authors_angular_bins { AngularBins::AuthorsLinspace } else { AngularBins::Centred },
    };
    let input = args.input.as_ref().expect("clap requires --input without --task");
    let params = OrderparamsParams { frames, subsets, order };
    let (batch, shapes) = orderparams(&Table::read(input)?, &params)?;
    write_standalone(StageKind::Orderparams, &params, &[("positions", input)], &batch, &[(META_SHAPES, shapes)], &args.out)?;
    eprintln!("wrote {} ({} rows)", args.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
