//! The one error type of the `topology` module.

/// Why a persistence computation was refused. Every message names the offending field, its
/// value and what would have been accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TopologyError {
    /// A point coordinate is NaN or infinite.
    #[error("points[{index}][{axis}] = {value} is not finite; every coordinate must be a finite number")]
    NonFiniteCoordinate { index: usize, axis: usize, value: f64 },
    /// The filtration threshold is NaN or negative.
    #[error("threshold = {value} is invalid; it must be >= 0 (f64::INFINITY is allowed and means the full filtration)")]
    InvalidThreshold { value: f64 },
    /// Only H0 and H1 are computed.
    #[error("max_dim = {value} is unsupported; allowed values are 0 and 1")]
    UnsupportedMaxDim { value: usize },
    /// The torus metric needs a finite positive box half-width.
    #[error("metric torus half_width = {value} is invalid; it must be finite and > 0")]
    InvalidHalfWidth { value: f64 },
    /// The rounding tolerance is a fraction of a bar's death.
    #[error("min_relative_persistence = {value} is invalid; allowed 0 <= value < 1")]
    InvalidMinRelativePersistence { value: f64 },
    /// Point indices are stored as u32.
    #[error("points has {count} points; at most {max} are supported")]
    TooManyPoints { count: usize, max: usize },
    /// The planar method cannot triangulate a coordinate of this magnitude.
    #[error("points[{index}] = ({x}, {y}) is outside the planar method's range (0, or a magnitude in [1.8e-43, 3.2e60]); use method dense")]
    PlanarCoordinate { index: usize, x: f64, y: f64 },
    /// The method asked for does not cover these options.
    #[error("method {method} does not support {what}; use method {instead}")]
    UnsupportedMethod { method: &'static str, what: &'static str, instead: &'static str },
    /// Edge ranks are stored as u32 (one value is reserved).
    #[error("{count} edges lie within the threshold; at most {max} are supported (lower the threshold)")]
    TooManyEdges { count: usize, max: usize },
}
