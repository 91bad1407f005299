//! The HTTP service over a real TCP listener on an ephemeral loopback port, driven by a
//! real HTTP client (reqwest), plus the real binary for signal handling.

mod access;
mod best_of;
mod concurrency;
mod dashboard;
mod endpoints;
mod errors;
mod experiments;
mod lab_examples;
mod meshes;
mod objects;
mod safety;
mod shutdown;
mod slow_clients;
mod threads;
mod util;
