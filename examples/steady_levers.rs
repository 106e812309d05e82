//! The `steady` stage's cost levers, measured on a store's simulations (BENCHMARKS.md, "Where
//! the analysis time goes"): what a lower Rips threshold and fewer frames save, and which
//! verdicts they change.
//!
//! Usage: cargo run --release --example steady_levers -- STORE [--max N] [--thresholds 20,10,6,4]
//!   STORE         a celltopo store; every finished `simulate` artifact in it is read (at most N)
//!
//! For every simulation and threshold it summarises every stored frame as the stage does
//! ([`celltopo::steady::summarise`], the torus metric of the simulation's box) and prints one CSV
//! row: the CPU milliseconds of the summaries, the verdict (`steady_from`, per series and overall)
//! from all frames and from every second frame (the same window fraction, so half the frames
//! per window). The first threshold is the reference the others are compared against.

use std::error::Error;
use std::path::{Path, PathBuf};

use celltopo::stage::diagrams::{FrameSelection, frames};
use celltopo::steady::{FrameSummary, SteadyParams, summarise, verdict};
use celltopo::table::Table;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value_after = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let store = PathBuf::from(args.first().ok_or("usage: steady_levers STORE [--max N] [--thresholds 20,10,6,4]")?);
    let max: usize = value_after("--max").map(|v| v.parse()).transpose()?.unwrap_or(usize::MAX);
    let thresholds: Vec<f64> = value_after("--thresholds").unwrap_or_else(|| "20,10,6,4".into()).split(',').map(str::parse).collect::<Result<_, _>>()?;
    let params = SteadyParams::default();
    println!("key,j_bb,j_oo,j_bo,half_width,threshold,cpu_ms,steady_from,steady_from_half,series,series_half");
    for path in simulate_artifacts(&store)?.into_iter().take(max) {
        let positions = Table::read(&path)?;
        let meta: serde_json::Value = serde_json::from_str(positions.metadata.get("celltopo.params").ok_or("no celltopo.params")?)?;
        let model = &meta["model"];
        let half_width = model["half_width"].as_f64().ok_or("no half_width")?;
        let adhesion = &model["adhesion"];
        let (j_bb, j_bo, j_oo) =
            (adhesion[0][0].as_f64().unwrap_or(f64::NAN), adhesion[0][1].as_f64().unwrap_or(f64::NAN), adhesion[1][1].as_f64().unwrap_or(f64::NAN));
        let clouds = frames(&positions, &FrameSelection::All)?;
        let steps: Vec<u64> = clouds.iter().map(|c| c.step).collect();
        for &threshold in &thresholds {
            let start = cpu_ms();
            let summaries: Vec<FrameSummary> = clouds
                .iter()
                .map(|c| summarise(&c.points.iter().map(|p| p.0).collect::<Vec<_>>(), half_width, threshold, &params))
                .collect::<Result<_, _>>()?;
            let elapsed = cpu_ms() - start;
            let full = verdict(&steps, &summaries, &params)?;
            let half_steps: Vec<u64> = steps.iter().step_by(2).copied().collect();
            let half_summaries: Vec<FrameSummary> = summaries.iter().step_by(2).copied().collect();
            let half = verdict(&half_steps, &half_summaries, &params)?;
            let show = |v: Option<u64>| v.map_or("none".to_string(), |s| s.to_string());
            let series = |v: &celltopo::steady::Verdict| v.series.iter().map(|s| show(*s)).collect::<Vec<_>>().join(" ");
            let key = path.file_stem().and_then(|s| s.to_str()).unwrap_or("?");
            println!(
                "{},{j_bb},{j_oo},{j_bo},{half_width},{threshold},{elapsed:.1},{},{},{},{}",
                &key[..12.min(key.len())],
                show(full.steady_from),
                show(half.steady_from),
                series(&full),
                series(&half)
            );
        }
    }
    Ok(())
}

/// Every `simulate` artifact of the store whose record exists (a finished task).
fn simulate_artifacts(store: &Path) -> Result<Vec<PathBuf>, Box<dyn Error>> {
    let mut found = Vec::new();
    for shard in std::fs::read_dir(store.join("objects"))? {
        for entry in std::fs::read_dir(shard?.path())? {
            let path = entry?.path();
            if path.extension().is_some_and(|e| e == "parquet") && path.with_extension("json").exists() {
                let file = std::fs::File::open(&path)?;
                let reader = parquet::file::reader::SerializedFileReader::new(file)?;
                let stage = parquet::file::reader::FileReader::metadata(&reader)
                    .file_metadata()
                    .key_value_metadata()
                    .and_then(|kv| kv.iter().find(|k| k.key == "celltopo.stage").and_then(|k| k.value.clone()));
                if stage.as_deref() == Some("simulate") {
                    found.push(path);
                }
            }
        }
    }
    found.sort();
    Ok(found)
}

fn cpu_ms() -> f64 {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec we pass.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut now) };
    now.tv_sec as f64 * 1e3 + now.tv_nsec as f64 * 1e-6
}
