//! How reproducible the annotator's names are: replicates of one sweep point (the same
//! parameters, other seeds) compared in pairs.

use std::collections::BTreeMap;

/// The annotator's names of the replicates of one slice's sweep points, compared in pairs.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplicateConsistency {
    pub slice: String,
    /// Sweep points with at least two named replicates.
    pub points: usize,
    /// Pairs of replicates of one point, over those points.
    pub pairs: usize,
    /// Pairs named alike.
    pub alike: usize,
}

impl ReplicateConsistency {
    /// `s`, the share of pairs named alike: the chance that two replicates of a point agree.
    pub fn alike_share(&self) -> f64 {
        self.alike as f64 / self.pairs as f64
    }

    /// √s: no fixed labelling of the sweep points (the paper's claims included) can be expected
    /// to agree with the annotator on a new replicate more often. A point named c with
    /// probability p_c agrees with a fixed claim at most max p_c ≤ √(Σ p_c²), Σ p_c² is the
    /// chance that two replicates agree, and the mean of √s_i is at most the √ of their mean.
    pub fn bound(&self) -> f64 {
        self.alike_share().sqrt()
    }
}

/// Every pair of replicates of each point, named alike or not, per slice, from `(slice, point,
/// name)` for each named simulation; in slice order, slices with no point of two replicates left out.
pub fn replicate_consistency<S: Ord + Into<String>, P: Ord, N: PartialEq>(named: impl IntoIterator<Item = (S, P, N)>) -> Vec<ReplicateConsistency> {
    let mut names: BTreeMap<(S, P), Vec<N>> = BTreeMap::new();
    for (slice, point, name) in named {
        names.entry((slice, point)).or_default().push(name);
    }
    let mut per_slice: Vec<ReplicateConsistency> = Vec::new();
    for ((slice, _), names) in names {
        if names.len() < 2 {
            continue;
        }
        let slice: String = slice.into();
        if per_slice.last().is_none_or(|r| r.slice != slice) {
            per_slice.push(ReplicateConsistency { slice, points: 0, pairs: 0, alike: 0 });
        }
        let entry = per_slice.last_mut().expect("pushed");
        entry.points += 1;
        for a in 0..names.len() {
            for b in a + 1..names.len() {
                entry.pairs += 1;
                entry.alike += usize::from(names[a] == names[b]);
            }
        }
    }
    per_slice
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replicates_of_a_point_are_compared_in_pairs_per_slice() {
        // Slice 0.05: point A named v, v, vii (3 pairs, 1 alike), point B v, v (1 pair, alike);
        // slice 0.13: point C has one replicate only, so no pair and no row.
        let named = [("0.05", "A", "v"), ("0.05", "A", "v"), ("0.05", "A", "vii"), ("0.05", "B", "v"), ("0.05", "B", "v"), ("0.13", "C", "xi")];
        let consistency = replicate_consistency(named);
        assert_eq!(consistency, [ReplicateConsistency { slice: "0.05".into(), points: 2, pairs: 4, alike: 2 }]);
        assert_eq!(consistency[0].alike_share(), 0.5);
        assert_eq!(consistency[0].bound(), 0.5f64.sqrt());
    }
}
