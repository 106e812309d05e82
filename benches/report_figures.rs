//! Time to draw and encode each figure at the sizes a full sweep uses. Prints a table:
//! `cargo bench --bench report_figures`.

use std::hint::black_box;
use std::time::Instant;

use celltopo::report::*;

/// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG), so the bench needs no RNG crate.
fn uniform(count: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    (0..count)
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

fn time(name: &str, repeats: u32, mut figure: impl FnMut() -> Vec<u8>) {
    let bytes = figure().len();
    let start = Instant::now();
    for _ in 0..repeats {
        black_box(figure());
    }
    let per_call = start.elapsed().as_secs_f64() / f64::from(repeats);
    println!("| {name:48} | {:>9.1} | {:>9} |", per_call * 1e3, bytes);
}

fn main() {
    let half_width = 20.0;
    let x: Vec<f64> = uniform(200, 1).iter().map(|u| (u * 2.0 - 1.0) * half_width).collect();
    let y: Vec<f64> = uniform(200, 2).iter().map(|u| (u * 2.0 - 1.0) * half_width).collect();
    let types: Vec<u8> = (0..200).map(|i| u8::from(i >= 120)).collect();
    let snapshot = Snapshot { x: &x, y: &y, cell_type: &types, half_width, title: "t = 5·10⁶".into() };
    let values: Vec<String> = (1..=10).map(|i| format!("{:.2}", f64::from(i) * 0.025)).collect();
    let cells: Vec<Option<SheetCell>> =
        (0..100).map(|i| Some(SheetCell { snapshot: snapshot.clone(), label: Some(["i", "ii", "iii"][i % 3].into()) })).collect();
    let pairs: Vec<(u8, f64, f64)> = uniform(400, 3)
        .iter()
        .zip(uniform(400, 4))
        .enumerate()
        .map(|(i, (b, p))| ((i % 2) as u8, if i % 2 == 0 { 0.0 } else { b * 3.0 }, if i % 2 == 0 { p * 3.0 } else { b * 3.0 + p }))
        .collect();
    let image: Vec<f32> = uniform(2500, 5).iter().map(|&v| v as f32).collect();
    let grid: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.05).collect();
    let series: Vec<(String, Vec<f32>)> = (0..3).map(|s| (format!("series {s}"), uniform(200, 6 + s).iter().map(|&v| v as f32).collect())).collect();
    let points: Vec<[f32; 2]> = uniform(2000, 9).chunks(2).map(|p| [p[0] as f32, p[1] as f32]).collect();
    let phases: Vec<String> = (0..1000).map(|i| ["i", "ii", "iii", "iv", "v", "vi", "vii"][i % 7].to_string()).collect();
    let groups: Vec<String> = ["H0 blue", "H0 orange", "H0 both", "H1 blue", "H1 orange", "H1 both"].map(String::from).into();
    let bars = vec![("ours".to_string(), uniform(6, 10)), ("paper".to_string(), uniform(6, 11))];
    let matrix: Vec<Vec<u64>> = (0..15).map(|r| (0..15).map(|c| if r == c { 50 } else { (r * c % 4) as u64 }).collect()).collect();
    let classes: Vec<String> = (1..=15).map(|i| format!("{i}")).collect();
    let frames: Vec<Snapshot> = (0..8).map(|_| snapshot.clone()).collect();

    println!("| figure                                           | ms / call | PNG bytes |");
    println!("|--------------------------------------------------|-----------|-----------|");
    time("snapshot_png, 200 cells, 400 px", 20, || snapshot_png(&snapshot, 400).unwrap());
    time("contact_sheet_png, 10 × 10 × 200 cells, 160 px", 3, || contact_sheet_png(&values, &values, PHASE_DIAGRAM_AXES, &cells, "J_BO = 0.1", 160).unwrap());
    time("strip_png, 8 frames, 160 px", 10, || strip_png(&frames, 160, "time lapse").unwrap());
    time("animation_png, 8 frames, 300 px", 5, || animation_png(&frames, 300, 400).unwrap());
    time("diagram_png, 400 pairs", 20, || diagram_png(&pairs, 4.0, "diagram").unwrap());
    time("heatmap_png, 50 × 50", 20, || heatmap_png(&image, 50, 50, "H1 image", "birth", "persistence").unwrap());
    time("curves_png, 3 × 200 points", 20, || curves_png(&grid, &series, "RDF", "r").unwrap());
    time("scatter_png, 1000 points, 7 phases", 20, || scatter_png(&points, ColourBy::Categorical(phases.clone()), "UMAP").unwrap());
    time("bar_chart_png, 6 groups × 2", 20, || bar_chart_png(&groups, &bars, "accuracy", "accuracy").unwrap());
    time("confusion_png, 15 × 15", 20, || confusion_png(&matrix, &classes, &classes, "confusion").unwrap());
}
