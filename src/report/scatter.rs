//! 2-D embeddings (UMAP, PHATE, PCA, AE) coloured by phase or by a parameter (Figs 4/7).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, font, padded_range, require_finite};
use super::error::ReportError;
use super::heatmap::draw_colour_bar;
use super::palette::{phase_colour, phase_colour_index, rgb, viridis_between};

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
fn ordered_categories(labels: &[String]) -> Vec<&str> {
    let mut categories: Vec<&str> = labels.iter().map(String::as_str).collect();
    categories.sort_by_key(|label| (phase_colour_index(label).unwrap_or(usize::MAX), *label));
    categories.dedup();
    categories
}

/// Scatter plot of a 2-D embedding, axes "dimension 1" and "dimension 2".
pub fn scatter_png(points: &[[f32; 2]], colour_by: ColourBy, title: &str) -> Result<Vec<u8>, ReportError> {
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
    let (x_low, x_high) = padded_range(points.iter().map(|p| f64::from(p[0])), 0.05);
    let (y_low, y_high) = padded_range(points.iter().map(|p| f64::from(p[1])), 0.05);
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
                let categories = ordered_categories(labels);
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
