//! `images`: persistence images of diagrams.

use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;

use celltopo::features::images::{H0Variant, ImageParams, InfiniteDeaths};
use celltopo::stage::features::{ImagesParams, META_SHAPES, images};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::table::Table;

/// Persistence images (persim's semantics) of every (sim, frame, subset) diagram of a
/// `diagrams` table: H1 over birth ∈ [0, max_eps] × persistence ∈ [0, max_eps/2] (200 × 100 at
/// the defaults, flattened row-major [birth][persistence]), H0 over persistence ∈ [0, max_eps]
/// (200).
/// Input: Parquet (any codec Polars, pyarrow or pandas write) or CSV with `dim, birth, death`;
/// `sim, frame, step, subset` are carried through when present (absent: the file's stem, 0, 0,
/// "all"), so a diagram from ripser or GUDHI saved as three columns works.
/// Output: `sim, frame, step, subset, h0, h1` with the vectors as fixed-size lists.
/// Example:
///   images --input diagrams.parquet --out images.parquet
#[derive(Parser)]
#[command(name = "images", version, about, long_about, verbatim_doc_comment)]
struct Args {
    #[command(flatten)]
    io: celltopo::cli::StageIo,
    /// Homology dimensions to image.
    #[arg(long, value_delimiter = ',', default_value = "0,1")]
    dims: Vec<u8>,
    /// Upper end of the birth (H1) and persistence (H0) axes.
    #[arg(long, default_value_t = ImageParams::default().max_eps)]
    max_eps: f64,
    /// Pixel width.
    #[arg(long, default_value_t = ImageParams::default().pixel_size)]
    pixel_size: f64,
    /// The Gaussian's variance (persim's `sigma`; std = its square root).
    #[arg(long, default_value_t = ImageParams::default().kernel_variance)]
    kernel_variance: f64,
    /// Exponent of the persistence weight.
    #[arg(long, default_value_t = ImageParams::default().weight_power)]
    weight_power: f64,
    /// What to do with infinite deaths.
    #[arg(long, value_enum, default_value_t = InfiniteDeathsArg::from(ImageParams::default().infinite_deaths))]
    infinite_deaths: InfiniteDeathsArg,
    /// Divide each image by its maximum (the paper's fix for proliferating runs).
    #[arg(long)]
    normalise_max: bool,
    /// The H0 construction: the authors' (a 2-D image over birth ∈ [0, 1], averaged over
    /// birth: 1/20 of the other) or the Gaussian's mass per persistence pixel.
    #[arg(long, value_enum, default_value_t = H0VariantArg::from(ImageParams::default().h0_variant))]
    h0_variant: H0VariantArg,
}

#[derive(clap::ValueEnum, Clone, Copy)]
enum H0VariantArg {
    AuthorsBirthAveraged,
    PersistenceMass,
}

impl From<H0Variant> for H0VariantArg {
    fn from(variant: H0Variant) -> Self {
        match variant {
            H0Variant::AuthorsBirthAveraged => H0VariantArg::AuthorsBirthAveraged,
            H0Variant::PersistenceMass => H0VariantArg::PersistenceMass,
        }
    }
}

#[derive(clap::ValueEnum, Clone, Copy)]
enum InfiniteDeathsArg {
    /// Leave bars that never die out of the image.
    Drop,
    /// Replace their death by max_eps.
    Clip,
}

impl From<InfiniteDeaths> for InfiniteDeathsArg {
    fn from(handling: InfiniteDeaths) -> Self {
        match handling {
            InfiniteDeaths::Drop => InfiniteDeathsArg::Drop,
            InfiniteDeaths::Clip => InfiniteDeathsArg::Clip,
        }
    }
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    args.io.check(&[])?;
    let input = args.io.input.as_path();
    let infinite_deaths = match args.infinite_deaths {
        InfiniteDeathsArg::Drop => InfiniteDeaths::Drop,
        InfiniteDeathsArg::Clip => InfiniteDeaths::Clip,
    };
    let image = ImageParams {
        max_eps: args.max_eps,
        pixel_size: args.pixel_size,
        kernel_variance: args.kernel_variance,
        weight_power: args.weight_power,
        infinite_deaths,
        normalise_max: args.normalise_max,
        h0_variant: match args.h0_variant {
            H0VariantArg::AuthorsBirthAveraged => H0Variant::AuthorsBirthAveraged,
            H0VariantArg::PersistenceMass => H0Variant::PersistenceMass,
        },
    };
    let params = ImagesParams { dims: args.dims.clone(), subsets: None, image };
    let (batch, shapes) = images(&Table::read_any(input)?, &params)?;
    write_standalone(StageKind::Images, &params, &[("diagrams", input)], &batch, &[(META_SHAPES, shapes)], &args.io.out)?;
    eprintln!("wrote {} ({} rows)", args.io.out.display(), batch.num_rows());
    Ok(ExitCode::SUCCESS)
}
