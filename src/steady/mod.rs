//! Steady state, measured: per-frame summaries of a simulation's pattern and the test that says
//! from which step on they stop drifting.
//!
//! The paper says its run length "exceeds the time taken to reach stable steady-state
//! configurations" but gives no test. This module makes one. Every stored frame is summarised
//! by [`FrameSummary`] (cell count, cluster count, largest cluster, mean contacts, total
//! persistence of the H0 and H1 diagrams of all cells); each series then gets [`steady_from`]:
//! the end of the last window over which it drifts, or `None` when it still drifts over the
//! final window. A simulation is at steady state when every series is.
//!
//! Pure computation: no I/O; deterministic.

use serde::{Deserialize, Serialize};

use crate::phases::geometry::{Components, ContactGraph, PeriodicBox};
use crate::topology::{Metric, RipsOptions, TopologyError, rips_persistence};

/// The drift test's and the summaries' parameters (pipeline.yaml's `steady:` section).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SteadyParams {
    /// Length of the sliding window, as a fraction of the run (default 0.2: the issue's "trend
    /// over the last 20 %"; 21 frames of a 5,000,000-step run stored every 50,000 steps, long
    /// enough for a slope with a standard error of ~0.2 of the scatter).
    pub window_fraction: f64,
    /// A window drifts when its least-squares slope is more than this many standard errors from
    /// zero (default 3.0). Why not 2: frames 50,000 steps apart are correlated (a free cell
    /// moves about one cell diameter between them), so the nominal standard error is too small
    /// and a 2-sigma test would call equilibrium fluctuations drift.
    pub max_t_statistic: f64,
    /// ... and the trend changes the series over the window by more than this fraction of the
    /// window's mean level (default 0.05): a significant but tiny drift (the total persistence
    /// creeping by 1 % as a packed cluster relaxes) does not change the pattern.
    pub relative_tolerance: f64,
    /// Contact distance for the cluster summaries (default 1.5, the model's interaction range;
    /// the annotator's `contact_distance`).
    pub contact_distance: f64,
    /// Smallest connected component counted as a cluster (default 3, as the annotator).
    pub min_cluster_size: usize,
}

impl Default for SteadyParams {
    fn default() -> Self {
        SteadyParams { window_fraction: 0.2, max_t_statistic: 3.0, relative_tolerance: 0.05, contact_distance: 1.5, min_cluster_size: 3 }
    }
}

/// The fewest frames a run must record for the test: a least-squares trend needs 3 points.
pub const MIN_FRAMES: usize = 3;

/// Errors of the `steady` module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    #[error("{name}: {value} is out of range, allowed: {allowed}")]
    InvalidParameter { name: &'static str, value: f64, allowed: &'static str },
    #[error("series: {found} frames, at least {MIN_FRAMES} are needed for a trend")]
    TooFewFrames { found: usize },
    #[error("steps: not strictly increasing at frame {index}")]
    UnorderedSteps { index: usize },
    #[error("series {name}: {found} values for {expected} frames")]
    LengthMismatch { name: String, expected: usize, found: usize },
    #[error("cell {index} at ({x}, {y}) lies outside the box [-{half_width}, {half_width})²: is the half-width the simulation's?")]
    OutsideBox { index: usize, x: f64, y: f64, half_width: f64 },
    #[error("frame: {0}")]
    Topology(#[from] TopologyError),
}

impl SteadyParams {
    pub fn validate(&self) -> Result<(), SteadyError> {
        let invalid = |name, value: f64, allowed| Err(SteadyError::InvalidParameter { name, value, allowed });
        if !(self.window_fraction > 0.0 && self.window_fraction <= 1.0) {
            return invalid("window_fraction", self.window_fraction, "(0, 1]");
        }
        if !(self.max_t_statistic.is_finite() && self.max_t_statistic > 0.0) {
            return invalid("max_t_statistic", self.max_t_statistic, "finite and > 0");
        }
        if !(self.relative_tolerance.is_finite() && self.relative_tolerance >= 0.0) {
            return invalid("relative_tolerance", self.relative_tolerance, "finite and >= 0");
        }
        if !(self.contact_distance.is_finite() && self.contact_distance > 0.0) {
            return invalid("contact_distance", self.contact_distance, "finite and > 0");
        }
        if self.min_cluster_size < 2 {
            return invalid("min_cluster_size", self.min_cluster_size as f64, ">= 2");
        }
        Ok(())
    }
}

/// What one frame looks like, in six numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameSummary {
    /// Cells in the frame. Constant without proliferation; with it, a population that still
    /// grows by more than the tolerance over the last window is not at steady state whatever
    /// its pattern does (contact inhibition stops only the cells with enough neighbours, so a
    /// cluster's rim can keep dividing).
    pub cells: f64,
    /// Connected components of the contact graph with at least `min_cluster_size` cells.
    pub clusters: f64,
    /// Cells in the largest component.
    pub largest_cluster: f64,
    /// Mean number of contacts per cell.
    pub mean_contacts: f64,
    /// Sum of the finite H0 bars' lengths (Vietoris–Rips of all cells, minimum-image distance).
    pub h0_total_persistence: f64,
    /// Sum of the finite H1 bars' lengths.
    pub h1_total_persistence: f64,
}

/// The series' names, in [`FrameSummary`]'s order.
pub const SERIES: [&str; 6] = ["cells", "clusters", "largest_cluster", "mean_contacts", "h0_total_persistence", "h1_total_persistence"];

impl FrameSummary {
    pub fn values(&self) -> [f64; SERIES.len()] {
        [self.cells, self.clusters, self.largest_cluster, self.mean_contacts, self.h0_total_persistence, self.h1_total_persistence]
    }
}

/// Summarises one frame: `points` in the periodic box `[-L, L)²`, L = `half_width`; the Rips
/// diagrams use the minimum-image distance up to `threshold`, so a cluster drifting across the
/// box edge does not change them (with the paper's Euclidean distance it would split in two).
pub fn summarise(points: &[[f64; 2]], half_width: f64, threshold: f64, params: &SteadyParams) -> Result<FrameSummary, SteadyError> {
    // The contact graph finds each pair through one periodic image, which needs every cell in
    // the box and contacts shorter than its half-width.
    if !(half_width.is_finite() && half_width > params.contact_distance) {
        return Err(SteadyError::InvalidParameter { name: "half_width", value: half_width, allowed: "finite and > contact_distance" });
    }
    let inside = |v: f64| (-half_width..half_width).contains(&v);
    if let Some((index, &[x, y])) = points.iter().enumerate().find(|(_, [x, y])| !(inside(*x) && inside(*y))) {
        return Err(SteadyError::OutsideBox { index, x, y, half_width });
    }
    let n = points.len();
    let graph = ContactGraph::build(points, &PeriodicBox::new(half_width), params.contact_distance);
    let components = Components::find(&graph, n, |_, _| true);
    let mut clusters = 0usize;
    let mut largest = 0usize;
    for (cell, &label) in components.label.iter().enumerate() {
        let size = components.size_of_cell[cell];
        largest = largest.max(size);
        if label == cell && size >= params.min_cluster_size {
            clusters += 1;
        }
    }
    let contacts: usize = (0..n).map(|i| graph.degree(i)).sum();
    let options = RipsOptions { max_dim: 1, threshold, metric: Metric::Torus { half_width }, ..RipsOptions::default() };
    let (mut h0, mut h1) = (0.0, 0.0);
    for pair in rips_persistence(points, &options)? {
        if pair.death.is_finite() {
            *(if pair.dim == 0 { &mut h0 } else { &mut h1 }) += pair.death - pair.birth;
        }
    }
    Ok(FrameSummary {
        cells: n as f64,
        clusters: clusters as f64,
        largest_cluster: largest as f64,
        mean_contacts: if n == 0 { 0.0 } else { contacts as f64 / n as f64 },
        h0_total_persistence: h0,
        h1_total_persistence: h1,
    })
}

/// The least-squares trend of one window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trend {
    /// Slope per step.
    pub slope: f64,
    /// Slope over its standard error (infinite for a perfect non-flat line, 0 for a flat one).
    pub t_statistic: f64,
    /// The trend's change over the window, as a fraction of the window's mean |level|
    /// (infinite when the mean is 0 and the slope is not).
    pub relative_change: f64,
}

/// Ordinary least squares of `values` on `steps`: at least [`MIN_FRAMES`] points (two leave no
/// residual degree of freedom, so no standard error), one value per step.
pub fn trend(steps: &[u64], values: &[f64]) -> Result<Trend, SteadyError> {
    if steps.len() < MIN_FRAMES {
        return Err(SteadyError::TooFewFrames { found: steps.len() });
    }
    if values.len() != steps.len() {
        return Err(SteadyError::LengthMismatch { name: "values".into(), expected: steps.len(), found: values.len() });
    }
    let n = steps.len() as f64;
    let t_mean = steps.iter().map(|&s| s as f64).sum::<f64>() / n;
    let y_mean = values.iter().sum::<f64>() / n;
    let sxx: f64 = steps.iter().map(|&s| (s as f64 - t_mean).powi(2)).sum();
    let sxy: f64 = steps.iter().zip(values).map(|(&s, &y)| (s as f64 - t_mean) * (y - y_mean)).sum();
    let slope = sxy / sxx;
    let residual: f64 = steps.iter().zip(values).map(|(&s, &y)| (y - y_mean - slope * (s as f64 - t_mean)).powi(2)).sum();
    let standard_error = (residual / (n - 2.0) / sxx).sqrt();
    let ratio = |numerator: f64, denominator: f64| {
        if numerator == 0.0 {
            0.0
        } else if denominator == 0.0 {
            f64::INFINITY
        } else {
            numerator / denominator
        }
    };
    let span = (steps[steps.len() - 1] - steps[0]) as f64;
    Ok(Trend { slope, t_statistic: ratio(slope.abs(), standard_error), relative_change: ratio(slope.abs() * span, y_mean.abs()) })
}

/// Whether a window's trend is drift rather than fluctuation.
pub fn drifts(trend: &Trend, params: &SteadyParams) -> bool {
    trend.t_statistic > params.max_t_statistic && trend.relative_change > params.relative_tolerance
}

/// Frames per window: `window_fraction` of the run's span, at least 3 frames.
fn window_frames(steps: &[u64], params: &SteadyParams) -> usize {
    let span = (steps[steps.len() - 1] - steps[0]) as f64;
    let wanted = steps.iter().filter(|&&s| (s - steps[0]) as f64 <= params.window_fraction * span + 1e-9 * span).count();
    wanted.clamp(MIN_FRAMES, steps.len())
}

/// The step from which `values` stop drifting: the last step of the last drifting window (every
/// window of `window_fraction` of the run, sliding one frame at a time), or the first step when
/// no window drifts. `None` when the final window still drifts: not at steady state by the end.
pub fn steady_from(steps: &[u64], values: &[f64], params: &SteadyParams) -> Result<Option<u64>, SteadyError> {
    if steps.len() < MIN_FRAMES {
        return Err(SteadyError::TooFewFrames { found: steps.len() });
    }
    if values.len() != steps.len() {
        return Err(SteadyError::LengthMismatch { name: "values".into(), expected: steps.len(), found: values.len() });
    }
    if let Some(index) = (1..steps.len()).find(|&i| steps[i] <= steps[i - 1]) {
        return Err(SteadyError::UnorderedSteps { index });
    }
    let width = window_frames(steps, params);
    let mut last_drifting_end = None;
    for end in (width..=steps.len()).rev() {
        if drifts(&trend(&steps[end - width..end], &values[end - width..end])?, params) {
            last_drifting_end = Some(end);
            break;
        }
    }
    Ok(match last_drifting_end {
        Some(end) if end == steps.len() => None,
        Some(end) => Some(steps[end - 1]),
        None => Some(steps[0]),
    })
}

/// Every series' verdict and the simulation's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Per series (in [`SERIES`] order): [`steady_from`].
    pub series: Vec<Option<u64>>,
    /// The latest of them: the step from which every series is steady; `None` when any still
    /// drifts at the end.
    pub steady_from: Option<u64>,
}

/// The verdict over a run's frame summaries.
pub fn verdict(steps: &[u64], frames: &[FrameSummary], params: &SteadyParams) -> Result<Verdict, SteadyError> {
    params.validate()?;
    if frames.len() != steps.len() {
        return Err(SteadyError::LengthMismatch { name: "frames".into(), expected: steps.len(), found: frames.len() });
    }
    let series = (0..SERIES.len())
        .map(|k| {
            let values: Vec<f64> = frames.iter().map(|f| f.values()[k]).collect();
            steady_from(steps, &values, params)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let steady_from = series.iter().try_fold(0u64, |latest, s| s.map(|s| latest.max(s)));
    Ok(Verdict { series, steady_from })
}
