//! Experiments on the wire: the experiment document of `POST /v1/experiments` and
//! `panda-planner experiment` ([`document`]), its expansion into validated cells
//! ([`expand`]), the events a run streams ([`events`]), and the partition of its cells into
//! shards ([`shard`]). The book's `experiments.md` is their contract in prose.

pub mod document;
pub mod events;
pub mod expand;
pub mod shard;

pub use document::{ExperimentRequest, GainChoice, GridSpec, ProblemSpec, SeedsSpec};
pub use events::{
    CellReport, ExperimentEnd, ExperimentProblem, ExperimentStart, ProgressReport, SettingSummary,
};
pub use expand::{Experiment, ExperimentLimits, parse_experiment_request};
pub use shard::Shard;
