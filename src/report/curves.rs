//! Line plots: the H0 persistence image as a curve, persistence curves, RDF/ADF.

use plotters::prelude::*;

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, draw_legend, font, padded_range, require_finite};
use super::error::ReportError;
use super::palette::{PHASE_PALETTE, rgb};

const WIDTH_PX: u32 = 720;
const HEIGHT_PX: u32 = 460;

/// Series colours: the colour-blind-safe palette, starting with blue and vermillion so that a
/// two-series plot pairs the two most distinct hues.
const SERIES_ORDER: [usize; 15] = [4, 5, 2, 0, 6, 1, 7, 8, 9, 10, 11, 12, 13, 14, 3];

/// Curves sharing the x values `x`: one line per `(name, y values)`, with a legend. Every series
/// must have one value per x; non-finite values are rejected.
pub fn curves_png(x: &[f64], series: &[(String, Vec<f32>)], title: &str, x_label: &str) -> Result<Vec<u8>, ReportError> {
    if x.len() < 2 {
        return Err(ReportError::invalid("x length", x.len(), "at least 2"));
    }
    require_finite("x", x)?;
    if series.is_empty() {
        return Err(ReportError::invalid("series length", 0, "at least 1"));
    }
    for (name, values) in series {
        if values.len() != x.len() {
            return Err(ReportError::invalid("series length", format!("{} for {name:?}", values.len()), format!("{} (the length of x)", x.len())));
        }
        require_finite("series values", values)?;
    }
    let (x_low, x_high) = padded_range(x.iter().copied(), 0.0);
    let (y_low, y_high) = padded_range(series.iter().flat_map(|(_, v)| v.iter().map(|&y| f64::from(y))), 0.06);
    let mut canvas = Canvas::new(WIDTH_PX, HEIGHT_PX)?;
    canvas.draw(|area| {
        let mut chart = ChartBuilder::on(area)
            .caption(title, font(18.0))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x_low..x_high, y_low..y_high)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_desc(x_label)
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        for (index, (name, values)) in series.iter().enumerate() {
            let colour = rgb(PHASE_PALETTE[SERIES_ORDER[index % SERIES_ORDER.len()]]);
            let points = x.iter().zip(values).map(|(&x, &y)| (x, f64::from(y)));
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(3)));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    })?;
    canvas.into_png()
}
