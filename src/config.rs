//! Service configuration: every setting has a flag and a `PANDA_PLANNER_*` variable (bearer
//! tokens excepted: see [`access`]).

pub mod access;

use crate::api::RequestLimits;
use crate::api::convert::DEFAULT_MAX_ATTEMPTS;
use crate::api::experiment::ExperimentLimits;
use crate::core::scene::Floor;
use axum::http::HeaderValue;
use clap::{Args, Parser, ValueEnum};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::str::FromStr;
use std::time::Duration;

mod connections;
mod tls;
pub use connections::ConnectionLimits;
pub use tls::TlsFiles;

/// Where `scripts/dashboard-assets.sh` installs the dashboard: `web/dist` of this crate, so
/// `cargo run` from a checkout finds it; images set `PANDA_PLANNER_ASSETS_DIR` instead.
pub const DEFAULT_ASSETS_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/web/dist");

/// How log lines are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line.
    Json,
}

#[derive(Debug, Clone, Args)]
pub struct ServeConfig {
    /// Address to listen on.
    #[arg(long, env = "PANDA_PLANNER_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Planning threads (default: one per core).
    #[arg(long, env = "PANDA_PLANNER_WORKERS", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub workers: Option<u16>,
    /// Threads of the async runtime, which accept connections, read requests and write
    /// answers; plans never run on them (default: one per 8 cores, at least one).
    #[arg(long, env = "PANDA_PLANNER_ASYNC_THREADS", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub async_threads: Option<u16>,
    /// Requests that may wait for a worker, per worker; beyond them the answer is 503.
    #[arg(long, env = "PANDA_PLANNER_QUEUE_PER_WORKER", default_value_t = 4)]
    pub queue_per_worker: u16,
    /// Deadline of a plan that gives no `timeout_ms`.
    #[arg(long, env = "PANDA_PLANNER_DEFAULT_TIMEOUT_MS", default_value_t = 5_000,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub default_timeout_ms: u64,
    /// Largest `timeout_ms` a request may ask for.
    #[arg(long, env = "PANDA_PLANNER_MAX_TIMEOUT_MS", default_value_t = 60_000,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_timeout_ms: u64,
    /// Largest request body, bytes (larger ones get 413).
    #[arg(long, env = "PANDA_PLANNER_MAX_BODY_BYTES", default_value_t = 1 << 20)]
    pub max_body_bytes: usize,
    /// Most boxes one map may have.
    #[arg(long, env = "PANDA_PLANNER_MAX_BOXES", default_value_t = 1000)]
    pub max_boxes: usize,
    /// Most cells (problems × settings × seeds) one experiment may have.
    #[arg(
        long,
        env = "PANDA_PLANNER_MAX_EXPERIMENT_CELLS",
        default_value_t = 10_000
    )]
    pub max_experiment_cells: usize,
    /// Planning threads all experiments together may hold (default: half the workers, at
    /// least one), so interactive plans always find a worker no experiment holds.
    #[arg(long, env = "PANDA_PLANNER_EXPERIMENT_WORKERS", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub experiment_workers: Option<u16>,
    /// Most `attempts` one best-of-N plan request may ask for.
    #[arg(long, env = "PANDA_PLANNER_MAX_ATTEMPTS", default_value_t = DEFAULT_MAX_ATTEMPTS,
          value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub max_attempts: u32,
    /// Most path rows in a response (the first and last are always kept).
    #[arg(long, env = "PANDA_PLANNER_MAX_PATH_ROWS", default_value_t = 1000,
          value_parser = clap::value_parser!(u64).range(2..))]
    pub max_path_rows: u64,
    /// Origins allowed by CORS, comma-separated, each `scheme://host[:port]` as a browser
    /// sends it; `*` allows any. Empty: no CORS headers.
    #[arg(long, env = "PANDA_PLANNER_CORS_ORIGINS", default_value = "", hide_default_value = true,
          value_parser = CorsOrigins::from_str)]
    pub cors_origins: CorsOrigins,
    /// Log line format.
    #[arg(long, env = "PANDA_PLANNER_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
    /// Log filter in `tracing-subscriber` EnvFilter syntax.
    #[arg(long, env = "PANDA_PLANNER_LOG", default_value = "info")]
    pub log: String,
    /// A floor for every plan that does not set `floor` itself: its height in metres (0 to
    /// 0.14; the course's is 0.05). No floor unless set.
    #[arg(long, env = "PANDA_PLANNER_FLOOR", value_parser = floor_height)]
    pub floor: Option<Floor>,
    /// The dashboard's installed files (`scripts/dashboard-assets.sh` fills it), served at
    /// `/` and `/assets/`. When it is missing, `/` says how to install it.
    #[arg(long, env = "PANDA_PLANNER_ASSETS_DIR", default_value = DEFAULT_ASSETS_DIR)]
    pub assets_dir: PathBuf,
    #[command(flatten)]
    pub connections: ConnectionLimits,
    #[command(flatten)]
    pub tls: TlsFiles,
    /// Tokens, their scopes and rate limits.
    #[command(flatten)]
    pub access: access::AccessConfig,
}

/// The cores this process may use (cgroup quotas included).
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A `--floor` / `PANDA_PLANNER_FLOOR` value: a height in metres.
fn floor_height(text: &str) -> Result<Floor, String> {
    let height: f64 = text
        .trim()
        .parse()
        .map_err(|e| format!("{text:?} is not a number of metres ({e})"))?;
    Floor::new(height).map_err(|e| e.to_string())
}

/// The `--cors-origins` list: comma-separated entries, blank ones (an empty variable, a
/// trailing comma) naming nothing.
///
/// CORS compares origins byte for byte, so an entry no browser could send (a trailing slash,
/// a path, upper case, a missing scheme) would silently allow nothing: it is refused at
/// start instead, naming the entry and the rule.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CorsOrigins(pub Vec<CorsOrigin>);

impl FromStr for CorsOrigins {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        text.split(',')
            .filter(|entry| !entry.trim().is_empty())
            .map(CorsOrigin::from_str)
            .collect::<Result<_, _>>()
            .map(CorsOrigins)
    }
}

/// One `--cors-origins` entry: any origin, or one origin exactly as a browser writes it in
/// its `Origin` header.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CorsOrigin {
    /// `*`
    Any,
    /// `scheme://host[:port]`
    Exact(HeaderValue),
}

impl FromStr for CorsOrigin {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let origin = text.trim();
        if origin == "*" {
            return Ok(CorsOrigin::Any);
        }
        let refuse = |why: &str| {
            format!(
                "{origin:?} is not an origin ({why}): --cors-origins and PANDA_PLANNER_CORS_ORIGINS take scheme://host[:port] as a browser sends it, e.g. https://lab.example:8443, or * for any"
            )
        };
        let (scheme, authority) = origin
            .split_once("://")
            .ok_or_else(|| refuse("no scheme://"))?;
        let scheme_ok = scheme.starts_with(|c: char| c.is_ascii_lowercase())
            && scheme
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "+-.".contains(c));
        if !scheme_ok {
            return Err(refuse(
                "the scheme must be lower-case letters, digits, +, - or .",
            ));
        }
        if authority.contains(['/', '?', '#']) {
            return Err(refuse(
                "a path, query or fragment, which browsers never send",
            ));
        }
        // An IPv6 host is bracketed; otherwise a port follows the last colon.
        let (host, port) = match authority.strip_prefix('[') {
            Some(bracketed) => match bracketed.split_once(']') {
                Some((host, "")) => (host, None),
                Some((host, rest)) => (host, Some(rest.strip_prefix(':').unwrap_or(rest))),
                None => return Err(refuse("an unclosed [")),
            },
            None => match authority.rsplit_once(':') {
                Some((host, port)) => (host, Some(port)),
                None => (authority, None),
            },
        };
        let host_ok = !host.is_empty()
            && host
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "-.:".contains(c));
        if !host_ok {
            return Err(refuse(
                "the host must be lower-case letters, digits, - and . (an IPv6 address in [])",
            ));
        }
        if port.is_some_and(|p| !p.bytes().all(|b| b.is_ascii_digit()) || p.parse::<u16>().is_err())
        {
            return Err(refuse("the port must be a number from 0 to 65535"));
        }
        HeaderValue::from_str(origin)
            .map(CorsOrigin::Exact)
            .map_err(|e| refuse(&e.to_string()))
    }
}

#[derive(Parser)]
struct DefaultsOnly {
    #[command(flatten)]
    config: ServeConfig,
}

impl ServeConfig {
    /// The configuration from `PANDA_PLANNER_*` variables and defaults alone.
    pub fn from_env_and_defaults() -> Self {
        DefaultsOnly::parse_from(["panda-planner"]).config
    }

    /// Worker threads: the configured count, or one per core.
    pub fn worker_count(&self) -> usize {
        match self.workers {
            Some(n) => usize::from(n),
            None => cores(),
        }
    }

    /// Async runtime threads: the configured count, or one per 8 cores (at least one). The
    /// async side of a plan takes a few percent of the core that planned it, so more
    /// threads would only contend with the planning threads for the cores: on 2 cores, one
    /// async thread instead of two gave 1-12 % more throughput with two workers.
    pub fn async_thread_count(&self) -> usize {
        match self.async_threads {
            Some(n) => usize::from(n),
            None => cores().div_ceil(8),
        }
    }

    /// Requests admitted at once: running plus waiting.
    pub fn admission_capacity(&self) -> usize {
        self.worker_count() * (1 + usize::from(self.queue_per_worker))
    }

    /// Workers experiments may hold: the configured count (at most every worker), or half
    /// the workers, at least one.
    pub fn experiment_worker_count(&self) -> usize {
        match self.experiment_workers {
            Some(n) => usize::from(n).min(self.worker_count()),
            None => self.half_the_workers(),
        }
    }

    /// Workers the attempts of one best-of-N request may hold at once: half the workers, at
    /// least one, so that one request never holds every worker.
    pub fn attempt_worker_count(&self) -> usize {
        self.half_the_workers()
    }

    fn half_the_workers(&self) -> usize {
        (self.worker_count() / 2).max(1)
    }

    pub fn experiment_limits(&self) -> ExperimentLimits {
        ExperimentLimits {
            max_cells: self.max_experiment_cells,
            plan: self.request_limits(),
        }
    }

    pub fn request_limits(&self) -> RequestLimits {
        RequestLimits {
            max_boxes: self.max_boxes,
            default_timeout: Duration::from_millis(
                self.default_timeout_ms.min(self.max_timeout_ms),
            ),
            max_timeout: Duration::from_millis(self.max_timeout_ms),
            default_floor: self.floor,
            max_attempts: self.max_attempts,
            // The service adds the meshes it loads at start (`http::state`).
            arm_meshes: None,
        }
    }

    /// The configuration a test server uses: an ephemeral loopback port, quiet logs.
    pub fn for_tests() -> Self {
        let mut config = Self::from_env_and_defaults();
        config.addr = SocketAddr::from(([127, 0, 0, 1], 0));
        config.log = "warn".into();
        config
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_as_browsers_send_them_are_kept_and_blank_entries_name_none() {
        let parsed: CorsOrigins = " https://lab.example, http://[::1]:8080,,http://10.0.0.2:3000,"
            .parse()
            .unwrap();
        let exact = |o: &'static str| CorsOrigin::Exact(HeaderValue::from_static(o));
        assert_eq!(
            parsed.0,
            [
                exact("https://lab.example"),
                exact("http://[::1]:8080"),
                exact("http://10.0.0.2:3000")
            ]
        );
        assert_eq!("*".parse::<CorsOrigins>().unwrap().0, [CorsOrigin::Any]);
        assert!("".parse::<CorsOrigins>().unwrap().0.is_empty());
    }

    #[test]
    fn an_entry_no_browser_sends_is_refused_naming_it_and_the_rule() {
        for (entry, rule) in [
            ("lab.example", "no scheme://"),
            ("https://lab.example/", "a path, query or fragment"),
            ("https://Lab.example", "the host must be lower-case"),
            ("HTTPS://lab.example", "the scheme must be lower-case"),
            ("https://:8080", "the host must be"),
            ("https://lab.example:99999", "the port must be a number"),
            ("https://lab.example:80x", "the port must be a number"),
            ("http://[::1", "an unclosed ["),
            ("null", "no scheme://"),
        ] {
            let error = format!("https://ok.example,{entry}")
                .parse::<CorsOrigins>()
                .unwrap_err();
            assert!(
                error.starts_with(&format!("{entry:?} is not an origin ({rule}")),
                "{entry}: {error}"
            );
            assert!(error.contains("PANDA_PLANNER_CORS_ORIGINS"), "{error}");
        }
    }
}
