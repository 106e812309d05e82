//! `simulate`: one run of the agent-based model, written as a Parquet table of positions.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::model::{ModelParams, Proliferation};
use celltopo::stage::simulate::{SimulateParams, run};
use celltopo::stage::{StageKind, standalone_preimage};
use celltopo::table::write_parquet_atomically;

/// Simulate two (or K) cell types in a periodic box: self-propulsion with periodic
/// repolarisation, Morse-type adhesion set by a symmetric K×K matrix, optional contact-inhibited
/// proliferation. Writes every snapshot's positions (`sim, frame, step, cell, cell_type, x, y`).
///
/// Parameters left out take the paper's values. Flags are named like the keys of the
/// `simulate:` section of pipeline.yaml; `--params FILE` reads such a section (YAML or JSON),
/// and flags override it. Example:
///   simulate --n-cells 200 --half-width 20 --j-bb 0.25 --j-oo 0.01 --j-bo 0 --steps 5000000 --seed 1 --out sim.parquet
#[derive(Parser)]
#[command(name = "simulate", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// Output Parquet file (written atomically).
    #[arg(long)]
    out: PathBuf,
    /// A `simulate:` section as a YAML or JSON file; flags override its values.
    #[arg(long)]
    params: Option<PathBuf>,
    /// Random seed of this simulation.
    #[arg(long)]
    seed: u64,
    #[arg(long, visible_alias = "n")]
    n_cells: Option<usize>,
    /// Half-width L of the box [-L, L)^2 (paper: 20; the authors' code: 10).
    #[arg(long)]
    half_width: Option<f64>,
    /// Population fractions per type, comma-separated (default 0.6,0.4).
    #[arg(long, value_delimiter = ',')]
    fractions: Option<Vec<f64>>,
    /// Blue–blue adhesion (two types).
    #[arg(long)]
    j_bb: Option<f64>,
    /// Orange–orange adhesion (two types).
    #[arg(long)]
    j_oo: Option<f64>,
    /// Blue–orange adhesion (two types).
    #[arg(long)]
    j_bo: Option<f64>,
    /// Full K×K adhesion matrix, rows separated by ';', entries by ',' (e.g. "0.1,0;0,0.1").
    #[arg(long, conflicts_with_all = ["j_bb", "j_oo", "j_bo"])]
    adhesion: Option<String>,
    #[arg(long)]
    dt: Option<f64>,
    #[arg(long)]
    eta: Option<f64>,
    #[arg(long)]
    r_max: Option<f64>,
    #[arg(long)]
    attraction_length: Option<f64>,
    #[arg(long)]
    repulsion_length: Option<f64>,
    #[arg(long)]
    repulsion_ratio: Option<f64>,
    #[arg(long)]
    propulsion: Option<f64>,
    #[arg(long)]
    repolarisation_interval: Option<u64>,
    #[arg(long)]
    initial_timer_max: Option<u64>,
    #[arg(long)]
    min_separation: Option<f64>,
    #[arg(long)]
    edge_margin: Option<f64>,
    #[arg(long)]
    steps: Option<u64>,
    /// Steps between snapshots (0 = final frame only).
    #[arg(long)]
    snapshot_every: Option<u64>,
    /// Switch on contact-inhibited proliferation (with the paper's cycle unless given).
    #[arg(long)]
    proliferation: bool,
    /// Cell cycle length in steps (implies --proliferation).
    #[arg(long)]
    cycle_steps: Option<u64>,
    /// Also draw the final frame as a PNG (cells as discs in the periodic box).
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| simulate(Args::parse()))
}

fn simulate(args: Args) -> Result<ExitCode> {
    celltopo::output::check_file(&args.out, &args.params.as_deref().into_iter().collect::<Vec<_>>())?;
    if let Some(png) = &args.png {
        celltopo::output::check_file(png, &[args.out.as_path()])?;
    }
    let mut model = match &args.params {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
            serde_saphyr::from_str::<ModelParams>(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?
        }
        None => ModelParams::default(),
    };
    macro_rules! set {
        ($($field:ident),*) => { $( if let Some(value) = args.$field.clone() { model.$field = value; } )* };
    }
    set!(n_cells, half_width, fractions, dt, eta, r_max, attraction_length, repulsion_length, repulsion_ratio, propulsion);
    set!(repolarisation_interval, initial_timer_max, min_separation, edge_margin, steps, snapshot_every);
    if let Some(text) = &args.adhesion {
        model.adhesion = text
            .split(';')
            .map(|row| row.split(',').map(|v| v.trim().parse::<f64>()).collect::<Result<Vec<_>, _>>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("--adhesion {text:?}: expected rows like \"0.1,0;0,0.1\""))?;
    }
    if args.j_bb.is_some() || args.j_oo.is_some() || args.j_bo.is_some() {
        if model.adhesion.len() != 2 || model.adhesion.iter().any(|row| row.len() != 2) {
            bail!("--j-bb/--j-oo/--j-bo need two cell types; use --adhesion for {} types", model.adhesion.len());
        }
        let j_bo = args.j_bo.unwrap_or(model.adhesion[0][1]);
        model.adhesion = vec![vec![args.j_bb.unwrap_or(model.adhesion[0][0]), j_bo], vec![j_bo, args.j_oo.unwrap_or(model.adhesion[1][1])]];
    }
    if args.proliferation || args.cycle_steps.is_some() {
        let mut proliferation = model.proliferation.take().unwrap_or_else(Proliferation::default);
        if let Some(cycle) = args.cycle_steps {
            proliferation.cycle_steps = cycle;
        }
        model.proliferation = Some(proliferation);
    }
    model.validate()?;
    let params = SimulateParams { seed: args.seed, model };
    let bar = indicatif::ProgressBar::new(params.model.steps);
    bar.set_style(indicatif::ProgressStyle::with_template("{wide_bar} {pos}/{len} steps, ETA {eta}").expect("valid template"));
    let batch = run(&params, &mut |done| bar.set_position(done))?;
    bar.finish_and_clear();
    // No inputs: the standalone key equals the driver's, and so do the bytes.
    let preimage = standalone_preimage(StageKind::Simulate, serde_json::to_value(&params)?, vec![]);
    let key = preimage.key()?;
    write_parquet_atomically(&args.out, &batch, &celltopo::stage::footer(&preimage, Some(key)))?;
    eprintln!("wrote {} ({} rows, sim {})", args.out.display(), batch.num_rows(), params.sim_id());
    if let Some(png) = &args.png {
        let table = celltopo::table::Table { path: args.out.clone(), batch, metadata: Default::default() };
        let frames = celltopo::stage::diagrams::frames(&table, &celltopo::stage::diagrams::FrameSelection::Final)?;
        let last = frames.last().context("the simulation recorded no frame")?;
        let (x, y, t): (Vec<f64>, Vec<f64>, Vec<u8>) =
            (last.points.iter().map(|p| p.0[0]).collect(), last.points.iter().map(|p| p.0[1]).collect(), last.points.iter().map(|p| p.1).collect());
        let title = format!("sim {} at step {}", params.sim_id(), last.step);
        let snapshot = celltopo::report::Snapshot { x: &x, y: &y, cell_type: &t, half_width: params.model.half_width, title };
        let bytes = celltopo::report::snapshot_png(&snapshot, 600)?;
        celltopo::store::write_atomically(png, &bytes, false)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(ExitCode::SUCCESS)
}
