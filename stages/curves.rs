//! `curves`: persistence curves of diagrams.

use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;

use celltopo::features::curves::{CurveKind, CurveParams};
use celltopo::stage::features::{CurvesParams, META_SHAPES, curves};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Persistence curves of every (sim, frame, subset) diagram of a `diagrams` table: the
/// Gaussian persistence curve PC(t) = Σ (d − b) G_b(t) (1 − G_d(t)) / #bars (σ a standard
/// deviation), or the Betti or life curve, on t = 0, step, …, max_eps − step.
/// Input: Parquet (any codec Polars, pyarrow or pandas write) or CSV with `dim, birth, death`;
/// `sim, frame, step, subset` are carried through when present (absent: the file's stem, 0, 0,
/// "all"), so a diagram from ripser or GUDHI saved as three columns works.
/// Output: `sim, frame, step, subset, h0, h1`. Example:
///   curves --input diagrams.parquet --out curves.parquet --kind betti
#[derive(Parser)]
#[command(name = "curves", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Homology dimensions.
    #[arg(long, value_delimiter = ',', default_value = "0,1")]
    dims: Vec<u8>,
    /// End of the t grid (excluded).
    #[arg(long, default_value_t = CurveParams::default().max_eps)]
    max_eps: f64,
    /// Grid step.
    #[arg(long, default_value_t = CurveParams::default().step)]
    step: f64,
    /// Standard deviation of the Gaussian (Gaussian curve only).
    #[arg(long, default_value_t = CurveParams::default().sigma)]
    sigma: f64,
    /// Which curve.
    #[arg(long, value_enum, default_value_t = Kind::from(CurveParams::default().kind))]
    kind: Kind,
    /// Do not divide by the number of bars (or the total life).
    #[arg(long)]
    no_normalise: bool,
}

#[derive(clap::ValueEnum, Clone, Copy)]
enum Kind {
    /// The Gaussian persistence curve.
    Gaussian,
    /// The number of bars alive at t.
    Betti,
    /// The total life (d − b) of the finite bars alive at t.
    Life,
}

impl From<CurveKind> for Kind {
    fn from(kind: CurveKind) -> Self {
        match kind {
            CurveKind::GaussianPersistence => Kind::Gaussian,
            CurveKind::Betti => Kind::Betti,
            CurveKind::Life => Kind::Life,
        }
    }
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    args.io.check(&[])?;
    let input = args.io.input.as_path();
    let kind = match args.kind {
        Kind::Gaussian => CurveKind::GaussianPersistence,
        Kind::Betti => CurveKind::Betti,
        Kind::Life => CurveKind::Life,
    };
    let curve = CurveParams { max_eps: args.max_eps, step: args.step, sigma: args.sigma, kind, normalise: !args.no_normalise };
    let params = CurvesParams { dims: args.dims.clone(), subsets: None, curve };
    let (batch, shapes) = curves(&Table::read_any(input)?, &params)?;
    write_standalone(StageKind::Curves, &params, &[("diagrams", input)], &batch, &[(META_SHAPES, shapes)], &args.io.out)?;
    eprintln!("wrote {} ({} rows)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
