//! Archives: one tar file holding a run reproducibly — the pipeline file, the run state, the
//! records and artifacts the pipeline references, and a manifest of blake3 checksums.
//!
//! The tar is deterministic (sorted members, zero mtimes and ids), so archiving the same store
//! twice gives the same bytes. Reading never trusts member names: only the layouts listed in
//! [`Member::parse`] are accepted and destination paths are rebuilt from parsed keys, so no
//! `..`, absolute path, link or unexpected name can write outside the store ("zip slip").

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::canonical::Key;
use crate::pipeline::Graph;
use crate::store::{self, Digest, Record, Store, StoreError};

pub const MANIFEST: &str = "MANIFEST.json";
const FORMAT: &str = "celltopo-archive/1";

#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    #[error("{archive}: refusing member {member:?}: {why}")]
    BadMember { archive: PathBuf, member: String, why: String },
    #[error("{archive}: {problems} problem(s) found:\n{details}")]
    Mismatch { archive: PathBuf, problems: usize, details: String },
    #[error("artifact {key} of the pipeline is not complete in the store ({why}); run the pipeline first")]
    Incomplete { key: Key, why: String },
    #[error("{path} exists and is not a celltopo archive ({why}); refusing to overwrite it: remove it or give another path")]
    WouldOverwrite { path: PathBuf, why: String },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    format: String,
    pipeline: String,
    /// member path → digest of its bytes
    members: BTreeMap<String, Digest>,
}

/// The members an archive may hold.
#[derive(Clone, Debug, PartialEq)]
pub enum Member {
    Pipeline,
    Manifest,
    Object { key: Key, kind: ObjectKind },
    PipelineFile { pipeline: String, file: &'static str },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ObjectKind {
    Artifact,
    Record,
    RunInfo,
}

impl ObjectKind {
    fn extension(self) -> &'static str {
        match self {
            ObjectKind::Artifact => "parquet",
            ObjectKind::Record => "json",
            ObjectKind::RunInfo => "run.json",
        }
    }
}

impl Member {
    /// Accepts exactly the layouts this module writes; anything else is refused with a reason.
    pub fn parse(name: &str) -> Result<Member, String> {
        if name.contains('\\') || name.contains('\0') {
            return Err("backslashes and NUL are not allowed".into());
        }
        if name.starts_with('/') {
            return Err("absolute paths are not allowed".into());
        }
        let parts: Vec<&str> = name.split('/').collect();
        if parts.iter().any(|p| *p == ".." || *p == "." || p.is_empty()) {
            return Err("`..`, `.` and empty path components are not allowed".into());
        }
        match parts.as_slice() {
            ["pipeline.yaml"] => Ok(Member::Pipeline),
            [m] if *m == MANIFEST => Ok(Member::Manifest),
            ["objects", shard, file] => {
                let (stem, kind) = if let Some(stem) = file.strip_suffix(".run.json") {
                    (stem, ObjectKind::RunInfo)
                } else if let Some(stem) = file.strip_suffix(".json") {
                    (stem, ObjectKind::Record)
                } else if let Some(stem) = file.strip_suffix(".parquet") {
                    (stem, ObjectKind::Artifact)
                } else {
                    return Err("unknown object file type".into());
                };
                let key: Key = stem.parse().map_err(|e: crate::canonical::CanonicalError| e.to_string())?;
                if key.short(2) != *shard {
                    return Err(format!("object {key} is not in shard {shard}"));
                }
                Ok(Member::Object { key, kind })
            }
            ["pipelines", pipeline, file] => {
                let valid_name = !pipeline.starts_with('.') && pipeline.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
                if !valid_name {
                    return Err("bad pipeline name".into());
                }
                let file = match *file {
                    "state.json" => "state.json",
                    "catalog.parquet" => "catalog.parquet",
                    _ => return Err("unknown pipeline file".into()),
                };
                Ok(Member::PipelineFile { pipeline: pipeline.to_string(), file })
            }
            _ => Err("not a celltopo archive member".into()),
        }
    }

    fn name(&self) -> String {
        match self {
            Member::Pipeline => "pipeline.yaml".into(),
            Member::Manifest => MANIFEST.into(),
            Member::Object { key, kind } => format!("objects/{}/{key}.{}", key.short(2), kind.extension()),
            Member::PipelineFile { pipeline, file } => format!("pipelines/{pipeline}/{file}"),
        }
    }

    /// Where this member goes in a store: rebuilt from parsed parts, never from the raw name.
    fn destination(&self, store: &Store) -> Option<PathBuf> {
        match self {
            Member::Pipeline | Member::Manifest => None,
            Member::Object { .. } | Member::PipelineFile { .. } => Some(store.root().join(self.name())),
        }
    }
}

/// Writes an archive of `graph`'s artifacts to `out` (atomically). Every referenced artifact must
/// be present and verified.
pub fn create(store: &Store, graph: &Graph, pipeline_file: &Path, out: &Path) -> Result<usize, ArchiveError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ArchiveError::Io { path, source }
    };
    // A link is written through (`output`); what it points to must be an earlier archive.
    let out = &crate::output::file_target(out)?;
    if let Ok(metadata) = std::fs::metadata(out) {
        refuse_unless_archive(out, &metadata)?;
    }
    let mut members: Vec<(Member, PathBuf)> = vec![(Member::Pipeline, pipeline_file.to_path_buf())];
    for key in graph.keys() {
        match store.lookup(&key)? {
            store::Lookup::Valid => {}
            store::Lookup::Missing => return Err(ArchiveError::Incomplete { key, why: "missing".into() }),
            store::Lookup::Corrupt { reason } => return Err(ArchiveError::Incomplete { key, why: reason }),
        }
        members.push((Member::Object { key, kind: ObjectKind::Artifact }, store.artifact_path(&key)));
        members.push((Member::Object { key, kind: ObjectKind::Record }, store.record_path(&key)));
        let run_info = Member::Object { key, kind: ObjectKind::RunInfo };
        let run_path = store.root().join(run_info.name());
        if run_path.exists() {
            members.push((run_info, run_path));
        }
    }
    let pipeline_dir = crate::pipeline::pipeline_dir(store, &graph.pipeline);
    for file in ["state.json", "catalog.parquet"] {
        if pipeline_dir.join(file).exists() {
            members.push((Member::PipelineFile { pipeline: graph.pipeline.name.clone(), file }, pipeline_dir.join(file)));
        }
    }
    members.sort_by_key(|(member, _)| member.name());
    members.dedup_by_key(|(member, _)| member.name());

    let dir = out.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let temporary = crate::output::temporary_file_in(dir, ".tmp-", ".tar")?;
    let mut builder = tar::Builder::new(temporary.as_file());
    let mut manifest = Manifest { format: FORMAT.into(), pipeline: graph.pipeline.name.clone(), members: BTreeMap::new() };
    for (member, path) in &members {
        let bytes = std::fs::read(path).map_err(io(path))?;
        manifest.members.insert(member.name(), Digest { blake3: Key::of_bytes(&bytes), bytes: bytes.len() as u64 });
        append(&mut builder, &member.name(), &bytes).map_err(io(out))?;
    }
    let mut manifest_bytes = serde_json::to_vec_pretty(&manifest).expect("manifests serialise");
    manifest_bytes.push(b'\n');
    append(&mut builder, MANIFEST, &manifest_bytes).map_err(io(out))?;
    builder.into_inner().map_err(io(out))?.sync_all().map_err(io(out))?;
    temporary.persist(out).map_err(|e| ArchiveError::Io { path: out.to_path_buf(), source: e.error })?;
    Ok(members.len())
}

/// An existing `out` may only be replaced when it is an earlier archive: a regular file (not a
/// link, device or directory) that is a tar of celltopo members only. `celltopo archive
/// pipeline.yaml` (the output path given where the pipeline was meant) must not destroy the
/// pipeline file.
fn refuse_unless_archive(out: &Path, metadata: &std::fs::Metadata) -> Result<(), ArchiveError> {
    let refuse = |why: String| ArchiveError::WouldOverwrite { path: out.to_path_buf(), why };
    if !metadata.file_type().is_file() {
        return Err(refuse(format!("it is a {}", crate::output::file_kind(metadata.file_type()))));
    }
    let file = File::open(out).map_err(|source| ArchiveError::Io { path: out.to_path_buf(), source })?;
    let mut members = 0usize;
    for entry in tar::Archive::new(file).entries().map_err(|e| refuse(format!("not a tar file: {e}")))? {
        let entry = entry.map_err(|e| refuse(format!("not a tar file: {e}")))?;
        let name = String::from_utf8_lossy(&entry.path_bytes()).into_owned();
        Member::parse(&name).map_err(|why| refuse(format!("member {name:?}: {why}")))?;
        members += 1;
    }
    if members == 0 {
        return Err(refuse("no tar members".into()));
    }
    Ok(())
}

fn append<W: io::Write>(builder: &mut tar::Builder<W>, name: &str, bytes: &[u8]) -> io::Result<()> {
    let mut header = tar::Header::new_ustar();
    header.set_path(name)?;
    header.set_size(bytes.len() as u64);
    header.set_mode(0o644);
    header.set_mtime(0);
    header.set_uid(0);
    header.set_gid(0);
    header.set_entry_type(tar::EntryType::Regular);
    header.set_cksum();
    builder.append(&header, bytes)
}

/// Reads every member (refusing unexpected names and non-files), hashing as it goes.
fn read_members(archive: &Path, mut keep: impl FnMut(&Member, &[u8]) -> Result<(), ArchiveError>) -> Result<BTreeMap<String, Digest>, ArchiveError> {
    let io = |source| ArchiveError::Io { path: archive.to_path_buf(), source };
    let file = File::open(archive).map_err(io)?;
    let mut tar = tar::Archive::new(file);
    let mut seen = BTreeMap::new();
    for entry in tar.entries().map_err(io)? {
        let mut entry = entry.map_err(io)?;
        let name = String::from_utf8_lossy(&entry.path_bytes()).into_owned();
        let refuse = |why: String| ArchiveError::BadMember { archive: archive.to_path_buf(), member: name.clone(), why };
        if entry.header().entry_type() != tar::EntryType::Regular {
            return Err(refuse(format!("{:?} entries are not allowed, only regular files", entry.header().entry_type())));
        }
        let member = Member::parse(&name).map_err(refuse)?;
        if seen.contains_key(&name) {
            return Err(ArchiveError::BadMember { archive: archive.to_path_buf(), member: name, why: "duplicate member".into() });
        }
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).map_err(io)?;
        seen.insert(name, Digest { blake3: Key::of_bytes(&bytes), bytes: bytes.len() as u64 });
        keep(&member, &bytes)?;
    }
    Ok(seen)
}

/// Checks an archive: member names, the manifest's checksums, and the whole chain of every
/// object: its record's preimage hashes to its key, its artifact's bytes are the record's
/// checksum, and the artifact's footer names the key. Returns the number of members checked.
pub fn verify(archive: &Path) -> Result<usize, ArchiveError> {
    let mut manifest_bytes = None;
    let mut records: Vec<Record> = Vec::new();
    let mut problems = Vec::new();
    let seen = read_members(archive, |member, bytes| {
        match member {
            Member::Manifest => manifest_bytes = Some(bytes.to_vec()),
            Member::Object { key, kind: ObjectKind::Record } => match serde_json::from_slice::<Record>(bytes) {
                Ok(record) if record.key != *key => problems.push(format!("{}: record is for {}", member.name(), record.key)),
                Ok(record) => match store::check_preimage(&record) {
                    Ok(()) => records.push(record),
                    Err(why) => problems.push(format!("{}: {why}", member.name())),
                },
                Err(e) => problems.push(format!("{}: malformed record: {e}", member.name())),
            },
            Member::Object { key, kind: ObjectKind::Artifact } => {
                if let Some(why) = store::footer_disagrees(&bytes::Bytes::copy_from_slice(bytes), key) {
                    problems.push(format!("{}: {why}", member.name()));
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    let Some(manifest_bytes) = manifest_bytes else {
        return Err(ArchiveError::Mismatch { archive: archive.into(), problems: 1, details: format!("  no {MANIFEST} (truncated archive?)") });
    };
    let manifest: Manifest = serde_json::from_slice(&manifest_bytes).map_err(|e| ArchiveError::Mismatch {
        archive: archive.into(),
        problems: 1,
        details: format!("  {MANIFEST}: {e}"),
    })?;
    for (name, expected) in &manifest.members {
        match seen.get(name) {
            None => problems.push(format!("{name}: listed in the manifest but missing")),
            Some(found) if found != expected => problems.push(format!(
                "{name}: blake3 {} ({} bytes), manifest says {} ({} bytes)",
                found.blake3.short(16),
                found.bytes,
                expected.blake3.short(16),
                expected.bytes
            )),
            Some(_) => {}
        }
    }
    for name in seen.keys() {
        if name != MANIFEST && !manifest.members.contains_key(name) {
            problems.push(format!("{name}: not listed in the manifest"));
        }
    }
    for record in &records {
        let artifact = Member::Object { key: record.key, kind: ObjectKind::Artifact }.name();
        match seen.get(&artifact) {
            Some(found) if *found == record.artifact => {}
            Some(_) => problems.push(format!("{artifact}: bytes differ from its record")),
            None => problems.push(format!("{artifact}: recorded but missing")),
        }
    }
    if problems.is_empty() {
        Ok(seen.len())
    } else {
        Err(ArchiveError::Mismatch {
            archive: archive.into(),
            problems: problems.len(),
            details: problems.iter().map(|p| format!("  {p}")).collect::<Vec<_>>().join("\n"),
        })
    }
}

/// Verifies an archive, then copies its objects and pipeline files into `store` (atomically per
/// file, artifacts before records). An object the store already holds and verifies is kept as
/// it is, never replaced.
pub fn restore(archive: &Path, store: &Store) -> Result<Restored, ArchiveError> {
    verify(archive)?;
    let mut pending: Vec<(Member, Vec<u8>)> = Vec::new();
    let mut held: BTreeMap<Key, bool> = BTreeMap::new();
    read_members(archive, |member, bytes| {
        if let Member::Object { key, .. } = member
            && *held.entry(*key).or_insert_with(|| store.lookup(key).is_ok_and(|found| found == store::Lookup::Valid))
        {
            return Ok(());
        }
        if member.destination(store).is_some() {
            pending.push((member.clone(), bytes.to_vec()));
        }
        Ok(())
    })?;
    // Artifacts first, records after them, so an interrupted restore never leaves a record
    // without its complete artifact.
    pending.sort_by_key(|(member, _)| match member {
        Member::Object { kind: ObjectKind::Artifact, .. } => 0,
        Member::Object { kind: ObjectKind::Record, .. } => 1,
        _ => 2,
    });
    for (member, bytes) in &pending {
        let destination = member.destination(store).expect("filtered above");
        store::write_atomically(&destination, bytes, true)?;
    }
    Ok(Restored { files: pending.len(), kept: held.values().filter(|&&valid| valid).count() })
}

/// What `restore` did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Restored {
    /// Files written into the store.
    pub files: usize,
    /// Objects the store already held and verified, left as they were.
    pub kept: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn member_names_are_strictly_parsed() {
        let key = Key::of_bytes(b"k");
        let good = format!("objects/{}/{key}.parquet", key.short(2));
        assert_eq!(Member::parse(&good), Ok(Member::Object { key, kind: ObjectKind::Artifact }));
        assert_eq!(Member::parse("pipelines/p/state.json"), Ok(Member::PipelineFile { pipeline: "p".into(), file: "state.json" }));
        for bad in [
            "../etc/passwd".to_string(),
            "/etc/passwd".to_string(),
            format!("objects/{}/../{key}.parquet", key.short(2)),
            format!("objects/zz/{key}.parquet"),
            "objects/ab/notakey.parquet".to_string(),
            "pipelines/../state.json".to_string(),
            "pipelines/p/evil.sh".to_string(),
            "objects\\ab\\x".to_string(),
            "other.txt".to_string(),
        ] {
            assert!(Member::parse(&bad).is_err(), "accepted {bad:?}");
        }
    }
}
