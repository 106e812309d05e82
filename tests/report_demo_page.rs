//! A demo report page with every figure family, drawn from synthetic data: every image the page
//! references exists, decodes and is not blank.
//!
//! To look at it: `REPORT_DEMO_DIR=/tmp/report_demo cargo test --test main report_demo_page`, then
//! open /tmp/report_demo/index.html (by default it goes to a temporary folder).

use std::f64::consts::TAU;
use std::path::Path;

use celltopo::report::html::{Block, Figure, Page, Section, Table};
use celltopo::report::*;

/// A small deterministic generator (64-bit LCG) so the demo needs no random-number crate.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 200 cells, 60 % blue: blue in a central clump of radius `spread`, orange around it, or all
/// uniformly mixed when `spread` is `None`.
fn configuration(seed: u64, half_width: f64, spread: Option<f64>) -> (Vec<f64>, Vec<f64>, Vec<u8>) {
    let mut rng = Lcg(seed);
    let (mut x, mut y, mut types) = (vec![], vec![], vec![]);
    for i in 0..200 {
        let cell_type = u8::from(i >= 120);
        let (px, py) = match spread {
            None => ((rng.next() * 2.0 - 1.0) * half_width, (rng.next() * 2.0 - 1.0) * half_width),
            Some(spread) => {
                let angle = rng.next() * TAU;
                let radius = if cell_type == 0 { spread * rng.next().sqrt() } else { spread + 0.8 + 2.5 * rng.next() };
                (radius * angle.cos(), radius * angle.sin())
            }
        };
        x.push(px);
        y.push(py);
        types.push(cell_type);
    }
    (x, y, types)
}

fn write_demo(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out.join("figures"))?;
    let write = |name: &str, png: Vec<u8>| -> std::io::Result<Figure> {
        std::fs::write(out.join("figures").join(name), png)?;
        Ok(Figure { path: format!("figures/{name}"), alt: name.to_string(), caption: name.to_string() })
    };
    let half_width = 10.0;

    // Contact sheet: 3 × 4 grid, one missing cell.
    let rows: Vec<String> = ["0.25", "0.1", "0.01"].map(String::from).into();
    let cols: Vec<String> = ["0.01", "0.05", "0.1", "0.25"].map(String::from).into();
    let configurations: Vec<_> = (0..12).map(|i| configuration(i, half_width, if i % 3 == 0 { None } else { Some(4.0 + (i % 4) as f64) })).collect();
    let labels = ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii"];
    let cells: Vec<Option<SheetCell>> = configurations
        .iter()
        .enumerate()
        .map(|(i, (x, y, t))| {
            (i != 7).then(|| SheetCell { snapshot: Snapshot { x, y, cell_type: t, half_width, title: String::new() }, label: Some(labels[i].to_string()) })
        })
        .collect();
    let sheet = write("contact_sheet.png", contact_sheet_png(&rows, &cols, PHASE_DIAGRAM_AXES, &cells, "Final snapshots, J_BO = 0.05", 160)?)?;

    let (x, y, t) = &configurations[1];
    let single = write("snapshot.png", snapshot_png(&Snapshot { x, y, cell_type: t, half_width, title: "J_BB = 0.25, J_OO = 0.05".into() }, 400)?)?;

    let spreads = [None, Some(8.0), Some(6.0), Some(5.0), Some(4.5)];
    let frame_titles = ["t = 0", "t = 10³", "t = 10⁴", "t = 10⁵", "t = 10⁶"];
    let frame_data: Vec<_> = spreads.iter().map(|spread| configuration(3, half_width, *spread)).collect();
    let frames: Vec<Snapshot> =
        frame_data.iter().zip(frame_titles).map(|((x, y, t), title)| Snapshot { x, y, cell_type: t, half_width, title: title.to_string() }).collect();
    let strip = write("strip.png", strip_png(&frames, 160, "Time lapse (log-spaced)")?)?;
    let animation = write("time_lapse_animated.png", animation_png(&frames, 300, 400)?)?;

    let mut rng = Lcg(42);
    let mut pairs: Vec<(u8, f64, f64)> = (0..60).map(|_| (0, 0.0, 0.3 + 1.2 * rng.next())).collect();
    pairs.push((0, 0.0, f64::INFINITY));
    pairs.extend((0..25).map(|_| {
        let birth = 0.8 + 1.5 * rng.next();
        (1, birth, birth + 0.1 + 0.8 * rng.next())
    }));
    let diagram = write("diagram.png", diagram_png(&pairs, 4.0, "Persistence diagram, both types")?)?;

    let (image_rows, image_cols) = (20, 20);
    let image: Vec<f32> = (0..image_rows * image_cols)
        .map(|i| {
            let (r, c) = ((i / image_cols) as f32, (i % image_cols) as f32);
            (-((c - 8.0).powi(2) + (r - 4.0).powi(2)) / 12.0).exp()
        })
        .collect();
    let heatmap = write("h1_image.png", heatmap_png(&image, image_rows, image_cols, "H1 persistence image", "birth (pixel)", "persistence (pixel)")?)?;

    let grid: Vec<f64> = (0..100).map(|i| i as f64 * 0.05).collect();
    let rdf = |shift: f64| {
        grid.iter().map(|&r| (1.0 + 2.0 * (-(r - 1.0 - shift).powi(2) / 0.05).exp()) as f32 * (1.0 - (-r * 3.0).exp() as f32)).collect::<Vec<f32>>()
    };
    let curves = write(
        "rdf.png",
        curves_png(
            &grid,
            &[("blue–blue".into(), rdf(0.0)), ("orange–orange".into(), rdf(0.2)), ("blue–orange".into(), rdf(0.5))],
            "Radial distribution functions",
            "r",
        )?,
    )?;

    let phases = ["i", "ii", "iii", "iv", "v", "vi"];
    let mut points = vec![];
    let mut point_labels = vec![];
    let mut jbb = vec![];
    for (p, phase) in phases.iter().enumerate() {
        let centre = (p as f64 * TAU / 6.0).sin_cos();
        for _ in 0..40 {
            points.push([(4.0 * centre.0 + rng.next() - 0.5) as f32, (4.0 * centre.1 + rng.next() - 0.5) as f32]);
            point_labels.push(phase.to_string());
            jbb.push(p as f64 * 0.05 + 0.02 * rng.next());
        }
    }
    let umap_phase = write("umap_phase.png", scatter_png(&points, ColourBy::Categorical(point_labels), "UMAP, H0 both, by phase")?)?;
    let umap_jbb = write("umap_jbb.png", scatter_png(&points, ColourBy::Continuous(jbb, "J_BB".into()), "UMAP, H0 both, by J_BB")?)?;

    let groups: Vec<String> = ["H0 blue", "H0 orange", "H0 both", "H1 both", "H0+H1 both"].map(String::from).into();
    let bars = write(
        "accuracy.png",
        bar_chart_png(
            &groups,
            &[("ours".into(), vec![0.91, 0.84, 0.95, 0.71, 0.97]), ("paper".into(), vec![0.9, 0.86, f64::NAN, 0.7, 0.96])],
            "GMM accuracy on UMAP embeddings",
            "accuracy",
        )?,
    )?;

    let classes: Vec<String> = phases.iter().map(|s| s.to_string()).collect();
    let matrix: Vec<Vec<u64>> = (0..6).map(|r| (0..6).map(|c| if r == c { 30 + r as u64 } else { ((r * 7 + c * 3) % 5) as u64 }).collect()).collect();
    let confusion = write("confusion.png", confusion_png(&matrix, &classes, &classes, "Confusion matrix, H0 both, UMAP")?)?;

    let page = Page {
        title: "celltopo report — demo <synthetic data>".into(),
        intro: vec!["Every figure family drawn from synthetic data.".into()],
        sections: vec![
            Section { heading: "Phase diagram".into(), blocks: vec![Block::Figures(vec![sheet])] },
            Section { heading: "Representative simulation".into(), blocks: vec![Block::Figures(vec![single, diagram, heatmap, curves])] },
            Section { heading: "Time lapse".into(), blocks: vec![Block::Figures(vec![strip, animation])] },
            Section { heading: "Embeddings".into(), blocks: vec![Block::Figures(vec![umap_phase, umap_jbb])] },
            Section {
                heading: "Accuracy".into(),
                blocks: vec![
                    Block::Figures(vec![bars, confusion]),
                    Block::Table(Table {
                        caption: "Accuracy (ours / paper)".into(),
                        header_groups: vec![(String::new(), 1), ("B+O".into(), 2)],
                        header: vec!["feature".into(), "ours".into(), "paper".into()],
                        rows: vec![vec!["H0 both".into(), "0.95".into(), "—".into()]],
                    }),
                ],
            },
        ],
    };
    std::fs::write(out.join("index.html"), html::render(&page)?)?;
    Ok(())
}

#[test]
fn demo_page_references_only_images_that_exist_decode_and_are_not_blank() {
    let out = match std::env::var_os("REPORT_DEMO_DIR") {
        Some(dir) => std::path::PathBuf::from(dir),
        None => std::env::temp_dir().join(format!("celltopo_report_demo_{}", std::process::id())),
    };
    write_demo(&out).unwrap();
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    let sources: Vec<&str> = page.split("<img src=\"").skip(1).map(|rest| &rest[..rest.find('"').unwrap()]).collect();
    assert_eq!(sources.len(), 11, "one image per figure");
    for source in sources {
        let bytes = std::fs::read(out.join(source)).unwrap_or_else(|e| panic!("{source}: {e}"));
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut rgb).unwrap();
        let first = &rgb[..3];
        assert!(rgb.chunks_exact(3).any(|pixel| pixel != first), "{source} is blank");
    }
    if std::env::var_os("REPORT_DEMO_DIR").is_none() {
        std::fs::remove_dir_all(&out).unwrap();
    }
}
