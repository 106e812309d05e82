//! `spatialstats`: Ripley's L and pair correlation functions of cell positions, on their own.

use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Parser;

use celltopo::config::SpatialstatsSection;
use celltopo::stage::diagrams::{FrameSelection, default_subset_names, resolve_subsets};
use celltopo::stage::features::{META_SHAPES, SpatialstatsParams, StatsWindow, spatialstats};
use celltopo::stage::{StageKind, write_standalone};

/// Ripley's L function and the pair correlation function, the spatial statistics biologists
/// already use, of every (sim, frame): per subset, L(r) = √(K(r)/π) at r = r_max·k/n_r for
/// k = 1 … n_r, and g on each ring between consecutive radii (the first from 0) — of all cells
/// or of one type, or across two types for a pair subset (`T cell+tumour`: cross-type). Under
/// complete spatial randomness L(r) = r and g = 1; above, clustering at that scale; below,
/// dispersion.
/// The window is the periodic box with --periodic (simulations), else each frame's bounding
/// rectangle with the translation edge correction (a section; --correction none to drop it).
/// Input: positions as `diagrams` reads them. Output: `sim, frame, step, subset, l, g` (one
/// value per radius or ring; NaN where a subset has fewer than two cells, or no pair across).
/// Examples:
///   spatialstats --input positions.parquet --periodic 10 --frame final --out l.parquet
///   spatialstats --input cells.csv --type celltype --cell-types auto --r-max 50 --out l.parquet
#[derive(Parser)]
#[command(name = "spatialstats", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    #[command(flatten)]
    positions: celltopo::cli::PositionsArgs,
    /// Which frames: `all`, `final` (the last of each sim), or a step number.
    #[arg(long, default_value = "all")]
    frame: String,
    /// The largest radius.
    #[arg(long, default_value_t = SpatialstatsSection::default().r_max)]
    r_max: f64,
    /// Number of radii, evenly spaced up to --r-max.
    #[arg(long, default_value_t = SpatialstatsSection::default().n_r)]
    n_r: usize,
    /// Minimum-image distances in the periodic box [-L, L)^2 of this half-width L.
    #[arg(long, value_name = "L")]
    periodic: Option<f64>,
    /// Edge correction in a rectangular window.
    #[arg(long, default_value = "translation", value_parser = ["translation", "none"], conflicts_with = "periodic")]
    correction: String,
    /// Subsets (default: all, each type, and each pair of types: cross-type L).
    #[arg(long, value_delimiter = ',')]
    subsets: Option<Vec<String>>,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    args.io.check(&[])?;
    let input = args.io.input.as_path();
    if !(args.r_max.is_finite() && args.r_max > 0.0) {
        bail!("--r-max {}: allowed a finite value > 0", args.r_max);
    }
    if !(1..=SpatialstatsSection::MAX_RADII).contains(&args.n_r) {
        bail!("--n-r {}: allowed 1 ..= {}", args.n_r, SpatialstatsSection::MAX_RADII);
    }
    let frames: FrameSelection = args.frame.parse().map_err(|e| anyhow::anyhow!("--frame {e}"))?;
    let (positions, cell_types) = args.positions.read(input)?;
    let subset_names = args.subsets.clone().unwrap_or_else(|| {
        let mut names = default_subset_names(&cell_types);
        // Cross-type L is the statistic of a pair, so pairs come by default even for two types.
        if cell_types.len() == 2 {
            names.push(format!("{}+{}", cell_types[0], cell_types[1]));
        }
        names
    });
    let subsets = resolve_subsets(&subset_names, &cell_types).map_err(|e| anyhow::anyhow!("--subsets{e}"))?;
    let radii = SpatialstatsSection { r_max: args.r_max, n_r: args.n_r }.radii();
    let window = match args.periodic {
        Some(half_width) => StatsWindow::Torus { half_width },
        None => StatsWindow::BoundingBox { translation: args.correction == "translation" },
    };
    let params = SpatialstatsParams { frames, subsets, radii, window };
    let (batch, shapes) = spatialstats(&positions, &params)?;
    write_standalone(StageKind::Spatialstats, &params, &[("positions", input)], &batch, &[(META_SHAPES, shapes)], &args.io.out)?;
    eprintln!("wrote {} ({} rows)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
