//! The `steady` stage: every stored frame of a simulation summarised ([`crate::steady`]), and the
//! step from which the summaries stop drifting. Output: one row per simulation: `sim`, `steps`
//! (FixedSizeList<UInt64>, one item per stored frame), one FixedSizeList<Float64> column per
//! series (`cells`, `clusters`, `largest_cluster`, `mean_contacts`, `h0_total_persistence`,
//! `h1_total_persistence`), `steady_from_<series>`
//! (UInt64, null = still drifting at the end) for each, `steady_from` (the latest of them) and
//! `steady` (Boolean: every series steady by the last frame).

use std::collections::BTreeMap;
use std::sync::Arc;

use arrow_array::builder::{FixedSizeListBuilder, Float64Builder, UInt64Builder};
use arrow_array::{Array, ArrayRef, BooleanArray, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::stage::diagrams::{FrameSelection, frames};
use crate::steady::{FrameSummary, SERIES, SteadyParams, summarise, verdict};
use crate::table::{self, Table};

/// Bump when the output for the same positions and parameters changes. 3: H0/H1 totals without
/// the rounding-artefact bars `topology` now drops. 4: the cell count is a series too (a
/// proliferating run whose population still grows is not at steady state).
pub const VERSION: u32 = 4;

/// Parameters of a `steady` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteadyTaskParams {
    /// Half-width L of the periodic box [-L, L)².
    pub half_width: f64,
    /// Largest edge of the per-frame Rips filtrations (the diagrams' threshold).
    pub threshold: f64,
    /// The test (pipeline.yaml's `steady:` section).
    pub test: SteadyParams,
}

/// Summarises every frame of every simulation in `positions` and tests for drift.
pub fn steady(positions: &Table, params: &SteadyTaskParams) -> Result<RecordBatch, StageError> {
    params.test.validate()?;
    let mut by_sim: BTreeMap<String, Vec<(u64, FrameSummary)>> = BTreeMap::new();
    for cloud in frames(positions, &FrameSelection::All)? {
        let points: Vec<[f64; 2]> = cloud.points.iter().map(|p| p.0).collect();
        let summary = summarise(&points, params.half_width, params.threshold, &params.test)
            .map_err(|e| StageError::Input { path: positions.path.clone(), message: format!("{} step {}: {e}", cloud.sim, cloud.step) })?;
        by_sim.entry(cloud.sim).or_default().push((cloud.step, summary));
    }
    // Fixed-size lists (one item per frame) read as Polars arrays; every simulation of one
    // positions table has the same frames, so one width fits all rows.
    let widths: Vec<usize> = by_sim.values().map(Vec::len).collect();
    let width = widths.first().copied().unwrap_or(0);
    if widths.iter().any(|&w| w != width) {
        return Err(StageError::Input {
            path: positions.path.clone(),
            message: format!("simulations with different numbers of frames ({widths:?}); steady needs the same frames for every simulation of one table"),
        });
    }
    let width = i32::try_from(width)
        .map_err(|_| StageError::Input { path: positions.path.clone(), message: format!("{width} frames per simulation, more than a list holds") })?;
    let mut sims = Vec::new();
    let mut steps_column = FixedSizeListBuilder::new(UInt64Builder::new(), width);
    let mut series_columns: Vec<FixedSizeListBuilder<Float64Builder>> =
        SERIES.iter().map(|_| FixedSizeListBuilder::new(Float64Builder::new(), width)).collect();
    let mut series_from: Vec<Vec<Option<u64>>> = SERIES.iter().map(|_| Vec::new()).collect();
    let (mut steady_from, mut steady) = (Vec::new(), Vec::new());
    for (sim, frames) in by_sim {
        let steps: Vec<u64> = frames.iter().map(|f| f.0).collect();
        let summaries: Vec<FrameSummary> = frames.iter().map(|f| f.1).collect();
        let verdict =
            verdict(&steps, &summaries, &params.test).map_err(|e| StageError::Input { path: positions.path.clone(), message: format!("{sim}: {e}") })?;
        steps_column.values().append_slice(&steps);
        steps_column.append(true);
        for (k, column) in series_columns.iter_mut().enumerate() {
            for summary in &summaries {
                column.values().append_value(summary.values()[k]);
            }
            column.append(true);
            series_from[k].push(verdict.series[k]);
        }
        steady_from.push(verdict.steady_from);
        steady.push(verdict.steady_from.is_some());
        sims.push(sim);
    }
    let mut columns: Vec<(String, ArrayRef)> = vec![("sim".into(), Arc::new(StringArray::from(sims))), ("steps".into(), Arc::new(steps_column.finish()))];
    for (name, column) in SERIES.iter().zip(series_columns.iter_mut()) {
        columns.push((name.to_string(), Arc::new(column.finish())));
    }
    for (name, from) in SERIES.iter().zip(series_from) {
        columns.push((format!("steady_from_{name}"), Arc::new(UInt64Array::from(from))));
    }
    columns.push(("steady_from".into(), Arc::new(UInt64Array::from(steady_from))));
    columns.push(("steady".into(), Arc::new(BooleanArray::from(steady))));
    let fields: Vec<Field> = columns.iter().map(|(name, array)| Field::new(name, array.data_type().clone(), name.starts_with("steady_from"))).collect();
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns.into_iter().map(|(_, a)| a).collect())?)
}

/// Runs a steady task file from the driver.
pub fn run_task(task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let params: SteadyTaskParams = task.params(super::StageKind::Steady)?;
    let batch = steady(&Table::read(&task.input("positions")?.path)?, &params)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

/// The steady-state verdicts of a sweep, per J_BO slice.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadySummary {
    /// Half-width of the sweep's box(es), for the heading ("L = 10").
    pub half_widths: Vec<f64>,
    /// Per slice (J_BO to two decimals, "all" without one), in increasing J_BO.
    pub slices: Vec<SliceSteadiness>,
    /// The last stored step (the run length).
    pub last_step: u64,
    /// The stored steps of the medians in [`SliceSteadiness::median_largest_cluster`].
    pub steps: Vec<u64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SliceSteadiness {
    pub j_bo: String,
    pub simulations: usize,
    /// At steady state by the last frame (every series).
    pub steady: usize,
    /// Of those, the median step from which every series is steady.
    pub median_steady_from: Option<u64>,
    /// Simulations still drifting at the end, per series ([`SERIES`] order).
    pub drifting: [usize; SERIES.len()],
    /// The median over the slice's simulations of the largest cluster (cells), per stored step:
    /// how the slice coarsens.
    pub median_largest_cluster: Vec<f64>,
}

fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let m = values.len() / 2;
    Some(if values.len() % 2 == 1 { values[m] } else { (values[m - 1] + values[m]) / 2.0 })
}

/// Reads the sweep's `steady` artifacts and summarises them per J_BO slice of `catalog`.
pub fn summary(paths: &[&std::path::Path], catalog: &Table) -> Result<SteadySummary, StageError> {
    let sims = catalog.string_column("sim")?;
    let j_bo = if catalog.has_column("j_bo") { catalog.f64_column("j_bo")? } else { vec![f64::NAN; sims.len()] };
    let mut half_widths = catalog.f64_column("half_width")?;
    half_widths.sort_by(f64::total_cmp);
    half_widths.dedup();
    let slice_of: BTreeMap<&str, String> =
        sims.iter().enumerate().map(|(i, s)| (s.as_str(), if j_bo[i].is_finite() { format!("{:.2}", j_bo[i]) } else { "all".into() })).collect();
    struct Acc {
        simulations: usize,
        steady_from: Vec<f64>,
        drifting: [usize; SERIES.len()],
        largest: Vec<Vec<f64>>,
    }
    let mut per_slice: BTreeMap<String, Acc> = BTreeMap::new();
    let mut steps: Vec<u64> = Vec::new();
    for path in paths {
        let table = Table::read(path)?;
        let rows = table.string_column("sim")?;
        let from = table
            .column("steady_from")?
            .as_any()
            .downcast_ref::<UInt64Array>()
            .cloned()
            .ok_or_else(|| StageError::Input { path: path.to_path_buf(), message: "steady_from is not UInt64".into() })?;
        let step_lists = table.fixed_list_f64_column("steps")?;
        let largest = table.fixed_list_f64_column("largest_cluster")?;
        let per_series: Vec<UInt64Array> = SERIES
            .iter()
            .map(|name| table.column(&format!("steady_from_{name}")).map(|c| c.as_any().downcast_ref::<UInt64Array>().cloned()))
            .collect::<Result<Option<Vec<_>>, _>>()?
            .ok_or_else(|| StageError::Input { path: path.to_path_buf(), message: "a steady_from_<series> column is not UInt64".into() })?;
        for (r, sim) in rows.iter().enumerate() {
            let Some(slice) = slice_of.get(sim.as_str()) else { continue };
            if step_lists[r].len() > steps.len() {
                steps = step_lists[r].iter().map(|&s| s as u64).collect();
            }
            let acc = per_slice.entry(slice.clone()).or_insert_with(|| Acc {
                simulations: 0,
                steady_from: Vec::new(),
                drifting: [0; SERIES.len()],
                largest: Vec::new(),
            });
            acc.simulations += 1;
            if from.is_valid(r) {
                acc.steady_from.push(from.value(r) as f64);
            }
            for (k, column) in per_series.iter().enumerate() {
                acc.drifting[k] += usize::from(column.is_null(r));
            }
            acc.largest.push(largest[r].clone());
        }
    }
    let slices = per_slice
        .into_iter()
        .map(|(j_bo, acc)| {
            let median_largest_cluster =
                (0..steps.len()).map(|t| median(acc.largest.iter().filter_map(|series| series.get(t).copied()).collect()).unwrap_or(f64::NAN)).collect();
            SliceSteadiness {
                j_bo,
                simulations: acc.simulations,
                steady: acc.steady_from.len(),
                median_steady_from: median(acc.steady_from).map(|m| m as u64),
                drifting: acc.drifting,
                median_largest_cluster,
            }
        })
        .collect();
    Ok(SteadySummary { half_widths, slices, last_step: steps.last().copied().unwrap_or(0), steps })
}

impl SteadySummary {
    /// A Markdown table: one row per slice and the total.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "| J_BO | simulations | steady by step {} | median steady from | still drifting: {} |\n|---|---:|---:|---:|---|\n",
            self.last_step,
            SERIES.join(" / ")
        );
        let (mut n, mut steady) = (0, 0);
        for s in &self.slices {
            n += s.simulations;
            steady += s.steady;
            let from = s.median_steady_from.map_or("–".to_string(), |m| m.to_string());
            let drifting: Vec<String> = s.drifting.iter().map(usize::to_string).collect();
            out.push_str(&format!(
                "| {} | {} | {} ({:.2}) | {from} | {} |\n",
                s.j_bo,
                s.simulations,
                s.steady,
                s.steady as f64 / s.simulations.max(1) as f64,
                drifting.join(" / ")
            ));
        }
        out.push_str(&format!("| all | {n} | {steady} ({:.2}) | | |\n", steady as f64 / n.max(1) as f64));
        out
    }
}
