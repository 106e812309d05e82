//! `tilemap`: a tiled section's windows coloured by cluster, on its own.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;

use celltopo::stage::tilemap::{section_tiles, tile_map};
use celltopo::table::Table;

/// The windows of a tissue section (`diagrams --tile`) coloured by the cluster each window's
/// features fell into, with the section's cells drawn over them in their type's colour: the
/// unsupervised classification mapped back to space.
///
/// --diagrams is the `diagrams --tile` output (its footer gives the window side, its `tile_x`,
/// `tile_y` the corners); --clusters is `cluster`'s output (`sim, cluster`) for those windows,
/// one row per window (so diagrams of one subset, or features joined per window).
/// Windows without a cluster are drawn as "none". --positions (optional) draws the cells, read
/// with the same --x, --y, --type, --cell-types as `diagrams`.
/// Example:
///   diagrams --input section.parquet --cell-types auto --subsets all --tile 100 --out d.parquet
///   images --input d.parquet --out i.parquet
///   embed --input i.parquet --method pca --dims 10 --out e.parquet
///   cluster --input e.parquet --k 4 --out c.parquet
///   tilemap --diagrams d.parquet --clusters c.parquet --positions section.parquet \
///     --cell-types auto --out map.png
#[derive(Parser)]
#[command(name = "tilemap", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// The windows' diagrams (`diagrams --tile`).
    #[arg(long)]
    diagrams: PathBuf,
    /// The windows' clusters (`sim, cluster`).
    #[arg(long)]
    clusters: PathBuf,
    /// The section's cells, drawn over the windows.
    #[arg(long)]
    positions: Option<PathBuf>,
    /// With --positions: how the table names its columns and types (as for `diagrams`).
    #[command(flatten)]
    columns: celltopo::cli::PositionsArgs,
    /// The section to draw when the diagrams hold several (their sims are `SECTION@column,row`).
    #[arg(long)]
    section: Option<String>,
    /// The figure's title (default: the number of windows and their side).
    #[arg(long)]
    title: Option<String>,
    /// Output PNG file (written atomically).
    #[arg(long)]
    out: PathBuf,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| tilemap(Args::parse()))
}

fn tilemap(args: Args) -> Result<ExitCode> {
    let mut inputs = vec![args.diagrams.as_path(), args.clusters.as_path()];
    inputs.extend(args.positions.as_deref());
    celltopo::output::check_file(&args.out, &inputs)?;
    let diagrams = Table::read(&args.diagrams)?;
    let clusters = Table::read_any(&args.clusters)?;
    let (tiles, size, unclustered) = section_tiles(&diagrams, &clusters, args.section.as_deref())?;
    let cells = match &args.positions {
        Some(path) => {
            let (positions, _) = args.columns.read(path)?;
            let (x, y, types) = (positions.f64_column("x")?, positions.f64_column("y")?, positions.u64_column("cell_type")?);
            // Indices below 256: `PositionsArgs::read` checked them against the type names.
            x.into_iter().zip(y).zip(types).map(|((x, y), t)| ([x, y], t as u8)).collect()
        }
        None => Vec::new(),
    };
    let title = args.title.clone().unwrap_or_else(|| format!("{} windows of side {size}, by cluster", tiles.len()));
    let png = tile_map(&tiles, size, &cells, &title)?;
    celltopo::store::write_atomically(&args.out, &png, false)?;
    eprintln!(
        "wrote {} ({} windows{})",
        args.out.display(),
        tiles.len(),
        if unclustered > 0 { format!(", {unclustered} without a cluster") } else { String::new() }
    );
    Ok(ExitCode::SUCCESS)
}
