//! `diagnostics.attempts` of a best-of-N answer: every attempt that ran, briefly, and the
//! winning seed ([`crate::attempts`] fills it in).

use super::status::PlanStatus;
use serde::Serialize;
use utoipa::ToSchema;

/// One attempt in `diagnostics.attempts`.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AttemptReport {
    /// The attempt's seed: sent alone as `seed`, it plans this attempt again.
    pub seed: u64,
    pub status: PlanStatus,
    /// Joint-space path length, rad (`diagnostics.path_length` of the attempt).
    #[schema(minimum = 0)]
    pub path_length: f64,
    /// Duration of the attempt's trajectory, s; null without one.
    #[schema(required, minimum = 0)]
    pub duration: Option<f64>,
}

/// How a best-of-N request went: the attempts that ran and which one answered.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AttemptsReport {
    /// `attempts` of the request.
    #[schema(minimum = 1)]
    pub requested: u32,
    /// Attempts that ran: fewer than requested when the deadline passed or the client hung
    /// up before the rest could start.
    pub ran: u32,
    /// Attempts that reached the goal.
    pub reached: u32,
    /// The ranking of reached attempts.
    #[schema(value_type = crate::schema::BestByName)]
    pub best_by: &'static str,
    /// The seed of the attempt this answer is (its `diagnostics.seed`).
    pub winner_seed: u64,
    /// Every attempt that ran, in seed order.
    #[schema(inline)]
    pub attempts: Vec<AttemptReport>,
}
