//! Flat clusters from a dendrogram, `fcluster(Z, k, criterion="maxclust")`.
//!
//! Written after scipy's `cluster_maxclust_monocrit` / `cluster_monocrit`
//! (`scipy/cluster/_hierarchy.pyx`, scipy 1.17) because the cluster numbering of
//! `fcluster` (depth-first, left child first) is part of what callers compare
//! against, and no crate reproduces it.

use super::{ClusterError, Linkage};

/// Flat cluster labels `1..=m` (one per point, in input order) for at most `k`
/// clusters, exactly as `scipy.cluster.hierarchy.fcluster(Z, k, criterion="maxclust")`.
///
/// The cut is the smallest merge height `h` (a "max distance" of some subtree) for
/// which cutting at `h` leaves at most `k` clusters. With tied heights this can be
/// fewer than `k` clusters (`m < k`): all merges at height `h` are applied together.
/// `k >= n` gives every point its own cluster, numbered in input order.
pub fn cut_maxclust(linkage: &Linkage, k: usize) -> Result<Vec<u32>, ClusterError> {
    if k == 0 {
        return Err(ClusterError::ZeroClusters);
    }
    let children = validate_linkage(linkage)?;
    let n = linkage.n_points();
    if k >= n {
        return Ok((1..=n as u32).collect());
    }
    let max_height = max_height_per_subtree(linkage, &children);

    // Binary search over thresholds MC[i]; lower = -1 stands for "-infinity"
    // and upper = n - 1 for "+infinity" (one cluster), as in scipy.
    let (mut lower, mut upper) = (-1isize, n as isize - 1);
    while upper - lower > 1 {
        let middle = (lower + upper) >> 1;
        if exceeds_cluster_count(&children, &max_height, n, max_height[middle as usize], k) {
            lower = middle;
        } else {
            upper = middle;
        }
    }
    Ok(label_flat_clusters(&children, &max_height, n, max_height[upper as usize]))
}

/// Checks the linkage as scipy's `is_valid_linkage` does (integer ids that refer
/// to points or to earlier merges, each used once, consistent sizes, heights that
/// are not negative) and returns the child ids of each merge.
fn validate_linkage(linkage: &Linkage) -> Result<Vec<[usize; 2]>, ClusterError> {
    let merges = &linkage.merges;
    if merges.is_empty() {
        return Err(ClusterError::InvalidLinkage { merge: 0, reason: "no merges; a linkage needs at least 2 points".to_string() });
    }
    let n = linkage.n_points();
    let mut used = vec![false; 2 * n - 1];
    let mut sizes = vec![1usize; 2 * n - 1];
    let mut children = Vec::with_capacity(merges.len());
    for (i, &[a, b, height, size]) in merges.iter().enumerate() {
        let invalid = |reason: String| ClusterError::InvalidLinkage { merge: i, reason };
        let mut ids = [0usize; 2];
        for (slot, value) in ids.iter_mut().zip([a, b]) {
            if !(value >= 0.0 && value.fract() == 0.0 && value < (n + i) as f64) {
                return Err(invalid(format!("child id {value} must be an integer in [0, {}) (points or earlier merges)", n + i)));
            }
            *slot = value as usize;
            if used[*slot] {
                return Err(invalid(format!("child id {value} is merged a second time")));
            }
            used[*slot] = true;
        }
        if ids[0] == ids[1] {
            return Err(invalid(format!("both children are {a}")));
        }
        if height.is_nan() || height < 0.0 {
            return Err(invalid(format!("height {height} must be a non-negative number")));
        }
        sizes[n + i] = sizes[ids[0]] + sizes[ids[1]];
        if size != sizes[n + i] as f64 {
            return Err(invalid(format!("size {size} differs from the {} points of its children", sizes[n + i])));
        }
        children.push(ids);
    }
    Ok(children)
}

/// For each merge, the largest height in its subtree (scipy's
/// `get_max_dist_for_each_cluster`). Children always precede parents.
fn max_height_per_subtree(linkage: &Linkage, children: &[[usize; 2]]) -> Vec<f64> {
    let n = linkage.n_points();
    let mut max_height: Vec<f64> = Vec::with_capacity(children.len());
    for (merge, ids) in linkage.merges.iter().zip(children) {
        let mut highest = merge[2];
        for &child in ids {
            if child >= n && max_height[child - n] > highest {
                highest = max_height[child - n];
            }
        }
        max_height.push(highest);
    }
    max_height
}

/// Whether cutting at `threshold` leaves more than `max_clusters` clusters
/// (the depth-first count of scipy, which stops as soon as the count is exceeded).
fn exceeds_cluster_count(children: &[[usize; 2]], max_height: &[f64], n: usize, threshold: f64, max_clusters: usize) -> bool {
    let mut visited = vec![false; 2 * n - 1];
    let mut stack = vec![2 * n - 2];
    let mut count = 0usize;
    while let Some(&node) = stack.last() {
        let merge = node - n;
        let [left, right] = children[merge];
        if max_height[merge] <= threshold {
            // The whole subtree is one cluster.
            count += 1;
            if count > max_clusters {
                return true;
            }
            stack.pop();
            visited[left] = true;
            visited[right] = true;
            continue;
        }
        let mut descended = false;
        for child in [left, right] {
            if visited[child] {
                continue;
            }
            visited[child] = true;
            if child >= n {
                stack.push(child);
                descended = true;
                break;
            }
            count += 1; // a point on its own
            if count > max_clusters {
                return true;
            }
        }
        if !descended {
            stack.pop();
        }
    }
    false
}

/// scipy's `cluster_monocrit`: depth-first from the root, left child first; every
/// maximal subtree whose max height is `<= cutoff` becomes one cluster, every point
/// outside such a subtree its own cluster, numbered 1, 2, … in visiting order.
fn label_flat_clusters(children: &[[usize; 2]], max_height: &[f64], n: usize, cutoff: f64) -> Vec<u32> {
    let mut labels = vec![0u32; n];
    let mut visited = vec![false; 2 * n - 1];
    let mut stack = vec![2 * n - 2];
    let mut cluster_count = 0u32;
    let mut leader: Option<usize> = None;
    while let Some(&node) = stack.last() {
        let merge = node - n;
        let [left, right] = children[merge];
        if leader.is_none() && max_height[merge] <= cutoff {
            leader = Some(merge);
            cluster_count += 1;
        }
        if left >= n && !visited[left] {
            visited[left] = true;
            stack.push(left);
            continue;
        }
        if right >= n && !visited[right] {
            visited[right] = true;
            stack.push(right);
            continue;
        }
        for point in [left, right] {
            if point < n {
                if leader.is_none() {
                    cluster_count += 1;
                }
                labels[point] = cluster_count;
            }
        }
        if leader == Some(merge) {
            leader = None;
        }
        stack.pop();
    }
    labels
}
