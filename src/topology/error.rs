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
    /// Edge ranks are stored as u32 (one value is reserved).
    #[error("{count} edges lie within the threshold; at most {max} are supported (lower the threshold)")]
    TooManyEdges { count: usize, max: usize },
}
