//! Every fenced shell command of the README works as shown: each ```sh block runs in a fresh
//! temporary directory holding a copy of `examples/`, with this build's `bdtm` first on the
//! PATH (and `cargo run --release --` read as `bdtm`, the binary built once). A block that
//! cannot run here says why on the line before its fence
//! (`<!-- readme-test: skip: REASON -->`); every other block must end with exit 0 and print
//! no error.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A README line number with a text.
type Numbered = (usize, String);

/// The README's shell blocks: (line of the fence, the commands), and the skipped ones with
/// their reasons.
fn blocks() -> (Vec<Numbered>, Vec<Numbered>) {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines: Vec<&str> = readme.lines().collect();
    let (mut run, mut skipped) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let fence = lines[i].trim_end();
        if matches!(fence, "```sh" | "```bash" | "```shell") {
            let start = i + 1;
            let mut end = start;
            while !lines[end].starts_with("```") {
                end += 1;
            }
            let body = lines[start..end].join("\n");
            let reason = i
                .checked_sub(1)
                .and_then(|p| lines[p].strip_prefix("<!-- readme-test: skip: "))
                .map(|r| r.trim_end_matches("-->").trim().to_owned());
            match reason {
                Some(reason) => skipped.push((i + 1, reason)),
                None => run.push((i + 1, body)),
            }
            i = end;
        }
        i += 1;
    }
    (run, skipped)
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn every_shell_command_of_the_readme_works_as_shown() {
    let (run, skipped) = blocks();
    assert!(run.len() >= 3, "the README's shell blocks were not found");
    // The skips are few and each gives its reason (the set-up commands, the server that runs
    // until stopped, the browser tests that install a browser, fuzzing, the Python package's
    // install and its maps extra's, which `cargo xtask python-test` runs).
    assert!(skipped.len() <= 6, "{skipped:?}");
    assert!(
        skipped.iter().all(|(_, reason)| reason.len() > 20),
        "{skipped:?}"
    );
    let scratch = std::env::temp_dir().join(format!("bdtm-readme-{}", std::process::id()));
    let bin = scratch.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let bdtm = bin.join("bdtm");
    if !bdtm.exists() {
        std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_bdtm"), &bdtm).unwrap();
    }
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for (line, body) in run {
        let dir = scratch.join(format!("block-{line}"));
        copy_dir(&root().join("examples"), &dir.join("examples"));
        let script = body
            .replace("cargo run --release -- ", "bdtm ")
            .replace("cargo run --release", "bdtm");
        assert!(
            !script.contains("cargo "),
            "README line {line}: a cargo command other than `cargo run --release` needs a skip reason"
        );
        let out = Command::new("bash")
            .args(["-euo", "pipefail", "-c", &script])
            .current_dir(&dir)
            .env("PATH", &path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && !stderr.contains("error"),
            "README line {line}: {script}\nexit {:?}\n{stderr}",
            out.status.code()
        );
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}

#[test]
fn the_help_examples_name_files_that_exist() {
    // Every file a `--help` example reads is in examples/ (files it writes may be new).
    let bdtm = env!("CARGO_BIN_EXE_bdtm");
    let mut named = 0;
    for command in [
        &[][..],
        &["run"],
        &["chart"],
        &["fit"],
        &["sweep"],
        &["soils"],
    ] {
        let out = Command::new(bdtm)
            .args(command)
            .arg("--help")
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        for example in help.lines().filter(|l| l.trim_start().starts_with("bdtm ")) {
            let words: Vec<&str> = example.split_whitespace().collect();
            for (i, word) in words.iter().enumerate() {
                let written = i > 0 && matches!(words[i - 1], "--output" | "--chart" | "--out");
                let file = [".toml", ".csv", ".json"].iter().any(|e| word.ends_with(e));
                if file && !written {
                    named += 1;
                    assert!(
                        word.starts_with("examples/") && root().join(word).exists(),
                        "{command:?} --help reads {word}, which is not in examples/"
                    );
                }
            }
        }
    }
    assert!(named >= 5, "{named}");
}

/// A TOML block the README labels with an example's name is that example's table: the
/// `[uncertainty]` block of the Risk section is examples/uncertain-clay.toml's (it once gave
/// kφ another distribution and left soil.n out).
#[test]
fn the_readmes_uncertainty_block_is_the_examples() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let (_, after) = readme
        .split_once("in the file's units (`examples/uncertain-clay.toml`):")
        .expect("the Risk section names its example");
    let block = after
        .split_once("```toml\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(block, _)| block)
        .unwrap();
    let shown: toml::Table = block.parse().unwrap();
    let file: toml::Table = std::fs::read_to_string(root().join("examples/uncertain-clay.toml"))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(shown["uncertainty"], file["uncertainty"]);
}
