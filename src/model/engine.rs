//! The time-stepping engine: structure-of-arrays state, Verlet-listed forces, explicit Euler
//! steps, repolarisation and contact-inhibited division.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::ModelError;
use super::force::{ForceLaw, ForceTable};
use super::init::{assign_types, place_cells};
use super::neighbours::{CellGrid, VerletList};
use super::params::{ModelParams, Proliferation};
use super::periodic::PeriodicBox;
use super::Frame;

/// Verlet skin: the list holds pairs closer than `r_max + SKIN` and is rebuilt once any cell has
/// moved `SKIN / 2` since the last build. 0.2 keeps the second shell of a hexagonal cluster
/// (at √3 ≈ 1.73) out of the list, and cells move ~1e-4 per step, so rebuilds are rare.
const SKIN: f64 = 0.2;

/// State of one running simulation. Cell index = creation order; daughters are appended.
///
/// The repolarisation and division timers are stored as the step at which the next event is
/// due (`timer = interval − (due − step)`), so a step only scans the cells when the earliest
/// due step is reached.
pub struct Engine {
    params: ModelParams,
    periodic: PeriodicBox,
    table: ForceTable,
    /// Δt/η.
    mobility_step: f64,
    /// J flattened row-major, K×K.
    adhesion: Vec<f64>,
    n_types: usize,
    list_radius: f64,
    /// (skin/2)², the displacement that triggers a rebuild.
    rebuild_displacement_sq: f64,
    rng: ChaCha8Rng,
    step: u64,

    // Per-cell state, structure of arrays. Positions are unwrapped between list rebuilds (the
    // list's image shifts stay valid) and wrapped into [-L, L) at each rebuild.
    x: Vec<f64>,
    y: Vec<f64>,
    cell_type: Vec<u8>,
    polarity_x: Vec<f64>,
    polarity_y: Vec<f64>,
    next_repolarisation: Vec<u64>,
    next_division: Vec<u64>,

    // Scratch, reused every step.
    force_x: Vec<f64>,
    force_y: Vec<f64>,
    built_x: Vec<f64>,
    built_y: Vec<f64>,
    grid: CellGrid,
    list: VerletList,
    list_stale: bool,
    earliest_repolarisation: u64,
    earliest_division: u64,
    due_cells: Vec<usize>,
    dividing: Vec<usize>,
    rebuilds: u64,
    pair_evaluations: u64,
}

impl Engine {
    /// Draws the initial state. The random stream (ChaCha8 seeded with `seed`) is consumed in
    /// this order: positions, type shuffle, polarity angles, repolarisation timers, division
    /// timers; then, during the run, new polarities and daughter offsets in cell order.
    pub fn new(params: &ModelParams, seed: u64) -> Result<Self, ModelError> {
        params.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let periodic = PeriodicBox::new(params.half_width);
        let n = params.n_cells;
        let (x, y) = place_cells(&mut rng, &periodic, n, params.min_separation, params.edge_margin)?;
        let cell_type = assign_types(&mut rng, &params.fractions, n);
        let (mut polarity_x, mut polarity_y) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let (px, py) = random_polarity(&mut rng, params.propulsion);
            polarity_x.push(px);
            polarity_y.push(py);
        }
        // A timer starting at t0 reaches the interval after `interval − t0` steps.
        let next_repolarisation: Vec<u64> =
            (0..n).map(|_| params.repolarisation_interval - rng.random_range(0..=params.initial_timer_max)).collect();
        let next_division: Vec<u64> = match &params.proliferation {
            Some(p) => {
                let max_phase = (p.initial_phase_max * p.cycle_steps as f64).floor() as u64;
                (0..n).map(|_| p.cycle_steps - rng.random_range(0..=max_phase.min(p.cycle_steps))).collect()
            }
            None => vec![u64::MAX; n],
        };
        let k = params.n_types();
        let adhesion: Vec<f64> = params.adhesion.iter().flatten().copied().collect();
        // The skin must keep r_max + skin below L (unique minimum image); validation ensures r_max < L.
        let skin = SKIN.min(0.5 * (params.half_width - params.r_max));
        let list_radius = params.r_max + skin;
        let earliest_repolarisation = next_repolarisation.iter().copied().min().unwrap_or(u64::MAX);
        let earliest_division = next_division.iter().copied().min().unwrap_or(u64::MAX);
        Ok(Engine {
            table: ForceTable::new(ForceLaw::new(params), params.r_max),
            mobility_step: params.dt / params.eta,
            adhesion,
            n_types: k,
            list_radius,
            rebuild_displacement_sq: 0.25 * skin * skin,
            grid: CellGrid::new(&periodic, list_radius),
            periodic,
            rng,
            step: 0,
            force_x: vec![0.0; n],
            force_y: vec![0.0; n],
            built_x: vec![0.0; n],
            built_y: vec![0.0; n],
            x,
            y,
            cell_type,
            polarity_x,
            polarity_y,
            next_repolarisation,
            next_division,
            list: VerletList::default(),
            list_stale: true,
            earliest_repolarisation,
            earliest_division,
            due_cells: Vec::new(),
            dividing: Vec::new(),
            rebuilds: 0,
            pair_evaluations: 0,
            params: params.clone(),
        })
    }

    /// Steps completed so far.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Current population.
    pub fn n_cells(&self) -> usize {
        self.x.len()
    }

    /// Number of Verlet-list rebuilds so far (for benchmarks).
    pub fn rebuild_count(&self) -> u64 {
        self.rebuilds
    }

    /// Pair-force evaluations so far: the Verlet-list length summed over steps (for benchmarks).
    pub fn pair_evaluations(&self) -> u64 {
        self.pair_evaluations
    }

    /// Number of pairs in the current Verlet list (for benchmarks).
    pub fn listed_pairs(&self) -> usize {
        self.list.entries.len()
    }

    /// Advances `steps` time steps.
    pub fn advance(&mut self, steps: u64) -> Result<(), ModelError> {
        for _ in 0..steps {
            self.step_once()?;
        }
        Ok(())
    }

    /// The current state as a frame, positions wrapped into [-L, L); fails on a non-finite position.
    pub fn frame(&self) -> Result<Frame, ModelError> {
        self.check_finite()?;
        Ok(Frame {
            step: self.step,
            x: self.x.iter().map(|&v| self.periodic.wrap(v)).collect(),
            y: self.y.iter().map(|&v| self.periodic.wrap(v)).collect(),
            cell_type: self.cell_type.clone(),
        })
    }

    fn check_finite(&self) -> Result<(), ModelError> {
        match self.x.iter().zip(&self.y).position(|(a, b)| !(a.is_finite() && b.is_finite())) {
            Some(cell) => Err(ModelError::NonFinite { step: self.step, cell }),
            None => Ok(()),
        }
    }

    /// One synchronous step: forces from the positions at the start of the step, Euler move,
    /// then the repolarisation and division events that fall due at the new step count.
    fn step_once(&mut self) -> Result<(), ModelError> {
        if self.list_stale {
            self.rebuild_list()?;
        }
        self.compute_forces();
        self.list_stale = self.move_cells();
        self.step += 1;
        if self.step >= self.earliest_repolarisation {
            self.repolarise_due_cells();
        }
        if self.step >= self.earliest_division {
            self.divide_due_cells()?;
        }
        Ok(())
    }

    fn rebuild_list(&mut self) -> Result<(), ModelError> {
        self.check_finite()?;
        for v in self.x.iter_mut().chain(self.y.iter_mut()) {
            *v = self.periodic.wrap(*v);
        }
        self.built_x.clone_from(&self.x);
        self.built_y.clone_from(&self.y);
        self.list.rebuild(
            &mut self.grid,
            &self.periodic,
            self.list_radius,
            &self.x,
            &self.y,
            &self.cell_type,
            &self.adhesion,
            self.n_types,
        );
        self.list_stale = false;
        self.rebuilds += 1;
        Ok(())
    }

    /// Pair forces over the half list (Newton's third law: each pair evaluated once).
    fn compute_forces(&mut self) {
        let (x, y) = (&self.x[..], &self.y[..]);
        let (fx, fy) = (&mut self.force_x[..], &mut self.force_y[..]);
        fx.fill(0.0);
        fy.fill(0.0);
        let entries = &self.list.entries[..];
        self.pair_evaluations += entries.len() as u64;
        let first = &self.list.first[..];
        for i in 0..x.len() {
            let (xi, yi) = (x[i], y[i]);
            let (mut sum_x, mut sum_y) = (0.0, 0.0);
            for e in &entries[first[i] as usize..first[i + 1] as usize] {
                let j = e.partner as usize;
                let dx = x[j] - xi + e.shift_x;
                let dy = y[j] - yi + e.shift_y;
                let c = e.strength * self.table.over_distance(dx * dx + dy * dy);
                let (gx, gy) = (c * dx, c * dy);
                sum_x += gx;
                sum_y += gy;
                fx[j] -= gx;
                fy[j] -= gy;
            }
            fx[i] += sum_x;
            fy[i] += sum_y;
        }
    }

    /// x ← x + (Δt/η)(P + F); returns whether some cell moved far enough to need a list rebuild.
    fn move_cells(&mut self) -> bool {
        let k = self.mobility_step;
        let limit = self.rebuild_displacement_sq;
        let mut stale = false;
        for i in 0..self.x.len() {
            let nx = self.x[i] + k * (self.polarity_x[i] + self.force_x[i]);
            let ny = self.y[i] + k * (self.polarity_y[i] + self.force_y[i]);
            self.x[i] = nx;
            self.y[i] = ny;
            let (ux, uy) = (nx - self.built_x[i], ny - self.built_y[i]);
            // Written so that a NaN also triggers a rebuild, where it is reported.
            stale |= !(ux * ux + uy * uy <= limit);
        }
        stale
    }

    fn repolarise_due_cells(&mut self) {
        let (step, interval) = (self.step, self.params.repolarisation_interval);
        let mut earliest = u64::MAX;
        for i in 0..self.x.len() {
            if self.next_repolarisation[i] <= step {
                let (px, py) = random_polarity(&mut self.rng, self.params.propulsion);
                self.polarity_x[i] = px;
                self.polarity_y[i] = py;
                self.next_repolarisation[i] = step + interval;
            }
            earliest = earliest.min(self.next_repolarisation[i]);
        }
        self.earliest_repolarisation = earliest;
    }

    /// Cells at the end of their cycle divide if they have fewer than `max_neighbours` neighbours
    /// (counted synchronously on this step's positions, before any daughter of this step exists);
    /// the others restart their cycle.
    fn divide_due_cells(&mut self) -> Result<(), ModelError> {
        let Some(p) = self.params.proliferation.clone() else { return Ok(()) };
        let step = self.step;
        self.due_cells.clear();
        self.due_cells.extend((0..self.x.len()).filter(|&i| self.next_division[i] <= step));
        self.dividing.clear();
        for idx in 0..self.due_cells.len() {
            let i = self.due_cells[idx];
            self.next_division[i] = step + p.cycle_steps;
            if self.count_neighbours(i, p.neighbour_radius, p.max_neighbours) < p.max_neighbours {
                self.dividing.push(i);
            }
        }
        if self.x.len() + self.dividing.len() > p.max_cells {
            return Err(ModelError::TooManyCells { max_cells: p.max_cells, step, n_cells: self.x.len(), dividing: self.dividing.len() });
        }
        for idx in 0..self.dividing.len() {
            let mother = self.dividing[idx];
            self.add_daughter(mother, &p);
        }
        if !self.dividing.is_empty() {
            self.list_stale = true;
        }
        self.earliest_division = self.next_division.iter().copied().min().unwrap_or(u64::MAX);
        Ok(())
    }

    /// Neighbours of cell i within `radius` (minimum image), counting stops at `stop_at`.
    /// A direct scan: divisions are rare (one per cell per cycle), so this costs far less than
    /// keeping a second, unfiltered neighbour list up to date.
    fn count_neighbours(&self, i: usize, radius: f64, stop_at: u32) -> u32 {
        let radius_sq = radius * radius;
        let (xi, yi) = (self.x[i], self.y[i]);
        let mut count = 0;
        for j in 0..self.x.len() {
            if j != i && self.periodic.distance_squared(xi, yi, self.x[j], self.y[j]) < radius_sq {
                count += 1;
                if count >= stop_at {
                    break;
                }
            }
        }
        count
    }

    /// Appends the daughter of `mother`: offset uniform in [-d, d]², same type, opposite polarity;
    /// both cells restart their repolarisation and division timers.
    fn add_daughter(&mut self, mother: usize, p: &Proliferation) {
        let d = p.daughter_offset;
        let (ox, oy) = if d > 0.0 { (self.rng.random_range(-d..=d), self.rng.random_range(-d..=d)) } else { (0.0, 0.0) };
        let step = self.step;
        self.x.push(self.x[mother] + ox);
        self.y.push(self.y[mother] + oy);
        self.cell_type.push(self.cell_type[mother]);
        self.polarity_x.push(-self.polarity_x[mother]);
        self.polarity_y.push(-self.polarity_y[mother]);
        let next_repolarisation = step + self.params.repolarisation_interval;
        self.next_repolarisation[mother] = next_repolarisation;
        self.next_repolarisation.push(next_repolarisation);
        self.earliest_repolarisation = self.earliest_repolarisation.min(next_repolarisation);
        self.next_division[mother] = step + p.cycle_steps;
        self.next_division.push(step + p.cycle_steps);
        self.force_x.push(0.0);
        self.force_y.push(0.0);
        self.built_x.push(0.0);
        self.built_y.push(0.0);
    }
}

/// A propulsion vector of magnitude `magnitude` in a uniformly random direction.
fn random_polarity(rng: &mut ChaCha8Rng, magnitude: f64) -> (f64, f64) {
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    (magnitude * angle.cos(), magnitude * angle.sin())
}
