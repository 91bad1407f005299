//! An experiment document, validated and expanded: its problems (random pairs drawn), its
//! settings (the grid's product) and its seeds, and each cell's plan request.
//!
//! # Behaviour
//! [`Experiment::new`] refuses a document before anything runs, naming the field: an empty
//! list, a grid key also fixed, too many cells (checked before any pair is drawn), a
//! problem that cannot be planned, a grid value out of its range, or a setting that cannot
//! be planned with a problem. Every cell's plan request goes through
//! [`plan_job`], the validation of `POST /v1/plan`, so an
//! experiment accepts exactly the values a plan request accepts. Cells are numbered
//! `(problem × settings + setting) × seeds + seed position`.
//!
//! # Cost
//! Validation converts one plan request per grid value and one per problem and setting
//! (each builds its problem's validity checker); drawing random pairs costs one validity
//! check per draw. A cell's request is rebuilt from the document on demand, so the
//! expansion holds no per-cell state.

use super::document::{
    ExperimentRequest, GainChoice, MAX_SEEDS, ProblemSpec, SeedsSpec, ShapeName,
};
use super::events::{
    CellReport, ConvergenceReport, ExperimentProblem, ExperimentStart, ProblemReach, SettingSummary,
};
use crate::convert::{RequestLimits, floor, plan_job, robot_profile, scene};
use crate::error::{ApiError, ErrorKind};
use crate::map::MapSpec;
use crate::plan::{GainValue, PlanRequest};
use crate::status::PlanStatus;
use panda_planner_core::catalogue::{named_pair, named_pairs};
use panda_planner_core::collision::{LinkModel, LinkShape};
use panda_planner_core::experiment::stats::{
    Z_95, convergence_bands, median, percentile, wilson_interval,
};
use panda_planner_core::experiment::{
    CONVERGENCE_POINTS, CellOutcome, GainShape, GainStream, random_pairs, shaped_gain,
};
use panda_planner_core::pipeline::PlanJob;
use panda_planner_core::planner::apf::{ApfParams, Gain};
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::ops::Range;

/// The grid's keys in setting order, and whether each is a `params` key.
pub const GRID_KEYS: [(&str, bool); 18] = [
    ("step_size", true),
    ("attractive_gain", true),
    ("repulsive_gain", true),
    ("influence_distance", true),
    ("conic_threshold", true),
    ("tolerance", true),
    ("max_iterations", true),
    ("minimum_progress", true),
    ("walk_size", true),
    ("max_random_walks", true),
    ("planner", false),
    ("link_model", false),
    ("link_radius", false),
    ("robot", false),
    ("floor", false),
    ("max_velocity_scaling_factor", false),
    ("max_acceleration_scaling_factor", false),
    ("sample_period", false),
];

/// Most random pairs per problem a document may ask for.
pub const MAX_RANDOM_PAIRS: u32 = 1000;

/// The service's bounds on an experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentLimits {
    /// Most cells one experiment may have (`PANDA_PLANNER_MAX_EXPERIMENT_CELLS`).
    pub max_cells: usize,
    /// Every cell's plan request is held to these.
    pub plan: RequestLimits,
}

/// The default cell limit.
pub const DEFAULT_MAX_CELLS: usize = 10_000;

impl Default for ExperimentLimits {
    fn default() -> Self {
        ExperimentLimits {
            max_cells: DEFAULT_MAX_CELLS,
            plan: RequestLimits::default(),
        }
    }
}

/// One grid key and its values.
#[derive(Debug, Clone)]
struct Axis {
    key: &'static str,
    in_params: bool,
    values: Vec<Value>,
}

/// Which problem, setting and seed a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellId {
    pub index: usize,
    pub problem: usize,
    pub setting: usize,
    pub seed: u64,
}

/// A validated, expanded experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    problems: Vec<ExperimentProblem>,
    axes: Vec<Axis>,
    settings: usize,
    seeds: Vec<u64>,
    /// The fixed fields of every cell's plan request (`params` always present).
    base: Map<String, Value>,
    limits: RequestLimits,
}

/// Parses an experiment document's JSON body; errors name the JSON path of the offending
/// value, as for plans.
pub fn parse_experiment_request(body: &[u8]) -> Result<ExperimentRequest, ApiError> {
    crate::convert::parse_json_body(body)
}

fn seeds(spec: Option<&SeedsSpec>) -> Result<Vec<u64>, ApiError> {
    match spec {
        None => Ok(vec![0]),
        Some(SeedsSpec::Count(n)) => {
            if *n == 0 || *n > MAX_SEEDS as u64 {
                return Err(ApiError::invalid(format!(
                    "seeds = {n}: must be between 1 and {MAX_SEEDS}"
                )));
            }
            Ok((0..*n).collect())
        }
        Some(SeedsSpec::List(list)) => {
            if list.is_empty() || list.len() > MAX_SEEDS {
                return Err(ApiError::invalid(format!(
                    "seeds: {} seeds listed: must be between 1 and {MAX_SEEDS}",
                    list.len()
                )));
            }
            Ok(list.clone())
        }
    }
}

/// The grid's axes in setting order, refusing empty lists, an empty grid and keys also
/// fixed in `base`.
fn axes(request: &ExperimentRequest, base: &Map<String, Value>) -> Result<Vec<Axis>, ApiError> {
    let grid = serde_json::to_value(&request.grid).expect("grids serialize");
    let fixed_params = base.get("params").and_then(Value::as_object);
    let mut axes = Vec::new();
    for (key, in_params) in GRID_KEYS {
        let Some(values) = grid.get(key).and_then(Value::as_array) else {
            continue;
        };
        if values.is_empty() {
            return Err(ApiError::invalid(format!(
                "grid.{key}: empty list (give at least one value)"
            )));
        }
        let fixed = if in_params {
            fixed_params.is_some_and(|p| p.contains_key(key))
        } else {
            base.contains_key(key)
        };
        if fixed {
            let place = if in_params { "in params" } else { "at the top" };
            return Err(ApiError::invalid(format!(
                "grid.{key}: also fixed {place}; give it in one place"
            )));
        }
        axes.push(Axis {
            key,
            in_params,
            values: values.clone(),
        });
    }
    if axes.is_empty() {
        return Err(ApiError::invalid(
            "grid: no parameters (give at least one key with a list of values)",
        ));
    }
    Ok(axes)
}

/// The number of problems `problems` expands into.
fn problem_count(problems: &[ProblemSpec]) -> usize {
    problems
        .iter()
        .map(|p| match p {
            ProblemSpec::RandomPairs(r) => r.random_pairs as usize,
            _ => 1,
        })
        .sum()
}

impl Experiment {
    /// Validates and expands `request`; see the module's behaviour.
    pub fn new(request: ExperimentRequest, limits: &ExperimentLimits) -> Result<Self, ApiError> {
        if request.problems.is_empty() {
            return Err(ApiError::invalid(
                "problems: empty list (give at least one problem)",
            ));
        }
        let seeds = seeds(request.seeds.as_ref())?;
        let mut base = match serde_json::to_value(&request).expect("experiments serialize") {
            Value::Object(map) => map,
            _ => unreachable!("an experiment serializes to an object"),
        };
        for key in ["problems", "grid", "seeds"] {
            base.remove(key);
        }
        base.entry("params")
            .or_insert_with(|| Value::Object(Map::new()));
        let axes = axes(&request, &base)?;
        let settings = axes.iter().map(|a| a.values.len()).product::<usize>();
        let problems = problem_count(&request.problems);
        let cells = problems
            .saturating_mul(settings)
            .saturating_mul(seeds.len());
        if cells > limits.max_cells {
            return Err(ApiError::invalid(format!(
                "cells: {problems} problems × {settings} settings × {} seeds = {cells} cells is more than the limit of {} (PANDA_PLANNER_MAX_EXPERIMENT_CELLS)",
                seeds.len(),
                limits.max_cells
            )));
        }
        let mut experiment = Experiment {
            problems: Vec::new(),
            axes,
            settings,
            seeds,
            base,
            limits: limits.plan.clone(),
        };
        experiment.problems = experiment.expand_problems(&request)?;
        experiment.validate()?;
        Ok(experiment)
    }

    /// Every problem, random pairs drawn, in document order.
    fn expand_problems(
        &self,
        request: &ExperimentRequest,
    ) -> Result<Vec<ExperimentProblem>, ApiError> {
        let mut problems = Vec::new();
        for (i, spec) in request.problems.iter().enumerate() {
            match spec {
                ProblemSpec::CoursePair(p) => {
                    let Some(pair) = named_pair(&p.course_pair) else {
                        let known: Vec<&str> = named_pairs().map(|c| c.name).collect();
                        return Err(ApiError::invalid(format!(
                            "problems[{i}].course_pair: unknown course pair {:?} (course pairs: {})",
                            p.course_pair,
                            known.join(", ")
                        )));
                    };
                    problems.push(ExperimentProblem {
                        name: pair.name.to_string(),
                        map: MapSpec::Name(pair.map.to_string()),
                        start: pair.start.to_vec(),
                        goal: pair.goal.to_vec(),
                    });
                }
                ProblemSpec::Pair(p) => problems.push(ExperimentProblem {
                    name: p.name.clone().unwrap_or_else(|| format!("problems[{i}]")),
                    map: p.map.clone(),
                    start: p.start.clone(),
                    goal: p.goal.clone(),
                }),
                ProblemSpec::RandomPairs(r) => {
                    problems.extend(self.random_problems(
                        i,
                        r.random_pairs,
                        &r.map,
                        r.seed.unwrap_or(0),
                    )?);
                }
            }
        }
        Ok(problems)
    }

    /// `count` random pairs on `map`, valid for the fixed robot, floor and link radius with
    /// Franka's capsules.
    fn random_problems(
        &self,
        i: usize,
        count: u32,
        map: &MapSpec,
        seed: u64,
    ) -> Result<Vec<ExperimentProblem>, ApiError> {
        if count == 0 || count > MAX_RANDOM_PAIRS {
            return Err(ApiError::invalid(format!(
                "problems[{i}].random_pairs = {count}: must be between 1 and {MAX_RANDOM_PAIRS}"
            )));
        }
        let in_problem = |e: ApiError| ApiError::invalid(format!("problems[{i}].{}", e.detail));
        let fixed: PlanRequest = self.request_for(map, &[0.0; 7], &[0.0; 7], 0, &[])?;
        let robot = robot_profile("robot", fixed.robot.as_deref())?;
        let scene = scene(map, self.limits.max_boxes).map_err(in_problem)?;
        let scene = scene.with_floor(floor(fixed.floor.as_ref(), self.limits.default_floor)?);
        // Free for the capsules (which contain the segments) and, when loaded, for the
        // meshes (which the capsules do not contain), whichever the cells plan with.
        let margin = fixed.link_radius.unwrap_or(0.0);
        let capsules = LinkModel::new(LinkShape::Capsules, margin).unwrap_or(LinkModel::CAPSULES);
        let meshes = self
            .limits
            .arm_meshes
            .and_then(|meshes| LinkModel::with_meshes(meshes, margin).ok());
        let models: Vec<LinkModel> = std::iter::once(capsules).chain(meshes).collect();
        let pairs = random_pairs(&robot, &scene, &models, count as usize, seed).map_err(|e| {
            ApiError::invalid(format!("problems[{i}].random_pairs: {e} on this map"))
        })?;
        let prefix = match map {
            MapSpec::Name(name) => name.clone(),
            _ => format!("problems[{i}]"),
        };
        Ok(pairs
            .into_iter()
            .enumerate()
            .map(|(k, (start, goal))| ExperimentProblem {
                name: format!("{prefix}-random-{k}"),
                map: map.clone(),
                start: start.iter().copied().collect(),
                goal: goal.iter().copied().collect(),
            })
            .collect())
    }

    /// Refuses, naming the field, a problem that cannot be planned with the fixed values, a
    /// grid value that cannot (on the first problem), or a setting that cannot with a
    /// problem.
    fn validate(&self) -> Result<(), ApiError> {
        let seed = self.seeds[0];
        for (p, problem) in self.problems.iter().enumerate() {
            let request =
                self.request_for(&problem.map, &problem.start, &problem.goal, seed, &[])?;
            self.job(request).map_err(|e| {
                ApiError::invalid(format!("problems[{p}] ({}): {}", problem.name, e.detail))
            })?;
        }
        let first = &self.problems[0];
        for (a, axis) in self.axes.iter().enumerate() {
            for (v, value) in axis.values.iter().enumerate() {
                let request = self
                    .request_for(&first.map, &first.start, &first.goal, seed, &[(a, value)])
                    .and_then(|r| self.job(r));
                request.map_err(|e| {
                    ApiError::invalid(format!("grid.{}[{v}]: {}", axis.key, e.detail))
                })?;
            }
        }
        for (p, problem) in self.problems.iter().enumerate() {
            for s in 0..self.settings {
                let values = self.setting_values(s);
                let chosen: Vec<(usize, &Value)> = values.iter().copied().enumerate().collect();
                let request = self
                    .request_for(&problem.map, &problem.start, &problem.goal, seed, &chosen)
                    .and_then(|r| self.job(r));
                request.map_err(|e| {
                    ApiError::invalid(format!(
                        "problems[{p}] ({}), setting {s} ({}): {}",
                        problem.name,
                        describe(&self.setting_map(s)),
                        e.detail
                    ))
                })?;
            }
        }
        Ok(())
    }

    fn job(&self, request: PlanRequest) -> Result<PlanJob, ApiError> {
        plan_job(request, &self.limits)
    }

    /// The plan request of a problem with the fixed values and the chosen grid values
    /// (axis index, value), gains resolved for `seed`.
    fn request_for(
        &self,
        map: &MapSpec,
        start: &[f64],
        goal: &[f64],
        seed: u64,
        chosen: &[(usize, &Value)],
    ) -> Result<PlanRequest, ApiError> {
        let mut document = self.base.clone();
        document.insert(
            "map".into(),
            serde_json::to_value(map).expect("maps serialize"),
        );
        document.insert("start".into(), start.into());
        document.insert("goal".into(), goal.into());
        document.insert("seed".into(), seed.into());
        for (a, value) in chosen {
            let axis = &self.axes[*a];
            let value = resolved(axis.key, value, seed)?;
            if axis.in_params {
                document
                    .get_mut("params")
                    .and_then(Value::as_object_mut)
                    .expect("the base has params")
                    .insert(axis.key.into(), value);
            } else {
                document.insert(axis.key.into(), value);
            }
        }
        serde_json::from_value(Value::Object(document))
            .map_err(|e| ApiError::new(ErrorKind::MalformedBody, e.to_string()))
    }

    /// The grid values of setting `s`, one per axis.
    fn setting_values(&self, s: usize) -> Vec<&Value> {
        let mut rest = s;
        let mut values = vec![&Value::Null; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            values[a] = &axis.values[rest % axis.values.len()];
            rest /= axis.values.len();
        }
        values
    }

    /// Setting `s` as grid key → value.
    pub fn setting_map(&self, s: usize) -> BTreeMap<String, Value> {
        self.axes
            .iter()
            .zip(self.setting_values(s))
            .map(|(axis, value)| (axis.key.to_string(), value.clone()))
            .collect()
    }

    /// The grid's keys in setting order.
    pub fn grid_keys(&self) -> Vec<&'static str> {
        self.axes.iter().map(|a| a.key).collect()
    }

    /// Every cell.
    pub fn total(&self) -> usize {
        self.problems.len() * self.settings * self.seeds.len()
    }

    pub fn problems(&self) -> &[ExperimentProblem] {
        &self.problems
    }

    pub fn settings(&self) -> usize {
        self.settings
    }

    /// Which problem, setting and seed cell `index` is.
    pub fn cell(&self, index: usize) -> CellId {
        let seeds = self.seeds.len();
        CellId {
            index,
            problem: index / (self.settings * seeds),
            setting: (index / seeds) % self.settings,
            seed: self.seeds[index % seeds],
        }
    }

    /// Cell `index`'s plan request.
    pub fn cell_request(&self, index: usize) -> Result<PlanRequest, ApiError> {
        let id = self.cell(index);
        let problem = &self.problems[id.problem];
        let values = self.setting_values(id.setting);
        let chosen: Vec<(usize, &Value)> = values.into_iter().enumerate().collect();
        self.request_for(
            &problem.map,
            &problem.start,
            &problem.goal,
            id.seed,
            &chosen,
        )
    }

    /// Cell `index`'s plan job and request (validated when the experiment was; a failure
    /// here is a bug).
    pub fn cell_job(&self, index: usize) -> Result<(PlanJob, PlanRequest), ApiError> {
        let request = self.cell_request(index)?;
        Ok((self.job(request.clone())?, request))
    }

    /// The first event of a run of `cells`.
    pub fn start_event(&self, cells: Range<usize>) -> ExperimentStart {
        ExperimentStart {
            total: self.total(),
            from_cell: cells.start,
            to_cell: cells.end,
            problems: self.problems.clone(),
            settings: (0..self.settings).map(|s| self.setting_map(s)).collect(),
            seeds: self.seeds.clone(),
        }
    }

    /// Cell `index`'s event from its request and what it measured.
    pub fn report(&self, index: usize, request: &PlanRequest, outcome: &CellOutcome) -> CellReport {
        let id = self.cell(index);
        let mut request = serde_json::to_value(request).expect("plan requests serialize");
        if let Some(fields) = request.as_object_mut() {
            for key in ["map", "start", "goal"] {
                fields.remove(key);
            }
        }
        CellReport {
            index,
            problem: id.problem,
            setting: id.setting,
            seed: id.seed,
            values: self.setting_map(id.setting),
            status: PlanStatus::from(outcome.status),
            planner: outcome.planner.as_str().to_string(),
            iterations: outcome.iterations,
            random_walks: outcome.random_walks,
            path_length: outcome.path_length,
            planning_time_ms: outcome.planning_time.as_secs_f64() * 1e3,
            final_error: outcome.final_error,
            convergence: outcome.convergence.clone(),
            request,
        }
    }

    /// One summary per setting over `cells` (any subset of the experiment's cells).
    pub fn summaries(&self, cells: &[CellReport]) -> Vec<SettingSummary> {
        (0..self.settings)
            .map(|s| {
                let mine: Vec<&CellReport> = cells.iter().filter(|c| c.setting == s).collect();
                summary(s, self.setting_map(s), &mine, self.problems.len())
            })
            .collect()
    }
}

/// A grid value as the plan request takes it: gain shapes become numbers for `seed`.
fn resolved(key: &str, value: &Value, seed: u64) -> Result<Value, ApiError> {
    let stream = match key {
        "attractive_gain" => GainStream::Attractive,
        "repulsive_gain" => GainStream::Repulsive,
        _ => return Ok(value.clone()),
    };
    let choice: GainChoice = serde_json::from_value(value.clone())
        .map_err(|e| ApiError::new(ErrorKind::MalformedBody, e.to_string()))?;
    let default = match stream {
        GainStream::Attractive => ApfParams::default().attractive_gain,
        GainStream::Repulsive => ApfParams::default().repulsive_gain,
    };
    let (shape, base) = match choice {
        GainChoice::Value(v) => return Ok(serde_json::to_value(v).expect("gains serialize")),
        GainChoice::Shape(shape) => (shape, default.at(0)),
        GainChoice::Scaled(scaled) => {
            if !(scaled.scale.is_finite() && scaled.scale >= 0.0) {
                return Err(ApiError::invalid(format!(
                    "scale = {}: must be a finite number >= 0",
                    scaled.scale
                )));
            }
            (scaled.shape, scaled.scale)
        }
    };
    let shape = match shape {
        ShapeName::Scalar => GainShape::Scalar,
        ShapeName::Increasing => GainShape::Increasing,
        ShapeName::Gaussian => GainShape::Gaussian,
    };
    let gain = match shaped_gain(shape, base, seed, stream) {
        Gain::Uniform(g) => GainValue::Uniform(g),
        Gain::PerPoint(g) => GainValue::PerPoint(g.to_vec()),
    };
    Ok(serde_json::to_value(gain).expect("gains serialize"))
}

/// `step_size 0.01, planner "apf"`.
fn describe(values: &BTreeMap<String, Value>) -> String {
    let parts: Vec<String> = values.iter().map(|(k, v)| format!("{k} {v}")).collect();
    parts.join(", ")
}

fn reach(cells: &[&CellReport]) -> (usize, Option<f64>, Option<(f64, f64)>) {
    let reached = cells
        .iter()
        .filter(|c| c.status == PlanStatus::Reached)
        .count();
    let rate = (!cells.is_empty()).then(|| reached as f64 / cells.len() as f64);
    (reached, rate, wilson_interval(reached, cells.len(), Z_95))
}

/// The summary of setting `setting` over its `cells`.
fn summary(
    setting: usize,
    values: BTreeMap<String, Value>,
    cells: &[&CellReport],
    problems: usize,
) -> SettingSummary {
    let (reached, reach_rate, reach_interval) = reach(cells);
    let mut status_counts = BTreeMap::new();
    for cell in cells {
        *status_counts
            .entry(cell.status.as_str().to_string())
            .or_insert(0) += 1;
    }
    let times: Vec<f64> = cells.iter().map(|c| c.planning_time_ms).collect();
    let lengths: Vec<f64> = cells
        .iter()
        .filter(|c| c.status == PlanStatus::Reached)
        .map(|c| c.path_length)
        .collect();
    let iterations: Vec<f64> = cells.iter().map(|c| c.iterations as f64).collect();
    let curves: Vec<&[(usize, f64)]> = cells.iter().map(|c| c.convergence.as_slice()).collect();
    let bands = convergence_bands(&curves, CONVERGENCE_POINTS);
    let by_problem = (0..problems)
        .filter_map(|p| {
            let mine: Vec<&CellReport> = cells.iter().copied().filter(|c| c.problem == p).collect();
            if mine.is_empty() {
                return None;
            }
            let (reached, reach_rate, reach_interval) = reach(&mine);
            Some(ProblemReach {
                problem: p,
                cells: mine.len(),
                reached,
                reach_rate,
                reach_interval,
            })
        })
        .collect();
    SettingSummary {
        setting,
        values,
        cells: cells.len(),
        reached,
        reach_rate,
        reach_interval,
        status_counts,
        median_time_ms: median(&times),
        p95_time_ms: percentile(&times, 95.0),
        median_path_length: median(&lengths),
        median_iterations: median(&iterations),
        convergence: ConvergenceReport {
            rows: bands.rows,
            median: bands.median,
            q1: bands.q1,
            q3: bands.q3,
        },
        problems: by_problem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn experiment(document: Value) -> Result<Experiment, ApiError> {
        let body = serde_json::to_vec(&document).unwrap();
        Experiment::new(
            parse_experiment_request(&body)?,
            &ExperimentLimits::default(),
        )
    }

    fn refusal(document: Value) -> String {
        experiment(document).unwrap_err().detail
    }

    /// The issue's example, with fewer random pairs.
    fn example() -> Value {
        json!({
            "problems": [
                {"course_pair": "map3-demo"},
                {"map": "map2", "start": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
                 "goal": [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707]},
                {"random_pairs": 3, "map": "map1"}
            ],
            "grid": {"step_size": [0.01, 0.03], "attractive_gain": ["scalar", "increasing", "gaussian"]},
            "seeds": 5,
            "timeout_ms": 2000,
            "planner": "apf"
        })
    }

    #[test]
    fn the_issue_example_expands_into_problems_settings_and_seeds() {
        let e = experiment(example()).unwrap();
        assert_eq!(e.problems().len(), 5);
        assert_eq!(e.settings(), 6);
        assert_eq!(e.total(), 5 * 6 * 5);
        let names: Vec<&str> = e.problems().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "map3-demo",
                "problems[1]",
                "map1-random-0",
                "map1-random-1",
                "map1-random-2"
            ]
        );
        // The last key varies fastest; seeds are innermost.
        assert_eq!(
            e.setting_map(1),
            BTreeMap::from([
                ("step_size".to_string(), json!(0.01)),
                ("attractive_gain".to_string(), json!("increasing")),
            ])
        );
        assert_eq!(
            e.cell(37),
            CellId {
                index: 37,
                problem: 1,
                setting: 1,
                seed: 2
            }
        );
    }

    #[test]
    fn cell_requests_carry_the_fixed_values_the_setting_and_resolved_gains() {
        let e = experiment(example()).unwrap();
        // Problem 0, setting 2 (step 0.01, gaussian), seed position 3.
        let request = e.cell_request(2 * 5 + 3).unwrap();
        assert_eq!(request.planner.as_deref(), Some("apf"));
        assert_eq!((request.seed, request.timeout_ms), (Some(3), Some(2000)));
        assert_eq!(request.params.step_size, Some(0.01));
        let Some(GainValue::PerPoint(gains)) = &request.params.attractive_gain else {
            panic!("a gaussian gain is one value per control point: {request:?}");
        };
        assert!(gains.iter().all(|g| (0.0..=1.0).contains(g)));
        assert_eq!(
            e.cell_request(13).unwrap(),
            request,
            "the same cell, the same request"
        );
        assert_ne!(
            e.cell_request(14).unwrap().params,
            request.params,
            "another seed draws others"
        );
    }

    #[test]
    fn the_same_document_draws_the_same_random_pairs() {
        let (a, b) = (
            experiment(example()).unwrap(),
            experiment(example()).unwrap(),
        );
        assert_eq!(a.problems(), b.problems());
    }

    #[test]
    fn bad_documents_are_refused_naming_the_field() {
        let with = |patch: Value| {
            let mut document = example();
            for (k, v) in patch.as_object().unwrap() {
                document[k] = v.clone();
            }
            refusal(document)
        };
        let unknown = with(json!({"grid": {"alpha": [1]}}));
        assert!(
            unknown.starts_with("grid.alpha: unknown field `alpha`, expected one of `step_size`"),
            "{unknown}"
        );
        assert_eq!(
            with(json!({"grid": {}})),
            "grid: no parameters (give at least one key with a list of values)"
        );
        assert_eq!(
            with(json!({"grid": {"step_size": []}})),
            "grid.step_size: empty list (give at least one value)"
        );
        assert_eq!(
            with(json!({"grid": {"step_size": [0.01, 2]}})),
            "grid.step_size[1]: params.step_size = 2: must be > 0 and <= 1"
        );
        assert_eq!(
            with(json!({"grid": {"planner": ["apf", "rrt"]}})),
            "grid.planner: also fixed at the top; give it in one place"
        );
        assert_eq!(
            with(json!({"grid": {"step_size": [0.01]}, "params": {"step_size": 0.02}})),
            "grid.step_size: also fixed in params; give it in one place"
        );
        let unknown_planner = with(json!({"grid": {"link_model": ["segments", "capsule"]}}));
        assert!(
            unknown_planner
                .starts_with("grid.link_model[1]: link_model: unknown link model \"capsule\""),
            "{unknown_planner}"
        );
        assert_eq!(
            with(json!({"grid": {"attractive_gain": [{"shape": "gaussian", "scale": -1}]}})),
            "grid.attractive_gain[0]: scale = -1: must be a finite number >= 0"
        );
        assert_eq!(
            with(json!({"seeds": 0})),
            "seeds = 0: must be between 1 and 1000"
        );
        assert_eq!(
            with(json!({"problems": []})),
            "problems: empty list (give at least one problem)"
        );
        let pair = with(json!({"problems": [{"course_pair": "map9"}]}));
        assert!(
            pair.starts_with("problems[0].course_pair: unknown course pair \"map9\""),
            "{pair}"
        );
        let collision = with(
            json!({"problems": [{"map": {"boxes": [[-1, -1, -1, 1, 1, 1]]},
            "start": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707], "goal": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707]}]}),
        );
        assert!(
            collision.starts_with("problems[0] (problems[0]): start is in collision with box 0"),
            "{collision}"
        );
        let joints = with(json!({"problems": [{"map": "map1", "start": [0.0], "goal": [0.0]}]}));
        assert_eq!(
            joints,
            "problems[0] (problems[0]): start: expected 7 joint values, got 1"
        );
        let shape = with(json!({"problems": [{"map": "map1", "start": [0.0]}]}));
        assert!(
            shape.starts_with("problems[0]: missing field `goal`"),
            "{shape}"
        );
        let full = with(
            json!({"problems": [{"random_pairs": 2, "map": {"boxes": [[-2, -2, -2, 2, 2, 2]]}}]}),
        );
        assert_eq!(
            full,
            "problems[0].random_pairs: found only 0 of 2 valid pairs in 2000 draws on this map"
        );
    }

    #[test]
    fn too_many_cells_are_refused_naming_the_limit_before_pairs_are_drawn() {
        let body = serde_json::to_vec(&json!({
            "problems": [{"random_pairs": 1000, "map": "map1"}, {"course_pair": "map1-demo"}],
            "grid": {"step_size": [0.01, 0.02, 0.03]},
            "seeds": 4
        }))
        .unwrap();
        let limits = ExperimentLimits {
            max_cells: 50,
            ..ExperimentLimits::default()
        };
        let error = Experiment::new(parse_experiment_request(&body).unwrap(), &limits).unwrap_err();
        assert_eq!(
            error.detail,
            "cells: 1001 problems × 3 settings × 4 seeds = 12012 cells is more than the limit of 50 (PANDA_PLANNER_MAX_EXPERIMENT_CELLS)"
        );
    }

    #[test]
    fn a_setting_that_breaks_a_problem_is_named_with_both() {
        // A 0.5 m safety margin puts map1's demo start in collision.
        let detail = refusal(json!({
            "problems": [{"course_pair": "map1-demo"}],
            "grid": {"link_radius": [0.0, 0.5]},
            "link_model": "capsules"
        }));
        assert!(
            detail.starts_with("grid.link_radius[1]: start is in"),
            "{detail}"
        );
    }

    #[test]
    fn summaries_count_reach_with_its_interval_per_setting_and_problem() {
        let e = experiment(json!({
            "problems": [{"course_pair": "map1-demo"}, {"course_pair": "map3-demo"}],
            "grid": {"step_size": [0.01, 0.03]},
            "seeds": 2
        }))
        .unwrap();
        let cell = |index: usize, status: PlanStatus, time: f64| {
            let id = e.cell(index);
            CellReport {
                index,
                problem: id.problem,
                setting: id.setting,
                seed: id.seed,
                values: e.setting_map(id.setting),
                status,
                planner: "apf".into(),
                iterations: 10 * index as u64,
                random_walks: 0,
                path_length: index as f64,
                planning_time_ms: time,
                final_error: 0.0,
                convergence: vec![(0, 2.0), (10, 0.0)],
                request: json!({}),
            }
        };
        // Setting 0 is cells 0, 1 (problem 0) and 4, 5 (problem 1).
        let cells = [
            cell(0, PlanStatus::Reached, 1.0),
            cell(1, PlanStatus::LocalMinimum, 2.0),
            cell(4, PlanStatus::Reached, 3.0),
            cell(5, PlanStatus::Reached, 40.0),
            cell(2, PlanStatus::Collision, 5.0),
        ];
        let summaries = e.summaries(&cells);
        assert_eq!(summaries.len(), 2);
        let s = &summaries[0];
        assert_eq!((s.cells, s.reached, s.reach_rate), (4, 3, Some(0.75)));
        let (low, high) = s.reach_interval.unwrap();
        assert!(
            (low - 0.3006).abs() < 1e-3 && (high - 0.9544).abs() < 1e-3,
            "{low} {high}"
        );
        assert_eq!(
            s.status_counts,
            BTreeMap::from([("local_minimum".into(), 1), ("reached".into(), 3)])
        );
        assert_eq!((s.median_time_ms, s.p95_time_ms), (Some(2.5), Some(40.0)));
        assert_eq!(
            s.median_path_length,
            Some(4.0),
            "over the reached cells 0, 4, 5"
        );
        assert_eq!(
            s.problems
                .iter()
                .map(|p| (p.problem, p.reached))
                .collect::<Vec<_>>(),
            [(0, 1), (1, 2)]
        );
        assert_eq!(s.convergence.rows.len(), 11);
        assert_eq!(
            summaries[1].status_counts,
            BTreeMap::from([("collision".into(), 1)])
        );
        assert_eq!(summaries[1].median_path_length, None);
    }
}
