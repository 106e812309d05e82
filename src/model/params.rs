//! User-facing parameters of the agent-based model, their defaults (the paper's values) and validation.

use super::error::ModelError;

/// Parameters of one simulation. `Default` gives the paper's model (Methods, Eq. 1–3):
/// N = 200 cells, 60 % blue / 40 % orange, periodic box [-20, 20)², 5,000,000 steps,
/// no proliferation.
///
/// The default adhesion matrix is `[[0.25, 0.0], [0.0, 0.01]]`: strong blue–blue adhesion,
/// weak orange–orange adhesion and no blue–orange adhesion (the paper's phase "ii": blue
/// cells aggregate, orange cells stay dispersed). Sweeps always set it explicitly.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Number of cells at the start (the population is constant without proliferation).
    pub n_cells: usize,
    /// Half-width L of the periodic square box [-L, L)². The paper states L = 20; the
    /// authors' code used L = 10 (see [`ModelParams::reference_code`]).
    pub half_width: f64,
    /// Population fraction of each cell type; K = `fractions.len()` types (1 ≤ K ≤ 256).
    /// Must sum to 1 within 1e-9. Exact counts use the largest-remainder rule (see module docs).
    pub fractions: Vec<f64>,
    /// K×K symmetric adhesion matrix J(type_i, type_j), every entry finite and ≥ 0.
    pub adhesion: Vec<Vec<f64>>,
    /// Time step Δt (paper: 0.02).
    pub dt: f64,
    /// Friction coefficient η (paper: 1).
    pub eta: f64,
    /// Interaction cutoff: cells interact only while their distance is < `r_max` (paper: 1.5).
    pub r_max: f64,
    /// Attraction length l_A (paper: 14).
    pub attraction_length: f64,
    /// Repulsion length l_R (paper: 0.5).
    pub repulsion_length: f64,
    /// Strength of the repulsive term relative to the attractive one in the potential (paper: 1/4).
    pub repulsion_ratio: f64,
    /// Magnitude |P| of the self-propulsion force (paper: 0.005).
    pub propulsion: f64,
    /// Steps between two redraws of a cell's polarity direction (paper: 2,500).
    pub repolarisation_interval: u64,
    /// Initial repolarisation timers are uniform in {0, …, `initial_timer_max`} (reference code: 2,000).
    pub initial_timer_max: u64,
    /// Minimum centre-to-centre distance of the initial placement (paper: 1.0).
    pub min_separation: f64,
    /// Initial positions avoid a band of this width along the box edges (paper: 0; reference code: 1.6).
    pub edge_margin: f64,
    /// Number of time steps (paper: 5,000,000).
    pub steps: u64,
    /// A frame is recorded at every multiple of this many steps (step 0 included) and after the
    /// last step; 0 records the final frame only.
    pub snapshot_every: u64,
    /// Contact-inhibited proliferation; `None` keeps the population constant.
    pub proliferation: Option<Proliferation>,
}

/// Contact-inhibited proliferation (paper, Methods): at the end of its cycle a cell divides
/// if it has fewer than `max_neighbours` neighbours within `neighbour_radius`; otherwise it
/// restarts its cycle without dividing.
///
/// The paper's text is inconsistent ("less than 4 neighbors" in Methods, "greater than four
/// neighbors are unable to proliferate" in Fig. 2); this model follows Methods: a cell divides
/// iff its neighbour count is `< max_neighbours` (default 4).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Proliferation {
    /// Length of the cell cycle in steps (paper: 80,000).
    pub cycle_steps: u64,
    /// Initial division timers are uniform in {0, …, ⌊`initial_phase_max` · `cycle_steps`⌋} (0.8).
    pub initial_phase_max: f64,
    /// A cell divides iff it has strictly fewer neighbours than this (paper: 4).
    pub max_neighbours: u32,
    /// Neighbours are the other cells at a distance < `neighbour_radius` (paper: 1.5).
    pub neighbour_radius: f64,
    /// A daughter is placed at the mother's position plus a uniform offset in
    /// [-`daughter_offset`, `daughter_offset`]² (reference code: 0.2).
    pub daughter_offset: f64,
    /// Safety cap on the population: a division that would exceed it stops the simulation with
    /// [`ModelError::TooManyCells`] (with contact inhibition a box of L = 20 saturates near 2,000 cells).
    pub max_cells: usize,
    /// Whether the cells due on one step are tested against each other's daughters; see
    /// [`DivisionOrder`] (default: sequential, the authors' order).
    pub division_order: DivisionOrder,
}

/// How the cells whose cycle ends on the same step are tested for contact inhibition. The paper
/// does not say. It can matter more than it seems: a daughter inherits its mother's schedule, so
/// the cells due together are a lineage of neighbours, and an earlier daughter can take a later
/// due cell to the inhibiting count (docs/results.md, "Division order": at one of three points
/// measured, sequential division halves the growth).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DivisionOrder {
    /// Due cells are taken in index order and each counts the daughters placed before it, as the
    /// authors' MATLAB model does (`Parameter Sweeps/Proliferation Rate/coculture_model.m`: after
    /// each division the neighbour counts are redone before the next cell is tested). The default:
    /// where the paper is silent the model follows the code behind its tables.
    #[default]
    Sequential,
    /// Every due cell counts its neighbours on the step's positions before any daughter of the
    /// step exists, then all that may divide do (this model's rule before 2026-12-22).
    Synchronous,
}

impl Default for Proliferation {
    fn default() -> Self {
        Proliferation {
            cycle_steps: 80_000,
            initial_phase_max: 0.8,
            max_neighbours: 4,
            neighbour_radius: 1.5,
            daughter_offset: 0.2,
            max_cells: 20_000,
            division_order: DivisionOrder::Sequential,
        }
    }
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            n_cells: 200,
            half_width: 20.0,
            fractions: vec![0.6, 0.4],
            adhesion: vec![vec![0.25, 0.0], vec![0.0, 0.01]],
            dt: 0.02,
            eta: 1.0,
            r_max: 1.5,
            attraction_length: 14.0,
            repulsion_length: 0.5,
            repulsion_ratio: 0.25,
            propulsion: 0.005,
            repolarisation_interval: 2_500,
            initial_timer_max: 2_000,
            min_separation: 1.0,
            edge_margin: 0.0,
            steps: 5_000_000,
            snapshot_every: 50_000,
            proliferation: None,
        }
    }
}

/// The densest packing of equal discs in the plane (hexagonal): π / (2√3) of the area.
const HEXAGONAL_PACKING_COVERAGE: f64 = 0.906_899_682_117_108_9;

/// Largest population a simulation may hold (cell indices are stored as `u32`).
pub const MAX_CELLS_LIMIT: usize = 10_000_000;
/// Most positions (cells × recorded frames) one simulation may store. The simulate stage holds
/// them three times while writing (frames, Arrow columns, Parquet pages): measured peak memory
/// grows by ~96 bytes per position (20,000 and 80,000 cells, 21 frames: 47 and 168 MB), so
/// this caps a run near 2.4 GB, leaving room for two jobs on a 24 GB machine. The paper's runs
/// store 200 × 101.
pub const MAX_STORED_POSITIONS: usize = 25_000_000;
/// Peak memory per stored position, measured as above.
const BYTES_PER_STORED_POSITION: u64 = 96;
/// Largest number of cell types (types are stored as `u8`).
pub const MAX_TYPES: usize = 256;

impl ModelParams {
    /// The box of the authors' reference code: L = 10 and initial positions kept 1.6 away
    /// from the edges; everything else as [`ModelParams::default`].
    pub fn reference_code() -> Self {
        ModelParams { half_width: 10.0, edge_margin: 1.6, ..ModelParams::default() }
    }

    /// Number of cell types K.
    pub fn n_types(&self) -> usize {
        self.fractions.len()
    }

    /// Checks every field; called by [`super::simulate`] before any work. The error names the
    /// field, the value and the allowed range.
    pub fn validate(&self) -> Result<(), ModelError> {
        let cap = self.proliferation.as_ref().map_or(MAX_CELLS_LIMIT, |p| p.max_cells.min(MAX_CELLS_LIMIT));
        if self.n_cells == 0 || self.n_cells > cap {
            return Err(ModelError::invalid("n_cells", self.n_cells, format!("1 ..= {cap} (proliferation.max_cells or {MAX_CELLS_LIMIT})")));
        }
        positive("half_width", self.half_width)?;
        let k = self.fractions.len();
        if k == 0 || k > MAX_TYPES {
            return Err(ModelError::invalid("fractions", format!("{} entries", k), format!("1 ..= {MAX_TYPES} entries")));
        }
        for (t, &f) in self.fractions.iter().enumerate() {
            if !f.is_finite() || f < 0.0 {
                return Err(ModelError::invalid(format!("fractions[{t}]"), f, "finite and >= 0"));
            }
        }
        let sum: f64 = self.fractions.iter().sum();
        if (sum - 1.0).abs() > 1e-9 {
            return Err(ModelError::invalid("fractions", format!("{:?} (sum {sum})", self.fractions), "entries summing to 1 within 1e-9"));
        }
        if self.adhesion.len() != k {
            return Err(ModelError::invalid("adhesion", format!("{} rows", self.adhesion.len()), format!("{k} rows (one per cell type)")));
        }
        for (a, row) in self.adhesion.iter().enumerate() {
            if row.len() != k {
                return Err(ModelError::invalid(format!("adhesion[{a}]"), format!("{} entries", row.len()), format!("{k} entries (one per cell type)")));
            }
            for (b, &j) in row.iter().enumerate() {
                if !j.is_finite() || j < 0.0 {
                    return Err(ModelError::invalid(format!("adhesion[{a}][{b}]"), j, "finite and >= 0"));
                }
            }
        }
        for a in 0..k {
            for b in 0..a {
                if self.adhesion[a][b] != self.adhesion[b][a] {
                    return Err(ModelError::invalid(
                        format!("adhesion[{a}][{b}]"),
                        self.adhesion[a][b],
                        format!("equal to adhesion[{b}][{a}] = {} (the matrix must be symmetric)", self.adhesion[b][a]),
                    ));
                }
            }
        }
        positive("dt", self.dt)?;
        positive("eta", self.eta)?;
        positive("r_max", self.r_max)?;
        if self.r_max >= self.half_width {
            return Err(ModelError::invalid("r_max", self.r_max, format!("< half_width = {} (so that the minimum image is unique)", self.half_width)));
        }
        positive("attraction_length", self.attraction_length)?;
        positive("repulsion_length", self.repulsion_length)?;
        non_negative("repulsion_ratio", self.repulsion_ratio)?;
        non_negative("propulsion", self.propulsion)?;
        if self.repolarisation_interval == 0 {
            return Err(ModelError::invalid("repolarisation_interval", 0, ">= 1"));
        }
        if self.initial_timer_max >= self.repolarisation_interval {
            return Err(ModelError::invalid(
                "initial_timer_max",
                self.initial_timer_max,
                format!("< repolarisation_interval = {}", self.repolarisation_interval),
            ));
        }
        non_negative("min_separation", self.min_separation)?;
        non_negative("edge_margin", self.edge_margin)?;
        if self.edge_margin >= self.half_width {
            return Err(ModelError::invalid("edge_margin", self.edge_margin, format!("< half_width = {}", self.half_width)));
        }
        if self.min_separation >= 2.0 * self.half_width {
            return Err(ModelError::invalid("min_separation", self.min_separation, format!("< box width 2·half_width = {}", 2.0 * self.half_width)));
        }
        // No placement can pack discs of diameter min_separation beyond the hexagonal packing
        // coverage π/(2√3) of the area: refuse such a request before any work. (Between random
        // jamming, ≈ 55 %, and this bound, placement may still fail, with its own error.)
        if self.min_separation > 0.0 {
            let side = 2.0 * (self.half_width - self.edge_margin);
            let disc = std::f64::consts::PI * self.min_separation * self.min_separation / 4.0;
            let capacity = (HEXAGONAL_PACKING_COVERAGE * side * side / disc).floor() as usize;
            if self.n_cells > capacity {
                return Err(ModelError::invalid(
                    "n_cells",
                    self.n_cells,
                    format!(
                        "<= {capacity}: the box [-{L}, {L})² less the edge margin holds at most that many cells {d} apart",
                        L = self.half_width,
                        d = self.min_separation
                    ),
                ));
            }
        }
        self.check_stored_positions()?;
        if let Some(p) = &self.proliferation {
            if p.cycle_steps == 0 {
                return Err(ModelError::invalid("proliferation.cycle_steps", 0, ">= 1"));
            }
            if !p.initial_phase_max.is_finite() || !(0.0..=1.0).contains(&p.initial_phase_max) {
                return Err(ModelError::invalid("proliferation.initial_phase_max", p.initial_phase_max, "0 ..= 1"));
            }
            positive("proliferation.neighbour_radius", p.neighbour_radius)?;
            if p.neighbour_radius >= self.half_width {
                return Err(ModelError::invalid("proliferation.neighbour_radius", p.neighbour_radius, format!("< half_width = {}", self.half_width)));
            }
            non_negative("proliferation.daughter_offset", p.daughter_offset)?;
            if p.daughter_offset >= self.half_width {
                return Err(ModelError::invalid("proliferation.daughter_offset", p.daughter_offset, format!("< half_width = {}", self.half_width)));
            }
            if p.max_cells < self.n_cells || p.max_cells > MAX_CELLS_LIMIT {
                return Err(ModelError::invalid("proliferation.max_cells", p.max_cells, format!("n_cells = {} ..= {MAX_CELLS_LIMIT}", self.n_cells)));
            }
        }
        Ok(())
    }

    /// Whether the run records a frame at `step` (see [`Self::recorded_frames`]).
    pub fn records_step(&self, step: u64) -> bool {
        step == 0 || step == self.steps || (step < self.steps && self.snapshot_every > 0 && step.is_multiple_of(self.snapshot_every))
    }

    /// Frames the run records: step 0, every multiple of `snapshot_every`, and the last step.
    pub fn recorded_frames(&self) -> u64 {
        match self.steps.checked_div(self.snapshot_every) {
            None => 1,
            Some(multiples) => multiples + 1 + u64::from(!self.steps.is_multiple_of(self.snapshot_every)),
        }
    }

    /// Refuses a run whose recorded positions would not fit the memory budget, before any work
    /// (`steps: 10^15` would otherwise run until the machine runs out of memory).
    fn check_stored_positions(&self) -> Result<(), ModelError> {
        let population = self.proliferation.as_ref().map_or(self.n_cells, |p| p.max_cells.max(self.n_cells)) as u128;
        let rows = population * u128::from(self.recorded_frames());
        if rows > MAX_STORED_POSITIONS as u128 {
            let field = if self.snapshot_every == 0 { "n_cells" } else { "snapshot_every" };
            let value = if self.snapshot_every == 0 { self.n_cells.to_string() } else { self.snapshot_every.to_string() };
            return Err(ModelError::invalid(
                field,
                value,
                format!(
                    "a run that stores at most {MAX_STORED_POSITIONS} positions (~{:.1} GB while writing, ~{BYTES_PER_STORED_POSITION} bytes each): \
                     {} frames (steps = {}) × up to {population} cells would store {rows}. Raise snapshot_every or lower steps",
                    (MAX_STORED_POSITIONS as u64 * BYTES_PER_STORED_POSITION) as f64 / 1e9,
                    self.recorded_frames(),
                    self.steps
                ),
            ));
        }
        Ok(())
    }
}

fn positive(field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(ModelError::invalid(field, v, "finite and > 0")) }
}

fn non_negative(field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(ModelError::invalid(field, v, "finite and >= 0")) }
}

#[cfg(test)]
mod tests {
    use super::{DivisionOrder, Proliferation};

    /// Every proliferating run's parameters, and so its key, name its division order: a run
    /// stored before the order existed (synchronous, no such field) matches no key now, rather
    /// than passing for a run of the new default.
    #[test]
    fn the_division_order_is_always_in_the_parameters() {
        let default = serde_json::to_value(Proliferation::default()).unwrap();
        assert_eq!(default["division_order"], "sequential");
        let synchronous = serde_json::to_value(Proliferation { division_order: DivisionOrder::Synchronous, ..Proliferation::default() }).unwrap();
        assert_eq!(synchronous["division_order"], "synchronous");
        assert_ne!(default, synchronous);
    }
}
