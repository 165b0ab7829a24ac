//! Repository tasks for the bekker workspace, run as `cargo xtask TASK`.
//!
//! The repo-wide invariants (crate metadata, documentation headers, forbidden attributes)
//! are `#[test]`s in `xtask/tests/tidy.rs`, so `cargo test --workspace` checks them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bekker_report::evaluate;
use xtask::validate::{Examples, Validation};

const HELP: &str = "\
cargo xtask TASK

Tasks:
  validate [--check]   compare the model with the paper's golden case and the claims of its
                       Examples 1 and 2; write validation/REPORT.md (with --check: only
                       compare, and fail when the committed report is stale). Exits 1 when a
                       golden row fails or a claim's verdict differs from the committed report.
  browser-test [--release] [--screenshot PATH]
                       the calculator page of bdtm serve in a real browser: installs
                       Chromium (apt-get, as root) and playwright-core (npm ci) when missing,
                       starts bdtm serve (the debug build, or the release one) and runs
                       xtask/browser/calculator.test.mjs; the screenshot goes to
                       target/browser/calculator.png or PATH
  python-test          the Python package: makes target/python-venv when missing, installs
                       the pinned bekker-py/requirements-test.txt, pip install ./bekker-py,
                       builds bdtm and runs pytest on bekker-py/tests against it (and
                       mypy --strict beside it)
  python-env           only the environment of python-test: target/python-venv with the
                       pinned bekker-py/requirements-test.txt
  help                 print this message
";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn validate(check: bool) -> Result<bool, String> {
    let root = root();
    let examples = Examples::load(|name| {
        let path = root.join("examples").join(name);
        std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    })?;
    let validation = Validation::run(&examples, &evaluate)?;
    let markdown = validation.markdown();
    print!("{markdown}");
    let report_path = root.join("validation/REPORT.md");
    let committed = std::fs::read_to_string(&report_path).ok();
    let problems = validation.problems(committed.as_deref(), check);
    for problem in &problems {
        eprintln!("validate: {problem}");
    }
    if !check {
        std::fs::create_dir_all(root.join("validation")).map_err(|e| e.to_string())?;
        std::fs::write(&report_path, &markdown)
            .map_err(|e| format!("cannot write {}: {e}", report_path.display()))?;
        eprintln!("validate: wrote {}", report_path.display());
    }
    let ok = problems.is_empty();
    Ok(ok)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    match args.as_slice() {
        [] | ["help" | "--help" | "-h"] => {
            print!("{HELP}");
            ExitCode::SUCCESS
        }
        ["validate", rest @ ..] if rest.iter().all(|a| *a == "--check") => {
            match validate(!rest.is_empty()) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::from(1),
                Err(message) => {
                    eprintln!("validate: error: {message}");
                    ExitCode::from(2)
                }
            }
        }
        ["browser-test", rest @ ..] => {
            let mut options = xtask::browser::Options {
                screenshot: None,
                release: false,
            };
            let mut rest = rest.iter();
            while let Some(arg) = rest.next() {
                match (*arg, rest.clone().next()) {
                    ("--release", _) => options.release = true,
                    ("--screenshot", Some(path)) => {
                        options.screenshot = Some(PathBuf::from(path));
                        rest.next();
                    }
                    _ => {
                        eprintln!("browser-test: unknown option: {arg}\n\n{HELP}");
                        return ExitCode::from(2);
                    }
                }
            }
            match xtask::browser::run(&root(), &options) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::from(1),
                Err(message) => {
                    eprintln!("browser-test: error: {message}");
                    ExitCode::from(2)
                }
            }
        }
        ["python-env"] => match xtask::python::environment(&root()) {
            Ok(_) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("python-env: error: {message}");
                ExitCode::from(2)
            }
        },
        ["python-test"] => match xtask::python::run(&root()) {
            Ok(true) => ExitCode::SUCCESS,
            Ok(false) => ExitCode::from(1),
            Err(message) => {
                eprintln!("python-test: error: {message}");
                ExitCode::from(2)
            }
        },
        _ => {
            eprintln!(
                "xtask: unknown task or option: {}\n\n{HELP}",
                args.join(" ")
            );
            ExitCode::from(2)
        }
    }
}
