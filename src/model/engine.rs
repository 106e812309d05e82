//! The time-stepping engine: structure-of-arrays state, Verlet-listed forces, explicit Euler
//! steps, repolarisation and contact-inhibited division.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Frame;
use super::error::ModelError;
use super::force::{ForceLaw, ForceTable};
use super::init::{assign_types, place_cells};
use super::kernel::{self, KernelKind};
use super::neighbours::{CellGrid, VerletList};
use super::params::{DivisionOrder, ModelParams, Proliferation};
use super::periodic::PeriodicBox;

/// Verlet skin: the list holds pairs closer than `r_max + SKIN` and is rebuilt once any cell has
/// moved `SKIN / 2` since the last build. Cells move ≲ 1e-4 per step, so a rebuild comes every
/// ~300 steps. Measured on N = 200 (L = 10, J = 0.25, 1M steps): skin 0.2 lists 13 % more pairs
/// than 0.1 and ran ~10 % slower; 0.05 was within noise of 0.1 with twice the rebuilds (which
/// cost more as N grows).
const SKIN: f64 = 0.1;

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
    /// Total pair force on each cell, (x, y) interleaved so that the scatter moves both at once.
    force: Vec<[f64; 2]>,
    /// Force of each listed pair on its lower-index cell.
    pair_force: Vec<[f64; 2]>,
    kernel: KernelKind,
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
        let next_repolarisation: Vec<u64> = (0..n).map(|_| params.repolarisation_interval - rng.random_range(0..=params.initial_timer_max)).collect();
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
            grid: CellGrid::new(&periodic, list_radius, n),
            periodic,
            rng,
            step: 0,
            force: vec![[0.0; 2]; n],
            pair_force: Vec::new(),
            kernel: KernelKind::detect(),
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

    /// The pair-force kernel in use ([`KernelKind::detect`] by default).
    pub fn kernel(&self) -> KernelKind {
        self.kernel
    }

    /// Chooses the pair-force kernel (for benchmarks; both give bit-identical results). Fails with
    /// [`ModelError::Invalid`] if this CPU cannot run it.
    pub fn set_kernel(&mut self, kind: KernelKind) -> Result<(), ModelError> {
        if !kind.available() {
            return Err(ModelError::invalid("kernel", format!("{kind:?}"), "a kernel this CPU supports (Scalar, or Avx2 on x86-64 with AVX2 and FMA)"));
        }
        self.kernel = kind;
        Ok(())
    }

    /// Current self-propulsion vectors (P_x, P_y) of every cell.
    pub fn polarity(&self) -> (&[f64], &[f64]) {
        (&self.polarity_x, &self.polarity_y)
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
        self.list.len()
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
        self.list_stale = self.move_cells()?;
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
        self.list.rebuild(&mut self.grid, &self.periodic, self.list_radius, &self.x, &self.y, &self.cell_type, &self.adhesion, self.n_types);
        self.pair_force.resize(self.list.len(), [0.0; 2]);
        self.list_stale = false;
        self.rebuilds += 1;
        Ok(())
    }

    /// Pair forces over the half list (Newton's third law: each pair evaluated once).
    fn compute_forces(&mut self) {
        let n = self.x.len();
        self.force[..n].fill([0.0; 2]);
        self.pair_evaluations += self.list.len() as u64;
        kernel::pair_forces(self.kernel, &self.list, &self.x, &self.y, &self.table, &mut self.pair_force);
        kernel::accumulate(&self.list, &self.pair_force, &mut self.force);
    }

    /// x ← x + (Δt/η)(P + F); returns whether some cell moved far enough to need a list rebuild.
    /// A step longer than half the skin is refused: the list, rebuilt only after the step, could
    /// already have missed a pair (a NaN move is reported as non-finite at the rebuild instead).
    fn move_cells(&mut self) -> Result<bool, ModelError> {
        let k = self.mobility_step;
        let limit = self.rebuild_displacement_sq;
        let mut stale = false;
        // A flag rather than the longest step: `f64::max` is a chain of five dependent
        // instructions per cell (its NaN rule) and was the bottleneck of dispersed states; an OR of
        // comparisons has no such chain. Both ignore a NaN step, which the rebuild reports.
        let mut too_long = false;
        let cells = self.x.iter_mut().zip(self.y.iter_mut()).zip(self.polarity_x.iter().zip(&self.polarity_y));
        let kinetics = self.force.iter().zip(self.built_x.iter().zip(&self.built_y));
        for (((x, y), (px, py)), (&[fx, fy], (bx, by))) in cells.zip(kinetics) {
            let (dx, dy) = (k * (px + fx), k * (py + fy));
            *x += dx;
            *y += dy;
            too_long |= dx * dx + dy * dy > limit;
            let (ux, uy) = (*x - bx, *y - by);
            // A NaN also triggers a rebuild, where it is reported.
            let moved = ux * ux + uy * uy;
            stale |= moved > limit || moved.is_nan();
        }
        if too_long {
            return Err(self.unstable_step(limit));
        }
        Ok(stale)
    }

    /// The error for a step longer than √`limit`, naming the first cell that made it.
    fn unstable_step(&self, limit: f64) -> ModelError {
        let k = self.mobility_step;
        let step_sq = |i: usize| {
            let (dx, dy) = (k * (self.polarity_x[i] + self.force[i][0]), k * (self.polarity_y[i] + self.force[i][1]));
            dx * dx + dy * dy
        };
        let cell = (0..self.x.len()).find(|&i| step_sq(i) > limit).unwrap_or(0);
        ModelError::Unstable { step: self.step + 1, cell, moved: step_sq(cell).sqrt(), limit: limit.sqrt(), dt: self.params.dt }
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

    /// Cells at the end of their cycle divide if they have fewer than `max_neighbours` neighbours;
    /// the others restart their cycle. The counts are taken in `p.division_order`: all before any
    /// daughter of this step exists, or cell by cell, each after the daughters placed before it.
    /// Both draw the daughters' offsets in the same order, mother by mother.
    fn divide_due_cells(&mut self) -> Result<(), ModelError> {
        let Some(p) = self.params.proliferation.clone() else {
            return Ok(());
        };
        let step = self.step;
        self.due_cells.clear();
        self.due_cells.extend((0..self.x.len()).filter(|&i| self.next_division[i] <= step));
        self.dividing.clear();
        let sequential = p.division_order == DivisionOrder::Sequential;
        for idx in 0..self.due_cells.len() {
            let i = self.due_cells[idx];
            self.next_division[i] = step + p.cycle_steps;
            if self.count_neighbours(i, p.neighbour_radius, p.max_neighbours) < p.max_neighbours {
                self.dividing.push(i);
                if sequential {
                    self.check_population(&p, 1)?;
                    self.add_daughter(i, &p);
                }
            }
        }
        if !sequential {
            self.check_population(&p, self.dividing.len())?;
            for idx in 0..self.dividing.len() {
                let mother = self.dividing[idx];
                self.add_daughter(mother, &p);
            }
        }
        if !self.dividing.is_empty() {
            self.list_stale = true;
        }
        self.earliest_division = self.next_division.iter().copied().min().unwrap_or(u64::MAX);
        Ok(())
    }

    /// Refuses `dividing` more daughters when they would take the population past `p.max_cells`.
    fn check_population(&self, p: &Proliferation, dividing: usize) -> Result<(), ModelError> {
        if self.x.len() + dividing > p.max_cells {
            return Err(ModelError::TooManyCells { max_cells: p.max_cells, step: self.step, n_cells: self.x.len(), dividing });
        }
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
        self.force.push([0.0; 2]);
        self.built_x.push(0.0);
        self.built_y.push(0.0);
    }
}

/// A propulsion vector of magnitude `magnitude` in a uniformly random direction.
fn random_polarity(rng: &mut ChaCha8Rng, magnitude: f64) -> (f64, f64) {
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    (magnitude * angle.cos(), magnitude * angle.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An engine whose cells sit at the given positions, types all 0, with J(0,0) = `adhesion`.
    fn engine_at(points: &[(f64, f64)], adhesion: f64, propulsion: f64, proliferation: Option<Proliferation>) -> Engine {
        let params = ModelParams {
            n_cells: points.len(),
            half_width: 5.0,
            fractions: vec![1.0],
            adhesion: vec![vec![adhesion]],
            propulsion,
            min_separation: 0.0,
            proliferation,
            ..ModelParams::default()
        };
        let mut engine = Engine::new(&params, 3).unwrap();
        for (i, &(x, y)) in points.iter().enumerate() {
            engine.x[i] = x;
            engine.y[i] = y;
        }
        engine.list_stale = true;
        engine
    }

    /// Paper force magnitude f(r)·J, written out independently of `force.rs`.
    fn paper_force(r: f64, j: f64) -> f64 {
        j * ((-r / 14.0).exp() / 14.0 - 0.25 * (-r / 0.5).exp() / 0.5)
    }

    #[test]
    fn one_step_moves_a_pair_by_the_formula_across_every_edge() {
        let r = 1.2;
        // Pairs straddling the right edge, the top edge, and the corner (diagonal separation).
        let cases = [
            ((4.7, 0.0), (4.7 + r - 10.0, 0.0)),
            ((0.0, 4.9), (0.0, 4.9 + r - 10.0)),
            ((4.6, 4.6), (4.6 + r / 2f64.sqrt() - 10.0, 4.6 + r / 2f64.sqrt() - 10.0)),
        ];
        for (a, b) in cases {
            let mut engine = engine_at(&[a, b], 0.2, 0.0, None);
            engine.advance(1).unwrap();
            let step = 0.02 * paper_force(r, 0.2); // Δt/η · F, along the unit vector towards the partner
            let (ux, uy) = ((b.0 + 10.0 - a.0) / r, (b.1 + 10.0 - a.1) / r);
            let (ux, uy) = (if ux.abs() > 1.5 { ux - 10.0 / r } else { ux }, if uy.abs() > 1.5 { uy - 10.0 / r } else { uy });
            for (cell, sign, start) in [(0, 1.0, a), (1, -1.0, b)] {
                let moved = (engine.x[cell] - start.0, engine.y[cell] - start.1);
                assert!((moved.0 - sign * step * ux).abs() < 1e-12, "{a:?}/{b:?} cell {cell} x moved {}", moved.0);
                assert!((moved.1 - sign * step * uy).abs() < 1e-12, "{a:?}/{b:?} cell {cell} y moved {}", moved.1);
            }
        }
    }

    #[test]
    fn no_force_beyond_cutoff() {
        let mut engine = engine_at(&[(0.0, 0.0), (1.5001, 0.0)], 0.25, 0.0, None);
        engine.advance(10).unwrap();
        assert_eq!((engine.x[0], engine.x[1]), (0.0, 1.5001));
    }

    #[test]
    fn repolarisation_keeps_magnitude_and_fires_on_schedule() {
        let mut engine = engine_at(&[(0.0, 0.0)], 0.0, 0.005, None);
        let first_due = engine.next_repolarisation[0];
        // The initial timer is uniform in {0, …, 2000}: first redraw after 500 to 2500 steps.
        assert!((500..=2500).contains(&first_due), "{first_due}");
        let mut changes = Vec::new();
        let mut last = (engine.polarity_x[0], engine.polarity_y[0]);
        for _ in 0..8_000 {
            let before = (engine.x[0], engine.y[0]);
            engine.advance(1).unwrap();
            // The move uses the polarity held during the step: Δx = Δt/η · P.
            assert!(((engine.x[0] - before.0) - 0.02 * last.0).abs() < 1e-15);
            assert!(((engine.y[0] - before.1) - 0.02 * last.1).abs() < 1e-15);
            let now = (engine.polarity_x[0], engine.polarity_y[0]);
            assert!((now.0.hypot(now.1) - 0.005).abs() < 1e-15);
            if now != last {
                changes.push(engine.step);
            }
            last = now;
        }
        let expected: Vec<u64> = (0..).map(|k| first_due + 2_500 * k).take_while(|&s| s <= 8_000).collect();
        assert_eq!(changes, expected);
    }

    #[test]
    fn division_places_a_daughter_by_the_rules() {
        let rules = Proliferation { cycle_steps: 1_000, ..Proliferation::default() };
        // A lone cell at the origin; its cycle ends after the next step.
        let mut engine = engine_at(&[(0.0, 0.0), (3.0, 3.0)], 0.0, 0.005, Some(rules));
        engine.next_division[0] = 1;
        engine.earliest_division = 1;
        let mother_polarity = (engine.polarity_x[0], engine.polarity_y[0]);
        engine.advance(1).unwrap();
        assert_eq!(engine.n_cells(), 3, "the mother divides, the other cell is not due");
        let (dx, dy) = (engine.x[2] - engine.x[0], engine.y[2] - engine.y[0]);
        assert!(dx.abs() <= 0.2 && dy.abs() <= 0.2 && (dx, dy) != (0.0, 0.0), "offset ({dx}, {dy})");
        assert_eq!(engine.cell_type[2], engine.cell_type[0]);
        assert_eq!((engine.polarity_x[2], engine.polarity_y[2]), (-mother_polarity.0, -mother_polarity.1));
        assert_eq!((engine.polarity_x[0], engine.polarity_y[0]), mother_polarity, "the mother keeps its polarity");
        // Both timers of both cells restart at step 1.
        assert_eq!((engine.next_division[0], engine.next_division[2]), (1_001, 1_001));
        assert_eq!((engine.next_repolarisation[0], engine.next_repolarisation[2]), (2_501, 2_501));
    }

    #[test]
    fn contact_inhibition_at_four_neighbours() {
        for (neighbours, divides) in [(3, true), (4, false)] {
            let rules = Proliferation { cycle_steps: 1_000, ..Proliferation::default() };
            // Neighbours at distance 1.4 (< 1.5) around the centre cell, plus one at 1.6 (not a neighbour).
            let mut points = vec![(0.0, 0.0), (0.0, -1.6)];
            let angles = [0.0, 1.5, 3.0, 4.5];
            for &a in &angles[..neighbours] {
                points.push((1.4 * f64::cos(a), 1.4 * f64::sin(a)));
            }
            let mut engine = engine_at(&points, 0.0, 0.0, Some(rules));
            engine.next_division[0] = 1;
            engine.earliest_division = 1;
            engine.advance(1).unwrap();
            assert_eq!(engine.n_cells() == points.len() + 1, divides, "{neighbours} neighbours");
            assert_eq!(engine.next_division[0], 1_001, "the cycle restarts either way");
        }
    }

    #[test]
    fn sequential_division_lets_a_daughter_inhibit_a_sister_due_on_the_same_step() {
        // Sisters A (0, 0) and B (1, 0), due together, each with 3 neighbours: each other and
        // two cells out of the other's reach (|(-1, ±0.6) - B| = |(2, ±0.6) - A| = 2.09 > 1.5).
        // A's daughter lands within 0.2 of A on each axis (0.29 at most), so within 1.29 of B:
        // B's fourth neighbour.
        let points = [(0.0, 0.0), (1.0, 0.0), (-1.0, 0.6), (-1.0, -0.6), (2.0, 0.6), (2.0, -0.6)];
        for (order, daughters) in [(DivisionOrder::Synchronous, 2), (DivisionOrder::Sequential, 1)] {
            let rules = Proliferation { cycle_steps: 1_000, division_order: order, ..Proliferation::default() };
            let mut engine = engine_at(&points, 0.0, 0.0, Some(rules));
            engine.next_division[0] = 1;
            engine.next_division[1] = 1;
            engine.earliest_division = 1;
            engine.advance(1).unwrap();
            assert_eq!(engine.n_cells(), points.len() + daughters, "{order:?}");
            assert_eq!((engine.next_division[0], engine.next_division[1]), (1_001, 1_001), "{order:?}: both cycles restart");
        }
    }

    #[test]
    fn population_cap_is_an_error() {
        let rules = Proliferation { cycle_steps: 1_000, max_cells: 2, ..Proliferation::default() };
        let mut engine = engine_at(&[(0.0, 0.0), (3.0, 3.0)], 0.0, 0.0, Some(rules));
        engine.next_division[0] = 1;
        engine.earliest_division = 1;
        assert!(matches!(engine.advance(1), Err(ModelError::TooManyCells { max_cells: 2, step: 1, .. })));
    }
}
