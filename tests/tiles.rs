//! A tissue section cut into windows (`diagrams --tile`), each window's features embedded and
//! clustered, and the clusters mapped back to space (`tilemap`): the section's two halves, made
//! different on purpose, come out as two clusters.

use std::fmt::Write as _;
use std::process::Command;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{Scratch, stderr};
use celltopo::table::Table;

fn run(binary: &str, args: &[&str], scratch: &Scratch) -> std::process::Output {
    Command::new(binary).args(args).current_dir(scratch.path()).output().expect("the binary starts")
}

fn ok(binary: &str, args: &[&str], scratch: &Scratch) {
    let output = run(binary, args, scratch);
    assert!(output.status.success(), "{binary} {args:?}: {}", stderr(&output));
}

/// A 40 × 40 section: the left half 1,600 cells of two types mixed uniformly, the right half
/// compact one-type clumps of 60 cells on a 6-unit lattice (an engulfment-free sorted pattern).
fn section() -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let types = ["T cell", "tumour"];
    let mut csv = String::from("x,y,celltype\n");
    for _ in 0..1600 {
        let (x, y) = (rng.random_range(0.0..20.0), rng.random_range(0.0..40.0));
        writeln!(csv, "{x},{y},{}", types[rng.random_range(0..2)]).unwrap();
    }
    for cx in [22.0, 28.0, 34.0] {
        for cy in [2.0, 8.0, 14.0, 20.0, 26.0, 32.0, 38.0] {
            let t = types[rng.random_range(0..2)];
            for _ in 0..60 {
                // A clump of radius about 1 (uniform in a disc).
                let (r, a) = (rng.random_range(0.0f64..1.0).sqrt() * 1.2, rng.random_range(0.0..std::f64::consts::TAU));
                writeln!(csv, "{},{},{t}", cx + r * a.cos(), cy + r * a.sin()).unwrap();
            }
        }
    }
    csv
}

#[test]
fn windows_of_a_section_cluster_by_pattern_and_map_back_to_space() {
    let scratch = Scratch::new();
    scratch.write("section.csv", &section());
    let diagrams = env!("CARGO_BIN_EXE_diagrams");
    let tiled = ["--input", "section.csv", "--type", "celltype", "--cell-types", "auto", "--subsets", "all", "--threshold", "5"];
    ok(diagrams, &[&tiled[..], &["--tile", "10", "--tile-min-cells", "100", "--out", "d.parquet"]].concat(), &scratch);
    ok(env!("CARGO_BIN_EXE_images"), &["--input", "d.parquet", "--max-eps", "5", "--out", "i.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_embed"), &["--input", "i.parquet", "--method", "pca", "--dims", "5", "--out", "e.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_cluster"), &["--input", "e.parquet", "--k", "2", "--out", "c.parquet"], &scratch);
    ok(
        env!("CARGO_BIN_EXE_tilemap"),
        &["--diagrams", "d.parquet", "--clusters", "c.parquet", "--positions", "section.csv", "--type", "celltype", "--cell-types", "auto", "--out", "map.png"],
        &scratch,
    );

    // The grid starts at the lowest cell: corners are that corner plus multiples of 10, and the
    // window names are their columns and rows.
    let d = Table::read(&scratch.path().join("d.parquet")).unwrap();
    let (sims, tile_x, tile_y) = (d.string_column("sim").unwrap(), d.f64_column("tile_x").unwrap(), d.f64_column("tile_y").unwrap());
    let (x0, y0) = (tile_x.iter().copied().fold(f64::INFINITY, f64::min), tile_y.iter().copied().fold(f64::INFINITY, f64::min));
    for row in 0..d.num_rows() {
        let (column, grid_row) = sims[row].trim_start_matches('@').split_once(',').expect("sim @column,row");
        assert_eq!(tile_x[row], x0 + column.parse::<f64>().unwrap() * 10.0, "{}", sims[row]);
        assert_eq!(tile_y[row], y0 + grid_row.parse::<f64>().unwrap() * 10.0, "{}", sims[row]);
    }
    // Windows of the mixed half (left of x = 20) in one cluster, the clumps' in the other.
    let c = Table::read(&scratch.path().join("c.parquet")).unwrap();
    let (window, cluster) = (c.string_column("sim").unwrap(), c.u64_column("cluster").unwrap());
    let corner_x = |sim: &str| tile_x[sims.iter().position(|s| s == sim).unwrap()];
    let left: Vec<u64> = (0..c.num_rows()).filter(|&r| corner_x(&window[r]) + 10.0 <= 20.0 + x0).map(|r| cluster[r]).collect();
    let right: Vec<u64> = (0..c.num_rows()).filter(|&r| corner_x(&window[r]) >= 20.0 + x0).map(|r| cluster[r]).collect();
    assert!(left.len() >= 6 && right.len() >= 6, "windows: {} mixed, {} clumped", left.len(), right.len());
    assert!(left.iter().all(|&k| k == left[0]) && right.iter().all(|&k| k == right[0]) && left[0] != right[0], "mixed {left:?}, clumped {right:?}");
    assert!(std::fs::read(scratch.path().join("map.png")).unwrap().starts_with(b"\x89PNG"));

    // One row per window is required, the torus is refused, and a bad side is named.
    ok(env!("CARGO_BIN_EXE_diagrams"), &[&tiled[..6], &["--tile", "10", "--out", "d3.parquet"]].concat(), &scratch);
    ok(env!("CARGO_BIN_EXE_images"), &["--input", "d3.parquet", "--max-eps", "5", "--out", "i3.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_embed"), &["--input", "i3.parquet", "--method", "pca", "--dims", "5", "--out", "e3.parquet"], &scratch);
    ok(env!("CARGO_BIN_EXE_cluster"), &["--input", "e3.parquet", "--k", "2", "--out", "c3.parquet"], &scratch);
    let output = run(env!("CARGO_BIN_EXE_tilemap"), &["--diagrams", "d3.parquet", "--clusters", "c3.parquet", "--out", "bad.png"], &scratch);
    assert!(stderr(&output).contains("has more than one row (one per subset?)"), "{}", stderr(&output));
    let output = run(diagrams, &[&tiled[..], &["--tile", "10", "--torus-half-width", "20", "--out", "bad.parquet"]].concat(), &scratch);
    assert!(stderr(&output).contains("--tile with --torus-half-width"), "{}", stderr(&output));
    let output = run(diagrams, &[&tiled[..], &["--tile", "0", "--out", "bad.parquet"]].concat(), &scratch);
    assert!(stderr(&output).contains("--tile 0: allowed a finite window side > 0"), "{}", stderr(&output));
    let output = run(env!("CARGO_BIN_EXE_tilemap"), &["--diagrams", "i.parquet", "--clusters", "c.parquet", "--out", "bad.png"], &scratch);
    assert!(!output.status.success());
    assert!(!scratch.path().join("bad.png").exists() && !scratch.path().join("bad.parquet").exists());
}
