//! Ground-truth phase labels: the paper's own phase map, or a user's file, matched to the
//! simulations of a sweep. Label rows that match no simulation and simulations without a label
//! are reported, never silently dropped.
//!
//! The paper's map (`reference/paper_phase_claims.csv`, transcribed from its Results text) holds
//! every grid point whose phase a sentence pins down. Where two sentences give a point different
//! phases (rows flagged `conflict`), the point is left unlabelled by default
//! ([`Conflicts::Drop`]); [`Conflicts::First`] keeps the first claim instead.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::table::{Table, TableError};

#[derive(Debug, thiserror::Error)]
pub enum LabelError {
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{path}: needs columns `sim, phase` or `j_bb, j_oo, j_bo, phase` (optionally `proliferation`); found {found}")]
    Columns { path: PathBuf, found: String },
    #[error("{path}: row {row}: {message}")]
    Row { path: PathBuf, row: usize, message: String },
}

/// Which population's claims to take from the paper's map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Population {
    Constant,
    Proliferating,
}

/// What to do with grid points the paper's text gives two different phases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Conflicts {
    /// Leave them unlabelled (default).
    Drop,
    /// Keep the first claim in file order.
    First,
}

/// What a label row is attached to.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// A grid point, matched to every simulation (and replicate) at those adhesion values.
    Grid { j_bb: f64, j_oo: f64, j_bo: f64, proliferation: Option<bool> },
    /// One simulation by id.
    Sim(String),
}

impl Target {
    /// Whether the two can match the same simulation: the same id, or the same grid point
    /// (within [`GRID_TOLERANCE`]) with populations that overlap (`None` is either).
    fn same_as(&self, other: &Target) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= GRID_TOLERANCE;
        match (self, other) {
            (Target::Sim(a), Target::Sim(b)) => a == b,
            (Target::Grid { j_bb, j_oo, j_bo, proliferation }, Target::Grid { j_bb: bb, j_oo: oo, j_bo: bo, proliferation: p }) => {
                close(*j_bb, *bb) && close(*j_oo, *oo) && close(*j_bo, *bo) && (proliferation.is_none() || p.is_none() || proliferation == p)
            }
            _ => false,
        }
    }
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::Grid { j_bb, j_oo, j_bo, proliferation } => {
                write!(f, "j_bb={j_bb}, j_oo={j_oo}, j_bo={j_bo}")?;
                if let Some(p) = proliferation {
                    write!(f, ", proliferation={p}")?;
                }
                Ok(())
            }
            Target::Sim(sim) => write!(f, "sim={sim}"),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct LabelSet {
    pub rows: Vec<(Target, String)>,
    /// Notes on rows left out while building the set (e.g. conflicting paper claims).
    pub dropped: Vec<String>,
}

/// The paper's phase map, built into the binary so every installation has it.
pub const PAPER_CLAIMS: &str = include_str!("../reference/paper_phase_claims.csv");

/// The paper's phase claims for one population, from `csv` in the format of [`PAPER_CLAIMS`]
/// (`path` names it in messages).
pub fn paper_claims(path: &Path, csv: &[u8], population: Population, conflicts: Conflicts) -> Result<LabelSet, LabelError> {
    let table = Table::parse_csv(path, csv)?;
    let wanted = match population {
        Population::Constant => "constant",
        Population::Proliferating => "proliferating",
    };
    let populations = table.string_column("population")?;
    let phases = table.string_column("phase")?;
    let (j_bb, j_oo, j_bo) = (table.f64_column("j_bb")?, table.f64_column("j_oo")?, table.f64_column("j_bo")?);
    // Group the claims per grid point, in file order.
    let mut points: Vec<((f64, f64, f64), Vec<String>)> = Vec::new();
    for row in 0..table.num_rows() {
        if populations[row] != wanted {
            continue;
        }
        let point = (j_bb[row], j_oo[row], j_bo[row]);
        match points.iter_mut().find(|(p, _)| *p == point) {
            Some((_, claims)) => claims.push(phases[row].clone()),
            None => points.push((point, vec![phases[row].clone()])),
        }
    }
    let mut set = LabelSet { rows: Vec::new(), dropped: Vec::new() };
    for ((j_bb, j_oo, j_bo), claims) in points {
        let mut distinct = claims.clone();
        distinct.dedup();
        distinct.sort();
        distinct.dedup();
        if distinct.len() > 1 && conflicts == Conflicts::Drop {
            set.dropped.push(format!("j_bb={j_bb}, j_oo={j_oo}, j_bo={j_bo}: conflicting claims {}", distinct.join("/")));
            continue;
        }
        let proliferation = Some(population == Population::Proliferating);
        set.rows.push((Target::Grid { j_bb, j_oo, j_bo, proliferation }, claims[0].clone()));
    }
    Ok(set)
}

/// A phase for every point of the paper's constant-population grid, from the 512-point
/// ground-truth grid of a third-party reproduction (`reference/paper_grid_labels.md` says where
/// it is from and why it is read as it is; `reference/extract_grid_labels.py` regenerates it).
pub const PAPER_GRID: &str = include_str!("../reference/paper_grid_labels.csv");

/// [`PAPER_GRID`] as labels of constant-population grid points.
pub fn paper_grid() -> Result<LabelSet, LabelError> {
    let path = Path::new("paper_grid_labels.csv");
    let table = Table::parse_csv(path, PAPER_GRID.as_bytes())?;
    let (j_bb, j_oo, j_bo, phases) = (table.f64_column("j_bb")?, table.f64_column("j_oo")?, table.f64_column("j_bo")?, table.string_column("phase")?);
    let rows =
        (0..table.num_rows()).map(|r| (Target::Grid { j_bb: j_bb[r], j_oo: j_oo[r], j_bo: j_bo[r], proliferation: Some(false) }, phases[r].clone())).collect();
    Ok(LabelSet { rows, dropped: Vec::new() })
}

/// A user's label file (CSV or Parquet): `sim, phase`, or `j_bb, j_oo, j_bo, [proliferation], phase`.
pub fn read_label_file(path: &Path) -> Result<LabelSet, LabelError> {
    let table = Table::read_any(path)?;
    // A file lists labelled simulations only: an empty phase is refused below, not unlabelled.
    let phases: Vec<String> = match table.nullable_string_column("phase") {
        Ok(phases) => phases.into_iter().map(Option::unwrap_or_default).collect(),
        Err(TableError::WrongType { .. }) => table.nullable_f64_column("phase")?.iter().map(|p| p.map(|p| p.to_string()).unwrap_or_default()).collect(),
        Err(other) => return Err(other.into()),
    };
    let mut rows = Vec::with_capacity(phases.len());
    if table.has_column("sim") {
        for (sim, phase) in table.string_column("sim")?.into_iter().zip(phases) {
            rows.push((Target::Sim(sim), phase));
        }
    } else if table.has_column("j_bb") && table.has_column("j_oo") && table.has_column("j_bo") {
        let (j_bb, j_oo, j_bo) = (table.f64_column("j_bb")?, table.f64_column("j_oo")?, table.f64_column("j_bo")?);
        let proliferation: Option<Vec<bool>> = if table.has_column("proliferation") {
            let values = match table.string_column("proliferation") {
                Err(TableError::WrongType { .. }) => table.f64_column("proliferation")?.iter().map(|x| x.to_string()).collect(),
                other => other?,
            };
            Some(
                values
                    .iter()
                    .enumerate()
                    .map(|(row, v)| match v.to_ascii_lowercase().as_str() {
                        "true" | "1" | "yes" => Ok(true),
                        "false" | "0" | "no" => Ok(false),
                        other => Err(LabelError::Row { path: path.into(), row, message: format!("proliferation {other:?}: expected true/false") }),
                    })
                    .collect::<Result<_, _>>()?,
            )
        } else {
            None
        };
        for row in 0..phases.len() {
            rows.push((
                Target::Grid { j_bb: j_bb[row], j_oo: j_oo[row], j_bo: j_bo[row], proliferation: proliferation.as_ref().map(|p| p[row]) },
                phases[row].clone(),
            ));
        }
    } else {
        let found = table.batch.schema().fields().iter().map(|f| f.name().clone()).collect::<Vec<_>>().join(", ");
        return Err(LabelError::Columns { path: path.into(), found });
    }
    for (row, (target, phase)) in rows.iter().enumerate() {
        if phase.trim().is_empty() {
            return Err(LabelError::Row { path: path.into(), row, message: "empty phase".into() });
        }
        // Each simulation takes the last label that matches it, so a second, different label of
        // the same target would silently replace the first.
        if let Some(first) = rows[..row].iter().position(|(earlier, other)| earlier.same_as(target) && other != phase) {
            return Err(LabelError::Row {
                path: path.into(),
                row,
                message: format!("{target} is labelled {phase:?} here and {:?} at row {first}", rows[first].1),
            });
        }
    }
    Ok(LabelSet { rows, dropped: Vec::new() })
}

/// A simulation as the matcher sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct SimPoint {
    pub sim: String,
    pub j_bb: f64,
    pub j_oo: f64,
    pub j_bo: f64,
    pub proliferation: bool,
}

/// The result of matching labels to simulations.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// The phase of each simulation (in the order given), if labelled.
    pub phase: Vec<Option<String>>,
    /// Label rows that matched no simulation, described.
    pub unmatched: Vec<String>,
}

/// Grid values are compared with this tolerance: pipeline files and label files spell the same
/// adhesion value in different ways (0.05 vs 5e-2 vs 0.050000001 from a spreadsheet).
const GRID_TOLERANCE: f64 = 1e-9;

/// The phases the SI figure captions list for each constant-population J_BO slice (L723–L772 of
/// the paper; reference/paper_phase_regions.md). The captions list labels, not positions, so
/// they are a check on the Results-text claims (and on a user's or the annotator's labels)
/// rather than labels themselves.
pub const SI_CAPTION_PHASES: [(f64, &[&str]); 8] = [
    (0.00, &["i", "ii", "iii", "iv"]),
    (0.01, &["i", "ii", "iii", "iv", "v"]),
    (0.05, &["iv", "v", "vi", "vii", "viii", "ix"]),
    (0.09, &["iv", "v", "vi", "vii", "viii", "ix"]),
    (0.13, &["v", "vi", "vii", "viii", "ix", "x", "xi", "xii"]),
    (0.17, &["v", "vi", "vii", "viii", "ix", "x", "xi", "xii"]),
    (0.21, &["v", "vi", "vii", "viii", "ix", "x", "xi", "xii"]),
    (0.25, &["v", "vi", "viii", "x", "xi", "xii"]),
];

/// Sort key of a phase name: the paper's numerals i, ii, …, xv in order, any other name after
/// them, alphabetically.
pub fn phase_order(name: &str) -> (usize, String) {
    const NUMERALS: [&str; 15] = ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii", "xiii", "xiv", "xv"];
    (NUMERALS.iter().position(|n| *n == name).unwrap_or(NUMERALS.len()), name.to_string())
}

/// Labelled constant-population simulations on one of the paper's J_BO slices whose phase that
/// slice's SI caption does not list, one line per grid point (replicates share a line).
pub fn caption_disagreements(sims: &[SimPoint], phases: &[Option<String>]) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for (sim, phase) in sims.iter().zip(phases) {
        let Some(phase) = phase else { continue };
        if sim.proliferation {
            continue;
        }
        let Some((slice, listed)) = SI_CAPTION_PHASES.iter().find(|(j_bo, _)| (j_bo - sim.j_bo).abs() <= GRID_TOLERANCE) else { continue };
        if !listed.contains(&phase.as_str()) {
            let line = format!(
                "j_bb={}, j_oo={}, j_bo={slice}: phase {phase}, which the SI caption of that slice does not list ({})",
                sim.j_bb,
                sim.j_oo,
                listed.join(", ")
            );
            if !lines.contains(&line) {
                lines.push(line);
            }
        }
    }
    lines
}

pub fn assign(labels: &LabelSet, sims: &[SimPoint]) -> Assignment {
    let close = |a: f64, b: f64| (a - b).abs() <= GRID_TOLERANCE;
    let mut phase = vec![None; sims.len()];
    let mut unmatched = Vec::new();
    let by_sim: BTreeMap<&str, usize> = sims.iter().enumerate().map(|(i, s)| (s.sim.as_str(), i)).collect();
    for (target, label) in &labels.rows {
        let mut hit = false;
        match target {
            Target::Sim(sim) => {
                if let Some(&index) = by_sim.get(sim.as_str()) {
                    phase[index] = Some(label.clone());
                    hit = true;
                }
            }
            Target::Grid { j_bb, j_oo, j_bo, proliferation } => {
                for (index, s) in sims.iter().enumerate() {
                    if close(s.j_bb, *j_bb) && close(s.j_oo, *j_oo) && close(s.j_bo, *j_bo) && proliferation.is_none_or(|p| p == s.proliferation) {
                        phase[index] = Some(label.clone());
                        hit = true;
                    }
                }
            }
        }
        if !hit {
            unmatched.push(format!("{target}: {label}"));
        }
    }
    Assignment { phase, unmatched }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claims(conflicts: Conflicts) -> LabelSet {
        paper_claims(Path::new("paper_phase_claims.csv"), PAPER_CLAIMS.as_bytes(), Population::Constant, conflicts).unwrap()
    }

    #[test]
    fn the_paper_map_covers_the_j_bo_zero_slice_with_four_phases() {
        let set = claims(Conflicts::Drop);
        let slice: Vec<&String> = set.rows.iter().filter(|(t, _)| matches!(t, Target::Grid { j_bo, .. } if *j_bo == 0.0)).map(|(_, p)| p).collect();
        // paper_phase_regions.md: the four J_BO = 0 statements cover all 64 points, no conflict.
        assert_eq!(slice.len(), 64);
        let mut phases: Vec<&str> = slice.iter().map(|s| s.as_str()).collect();
        phases.sort();
        phases.dedup();
        assert_eq!(phases, ["i", "ii", "iii", "iv"]);
        // (0.05, 0.05) at J_BO = 0.05 is claimed as both iv and v: dropped and reported.
        assert!(set.dropped.iter().any(|d| d.starts_with("j_bb=0.05, j_oo=0.05, j_bo=0.05") && d.contains("iv/v")), "{:?}", set.dropped);
        assert!(!set.rows.iter().any(|(t, _)| *t == Target::Grid { j_bb: 0.05, j_oo: 0.05, j_bo: 0.05, proliferation: Some(false) }));
        let first = claims(Conflicts::First);
        assert!(first.rows.len() > set.rows.len() && first.dropped.is_empty());
    }

    #[test]
    fn the_grid_labels_every_point_once_with_the_twelve_phases() {
        let set = paper_grid().unwrap();
        assert_eq!(set.rows.len(), 512);
        let mut points: Vec<String> = set.rows.iter().map(|(t, _)| t.to_string()).collect();
        points.sort();
        points.dedup();
        assert_eq!(points.len(), 512);
        let mut phases: Vec<&str> = set.rows.iter().map(|(_, p)| p.as_str()).collect();
        phases.sort_by_key(|p| phase_order(p));
        phases.dedup();
        assert_eq!(phases, ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii"]);
        // The J_BO = 0 slice is the text's rule exactly (paper_grid_labels.md: 64/64).
        let text = claims(Conflicts::Drop);
        let zero = |set: &LabelSet| -> Vec<(String, String)> {
            let mut v: Vec<(String, String)> =
                set.rows.iter().filter(|(t, _)| matches!(t, Target::Grid { j_bo, .. } if *j_bo == 0.0)).map(|(t, p)| (t.to_string(), p.clone())).collect();
            v.sort();
            v
        };
        assert_eq!(zero(&set), zero(&text));
    }

    #[test]
    fn matching_reports_both_directions() {
        let labels = LabelSet {
            rows: vec![
                (Target::Grid { j_bb: 0.25, j_oo: 0.01, j_bo: 0.0, proliferation: None }, "ii".into()),
                (Target::Grid { j_bb: 0.5, j_oo: 0.5, j_bo: 0.5, proliferation: None }, "v".into()),
                (Target::Sim("abc".into()), "i".into()),
            ],
            dropped: vec![],
        };
        let sims = vec![
            SimPoint { sim: "s1".into(), j_bb: 0.25, j_oo: 0.01, j_bo: 0.0, proliferation: false },
            SimPoint { sim: "s2".into(), j_bb: 0.25, j_oo: 0.01, j_bo: 0.0, proliferation: false },
            SimPoint { sim: "abc".into(), j_bb: 0.0, j_oo: 0.0, j_bo: 0.0, proliferation: false },
            SimPoint { sim: "s4".into(), j_bb: 0.1, j_oo: 0.0, j_bo: 0.0, proliferation: false },
        ];
        let assignment = assign(&labels, &sims);
        assert_eq!(assignment.phase, vec![Some("ii".into()), Some("ii".into()), Some("i".into()), None]);
        assert_eq!(assignment.unmatched, vec!["j_bb=0.5, j_oo=0.5, j_bo=0.5: v".to_string()]);
    }

    #[test]
    fn the_results_text_claims_agree_with_the_si_captions_and_a_stray_label_is_caught() {
        // Every constant-population claim of the shipped map, conflicting ones included, against
        // the caption of its slice: the two parts of the paper agree point by point.
        let set = claims(Conflicts::First);
        let mut sims = Vec::new();
        let mut phases = Vec::new();
        for (index, (target, phase)) in set.rows.iter().enumerate() {
            let Target::Grid { j_bb, j_oo, j_bo, .. } = target else { unreachable!("the paper map is by grid point") };
            sims.push(SimPoint { sim: format!("s{index}"), j_bb: *j_bb, j_oo: *j_oo, j_bo: *j_bo, proliferation: false });
            phases.push(Some(phase.clone()));
        }
        assert_eq!(caption_disagreements(&sims, &phases), Vec::<String>::new());
        // J_BO = 0.25's caption has no vii (L772); proliferating runs and unlabelled ones are not checked.
        let stray = vec![
            SimPoint { sim: "a".into(), j_bb: 0.1, j_oo: 0.2, j_bo: 0.25, proliferation: false },
            SimPoint { sim: "b".into(), j_bb: 0.1, j_oo: 0.2, j_bo: 0.25, proliferation: true },
            SimPoint { sim: "c".into(), j_bb: 0.1, j_oo: 0.2, j_bo: 0.25, proliferation: false },
        ];
        let lines = caption_disagreements(&stray, &[Some("vii".into()), Some("vii".into()), None]);
        assert_eq!(lines, ["j_bb=0.1, j_oo=0.2, j_bo=0.25: phase vii, which the SI caption of that slice does not list (v, vi, viii, x, xi, xii)"]);
    }

    #[test]
    fn a_label_file_that_labels_a_target_twice_differently_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, text: &str| {
            let path = dir.path().join(name);
            std::fs::write(&path, text).unwrap();
            path
        };
        let by_sim = write("sims.csv", "sim,phase\ns1,iv\ns2,v\ns1,v\n");
        let message = read_label_file(&by_sim).unwrap_err().to_string();
        assert!(message.contains("row 2") && message.contains("sim=s1 is labelled \"v\" here and \"iv\" at row 0"), "{message}");
        // 0.05 and 5e-2 are the same grid point; a label without population covers both.
        let by_point = write("grid.csv", "j_bb,j_oo,j_bo,phase\n0.05,0,0,iv\n5e-2,0,0,v\n");
        assert!(read_label_file(&by_point).unwrap_err().to_string().contains("is labelled \"v\" here and \"iv\" at row 0"));
        // The same label twice is harmless, and the two populations are different targets.
        assert_eq!(read_label_file(&write("same.csv", "sim,phase\ns1,iv\ns1,iv\n")).unwrap().rows.len(), 2);
        let populations = write("populations.csv", "j_bb,j_oo,j_bo,proliferation,phase\n0.05,0,0,true,iv\n0.05,0,0,false,v\n");
        assert_eq!(read_label_file(&populations).unwrap().rows.len(), 2);
        let no_population = write("no-population.csv", "j_bb,j_oo,j_bo,proliferation,phase\n0.05,0,0,true,iv\n0.05,0,0,,v\n");
        let message = read_label_file(&no_population).unwrap_err().to_string();
        assert!(message.contains("column `proliferation`, row 1: null"), "{message}");
        // An empty cell is an empty phase, refused as before.
        let blank = write("blank.csv", "sim,phase\ns1,iv\ns2,\n");
        assert!(read_label_file(&blank).unwrap_err().to_string().contains("empty phase"));
    }
}
