//! Getting a plan: `POST {server}/v1/plan` on the planning service, or a saved plan response
//! (what the service or `panda-planner plan` printed).

use super::link::ServerLink;
use super::plan::ReceivedPlan;
use super::token::BearerToken;
use super::trust::tls_failure;
use panda_planner_api::PlanRequest;
use panda_planner_api::map::MapSpec;
use panda_planner_core::robot::JointVector;
use serde_json::Value;
use std::time::Duration;
use thiserror::Error;

/// How long the client waits for the service to answer.
pub const REQUEST_TIMEOUT: Duration = Duration::from_secs(120);

/// What to ask the service for.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanQuery {
    /// A built-in map name, or the text of a course map file.
    pub map: MapSpec,
    pub start: JointVector,
    pub goal: JointVector,
    pub seed: Option<u64>,
    pub max_velocity_scaling_factor: Option<f64>,
    pub max_acceleration_scaling_factor: Option<f64>,
    /// The robot profile to plan for (the robot's own).
    pub robot: Option<String>,
}

/// Why no plan could be had.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FetchError {
    #[error("{0}")]
    Input(String),
    #[error("cannot reach the planning service at {url}: {reason}")]
    Unreachable { url: String, reason: String },
    #[error("the planning service at {url} is not verified by {trust}: {reason}")]
    Unverified {
        url: String,
        trust: String,
        reason: String,
    },
    #[error("the planning service refused the request ({status}): {detail}")]
    Refused { status: u16, detail: String },
    #[error("{source_name} is not a plan response: {reason}")]
    NotAPlan { source_name: String, reason: String },
}

impl PlanQuery {
    /// The request, without samples: the client evaluates the trajectory's segments itself.
    pub fn request(&self) -> PlanRequest {
        PlanRequest {
            map: self.map.clone(),
            start: self.start.as_slice().to_vec(),
            goal: self.goal.as_slice().to_vec(),
            params: Default::default(),
            seed: self.seed,
            attempts: None,
            best_by: None,
            timeout_ms: None,
            planner: None,
            link_model: None,
            link_radius: None,
            max_velocity_scaling_factor: self.max_velocity_scaling_factor,
            max_acceleration_scaling_factor: self.max_acceleration_scaling_factor,
            sample_period: None,
            robot: self.robot.clone(),
            floor: None,
        }
    }
}

/// Asks the service `link` names (e.g. `https://planner.lab:8443`) for a plan, sending
/// `token` as `Authorization: Bearer` when given.
pub async fn fetch_plan(
    link: &ServerLink,
    query: &PlanQuery,
    token: Option<&BearerToken>,
) -> Result<ReceivedPlan, FetchError> {
    let url = format!("{}/v1/plan", link.server.trim_end_matches('/'));
    let unreachable = |e: reqwest::Error| match tls_failure(&e) {
        Some(reason) => FetchError::Unverified {
            url: url.clone(),
            trust: link.trust.to_string(),
            reason,
        },
        None => FetchError::Unreachable {
            url: url.clone(),
            reason: error_chain(&e),
        },
    };
    let client = link.client(REQUEST_TIMEOUT).map_err(FetchError::Input)?;
    let mut request = client.post(&url).json(&query.request());
    if let Some(token) = token {
        request = request.header(reqwest::header::AUTHORIZATION, token.authorization());
    }
    let response = request.send().await.map_err(unreachable)?;
    let status = response.status();
    let body = response.bytes().await.map_err(unreachable)?;
    if !status.is_success() {
        let detail = serde_json::from_slice::<Value>(&body)
            .ok()
            .and_then(|problem| {
                problem
                    .get("detail")
                    .and_then(Value::as_str)
                    .map(str::to_string)
            })
            .unwrap_or_else(|| String::from_utf8_lossy(&body).into_owned());
        return Err(FetchError::Refused {
            status: status.as_u16(),
            detail,
        });
    }
    parse_plan(&body, &url)
}

/// An error and its causes: reqwest's own message says only "error sending request", the
/// causes say why (a certificate not trusted, a refused connection).
fn error_chain(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(error) = cause {
        text.push_str(": ");
        text.push_str(&error.to_string());
        cause = error.source();
    }
    text
}

/// Reads a saved plan response.
pub fn read_plan_file(path: &str) -> Result<ReceivedPlan, FetchError> {
    let bytes = std::fs::read(path)
        .map_err(|e| FetchError::Input(format!("--plan: cannot read {path:?}: {e}")))?;
    parse_plan(&bytes, path)
}

fn parse_plan(bytes: &[u8], source_name: &str) -> Result<ReceivedPlan, FetchError> {
    serde_json::from_slice(bytes).map_err(|e| FetchError::NotAPlan {
        source_name: source_name.to_string(),
        reason: e.to_string(),
    })
}
