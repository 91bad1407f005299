//! Experiments: many plans over a grid of parameters, and what a parameter study reads off
//! them.
//!
//! The wire layer expands an experiment document into cells (problem × setting × seed) and
//! hands each cell's job to [`run_cell`]; everything here is pure and deterministic:
//! the gain shapes of the report's §3.1 ([`shaped_gain`]), seeded random start/goal pairs
//! ([`random_pairs`]), one cell's measurements ([`CellOutcome`]) and the statistics of a
//! setting's cells ([`stats`]).

pub mod cell;
pub mod gains;
pub mod pairs;
pub mod stats;

pub use cell::{CONVERGENCE_POINTS, CellOutcome, run_cell};
pub use gains::{GainShape, GainStream, shaped_gain};
pub use pairs::{NoValidPair, random_pairs};
