//! Confusion matrices: true phase (rows) against predicted phase (columns).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Canvas, font, grown_side_px};
use super::error::ReportError;
use super::palette::text_colour_on;

const CELL_PX: u32 = 44;
const MAX_CLASSES: usize = 64;
const MARGIN_LEFT_PX: u32 = 70;
const MARGIN_TOP_PX: u32 = 60;
const MARGIN_BOTTOM_PX: u32 = 80;
const MARGIN_RIGHT_PX: u32 = 30;
/// Shading ends at matplotlib's "Blues" darkest shade, so counts stay readable in white.
const DARKEST: (u8, u8, u8) = (0x08, 0x30, 0x6b);

/// Confusion matrix with `matrix[true][predicted]` counts written in each cell, shaded by the
/// fraction of its row (so classes of different sizes compare). Rows are labelled with
/// `row_labels` (true class, top to bottom), columns with `col_labels` (predicted class).
pub fn confusion_png(matrix: &[Vec<u64>], row_labels: &[String], col_labels: &[String], title: &str) -> Result<Vec<u8>, ReportError> {
    let rows = matrix.len();
    if rows == 0 || rows > MAX_CLASSES {
        return Err(ReportError::invalid("matrix rows", rows, format!("1..={MAX_CLASSES}")));
    }
    let cols = matrix[0].len();
    if cols == 0 || cols > MAX_CLASSES {
        return Err(ReportError::invalid("matrix columns", cols, format!("1..={MAX_CLASSES}")));
    }
    if let Some(r) = matrix.iter().position(|row| row.len() != cols) {
        return Err(ReportError::invalid("matrix row length", format!("{} at row {r}", matrix[r].len()), format!("{cols} (the length of row 0)")));
    }
    if row_labels.len() != rows {
        return Err(ReportError::invalid("row_labels length", row_labels.len(), format!("{rows} (matrix rows)")));
    }
    if col_labels.len() != cols {
        return Err(ReportError::invalid("col_labels length", col_labels.len(), format!("{cols} (matrix columns)")));
    }
    // Room for the longest row label (about 8 px a character at 13 px) plus the axis name.
    let longest_row_label = row_labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as u32;
    let left_px = MARGIN_LEFT_PX.max(grown_side_px("confusion matrix row labels", 44, longest_row_label as usize, 8)?);
    let width = left_px + CELL_PX * cols as u32 + MARGIN_RIGHT_PX;
    let height = MARGIN_TOP_PX + CELL_PX * rows as u32 + MARGIN_BOTTOM_PX;
    let mut canvas = Canvas::new(width.max(320), height)?;
    canvas.draw(|area| {
        // Row 0 at the top, as matrices are read: y runs from `rows` at the bottom to 0.
        let mut chart = ChartBuilder::on(area)
            .caption(title, font(18.0))
            .margin(10)
            .x_label_area_size(48)
            .y_label_area_size(left_px - 20)
            .build_cartesian_2d(0.0..cols as f64, rows as f64..0.0)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc("predicted")
            .y_desc("true")
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        // Class names centred on their row or column (plotters' ticks would fall on cell edges).
        let col_style = font(13.0).pos(Pos::new(HPos::Center, VPos::Top));
        chart.draw_series(
            col_labels.iter().enumerate().map(|(c, name)| EmptyElement::at((c as f64 + 0.5, rows as f64)) + Text::new(name.clone(), (0, 6), col_style.clone())),
        )?;
        let row_style = font(13.0).pos(Pos::new(HPos::Right, VPos::Center));
        chart.draw_series(
            row_labels.iter().enumerate().map(|(r, name)| EmptyElement::at((0.0, r as f64 + 0.5)) + Text::new(name.clone(), (-6, 0), row_style.clone())),
        )?;
        for (r, row) in matrix.iter().enumerate() {
            let row_total: u64 = row.iter().sum();
            for (c, &count) in row.iter().enumerate() {
                let fraction = if row_total == 0 { 0.0 } else { count as f64 / row_total as f64 };
                let shade = mix_white_to(DARKEST, fraction);
                let (x, y) = (c as f64, r as f64);
                chart.draw_series(std::iter::once(Rectangle::new([(x, y), (x + 1.0, y + 1.0)], RGBColor(shade.0, shade.1, shade.2).filled())))?;
                let text_colour = text_colour_on(shade);
                let style = font(13.0).pos(Pos::new(HPos::Center, VPos::Center)).color(&text_colour);
                chart.draw_series(std::iter::once(Text::new(count.to_string(), (x + 0.5, y + 0.5), style)))?;
            }
        }
        Ok(())
    })?;
    canvas.into_png()
}

/// Linear mix from white (`t` = 0) to `target` (`t` = 1).
fn mix_white_to(target: (u8, u8, u8), t: f64) -> (u8, u8, u8) {
    let channel = |c: u8| (255.0 + (f64::from(c) - 255.0) * t).round() as u8;
    (channel(target.0), channel(target.1), channel(target.2))
}
