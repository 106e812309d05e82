//! The phase names i–xv and the decision rules from [`Measures`] to a name.

use serde::{Deserialize, Serialize};

use super::measure::Measures;
use super::params::PhaseParams;

/// The paper's spatial phases, in its numbering (names in the paper's words; see
/// reference/paper_phase_regions.md). xiii–xv occur only with proliferation. [`classify`]
/// names xiv and xv ("partially sorted, more blue/orange") only when it is told the starting
/// composition, which one frame cannot give; it never names xiii ("mixed stripes and spots"),
/// which it cannot tell from vi and x, but xiii is listed so that the paper's claims parse.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Blue and orange individually dispersed.
    I,
    /// Blue clusters, orange individually dispersed.
    Ii,
    /// Blue individually dispersed, orange clusters.
    Iii,
    /// Separate (sorted) blue and orange clusters.
    Iv,
    /// Clusters of intermixed (or partially sorted) blue and orange cells.
    V,
    /// Clusters with alternating stripes, 1–2 cells thick.
    Vi,
    /// Hexagonal arrays of orange cells surrounded by blue cells.
    Vii,
    /// Hexagonal arrays of blue cells surrounded by orange cells.
    Viii,
    /// A core of orange cells, blue cells at the periphery.
    Ix,
    /// Tightly packed orange hexagonal arrays/spots surrounded by tightly packed blue cells.
    X,
    /// Orange hexagonal arrays (single cells) surrounded by tightly packed blue cells.
    Xi,
    /// Labyrinth / finger-like patterns.
    Xii,
    /// Mixed stripes and spots (proliferation only).
    Xiii,
    /// Partially sorted, more blue than orange (proliferation only).
    Xiv,
    /// Partially sorted, more orange than blue (proliferation only).
    Xv,
}

impl Phase {
    /// All phases in order.
    pub const ALL: [Phase; 15] = [
        Phase::I,
        Phase::Ii,
        Phase::Iii,
        Phase::Iv,
        Phase::V,
        Phase::Vi,
        Phase::Vii,
        Phase::Viii,
        Phase::Ix,
        Phase::X,
        Phase::Xi,
        Phase::Xii,
        Phase::Xiii,
        Phase::Xiv,
        Phase::Xv,
    ];

    /// The paper's roman numeral, "i" … "xv" (the vocabulary of paper_phase_claims.csv).
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::I => "i",
            Phase::Ii => "ii",
            Phase::Iii => "iii",
            Phase::Iv => "iv",
            Phase::V => "v",
            Phase::Vi => "vi",
            Phase::Vii => "vii",
            Phase::Viii => "viii",
            Phase::Ix => "ix",
            Phase::X => "x",
            Phase::Xi => "xi",
            Phase::Xii => "xii",
            Phase::Xiii => "xiii",
            Phase::Xiv => "xiv",
            Phase::Xv => "xv",
        }
    }

    /// Parses a roman numeral as written by [`Phase::as_str`]; `None` for anything else.
    pub fn parse(label: &str) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.as_str() == label)
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A phase with the measures that decided it, in words.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// The phase.
    pub phase: Phase,
    /// The decisive comparisons, e.g. "blue clustered 0.92 > 0.5; orange clustered 0.10 ≤ 0.5".
    pub reason: String,
}

/// Names the phase of a frame from its measures. The rules, in order (first match wins):
///
/// 1. Neither type has most of its cells in clusters → i; only blue → ii; only orange → iii.
/// 2. Both clustered, but mostly in single-type clusters, or the mixed clusters are separate
///    clusters lying on top of each other (interpenetrated) → iv (separate clusters).
/// 3. Mixed clusters with small domains (spots) of one type in a matrix of the other: orange
///    spots in blue → xi when each spot is a single site (one cell or a stack), else x when the
///    blue matrix is tightly packed and vii when not; blue spots in orange → viii. (Before the
///    core test: one orange spot in the middle of a small blue cluster is also "radially
///    segregated".)
/// 4. Mixed clusters with an extended orange core (radial segregation ≥ threshold) → ix.
/// 5. Both types in elongated domains: stripes 1–2 cells thick (almost every cell on an
///    interface) → vi; thicker fingers → xii.
/// 6. Otherwise (round domains): sorted (segregation index ≥ threshold) → iv, separate
///    clusters that touch; random or partially sorted mixing → v, or, where the population
///    grew from a known blue share (`starting_blue_share`, proliferating runs) and the blue
///    share of the frame has moved from it by `composition_min_shift` or more, → xiv (towards
///    blue: "more blue cells than orange cells") or xv (towards orange).
pub fn classify(measures: &Measures, params: &PhaseParams, starting_blue_share: Option<f64>) -> Classification {
    let m = measures;
    let p = params;
    let f = p.clustered_min_fraction;
    let blue_clustered = m.blue_clustered > f;
    let orange_clustered = m.orange_clustered > f;
    let clustering = format!(
        "blue clustered {:.2} {} {f}; orange clustered {:.2} {} {f}",
        m.blue_clustered,
        if blue_clustered { ">" } else { "<=" },
        m.orange_clustered,
        if orange_clustered { ">" } else { "<=" },
    );
    let done = |phase, detail: String| Classification { phase, reason: if detail.is_empty() { clustering.clone() } else { format!("{clustering}; {detail}") } };
    match (blue_clustered, orange_clustered) {
        (false, false) => return done(Phase::I, String::new()),
        (true, false) => return done(Phase::Ii, String::new()),
        (false, true) => return done(Phase::Iii, String::new()),
        (true, true) => {}
    }
    if m.mixed_fraction <= p.separate_max_mixed_fraction {
        return done(Phase::Iv, format!("in mixed clusters {:.2} <= {}", m.mixed_fraction, p.separate_max_mixed_fraction));
    }
    if m.interpenetration >= p.overlap_min_fraction {
        return done(
            Phase::Iv,
            format!(
                "in mixed clusters {:.2}, but interpenetrated {:.2} >= {} (separate clusters on top of each other)",
                m.mixed_fraction, m.interpenetration, p.overlap_min_fraction
            ),
        );
    }
    let mixed = format!("in mixed clusters {:.2}", m.mixed_fraction);
    let core_shell = m.radial_segregation >= p.core_shell_min_radial;
    let radial = format!("radial {:.2} {} {}", m.radial_segregation, if core_shell { ">=" } else { "<" }, p.core_shell_min_radial);
    // The segregation index decides only between iv and v (compact domains, below): a type with
    // J = 0 stacks its cells on one site, and a stack of k cells adds k(k − 1)/2 homotypic
    // contacts, so between the other patterns h/h₀ says more about overlap than about the
    // pattern (seen on the J_BO = 0.05 calibration slice); only its high end is unambiguous.
    let pattern = format!("{mixed}; {radial}; segregation {:.2}", m.mixed_segregation);
    let spots = |radius: f64, matrix: f64| radius <= p.spot_max_radius && matrix >= p.matrix_min_fraction;
    if spots(m.orange_domain_radius, m.blue_matrix) {
        let spots = format!(
            "orange domain radius {:.2} <= {}, blue matrix {:.2} >= {}",
            m.orange_domain_radius, p.spot_max_radius, m.blue_matrix, p.matrix_min_fraction
        );
        if m.orange_domain_radius <= p.single_spot_max_radius {
            return done(
                Phase::Xi,
                format!("{pattern}; {spots}; single-site spots: orange domain radius {:.2} <= {}", m.orange_domain_radius, p.single_spot_max_radius),
            );
        }
        let multi = format!("multi-cell spots: orange domain radius {:.2} > {}", m.orange_domain_radius, p.single_spot_max_radius);
        let (phase, relation) = if m.blue_coordination >= p.tight_min_coordination { (Phase::X, ">=") } else { (Phase::Vii, "<") };
        return done(phase, format!("{pattern}; {spots}; {multi}; blue coordination {:.2} {relation} {}", m.blue_coordination, p.tight_min_coordination));
    }
    if spots(m.blue_domain_radius, m.orange_matrix) {
        return done(
            Phase::Viii,
            format!(
                "{pattern}; blue domain radius {:.2} <= {}, orange matrix {:.2} >= {}",
                m.blue_domain_radius, p.spot_max_radius, m.orange_matrix, p.matrix_min_fraction
            ),
        );
    }
    if core_shell {
        return done(Phase::Ix, format!("{pattern}; no spots"));
    }
    let elongated = m.blue_elongation >= p.stripe_min_elongation && m.orange_elongation >= p.stripe_min_elongation;
    let shape = format!("no spots; elongation blue {:.2}, orange {:.2} vs {}", m.blue_elongation, m.orange_elongation, p.stripe_min_elongation);
    if !elongated {
        // Sorted, compact domains that touch are separate clusters (iv), not an intermixed
        // cluster (v). Only here: core/shell (ix), stripes (vi) and fingers (xii) are sorted
        // too, and have a high segregation index for the same reason.
        if m.mixed_segregation >= p.separate_min_segregation {
            return done(Phase::Iv, format!("{pattern} >= {} (sorted clusters touching); {shape}", p.separate_min_segregation));
        }
        // The paper's xiv and xv are partially sorted clusters whose composition has moved
        // away from the starting 60:40 (Results L221); a constant population cannot move.
        if let Some(start) = starting_blue_share {
            let share = m.n_blue as f64 / (m.n_blue + m.n_orange) as f64;
            let shift = share - start;
            if shift.abs() >= p.composition_min_shift {
                let (phase, towards) = if shift > 0.0 { (Phase::Xiv, "blue") } else { (Phase::Xv, "orange") };
                return done(
                    phase,
                    format!("{pattern}; {shape}; more {towards}: blue share {share:.2} from {start:.2} ({shift:+.2}, |shift| >= {})", p.composition_min_shift),
                );
            }
        }
        return done(Phase::V, format!("{pattern}; {shape}"));
    }
    let interface = format!("interface blue {:.2}, orange {:.2} vs {}", m.blue_interface, m.orange_interface, p.stripe_min_interface_fraction);
    let thin = m.blue_interface >= p.stripe_min_interface_fraction && m.orange_interface >= p.stripe_min_interface_fraction;
    done(if thin { Phase::Vi } else { Phase::Xii }, format!("{pattern}; {shape}; {interface}"))
}
