//! Helpers shared by the embed tests: the fixture, and independent scoring functions (sklearn's
//! trustworthiness formula, Székely's distance correlation, the adjusted Rand index), each checked
//! against a reference value or a hand calculation in the tests that use them.
#![allow(dead_code)]

use celltopo::embed::Matrix;
use serde_json::Value;

pub struct Fixture {
    pub json: Value,
    pub x: Matrix,
    pub labels: Vec<usize>,
}

pub fn fixture() -> Fixture {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/embed/blobs.json");
    let text = std::fs::read_to_string(path).expect("fixture file");
    let json: Value = serde_json::from_str(&text).expect("fixture json");
    let rows = json["rows"].as_u64().unwrap() as usize;
    let cols = json["cols"].as_u64().unwrap() as usize;
    let data: Vec<f32> = floats(&json["x"]).into_iter().map(|v| v as f32).collect();
    let labels = json["labels"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
    Fixture { x: Matrix::new(rows, cols, data).unwrap(), labels, json }
}

/// The decaying-spectrum fixture (tests/fixtures/embed/randomized.json): its JSON and its data,
/// decoded from int16 multiples of `quantum`, exactly the values sklearn saw.
pub fn randomized_fixture() -> (Value, Matrix) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/embed/randomized.json");
    let json: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("fixture file")).expect("fixture json");
    let rows = json["rows"].as_u64().unwrap() as usize;
    let cols = json["cols"].as_u64().unwrap() as usize;
    let quantum = json["quantum"].as_f64().unwrap();
    let bytes = base64_decode(json["data_int16_le_base64"].as_str().unwrap());
    let data = bytes.chunks(2).map(|b| (i16::from_le_bytes([b[0], b[1]]) as f64 * quantum) as f32).collect();
    (json, Matrix::new(rows, cols, data).unwrap())
}

/// Standard base64 (RFC 4648, with padding), for the fixture's packed data.
fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    for quad in text.as_bytes().chunks(4) {
        let used = quad.iter().take_while(|&&c| c != b'=').count();
        let bits = quad[..used].iter().fold(0u32, |acc, &c| (acc << 6) | value(c) as u32) << (6 * (4 - used));
        out.extend_from_slice(&bits.to_be_bytes()[1..used]);
    }
    out
}

pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

fn sq_dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

fn rows_f64(data: &[f64], dims: usize) -> Vec<&[f64]> {
    data.chunks(dims).collect()
}

/// sklearn.manifold.trustworthiness (Euclidean):
/// 1 - 2 / (n k (2n - 3k - 1)) Σ_i Σ_{j ∈ U_k(i)} (r(i, j) - k).
pub fn trustworthiness(x: &[f64], x_dims: usize, y: &[f64], y_dims: usize, k: usize) -> f64 {
    let xs = rows_f64(x, x_dims);
    let ys = rows_f64(y, y_dims);
    let n = xs.len();
    let mut penalty = 0.0;
    for i in 0..n {
        let mut by_x: Vec<usize> = (0..n).filter(|&j| j != i).collect();
        by_x.sort_by(|&a, &b| sq_dist(xs[i], xs[a]).total_cmp(&sq_dist(xs[i], xs[b])).then(a.cmp(&b)));
        let mut rank = vec![0usize; n];
        for (r, &j) in by_x.iter().enumerate() {
            rank[j] = r + 1;
        }
        let mut by_y: Vec<usize> = (0..n).filter(|&j| j != i).collect();
        by_y.sort_by(|&a, &b| sq_dist(ys[i], ys[a]).total_cmp(&sq_dist(ys[i], ys[b])).then(a.cmp(&b)));
        for &j in &by_y[..k] {
            if rank[j] > k {
                penalty += (rank[j] - k) as f64;
            }
        }
    }
    let (n, k) = (n as f64, k as f64);
    1.0 - penalty * 2.0 / (n * k * (2.0 * n - 3.0 * k - 1.0))
}

/// Székely's distance correlation of two point sets with the same number of rows.
pub fn distance_correlation(a: &[f64], a_dims: usize, b: &[f64], b_dims: usize) -> f64 {
    let centred = |data: &[f64], dims: usize| -> Vec<f64> {
        let rows = rows_f64(data, dims);
        let n = rows.len();
        let mut d = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                d[i * n + j] = sq_dist(rows[i], rows[j]).sqrt();
            }
        }
        let row_mean: Vec<f64> = (0..n).map(|i| d[i * n..(i + 1) * n].iter().sum::<f64>() / n as f64).collect();
        let grand = row_mean.iter().sum::<f64>() / n as f64;
        for i in 0..n {
            for j in 0..n {
                // d is symmetric, so column means equal row means.
                d[i * n + j] += grand - row_mean[i] - row_mean[j];
            }
        }
        d
    };
    let (ca, cb) = (centred(a, a_dims), centred(b, b_dims));
    let mean = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(x, y)| x * y).sum::<f64>() / p.len() as f64;
    (mean(&ca, &cb) / (mean(&ca, &ca) * mean(&cb, &cb)).sqrt()).sqrt()
}

/// Adjusted Rand index between two labelings.
pub fn adjusted_rand_index(a: &[usize], b: &[usize]) -> f64 {
    let ka = a.iter().max().unwrap() + 1;
    let kb = b.iter().max().unwrap() + 1;
    let mut table = vec![0f64; ka * kb];
    for (&x, &y) in a.iter().zip(b) {
        table[x * kb + y] += 1.0;
    }
    let c2 = |v: f64| v * (v - 1.0) / 2.0;
    let sum_cells: f64 = table.iter().map(|&v| c2(v)).sum();
    let sum_a: f64 = (0..ka).map(|i| c2(table[i * kb..(i + 1) * kb].iter().sum())).sum();
    let sum_b: f64 = (0..kb).map(|j| c2((0..ka).map(|i| table[i * kb + j]).sum())).sum();
    let expected = sum_a * sum_b / c2(a.len() as f64);
    let max = (sum_a + sum_b) / 2.0;
    (sum_cells - expected) / (max - expected)
}

/// Ward clusters (kodama) of the rows of `data`, cut into `k` clusters.
pub fn ward_labels(data: &[f32], dims: usize, k: usize) -> Vec<usize> {
    let rows: Vec<&[f32]> = data.chunks(dims).collect();
    let n = rows.len();
    let mut condensed = Vec::with_capacity(n * (n - 1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            condensed.push(rows[i].iter().zip(rows[j]).map(|(&x, &y)| ((x - y) as f64).powi(2)).sum::<f64>().sqrt());
        }
    }
    let dendrogram = kodama::linkage(&mut condensed, n, kodama::Method::Ward);
    // Replay the merges until k clusters remain, with a union-find over the 2n - 1 node ids.
    let mut parent: Vec<usize> = (0..2 * n - 1).collect();
    fn find(p: &mut [usize], mut v: usize) -> usize {
        while p[v] != v {
            p[v] = p[p[v]];
            v = p[v];
        }
        v
    }
    for (s, step) in dendrogram.steps().iter().enumerate().take(n - k) {
        let new = n + s;
        let (a, b) = (find(&mut parent, step.cluster1), find(&mut parent, step.cluster2));
        parent[a] = new;
        parent[b] = new;
    }
    let mut ids = std::collections::HashMap::new();
    (0..n)
        .map(|i| {
            let r = find(&mut parent, i);
            let next = ids.len();
            *ids.entry(r).or_insert(next)
        })
        .collect()
}

/// Structured synthetic data: `clusters` groups in a 4-d latent space, mapped nonlinearly up to
/// `features` columns with noise (a stand-in for 12 phases seen through persistence images).
pub fn synthetic(n: usize, clusters: usize, features: usize, seed: u64) -> (Matrix, Vec<usize>) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut normal = move || {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    let latent = 4;
    let centres: Vec<f64> = (0..clusters * latent).map(|_| 3.0 * normal()).collect();
    let weights: Vec<f64> = (0..latent * features).map(|_| normal() / (latent as f64).sqrt()).collect();
    let labels: Vec<usize> = (0..n).map(|i| i % clusters).collect();
    let mut data = Vec::with_capacity(n * features);
    for &c in &labels {
        let z: Vec<f64> = (0..latent).map(|d| centres[c * latent + d] + 0.5 * normal()).collect();
        for f in 0..features {
            let s: f64 = (0..latent).map(|d| z[d] * weights[d * features + f]).sum();
            data.push((s.tanh() + 0.2 * s + 0.1 * normal()) as f32);
        }
    }
    (Matrix::new(n, features, data).unwrap(), labels)
}

#[test]
fn base64_by_hand() {
    // "Man" -> "TWFu", "Ma" -> "TWE=", "M" -> "TQ==" (RFC 4648's examples).
    assert_eq!(base64_decode("TWFuTWE="), b"ManMa");
    assert_eq!(base64_decode("TQ=="), b"M");
}

#[test]
fn adjusted_rand_index_by_hand() {
    // Identical partitions up to renaming: 1. Contingency [[2,0],[1,1]] for a = (0,0,1,1),
    // b = (0,0,0,1): Σ C(n_ij,2) = 1, rows 1 + 1 = 2, cols 3 + 0 = 3, expected 2·3/6 = 1,
    // max 2.5, so ARI = (1 - 1) / (2.5 - 1) = 0.
    assert!((adjusted_rand_index(&[0, 0, 1, 1], &[1, 1, 0, 0]) - 1.0).abs() < 1e-12);
    assert!(adjusted_rand_index(&[0, 0, 1, 1], &[0, 0, 0, 1]).abs() < 1e-12);
}
