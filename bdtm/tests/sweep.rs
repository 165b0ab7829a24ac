//! `bdtm sweep` as a user runs it: the CSV streamed to a file and standard output, the JSON
//! summary, a bad axis refused with exit code 2 (the library's sweeps are
//! `bekker-study/tests/sweep.rs`).

use std::path::Path;
use std::process::Command;

#[test]
fn the_command_streams_csv_and_prints_a_json_summary() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/spreadsheet.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args([
            "sweep",
            example.to_str().unwrap(),
            "--vary",
            "vehicle.weight=200..2000:4",
            "--vary",
            "operating.slip=0.1..0.5:3",
            "--output",
            "none",
            "--summary",
            "json",
            "--threads",
            "2",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["configs"], 24);
    assert_eq!(json["threads"], 2);
    assert!(json["configs_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(json["vehicles"][1]["name"], "wheeled");
    let csv = Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args([
            "sweep",
            example.to_str().unwrap(),
            "--vary",
            "vehicle.weight=200..2000:4",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(csv.stdout).unwrap();
    assert_eq!(text.lines().count(), 1 + 8);
    assert!(String::from_utf8_lossy(&csv.stderr).contains("8 configurations"));
    // `--output -` is standard output too (not a file named "-").
    let dir = std::env::temp_dir().join(format!("bekker-sweep-dash-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dash = Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .current_dir(&dir)
        .args([
            "sweep",
            example.to_str().unwrap(),
            "--vary",
            "vehicle.weight=200..2000:4",
            "--output",
            "-",
        ])
        .output()
        .unwrap();
    assert_eq!(String::from_utf8(dash.stdout).unwrap(), text);
    assert!(!dir.join("-").exists());
    std::fs::remove_dir_all(&dir).unwrap();
    let bad = Command::new(env!("CARGO_BIN_EXE_bdtm"))
        .args(["sweep", example.to_str().unwrap(), "--vary", "nope=1..2:2"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}
