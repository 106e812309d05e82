//! Objective phase annotator: names the paper's spatial phases i–xv of a two-type population
//! (blue = type 0, orange = type 1) from measured quantities of one final frame, so that a
//! parameter sweep can be scored without hand labels.
//!
//! [`measure`] computes the contact graph (periodic minimum image, cell list) and from it
//! clustering, mixing, segregation, core/shell, domain morphology and packing ([`Measures`]);
//! [`classify`] turns those into a [`Phase`] with a human-readable reason. Every threshold is
//! a field of [`PhaseParams`] whose doc comment gives its physical or textual justification.
//! Pure computation: no I/O, deterministic (single-threaded, fixed traversal order).

mod classify;
mod error;
pub(crate) mod geometry;
mod measure;
mod params;
mod replicates;

pub use classify::{Classification, Phase, classify};
pub use error::PhasesError;
pub use measure::{Measures, measure};
pub use params::PhaseParams;
pub use replicates::{ReplicateConsistency, replicate_consistency};
