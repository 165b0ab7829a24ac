//! Repo-wide invariants, checked as tests (in the manner of rust-analyzer's tidy tests).

use std::fs;
use std::path::{Path, PathBuf};

/// The library crates, each publishable on its own.
const LIBRARIES: [&str; 9] = [
    "bekker-shear",
    "bekker-soil",
    "bekker-vehicle",
    "bekker-wes",
    "bekker-batch",
    "bekker-report",
    "bekker-files",
    "bekker-study",
    "bekker-charts",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits one level below the workspace root")
        .to_path_buf()
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Every `.rs` file below `dir`, skipping `target`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        if path.is_dir() {
            if name != "target" && name != ".git" {
                rust_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_library_is_publishable() {
    let root = root();
    for name in [
        "LICENSE-MIT",
        "LICENSE-APACHE",
        "README.md",
        "ARCHITECTURE.md",
        "Cargo.lock",
    ] {
        assert!(root.join(name).is_file(), "{name} is missing at the root");
    }
    for krate in LIBRARIES {
        let manifest = read(&root.join(krate).join("Cargo.toml"));
        for key in [
            "description = ",
            "readme = \"README.md\"",
            "keywords = ",
            "categories = ",
            "license.workspace = true",
            "version.workspace = true",
        ] {
            assert!(manifest.contains(key), "{krate}/Cargo.toml lacks `{key}`");
        }
        for file in ["README.md", "LICENSE-MIT", "LICENSE-APACHE"] {
            assert!(
                root.join(krate).join(file).exists(),
                "{krate}/{file} is missing"
            );
        }
    }
    let workspace = read(&root.join("Cargo.toml"));
    assert!(workspace.contains("license = \"MIT OR Apache-2.0\""));
    assert!(workspace.contains("missing_docs = \"deny\""));
}

#[test]
fn every_library_opens_with_its_job_and_a_doctest() {
    for krate in LIBRARIES {
        let lib = read(&root().join(krate).join("src/lib.rs"));
        assert!(
            lib.starts_with("//! # "),
            "{krate}/src/lib.rs must open with a //! heading"
        );
        for part in ["One job", "## Units", "## Invariants", "//! ```"] {
            assert!(lib.contains(part), "{krate}/src/lib.rs lacks `{part}`");
        }
    }
}

#[test]
fn no_should_panic_or_ignore() {
    let mut files = Vec::new();
    rust_files(&root(), &mut files);
    let this = Path::new(file!()).file_name().map(|n| n.to_owned());
    for path in files {
        if path.file_name().map(|n| n.to_owned()) == this {
            continue;
        }
        let text = read(&path);
        for attribute in ["#[should_panic", "#[ignore"] {
            assert!(
                !text.contains(attribute),
                "{} uses {attribute}",
                path.display()
            );
        }
    }
}

#[test]
fn library_code_has_no_panicking_calls() {
    // Bad input must be an error, never a panic: library sources (not tests) avoid the calls
    // that panic on a bad value.
    let forbidden = [
        ".unwrap()",
        ".expect(",
        "panic!(",
        "unreachable!(",
        "todo!(",
        "unimplemented!(",
    ];
    // The command's own code too: bad input is an exit code 2 there, never a panic; and the
    // Python package's, where a panic would cross into Python.
    for krate in LIBRARIES.iter().chain(&["bdtm", "bekker-py"]) {
        let mut files = Vec::new();
        rust_files(&root().join(krate).join("src"), &mut files);
        for path in files {
            let text = read(&path);
            // Doc comments may show `?`-free examples; only code lines count, up to a file's
            // unit tests (a `#[cfg(test)] mod tests` at its end), which are tests.
            let lines: Vec<&str> = text.lines().collect();
            let end = lines
                .windows(2)
                .position(|w| is_test_cfg(w[0]) && w[1].trim() == "mod tests {")
                .unwrap_or(lines.len());
            // The unit tests must end the file, or the code after them would go unchecked.
            if end < lines.len() {
                let close = lines[end..].iter().position(|l| *l == "}").map(|p| end + p);
                let last = lines.iter().rposition(|l| !l.trim().is_empty());
                assert_eq!(
                    close,
                    last,
                    "{}: code follows the unit tests",
                    path.display()
                );
            }
            for (number, line) in lines[..end].iter().enumerate() {
                let code = line.trim_start();
                if code.starts_with("//") {
                    continue;
                }
                for call in forbidden {
                    assert!(
                        !code.contains(call),
                        "{}:{} calls {call}",
                        path.display(),
                        number + 1
                    );
                }
            }
        }
    }
}

/// Whether a line is the `cfg` attribute of a unit-test module (`#[cfg(test)]`, or
/// `#[cfg(all(test, feature = "…"))]` for tests that need a feature).
fn is_test_cfg(line: &str) -> bool {
    let line = line.trim();
    line == "#[cfg(test)]" || (line.starts_with("#[cfg(all(test, ") && line.ends_with("))]"))
}

/// The code lines of a Rust file (comments left out).
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line.trim_start()))
        .filter(|(_, line)| !line.starts_with("//"))
}

/// The report crate's model module, the only place where rows are composed.
fn model_dir() -> PathBuf {
    root().join("bekker-report/src/model")
}

#[test]
fn only_the_model_composes_rows() {
    // The kernels a row is made of: the soil's thrust, strength, sinkage and compaction, the
    // shear curve's tractive force and effort, Janosi's thrust, the rigid wheel, the WES
    // conversions. Outside the model a front end asks the model for rows (or for a stage's
    // value), never the physics crates for a row's ingredients. Writing a row is held to the
    // model by the compiler (`Rows::set` is visible to the model alone).
    let kernels = [
        ".thrust(",
        ".strength(",
        ".sinkage(",
        "compaction_resistance",
        "grouser_thrust",
        "with_grousers",
        "_from_logs(",
        "janosi_thrust",
        "janosi_factor",
        ".tractive_force(",
        ".tractive_effort(",
        "normalized_at(",
        "mean_normalized",
        "optimum_slip(",
        "RigidWheel",
        ".wong_reece(&",
        "wong_reece_forces",
        ".bearing_capacity(",
        "cone_index(",
        "mobility_index(",
        "vehicle_cone_index(",
        "bekker_batch::evaluate",
        "evaluate_one(",
    ];
    let model = model_dir();
    let mut files = Vec::new();
    for krate in [
        "bekker-report",
        "bekker-files",
        "bekker-study",
        "bekker-charts",
        "bekker-py",
        "bdtm",
    ] {
        rust_files(&root().join(krate).join("src"), &mut files);
    }
    let outside: Vec<&PathBuf> = files.iter().filter(|p| !p.starts_with(&model)).collect();
    assert!(outside.len() > 5, "the front ends were not found");
    for path in outside {
        let text = read(path);
        for (number, line) in code_lines(&text) {
            for kernel in kernels {
                assert!(
                    !line.contains(kernel),
                    "{}:{number} calls {kernel}: rows are composed in bekker-report/src/model alone",
                    path.display()
                );
            }
        }
    }
}

/// The names of a manifest's `[dependencies]` table (not its dev-dependencies: a test may
/// read through a crate above the one it tests).
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut inside = false;
    for line in manifest.lines() {
        if line.starts_with('[') {
            inside = line == "[dependencies]";
        } else if inside && !line.is_empty() && !line.starts_with('#') {
            let end = line.find(['.', ' ', '=']).unwrap_or(line.len());
            names.push(line[..end].to_owned());
        }
    }
    names.sort();
    names
}

#[test]
fn the_crate_graph_is_the_layering() {
    // Cargo enforces the layering: a crate can name only what it depends on. This table is
    // the graph ARCHITECTURE.md draws, so that a new dependency is a decision made here and
    // there, not a line slipped into a manifest. The model (bekker-report) and everything
    // below it depend on none of the front ends' crates: no plotters, rayon, rand, toml,
    // serde_json, and none of the command's (clap, ctrlc, tempfile, httparse).
    let graph: [(&str, &[&str]); 11] = [
        ("bekker-shear", &["quadrature", "thiserror"]),
        (
            "bekker-soil",
            &["bekker-shear", "nalgebra", "serde", "thiserror"],
        ),
        ("bekker-vehicle", &["serde", "thiserror"]),
        (
            "bekker-wes",
            &[
                "bekker-shear",
                "bekker-soil",
                "bekker-vehicle",
                "serde",
                "thiserror",
            ],
        ),
        (
            "bekker-batch",
            &["bekker-shear", "bekker-soil", "bekker-wes", "thiserror"],
        ),
        (
            "bekker-report",
            &[
                "bekker-batch",
                "bekker-shear",
                "bekker-soil",
                "bekker-vehicle",
                "bekker-wes",
                "serde",
                "thiserror",
            ],
        ),
        (
            "bekker-files",
            &[
                "bekker-report",
                "bekker-shear",
                "bekker-soil",
                "bekker-vehicle",
                "bekker-wes",
                "csv",
                "serde",
                "serde_json",
                "thiserror",
                "toml",
                "toml_edit",
            ],
        ),
        (
            "bekker-study",
            &[
                "bekker-batch",
                "bekker-report",
                "bekker-shear",
                "bekker-soil",
                "bekker-vehicle",
                "bekker-wes",
                "libm",
                "nalgebra",
                "rand",
                "rand_chacha",
                "rand_distr",
                "rand_xoshiro",
                "rayon",
                "serde",
                "thiserror",
            ],
        ),
        (
            "bekker-charts",
            &[
                "bekker-files",
                "bekker-report",
                "bekker-shear",
                "bekker-soil",
                "bekker-study",
                "bekker-vehicle",
                "plotters",
                "rayon",
                "resvg",
                "thiserror",
            ],
        ),
        // The Python package: a layer over the libraries the command calls, pyo3 and the
        // numpy crate (evaluate's arrays), and rustc-hash for the scalar walk's keys by
        // address.
        (
            "bekker-py",
            &[
                "bekker-charts",
                "bekker-files",
                "bekker-report",
                "bekker-shear",
                "bekker-study",
                "numpy",
                "pyo3",
                "rayon",
                "rustc-hash",
                "serde",
                "serde_json",
            ],
        ),
        (
            "bdtm",
            &[
                "bekker-charts",
                "bekker-files",
                "bekker-report",
                "bekker-shear",
                "bekker-soil",
                "bekker-study",
                "bekker-vehicle",
                "clap",
                "ctrlc",
                "httparse",
                "percent-encoding",
                "rayon",
                "serde",
                "serde_json",
                "tempfile",
            ],
        ),
    ];
    for (krate, expected) in graph {
        let found = normal_dependencies(&read(&root().join(krate).join("Cargo.toml")));
        assert_eq!(
            found, expected,
            "{krate}'s dependencies are not the layering's"
        );
    }
    let listed: Vec<&str> = graph.iter().map(|(k, _)| *k).collect();
    for krate in LIBRARIES {
        assert!(listed.contains(&krate), "{krate} is not in the crate graph");
    }
}

#[test]
fn scenario_files_take_their_ranges_from_the_model_crates() {
    // Each input's allowed range is stated once, unit-free, by the crate that validates it
    // (`SoilInput`, `ShearInput`, `VehicleInput`, `OperatingInput`); the scenario-file boundary
    // only formats it in the file's units.
    let mut files = vec![root().join("bekker-files/src/file.rs")];
    rust_files(&root().join("bekker-files/src/file"), &mut files);
    assert!(files.len() >= 5, "{} files", files.len());
    for file in &files {
        let text = read(file);
        for range in ["(0, inf)", "[0, inf)", "[0, 1]", "[0, 90)", "[1, 1e12]"] {
            for (number, line) in code_lines(&text) {
                assert!(
                    !line.contains(range),
                    "{}:{number} states the range {range}",
                    file.display()
                );
            }
        }
    }
}

/// The scenario reader reads at once too: no function of the reader, its typed tables or
/// the adapter serde reads them through is over 80 lines (the converter, `convert.rs`, is
/// held to it with the rest of the crate by `the_charts_and_files_have_no_long_functions`).
#[test]
fn the_scenario_reader_has_no_long_functions() {
    let files: Vec<PathBuf> = ["file.rs", "file/de.rs", "file/read.rs", "file/schema.rs"]
        .iter()
        .chain(&["file/uncertainty.rs"])
        .map(|file| root().join("bekker-files/src").join(file))
        .collect();
    let mut long = Vec::new();
    for file in &files {
        for (line, length, signature) in long_functions(&read(file), 80) {
            long.push(format!(
                "{}:{line}: {length} lines: {signature}",
                file.display()
            ));
        }
    }
    assert_none_long(&long);
}

#[test]
fn readme_shows_the_two_set_up_commands_and_ci_runs_the_tests() {
    let readme = read(&root().join("README.md"));
    assert!(readme.contains("cargo run --release"));
    assert!(readme.contains("cargo test --workspace"));
    let ci = read(&root().join(".ci/run"));
    assert!(ci.contains("cargo test --workspace"));
    assert!(ci.contains("cargo clippy --workspace --all-targets -- -D warnings"));
    assert!(ci.contains("cargo xtask validate --check"));
    assert!(ci.contains("RUSTDOCFLAGS=\"-D warnings\" cargo doc --workspace --no-deps"));
}

#[test]
fn xtask_is_run_through_a_cargo_alias() {
    let config = read(&root().join(".cargo/config.toml"));
    assert!(config.contains("xtask = \"run --package xtask --\""));
}

#[test]
fn the_root_holds_only_the_projects_own_entries() {
    // Scratch output committed by mistake (a folder of test files, a file named "-") shows up
    // here first. Run where git is, as CI's clean checkout is.
    let out = std::process::Command::new("git")
        .args(["ls-files"])
        .current_dir(root())
        .output()
        .expect("git runs");
    assert!(out.status.success(), "git ls-files failed");
    let known = [
        ".cargo",
        ".ci",
        ".gitignore",
        "ARCHITECTURE.md",
        "Cargo.lock",
        "Cargo.toml",
        "LICENSE-APACHE",
        "LICENSE-MIT",
        "README.md",
        "bdtm",
        "bekker-py",
        "docs",
        "examples",
        "fuzz",
        "validation",
        "xtask",
    ];
    for path in String::from_utf8_lossy(&out.stdout).lines() {
        let top = path.split('/').next().unwrap_or(path);
        assert!(
            known.contains(&top) || LIBRARIES.contains(&top),
            "{path} is tracked, but {top} is not one of the project's top-level entries"
        );
    }
}

/// Whether `code` (a line without its indent) opens a function item: `fn`, after any of
/// the qualifiers and visibilities Rust allows before it.
fn opens_function(code: &str) -> bool {
    let mut rest = code;
    loop {
        let before = rest;
        for prefix in [
            "pub ",
            "const ",
            "unsafe ",
            "async ",
            "extern \"C\" ",
            "default ",
        ] {
            rest = rest.strip_prefix(prefix).unwrap_or(rest);
        }
        if let Some(visibility) = rest.strip_prefix("pub(") {
            rest = visibility.split_once(") ").map_or(rest, |(_, after)| after);
        }
        if rest == before {
            return rest.starts_with("fn ");
        }
    }
}

/// The functions of `text` longer than `limit` lines, as (first line, length, signature): a
/// function runs from its `fn` line to the line that closes its body at the same indent. A
/// declaration without a body (its signature ends in `;`) and a body on its signature's
/// last line (`{}`) are not long.
fn long_functions(text: &str, limit: usize) -> Vec<(usize, usize, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut long = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = line.trim_start();
        if !opens_function(code) {
            continue;
        }
        let indent = &line[..line.len() - code.len()];
        // The signature's last line: the first that ends in `{`, `{}` or `;`.
        let Some(open) = lines[i..].iter().position(|l| {
            let l = l.trim_end();
            l.ends_with('{') || l.ends_with(';') || l.ends_with("{}")
        }) else {
            continue;
        };
        if !lines[i + open].trim_end().ends_with('{') {
            continue;
        }
        let close = format!("{indent}}}");
        let end = lines[i + open..].iter().position(|l| l.trim_end() == close);
        if let Some(length) = end.map(|e| open + e + 1).filter(|&n| n > limit) {
            long.push((i + 1, length, code.to_owned()));
        }
    }
    long
}

/// The functions over 80 lines in the `.rs` files under `dirs` (relative to the root), each
/// as `file:line: length lines: signature`; at least `least` files must be found, so that a
/// moved directory fails the check rather than passing it empty.
fn long_functions_under(dirs: &[&str], least: usize) -> Vec<String> {
    let mut files = Vec::new();
    for dir in dirs {
        rust_files(&root().join(dir), &mut files);
    }
    assert!(files.len() >= least, "{} files", files.len());
    let mut long = Vec::new();
    for file in &files {
        for (line, length, signature) in long_functions(&read(file), 80) {
            long.push(format!(
                "{}:{line}: {length} lines: {signature}",
                file.display()
            ));
        }
    }
    long
}

/// Fails with the list of `long` functions (`long_functions_under`'s lines) unless it is
/// empty.
fn assert_none_long(long: &[String]) {
    assert!(
        long.is_empty(),
        "functions over 80 lines:\n{}",
        long.join("\n")
    );
}

/// The study engine and the batch kernel it calls read at once: no function of the
/// sweeps, the risk analysis, the engine they share or the kernel is over 80 lines.
#[test]
fn the_study_engine_has_no_long_functions() {
    let long = long_functions_under(&["bekker-study/src", "bekker-batch/src"], 10);
    assert_none_long(&long);
    // The check finds a long function where there is one, whatever its qualifiers, and
    // neither a declaration nor an empty body runs on into the next function.
    let body = "    let x = 1;\n".repeat(81);
    for signature in [
        "fn f()",
        "pub(crate) unsafe fn f()",
        "pub(in crate::a) const fn f()",
    ] {
        let text = format!("{signature} {{\n{body}}}\n");
        assert_eq!(long_functions(&text, 80).len(), 1, "{signature}");
        assert!(long_functions(&text, 90).is_empty(), "{signature}");
    }
    // A declaration and an empty body before a function of exactly 80 lines, in a trait.
    let eighty = format!(
        "    fn c() {{\n{}    }}\n",
        "        let x = 1;\n".repeat(78)
    );
    let in_trait =
        format!("trait T {{\n    fn a(\n        x: u8,\n    );\n    fn b() {{}}\n{eighty}}}\n");
    assert!(long_functions(&in_trait, 80).is_empty());
    assert_eq!(long_functions(&in_trait, 79).len(), 1);
}

/// The charts and the file formats read at once too: no function drawing a chart (the
/// scenario's, the risk analysis's, a fit's) or reading and writing a file (scenarios,
/// measurements and their fits) is over 80 lines, so that each can be checked by reading it.
#[test]
fn the_charts_and_files_have_no_long_functions() {
    let long = long_functions_under(&["bekker-charts/src", "bekker-files/src"], 10);
    assert_none_long(&long);
}

/// The physics crates, the report, the front ends and xtask read at once too: no function
/// of their sources is over 80 lines, but for the one table below, which is data, one arm a
/// row (each row's key, label, dimension and section), and reads best whole.
#[test]
fn the_other_crates_have_no_long_functions() {
    let dirs = [
        "bekker-soil/src",
        "bekker-shear/src",
        "bekker-vehicle/src",
        "bekker-wes/src",
        "bekker-report/src",
        "bekker-py/src",
        "bdtm/src",
        "xtask/src",
    ];
    let table = ("bekker-report/src/model/rows.rs", ": fn meta(self)");
    let long: Vec<String> = long_functions_under(&dirs, 30)
        .into_iter()
        .filter(|l| !(l.contains(table.0) && l.contains(table.1)))
        .collect();
    assert_none_long(&long);
}
