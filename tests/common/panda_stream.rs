//! The real `panda-stream` binary of this build and the joint-list form its flags take, for
//! the tests that run it as a process.

use std::path::PathBuf;

/// The `panda-stream` binary of this build. It belongs to the client crate, whose binaries
/// Cargo builds beside this package's when the whole workspace is built (the default).
pub fn panda_stream() -> PathBuf {
    let path = std::path::Path::new(env!("CARGO_BIN_EXE_panda-planner"))
        .with_file_name(format!("panda-stream{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} is missing: build the workspace (`cargo build --workspace`)",
        path.display()
    );
    path
}

/// Joint values as `--start` and `--goal` take them: comma-separated.
pub fn joints(q: &[f64]) -> String {
    q.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}
