//! The report of a small sweep, opened in headless Chromium: it loads without errors, every image
//! decodes, the screenshot is not blank, and the report's bytes are deterministic.

use crate::common::*;

/// SMALL with a second reduction, so the report also has 2-d embeddings and a confusion matrix.
fn pipeline() -> String {
    format!("{SMALL}  dims: 3\n  reductions:\n    - method: none\n    - method: pca\n")
}

#[test]
fn the_report_opens_in_chromium_and_every_figure_decodes() {
    let scratch = Scratch::new();
    scratch.write("pipeline.yaml", &pipeline());
    let run = scratch.ok(&["run", "--no-progress"]);
    assert!(run.contains("report: data/pipelines/pipeline/report/index.html"), "{run}");
    // The J_BO = 0 slice holds 2 J_BB values × 2 replicates, and the paper's map covers that
    // whole slice: all 4 are compared with the annotator.
    assert!(run.contains("The phase annotator (`phases`) against the paper's non-conflicting claims"), "{run}");
    assert!(run.lines().any(|l| l.starts_with("| 0.00 | 4 | ")), "{run}");
    let folder = scratch.path().join("data/pipelines/pipeline/report");
    let screenshot = scratch.path().join("screenshot.png");
    let report = python_script("check_report.py", &[folder.as_os_str(), screenshot.as_os_str()]);
    let checked: usize = report.split_whitespace().next().unwrap().parse().unwrap();
    // 2 contact sheets; the annotator-vs-paper confusion; 2 accuracy charts (one per reduction);
    // per default scatter feature set (H0, H1, H0+H1) the 2-d PCA embedding coloured by phase,
    // J_BB, J_OO and J_BO, with the Gaussian fit per phase and the distances to the phases' centres; 1 confusion matrix; 4 representatives × 9 figures (positions,
    // diagram, 2 images, curves, RDF, ADF, linear and log time-lapse strips), 1 animation and
    // the steady-state pair (share steady per slice, median largest cluster over time); and one
    // sheet of misclassified simulations if the best combination misclassifies any (the printed
    // one-to-one table, its first row for this single family, says whether it does).
    let one_to_one = run.lines().find(|l| l.starts_with("| constant | images | both |")).unwrap_or_else(|| panic!("no results row: {run}"));
    let best = one_to_one.split('|').skip(5).filter_map(|cell| cell.split_whitespace().next()?.parse::<f64>().ok()).fold(0.0, f64::max);
    let misclassified_sheets = usize::from(best < 0.995);
    assert_eq!(checked, 2 + 1 + 2 + 3 * (4 + 2) + 1 + 4 * 9 + 1 + 2 + misclassified_sheets, "{report}");
    let page = std::fs::read_to_string(folder.join("index.html")).unwrap();
    for heading in [
        "Phase diagrams",
        "Phase annotator vs the paper",
        "2-D embeddings",
        "Classification scores",
        "Confusion matrices",
        if misclassified_sheets == 1 { "Misclassified simulations" } else { "Representative simulations" },
        "Representative simulations",
        "Steady state",
    ] {
        assert!(page.contains(heading), "no {heading:?} section");
    }
    // The paper's three GMM figures, one feature set each, under their own headings.
    for (set, slug) in [("h0", "h0"), ("h1", "h1"), ("h0+h1", "h0_h1")] {
        assert!(page.contains(&format!("Feature set: images, both types, {set}.")), "no heading for {set}");
        assert!(folder.join(format!("figures/embedding_images_both_types_{slug}_pca_gmm.png")).is_file(), "no GMM figure for {set}");
    }

    // A second store built from scratch gives the same report, byte for byte.
    let again = Scratch::new();
    again.write("pipeline.yaml", &pipeline());
    again.ok(&["run", "--no-progress", "--jobs", "1"]);
    let a = deterministic_files(&folder);
    let b = deterministic_files(&again.path().join("data/pipelines/pipeline/report"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(a == b, "report files differ between two identical runs");
}
