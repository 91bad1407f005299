//! `GET /v1/course-pairs`: the course's published start/goal pairs on the built-in maps and
//! each lab example's start and goal, so a client (the dashboard's form) can offer them
//! without copying them.

use panda_planner_core::catalogue::named_pairs;
use panda_planner_core::scene::CoursePair;
use serde::Serialize;
use utoipa::ToSchema;

/// One start/goal pair and the built-in map (a course map or a lab example) it belongs to.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CoursePairReport {
    /// e.g. `map3-demo`, or `lab-shelf-demo` for a lab example's.
    pub name: &'static str,
    /// The built-in map (`GET /v1/maps/{name}`).
    pub map: &'static str,
    #[schema(value_type = crate::schema::JointValues)]
    pub start: [f64; 7],
    #[schema(value_type = crate::schema::JointValues)]
    pub goal: [f64; 7],
    /// Where the pair was published.
    pub source: &'static str,
}

/// `GET /v1/course-pairs`.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CoursePairList {
    #[schema(inline)]
    pub pairs: Vec<CoursePairReport>,
}

fn report(pair: &CoursePair) -> CoursePairReport {
    CoursePairReport {
        name: pair.name,
        map: pair.map,
        start: pair.start,
        goal: pair.goal,
        source: pair.source,
    }
}

/// Every course pair, official ones first, then the lab examples' pairs.
pub fn course_pair_list() -> CoursePairList {
    CoursePairList {
        pairs: named_pairs().map(|pair| report(&pair)).collect(),
    }
}
