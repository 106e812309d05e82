//! The two-(or K-)cell-type agent-based model of the paper (Methods, Eq. 1–3).
//!
//! Each cell i moves by overdamped Euler steps, synchronously from the positions at the start of
//! the step: `x_i ← x_i + (Δt/η)(P_i + Σ_j F_ij)`, with the Morse-like adhesion force of
//! [`force`] between cells closer than `r_max`, minimum-image distances in the periodic box
//! [-L, L)², a self-propulsion `P_i` of fixed magnitude whose direction is redrawn every
//! `repolarisation_interval` steps, and optional contact-inhibited proliferation.
//!
//! [`simulate`] runs one simulation on the calling thread and is deterministic: the same
//! parameters and seed give bit-identical frames whatever the thread count or the snapshot
//! schedule (run one simulation per core for sweeps). Modelling choices that the paper leaves
//! open are listed in `src/model/README.md`.
//!
//! ```
//! use celltopo::model::{simulate, ModelParams};
//! let params = ModelParams { n_cells: 50, half_width: 8.0, steps: 1_000, snapshot_every: 500, ..ModelParams::default() };
//! let trajectory = simulate(&params, 42, &mut |_| {}).unwrap();
//! assert_eq!(trajectory.frames.iter().map(|f| f.step).collect::<Vec<_>>(), vec![0, 500, 1_000]);
//! ```

pub mod analysis;
mod engine;
mod error;
pub mod force;
mod init;
pub mod kernel;
mod neighbours;
mod params;
pub mod periodic;

pub use engine::Engine;
pub use error::ModelError;
pub use init::{PLACEMENT_ATTEMPTS_PER_CELL, PLACEMENTS, type_counts};
pub use params::{DivisionOrder, MAX_CELLS_LIMIT, MAX_STORED_POSITIONS, MAX_TYPES, ModelParams, Proliferation};

/// How often (in steps) [`simulate`] reports progress.
pub const PROGRESS_EVERY: u64 = 10_000;

/// The recorded frames of one simulation, in step order.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Frames at step 0, every `snapshot_every` steps, and after the last step.
    pub frames: Vec<Frame>,
}

/// The population at one recorded step. Cell index = creation order (stable ids: a daughter is
/// appended after every cell that existed before it).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Steps completed when the frame was taken.
    pub step: u64,
    /// x coordinates, wrapped into [-L, L).
    pub x: Vec<f64>,
    /// y coordinates, wrapped into [-L, L).
    pub y: Vec<f64>,
    /// Type index of each cell (row/column of the adhesion matrix).
    pub cell_type: Vec<u8>,
}

/// Runs one simulation: validates `params` (before any work), draws the initial state from
/// `seed`, and steps to `params.steps`, recording frames at step 0, at every multiple of
/// `snapshot_every` and at the last step (only the last when `snapshot_every` is 0).
/// `progress(steps_done)` is called every [`PROGRESS_EVERY`] steps and at the end.
pub fn simulate(params: &ModelParams, seed: u64, progress: &mut dyn FnMut(u64)) -> Result<Trajectory, ModelError> {
    params.validate()?;
    let mut engine = Engine::new(params, seed)?;
    let mut frames = Vec::new();
    if params.snapshot_every > 0 || params.steps == 0 {
        frames.push(engine.frame()?);
    }
    // The next multiple of `every` after `done` (u64::MAX when `every` is 0: never).
    let next_multiple = |done: u64, every: u64| done.checked_div(every).map_or(u64::MAX, |q| (q + 1).saturating_mul(every));
    while engine.step_count() < params.steps {
        let done = engine.step_count();
        let stop = params.steps.min(next_multiple(done, PROGRESS_EVERY)).min(next_multiple(done, params.snapshot_every));
        engine.advance(stop - done)?;
        if stop.is_multiple_of(PROGRESS_EVERY) || stop == params.steps {
            progress(stop);
        }
        let on_schedule = params.snapshot_every > 0 && stop.is_multiple_of(params.snapshot_every);
        if on_schedule || stop == params.steps {
            frames.push(engine.frame()?);
        }
    }
    Ok(Trajectory { frames })
}
