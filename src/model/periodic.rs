//! The periodic square box [-L, L)²: wrapping and minimum-image separations.

/// A periodic square box of half-width L.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicBox {
    half_width: f64,
    width: f64,
    inv_width: f64,
}

impl PeriodicBox {
    /// The box [-half_width, half_width)²; `half_width` must be finite and > 0.
    pub fn new(half_width: f64) -> Self {
        let width = 2.0 * half_width;
        PeriodicBox { half_width, width, inv_width: 1.0 / width }
    }

    /// L.
    pub fn half_width(&self) -> f64 {
        self.half_width
    }

    /// 2L.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The coordinate's image in [-L, L).
    #[inline]
    pub fn wrap(&self, x: f64) -> f64 {
        let w = x - self.width * ((x + self.half_width) * self.inv_width).floor();
        // Rounding can land exactly on +L (e.g. x = -L - 1e-17); that point is -L's image.
        if w >= self.half_width {
            w - self.width
        } else if w < -self.half_width {
            w + self.width
        } else {
            w
        }
    }

    /// The shift (a multiple of 2L, exact) that turns the raw separation `d` into its minimum image.
    #[inline]
    pub fn image_shift(&self, d: f64) -> f64 {
        -self.width * (d * self.inv_width).round()
    }

    /// The minimum-image version of the separation `d`, in [-L, L] up to rounding.
    #[inline]
    pub fn minimum_image(&self, d: f64) -> f64 {
        d + self.image_shift(d)
    }

    /// Squared minimum-image distance between two points.
    #[inline]
    pub fn distance_squared(&self, ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
        let dx = self.minimum_image(bx - ax);
        let dy = self.minimum_image(by - ay);
        dx * dx + dy * dy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_maps_into_half_open_box() {
        let b = PeriodicBox::new(20.0);
        for &(x, expected) in &[(0.0, 0.0), (19.5, 19.5), (20.0, -20.0), (20.5, -19.5), (-20.0, -20.0), (-20.5, 19.5), (60.25, 20.25 - 40.0), (-100.0, -20.0)] {
            let w = b.wrap(x);
            assert!((w - expected).abs() < 1e-12, "wrap({x}) = {w}, expected {expected}");
            assert!((-20.0..20.0).contains(&w));
        }
        // A value just below -L must not come back as +L.
        let w = b.wrap(-20.0 - 1e-17);
        assert!((-20.0..20.0).contains(&w), "{w}");
    }

    #[test]
    fn minimum_image_across_every_edge_and_corner() {
        let b = PeriodicBox::new(10.0);
        let inner = 9.8;
        // Point A near each edge/corner, point B just across the boundary: true distance 0.4 per crossed axis.
        for &sx in &[-1.0, 0.0, 1.0] {
            for &sy in &[-1.0, 0.0, 1.0] {
                let (ax, ay) = (sx * inner, sy * inner);
                // Across the boundary along each axis where s ≠ 0, or 0.4 away inside where s = 0.
                let bx = if sx != 0.0 { -sx * inner } else { 0.4 };
                let by = if sy != 0.0 { -sy * inner } else { 0.0 };
                let dx = b.minimum_image(bx - ax);
                let dy = b.minimum_image(by - ay);
                let expected_dx = if sx != 0.0 { sx * 0.4 } else { 0.4 };
                let expected_dy = if sy != 0.0 { sy * 0.4 } else { 0.0 };
                assert!((dx - expected_dx).abs() < 1e-12, "edge ({sx},{sy}): dx = {dx}");
                assert!((dy - expected_dy).abs() < 1e-12, "edge ({sx},{sy}): dy = {dy}");
                let d2 = b.distance_squared(ax, ay, bx, by);
                assert!((d2 - (expected_dx * expected_dx + expected_dy * expected_dy)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn minimum_image_is_symmetric_and_bounded() {
        let b = PeriodicBox::new(10.0);
        for i in 0..400 {
            let d = -45.0 + 0.2251 * i as f64;
            let m = b.minimum_image(d);
            assert!(m.abs() <= 10.0 + 1e-12, "{d} -> {m}");
            assert!(((d - m) / 20.0 - ((d - m) / 20.0).round()).abs() < 1e-12, "shift is a multiple of 2L");
            assert!((b.minimum_image(-d) + m).abs() < 1e-12 || (m.abs() - 10.0).abs() < 1e-9);
        }
    }
}
