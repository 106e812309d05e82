//! Garbage collection: drop what no pipeline references any more.

use std::collections::BTreeSet;

use crate::canonical::Key;
use crate::pipeline::{Graph, RunState};
use crate::store::{Store, StoreError};

/// What `gc` removed (or, with `dry_run`, would remove).
#[derive(Debug, Default)]
pub struct GcReport {
    pub artifacts: Vec<Key>,
    pub bytes: u64,
    /// Leftover temporary or unrecorded files no running process holds.
    pub leftovers: Vec<std::path::PathBuf>,
}

/// Keeps every artifact of `graph` and of every other pipeline that has run on this store (their
/// `state.json`), and removes the rest, plus leftovers of interrupted runs whose key nobody holds.
pub fn collect(store: &Store, graph: &Graph, dry_run: bool) -> Result<GcReport, StoreError> {
    let _exclusive = store.gc_guard()?;
    let mut keep: BTreeSet<Key> = graph.keys().collect();
    let pipelines = store.root().join("pipelines");
    if let Ok(entries) = std::fs::read_dir(&pipelines) {
        for entry in entries.filter_map(Result::ok) {
            if entry.file_name().to_str() == Some(graph.pipeline.name.as_str()) {
                continue;
            }
            if let Ok(state) = RunState::load_path(&entry.path().join("state.json")) {
                keep.extend(state.tasks.values().copied());
            }
        }
    }
    let mut report = GcReport::default();
    let recorded: BTreeSet<Key> = store.recorded_keys()?.into_iter().collect();
    for key in recorded.difference(&keep) {
        if let Some(record) = store.record(key)? {
            report.bytes += record.artifact.bytes;
        }
        report.artifacts.push(*key);
        if !dry_run {
            store.remove(key)?;
        }
    }
    for (path, name) in store.object_files()? {
        let leftover_key = if let Some(rest) = name.strip_prefix(".tmp-") {
            rest.get(..64).and_then(|k| k.parse::<Key>().ok())
        } else {
            name.strip_suffix(".parquet").and_then(|k| k.parse::<Key>().ok()).filter(|k| !recorded.contains(k))
        };
        let Some(key) = leftover_key else { continue };
        // A held lock means a run is producing this key right now: leave its files alone.
        if let Some(_lock) = store.try_lock(&key)? {
            report.leftovers.push(path.clone());
            if !dry_run {
                let _ = std::fs::remove_file(&path);
            }
        }
    }
    Ok(report)
}
