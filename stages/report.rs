//! `report`: the figures and HTML page, from a store's finished run or from files.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use celltopo::config::{DiagramsSection, Pipeline};
use celltopo::pipeline::Graph;
use celltopo::stage::report::{ExistingFolder, ReportInputs, ReportParams, materialise, report};
use celltopo::stage::{StageKind, write_standalone};
use celltopo::store::{Lookup, Store};

/// Writes the report (PNG figures and a static `index.html` with relative links) into a folder.
///
/// From a store: --store and --pipeline name a run that `celltopo run` finished; its report
/// artifact is written out (the same folder `run` leaves in the store).
///
/// From files (Parquet, as the stages write them; none needs a store): --catalog is required
/// (`sim, replicate, half_width`, plus `j_bb, j_oo, j_bo` for the phase-map figures, as
/// `celltopo run` writes it); every other input is optional and adds its section:
/// --positions (`sim, frame, step, cell, cell_type, x, y`: contact sheets, and time lapses of
/// the --representatives), --diagrams / --images / --curves / --orderparams (the
/// representatives' topology and features), --labels (`sim, phase`), --results (as `results`
/// writes it), --phases and --steady (the annotator and the steady-state test), --scatter
/// (2-d embeddings, `sim, embedding`, each named by a --scatter-set). Flags that take files may
/// be repeated.
/// Examples:
///   report --store data --pipeline pipeline.yaml --out report/
///   report --catalog catalog.parquet --positions positions.parquet --representatives s0 --out report/
#[derive(Parser)]
#[command(name = "report", version, about, long_about, verbatim_doc_comment)]
struct Args {
    /// The store of a finished run (with --pipeline).
    #[arg(long, requires = "pipeline", conflicts_with_all = ["catalog", "name"])]
    store: Option<PathBuf>,
    /// The pipeline file of that run.
    #[arg(long, requires = "store")]
    pipeline: Option<PathBuf>,
    /// The sweep's table of contents (from files).
    #[arg(long, required_unless_present = "store")]
    catalog: Option<PathBuf>,
    /// Positions tables (contact sheets; time lapses of the representatives).
    #[arg(long)]
    positions: Vec<PathBuf>,
    /// Diagrams of the representatives.
    #[arg(long)]
    diagrams: Vec<PathBuf>,
    /// Persistence images of the representatives.
    #[arg(long)]
    images: Vec<PathBuf>,
    /// Curves of the representatives.
    #[arg(long)]
    curves: Vec<PathBuf>,
    /// Order parameters of the representatives.
    #[arg(long)]
    orderparams: Vec<PathBuf>,
    /// Ground truth (`sim, phase`).
    #[arg(long)]
    labels: Option<PathBuf>,
    /// The results table (as `results` writes it).
    #[arg(long)]
    results: Option<PathBuf>,
    /// The annotator's phases.
    #[arg(long)]
    phases: Vec<PathBuf>,
    /// The steady-state tables.
    #[arg(long)]
    steady: Vec<PathBuf>,
    /// 2-d embeddings (`sim, embedding`), one per reduction.
    #[arg(long)]
    scatter: Vec<PathBuf>,
    /// The feature set of each --scatter, in order (default "embedding" for all); consecutive
    /// embeddings of one set share a heading.
    #[arg(long)]
    scatter_set: Vec<String>,
    /// Simulations shown in detail (time lapse, diagrams, features).
    #[arg(long, value_delimiter = ',')]
    representatives: Vec<String>,
    /// The filtration's largest value: the axes of the diagram plots.
    #[arg(long, default_value_t = DiagramsSection::default().threshold)]
    max_eps: f64,
    /// The page's title.
    #[arg(long, default_value = "report")]
    name: String,
    /// Also keep the report as one Parquet table (`path, bytes`, written atomically).
    #[arg(long)]
    table: Option<PathBuf>,
    /// The folder to write (replaced whole; left untouched if it already holds exactly this report).
    #[arg(long)]
    out: PathBuf,
}

fn main() -> ExitCode {
    celltopo::cli::run(|| run(Args::parse()))
}

fn run(args: Args) -> Result<ExitCode> {
    // Before any work: the folder must be new, empty or an earlier report.
    celltopo::output::folder_target(&args.out, celltopo::report::html::GENERATOR)?;
    let index = match (&args.store, &args.pipeline) {
        (Some(store), Some(pipeline)) => from_store(store, pipeline, &args.out)?,
        _ => from_files(&args)?,
    };
    println!("{}", index.display());
    Ok(ExitCode::SUCCESS)
}

fn from_store(store: &Path, pipeline_file: &Path, out: &Path) -> Result<PathBuf> {
    let pipeline = Pipeline::load(pipeline_file)?;
    let graph = Graph::build(&pipeline)?;
    let store = Store::open(store)?;
    let key = graph.tasks[graph.report].key;
    if store.lookup(&key)? != Lookup::Valid {
        bail!(
            "{}: the report of {} is not in the store; run `celltopo run {}` first",
            store.root().display(),
            pipeline_file.display(),
            pipeline_file.display()
        );
    }
    Ok(materialise(&store.artifact_path(&key), out, ExistingFolder::OnlyReports)?)
}

fn from_files(args: &Args) -> Result<PathBuf> {
    let catalog = args.catalog.as_ref().context("--catalog (or --store with --pipeline) is required")?;
    let mut by_role: BTreeMap<&str, Vec<&Path>> = BTreeMap::new();
    by_role.insert("catalog", vec![catalog.as_path()]);
    for (role, paths) in [
        ("positions", &args.positions),
        ("diagrams", &args.diagrams),
        ("images", &args.images),
        ("curves", &args.curves),
        ("orderparams", &args.orderparams),
        ("phases", &args.phases),
        ("steady", &args.steady),
        ("scatter", &args.scatter),
    ] {
        if !paths.is_empty() {
            by_role.insert(role, paths.iter().map(PathBuf::as_path).collect());
        }
    }
    for (role, path) in [("labels", &args.labels), ("results", &args.results)] {
        if let Some(path) = path {
            by_role.insert(role, vec![path.as_path()]);
        }
    }
    if !args.max_eps.is_finite() || args.max_eps <= 0.0 {
        bail!("--max-eps {}: allowed a finite value > 0", args.max_eps);
    }
    let scatter = match args.scatter_set.len() {
        0 => vec!["embedding".to_string(); args.scatter.len()],
        n if n == args.scatter.len() => args.scatter_set.clone(),
        n => bail!("--scatter-set given {n} times: allowed once per --scatter ({}) or not at all", args.scatter.len()),
    };
    let params = ReportParams { pipeline: args.name.clone(), representatives: args.representatives.clone(), max_eps: args.max_eps, scatter };
    let batch = report(&ReportInputs { by_role: by_role.clone() }, &params)?;
    // The folder is written from the table, so the table goes to a file first: --table, or a
    // temporary file beside the folder that is removed afterwards.
    let parent = args.out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).with_context(|| format!("{}: cannot create the folder", parent.display()))?;
    let scratch;
    let table = match &args.table {
        Some(path) => path.clone(),
        None => {
            scratch = tempfile::Builder::new().prefix(".tmp-report-table-").tempdir_in(parent)?;
            scratch.path().join("report.parquet")
        }
    };
    let inputs: Vec<(&str, &Path)> = by_role.iter().flat_map(|(role, paths)| paths.iter().map(move |p| (*role, *p))).collect();
    celltopo::output::check_file(&table, &inputs.iter().map(|(_, path)| *path).collect::<Vec<_>>())?;
    write_standalone(StageKind::Report, &params, &inputs, &batch, &[], &table)?;
    Ok(materialise(&table, &args.out, ExistingFolder::OnlyReports)?)
}
