//! Heat map of a matrix of intensities (the H1 persistence image), with a colour bar.

use plotters::prelude::*;

use super::canvas::{Area, Canvas, font, padded_range, require_finite};
use super::error::ReportError;
use super::palette::viridis_between;

const WIDTH_PX: u32 = 640;
const HEIGHT_PX: u32 = 540;
const COLOUR_BAR_PX: u32 = 110;
const COLOUR_BAR_STEPS: usize = 128;

/// Heat map of `values` (row-major, `rows` × `cols`) in viridis_between, row 0 at the bottom and column 0
/// at the left (so a persistence image indexed `[persistence][birth]` reads like the diagram).
/// Axes show pixel indices; a colour bar on the right gives the value scale.
pub fn heatmap_png(values: &[f32], rows: usize, cols: usize, title: &str, x_label: &str, y_label: &str) -> Result<Vec<u8>, ReportError> {
    if rows == 0 || cols == 0 {
        return Err(ReportError::invalid("rows × cols", format!("{rows} × {cols}"), "at least 1 × 1"));
    }
    if values.len() != rows * cols {
        return Err(ReportError::invalid("values length", values.len(), format!("{} (rows × cols)", rows * cols)));
    }
    require_finite("values", values)?;
    let (low, high) = padded_range(values.iter().map(|&v| f64::from(v)), 0.0);
    let mut canvas = Canvas::new(WIDTH_PX, HEIGHT_PX)?;
    canvas.draw(|area| {
        let (map_area, bar_area) = area.split_horizontally(WIDTH_PX - COLOUR_BAR_PX);
        let mut chart = ChartBuilder::on(&map_area)
            .caption(title, font(18.0))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..cols as f64, 0.0..rows as f64)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        chart.draw_series(values.iter().enumerate().map(|(index, &value)| {
            let (row, col) = ((index / cols) as f64, (index % cols) as f64);
            Rectangle::new([(col, row), (col + 1.0, row + 1.0)], viridis_between(f64::from(value), low, high).filled())
        }))?;
        draw_colour_bar(&bar_area, low, high)
    })?;
    canvas.into_png()
}

/// A vertical viridis_between gradient from `low` (bottom) to `high` (top) with value ticks.
pub(crate) fn draw_colour_bar(area: &Area<'_>, low: f64, high: f64) -> Result<(), ReportError> {
    let (low, high) = if high > low { (low, high) } else { (low - 0.5, high + 0.5) };
    let mut bar = ChartBuilder::on(area)
        .margin_top(48)
        .margin_bottom(58)
        .margin_left(8)
        .margin_right(8)
        .right_y_label_area_size(62)
        .build_cartesian_2d(0.0..1.0, low..high)?;
    bar.configure_mesh().disable_mesh().disable_x_axis().y_labels(6).label_style(font(12.0)).draw()?;
    let step = (high - low) / COLOUR_BAR_STEPS as f64;
    bar.draw_series((0..COLOUR_BAR_STEPS).map(|i| {
        let bottom = low + step * i as f64;
        Rectangle::new([(0.0, bottom), (1.0, bottom + step)], viridis_between(bottom + step / 2.0, low, high).filled())
    }))?;
    Ok(())
}
