//! The `diagrams` stage: Vietoris–Rips persistence diagrams (H0, H1) of cell positions, for every
//! requested subset of cell types ("all", each type alone, pairs of types, …).
//!
//! Input: a positions table with at least `x`, `y`, `cell_type` (and optionally `sim`, `frame`,
//! `step`). Output columns: `sim` (Utf8), `frame` (UInt32), `step` (UInt64), `subset` (Utf8),
//! `dim` (UInt8), `birth`, `death` (Float64; `+inf` for classes alive at the threshold,
//! including H0's infinite bar, which the features that cannot use it drop later); with
//! windows (`tiles`), `sim` names the window (`section@column,row`) and `tile_x`, `tile_y`
//! (Float64) hold its lower-left corner.

use std::collections::BTreeMap;
use std::sync::Arc;

use arrow_array::{ArrayRef, RecordBatch, StringArray, UInt8Array, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::table::{self, Table};
use crate::tiling::Tiling;
use crate::topology::{Metric, RipsMethod, RipsOptions, rips_persistence};

/// Bump when the diagrams for the same positions and parameters change. 2: bars within
/// rounding of zero persistence dropped (`RipsOptions::min_relative_persistence`).
pub const VERSION: u32 = 2;

/// A named set of cell types whose cells are analysed together.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Subset {
    pub name: String,
    pub types: Vec<u8>,
}

/// The parameters of one diagrams task (everything resolved).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagramsParams {
    /// `None`: every (sim, frame) of the input (standalone default); `Some(None)`: the final
    /// frame of each sim; `Some(Some(step))`: the frame at that step.
    pub frames: FrameSelection,
    pub max_dim: usize,
    pub threshold: f64,
    /// Half-width of the periodic box when distances are minimum-image.
    pub torus_half_width: Option<f64>,
    pub subsets: Vec<Subset>,
    /// The persistence algorithm; every method gives the same diagram, so the default `auto`
    /// is left out of the parameters (and of the task keys).
    #[serde(default, skip_serializing_if = "is_auto")]
    pub method: RipsMethod,
    /// Windows: each (sim, frame) cut into square tiles, one diagram set per tile (absent: the
    /// whole cloud, and the task keys of pipelines do not change).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tiles: Option<TileParams>,
}

/// `diagrams --tile`: the windows' side and the fewest cells a window needs to get diagrams.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TileParams {
    pub size: f64,
    pub min_cells: usize,
}

fn is_auto(method: &RipsMethod) -> bool {
    *method == RipsMethod::Auto
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum FrameSelection {
    All,
    Final,
    Step(u64),
}

impl std::str::FromStr for FrameSelection {
    type Err = String;

    /// The `--frame` flag of the standalone binaries: `all`, `final` or a step number.
    fn from_str(text: &str) -> Result<FrameSelection, String> {
        match text {
            "all" => Ok(FrameSelection::All),
            "final" => Ok(FrameSelection::Final),
            step => step.parse().map(FrameSelection::Step).map_err(|_| format!("{step:?}: expected all, final or a step number")),
        }
    }
}

/// Resolves subset names against the cell type names; errors name the offending entry. Cell types
/// are `u8` indices, so more than [`MAX_TYPES`](crate::model::MAX_TYPES) names is an error (of the
/// first subset), never a silent wrap.
pub fn resolve_subsets(names: &[String], cell_types: &[String]) -> Result<Vec<Subset>, SubsetError> {
    if cell_types.len() > crate::model::MAX_TYPES {
        let name = names.first().cloned().unwrap_or_default();
        return Err(SubsetError { index: 0, name, problem: format!("{} cell types; at most {} are allowed", cell_types.len(), crate::model::MAX_TYPES) });
    }
    let mut subsets = Vec::with_capacity(names.len());
    for (index, name) in names.iter().enumerate() {
        let error = |problem: String| SubsetError { index, name: name.clone(), problem };
        let types = if name == "all" {
            (0..cell_types.len()).map(|t| t as u8).collect()
        } else {
            let mut types = Vec::new();
            for part in name.split('+') {
                match cell_types.iter().position(|t| t == part) {
                    Some(t) if !types.contains(&(t as u8)) => types.push(t as u8),
                    Some(_) => return Err(error(format!("names type {part:?} twice"))),
                    None => return Err(error(format!("unknown cell type {part:?} (types: {}; or \"all\")", cell_types.join(", ")))),
                }
            }
            types.sort_unstable();
            types
        };
        if subsets.iter().any(|s: &Subset| s.name == *name) {
            return Err(error("listed twice".into()));
        }
        subsets.push(Subset { name: name.clone(), types });
    }
    Ok(subsets)
}

/// A subset name that does not resolve: its place in the list, the name, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("[{index}] {name:?}: {problem}")]
pub struct SubsetError {
    pub index: usize,
    pub name: String,
    pub problem: String,
}

/// "all", each type, and for K > 2 each pair of types (the SI's blue–green, orange–green).
pub fn default_subset_names(cell_types: &[String]) -> Vec<String> {
    let mut names = vec!["all".to_string()];
    names.extend(cell_types.iter().cloned());
    if cell_types.len() > 2 {
        for a in 0..cell_types.len() {
            for b in a + 1..cell_types.len() {
                names.push(format!("{}+{}", cell_types[a], cell_types[b]));
            }
        }
    }
    names
}

/// The cells of one (sim, frame), or of one window of it.
pub struct Cloud {
    pub sim: String,
    pub frame: u32,
    pub step: u64,
    pub points: Vec<([f64; 2], u8)>,
    /// The window's lower-left corner, for the clouds of a tiled section.
    pub tile_corner: Option<[f64; 2]>,
}

/// Each cloud cut into windows (see `crate::tiling`): window (column, row) of sim `s` becomes
/// sim `s@column,row`; windows with fewer than `min_cells` cells are left out.
pub fn tiled(clouds: Vec<Cloud>, params: &TileParams) -> Result<Vec<Cloud>, StageError> {
    let mut windows = Vec::new();
    for cloud in clouds {
        let positions: Vec<[f64; 2]> = cloud.points.iter().map(|(p, _)| *p).collect();
        let tiling = Tiling::covering(&positions, params.size)
            .map_err(|e| StageError::Unsatisfiable { stage: "diagrams", message: format!("sim {:?}: {e}", cloud.sim) })?;
        for (tile, members) in tiling.assign(&positions, params.min_cells) {
            windows.push(Cloud {
                sim: format!("{}@{},{}", cloud.sim, tile.column, tile.row),
                frame: cloud.frame,
                step: cloud.step,
                points: members.iter().map(|&i| cloud.points[i]).collect(),
                tile_corner: Some(tile.corner),
            });
        }
    }
    Ok(windows)
}

/// Groups a positions table by (sim, frame), sorted by (sim, frame), keeping the selected frames.
pub fn frames(positions: &Table, selection: &FrameSelection) -> Result<Vec<Cloud>, StageError> {
    let x = positions.f64_column("x")?;
    let y = positions.f64_column("y")?;
    let cell_type = positions.u64_column("cell_type")?;
    let n = positions.num_rows();
    let sim = if positions.has_column("sim") { positions.string_column("sim")? } else { vec![String::new(); n] };
    let frame = if positions.has_column("frame") { positions.u64_column("frame")? } else { vec![0; n] };
    let step = if positions.has_column("step") { positions.u64_column("step")? } else { frame.clone() };
    let mut groups: BTreeMap<(String, u64), Cloud> = BTreeMap::new();
    for row in 0..n {
        for (column, value) in [("x", x[row]), ("y", y[row])] {
            if !value.is_finite() {
                return Err(table::TableError::BadValue {
                    path: positions.path.clone(),
                    column: column.into(),
                    row,
                    message: format!("{value} is not finite"),
                }
                .into());
            }
        }
        let t = u8::try_from(cell_type[row]).map_err(|_| table::TableError::BadValue {
            path: positions.path.clone(),
            column: "cell_type".into(),
            row,
            message: format!("{} is not a cell type index (0..=255)", cell_type[row]),
        })?;
        let frame_index = u32::try_from(frame[row]).map_err(|_| table::TableError::BadValue {
            path: positions.path.clone(),
            column: "frame".into(),
            row,
            message: format!("{} is too large", frame[row]),
        })?;
        groups
            .entry((sim[row].clone(), frame[row]))
            .or_insert_with(|| Cloud { sim: sim[row].clone(), frame: frame_index, step: step[row], points: Vec::new(), tile_corner: None })
            .points
            .push(([x[row], y[row]], t));
    }
    let mut all: Vec<Cloud> = groups.into_values().collect();
    match selection {
        FrameSelection::All => {}
        FrameSelection::Final => {
            let mut last: BTreeMap<String, u32> = BTreeMap::new();
            for cloud in &all {
                let entry = last.entry(cloud.sim.clone()).or_insert(cloud.frame);
                *entry = (*entry).max(cloud.frame);
            }
            all.retain(|c| last[&c.sim] == c.frame);
        }
        FrameSelection::Step(wanted) => {
            let available: Vec<u64> = all.iter().map(|c| c.step).collect();
            all.retain(|c| c.step == *wanted);
            if all.is_empty() {
                return Err(StageError::Unsatisfiable {
                    stage: "diagrams",
                    message: format!("no frame at step {wanted} in {} (steps present: {available:?})", positions.path.display()),
                });
            }
        }
    }
    Ok(all)
}

/// Computes every diagram; clouds run in parallel, output order is fixed by (sim, frame, subset).
pub fn run(positions: &Table, params: &DiagramsParams) -> Result<RecordBatch, StageError> {
    let options = RipsOptions {
        max_dim: params.max_dim,
        threshold: params.threshold,
        metric: params.torus_half_width.map_or(Metric::Euclidean, |half_width| Metric::Torus { half_width }),
        method: params.method,
        ..RipsOptions::default()
    };
    let mut clouds = frames(positions, &params.frames)?;
    if let Some(tiles) = &params.tiles {
        clouds = tiled(clouds, tiles)?;
    }
    let work: Vec<(&Cloud, &Subset)> = clouds.iter().flat_map(|c| params.subsets.iter().map(move |s| (c, s))).collect();
    let results: Vec<Vec<crate::topology::PersistencePair>> = work
        .par_iter()
        .map(|(cloud, subset)| {
            let points: Vec<[f64; 2]> = cloud.points.iter().filter(|(_, t)| subset.types.contains(t)).map(|(p, _)| *p).collect();
            rips_persistence(&points, &options)
        })
        .collect::<Result<_, _>>()?;
    let rows: usize = results.iter().map(Vec::len).sum();
    let mut corners: Vec<[f64; 2]> = Vec::with_capacity(if params.tiles.is_some() { rows } else { 0 });
    let (mut sim, mut frame, mut step, mut subset, mut dim, mut birth, mut death) = (
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
    );
    for ((cloud, s), pairs) in work.iter().zip(&results) {
        for pair in pairs {
            sim.push(cloud.sim.as_str());
            frame.push(cloud.frame);
            step.push(cloud.step);
            subset.push(s.name.as_str());
            dim.push(pair.dim);
            birth.push(pair.birth);
            death.push(pair.death);
            if let Some(corner) = cloud.tile_corner {
                corners.push(corner);
            }
        }
    }
    let mut fields = vec![
        Field::new("sim", DataType::Utf8, false),
        Field::new("frame", DataType::UInt32, false),
        Field::new("step", DataType::UInt64, false),
        Field::new("subset", DataType::Utf8, false),
        Field::new("dim", DataType::UInt8, false),
        Field::new("birth", DataType::Float64, false),
        Field::new("death", DataType::Float64, false),
    ];
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(sim)),
        Arc::new(UInt32Array::from(frame)),
        Arc::new(UInt64Array::from(step)),
        Arc::new(StringArray::from(subset)),
        Arc::new(UInt8Array::from(dim)),
        table::f64_array(birth),
        table::f64_array(death),
    ];
    if params.tiles.is_some() {
        for (axis, name) in ["tile_x", "tile_y"].into_iter().enumerate() {
            fields.push(Field::new(name, DataType::Float64, false));
            columns.push(table::f64_array(corners.iter().map(|c| c[axis]).collect()));
        }
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// Runs a task file from the driver.
pub fn run_task(task: &super::TaskSpec, out: &std::path::Path) -> Result<(), StageError> {
    let params: DiagramsParams = task.params(super::StageKind::Diagrams)?;
    let positions = Table::read(&task.input("positions")?.path)?;
    let batch = run(&positions, &params)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn subsets_resolve_against_type_names() {
        let types = names(&["blue", "orange", "green"]);
        assert_eq!(default_subset_names(&types), names(&["all", "blue", "orange", "green", "blue+orange", "blue+green", "orange+green"]));
        let resolved = resolve_subsets(&names(&["all", "green+blue"]), &types).unwrap();
        assert_eq!(resolved[0].types, vec![0, 1, 2]);
        assert_eq!(resolved[1].types, vec![0, 2]);
        assert!(resolve_subsets(&names(&["purple"]), &types).unwrap_err().problem.contains("unknown cell type \"purple\""));
        assert_eq!(
            resolve_subsets(&names(&["blue", "blue"]), &types).unwrap_err(),
            SubsetError { index: 1, name: "blue".into(), problem: "listed twice".into() }
        );
        assert_eq!(default_subset_names(&names(&["blue", "orange"])), names(&["all", "blue", "orange"]));
    }
}
