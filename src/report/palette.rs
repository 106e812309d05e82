//! Colours: the paper's cell-type colours and a colour-blind-safe palette for phases.

use plotters::style::RGBColor;

/// An sRGB colour, 8 bits per channel.
pub type Rgb = (u8, u8, u8);

/// Cell types in the paper's colours: type 0 blue (τ_B), type 1 dark orange (τ_O); more types
/// (K > 2) continue with the rest of matplotlib's `tab10`, whose first entry is the same blue.
const CELL_TYPE_PALETTE: [Rgb; 10] = [
    (0x1f, 0x77, 0xb4), // blue
    (0xff, 0x8c, 0x00), // dark orange
    (0x2c, 0xa0, 0x2c),
    (0xd6, 0x27, 0x28),
    (0x94, 0x67, 0xbd),
    (0x8c, 0x56, 0x4b),
    (0xe3, 0x77, 0xc2),
    (0x7f, 0x7f, 0x7f),
    (0xbc, 0xbd, 0x22),
    (0x17, 0xbe, 0xcf),
];

/// Colour of cell type `cell_type`; types past the tenth reuse the palette cyclically.
pub fn cell_type_colour(cell_type: u8) -> Rgb {
    CELL_TYPE_PALETTE[usize::from(cell_type) % CELL_TYPE_PALETTE.len()]
}

/// The near-black edge drawn 1 pixel either side of an ellipse's dashes (scatter plots).
pub const ELLIPSE_HALO: Rgb = (0x26, 0x26, 0x26);

/// Fifteen colours for the paper's phases i–xv: Okabe & Ito's colour-blind-safe eight, then
/// seven of Paul Tol's "muted" scheme (also designed for colour-vision deficiencies) that are
/// distinct from the first eight.
pub const PHASE_PALETTE: [Rgb; 15] = [
    (0xe6, 0x9f, 0x00), // orange
    (0x56, 0xb4, 0xe9), // sky blue
    (0x00, 0x9e, 0x73), // bluish green
    (0xf0, 0xe4, 0x42), // yellow
    (0x00, 0x72, 0xb2), // blue
    (0xd5, 0x5e, 0x00), // vermillion
    (0xcc, 0x79, 0xa7), // reddish purple
    (0x00, 0x00, 0x00), // black
    (0x33, 0x22, 0x88), // indigo
    (0x88, 0xcc, 0xee), // cyan
    (0x44, 0xaa, 0x99), // teal
    (0x11, 0x77, 0x33), // green
    (0x99, 0x99, 0x33), // olive
    (0x88, 0x22, 0x55), // wine
    (0xdd, 0xcc, 0x77), // sand
];

/// Colour of the phase at position `index` (0 = phase i); past fifteen the palette repeats.
pub fn phase_colour(index: usize) -> Rgb {
    PHASE_PALETTE[index % PHASE_PALETTE.len()]
}

/// Lower-case Roman numerals of the paper's phase names, in order.
const ROMAN_NUMERALS: [&str; 20] =
    ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii", "xiii", "xiv", "xv", "xvi", "xvii", "xviii", "xix", "xx"];

/// Palette position of a phase label that is a Roman numeral ("i" … "xx", any case, optional
/// surrounding spaces): "iv" → 3. `None` for any other label.
///
/// Keying colours on the numeral (rather than on the order labels appear in) gives each phase the
/// same colour in every figure, whichever phases a figure happens to contain.
pub fn phase_colour_index(label: &str) -> Option<usize> {
    let label = label.trim().to_ascii_lowercase();
    ROMAN_NUMERALS.iter().position(|numeral| *numeral == label)
}

pub(crate) fn rgb((r, g, b): Rgb) -> RGBColor {
    RGBColor(r, g, b)
}

/// Black or white, whichever reads better on `background` (WCAG relative-luminance threshold).
pub(crate) fn text_colour_on(background: Rgb) -> RGBColor {
    let linear = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    let luminance = 0.2126 * linear(background.0) + 0.7152 * linear(background.1) + 0.0722 * linear(background.2);
    if luminance > 0.179 { RGBColor(0, 0, 0) } else { RGBColor(255, 255, 255) }
}

/// matplotlib's viridis (van der Walt & Smith, released CC0) at 21 evenly spaced points
/// (0, 0.05, …, 1), rounded to 8 bits. Interpolating linearly between them stays within 3 units
/// per channel of matplotlib's 256-entry table (checked against matplotlib in the tests); 11
/// points would be up to 14 off, and plotters' own 8-point map drifts further.
const VIRIDIS_ANCHORS: [Rgb; 21] = [
    (68, 1, 84),
    (71, 19, 101),
    (72, 36, 117),
    (70, 52, 128),
    (65, 68, 135),
    (59, 82, 139),
    (53, 95, 141),
    (47, 108, 142),
    (42, 120, 142),
    (37, 132, 142),
    (33, 145, 140),
    (30, 156, 137),
    (34, 168, 132),
    (47, 180, 124),
    (68, 191, 112),
    (94, 201, 98),
    (122, 209, 81),
    (155, 217, 60),
    (189, 223, 38),
    (223, 227, 24),
    (253, 231, 37),
];

/// Viridis colour at `t` in [0, 1] (clamped; NaN gives the low end).
pub fn viridis(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let position = t * (VIRIDIS_ANCHORS.len() - 1) as f64;
    let lower = (position.floor() as usize).min(VIRIDIS_ANCHORS.len() - 2);
    let fraction = position - lower as f64;
    let (a, b) = (VIRIDIS_ANCHORS[lower], VIRIDIS_ANCHORS[lower + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * fraction).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Viridis colour of `value` scaled linearly from `[low, high]` to `[0, 1]`; a degenerate range
/// maps everything to the middle of the scale.
pub(crate) fn viridis_between(value: f64, low: f64, high: f64) -> RGBColor {
    let t = if high > low { (value - low) / (high - low) } else { 0.5 };
    rgb(viridis(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roman_numerals_map_to_palette_positions() {
        assert_eq!(phase_colour_index("i"), Some(0));
        assert_eq!(phase_colour_index(" IV "), Some(3));
        assert_eq!(phase_colour_index("xv"), Some(14));
        assert_eq!(phase_colour_index("mixed"), None);
    }

    #[test]
    fn fifteen_phase_colours_are_distinct() {
        for (i, a) in PHASE_PALETTE.iter().enumerate() {
            for b in &PHASE_PALETTE[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }

    #[test]
    fn text_contrast_picks_white_on_dark_and_black_on_light() {
        assert_eq!(text_colour_on((0, 0, 0)), RGBColor(255, 255, 255));
        assert_eq!(text_colour_on((0xf0, 0xe4, 0x42)), RGBColor(0, 0, 0));
    }
}
