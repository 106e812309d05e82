//! 2-D embeddings (UMAP, PHATE, PCA, AE) coloured by phase or by a parameter (Figs 4/7).

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, font, padded_range, require_finite};
use super::error::ReportError;
use super::heatmap::draw_colour_bar;
use super::palette::{ELLIPSE_HALO, phase_colour, phase_colour_index, rgb, viridis_between};

const HEIGHT_PX: u32 = 560;
const PLOT_WIDTH_PX: u32 = 600;
const LEGEND_WIDTH_PX: u32 = 110;
const POINT_RADIUS_PX: i32 = 3;
const LEGEND_TOP_PX: i32 = 60;
const LEGEND_ROW_PX: i32 = 22;
/// Colours of categories that are not phase numerals: light to dark grey.
const NON_PHASE_GREYS: [(u8, u8, u8); 3] = [(0xbb, 0xbb, 0xbb), (0x88, 0x88, 0x88), (0x55, 0x55, 0x55)];

/// How to colour the points of [`scatter_png`].
#[derive(Clone, Debug)]
pub enum ColourBy {
    /// One category label per point (e.g. the phase). Roman numerals "i" … "xv" get their fixed
    /// phase colour; other labels follow, sorted, in the remaining palette order.
    Categorical(Vec<String>),
    /// One value per point (e.g. J_BB), on a viridis_between scale with a colour bar named by the string.
    Continuous(Vec<f64>, String),
}

/// Categories in drawing and legend order: Roman-numeral phases by number, then other labels
/// sorted as strings (so the order does not depend on the order of the points).
pub fn ordered_categories(labels: &[String]) -> Vec<&str> {
    let mut categories: Vec<&str> = labels.iter().map(String::as_str).collect();
    categories.sort_by_key(|label| (phase_colour_index(label).unwrap_or(usize::MAX), *label));
    categories.dedup();
    categories
}

/// A dashed ellipse drawn over a categorical scatter in its category's colour, edged in
/// [`ELLIPSE_HALO`] so that it shows over its own points: a Gaussian's
/// contour (the report's per-phase mixture fits).
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipse {
    pub category: String,
    pub centre: [f64; 2],
    /// Semi-axes, the first along `angle`.
    pub semi_axes: [f64; 2],
    /// Radians from the x axis.
    pub angle: f64,
}

impl Ellipse {
    /// Points on the ellipse, closed (the first repeated at the end).
    fn outline(&self, segments: usize) -> Vec<(f64, f64)> {
        let (sin, cos) = self.angle.sin_cos();
        (0..=segments)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / segments as f64;
                let (u, v) = (self.semi_axes[0] * t.cos(), self.semi_axes[1] * t.sin());
                (self.centre[0] + u * cos - v * sin, self.centre[1] + u * sin + v * cos)
            })
            .collect()
    }
}

/// Segments of a drawn ellipse: smooth at the plot's size.
const ELLIPSE_SEGMENTS: usize = 96;
/// An ellipse's dash and gap lengths, in pixels.
const ELLIPSE_DASH_PX: u32 = 6;
const ELLIPSE_GAP_PX: u32 = 4;

/// Scatter plot of a 2-D embedding, axes "dimension 1" and "dimension 2".
pub fn scatter_png(points: &[[f32; 2]], colour_by: ColourBy, title: &str) -> Result<Vec<u8>, ReportError> {
    scatter_with_ellipses_png(points, colour_by, &[], title)
}

/// [`scatter_png`] with dashed `ellipses` over the points, each in its category's colour; the axes
/// grow to show them whole. Ellipses need categorical colouring, and every ellipse's category
/// must be among the points' labels.
pub fn scatter_with_ellipses_png(points: &[[f32; 2]], colour_by: ColourBy, ellipses: &[Ellipse], title: &str) -> Result<Vec<u8>, ReportError> {
    if points.is_empty() {
        return Err(ReportError::invalid("points length", 0, "at least 1"));
    }
    if let Some(i) = points.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err(ReportError::invalid("points", format!("{:?} at index {i}", points[i]), "finite coordinates"));
    }
    let colour_count = match &colour_by {
        ColourBy::Categorical(labels) => labels.len(),
        ColourBy::Continuous(values, _) => {
            require_finite("colour values", values)?;
            values.len()
        }
    };
    if colour_count != points.len() {
        return Err(ReportError::invalid("colour_by length", colour_count, format!("{} (one per point)", points.len())));
    }
    let outlines: Vec<Vec<(f64, f64)>> = ellipses.iter().map(|e| e.outline(ELLIPSE_SEGMENTS)).collect();
    if let Some(i) = ellipses.iter().position(|e| !(e.centre.iter().chain(&e.semi_axes).all(|v| v.is_finite()) && e.angle.is_finite())) {
        return Err(ReportError::invalid("ellipses", format!("{:?} at index {i}", ellipses[i]), "finite centre, semi-axes and angle"));
    }
    let categories = match &colour_by {
        ColourBy::Categorical(labels) => ordered_categories(labels),
        ColourBy::Continuous(..) if ellipses.is_empty() => Vec::new(),
        ColourBy::Continuous(..) => return Err(ReportError::invalid("ellipses", ellipses.len(), "none with continuous colouring")),
    };
    if let Some(e) = ellipses.iter().find(|e| !categories.contains(&e.category.as_str())) {
        return Err(ReportError::invalid("ellipse category", &e.category, "one of the points' labels"));
    }
    let along = |axis: usize| points.iter().map(move |p| f64::from(p[axis])).chain(outlines.iter().flatten().map(move |q| if axis == 0 { q.0 } else { q.1 }));
    let (x_low, x_high) = padded_range(along(0), 0.05);
    let (y_low, y_high) = padded_range(along(1), 0.05);
    let mut canvas = Canvas::new(PLOT_WIDTH_PX + LEGEND_WIDTH_PX, HEIGHT_PX)?;
    canvas.draw(|area| {
        let (plot_area, legend_area) = area.split_horizontally(PLOT_WIDTH_PX);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(title, font(18.0))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(x_low..x_high, y_low..y_high)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_desc("dimension 1")
            .y_desc("dimension 2")
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        let at = |p: &[f32; 2]| (f64::from(p[0]), f64::from(p[1]));
        match &colour_by {
            ColourBy::Categorical(labels) => {
                let mut fallback_rank = 0;
                let mut legend = Vec::with_capacity(categories.len());
                let mut colours = Vec::with_capacity(categories.len());
                for category in &categories {
                    // Labels that are not phases ("unlabelled", …) get greys, so no phase colour
                    // is reused for them.
                    let colour = match phase_colour_index(category) {
                        Some(index) => phase_colour(index),
                        None => {
                            fallback_rank += 1;
                            NON_PHASE_GREYS[(fallback_rank - 1) % NON_PHASE_GREYS.len()]
                        }
                    };
                    colours.push(colour);
                    legend.push((category.to_string(), colour));
                }
                // Non-phase categories first, underneath the phases.
                let mut drawing_order: Vec<usize> = (0..categories.len()).collect();
                drawing_order.sort_by_key(|&i| phase_colour_index(categories[i]).is_some());
                for index in drawing_order {
                    let (category, colour) = (&categories[index], colours[index]);
                    let style = rgb(colour).mix(0.85).filled();
                    let members = points.iter().zip(labels).filter(|(_, label)| label == category);
                    chart.draw_series(members.map(|(p, _)| Circle::new(at(p), POINT_RADIUS_PX, style)))?;
                }
                for (ellipse, outline) in ellipses.iter().zip(&outlines) {
                    let index = categories.iter().position(|c| *c == ellipse.category).expect("checked above");
                    // A dark halo under each dash: the outline lies over its own phase's points,
                    // which are drawn in (almost) the same colour and would hide it otherwise.
                    let dashes = |colour: RGBColor, width| DashedPathElement::new(outline.clone(), ELLIPSE_DASH_PX, ELLIPSE_GAP_PX, colour.stroke_width(width));
                    chart.draw_series([dashes(rgb(ELLIPSE_HALO), 4), dashes(rgb(colours[index]), 2)])?;
                }
                // Drawn beside the plot rather than inside it, so the legend never hides points.
                for (row, (category, colour)) in legend.iter().enumerate() {
                    let y = LEGEND_TOP_PX + row as i32 * LEGEND_ROW_PX;
                    legend_area.draw(&Circle::new((16, y), 6, rgb(*colour).filled()))?;
                    legend_area.draw(&Text::new(category.clone(), (30, y), font(14.0).pos(Pos::new(HPos::Left, VPos::Center))))?;
                }
            }
            ColourBy::Continuous(values, name) => {
                let (low, high) = padded_range(values.iter().copied(), 0.0);
                chart.draw_series(points.iter().zip(values).map(|(p, &v)| Circle::new(at(p), POINT_RADIUS_PX, viridis_between(v, low, high).filled())))?;
                legend_area.draw(&Text::new(name.clone(), (10, 30), font(15.0)))?;
                draw_colour_bar(&legend_area, low, high)?;
            }
        }
        Ok(())
    })?;
    canvas.into_png()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numerals_come_first_in_numeric_order_then_other_labels_sorted() {
        let labels: Vec<String> = ["x", "mixed", "ii", "iv", "ii", "engulfed"].map(String::from).into();
        assert_eq!(ordered_categories(&labels), ["ii", "iv", "x", "engulfed", "mixed"]);
    }
}
