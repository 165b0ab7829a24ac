//! The `bdtm` binary as a user runs it.

use std::process::Command;

use bekker_report::{Scenario, evaluate};

fn bdtm(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args(args)
        .output()
        .expect("the bdtm binary runs")
}

#[test]
fn no_arguments_print_the_golden_table() {
    let out = bdtm(&[]);
    assert!(out.status.success());
    let expected = evaluate(&Scenario::spreadsheet().unwrap())
        .unwrap()
        .render_text();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), expected);
}

#[test]
fn json_format_prints_parseable_json() {
    let out = bdtm(&["--format", "json"]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let expected = evaluate(&Scenario::spreadsheet().unwrap())
        .unwrap()
        .to_json();
    assert_eq!(json, expected);
}

#[test]
fn bad_arguments_exit_non_zero_with_a_message() {
    let out = bdtm(&["--format", "pdf"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("pdf") && stderr.contains("table"),
        "{stderr}"
    );
}
