//! Scenario files: the examples against the embedded golden case, SI against imperial, and
//! every output format of the golden scenario as a snapshot.

use std::path::{Path, PathBuf};

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Report, Row, Scenario, UnitSystem, evaluate};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

fn report_of(name: &str) -> Report {
    let text = std::fs::read_to_string(example(name)).unwrap();
    evaluate(&parse_scenario(&text, FileFormat::from_file_name(name)).unwrap()).unwrap()
}

fn golden() -> Report {
    evaluate(&Scenario::spreadsheet().unwrap()).unwrap()
}

#[test]
fn spreadsheet_toml_is_the_embedded_golden_case() {
    let from_file = report_of("spreadsheet.toml");
    assert_eq!(
        serde_json::to_value(&from_file).unwrap(),
        serde_json::to_value(golden()).unwrap()
    );
    assert_eq!(from_file.render_text(), golden().render_text());
}

#[test]
fn si_file_gives_the_same_rows_converted() {
    let si = report_of("spreadsheet-si.toml");
    let imperial = golden();
    assert_eq!(si.units, UnitSystem::Si);
    for (a, b) in si.vehicles.iter().zip(&imperial.vehicles) {
        assert_eq!(a.rows.iter().count(), b.rows.iter().count());
        for (row, y) in b.rows.iter() {
            let x = a.rows.get(row).unwrap();
            // Internal values: the SI file converted in equals the imperial one.
            assert!(
                (x - y).abs() <= 1e-9 * y.abs(),
                "{} internal: {x} vs {y}",
                row.key()
            );
            // Printed values: the imperial ones converted out.
            let printed = si.value(a, row).unwrap();
            let expected = row.dimension().from_internal(y, UnitSystem::Si);
            assert!(
                (printed - expected).abs() <= 1e-9 * expected.abs(),
                "{} printed",
                row.key()
            );
        }
    }
    // Spot checks with the conversion factors by hand: 900 lb = 4003.3994537 N, the track's
    // drawbar pull 525.5224 lb = 2337.6409 N and its sinkage 0.5886546 in = 0.014951828 m.
    let track = &si.vehicles[0];
    assert!(
        (si.value(track, Row::DrawbarPull).unwrap() - 525.522444441192 * 4.4482216152605).abs()
            < 1e-6
    );
    assert!((si.value(track, Row::Sinkage).unwrap() - 0.5886546290452669 * 0.0254).abs() < 1e-12);
    // WES rows stay in psi.
    assert_eq!(
        si.value(track, Row::ConeIndex),
        track.rows.get(Row::ConeIndex)
    );
    assert_eq!(
        serde_json::to_value(&si).unwrap()["units"]["cone_index"],
        "psi"
    );
    assert_eq!(
        serde_json::to_value(&si).unwrap()["units"]["drawbar_pull"],
        "N"
    );
}

#[test]
fn json_scenario_with_the_same_structure() {
    let text = std::fs::read_to_string(example("spreadsheet.toml")).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let json = serde_json::to_string(&table).unwrap();
    let scenario = parse_scenario(&json, FileFormat::Json).unwrap();
    assert_eq!(
        serde_json::to_value(evaluate(&scenario).unwrap()).unwrap(),
        serde_json::to_value(golden()).unwrap()
    );
}

#[test]
fn catalogue_soil_with_overrides_and_paper_defaults() {
    let text = r#"
        units = "imperial"
        [soil]
        catalogue = "dry-sand-lll"
        cohesion = 0.0
        [operating]
        slip = 0.2
        x = 9
        [[vehicle]]
        name = "t"
        kind = "track"
        weight = 900
        width = 3
        length = 25
    "#;
    let scenario = parse_scenario(text, FileFormat::Toml).unwrap();
    let p = scenario.soil.params();
    // The override wins; the rest is the catalogue's (n = 1.1, kc = 0.1, kφ = 3.9, φ = 28°),
    // K1 and K2 the paper's, count the default 2.
    assert_eq!(
        (p.cohesion, p.n, p.kc, p.kphi, p.friction_angle_deg),
        (0.0, 1.1, 0.1, 3.9, 28.0)
    );
    assert_eq!((p.k1, p.k2), (0.3, 2.0));
    assert_eq!(scenario.vehicles[0].footprint().count, 2);
    let report = evaluate(&scenario).unwrap();
    assert!(
        report
            .notes
            .iter()
            .any(|n| n.contains("K1 = 0.3 /in and K2 = 2 are the paper's"))
    );
    assert!(report.render_text().contains("dry-sand-lll"));
}

/// Rounds every number in a JSON tree to 10 significant digits, so that a snapshot does not
/// depend on the last bits of a platform's exp and ln.
fn rounded(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) => {
            let x = n.as_f64().unwrap();
            let r: f64 = format!("{x:.9e}").parse().unwrap();
            serde_json::json!(r)
        }
        Value::Array(items) => Value::Array(items.into_iter().map(rounded).collect()),
        Value::Object(map) => {
            Value::Object(map.into_iter().map(|(k, v)| (k, rounded(v))).collect())
        }
        other => other,
    }
}

/// Rounds the value column of the CSV rendering the same way.
fn rounded_csv(csv: &str) -> String {
    csv.lines()
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            match fields[3].parse::<f64>() {
                Ok(x) => {
                    let r: f64 = format!("{x:.9e}").parse().unwrap();
                    format!(
                        "{},{},{},{r},{}",
                        fields[0], fields[1], fields[2], fields[4]
                    )
                }
                Err(_) => line.to_owned(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_format_of_the_golden_scenario() {
    let report = golden();
    insta::assert_snapshot!("format_table", report.render_text());
    insta::assert_snapshot!("format_markdown", report.render_markdown());
    insta::assert_snapshot!(
        "format_json",
        serde_json::to_string_pretty(&rounded(serde_json::to_value(&report).unwrap())).unwrap()
    );
    insta::assert_snapshot!("format_csv", rounded_csv(&report.render_csv()));
    let si = report_of("spreadsheet-si.toml");
    insta::assert_snapshot!("format_table_si", si.render_text());
}

#[test]
fn readme_scenario_example_is_a_valid_scenario() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let start = readme
        .find("```toml\n")
        .expect("the README shows a scenario")
        + "```toml\n".len();
    let end = start + readme[start..].find("```").unwrap();
    let scenario = parse_scenario(&readme[start..end], FileFormat::Toml).unwrap();
    let report = evaluate(&scenario).unwrap();
    assert_eq!(report.vehicles.len(), 2);
}

#[test]
fn readme_worked_case_is_the_rovers_report() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let start = readme
        .find("```text\nBeyond the spreadsheet")
        .expect("the README shows the worked case")
        + "```text\n".len();
    let end = start + readme[start..].find("```").unwrap();
    let table = report_of("rover-lete-sand.toml").render_text();
    for line in readme[start..end].lines() {
        assert!(
            table.contains(line),
            "README line not in the report: {line}"
        );
    }
}

/// Every example's default report, as the text table prints it (six significant digits, so
/// stable across machines): a change to any example's rows shows up here.
#[test]
fn every_example_report() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 9, "{names:?}");
    for name in names {
        let text = report_of(&name).render_text();
        insta::assert_snapshot!(format!("example_{}", name.trim_end_matches(".toml")), text);
    }
}

/// The new keys of Wong and Reece's wheel and of the conventions read the same from JSON as
/// from TOML.
#[test]
fn json_takes_the_wheel_and_convention_keys() {
    let toml = std::fs::read_to_string(example("lrv-lunar.toml")).unwrap();
    let from_toml = evaluate(&parse_scenario(&toml, FileFormat::Toml).unwrap()).unwrap();
    let json = r#"{
        "units": "si",
        "soil": {"cohesion": 170, "friction_angle_deg": 33.0026, "kc": 1400, "kphi": 820000,
                 "n": 1, "k1": 11.811, "k2": 2, "shear_modulus_k": 0.0178,
                 "theta_m_a0": 0.43, "theta_m_a1": 0.32, "slip_sinkage_n1": 0},
        "operating": {"slip": 0.2, "vci": "spreadsheet", "n_gamma": "vesic",
                      "bearing_capacity": false},
        "vehicle": [{"name": "lrv", "kind": "wheeled", "weight": 1036, "width": 0.229,
                     "length": 0.15, "axles": 2, "diameter": 0.813,
                     "internal_resistance": 0}]
    }"#;
    let from_json = evaluate(&parse_scenario(json, FileFormat::Json).unwrap()).unwrap();
    let (a, b) = (&from_toml.vehicles[0].rows, &from_json.vehicles[0].rows);
    for (row, value) in a.iter() {
        assert_eq!(b.get(row), Some(value), "{row:?}");
    }
    // The JSON gives an internal resistance of 0, which shows as a row of 0 N.
    assert_eq!(b.get(Row::InternalResistance), Some(0.0));
    assert!(a.get(Row::WrTorque).is_some());
}

/// Each note is one Markdown bullet and one JSON string, never split mid-sentence; the text
/// table wraps it at spaces, continuing under its first word.
#[test]
fn a_note_is_one_bullet() {
    let report = report_of("spreadsheet-si.toml");
    let markdown = report.render_markdown();
    let notes = markdown.split("**Pulls most:**").nth(1).unwrap();
    assert!(notes.contains("psi, in every unit system; for small robots they are extrapolations"));
    // After the legend paragraph, every line is a bullet of its own.
    for line in notes.lines().skip(3).filter(|l| !l.trim().is_empty()) {
        assert!(line.starts_with("- "), "{line:?}");
    }
    let json = serde_json::to_value(&report).unwrap();
    let wes: Vec<&str> = json["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n.as_str())
        .filter(|n| n.contains("unit system; for small robots"))
        .collect();
    assert_eq!(wes.len(), 1);
    assert!(wes[0].starts_with("WES rows"));
    let text = report.render_text();
    // The legend line (the first) is printed as it is; the notes after it are wrapped.
    for line in text.split("\nNotes\n").nth(1).unwrap().lines().skip(1) {
        assert!(line.chars().count() <= 94, "{line}");
    }
}

/// A scenario without an operating x says where each vehicle's x comes from, not "none".
#[test]
fn the_header_says_where_x_comes_from() {
    let text = report_of("rover-lete-sand.toml").render_text();
    let operating = text.lines().find(|l| l.starts_with("Operating")).unwrap();
    assert!(
        operating.contains("x per vehicle (the Evaluation x row)"),
        "{operating}"
    );
    assert!(!text.contains("x = none"));
    assert!(text.contains("Evaluation x"));
}

/// Every example, converted to the other unit system by `convert_scenario`, gives the same
/// rows (internally, to 1e-9 relative: a converted number lies within 5e-12 of the exact
/// one), and converting back returns the file's tree as written (but for
/// spreadsheet-si.toml, whose numbers have 15 digits). With the catalogue written out, the
/// rows are the same too. examples/every-key.toml has every key, so a key whose unit the
/// conversion table gets wrong fails here.
#[test]
fn converting_an_example_between_unit_systems_keeps_its_rows() {
    use bekker_files::{convert_scenario, scenario_toml, scenario_tree};
    let parse = |tree: &serde_json::Value| {
        let text = serde_json::to_string(tree).unwrap();
        evaluate(&parse_scenario(&text, FileFormat::Json).unwrap()).unwrap()
    };
    let close = |a: &Report, b: &Report, what: &str| {
        for (x, y) in a.vehicles.iter().zip(&b.vehicles) {
            assert_eq!(x.rows.iter().count(), y.rows.iter().count(), "{what}");
            for (row, u) in y.rows.iter() {
                let v = x.rows.get(row).unwrap();
                assert!(
                    (u - v).abs() <= 1e-9 * u.abs().max(1e-6),
                    "{what}: {} {} against {}",
                    row.key(),
                    v,
                    u
                );
            }
        }
    };
    // Numbers compared as numbers: 2 and 2.0 are one value (a conversion's float may come
    // back whole).
    fn numbers(tree: &serde_json::Value) -> serde_json::Value {
        use serde_json::Value;
        match tree {
            Value::Number(n) => Value::from(n.as_f64().unwrap()),
            Value::Array(items) => Value::Array(items.iter().map(numbers).collect()),
            Value::Object(map) => {
                Value::Object(map.iter().map(|(k, v)| (k.clone(), numbers(v))).collect())
            }
            other => other.clone(),
        }
    }
    let mut converted = 0;
    for entry in std::fs::read_dir(example("")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_owned();
        if !name.ends_with(".toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let tree = scenario_tree(&text, FileFormat::Toml).unwrap();
        let original = parse(&tree);
        let other = match original.units {
            UnitSystem::Imperial => UnitSystem::Si,
            UnitSystem::Si => UnitSystem::Imperial,
        };
        let there = convert_scenario(&tree, other, false).unwrap();
        assert_eq!(there["units"], other.as_str(), "{name}");
        close(
            &parse(&there),
            &original,
            &format!("{name} in {}", other.as_str()),
        );
        let back = convert_scenario(&there, original.units, false).unwrap();
        close(&parse(&back), &original, &format!("{name} there and back"));
        // A file of short numbers (up to 11 significant digits) comes back as written, and
        // every file after one round trip is stable.
        if !text.contains("1378.95145863367") {
            assert_eq!(numbers(&back), numbers(&tree), "{name}: there and back");
        }
        assert_eq!(
            numbers(&convert_scenario(&back, other, false).unwrap()),
            numbers(&there),
            "{name}: there, back and there again"
        );
        let expanded = convert_scenario(&tree, original.units, true).unwrap();
        close(&parse(&expanded), &original, &format!("{name} expanded"));
        // The TOML text of a converted tree reads back as the same tree.
        let toml = scenario_toml(&there).unwrap();
        assert_eq!(
            scenario_tree(&toml, FileFormat::Toml).unwrap(),
            there,
            "{name}"
        );
        converted += 1;
    }
    assert!(converted >= 10, "only {converted} examples");
}
