//! Persistence diagram: birth–death scatter per homology dimension.

use plotters::prelude::*;

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, draw_legend, font};
use super::error::ReportError;
use super::palette::rgb;

const SIDE_PX: u32 = 560;

/// Colours of H0, H1, H2: Okabe–Ito blue, vermillion and bluish green (colour-blind safe).
const DIMENSION_COLOURS: [(u8, u8, u8); 3] = [(0x00, 0x72, 0xb2), (0xd5, 0x5e, 0x00), (0x00, 0x9e, 0x73)];

/// Persistence diagram of `pairs` (dimension, birth, death), drawn on `[0, max_eps]²` with the
/// diagonal. Each dimension present (0, 1 or 2) gets its own colour and legend entry; a pair
/// with an infinite death (the component that never dies) is drawn on the dashed "∞" line at the
/// top edge.
pub fn diagram_png(pairs: &[(u8, f64, f64)], max_eps: f64, title: &str) -> Result<Vec<u8>, ReportError> {
    if !(max_eps.is_finite() && max_eps > 0.0) {
        return Err(ReportError::invalid("max_eps", max_eps, "a finite number > 0"));
    }
    for (i, &(dim, birth, death)) in pairs.iter().enumerate() {
        if usize::from(dim) >= DIMENSION_COLOURS.len() {
            return Err(ReportError::invalid("pairs dimension", format!("{dim} at index {i}"), "0, 1 or 2"));
        }
        if !(birth.is_finite() && (0.0..=max_eps).contains(&birth)) {
            return Err(ReportError::invalid("pairs birth", format!("{birth} at index {i}"), format!("finite, in [0, max_eps = {max_eps}]")));
        }
        let death_ok = death == f64::INFINITY || (death >= birth && death <= max_eps);
        if !death_ok {
            return Err(ReportError::invalid("pairs death", format!("{death} at index {i}"), format!("in [birth = {birth}, max_eps = {max_eps}] or +∞")));
        }
    }
    let mut canvas = Canvas::new(SIDE_PX, SIDE_PX)?;
    canvas.draw(|area| {
        // Headroom above max_eps keeps the ∞ line and its points off the frame.
        let top = max_eps * 1.06;
        let mut chart =
            ChartBuilder::on(area).caption(title, font(18.0)).margin(14).x_label_area_size(44).y_label_area_size(56).build_cartesian_2d(0.0..top, 0.0..top)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_desc("birth (ε)")
            .y_desc("death (ε)")
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        chart.draw_series(LineSeries::new([(0.0, 0.0), (top, top)], RGBColor(120, 120, 120)))?;
        let infinity_line = DashedLineSeries::new([(0.0, max_eps), (top, max_eps)], 6, 4, RGBColor(120, 120, 120).into());
        chart.draw_series(infinity_line)?;
        chart.draw_series(std::iter::once(Text::new("∞", (0.01 * max_eps, max_eps * 1.045), font(14.0))))?;
        for (dim, &colour) in DIMENSION_COLOURS.iter().enumerate() {
            let points: Vec<(f64, f64)> =
                pairs.iter().filter(|(d, _, _)| usize::from(*d) == dim).map(|&(_, birth, death)| (birth, death.min(max_eps))).collect();
            if points.is_empty() {
                continue;
            }
            let style = rgb(colour).mix(0.8).filled();
            chart
                .draw_series(points.into_iter().map(|p| Circle::new(p, 4, style)))?
                .label(format!("H{dim}"))
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, rgb(colour).filled()));
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    })?;
    canvas.into_png()
}
