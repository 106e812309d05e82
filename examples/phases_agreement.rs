//! Classifies the final frames extracted by `benches/peers/phases_agreement.py` and scores the labels
//! against the paper's non-conflicting constant-population claims (paper_phase_claims.csv).
//!
//! Usage: cargo run --release --example phases_agreement -- DATA_DIR [CLAIMS_CSV] [--csv OUT] [--params JSON] [--pipeline YAML]...
//!   DATA_DIR        has index.csv and frames/ (from benches/peers/phases_agreement.py)
//!   CLAIMS_CSV      default reference/paper_phase_claims.csv of this crate, else /work/main/reference/
//!   --csv OUT       also writes one row per simulation (labels, reason and all measures)
//!   --params JSON   annotator thresholds that differ from the defaults, e.g. '{"domain_shell": 0}'
//!   --pipeline YAML a pipeline whose simulations are in DATA_DIR (repeatable): its seeds tell
//!                   which replicate each simulation is, and the tables are split by replicate
//!
//! Prints, per J_BO slice (and replicate, when known), n / agreed / fraction, separately for the
//! calibration slices (J_BO ∈ {0.00, 0.05, 0.13}: the only ones any threshold may have been
//! revisited on) and the held-out ones, a confusion table per group, and for the slices without
//! Results claims the share of labels that the SI caption lists for that slice. With replicates,
//! also how often two replicates of one grid point get the same name (`s`), and `√s`: no fixed
//! labelling of the grid (the paper's claims included) can be expected to agree with the
//! annotator on a fresh replicate more often than that (a point named c with probability p_c
//! agrees with a fixed claim at most max p_c ≤ √(Σ p_c²), and Σ p_c² is the chance that two
//! replicates agree; the mean of √s_i is at most √ of the mean).

use std::collections::{BTreeMap, BTreeSet};
use std::error::Error;
use std::path::{Path, PathBuf};

use celltopo::config::Pipeline;
use celltopo::phases::{Phase, PhaseParams, classify, measure, replicate_consistency};
use celltopo::stage::simulate::derive_seed;

const CALIBRATION_SLICES: [&str; 3] = ["0.00", "0.05", "0.13"];

/// Labels that the SI figure captions list per constant-population J_BO slice (L723–L772).
fn caption_labels(j_bo: &str) -> &'static [&'static str] {
    match j_bo {
        "0.00" => &["i", "ii", "iii", "iv"],
        "0.01" => &["i", "ii", "iii", "iv", "v"],
        "0.05" | "0.09" => &["iv", "v", "vi", "vii", "viii", "ix"],
        "0.13" | "0.17" | "0.21" => &["v", "vi", "vii", "viii", "ix", "x", "xi", "xii"],
        "0.25" => &["v", "vi", "viii", "x", "xi", "xii"],
        _ => &[],
    }
}

/// Splits one CSV line, honouring double quotes (the claims file quotes the paper's text).
fn split_csv(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                if let Some(f) = fields.last_mut() {
                    f.push('"');
                }
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => {
                if let Some(f) = fields.last_mut() {
                    f.push(c)
                }
            }
        }
    }
    fields
}

fn read_table(path: &Path) -> Result<Vec<BTreeMap<String, String>>, Box<dyn Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = split_csv(lines.next().ok_or_else(|| format!("{}: empty", path.display()))?);
    Ok(lines.filter(|l| !l.is_empty()).map(|l| header.iter().cloned().zip(split_csv(l)).collect()).collect())
}

fn field<'a>(row: &'a BTreeMap<String, String>, name: &str) -> Result<&'a str, Box<dyn Error>> {
    Ok(row.get(name).ok_or_else(|| format!("missing column {name}"))?.as_str())
}

/// Normalises a J value to two decimals so "0.0" and "0.00" meet.
fn grid_key(value: &str) -> Result<String, Box<dyn Error>> {
    Ok(format!("{:.2}", value.parse::<f64>()?))
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut csv_out: Option<PathBuf> = None;
    let mut params = PhaseParams::default();
    // A simulation's seed -> its replicate index, from the pipelines named by --pipeline.
    let mut replicate_of_seed: BTreeMap<u64, u32> = BTreeMap::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--csv" {
            csv_out = Some(PathBuf::from(it.next().ok_or("--csv needs a path")?));
        } else if a == "--params" {
            params = serde_json::from_str(it.next().ok_or("--params needs a JSON object")?)?;
        } else if a == "--pipeline" {
            let pipeline = Pipeline::load(Path::new(it.next().ok_or("--pipeline needs a file")?))?;
            for point in &pipeline.points {
                replicate_of_seed.insert(derive_seed(pipeline.seed, &point.model, point.replicate), point.replicate);
            }
        } else {
            positional.push(a.clone());
        }
    }
    let data = PathBuf::from(positional.first().ok_or("usage: phases_agreement DATA_DIR [CLAIMS_CSV] [--csv OUT] [--params JSON] [--pipeline YAML]...")?);
    let claims_path = positional.get(1).map(PathBuf::from).unwrap_or_else(|| {
        let local = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/paper_phase_claims.csv");
        if local.exists() { local } else { PathBuf::from("/work/main/reference/paper_phase_claims.csv") }
    });

    // (j_bb, j_oo, j_bo) -> paper label, constant population, non-conflicting claims only.
    let mut claims = BTreeMap::new();
    for row in read_table(&claims_path)? {
        if field(&row, "population")? == "constant" && field(&row, "note")? != "conflict" {
            let key = (grid_key(field(&row, "j_bb")?)?, grid_key(field(&row, "j_oo")?)?, grid_key(field(&row, "j_bo")?)?);
            claims.insert(key, field(&row, "phase")?.to_string());
        }
    }

    let mut results = Vec::new();
    for row in read_table(&data.join("index.csv"))? {
        let frame = read_table(&data.join(field(&row, "file")?))?;
        let mut points = Vec::with_capacity(frame.len());
        let mut types = Vec::with_capacity(frame.len());
        for cell in &frame {
            points.push([field(cell, "x")?.parse::<f64>()?, field(cell, "y")?.parse::<f64>()?]);
            types.push(field(cell, "cell_type")?.parse::<u8>()?);
        }
        let half_width: f64 = field(&row, "half_width")?.parse()?;
        let measures = measure(&points, &types, half_width, &params)?;
        // Constant-population frames: their composition cannot move, so no starting share.
        let label = classify(&measures, &params, None);
        let key = (grid_key(field(&row, "j_bb")?)?, grid_key(field(&row, "j_oo")?)?, grid_key(field(&row, "j_bo")?)?);
        // The replicate, when a --pipeline names this simulation's seed ("-" otherwise: an index
        // written before the seed column, or a simulation of no pipeline given).
        let seed = row.get("seed").and_then(|s| s.parse::<u64>().ok());
        let replicate = seed.and_then(|s| replicate_of_seed.get(&s)).map_or("-".to_string(), u32::to_string);
        let point = (key.0.clone(), key.1.clone(), key.2.clone(), format!("{half_width}, N = {}", field(&row, "n_cells")?));
        results.push((key, label, measures, replicate, point));
    }
    results.sort_by(|a, b| (&a.0.2, &a.3, &a.0.0, &a.0.1).cmp(&(&b.0.2, &b.3, &b.0.0, &b.0.1)));

    if let Some(out) = &csv_out {
        let mut text = String::new();
        let header_measures = serde_json::to_value(&results.first().ok_or("no simulations")?.2)?;
        let names: Vec<String> = header_measures.as_object().ok_or("measures")?.keys().cloned().collect();
        text.push_str("j_bb,j_oo,j_bo,paper,ours,");
        text.push_str(&names.join(","));
        text.push_str(",reason\n");
        for (key, label, measures, _, _) in &results {
            let values = serde_json::to_value(measures)?;
            let paper = claims.get(key).map(String::as_str).unwrap_or("");
            let cols: Vec<String> = names.iter().map(|n| values[n].to_string()).collect();
            text.push_str(&format!("{},{},{},{},{},{},\"{}\"\n", key.0, key.1, key.2, paper, label.phase, cols.join(","), label.reason));
        }
        std::fs::write(out, text)?;
    }

    println!("{} simulations classified; claims from {}", results.len(), claims_path.display());
    for (group, calibration) in [("calibration slices (J_BO in {0.00, 0.05, 0.13})", true), ("held-out slices", false)] {
        println!("\n## {group}\n");
        println!("| J_BO | replicate | sims | n (with claim) | agreed | fraction |");
        println!("|---|---|---|---|---|---|");
        let mut per_slice: BTreeMap<(&str, &str), (usize, usize, usize)> = BTreeMap::new();
        let mut confusion: BTreeMap<(Phase, Phase), usize> = BTreeMap::new();
        for (key, label, _, replicate, _) in &results {
            if CALIBRATION_SLICES.contains(&key.2.as_str()) != calibration {
                continue;
            }
            let entry = per_slice.entry((key.2.as_str(), replicate.as_str())).or_default();
            entry.0 += 1;
            if let Some(paper) = claims.get(key) {
                entry.1 += 1;
                entry.2 += (paper == label.phase.as_str()) as usize;
                let paper = Phase::parse(paper).ok_or_else(|| format!("unknown label {paper}"))?;
                *confusion.entry((paper, label.phase)).or_default() += 1;
            }
        }
        let (mut n, mut agreed) = (0, 0);
        for ((slice, replicate), (sims, with_claim, ok)) in &per_slice {
            let fraction = if *with_claim == 0 { "-".to_string() } else { format!("{:.2}", *ok as f64 / *with_claim as f64) };
            println!("| {slice} | {replicate} | {sims} | {with_claim} | {ok} | {fraction} |");
            n += with_claim;
            agreed += ok;
        }
        if n > 0 {
            println!("| all | | | {n} | {agreed} | {:.2} |", agreed as f64 / n as f64);
        }
        let paper_labels: BTreeSet<Phase> = confusion.keys().map(|k| k.0).collect();
        let our_labels: BTreeSet<Phase> = confusion.keys().map(|k| k.1).collect();
        if !paper_labels.is_empty() {
            println!("\nconfusion (rows: paper, columns: ours)\n");
            let header: Vec<&str> = our_labels.iter().map(|p| p.as_str()).collect();
            println!("| paper \\ ours | {} |", header.join(" | "));
            println!("|---|{}", "---|".repeat(header.len()));
            for paper in &paper_labels {
                let cells: Vec<String> = our_labels.iter().map(|ours| confusion.get(&(*paper, *ours)).copied().unwrap_or(0).to_string()).collect();
                println!("| {paper} | {} |", cells.join(" | "));
            }
        }
    }

    println!("\n## SI-caption consistency (share of our labels that the slice's SI caption lists)\n");
    println!("| J_BO | sims | in caption list | fraction | our labels |");
    println!("|---|---|---|---|---|");
    let mut slices: BTreeMap<&str, Vec<Phase>> = BTreeMap::new();
    for (key, label, _, _, _) in &results {
        slices.entry(key.2.as_str()).or_default().push(label.phase);
    }
    for (slice, labels) in &slices {
        let allowed = caption_labels(slice);
        let inside = labels.iter().filter(|p| allowed.contains(&p.as_str())).count();
        let mut counts: BTreeMap<Phase, usize> = BTreeMap::new();
        for p in labels {
            *counts.entry(*p).or_default() += 1;
        }
        let summary: Vec<String> = counts.iter().map(|(p, c)| format!("{p}:{c}")).collect();
        println!("| {slice} | {} | {inside} | {:.2} | {} |", labels.len(), inside as f64 / labels.len() as f64, summary.join(" "));
    }

    // Two replicates of one grid point (same J's and box, different seeds) named alike, per
    // (J_BO, box) "slice"; a point is (J_BB, J_OO, J_BO, "half-width, N = cells").
    let named = |claimed_only: bool| {
        replicate_consistency(
            results
                .iter()
                .filter(|(key, ..)| !claimed_only || claims.contains_key(key))
                .map(|(_, label, _, _, point)| (format!("{} | {}", point.2, point.3), point, label.phase)),
        )
    };
    let (all, claimed) = (named(false), named(true));
    if !all.is_empty() {
        println!("\n## Replicate consistency (pairs of replicates of one grid point named alike)\n");
        println!(
            "| J_BO | box half-width, cells | points with ≥ 2 replicates | pairs | alike (s) | claimed points' pairs | alike (s) | √s: the most a fresh replicate can agree with the claims |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for r in &all {
            let (pairs, alike, bound) = match claimed.iter().find(|c| c.slice == r.slice) {
                Some(c) => (c.pairs.to_string(), format!("{:.2}", c.alike_share()), format!("{:.2}", c.bound())),
                None => ("0".into(), "-".into(), "-".into()),
            };
            println!("| {} | {} | {} | {:.2} | {pairs} | {alike} | {bound} |", r.slice, r.points, r.pairs, r.alike_share());
        }
    }
    Ok(())
}
