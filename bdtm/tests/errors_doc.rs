//! docs/errors.md, the catalogue of the CLI's errors, is true: every case in it, run as
//! shown, exits as shown and prints exactly the message shown.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Case {
    title: String,
    args: Vec<String>,
    exit: i32,
    file: Option<(String, Vec<u8>)>,
    message: String,
}

fn cases() -> Vec<Case> {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/errors.md"))
            .unwrap();
    let mut cases = Vec::new();
    for section in doc.split("\n### ").skip(1) {
        let title = section.lines().next().unwrap().to_owned();
        let command = section
            .lines()
            .find(|l| l.starts_with("Command: `bdtm "))
            .unwrap();
        let inner = &command["Command: `bdtm ".len()..];
        let (args, rest) = inner.split_once('`').unwrap();
        let exit: i32 = rest
            .trim_start_matches(" (exit code ")
            .trim_end_matches(')')
            .parse()
            .unwrap();
        let args: Vec<String> = args.split(' ').map(str::to_owned).collect();
        let blocks: Vec<(&str, String)> = section
            .split("```")
            .skip(1)
            .step_by(2)
            .map(|b| {
                let (lang, body) = b.split_once('\n').unwrap_or((b, ""));
                (lang, body.trim_end_matches('\n').to_owned())
            })
            .collect();
        let message = blocks.iter().find(|(l, _)| *l == "text").unwrap().1.clone();
        let input = blocks
            .iter()
            .find(|(l, _)| matches!(*l, "toml" | "json" | "csv"))
            .map(|(_, b)| {
                let mut bytes = b.clone().into_bytes();
                if !bytes.is_empty() {
                    bytes.push(b'\n');
                }
                bytes
            });
        let input = if section.contains("Input: the bytes `ff fe 00` followed by `garbage`.") {
            Some(b"\xff\xfe\x00garbage".to_vec())
        } else {
            input
        };
        // The input file is the first argument that names a file of the case.
        let file = input.map(|bytes| {
            let name = args
                .iter()
                .find(|a| a.ends_with(".toml") || a.ends_with(".json") || a.ends_with(".csv"))
                .unwrap()
                .clone();
            (name, bytes)
        });
        cases.push(Case {
            title,
            args,
            exit,
            file,
            message,
        });
    }
    cases
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdtm-errors-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_documented_error_is_what_the_cli_prints() {
    let cases = cases();
    assert!(cases.len() >= 45, "{} cases", cases.len());
    let dir = scratch();
    for case in cases {
        if let Some((name, bytes)) = &case.file {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        let out = Command::new(env!("CARGO_BIN_EXE_bdtm"))
            .args(&case.args)
            .current_dir(&dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(case.exit),
            "{}: {stderr}",
            case.title
        );
        let printed = if case.args[0].starts_with("--") || case.args[0] == "chart" {
            stderr.lines().next().unwrap_or_default().to_owned()
        } else {
            stderr.trim_end().to_owned()
        };
        assert_eq!(printed, case.message, "{}", case.title);
        assert!(!printed.contains("panicked"), "{}", case.title);
    }
}
