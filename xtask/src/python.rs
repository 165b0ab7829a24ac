//! `cargo xtask python-test`: the Python package `bekker` (bekker-py) built, installed as a
//! user installs it, and tested with pytest against the `bdtm` command.
//!
//! Makes a virtual environment under `target/python-venv` when it is missing (`python3 -m
//! venv`), installs the pinned test requirements of `bekker-py/requirements-test.txt`
//! (maturin, pytest, hypothesis, numpy, mypy, matplotlib and the maps extra's packages: what
//! `cargo xtask python-env` does alone), then `pip install ./bekker-py`, builds `bdtm` and runs
//! `python -m pytest bekker-py/tests` with `BDTM_BIN` naming it, while it checks the package's
//! types and the tests' and examples' use of them beside it (`mypy --strict`: its `.pyi`
//! stubs and annotations).

use crate::step;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The target folder: `CARGO_TARGET_DIR`, else the workspace's `target`.
fn target(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

/// `cargo xtask python-env`: the test environment alone, `target/python-venv` with the
/// pinned requirements (mostly downloads and unpacking, which CI does while the workspace
/// compiles); returns the environment's Python.
pub fn environment(root: &Path) -> Result<PathBuf, String> {
    let venv = target(root).join("python-venv");
    let python = venv.join("bin/python");
    if !python.is_file() {
        step(
            Command::new("python3").args(["-m", "venv"]).arg(&venv),
            "python3 -m venv (Python 3.9 or later with its venv module is needed)",
        )?;
    }
    let requirements = root.join("bekker-py/requirements-test.txt");
    step(
        pip_install(&python).arg("-r").arg(&requirements),
        "pip install of bekker-py/requirements-test.txt",
    )?;
    Ok(python)
}

/// Runs the Python tests; `Ok(false)` when a test failed.
pub fn run(root: &Path) -> Result<bool, String> {
    let python = environment(root)?;
    let target = target(root);
    install(root, &target, &target.join("python-venv"))?;
    let scratch = target.join("python-test");
    std::fs::create_dir_all(&scratch)
        .map_err(|e| format!("cannot create {}: {e}", scratch.display()))?;
    step(
        Command::new(env!("CARGO"))
            .args(["build", "--quiet", "-p", "bdtm", "--bin", "bdtm"])
            .current_dir(root),
        "cargo build of bdtm",
    )?;
    // mypy checks the types on one core while pytest runs on the other: each mostly one
    // process, and one after the other they took a minute of CI's twenty.
    let (types_root, types_scratch, types_python) =
        (root.to_owned(), scratch.clone(), python.clone());
    let checked = std::thread::spawn(move || types(&types_root, &types_scratch, &types_python));
    // pytest runs in a scratch folder, so that its cache and hypothesis's examples are
    // written there and not into the source tree.
    let status = Command::new(&python)
        .args(["-m", "pytest", "-q"])
        .arg(root.join("bekker-py/tests"))
        .current_dir(&scratch)
        .env("BDTM_BIN", target.join("debug/bdtm"))
        .status()
        .map_err(|e| format!("cannot run pytest: {e}"))?;
    checked
        .join()
        .map_err(|_| "the mypy thread stopped".to_owned())??;
    Ok(status.success())
}

/// `pip install ./bekker-py`, as the README tells a user, with the pinned maturin of the
/// environment as its build backend (no download per run: `--no-build-isolation`, with the
/// environment's `bin` first on the PATH, where pip's backend looks for `maturin`). The
/// crate is built with the dev profile into the workspace's target folder, next to the
/// debug build `cargo test` has already made, so only the crate itself is compiled again;
/// the release profile's single codegen unit would take minutes on two cores.
fn install(root: &Path, target: &Path, venv: &Path) -> Result<(), String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![venv.join("bin")];
    paths.extend(std::env::split_paths(&path));
    let path = std::env::join_paths(paths).map_err(|e| format!("cannot set PATH: {e}"))?;
    step(
        pip_install(&venv.join("bin/python"))
            .args([
                "--no-build-isolation",
                "--force-reinstall",
                "--no-deps",
                "./bekker-py",
            ])
            .current_dir(root)
            .env("PATH", path)
            .env("CARGO_TARGET_DIR", target)
            .env("MATURIN_PEP517_ARGS", "--profile dev"),
        "pip install ./bekker-py",
    )
}

/// `python -m pip install`, quiet and without pip's version check, for the arguments to
/// follow.
fn pip_install(python: &Path) -> Command {
    let mut command = Command::new(python);
    command.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    command
}

/// `mypy --strict` over the package's source, the tests and the examples, which read the
/// installed package (its `py.typed` and stubs) as a user's code would; run in `scratch`,
/// where its cache goes.
fn types(root: &Path, scratch: &Path, python: &Path) -> Result<(), String> {
    let tests = root.join("bekker-py/tests");
    for (what, path) in [
        ("the package", root.join("bekker-py/python/bekker")),
        ("the tests", tests.clone()),
        ("the examples", root.join("examples/python")),
    ] {
        step(
            Command::new(python)
                .args(["-m", "mypy", "--strict", "--no-error-summary"])
                .arg(&path)
                .current_dir(scratch)
                .env("MYPYPATH", &tests),
            &format!("mypy --strict of {what}"),
        )?;
    }
    Ok(())
}
