//! The steady-state test: the trend against a hand calculation, the verdict on series whose
//! answer is known by construction, and the frame summary of a hand-made frame.

use celltopo::steady::{FrameSummary, SERIES, SteadyError, SteadyParams, steady_from, summarise, trend, verdict};

/// The paper's frames: step 0 to 5,000,000 every 50,000 (101 frames).
fn steps() -> Vec<u64> {
    (0..=100).map(|i| i * 50_000).collect()
}

/// A deterministic ±amplitude wiggle (so that windows have residual scatter).
fn wiggle(i: usize, amplitude: f64) -> f64 {
    [0.0, 1.0, -1.0, 0.5, -0.5][i % 5] * amplitude
}

#[test]
fn trend_matches_a_hand_calculation() {
    // steps 0..3, values 0, 1, 1, 2: slope Sxy/Sxx = 3/5; residuals -0.1, 0.3, -0.3, 0.1,
    // SSR 0.2, standard error sqrt(0.2 / 2 / 5); change over the window 0.6 * 3 against the
    // mean level 1.
    let t = trend(&[0, 1, 2, 3], &[0.0, 1.0, 1.0, 2.0]).expect("four points");
    assert!((t.slope - 0.6).abs() < 1e-12);
    assert!((t.t_statistic - 0.6 / (0.2f64 / 2.0 / 5.0).sqrt()).abs() < 1e-9);
    assert!((t.relative_change - 1.8).abs() < 1e-12);
    // Two points leave no degree of freedom for the standard error: an error, not a NaN that
    // `drifts` would read as steady.
    assert!(matches!(trend(&[0, 1], &[0.0, 1.0]), Err(SteadyError::TooFewFrames { found: 2 })));
    assert!(matches!(trend(&[0, 1, 2], &[0.0, 1.0]), Err(SteadyError::LengthMismatch { .. })));
}

#[test]
fn a_flat_noisy_series_is_steady_from_the_start() {
    let values: Vec<f64> = (0..101).map(|i| 10.0 + wiggle(i, 0.5)).collect();
    assert_eq!(steady_from(&steps(), &values, &SteadyParams::default()).unwrap(), Some(0));
}

#[test]
fn a_series_that_ramps_to_the_end_is_not_steady() {
    let values: Vec<f64> = (0..101).map(|i| i as f64 + wiggle(i, 0.5)).collect();
    assert_eq!(steady_from(&steps(), &values, &SteadyParams::default()).unwrap(), None);
}

#[test]
fn a_ramp_then_a_plateau_is_steady_from_after_the_ramp() {
    // Rises from 0 to 100 until step 2,000,000 (frame 40), then stays with a wiggle. The last
    // drifting window is one that still holds part of the ramp, so it ends within one window
    // (1,000,000 steps) after the ramp.
    let values: Vec<f64> = (0..101).map(|i| (i.min(40) as f64) * 2.5 + wiggle(i, 0.5)).collect();
    let from = steady_from(&steps(), &values, &SteadyParams::default()).unwrap().expect("steady by the end");
    assert!((2_000_000..=3_000_000).contains(&from), "{from}");
}

#[test]
fn a_late_merger_is_drift() {
    // Two clusters merge at step 4,600,000: the largest cluster jumps from 60 to 120 cells.
    let values: Vec<f64> = (0..101).map(|i| if i >= 92 { 120.0 } else { 60.0 } + wiggle(i, 1.0)).collect();
    assert_eq!(steady_from(&steps(), &values, &SteadyParams::default()).unwrap(), None);
}

#[test]
fn a_small_significant_creep_is_within_tolerance() {
    // A 1 % creep over the whole run without scatter is significant but below the 5 % tolerance.
    let values: Vec<f64> = (0..101).map(|i| 100.0 + i as f64 * 0.01).collect();
    assert_eq!(steady_from(&steps(), &values, &SteadyParams::default()).unwrap(), Some(0));
}

#[test]
fn the_simulation_is_steady_from_its_latest_series() {
    let flat = FrameSummary { cells: 200.0, clusters: 3.0, largest_cluster: 50.0, mean_contacts: 4.0, h0_total_persistence: 200.0, h1_total_persistence: 10.0 };
    let frames: Vec<FrameSummary> =
        (0..101).map(|i| FrameSummary { largest_cluster: (i.min(40) as f64) * 2.5 + 10.0 + wiggle(i, 0.5), clusters: 3.0 + wiggle(i, 0.2), ..flat }).collect();
    let v = verdict(&steps(), &frames, &SteadyParams::default()).unwrap();
    let series = |name: &str| v.series[SERIES.iter().position(|s| *s == name).unwrap()];
    assert_eq!((series("cells"), series("clusters"), series("mean_contacts")), (Some(0), Some(0), Some(0)));
    assert_eq!(v.steady_from, series("largest_cluster"));
    assert!(v.steady_from.unwrap() >= 2_000_000);
}

#[test]
fn a_population_still_growing_is_not_steady_whatever_its_pattern() {
    // A proliferating run: every pattern summary flat, the cell count growing by 8 cells per
    // 50,000 steps to the end (200 → 1,000). Over the last 21 frames that is 160 cells on a
    // mean of ~920, 17 % > the 5 % tolerance, with no scatter: drifting, so not at steady state.
    let flat = FrameSummary { cells: 200.0, clusters: 3.0, largest_cluster: 50.0, mean_contacts: 4.0, h0_total_persistence: 200.0, h1_total_persistence: 10.0 };
    let growing: Vec<FrameSummary> = (0..101).map(|i| FrameSummary { cells: 200.0 + 8.0 * i as f64, ..flat }).collect();
    let v = verdict(&steps(), &growing, &SteadyParams::default()).unwrap();
    assert_eq!(v.series[0], None, "cells: {:?}", v.series);
    assert!(v.series[1..].iter().all(|s| *s == Some(0)), "{:?}", v.series);
    assert_eq!(v.steady_from, None);
    // The same population levelling off at step 3,000,000 (frame 60) is steady from the end of
    // the last window that still saw it grow.
    let levelling: Vec<FrameSummary> = (0..101).map(|i| FrameSummary { cells: 200.0 + 8.0 * i.min(60) as f64, ..flat }).collect();
    let v = verdict(&steps(), &levelling, &SteadyParams::default()).unwrap();
    let from = v.steady_from.expect("steady once the count is flat");
    assert!((3_000_000..=4_000_000).contains(&from), "{from}");
}

#[test]
fn bad_parameters_and_series_are_refused() {
    let params = SteadyParams { window_fraction: 0.0, ..SteadyParams::default() };
    assert!(verdict(&steps(), &[], &params).unwrap_err().to_string().contains("window_fraction: 0 is out of range, allowed: (0, 1]"));
    assert!(steady_from(&[0, 1], &[1.0, 2.0], &SteadyParams::default()).unwrap_err().to_string().contains("at least 3"));
    assert!(steady_from(&[0, 2, 1], &[1.0, 2.0, 3.0], &SteadyParams::default()).unwrap_err().to_string().contains("not strictly increasing at frame 2"));
}

#[test]
fn frame_summary_of_a_hand_made_frame() {
    // A unit square (4 cells), a line of 3 cells at spacing 1, two single cells, strung along
    // the x axis 10 apart, in a box of half-width 30 (no wrap within the threshold 20).
    let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [11.0, 0.0], [12.0, 0.0], [13.0, 0.0], [23.0, 0.0], [33.0, 0.0]];
    let points: Vec<[f64; 2]> = points.iter().map(|p| [p[0] - 16.0, p[1]]).collect();
    let s = summarise(&points, 30.0, 20.0, &SteadyParams::default()).unwrap();
    // Contacts (< 1.5): the square's 4 sides and 2 diagonals, the line's 2 steps.
    assert_eq!((s.cells, s.clusters, s.largest_cluster), (9.0, 2.0, 4.0));
    assert!((s.mean_contacts - 2.0 * 8.0 / 9.0).abs() < 1e-12);
    // H0: five unit edges inside the groups and three gaps of 10 between them (the infinite
    // bar left out); H1: the square's loop, born at 1, filled at the diagonal sqrt 2.
    assert!((s.h0_total_persistence - 35.0).abs() < 1e-9, "{}", s.h0_total_persistence);
    assert!((s.h1_total_persistence - (2f64.sqrt() - 1.0)).abs() < 1e-9, "{}", s.h1_total_persistence);
}

#[test]
fn a_frame_outside_its_box_is_refused_not_summarised() {
    // Positions of a half-width-20 run summarised as if the box were 10 wide: contacts through
    // the wrong periodic image would be invented, so the cell outside is named instead.
    let points = [[0.0, 0.0], [1.0, 0.0], [15.0, 3.0]];
    let message = summarise(&points, 10.0, 20.0, &SteadyParams::default()).unwrap_err().to_string();
    assert!(message.contains("cell 2 at (15, 3) lies outside the box [-10, 10)²"), "{message}");
    let message = summarise(&points[..2], 1.0, 20.0, &SteadyParams::default()).unwrap_err().to_string();
    assert!(message.contains("half_width: 1 is out of range, allowed: finite and > contact_distance"), "{message}");
}
