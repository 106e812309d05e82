//! Positions as spatial-omics tools write them: SpatialData's points element (a directory of
//! Parquet parts with a categorical type column) read directly, and AnnData's `.h5ad` through
//! `scripts/h5ad_to_parquet.py` with the real `anndata` package. Each gives the diagrams of the
//! same cells written as a plain CSV by the script that made them.

use std::path::Path;
use std::process::Command;

use crate::common::{Scratch, python, stderr};
use celltopo::table::Table;

fn diagrams(args: &[&str], scratch: &Scratch) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_diagrams")).args(args).current_dir(scratch.path()).output().expect("diagrams starts")
}

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/spatial").join(name).to_string_lossy().into_owned()
}

/// The diagrams' rows that do not name the input: (sim, subset, dim, birth, death).
fn bars(scratch: &Scratch, file: &str) -> Vec<(String, String, u64, f64, f64)> {
    let table = Table::read(&scratch.path().join(file)).unwrap();
    let (sim, subset, dim) = (table.string_column("sim").unwrap(), table.string_column("subset").unwrap(), table.u64_column("dim").unwrap());
    let (birth, death) = (table.f64_column("birth").unwrap(), table.f64_column("death").unwrap());
    (0..table.num_rows()).map(|r| (sim[r].clone(), subset[r].clone(), dim[r], birth[r], death[r])).collect()
}

#[test]
fn a_spatialdata_points_element_reads_whole_and_in_order_with_its_categorical_types() {
    let scratch = Scratch::new();
    let parts = fixture("cells_points.parquet");
    let csv = fixture("cells.csv");
    // Both Dask partitions, in order, with the categorical column decoded to its names.
    let points = Table::read(Path::new(&parts)).unwrap();
    let reference = Table::read_csv(Path::new(&csv)).unwrap();
    assert_eq!(points.num_rows(), 90);
    assert_eq!(points.string_column("celltype").unwrap(), reference.string_column("celltype").unwrap());
    assert_eq!(points.f64_column("x").unwrap(), reference.f64_column("x").unwrap());

    let common = ["--type", "celltype", "--cell-types", "auto", "--frame", "final"];
    for (input, out) in [(&parts, "parts.parquet"), (&csv, "csv.parquet")] {
        let output = diagrams(&[&["--input", input.as_str(), "--out", out][..], &common].concat(), &scratch);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let (from_parts, from_csv) = (bars(&scratch, "parts.parquet"), bars(&scratch, "csv.parquet"));
    // The sims are the inputs' file stems; everything else is the same diagram.
    let strip = |rows: Vec<(String, String, u64, f64, f64)>| rows.into_iter().map(|(_, s, d, b, e)| (s, d, b, e)).collect::<Vec<_>>();
    let (from_parts, from_csv) = (strip(from_parts), strip(from_csv));
    assert_eq!(from_parts, from_csv);
    // H0 of all 90 cells: 89 finite bars and one essential class (threshold 20 spans the clumps).
    let all_h0: Vec<f64> = from_parts.iter().filter(|(s, d, _, _)| s == "all" && *d == 0).map(|r| r.3).collect();
    assert_eq!((all_h0.len(), all_h0.iter().filter(|d| d.is_infinite()).count()), (90, 1));
    let mut subsets: Vec<&str> = from_parts.iter().map(|r| r.0.as_str()).collect();
    subsets.sort();
    subsets.dedup();
    assert_eq!(subsets, ["T cell", "T cell+stroma", "T cell+tumour", "all", "stroma", "stroma+tumour", "tumour"]);
}

#[test]
fn a_directory_without_parquet_parts_is_named() {
    let scratch = Scratch::new();
    std::fs::create_dir(scratch.path().join("empty.parquet")).unwrap();
    let output = diagrams(&["--input", "empty.parquet", "--out", "d.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("empty.parquet: the file is empty; expected a Parquet file or a directory of *.parquet parts"), "{}", stderr(&output));
    assert!(!scratch.path().join("d.parquet").exists());
}

#[test]
fn an_h5ad_section_converts_with_anndata_and_gives_the_diagrams_of_its_cells() {
    let scratch = Scratch::new();
    let run_python = |args: &[&str]| Command::new(python()).args(args).current_dir(scratch.path()).output().expect("python starts");
    let writer = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/write_h5ad.py");
    let converter = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/h5ad_to_parquet.py");
    let (writer, converter) = (writer.to_str().unwrap(), converter.to_str().unwrap());
    let output = run_python(&[writer, "."]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = run_python(&[converter, "section.h5ad", "section.parquet", "--type-column", "cell_type", "--sample-column", "library_id"]);
    assert!(output.status.success(), "{}", stderr(&output));

    let common = ["--cell-types", "auto", "--max-dim", "1"];
    for (input, out) in [("section.parquet", "h5ad.parquet"), ("cells.csv", "csv.parquet")] {
        let output = diagrams(&[&["--input", input, "--out", out][..], &common].concat(), &scratch);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let from_h5ad = bars(&scratch, "h5ad.parquet");
    assert_eq!(from_h5ad, bars(&scratch, "csv.parquet"));
    // One diagram set per sample: 70 and 50 cells, so 70 and 50 H0 bars of all cells.
    for (sample, cells) in [("sample A", 70), ("sample B", 50)] {
        assert_eq!(from_h5ad.iter().filter(|r| r.0 == sample && r.1 == "all" && r.2 == 0).count(), cells, "{sample}");
    }

    // A wrong column or key is named with what the file has, and nothing is written.
    let output = run_python(&[converter, "section.h5ad", "bad.parquet", "--type-column", "celltype"]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("section.h5ad: obs has no column 'celltype' (columns present: cell_type, library_id); set --type-column"),
        "{}",
        stderr(&output)
    );
    let output = run_python(&[converter, "section.h5ad", "bad.parquet", "--type-column", "cell_type", "--spatial-key", "X_spatial"]);
    assert!(stderr(&output).contains("section.h5ad: obsm has no key 'X_spatial' (keys present: spatial); set --spatial-key"), "{}", stderr(&output));
    assert!(!scratch.path().join("bad.parquet").exists());
}
