//! Repository tasks for the bekker workspace, run as `cargo xtask TASK`.
//!
//! The library half holds the tasks' logic so that tests can drive it; `main.rs` parses the
//! command line and does the file IO.

pub mod browser;
pub mod python;
pub mod validate;
