//! The `report` stage: the paper's figures regenerated from the store, and one static HTML page
//! that links them. The artifact is a table of files (`path` Utf8, `bytes` Binary), so the
//! report is cached, archived and verified like any other artifact; `celltopo run` writes it
//! out as a folder (`<store>/pipelines/<name>/report/index.html`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{Array, BinaryArray, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use crate::report::html::{Block, Figure, Page, Section, Table as HtmlTable, render};
use crate::report::{self, SheetCell, Snapshot};
use crate::stage::diagrams::{Cloud, FrameSelection, frames};
use crate::table::{self, Table};

/// Bump when the report of the same inputs changes. (8: the annotator's replicate consistency;
/// 9: characters outside the embedded font drawn as boxes, each representative's figures from its
/// own final frame, the RDF on its table's r range; 10: the steady-state table's cell-count
/// column.)
pub const VERSION: u32 = 10;

/// Parameters of the report task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportParams {
    pub pipeline: String,
    /// Ids of the simulations shown in detail (diagrams, images, curves, order parameters).
    pub representatives: Vec<String>,
    /// The analysis' max filtration value (axes of the diagram plots).
    pub max_eps: f64,
    /// The feature set of each `scatter` input, in input order (e.g. "images, both types, h0").
    pub scatter: Vec<String>,
}

/// The report's inputs, by role: `catalog`, `labels` (optional), `results` (optional),
/// `positions` (every simulation), `diagrams`, `images`, `curves`, `orderparams` (the
/// representatives), `scatter` (the joint 2-d embeddings, one per feature set and reduction,
/// named by [`ReportParams::scatter`]) and `phases` (the
/// annotator's names, every simulation).
pub struct ReportInputs<'a> {
    pub by_role: BTreeMap<&'a str, Vec<&'a Path>>,
}

impl ReportInputs<'_> {
    fn one(&self, role: &str) -> Option<&Path> {
        self.by_role.get(role).and_then(|v| v.first().copied())
    }

    fn all(&self, role: &str) -> &[&Path] {
        self.by_role.get(role).map_or(&[], Vec::as_slice)
    }
}

struct Files {
    entries: Vec<(String, Vec<u8>)>,
}

impl Files {
    fn add(&mut self, path: String, bytes: Result<Vec<u8>, report::ReportError>) -> Result<Figure, StageError> {
        let bytes = bytes.map_err(|source| StageError::Figure { path: path.clone(), source })?;
        self.entries.push((path.clone(), bytes));
        Ok(Figure { path, alt: String::new(), caption: String::new() })
    }
}

fn figure(mut f: Figure, caption: impl Into<String>) -> Figure {
    f.caption = caption.into();
    f.alt = f.caption.clone();
    f
}

fn number(v: f64) -> String {
    format!("{v}")
}

/// Builds every figure and the page.
pub fn report(inputs: &ReportInputs, params: &ReportParams) -> Result<RecordBatch, StageError> {
    let catalog = Table::read(inputs.one("catalog").ok_or_else(|| StageError::MissingInput { role: "catalog".into() })?)?;
    let sims = catalog.string_column("sim")?;
    let labels: BTreeMap<String, String> = match inputs.one("labels") {
        Some(path) => crate::stage::labels::phase_of_sims(&Table::read(path)?)?.into_iter().filter_map(|(sim, phase)| Some((sim, phase?))).collect(),
        None => BTreeMap::new(),
    };
    let mut files = Files { entries: Vec::new() };
    let mut sections = Vec::new();

    // Final frames of every simulation, for the contact sheets, and every frame of the
    // representatives, for their time lapses: each positions file is read once.
    let half_width = catalog.f64_column("half_width")?;
    let mut finals: BTreeMap<String, FrameColumns> = BTreeMap::new();
    let mut time_lapses: BTreeMap<String, Vec<Cloud>> = BTreeMap::new();
    for path in inputs.all("positions") {
        let clouds = frames(&Table::read(path)?, &FrameSelection::All)?;
        // Sorted by (sim, frame): a sim's last cloud is its final frame.
        for (index, frame) in clouds.iter().enumerate() {
            if clouds.get(index + 1).is_none_or(|next| next.sim != frame.sim) {
                finals.insert(frame.sim.clone(), frame_columns(frame));
            }
        }
        for frame in clouds {
            if params.representatives.contains(&frame.sim) {
                time_lapses.entry(frame.sim.clone()).or_default().push(frame);
            }
        }
    }
    if catalog.has_column("j_bb") {
        let (j_bb, j_oo, j_bo) = (catalog.f64_column("j_bb")?, catalog.f64_column("j_oo")?, catalog.f64_column("j_bo")?);
        let replicate = catalog.u64_column("replicate")?;
        // A simulation off the J grid (NaN values, as in a catalog of K × K adhesion matrices)
        // has no cell on a sheet.
        let distinct = |values: &[f64]| {
            let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (rows, cols) = (distinct(&j_bb), distinct(&j_oo));
        let mut figures = Vec::new();
        for (slice_index, slice) in distinct(&j_bo).into_iter().enumerate() {
            let mut cells: Vec<Option<SheetCell>> = (0..rows.len() * cols.len()).map(|_| None).collect();
            for i in 0..sims.len() {
                if j_bo[i] != slice || replicate[i] != 0 {
                    continue;
                }
                let Some((x, y, t)) = finals.get(&sims[i]) else { continue };
                let (Some(r), Some(c)) = (rows.iter().position(|v| *v == j_bb[i]), cols.iter().position(|v| *v == j_oo[i])) else { continue };
                cells[r * cols.len() + c] = Some(SheetCell {
                    snapshot: Snapshot { x, y, cell_type: t, half_width: half_width[i], title: String::new() },
                    label: labels.get(&sims[i]).cloned(),
                });
            }
            let title = format!("J_BO = {slice}");
            let names_r: Vec<String> = rows.iter().map(|v| number(*v)).collect();
            let names_c: Vec<String> = cols.iter().map(|v| number(*v)).collect();
            let f = files.add(
                format!("figures/sheet_{slice_index:02}.png"),
                report::contact_sheet_png(&names_r, &names_c, report::PHASE_DIAGRAM_AXES, &cells, &title, 120),
            )?;
            figures.push(figure(f, format!("Phase diagram at J_BO = {slice}: rows J_BB, columns J_OO; phase labels where the ground truth has one")));
        }
        sections.push(Section {
            heading: "Phase diagrams".into(),
            blocks: vec![
                Block::Paragraph("Final snapshots on the J_BB × J_OO grid, one sheet per J_BO slice (the paper's Figs 3/6 and S3–S10). Blue and orange discs are the two cell types in the periodic box.".into()),
                Block::Figures(figures),
            ],
        });
    }

    if !inputs.all("phases").is_empty() && catalog.has_column("j_bo") {
        sections.push(phases_section(inputs.all("phases"), &catalog, &mut files)?);
    }

    if !inputs.all("steady").is_empty() {
        sections.push(steady_section(inputs.all("steady"), &catalog, &mut files)?);
    }

    if !inputs.all("scatter").is_empty() {
        let scatter = inputs.all("scatter");
        if scatter.len() != params.scatter.len() {
            let message = format!("{} scatter inputs but {} feature-set names (`scatter`)", scatter.len(), params.scatter.len());
            return Err(StageError::Unsatisfiable { stage: "report", message });
        }
        sections.push(embeddings_section(scatter, &params.scatter, &catalog, &labels, &mut files)?);
    }

    if let Some(path) = inputs.one("results") {
        let results = Table::read(path)?;
        sections.push(scores_section(&results, &mut files)?);
        if let Some(section) = confusion_section(&results, &mut files)? {
            sections.push(section);
        }
        let half_width_of: BTreeMap<&str, f64> = sims.iter().map(String::as_str).zip(half_width.iter().copied()).collect();
        if let Some(section) = misclassified_section(&results, &finals, &half_width_of, &mut files)? {
            sections.push(section);
        }
    }

    sections.push(representatives_section(inputs, params, &finals, &time_lapses, &catalog, &labels, &mut files)?);

    let page = Page {
        title: format!("celltopo report: {}", params.pipeline),
        intro: vec![format!(
            "{} simulations; {} labelled with a ground-truth phase. Every figure is regenerated from the artifact store; the numbers in brackets are the paper's.",
            sims.len(),
            labels.len()
        )],
        sections,
    };
    let html = render(&page).map_err(|source| StageError::Figure { path: "index.html".into(), source })?;
    files.entries.push(("index.html".into(), html.into_bytes()));
    files.entries.sort_by(|a, b| a.0.cmp(&b.0));
    let schema = Schema::new(vec![Field::new("path", DataType::Utf8, false), Field::new("bytes", DataType::Binary, false)]);
    let paths: Vec<&str> = files.entries.iter().map(|(p, _)| p.as_str()).collect();
    let bytes: Vec<&[u8]> = files.entries.iter().map(|(_, b)| b.as_slice()).collect();
    Ok(RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(paths)), Arc::new(BinaryArray::from(bytes))])?)
}

const CELL_ORDER: [&str; 3] = ["both", "blue", "orange"];
const FEATURE_ORDER: [&str; 6] = ["h0", "h1", "h0+h1", "rdf", "adf", "rdf+adf"];

/// A score column with its nulls (a group with nothing to score) read as NaN, which the tables
/// show as "–" and the figures leave out.
fn metric(results: &Table, name: &str) -> Result<Vec<f64>, StageError> {
    Ok(results.nullable_f64_column(name)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

fn order(list: &[&str], value: &str) -> usize {
    list.iter().position(|v| *v == value).unwrap_or(list.len())
}

/// The results table and one accuracy bar chart per (family, reduction): ours beside the paper's.
fn scores_section(results: &Table, files: &mut Files) -> Result<Section, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?);
    let (accuracy, precision, recall, f1, ari) =
        (metric(results, "accuracy")?, metric(results, "precision")?, metric(results, "recall")?, metric(results, "f1")?, metric(results, "ari")?);
    let paper: Vec<Option<f64>> =
        results.column("paper_accuracy")?.as_any().downcast_ref::<arrow_array::Float64Array>().map(|a| a.iter().collect()).unwrap_or_default();
    let groups = results.nullable_string_column("group")?;
    let group_order = super::results::group_order(results)?;
    let grouped = !group_order.is_empty();
    let group_rank = |r: usize| groups[r].as_ref().map_or(0, |g| group_order.iter().position(|x| x == g).expect("listed"));
    let mut rows: Vec<usize> = (0..results.num_rows()).collect();
    rows.sort_by_key(|&r| (family[r].clone(), reduction[r].clone(), order(&CELL_ORDER, &cells[r]), order(&FEATURE_ORDER, &feature[r]), group_rank(r)));
    let show = |v: f64| if v.is_nan() { "–".to_string() } else { format!("{v:.2}") };
    let mut header = ["family", "reduction", "cell types", "feature", "accuracy", "paper", "precision", "recall", "F1", "ARI"].map(String::from).to_vec();
    if grouped {
        header.insert(4, "group".into());
    }
    let table = HtmlTable {
        caption: format!(
            "Ward clustering cut at the number of phases; precision and recall are macro averages and F1 is 2PR/(P+R), the paper's table style; {}.",
            super::results::paper_beside(results, "Tables S1–S6", "in the paper column")?
        ),
        header_groups: vec![],
        header,
        rows: rows
            .iter()
            .map(|&r| {
                let mut row = vec![
                    family[r].clone(),
                    reduction[r].clone(),
                    cells[r].clone(),
                    feature[r].clone(),
                    show(accuracy[r]),
                    paper.get(r).copied().flatten().map_or("–".into(), show),
                    show(precision[r]),
                    show(recall[r]),
                    show(f1[r]),
                    show(ari[r]),
                ];
                if grouped {
                    row.insert(4, groups[r].clone().unwrap_or_default());
                }
                row
            })
            .collect(),
    };
    let charts = if grouped { accuracy_per_group_charts(&rows, &group_order, results, files)? } else { accuracy_charts(&rows, &paper, results, files)? };
    Ok(Section { heading: "Classification scores".into(), blocks: vec![Block::Figures(charts), Block::Table(table)] })
}

/// One chart per (family, reduction): accuracy per cell types × feature, ours beside the paper's.
fn accuracy_charts(rows: &[usize], paper: &[Option<f64>], results: &Table, files: &mut Files) -> Result<Vec<Figure>, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?);
    let accuracy = metric(results, "accuracy")?;
    let mut charts = Vec::new();
    let mut groups: BTreeMap<(String, String), Vec<usize>> = BTreeMap::new();
    for &r in rows {
        groups.entry((family[r].clone(), reduction[r].clone())).or_default().push(r);
    }
    for (index, ((fam, red), members)) in groups.iter().enumerate() {
        let names: Vec<String> = members.iter().map(|&r| format!("{} {}", cells[r], feature[r])).collect();
        let ours: Vec<f64> = members.iter().map(|&r| accuracy[r]).collect();
        let theirs: Vec<f64> = members.iter().map(|&r| paper.get(r).copied().flatten().unwrap_or(f64::NAN)).collect();
        let title = format!("{fam}, reduction {red}: clustering accuracy");
        let f = files.add(
            format!("figures/accuracy_{index:02}.png"),
            report::bar_chart_png(&names, &[("ours".into(), ours), ("paper".into(), theirs)], &title, "accuracy"),
        )?;
        charts.push(figure(f, format!("Accuracy per cell types × feature, {fam} with reduction {red} (the paper's Figs 5/8)")));
    }
    Ok(charts)
}

/// For a grouped analysis (`analysis.group_by`), one chart per family: accuracy against the
/// group (x, in sweep order), one bar per feature, for the first cell types of the grid (both
/// types when listed) and no reduction when listed, else the first (the paper's domain-size
/// figure shows images of both types); every other row is in the table below.
fn accuracy_per_group_charts(rows: &[usize], group_order: &[String], results: &Table, files: &mut Files) -> Result<Vec<Figure>, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?);
    let groups = results.nullable_string_column("group")?;
    let accuracy = metric(results, "accuracy")?;
    let mut families: Vec<&String> = rows.iter().map(|&r| &family[r]).collect();
    families.dedup();
    let mut charts = Vec::new();
    for (index, fam) in families.into_iter().enumerate() {
        let of_family: Vec<usize> = rows.iter().copied().filter(|&r| &family[r] == fam).collect();
        let chosen_cells = of_family.iter().map(|&r| &cells[r]).min_by_key(|c| order(&CELL_ORDER, c)).expect("rows of the family");
        let chosen_reduction = if of_family.iter().any(|&r| reduction[r] == "none") { "none".to_string() } else { reduction[of_family[0]].clone() };
        let mut series: Vec<(String, Vec<f64>)> = Vec::new();
        for &r in &of_family {
            if &cells[r] != chosen_cells || reduction[r] != chosen_reduction {
                continue;
            }
            let Some(position) = groups[r].as_ref().and_then(|g| group_order.iter().position(|x| x == g)) else { continue };
            let entry = match series.iter().position(|(name, _)| *name == feature[r]) {
                Some(i) => i,
                None => {
                    series.push((feature[r].clone(), vec![f64::NAN; group_order.len()]));
                    series.len() - 1
                }
            };
            series[entry].1[position] = accuracy[r];
        }
        if series.is_empty() {
            continue;
        }
        let reduction_name = super::results::reduction_display(&chosen_reduction);
        let title = format!("{fam}, {chosen_cells}, reduction {reduction_name}: accuracy per group");
        let f = files.add(format!("figures/accuracy_by_group_{index:02}.png"), report::bar_chart_png(group_order, &series, &title, "accuracy"))?;
        charts.push(figure(
            f,
            format!("One-to-one accuracy of {fam} ({chosen_cells}, reduction {reduction_name}) per group, each group embedded, clustered and scored on its own (the paper's domain-size figure); every combination is in the table"),
        ));
    }
    Ok(charts)
}

/// The objective annotator against the paper's non-conflicting claims: agreement per J_BO
/// slice, and the confusion of the two labellings.
fn phases_section(paths: &[&Path], catalog: &Table, files: &mut Files) -> Result<Section, StageError> {
    let agreement = super::phases::agreement(paths, catalog)?;
    let fraction = |agreed: usize, n: usize| if n == 0 { "–".to_string() } else { format!("{:.2}", agreed as f64 / n as f64) };
    let mut rows: Vec<Vec<String>> =
        agreement.per_slice.iter().map(|(slice, n, a)| vec![slice.clone(), n.to_string(), a.to_string(), fraction(*a, *n)]).collect();
    let (total, agreed) = agreement.total();
    rows.push(vec!["all".into(), total.to_string(), agreed.to_string(), fraction(agreed, total)]);
    let table = HtmlTable {
        caption: "Simulations whose phase the paper's Results text pins down (conflicting claims left out), and how many of them the annotator names the same."
            .into(),
        header_groups: vec![],
        header: ["J_BO", "claimed", "agreed", "agreement"].map(String::from).to_vec(),
        rows,
    };
    let mut blocks = vec![
        Block::Paragraph(format!(
            "The `phases` stage names each final frame from measured quantities (clusters at the contact distance, heterotypic contacts against random mixing, core/shell segregation, domain shape and packing; thresholds in `src/phases/params.rs`). {} simulations annotated.",
            agreement.annotated
        )),
        Block::Table(table),
    ];
    if !agreement.replicates.is_empty() {
        blocks.push(Block::Table(HtmlTable {
            caption: super::phases::REPLICATES_CAPTION.into(),
            header_groups: vec![],
            header: ["J_BO", "points", "pairs", "named alike (s)", "√s"].map(String::from).to_vec(),
            rows: agreement
                .replicates
                .iter()
                .map(|r| vec![r.slice.clone(), r.points.to_string(), r.pairs.to_string(), format!("{:.2}", r.alike_share()), format!("{:.2}", r.bound())])
                .collect(),
        }));
    }
    if !agreement.names.is_empty() {
        let f = files.add(
            "figures/phases_vs_paper.png".into(),
            report::confusion_png(&agreement.confusion, &agreement.names, &agreement.names, "paper's claim (rows) vs annotator (columns)"),
        )?;
        blocks.push(Block::Figures(vec![figure(f, "The paper's phase (rows) against the annotator's (columns), over every claimed simulation")]));
    }
    Ok(Section { heading: "Phase annotator vs the paper".into(), blocks })
}

/// Whether the runs reached steady state: the share per J_BO slice that every summary series
/// stopped drifting by the last frame, and the median largest cluster over time per slice.
fn steady_section(paths: &[&Path], catalog: &Table, files: &mut Files) -> Result<Section, StageError> {
    let summary = super::steady::summary(paths, catalog)?;
    let boxes: Vec<String> = summary.half_widths.iter().map(|l| format!("L = {l}")).collect();
    let groups: Vec<String> = summary.slices.iter().map(|s| format!("J_BO {}", s.j_bo)).collect();
    let shares: Vec<f64> = summary.slices.iter().map(|s| s.steady as f64 / s.simulations.max(1) as f64).collect();
    let title = format!("At steady state by step {} ({})", summary.last_step, boxes.join(", "));
    let bars = files.add("figures/steady_share.png".into(), report::bar_chart_png(&groups, &[("steady".into(), shares)], &title, "share of simulations"))?;
    let mut figures = vec![figure(bars, "Share of the simulations of each J_BO slice whose summaries all stopped drifting by the last frame")];
    if summary.steps.len() >= 2 {
        let x: Vec<f64> = summary.steps.iter().map(|&s| s as f64 / 1e6).collect();
        let series: Vec<(String, Vec<f32>)> = summary
            .slices
            .iter()
            .filter(|s| s.median_largest_cluster.iter().all(|v| v.is_finite()))
            .map(|s| (format!("J_BO {}", s.j_bo), s.median_largest_cluster.iter().map(|&v| v as f32).collect()))
            .collect();
        if !series.is_empty() {
            let lines =
                files.add("figures/steady_largest_cluster.png".into(), report::curves_png(&x, &series, "Median largest cluster (cells)", "step (millions)"))?;
            figures.push(figure(
                lines,
                "Median over each slice's simulations of the largest cluster, per stored frame: a rising curve at the end means still coarsening",
            ));
        }
    }
    let rows: Vec<Vec<String>> = summary
        .slices
        .iter()
        .map(|s| {
            let mut row = vec![
                s.j_bo.clone(),
                s.simulations.to_string(),
                format!("{} ({:.2})", s.steady, s.steady as f64 / s.simulations.max(1) as f64),
                s.median_steady_from.map_or("–".into(), |m| m.to_string()),
            ];
            row.extend(s.drifting.iter().map(usize::to_string));
            row
        })
        .collect();
    let mut header: Vec<String> = ["J_BO", "simulations", "steady", "median steady from"].map(String::from).to_vec();
    header.extend(crate::steady::SERIES.iter().map(|s| format!("drifting: {s}")));
    let table = HtmlTable {
        caption:
            "Per slice: simulations at steady state by the last frame, the median step from which they are, and how many are still drifting in each summary."
                .into(),
        header_groups: vec![],
        header,
        rows,
    };
    Ok(Section {
        heading: "Steady state".into(),
        blocks: vec![
            Block::Paragraph(
                "The `steady` stage summarises every stored frame (the cell count, clusters at the contact distance, the largest cluster, mean contacts, total H0 and H1 persistence) and calls a series drifting over a window of 20 % of the run when its least-squares slope is over 3 standard errors from zero and changes it by over 5 % (`steady:` in pipeline.yaml).".into(),
            ),
            Block::Table(table),
            Block::Figures(figures),
        ],
    })
}

/// The joint 2-d embeddings, each coloured by phase and by every adhesion parameter (Figs 4/7),
/// with the per-phase Gaussian fits; grouped by feature set (`sets[i]` names `paths[i]`; a
/// set's reductions are consecutive).
fn embeddings_section(paths: &[&Path], sets: &[String], catalog: &Table, labels: &BTreeMap<String, String>, files: &mut Files) -> Result<Section, StageError> {
    let sims = catalog.string_column("sim")?;
    let parameters: Vec<(&str, Vec<f64>)> = ["j_bb", "j_oo", "j_bo"]
        .into_iter()
        .filter(|name| catalog.has_column(name))
        .map(|name| Ok((name, catalog.f64_column(name)?)))
        .collect::<Result<_, StageError>>()?;
    let row_of: BTreeMap<&str, usize> = sims.iter().enumerate().map(|(r, s)| (s.as_str(), r)).collect();
    let mut blocks = vec![Block::Paragraph(
        "Each reduction applied jointly to a feature set (`analysis.scatter`; default: both cell types' persistence images, H0, H1 and H0+H1, the paper's SI GMM figures) down to 2 dimensions, one point per simulation (the paper's Figs 4/7).".into(),
    )];
    let mut figures = Vec::new();
    let mut notes = Vec::new();
    for (index, (path, set)) in paths.iter().zip(sets).enumerate() {
        // A set's figures under one heading; its file names carry the set.
        if index == 0 || sets[index - 1] != *set {
            blocks.extend(flush_figures(&mut figures, &mut notes));
            blocks.push(Block::Paragraph(format!("Feature set: {set}.")));
        }
        let slug = file_slug(set);
        let table = Table::read(path)?;
        let method = table
            .metadata
            .get(super::embed::META_INFO)
            .and_then(|info| serde_json::from_str::<serde_json::Value>(info).ok())
            .and_then(|v| v["method"].as_str().map(str::to_string))
            .unwrap_or_else(|| "embedding".into());
        let name = format!("{} ({set})", super::results::reduction_display(&method));
        let embedded = table.string_column("sim")?;
        let (width, values) = table.vector_column("embedding")?;
        if width != 2 {
            return Err(StageError::Input { path: path.to_path_buf(), message: format!("embedding has {width} dimensions, the scatter plots need 2") });
        }
        let points: Vec<[f32; 2]> = values.chunks(2).map(|p| [p[0], p[1]]).collect();
        let phases: Vec<String> = embedded.iter().map(|s| labels.get(s).cloned().unwrap_or_else(|| "unlabelled".into())).collect();
        let f = files.add(
            format!("figures/embedding_{slug}_{method}_phase.png"),
            report::scatter_png(&points, report::ColourBy::Categorical(phases.clone()), &format!("{name}: coloured by phase")),
        )?;
        figures.push(figure(f, format!("2-d {name} embedding, coloured by ground-truth phase")));
        match phase_gaussians(&points, &phases) {
            // A mixture that cannot be fitted (a degenerate embedding) costs its two figures, not
            // the report; the page says why they are missing.
            Err(e) => notes.push(format!("The Gaussian fit per phase of the {name} embedding is not drawn: {e}.")),
            Ok(None) => {}
            Ok(Some((ellipses, distances))) => {
                let f = files.add(
                    format!("figures/embedding_{slug}_{method}_gmm.png"),
                    report::scatter_with_ellipses_png(
                        &points,
                        report::ColourBy::Categorical(phases.clone()),
                        &ellipses,
                        &format!("{name}: Gaussian fit per phase"),
                    ),
                )?;
                figures.push(figure(f, format!("2-d {name} embedding with a Gaussian mixture fitted by EM from one component per phase (scikit-learn's GaussianMixture, full covariances); dashed: each component's unit-standard-deviation ellipse (the paper's SI GMM figures)")));
                let f = files.add(
                    format!("figures/embedding_{slug}_{method}_centre_distance.png"),
                    report::swarm_box_png(&distances, &format!("{name}: distance to the phase's centre"), "distance (embedding units)"),
                )?;
                figures.push(figure(f, format!("Each simulation's distance to the mean of its phase's fitted Gaussian in the 2-d {name} embedding; box: 25th–75th percentile, line: median. Misclassified simulations tend to lie far from their centre (the paper's Results)")));
            }
        }
        for (parameter, column) in &parameters {
            let colour: Vec<f64> = embedded.iter().map(|s| row_of.get(s.as_str()).map_or(f64::NAN, |&r| column[r])).collect();
            let label = parameter.to_uppercase();
            let f = files.add(
                format!("figures/embedding_{slug}_{method}_{parameter}.png"),
                report::scatter_png(&points, report::ColourBy::Continuous(colour, label.clone()), &format!("{name}: coloured by {label}")),
            )?;
            figures.push(figure(f, format!("2-d {name} embedding, coloured by {label}")));
        }
    }
    blocks.extend(flush_figures(&mut figures, &mut notes));
    Ok(Section { heading: "2-D embeddings".into(), blocks })
}

/// One feature set's figures, then its notes, as blocks; leaves both empty.
fn flush_figures(figures: &mut Vec<Figure>, notes: &mut Vec<String>) -> Vec<Block> {
    let figures = std::mem::take(figures);
    (!figures.is_empty()).then_some(Block::Figures(figures)).into_iter().chain(std::mem::take(notes).into_iter().map(Block::Paragraph)).collect()
}

/// A feature set's name as a file-name part: "images, both types, h0+h1" → "images_both_types_h0_h1".
fn file_slug(set: &str) -> String {
    set.split(|c: char| !c.is_ascii_alphanumeric()).filter(|part| !part.is_empty()).collect::<Vec<_>>().join("_")
}

/// Each phase's unit-standard-deviation ellipse, and per phase the distances of its simulations
/// to its centre.
type PhaseGaussians = (Vec<report::Ellipse>, Vec<(String, Vec<f64>)>);

/// The per-phase Gaussian fits of one 2-d embedding: a mixture with one component per labelled
/// phase, started at each phase's mean and covariance and refined by EM
/// ([`crate::cluster::fit_mixture`]); returns each component's unit-standard-deviation ellipse
/// and, per phase, its simulations' distances to their component's mean. `None` when no
/// simulation is labelled.
fn phase_gaussians(points: &[[f32; 2]], phases: &[String]) -> Result<Option<PhaseGaussians>, crate::cluster::ClusterError> {
    // The scatter's legend order, so components, ellipses and swarm groups line up with it.
    let names: Vec<&str> = report::ordered_categories(phases).into_iter().filter(|p| *p != "unlabelled").collect();
    if names.is_empty() {
        return Ok(None);
    }
    let (coordinates, labels): (Vec<Vec<f64>>, Vec<usize>) = points
        .iter()
        .zip(phases)
        .filter_map(|(p, phase)| names.iter().position(|n| n == phase).map(|label| (vec![f64::from(p[0]), f64::from(p[1])], label)))
        .unzip();
    let params = crate::cluster::MixtureParams::default();
    let init = crate::cluster::components_from_labels(&coordinates, &labels, names.len(), params.reg_covar)?;
    let fit = crate::cluster::fit_mixture(&coordinates, &init, &params)?;
    let ellipses = fit
        .components
        .iter()
        .zip(&names)
        .filter_map(|(component, name)| {
            let (major, minor, angle) = crate::cluster::ellipse_2d(component, 1.0)?;
            Some(report::Ellipse { category: name.to_string(), centre: [component.mean[0], component.mean[1]], semi_axes: [major, minor], angle })
        })
        .collect();
    let mut distances: Vec<(String, Vec<f64>)> = names.iter().map(|n| (n.to_string(), Vec::new())).collect();
    for (point, &label) in coordinates.iter().zip(&labels) {
        let mean = &fit.components[label].mean;
        distances[label].1.push((point[0] - mean[0]).hypot(point[1] - mean[1]));
    }
    Ok(Some((ellipses, distances)))
}

/// The confusion matrix of the best-scoring combination of each feature family.
fn confusion_section(results: &Table, files: &mut Files) -> Result<Option<Section>, StageError> {
    if !results.has_column("confusion") {
        return Ok(None);
    }
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, confusion) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("confusion")?);
    let accuracy = metric(results, "accuracy")?;
    let mut figures = Vec::new();
    for (fam, r) in best_rows(&family, &accuracy) {
        let parsed: serde_json::Value =
            serde_json::from_str(&confusion[r]).map_err(|e| StageError::Input { path: results.path.clone(), message: format!("confusion of row {r}: {e}") })?;
        let phases: Vec<String> = parsed["phases"].as_array().map(|a| a.iter().filter_map(|p| p.as_str().map(String::from)).collect()).unwrap_or_default();
        let counts: Vec<Vec<u64>> = parsed["counts"]
            .as_array()
            .map(|rows| rows.iter().map(|row| row.as_array().map(|c| c.iter().filter_map(|v| v.as_u64()).collect()).unwrap_or_default()).collect())
            .unwrap_or_default();
        if phases.is_empty() {
            continue;
        }
        let title = format!("{fam}, {} {}, {}: accuracy {:.2}", cells[r], feature[r], super::results::reduction_display(&reduction[r]), accuracy[r]);
        let f = files.add(format!("figures/confusion_{fam}.png"), report::confusion_png(&counts, &phases, &phases, &title))?;
        figures
            .push(figure(f, format!("Confusion matrix of the best {fam} combination: true phase (rows) against the phase of the matched cluster (columns)")));
    }
    Ok(Some(Section { heading: "Confusion matrices".into(), blocks: vec![Block::Figures(figures)] }))
}

/// The row of each feature family with the highest one-to-one accuracy; ties go to the first
/// row, so the choice is deterministic.
fn best_rows<'a>(family: &'a [String], accuracy: &[f64]) -> BTreeMap<&'a str, usize> {
    let mut best: BTreeMap<&str, usize> = BTreeMap::new();
    for r in 0..family.len() {
        if accuracy[r].is_nan() {
            continue;
        }
        let entry = best.entry(family[r].as_str()).or_insert(r);
        if accuracy[r] > accuracy[*entry] {
            *entry = r;
        }
    }
    best
}

/// Misclassified simulations shown per family (the best combination's first ones, in simulation
/// order): enough to see what the errors look like without a sheet per simulation.
const MISCLASSIFIED_SHOWN: usize = 8;

/// For the best combination of each family, the final frames of the simulations it gets wrong,
/// each beside a correctly classified simulation of its true phase and of the phase it was
/// classified as (the paper's discussion of misclassified conditions at phase boundaries).
fn misclassified_section(
    results: &Table,
    finals: &BTreeMap<String, FrameColumns>,
    half_width_of: &BTreeMap<&str, f64>,
    files: &mut Files,
) -> Result<Option<Section>, StageError> {
    if !results.has_column("breakdown") {
        return Ok(None);
    }
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, breakdowns) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("breakdown")?);
    let accuracy = metric(results, "accuracy")?;
    // Short enough for a 120-pixel panel; the caption says that the other two are correctly
    // classified simulations.
    let columns = ["misclassified".to_string(), "its phase".to_string(), "phase given".to_string()];
    let mut figures = Vec::new();
    for (fam, r) in best_rows(&family, &accuracy) {
        let breakdown: super::score::Breakdown = serde_json::from_str(&breakdowns[r])
            .map_err(|e| StageError::Input { path: results.path.clone(), message: format!("breakdown of row {r}: {e}") })?;
        let example_of: BTreeMap<&str, &str> =
            breakdown.phases.iter().filter_map(|p| p.correct_example.as_deref().map(|sim| (p.phase.as_str(), sim))).collect();
        let shown: Vec<&super::score::Misclassified> = breakdown.misclassified.iter().take(MISCLASSIFIED_SHOWN).collect();
        if shown.is_empty() {
            continue;
        }
        let snapshot = |sim: &str, label: String| {
            let (x, y, t) = finals.get(sim)?;
            let half_width = *half_width_of.get(sim)?;
            Some(SheetCell { snapshot: Snapshot { x, y, cell_type: t, half_width, title: String::new() }, label: Some(label) })
        };
        let mut rows = Vec::new();
        let mut sheet = Vec::new();
        for m in &shown {
            rows.push(format!("{} → {}", m.phase, m.predicted));
            sheet.push(snapshot(&m.sim, m.phase.clone()));
            sheet.push(example_of.get(m.phase.as_str()).and_then(|sim| snapshot(sim, m.phase.clone())));
            sheet.push(example_of.get(m.predicted.as_str()).and_then(|sim| snapshot(sim, m.predicted.clone())));
        }
        let title = format!(
            "{fam}, {} {}, {}: {} of {} misclassified",
            cells[r],
            feature[r],
            super::results::reduction_display(&reduction[r]),
            shown.len(),
            breakdown.misclassified.len()
        );
        let f = files.add(
            format!("figures/misclassified_{fam}.png"),
            report::contact_sheet_png(&rows, &columns, report::SheetAxes { rows: "", columns: "rows: true phase → phase given" }, &sheet, &title, 120),
        )?;
        figures.push(figure(
            f,
            format!("The best {fam} combination's misclassified simulations (rows: true phase → the phase of its matched cluster), each beside a correctly classified simulation of its true phase (\"its phase\") and of the phase it was given (\"phase given\"); a grey panel: no such simulation"),
        ));
    }
    if figures.is_empty() {
        return Ok(None);
    }
    Ok(Some(Section { heading: "Misclassified simulations".into(), blocks: vec![Block::Figures(figures)] }))
}

/// Positions, diagrams, images, curves and order parameters of a few simulations (Figs S11–S13).
fn representatives_section(
    inputs: &ReportInputs,
    params: &ReportParams,
    finals: &BTreeMap<String, FrameColumns>,
    time_lapses: &BTreeMap<String, Vec<Cloud>>,
    catalog: &Table,
    labels: &BTreeMap<String, String>,
    files: &mut Files,
) -> Result<Section, StageError> {
    let sims = catalog.string_column("sim")?;
    let sweep_labels = catalog.string_column("label")?;
    let half_width = catalog.f64_column("half_width")?;
    let read_all = |role: &str| -> Result<Vec<Table>, StageError> { inputs.all(role).iter().map(|p| Table::read(p).map_err(StageError::from)).collect() };
    let (diagrams, images, curves, orderparams) = (read_all("diagrams")?, read_all("images")?, read_all("curves")?, read_all("orderparams")?);
    let mut blocks = vec![Block::Paragraph("Representative simulations: final positions, persistence diagrams, the H0 image as a curve and the H1 image as a heat map, persistence curves, and radial/angular distribution functions (Figs S11–S13).".into())];
    for (n, sim) in params.representatives.iter().enumerate() {
        let Some(row) = sims.iter().position(|s| s == sim) else {
            return Err(StageError::Input { path: catalog.path.clone(), message: format!("representative {sim:?} is not a simulation of this catalog") });
        };
        let phase = labels.get(sim).map(|p| format!(", phase {p}")).unwrap_or_default();
        let name = format!("{}{phase}", sweep_labels[row]);
        let mut figures = Vec::new();
        if let Some((x, y, t)) = finals.get(sim) {
            let snapshot = Snapshot { x, y, cell_type: t, half_width: half_width[row], title: name.clone() };
            figures.push(figure(files.add(format!("figures/sim{n}_positions.png"), report::snapshot_png(&snapshot, 320))?, "final positions"));
        }
        if let Some((table, rows)) = final_frame_rows(&diagrams, sim)? {
            let subset = table.string_column("subset")?;
            let (dim, birth, death) = (table.u64_column("dim")?, table.f64_column("birth")?, table.f64_column("death")?);
            let pairs: Vec<(u8, f64, f64)> = rows.into_iter().filter(|&r| subset[r] == "all").map(|r| (dim[r] as u8, birth[r], death[r])).collect();
            figures.push(figure(
                files.add(format!("figures/sim{n}_diagram.png"), report::diagram_png(&pairs, params.max_eps, &format!("{name}: persistence diagram")))?,
                "persistence diagram (all cells)",
            ));
        }
        if let Some((table, rows)) = final_frame_rows(&images, sim)? {
            let subset = table.string_column("subset")?;
            let shapes: BTreeMap<String, Vec<usize>> =
                table.metadata.get(super::features::META_SHAPES).and_then(|s| serde_json::from_str(s).ok()).unwrap_or_default();
            if let (Ok((w0, h0)), Some(shape)) = (table.vector_column("h0"), shapes.get("h0")) {
                let x: Vec<f64> = (0..shape[0]).map(|i| (i as f64 + 0.5) * params.max_eps / shape[0] as f64).collect();
                let series: Vec<(String, Vec<f32>)> = rows.iter().map(|&r| (subset[r].clone(), h0[r * w0..(r + 1) * w0].to_vec())).collect();
                figures.push(figure(
                    files.add(format!("figures/sim{n}_image_h0.png"), report::curves_png(&x, &series, &format!("{name}: H0 image"), "persistence"))?,
                    "H0 persistence image per subset",
                ));
            }
            if let (Ok((w1, h1)), Some(shape), Some(all)) = (table.vector_column("h1"), shapes.get("h1"), rows.iter().copied().find(|&r| subset[r] == "all")) {
                // Stored [birth][persistence]; the heat map draws rows bottom-up, so persistence
                // on the vertical axis needs the transpose.
                let (nb, np) = (shape[0], shape[1]);
                let image = &h1[all * w1..(all + 1) * w1];
                let transposed: Vec<f32> = (0..np).flat_map(|p| (0..nb).map(move |b| image[b * np + p])).collect();
                figures.push(figure(
                    files.add(
                        format!("figures/sim{n}_image_h1.png"),
                        report::heatmap_png(&transposed, np, nb, &format!("{name}: H1 image (all cells)"), "birth pixel", "persistence pixel"),
                    )?,
                    "H1 persistence image",
                ));
            }
        }
        if let Some((table, rows)) = final_frame_rows(&curves, sim)? {
            let subset = table.string_column("subset")?;
            if let (Ok((w0, h0)), Ok((w1, h1)), Some(all)) =
                (table.vector_column("h0"), table.vector_column("h1"), rows.iter().copied().find(|&r| subset[r] == "all"))
            {
                let x: Vec<f64> = (0..w0).map(|i| i as f64 * params.max_eps / w0 as f64).collect();
                let series = vec![("H0".to_string(), h0[all * w0..(all + 1) * w0].to_vec()), ("H1".to_string(), h1[all * w1..(all + 1) * w1].to_vec())];
                figures.push(figure(
                    files.add(format!("figures/sim{n}_curves.png"), report::curves_png(&x, &series, &format!("{name}: persistence curves"), "t"))?,
                    "Gaussian persistence curves (all cells)",
                ));
            }
        }
        if let Some((table, rows)) = final_frame_rows(&orderparams, sim)? {
            let subset = table.string_column("subset")?;
            if let (Ok((wr, rdf)), Ok((wa, adf))) = (table.vector_column("rdf"), table.vector_column("adf")) {
                let n_r = wr / 2;
                let r_max = radial_range(table);
                let r: Vec<f64> = (0..n_r).map(|i| i as f64 * r_max / (n_r - 1).max(1) as f64).collect();
                let mut series = Vec::new();
                for &k in &rows {
                    series.push((format!("{} homotypic", subset[k]), rdf[k * wr..k * wr + n_r].to_vec()));
                    series.push((format!("{} heterotypic", subset[k]), rdf[k * wr + n_r..(k + 1) * wr].to_vec()));
                }
                figures.push(figure(
                    files.add(format!("figures/sim{n}_rdf.png"), report::curves_png(&r, &series, &format!("{name}: radial distribution"), "r"))?,
                    "radial distribution functions",
                ));
                let theta: Vec<f64> = (0..wa).map(|i| i as f64 * std::f64::consts::TAU / wa as f64).collect();
                let series: Vec<(String, Vec<f32>)> = rows.iter().map(|&k| (subset[k].clone(), adf[k * wa..(k + 1) * wa].to_vec())).collect();
                figures.push(figure(
                    files.add(format!("figures/sim{n}_adf.png"), report::curves_png(&theta, &series, &format!("{name}: angular distribution"), "θ"))?,
                    "angular distribution functions",
                ));
            }
        }
        // Time-lapse strips from the simulation's own snapshots, in linear and in log-spaced time.
        if let Some(all_frames) = time_lapses.get(sim) {
            let columns: Vec<(FrameColumns, u64)> = all_frames.iter().map(|f| (frame_columns(f), f.step)).collect();
            let snapshots: Vec<Snapshot> =
                columns.iter().map(|((x, y, t), step)| Snapshot { x, y, cell_type: t, half_width: half_width[row], title: format!("step {step}") }).collect();
            let steps: Vec<u64> = all_frames.iter().map(|f| f.step).collect();
            for (spacing, picks) in [("linear", linear_picks(steps.len(), STRIP_FRAMES)), ("log", log_picks(&steps, STRIP_FRAMES))] {
                let chosen: Vec<Snapshot> = picks.iter().map(|&k| snapshots[k].clone()).collect();
                if !chosen.is_empty() {
                    let f = files
                        .add(format!("figures/sim{n}_strip_{spacing}.png"), report::strip_png(&chosen, 160, &format!("{name}: time lapse, {spacing} time")))?;
                    figures.push(figure(f, format!("snapshots over time, {spacing}ly spaced (Figs S1/S2)")));
                }
            }
            if n == 0 && !snapshots.is_empty() {
                let f = files.add(format!("figures/sim{n}_animation.png"), report::animation_png(&snapshots, 240, ANIMATION_FRAME_MS))?;
                figures.push(figure(f, "every stored snapshot as an animation (animated PNG)"));
            }
        }
        blocks.push(Block::Paragraph(name));
        blocks.push(Block::Figures(figures));
    }
    Ok(Section { heading: "Representative simulations".into(), blocks })
}

/// The first of `tables` that holds `sim`, and the rows of its last frame there: a user's
/// standalone file may hold several simulations and every stored frame (`diagrams --frame all`),
/// and a representative's figures show its final configuration only.
fn final_frame_rows<'t>(tables: &'t [Table], sim: &str) -> Result<Option<(&'t Table, Vec<usize>)>, StageError> {
    for table in tables {
        let sims = table.string_column("sim")?;
        let steps = if table.has_column("step") { table.u64_column("step")? } else { vec![0; sims.len()] };
        let Some(last) = (0..sims.len()).filter(|&r| sims[r] == sim).map(|r| steps[r]).max() else { continue };
        return Ok(Some((table, (0..sims.len()).filter(|&r| sims[r] == sim && steps[r] == last).collect())));
    }
    Ok(None)
}

/// The r axis of an orderparams table: its footer's `order.r_max` (the stage writes it), else
/// the paper's 20.
fn radial_range(table: &Table) -> f64 {
    table
        .metadata
        .get(table::META_PARAMS)
        .and_then(|params| serde_json::from_str::<serde_json::Value>(params).ok())
        .and_then(|params| params["order"]["r_max"].as_f64())
        .unwrap_or(20.0)
}

/// Snapshots per time-lapse strip.
const STRIP_FRAMES: usize = 6;
/// Display time of each animation frame.
const ANIMATION_FRAME_MS: u16 = 120;

/// `count` indices spread evenly over `0..len`, first and last included.
fn linear_picks(len: usize, count: usize) -> Vec<usize> {
    if len <= count {
        return (0..len).collect();
    }
    (0..count).map(|k| k * (len - 1) / (count - 1)).collect()
}

/// Indices of the stored frames nearest (in log time) to `count` log-spaced times between the
/// first non-zero step and the last, after the initial frame: early rearrangements get as
/// many panels as the slow late coarsening. With linearly stored snapshots the earliest
/// panels can coincide; duplicates are dropped.
fn log_picks(steps: &[u64], count: usize) -> Vec<usize> {
    let Some(first) = steps.iter().position(|&s| s > 0) else { return (0..steps.len().min(1)).collect() };
    let (low, high) = ((steps[first] as f64).ln(), (*steps.last().expect("non-empty") as f64).ln());
    let mut picks: Vec<usize> = if first > 0 { vec![0] } else { Vec::new() };
    let targets = count.saturating_sub(picks.len()).max(1);
    for k in 0..targets {
        let target = if targets == 1 { high } else { low + (high - low) * k as f64 / (targets - 1) as f64 };
        let nearest = (first..steps.len())
            .min_by(|&a, &b| ((steps[a] as f64).ln() - target).abs().total_cmp(&((steps[b] as f64).ln() - target).abs()))
            .expect("non-empty range");
        if picks.last() != Some(&nearest) {
            picks.push(nearest);
        }
    }
    picks
}

/// Runs a report task file from the driver.
pub fn run_task(task: &super::TaskSpec, out: &Path) -> Result<(), StageError> {
    let params: ReportParams = task.params(super::StageKind::Report)?;
    let mut by_role: BTreeMap<&str, Vec<&Path>> = BTreeMap::new();
    for input in &task.inputs {
        by_role.entry(input.role.as_str()).or_default().push(input.path.as_path());
    }
    let batch = report(&ReportInputs { by_role }, &params)?;
    table::write_parquet(out, &batch, &task.footer())?;
    Ok(())
}

/// A frame's cells column by column: x, y, cell type.
type FrameColumns = (Vec<f64>, Vec<f64>, Vec<u8>);

fn frame_columns(frame: &Cloud) -> FrameColumns {
    (frame.points.iter().map(|p| p.0[0]).collect(), frame.points.iter().map(|p| p.0[1]).collect(), frame.points.iter().map(|p| p.1).collect())
}

/// What `materialise` may replace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExistingFolder {
    /// Whatever is at the path: for the folder inside a store, which is the store's own.
    Replace,
    /// Only an empty folder or an earlier report (see `output::folder_target`): for a folder
    /// the user names, since `report --out ~` must not replace a home folder.
    OnlyReports,
}

/// Writes a report artifact out as a folder, replacing the previous one whole: the files go to
/// a temporary sibling folder that is then renamed into place. A folder that already holds
/// exactly the artifact's files is left untouched, so a no-op rerun keeps its modification times
/// (what rsync, make and Snakemake look at).
pub fn materialise(artifact: &Path, folder: &Path, existing: ExistingFolder) -> Result<PathBuf, StageError> {
    let table = Table::read(artifact)?;
    let paths = table.string_column("path")?;
    let bytes = table
        .column("bytes")?
        .as_any()
        .downcast_ref::<BinaryArray>()
        .ok_or_else(|| StageError::Input { path: artifact.into(), message: "bytes is not a binary column".into() })?;
    let files: Vec<(&str, &[u8])> = paths.iter().enumerate().map(|(row, relative)| (relative.as_str(), bytes.value(row))).collect();
    // Names come from our own artifact, but are still checked: relative, no `..`.
    if let Some((relative, _)) = files.iter().find(|(relative, _)| relative.starts_with('/') || relative.split('/').any(|part| part == ".." || part.is_empty()))
    {
        return Err(StageError::Input { path: artifact.into(), message: format!("refusing report file name {relative:?}") });
    }
    if folder_holds_exactly(folder, &files) {
        return Ok(folder.join("index.html"));
    }
    let folder = &match existing {
        ExistingFolder::Replace => folder.to_path_buf(),
        ExistingFolder::OnlyReports => crate::output::folder_target(folder, crate::report::html::GENERATOR)?,
    };
    let parent = match folder.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source: std::io::Error| StageError::Io { path, source }
    };
    std::fs::create_dir_all(parent).map_err(io(parent))?;
    let staging = crate::output::temporary_dir_in(parent, ".tmp-report-")?;
    for (relative, content) in &files {
        let target = staging.path().join(relative);
        if let Some(dir) = target.parent() {
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        std::fs::write(&target, content).map_err(io(&target))?;
    }
    let staged = staging.keep();
    let old = parent.join(format!(".tmp-report-old-{}", std::process::id()));
    if folder.exists() {
        std::fs::rename(folder, &old).map_err(io(folder))?;
    }
    std::fs::rename(&staged, folder).map_err(io(folder))?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(folder.join("index.html"))
}

/// Whether `folder` holds exactly `files` (relative path, bytes): each with those bytes, and no
/// other file. Any read error means "no": the folder is then rewritten.
fn folder_holds_exactly(folder: &Path, files: &[(&str, &[u8])]) -> bool {
    fn count_files(dir: &Path) -> std::io::Result<usize> {
        let mut count = 0;
        for entry in std::fs::read_dir(dir)? {
            let entry = entry?;
            count += if entry.file_type()?.is_dir() { count_files(&entry.path())? } else { 1 };
        }
        Ok(count)
    }
    // If every name is present with its bytes, a file count equal to the number of distinct
    // names means there is nothing else.
    let names: std::collections::BTreeSet<&str> = files.iter().map(|(relative, _)| *relative).collect();
    count_files(folder).is_ok_and(|count| count == names.len())
        && files.iter().all(|(relative, content)| std::fs::read(folder.join(relative)).is_ok_and(|on_disk| on_disk == *content))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use arrow_array::{StringArray, UInt64Array};

    use super::{final_frame_rows, linear_picks, log_picks, phase_gaussians, radial_range};
    use crate::table::test_table;

    #[test]
    fn a_representative_gets_its_own_final_frame_from_a_table_of_many() {
        // Two simulations, each with frames at steps 0 and 10, two subsets per frame.
        let sims = ["a", "a", "a", "a", "b", "b", "b", "b"];
        let steps = [0u64, 0, 10, 10, 0, 0, 10, 10];
        let table = test_table(vec![
            ("sim", Arc::new(StringArray::from(sims.to_vec())) as _),
            ("step", Arc::new(UInt64Array::from(steps.to_vec())) as _),
            ("subset", Arc::new(StringArray::from(["all", "blue"].repeat(4))) as _),
        ]);
        let tables = [table];
        let (_, rows) = final_frame_rows(&tables, "b").unwrap().unwrap();
        assert_eq!(rows, [6, 7]);
        assert!(final_frame_rows(&tables, "c").unwrap().is_none());
        // No footer: the paper's r range.
        assert_eq!(radial_range(&tables[0]), 20.0);
    }

    #[test]
    fn linear_picks_include_both_ends() {
        assert_eq!(linear_picks(101, 6), vec![0, 20, 40, 60, 80, 100]);
        assert_eq!(linear_picks(3, 6), vec![0, 1, 2]);
    }

    #[test]
    fn phase_gaussians_centre_each_phase_and_measure_distances_to_it() {
        // Two phases, each the corners of a square of side 2 (mean at the centre, covariance
        // the identity), far apart, plus an unlabelled point that no component sees.
        let square = |x: f32, y: f32| [[x, y], [x + 2.0, y], [x, y + 2.0], [x + 2.0, y + 2.0]];
        let points: Vec<[f32; 2]> = square(10.0, 10.0).into_iter().chain(square(0.0, 0.0)).chain([[50.0, 50.0]]).collect();
        let phases: Vec<String> = ["iv", "iv", "iv", "iv", "i", "i", "i", "i", "unlabelled"].map(String::from).into();
        let (ellipses, distances) = phase_gaussians(&points, &phases).unwrap().unwrap();
        // Phases in numeral order, whatever the order of the points.
        assert_eq!(ellipses.iter().map(|e| e.category.as_str()).collect::<Vec<_>>(), ["i", "iv"]);
        for (ellipse, centre) in ellipses.iter().zip([[1.0, 1.0], [11.0, 11.0]]) {
            assert!((ellipse.centre[0] - centre[0]).abs() < 1e-9 && (ellipse.centre[1] - centre[1]).abs() < 1e-9, "{ellipse:?}");
            assert!(ellipse.semi_axes.iter().all(|a| (a - 1.0).abs() < 1e-6), "unit covariance: {ellipse:?}");
        }
        assert_eq!(distances.iter().map(|(name, d)| (name.as_str(), d.len())).collect::<Vec<_>>(), [("i", 4), ("iv", 4)]);
        assert!(distances.iter().flat_map(|(_, d)| d).all(|d| (d - 2f64.sqrt()).abs() < 1e-9));
        let nobody: Vec<String> = vec!["unlabelled".into(); points.len()];
        assert!(phase_gaussians(&points, &nobody).unwrap().is_none());
    }

    #[test]
    fn log_picks_follow_log_time() {
        // Steps 0, 10, 20, …, 10000 (1001 frames): targets 10, 10^1.75, 10^2.5, 10^3.25, 10^4
        // after the initial frame, i.e. steps 10, 56→60, 316→320, 1778→1780, 10000.
        let steps: Vec<u64> = (0..=1000).map(|i| i * 10).collect();
        let picks = log_picks(&steps, 6);
        let chosen: Vec<u64> = picks.iter().map(|&i| steps[i]).collect();
        assert_eq!(chosen, vec![0, 10, 60, 320, 1780, 10000]);
    }
}
