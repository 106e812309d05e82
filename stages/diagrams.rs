//! `diagrams`: Vietoris–Rips persistence diagrams of cell positions, per cell-type subset.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::stage::diagrams::{DiagramsParams, FrameSelection, TileParams, default_subset_names, resolve_subsets, run};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;
use celltopo::topology::RipsMethod;

/// Persistence diagrams (H0, H1) of the Vietoris–Rips filtration of cell positions: for all
/// cells, each type alone, and (K > 2) each pair of types.
///
/// The input (Parquet, a folder of Parquet parts such as SpatialData's points element, or CSV
/// such as positions segmented from microscopy) needs columns `x`, `y` and `cell_type` (an index
/// 0, 1, … or a name, text or categorical, from --cell-types); optional `sim` and `frame` give
/// one diagram set per (sim, frame); AnnData: `scripts/h5ad_to_parquet.py` first. Output: `sim,
/// frame, step, subset, dim, birth, death` (death = inf for classes alive at the threshold).
/// Examples:
///   diagrams --input positions.parquet --out diagrams.parquet --frame final
///   diagrams --input cells.csv --x x_centroid --y y_centroid --type celltype --cell-types auto \
///     --max-dim 0 --out section.parquet            # a spatial-omics table, H0 of every type
///   diagrams --input section.zarr/points/cells/points.parquet --type celltype --cell-types auto \
///     --out section.parquet                        # SpatialData's points, read directly
#[derive(Parser)]
#[command(name = "diagrams", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Which frames: `all`, `final` (the last of each sim), or a step number.
    #[arg(long, default_value = "all")]
    frame: String,
    /// Largest edge length of the filtration (the analysis' max_eps).
    #[arg(long, default_value_t = celltopo::topology::RipsOptions::default().threshold)]
    threshold: f64,
    /// Highest homology dimension (0 or 1).
    #[arg(long, default_value_t = celltopo::topology::RipsOptions::default().max_dim)]
    max_dim: usize,
    /// Use minimum-image distances in the periodic box [-L, L)^2 of this half-width L.
    #[arg(long, value_name = "L")]
    torus_half_width: Option<f64>,
    /// Cell type names in index order; `auto`: the distinct names of a text type column,
    /// sorted (any spatial-omics annotation: "T cell", "tumour", …).
    #[arg(long, value_delimiter = ',', default_value = "blue,orange")]
    cell_types: Vec<String>,
    /// The input's x column (a spatial-omics table's `x_centroid`, `X`, …).
    #[arg(long = "x", default_value = "x", value_name = "COLUMN")]
    x_column: String,
    /// The input's y column.
    #[arg(long = "y", default_value = "y", value_name = "COLUMN")]
    y_column: String,
    /// The input's cell-type column (indices 0, 1, … or names).
    #[arg(long = "type", default_value = "cell_type", value_name = "COLUMN")]
    type_column: String,
    /// Subsets to analyse (default: all, each type, and pairs when there are more than 2 types).
    #[arg(long, value_delimiter = ',')]
    subsets: Option<Vec<String>>,
    /// The algorithm: `dense` (every edge within the threshold), `planar` (H0 from the
    /// Delaunay triangulation: 10^6 points in seconds; Euclidean, --max-dim 0 only), or `auto`
    /// (planar where it applies from 200 points). All give the same diagram.
    #[arg(long, default_value = "auto", value_parser = ["auto", "dense", "planar"])]
    method: String,
    /// Cut each section into square windows of this side (in the coordinates' unit), starting at
    /// its lowest x and y: one diagram set per window, named `SIM@column,row`, with the window's
    /// lower-left corner in `tile_x`, `tile_y`. The features, embedding and clustering of the
    /// windows then map back to space (`tilemap`).
    #[arg(long, value_name = "SIZE")]
    tile: Option<f64>,
    /// With --tile: windows with fewer cells get no diagrams (their topology is noise).
    #[arg(long, default_value_t = 10, value_name = "N", requires = "tile")]
    tile_min_cells: usize,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| diagrams(Args::parse()))
}

fn diagrams(args: Args) -> Result<ExitCode> {
    args.io.check(&[])?;
    let input = args.io.input.as_path();
    let mut positions = Table::read_any(input)?;
    for (column, standard) in [(&args.x_column, "x"), (&args.y_column, "y"), (&args.type_column, "cell_type")] {
        positions.rename_column(column, standard).with_context(|| format!("--{} {column}", if standard == "cell_type" { "type" } else { standard }))?;
    }
    let auto_types = args.cell_types == ["auto"];
    let cell_types = &if auto_types {
        let mut names = positions.string_column("cell_type").context("--cell-types auto needs a text cell-type column")?;
        names.sort();
        names.dedup();
        // '+' joins types in subset names (blue+orange), so a type cannot contain it.
        if let Some(name) = names.iter().find(|n| n.contains('+')) {
            bail!("{}: cell type {name:?} contains '+', which joins types in subset names; rename it (e.g. \"CD4 pos\")", input.display());
        }
        names
    } else {
        args.cell_types.clone()
    };
    if positions.is_text_column("cell_type")? {
        // Names: map them to indices with --cell-types, refusing any other name.
        let names = positions.string_column("cell_type")?;
        let indices = names
            .iter()
            .enumerate()
            .map(|(row, name)| {
                cell_types.iter().position(|t| t == name).map(|i| i as u8).with_context(|| {
                    format!(
                        "{}: column `cell_type`, row {row}: unknown cell type {name:?} (known: {}; set --cell-types)",
                        input.display(),
                        cell_types.join(", ")
                    )
                })
            })
            .collect::<Result<Vec<u8>>>()?;
        positions.replace_column("cell_type", Arc::new(arrow_array::UInt8Array::from(indices)))?;
    } else {
        let largest = positions.u64_column("cell_type")?.into_iter().max().unwrap_or(0);
        if largest > u8::MAX as u64 {
            bail!("{}: column `cell_type` holds {largest}; cell type indices go up to 255", input.display());
        }
        // A type index without a name is refused, not given an invented one: a 1-based file or
        // a stray value would otherwise become an extra cell type silently.
        if largest as usize >= cell_types.len() {
            bail!(
                "{}: column `cell_type` holds {largest}, but --cell-types names {} types ({}); allowed 0 ..= {}, or name every type with --cell-types",
                input.display(),
                cell_types.len(),
                cell_types.join(","),
                cell_types.len().saturating_sub(1)
            );
        }
    }
    let frames: FrameSelection = args.frame.parse().map_err(|e| anyhow::anyhow!("--frame {e}"))?;
    if !args.threshold.is_finite() || args.threshold <= 0.0 {
        bail!("--threshold {}: allowed a finite value > 0", args.threshold);
    }
    let subset_names = args.subsets.clone().unwrap_or_else(|| default_subset_names(cell_types));
    let subsets = resolve_subsets(&subset_names, cell_types).map_err(|e| anyhow::anyhow!("--subsets{e}"))?;
    let method = match args.method.as_str() {
        "dense" => RipsMethod::Dense,
        "planar" => RipsMethod::Planar,
        _ => RipsMethod::Auto,
    };
    if let Some(size) = args.tile {
        if !(size.is_finite() && size > 0.0) {
            bail!("--tile {size}: allowed a finite window side > 0");
        }
        if args.torus_half_width.is_some() {
            bail!("--tile with --torus-half-width: windows of a periodic box are not periodic; cut the section without the torus");
        }
    }
    let tiles = args.tile.map(|size| TileParams { size, min_cells: args.tile_min_cells });
    let params = DiagramsParams { frames, max_dim: args.max_dim, threshold: args.threshold, torus_half_width: args.torus_half_width, subsets, method, tiles };
    let batch = run(&positions, &params)?;
    write_standalone(StageKind::Diagrams, &params, &[("positions", input)], &batch, &[], &args.io.out)?;
    eprintln!("wrote {} ({} pairs)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
