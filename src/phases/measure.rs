//! The measured quantities of one frame ([`Measures`]) and [`measure`].

use serde::{Deserialize, Serialize};

use super::error::PhasesError;
use super::geometry::{Components, ContactGraph, PeriodicBox, Unwrapper};
use super::params::PhaseParams;

const BLUE: u8 = 0;
const ORANGE: u8 = 1;

/// Quantities of one frame that the phase names are decided on. Fractions are in [0, 1]; a
/// fraction or mean over an empty set is 0 (never NaN, so the struct always serialises), and
/// the counts beside it say whether the set was empty.
///
/// Terms: a *contact* is a pair closer than `contact_distance` (minimum image) of which at least
/// one cell is *packed* (has more contacts than a gas of the frame's density would give it, see
/// `gas_tail`); a *cluster* is a connected component of the contact graph (all types) with at
/// least `min_cluster_size` cells;
/// a cluster is *mixed* when it holds at least `mixed_min_per_type` cells of each type; a
/// *domain* is a connected component of same-type *shell contacts* (contacts in which one cell
/// is among the other's `domain_shell` nearest, see there) inside a mixed cluster.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measures {
    /// Number of blue (type 0) cells.
    pub n_blue: usize,
    /// Number of orange (type 1) cells.
    pub n_orange: usize,
    /// Mean contacts of a cell of a random gas at the frame's density: ρ π d² (ρ = cells per
    /// unit area, d = `contact_distance`).
    pub gas_contacts: f64,
    /// Contacts a cell needs to count as packed: the smallest k with P(Poisson(`gas_contacts`)
    /// ≥ k) ≤ `gas_tail` (1 when the filter is off).
    pub packed_min_contacts: usize,
    /// Fraction of the cells that are packed.
    pub packed_fraction: f64,
    /// Number of contacts with a packed end (the contacts every measure below uses).
    pub contacts: usize,
    /// Fraction of blue cells in same-type components (blue–blue shell contacts, as for domains)
    /// of at least `min_cluster_size`: how much blue aggregates with itself.
    pub blue_self_clustered: f64,
    /// The same for orange.
    pub orange_self_clustered: f64,
    /// Fraction of blue cells in clusters of any composition.
    pub blue_clustered: f64,
    /// The same for orange.
    pub orange_clustered: f64,
    /// Number of clusters.
    pub clusters: usize,
    /// Number of mixed clusters.
    pub mixed_clusters: usize,
    /// Fraction of the clustered blue cells whose cluster is mixed.
    pub blue_in_mixed: f64,
    /// Fraction of the clustered orange cells whose cluster is mixed.
    pub orange_in_mixed: f64,
    /// Fraction of all clustered cells whose cluster is mixed.
    pub mixed_fraction: f64,
    /// Fraction of all contacts that join a blue and an orange cell.
    pub heterotypic_fraction: f64,
    /// Its random-mixing value `1 − Σ n_t(n_t − 1) / (N(N − 1))` (types shuffled over the cells).
    pub random_heterotypic_fraction: f64,
    /// Segregation index `1 − h/h₀` over all contacts: 0 for random mixing, 1 when no contact is
    /// heterotypic, negative when heterotypic contacts are favoured.
    pub segregation: f64,
    /// The segregation index over the contacts inside mixed clusters, h₀ from the pooled
    /// composition of those clusters: ≈ 0 intermixed, > 0 sorted, < 0 alternating. Reported in the
    /// classification's reason but not a decision criterion (stacked cells of a J = 0 type
    /// inflate the homotypic count).
    pub mixed_segregation: f64,
    /// Radial segregation inside mixed clusters: per cluster (mean blue distance − mean orange
    /// distance to the centroid) / mean distance of all its cells, averaged with weights = cluster
    /// size. Positive: orange core, blue periphery. Clusters that wrap the periodic box (no
    /// centroid) are left out.
    pub radial_segregation: f64,
    /// Fraction of the mixed-cluster cells (with contacts of both types) whose nearest other-type
    /// contact is closer than half their nearest same-type one: clusters of two types that do
    /// not repel each other lying on top of each other rather than mixing.
    pub interpenetration: f64,
    /// Number of mixed clusters that entered `radial_segregation`.
    pub radial_clusters: usize,
    /// Cell-weighted mean size of the blue domains (each blue cell in a mixed cluster counts its
    /// domain's size).
    pub blue_domain_size: f64,
    /// The same for orange.
    pub orange_domain_size: f64,
    /// Number of blue domains.
    pub blue_domains: usize,
    /// Number of orange domains.
    pub orange_domains: usize,
    /// Cell-weighted mean gyration radius of the blue domains (single cell 0, two touching
    /// cells 0.5, a triangle 0.58, a 7-cell hexagon 0.93 at spacing 1; a domain that wraps the
    /// box counts as the half-width). A spatial size, so that a stack of overlapping cells (a
    /// type with J = 0 does not repel itself) counts as the one spot it looks like.
    pub blue_domain_radius: f64,
    /// The same for orange.
    pub orange_domain_radius: f64,
    /// Fraction of the blue mixed-cluster cells in domains wider than `spot_max_radius`
    /// (the blue "matrix").
    pub blue_matrix: f64,
    /// The same for orange.
    pub orange_matrix: f64,
    /// Fraction of the blue mixed-cluster cells with no blue contact (single cells in orange).
    pub blue_single: f64,
    /// The same for orange.
    pub orange_single: f64,
    /// Fraction of the blue mixed-cluster cells with at least one orange contact (on an
    /// interface). ≈ 1 for stripes 1–2 cells thick and for spots; low for a sorted core.
    pub blue_interface: f64,
    /// The same for orange.
    pub orange_interface: f64,
    /// Elongation `1 − λ₂/λ₁` of the gyration tensor of blue domains of ≥ 3 cells, weighted by
    /// domain size (0: round, 1: a line). Domains that wrap the box are left out.
    pub blue_elongation: f64,
    /// The same for orange.
    pub orange_elongation: f64,
    /// Mean number of contacts (any type) of blue cells in mixed clusters: packing density.
    pub blue_coordination: f64,
    /// The same for orange.
    pub orange_coordination: f64,
    /// Mean number of blue contacts of blue cells in mixed clusters: the packing of the blue
    /// matrix itself, blind to orange cells stacked on one site (which inflate the total count).
    pub blue_same_coordination: f64,
    /// The same for orange.
    pub orange_same_coordination: f64,
    /// Mean distance from a blue cell in a mixed cluster to its nearest contact.
    pub blue_nearest: f64,
    /// The same for orange.
    pub orange_nearest: f64,
}

/// The smallest k with P(N ≥ k) ≤ `tail` for N ~ Poisson(`mean`); 1 for `tail` = 0 (the filter
/// off: every cell with a contact is packed).
pub(crate) fn packed_threshold(mean: f64, tail: f64) -> usize {
    if tail <= 0.0 {
        return 1;
    }
    // P(N >= k) = 1 - sum_{m < k} e^-mean mean^m / m!, accumulated term by term.
    let mut term = (-mean).exp();
    let mut below = 0.0;
    let mut k = 0usize;
    while 1.0 - (below + term) > tail {
        below += term;
        k += 1;
        term *= mean / k as f64;
    }
    k + 1
}

fn ratio(numerator: usize, denominator: usize) -> f64 {
    mean(numerator as f64, denominator)
}

/// `sum / count`, 0 for an empty set (so a measure is never NaN).
fn mean(sum: f64, count: usize) -> f64 {
    if count == 0 { 0.0 } else { sum / count as f64 }
}

fn validate_input(points: &[[f64; 2]], cell_type: &[u8], half_width: f64) -> Result<(), PhasesError> {
    if !(half_width.is_finite() && half_width > 0.0) {
        return Err(PhasesError::InvalidParameter { name: "half_width", value: half_width, allowed: "finite and > 0" });
    }
    if points.is_empty() {
        return Err(PhasesError::Empty);
    }
    if points.len() != cell_type.len() {
        return Err(PhasesError::LengthMismatch { points: points.len(), types: cell_type.len() });
    }
    for (index, (&[x, y], &t)) in points.iter().zip(cell_type).enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return Err(PhasesError::NonFinite { index, x, y });
        }
        if !(-half_width..half_width).contains(&x) || !(-half_width..half_width).contains(&y) {
            return Err(PhasesError::OutsideBox { index, x, y, half_width });
        }
        if t > ORANGE {
            return Err(PhasesError::UnknownType { index, value: t });
        }
    }
    Ok(())
}

/// Measures one frame. `points` are cell centres in the periodic box `[-L, L)²` with
/// L = `half_width`; `cell_type[i]` is 0 (blue) or 1 (orange). O(N) for a bounded density
/// (cell list), plus O(N log N) sorting.
pub fn measure(points: &[[f64; 2]], cell_type: &[u8], half_width: f64, params: &PhaseParams) -> Result<Measures, PhasesError> {
    params.validate()?;
    validate_input(points, cell_type, half_width)?;
    if params.contact_distance >= half_width {
        // Beyond L a pair could touch through two different images.
        return Err(PhasesError::InvalidParameter { name: "contact_distance", value: params.contact_distance, allowed: "< half_width" });
    }
    let n = points.len();
    let periodic = PeriodicBox::new(half_width);
    let all_contacts = ContactGraph::build(points, &periodic, params.contact_distance);
    let gas_contacts = n as f64 / (2.0 * half_width).powi(2) * std::f64::consts::PI * params.contact_distance.powi(2);
    let packed_min_contacts = packed_threshold(gas_contacts, params.gas_tail);
    let packed: Vec<bool> = (0..n).map(|i| all_contacts.degree(i) >= packed_min_contacts).collect();
    let graph = all_contacts.retain(|i, j| packed[i] || packed[j]);
    let same_type = |i: usize, j: usize| cell_type[i] == cell_type[j];
    let shell = FirstShell::new(&all_contacts, n, params.domain_shell);
    let same_domain = |i: usize, j: usize| same_type(i, j) && shell.holds(i, j);
    let domains = Components::find(&graph, n, same_domain);
    let clusters = Components::find(&graph, n, |_, _| true);

    let count_of = |t: u8| cell_type.iter().filter(|&&c| c == t).count();
    let (n_blue, n_orange) = (count_of(BLUE), count_of(ORANGE));
    let n_of = |t: u8| if t == BLUE { n_blue } else { n_orange };

    // Composition of every cluster, indexed by its label.
    let mut composition = vec![[0usize; 2]; n];
    for i in 0..n {
        composition[clusters.label[i]][cell_type[i] as usize] += 1;
    }
    let is_cluster = |i: usize| clusters.size_of_cell[i] >= params.min_cluster_size;
    let is_mixed = |i: usize| {
        let c = composition[clusters.label[i]];
        is_cluster(i) && c[0] >= params.mixed_min_per_type && c[1] >= params.mixed_min_per_type
    };
    let cells_of = |t: u8| (0..n).filter(move |&i| cell_type[i] == t);
    let count_where = |t: u8, f: &dyn Fn(usize) -> bool| cells_of(t).filter(|&i| f(i)).count();

    let self_clustered = |t: u8| ratio(count_where(t, &|i| domains.size_of_cell[i] >= params.min_cluster_size), n_of(t));
    let clustered_count = |t: u8| count_where(t, &is_cluster);
    let mixed_count = |t: u8| count_where(t, &is_mixed);

    let roots = |f: &dyn Fn(usize) -> bool| (0..n).filter(|&i| clusters.label[i] == i && f(i)).count();

    // Contacts (each pair once: j > i).
    let mut contacts = 0usize;
    let mut heterotypic = 0usize;
    let mut mixed_contacts = 0usize;
    let mut mixed_heterotypic = 0usize;
    for i in 0..n {
        for (j, _) in graph.of(i).filter(|&(j, _)| j > i) {
            let hetero = cell_type[i] != cell_type[j];
            contacts += 1;
            heterotypic += hetero as usize;
            // Both ends of a contact share a cluster, so testing i suffices.
            if is_mixed(i) {
                mixed_contacts += 1;
                mixed_heterotypic += hetero as usize;
            }
        }
    }
    let random_fraction = |b: usize, o: usize| {
        let total = (b + o) as f64;
        if b + o < 2 { 0.0 } else { 1.0 - (b as f64 * (b as f64 - 1.0) + o as f64 * (o as f64 - 1.0)) / (total * (total - 1.0)) }
    };
    let segregation_index = |h: usize, pairs: usize, expected: f64| {
        if pairs == 0 || expected <= 0.0 { 0.0 } else { 1.0 - ratio(h, pairs) / expected }
    };
    let random_heterotypic_fraction = random_fraction(n_blue, n_orange);
    let (mixed_blue, mixed_orange) = (mixed_count(BLUE), mixed_count(ORANGE));

    let mut unwrapper = Unwrapper::new(n);
    // Radial segregation over the mixed clusters that can be laid out in the plane.
    let mut radial_weighted = 0.0;
    let mut radial_weight = 0usize;
    let mut radial_clusters = 0usize;
    for root in (0..n).filter(|&i| clusters.label[i] == i && is_mixed(i)) {
        let Some(members) = unwrapper.unwrap(points, &periodic, &graph, root, |_, _| true) else {
            continue;
        };
        let size = members.len() as f64;
        let centroid = members.iter().fold([0.0, 0.0], |acc, (_, p)| [acc[0] + p[0] / size, acc[1] + p[1] / size]);
        let mut sum = [0.0f64; 2];
        let mut count = [0usize; 2];
        for &(i, p) in &members {
            let r = ((p[0] - centroid[0]).powi(2) + (p[1] - centroid[1]).powi(2)).sqrt();
            sum[cell_type[i] as usize] += r;
            count[cell_type[i] as usize] += 1;
        }
        let mean_all = (sum[0] + sum[1]) / size;
        if mean_all > 0.0 {
            let index = (sum[0] / count[0] as f64 - sum[1] / count[1] as f64) / mean_all;
            radial_weighted += index * size;
            radial_weight += members.len();
            radial_clusters += 1;
        }
    }

    // Domains inside mixed clusters.
    let mut domain_stats = |t: u8| {
        let members: Vec<usize> = cells_of(t).filter(|&i| is_mixed(i)).collect();
        let total = members.len();
        let weighted_size: usize = members.iter().map(|&i| domains.size_of_cell[i]).sum();
        let domain_count = members.iter().filter(|&&i| domains.label[i] == i).count();
        let single = members.iter().filter(|&&i| domains.size_of_cell[i] == 1).count();
        let interface = members.iter().filter(|&&i| graph.of(i).any(|(j, _)| cell_type[j] != t)).count();
        let coordination: usize = members.iter().map(|&i| graph.degree(i)).sum();
        let same_coordination = members.iter().map(|&i| graph.of(i).filter(|&(j, _)| cell_type[j] == t).count()).sum();
        let nearest: f64 = members.iter().map(|&i| graph.of(i).map(|(_, r)| r).fold(f64::INFINITY, f64::min)).sum();
        // Per domain: its gyration radius (a single cell: 0; a domain that wraps the box has no
        // extent in the plane and counts as the box half-width, i.e. as extended) and, from 3
        // cells on, its elongation.
        let mut radius_weighted = 0.0;
        let mut matrix = 0usize;
        let mut elongation_weighted = 0.0;
        let mut elongation_weight = 0usize;
        for &root in members.iter().filter(|&&i| domains.label[i] == i) {
            let size = domains.size_of_cell[root];
            let radius = if size == 1 {
                0.0
            } else {
                match unwrapper.unwrap(points, &periodic, &graph, root, same_domain) {
                    Some(cells) => {
                        if size >= 3 {
                            elongation_weighted += elongation(&cells) * size as f64;
                            elongation_weight += size;
                        }
                        gyration_radius(&cells)
                    }
                    None => half_width,
                }
            };
            radius_weighted += radius * size as f64;
            if radius > params.spot_max_radius {
                matrix += size;
            }
        }
        DomainStats {
            size: ratio(weighted_size, total),
            radius: mean(radius_weighted, total),
            count: domain_count,
            matrix: ratio(matrix, total),
            single: ratio(single, total),
            interface: ratio(interface, total),
            elongation: mean(elongation_weighted, elongation_weight),
            coordination: ratio(coordination, total),
            same_coordination: ratio(same_coordination, total),
            // Every member of a cluster has at least one contact, so `nearest` is finite.
            nearest: mean(nearest, total),
        }
    };
    let (blue, orange) = (domain_stats(BLUE), domain_stats(ORANGE));
    // Cells of mixed clusters whose nearest other-type contact is closer than half their
    // nearest same-type contact: types that do not repel each other (J_BO = 0) pass through each
    // other's clusters, repelling ones never come that close.
    let (mut overlapping, mut compared) = (0usize, 0usize);
    for i in (0..n).filter(|&i| is_mixed(i)) {
        let nearest = |same: bool| graph.of(i).filter(|&(j, _)| same_type(i, j) == same).map(|(_, r)| r).fold(f64::INFINITY, f64::min);
        let (own, other) = (nearest(true), nearest(false));
        if own.is_finite() && other.is_finite() {
            compared += 1;
            overlapping += usize::from(other < 0.5 * own);
        }
    }
    let clustered_total = clustered_count(BLUE) + clustered_count(ORANGE);

    Ok(Measures {
        n_blue,
        n_orange,
        gas_contacts,
        packed_min_contacts,
        packed_fraction: ratio(packed.iter().filter(|&&p| p).count(), n),
        contacts,
        blue_self_clustered: self_clustered(BLUE),
        orange_self_clustered: self_clustered(ORANGE),
        blue_clustered: ratio(clustered_count(BLUE), n_blue),
        orange_clustered: ratio(clustered_count(ORANGE), n_orange),
        clusters: roots(&is_cluster),
        mixed_clusters: roots(&is_mixed),
        blue_in_mixed: ratio(mixed_blue, clustered_count(BLUE)),
        orange_in_mixed: ratio(mixed_orange, clustered_count(ORANGE)),
        mixed_fraction: ratio(mixed_blue + mixed_orange, clustered_total),
        heterotypic_fraction: ratio(heterotypic, contacts),
        random_heterotypic_fraction,
        segregation: segregation_index(heterotypic, contacts, random_heterotypic_fraction),
        mixed_segregation: segregation_index(mixed_heterotypic, mixed_contacts, random_fraction(mixed_blue, mixed_orange)),
        radial_segregation: mean(radial_weighted, radial_weight),
        interpenetration: ratio(overlapping, compared),
        radial_clusters,
        blue_domain_size: blue.size,
        orange_domain_size: orange.size,
        blue_domains: blue.count,
        orange_domains: orange.count,
        blue_domain_radius: blue.radius,
        orange_domain_radius: orange.radius,
        blue_matrix: blue.matrix,
        orange_matrix: orange.matrix,
        blue_single: blue.single,
        orange_single: orange.single,
        blue_interface: blue.interface,
        orange_interface: orange.interface,
        blue_elongation: blue.elongation,
        orange_elongation: orange.elongation,
        blue_coordination: blue.coordination,
        orange_coordination: orange.coordination,
        blue_same_coordination: blue.same_coordination,
        orange_same_coordination: orange.same_coordination,
        blue_nearest: blue.nearest,
        orange_nearest: orange.nearest,
    })
}

/// Each cell's `k` nearest contacts (by distance, then index), so that a domain joins only
/// cells of one shell; `k` = 0 keeps every contact.
struct FirstShell {
    k: usize,
    nearest: Vec<Vec<usize>>,
}

impl FirstShell {
    fn new(contacts: &ContactGraph, n: usize, k: usize) -> Self {
        let nearest = (0..n)
            .map(|i| {
                if k == 0 {
                    return Vec::new();
                }
                let mut row: Vec<(usize, f64)> = contacts.of(i).collect();
                row.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                row.into_iter().take(k).map(|(j, _)| j).collect()
            })
            .collect();
        Self { k, nearest }
    }

    /// Whether the contact i–j is in the first shell of either cell.
    fn holds(&self, i: usize, j: usize) -> bool {
        self.k == 0 || self.nearest[i].contains(&j) || self.nearest[j].contains(&i)
    }
}

/// Per-type summary of the domains inside mixed clusters (see the `Measures` fields).
struct DomainStats {
    size: f64,
    radius: f64,
    count: usize,
    matrix: f64,
    single: f64,
    interface: f64,
    elongation: f64,
    coordination: f64,
    same_coordination: f64,
    nearest: f64,
}

/// `√(λ₁ + λ₂)`: root-mean-square distance of the cells from their centroid.
pub(crate) fn gyration_radius(cells: &[(usize, [f64; 2])]) -> f64 {
    let n = cells.len() as f64;
    let mean = cells.iter().fold([0.0, 0.0], |acc, (_, p)| [acc[0] + p[0] / n, acc[1] + p[1] / n]);
    let spread: f64 = cells.iter().map(|(_, p)| (p[0] - mean[0]).powi(2) + (p[1] - mean[1]).powi(2)).sum();
    (spread / n).sqrt()
}

/// `1 − λ₂/λ₁` of the gyration tensor of unwrapped positions (0 when all coincide).
pub(crate) fn elongation(cells: &[(usize, [f64; 2])]) -> f64 {
    let n = cells.len() as f64;
    let mean = cells.iter().fold([0.0, 0.0], |acc, (_, p)| [acc[0] + p[0] / n, acc[1] + p[1] / n]);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (_, p) in cells {
        let (dx, dy) = (p[0] - mean[0], p[1] - mean[1]);
        sxx += dx * dx / n;
        sxy += dx * dy / n;
        syy += dy * dy / n;
    }
    // Eigenvalues of the symmetric 2×2 tensor.
    let half_trace = 0.5 * (sxx + syy);
    let spread = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    let (largest, smallest) = (half_trace + spread, (half_trace - spread).max(0.0));
    if largest <= 0.0 { 0.0 } else { 1.0 - smallest / largest }
}
