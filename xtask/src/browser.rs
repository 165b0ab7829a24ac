//! `cargo xtask browser-test`: the calculator page of `bdtm serve` in a real browser.
//!
//! Installs what is missing (Debian's Chromium with apt-get when run as root, the pinned
//! playwright-core of `xtask/browser/package-lock.json` with `npm ci`), builds `bdtm`, starts
//! `bdtm serve` on a free port and runs `xtask/browser/calculator.test.mjs` with Node's test
//! runner against it. The screenshot goes to `target/browser/calculator.png` unless
//! `--screenshot PATH` says where (`docs/calculator.png` is the committed one).

use crate::step;
use std::io::{BufRead as _, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// What `browser-test` was asked.
pub struct Options {
    /// Where to write the page's screenshot.
    pub screenshot: Option<PathBuf>,
    /// Serve with the release build (as a user runs it, for the redraw time the tests
    /// print) instead of the debug build `cargo test` has already built (CI's choice).
    pub release: bool,
}

/// Runs the browser tests; `Ok(false)` when a test failed.
pub fn run(root: &Path, options: &Options) -> Result<bool, String> {
    let chromium = chromium()?;
    let tests = root.join("xtask/browser");
    if !tests
        .join("node_modules/playwright-core/package.json")
        .is_file()
    {
        step(
            Command::new("npm")
                .args(["ci", "--no-audit", "--no-fund"])
                .current_dir(&tests),
            "npm ci (the pinned playwright-core)",
        )?;
    }
    let profile = if options.release { "release" } else { "debug" };
    let mut build = Command::new(env!("CARGO"));
    build.args(["build", "--quiet", "-p", "bdtm", "--bin", "bdtm"]);
    if options.release {
        build.arg("--release");
    }
    step(build.current_dir(root), "cargo build of bdtm")?;
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let bdtm = target.join(profile).join("bdtm");
    let scratch = target.join("browser");
    std::fs::create_dir_all(&scratch)
        .map_err(|e| format!("cannot create {}: {e}", scratch.display()))?;
    // A relative path is the caller's, not the test folder's (where node runs).
    let screenshot = match &options.screenshot {
        Some(path) => std::env::current_dir()
            .map_err(|e| format!("cannot read the current folder: {e}"))?
            .join(path),
        None => scratch.join("calculator.png"),
    };
    let server = Server::start(&bdtm)?;
    eprintln!(
        "browser-test: bdtm serve at {}, Chromium {}",
        server.url,
        chromium.display()
    );
    let status = Command::new("node")
        .args(["--test", "--test-concurrency=1", "calculator.test.mjs"])
        .current_dir(&tests)
        .env("BDTM_URL", &server.url)
        .env("BDTM_BIN", &bdtm)
        .env("BDTM_ROOT", root)
        .env("BDTM_SCRATCH", &scratch)
        .env("BDTM_SCREENSHOT", &screenshot)
        .env("CHROMIUM", &chromium)
        .status()
        .map_err(|e| format!("cannot run node: {e} (Node 18 or later is needed)"))?;
    drop(server);
    if status.success() {
        eprintln!("browser-test: screenshot in {}", screenshot.display());
    }
    Ok(status.success())
}

/// The Chromium to drive: `$CHROMIUM`, else one on the PATH, else Debian's installed with
/// apt-get when this runs as root.
fn chromium() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("CHROMIUM") {
        return Ok(PathBuf::from(path));
    }
    let find = || {
        ["chromium", "chromium-browser", "google-chrome"]
            .iter()
            .find_map(|name| on_path(name))
    };
    if let Some(path) = find() {
        return Ok(path);
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root {
        return Err("no Chromium found: install it (Debian: apt-get install chromium) or set CHROMIUM to a Chromium or Chrome binary".to_owned());
    }
    eprintln!("browser-test: installing Chromium (apt-get install chromium)");
    step(
        Command::new("apt-get").args(["update", "-qq"]),
        "apt-get update",
    )?;
    step(
        Command::new("apt-get")
            .args([
                "install",
                "-y",
                "-qq",
                "--no-install-recommends",
                "chromium",
                "fonts-dejavu-core",
            ])
            .env("DEBIAN_FRONTEND", "noninteractive"),
        "apt-get install chromium",
    )?;
    find().ok_or_else(|| "apt-get installed chromium, but it is not on the PATH".to_owned())
}

fn on_path(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|dir| dir.join(name))
            .find(|path| path.is_file())
    })
}

/// A `bdtm serve` on a free port, stopped when dropped.
struct Server {
    child: Child,
    url: String,
}

impl Server {
    fn start(bdtm: &Path) -> Result<Server, String> {
        let mut child = Command::new(bdtm)
            .args(["serve", "--port", "0"])
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", bdtm.display()))?;
        let mut line = String::new();
        if let Some(out) = child.stdout.as_mut() {
            BufReader::new(out)
                .read_line(&mut line)
                .map_err(|e| format!("cannot read bdtm serve's address: {e}"))?;
        }
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .map(str::to_owned);
        match url {
            Some(url) => Ok(Server { child, url }),
            None => {
                let _ = child.kill();
                Err(format!("bdtm serve printed no address: {line:?}"))
            }
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let _ = self.child.wait();
    }
}
