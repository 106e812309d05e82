//! Colour scales against their reference implementation.

use celltopo::report::viridis;

/// matplotlib's viridis at t = 0, 0.01, …, 1 (tests/fixtures/report/make_fixtures.py).
const MATPLOTLIB_VIRIDIS: &str = include_str!("fixtures/report/viridis.txt");

#[test]
fn viridis_matches_matplotlib_within_a_few_units() {
    let mut worst = 0;
    let mut count = 0;
    for line in MATPLOTLIB_VIRIDIS.lines().filter(|l| !l.starts_with('#')) {
        let fields: Vec<f64> = line.split_whitespace().map(|f| f.parse().unwrap()).collect();
        let (t, expected) = (fields[0], [fields[1], fields[2], fields[3]]);
        let got = viridis(t);
        for (g, e) in [got.0, got.1, got.2].into_iter().zip(expected) {
            worst = worst.max((f64::from(g) - e).abs() as i32);
        }
        count += 1;
    }
    assert_eq!(count, 101);
    // Linear interpolation between 21 anchors: at most 3 units off matplotlib's 256-entry table
    // anywhere, invisible in a heat map.
    assert!(worst <= 3, "worst channel difference {worst}");
}
