//! Repository tasks for the bekker workspace, run as `cargo xtask TASK`.
//!
//! The repo-wide invariants (crate metadata, documentation headers, forbidden attributes)
//! are `#[test]`s in `xtask/tests/tidy.rs`, so `cargo test --workspace` checks them.

use std::process::ExitCode;

const HELP: &str = "\
cargo xtask TASK

Tasks:
  help    print this message
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("help" | "--help" | "-h") => {
            print!("{HELP}");
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("xtask: unknown task '{other}'\n\n{HELP}");
            ExitCode::from(2)
        }
    }
}
