//! The stage binaries on their own, as Snakemake, a SLURM array or a user with their own data
//! would call them: explicit paths, flags, clear errors.

use std::process::Command;
use std::sync::Arc;

use arrow_array::{RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};

use crate::common::{Scratch, deterministic_files, stderr};
use celltopo::table::Table;

fn run(binary: &str, args: &[&str], scratch: &Scratch) -> std::process::Output {
    Command::new(binary).args(args).current_dir(scratch.path()).output().expect("the stage starts")
}

fn ok(binary: &str, args: &[&str], scratch: &Scratch) {
    let output = run(binary, args, scratch);
    assert!(output.status.success(), "{binary} {args:?}: {}", stderr(&output));
}

#[test]
fn the_per_simulation_stages_chain_on_their_own() {
    let scratch = Scratch::new();
    let simulate = env!("CARGO_BIN_EXE_simulate");
    ok(
        simulate,
        &[
            "--n-cells",
            "30",
            "--half-width",
            "6",
            "--j-bb",
            "0.25",
            "--steps",
            "2000",
            "--snapshot-every",
            "1000",
            "--seed",
            "5",
            "--out",
            "sim.parquet",
            "--png",
            "sim.png",
        ],
        &scratch,
    );
    ok(env!("CARGO_BIN_EXE_diagrams"), &["--input", "sim.parquet", "--frame", "final", "--out", "d.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_images"), &["--input", "d.parquet", "--out", "i.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_curves"), &["--input", "d.parquet", "--kind", "betti", "--out", "c.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_orderparams"), &["--input", "sim.parquet", "--frame", "final", "--out", "o.parquet"], &scratch);
    // A dimension no diagram has (an all-zero block) or one given twice (two columns `h0`).
    for (binary, dims) in [(env!("CARGO_BIN_EXE_images"), "7"), (env!("CARGO_BIN_EXE_curves"), "0,0")] {
        let output = run(binary, &["--input", "d.parquet", "--dims", dims, "--out", "bad.parquet"], &scratch);
        assert!(stderr(&output).contains("allowed distinct homology dimensions among 0 and 1"), "{}", stderr(&output));
        assert!(!scratch.path().join("bad.parquet").exists());
    }

    let positions = Table::read(&scratch.path().join("sim.parquet")).unwrap();
    // Frames at steps 0, 1000 and 2000, 30 cells each; 60 % blue by the largest-remainder rule.
    assert_eq!(positions.num_rows(), 3 * 30);
    assert_eq!(positions.u64_column("cell_type").unwrap().iter().filter(|&&t| t == 0).count(), 3 * 18);

    // H0 of all 30 cells in a 12 × 12 box with threshold 20: every cell is a component at 0 and
    // all merge below 20 (the box diagonal is 17), so 29 finite bars and one infinite.
    let diagrams = Table::read(&scratch.path().join("d.parquet")).unwrap();
    let (subset, dim, death) = (diagrams.string_column("subset").unwrap(), diagrams.u64_column("dim").unwrap(), diagrams.f64_column("death").unwrap());
    let h0_all: Vec<f64> = (0..diagrams.num_rows()).filter(|&r| subset[r] == "all" && dim[r] == 0).map(|r| death[r]).collect();
    assert_eq!(h0_all.len(), 30);
    assert_eq!(h0_all.iter().filter(|d| d.is_infinite()).count(), 1);
    assert_eq!(diagrams.u64_column("step").unwrap().iter().max(), Some(&2000), "--frame final keeps the last frame only");

    let images = Table::read(&scratch.path().join("i.parquet")).unwrap();
    assert_eq!(images.string_column("subset").unwrap(), ["all", "blue", "orange"]);
    assert_eq!(images.vector_column("h1").unwrap().0, 200 * 100);
    // Betti-0 curve at t = 0: all 30 bars are alive ([0, d) with d > 0), normalised by 30 bars.
    let curves = Table::read(&scratch.path().join("c.parquet")).unwrap();
    let (width, h0) = curves.vector_column("h0").unwrap();
    assert_eq!(width, 200);
    assert_eq!(h0[0], 1.0);
    let op = Table::read(&scratch.path().join("o.parquet")).unwrap();
    assert_eq!((op.vector_column("rdf").unwrap().0, op.vector_column("adf").unwrap().0), (200, 100));

    let png = std::fs::read(scratch.path().join("sim.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn csv_positions_from_microscopy_work_and_bad_rows_are_named() {
    let scratch = Scratch::new();
    let diagrams = env!("CARGO_BIN_EXE_diagrams");
    scratch.write("cells.csv", "x,y,cell_type\n0,0,blue\n1,0,blue\n0,1,orange\n1,1,orange\n");
    ok(diagrams, &["--input", "cells.csv", "--out", "d.parquet"], &scratch);
    let table = Table::read(&scratch.path().join("d.parquet")).unwrap();
    // The unit square: 4 components merging at 1, and one loop born at 1 dying at √2.
    let (dim, birth, death) = (table.u64_column("dim").unwrap(), table.f64_column("birth").unwrap(), table.f64_column("death").unwrap());
    let loops: Vec<(f64, f64)> = (0..table.num_rows()).filter(|&r| dim[r] == 1).map(|r| (birth[r], death[r])).collect();
    assert_eq!(loops.len(), 1, "only the 'all' subset has a loop");
    assert!((loops[0].0 - 1.0).abs() < 1e-12 && (loops[0].1 - 2f64.sqrt()).abs() < 1e-12, "{loops:?}");

    scratch.write("bad.csv", "x,y,cell_type\n0,0,blue\n1,0,green\n");
    let output = run(diagrams, &["--input", "bad.csv", "--out", "bad.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("bad.csv: column `cell_type`, row 1: unknown cell type \"green\""), "{}", stderr(&output));
    assert!(!scratch.path().join("bad.parquet").exists(), "no partial output");
}

#[test]
fn diagrams_method_planar_writes_the_dense_diagrams_and_refuses_the_torus() {
    let scratch = Scratch::new();
    let diagrams = env!("CARGO_BIN_EXE_diagrams");
    // A 3 × 3 lattice of both types, two points that coincide, and a ring of twelve orange
    // cells around it (an H1 class of the orange cells and of all of them).
    let mut csv = String::from("x,y,cell_type\n");
    for i in 0..9 {
        csv.push_str(&format!("{},{},{}\n", i % 3, i / 3, if i % 2 == 0 { "blue" } else { "orange" }));
    }
    csv.push_str("0,0,orange\n");
    for k in 0..12 {
        let angle = std::f64::consts::TAU * k as f64 / 12.0;
        csv.push_str(&format!("{},{},orange\n", 1.0 + 6.0 * angle.cos(), 1.0 + 6.0 * angle.sin()));
    }
    scratch.write("cells.csv", &csv);
    for method in ["dense", "planar", "reduced"] {
        ok(diagrams, &["--input", "cells.csv", "--method", method, "--out", &format!("{method}.parquet")], &scratch);
    }
    // The same rows (the footers differ: each records its method).
    let rows = |name: &str| {
        let t = Table::read(&scratch.path().join(name)).unwrap();
        let (subset, dim, birth, death) =
            (t.string_column("subset").unwrap(), t.u64_column("dim").unwrap(), t.f64_column("birth").unwrap(), t.f64_column("death").unwrap());
        (0..t.num_rows()).map(|r| (subset[r].clone(), dim[r], birth[r].to_bits(), death[r].to_bits())).collect::<Vec<_>>()
    };
    let planar = rows("planar.parquet");
    assert_eq!(planar, rows("dense.parquet"));
    assert_eq!(planar, rows("reduced.parquet"));
    assert_eq!(planar.iter().filter(|(subset, dim, _, _)| subset == "all" && *dim == 0).count(), 21, "21 positions, the duplicate leaves no bar");
    // The ring: twelve chords of 2·6·sin(π/12) = 3.106 close it; it dies when triangles of
    // the ring's points cover its centre.
    let ring = planar.iter().filter(|(subset, dim, _, _)| subset == "orange" && *dim == 1).map(|r| f64::from_bits(r.2)).collect::<Vec<_>>();
    assert!(ring.iter().any(|&birth| (birth - 12.0 * (std::f64::consts::PI / 12.0).sin()).abs() < 1e-9), "{ring:?}");
    let output = run(diagrams, &["--input", "cells.csv", "--method", "planar", "--torus-half-width", "20", "--out", "torus.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("method planar does not support the torus metric; use method dense"), "{}", stderr(&output));
    assert!(!scratch.path().join("torus.parquet").exists(), "no partial output");
}

#[test]
fn diagrams_read_a_spatial_omics_table_by_its_own_column_and_type_names() {
    let scratch = Scratch::new();
    let diagrams = env!("CARGO_BIN_EXE_diagrams");
    // A unit square of two annotated types and one far cell of a third, under a platform's
    // column names; `auto` names the types from the data, sorted.
    scratch.write("cells.csv", "cell_id,x_centroid,y_centroid,celltype\n1,0,0,T cell\n2,1,0,T cell\n3,0,1,tumour\n4,1,1,tumour\n5,5,5,B cell\n");
    let args = ["--input", "cells.csv", "--x", "x_centroid", "--y", "y_centroid", "--type", "celltype", "--cell-types", "auto"];
    ok(diagrams, &[&args[..], &["--out", "d.parquet"]].concat(), &scratch);
    let table = Table::read(&scratch.path().join("d.parquet")).unwrap();
    let mut distinct = table.string_column("subset").unwrap();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct, ["B cell", "B cell+T cell", "B cell+tumour", "T cell", "T cell+tumour", "all", "tumour"]);
    // The two T cells are 1 apart: one bar ending at 1 and one essential class.
    let (subset, death) = (table.string_column("subset").unwrap(), table.f64_column("death").unwrap());
    let t_cells: Vec<f64> = (0..table.num_rows()).filter(|&r| subset[r] == "T cell").map(|r| death[r]).collect();
    assert_eq!(t_cells, [1.0, f64::INFINITY]);

    let output = run(diagrams, &["--input", "cells.csv", "--x", "xc", "--out", "bad.parquet"], &scratch);
    assert!(
        stderr(&output).contains("--x xc: cells.csv: column `xc` is missing (columns present: cell_id, x_centroid, y_centroid, celltype)"),
        "{}",
        stderr(&output)
    );
    scratch.write("plus.csv", "x,y,cell_type\n0,0,CD4+ T\n1,0,B\n");
    let output = run(diagrams, &["--input", "plus.csv", "--cell-types", "auto", "--out", "bad.parquet"], &scratch);
    assert!(stderr(&output).contains("cell type \"CD4+ T\" contains '+'"), "{}", stderr(&output));
    assert!(!scratch.path().join("bad.parquet").exists());
    // Types are u8 indices: 300 distinct names would wrap around (type 256 becoming type 0).
    let many: String = (0..300).map(|i| format!("{i},0,type{i}\n")).collect();
    scratch.write("many.csv", &format!("x,y,cell_type\n{many}"));
    let output = run(diagrams, &["--input", "many.csv", "--cell-types", "auto", "--max-dim", "0", "--out", "bad.parquet"], &scratch);
    assert!(stderr(&output).contains("many.csv: 300 cell types (the distinct names of column `cell_type`); at most 256 are allowed"), "{}", stderr(&output));
    assert!(!scratch.path().join("bad.parquet").exists());
}

#[test]
fn invalid_simulation_parameters_are_refused_before_any_work() {
    let scratch = Scratch::new();
    let output = run(env!("CARGO_BIN_EXE_simulate"), &["--fractions", "0.5,0.6", "--seed", "1", "--out", "x.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("`fractions` = [0.5, 0.6] (sum 1.1)"), "{}", stderr(&output));
    let output = run(env!("CARGO_BIN_EXE_simulate"), &["--adhesion", "0.1,0.2;0,0.1", "--seed", "1", "--out", "x.parquet"], &scratch);
    assert!(stderr(&output).contains("symmetric"), "{}", stderr(&output));
    assert!(!scratch.path().join("x.parquet").exists());
}

#[test]
fn the_phase_annotator_runs_on_a_microscopy_csv_and_refuses_bad_thresholds() {
    let scratch = Scratch::new();
    // Two well-separated single-type clusters (3 × 3 hexagonal patches at spacing 1) in a
    // 20 × 20 box: both types aggregate, never touch each other → the paper's phase iv.
    let mut csv = String::from("x,y,cell_type\n");
    for (type_index, (cx, cy)) in [(0u8, (-5.0, -5.0)), (1u8, (5.0, 5.0))] {
        for row in 0..3 {
            for col in 0..3 {
                let x = cx + col as f64 + 0.5 * (row % 2) as f64;
                let y = cy + row as f64 * 3f64.sqrt() / 2.0;
                csv.push_str(&format!("{x},{y},{type_index}\n"));
            }
        }
    }
    scratch.write("cells.csv", &csv);
    let phases = env!("CARGO_BIN_EXE_phases");
    ok(phases, &["--input", "cells.csv", "--half-width", "10", "--out", "p.parquet"], &scratch);
    let table = Table::read(&scratch.path().join("p.parquet")).unwrap();
    assert_eq!(table.string_column("phase").unwrap(), ["iv"], "{:?}", table.string_column("reason").unwrap());
    assert_eq!(table.f64_column("heterotypic_fraction").unwrap(), [0.0]);

    // A third type is left out: the phase is the blue–orange pattern's, as the paper scores its
    // three-type runs. A green patch beside the orange one changes no measure.
    let green: String = (0..3).map(|k| format!("{},{},2\n", 5.0 + k as f64, 1.0)).collect();
    scratch.write("three.csv", &format!("{csv}{green}"));
    ok(phases, &["--input", "three.csv", "--half-width", "10", "--out", "p3.parquet"], &scratch);
    let three = Table::read(&scratch.path().join("p3.parquet")).unwrap();
    assert_eq!(three.string_column("phase").unwrap(), ["iv"]);
    for measure in ["heterotypic_fraction", "blue_clustered", "orange_clustered", "orange_domain_radius"] {
        assert_eq!(three.f64_column(measure).unwrap(), table.f64_column(measure).unwrap(), "{measure}");
    }

    scratch.write("t.yaml", "contact_distance: -1\n");
    let output = run(phases, &["--input", "cells.csv", "--half-width", "10", "--thresholds", "t.yaml", "--out", "q.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("contact_distance"), "{}", stderr(&output));
    assert!(!scratch.path().join("q.parquet").exists(), "no partial output");
    scratch.write("t.yaml", "contact_distanse: 1.2\n");
    let output = run(phases, &["--input", "cells.csv", "--half-width", "10", "--thresholds", "t.yaml", "--out", "q.parquet"], &scratch);
    assert!(stderr(&output).contains("unknown field `contact_distanse`"), "{}", stderr(&output));
    assert!(!stderr(&output).contains("<input>"), "the parser's placeholder, not the file: {}", stderr(&output));
    let output = run(phases, &["--input", "cells.csv", "--half-width=-1", "--out", "q.parquet"], &scratch);
    assert!(stderr(&output).contains("--half-width -1: allowed a finite half-width > 0"), "{}", stderr(&output));
    let output = run(phases, &["--input", "cells.csv", "--half-width", "10", "--starting-blue-share", "1.5", "--out", "q.parquet"], &scratch);
    assert!(stderr(&output).contains("starting_blue_share = 1.5 is out of range: allowed [0, 1]"), "{}", stderr(&output));
    assert!(!scratch.path().join("q.parquet").exists(), "no partial output");
}

#[test]
fn diagrams_written_by_polars_and_pyarrow_in_every_codec_read_with_only_dim_birth_death() {
    let scratch = Scratch::new();
    let codec = crate::common::python_script("write_foreign_diagrams.py", &[scratch.path().as_os_str()]);
    assert_eq!(codec.trim(), "ZSTD", "Polars' default codec");
    let images = env!("CARGO_BIN_EXE_images");
    ok(images, &["--input", "diagram.csv", "--out", "from_csv.parquet"], &scratch);
    let reference = Table::read(&scratch.path().join("from_csv.parquet")).unwrap();
    // The identifying columns the file lacks take their defaults.
    assert_eq!(reference.string_column("sim").unwrap(), ["diagram"], "sim: the file's stem");
    assert_eq!(reference.string_column("subset").unwrap(), ["all"]);
    assert_eq!(reference.u64_column("step").unwrap(), [0]);
    for name in ["polars_default", "pyarrow_gzip", "pyarrow_lz4", "pyarrow_brotli", "pyarrow_snappy", "pyarrow_none"] {
        let out = format!("{name}.images.parquet");
        ok(images, &["--input", &format!("{name}.parquet"), "--out", &out], &scratch);
        let table = Table::read(&scratch.path().join(&out)).unwrap();
        for column in ["h0", "h1"] {
            assert_eq!(table.vector_column(column).unwrap(), reference.vector_column(column).unwrap(), "{name}: {column} differs from the CSV's");
        }
    }
    // A wrong schema is named: the file, the column, what was found.
    scratch.write("words.csv", "dim,birth,death\n0,zero,1\n");
    let output = run(images, &["--input", "words.csv", "--out", "words.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("words.csv: column `birth` has type Utf8, expected"), "{}", stderr(&output));
    scratch.write("nodeath.csv", "dim,birth\n0,0\n");
    let output = run(images, &["--input", "nodeath.csv", "--out", "nodeath.parquet"], &scratch);
    assert!(stderr(&output).contains("nodeath.csv: column `death` is missing (columns present: dim, birth)"), "{}", stderr(&output));
    // A bad pair is named with its file and diagram, not only its index within the diagram.
    scratch.write("nan.csv", "dim,birth,death\n0,0,1\n0,NaN,0.5\n");
    let output = run(images, &["--input", "nan.csv", "--out", "nan.parquet"], &scratch);
    assert!(stderr(&output).contains("nan.csv: sim \"nan\", step 0, subset \"all\", H0: invalid persistence pair"), "{}", stderr(&output));
    // An empty cell is a null, named by its row (it used to turn the column into text).
    scratch.write("blank.csv", "dim,birth,death\n0,0,1\n0,,0.5\n");
    let output = run(images, &["--input", "blank.csv", "--out", "blank.parquet"], &scratch);
    assert!(stderr(&output).contains("blank.csv: column `birth`, row 1: null"), "{}", stderr(&output));
}

#[test]
fn files_written_by_polars_go_through_embed_cluster_score_svm_as_scipy_and_sklearn_would() {
    let scratch = Scratch::new();
    let fixture_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/standalone/embedding.json");
    crate::common::python_script("write_foreign_embedding.py", &[fixture_path.as_os_str(), scratch.path().as_os_str()]);
    let fixture: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&fixture_path).unwrap()).unwrap();
    let sims: Vec<String> = fixture["sims"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
    let expected: Vec<u64> = fixture["clusters_k3"].as_array().unwrap().iter().map(|c| c.as_u64().unwrap()).collect();
    let cluster = env!("CARGO_BIN_EXE_cluster");

    let clusters_of = |path: &str| -> Vec<u64> {
        let table = Table::read(&scratch.path().join(path)).unwrap();
        assert_eq!(table.string_column("sim").unwrap(), sims, "{path}: rows in input order");
        table.u64_column("cluster").unwrap()
    };
    ok(cluster, &["--input", "embedding.parquet", "--k", "3", "--out", "c.parquet"], &scratch);
    assert_eq!(clusters_of("c.parquet"), expected, "scipy's fcluster(linkage(X, 'ward'), 3, 'maxclust')");
    let footer = Table::read(&scratch.path().join("c.parquet")).unwrap().metadata;
    let ours: Vec<[f64; 4]> = serde_json::from_str(&footer["celltopo.linkage"]).unwrap();
    let scipy: Vec<Vec<f64>> = serde_json::from_value(fixture["linkage"].clone()).unwrap();
    assert_eq!(ours.len(), scipy.len());
    for (a, b) in ours.iter().zip(&scipy) {
        assert_eq!((a[0], a[1], a[3]), (b[0], b[1], b[3]), "merge {a:?} vs scipy {b:?}");
        assert!((a[2] - b[2]).abs() <= 1e-9 * b[2].max(1.0), "height {} vs scipy {}", a[2], b[2]);
    }
    // Other column names and a variable-length List of Float32 give the same clustering.
    ok(cluster, &["--input", "embedding_list.parquet", "--id", "name", "--column", "vec", "--k", "3", "--out", "c2.parquet"], &scratch);
    assert_eq!(clusters_of("c2.parquet"), expected);
    // With labels, K defaults to their number of phases (3).
    ok(cluster, &["--input", "embedding.parquet", "--labels", "labels.parquet", "--out", "c3.parquet"], &scratch);
    assert_eq!(clusters_of("c3.parquet"), expected);

    // embed → cluster: no reduction keeps the vectors; PCA to all 5 dimensions is a rotation of
    // the centred data, which leaves Ward's distances and so scipy's clustering unchanged.
    let embed = env!("CARGO_BIN_EXE_embed");
    ok(embed, &["--input", "embedding.parquet", "--method", "none", "--out", "e_none.parquet"], &scratch);
    let raw = Table::read(&scratch.path().join("embedding.parquet")).unwrap().vector_column("embedding").unwrap();
    assert_eq!(Table::read(&scratch.path().join("e_none.parquet")).unwrap().vector_column("embedding").unwrap(), raw);
    ok(embed, &["--input", "embedding_list.parquet", "--id", "name", "--columns", "vec", "--method", "pca", "--dims", "5", "--out", "e_pca.parquet"], &scratch);
    ok(cluster, &["--input", "e_pca.parquet", "--k", "3", "--out", "c_pca.parquet"], &scratch);
    assert_eq!(clusters_of("c_pca.parquet"), expected, "Ward after a full-rank PCA");

    ok(env!("CARGO_BIN_EXE_score"), &["--clusters", "c.parquet", "--labels", "labels.parquet", "--out", "s.parquet"], &scratch);
    let score = Table::read(&scratch.path().join("s.parquet")).unwrap();
    assert_eq!(score.u64_column("n_scored").unwrap(), [54], "the 6 unlabelled rows are not scored");
    assert_eq!(score.string_column("cluster_on").unwrap(), ["all"], "unlabelled rows were clustered");
    for (ours, sklearn) in [("ari", "ari_k3"), ("nmi", "nmi_k3")] {
        let (a, b) = (score.f64_column(ours).unwrap()[0], fixture[sklearn].as_f64().unwrap());
        assert!((a - b).abs() < 1e-12, "{ours}: ours {a}, sklearn {b}");
    }

    // The SVM, leave-one-out (54 folds for the 54 labelled rows), against scikit-learn's SVC.
    ok(
        env!("CARGO_BIN_EXE_svm"),
        &["--input", "embedding.parquet", "--labels", "labels.parquet", "--folds", "54", "--adjacent", "ii-iv", "--out", "svm.parquet"],
        &scratch,
    );
    let svm = Table::read(&scratch.path().join("svm.parquet")).unwrap();
    let (c, strict, lenient) = (svm.f64_column("c").unwrap(), svm.f64_column("strict_accuracy").unwrap(), svm.f64_column("lenient_accuracy").unwrap());
    assert_eq!(c, [0.5, 1.0, 2.0], "the paper's C values by default");
    for (r, c) in c.iter().enumerate() {
        let reference = &fixture["svm_leave_one_out"][format!("{c:.1}")];
        assert!((strict[r] - reference["strict"].as_f64().unwrap()).abs() < 1e-12, "C = {c}: strict {} vs sklearn {}", strict[r], reference["strict"]);
        assert!((lenient[r] - reference["lenient"].as_f64().unwrap()).abs() < 1e-12, "C = {c}: lenient {} vs sklearn {}", lenient[r], reference["lenient"]);
    }

    let output = run(cluster, &["--input", "words.parquet", "--k", "3", "--out", "bad.parquet"], &scratch);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("words.parquet: column `embedding` has type LargeUtf8, expected a FixedSizeList or List"), "{}", stderr(&output));
    let output = run(cluster, &["--input", "embedding.parquet", "--id", "name", "--k", "3", "--out", "bad.parquet"], &scratch);
    assert!(stderr(&output).contains("column `name` is missing"), "{}", stderr(&output));
    assert!(!scratch.path().join("bad.parquet").exists(), "no partial output");
}

#[test]
fn report_from_files_and_from_a_store_equals_the_report_of_the_run() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", crate::common::SMALL);
    scratch.ok(&["run", "--no-progress"]);
    let by_run = deterministic_files(&scratch.path().join("data/pipelines/pipeline/report"));
    assert!(by_run.contains_key("index.html") && by_run.len() > 10, "{:?}", by_run.keys());

    // The report task's own record says which files and parameters made it: give the same to
    // the binary, by flags.
    let record = std::fs::read_dir(scratch.path().join("data/objects"))
        .unwrap()
        .flat_map(|shard| std::fs::read_dir(shard.unwrap().path()).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "json") && !path.to_string_lossy().ends_with(".run.json"))
        .map(|path| serde_json::from_slice::<serde_json::Value>(&std::fs::read(path).unwrap()).unwrap())
        .find(|record| record["preimage"]["stage"] == "report")
        .expect("a report record");
    let params = &record["preimage"]["params"];
    let mut args: Vec<String> = Vec::new();
    for input in record["preimage"]["inputs"].as_array().unwrap() {
        let key = input["key"].as_str().unwrap();
        args.push(format!("--{}", input["role"].as_str().unwrap()));
        args.push(format!("data/objects/{}/{key}.parquet", &key[..2]));
    }
    let representatives: Vec<&str> = params["representatives"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(!representatives.is_empty());
    args.extend(["--representatives".into(), representatives.join(","), "--max-eps".into(), params["max_eps"].to_string()]);
    args.extend(["--name".into(), params["pipeline"].as_str().unwrap().into(), "--table".into(), "report.parquet".into(), "--out".into(), "from-files".into()]);
    let report = env!("CARGO_BIN_EXE_report");
    ok(report, &args.iter().map(String::as_str).collect::<Vec<_>>(), &scratch);
    let from_files = deterministic_files(&scratch.path().join("from-files"));
    assert_eq!(from_files.keys().collect::<Vec<_>>(), by_run.keys().collect::<Vec<_>>());
    assert!(from_files == by_run, "the same inputs and parameters give another page");
    assert!(Table::read(&scratch.path().join("report.parquet")).unwrap().num_rows() == by_run.len());

    ok(report, &["--store", "data", "--pipeline", "pipeline.yaml", "--out", "from-store"], &scratch);
    assert!(deterministic_files(&scratch.path().join("from-store")) == by_run);

    // A store without the run: a clear error naming what to do, and no folder.
    std::fs::create_dir(scratch.path().join("empty")).unwrap();
    let refused = run(report, &["--store", "empty", "--pipeline", "pipeline.yaml", "--out", "nothing"], &scratch);
    assert!(!refused.status.success());
    assert!(stderr(&refused).contains("is not in the store; run `celltopo run pipeline.yaml` first"), "{}", stderr(&refused));
    assert!(!scratch.path().join("nothing").exists());
    // From files, the catalog is required.
    let refused = run(report, &["--positions", "x.parquet", "--out", "nothing"], &scratch);
    assert!(!refused.status.success() && stderr(&refused).contains("--catalog"), "{}", stderr(&refused));
}

#[test]
fn an_empty_input_file_is_named_as_empty() {
    let scratch = Scratch::new();
    scratch.write("empty.csv", "");
    scratch.write("blank.csv", "\n  \n");
    scratch.write("empty.parquet", "");
    for (binary, input) in
        [(env!("CARGO_BIN_EXE_diagrams"), "empty.csv"), (env!("CARGO_BIN_EXE_diagrams"), "blank.csv"), (env!("CARGO_BIN_EXE_images"), "empty.parquet")]
    {
        let output = run(binary, &["--input", input, "--out", "out.parquet"], &scratch);
        assert!(!output.status.success(), "{input} accepted");
        let expected = if input.ends_with(".csv") { "expected a CSV file with a header row" } else { "expected a Parquet file" };
        assert!(stderr(&output).contains(&format!("{input}: the file is empty; {expected}")), "{input}: {}", stderr(&output));
        assert!(!scratch.path().join("out.parquet").exists());
    }
}

#[test]
fn a_cell_type_index_without_a_name_is_refused_not_invented_or_dropped() {
    let scratch = Scratch::new();
    // Types 0..=2 (three types) with the default two names; then a 1-based file (1, 2).
    scratch.write("three.csv", "x,y,cell_type\n0,0,0\n1,0,1\n0,1,2\n");
    let diagrams = run(env!("CARGO_BIN_EXE_diagrams"), &["--input", "three.csv", "--out", "d.parquet"], &scratch);
    assert!(!diagrams.status.success(), "a third type was invented");
    assert!(
        stderr(&diagrams).contains("three.csv: column `cell_type` holds 2, but --cell-types names 2 types (blue,orange); allowed 0 ..= 1"),
        "{}",
        stderr(&diagrams)
    );
    let orderparams = run(env!("CARGO_BIN_EXE_orderparams"), &["--input", "three.csv", "--out", "o.parquet"], &scratch);
    assert!(!orderparams.status.success(), "the third type's cell was left out");
    assert!(stderr(&orderparams).contains("holds 2; with --types 2 allowed 0 ..= 1 (raise --types)"), "{}", stderr(&orderparams));
    assert!(!scratch.path().join("d.parquet").exists() && !scratch.path().join("o.parquet").exists());
    // Naming the third type (or raising --types) is the way through.
    ok(env!("CARGO_BIN_EXE_diagrams"), &["--input", "three.csv", "--cell-types", "a,b,c", "--out", "d.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_orderparams"), &["--input", "three.csv", "--types", "3", "--out", "o.parquet"], &scratch);
    let subsets: std::collections::BTreeSet<String> =
        Table::read(&scratch.path().join("d.parquet")).unwrap().string_column("subset").unwrap().into_iter().collect();
    assert!(subsets.contains("c") && subsets.contains("all"), "{subsets:?}");
}

#[test]
fn the_svm_on_labels_of_one_phase_says_it_is_not_applicable_and_writes_its_table() {
    let scratch = Scratch::new();
    let sims = six_sims();
    write_one_dimensional_embedding(&scratch, "embedding.parquet", &sims, (0..6).map(|i| i as f32).collect());
    scratch.write("labels.csv", &format!("sim,phase\n{}\n", sims.iter().map(|s| format!("{s},sorted")).collect::<Vec<_>>().join("\n")));
    let output = run(env!("CARGO_BIN_EXE_svm"), &["--input", "embedding.parquet", "--labels", "labels.csv", "--folds", "3", "--out", "svm.parquet"], &scratch);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).contains("not applicable to these labels: all 6 labelled simulations are phase sorted"), "{}", stderr(&output));
    let svm = Table::read(&scratch.path().join("svm.parquet")).unwrap();
    assert_eq!(svm.nullable_f64_column("lenient_accuracy").unwrap(), [None, None, None]);
}

#[test]
fn user_tables_with_blanks_repeats_misspellings_and_bad_numbers_are_read_as_documented_or_refused_by_name() {
    let scratch = Scratch::new();
    let sims = six_sims();
    write_one_dimensional_embedding(&scratch, "embedding.parquet", &sims, vec![0.0, 0.1, 5.0, 5.1, 5.2, 5.3]);
    write_one_dimensional_embedding(&scratch, "nan.parquet", &sims, vec![0.0, 0.1, 5.0, f32::NAN, 5.2, 5.3]);
    scratch.write("clusters.csv", "sim,cluster\ns0,1\ns1,1\ns2,2\ns3,2\ns4,2\ns5,2\n");
    // s4's phase is an empty cell, as pandas writes NaN: unlabelled, not a phase "".
    scratch.write("labels.csv", "sim,phase\ns0,a\ns1,a\ns2,b\ns3,b\ns4,\ns5,b\n");
    let (score, svm, cluster) = (env!("CARGO_BIN_EXE_score"), env!("CARGO_BIN_EXE_svm"), env!("CARGO_BIN_EXE_cluster"));
    ok(score, &["--clusters", "clusters.csv", "--labels", "labels.csv", "--out", "s.parquet"], &scratch);
    let table = Table::read(&scratch.path().join("s.parquet")).unwrap();
    // Hand count: clusters {s0, s1} and {s2 … s5} hold phases a and b exactly.
    assert_eq!((table.u64_column("n_scored").unwrap(), table.u64_column("n_phases").unwrap()), (vec![5], vec![2]));
    assert_eq!(table.f64_column("accuracy").unwrap(), [1.0]);

    let refused = |binary: &str, args: &[&str], needle: &str| {
        let output = run(binary, args, &scratch);
        assert!(!output.status.success(), "{binary} {args:?} succeeded");
        assert!(stderr(&output).contains(needle), "{binary} {args:?}: {}", stderr(&output));
        assert!(!scratch.path().join("bad.parquet").exists(), "no partial output");
    };
    scratch.write("twice.csv", "sim,phase\ns0,a\ns1,a\ns2,b\ns0,b\n");
    refused(
        score,
        &["--clusters", "clusters.csv", "--labels", "twice.csv", "--out", "bad.parquet"],
        "twice.csv: column `sim`, row 3: simulation \"s0\" is listed twice: phase \"a\" at row 0, phase \"b\" here",
    );
    refused(
        svm,
        &["--input", "embedding.parquet", "--labels", "labels.csv", "--folds", "2", "--adjacent", "a-bb", "--out", "bad.parquet"],
        "adjacent phase \"bb\" is neither a phase of",
    );
    scratch.write("huge.csv", "sim,cluster\ns0,1\ns1,4294967297\n");
    refused(
        score,
        &["--clusters", "huge.csv", "--labels", "labels.csv", "--out", "bad.parquet"],
        "huge.csv: column `cluster`, row 1: 4294967297: allowed 0 ..= 4294967295",
    );
    refused(
        cluster,
        &["--input", "embedding.parquet", "--k", "7", "--out", "bad.parquet"],
        "clustering embedding.parquet: stage `cluster`: k = 7: allowed 1 ..= 6, the simulations clustered (on: all)",
    );
    refused(cluster, &["--input", "nan.parquet", "--k", "2", "--out", "bad.parquet"], "nan.parquet: column `embedding`, row 3: value 0 of the vector is NaN");
}

fn six_sims() -> Vec<String> {
    (0..6).map(|i| format!("s{i}")).collect()
}

/// An embedding table with one value per simulation, as `embed` writes it.
fn write_one_dimensional_embedding(scratch: &Scratch, name: &str, sims: &[String], values: Vec<f32>) {
    let schema = Schema::new(vec![
        Field::new("sim", DataType::Utf8, false),
        Field::new("embedding", DataType::FixedSizeList(Arc::new(Field::new("item", DataType::Float32, false)), 1), false),
    ]);
    let vectors = celltopo::table::vector_array(1, values).unwrap();
    let batch = RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(sims.to_vec())), Arc::new(vectors)]).unwrap();
    celltopo::table::write_parquet(&scratch.path().join(name), &batch, &Default::default()).unwrap();
}
