//! `phases`: the objective phase annotator on final frames.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::phases::PhaseParams;
use celltopo::stage::phases::{PhasesParams, phases};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Names the paper's phase (i–xv) of the final frame of every simulation in the input, from
/// measured quantities: clusters at the contact distance, heterotypic contacts against random
/// mixing, core/shell segregation, domain shape and packing. Two cell types (0 blue, 1 orange);
/// cells of any other type are left out (the paper scores three-type runs by their blue–orange
/// pattern).
/// Input: positions with `x, y, cell_type` (optional `sim, frame, step`; the last frame of each
/// sim is used). Output: `sim, phase, reason`, then every measure. Examples:
///   phases --input sim.parquet --half-width 20 --out phases.parquet
///   phases --input grown.parquet --half-width 10 --starting-blue-share 0.6 --out phases.parquet
#[derive(Parser)]
#[command(name = "phases", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Half-width L of the periodic box [-L, L)^2.
    #[arg(long, value_name = "L")]
    half_width: f64,
    /// A YAML or JSON file of thresholds (the fields of pipeline.yaml's `phases:` section);
    /// those left out keep their defaults.
    #[arg(long, value_name = "FILE")]
    thresholds: Option<std::path::PathBuf>,
    /// For a proliferating run: blue's share of the blue and orange cells at the start (0.6 for
    /// the paper's 60:40). Partially sorted clusters whose share has moved from it are then
    /// xiv or xv; without it (a constant population) they are v.
    #[arg(long, value_name = "SHARE")]
    starting_blue_share: Option<f64>,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    args.io.check(&args.thresholds.as_deref().into_iter().collect::<Vec<_>>())?;
    let input = args.io.input.as_path();
    let annotator: PhaseParams = match &args.thresholds {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
            // The parser calls its input `<input>`; name the file instead.
            serde_saphyr::from_str(&text).map_err(|e| {
                anyhow::anyhow!("{}: not a table of phase thresholds: {}", path.display(), e.to_string().replace("<input>", &path.display().to_string()))
            })?
        }
        None => PhaseParams::default(),
    };
    let half_width = args.half_width;
    if !(half_width.is_finite() && half_width > 0.0) {
        bail!("--half-width {half_width}: allowed a finite half-width > 0");
    }
    let params = PhasesParams { half_width, annotator, starting_blue_share: args.starting_blue_share };
    let batch = phases(&Table::read_any(input)?, &params)?;
    write_standalone(StageKind::Phases, &params, &[("positions", input)], &batch, &[], &args.io.out)?;
    eprintln!("wrote {} ({} simulations)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
