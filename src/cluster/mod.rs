//! Ward agglomerative clustering with scipy's exact semantics, and the flat
//! `maxclust` cut of `scipy.cluster.hierarchy.fcluster`.
//!
//! * [`ward_linkage`] reproduces `scipy.cluster.hierarchy.linkage(X, method="ward")`
//!   (scipy 1.17): Euclidean `pdist`, the nearest-neighbour-chain algorithm with the
//!   Lance–Williams Ward update, a stable sort of the merges by height and scipy's
//!   union-find relabelling. Merge order and heights, ties included, are the same as
//!   scipy's (bit for bit on the test fixtures).
//! * [`cut_maxclust`] reproduces `fcluster(Z, k, criterion="maxclust")`, including
//!   its cluster numbering (depth-first order of the dendrogram, starting at 1) and
//!   its behaviour with tied heights: the cut is a height threshold, so when several
//!   merges share the height at which the k-th cluster would appear, all of them are
//!   applied and **fewer than k clusters** come out (scipy does the same).
//! * [`fit_mixture`] fits a Gaussian mixture by EM with scikit-learn's `GaussianMixture`
//!   semantics (full covariances, started from given components; `mixture.rs`), for the
//!   report's per-phase Gaussian fits of 2-d embeddings.

mod cut;
mod mixture;
mod ward;

pub use cut::cut_maxclust;
pub use mixture::{Component, Mixture, MixtureParams, components_from_labels, ellipse_2d, fit_mixture};
pub use ward::{Linkage, ward_linkage};

/// The largest coordinate magnitude the methods accept: Ward's update squares distances and
/// multiplies them by cluster sizes, which overflows to infinity from about 1e154 (and a linkage
/// of infinite heights cuts into nothing). Embeddings are f32, so real inputs stay below 3.4e38.
pub const MAX_COORDINATE: f64 = 1e100;

/// The points' dimension, after checking that there are at least `needed` (>= 1) of them, that
/// they have a coordinate, the same number each, and only finite values of magnitude at most
/// [`MAX_COORDINATE`].
fn point_dimension(points: &[Vec<f64>], needed: usize) -> Result<usize, ClusterError> {
    debug_assert!(needed >= 1, "every method needs a point");
    if points.len() < needed {
        return Err(ClusterError::TooFewPoints { count: points.len(), needed });
    }
    let dimension = points[0].len();
    if dimension == 0 {
        return Err(ClusterError::ZeroDimension);
    }
    for (row, point) in points.iter().enumerate() {
        if point.len() != dimension {
            return Err(ClusterError::RaggedRows { row, expected: dimension, found: point.len() });
        }
        if let Some(column) = point.iter().position(|v| !v.is_finite() || v.abs() > MAX_COORDINATE) {
            return Err(ClusterError::NonFinite { row, column, value: point[column] });
        }
    }
    Ok(dimension)
}

/// Errors of the `cluster` module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClusterError {
    /// Fewer points than the method needs (Ward 2, a mixture 1).
    #[error("points: {count} rows given, at least {needed} are needed")]
    TooFewPoints { count: usize, needed: usize },
    /// The first point has no coordinates.
    #[error("points: row 0 has 0 coordinates, at least 1 is needed")]
    ZeroDimension,
    /// A row does not have the dimension of row 0.
    #[error("points: row {row} has {found} coordinates, row 0 has {expected}")]
    RaggedRows { row: usize, expected: usize, found: usize },
    /// A coordinate is NaN, infinite or beyond [`MAX_COORDINATE`].
    #[error("points: row {row}, column {column} is {value}, only finite values of magnitude at most 1e100 are allowed")]
    NonFinite { row: usize, column: usize, value: f64 },
    /// The number of clusters asked for is 0.
    #[error("k: 0 clusters requested, k must be at least 1")]
    ZeroClusters,
    /// A linkage matrix that does not describe a valid dendrogram.
    #[error("linkage: merge {merge} is invalid: {reason}")]
    InvalidLinkage { merge: usize, reason: String },
    /// Labels and points differ in number.
    #[error("labels: {labels} given for {points} points, one per point is needed")]
    LabelCount { points: usize, labels: usize },
    /// A label outside `0..k`.
    #[error("labels: row {row} is {label}, allowed: 0..{k}")]
    LabelOutOfRange { row: usize, label: usize, k: usize },
    /// A mixture component with no point to start from.
    #[error("labels: component {component} has no point; every component in 0..k needs at least one")]
    EmptyComponent { component: usize },
    /// EM settings out of range.
    #[error("mixture: max_iter {max_iter}, tol {tol}, reg_covar {reg_covar}; allowed: max_iter >= 1, tol and reg_covar finite and >= 0")]
    InvalidMixtureParams { max_iter: usize, tol: f64, reg_covar: f64 },
    /// A component whose mean or covariance does not match the points' dimension.
    #[error("component {component}: mean must have {dimension} values and covariance {dimension} x {dimension}")]
    ComponentShape { component: usize, dimension: usize },
    /// A component weight that is not a positive finite number.
    #[error("component {component}: weight {weight}, allowed: finite and > 0")]
    ComponentWeight { component: usize, weight: f64 },
    /// A covariance that is not positive definite (raise reg_covar).
    #[error("component {component}: covariance is not positive definite; raise reg_covar")]
    NotPositiveDefinite { component: usize },
}
