//! `orderparams`: radial and angular distribution functions of cell positions.

use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Parser;

use celltopo::config::default_type_names;
use celltopo::features::orderparams::{AngularBins, OrderParams};
use celltopo::stage::diagrams::{FrameSelection, resolve_subsets};
use celltopo::stage::features::{META_SHAPES, OrderparamsParams, orderparams};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// The authors' classical order parameters of every (sim, frame): per subset, the radial block
/// (homotypic then heterotypic cumulative pair fractions on r = linspace(0, r_max, n_r)) and the
/// angular distribution (n_theta bins over [0, 2π)). Input: positions with `x, y, cell_type`
/// (optional `sim, frame, step`). Output: `sim, frame, step, subset, rdf, adf`. Example:
///   orderparams --input positions.parquet --out op.parquet --frame final
#[derive(Parser)]
#[command(name = "orderparams", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Which frames: `all`, `final` (the last of each sim), or a step number.
    #[arg(long, default_value = "all")]
    frame: String,
    #[arg(long, default_value_t = OrderParams::default().r_max)]
    r_max: f64,
    #[arg(long, default_value_t = OrderParams::default().n_r)]
    n_r: usize,
    #[arg(long, default_value_t = OrderParams::default().n_theta)]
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
    args.io.check(&[])?;
    let input = args.io.input.as_path();
    if args.types == 0 {
        bail!("--types 0: allowed >= 1");
    }
    let frames: FrameSelection = args.frame.parse().map_err(|e| anyhow::anyhow!("--frame {e}"))?;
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
    let params = OrderparamsParams { frames, subsets, order };
    let positions = Table::read_any(input)?;
    // A cell of a type beyond --types belongs to no per-type subset: refused, not left out.
    if let Some(largest) = positions.u64_column("cell_type")?.into_iter().max()
        && largest >= args.types as u64
    {
        bail!("{}: column `cell_type` holds {largest}; with --types {} allowed 0 ..= {} (raise --types)", input.display(), args.types, args.types - 1);
    }
    let (batch, shapes) = orderparams(&positions, &params)?;
    write_standalone(StageKind::Orderparams, &params, &[("positions", input)], &batch, &[(META_SHAPES, shapes)], &args.io.out)?;
    eprintln!("wrote {} ({} rows)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
