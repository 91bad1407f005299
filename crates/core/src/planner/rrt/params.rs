//! RRT-Connect's parameters, their defaults and the ranges they must lie in.

use crate::planner::apf::ParamError;
use crate::planner::apf::params::require;

/// The sampling planner's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtParams {
    /// Longest joint-space step one extension takes toward a sample, rad.
    pub range: f64,
    /// Cap on sampling rounds (one random sample, one extension, one connection attempt).
    pub max_iterations: u64,
    /// Cap on the nodes of each tree; both trees are allocated at this size up front, so the
    /// loop never reallocates.
    pub max_nodes: usize,
    /// Random shortcuts tried on the found path, after its greedy reduction.
    pub shortcut_attempts: u32,
}

impl Default for RrtParams {
    fn default() -> Self {
        RrtParams {
            range: 1.0,
            max_iterations: 1_000_000,
            max_nodes: 100_000,
            shortcut_attempts: 100,
        }
    }
}

impl RrtParams {
    /// Checks every parameter against its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        require(
            "rrt.range",
            p.range,
            p.range > 0.0 && p.range <= 10.0,
            "must be > 0 and <= 10",
        )?;
        require(
            "rrt.max_iterations",
            p.max_iterations as f64,
            (1..=1_000_000_000).contains(&p.max_iterations),
            "must be between 1 and 1000000000",
        )?;
        require(
            "rrt.max_nodes",
            p.max_nodes as f64,
            (2..=10_000_000).contains(&p.max_nodes),
            "must be between 2 and 10000000",
        )?;
        require(
            "rrt.shortcut_attempts",
            f64::from(p.shortcut_attempts),
            p.shortcut_attempts <= 1_000_000,
            "must be at most 1000000",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        RrtParams::default().validate().unwrap();
    }

    #[test]
    fn out_of_range_values_name_the_field_and_rule() {
        let base = RrtParams::default();
        let cases = [
            (
                RrtParams { range: 0.0, ..base },
                "rrt.range = 0: must be > 0 and <= 10",
            ),
            (
                RrtParams {
                    range: f64::NAN,
                    ..base
                },
                "rrt.range = NaN: must be > 0 and <= 10",
            ),
            (
                RrtParams {
                    max_iterations: 0,
                    ..base
                },
                "rrt.max_iterations = 0: must be between 1 and 1000000000",
            ),
            (
                RrtParams {
                    max_nodes: 1,
                    ..base
                },
                "rrt.max_nodes = 1: must be between 2 and 10000000",
            ),
        ];
        for (params, message) in cases {
            assert_eq!(params.validate().unwrap_err().to_string(), message);
        }
    }
}
