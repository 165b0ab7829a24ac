//! Repository tasks for the bekker workspace, run as `cargo xtask TASK`.
//!
//! The library half holds the tasks' logic so that tests can drive it; `main.rs` parses the
//! command line and does the file IO.

pub mod browser;
pub mod python;
pub mod validate;

/// Runs `command`, failing with `what` when it cannot start or fails: the tasks' steps that
/// run other programs (npm, pip, cargo, node, pytest).
pub(crate) fn step(command: &mut std::process::Command, what: &str) -> Result<(), String> {
    let status = command
        .status()
        .map_err(|e| format!("{what}: cannot start: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}
