//! A dense autoencoder: encoder `input → hidden… → dims` (ReLU between layers, linear latent),
//! mirrored decoder with a linear output, trained on mean squared reconstruction error with Adam.
//!
//! Written here on faer's f32 matrix product instead of with `burn`: a framework costs minutes of
//! build time (see REPORT.md) for what is a few matrix products and Adam per layer, and a hand
//! loop is easy to keep deterministic. Initialisation and minibatch order come from one seeded
//! ChaCha stream; the products use faer's parallel matrix product, whose results do not depend on the thread count
//! (faer splits the output, not the sum), so training is bit-identical across thread counts.
//!
//! Defaults (one hidden layer of 256, 50 epochs, batches of 64, learning rate 1e-3, no early
//! stopping) were chosen by measurement on paper-sized synthetic blocks: see [`AeParams`] and
//! benches/peers/embed_ae_study.md.

use super::linalg::matmul_par;
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Autoencoder options.
///
/// The defaults come from a one-factor-at-a-time study (benches/peers/embed_ae_study.md; command
/// `RAYON_NUM_THREADS=1 cargo bench --bench embed_ae_study`) on synthetic persistence-image-like
/// blocks of the paper's size, 1,536 rows × 20,000 (H1 image) and × 200 (H0) features, 12
/// clusters, scored by Ward accuracy on the 20-d codes:
/// - on the H1 block the number of epochs matters, then plateaus: 0.61 after 25 epochs, 0.70
///   after 50, 100 and 200 (one seed; PCA-20: 0.55); over seeds 0–2, 50 epochs give 0.665 on
///   average (0.698, 0.675, 0.622);
/// - batch 32 looked as good after 25 epochs on seed 0 (0.695, half the cost), but not over seeds
///   0–2 (mean 0.618), so it was not adopted;
/// - on the H0 block, no factor moved accuracy beyond the seed-to-seed spread (0.49–0.55 for
///   every setting, PCA 0.51; 50 epochs: 0.519 over three seeds), and longer training did not
///   help (200 epochs: 0.49);
/// - hidden 64 or 512 were within the noise of 256 (512 at 2× the cost), learning rates 3e-4/3e-3 were
///   within the noise, and early stopping (10 % held out, patience 10) stopped H0 after 61–78
///   epochs at the same accuracy and did not stop H1 within 50.
///
/// Hence 50 epochs (before the study: 100; the same accuracy at half the time), the rest as before.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeParams {
    /// Hidden layer widths of the encoder, input side first (default `[256]`); the decoder mirrors them.
    pub hidden: Vec<usize>,
    /// Passes over the training rows (default 50).
    pub epochs: usize,
    /// Rows per Adam step (default 64).
    pub batch_size: usize,
    /// Adam step size (default 1e-3; β1 0.9, β2 0.999, ε 1e-8 as in PyTorch).
    pub learning_rate: f64,
    /// Share of rows held out for early stopping (default 0: off, train on all rows). In (0, 0.5]
    /// the held-out loss is tracked and training stops after `patience` epochs without improvement,
    /// keeping the best weights.
    pub validation_fraction: f64,
    /// Epochs without held-out improvement before stopping (default 10).
    pub patience: usize,
}

impl Default for AeParams {
    fn default() -> Self {
        Self { hidden: vec![256], epochs: 50, batch_size: 64, learning_rate: 1e-3, validation_fraction: 0.0, patience: 10 }
    }
}

const BETA1: f32 = 0.9;
const BETA2: f32 = 0.999;
const ADAM_EPS: f32 = 1e-8;

/// One dense layer `y = x W^T + b` with its Adam moments.
struct Layer {
    weight: Mat<f32>, // out × in
    bias: Vec<f32>,
    relu: bool,
    m_w: Mat<f32>,
    v_w: Mat<f32>,
    m_b: Vec<f32>,
    v_b: Vec<f32>,
}

impl Layer {
    /// PyTorch's default `nn.Linear` initialisation: U(-1/√in, 1/√in) for weights and biases.
    fn new(inputs: usize, outputs: usize, relu: bool, rng: &mut ChaCha8Rng) -> Self {
        let bound = 1.0 / (inputs as f32).sqrt();
        let weight = Mat::from_fn(outputs, inputs, |_, _| rng.random_range(-bound..bound));
        let bias = (0..outputs).map(|_| rng.random_range(-bound..bound)).collect();
        Self { weight, bias, relu, m_w: Mat::zeros(outputs, inputs), v_w: Mat::zeros(outputs, inputs), m_b: vec![0.0; outputs], v_b: vec![0.0; outputs] }
    }

    fn forward(&self, input: &Mat<f32>) -> Mat<f32> {
        let mut out = Mat::<f32>::zeros(input.nrows(), self.weight.nrows());
        matmul(out.as_mut(), Accum::Replace, input.as_ref(), self.weight.transpose(), 1.0, matmul_par());
        for (j, &b) in self.bias.iter().enumerate() {
            for v in out.col_as_slice_mut(j) {
                *v = if self.relu { (*v + b).max(0.0) } else { *v + b };
            }
        }
        out
    }
}

/// Weights and biases of every layer, kept for the best held-out epoch.
type Weights = Vec<(Mat<f32>, Vec<f32>)>;

/// The latent codes after a given number of epochs: (epochs, rows × dims row-major codes).
pub type Snapshot = (usize, Vec<f32>);

struct Network {
    layers: Vec<Layer>,
    latent_layer: usize,
    steps: i32,
}

impl Network {
    /// Activations of every layer, input first.
    fn forward_all(&self, input: Mat<f32>) -> Vec<Mat<f32>> {
        let mut acts = vec![input];
        for layer in &self.layers {
            let next = layer.forward(acts.last().expect("input is there"));
            acts.push(next);
        }
        acts
    }

    fn encode(&self, input: Mat<f32>) -> Mat<f32> {
        let mut a = input;
        for layer in &self.layers[..=self.latent_layer] {
            a = layer.forward(&a);
        }
        a
    }

    /// Latent codes of every row of `x`, rows × dims row-major.
    fn encode_all(&self, x: &Matrix, dims: usize, batch_size: usize) -> Vec<f32> {
        let all: Vec<usize> = (0..x.rows).collect();
        let mut data = Vec::with_capacity(x.rows * dims);
        for chunk in all.chunks(batch_size.max(256)) {
            let codes = self.encode(gather(x, chunk));
            for i in 0..codes.nrows() {
                data.extend((0..dims).map(|k| codes[(i, k)]));
            }
        }
        data
    }

    /// One Adam step on a batch; returns the batch's mean squared error.
    fn train_step(&mut self, batch: Mat<f32>, lr: f32) -> f64 {
        let acts = self.forward_all(batch);
        let (rows, cols) = (acts[0].nrows(), acts[0].ncols());
        let output = acts.last().expect("output is there");
        let scale = 2.0 / (rows * cols) as f32;
        let mut sse = 0.0f64;
        let mut grad = Mat::<f32>::zeros(rows, cols);
        for j in 0..cols {
            for ((g, &o), &x) in grad.col_as_slice_mut(j).iter_mut().zip(output.col_as_slice(j)).zip(acts[0].col_as_slice(j)) {
                let d = o - x;
                sse += (d as f64) * (d as f64);
                *g = scale * d;
            }
        }
        self.steps += 1;
        let bias1 = 1.0 - BETA1.powi(self.steps);
        let bias2 = 1.0 - BETA2.powi(self.steps);
        for l in (0..self.layers.len()).rev() {
            let layer = &mut self.layers[l];
            if layer.relu {
                // Output > 0 exactly where the pre-activation was, so the ReLU mask comes from it.
                for j in 0..grad.ncols() {
                    for (g, &a) in grad.col_as_slice_mut(j).iter_mut().zip(acts[l + 1].col_as_slice(j)) {
                        if a <= 0.0 {
                            *g = 0.0;
                        }
                    }
                }
            }
            let mut grad_w = Mat::<f32>::zeros(layer.weight.nrows(), layer.weight.ncols());
            matmul(grad_w.as_mut(), Accum::Replace, grad.transpose(), acts[l].as_ref(), 1.0, matmul_par());
            let grad_b: Vec<f32> = (0..grad.ncols()).map(|j| grad.col_as_slice(j).iter().sum()).collect();
            // The input layer's input gradient is never used.
            let grad_in = (l > 0).then(|| {
                let mut g = Mat::<f32>::zeros(grad.nrows(), layer.weight.ncols());
                matmul(g.as_mut(), Accum::Replace, grad.as_ref(), layer.weight.as_ref(), 1.0, matmul_par());
                g
            });
            let adam = |p: &mut f32, m: &mut f32, v: &mut f32, g: f32| {
                *m = BETA1 * *m + (1.0 - BETA1) * g;
                *v = BETA2 * *v + (1.0 - BETA2) * g * g;
                *p -= lr * (*m / bias1) / ((*v / bias2).sqrt() + ADAM_EPS);
            };
            for j in 0..layer.weight.ncols() {
                let (w, m, v) = (layer.weight.col_as_slice_mut(j), layer.m_w.col_as_slice_mut(j), layer.v_w.col_as_slice_mut(j));
                for (((p, m), v), &g) in w.iter_mut().zip(m).zip(v).zip(grad_w.col_as_slice(j)) {
                    adam(p, m, v, g);
                }
            }
            for (k, &g) in grad_b.iter().enumerate() {
                adam(&mut layer.bias[k], &mut layer.m_b[k], &mut layer.v_b[k], g);
            }
            if let Some(g) = grad_in {
                grad = g;
            }
        }
        sse / (rows * cols) as f64
    }

    /// Mean squared reconstruction error over `rows` of `x`, in batches.
    fn loss(&self, x: &Matrix, rows: &[usize], batch_size: usize) -> f64 {
        let mut sse = 0.0f64;
        for chunk in rows.chunks(batch_size) {
            let acts = self.forward_all(gather(x, chunk));
            let (input, output) = (&acts[0], acts.last().expect("output is there"));
            for j in 0..input.ncols() {
                sse += input.col_as_slice(j).iter().zip(output.col_as_slice(j)).map(|(&a, &b)| ((b - a) as f64).powi(2)).sum::<f64>();
            }
        }
        sse / (rows.len() * x.cols) as f64
    }

    /// Snapshot of the weights and biases, for restoring the best epoch.
    fn parameters(&self) -> Weights {
        self.layers.iter().map(|l| (l.weight.clone(), l.bias.clone())).collect()
    }
}

/// Rows `rows` of `x` as a batch matrix.
fn gather(x: &Matrix, rows: &[usize]) -> Mat<f32> {
    Mat::from_fn(rows.len(), x.cols, |i, j| x.data[rows[i] * x.cols + j])
}

fn check_params(p: &AeParams, n: usize) -> Result<(), EmbedError> {
    if let Some(&w) = p.hidden.iter().find(|&&w| w == 0) {
        return Err(invalid("hidden", w, "widths ≥ 1"));
    }
    if p.epochs == 0 {
        return Err(invalid("epochs", 0, "≥ 1"));
    }
    if p.batch_size == 0 {
        return Err(invalid("batch_size", 0, "≥ 1"));
    }
    if !(p.learning_rate > 0.0 && p.learning_rate.is_finite()) {
        return Err(invalid("learning_rate", p.learning_rate, "> 0"));
    }
    if !(0.0..=0.5).contains(&p.validation_fraction) {
        return Err(invalid("validation_fraction", p.validation_fraction, "[0, 0.5]"));
    }
    let held_out = (p.validation_fraction * n as f64).round() as usize;
    if p.validation_fraction > 0.0 && (held_out == 0 || held_out == n) {
        return Err(invalid("validation_fraction", p.validation_fraction, format!("a share that leaves ≥ 1 row on each side of {n} rows")));
    }
    Ok(())
}

/// Trains an autoencoder on `x` and returns the `dims`-d latent codes of all rows. `info` holds the
/// architecture, the per-epoch training (and held-out) loss, and the epoch whose weights were kept.
pub fn autoencoder(x: &Matrix, dims: usize, params: &AeParams, seed: u64) -> Result<Embedding, EmbedError> {
    autoencoder_with_snapshots(x, dims, params, seed, &[]).map(|(embedding, _)| embedding)
}

/// Like [`autoencoder`], and also returns the latent codes of all rows (rows × dims, row-major)
/// after each epoch count in `snapshot_epochs` that training reaches, in the order reached. The
/// snapshots cost one forward pass each, so one long run shows the effect of the epoch budget
/// (benches/embed_ae_study.rs); training itself is unchanged by them. Without early stopping, the
/// run with `epochs = e` returns exactly the snapshot at `e` of a longer run (there is no
/// epoch-dependent schedule); with it, the result holds the best held-out weights instead.
pub fn autoencoder_with_snapshots(
    x: &Matrix,
    dims: usize,
    params: &AeParams,
    seed: u64,
    snapshot_epochs: &[usize],
) -> Result<(Embedding, Vec<Snapshot>), EmbedError> {
    x.validate()?;
    let n = x.rows;
    check_params(params, n)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);

    let mut widths = vec![x.cols];
    widths.extend(&params.hidden);
    widths.push(dims);
    widths.extend(params.hidden.iter().rev());
    widths.push(x.cols);
    let last = widths.len() - 2;
    let latent_layer = params.hidden.len();
    let layers = (0..=last).map(|l| Layer::new(widths[l], widths[l + 1], l != latent_layer && l != last, &mut rng)).collect();
    let mut net = Network { layers, latent_layer, steps: 0 };

    let mut order: Vec<usize> = (0..n).collect();
    let held_out = (params.validation_fraction * n as f64).round() as usize;
    let validation: Vec<usize> = if held_out > 0 {
        order.shuffle(&mut rng);
        let v = order.split_off(n - held_out);
        order.sort_unstable();
        v
    } else {
        Vec::new()
    };

    let lr = params.learning_rate as f32;
    let mut train_curve = Vec::with_capacity(params.epochs);
    let mut validation_curve = Vec::new();
    let mut best: Option<(f64, usize, Weights)> = None;
    let mut snapshots = Vec::new();
    for epoch in 0..params.epochs {
        order.shuffle(&mut rng);
        let mut weighted = 0.0;
        for chunk in order.chunks(params.batch_size) {
            weighted += net.train_step(gather(x, chunk), lr) * chunk.len() as f64;
        }
        train_curve.push(weighted / order.len() as f64);
        if snapshot_epochs.contains(&(epoch + 1)) {
            snapshots.push((epoch + 1, net.encode_all(x, dims, params.batch_size)));
        }
        if !validation.is_empty() {
            let loss = net.loss(x, &validation, params.batch_size);
            validation_curve.push(loss);
            match &best {
                Some((b, _, _)) if loss >= *b => {}
                _ => best = Some((loss, epoch, net.parameters())),
            }
            if let Some((_, best_epoch, _)) = &best
                && epoch - best_epoch >= params.patience
            {
                break;
            }
        }
    }
    let kept_epoch = match best {
        Some((_, epoch, weights)) => {
            for (layer, (w, b)) in net.layers.iter_mut().zip(weights) {
                layer.weight = w;
                layer.bias = b;
            }
            epoch
        }
        None => train_curve.len() - 1,
    };

    let data = net.encode_all(x, dims, params.batch_size);
    let embedding = Embedding {
        rows: n,
        dims,
        data,
        info: serde_json::json!({
            "layer_widths": widths,
            "epochs_run": train_curve.len(),
            "kept_epoch": kept_epoch,
            "train_loss": train_curve,
            "validation_loss": validation_curve,
        }),
    };
    Ok((embedding, snapshots))
}
