//! Figures of the report: pure functions that turn in-memory data into PNG bytes, plus a static
//! HTML page writer ([`html`]).
//!
//! Every figure function validates its input, draws into an in-memory RGB bitmap with
//! `plotters` and encodes it with fixed PNG settings, so the same input always gives the same
//! bytes (the report can be archived and diffed). Text is drawn with an embedded subset of
//! DejaVu Sans through `ab_glyph`: no system font library is needed, so a fresh machine renders
//! the same pixels.
//!
//! Figure families, one file each:
//! - [`snapshot_png`], [`contact_sheet_png`], [`strip_png`], [`animation_png`]: cells as discs in
//!   the periodic box (single snapshot, phase-diagram contact sheet, time-lapse strip, and the
//!   same time lapse as an animated PNG);
//! - [`diagram_png`]: persistence diagram;
//! - [`heatmap_png`]: H1 persistence image;
//! - [`curves_png`]: H0 persistence image as a curve, persistence curves, RDF/ADF;
//! - [`scatter_png`], [`scatter_with_ellipses_png`]: 2-D embeddings coloured by phase or by a
//!   parameter, optionally with each phase's fitted Gaussian drawn as a dashed ellipse;
//! - [`swarm_box_png`]: beeswarm and box plot per group (distances to a phase's centre);
//! - [`bar_chart_png`]: accuracy bars, ours beside the paper's;
//! - [`confusion_png`]: confusion matrices;
//! - [`tile_map_png`]: a tissue section's windows coloured by cluster.

mod bars;
mod canvas;
mod confusion;
mod curves;
mod diagram;
mod error;
mod heatmap;
pub mod html;
mod palette;
mod scatter;
mod snapshot;
mod swarm;
mod tilemap;
pub use bars::bar_chart_png;
pub use confusion::confusion_png;
pub use curves::curves_png;
pub use diagram::diagram_png;
pub use error::ReportError;
pub use heatmap::heatmap_png;
pub use palette::{ELLIPSE_HALO, PHASE_PALETTE, Rgb, cell_type_colour, phase_colour, phase_colour_index, viridis};
pub use scatter::{ColourBy, Ellipse, ordered_categories, scatter_png, scatter_with_ellipses_png};
pub use snapshot::{DISC_RADIUS, PHASE_DIAGRAM_AXES, SheetAxes, SheetCell, Snapshot, TITLE_BAND_PX, animation_png, contact_sheet_png, snapshot_png, strip_png};
pub use swarm::{percentile, swarm_box_png};
pub use tilemap::{MapTile, tile_map_png};
