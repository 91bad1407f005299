//! The real `panda-planner serve` binary on an ephemeral loopback port, for the tests (and
//! the service bench) that need the process itself: its signals, threads and exit status.

#![allow(dead_code)] // each includer uses its own subset

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, ExitStatus, Output, Stdio};

/// The real `panda-planner serve` binary on an ephemeral loopback port, with info logs.
pub struct ServeProcess {
    pub child: Child,
    pub addr: String,
    logs: Option<std::thread::JoinHandle<Vec<String>>>,
}

impl ServeProcess {
    /// Starts the binary with `args` after `serve --addr 127.0.0.1:0 --log info` and waits
    /// until it logs the address it listens on; the log is drained from then on, so the
    /// process never blocks on a full pipe.
    pub fn start(args: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
            .args(["serve", "--addr", "127.0.0.1:0", "--log", "info"])
            .args(args)
            .stderr(Stdio::piped())
            .stdout(Stdio::null())
            .spawn()
            .expect("start panda-planner");
        let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
        let addr = loop {
            let line = lines
                .next()
                .expect("the server logs before exiting")
                .unwrap();
            if let Some(rest) = line.split("listening on ").nth(1) {
                break rest.split_whitespace().next().unwrap().to_string();
            }
        };
        let logs = std::thread::spawn(move || lines.map_while(Result::ok).collect());
        ServeProcess {
            child,
            addr,
            logs: Some(logs),
        }
    }

    /// Waits for the process to exit: its status and the log lines after the address.
    pub fn wait(mut self) -> (ExitStatus, String) {
        let status = self.child.wait().unwrap();
        let logs = self.logs.take().unwrap().join().unwrap().join("\n");
        (status, logs)
    }
}

impl Drop for ServeProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A finished command's result: `Ok` when it exited 0, else its stderr (what it said).
pub fn stderr_unless_success(output: Output) -> Result<(), String> {
    match output.status.success() {
        true => Ok(()),
        false => Err(String::from_utf8_lossy(&output.stderr).into_owned()),
    }
}
