//! Distances between 2D points, in f64.

use serde::{Deserialize, Serialize};

/// How the distance between two cells is measured.
///
/// All distances are computed in f64 as `sqrt(dx*dx + dy*dy)`; the computation is symmetric
/// bit for bit (`d(p, q) == d(q, p)`), which the filtration relies on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Metric {
    /// Plain Euclidean distance (the paper's choice).
    Euclidean,
    /// Minimum-image distance on the periodic box `[-half_width, half_width]^2` (a flat torus
    /// of period `2 * half_width` on both axes). Coordinates outside the box are wrapped.
    /// The torus itself has two independent 1-cycles, so a Rips filtration of a cloud that
    /// covers the box shows two extra long-lived H1 classes (essential ones when they have not
    /// died by the threshold) that the Euclidean metric would not show.
    Torus {
        /// Half the side length L of the periodic box `[-L, L]^2`.
        half_width: f64,
    },
}

impl Metric {
    /// Distance between `p` and `q`: exactly `squared_distance(p, q).sqrt()`.
    #[inline]
    pub(crate) fn distance(&self, p: [f64; 2], q: [f64; 2]) -> f64 {
        self.squared_distance(p, q).sqrt()
    }

    /// `dx*dx + dy*dy` (minimum image for the torus).
    #[inline]
    pub(crate) fn squared_distance(&self, p: [f64; 2], q: [f64; 2]) -> f64 {
        let (dx, dy) = match *self {
            Metric::Euclidean => (p[0] - q[0], p[1] - q[1]),
            Metric::Torus { half_width } => {
                let period = 2.0 * half_width;
                (periodic_gap(p[0] - q[0], period), periodic_gap(p[1] - q[1], period))
            }
        };
        dx * dx + dy * dy
    }

    /// The point halfway between `p` and `q` along the shortest path (for the torus, in the
    /// minimum image, wrapped back into the box). Only used to *propose* candidate points;
    /// every candidate is verified exactly, so rounding here cannot change a result.
    #[inline]
    pub(crate) fn midpoint(&self, p: [f64; 2], q: [f64; 2]) -> [f64; 2] {
        match *self {
            Metric::Euclidean => [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])],
            Metric::Torus { half_width } => {
                let period = 2.0 * half_width;
                let half_step = |a: f64, b: f64| {
                    let raw = (b - a).rem_euclid(period);
                    let signed = if raw > half_width { raw - period } else { raw };
                    wrap_into_box(a + 0.5 * signed, half_width)
                };
                [half_step(p[0], q[0]), half_step(p[1], q[1])]
            }
        }
    }
}

/// Absolute separation of two coordinates on a circle of length `period`.
#[inline]
fn periodic_gap(delta: f64, period: f64) -> f64 {
    let wrapped = delta.abs() % period;
    wrapped.min(period - wrapped)
}

/// Maps a coordinate into `[-half_width, half_width)`.
#[inline]
pub(crate) fn wrap_into_box(x: f64, half_width: f64) -> f64 {
    (x + half_width).rem_euclid(2.0 * half_width) - half_width
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_distance_uses_the_minimum_image() {
        let torus = Metric::Torus { half_width: 5.0 };
        // 9.5 apart directly, 0.5 apart across the boundary of the period-10 box.
        assert!((torus.distance([-4.75, 0.0], [4.75, 0.0]) - 0.5).abs() < 1e-12);
        // 3-4-5 triangle straddling both boundaries: raw gaps 7 and 6 wrap to 3 and 4.
        assert!((torus.distance([-4.0, -4.5], [3.0, 1.5]) - 5.0).abs() < 1e-12);
        assert_eq!(Metric::Euclidean.distance([0.0, 0.0], [3.0, 4.0]), 5.0);
    }

    #[test]
    fn torus_midpoint_crosses_the_boundary() {
        let torus = Metric::Torus { half_width: 5.0 };
        let m = torus.midpoint([4.5, 0.0], [-4.5, 2.0]);
        assert!((m[0] - (-5.0)).abs() < 1e-12 && (m[1] - 1.0).abs() < 1e-12, "{m:?}");
    }
}
