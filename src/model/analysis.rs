//! Classical order parameters of a frame: contacts, coordination numbers, heterotypic contact
//! fraction (against its random-mixing value) and cluster sizes. Used by the physics tests to
//! check the paper's phases objectively.

use super::Frame;
use super::neighbours::CellGrid;
use super::periodic::PeriodicBox;

/// All pairs (i < j) closer than `radius` (minimum image) in a frame with positions in [-L, L).
pub fn contact_pairs(frame: &Frame, half_width: f64, radius: f64) -> Vec<(usize, usize)> {
    let periodic = PeriodicBox::new(half_width);
    let mut grid = CellGrid::new(&periodic, radius, frame.x.len());
    for i in 0..frame.x.len() {
        grid.insert(i, frame.x[i], frame.y[i]);
    }
    let mut pairs = Vec::new();
    let radius_sq = radius * radius;
    for i in 0..frame.x.len() {
        grid.for_each_near(frame.x[i], frame.y[i], |j| {
            if j > i && periodic.distance_squared(frame.x[i], frame.y[i], frame.x[j], frame.y[j]) < radius_sq {
                pairs.push((i, j));
            }
        });
    }
    pairs.sort_unstable();
    pairs
}

/// Summary of the contact network of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSummary {
    /// Number of contacts (pairs closer than the radius).
    pub contacts: usize,
    /// Mean number of contacts per cell.
    pub mean_coordination: f64,
    /// Fraction of contacts joining cells of different types (NaN without contacts).
    pub heterotypic_fraction: f64,
    /// The heterotypic fraction expected if the same types were shuffled over the same positions.
    pub random_mixing_fraction: f64,
}

/// Contacts, coordination and heterotypic fraction of a frame.
pub fn contact_summary(frame: &Frame, half_width: f64, radius: f64) -> ContactSummary {
    let pairs = contact_pairs(frame, half_width, radius);
    let heterotypic = pairs.iter().filter(|&&(i, j)| frame.cell_type[i] != frame.cell_type[j]).count();
    let n = frame.x.len();
    ContactSummary {
        contacts: pairs.len(),
        mean_coordination: if n == 0 { 0.0 } else { 2.0 * pairs.len() as f64 / n as f64 },
        heterotypic_fraction: heterotypic as f64 / pairs.len() as f64,
        random_mixing_fraction: random_mixing_heterotypic_fraction(&frame.cell_type),
    }
}

/// Probability that a uniformly random pair of distinct cells has different types:
/// `1 − Σ_k n_k (n_k − 1) / (N (N − 1))`.
pub fn random_mixing_heterotypic_fraction(cell_type: &[u8]) -> f64 {
    let n = cell_type.len() as f64;
    let mut counts = [0usize; 256];
    for &t in cell_type {
        counts[t as usize] += 1;
    }
    let same: f64 = counts.iter().map(|&c| c as f64 * (c as f64 - 1.0)).sum();
    1.0 - same / (n * (n - 1.0))
}

/// Sizes of the connected components of the contact graph (cells closer than `radius`),
/// largest first; with `only_type = Some(t)` only cells of type t and their mutual contacts count.
pub fn cluster_sizes(frame: &Frame, half_width: f64, radius: f64, only_type: Option<u8>) -> Vec<usize> {
    let n = frame.x.len();
    let keep = |i: usize| only_type.is_none_or(|t| frame.cell_type[i] == t);
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for (i, j) in contact_pairs(frame, half_width, radius) {
        if keep(i) && keep(j) {
            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut size = vec![0usize; n];
    for i in (0..n).filter(|&i| keep(i)) {
        size[root(&mut parent, i)] += 1;
    }
    let mut sizes: Vec<usize> = size.into_iter().filter(|&s| s > 0).collect();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    sizes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(points: &[(f64, f64, u8)]) -> Frame {
        Frame { step: 0, x: points.iter().map(|p| p.0).collect(), y: points.iter().map(|p| p.1).collect(), cell_type: points.iter().map(|p| p.2).collect() }
    }

    #[test]
    fn contacts_and_clusters_by_hand() {
        // A chain of three across the x edge (9.6, -9.6, -8.6 are 0.8 and 1.0 apart through the wrap),
        // a type-1 pair elsewhere, and a loner.
        let f = frame(&[(9.6, 0.0, 0), (-9.6, 0.0, 1), (-8.6, 0.0, 0), (0.0, 5.0, 1), (0.0, 6.2, 1), (3.0, -3.0, 0)]);
        assert_eq!(contact_pairs(&f, 10.0, 1.5), vec![(0, 1), (1, 2), (3, 4)]);
        let s = contact_summary(&f, 10.0, 1.5);
        assert_eq!(s.contacts, 3);
        assert!((s.mean_coordination - 1.0).abs() < 1e-12);
        assert!((s.heterotypic_fraction - 2.0 / 3.0).abs() < 1e-12);
        // 3 of each type among 6: 1 − 2·(3·2)/(6·5) = 0.6.
        assert!((s.random_mixing_fraction - 0.6).abs() < 1e-12);
        assert_eq!(cluster_sizes(&f, 10.0, 1.5, None), vec![3, 2, 1]);
        assert_eq!(cluster_sizes(&f, 10.0, 1.5, Some(1)), vec![2, 1]);
        assert_eq!(cluster_sizes(&f, 10.0, 1.5, Some(0)), vec![1, 1, 1]);
    }
}
