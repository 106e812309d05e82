//! Files and folders a user names as outputs: what may be replaced, and how.
//!
//! Every output is written to a temporary file beside it and renamed over it, so a reader sees
//! the old file or the new one, never a mix. A rename replaces whatever the name held, so the
//! name is checked first:
//!
//! - absent, or a regular file: written;
//! - a symbolic link: the file it points to is written and the link stays, as a shell's `>`
//!   does; a link to nothing is refused;
//! - a directory, device, FIFO or socket: refused (renaming over `/dev/null` would replace the
//!   device node with a regular file);
//! - the same file as one of the inputs: refused, before any work.
//!
//! New files get mode 0666 less the umask, as `touch` gives, not the 0600 of a temporary file:
//! a store or results folder on a shared filesystem stays readable to the group.

use std::fs;
use std::io;
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error(
        "{path}: refusing to write over a {kind}; outputs are written to a new file that is renamed into place, which would replace it. Name a regular file"
    )]
    NotAFile { path: PathBuf, kind: &'static str },
    #[error("{path}: a symbolic link to {target}, which does not exist; create the target or name it instead")]
    DanglingLink { path: PathBuf, target: PathBuf },
    #[error("{path} is the input {input}; writing the output would replace the input. Name another output file")]
    IsInput { path: PathBuf, input: PathBuf },
    #[error("{path} is a {kind}, not a folder; name a folder for the report")]
    NotAFolder { path: PathBuf, kind: &'static str },
    #[error("{path} exists and is not a celltopo report folder (no index.html written by celltopo); refusing to replace it: remove it or name another folder")]
    NotAReport { path: PathBuf },
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// What a non-regular file is, in words, for messages.
pub fn file_kind(kind: fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_dir() {
        "directory"
    } else if kind.is_symlink() {
        "symbolic link"
    } else if kind.is_fifo() {
        "FIFO"
    } else if kind.is_char_device() || kind.is_block_device() {
        "device"
    } else if kind.is_file() {
        "regular file"
    } else {
        "socket"
    }
}

/// The path an output named `out` is renamed onto: `out` itself, or the file a symbolic link
/// at `out` points to. Refuses directories, devices, FIFOs, sockets and links to nothing.
pub fn file_target(out: &Path) -> Result<PathBuf, OutputError> {
    let Some(target) = existing_through_links(out)? else { return Ok(out.to_path_buf()) };
    match fs::metadata(&target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(target),
        Err(e) => Err(io_err(&target)(e)),
        Ok(meta) if meta.file_type().is_file() => Ok(target),
        Ok(meta) => Err(OutputError::NotAFile { path: out.to_path_buf(), kind: file_kind(meta.file_type()) }),
    }
}

/// What an output named `out` stands for once links are followed: `None` when nothing is
/// there yet, `out` itself when it is not a link, else the link's final target (a link to
/// nothing is refused, since renaming onto it would replace the link, not fill its target).
fn existing_through_links(out: &Path) -> Result<Option<PathBuf>, OutputError> {
    match fs::symlink_metadata(out) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_err(out)(e)),
        Ok(meta) if meta.file_type().is_symlink() => link_target(out).map(Some),
        Ok(_) => Ok(Some(out.to_path_buf())),
    }
}

/// The fully resolved target of the link at `out` (links to links are followed).
fn link_target(out: &Path) -> Result<PathBuf, OutputError> {
    match fs::canonicalize(out) {
        Ok(target) => Ok(target),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let target = fs::read_link(out).map_err(io_err(out))?;
            Err(OutputError::DanglingLink { path: out.to_path_buf(), target })
        }
        Err(e) => Err(io_err(out)(e)),
    }
}

/// Refuses an output that is (after links) the same file as one of `inputs`. Call it before
/// any work, with every file the command reads.
pub fn refuse_input(out: &Path, inputs: &[&Path]) -> Result<(), OutputError> {
    let Ok(out_meta) = fs::metadata(out) else { return Ok(()) };
    for input in inputs {
        if let Ok(meta) = fs::metadata(input)
            && meta.dev() == out_meta.dev()
            && meta.ino() == out_meta.ino()
        {
            return Err(OutputError::IsInput { path: out.to_path_buf(), input: input.to_path_buf() });
        }
    }
    Ok(())
}

/// Checks an output file before any work: an allowed kind of file (see the module comment) and
/// none of `inputs`.
pub fn check_file(out: &Path, inputs: &[&Path]) -> Result<(), OutputError> {
    file_target(out)?;
    refuse_input(out, inputs)
}

/// A new temporary file in `dir` (the output's own directory, so the rename is atomic), mode
/// 0666 less the umask. Its name starts with `.tmp-` so leftovers of a killed write are
/// recognisable (and `gc` clears those inside a store).
pub fn temporary_file_in(dir: &Path, prefix: &str, suffix: &str) -> Result<tempfile::NamedTempFile, OutputError> {
    tempfile::Builder::new().prefix(prefix).suffix(suffix).permissions(fs::Permissions::from_mode(0o666)).tempfile_in(dir).map_err(io_err(dir))
}

/// A new temporary folder in `dir`, mode 0777 less the umask (see `temporary_file_in`).
pub fn temporary_dir_in(dir: &Path, prefix: &str) -> Result<tempfile::TempDir, OutputError> {
    tempfile::Builder::new().prefix(prefix).permissions(fs::Permissions::from_mode(0o777)).tempdir_in(dir).map_err(io_err(dir))
}

/// The folder a report named `out` is written as: `out` itself or, for a symbolic link, the
/// folder it points to. An existing folder is replaced whole, so it must be empty or an earlier
/// report (its `index.html` carries `marker`): `report --out ~` must not delete a home folder.
pub fn folder_target(out: &Path, marker: &str) -> Result<PathBuf, OutputError> {
    let Some(target) = existing_through_links(out)? else { return Ok(out.to_path_buf()) };
    let meta = fs::metadata(&target).map_err(io_err(&target))?;
    if !meta.is_dir() {
        return Err(OutputError::NotAFolder { path: out.to_path_buf(), kind: file_kind(meta.file_type()) });
    }
    let empty = fs::read_dir(&target).map_err(io_err(&target))?.next().is_none();
    let earlier_report = fs::read(target.join("index.html")).is_ok_and(|html| html.windows(marker.len()).any(|w| w == marker.as_bytes()));
    if empty || earlier_report { Ok(target) } else { Err(OutputError::NotAReport { path: out.to_path_buf() }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_files_and_absent_names_are_written_in_place() {
        let dir = tempfile::tempdir().unwrap();
        let absent = dir.path().join("a.parquet");
        assert_eq!(file_target(&absent).unwrap(), absent);
        fs::write(&absent, b"x").unwrap();
        assert_eq!(file_target(&absent).unwrap(), absent);
    }

    #[test]
    fn a_link_is_written_through_and_a_dangling_one_refused() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.parquet");
        fs::write(&real, b"x").unwrap();
        let link = dir.path().join("latest.parquet");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        assert_eq!(file_target(&link).unwrap(), fs::canonicalize(&real).unwrap());
        let dangling = dir.path().join("dangling.parquet");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
        assert!(matches!(file_target(&dangling), Err(OutputError::DanglingLink { .. })));
    }

    #[test]
    fn devices_folders_and_fifos_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let e = file_target(Path::new("/dev/null")).unwrap_err();
        assert!(e.to_string().contains("refusing to write over a device"), "{e}");
        assert!(matches!(file_target(dir.path()), Err(OutputError::NotAFile { kind: "directory", .. })));
        let fifo = dir.path().join("fifo");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        assert!(matches!(file_target(&fifo), Err(OutputError::NotAFile { kind: "FIFO", .. })));
        // A link to the device is refused as the device.
        let link = dir.path().join("null");
        std::os::unix::fs::symlink("/dev/null", &link).unwrap();
        assert!(matches!(file_target(&link), Err(OutputError::NotAFile { kind: "device", .. })));
    }

    #[test]
    fn an_output_that_is_an_input_is_refused_through_links() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        fs::write(&input, b"x").unwrap();
        let link = dir.path().join("out.parquet");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        assert!(matches!(check_file(&input, &[&input]), Err(OutputError::IsInput { .. })));
        assert!(matches!(check_file(&link, &[&input]), Err(OutputError::IsInput { .. })));
        assert!(check_file(&dir.path().join("other.parquet"), &[&input]).is_ok());
    }

    #[test]
    fn temporary_files_follow_the_umask() {
        let dir = tempfile::tempdir().unwrap();
        // SAFETY: umask is process-wide; this test sets it to the common value and reads it back
        // only through the created file's mode.
        let previous = unsafe { libc::umask(0o022) };
        let file = temporary_file_in(dir.path(), ".tmp-", ".x").unwrap();
        let folder = temporary_dir_in(dir.path(), ".tmp-").unwrap();
        unsafe { libc::umask(previous) };
        assert_eq!(fs::metadata(file.path()).unwrap().permissions().mode() & 0o777, 0o644);
        assert_eq!(fs::metadata(folder.path()).unwrap().permissions().mode() & 0o777, 0o755);
    }

    #[test]
    fn only_empty_folders_and_earlier_reports_are_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let marker = "<meta name=\"generator\" content=\"celltopo\">";
        assert_eq!(folder_target(&dir.path().join("new"), marker).unwrap(), dir.path().join("new"));
        assert!(folder_target(dir.path(), marker).is_ok(), "an empty folder");
        fs::write(dir.path().join("thesis.tex"), b"years of work").unwrap();
        assert!(matches!(folder_target(dir.path(), marker), Err(OutputError::NotAReport { .. })));
        fs::write(dir.path().join("index.html"), format!("<head>{marker}</head>")).unwrap();
        assert!(folder_target(dir.path(), marker).is_ok(), "an earlier report");
        let file = dir.path().join("thesis.tex");
        assert!(folder_target(&file, marker).is_err());
    }
}
