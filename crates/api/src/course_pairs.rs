//! `GET /v1/course-pairs`: the course's published start/goal pairs on the built-in maps,
//! so a client (the dashboard's form) can offer them without copying them.

use panda_planner_core::scene::{COURSE_PAIRS, CoursePair};
use serde::Serialize;

/// One start/goal pair and the built-in map it belongs to.
#[derive(Debug, Clone, Serialize)]
pub struct CoursePairReport {
    pub name: &'static str,
    pub map: &'static str,
    pub start: [f64; 7],
    pub goal: [f64; 7],
    /// Where the pair was published.
    pub source: &'static str,
}

#[derive(Debug, Clone, Serialize)]
pub struct CoursePairList {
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

/// Every course pair, official ones first.
pub fn course_pair_list() -> CoursePairList {
    CoursePairList {
        pairs: COURSE_PAIRS.iter().map(report).collect(),
    }
}
