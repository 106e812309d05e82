//! The in-memory bitmap every figure is drawn on, the embedded font, and PNG encoding.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use super::error::ReportError;
use super::palette::Rgb;

/// DejaVu Sans, subset to Latin-1, Greek and a few symbols (see `fonts/make_subset.sh` and the
/// licence beside it). Embedding it means no font has to be found on the machine. A character
/// outside the subset is drawn as the font's .notdef box, so it is visible, not dropped.
static FONT_BYTES: &[u8] = include_bytes!("fonts/DejaVuSans-subset.ttf");

/// Registered under plotters' default family name so that chart captions, tick labels and
/// legends (which default to "sans-serif") all use the embedded font.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// Largest width or height of a figure: 16,384 px keeps a figure under 800 MB of RGB in memory
/// while leaving room for a contact sheet of a 40 × 40 sweep at 400 px per cell.
pub(crate) const MAX_SIDE_PX: u32 = 16_384;

/// Grid line colours: light enough that the data stay in front.
pub(crate) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(243, 243, 243);

/// A text style in the embedded font.
pub(crate) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, size).into_font())
}

/// Draws a chart's legend in the house style (translucent white box, grey border), at `position`.
pub(crate) fn draw_legend<'a, 'b: 'a, X: Ranged, Y: Ranged>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> Result<(), ReportError> {
    chart.configure_series_labels().position(position).background_style(WHITE.mix(0.9)).border_style(RGBColor(150, 150, 150)).label_font(font(14.0)).draw()?;
    Ok(())
}

fn register_embedded_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok { Ok(()) } else { Err(ReportError::Drawing("the embedded font could not be parsed".into())) }
}

/// The drawing area type every figure draws on.
pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A white RGB image that can be drawn on with plotters and with [`Canvas::fill_disc`].
pub(crate) struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

/// An axis-aligned pixel rectangle, `x0..x1` × `y0..y1` (end-exclusive).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PixelRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Canvas {
    pub(crate) fn new(width: u32, height: u32) -> Result<Self, ReportError> {
        for (field, side) in [("figure width (px)", width), ("figure height (px)", height)] {
            if side == 0 || side > MAX_SIDE_PX {
                return Err(ReportError::invalid(field, side, format!("1..={MAX_SIDE_PX}")));
            }
        }
        register_embedded_font()?;
        let bytes = width as usize * height as usize * 3;
        Ok(Canvas { width, height, rgb: vec![255; bytes] })
    }

    /// Runs `draw` on a plotters drawing area covering the whole canvas.
    pub(crate) fn draw(&mut self, draw: impl FnOnce(&Area<'_>) -> Result<(), ReportError>) -> Result<(), ReportError> {
        let area = BitMapBackend::with_buffer(&mut self.rgb, (self.width, self.height)).into_drawing_area();
        draw(&area)?;
        area.present()?;
        Ok(())
    }

    /// Fills the disc of radius `radius` px centred at (`cx`, `cy`) px, clipped to `clip`.
    ///
    /// Written here rather than with plotters' `Circle` because plotters does not clip to a
    /// sub-area, and discs that cross the periodic box's edge must be cut at the box. Edges are
    /// anti-aliased with 4 × 4 supersampling (integer sample grid, so the result is exact and
    /// deterministic).
    pub(crate) fn fill_disc(&mut self, clip: PixelRect, cx: f64, cy: f64, radius: f64, colour: Rgb) {
        const SAMPLES: i32 = 4;
        let x0 = ((cx - radius).floor() as i32).max(clip.x0).max(0);
        let x1 = ((cx + radius).ceil() as i32 + 1).min(clip.x1).min(self.width as i32);
        let y0 = ((cy - radius).floor() as i32).max(clip.y0).max(0);
        let y1 = ((cy + radius).ceil() as i32 + 1).min(clip.y1).min(self.height as i32);
        let radius_squared = radius * radius;
        for py in y0..y1 {
            for px in x0..x1 {
                let mut inside = 0;
                for sy in 0..SAMPLES {
                    for sx in 0..SAMPLES {
                        let dx = f64::from(px) + (f64::from(sx) + 0.5) / f64::from(SAMPLES) - cx;
                        let dy = f64::from(py) + (f64::from(sy) + 0.5) / f64::from(SAMPLES) - cy;
                        if dx * dx + dy * dy <= radius_squared {
                            inside += 1;
                        }
                    }
                }
                if inside > 0 {
                    self.blend(px, py, colour, inside, SAMPLES * SAMPLES);
                }
            }
        }
    }

    /// Mixes `colour` into pixel (`x`, `y`) with weight `covered / total`.
    fn blend(&mut self, x: i32, y: i32, colour: Rgb, covered: i32, total: i32) {
        let offset = (y as usize * self.width as usize + x as usize) * 3;
        let pixel = &mut self.rgb[offset..offset + 3];
        for (channel, target) in pixel.iter_mut().zip([colour.0, colour.1, colour.2]) {
            let mixed = (i32::from(*channel) * (total - covered) + i32::from(target) * covered + total / 2) / total;
            *channel = mixed as u8;
        }
    }

    /// Encodes the canvas as an 8-bit RGB PNG with fixed settings (no timestamps, no gamma or
    /// text chunks), so equal pixels always give equal bytes.
    pub(crate) fn into_png(self) -> Result<Vec<u8>, ReportError> {
        encode(self.width, self.height, &[self], None)
    }
}

/// Encodes `frames` (all `width` × `height`) as one PNG; with `frame_delay_ms`, as an animated
/// PNG (APNG) that loops forever and shows each frame that long. Decoders without APNG support
/// show the first frame.
pub(crate) fn encode(width: u32, height: u32, frames: &[Canvas], frame_delay_ms: Option<u16>) -> Result<Vec<u8>, ReportError> {
    let encoding = |e: png::EncodingError| ReportError::Encoding(e.to_string());
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    encoder.set_filter(png::Filter::Adaptive);
    if let Some(delay_ms) = frame_delay_ms {
        encoder.set_animated(frames.len() as u32, 0).map_err(encoding)?;
        encoder.set_frame_delay(delay_ms, 1000).map_err(encoding)?;
    }
    let mut writer = encoder.write_header().map_err(encoding)?;
    for frame in frames {
        debug_assert_eq!((frame.width, frame.height), (width, height));
        writer.write_image_data(&frame.rgb).map_err(encoding)?;
    }
    writer.finish().map_err(encoding)?;
    Ok(bytes)
}

/// Side length `fixed_px + count · per_item_px` of a figure that grows with its content, checked
/// against [`MAX_SIDE_PX`] before any narrowing (so a huge `count` is an error, not an overflow).
pub(crate) fn grown_side_px(field: &'static str, fixed_px: u32, count: usize, per_item_px: u32) -> Result<u32, ReportError> {
    let side = u64::from(fixed_px).saturating_add((count as u64).saturating_mul(u64::from(per_item_px)));
    u32::try_from(side)
        .ok()
        .filter(|&side| side <= MAX_SIDE_PX)
        .ok_or_else(|| ReportError::invalid(field, side, format!("at most {MAX_SIDE_PX} px (fewer items or smaller panels)")))
}

/// Checks that every value is finite, naming the field and the first offending index.
pub(crate) fn require_finite<T: Into<f64> + Copy>(field: &'static str, values: &[T]) -> Result<(), ReportError> {
    match values.iter().position(|v| !(*v).into().is_finite()) {
        Some(i) => Err(ReportError::invalid(field, format!("{} at index {i}", values[i].into()), "a finite number")),
        None => Ok(()),
    }
}

/// `(low, high)` of finite values padded by `pad` of the span on each side; a single value or
/// an empty set gets a unit-wide range so that an axis can still be drawn.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (low, high) = values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !low.is_finite() {
        return (0.0, 1.0);
    }
    let span = high - low;
    if span <= f64::EPSILON * low.abs().max(1.0) {
        return (low - 0.5, high + 0.5);
    }
    (low - pad * span, high + pad * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_widens_by_the_requested_fraction() {
        assert_eq!(padded_range([0.0, 10.0].into_iter(), 0.1), (-1.0, 11.0));
        assert_eq!(padded_range([3.0, 3.0].into_iter(), 0.1), (2.5, 3.5));
        assert_eq!(padded_range(std::iter::empty(), 0.1), (0.0, 1.0));
    }

    #[test]
    fn full_coverage_replaces_the_pixel_and_half_coverage_mixes() {
        let mut canvas = Canvas::new(2, 1).unwrap();
        canvas.blend(0, 0, (0, 0, 0), 16, 16);
        canvas.blend(1, 0, (0, 0, 0), 8, 16);
        assert_eq!(&canvas.rgb[0..3], &[0, 0, 0]);
        // (255·8 + 0·8 + 8) / 16 = 128
        assert_eq!(&canvas.rgb[3..6], &[128, 128, 128]);
    }

    #[test]
    fn zero_sized_canvas_is_rejected() {
        assert!(matches!(Canvas::new(0, 10), Err(ReportError::InvalidInput { .. })));
    }
}
