//! The content-addressed artifact store.
//!
//! Layout under the store root (default `data/`):
//! ```text
//! objects/ab/<key>.parquet   the artifact (deterministic bytes)
//! objects/ab/<key>.json      its record: the key's preimage and the blake3 + size of the bytes
//! objects/ab/<key>.run.json  how this host produced it (wall time, when); not part of identity
//! objects/ab/<key>.stat      stat fingerprint cache, so unchanged files are not re-hashed
//! objects/ab/<key>.lock      per-key lock file (no global lock)
//! ```
//! Publishing is atomic: the artifact is written to a temporary file in its final directory,
//! renamed into place, and the record is written the same way *last*. A record therefore never
//! exists without its complete artifact, and a killed process at any instant leaves either no
//! artifact (an unrecorded file is ignored and overwritten) or a complete one.
//!
//! A power loss or kernel crash is a different matter: what reached the page cache but not the
//! disk is lost, renames included. [`Durability`] chooses how publishing deals with it: `Strict`
//! fsyncs artifact, directory and record at every publish, so the guarantee above holds for
//! power loss too; `Batch` defers all of it to one `syncfs` at the end of the run
//! ([`Store::sync_published`]), and until then writes no stat fingerprint for what it published,
//! so that every lookup of such an artifact re-hashes it against its record: after a power loss
//! a record whose bytes did not reach the disk reads as corrupt and is recomputed, never trusted.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::canonical::Key;

/// The record format tag; bump when the record's meaning changes.
pub const RECORD_FORMAT: &str = "celltopo-record/1";

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    #[error("{path}: malformed record: {message}")]
    BadRecord { path: PathBuf, message: String },
    #[error("artifact {key} is not in the store")]
    Missing { key: Key },
    #[error("artifact {key} is corrupt: {reason}")]
    Corrupt { key: Key, reason: String },
    #[error(
        "{path}: this filesystem refuses file locks ({source}); celltopo needs them to share a store between processes (NFS: lockd running or NFSv4; Lustre: mount with -o flock; GPFS and BeeGFS support them)"
    )]
    LocksUnsupported { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> StoreError + '_ {
    move |source| StoreError::Io { path: path.to_path_buf(), source }
}

/// Like `io_err`, for taking a lock: a filesystem without lock support gets an error that says
/// so and what to do, instead of a bare errno.
fn lock_err(path: &Path) -> impl FnOnce(io::Error) -> StoreError + '_ {
    move |source| {
        let unsupported = source.kind() == io::ErrorKind::Unsupported || matches!(source.raw_os_error(), Some(libc::ENOLCK | libc::ENOSYS | libc::EOPNOTSUPP));
        if unsupported { StoreError::LocksUnsupported { path: path.to_path_buf(), source } } else { StoreError::Io { path: path.to_path_buf(), source } }
    }
}

/// One input of an artifact, as it appears in the key's preimage.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputRef {
    /// The role of the input for the stage ("positions", "diagrams", …).
    pub role: String,
    /// The input's key: an artifact key, or the blake3 of an external file's bytes.
    pub key: Key,
}

/// What an artifact's key is the hash of. Serialised canonically to derive the key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preimage {
    pub stage: String,
    pub version: u32,
    pub params: Value,
    pub inputs: Vec<InputRef>,
}

impl Preimage {
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("a preimage always converts to JSON")
    }

    pub fn key(&self) -> Result<Key, crate::canonical::CanonicalError> {
        Key::of_value(&self.to_value())
    }
}

/// The bytes an artifact must have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Digest {
    pub blake3: Key,
    pub bytes: u64,
}

/// The deterministic sidecar of an artifact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    pub format: String,
    pub key: Key,
    pub preimage: Preimage,
    pub artifact: Digest,
}

/// How one host produced an artifact; kept apart from the record so records stay deterministic.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    pub wall_seconds: f64,
    pub finished_unix_seconds: u64,
}

/// The result of checking one key against the store.
#[derive(Clone, Debug, PartialEq)]
pub enum Lookup {
    /// Complete and verified (by hash, or by an unchanged stat fingerprint of a verified file).
    Valid,
    /// Never built here.
    Missing,
    /// Recorded, but the file is missing, truncated or its bytes differ from the record.
    Corrupt { reason: String },
}

/// What `stat` says of a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct FileStat {
    bytes: u64,
    mtime_ns: i128,
    ctime_ns: i128,
    inode: u64,
    device: u64,
}

impl FileStat {
    fn of(meta: &fs::Metadata) -> FileStat {
        FileStat {
            bytes: meta.len(),
            mtime_ns: meta.mtime() as i128 * 1_000_000_000 + meta.mtime_nsec() as i128,
            ctime_ns: meta.ctime() as i128 * 1_000_000_000 + meta.ctime_nsec() as i128,
            inode: meta.ino(),
            device: meta.dev(),
        }
    }
}

/// The stat of an artifact and of its record when the artifact was last verified against the
/// record. If neither has changed since, the artifact is not hashed again (git's index makes
/// the same trade-off; ctime cannot be set from user space).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Fingerprint {
    artifact: FileStat,
    record: FileStat,
    /// When the fingerprint was taken. A file changed within the filesystem's timestamp
    /// granularity of that moment would keep its timestamps ("racily clean", as git calls it),
    /// so the fingerprint is trusted only for files last changed well before it.
    taken_ns: i128,
}

/// How much older than its fingerprint a file must be for the fingerprint to be trusted; far
/// above any filesystem's timestamp granularity.
const RACY_MARGIN_NS: i128 = 1_000_000_000;

impl Fingerprint {
    fn trusted_for(&self, artifact: &fs::Metadata, record: &fs::Metadata) -> bool {
        let (a, r) = (FileStat::of(artifact), FileStat::of(record));
        a == self.artifact && r == self.record && a.ctime_ns.max(r.ctime_ns) + RACY_MARGIN_NS < self.taken_ns
    }
}

/// An exclusive lock on one key, released on drop (and by the OS if the process dies).
#[must_use]
pub struct KeyLock {
    _file: File,
}

#[derive(Debug)]
pub struct Store {
    root: PathBuf,
    durability: Durability,
    /// Keys published under `Batch` since the last [`Store::sync_published`]: never fingerprinted
    /// before it.
    unsynced: std::sync::Mutex<std::collections::BTreeSet<Key>>,
}

/// How publishing protects the store against power loss (see the module's documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Durability {
    /// Four fsyncs per publish (artifact, its directory, record, its directory).
    #[default]
    Strict,
    /// One `syncfs` per run; a power loss costs the run's unsynced work, never a wrong artifact.
    Batch,
}

impl Store {
    /// Opens (creating if needed) a store rooted at `root`.
    pub fn open(root: impl Into<PathBuf>) -> Result<Store, StoreError> {
        let root = root.into();
        let objects = root.join("objects");
        fs::create_dir_all(&objects).map_err(io_err(&objects))?;
        Ok(Store { root, durability: Durability::Strict, unsynced: Default::default() })
    }

    /// The same store, publishing with `durability`.
    pub fn with_durability(self, durability: Durability) -> Store {
        Store { durability, ..self }
    }

    /// Under `Batch`, makes everything published since the last call durable with one `syncfs`
    /// of the store's filesystem, then writes the published artifacts' stat fingerprints (until
    /// then each lookup of them re-hashed). Nothing to do under `Strict`.
    pub fn sync_published(&self) -> Result<(), StoreError> {
        let keys = std::mem::take(&mut *self.unsynced.lock().expect("no panic while holding the list"));
        if keys.is_empty() {
            return Ok(());
        }
        let synced = File::open(&self.root).and_then(|root| {
            // SAFETY: syncfs takes an open file descriptor, which `root` holds for the call.
            if unsafe { libc::syncfs(std::os::fd::AsRawFd::as_raw_fd(&root)) } == 0 { Ok(()) } else { Err(io::Error::last_os_error()) }
        });
        if let Err(source) = synced {
            // Still unsynced: they stay unfingerprinted.
            self.unsynced.lock().expect("no panic while holding the list").extend(keys);
            return Err(io_err(&self.root)(source));
        }
        for key in keys {
            if let Ok(meta) = fs::metadata(self.artifact_path(&key)) {
                self.remember_fingerprint(&key, &meta);
            }
        }
        Ok(())
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    fn shard(&self, key: &Key) -> PathBuf {
        self.root.join("objects").join(key.short(2))
    }

    /// Where the artifact of `key` lives (whether or not it exists).
    pub fn artifact_path(&self, key: &Key) -> PathBuf {
        self.shard(key).join(format!("{key}.parquet"))
    }

    /// The artifact's path relative to the store root, as stored in catalogs.
    pub fn relative_artifact_path(&self, key: &Key) -> String {
        format!("objects/{}/{key}.parquet", key.short(2))
    }

    pub fn record_path(&self, key: &Key) -> PathBuf {
        self.shard(key).join(format!("{key}.json"))
    }

    fn run_info_path(&self, key: &Key) -> PathBuf {
        self.shard(key).join(format!("{key}.run.json"))
    }

    /// How this host produced `key`'s artifact, if it did and the note is readable (it only
    /// informs resource estimates, so an unreadable one is simply absent).
    pub fn run_info(&self, key: &Key) -> Option<RunInfo> {
        fs::read(self.run_info_path(key)).ok().and_then(|bytes| serde_json::from_slice(&bytes).ok())
    }

    fn fingerprint_path(&self, key: &Key) -> PathBuf {
        self.shard(key).join(format!("{key}.stat"))
    }

    /// A fresh temporary path in the artifact's final directory (same filesystem, so the
    /// publishing rename is atomic). Its name starts with `.tmp-` so `gc` can clear leftovers.
    pub fn temporary_path(&self, key: &Key) -> Result<PathBuf, StoreError> {
        let shard = self.shard(key);
        fs::create_dir_all(&shard).map_err(io_err(&shard))?;
        let file = crate::output::temporary_file_in(&shard, &format!(".tmp-{key}-"), ".parquet")?;
        let (_, path) = file.keep().map_err(|e| StoreError::Io { path: shard.clone(), source: e.error })?;
        Ok(path)
    }

    /// Takes the key's lock, waiting while another process or thread holds it.
    pub fn lock(&self, key: &Key) -> Result<KeyLock, StoreError> {
        let file = self.lock_file(key)?;
        file.lock().map_err(lock_err(&self.shard(key)))?;
        Ok(KeyLock { _file: file })
    }

    /// Removes temporary files of `key` left by killed runs. The caller holds the key's lock, so
    /// no live process is writing them.
    pub fn remove_leftovers(&self, key: &Key) -> Result<(), StoreError> {
        // Both `.tmp-<key>-…` (artifacts) and `.tmp-<key>.json-…` (records and sidecars).
        self.remove_temporaries(key, &format!(".tmp-{key}"))
    }

    /// Removes the files of `key`'s shard whose names start with `prefix`.
    fn remove_temporaries(&self, key: &Key, prefix: &str) -> Result<(), StoreError> {
        let shard = self.shard(key);
        let entries = match fs::read_dir(&shard) {
            Ok(entries) => entries,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(io_err(&shard)(e)),
        };
        for entry in entries.filter_map(Result::ok) {
            if entry.file_name().to_str().is_some_and(|name| name.starts_with(prefix)) {
                let _ = fs::remove_file(entry.path());
            }
        }
        Ok(())
    }

    /// Takes the key's lock if nobody holds it.
    pub fn try_lock(&self, key: &Key) -> Result<Option<KeyLock>, StoreError> {
        let file = self.lock_file(key)?;
        match file.try_lock() {
            Ok(()) => Ok(Some(KeyLock { _file: file })),
            Err(std::fs::TryLockError::WouldBlock) => Ok(None),
            Err(std::fs::TryLockError::Error(e)) => Err(lock_err(&self.shard(key))(e)),
        }
    }

    fn lock_file(&self, key: &Key) -> Result<File, StoreError> {
        let shard = self.shard(key);
        fs::create_dir_all(&shard).map_err(io_err(&shard))?;
        let path = shard.join(format!("{key}.lock"));
        OpenOptions::new().create(true).truncate(false).write(true).open(&path).map_err(io_err(&path))
    }

    /// Re-hashes every recorded artifact; returns (key, reason) for each that fails.
    pub fn verify_all(&self) -> Result<Vec<(Key, String)>, StoreError> {
        let mut failures = Vec::new();
        for key in self.recorded_keys()? {
            match self.record(&key) {
                Ok(Some(record)) => {
                    if let Some(reason) = self.verify_bytes(&key, &record)? {
                        failures.push((key, reason));
                    }
                }
                Ok(None) => {}
                Err(StoreError::BadRecord { message, .. }) => failures.push((key, format!("record unreadable: {message}"))),
                Err(e) => return Err(e),
            }
        }
        Ok(failures)
    }

    /// Holds off `gc` while a run is publishing (shared: any number of runs at once).
    pub fn run_guard(&self) -> Result<KeyLock, StoreError> {
        let file = self.store_lock_file()?;
        file.lock_shared().map_err(lock_err(self.root()))?;
        Ok(KeyLock { _file: file })
    }

    /// Exclusive against every run, for `gc`: an artifact a running pipeline has just published
    /// but not yet recorded in its state must not be collected.
    pub fn gc_guard(&self) -> Result<KeyLock, StoreError> {
        let file = self.store_lock_file()?;
        file.lock().map_err(lock_err(self.root()))?;
        Ok(KeyLock { _file: file })
    }

    fn store_lock_file(&self) -> Result<File, StoreError> {
        let path = self.root.join("gc.lock");
        OpenOptions::new().create(true).truncate(false).write(true).open(&path).map_err(io_err(&path))
    }

    /// Reads the record of `key`, if there is one.
    pub fn record(&self, key: &Key) -> Result<Option<Record>, StoreError> {
        let path = self.record_path(key);
        let text = match fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io_err(&path)(e)),
        };
        let record: Record = serde_json::from_str(&text).map_err(|e| StoreError::BadRecord { path: path.clone(), message: e.to_string() })?;
        if record.key != *key || record.format != RECORD_FORMAT {
            return Err(StoreError::BadRecord { path, message: format!("record is for {} ({})", record.key, record.format) });
        }
        check_preimage(&record).map_err(|message| StoreError::BadRecord { path, message })?;
        Ok(Some(record))
    }

    /// Checks `key`: a few `stat` calls when neither the artifact nor its record has changed
    /// since the artifact was last hashed, a full check against the record otherwise. A
    /// malformed record counts as corrupt, never as valid.
    pub fn lookup(&self, key: &Key) -> Result<Lookup, StoreError> {
        if let (Some(fingerprint), Ok(artifact), Ok(record)) =
            (self.cached_fingerprint(key), fs::metadata(self.artifact_path(key)), fs::metadata(self.record_path(key)))
            && fingerprint.trusted_for(&artifact, &record)
        {
            return Ok(Lookup::Valid);
        }
        let record = match self.record(key) {
            Ok(Some(record)) => record,
            Ok(None) => return Ok(Lookup::Missing),
            Err(StoreError::BadRecord { message, .. }) => return Ok(Lookup::Corrupt { reason: format!("record unreadable: {message}") }),
            Err(e) => return Err(e),
        };
        let path = self.artifact_path(key);
        let meta = match fs::metadata(&path) {
            Ok(meta) => meta,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Ok(Lookup::Corrupt { reason: "artifact file is missing".into() });
            }
            Err(e) => return Err(io_err(&path)(e)),
        };
        if meta.len() != record.artifact.bytes {
            return Ok(Lookup::Corrupt { reason: format!("truncated or altered: {} bytes, record says {}", meta.len(), record.artifact.bytes) });
        }
        match self.verify_bytes(key, &record)? {
            Some(reason) => Ok(Lookup::Corrupt { reason }),
            None => Ok(Lookup::Valid),
        }
    }

    /// Re-hashes the artifact; `Some(reason)` if it does not match its record. On a match the
    /// stat fingerprint is refreshed so the next lookup is cheap.
    pub fn verify_bytes(&self, key: &Key, record: &Record) -> Result<Option<String>, StoreError> {
        let path = self.artifact_path(key);
        // Only a regular file can be an artifact: a FIFO would block the read forever, a link to
        // /dev/zero never end, and a link could lead out of the store. Anything else is corrupt
        // (and replaced by the next run).
        match fs::symlink_metadata(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Some("artifact file is missing".into())),
            Err(e) => return Err(io_err(&path)(e)),
            Ok(meta) if !meta.file_type().is_file() => return Ok(Some(format!("not a regular file but a {}", crate::output::file_kind(meta.file_type())))),
            Ok(_) => {}
        }
        // One byte past the recorded size is enough to know the sizes differ.
        let (digest, meta) = hash_file_up_to(&path, record.artifact.bytes.saturating_add(1))?;
        if digest != record.artifact {
            return Ok(Some(format!(
                "bytes differ from the record: blake3 {} ({} bytes), record says {} ({} bytes)",
                digest.blake3.short(16),
                digest.bytes,
                record.artifact.blake3.short(16),
                record.artifact.bytes
            )));
        }
        let file = File::open(&path).map_err(io_err(&path))?;
        if let Some(reason) = footer_disagrees(&file, key) {
            return Ok(Some(reason));
        }
        // What was hashed may so far live only in the page cache (a killed `Batch` run published
        // it): on the disk before a fingerprint vouches for it (a no-op for a synced file).
        if file.sync_all().is_ok() {
            self.remember_fingerprint(key, &meta);
        }
        Ok(None)
    }

    fn cached_fingerprint(&self, key: &Key) -> Option<Fingerprint> {
        let text = fs::read(self.fingerprint_path(key)).ok()?;
        serde_json::from_slice(&text).ok()
    }

    /// Best effort: the fingerprint is only a cache, so failing to write it costs a re-hash later.
    /// An artifact published under `Batch` and not yet synced gets none: its bytes may not be on
    /// the disk yet, and a fingerprint that outlived a power loss would vouch for them.
    fn remember_fingerprint(&self, key: &Key, artifact: &fs::Metadata) {
        if self.unsynced.lock().expect("no panic while holding the list").contains(key) {
            return;
        }
        let Ok(record) = fs::metadata(self.record_path(key)) else { return };
        let taken_ns = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as i128);
        let fingerprint = Fingerprint { artifact: FileStat::of(artifact), record: FileStat::of(&record), taken_ns };
        let bytes = serde_json::to_vec(&fingerprint).expect("fingerprints serialise");
        // Fingerprints are written without the key's lock (lookups refresh them), so a killed
        // lookup's temporary is not cleared by the next task run, which a cached key never
        // has: clear it here, on the slow path that has just re-hashed the whole artifact. A
        // concurrent writer whose temporary this removes only loses its cache write.
        let _ = self.remove_temporaries(key, &format!(".tmp-{key}.stat-"));
        let _ = write_atomically(&self.fingerprint_path(key), &bytes, false);
    }

    /// Moves a finished temporary artifact into place and records it, as durably as the store's
    /// [`Durability`] says. The caller holds the key's lock. Returns the record.
    pub fn publish(&self, preimage: &Preimage, temporary: &Path, run: &RunInfo) -> Result<Record, StoreError> {
        let key = preimage.key().map_err(|e| StoreError::BadRecord { path: temporary.to_path_buf(), message: e.to_string() })?;
        let strict = self.durability == Durability::Strict;
        if strict {
            File::open(temporary).and_then(|file| file.sync_all()).map_err(io_err(temporary))?;
        }
        let (digest, _) = hash_file(temporary)?;
        let final_path = self.artifact_path(&key);
        // A directory where the artifact belongs (corrupt, see `verify_bytes`) would make the
        // rename fail; links, FIFOs and files are simply replaced by it.
        if fs::symlink_metadata(&final_path).is_ok_and(|m| m.is_dir()) {
            fs::remove_dir_all(&final_path).map_err(io_err(&final_path))?;
        }
        fs::rename(temporary, &final_path).map_err(io_err(&final_path))?;
        if strict {
            sync_dir(&self.shard(&key))?;
        }
        let meta = fs::metadata(&final_path).map_err(io_err(&final_path))?;
        let record = Record { format: RECORD_FORMAT.into(), key, preimage: preimage.clone(), artifact: digest };
        let mut text = serde_json::to_vec_pretty(&record).expect("records serialise");
        text.push(b'\n');
        write_atomically(&self.record_path(&key), &text, strict)?;
        let mut run_text = serde_json::to_vec_pretty(run).expect("run info serialises");
        run_text.push(b'\n');
        write_atomically(&self.run_info_path(&key), &run_text, false)?;
        if strict {
            self.remember_fingerprint(&key, &meta);
        } else {
            self.unsynced.lock().expect("no panic while holding the list").insert(key);
        }
        Ok(record)
    }

    /// Every key that has a record, in key order.
    pub fn recorded_keys(&self) -> Result<Vec<Key>, StoreError> {
        let mut keys = Vec::new();
        for (_, name) in self.object_files()? {
            if let Some(stem) = name.strip_suffix(".json").filter(|s| !s.ends_with(".run"))
                && let Ok(key) = stem.parse::<Key>()
            {
                keys.push(key);
            }
        }
        keys.sort();
        Ok(keys)
    }

    /// Every file under `objects/`, as (path, file name), in a stable order.
    pub fn object_files(&self) -> Result<Vec<(PathBuf, String)>, StoreError> {
        let objects = self.root.join("objects");
        let mut files = Vec::new();
        let mut shards: Vec<_> = fs::read_dir(&objects).map_err(io_err(&objects))?.filter_map(Result::ok).collect();
        shards.sort_by_key(|entry| entry.file_name());
        for shard in shards {
            // A real directory only: a symlinked shard would lead gc and verify out of the
            // store's tree (gc deletes key-named files it finds there).
            if !shard.file_type().is_ok_and(|t| t.is_dir()) {
                continue;
            }
            let shard_path = shard.path();
            for entry in fs::read_dir(&shard_path).map_err(io_err(&shard_path))?.filter_map(Result::ok) {
                if let Some(name) = entry.file_name().to_str() {
                    files.push((entry.path(), name.to_string()));
                }
            }
        }
        files.sort();
        Ok(files)
    }

    /// Removes an artifact and everything beside it, record first so that a crash part-way
    /// leaves an unrecorded file (ignored) rather than a record without its artifact.
    pub fn remove(&self, key: &Key) -> Result<(), StoreError> {
        let _lock = self.lock(key)?;
        for path in [self.record_path(key), self.artifact_path(key), self.run_info_path(key), self.fingerprint_path(key)] {
            match fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(e) => return Err(io_err(&path)(e)),
            }
        }
        Ok(())
    }
}

/// blake3 and size of a file's bytes, with the metadata read before hashing.
pub fn hash_file(path: &Path) -> Result<(Digest, fs::Metadata), StoreError> {
    hash_file_up_to(path, u64::MAX)
}

/// [`hash_file`] of at most the first `limit` bytes.
fn hash_file_up_to(path: &Path, limit: u64) -> Result<(Digest, fs::Metadata), StoreError> {
    let file = File::open(path).map_err(io_err(path))?;
    let meta = file.metadata().map_err(io_err(path))?;
    let mut file = file.take(limit);
    let mut hasher = blake3::Hasher::new();
    let mut buffer = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let read = file.read(&mut buffer).map_err(io_err(path))?;
        if read == 0 {
            break;
        }
        bytes += read as u64;
        hasher.update(&buffer[..read]);
    }
    Ok((Digest { blake3: Key::from_hash(hasher.finalize()), bytes }, meta))
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so
/// readers see the old content or the new, never a mix. With `durable`, fsyncs file and directory.
/// `path` may be a link (its target is written) but not a device, FIFO or folder (`output`).
pub fn write_atomically(path: &Path, bytes: &[u8], durable: bool) -> Result<(), StoreError> {
    let path = &crate::output::file_target(path)?;
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    fs::create_dir_all(dir).map_err(io_err(dir))?;
    // Named after the final file, so leftovers of a killed write can be traced to their key.
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let mut file = crate::output::temporary_file_in(dir, &format!(".tmp-{name}-"), "")?;
    file.write_all(bytes).map_err(io_err(path))?;
    if durable {
        file.as_file().sync_all().map_err(io_err(path))?;
    }
    file.persist(path).map_err(|e| StoreError::Io { path: path.to_path_buf(), source: e.error })?;
    if durable {
        sync_dir(dir)?;
    }
    Ok(())
}

/// A record is the artifact's own only if its preimage hashes to its key: an edited preimage (other
/// parameters, other inputs) with the key left as it was would otherwise be believed.
pub fn check_preimage(record: &Record) -> Result<(), String> {
    match record.preimage.key() {
        Ok(key) if key == record.key => Ok(()),
        Ok(key) => Err(format!("its preimage hashes to {}, not to its key: the record was edited", key.short(16))),
        Err(e) => Err(format!("its preimage cannot be hashed: {e}")),
    }
}

/// Why the Parquet footer of an artifact (a file, or bytes in memory) does not name `key`, if it
/// does not. With the bytes matching the record's checksum, this catches an artifact swapped for
/// another's whose record checksum was edited to match: the footer names the other key.
pub fn footer_disagrees<R: parquet::file::reader::ChunkReader>(artifact: &R, key: &Key) -> Option<String> {
    match crate::table::footer_metadata(artifact) {
        Ok(footer) => match footer.get(crate::table::META_KEY) {
            Some(found) if *found == key.hex() => None,
            Some(found) => Some(format!("its footer names the key {}, not its own: another artifact's bytes", &found[..found.len().min(16)])),
            None => Some("its footer names no key".into()),
        },
        Err(e) => Some(format!("not a readable Parquet file: {e}")),
    }
}

fn sync_dir(dir: &Path) -> Result<(), StoreError> {
    File::open(dir).and_then(|d| d.sync_all()).map_err(io_err(dir))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn preimage(value: i64) -> Preimage {
        Preimage { stage: "test".into(), version: 1, params: json!({"value": value}), inputs: vec![] }
    }

    /// A one-row Parquet file whose footer names `key`, as every stage writes its artifact.
    fn artifact_bytes(key: &Key, value: i64) -> Vec<u8> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.parquet");
        let column: arrow_array::ArrayRef = std::sync::Arc::new(arrow_array::Int64Array::from(vec![value]));
        let batch = arrow_array::RecordBatch::try_from_iter([("value", column)]).unwrap();
        let footer = std::collections::BTreeMap::from([(crate::table::META_KEY.to_string(), key.hex())]);
        crate::table::write_parquet(&path, &batch, &footer).unwrap();
        fs::read(path).unwrap()
    }

    fn publish(store: &Store, value: i64) -> Record {
        let pre = preimage(value);
        let key = pre.key().unwrap();
        let tmp = store.temporary_path(&key).unwrap();
        fs::write(&tmp, artifact_bytes(&key, value)).unwrap();
        store.publish(&pre, &tmp, &RunInfo { wall_seconds: 0.0, finished_unix_seconds: 0 }).unwrap()
    }

    fn corrupt_because(store: &Store, key: &Key, says: &str) {
        match store.lookup(key).unwrap() {
            Lookup::Corrupt { reason } => assert!(reason.contains(says), "expected {says:?} in {reason:?}"),
            other => panic!("expected corrupt ({says}), got {other:?}"),
        }
        assert!(store.verify_all().unwrap().iter().any(|(k, reason)| k == key && reason.contains(says)));
    }

    #[test]
    fn published_artifacts_are_found_and_verified() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let record = publish(&store, 1);
        let bytes = fs::read(store.artifact_path(&record.key)).unwrap();
        assert_eq!(record.artifact, Digest { blake3: Key::of_bytes(&bytes), bytes: bytes.len() as u64 });
        assert_eq!(store.lookup(&record.key).unwrap(), Lookup::Valid);
        assert!(store.verify_all().unwrap().is_empty());
        assert_eq!(store.lookup(&preimage(2).key().unwrap()).unwrap(), Lookup::Missing);
        assert_eq!(store.recorded_keys().unwrap(), vec![record.key]);
        let leftovers: Vec<_> = store.object_files().unwrap().into_iter().filter(|(_, n)| n.starts_with(".tmp-")).collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn a_killed_fingerprint_write_leaves_nothing_after_the_next_lookup() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let key = publish(&store, 1).key;
        // What a lookup killed inside `write_atomically` leaves: the temporary, no fingerprint.
        fs::remove_file(store.fingerprint_path(&key)).unwrap();
        let stray = store.shard(&key).join(format!(".tmp-{key}.stat-AbC123"));
        fs::write(&stray, b"{\"artif").unwrap();
        assert_eq!(store.lookup(&key).unwrap(), Lookup::Valid);
        assert!(store.fingerprint_path(&key).exists(), "the re-hash fingerprints it again");
        let leftovers: Vec<_> = store.object_files().unwrap().into_iter().filter(|(_, n)| n.starts_with(".tmp-")).collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn batch_durability_trusts_no_stat_fingerprint_until_the_sync() {
        let dir = tempfile::tempdir().unwrap();
        let strict = Store::open(dir.path()).unwrap();
        let key = publish(&strict, 1).key;
        assert!(strict.fingerprint_path(&key).exists(), "strict: fingerprinted at publish");

        let batch = Store::open(dir.path()).unwrap().with_durability(Durability::Batch);
        let key = publish(&batch, 2).key;
        // Until the sync, a power loss could leave this record without its bytes on disk: every
        // lookup must re-hash (no fingerprint to trust), and it still finds the artifact valid.
        assert!(!batch.fingerprint_path(&key).exists(), "batch: no fingerprint before the sync");
        assert_eq!(batch.lookup(&key).unwrap(), Lookup::Valid);
        assert!(!batch.fingerprint_path(&key).exists(), "batch: a lookup's re-hash fingerprints nothing unsynced");
        let path = batch.artifact_path(&key);
        let bytes = fs::read(&path).unwrap();
        fs::write(&path, vec![0u8; bytes.len()]).unwrap();
        assert!(matches!(batch.lookup(&key).unwrap(), Lookup::Corrupt { reason } if reason.contains("bytes differ")), "zeroed bytes of the same length");
        fs::write(&path, &bytes).unwrap();

        batch.sync_published().unwrap();
        assert!(batch.fingerprint_path(&key).exists(), "batch: fingerprinted after the sync");
        assert_eq!(batch.lookup(&key).unwrap(), Lookup::Valid);
        batch.sync_published().unwrap(); // nothing left to sync: a no-op
    }

    #[test]
    fn truncation_and_bit_flips_are_detected() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let record = publish(&store, 1);
        let path = store.artifact_path(&record.key);
        let bytes = fs::read(&path).unwrap();
        fs::write(&path, &bytes[..bytes.len() - 5]).unwrap();
        assert!(matches!(store.lookup(&record.key).unwrap(), Lookup::Corrupt { reason } if reason.contains("truncated")));
        let mut flipped = bytes.clone();
        flipped[bytes.len() / 2] ^= 1;
        fs::write(&path, &flipped).unwrap();
        assert!(matches!(store.lookup(&record.key).unwrap(), Lookup::Corrupt { reason } if reason.contains("bytes differ")));
        fs::remove_file(&path).unwrap();
        assert!(matches!(store.lookup(&record.key).unwrap(), Lookup::Corrupt { reason } if reason.contains("missing")));
    }

    #[test]
    fn an_artifact_swapped_for_another_with_its_checksum_edited_is_corrupt() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let (one, two) = (publish(&store, 1), publish(&store, 2));
        // Two's bytes in one's place, and one's record made to agree with them.
        fs::copy(store.artifact_path(&two.key), store.artifact_path(&one.key)).unwrap();
        let forged = Record { artifact: two.artifact, ..one.clone() };
        fs::write(store.record_path(&one.key), serde_json::to_vec_pretty(&forged).unwrap()).unwrap();
        corrupt_because(&store, &one.key, "its footer names the key");
        assert_eq!(store.lookup(&two.key).unwrap(), Lookup::Valid);
    }

    #[test]
    fn an_edited_preimage_is_corrupt() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let record = publish(&store, 1);
        // Same key, same checksum, other parameters: the record would explain the artifact wrongly.
        let edited = Record { preimage: preimage(99), ..record.clone() };
        fs::write(store.record_path(&record.key), serde_json::to_vec_pretty(&edited).unwrap()).unwrap();
        corrupt_because(&store, &record.key, "its preimage hashes to");
    }

    #[test]
    fn an_artifact_without_its_key_in_the_footer_is_corrupt() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let pre = preimage(5);
        let key = pre.key().unwrap();
        let tmp = store.temporary_path(&key).unwrap();
        fs::write(&tmp, b"not parquet").unwrap();
        store.publish(&pre, &tmp, &RunInfo { wall_seconds: 0.0, finished_unix_seconds: 0 }).unwrap();
        corrupt_because(&store, &key, "not a readable Parquet file");
    }

    #[test]
    fn an_unrecorded_file_is_not_an_artifact() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let key = preimage(7).key().unwrap();
        fs::create_dir_all(store.artifact_path(&key).parent().unwrap()).unwrap();
        fs::write(store.artifact_path(&key), b"half-written").unwrap();
        assert_eq!(store.lookup(&key).unwrap(), Lookup::Missing);
    }

    #[test]
    fn removal_takes_everything() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let record = publish(&store, 3);
        store.remove(&record.key).unwrap();
        assert_eq!(store.lookup(&record.key).unwrap(), Lookup::Missing);
        let names: Vec<_> = store.object_files().unwrap().into_iter().map(|(_, n)| n).filter(|n| !n.ends_with(".lock")).collect();
        assert!(names.is_empty(), "{names:?}");
    }
}
