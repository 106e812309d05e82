//! H0 of a planar cloud from its Delaunay triangulation.
//!
//! The Euclidean minimum spanning tree is a subgraph of the Delaunay triangulation, and the
//! minimum spanning forest of the edges within a threshold is the part of that tree within it
//! (Kruskal takes the same edges in the same order). H0 of the Rips filtration is exactly that
//! forest: every vertex born at 0, one bar ending at each tree edge's length, one infinite bar per
//! component left at the threshold. So Kruskal over the triangulation's ≤ 3n edges gives the
//! dense engine's diagram, bar for bar, from O(n log n) work and O(n) memory where the dense
//! engine lists every pair within the threshold (≈ n²·πt²/(2·area)).
//!
//! Exact duplicates are one vertex of the triangulation; they merge at length 0, a bar the
//! diagram drops, so only the distinct positions are triangulated. Lengths are computed by the
//! same formula as the dense engine's ([`Metric::distance`]), so deaths agree bit for bit. The
//! triangulation is spade's (exact orientation and in-circle predicates, so near-collinear and
//! cocircular points give a valid triangulation); for all-collinear clouds it returns the path
//! along the line, which is again the tree.

use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

use super::h0::DisjointSets;
use super::{Metric, PersistencePair, TopologyError};

/// A distinct position and the index of the first input point there.
struct Site {
    position: Point2<f64>,
    index: u32,
}

impl HasPosition for Site {
    type Scalar = f64;

    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// The H0 pairs of the Rips filtration of `points` up to `threshold` (Euclidean), from the
/// minimum spanning forest of their Delaunay triangulation; the same multiset of bars as
/// [`super::h0::zero_dimensional`] over every edge within the threshold.
///
/// # Errors
/// [`TopologyError::PlanarCoordinate`] for a coordinate spade cannot triangulate (a magnitude
/// outside its supported range, such as 1e-60 or 1e30); the dense engine takes those.
pub(crate) fn zero_dimensional(points: &[[f64; 2]], threshold: f64) -> Result<Vec<PersistencePair>, TopologyError> {
    // Step 1: one site per distinct position (duplicates merge at 0 and leave no bar).
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    order.sort_unstable_by(|&a, &b| {
        let (p, q) = (points[a as usize], points[b as usize]);
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])).then(a.cmp(&b))
    });
    order.dedup_by(|later, first| points[*later as usize] == points[*first as usize]);
    let sites: Vec<Site> = order.iter().map(|&i| Site { position: Point2::new(points[i as usize][0], points[i as usize][1]), index: i }).collect();
    for site in &sites {
        spade::validate_vertex(site).map_err(|_| {
            let [x, y] = points[site.index as usize];
            TopologyError::PlanarCoordinate { index: site.index as usize, x, y }
        })?;
    }
    let n_sites = sites.len();

    // Step 2: the triangulation's edges within the threshold, in the filtration order of the
    // dense engine (length, then the lower and higher input index).
    // bulk_load fails only on a vertex that validate_vertex refuses (its documentation).
    let triangulation: DelaunayTriangulation<Site> = DelaunayTriangulation::bulk_load(sites).expect("every site validated above");
    let mut edges: Vec<(u64, u32, u32, u32, u32)> = triangulation
        .undirected_edges()
        .filter_map(|edge| {
            let [a, b] = edge.vertices();
            let (pa, pb) = (a.data().index, b.data().index);
            let d = Metric::Euclidean.distance(points[pa as usize], points[pb as usize]);
            (d <= threshold).then(|| (d.to_bits(), pa.min(pb), pa.max(pb), a.fix().index() as u32, b.fix().index() as u32))
        })
        .collect();
    edges.sort_unstable();

    // Step 3: Kruskal over them, on the triangulation's vertex numbering.
    let mut sets = DisjointSets::new(n_sites);
    let mut components = n_sites;
    let mut pairs = Vec::new();
    for &(length, _, _, a, b) in &edges {
        if components == 1 {
            break;
        }
        if sets.union(a, b) {
            components -= 1;
            // Distinct positions can still be at distance 0 when dx² underflows; the dense
            // engine drops those bars too.
            let death = f64::from_bits(length);
            if death > 0.0 {
                pairs.push(PersistencePair { dim: 0, birth: 0.0, death });
            }
        }
    }
    pairs.extend((0..components).map(|_| PersistencePair { dim: 0, birth: 0.0, death: f64::INFINITY }));
    Ok(pairs)
}
