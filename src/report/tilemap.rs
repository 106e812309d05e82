//! A tissue section's windows coloured by the cluster their features fell into: the
//! unsupervised classification mapped back to space (`diagrams --tile` → features → embed →
//! cluster → this picture), with the cells on top in their type's colour.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Canvas, GRID_BOLD, GRID_LIGHT, font, require_finite};
use super::error::ReportError;
use super::palette::{cell_type_colour, phase_colour, rgb};

const PLOT_SIDE_PX: u32 = 640;
const LEGEND_WIDTH_PX: u32 = 150;
const LEGEND_TOP_PX: i32 = 60;
const LEGEND_ROW_PX: i32 = 22;
/// Opacity of a window's fill: the cells drawn over it stay visible.
const TILE_OPACITY: f64 = 0.45;

/// One window of the map: its lower-left corner and the cluster it was put in.
#[derive(Clone, Debug, PartialEq)]
pub struct MapTile {
    pub corner: [f64; 2],
    pub cluster: String,
}

/// The map of `tiles` (all of side `size`), clusters in the legend in natural order of their
/// names ("2" before "10"), and `cells` (position, type) drawn as dots over them.
pub fn tile_map_png(tiles: &[MapTile], size: f64, cells: &[([f64; 2], u8)], title: &str) -> Result<Vec<u8>, ReportError> {
    if tiles.is_empty() {
        return Err(ReportError::invalid("tiles length", 0, "at least 1"));
    }
    if !(size.is_finite() && size > 0.0) {
        return Err(ReportError::invalid("tile size", size, "a finite value > 0"));
    }
    let corners: Vec<f64> = tiles.iter().flat_map(|t| t.corner).collect();
    require_finite("tile corners", &corners)?;
    let positions: Vec<f64> = cells.iter().flat_map(|(p, _)| *p).collect();
    require_finite("cell positions", &positions)?;
    let mut clusters: Vec<&str> = tiles.iter().map(|t| t.cluster.as_str()).collect();
    clusters.sort_by_key(|name| (name.parse::<u64>().unwrap_or(u64::MAX), *name));
    clusters.dedup();
    // One square view around every window (and every cell), so a window stays square.
    let low = |axis: usize| tiles.iter().map(|t| t.corner[axis]).chain(cells.iter().map(|(p, _)| p[axis])).fold(f64::INFINITY, f64::min);
    let high = |axis: usize| tiles.iter().map(|t| t.corner[axis] + size).chain(cells.iter().map(|(p, _)| p[axis])).fold(f64::NEG_INFINITY, f64::max);
    let side = (high(0) - low(0)).max(high(1) - low(1));
    let (x0, y0) = (low(0), low(1));
    let mut canvas = Canvas::new(PLOT_SIDE_PX + LEGEND_WIDTH_PX, PLOT_SIDE_PX)?;
    canvas.draw(|area| {
        let (plot_area, legend_area) = area.split_horizontally(PLOT_SIDE_PX);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(title, font(18.0))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x0 + side, y0..y0 + side)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .x_desc("x")
            .y_desc("y")
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .draw()?;
        let colour_of = |cluster: &str| phase_colour(clusters.iter().position(|c| *c == cluster).expect("every cluster is listed"));
        chart.draw_series(tiles.iter().map(|t| {
            let [x, y] = t.corner;
            Rectangle::new([(x, y), (x + size, y + size)], rgb(colour_of(&t.cluster)).mix(TILE_OPACITY).filled())
        }))?;
        chart.draw_series(cells.iter().map(|&([x, y], t)| Circle::new((x, y), 1, rgb(cell_type_colour(t)).filled())))?;
        for (row, cluster) in clusters.iter().enumerate() {
            let y = LEGEND_TOP_PX + row as i32 * LEGEND_ROW_PX;
            legend_area.draw(&Rectangle::new([(10, y - 7), (24, y + 7)], rgb(colour_of(cluster)).mix(TILE_OPACITY).filled()))?;
            legend_area.draw(&Text::new(format!("cluster {cluster}"), (32, y), font(14.0).pos(Pos::new(HPos::Left, VPos::Center))))?;
        }
        Ok(())
    })?;
    canvas.into_png()
}
