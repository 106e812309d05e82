//! Cells as discs in the periodic box: one snapshot, a phase-diagram contact sheet (the paper's
//! Figs 3/6, S3–S10) and a time-lapse strip (S1/S2).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Area, Canvas, PixelRect, encode, font, grown_side_px, require_finite};
use super::error::ReportError;
use super::palette::{cell_type_colour, phase_colour, phase_colour_index, rgb, text_colour_on};

/// Disc radius in box units. The model's cells repel below a centre distance of about one unit
/// (initial minimum separation 1.0), so discs of diameter 1 show touching cells as touching.
pub const DISC_RADIUS: f64 = 0.5;

/// Height in pixels of the title band above a single snapshot's box.
pub const TITLE_BAND_PX: u32 = 28;

/// Smallest and largest box side, in pixels, of one drawn snapshot.
const MIN_PANEL_PX: u32 = 16;
const MAX_PANEL_PX: u32 = 4096;

const FRAME_GREY: RGBColor = RGBColor(150, 150, 150);
const MISSING_GREY: RGBColor = RGBColor(235, 235, 235);

/// One configuration of cells in the periodic box `[-half_width, half_width)²`.
#[derive(Clone, Debug)]
pub struct Snapshot<'a> {
    /// Cell centres, x coordinates (box units).
    pub x: &'a [f64],
    /// Cell centres, y coordinates (box units), same length as `x`.
    pub y: &'a [f64],
    /// Type of each cell (0 = blue, 1 = orange, …), same length as `x`.
    pub cell_type: &'a [u8],
    /// Half-width L of the periodic box.
    pub half_width: f64,
    /// Caption drawn above the box (a single snapshot or a strip frame).
    pub title: String,
}

/// One cell of a contact sheet: a final snapshot and, where the phase is known, its label
/// ("i" … "xv" are drawn in their phase colour).
#[derive(Clone, Debug)]
pub struct SheetCell<'a> {
    pub snapshot: Snapshot<'a>,
    pub label: Option<String>,
}

impl Snapshot<'_> {
    fn validate(&self) -> Result<(), ReportError> {
        if !(self.half_width.is_finite() && self.half_width > 0.0) {
            return Err(ReportError::invalid("snapshot.half_width", self.half_width, "a finite number > 0"));
        }
        for (field, len) in [("snapshot.y length", self.y.len()), ("snapshot.cell_type length", self.cell_type.len())] {
            if len != self.x.len() {
                return Err(ReportError::invalid(field, len, format!("{} (the length of x)", self.x.len())));
            }
        }
        require_finite("snapshot.x", self.x)?;
        require_finite("snapshot.y", self.y)
    }
}

fn check_panel_px(field: &'static str, px: u32) -> Result<(), ReportError> {
    if (MIN_PANEL_PX..=MAX_PANEL_PX).contains(&px) { Ok(()) } else { Err(ReportError::invalid(field, px, format!("{MIN_PANEL_PX}..={MAX_PANEL_PX}"))) }
}

/// Draws the cells of `snapshot` as discs filling the square `panel`, y pointing up. A disc that
/// crosses the box edge also appears, cut, on the opposite side, as in the periodic box.
fn draw_cells(canvas: &mut Canvas, panel: PixelRect, snapshot: &Snapshot) {
    let side = f64::from((panel.x1 - panel.x0).min(panel.y1 - panel.y0));
    let box_width = 2.0 * snapshot.half_width;
    let scale = side / box_width;
    let radius_px = (DISC_RADIUS * scale).max(1.0);
    for ((&x, &y), &cell_type) in snapshot.x.iter().zip(snapshot.y).zip(snapshot.cell_type) {
        let colour = cell_type_colour(cell_type);
        // Wrap into [-L, L) first: stored positions may sit just outside after a step.
        let x = (x + snapshot.half_width).rem_euclid(box_width);
        let y = (y + snapshot.half_width).rem_euclid(box_width);
        for shift_x in [-box_width, 0.0, box_width] {
            for shift_y in [-box_width, 0.0, box_width] {
                let cx = f64::from(panel.x0) + (x + shift_x) * scale;
                let cy = f64::from(panel.y0) + side - (y + shift_y) * scale;
                canvas.fill_disc(panel, cx, cy, radius_px, colour);
            }
        }
    }
}

fn draw_frame(area: &Area<'_>, panel: PixelRect) -> Result<(), ReportError> {
    area.draw(&Rectangle::new([(panel.x0, panel.y0), (panel.x1 - 1, panel.y1 - 1)], FRAME_GREY.stroke_width(1)))?;
    Ok(())
}

fn centred(size: f64) -> TextStyle<'static> {
    font(size).pos(Pos::new(HPos::Center, VPos::Center))
}

/// One snapshot: a `size_px` × `size_px` box below a [`TITLE_BAND_PX`]-high title band.
pub fn snapshot_png(snapshot: &Snapshot, size_px: u32) -> Result<Vec<u8>, ReportError> {
    check_panel_px("size_px", size_px)?;
    snapshot.validate()?;
    snapshot_canvas(snapshot, size_px)?.into_png()
}

fn snapshot_canvas(snapshot: &Snapshot, size_px: u32) -> Result<Canvas, ReportError> {
    let mut canvas = Canvas::new(size_px, size_px + TITLE_BAND_PX)?;
    let panel = PixelRect { x0: 0, y0: TITLE_BAND_PX as i32, x1: size_px as i32, y1: (size_px + TITLE_BAND_PX) as i32 };
    draw_cells(&mut canvas, panel, snapshot);
    canvas.draw(|area| {
        draw_frame(area, panel)?;
        area.draw(&Text::new(snapshot.title.clone(), (size_px as i32 / 2, TITLE_BAND_PX as i32 / 2), centred(16.0)))?;
        Ok(())
    })?;
    Ok(canvas)
}

/// Most frames of one animation: enough for a log-spaced time lapse, small enough that the
/// file stays a few megabytes.
const MAX_ANIMATION_FRAMES: usize = 500;

/// Animated time lapse: `frames` as an animated PNG (APNG; Chromium, Firefox and Safari play it,
/// other viewers show the first frame), each frame drawn like [`snapshot_png`] with its own
/// title, shown for `frame_delay_ms` milliseconds, looping forever. APNG rather than GIF: it
/// keeps the exact colours (no 256-colour quantisation) and needs no encoder beyond `png`.
pub fn animation_png(frames: &[Snapshot], size_px: u32, frame_delay_ms: u16) -> Result<Vec<u8>, ReportError> {
    check_panel_px("size_px", size_px)?;
    if frames.is_empty() || frames.len() > MAX_ANIMATION_FRAMES {
        return Err(ReportError::invalid("frames length", frames.len(), format!("1..={MAX_ANIMATION_FRAMES}")));
    }
    if frame_delay_ms == 0 {
        return Err(ReportError::invalid("frame_delay_ms", 0, "1..=65535"));
    }
    for frame in frames {
        frame.validate()?;
    }
    let canvases = frames.iter().map(|frame| snapshot_canvas(frame, size_px)).collect::<Result<Vec<_>, _>>()?;
    encode(size_px, size_px + TITLE_BAND_PX, &canvases, Some(frame_delay_ms))
}

/// Layout of a contact sheet, in pixels.
const SHEET_TITLE_Y: i32 = 20;
const SHEET_AXIS_NAME_Y: i32 = 46;
const SHEET_COLUMN_LABEL_Y: i32 = 66;
const SHEET_TOP: i32 = 80;
const SHEET_LEFT: i32 = 90;
const SHEET_MARGIN: i32 = 12;
/// Blank pixels between neighbouring panels, split over both sides.
const SHEET_GAP: i32 = 4;

/// The names of a contact sheet's two axes, drawn above the row labels and the column labels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetAxes<'a> {
    pub rows: &'a str,
    pub columns: &'a str,
}

/// The phase diagram's axes: J_BB down, J_OO across.
pub const PHASE_DIAGRAM_AXES: SheetAxes<'static> = SheetAxes { rows: "J_BB", columns: "J_OO" };

/// Contact sheet: row `r`, column `c` shows `cells[r * cols.len() + c]` (a grey panel where it is
/// `None`). Rows are labelled with `rows`, columns with `cols`, under the axis names `axes`
/// (for a phase diagram, [`PHASE_DIAGRAM_AXES`] and the J values); each panel is `cell_px`
/// square and carries its phase label, if any, in the top-left corner. The snapshots' own titles
/// are not drawn (the row and column say it all).
pub fn contact_sheet_png(
    rows: &[String],
    cols: &[String],
    axes: SheetAxes,
    cells: &[Option<SheetCell>],
    title: &str,
    cell_px: u32,
) -> Result<Vec<u8>, ReportError> {
    check_panel_px("cell_px", cell_px)?;
    if rows.is_empty() || cols.is_empty() {
        return Err(ReportError::invalid("rows × cols", format!("{} × {}", rows.len(), cols.len()), "at least 1 × 1"));
    }
    if cells.len() != rows.len() * cols.len() {
        return Err(ReportError::invalid("cells length", cells.len(), format!("{} (rows × cols, row-major)", rows.len() * cols.len())));
    }
    for cell in cells.iter().flatten() {
        cell.snapshot.validate()?;
    }
    let cell = cell_px as i32;
    let width = grown_side_px("contact sheet width", (SHEET_LEFT + SHEET_MARGIN) as u32, cols.len(), cell_px)? as i32;
    let height = grown_side_px("contact sheet height", (SHEET_TOP + SHEET_MARGIN) as u32, rows.len(), cell_px)? as i32;
    let mut canvas = Canvas::new(width as u32, height as u32)?;
    let panel_at = |index: usize| {
        let (row, col) = ((index / cols.len()) as i32, (index % cols.len()) as i32);
        let x0 = SHEET_LEFT + col * cell + SHEET_GAP / 2;
        let y0 = SHEET_TOP + row * cell + SHEET_GAP / 2;
        PixelRect { x0, y0, x1: x0 + cell - SHEET_GAP, y1: y0 + cell - SHEET_GAP }
    };
    for (index, sheet_cell) in cells.iter().enumerate() {
        if let Some(sheet_cell) = sheet_cell {
            draw_cells(&mut canvas, panel_at(index), &sheet_cell.snapshot);
        }
    }
    let label_size = (f64::from(cell_px) / 9.0).clamp(10.0, 24.0);
    canvas.draw(|area| {
        let columns_centre = SHEET_LEFT + cols.len() as i32 * cell / 2;
        area.draw(&Text::new(title.to_string(), (width / 2, SHEET_TITLE_Y), centred(20.0)))?;
        area.draw(&Text::new(axes.columns.to_string(), (columns_centre, SHEET_AXIS_NAME_Y), centred(16.0)))?;
        area.draw(&Text::new(axes.rows.to_string(), (SHEET_LEFT / 2, SHEET_COLUMN_LABEL_Y), centred(16.0)))?;
        for (c, value) in cols.iter().enumerate() {
            let x = SHEET_LEFT + c as i32 * cell + cell / 2;
            area.draw(&Text::new(value.clone(), (x, SHEET_COLUMN_LABEL_Y), centred(14.0)))?;
        }
        for (r, value) in rows.iter().enumerate() {
            let y = SHEET_TOP + r as i32 * cell + cell / 2;
            area.draw(&Text::new(value.clone(), (SHEET_LEFT / 2, y), centred(14.0)))?;
        }
        for (index, sheet_cell) in cells.iter().enumerate() {
            let panel = panel_at(index);
            match sheet_cell {
                None => {
                    area.draw(&Rectangle::new([(panel.x0, panel.y0), (panel.x1 - 1, panel.y1 - 1)], MISSING_GREY.filled()))?;
                    let centre = ((panel.x0 + panel.x1) / 2, (panel.y0 + panel.y1) / 2);
                    area.draw(&Text::new("no data", centre, centred(label_size).color(&FRAME_GREY)))?;
                }
                Some(sheet_cell) => {
                    draw_frame(area, panel)?;
                    if let Some(label) = &sheet_cell.label {
                        draw_phase_tag(area, panel, label, label_size)?;
                    }
                }
            }
        }
        Ok(())
    })?;
    canvas.into_png()
}

/// The phase label in the panel's top-left corner, on its phase colour where it is a numeral.
fn draw_phase_tag(area: &Area<'_>, panel: PixelRect, label: &str, size: f64) -> Result<(), ReportError> {
    let background = phase_colour_index(label).map(phase_colour).unwrap_or((255, 255, 255));
    let style = font(size);
    let (text_width, _) = area.estimate_text_size(label, &style)?;
    let tag_height = (size * 1.3) as i32;
    let tag_width = text_width as i32 + tag_height / 2;
    let corner = (panel.x0 + 1, panel.y0 + 1);
    let far = (corner.0 + tag_width, corner.1 + tag_height);
    area.draw(&Rectangle::new([corner, far], rgb(background).filled()))?;
    area.draw(&Rectangle::new([corner, far], FRAME_GREY.stroke_width(1)))?;
    let centre = ((corner.0 + far.0) / 2, (corner.1 + far.1) / 2);
    area.draw(&Text::new(label.to_string(), centre, centred(size).color(&text_colour_on(background))))?;
    Ok(())
}

const STRIP_TITLE_BAND: i32 = 34;
const STRIP_FRAME_TITLE_BAND: i32 = 22;

/// Time-lapse strip: `frames` left to right, each a `cell_px` box under its own title (e.g.
/// "t = 10⁴"), with `title` above the strip.
pub fn strip_png(frames: &[Snapshot], cell_px: u32, title: &str) -> Result<Vec<u8>, ReportError> {
    check_panel_px("cell_px", cell_px)?;
    if frames.is_empty() {
        return Err(ReportError::invalid("frames length", 0, "at least 1"));
    }
    for frame in frames {
        frame.validate()?;
    }
    let cell = cell_px as i32;
    let width = grown_side_px("strip width", 2 * SHEET_MARGIN as u32, frames.len(), cell_px)? as i32;
    let height = STRIP_TITLE_BAND + STRIP_FRAME_TITLE_BAND + cell + SHEET_MARGIN;
    let mut canvas = Canvas::new(width as u32, height as u32)?;
    let panel_at = |index: usize| {
        let x0 = SHEET_MARGIN + index as i32 * cell + SHEET_GAP / 2;
        let y0 = STRIP_TITLE_BAND + STRIP_FRAME_TITLE_BAND;
        PixelRect { x0, y0, x1: x0 + cell - SHEET_GAP, y1: y0 + cell - SHEET_GAP }
    };
    for (index, frame) in frames.iter().enumerate() {
        draw_cells(&mut canvas, panel_at(index), frame);
    }
    canvas.draw(|area| {
        area.draw(&Text::new(title.to_string(), (width / 2, STRIP_TITLE_BAND / 2), centred(18.0)))?;
        for (index, frame) in frames.iter().enumerate() {
            let panel = panel_at(index);
            draw_frame(area, panel)?;
            let centre = ((panel.x0 + panel.x1) / 2, STRIP_TITLE_BAND + STRIP_FRAME_TITLE_BAND / 2);
            area.draw(&Text::new(frame.title.clone(), centre, centred(14.0)))?;
        }
        Ok(())
    })?;
    canvas.into_png()
}
