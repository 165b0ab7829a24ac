//! `cargo xtask validate` as a test: it passes on the model as it is, and fails when any
//! number the model computes, or any input of the golden case, moves by 1e-3.

use std::path::{Path, PathBuf};

use bekker_report::{Report, ReportError, Scenario, evaluate};
use bekker_soil::{Soil, SoilParams};
use xtask::validate::{Examples, Status, Validation, golden_table, golden_values};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn examples() -> Examples {
    Examples::load(|name| {
        std::fs::read_to_string(root().join("examples").join(name)).map_err(|e| e.to_string())
    })
    .unwrap()
}

fn committed() -> String {
    std::fs::read_to_string(root().join("validation/REPORT.md")).unwrap()
}

#[test]
fn the_model_as_it_is_passes_against_the_committed_report() {
    let validation = Validation::run(&examples(), &evaluate).unwrap();
    assert_eq!(
        validation.problems(Some(&committed()), true),
        Vec::<String>::new()
    );
    assert_eq!(validation.failures(), 0);
}

#[test]
fn a_change_of_1e_3_in_any_golden_number_fails() {
    let examples = examples();
    let committed = committed();
    let base = Validation::run(&examples, &evaluate).unwrap();
    let values = golden_values(&evaluate(&Scenario::spreadsheet().unwrap()).unwrap());
    for (i, value) in values.iter().enumerate() {
        let mut moved = values.clone();
        moved[i].value *= 1.0 + 1e-3;
        let golden = golden_table(&moved);
        let validation = Validation {
            golden,
            claims: base.claims.clone(),
        };
        let problems = validation.problems(Some(&committed), true);
        assert!(
            !problems.is_empty(),
            "{} ({}) moved by 1e-3 and validate still passes",
            value.row.key(),
            value.column
        );
        // An `ok` row that moves fails on its own tolerance, not only as a stale report.
        if let Some(row) = base
            .golden
            .iter()
            .find(|r| r.computed.row == value.row && r.computed.column == value.column)
        {
            let printed_tolerance_exceeded = validation.golden.iter().any(|r| {
                r.computed.row == value.row
                    && r.computed.column == value.column
                    && r.status == Status::Fail
            });
            if row.status == Status::Ok {
                assert!(
                    printed_tolerance_exceeded,
                    "{} ({})",
                    value.row.key(),
                    value.column
                );
            }
        }
    }
}

/// The golden case and the examples evaluated with one soil input scaled by 1 + 1e-3.
fn perturbed(which: usize) -> impl Fn(&Scenario) -> Result<Report, ReportError> {
    move |scenario: &Scenario| {
        let p = scenario.soil.params();
        let bump = |i: usize, v: f64| if i == which { v * (1.0 + 1e-3) } else { v };
        let soil = Soil::new(SoilParams {
            cohesion: bump(0, p.cohesion),
            friction_angle_deg: bump(1, p.friction_angle_deg),
            kc: bump(2, p.kc),
            kphi: bump(3, p.kphi),
            n: bump(4, p.n),
            k1: bump(5, p.k1),
            k2: bump(6, p.k2),
            cone_depth: bump(7, p.cone_depth),
            ..p
        })?;
        evaluate(&Scenario {
            soil,
            ..scenario.clone()
        })
    }
}

#[test]
fn a_change_of_1e_3_in_any_soil_input_fails() {
    let examples = examples();
    let committed = committed();
    for (which, name) in [
        "cohesion",
        "friction_angle_deg",
        "kc",
        "kphi",
        "n",
        "k1",
        "k2",
        "cone_depth",
    ]
    .iter()
    .enumerate()
    {
        let evaluate = perturbed(which);
        let validation = Validation::run(&examples, &evaluate).unwrap();
        assert!(
            !validation.problems(Some(&committed), true).is_empty(),
            "{name} moved by 1e-3 and validate still passes"
        );
        assert!(
            validation.failures() > 0,
            "{name}: no golden row left its tolerance"
        );
    }
}

#[test]
fn a_changed_verdict_fails_even_without_check() {
    let validation = Validation::run(&examples(), &evaluate).unwrap();
    let tampered = committed().replacen("| reproduced |", "| not reproducible |", 1);
    let problems = validation.problems(Some(&tampered), false);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].contains("changed verdict"));
}

#[test]
fn readme_summary_matches_the_validation() {
    let validation = Validation::run(&examples(), &evaluate).unwrap();
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let count = |s: Status| validation.golden.iter().filter(|r| r.status == s).count();
    let ok = count(Status::Ok);
    let printed = validation
        .golden
        .iter()
        .filter(|r| r.printed.is_some())
        .count();
    let deviations = printed - ok - validation.failures();
    assert!(readme.contains(&format!("Of the\nspreadsheet's {printed} printed numbers, {ok} reproduce within 1e-4 relative; the {deviations} that do not")), "README golden summary is stale");
    let verdict = |v| validation.claims.iter().filter(|c| c.verdict == v).count();
    use xtask::validate::Verdict;
    let summary = format!(
        "{} reproduce, {} partly and {} not",
        verdict(Verdict::Reproduced),
        verdict(Verdict::Partly),
        verdict(Verdict::NotReproducible)
    );
    let claims = validation.claims.len();
    let flat = readme.replace('\n', " ");
    assert!(
        flat.contains(&format!("Of the {claims} quantitative claims")),
        "README claim count is stale"
    );
    assert!(
        flat.contains(&summary),
        "README claim summary is stale: expected `{summary}`"
    );
}
