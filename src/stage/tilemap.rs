//! `tilemap`: the windows of a tiled section (`diagrams --tile`) coloured by the cluster each
//! window's features fell into, with the section's cells on top. A standalone step after
//! `cluster`; no pipeline task.

use std::collections::BTreeMap;

use super::StageError;
use crate::report::{MapTile, tile_map_png};
use crate::table::{META_PARAMS, Table};

/// The section's windows, joined with their clusters: (map tiles, window side, windows with no
/// cluster). `section` picks one section when the diagrams hold several (sims `SECTION@c,r`).
pub fn section_tiles(diagrams: &Table, clusters: &Table, section: Option<&str>) -> Result<(Vec<MapTile>, f64, usize), StageError> {
    let input = |message: String| StageError::Input { path: diagrams.path.clone(), message };
    let params: serde_json::Value = diagrams
        .metadata
        .get(META_PARAMS)
        .and_then(|text| serde_json::from_str(text).ok())
        .ok_or_else(|| input(format!("no `{META_PARAMS}` footer: not written by `diagrams`")))?;
    let size = params
        .pointer("/tiles/size")
        .and_then(serde_json::Value::as_f64)
        .ok_or_else(|| input("the diagrams are not of windows: run `diagrams --tile SIZE`".into()))?;
    let sims = diagrams.string_column("sim")?;
    let (tile_x, tile_y) = (diagrams.f64_column("tile_x")?, diagrams.f64_column("tile_y")?);
    let mut windows: BTreeMap<&str, [f64; 2]> = BTreeMap::new();
    for (row, sim) in sims.iter().enumerate() {
        windows.entry(sim.as_str()).or_insert([tile_x[row], tile_y[row]]);
    }
    let section_of = |sim: &str| sim.rsplit_once('@').map_or(sim.to_string(), |(s, _)| s.to_string());
    let mut sections: Vec<String> = windows.keys().map(|s| section_of(s)).collect();
    sections.sort();
    sections.dedup();
    let chosen = match (section, sections.as_slice()) {
        (Some(wanted), _) if sections.iter().any(|s| s == wanted) => wanted.to_string(),
        (Some(wanted), _) => return Err(input(format!("no section {wanted:?} (sections: {})", sections.join(", ")))),
        (None, [only]) => only.clone(),
        (None, _) => return Err(input(format!("{} sections ({}): pick one with --section", sections.len(), sections.join(", ")))),
    };
    let cluster_ids = clusters.string_or_number_column("cluster")?;
    let mut cluster_of: BTreeMap<String, String> = BTreeMap::new();
    for (sim, cluster) in clusters.string_column("sim")?.into_iter().zip(cluster_ids) {
        if cluster_of.insert(sim.clone(), cluster).is_some() {
            return Err(StageError::Input {
                path: clusters.path.clone(),
                message: format!("window {sim:?} has more than one row (one per subset?): cluster one row per window, e.g. `diagrams --subsets all`"),
            });
        }
    }
    let mut unclustered = 0;
    let tiles: Vec<MapTile> = windows
        .iter()
        .filter(|(sim, _)| section_of(sim) == chosen)
        .map(|(sim, &corner)| {
            let cluster = cluster_of.get(*sim).cloned().unwrap_or_else(|| {
                unclustered += 1;
                "none".to_string()
            });
            MapTile { corner, cluster }
        })
        .collect();
    if unclustered == tiles.len() {
        return Err(StageError::Input {
            path: clusters.path.clone(),
            message: format!("no window of section {chosen:?} has a cluster (sims like {:?} expected)", windows.keys().next().unwrap_or(&"")),
        });
    }
    Ok((tiles, size, unclustered))
}

/// The map as a PNG: the windows of `section_tiles` and the cells (position, type index).
pub fn tile_map(tiles: &[MapTile], size: f64, cells: &[([f64; 2], u8)], title: &str) -> Result<Vec<u8>, StageError> {
    tile_map_png(tiles, size, cells, title).map_err(|source| StageError::Figure { path: "tile map".into(), source })
}
