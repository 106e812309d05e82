//! The one error type of the `model` module.

/// Everything that can go wrong when validating parameters or running a simulation.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A parameter is outside its allowed range; raised by [`super::ModelParams::validate`]
    /// before any work is done.
    #[error("invalid model parameter `{field}` = {value}: allowed {allowed}")]
    Invalid {
        /// Dotted path of the offending field, e.g. `proliferation.cycle_steps` or `adhesion[0][1]`.
        field: String,
        /// The rejected value, formatted for humans.
        value: String,
        /// The allowed range or rule, in words.
        allowed: String,
    },

    /// Rejection sampling could not place every cell at the requested minimum separation.
    #[error(
        "could not place {n_cells} cells in the box [-{half_width}, {half_width})^2 with edge margin \
         {edge_margin} at a minimum separation of {min_separation}: cell {placed} still had no free spot \
         after {attempts} random tries, in each of {placements} placements (lower n_cells or \
         min_separation, or enlarge half_width)"
    )]
    Placement {
        /// Requested number of cells.
        n_cells: usize,
        /// Half-width L of the periodic box.
        half_width: f64,
        /// Margin from the box edges inside which no cell is placed.
        edge_margin: f64,
        /// Requested minimum centre-to-centre distance.
        min_separation: f64,
        /// Index of the cell that could not be placed (= number placed so far), in the placement
        /// that got furthest.
        placed: usize,
        /// Tries spent on a cell before a placement counts as jammed.
        attempts: u64,
        /// Placements drawn, each of which jammed.
        placements: u32,
    },

    /// Proliferation would take the population above `proliferation.max_cells`.
    #[error(
        "population would exceed proliferation.max_cells = {max_cells} at step {step} \
         ({n_cells} cells, {dividing} dividing); raise max_cells or shorten the run"
    )]
    TooManyCells {
        /// The configured cap.
        max_cells: usize,
        /// Step at which the cap would have been exceeded.
        step: u64,
        /// Population before the divisions of that step.
        n_cells: usize,
        /// Number of cells that were about to divide.
        dividing: usize,
    },

    /// One step moved a cell further than half the neighbour list's skin: the list can then miss
    /// a pair, so the integration no longer follows the model (an explicit Euler step that large
    /// is also far outside its stable range).
    #[error(
        "the integration is unstable: cell {cell} moved {moved:.3e} in one step at step {step} (allowed < {limit}, \
         half the neighbour list's skin; the model's cells move ~1e-4 per step). Lower dt (now {dt}), \
         raise eta or lower the adhesion or propulsion"
    )]
    Unstable {
        /// Step at which it was detected (the step that made the move).
        step: u64,
        /// Index of the cell.
        cell: usize,
        /// Its displacement in that step.
        moved: f64,
        /// The largest allowed displacement per step.
        limit: f64,
        /// The time step, the first parameter to change.
        dt: f64,
    },

    /// A position became NaN or infinite (only possible with extreme `dt`, `eta` or adhesion values).
    #[error("cell {cell} has a non-finite position at step {step}; reduce dt/eta or the adhesion strengths")]
    NonFinite {
        /// Step at which it was detected.
        step: u64,
        /// Index of the offending cell.
        cell: usize,
    },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub(crate) fn invalid(field: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        ModelError::Invalid { field: field.into(), value: value.to_string(), allowed: allowed.into() }
    }
}
