//! Initial condition: exact type counts and rejection-sampled positions.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::error::ModelError;
use super::neighbours::CellGrid;
use super::periodic::PeriodicBox;

/// Tries per cell before a placement counts as jammed.
pub const PLACEMENT_ATTEMPTS_PER_CELL: u64 = 1_000_000;

/// Fresh placements drawn before giving up with [`ModelError::Placement`]. Sequential random
/// placement can jam: the authors' box (200 cells 1.0 apart in a square of side 16.8, 0.557 of
/// it covered, at the ≈ 0.547 random-jamming limit) rarely leaves no room for the last cell: no
/// run of docs/results.md jammed, but one of the first 16 seeds of a 60 / 40 slice did (its
/// cell 199 found no spot in 1,000,000 tries, and the sweep stopped). The authors' code retries that
/// cell forever, so every run it finished started from a placement that did not jam; drawing the
/// whole placement again from the continuing random stream keeps exactly that, deterministically.
/// A placement that succeeds the first time is unchanged, and so is every run that never jammed.
pub const PLACEMENTS: u32 = 10;

/// Exact number of cells of each type: ⌊f_k·N⌋ each, then the remaining cells go one by one to
/// the types with the largest remainders f_k·N − ⌊f_k·N⌋, ties to the lower type index
/// (Hamilton's largest-remainder rule). The counts always sum to N; 60 %/40 % of 200 gives 120/80.
pub fn type_counts(fractions: &[f64], n_cells: usize) -> Vec<usize> {
    let quotas: Vec<f64> = fractions.iter().map(|f| f * n_cells as f64).collect();
    let mut counts: Vec<usize> = quotas.iter().map(|q| q.floor() as usize).collect();
    let assigned: usize = counts.iter().sum();
    let mut order: Vec<usize> = (0..fractions.len()).collect();
    // Stable sort: equal remainders keep the lower type first.
    order.sort_by(|&a, &b| (quotas[b] - quotas[b].floor()).total_cmp(&(quotas[a] - quotas[a].floor())));
    // A sum of floors can only fall short of N (by less than K), never exceed it; the fractions sum
    // to 1 within 1e-9, and the saturating_sub guards against a floor that rounded up.
    for &t in order.iter().cycle().take(n_cells.saturating_sub(assigned)) {
        counts[t] += 1;
    }
    counts
}

/// Cell types in creation order: the exact counts of [`type_counts`], shuffled (Fisher–Yates) so
/// that the type of a cell does not depend on its place in the sequential rejection sampling.
pub fn assign_types(rng: &mut ChaCha8Rng, fractions: &[f64], n_cells: usize) -> Vec<u8> {
    let mut types = Vec::with_capacity(n_cells);
    for (t, &count) in type_counts(fractions, n_cells).iter().enumerate() {
        types.extend(std::iter::repeat_n(t as u8, count));
    }
    for i in (1..types.len()).rev() {
        let j = rng.random_range(0..=i);
        types.swap(i, j);
    }
    types
}

/// Sequential rejection sampling: each cell is drawn uniformly in [-L + margin, L - margin)² until
/// its minimum-image distance to every cell placed before it is at least `min_separation`; a
/// placement that jams is drawn again, up to [`PLACEMENTS`] in all.
pub fn place_cells(
    rng: &mut ChaCha8Rng,
    periodic: &PeriodicBox,
    n_cells: usize,
    min_separation: f64,
    edge_margin: f64,
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    place_cells_within(rng, periodic, n_cells, min_separation, edge_margin, PLACEMENT_ATTEMPTS_PER_CELL, PLACEMENTS)
}

/// [`place_cells`] with its two limits as arguments (the tests jam on purpose with few tries).
fn place_cells_within(
    rng: &mut ChaCha8Rng,
    periodic: &PeriodicBox,
    n_cells: usize,
    min_separation: f64,
    edge_margin: f64,
    attempts_per_cell: u64,
    placements: u32,
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    let low = -periodic.half_width() + edge_margin;
    let high = periodic.half_width() - edge_margin;
    let sep_sq = min_separation * min_separation;
    // One sequential placement; `Err(placed)` when cell `placed` found no free spot.
    let place_once = |rng: &mut ChaCha8Rng| -> Result<(Vec<f64>, Vec<f64>), usize> {
        let mut grid = CellGrid::new(periodic, min_separation, n_cells);
        let (mut x, mut y) = (Vec::with_capacity(n_cells), Vec::with_capacity(n_cells));
        for placed in 0..n_cells {
            let mut attempts = 0;
            loop {
                if attempts == attempts_per_cell {
                    return Err(placed);
                }
                attempts += 1;
                let cx = rng.random_range(low..high);
                let cy = rng.random_range(low..high);
                let mut free = true;
                if sep_sq > 0.0 {
                    grid.for_each_near(cx, cy, |j| free &= periodic.distance_squared(cx, cy, x[j], y[j]) >= sep_sq);
                }
                if free {
                    grid.insert(placed, cx, cy);
                    x.push(cx);
                    y.push(cy);
                    break;
                }
            }
        }
        Ok((x, y))
    };
    let mut furthest = 0;
    for _ in 0..placements {
        match place_once(rng) {
            Ok(positions) => return Ok(positions),
            Err(placed) => furthest = furthest.max(placed),
        }
    }
    Err(ModelError::Placement {
        n_cells,
        half_width: periodic.half_width(),
        edge_margin,
        min_separation,
        placed: furthest,
        attempts: attempts_per_cell,
        placements,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn type_counts_by_largest_remainder() {
        assert_eq!(type_counts(&[0.6, 0.4], 200), vec![120, 80]);
        // 1/3 each of 100: 33.33 each, the one leftover cell goes to type 0 (tie → lower index).
        assert_eq!(type_counts(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 100), vec![34, 33, 33]);
        // 0.5/0.3/0.2 of 7: quotas 3.5, 2.1, 1.4 → floors 3, 2, 1, leftover to type 0.
        assert_eq!(type_counts(&[0.5, 0.3, 0.2], 7), vec![4, 2, 1]);
        assert_eq!(type_counts(&[0.9, 0.1], 1), vec![1, 0]);
        assert_eq!(type_counts(&[1.0], 5), vec![5]);
    }

    #[test]
    fn placement_respects_separation_box_and_margin() {
        let periodic = PeriodicBox::new(10.0);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (x, y) = place_cells(&mut rng, &periodic, 200, 1.0, 1.6).unwrap();
        assert_valid(&periodic, &x, &y, 8.4);
    }

    /// The positions are `min_separation` apart (minimum image) inside the margin.
    fn assert_valid(periodic: &PeriodicBox, x: &[f64], y: &[f64], inner: f64) {
        for i in 0..x.len() {
            assert!(x[i] >= -inner && x[i] < inner && y[i] >= -inner && y[i] < inner);
            for j in 0..i {
                assert!(periodic.distance_squared(x[i], y[i], x[j], y[j]) >= 1.0);
            }
        }
    }

    #[test]
    fn a_jammed_placement_is_drawn_again_and_an_unjammed_one_is_unchanged() {
        // With 5,000 tries per cell the authors' box jams in about half the placements; find seeds
        // of both kinds.
        let periodic = PeriodicBox::new(10.0);
        let once = |seed: u64| place_cells_within(&mut ChaCha8Rng::seed_from_u64(seed), &periodic, 200, 1.0, 1.6, 5_000, 1);
        let jammed = (0..200).find(|&seed| once(seed).is_err()).expect("a seed whose first placement jams");
        let unjammed = (0..200).find(|&seed| once(seed).is_ok()).expect("a seed whose first placement succeeds");
        let (x, y) = place_cells_within(&mut ChaCha8Rng::seed_from_u64(jammed), &periodic, 200, 1.0, 1.6, 5_000, 50).expect("a later placement fits");
        assert_eq!(x.len(), 200);
        assert_valid(&periodic, &x, &y, 8.4);
        let first = once(unjammed).unwrap();
        assert_eq!(place_cells_within(&mut ChaCha8Rng::seed_from_u64(unjammed), &periodic, 200, 1.0, 1.6, 5_000, 50).unwrap(), first);
    }

    #[test]
    fn impossible_placement_reports_the_request() {
        let periodic = PeriodicBox::new(2.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // A 4×4 box holds at most 16 cells 1.0 apart (square lattice); 40 cannot fit.
        let err = place_cells_within(&mut rng, &periodic, 40, 1.0, 0.0, 10_000, 3).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("40 cells") && text.contains("[-2, 2)") && text.contains("10000 random tries, in each of 3 placements"), "{text}");
    }
}
