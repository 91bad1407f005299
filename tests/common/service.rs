//! The planning service on a loopback port, in-process, for tests that talk to it over HTTP.

use super::dense_check::plan::recheck_plan;
use panda_planner::config::ServeConfig;
use panda_planner::http::{AppState, serve};
use serde_json::Value;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::thread::JoinHandle;

/// A running service; dropping it shuts the service down.
pub struct Service {
    pub addr: SocketAddr,
    /// Where the service finds the robot's meshes, for the dense re-check.
    assets_dir: PathBuf,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl Service {
    pub fn start() -> Self {
        Self::with_config(ServeConfig::for_tests())
    }

    pub fn with_config(config: ServeConfig) -> Self {
        let assets_dir = config.assets_dir.clone();
        let (addr_tx, addr_rx) = std::sync::mpsc::channel();
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let thread = std::thread::spawn(move || {
            let runtime = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(1)
                .enable_all()
                .build()
                .unwrap();
            runtime.block_on(async move {
                let listener = tokio::net::TcpListener::bind(config.addr).await.unwrap();
                addr_tx.send(listener.local_addr().unwrap()).unwrap();
                let shutdown = async {
                    let _ = stop_rx.await;
                };
                serve(listener, AppState::new(&config), shutdown)
                    .await
                    .unwrap();
            });
        });
        let addr = addr_rx.recv().expect("the service starts");
        Service {
            addr,
            assets_dir,
            stop: Some(stop_tx),
            thread: Some(thread),
        }
    }

    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// `GET path` with a real HTTP client: the JSON body.
    pub fn get(&self, path: &str) -> Value {
        let url = format!("{}{path}", self.url());
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        runtime.block_on(async {
            panda_planner_client::trust::install_ring_provider();
            reqwest::get(&url)
                .await
                .unwrap()
                .json::<Value>()
                .await
                .unwrap()
        })
    }

    /// `POST /v1/plan` with a real HTTP client: the status code and the JSON body, whose path
    /// and trajectory, when it reached, have passed the dense re-check.
    pub fn plan(&self, body: &Value) -> (u16, Value) {
        let url = format!("{}/v1/plan", self.url());
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        let answer = runtime.block_on(async {
            panda_planner_client::trust::install_ring_provider();
            let response = reqwest::Client::new()
                .post(&url)
                .json(body)
                .send()
                .await
                .unwrap();
            let status = response.status().as_u16();
            (status, response.json::<Value>().await.unwrap())
        });
        recheck_plan(body, &answer.1, &self.assets_dir);
        answer
    }
}

impl Drop for Service {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
