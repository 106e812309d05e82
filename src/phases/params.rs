//! Every threshold of the annotator, with the reason for its default.
//!
//! The defaults were set from the model's force law and the paper's wording *before* looking at
//! simulations; REPORT.md says which (if any) were revisited on the calibration slices
//! J_BO ∈ {0.00, 0.05, 0.13}.

use serde::{Deserialize, Serialize};

use super::error::PhasesError;

/// Thresholds for [`measure`](super::measure) and [`classify`](super::classify).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhaseParams {
    /// Two cells are in contact when their minimum-image distance is `< contact_distance`
    /// (default 1.5). Why 1.5: it is the model's interaction cutoff `r_max` and the
    /// proliferation's `neighbour_radius`, so "in contact" here means exactly "exerting a force
    /// on each other" and matches the contact-inhibition neighbour count. The net pair force
    /// vanishes at r* = ln 7 / (2 − 1/14) ≈ 1.009 (repulsive inside, attractive outside), so
    /// bound cells sit near 1.0; a hexagonal packing at r* has its second shell at √3·r* ≈ 1.75,
    /// beyond 1.5, so the cutoff counts the first shell only (6 neighbours in a packed interior).
    pub contact_distance: f64,
    /// Smallest connected component that counts as a cluster (default 3). Why: the paper's
    /// "individually dispersed" cells are single cells; a pair is the most a chance encounter of
    /// two free cells produces, so components of size 1–2 are "dispersed" and 3 or more a cluster.
    pub min_cluster_size: usize,
    /// A type counts as clustered when more than this fraction of its cells is in clusters
    /// (default 0.5). Why: the paper's "remained individually dispersed" vs "aggregated into
    /// clusters" is a statement about most cells of the type, i.e. a majority.
    pub clustered_min_fraction: f64,
    /// A cluster counts as mixed when it holds at least this many cells of each type
    /// (default 3, the cluster size): a blue cluster with one or two orange cells stuck to its
    /// edge is still a blue cluster, as in the paper's "separate blue and orange clusters" (iv).
    pub mixed_min_per_type: usize,
    /// The clusters are "separate" (phase iv) when no more than this fraction of the clustered
    /// cells is in mixed clusters (default 0.5, majority again).
    pub separate_max_mixed_fraction: f64,
    /// Core/shell (phase ix, "core of orange cells, blue cells at the periphery") when the radial
    /// segregation index of the mixed clusters is at least this (default 0.4). Why: the index is
    /// (mean blue distance − mean orange distance) / mean distance to the cluster centroid; it is
    /// 0 for random mixing and ≈ 0.61 for an ideal disc with the 40 % orange filling the core
    /// (orange mean 0.42 R, blue mean 0.83 R, all 0.67 R). The first choice was 0.3 (halfway);
    /// on the J_BO = 0.05 calibration slice the paper's partially sorted clusters (v) reached
    /// 0.37 while its ix clusters were ≥ 0.53, so it was raised to 0.4 (two thirds of the ideal).
    pub core_shell_min_radial: f64,
    /// A type forms "spots" ("hexagonal arrays", "dispersed in a hexagonal configuration") when
    /// the cell-weighted mean gyration radius of its domains inside mixed clusters is at most this
    /// (default 0.6): a single cell (0), a touching pair (0.5) or triangle (0.58) at the contact
    /// spacing ≈ 1.0 are spots, a 7-cell hexagon (0.93) or a stripe is not. A radius rather than a
    /// cell count because a type with J = 0 does not repel itself and its cells stack on one site.
    pub spot_max_radius: f64,
    /// ... and the other type is the surrounding matrix when at least this fraction of its
    /// mixed-cluster cells is in domains wider than `spot_max_radius` (default 0.5).
    pub matrix_min_fraction: f64,
    /// Stripes "1-2 cells thick" (vi) when at least this fraction of each type's mixed-cluster
    /// cells touches the other type (default 0.8). Why: in a stripe one or two cells thick
    /// every cell is on an interface; thicker fingers (labyrinth, xii) have interior cells.
    pub stripe_min_interface_fraction: f64,
    /// Stripes and fingers are elongated: both types' domains must have a size-weighted
    /// gyration elongation `1 − λ₂/λ₁` of at least this (default 0.8). Why: for a straight strip
    /// `1 − λ₂/λ₁ ≥ 0.8` means it is at least √5 ≈ 2.2 times as long as it is wide; a round
    /// domain gives 0, and the percolating majority domain of a randomly mixed cluster stays well
    /// below (it is not elongated), which is what keeps random mixing (v) out of vi/xii.
    pub stripe_min_elongation: f64,
    /// "Tightly packed" blue when the mean number of contacts per blue cell inside mixed clusters
    /// is at least this (default 9.0). Why: an uncompressed close packing at the equilibrium
    /// spacing r* ≈ 1.009 has at most 6 cells within 1.5; more than that means the matrix is
    /// compressed below r* (at a spacing < 0.866 the second shell, √3 × spacing, comes inside
    /// 1.5 and the count jumps to 12) or overlapping; 9 is halfway. First choice was 4.5 (an
    /// uncompressed cluster with a rim of 3–4-contact cells); on the J_BO = 0.05 calibration slice
    /// every cluster had 6–12 contacts per blue cell (the clusters are compressed, and a type with
    /// J = 0 stacks), so 4.5 separated nothing and it was raised to 9.0.
    pub tight_min_coordination: f64,
    /// xi ("orange cells dispersed in a hexagonal configuration") has single-site orange spots:
    /// one cell, or a stack pressed onto one site. A spot counts as a single site when the orange
    /// domain radius is at most this (default 0.25: halfway between one site, 0, and a touching
    /// pair, 0.5). First choice 0.35; on the calibration slices the paper's xi spots
    /// (J_BO = 0.13) had radii 0.06–0.26 and its vii spots (J_BO = 0.05) 0.26–0.59, so 0.25.
    pub single_spot_max_radius: f64,
}

impl Default for PhaseParams {
    fn default() -> Self {
        PhaseParams {
            contact_distance: 1.5,
            min_cluster_size: 3,
            clustered_min_fraction: 0.5,
            mixed_min_per_type: 3,
            separate_max_mixed_fraction: 0.5,
            core_shell_min_radial: 0.4,
            spot_max_radius: 0.6,
            matrix_min_fraction: 0.5,
            stripe_min_interface_fraction: 0.8,
            stripe_min_elongation: 0.8,
            tight_min_coordination: 9.0,
            single_spot_max_radius: 0.25,
        }
    }
}

impl PhaseParams {
    /// Checks every field's range (called by `measure`; `classify` assumes valid params).
    pub fn validate(&self) -> Result<(), PhasesError> {
        let invalid = |name, value: f64, allowed| {
            Err(PhasesError::InvalidParameter {
                name,
                value,
                allowed,
            })
        };
        if !(self.contact_distance.is_finite() && self.contact_distance > 0.0) {
            return invalid("contact_distance", self.contact_distance, "finite and > 0");
        }
        if self.min_cluster_size < 2 {
            return invalid("min_cluster_size", self.min_cluster_size as f64, ">= 2");
        }
        if self.mixed_min_per_type < 1 {
            return invalid("mixed_min_per_type", self.mixed_min_per_type as f64, ">= 1");
        }
        for (name, value) in [
            ("clustered_min_fraction", self.clustered_min_fraction),
            (
                "separate_max_mixed_fraction",
                self.separate_max_mixed_fraction,
            ),
            ("matrix_min_fraction", self.matrix_min_fraction),
            (
                "stripe_min_interface_fraction",
                self.stripe_min_interface_fraction,
            ),
            ("stripe_min_elongation", self.stripe_min_elongation),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return invalid(name, value, "[0, 1]");
            }
        }
        if !(0.0..=1.0).contains(&self.core_shell_min_radial) {
            return invalid(
                "core_shell_min_radial",
                self.core_shell_min_radial,
                "[0, 1]",
            );
        }
        for (name, value) in [
            ("spot_max_radius", self.spot_max_radius),
            ("single_spot_max_radius", self.single_spot_max_radius),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return invalid(name, value, "finite and >= 0");
            }
        }
        if !(self.tight_min_coordination.is_finite() && self.tight_min_coordination >= 0.0) {
            return invalid(
                "tight_min_coordination",
                self.tight_min_coordination,
                "finite and >= 0",
            );
        }
        Ok(())
    }
}
