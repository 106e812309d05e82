//! Grouped bar charts: accuracy per cell types × feature, ours beside the paper's (Figs 5/8).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, font, grown_side_px};
use super::error::ReportError;
use super::palette::rgb;

const HEIGHT_PX: u32 = 500;
const LEGEND_BAND_PX: u32 = 60;
const MIN_WIDTH_PX: u32 = 560;
const GROUP_WIDTH_PX: u32 = 120;
/// Fraction of a group's width left empty between groups.
const GROUP_GAP: f64 = 0.2;

/// Series colours: blue, vermillion, bluish green, reddish purple, sky blue (Okabe–Ito), so
/// "ours" and "paper" are told apart without relying on red–green vision.
const SERIES_COLOURS: [(u8, u8, u8); 5] = [(0x00, 0x72, 0xb2), (0xd5, 0x5e, 0x00), (0x00, 0x9e, 0x73), (0xcc, 0x79, 0xa7), (0x56, 0xb4, 0xe9)];

/// Grouped bars: for each group (e.g. "H0 blue"), one bar per series (e.g. "ours", "paper"),
/// with its value printed above it. A NaN value means "not available" and leaves a gap (the
/// paper does not report every cell); infinite values are rejected. The y axis starts at 0
/// (or below, for negative values).
pub fn bar_chart_png(groups: &[String], series: &[(String, Vec<f64>)], title: &str, y_label: &str) -> Result<Vec<u8>, ReportError> {
    if groups.is_empty() {
        return Err(ReportError::invalid("groups length", 0, "at least 1"));
    }
    if series.is_empty() || series.len() > SERIES_COLOURS.len() {
        return Err(ReportError::invalid("series length", series.len(), format!("1..={}", SERIES_COLOURS.len())));
    }
    for (name, values) in series {
        if values.len() != groups.len() {
            return Err(ReportError::invalid("series length", format!("{} for {name:?}", values.len()), format!("{} (one value per group)", groups.len())));
        }
        if let Some(i) = values.iter().position(|v| v.is_infinite()) {
            return Err(ReportError::invalid("series values", format!("{} at index {i} of {name:?}", values[i]), "finite, or NaN for a missing value"));
        }
    }
    let available = || series.iter().flat_map(|(_, v)| v.iter().copied()).filter(|v| !v.is_nan());
    let low = available().fold(0.0_f64, f64::min);
    let high = available().fold(0.0_f64, f64::max);
    let (low, high) = if high > low { (low * 1.12, high * 1.12) } else { (0.0, 1.0) };
    let width = MIN_WIDTH_PX.max(grown_side_px("bar chart width", 180, groups.len(), GROUP_WIDTH_PX)?);
    let mut canvas = Canvas::new(width, HEIGHT_PX)?;
    canvas.draw(|area| {
        // Title and legend sit in a band above the plot, so the legend never covers a bar.
        let (band, plot_area) = area.split_vertically(LEGEND_BAND_PX);
        band.draw(&Text::new(title.to_string(), (width as i32 / 2, 18), font(18.0).pos(Pos::new(HPos::Center, VPos::Center))))?;
        let mut legend_x = 80;
        for (s, (name, _)) in series.iter().enumerate() {
            let colour = rgb(SERIES_COLOURS[s]);
            band.draw(&Rectangle::new([(legend_x, 40), (legend_x + 14, 52)], colour.filled()))?;
            band.draw(&Text::new(name.clone(), (legend_x + 20, 46), font(14.0).pos(Pos::new(HPos::Left, VPos::Center))))?;
            let (text_width, _) = band.estimate_text_size(name, &font(14.0))?;
            legend_x += 20 + text_width as i32 + 24;
        }
        let mut chart =
            ChartBuilder::on(&plot_area).margin(14).x_label_area_size(40).y_label_area_size(64).build_cartesian_2d(0.0..groups.len() as f64, low..high)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_labels(0)
            .y_desc(y_label)
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        // Group names under the centre of each group (plotters' own ticks would fall between
        // groups), offset in pixels below the axis.
        let group_label_style = font(13.0).pos(Pos::new(HPos::Center, VPos::Top));
        chart.draw_series(
            groups.iter().enumerate().map(|(g, name)| EmptyElement::at((g as f64 + 0.5, low)) + Text::new(name.clone(), (0, 8), group_label_style.clone())),
        )?;
        let bar_width = (1.0 - GROUP_GAP) / series.len() as f64;
        for (s, (_, values)) in series.iter().enumerate() {
            let colour = rgb(SERIES_COLOURS[s]);
            let bars = values.iter().enumerate().filter(|(_, v)| !v.is_nan()).map(|(g, &v)| {
                let left = g as f64 + GROUP_GAP / 2.0 + s as f64 * bar_width;
                (left, v)
            });
            let bars: Vec<(f64, f64)> = bars.collect();
            chart.draw_series(bars.iter().map(|&(left, v)| Rectangle::new([(left, 0.0), (left + bar_width, v)], colour.filled())))?;
            let value_style = font(11.0).pos(Pos::new(HPos::Center, if low < 0.0 { VPos::Center } else { VPos::Bottom }));
            chart.draw_series(bars.iter().map(|&(left, v)| Text::new(format_value(v), (left + bar_width / 2.0, v), value_style.clone())))?;
        }
        Ok(())
    })?;
    canvas.into_png()
}

/// Two decimals for accuracies in [0, 1]; one for percentages; plain otherwise.
fn format_value(value: f64) -> String {
    if value.abs() <= 1.0 {
        format!("{value:.2}")
    } else if value.abs() < 1000.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.0}")
    }
}
