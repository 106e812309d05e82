//! The `phases` stage: the objective annotator ([`crate::phases`]) on each simulation's final
//! frame. Output: one row per simulation, `sim`, `phase` (the paper's i–xv), `reason` (the
//! decisive measures, in words), then every measure as a Float64 column, so a user can see why
//! a simulation got its name, and re-threshold in Polars.

use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::labels::{self, Conflicts, Population};
use crate::phases::{PhaseParams, PhasesError, ReplicateConsistency, classify, measure, replicate_consistency};
use crate::stage::diagrams::{FrameSelection, frames};
use crate::table::{self, Table};

/// Bump when the phases of the same positions and parameters change. (3: the density-aware
/// contact filter and the rules for separate clusters that touch or overlap. 4: domains joined
/// by first-shell contacts only, `PhaseParams::domain_shell`.)
pub const VERSION: u32 = 4;

/// Parameters of a `phases` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhasesParams {
    /// Half-width L of the periodic box [-L, L)² the positions live in.
    pub half_width: f64,
    /// The annotator's thresholds (pipeline.yaml's `phases:` section).
    pub annotator: PhaseParams,
    /// The share of blue among blue and orange cells at the start, for a proliferating run
    /// (whose composition can move: phases xiv and xv); absent for a constant population.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starting_blue_share: Option<f64>,
}

/// Names the phase of the final frame of every simulation in `positions`. The phases are the
/// paper's two-type ones, so with more types it names the pattern of blue and orange (types 0
/// and 1) and leaves the other cells out: the paper scores its three-type runs "using the
/// blue-orange ground truth phase classification".
pub fn phases(positions: &Table, params: &PhasesParams) -> Result<RecordBatch, StageError> {
    params.annotator.validate()?;
    if let Some(value) = params.starting_blue_share.filter(|s| !(0.0..=1.0).contains(s)) {
        return Err(PhasesError::InvalidParameter { name: "starting_blue_share", value, allowed: "[0, 1]" }.into());
    }
    let (mut sims, mut names, mut reasons) = (Vec::new(), Vec::new(), Vec::new());
    let mut measures: Vec<serde_json::Map<String, serde_json::Value>> = Vec::new();
    for cloud in frames(positions, &FrameSelection::Final)? {
        let (points, types): (Vec<[f64; 2]>, Vec<u8>) = cloud.points.iter().filter(|p| p.1 < 2).map(|p| (p.0, p.1)).unzip();
        let measured = measure(&points, &types, params.half_width, &params.annotator)
            .map_err(|e| StageError::Input { path: positions.path.clone(), message: format!("{}: {e}", cloud.sim) })?;
        let named = classify(&measured, &params.annotator, params.starting_blue_share);
        sims.push(cloud.sim);
        names.push(named.phase.as_str().to_string());
        reasons.push(named.reason);
        let serde_json::Value::Object(map) = serde_json::to_value(&measured).expect("measures serialise") else { unreachable!("measures are a struct") };
        measures.push(map);
    }
    let mut fields = vec![Field::new("sim", DataType::Utf8, false), Field::new("phase", DataType::Utf8, false), Field::new("reason", DataType::Utf8, false)];
    let mut columns: Vec<ArrayRef> = vec![Arc::new(StringArray::from(sims)), Arc::new(StringArray::from(names)), Arc::new(StringArray::from(reasons))];
    if let Some(first) = measures.first() {
        for name in first.keys() {
            let values: Vec<f64> = measures.iter().map(|m| m.get(name).and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN)).collect();
            fields.push(Field::new(name, DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from(values)));
        }
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// The annotator's names against the paper's non-conflicting claims.
#[derive(Clone, Debug, PartialEq)]
pub struct Agreement {
    /// Simulations the annotator named.
    pub annotated: usize,
    /// (J_BO slice, simulations with a claim, of which the annotator agrees), by slice.
    pub per_slice: Vec<(String, usize, usize)>,
    /// Phase names in the paper's order, rows and columns of `confusion`.
    pub names: Vec<String>,
    /// `confusion[paper][annotator]` counts over the claimed simulations.
    pub confusion: Vec<Vec<u64>>,
    /// Per J_BO slice, how often two replicates of one sweep point get the same name; empty
    /// when no point has two annotated replicates.
    pub replicates: Vec<ReplicateConsistency>,
}

impl Agreement {
    /// (claimed, agreed) over every slice.
    pub fn total(&self) -> (usize, usize) {
        self.per_slice.iter().fold((0, 0), |(n, a), (_, sn, sa)| (n + sn, a + sa))
    }

    /// A Markdown table: one row per slice and the total.
    pub fn markdown(&self) -> String {
        let fraction = |agreed: usize, n: usize| if n == 0 { "–".to_string() } else { format!("{:.2}", agreed as f64 / n as f64) };
        let mut out = String::from("| J_BO | claimed | agreed | agreement |\n|---|---:|---:|---:|\n");
        for (slice, n, a) in &self.per_slice {
            out.push_str(&format!("| {slice} | {n} | {a} | {} |\n", fraction(*a, *n)));
        }
        let (n, a) = self.total();
        out.push_str(&format!("| all | {n} | {a} | {} |\n", fraction(a, n)));
        if !self.replicates.is_empty() {
            out.push_str(&format!("\n{REPLICATES_CAPTION}\n\n| J_BO | points | pairs | named alike (s) | √s |\n|---|---:|---:|---:|---:|\n"));
            for r in &self.replicates {
                out.push_str(&format!("| {} | {} | {} | {:.2} | {:.2} |\n", r.slice, r.points, r.pairs, r.alike_share(), r.bound()));
            }
        }
        out
    }
}

/// What the replicate table says, in results.md and the report.
pub const REPLICATES_CAPTION: &str = "Replicates of one sweep point named alike by the annotator, in pairs, per J_BO slice: s is the chance that two replicates agree, and √s the most that any fixed labelling of the points (the paper's claims included) can be expected to agree with the annotator on a new replicate.";

/// Pairs of replicates of each sweep point (the catalog's `label` without its `rep=N`), named
/// alike or not, per J_BO slice.
fn catalog_replicates(annotated: &std::collections::BTreeMap<String, String>, catalog: &Table) -> Result<Vec<ReplicateConsistency>, StageError> {
    let (sims, point_labels) = (catalog.string_column("sim")?, catalog.string_column("label")?);
    let j_bo = if catalog.has_column("j_bo") { catalog.f64_column("j_bo")? } else { vec![f64::NAN; sims.len()] };
    let named = sims.iter().zip(&point_labels).zip(&j_bo).filter_map(|((sim, label), j_bo)| {
        // Every label ends with `rep=N`, after a comma when the sweep has axes.
        let point = label.rsplit_once("rep=").map_or(label.as_str(), |(point, _)| point);
        annotated.get(sim).map(|name| (format!("{j_bo:.2}"), point, name))
    });
    Ok(replicate_consistency(named))
}

/// Compares the annotator's `phases` artifacts with the paper's phase map (the population of
/// the catalog's sweep; conflicting claims left out).
pub fn agreement(paths: &[&std::path::Path], catalog: &Table) -> Result<Agreement, StageError> {
    let mut annotated: std::collections::BTreeMap<String, String> = Default::default();
    for path in paths {
        let table = Table::read(path)?;
        annotated.extend(table.string_column("sim")?.into_iter().zip(table.string_column("phase")?));
    }
    let points = super::labels::sim_points(catalog)?;
    let population = if points.iter().any(|p| p.proliferation) { Population::Proliferating } else { Population::Constant };
    let claims = labels::paper_claims(std::path::Path::new("paper_phase_claims.csv"), labels::PAPER_CLAIMS.as_bytes(), population, Conflicts::Drop)?;
    let paper = labels::assign(&claims, &points).phase;
    let mut per_slice: std::collections::BTreeMap<String, (usize, usize)> = Default::default();
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    for (point, claim) in points.iter().zip(&paper) {
        let (Some(claim), Some(ours)) = (claim, annotated.get(&point.sim)) else { continue };
        let entry = per_slice.entry(format!("{:.2}", point.j_bo)).or_default();
        entry.0 += 1;
        entry.1 += usize::from(claim == ours);
        pairs.push((claim, ours));
    }
    let mut names: Vec<String> = pairs.iter().flat_map(|(a, b)| [a.to_string(), b.to_string()]).collect();
    names.sort_by_key(|n| crate::labels::phase_order(n));
    names.dedup();
    let mut confusion = vec![vec![0u64; names.len()]; names.len()];
    for (claim, ours) in &pairs {
        let row = names.iter().position(|n| n == claim).expect("listed");
        let col = names.iter().position(|n| n == ours).expect("listed");
        confusion[row][col] += 1;
    }
    let replicates = catalog_replicates(&annotated, catalog)?;
    Ok(Agreement { annotated: annotated.len(), per_slice: per_slice.into_iter().map(|(s, (n, a))| (s, n, a)).collect(), names, confusion, replicates })
}

/// Runs a phases task file from the driver.
pub fn run_task(task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let params: PhasesParams = task.params(super::StageKind::Phases)?;
    let batch = phases(&Table::read(&task.input("positions")?.path)?, &params)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::test_table;

    #[test]
    fn the_catalogs_points_group_replicates_with_or_without_swept_axes() {
        // A sweep with axes labels `j_bb=0,rep=1`; one without, `rep=1`.
        let rows = [("a0", "j_bb=0,rep=0", "v"), ("a1", "j_bb=0,rep=1", "v"), ("b0", "rep=0", "iv"), ("b1", "rep=1", "ix"), ("c0", "j_bb=0.25,rep=0", "v")];
        let catalog = test_table(vec![
            ("sim", Arc::new(StringArray::from(rows.iter().map(|r| r.0).collect::<Vec<_>>()))),
            ("label", Arc::new(StringArray::from(rows.iter().map(|r| r.1).collect::<Vec<_>>()))),
            ("j_bo", table::f64_array(vec![0.05; rows.len()])),
        ]);
        let annotated = rows.iter().map(|r| (r.0.to_string(), r.2.to_string())).collect();
        let consistency = catalog_replicates(&annotated, &catalog).unwrap();
        assert_eq!(consistency, [ReplicateConsistency { slice: "0.05".into(), points: 2, pairs: 2, alike: 1 }]);
    }
}
