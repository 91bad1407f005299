//! How a plan ended, on the wire: the `status` of a plan response. The service writes it
//! from the core's [`Status`]; the robot client reads it back and matches on it, so neither
//! side compares strings.

use panda_planner_core::planner::Status;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// What ended a plan: the `status` of a plan response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    Reached,
    Collision,
    LocalMinimum,
    MaxIterations,
    Timeout,
    Cancelled,
    FinalCheckFailed,
}

impl PlanStatus {
    /// The status as the wire spells it (the JSON string, and the metrics label).
    pub fn as_str(self) -> &'static str {
        match self {
            PlanStatus::Reached => "reached",
            PlanStatus::Collision => "collision",
            PlanStatus::LocalMinimum => "local_minimum",
            PlanStatus::MaxIterations => "max_iterations",
            PlanStatus::Timeout => "timeout",
            PlanStatus::Cancelled => "cancelled",
            PlanStatus::FinalCheckFailed => "final_check_failed",
        }
    }
}

impl std::fmt::Display for PlanStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl From<Status> for PlanStatus {
    fn from(status: Status) -> Self {
        match status {
            Status::Reached => PlanStatus::Reached,
            Status::Collision => PlanStatus::Collision,
            Status::LocalMinimum => PlanStatus::LocalMinimum,
            Status::MaxIterations => PlanStatus::MaxIterations,
            Status::Timeout => PlanStatus::Timeout,
            Status::Cancelled => PlanStatus::Cancelled,
            Status::FinalCheckFailed => PlanStatus::FinalCheckFailed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_status_is_spelled_as_the_core_spells_it_in_json_and_as_str() {
        let every = [
            Status::Reached,
            Status::Collision,
            Status::LocalMinimum,
            Status::MaxIterations,
            Status::Timeout,
            Status::Cancelled,
            Status::FinalCheckFailed,
        ];
        for status in every {
            let wire = PlanStatus::from(status);
            let json = serde_json::to_value(wire).unwrap();
            assert_eq!(json, status.as_str());
            assert_eq!(wire.as_str(), status.as_str());
            assert_eq!(wire.to_string(), status.as_str());
            assert_eq!(serde_json::from_value::<PlanStatus>(json).unwrap(), wire);
        }
    }

    #[test]
    fn an_unknown_status_is_refused() {
        assert!(serde_json::from_str::<PlanStatus>("\"arrived\"").is_err());
    }
}
