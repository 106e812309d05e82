//! Figure functions: PNGs decode at the expected size, are not blank, show the expected colours
//! where the data put them, are byte-for-byte deterministic, and bad input is an error.

use celltopo::report::*;

struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Image {
    fn pixel(&self, x: u32, y: u32) -> (u8, u8, u8) {
        let i = ((y * self.width + x) * 3) as usize;
        (self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }
    fn contains(&self, colour: (u8, u8, u8)) -> bool {
        self.rgb.chunks_exact(3).any(|p| (p[0], p[1], p[2]) == colour)
    }
    fn count(&self, colour: (u8, u8, u8)) -> usize {
        self.rgb.chunks_exact(3).filter(|p| (p[0], p[1], p[2]) == colour).count()
    }
    /// Variance of the grey level over all pixels: 0 for a blank image.
    fn variance(&self) -> f64 {
        let grey: Vec<f64> = self.rgb.chunks_exact(3).map(|p| (f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])) / 3.0).collect();
        let mean = grey.iter().sum::<f64>() / grey.len() as f64;
        grey.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / grey.len() as f64
    }
}

fn decode(bytes: &[u8]) -> Image {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().expect("PNG header");
    let mut rgb = vec![0; reader.output_buffer_size().expect("buffer size")];
    let info = reader.next_frame(&mut rgb).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    rgb.truncate(info.buffer_size());
    Image { width: info.width, height: info.height, rgb }
}

fn assert_not_blank(image: &Image) {
    assert!(image.variance() > 10.0, "image looks blank (grey variance {})", image.variance());
}

const BLUE: (u8, u8, u8) = (0x1f, 0x77, 0xb4);
const DARK_ORANGE: (u8, u8, u8) = (0xff, 0x8c, 0x00);
const WHITE: (u8, u8, u8) = (255, 255, 255);

fn snapshot<'a>(x: &'a [f64], y: &'a [f64], cell_type: &'a [u8]) -> Snapshot<'a> {
    Snapshot { x, y, cell_type, half_width: 10.0, title: "t = 10⁶".into() }
}

#[test]
fn snapshot_puts_each_disc_where_its_cell_is_with_y_up() {
    // Box [-10, 10)² on 200 px: 10 px per unit, disc radius 0.5 → 5 px.
    // Blue at (0, 0) → pixel (100, 100) of the box; orange at (5, 0) → (150, 100);
    // orange at (0, 5) → (100, 50), above the centre because y points up.
    let (x, y, t) = ([0.0, 5.0, 0.0], [0.0, 0.0, 5.0], [0, 1, 1]);
    let image = decode(&snapshot_png(&snapshot(&x, &y, &t), 200).unwrap());
    assert_eq!((image.width, image.height), (200, 200 + TITLE_BAND_PX));
    let top = TITLE_BAND_PX;
    assert_eq!(image.pixel(100, top + 100), BLUE);
    assert_eq!(image.pixel(150, top + 100), DARK_ORANGE);
    assert_eq!(image.pixel(100, top + 50), DARK_ORANGE);
    assert_eq!(image.pixel(100, top + 150), WHITE, "nothing at (0, -5)");
    // 8 px from a centre is outside a 5 px disc.
    assert_eq!(image.pixel(108, top + 100), WHITE);
    assert_not_blank(&image);
}

#[test]
fn discs_crossing_the_box_edge_reappear_on_the_opposite_side() {
    // Blue at x = 9.9: centre at pixel 199, disc 194…204; its periodic image at pixel -1 covers
    // pixel 1 (centre 1.5, distance 2.5 < 5). A cell stored at x = 15 wraps to x = -5 (pixel 50).
    let (x, y, t) = ([9.9, 15.0], [0.0, -5.0], [0, 1]);
    let image = decode(&snapshot_png(&snapshot(&x, &y, &t), 200).unwrap());
    let top = TITLE_BAND_PX;
    assert_eq!(image.pixel(1, top + 100), BLUE);
    assert_eq!(image.pixel(196, top + 100), BLUE);
    assert_eq!(image.pixel(50, top + 150), DARK_ORANGE);
}

#[test]
fn third_cell_type_gets_a_third_colour() {
    let (x, y, t) = ([0.0], [0.0], [2]);
    let image = decode(&snapshot_png(&snapshot(&x, &y, &t), 100).unwrap());
    let centre = image.pixel(50, TITLE_BAND_PX + 50);
    assert!(centre != BLUE && centre != DARK_ORANGE && centre != WHITE, "type 2 drawn as {centre:?}");
}

#[test]
fn snapshot_input_errors_name_the_field() {
    let (x, y, t) = ([0.0, 1.0], [0.0], [0, 0]);
    let message = snapshot_png(&snapshot(&x, &y, &t), 200).unwrap_err().to_string();
    assert!(message.contains("snapshot.y length"), "{message}");
    let (x, y, t) = ([f64::NAN], [0.0], [0]);
    assert!(snapshot_png(&snapshot(&x, &y, &t), 200).unwrap_err().to_string().contains("snapshot.x"));
    let (x, y, t) = ([0.0], [0.0], [0]);
    let mut bad_box = snapshot(&x, &y, &t);
    bad_box.half_width = 0.0;
    assert!(snapshot_png(&bad_box, 200).unwrap_err().to_string().contains("half_width"));
    assert!(snapshot_png(&snapshot(&x, &y, &t), 0).unwrap_err().to_string().contains("size_px"));
}

#[test]
fn contact_sheet_shows_snapshots_labels_and_missing_cells() {
    let (x, y, t) = ([0.0], [0.0], [0]);
    let rows: Vec<String> = vec!["0.25".into(), "0.1".into()];
    let cols: Vec<String> = vec!["0.01".into(), "0.05".into()];
    let cell = |label: &str| Some(SheetCell { snapshot: snapshot(&x, &y, &t), label: Some(label.into()) });
    let cells = vec![cell("iv"), None, cell("i"), cell("mixed")];
    let bytes = contact_sheet_png(&rows, &cols, PHASE_DIAGRAM_AXES, &cells, "J_BO = 0.1", 120).unwrap();
    let image = decode(&bytes);
    assert_not_blank(&image);
    // Three snapshots of one blue cell each: a disc of radius 0.5 · (116 px / 20) ≈ 2.9 px has
    // fully covered pixels, so the exact blue appears; the phase tags use their phase colours.
    assert!(image.count(BLUE) >= 3 * 9, "blue pixels: {}", image.count(BLUE));
    assert!(image.contains(phase_colour(3)), "tag of phase iv");
    assert!(image.contains(phase_colour(0)), "tag of phase i");
    assert!(image.contains((235, 235, 235)), "grey panel of the missing cell");
    assert_eq!(bytes, contact_sheet_png(&rows, &cols, PHASE_DIAGRAM_AXES, &cells, "J_BO = 0.1", 120).unwrap());

    let too_few = &cells[..3];
    let message = contact_sheet_png(&rows, &cols, PHASE_DIAGRAM_AXES, too_few, "", 120).unwrap_err().to_string();
    assert!(message.contains("cells length") && message.contains('4'), "{message}");
}

#[test]
fn strip_draws_every_frame() {
    // Frame k has its blue cell at x = -5 + 5k: three discs in three panels.
    let xs = [[-5.0], [0.0], [5.0]];
    let (y, t) = ([0.0], [0]);
    let frames: Vec<Snapshot> = xs.iter().map(|x| snapshot(x, &y, &t)).collect();
    let image = decode(&strip_png(&frames, 100, "time lapse").unwrap());
    assert!(image.width >= 300);
    let blue_columns: Vec<u32> = (0..image.width).filter(|&px| (0..image.height).any(|py| image.pixel(px, py) == BLUE)).collect();
    // Three separate runs of blue columns, one per frame.
    let runs = blue_columns.windows(2).filter(|w| w[1] != w[0] + 1).count() + 1;
    assert_eq!(runs, 3, "blue columns {blue_columns:?}");
    assert!(strip_png(&[], 100, "").is_err());
}

#[test]
fn animation_has_one_frame_per_snapshot_in_order() {
    // Frame 0: a blue cell at the centre; frame 1: an orange one.
    let (x, y) = ([0.0], [0.0]);
    let (blue, orange) = ([0], [1]);
    let frames = [snapshot(&x, &y, &blue), snapshot(&x, &y, &orange)];
    let bytes = animation_png(&frames, 100, 250).unwrap();
    assert_eq!(bytes, animation_png(&frames, 100, 250).unwrap(), "deterministic");
    let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes[..])).read_info().unwrap();
    let control = reader.info().animation_control.expect("an APNG acTL chunk");
    assert_eq!((control.num_frames, control.num_plays), (2, 0));
    let mut centres = vec![];
    for _ in 0..2 {
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgb).unwrap();
        let frame_control = reader.info().frame_control.expect("an fcTL chunk per frame");
        assert_eq!((frame_control.delay_num, frame_control.delay_den), (250, 1000));
        let image = Image { width: info.width, height: info.height, rgb };
        assert_eq!((image.width, image.height), (100, 100 + TITLE_BAND_PX));
        centres.push(image.pixel(50, TITLE_BAND_PX + 50));
    }
    assert_eq!(centres, [BLUE, DARK_ORANGE]);
    assert!(animation_png(&[], 100, 250).is_err());
    assert!(animation_png(&frames, 100, 0).unwrap_err().to_string().contains("frame_delay_ms"));
}

const H0_COLOUR: (u8, u8, u8) = (0x00, 0x72, 0xb2);
const H1_COLOUR: (u8, u8, u8) = (0xd5, 0x5e, 0x00);

#[test]
fn diagram_colours_dimensions_and_draws_infinite_deaths_at_the_top() {
    let finite_only = [(0, 0.0, 0.5), (1, 1.0, 2.0)];
    let with_infinite = [(0, 0.0, 0.5), (1, 1.0, 2.0), (0, 0.0, f64::INFINITY)];
    let image = decode(&diagram_png(&finite_only, 3.0, "diagram").unwrap());
    let with_top = decode(&diagram_png(&with_infinite, 3.0, "diagram").unwrap());
    for image in [&image, &with_top] {
        assert!(image.contains(H1_COLOUR), "H1 legend swatch");
        assert_not_blank(image);
    }
    // Points are drawn at 80 % opacity on white, so the H0 point colour is a tint of H0_COLOUR;
    // the infinite pair adds a point in the top third of the image (death drawn at max_eps).
    let tint_rows = |image: &Image| -> Vec<u32> {
        let tint = |p: (u8, u8, u8)| p.2 > 150 && p.0 < 80 && p != H0_COLOUR;
        (0..image.height).filter(|&y| (0..image.width).any(|x| tint(image.pixel(x, y)))).collect()
    };
    let top_third = |rows: &[u32], height: u32| rows.iter().any(|&y| y < height / 3);
    assert!(!top_third(&tint_rows(&image), image.height));
    assert!(top_third(&tint_rows(&with_top), with_top.height));
}

#[test]
fn diagram_rejects_impossible_pairs() {
    assert!(diagram_png(&[(1, 2.0, 1.0)], 3.0, "").unwrap_err().to_string().contains("death"));
    assert!(diagram_png(&[(0, 0.0, 4.0)], 3.0, "").unwrap_err().to_string().contains("max_eps = 3"));
    assert!(diagram_png(&[(3, 0.0, 1.0)], 3.0, "").unwrap_err().to_string().contains("dimension"));
    assert!(diagram_png(&[], 0.0, "").unwrap_err().to_string().contains("max_eps"));
    assert!(diagram_png(&[(1, f64::NAN, 1.0)], 3.0, "").is_err());
}

#[test]
fn heatmap_spans_viridis_from_the_smallest_to_the_largest_value() {
    // Viridis ends at #440154 (0) and #fde725 (1), as published with matplotlib.
    let values = [0.0, 0.25, 0.5, 1.0, 0.75, 0.1];
    let image = decode(&heatmap_png(&values, 2, 3, "H1 image", "birth", "persistence").unwrap());
    assert_not_blank(&image);
    assert!(image.contains((0x44, 0x01, 0x54)), "darkest viridis colour");
    assert!(image.contains((0xfd, 0xe7, 0x25)), "brightest viridis colour");
    assert!(heatmap_png(&values, 2, 2, "", "", "").unwrap_err().to_string().contains("values length"));
    assert!(heatmap_png(&[f32::NAN], 1, 1, "", "", "").is_err());
    assert!(heatmap_png(&[], 0, 0, "", "", "").is_err());
}

#[test]
fn heatmap_row_zero_is_at_the_bottom() {
    // 2 × 1 image: row 0 = 1 (yellow), row 1 = 0 (purple). The lowest yellow pixel must lie
    // below the lowest purple pixel of the map.
    let image = decode(&heatmap_png(&[1.0, 0.0], 2, 1, "", "", "").unwrap());
    let lowest = |colour| (0..image.height).rev().find(|&y| (0..image.width - 120).any(|x| image.pixel(x, y) == colour)).unwrap();
    assert!(lowest((0xfd, 0xe7, 0x25)) > lowest((0x44, 0x01, 0x54)));
}

#[test]
fn curves_draw_each_series_in_its_own_colour() {
    let x = [0.0, 1.0, 2.0, 3.0];
    let series = vec![("a".to_string(), vec![0.0, 1.0, 0.5, 0.2]), ("b".to_string(), vec![1.0, 0.0, 0.3, 0.9])];
    let image = decode(&curves_png(&x, &series, "curves", "r").unwrap());
    assert_not_blank(&image);
    assert!(image.count(phase_colour(4)) > 50, "first series in blue");
    assert!(image.count(phase_colour(5)) > 50, "second series in vermillion");
    let short = vec![("a".to_string(), vec![0.0])];
    assert!(curves_png(&x, &short, "", "").unwrap_err().to_string().contains("series length"));
    assert!(curves_png(&[0.0], &series, "", "").is_err());
}

#[test]
fn scatter_colours_phases_by_numeral_whatever_the_point_order() {
    let points = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]];
    let labels = |l: [&str; 3]| ColourBy::Categorical(l.map(String::from).to_vec());
    let image = decode(&scatter_png(&points, labels(["iv", "i", "iv"]), "UMAP").unwrap());
    assert_not_blank(&image);
    assert!(image.contains(phase_colour(0)) && image.contains(phase_colour(3)));
    assert!(!image.contains(phase_colour(1)), "phase ii is absent");
    // A label that is not a phase is grey, never a phase's colour (here phase i's, the first).
    let image = decode(&scatter_png(&points, labels(["unlabelled", "iv", "unlabelled"]), "UMAP").unwrap());
    assert!(image.contains((0xbb, 0xbb, 0xbb)) && image.contains(phase_colour(3)));
    assert!(!image.contains(phase_colour(0)), "no phase i here, so not its colour either");
    let continuous = ColourBy::Continuous(vec![0.0, 0.5, 1.0], "J_BB".into());
    let image = decode(&scatter_png(&points, continuous, "UMAP").unwrap());
    assert!(image.contains((0xfd, 0xe7, 0x25)), "largest value in viridis yellow");
    assert!(scatter_png(&points, labels(["i", "i", "i"]).clone(), "").is_ok());
    assert!(scatter_png(&points[..2], labels(["i", "i", "i"]), "").unwrap_err().to_string().contains("colour_by length"));
    assert!(scatter_png(&[[f32::NAN, 0.0]], ColourBy::Categorical(vec!["i".into()]), "").is_err());
}

#[test]
fn scatter_ellipses_are_dashed_outlines_in_their_phase_colour() {
    let points = [[0.0, 0.0], [0.2, 0.1], [5.0, 5.0]];
    let labels = ColourBy::Categorical(["iv", "iv", "i"].map(String::from).to_vec());
    let plain = decode(&scatter_png(&points, labels.clone(), "PCA").unwrap());
    let ellipse = Ellipse { category: "iv".into(), centre: [0.1, 0.05], semi_axes: [2.0, 1.0], angle: 0.5 };
    let with = decode(&scatter_with_ellipses_png(&points, labels.clone(), std::slice::from_ref(&ellipse), "PCA").unwrap());
    assert_eq!((with.width, with.height), (plain.width, plain.height));
    // The outline is drawn in the pure phase colour (points are blended with white): a ring of
    // 2-pixel dashes adds hundreds of such pixels; phase i's count is unchanged but for scaling.
    let (before, after) = (plain.count(phase_colour(3)), with.count(phase_colour(3)));
    assert!(after > before + 200, "phase iv's colour: {before} pixels without the ellipse, {after} with");
    // Dashed, not solid: along the ellipse the colour comes and goes.
    assert!(after < before + 2000, "a solid ring would colour more: {after}");
    // Each dash is edged in the halo colour, so it shows over a crowd of its own phase's points
    // (drawn in nearly the same colour): a 1-pixel edge either side of the ring's dashes.
    let (halo_before, halo_after) = (plain.count(ELLIPSE_HALO), with.count(ELLIPSE_HALO));
    assert!(halo_after > halo_before + 200, "halo pixels: {halo_before} without the ellipse, {halo_after} with");
    let crowd: Vec<[f32; 2]> = (0..400).map(|i| [(i % 20) as f32 * 0.1, (i / 20) as f32 * 0.1]).collect();
    let crowd_labels = ColourBy::Categorical(vec!["iv".to_string(); crowd.len()]);
    let over = Ellipse { category: "iv".into(), centre: [0.95, 0.95], semi_axes: [0.6, 0.4], angle: 0.0 };
    let crowded = decode(&scatter_with_ellipses_png(&crowd, crowd_labels, &[over], "PCA").unwrap());
    assert!(crowded.count(ELLIPSE_HALO) > 100, "the ellipse over its own points: {} halo pixels", crowded.count(ELLIPSE_HALO));
    let bad = |e: Ellipse, colour: ColourBy| scatter_with_ellipses_png(&points, colour, &[e], "").unwrap_err().to_string();
    assert!(bad(Ellipse { category: "ix".into(), ..ellipse.clone() }, labels.clone()).contains("ellipse category"));
    assert!(bad(Ellipse { angle: f64::NAN, ..ellipse.clone() }, labels.clone()).contains("ellipses"));
    assert!(bad(ellipse, ColourBy::Continuous(vec![0.0, 1.0, 2.0], "J_BB".into())).contains("continuous"));
}

#[test]
fn swarm_box_draws_every_group_in_its_phase_colour() {
    let groups = vec![("i".to_string(), vec![0.5, 0.6, 0.6, 0.6, 2.0]), ("x".to_string(), vec![1.0, 1.5]), ("mixed".to_string(), vec![])];
    let image = decode(&swarm_box_png(&groups, "UMAP: distance to the phase's centre", "distance").unwrap());
    assert_not_blank(&image);
    // Points blend 0.8 of the colour with white; find any pixel near phase i's and x's colours.
    let near = |target: (u8, u8, u8)| {
        let blend = |c: u8| (0.8 * f64::from(c) + 0.2 * 255.0).round() as i32;
        let want = (blend(target.0), blend(target.1), blend(target.2));
        image
            .rgb
            .chunks_exact(3)
            .any(|p| (i32::from(p[0]) - want.0).abs() <= 2 && (i32::from(p[1]) - want.1).abs() <= 2 && (i32::from(p[2]) - want.2).abs() <= 2)
    };
    assert!(near(phase_colour(0)) && near(phase_colour(9)), "both phases' points drawn");
    assert!(!near(phase_colour(3)), "no phase iv here");
    assert!(swarm_box_png(&[], "", "").unwrap_err().to_string().contains("groups length"));
    assert!(swarm_box_png(&[("i".into(), vec![f64::NAN])], "", "").is_err());
}

#[test]
fn bar_chart_draws_both_series_and_skips_missing_values() {
    let groups: Vec<String> = vec!["H0 blue".into(), "H1 both".into()];
    let series = vec![("ours".to_string(), vec![0.9, 0.7]), ("paper".to_string(), vec![0.85, f64::NAN])];
    let image = decode(&bar_chart_png(&groups, &series, "accuracy", "accuracy").unwrap());
    assert_not_blank(&image);
    let ours = image.count(H0_COLOUR);
    let paper = image.count(H1_COLOUR);
    // Bars of equal width with heights 0.9 + 0.7 (ours) against 0.85 alone (paper).
    let ratio = paper as f64 / ours as f64;
    assert!((ratio - 0.85 / 1.6).abs() < 0.05, "paper/ours pixel ratio {ratio}");
    let infinite = vec![("ours".to_string(), vec![f64::INFINITY, 0.7])];
    assert!(bar_chart_png(&groups, &infinite, "", "").unwrap_err().to_string().contains("series values"));
    assert!(bar_chart_png(&groups, &[("x".into(), vec![1.0])], "", "").is_err());
}

#[test]
fn confusion_shades_by_row_fraction() {
    // Row 0 is all on the diagonal (fraction 1 → darkest blue #08306b); row 1 is empty (white).
    let matrix = vec![vec![5, 0], vec![0, 0]];
    let labels: Vec<String> = vec!["i".into(), "ii".into()];
    let image = decode(&confusion_png(&matrix, &labels, &labels, "confusion").unwrap());
    assert_not_blank(&image);
    assert!(image.count((0x08, 0x30, 0x6b)) > 30 * 30, "darkest cell");
    let ragged = vec![vec![1, 2], vec![3]];
    assert!(confusion_png(&ragged, &labels, &labels, "").unwrap_err().to_string().contains("row length"));
    assert!(confusion_png(&matrix, &labels[..1], &labels, "").unwrap_err().to_string().contains("row_labels"));
}

#[test]
fn every_figure_is_byte_for_byte_deterministic() {
    let (x, y, t) = ([0.0, 3.3, -7.1], [1.0, -2.2, 8.8], [0, 1, 0]);
    let s = snapshot(&x, &y, &t);
    let groups = vec!["a".to_string()];
    let labels = vec!["i".to_string()];
    let figures: Vec<Box<dyn Fn() -> Vec<u8> + Sync>> = vec![
        Box::new(|| snapshot_png(&s, 150).unwrap()),
        Box::new(|| animation_png(&[s.clone(), s.clone()], 80, 100).unwrap()),
        Box::new(|| strip_png(&[s.clone(), s.clone()], 80, "strip").unwrap()),
        Box::new(|| diagram_png(&[(0, 0.0, 1.0), (1, 0.5, 0.9), (0, 0.0, f64::INFINITY)], 2.0, "d").unwrap()),
        Box::new(|| heatmap_png(&[0.1, 0.2, 0.3, 0.4], 2, 2, "h", "x", "y").unwrap()),
        Box::new(|| curves_png(&[0.0, 1.0], &[("a".into(), vec![0.0, 1.0])], "c", "x").unwrap()),
        Box::new(|| scatter_png(&[[0.0, 1.0], [1.0, 0.0]], ColourBy::Categorical(vec!["i".into(), "ii".into()]), "s").unwrap()),
        Box::new(|| {
            let ellipse = Ellipse { category: "i".into(), centre: [0.0, 1.0], semi_axes: [0.5, 0.2], angle: 0.3 };
            scatter_with_ellipses_png(&[[0.0, 1.0], [1.0, 0.0]], ColourBy::Categorical(vec!["i".into(), "ii".into()]), &[ellipse], "e").unwrap()
        }),
        Box::new(|| swarm_box_png(&[("i".into(), vec![0.1, 0.2, 0.2, 0.5]), ("ii".into(), vec![])], "w", "d").unwrap()),
        Box::new(|| bar_chart_png(&groups, &[("ours".into(), vec![0.5])], "b", "acc").unwrap()),
        Box::new(|| confusion_png(&[vec![3]], &labels, &labels, "m").unwrap()),
    ];
    for (index, figure) in figures.iter().enumerate() {
        let first = figure();
        // From another thread too: nothing may depend on thread-local or first-call state.
        let second = std::thread::scope(|scope| scope.spawn(figure).join().unwrap());
        assert_eq!(first, second, "figure {index} differs between two calls");
    }
}

#[test]
fn titles_are_drawn_with_the_embedded_font() {
    // The band above the box is white without a title and has dark (text) pixels with one.
    let (x, y, t) = ([0.0], [0.0], [0]);
    let mut untitled = snapshot(&x, &y, &t);
    untitled.title = String::new();
    let dark_in_band =
        |image: &Image| (0..TITLE_BAND_PX).flat_map(|py| (0..image.width).map(move |px| (px, py))).filter(|&(px, py)| image.pixel(px, py).0 < 100).count();
    let blank = decode(&snapshot_png(&untitled, 200).unwrap());
    let titled = decode(&snapshot_png(&snapshot(&x, &y, &t), 200).unwrap());
    assert_eq!(dark_in_band(&blank), 0);
    assert!(dark_in_band(&titled) > 20, "title 't = 10⁶' left {} dark pixels", dark_in_band(&titled));
}

#[test]
fn oversized_figures_are_errors_not_overflows() {
    let (x, y, t) = ([0.0], [0.0], [0]);
    let frames: Vec<Snapshot> = (0..200).map(|_| snapshot(&x, &y, &t)).collect();
    let message = strip_png(&frames, 4000, "").unwrap_err().to_string();
    assert!(message.contains("strip width"), "{message}");
    let groups: Vec<String> = (0..1000).map(|g| g.to_string()).collect();
    let series = vec![("ours".to_string(), vec![0.5; 1000])];
    assert!(bar_chart_png(&groups, &series, "", "").unwrap_err().to_string().contains("bar chart width"));
}

#[test]
fn characters_outside_the_embedded_font_are_drawn_as_placeholders() {
    // The embedded font is a subset (src/report/fonts/make_subset.sh) without these characters:
    // the figure must still come out whole, with a visible mark for each one in the title band.
    let (x, y, t) = ([0.0], [0.0], [0]);
    let mut foreign = snapshot(&x, &y, &t);
    foreign.title = "相分離 🧫 ∮".into();
    let mut untitled = snapshot(&x, &y, &t);
    untitled.title = String::new();
    let (foreign, untitled) = (decode(&snapshot_png(&foreign, 100).unwrap()), decode(&snapshot_png(&untitled, 100).unwrap()));
    assert_eq!((foreign.width, foreign.height), (untitled.width, untitled.height));
    let band = TITLE_BAND_PX as usize * foreign.width as usize * 3;
    assert_eq!(foreign.rgb[band..], untitled.rgb[band..], "the box below the title is unchanged");
    let dark = foreign.rgb[..band].chunks(3).filter(|p| p[0] < 100).count();
    assert!(dark > 20, "the foreign title left {dark} dark pixels in its band");
}
