//! The one error type of the `phases` module.

use thiserror::Error;

/// Why a frame could not be measured or a parameter set was rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PhasesError {
    /// `measure` needs at least one cell.
    #[error("points is empty: a frame needs at least 1 cell")]
    Empty,
    /// `points` and `cell_type` must describe the same cells.
    #[error("cell_type has {types} entries but points has {points}: they must have the same length")]
    LengthMismatch {
        /// `points.len()`.
        points: usize,
        /// `cell_type.len()`.
        types: usize,
    },
    /// Only the two types of the paper's model exist: 0 (blue) and 1 (orange).
    #[error("cell_type[{index}] = {value}: allowed values are 0 (blue) and 1 (orange)")]
    UnknownType {
        /// Position of the offending cell.
        index: usize,
        /// Its type.
        value: u8,
    },
    /// A coordinate is NaN or infinite.
    #[error("points[{index}] = ({x}, {y}) is not finite: both coordinates must be finite numbers")]
    NonFinite {
        /// Position of the offending cell.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A cell lies outside the periodic box `[-L, L)²`.
    #[error("points[{index}] = ({x}, {y}) lies outside the box [-{half_width}, {half_width})^2")]
    OutsideBox {
        /// Position of the offending cell.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// The box half-width L.
        half_width: f64,
    },
    /// A parameter (or the half-width) is outside its allowed range.
    #[error("{name} = {value} is out of range: allowed {allowed}")]
    InvalidParameter {
        /// The field's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}
