//! Every threshold of the annotator, with the reason for its default.
//!
//! The defaults were set from the model's force law and the paper's wording *before* looking at
//! simulations; each field's comment says which (if any) were revisited on the calibration
//! slices J_BO ∈ {0.00, 0.05, 0.13} (docs/results.md has the measurements), and
//! `composition_min_shift` was set on the proliferating J_BO = 0.05 slice.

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
    /// A cell is *packed* when it has more contacts than a random gas of the frame's density
    /// gives all but this fraction of its cells (default 0.25), and only contacts with a packed
    /// end join cells into clusters and domains. Why: at the paper's stated density (L = 20,
    /// 0.125 cells per unit area) a gas cell has 0.88 contacts on average, P(≥ 2) = 0.22, so
    /// packed means 2 or more contacts, and a component with such a cell has at least 3 cells:
    /// the rule is then exactly the earlier "a cluster is a component of 3 or more cells". At
    /// the reference code's density (L = 10, 0.5 per unit area) a gas cell already has 3.5
    /// contacts and the contact graph of a gas percolates, so "in contact" stops meaning "in a
    /// cluster"; there the rule needs 6 contacts (P = 0.15 for a gas cell; cells inside a
    /// cluster have 8–16). The threshold is the gas's Poisson tail, so it follows any density
    /// without a new calibration; 0 turns the filter off (every contact counts).
    pub gas_tail: f64,
    /// Same-type cells in contact join one domain only when one of them is among the other's
    /// `domain_shell` nearest contacts (default 6; 0: every contact joins). Why 6: it is the
    /// first shell of a close packing in the plane. At the paper's stated density (L = 20) a
    /// cluster's first shell is all that lies within `contact_distance`, so the rule changes
    /// little there; in the reference code's dense box (L = 10) large clusters are compressed
    /// (15–45 contacts per cell) and 1.5 reaches the second and third shells, joining orange
    /// cells that sit in separate blue cages into one domain. Measured (docs/results.md,
    /// section 5; `examples/phases_agreement.rs` with `--params '{"domain_shell": 0}'` for the
    /// old rule): agreement with the paper's claims on the calibration slices 131 → 140 of 163
    /// at L = 10 and 152 → 153 at L = 20, on the held-out slice J_BO = 0.25 at L = 20 19 → 20 of
    /// 24; a shell of 4 or 8 did no better in a prototype.
    pub domain_shell: usize,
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
    /// ... or when at least this fraction of the mixed-cluster cells is interpenetrated (its
    /// nearest other-type contact closer than half its nearest same-type one; default 0.2): the
    /// "mixed" clusters are then separate clusters of two types that do not repel each other
    /// (J_BO = 0) lying on top of each other, common in the denser L = 10 box. Why 0.2: where
    /// two packed clusters overlap without repulsion, a cell's nearest other-type cell is closer
    /// than half the spacing a for 1 − exp(−(2/√3)(π/4)) ≈ 0.6 of the cells (a uniform other-type
    /// layer of packing density 2/(√3 a²)); where the types repel it is ≈ 0. 0.2 is a third of
    /// the overlap value, i.e. a third of the mixed cells lying in an overlap.
    pub overlap_min_fraction: f64,
    /// Compact (not elongated, not core/shell, no spots) mixed clusters are separate clusters
    /// that touch (iv), not an intermixed cluster (v), when the segregation index of their
    /// contacts is at least this (default 0.6): heterotypic contacts below 40 % of what random mixing of the clusters'
    /// composition gives, i.e. the types meet only along the interface of sorted clusters that
    /// touch. In the L = 10 box the sorted clusters of iv fill enough of the box to touch and
    /// join one contact component. Calibrated on the L = 10, J_BO = 0 slice (its sorted clusters
    /// 0.15–0.99, mostly above 0.6), where the L = 20 box's partially sorted clusters (v) stay
    /// at 0.30–0.47 and core/shell clusters (ix) at −0.14–0.2.
    pub separate_min_segregation: f64,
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
    /// Partially sorted clusters of a proliferating run are xiv ("more blue cells than orange
    /// cells") or xv (more orange) when the blue share of the frame has moved at least this far
    /// from the starting share (default 0.15). Why: with contact-inhibited division the type
    /// that adheres more weakly to itself has fewer neighbours, divides more and takes over,
    /// which is what the paper describes at J_BO = 0.05 with one homotypic adhesion at its
    /// weakest. At a few hundred cells the share of a population that keeps its composition
    /// varies by √(0.6 · 0.4 / 250) ≈ 0.03, so 0.15 is five of those. Chosen after seeing the
    /// proliferating J_BO = 0.05 slice (docs/results.md, "xiv and xv"): its five xiv claims
    /// 0.78–0.83 from 0.60, its diagonal (v) 0.52–0.61, and the J_OO = 0.05 column 0.24–0.30.
    pub composition_min_shift: f64,
}

impl Default for PhaseParams {
    fn default() -> Self {
        PhaseParams {
            contact_distance: 1.5,
            gas_tail: 0.25,
            domain_shell: 6,
            min_cluster_size: 3,
            clustered_min_fraction: 0.5,
            mixed_min_per_type: 3,
            separate_max_mixed_fraction: 0.5,
            overlap_min_fraction: 0.2,
            separate_min_segregation: 0.6,
            core_shell_min_radial: 0.4,
            spot_max_radius: 0.6,
            matrix_min_fraction: 0.5,
            stripe_min_interface_fraction: 0.8,
            stripe_min_elongation: 0.8,
            tight_min_coordination: 9.0,
            single_spot_max_radius: 0.25,
            composition_min_shift: 0.15,
        }
    }
}

impl PhaseParams {
    /// Checks every field's range (called by `measure`; `classify` assumes valid params).
    pub fn validate(&self) -> Result<(), PhasesError> {
        let invalid = |name, value: f64, allowed| Err(PhasesError::InvalidParameter { name, value, allowed });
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
            ("gas_tail", self.gas_tail),
            ("clustered_min_fraction", self.clustered_min_fraction),
            ("separate_max_mixed_fraction", self.separate_max_mixed_fraction),
            ("overlap_min_fraction", self.overlap_min_fraction),
            ("separate_min_segregation", self.separate_min_segregation),
            ("matrix_min_fraction", self.matrix_min_fraction),
            ("stripe_min_interface_fraction", self.stripe_min_interface_fraction),
            ("stripe_min_elongation", self.stripe_min_elongation),
            ("composition_min_shift", self.composition_min_shift),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return invalid(name, value, "[0, 1]");
            }
        }
        if !(0.0..=1.0).contains(&self.core_shell_min_radial) {
            return invalid("core_shell_min_radial", self.core_shell_min_radial, "[0, 1]");
        }
        for (name, value) in [("spot_max_radius", self.spot_max_radius), ("single_spot_max_radius", self.single_spot_max_radius)] {
            if !(value.is_finite() && value >= 0.0) {
                return invalid(name, value, "finite and >= 0");
            }
        }
        if !(self.tight_min_coordination.is_finite() && self.tight_min_coordination >= 0.0) {
            return invalid("tight_min_coordination", self.tight_min_coordination, "finite and >= 0");
        }
        Ok(())
    }
}
