//! The potential field's parameters, with the report's symbols, their defaults and the
//! ranges they must lie in.

use crate::robot::CONTROL_POINT_COUNT;
use thiserror::Error;

/// A field strength: one number for every control point, or one per control point in
/// [`crate::robot::CONTROL_POINT_NAMES`] order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gain {
    Uniform(f64),
    PerPoint([f64; CONTROL_POINT_COUNT]),
}

impl Gain {
    /// The strength at one control point.
    #[inline]
    pub fn at(&self, point: usize) -> f64 {
        match self {
            Gain::Uniform(g) => *g,
            Gain::PerPoint(g) => g[point],
        }
    }

    fn values(&self) -> impl Iterator<Item = (Option<usize>, f64)> + '_ {
        let per_point = match self {
            Gain::Uniform(g) => vec![(None, *g)],
            Gain::PerPoint(g) => g.iter().enumerate().map(|(i, v)| (Some(i), *v)).collect(),
        };
        per_point.into_iter()
    }
}

/// A parameter outside its valid range: the field (as `params.<name>`, with `[i]` for one
/// control point's gain), its value, and the rule.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field} = {value}: {rule}")]
pub struct ParamError {
    pub field: String,
    pub value: f64,
    pub rule: &'static str,
}

/// The artificial potential field's parameters (report §2, with its symbols).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApfParams {
    /// α: joint-space length of one normalised gradient step, rad.
    pub step_size: f64,
    /// ζ: attractive strength per control point.
    pub attractive_gain: Gain,
    /// η: repulsive strength per control point.
    pub repulsive_gain: Gain,
    /// ρ0: distance from a box within which it repels, m.
    pub influence_distance: f64,
    /// d: distance to a point's goal position beyond which attraction is conic, m.
    pub conic_threshold: f64,
    /// Joint-space distance to the goal that counts as reached, rad.
    pub tolerance: f64,
    /// Iteration cap.
    pub max_iterations: u64,
    /// ε of the local-minimum test: the last three steps all stayed within ε, rad.
    pub minimum_progress: f64,
    /// Largest change per joint of one random walk, rad.
    pub walk_size: f64,
    /// Random walks allowed before a local minimum ends the plan.
    pub max_random_walks: u32,
}

/// The largest iteration cap accepted; the deadline, not the cap, bounds the work.
pub const MAX_ITERATIONS_LIMIT: u64 = 1_000_000_000;

/// Defaults chosen by measurement (`cargo run --release --example tune_apf -- search`):
/// a coordinate search over every parameter's grid for the best success rate on the course
/// pairs and seeded random pairs; the book's planner page (`docs/src/planner.md`) says how
/// to read them.
impl Default for ApfParams {
    fn default() -> Self {
        ApfParams {
            step_size: 0.03,
            attractive_gain: Gain::Uniform(1.0),
            repulsive_gain: Gain::Uniform(0.001),
            influence_distance: 0.1,
            conic_threshold: 0.2,
            tolerance: 0.05,
            max_iterations: 5000,
            minimum_progress: 0.005,
            walk_size: 1.0,
            max_random_walks: 50,
        }
    }
}

/// `Ok` when `ok` holds and `value` is finite, else the error naming `field` and `rule`;
/// shared by every planner's parameter validation.
pub(crate) fn require(
    field: &str,
    value: f64,
    ok: bool,
    rule: &'static str,
) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError {
            field: field.to_string(),
            value,
            rule,
        })
    }
}

fn require_gain(field: &str, gain: &Gain) -> Result<(), ParamError> {
    for (point, value) in gain.values() {
        let name = match point {
            Some(i) => format!("{field}[{i}]"),
            None => field.to_string(),
        };
        require(&name, value, value >= 0.0, "must be a finite number >= 0")?;
    }
    Ok(())
}

impl ApfParams {
    /// Checks every parameter against its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        require(
            "params.step_size",
            p.step_size,
            p.step_size > 0.0 && p.step_size <= 1.0,
            "must be > 0 and <= 1",
        )?;
        require_gain("params.attractive_gain", &p.attractive_gain)?;
        require_gain("params.repulsive_gain", &p.repulsive_gain)?;
        require(
            "params.influence_distance",
            p.influence_distance,
            p.influence_distance > 0.0 && p.influence_distance <= 10.0,
            "must be > 0 and <= 10",
        )?;
        require(
            "params.conic_threshold",
            p.conic_threshold,
            p.conic_threshold > 0.0 && p.conic_threshold <= 10.0,
            "must be > 0 and <= 10",
        )?;
        require(
            "params.tolerance",
            p.tolerance,
            p.tolerance > 0.0 && p.tolerance <= 10.0,
            "must be > 0 and <= 10",
        )?;
        let iterations = p.max_iterations as f64;
        require(
            "params.max_iterations",
            iterations,
            (1..=MAX_ITERATIONS_LIMIT).contains(&p.max_iterations),
            "must be between 1 and 1000000000",
        )?;
        require(
            "params.minimum_progress",
            p.minimum_progress,
            p.minimum_progress >= 0.0 && p.minimum_progress <= 10.0,
            "must be >= 0 and <= 10",
        )?;
        require(
            "params.walk_size",
            p.walk_size,
            p.walk_size > 0.0 && p.walk_size <= 6.3,
            "must be > 0 and <= 6.3",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        ApfParams::default().validate().unwrap();
    }

    #[test]
    fn each_out_of_range_value_names_its_field_and_rule() {
        let base = ApfParams::default();
        let cases: [(ApfParams, &str); 7] = [
            (
                ApfParams {
                    step_size: 0.0,
                    ..base
                },
                "params.step_size = 0: must be > 0 and <= 1",
            ),
            (
                ApfParams {
                    step_size: f64::NAN,
                    ..base
                },
                "params.step_size = NaN: must be > 0 and <= 1",
            ),
            (
                ApfParams {
                    influence_distance: -1.0,
                    ..base
                },
                "params.influence_distance = -1: must be > 0 and <= 10",
            ),
            (
                ApfParams {
                    tolerance: f64::INFINITY,
                    ..base
                },
                "params.tolerance = inf: must be > 0 and <= 10",
            ),
            (
                ApfParams {
                    max_iterations: 0,
                    ..base
                },
                "params.max_iterations = 0: must be between 1 and 1000000000",
            ),
            (
                ApfParams {
                    walk_size: 7.0,
                    ..base
                },
                "params.walk_size = 7: must be > 0 and <= 6.3",
            ),
            (
                ApfParams {
                    repulsive_gain: Gain::PerPoint([
                        1.0, 1.0, -2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
                    ]),
                    ..base
                },
                "params.repulsive_gain[2] = -2: must be a finite number >= 0",
            ),
        ];
        for (params, message) in cases {
            assert_eq!(params.validate().unwrap_err().to_string(), message);
        }
    }

    #[test]
    fn a_billion_iterations_is_accepted() {
        let params = ApfParams {
            max_iterations: MAX_ITERATIONS_LIMIT,
            ..ApfParams::default()
        };
        params.validate().unwrap();
    }
}
