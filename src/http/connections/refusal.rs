//! The answer to a connection past the cap: a canned 503 problem document with
//! `Retry-After`, written without waiting, then the connection closed.
//!
//! # Behaviour
//!
//! The bytes go out in one non-blocking write into the new socket's empty send buffer, so
//! a refusal never waits on the client. A client whose request had already arrived may
//! see the close as a reset rather than read the 503; either way it is refused at once.

use crate::api::ApiError;
use crate::http::error::RETRY_AFTER_SECONDS;
use tokio::net::TcpStream;

pub struct Refusal(Vec<u8>);

impl Refusal {
    pub fn new(error: &ApiError) -> Self {
        let problem = error.problem();
        let body = serde_json::to_string(&problem).expect("problem documents serialize");
        let head = format!(
            "HTTP/1.1 {} {}\r\ncontent-type: application/problem+json\r\nretry-after: {RETRY_AFTER_SECONDS}\r\nconnection: close\r\ncontent-length: {}\r\n\r\n",
            problem.status,
            problem.title,
            body.len()
        );
        Refusal([head.into_bytes(), body.into_bytes()].concat())
    }

    /// Writes the refusal if the socket takes it at once; dropping `tcp` then closes it.
    pub fn send(&self, tcp: &TcpStream) {
        let _ = tcp.try_write(&self.0);
    }
}
