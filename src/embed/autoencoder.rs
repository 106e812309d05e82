//! A dense autoencoder: encoder `input → hidden… → dims` (ReLU between layers, linear latent),
//! mirrored decoder with a linear output, trained on mean squared reconstruction error with Adam.
//!
//! Written here on faer's f32 matrix product instead of with `burn`: a framework costs minutes of
//! build time (see REPORT.md) for what is a few matrix products and Adam per layer, and a hand
//! loop is easy to keep deterministic. Initialisation and minibatch order come from one seeded
//! ChaCha stream; the products use faer's parallel matrix product, whose results do not depend on
//! the thread count (faer splits the output, not the sum), and the elementwise passes (Adam, the
//! ReLU masks, the gradients) split their slices among threads, every sum staying inside one
//! column, so training is bit-identical across thread counts.
//!
//! Speed (benches/embed_ae_throughput.rs, BENCHMARKS.md): on the paper's largest block the
//! matrix products and Adam's sweep over the two 256 × cols weight matrices are the whole cost,
//! so the weights, moments and gradients live in flat column-major buffers that the Adam pass
//! streams once per step, compiled for AVX-512/AVX2 where the CPU has them, and the weight
//! gradients are written into buffers kept from step to step.
//!
//! Defaults (one hidden layer of 256, 50 epochs, batches of 64, learning rate 1e-3, no early
//! stopping) were chosen by measurement on paper-sized synthetic blocks: see [`AeParams`] and
//! benches/peers/embed_ae_study.md.

use super::linalg::matmul_par;
use super::{EmbedError, Embedding, Matrix, invalid};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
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

/// Elements per rayon task in the elementwise passes: large enough that scheduling costs nothing
/// next to the memory traffic, small enough that two threads share a 256-wide layer evenly.
const ELEMENTWISE_CHUNK: usize = 1 << 14;

/// A column-major `rows × cols` matrix in one contiguous buffer, so that the elementwise passes
/// (Adam, masks, gradients) run over plain slices and the products see it through faer views.
#[derive(Clone)]
struct Dense {
    rows: usize,
    cols: usize,
    data: Vec<f32>,
}

impl Dense {
    fn zeros(rows: usize, cols: usize) -> Self {
        Self { rows, cols, data: vec![0.0; rows * cols] }
    }

    fn view(&self) -> MatRef<'_, f32> {
        MatRef::from_column_major_slice(&self.data, self.rows, self.cols)
    }

    fn view_mut(&mut self) -> MatMut<'_, f32> {
        MatMut::from_column_major_slice_mut(&mut self.data, self.rows, self.cols)
    }

    /// Column `j`, contiguous.
    fn col(&self, j: usize) -> &[f32] {
        &self.data[j * self.rows..(j + 1) * self.rows]
    }
}

/// Adam's first and second moments of one parameter array.
struct Moments {
    first: Vec<f32>,
    second: Vec<f32>,
}

impl Moments {
    fn zeros(len: usize) -> Self {
        Self { first: vec![0.0; len], second: vec![0.0; len] }
    }
}

/// Adam's step constants, bias corrections folded in as PyTorch's `torch.optim.Adam` does
/// (`step_size = lr / (1 − β1ᵗ)`, denominator `√v / √(1 − β2ᵗ) + ε`; a multiplication by the
/// inverse square root here instead of its division).
#[derive(Clone, Copy)]
struct AdamStep {
    step_size: f32,
    inv_sqrt_bias2: f32,
}

impl AdamStep {
    fn new(learning_rate: f32, step: i32) -> Self {
        let bias1 = 1.0 - BETA1.powi(step);
        let bias2 = 1.0 - BETA2.powi(step);
        Self { step_size: learning_rate / bias1, inv_sqrt_bias2: 1.0 / bias2.sqrt() }
    }

    /// Updates `params` and their moments from `grads`, in parallel chunks. Elementwise, so the
    /// result does not depend on the thread count or on the instruction set chosen.
    fn apply(self, params: &mut [f32], moments: &mut Moments, grads: &[f32]) {
        params
            .par_chunks_mut(ELEMENTWISE_CHUNK)
            .zip(moments.first.par_chunks_mut(ELEMENTWISE_CHUNK))
            .zip(moments.second.par_chunks_mut(ELEMENTWISE_CHUNK))
            .zip(grads.par_chunks(ELEMENTWISE_CHUNK))
            .for_each(|(((p, m), v), g)| self.apply_chunk(p, m, v, g));
    }

    /// One chunk, on the widest instruction set the CPU has. The loop is written once and
    /// compiled per instruction set; it has no reductions and Rust never contracts `a * b + c`
    /// into a fused multiply-add, so every width computes the same bits (tested).
    fn apply_chunk(self, p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F, detected just above.
                return unsafe { self.apply_avx512(p, m, v, g) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, detected just above.
                return unsafe { self.apply_avx2(p, m, v, g) };
            }
        }
        self.apply_portable(p, m, v, g)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn apply_avx512(self, p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32]) {
        self.apply_portable(p, m, v, g)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn apply_avx2(self, p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32]) {
        self.apply_portable(p, m, v, g)
    }

    #[inline(always)]
    fn apply_portable(self, p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32]) {
        for (((p, m), v), &g) in p.iter_mut().zip(m).zip(v).zip(g) {
            *m = BETA1 * *m + (1.0 - BETA1) * g;
            *v = BETA2 * *v + (1.0 - BETA2) * (g * g);
            *p -= self.step_size * *m / (v.sqrt() * self.inv_sqrt_bias2 + ADAM_EPS);
        }
    }
}

/// Partial sums kept side by side in the reductions below, so that they vectorise; the order of
/// the additions is fixed by the code, not by the instruction set.
const SUM_LANES: usize = 16;

/// Σ xs, in [`SUM_LANES`] interleaved partial sums.
fn lane_sum(xs: &[f32]) -> f32 {
    let (chunks, rest) = xs.as_chunks::<SUM_LANES>();
    let mut partial = [0.0f32; SUM_LANES];
    for chunk in chunks {
        for (s, &x) in partial.iter_mut().zip(chunk) {
            *s += x;
        }
    }
    partial.iter().sum::<f32>() + rest.iter().sum::<f32>()
}

/// Σ (output − input)² over one column, in f64, in [`SUM_LANES`] interleaved partial sums; with
/// `grad`, also writes `scale · (output − input)` into it.
fn column_squared_error(output: &[f32], input: &[f32], scale: f32, grad: Option<&mut [f32]>) -> f64 {
    let mut partial = [0.0f64; SUM_LANES];
    let mut add = |k: usize, d: f32| partial[k % SUM_LANES] += (d as f64) * (d as f64);
    match grad {
        Some(grad) => {
            for (k, ((g, &o), &x)) in grad.iter_mut().zip(output).zip(input).enumerate() {
                let d = o - x;
                *g = scale * d;
                add(k, d);
            }
        }
        None => {
            for (k, (&o, &x)) in output.iter().zip(input).enumerate() {
                add(k, o - x);
            }
        }
    }
    partial.iter().sum()
}

/// One dense layer `y = x W^T + b` with its Adam moments and its gradient buffer.
struct Layer {
    weight: Dense, // out × in
    bias: Vec<f32>,
    relu: bool,
    weight_moments: Moments,
    bias_moments: Moments,
    /// The weight gradient of the last step (kept so that a step does not allocate it).
    weight_grad: Dense,
}

impl Layer {
    /// PyTorch's default `nn.Linear` initialisation: U(-1/√in, 1/√in) for weights and biases.
    fn new(inputs: usize, outputs: usize, relu: bool, rng: &mut ChaCha8Rng) -> Self {
        let bound = 1.0 / (inputs as f32).sqrt();
        // Drawn in column-major order, as faer's `Mat::from_fn` did before the buffers became
        // plain vectors, so that a seed's initial weights are unchanged.
        let data = (0..outputs * inputs).map(|_| rng.random_range(-bound..bound)).collect();
        let weight = Dense { rows: outputs, cols: inputs, data };
        let bias = (0..outputs).map(|_| rng.random_range(-bound..bound)).collect();
        Self {
            weight,
            bias,
            relu,
            weight_moments: Moments::zeros(outputs * inputs),
            bias_moments: Moments::zeros(outputs),
            weight_grad: Dense::zeros(outputs, inputs),
        }
    }

    fn forward(&self, input: &Dense) -> Dense {
        let mut out = Dense::zeros(input.rows, self.weight.rows);
        matmul(out.view_mut(), Accum::Replace, input.view(), self.weight.view().transpose(), 1.0, matmul_par());
        let relu = self.relu;
        out.data.par_chunks_mut(input.rows).zip(&self.bias).for_each(|(column, &b)| {
            for v in column {
                *v = if relu { (*v + b).max(0.0) } else { *v + b };
            }
        });
        out
    }
}
/// Weights and biases of every layer, kept for the best held-out epoch.
type Weights = Vec<(Vec<f32>, Vec<f32>)>;

/// The latent codes after a given number of epochs: (epochs, rows × dims row-major codes).
pub type Snapshot = (usize, Vec<f32>);

struct Network {
    layers: Vec<Layer>,
    latent_layer: usize,
    steps: i32,
}

impl Network {
    /// Activations of every layer, input first.
    fn forward_all(&self, input: Dense) -> Vec<Dense> {
        let mut acts = vec![input];
        for layer in &self.layers {
            let next = layer.forward(acts.last().expect("input is there"));
            acts.push(next);
        }
        acts
    }

    fn encode(&self, input: Dense) -> Dense {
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
            for i in 0..codes.rows {
                data.extend((0..dims).map(|k| codes.data[k * codes.rows + i]));
            }
        }
        data
    }

    /// One Adam step on a batch; returns the batch's mean squared error.
    fn train_step(&mut self, batch: Dense, learning_rate: f32) -> f64 {
        let acts = self.forward_all(batch);
        let (rows, cols) = (acts[0].rows, acts[0].cols);
        let output = acts.last().expect("output is there");
        let scale = 2.0 / (rows * cols) as f32;
        let mut grad = Dense::zeros(rows, cols);
        // Per column, then summed in column order: the same bits for any thread count.
        let column_errors: Vec<f64> =
            grad.data.par_chunks_mut(rows).enumerate().map(|(j, g)| column_squared_error(output.col(j), acts[0].col(j), scale, Some(g))).collect();
        let sse: f64 = column_errors.iter().sum();
        self.steps += 1;
        let adam = AdamStep::new(learning_rate, self.steps);
        for l in (0..self.layers.len()).rev() {
            let layer = &mut self.layers[l];
            if layer.relu {
                // Output > 0 exactly where the pre-activation was, so the ReLU mask comes from it.
                grad.data.par_chunks_mut(ELEMENTWISE_CHUNK).zip(acts[l + 1].data.par_chunks(ELEMENTWISE_CHUNK)).for_each(|(g, a)| {
                    for (g, &a) in g.iter_mut().zip(a) {
                        if a <= 0.0 {
                            *g = 0.0;
                        }
                    }
                });
            }
            matmul(layer.weight_grad.view_mut(), Accum::Replace, grad.view().transpose(), acts[l].view(), 1.0, matmul_par());
            let bias_grad: Vec<f32> = grad.data.par_chunks(rows).map(lane_sum).collect();
            // The input layer's input gradient is never used.
            let grad_in = (l > 0).then(|| {
                let mut g = Dense::zeros(rows, layer.weight.cols);
                matmul(g.view_mut(), Accum::Replace, grad.view(), layer.weight.view(), 1.0, matmul_par());
                g
            });
            adam.apply(&mut layer.weight.data, &mut layer.weight_moments, &layer.weight_grad.data);
            adam.apply(&mut layer.bias, &mut layer.bias_moments, &bias_grad);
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
            sse += (0..input.cols).map(|j| column_squared_error(output.col(j), input.col(j), 0.0, None)).sum::<f64>();
        }
        sse / (rows.len() * x.cols) as f64
    }

    /// Snapshot of the weights and biases, for restoring the best epoch.
    fn parameters(&self) -> Weights {
        self.layers.iter().map(|l| (l.weight.data.clone(), l.bias.clone())).collect()
    }
}

/// Rows `rows` of `x` as a column-major batch, filled a column range per rayon task.
fn gather(x: &Matrix, rows: &[usize]) -> Dense {
    let mut batch = Dense::zeros(rows.len(), x.cols);
    batch.data.par_chunks_mut(rows.len()).enumerate().for_each(|(j, column)| {
        for (v, &r) in column.iter_mut().zip(rows) {
            *v = x.data[r * x.cols + j];
        }
    });
    batch
}

pub(super) fn check_params(p: &AeParams, n: usize) -> Result<(), EmbedError> {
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
                layer.weight.data = w;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Each wide Adam update (AVX-512, AVX2) gives the portable loop's bits, including on a
    /// length that leaves a remainder for every vector width. Each path is called directly, so
    /// AVX2 is compared on a CPU that also has AVX-512; a path this CPU lacks is never dispatched
    /// here, but an x86-64 CPU without even AVX2 fails the test rather than compare nothing.
    #[test]
    fn adam_update_is_the_same_on_every_instruction_set() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let len = 1000 + 13;
        let mut draw = |scale: f32| -> Vec<f32> { (0..len).map(|_| scale * rng.random_range(-1.0f32..1.0)).collect() };
        let (params, first, grads) = (draw(1.0), draw(0.1), draw(0.01));
        let second: Vec<f32> = draw(1e-4).iter().map(|v| v.abs()).collect();
        let step = AdamStep::new(1e-3, 7);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let (mut p1, mut m1, mut v1) = (params.clone(), first.clone(), second.clone());
        step.apply_portable(&mut p1, &mut m1, &mut v1, &grads);
        assert_ne!(bits(&p1), bits(&params), "the update moved the parameters");
        let portable = (bits(&p1), bits(&m1), bits(&v1));
        #[cfg(target_arch = "x86_64")]
        {
            type Path = unsafe fn(AdamStep, &mut [f32], &mut [f32], &mut [f32], &[f32]);
            let wide: [(&str, bool, Path); 2] = [
                ("avx512f", std::arch::is_x86_feature_detected!("avx512f"), AdamStep::apply_avx512),
                ("avx2", std::arch::is_x86_feature_detected!("avx2"), AdamStep::apply_avx2),
            ];
            assert!(wide[1].1, "this x86-64 CPU has no AVX2: the wide Adam updates cannot be compared here");
            for (name, _, apply) in wide.into_iter().filter(|(_, present, _)| *present) {
                let (mut p2, mut m2, mut v2) = (params.clone(), first.clone(), second.clone());
                // SAFETY: the CPU has this instruction set, detected above.
                unsafe { apply(step, &mut p2, &mut m2, &mut v2, &grads) };
                assert_eq!(portable, (bits(&p2), bits(&m2), bits(&v2)), "{name}");
            }
        }
    }

    /// Adam's first step moves every parameter by about the learning rate against its gradient's
    /// sign (m̂ / √v̂ = g / |g| at t = 1), the textbook property of the bias-corrected update.
    #[test]
    fn adam_first_step_is_the_learning_rate_against_the_gradient() {
        let mut params = vec![0.0f32; 4];
        let mut moments = Moments::zeros(4);
        AdamStep::new(1e-3, 1).apply(&mut params, &mut moments, &[0.5, -2.0, 1e-3, -1e-2]);
        for (p, expected) in params.iter().zip([-1e-3, 1e-3, -1e-3, 1e-3]) {
            assert!((p - expected).abs() < 1e-6, "{p} vs {expected}");
        }
    }
}
