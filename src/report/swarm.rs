//! Beeswarm and box plot per group: every value a point, spread sideways so none hides another,
//! over a box from the 25th to the 75th percentile with the median as its central line (the
//! paper's SI "GMM fit" figures: each simulation's distance to its phase's centre).

use plotters::prelude::*;

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, font, grown_side_px, padded_range, require_finite};
use super::error::ReportError;
use super::palette::{phase_colour, phase_colour_index, rgb};

const HEIGHT_PX: u32 = 460;
const MIN_WIDTH_PX: u32 = 520;
const GROUP_WIDTH_PX: u32 = 90;
const POINT_RADIUS_PX: i32 = 3;
/// Half the width of a box, in group widths.
const BOX_HALF_WIDTH: f64 = 0.3;
/// Colour of groups that are not phase numerals.
const OTHER_GREY: (u8, u8, u8) = (0x88, 0x88, 0x88);

/// A percentile with linear interpolation between order statistics (numpy's and matplotlib's
/// default), of sorted `values`.
pub fn percentile(sorted: &[f64], fraction: f64) -> f64 {
    let position = fraction * (sorted.len() - 1) as f64;
    let (below, above) = (position.floor() as usize, position.ceil() as usize);
    sorted[below] + (sorted[above] - sorted[below]) * (position - below as f64)
}

/// Horizontal offsets (in pixels) that keep points of radius `radius` apart at the given vertical
/// pixel positions: each point, in order of position, takes the offset nearest the centre line
/// (0, +2r, −2r, +4r, …, a little finer than 2r) where it touches no point placed before.
pub fn swarm_offsets(y_px: &[f64], radius: f64) -> Vec<f64> {
    let mut order: Vec<usize> = (0..y_px.len()).collect();
    order.sort_by(|&a, &b| y_px[a].total_cmp(&y_px[b]).then(a.cmp(&b)));
    let step = 1.6 * radius;
    let mut placed: Vec<(f64, f64)> = Vec::with_capacity(y_px.len());
    let mut offsets = vec![0.0; y_px.len()];
    for index in order {
        let y = y_px[index];
        let free = |x: f64| placed.iter().all(|&(px, py)| (px - x).hypot(py - y) >= 2.0 * radius);
        let x =
            (0..).map(|k: i32| f64::from((k + 1) / 2) * step * if k % 2 == 1 { 1.0 } else { -1.0 }).find(|&x| free(x)).expect("an unbounded search finds room");
        placed.push((x, y));
        offsets[index] = x;
    }
    offsets
}

/// One box and swarm per group (`(name, values)`, in the given order); groups named by a phase
/// numeral get its colour. Empty groups are drawn as an empty slot.
pub fn swarm_box_png(groups: &[(String, Vec<f64>)], title: &str, y_label: &str) -> Result<Vec<u8>, ReportError> {
    if groups.is_empty() {
        return Err(ReportError::invalid("groups length", 0, "at least 1"));
    }
    for (_, values) in groups {
        require_finite("group values", values)?;
    }
    let (low, high) = padded_range(groups.iter().flat_map(|(_, v)| v.iter().copied()), 0.06);
    let width = MIN_WIDTH_PX.max(grown_side_px("swarm plot width", 120, groups.len(), GROUP_WIDTH_PX)?);
    let mut canvas = Canvas::new(width, HEIGHT_PX)?;
    canvas.draw(|area| {
        let mut chart = ChartBuilder::on(area)
            .caption(title, font(18.0))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.5..groups.len() as f64 - 0.5, low..high)?;
        let names: Vec<String> = groups.iter().map(|(name, _)| name.clone()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_labels(groups.len())
            .x_label_formatter(&|x| {
                let index = x.round();
                if (x - index).abs() < 1e-6 && index >= 0.0 { names.get(index as usize).cloned().unwrap_or_default() } else { String::new() }
            })
            .y_desc(y_label)
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        let (x_pixels, y_pixels) = chart.plotting_area().get_pixel_range();
        let x_per_px = groups.len() as f64 / f64::from((x_pixels.end - x_pixels.start).max(1));
        let y_px_per_unit = f64::from((y_pixels.end - y_pixels.start).max(1)) / (high - low);
        for (g, (name, values)) in groups.iter().enumerate() {
            if values.is_empty() {
                continue;
            }
            let colour = rgb(phase_colour_index(name).map_or(OTHER_GREY, phase_colour));
            let centre = g as f64;
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let (q1, median, q3) = (percentile(&sorted, 0.25), percentile(&sorted, 0.5), percentile(&sorted, 0.75));
            chart
                .draw_series(std::iter::once(Rectangle::new([(centre - BOX_HALF_WIDTH, q1), (centre + BOX_HALF_WIDTH, q3)], BLACK.mix(0.7).stroke_width(1))))?;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(centre - BOX_HALF_WIDTH, median), (centre + BOX_HALF_WIDTH, median)],
                BLACK.stroke_width(2),
            )))?;
            let y_px: Vec<f64> = values.iter().map(|v| (v - low) * y_px_per_unit).collect();
            let offsets = swarm_offsets(&y_px, f64::from(POINT_RADIUS_PX));
            chart
                .draw_series(values.iter().zip(offsets).map(|(&v, dx)| Circle::new((centre + dx * x_per_px, v), POINT_RADIUS_PX, colour.mix(0.8).filled())))?;
        }
        Ok(())
    })?;
    canvas.into_png()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_as_numpy() {
        // numpy.percentile([1, 2, 3, 4], [25, 50, 75]) = [1.75, 2.5, 3.25]
        let sorted = [1.0, 2.0, 3.0, 4.0];
        assert_eq!([percentile(&sorted, 0.25), percentile(&sorted, 0.5), percentile(&sorted, 0.75)], [1.75, 2.5, 3.25]);
        assert_eq!(percentile(&[7.0], 0.25), 7.0);
    }

    #[test]
    fn swarm_points_never_overlap() {
        // Ten equal values must spread sideways; points far apart stay on the centre line.
        let y = [5.0; 10];
        let offsets = swarm_offsets(&y, 3.0);
        for i in 0..10 {
            for j in 0..i {
                assert!((offsets[i] - offsets[j]).abs() >= 6.0 - 1e-9, "{offsets:?}");
            }
        }
        assert_eq!(swarm_offsets(&[0.0, 100.0, 200.0], 3.0), [0.0, 0.0, 0.0]);
    }
}
