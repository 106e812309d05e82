//! `steady`: whether, and from which step, a simulation's pattern stops changing.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::stage::steady::{SteadyTaskParams, steady};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::steady::SteadyParams;
use celltopo::table::Table;

/// Summarises every stored frame of each simulation in the input (clusters at the contact
/// distance, the largest cluster, mean contacts, total persistence of the H0 and H1 Rips
/// diagrams of all cells, minimum-image distance) and finds the step from which each summary
/// stops drifting: a window of 20 % of the run drifts when its least-squares slope is more than
/// 3 standard errors from zero and changes the series by more than 5 %. Input: positions with
/// `x, y, cell_type` and `sim, frame, step` (at least 3 frames per sim). Output: one row per
/// sim: `steps`, each series as a list, `steady_from_<series>`, `steady_from`, `steady`. Example:
///   steady --input sim.parquet --half-width 20 --out steady.parquet
#[derive(Parser)]
#[command(name = "steady", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Half-width L of the periodic box [-L, L)^2.
    #[arg(long, value_name = "L")]
    half_width: f64,
    /// Largest edge of the per-frame Rips filtrations.
    #[arg(long, default_value_t = celltopo::topology::RipsOptions::default().threshold)]
    threshold: f64,
    /// A YAML or JSON file of test parameters (the fields of pipeline.yaml's `steady:` section);
    /// those left out keep their defaults.
    #[arg(long, value_name = "FILE")]
    test: Option<std::path::PathBuf>,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    args.io.check(&args.test.as_deref().into_iter().collect::<Vec<_>>())?;
    let input = args.io.input.as_path();
    let test: SteadyParams = match &args.test {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
            // The parser calls its input `<input>`; name the file instead.
            serde_saphyr::from_str(&text).map_err(|e| {
                anyhow::anyhow!(
                    "{}: not a table of steady-state test parameters: {}",
                    path.display(),
                    e.to_string().replace("<input>", &path.display().to_string())
                )
            })?
        }
        None => SteadyParams::default(),
    };
    let half_width = args.half_width;
    if !(half_width.is_finite() && half_width > 0.0) {
        bail!("--half-width {half_width}: allowed a finite half-width > 0");
    }
    let params = SteadyTaskParams { half_width, threshold: args.threshold, test };
    let batch = steady(&Table::read_any(input)?, &params)?;
    write_standalone(StageKind::Steady, &params, &[("positions", input)], &batch, &[], &args.io.out)?;
    eprintln!("wrote {} ({} simulations)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
