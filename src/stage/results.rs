//! The `results` stage: every score row in one table, the paper's numbers beside ours, and its
//! Markdown rendering. The driver runs it in-process.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use serde::{Deserialize, Serialize};

use super::StageError;
use super::score::{Breakdown, Combination};
use crate::labels::Population;
use crate::model::ModelParams;
use crate::table::Table;

pub const VERSION: u32 = 4;

/// The paper's Tables S1–S6 (accuracy, precision, recall, F1 per combination).
pub const PAPER_TABLES: &str = include_str!("../../reference/paper_tables_clustering.csv");
/// The paper's Tables S7–S8 (SVM accuracy at C = 0.5, 1, 2; its lenient scorer).
pub const PAPER_SVM_TABLES: &str = include_str!("../../reference/paper_tables_svm.csv");

/// Parameters of the `results` task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultsParams {
    /// How much of the paper's sweep each analysis group is, one entry per group (a single
    /// `None` group when ungrouped).
    pub scopes: Vec<PaperScope>,
}

/// The adhesion values of the paper's constant-population sweep on each of J_BB, J_OO and
/// J_BO (Methods L131); the proliferating sweep leaves out the two lowest.
const PAPER_ADHESION_VALUES: [f64; 8] = [0.0, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25];

/// How much of the paper's sweep a group of simulations is. The paper's Tables S1–S8 score its
/// whole sweep: two types at 60:40, N = 200 (at the start), every point of its adhesion grid.
/// A part of that grid holds other phases in other proportions, so its scores and the paper's
/// are not like for like; the results say so wherever they print the paper's numbers. The box
/// is not part of the test: the paper's text and its authors' code name different boxes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperScope {
    /// The analysis group (`analysis.group_by`); `None` for an ungrouped analysis.
    pub group: Option<String>,
    /// The paper's grid points (J_BB, J_OO, J_BO) the group simulates in the paper's setting.
    pub points: usize,
    /// The number of points of the paper's grid for the population: 512, or 216 with
    /// proliferation.
    pub of: usize,
    /// The group's simulations outside the paper's sweep: another number or ratio of types,
    /// another starting population, adhesion off the grid.
    pub others: usize,
}

/// [`PaperScope::describe`] of the paper's whole sweep.
const WHOLE_SWEEP: &str = "the paper's whole sweep";

impl PaperScope {
    /// The scope of the simulations with these model parameters, against the paper's sweep for
    /// `population`.
    pub fn of_models<'a>(group: Option<String>, models: impl IntoIterator<Item = &'a ModelParams>, population: Population) -> PaperScope {
        let values: &[f64] = match population {
            Population::Constant => &PAPER_ADHESION_VALUES,
            Population::Proliferating => &PAPER_ADHESION_VALUES[2..],
        };
        // Grid values by index, so that equal points compare exactly.
        let on_grid = |j: f64| values.iter().position(|&v| (v - j).abs() < 1e-9);
        let mut points = std::collections::BTreeSet::new();
        let mut others = 0;
        for model in models {
            let papers_setting = model.adhesion.len() == 2 && model.n_cells == 200 && model.fractions.len() == 2 && (model.fractions[0] - 0.6).abs() < 1e-9;
            let point = papers_setting.then(|| (on_grid(model.adhesion[0][0]), on_grid(model.adhesion[1][1]), on_grid(model.adhesion[0][1])));
            match point {
                Some((Some(bb), Some(oo), Some(bo))) => {
                    points.insert((bb, oo, bo));
                }
                _ => others += 1,
            }
        }
        PaperScope { group, points: points.len(), of: values.len().pow(3), others }
    }

    /// Whether the group is the paper's whole sweep and nothing else.
    pub fn is_whole(&self) -> bool {
        self.points == self.of && self.others == 0
    }

    /// The scope in words, as the results table's `paper_scope` column and captions give it.
    pub fn describe(&self) -> String {
        let mut words = if self.is_whole() { WHOLE_SWEEP.to_string() } else { format!("{} of the {} points of the paper's grid", self.points, self.of) };
        if self.others > 0 {
            words.push_str(&format!(", and {} simulations outside its sweep", self.others));
        }
        words
    }
}

/// The paper's names for our combination fields.
fn paper_key(c: &Combination) -> Option<(String, String, String, String, String)> {
    let table = match (c.population.as_str(), c.family.as_str()) {
        ("constant", "images") => "S1",
        ("constant", "curves") => "S2",
        ("constant", "orderparams") => "S3",
        ("proliferating", "images") => "S4",
        ("proliferating", "curves") => "S5",
        ("proliferating", "orderparams") => "S6",
        _ => return None,
    };
    let cells = match c.cell_types.as_str() {
        "both" => "B+O",
        "blue" => "B",
        "orange" => "O",
        _ => return None,
    };
    Some((table.into(), c.population.clone(), cells.into(), c.feature.to_uppercase(), reduction_display(&c.reduction)))
}

/// A reduction's name as the paper's tables print it: N/A, PCA, UMAP, PHATE, AE.
pub fn reduction_display(reduction: &str) -> String {
    match reduction {
        "none" => "N/A".to_string(),
        "autoencoder" => "AE".to_string(),
        other => other.to_uppercase(),
    }
}

/// Gathers every score row into one table, with the paper's accuracy, precision, recall and F1
/// beside ours where the paper reports that combination; with SVM rows, one strict and one
/// lenient accuracy column per C (`svm_strict_c0.5`, …) and the paper's (lenient) value beside.
pub fn results(scores: &[&Path], svms: &[&Path], params: &ResultsParams) -> Result<RecordBatch, StageError> {
    let scope_of = |c: &Combination| -> Result<&PaperScope, StageError> {
        params
            .scopes
            .iter()
            .find(|s| s.group == c.group)
            .ok_or_else(|| StageError::Unsatisfiable { stage: "results", message: format!("no paper scope for the group {:?}", c.group) })
    };
    // A group with no simulation in the paper's setting (three types, another ratio) gets no
    // paper value; a part of the paper's sweep gets the whole sweep's, and `paper_scope` says so.
    let paper_key = |c: &Combination| if scope_of(c).is_ok_and(|s| s.points > 0) { paper_key(c) } else { None };
    let paper = Table::parse_csv(Path::new("paper_tables_clustering.csv"), PAPER_TABLES.as_bytes())?;
    let key = |t: &Table, r: usize| -> Result<(String, String, String, String, String), StageError> {
        Ok((
            t.string_column("table")?[r].clone(),
            t.string_column("population")?[r].clone(),
            t.string_column("cell_types")?[r].clone(),
            t.string_column("feature")?[r].clone(),
            t.string_column("reduction")?[r].clone(),
        ))
    };
    let mut paper_rows = BTreeMap::new();
    for r in 0..paper.num_rows() {
        paper_rows.insert(key(&paper, r)?, r);
    }
    let tables: Vec<Table> = scores.iter().map(|p| Table::read(p)).collect::<Result<_, _>>()?;
    let batches: Vec<RecordBatch> = tables.iter().map(|t| t.batch.clone()).collect();
    let Some(first) = batches.first() else {
        return Err(StageError::Unsatisfiable { stage: "results", message: "no score to gather".into() });
    };
    let ours = arrow_select::concat::concat_batches(&first.schema(), &batches)?;
    let ours = Table { path: "scores".into(), batch: ours, metadata: Default::default() };
    let combinations = Combination::read_all(&ours)?;
    let mut fields: Vec<Field> = ours.batch.schema().fields().iter().map(|f| f.as_ref().clone()).collect();
    let mut columns = ours.batch.columns().to_vec();
    let scopes: Vec<String> = combinations.iter().map(|c| scope_of(c).map(PaperScope::describe)).collect::<Result<_, _>>()?;
    fields.push(Field::new("paper_scope", DataType::Utf8, false));
    columns.push(Arc::new(StringArray::from(scopes)));
    for name in ["accuracy", "precision", "recall", "f1"] {
        let values = paper.f64_column(name)?;
        let beside: Vec<Option<f64>> = combinations.iter().map(|c| paper_key(c).and_then(|k| paper_rows.get(&k)).map(|&r| values[r])).collect();
        fields.push(Field::new(format!("paper_{name}"), DataType::Float64, true));
        columns.push(Arc::new(Float64Array::from(beside)));
    }
    if !svms.is_empty() {
        let paper_svm = Table::parse_csv(Path::new("paper_tables_svm.csv"), PAPER_SVM_TABLES.as_bytes())?;
        let mut paper_svm_rows = BTreeMap::new();
        for r in 0..paper_svm.num_rows() {
            paper_svm_rows.insert(key(&paper_svm, r)?, r);
        }
        // (combination, C) → (strict, lenient), both `None` where the SVM was not applicable
        let mut by_combination: BTreeMap<(Combination, String), (Option<f64>, Option<f64>)> = BTreeMap::new();
        let mut not_applicable: BTreeMap<Combination, String> = BTreeMap::new();
        let mut penalties: Vec<String> = Vec::new();
        for path in svms {
            let t = Table::read(path)?;
            let (c, strict, lenient) = (t.f64_column("c")?, t.nullable_f64_column("strict_accuracy")?, t.nullable_f64_column("lenient_accuracy")?);
            let reasons = t.nullable_string_column("not_applicable")?;
            for (r, combination) in Combination::read_all(&t)?.into_iter().enumerate() {
                let penalty = format!("{:?}", c[r]);
                if !penalties.contains(&penalty) {
                    penalties.push(penalty.clone());
                }
                if let Some(reason) = &reasons[r] {
                    not_applicable.insert(combination.clone(), reason.clone());
                }
                by_combination.insert((combination, penalty), (strict[r], lenient[r]));
            }
        }
        fields.push(Field::new("svm_not_applicable", DataType::Utf8, true));
        columns.push(Arc::new(StringArray::from(combinations.iter().map(|c| not_applicable.get(c).cloned()).collect::<Vec<_>>())));
        for penalty in &penalties {
            let lookup = |c: &Combination| by_combination.get(&(c.clone(), penalty.clone())).copied();
            fields.push(Field::new(format!("svm_strict_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(combinations.iter().map(|c| lookup(c).and_then(|v| v.0)).collect::<Vec<_>>())));
            fields.push(Field::new(format!("svm_lenient_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(combinations.iter().map(|c| lookup(c).and_then(|v| v.1)).collect::<Vec<_>>())));
            let paper_column = format!("acc_C{penalty}");
            let paper_values = if paper_svm.has_column(&paper_column) { Some(paper_svm.f64_column(&paper_column)?) } else { None };
            let beside: Vec<Option<f64>> = combinations
                .iter()
                .map(|c| {
                    let mut k = paper_key(c)?;
                    k.0 = if c.population == "constant" { "S7".into() } else { "S8".into() };
                    paper_values.as_ref().zip(paper_svm_rows.get(&k)).map(|(v, &r)| v[r])
                })
                .collect();
            fields.push(Field::new(format!("paper_svm_c{penalty}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(beside)));
        }
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?)
}

/// What the paper's numbers beside ours are (its `tables`, shown `placed`: "in brackets") and
/// how far they compare, from the rows' `paper_scope`: a part of the paper's sweep is not scored
/// like for like with its whole.
pub fn paper_beside(results: &Table, tables: &str, placed: &str) -> Result<String, StageError> {
    let scopes = results.string_column("paper_scope")?;
    let groups = results.nullable_string_column("group")?;
    let mut parts: Vec<String> = Vec::new();
    for (scope, group) in scopes.iter().zip(&groups) {
        let part = match group {
            Some(group) => format!("{group}: {scope}"),
            None => scope.clone(),
        };
        if !parts.contains(&part) {
            parts.push(part);
        }
    }
    let any_paper_value = results.nullable_f64_column("paper_accuracy")?.iter().any(Option::is_some);
    Ok(if scopes.iter().all(|s| s == WHOLE_SWEEP) {
        format!("{placed} the paper's value for the same combination ({tables})")
    } else if !any_paper_value {
        format!("no paper value: its {tables} score its whole two-type sweep, and these rows are {}", parts.join("; "))
    } else {
        format!("{placed} the paper's value over its whole sweep ({tables}), not like for like: these rows are {}", parts.join("; "))
    })
}

/// The sentence above the results table: what was clustered, where Ward was cut, what was
/// scored, against which ground truth; and how that differs from the paper's protocol.
fn protocol_sentence(results: &Table) -> Result<String, StageError> {
    let on = results.string_column("cluster_on")?;
    let (k, n_sims, n_scored, n_phases) =
        (results.u64_column("k")?, results.u64_column("n_sims")?, results.u64_column("n_scored")?, results.u64_column("n_phases")?);
    let mut protocols: Vec<String> = (0..results.num_rows())
        .map(|r| {
            let clustered = if on[r] == "all" { format!("all {} simulations", n_sims[r]) } else { format!("the {} labelled simulations", n_sims[r]) };
            format!(
                "Ward on {clustered} (`analysis.cluster_on: {}`), cut at k = {} ({} phases among the labelled), scored on the {} labelled",
                on[r], k[r], n_phases[r], n_scored[r]
            )
        })
        .collect();
    protocols.sort();
    protocols.dedup();
    // The paper's sweeps and their numbers of phases (Methods L131, L170; Tables S1–S6).
    let mut papers: Vec<&str> = results
        .string_column("population")?
        .iter()
        .map(|population| match population.as_str() {
            "proliferating" => "Ward on all 648 proliferating simulations, every one hand-labelled, cut at its 10 phases",
            _ => "Ward on all 1,536 simulations, every one hand-labelled, cut at its 12 phases",
        })
        .collect();
    papers.sort();
    papers.dedup();
    Ok(format!("**Protocol:** {}. The paper's (brackets): {}; its cluster-to-phase matching is not stated.\n", protocols.join("; "), papers.join("; ")))
}

/// One-to-one / many-to-one accuracy per J_BO slice of every both-types image combination (the
/// paper's best family), from the score rows' breakdowns.
fn slice_table(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, breakdowns) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("breakdown")?);
    let groups = results.nullable_string_column("group")?;
    let mut rows = Vec::new();
    let mut slices: Vec<String> = Vec::new();
    for r in 0..results.num_rows() {
        if family[r] != "images" || cells[r] != "both" {
            continue;
        }
        let breakdown: Breakdown = serde_json::from_str(&breakdowns[r])
            .map_err(|e| StageError::Input { path: results.path.clone(), message: format!("breakdown of row {r}: {e}") })?;
        for slice in &breakdown.slices {
            if !slices.contains(&slice.j_bo) {
                slices.push(slice.j_bo.clone());
            }
        }
        let label = match &groups[r] {
            Some(group) => format!("{group}: {}", feature[r]),
            None => feature[r].clone(),
        };
        rows.push((label, reduction[r].clone(), breakdown));
    }
    if rows.is_empty() || slices.len() < 2 {
        return Ok(String::new());
    }
    slices.sort();
    rows.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
    let mut out = String::from("\nPer J_BO slice, images of both types: one-to-one / many-to-one accuracy of the slice's labelled simulations (scored n).\n\n");
    out.push_str(&format!(
        "| feature | reduction | {} |\n|---|---|{}\n",
        slices.iter().map(|s| format!("J_BO = {s}")).collect::<Vec<_>>().join(" | "),
        "---|".repeat(slices.len())
    ));
    for (feature, reduction, breakdown) in &rows {
        let cells: Vec<String> = slices
            .iter()
            .map(|s| match breakdown.slices.iter().find(|x| &x.j_bo == s) {
                Some(x) => format!("{:.2} / {:.2} ({})", x.accuracy, x.accuracy_many_to_one, x.n_scored),
                None => "–".into(),
            })
            .collect();
        out.push_str(&format!("| {feature} | {reduction} | {} |\n", cells.join(" | ")));
    }
    Ok(out)
}

/// Where the paper's headline row (images of both types, H0+H1, no reduction) loses accuracy:
/// per phase, its one-to-one recall and the clusters its simulations went to; per cluster, the
/// phases and unlabelled simulations it holds.
fn phase_table(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (family, cells, feature, reduction, breakdowns) = (get("family")?, get("cell_types")?, get("feature")?, get("reduction")?, get("breakdown")?);
    let Some(row) = (0..results.num_rows()).find(|&r| family[r] == "images" && cells[r] == "both" && feature[r] == "h0+h1" && reduction[r] == "none") else {
        return Ok(String::new());
    };
    // A grouped analysis has one headline row per group; the table shows the first group's.
    let group = match &results.nullable_string_column("group")?[row] {
        Some(group) => format!(", group {group}"),
        None => String::new(),
    };
    let breakdown: Breakdown = serde_json::from_str(&breakdowns[row])
        .map_err(|e| StageError::Input { path: results.path.clone(), message: format!("breakdown of row {row}: {e}") })?;
    if breakdown.phases.is_empty() {
        return Ok(String::new());
    }
    let name_of = |cluster: u32| -> String {
        match breakdown.clusters.iter().find(|c| c.cluster == cluster).and_then(|c| c.matched.clone()) {
            Some(phase) => format!("c{cluster}→{phase}"),
            None => format!("c{cluster}→unmatched"),
        }
    };
    let mut out = format!(
        "\nThe headline row (images, both types, H0+H1, no reduction{group}) per phase: scored simulations, one-to-one recall, and the clusters they went to (cN→phase: the phase the matching gave cluster N).\n\n| phase | n | recall | clusters |\n|---|---:|---:|---|\n",
    );
    for p in &breakdown.phases {
        let spread: Vec<String> = p.clusters.iter().map(|(c, n)| format!("{} {n}", name_of(*c))).collect();
        out.push_str(&format!("| {} | {} | {:.2} | {} |\n", p.phase, p.n, p.recall, spread.join(", ")));
    }
    out.push_str("\n| cluster | matched | majority | labelled simulations by phase | unlabelled |\n|---|---|---|---|---:|\n");
    for c in &breakdown.clusters {
        let held: Vec<String> = c.phases.iter().map(|(p, n)| format!("{p} {n}")).collect();
        out.push_str(&format!(
            "| c{} | {} | {} | {} | {} |\n",
            c.cluster,
            c.matched.as_deref().unwrap_or("–"),
            c.majority.as_deref().unwrap_or("–"),
            held.join(", "),
            c.unlabelled
        ));
    }
    Ok(out)
}

/// The text cells that name a row of a Markdown results table, in its column order (sorting
/// by it orders the table).
type RowKey = (String, String, String, String, String);

/// The groups of a grouped analysis's rows (`analysis.group_by`), in order of first
/// appearance, which is sweep order; empty for an ungrouped one.
pub fn group_order(results: &Table) -> Result<Vec<String>, StageError> {
    let mut order: Vec<String> = Vec::new();
    for group in results.nullable_string_column("group")?.into_iter().flatten() {
        if !order.contains(&group) {
            order.push(group);
        }
    }
    Ok(order)
}

/// A score to two decimals; "–" where there is none (a group without a labelled simulation
/// scores null, or a table cell has no row).
fn two_decimals(value: Option<f64>) -> String {
    value.map_or_else(|| "–".into(), |v| format!("{v:.2}"))
}

/// One-to-one accuracy of every combination per group of a grouped analysis
/// (`analysis.group_by`): rows the combinations, columns the groups in sweep order.
fn group_table(results: &Table) -> Result<String, StageError> {
    let combinations = Combination::read_all(results)?;
    let accuracy = results.nullable_f64_column("accuracy")?;
    let groups = group_order(results)?;
    let mut rows: BTreeMap<RowKey, BTreeMap<String, Option<f64>>> = BTreeMap::new();
    for (c, value) in combinations.into_iter().zip(accuracy) {
        let group = c.group.unwrap_or_default();
        rows.entry((c.population, c.family, c.cell_types, c.feature, reduction_display(&c.reduction))).or_default().insert(group, value);
    }
    let mut out = format!(
        "\nOne-to-one accuracy per group (each group embedded, clustered and scored on its own).\n\n| population | family | cell types | feature | reduction | {} |\n|---|---|---|---|---|{}\n",
        groups.join(" | "),
        "---|".repeat(groups.len())
    );
    for ((p, f, c, x, r), values) in &rows {
        let cells: Vec<String> = groups.iter().map(|g| two_decimals(values.get(g).copied().flatten())).collect();
        out.push_str(&format!("| {p} | {f} | {c} | {x} | {r} | {} |\n", cells.join(" | ")));
    }
    Ok(out)
}

/// The results as a Markdown table in the paper's layout (rows: cell types × feature, one
/// accuracy column per reduction, the paper's value in brackets).
pub fn format_results(results: &Table) -> Result<String, StageError> {
    let get = |name: &str| results.string_column(name);
    let (population, family, cells, feature, reduction) = (get("population")?, get("family")?, get("cell_types")?, get("feature")?, get("reduction")?);
    let groups = results.nullable_string_column("group")?;
    let grouped = groups.iter().any(Option::is_some);
    let group_of = |r: usize| groups[r].clone().unwrap_or_default();
    let paper = results.column("paper_accuracy")?.as_any().downcast_ref::<Float64Array>().map(|a| a.iter().collect::<Vec<_>>()).unwrap_or_default();
    let mut reductions: Vec<String> = reduction.clone();
    reductions.sort();
    reductions.dedup();
    let mut out = protocol_sentence(results)?;
    for (column, title) in [
        ("accuracy", "One-to-one accuracy (clusters matched to phases by the Hungarian algorithm; a phase split over two clusters loses one of them)"),
        ("accuracy_many_to_one", "Many-to-one accuracy (each cluster stands for its majority phase: the clustering's purity; splits cost nothing, merges do)"),
    ] {
        let accuracy = results.nullable_f64_column(column)?;
        let mut grid: BTreeMap<RowKey, BTreeMap<String, String>> = BTreeMap::new();
        for r in 0..results.num_rows() {
            let ours = two_decimals(accuracy[r]);
            let cell = match paper.get(r).copied().flatten() {
                Some(p) => format!("{ours} ({p:.2})"),
                None => ours,
            };
            let key = (population[r].clone(), group_of(r), family[r].clone(), cells[r].clone(), feature[r].clone());
            grid.entry(key).or_default().insert(reduction[r].clone(), cell);
        }
        out.push_str(&format!("\n{title}; {}.\n\n", paper_beside(results, "Tables S1–S6", "in brackets")?));
        let group_header = if grouped { ("group | ", "---|") } else { ("", "") };
        out.push_str(&format!(
            "| population | {}family | cell types | feature | {} |\n|---|{}---|---|---|{}\n",
            group_header.0,
            reductions.join(" | "),
            group_header.1,
            "---|".repeat(reductions.len())
        ));
        for ((p, g, f, c, x), row) in &grid {
            let cells: Vec<String> = reductions.iter().map(|r| row.get(r).cloned().unwrap_or_else(|| "–".into())).collect();
            let group = if grouped { format!("{g} | ") } else { String::new() };
            out.push_str(&format!("| {p} | {group}{f} | {c} | {x} | {} |\n", cells.join(" | ")));
        }
    }
    if grouped {
        out.push_str(&group_table(results)?);
    }
    out.push_str(&slice_table(results)?);
    out.push_str(&phase_table(results)?);
    let svm_columns: Vec<String> = results.batch.schema().fields().iter().map(|f| f.name().clone()).filter(|n| n.starts_with("svm_lenient_c")).collect();
    if !svm_columns.is_empty() {
        let penalties: Vec<String> = svm_columns.iter().map(|n| n.trim_start_matches("svm_lenient_c").to_string()).collect();
        out.push_str(&format!(
            "\n| population | family | cell types | feature | reduction | {} |\n|---|---|---|---|---|{}\n",
            penalties.iter().map(|p| format!("SVM C={p}")).collect::<Vec<_>>().join(" | "),
            "---|".repeat(penalties.len())
        ));
        let column = |name: &str| -> Vec<Option<f64>> {
            results.column(name).ok().and_then(|c| c.as_any().downcast_ref::<Float64Array>().map(|a| a.iter().collect())).unwrap_or_default()
        };
        let lenient: Vec<Vec<Option<f64>>> = penalties.iter().map(|p| column(&format!("svm_lenient_c{p}"))).collect();
        let paper: Vec<Vec<Option<f64>>> = penalties.iter().map(|p| column(&format!("paper_svm_c{p}"))).collect();
        let not_applicable = results.nullable_string_column("svm_not_applicable")?;
        // Grouped rows name their group before the population ("half_width=10: constant").
        let group_prefix = |r: usize| groups[r].as_ref().map(|g| format!("{g}: ")).unwrap_or_default();
        let mut reasons: Vec<String> = Vec::new();
        for r in 0..results.num_rows() {
            let accuracies: Vec<String> = match &not_applicable[r] {
                Some(reason) => {
                    reasons.push(format!(
                        "- {}{} / {} / {} / {} / {}: {reason}",
                        group_prefix(r),
                        population[r],
                        family[r],
                        cells[r],
                        feature[r],
                        reduction[r]
                    ));
                    vec!["n/a".into(); penalties.len()]
                }
                None if lenient.iter().all(|l| l.get(r).copied().flatten().is_none()) => continue,
                None => (0..penalties.len())
                    .map(|k| match (lenient[k].get(r).copied().flatten(), paper[k].get(r).copied().flatten()) {
                        (Some(v), Some(p)) => format!("{v:.2} ({p:.2})"),
                        (Some(v), None) => format!("{v:.2}"),
                        _ => "–".into(),
                    })
                    .collect(),
            };
            out.push_str(&format!(
                "| {}{} | {} | {} | {} | {} | {} |\n",
                group_prefix(r),
                population[r],
                family[r],
                cells[r],
                feature[r],
                reduction[r],
                accuracies.join(" | ")
            ));
        }
        out.push_str(&format!(
            "\nSVM: stratified k-fold cross-validated accuracy on the labelled simulations, lenient scoring (confusions between `labels.adjacent` phases forgiven; none listed = strict); {}.\n",
            paper_beside(results, "Tables S7–S8", "in brackets")?
        ));
        if !reasons.is_empty() {
            out.push_str(&format!("\nSVM not applicable (n/a):\n{}\n", reasons.join("\n")));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{ArrayRef, UInt64Array};

    #[test]
    fn the_protocol_names_the_papers_sweep_of_each_population() {
        // One score row per population: the paper clustered 1,536 constant runs at 12 phases
        // and 648 proliferating ones at 10 (Methods L131; Tables S1–S6).
        let strings = |v: &[&str]| -> ArrayRef { Arc::new(StringArray::from(v.to_vec())) };
        let counts = |v: &[u64]| -> ArrayRef { Arc::new(UInt64Array::from(v.to_vec())) };
        let rows = crate::table::test_table(vec![
            ("population", strings(&["constant", "proliferating"])),
            ("cluster_on", strings(&["scored", "scored"])),
            ("k", counts(&[9, 7])),
            ("n_sims", counts(&[187, 61])),
            ("n_scored", counts(&[187, 61])),
            ("n_phases", counts(&[9, 7])),
        ]);
        let sentence = protocol_sentence(&rows).unwrap();
        assert!(sentence.contains("cut at k = 7 (7 phases among the labelled), scored on the 61 labelled"), "{sentence}");
        let papers = "The paper's (brackets): Ward on all 1,536 simulations, every one hand-labelled, cut at its 12 phases; Ward on all 648 proliferating simulations, every one hand-labelled, cut at its 10 phases;";
        assert!(sentence.contains(papers), "{sentence}");
    }

    /// Two-type models at 60:40, N = 200, at every (J_BB, J_OO, J_BO) of `values`.
    fn grid(values: &[f64]) -> Vec<ModelParams> {
        let mut models = Vec::new();
        for &bb in values {
            for &oo in values {
                for &bo in values {
                    models.push(ModelParams { adhesion: vec![vec![bb, bo], vec![bo, oo]], ..ModelParams::default() });
                }
            }
        }
        models
    }

    #[test]
    fn a_paper_scope_counts_the_papers_grid_points_and_the_simulations_off_its_sweep() {
        // Methods L131: 8 values per axis at constant population (8³ = 512 points), the 6 upper
        // ones with proliferation (216). Replicates repeat a point and count once.
        let constant = [0.0, 0.01, 0.05, 0.09, 0.13, 0.17, 0.21, 0.25];
        let whole = grid(&constant);
        let twice: Vec<ModelParams> = whole.iter().chain(&whole).cloned().collect();
        assert_eq!(PaperScope::of_models(None, &twice, Population::Constant), PaperScope { group: None, points: 512, of: 512, others: 0 });
        assert!(PaperScope::of_models(None, &twice, Population::Constant).is_whole());
        // With proliferation the constant grid's points with 0 or 0.01 on some axis are off
        // the grid: 512 − 6³ = 296 simulations.
        let proliferating = PaperScope::of_models(None, &whole, Population::Proliferating);
        assert_eq!((proliferating.points, proliferating.of, proliferating.others), (216, 216, 296));
        assert_eq!(proliferating.describe(), "216 of the 216 points of the paper's grid, and 296 simulations outside its sweep");
        // One J_BO slice of 8 × 8 points.
        let slice: Vec<ModelParams> = whole.iter().filter(|m| m.adhesion[0][1] == 0.0).cloned().collect();
        let scope = PaperScope::of_models(Some("half_width=10".into()), &slice, Population::Constant);
        assert_eq!(scope.describe(), "64 of the 512 points of the paper's grid");
        assert_eq!(scope.group.as_deref(), Some("half_width=10"));
        // Another ratio, another population, a third type, adhesion off the grid: none of the
        // paper's sweep.
        let point = &whole[0];
        let others = [
            ModelParams { fractions: vec![0.5, 0.5], ..point.clone() },
            ModelParams { n_cells: 100, ..point.clone() },
            ModelParams { fractions: vec![0.5, 0.3, 0.2], adhesion: vec![vec![0.0; 3]; 3], ..point.clone() },
            ModelParams { adhesion: vec![vec![0.03, 0.0], vec![0.0, 0.0]], ..point.clone() },
        ];
        assert_eq!(PaperScope::of_models(None, &others, Population::Constant), PaperScope { group: None, points: 0, of: 512, others: 4 });
        assert_eq!(PaperScope::of_models(None, &whole, Population::Constant).describe(), "the paper's whole sweep");
    }
}
