//! What every handler shares: limits (with the robot's collision meshes, loaded at start
//! from the installed assets), the dashboard's files, the planning pool, metrics, the access
//! policy and the shutdown flag.

use super::access::AccessControl;
use super::metrics::Metrics;
use super::pool::PlanPool;
use crate::api::RequestLimits;
use crate::api::experiment::ExperimentLimits;
use crate::config::{ConnectionLimits, CorsOrigins, ServeConfig};
use crate::core::collision::arm_meshes::LoadedMeshes;
use crate::robot_meshes::installed_arm_meshes;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use tokio::sync::Semaphore;

#[derive(Debug)]
pub struct Shared {
    pub limits: RequestLimits,
    pub max_path_rows: usize,
    pub max_body_bytes: usize,
    pub cors_origins: CorsOrigins,
    /// The dashboard's installed files.
    pub assets_dir: PathBuf,
    /// Bounds on open connections and on slow or idle clients.
    pub connections: ConnectionLimits,
    pub pool: PlanPool,
    pub experiment_limits: ExperimentLimits,
    /// One permit per worker experiments may hold; a cell holds one while it runs.
    pub experiment_slots: Arc<Semaphore>,
    /// Workers the attempts of one best-of-N plan request may hold at once.
    pub attempt_workers: usize,
    pub metrics: Metrics,
    /// Tokens and rate limits.
    pub access: AccessControl,
    shutting_down: AtomicBool,
}

/// Cheap to clone; handlers receive it through axum's `State`.
#[derive(Debug, Clone)]
pub struct AppState(pub Arc<Shared>);

impl AppState {
    pub fn new(config: &ServeConfig) -> Self {
        let pool = PlanPool::new(config.worker_count(), config.admission_capacity());
        let metrics = Metrics::new();
        metrics.workers.set(pool.workers() as i64);
        let limits = RequestLimits {
            arm_meshes: arm_meshes(config),
            ..config.request_limits()
        };
        let experiment_limits = ExperimentLimits {
            plan: limits.clone(),
            ..config.experiment_limits()
        };
        AppState(Arc::new(Shared {
            limits,
            max_path_rows: usize::try_from(config.max_path_rows).unwrap_or(usize::MAX),
            max_body_bytes: config.max_body_bytes,
            cors_origins: config.cors_origins.clone(),
            assets_dir: config.assets_dir.clone(),
            connections: config.connections.clone(),
            pool,
            experiment_limits,
            experiment_slots: Arc::new(Semaphore::new(config.experiment_worker_count())),
            attempt_workers: config.attempt_worker_count(),
            metrics,
            access: AccessControl::new(&config.access),
            shutting_down: AtomicBool::new(false),
        }))
    }

    /// From now on, plans are refused and `/readyz` answers 503.
    pub fn begin_shutdown(&self) {
        self.0.shutting_down.store(true, Ordering::Release);
    }

    pub fn is_shutting_down(&self) -> bool {
        self.0.shutting_down.load(Ordering::Acquire)
    }
}

/// The robot's collision meshes from the installed assets, or `None` with a warning: plans
/// then default to Franka's capsules and refuse `link_model: "meshes"`.
fn arm_meshes(config: &ServeConfig) -> Option<LoadedMeshes> {
    match installed_arm_meshes(&config.assets_dir) {
        Ok(meshes) => {
            tracing::info!("robot collision meshes loaded: link_model \"meshes\" is the default");
            Some(meshes)
        }
        Err(error) => {
            tracing::warn!(
                "{error}: link_model \"meshes\" is refused and the default stays \"capsules\""
            );
            None
        }
    }
}

impl std::ops::Deref for AppState {
    type Target = Shared;

    fn deref(&self) -> &Shared {
        &self.0
    }
}
