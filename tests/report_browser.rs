//! The report of a small sweep, opened in headless Chromium: it loads without errors, every image
//! decodes, the screenshot is not blank, and the report's bytes are deterministic.

mod common;

use common::*;

#[test]
fn the_report_opens_in_chromium_and_every_figure_decodes() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", SMALL);
    let run = scratch.ok(&["run", "--no-progress"]);
    assert!(run.contains("report: data/pipelines/pipeline/report/index.html"), "{run}");
    let folder = scratch.path().join("data/pipelines/pipeline/report");
    let screenshot = scratch.path().join("screenshot.png");
    let report = python_script("check_report.py", &[folder.as_os_str(), screenshot.as_os_str()]);
    let checked: usize = report.split_whitespace().next().unwrap().parse().unwrap();
    // 2 contact sheets, 1 accuracy chart, 4 representatives × 8 figures.
    assert_eq!(checked, 2 + 1 + 4 * 8, "{report}");

    // A second store built from scratch gives the same report, byte for byte.
    let again = Scratch::new();
    again.write("pipeline.yaml", SMALL);
    again.ok(&["run", "--no-progress", "--jobs", "1"]);
    let a = deterministic_files(&folder);
    let b = deterministic_files(&again.path().join("data/pipelines/pipeline/report"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(a == b, "report files differ between two identical runs");
}
