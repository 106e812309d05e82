//! Archives, restore and reading artifacts from Python Polars.

use std::io::Write;

use crate::common::*;

#[test]
fn every_artifact_reads_in_polars_with_proper_dtypes() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    let report = python_script("check_artifacts.py", &[scratch.path().join("data").as_os_str()]);
    assert!(
        report.contains(r#"stages read: {"catalog": 1, "cluster": 1, "curves": 8, "diagrams": 8, "embed": 1, "images": 8, "labels": 1, "orderparams": 8, "phases": 8, "report": 1, "results": 1, "score": 1, "simulate": 8, "steady": 8, "svm": 1}"#),
        "{report}"
    );
}

#[test]
fn archive_verify_restore_round_trip() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.ok(&["archive", "run.tar"]);
    scratch.ok(&["archive", "again.tar"]);
    assert!(std::fs::read(scratch.path().join("run.tar")).unwrap() == std::fs::read(scratch.path().join("again.tar")).unwrap(), "archives are deterministic");
    let verified = scratch.ok(&["verify", "run.tar"]);
    assert!(verified.contains("all") && verified.contains("members match"), "{verified}");

    scratch.ok(&["restore", "run.tar", "--store", "restored"]);
    let rerun = scratch.ok(&["run", "--no-progress", "--store", "restored"]);
    assert_eq!(counts(&rerun), (64, 0, 64), "a restored store needs no recomputation: {rerun}");
    let original = deterministic_files(&scratch.path().join("data"));
    let restored = deterministic_files(&scratch.path().join("restored"));
    assert!(original == restored, "restored store differs from the original");
}

#[test]
fn a_tampered_archive_fails_verification() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.ok(&["archive", "run.tar"]);
    let mut bytes = std::fs::read(scratch.path().join("run.tar")).unwrap();
    // Flip a byte inside the first member's data (after its 512-byte header).
    bytes[600] ^= 0x01;
    std::fs::write(scratch.path().join("bad.tar"), &bytes).unwrap();
    let output = scratch.celltopo(&["verify", "bad.tar"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("manifest says"), "{}", stderr(&output));
    let restore = scratch.celltopo(&["restore", "bad.tar", "--store", "restored"]);
    assert!(!restore.status.success());
    assert!(!scratch.path().join("restored/objects").read_dir().map(|mut d| d.next().is_some()).unwrap_or(false), "nothing restored");

    std::fs::write(scratch.path().join("short.tar"), &bytes[..bytes.len() / 2]).unwrap();
    let output = scratch.celltopo(&["verify", "short.tar"]);
    assert!(!output.status.success(), "a truncated archive verified");
}

/// A tar member with an arbitrary raw name (the tar crate refuses to write `..` itself).
fn raw_member(out: &mut Vec<u8>, name: &str, data: &[u8], kind: u8) {
    let mut header = [0u8; 512];
    header[..name.len()].copy_from_slice(name.as_bytes());
    header[100..107].copy_from_slice(b"0000644");
    header[108..115].copy_from_slice(b"0000000");
    header[116..123].copy_from_slice(b"0000000");
    header[124..135].copy_from_slice(format!("{:011o}", data.len()).as_bytes());
    header[136..147].copy_from_slice(b"00000000000");
    header[156] = kind;
    header[257..263].copy_from_slice(b"ustar\0");
    header[263..265].copy_from_slice(b"00");
    header[148..156].copy_from_slice(b"        ");
    let sum: u32 = header.iter().map(|&b| b as u32).sum();
    header[148..155].copy_from_slice(format!("{sum:06o}\0").as_bytes());
    out.extend_from_slice(&header);
    out.extend_from_slice(data);
    out.resize(out.len().div_ceil(512) * 512, 0);
}

#[test]
fn archive_members_that_escape_are_refused() {
    let scratch = Scratch::new();
    for (name, kind, why) in [
        ("../escape.txt", b'0', "`..`"),
        ("/tmp/absolute.txt", b'0', "absolute"),
        ("objects/ab/../../x.parquet", b'0', "`..`"),
        ("pipelines/p/state.json", b'2', "entries are not allowed"),
        ("objects/ab/evil.sh", b'0', "unknown object file type"),
    ] {
        let mut tar = Vec::new();
        raw_member(&mut tar, name, b"payload", kind);
        tar.extend_from_slice(&[0u8; 1024]);
        let path = scratch.path().join("evil.tar");
        std::fs::File::create(&path).unwrap().write_all(&tar).unwrap();
        for command in [vec!["verify", "evil.tar"], vec!["restore", "evil.tar", "--store", "restored"]] {
            let output = scratch.celltopo(&command);
            assert!(!output.status.success(), "{command:?} accepted {name}");
            let message = stderr(&output);
            assert!(message.contains("refusing member") && message.contains(why), "{name}: {message}");
        }
        assert!(!scratch.path().parent().unwrap().join("escape.txt").exists());
        assert!(!std::path::Path::new("/tmp/absolute.txt").exists());
    }
}

#[test]
fn archive_never_overwrites_something_that_is_not_an_archive() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    // The output path given where the pipeline was meant: the pipeline file survives.
    let output = scratch.celltopo(&["archive", "pipeline.yaml"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("pipeline.yaml exists and is not a celltopo archive"), "{}", stderr(&output));
    assert_eq!(std::fs::read_to_string(scratch.path().join("pipeline.yaml")).unwrap(), SMALL);
    scratch.write("notes.txt", &"a line of notes\n".repeat(100));
    assert!(!scratch.celltopo(&["archive", "notes.txt"]).status.success());
    std::fs::create_dir(scratch.path().join("folder")).unwrap();
    let output = scratch.celltopo(&["archive", "folder"]);
    assert!(stderr(&output).contains("folder: refusing to write over a directory"), "{}", stderr(&output));
    // An earlier archive is replaced.
    scratch.ok(&["archive", "run.tar"]);
    scratch.ok(&["archive", "run.tar"]);
    assert!(scratch.ok(&["verify", "run.tar"]).contains("members match"));
}

/// The members of a tar file, in order.
fn members(tar_path: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut archive = tar::Archive::new(std::fs::File::open(tar_path).unwrap());
    let mut out = Vec::new();
    for entry in archive.entries().unwrap() {
        let mut entry = entry.unwrap();
        let name = entry.path().unwrap().to_string_lossy().into_owned();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut entry, &mut bytes).unwrap();
        out.push((name, bytes));
    }
    out
}

/// Writes `members` as a tar with a manifest recomputed to match them, as a forger would.
fn write_consistent_tar(path: &std::path::Path, members: &[(String, Vec<u8>)]) {
    let mut manifest: serde_json::Value = serde_json::from_slice(&members.iter().find(|(n, _)| n == "MANIFEST.json").unwrap().1).unwrap();
    let mut builder = tar::Builder::new(std::fs::File::create(path).unwrap());
    for (name, bytes) in members.iter().filter(|(n, _)| n != "MANIFEST.json") {
        manifest["members"][name] = serde_json::json!({"blake3": celltopo::canonical::Key::of_bytes(bytes).hex(), "bytes": bytes.len()});
        let mut header = tar::Header::new_ustar();
        header.set_size(bytes.len() as u64);
        header.set_mode(0o644);
        builder.append_data(&mut header, name, bytes.as_slice()).unwrap();
    }
    let manifest = serde_json::to_vec_pretty(&manifest).unwrap();
    let mut header = tar::Header::new_ustar();
    header.set_size(manifest.len() as u64);
    builder.append_data(&mut header, "MANIFEST.json", manifest.as_slice()).unwrap();
    builder.finish().unwrap();
}

fn record_of(members: &[(String, Vec<u8>)], stage: &str) -> Vec<(usize, serde_json::Value)> {
    members
        .iter()
        .enumerate()
        .filter(|(_, (name, _))| name.ends_with(".json") && !name.ends_with(".run.json") && name.starts_with("objects/"))
        .map(|(i, (_, bytes))| (i, serde_json::from_slice::<serde_json::Value>(bytes).unwrap()))
        .filter(|(_, record)| record["preimage"]["stage"] == stage)
        .collect()
}

fn index_of(members: &[(String, Vec<u8>)], key: &str, extension: &str) -> usize {
    members.iter().position(|(name, _)| name == &format!("objects/{}/{key}.{extension}", &key[..2])).unwrap()
}

#[test]
fn a_self_consistent_forgery_of_swapped_artifacts_or_an_edited_preimage_fails_verification() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.ok(&["archive", "run.tar"]);
    let original = members(&scratch.path().join("run.tar"));
    let simulations = record_of(&original, "simulate");
    let ((one_at, one), (_, two)) = (&simulations[0], &simulations[1]);
    let (one_key, two_key) = (one["key"].as_str().unwrap(), two["key"].as_str().unwrap());

    // Two's artifact in one's place, one's record checksum and the manifest edited to match.
    let mut swapped = original.clone();
    let (one_artifact, two_artifact) = (index_of(&original, one_key, "parquet"), index_of(&original, two_key, "parquet"));
    swapped[one_artifact].1 = original[two_artifact].1.clone();
    let mut forged = one.clone();
    forged["artifact"] = two["artifact"].clone();
    swapped[*one_at].1 = serde_json::to_vec_pretty(&forged).unwrap();
    write_consistent_tar(&scratch.path().join("swapped.tar"), &swapped);
    let output = scratch.celltopo(&["verify", "swapped.tar"]);
    assert!(!output.status.success(), "a swapped artifact verified");
    assert!(stderr(&output).contains(&format!("{}: its footer names the key {}", original[one_artifact].0, &two_key[..16])), "{}", stderr(&output));

    // One's preimage edited (another seed), key and checksum left as they were.
    let mut edited = original.clone();
    let mut record = one.clone();
    record["preimage"]["params"]["seed"] = serde_json::json!(12345);
    edited[*one_at].1 = serde_json::to_vec_pretty(&record).unwrap();
    write_consistent_tar(&scratch.path().join("edited.tar"), &edited);
    let output = scratch.celltopo(&["verify", "edited.tar"]);
    assert!(!output.status.success(), "an edited preimage verified");
    assert!(stderr(&output).contains("its preimage hashes to"), "{}", stderr(&output));
    for tar in ["swapped.tar", "edited.tar"] {
        assert!(!scratch.celltopo(&["restore", tar, "--store", "data"]).status.success(), "{tar} restored");
    }
    assert!(scratch.ok(&["verify"]).contains("match their records"), "the store is intact");
}

#[test]
fn restore_never_replaces_an_artifact_the_store_holds_and_verifies() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    scratch.ok(&["run", "--no-progress"]);
    scratch.ok(&["archive", "run.tar"]);
    let mut forged = members(&scratch.path().join("run.tar"));
    // A forgery no check can see without recomputing: the score table rewritten with its footer
    // (so its own key), its record's checksum and the manifest updated.
    let (record_at, record) = record_of(&forged, "score").remove(0);
    let key = record["key"].as_str().unwrap().to_string();
    let artifact_at = index_of(&forged, &key, "parquet");
    let path = scratch.path().join("score.parquet");
    std::fs::write(&path, &forged[artifact_at].1).unwrap();
    let table = celltopo::table::Table::read(&path).unwrap();
    let rows = table.batch.num_rows();
    celltopo::table::write_parquet(&path, &table.batch.slice(0, rows - 1), &table.metadata).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut record = record.clone();
    record["artifact"] = serde_json::json!({"blake3": celltopo::canonical::Key::of_bytes(&bytes).hex(), "bytes": bytes.len()});
    forged[artifact_at].1 = bytes;
    forged[record_at].1 = serde_json::to_vec_pretty(&record).unwrap();
    write_consistent_tar(&scratch.path().join("forged.tar"), &forged);
    assert!(scratch.ok(&["verify", "forged.tar"]).contains("members match"), "the documented limit: a consistent forgery verifies");

    let before = deterministic_files(&scratch.path().join("data"));
    let restored = scratch.ok(&["restore", "forged.tar", "--store", "data"]);
    assert!(restored.contains("kept 64 objects the store already held and verified"), "{restored}");
    assert!(deterministic_files(&scratch.path().join("data")) == before, "a valid artifact was replaced");
    let rerun = scratch.ok(&["run", "--no-progress"]);
    assert_eq!(counts(&rerun), (64, 0, 64), "{rerun}");
}
