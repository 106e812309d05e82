//! The `labels` stage: the ground-truth phase of every simulation of the sweep, from the paper's
//! map, the full grid, a label file or the annotator. The driver runs it in-process.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::labels::{self, Conflicts, Population, SimPoint};
use crate::table::{Table, TableError};

pub const VERSION: u32 = 2;

/// Footer keys of the labels artifact: label rows matching no simulation, paper claims left out,
/// and labels their slice's SI caption does not list.
pub const META_UNMATCHED: &str = "celltopo.unmatched_labels";
pub const META_DROPPED: &str = "celltopo.dropped_labels";
pub const META_OUTSIDE_CAPTIONS: &str = "celltopo.labels_outside_si_captions";

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LabelSource {
    Paper,
    /// Every point of the constant-population grid (reference/paper_grid_labels.csv).
    Grid,
    File,
    /// The objective annotator's phases (the `phases` stage) as ground truth.
    Phases,
    None,
}

/// Parameters of the `labels` task (its inputs: the catalog, and the label file by content).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelsParams {
    pub source: LabelSource,
    pub population: Population,
    pub conflicts: Conflicts,
}

/// The phase of each simulation of a `sim, phase` table (a labels artifact, or a user's file
/// given to `cluster`, `score`, `svm` or `report`): a null or blank phase is unlabelled (in CSV
/// an empty cell is a null, what pandas writes for NaN). A simulation listed twice with
/// different phases is refused, naming both rows: one of the two would otherwise be dropped.
pub fn phase_of_sims(labels: &Table) -> Result<BTreeMap<String, Option<String>>, StageError> {
    let sims = labels.string_column("sim")?;
    let phases = labels.nullable_string_column("phase")?;
    let mut phase_of: BTreeMap<String, (usize, Option<String>)> = BTreeMap::new();
    for (row, (sim, phase)) in sims.into_iter().zip(phases).enumerate() {
        let phase = phase.filter(|p| !p.trim().is_empty());
        match phase_of.get(&sim) {
            Some((first, earlier)) if *earlier != phase => {
                let name = |p: &Option<String>| p.as_deref().map_or_else(|| "unlabelled".to_string(), |p| format!("phase {p:?}"));
                return Err(TableError::BadValue {
                    path: labels.path.clone(),
                    column: "sim".into(),
                    row,
                    message: format!("simulation {sim:?} is listed twice: {} at row {first}, {} here", name(earlier), name(&phase)),
                }
                .into());
            }
            Some(_) => {}
            None => {
                phase_of.insert(sim, (row, phase));
            }
        }
    }
    Ok(phase_of.into_iter().map(|(sim, (_, phase))| (sim, phase)).collect())
}

/// Writes `sim, phase` (phase null where unlabelled) for every simulation of the catalog.
/// Each simulation of the catalog as a point of the paper's grid (NaN coordinates for K-type
/// sweeps, which are labelled by `sim`).
pub fn sim_points(catalog: &Table) -> Result<Vec<SimPoint>, StageError> {
    let sims = catalog.string_column("sim")?;
    let grid = |name: &str| if catalog.has_column(name) { catalog.f64_column(name) } else { Ok(vec![f64::NAN; sims.len()]) };
    let (j_bb, j_oo, j_bo) = (grid("j_bb")?, grid("j_oo")?, grid("j_bo")?);
    let proliferation: Vec<bool> = match catalog.column("proliferation")?.as_any().downcast_ref::<arrow_array::BooleanArray>() {
        Some(flags) => flags.values().iter().collect(),
        None => return Err(StageError::Input { path: catalog.path.clone(), message: "proliferation is not a boolean column".into() }),
    };
    Ok((0..sims.len()).map(|i| SimPoint { sim: sims[i].clone(), j_bb: j_bb[i], j_oo: j_oo[i], j_bo: j_bo[i], proliferation: proliferation[i] }).collect())
}

/// What the labels stage found besides the labels: rows matching no simulation, paper claims
/// left out, and labels their slice's SI caption does not list.
pub struct LabelNotes {
    pub unmatched: Vec<String>,
    pub dropped: Vec<String>,
    pub outside_captions: Vec<String>,
}

/// The ground truth of every simulation in `catalog`, from `params.source`: the paper's map, a
/// label file, or the annotator's `phases` artifacts.
pub fn labels(catalog: &Table, params: &LabelsParams, label_file: Option<&Path>, phases: &[&Path]) -> Result<(RecordBatch, LabelNotes), StageError> {
    let points = sim_points(catalog)?;
    let sims: Vec<String> = points.iter().map(|p| p.sim.clone()).collect();
    let set = match (params.source, label_file) {
        (LabelSource::Paper, _) => {
            labels::paper_claims(Path::new("paper_phase_claims.csv"), labels::PAPER_CLAIMS.as_bytes(), params.population, params.conflicts)?
        }
        (LabelSource::Grid, _) => labels::paper_grid()?,
        (LabelSource::File, Some(path)) => labels::read_label_file(path)?,
        (LabelSource::File, None) => return Err(StageError::MissingInput { role: "label_file".into() }),
        (LabelSource::Phases, _) => {
            let mut rows = Vec::new();
            for path in phases {
                let table = Table::read(path)?;
                for (sim, phase) in table.string_column("sim")?.into_iter().zip(table.string_column("phase")?) {
                    rows.push((labels::Target::Sim(sim), phase));
                }
            }
            labels::LabelSet { rows, dropped: vec![] }
        }
        (LabelSource::None, _) => labels::LabelSet { rows: vec![], dropped: vec![] },
    };
    let assignment = labels::assign(&set, &points);
    let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("phase", DataType::Utf8, true)]);
    let batch = RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(sims)), Arc::new(StringArray::from(assignment.phase.clone()))])?;
    let outside_captions = labels::caption_disagreements(&points, &assignment.phase);
    Ok((batch, LabelNotes { unmatched: assignment.unmatched, dropped: set.dropped, outside_captions }))
}
