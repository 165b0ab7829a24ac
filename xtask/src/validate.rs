//! `cargo xtask validate`: the model against the paper, row by row and claim by claim.
//!
//! The golden table compares every row of the spreadsheet case, evaluated through the public
//! API, with the value the paper prints. The claims table checks every quantitative claim of
//! the paper's Examples 1 and 2 against the scenario files in `examples/`. Every status and
//! verdict is computed here from the model's numbers; none is typed in.

use std::fmt::Write as _;

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Report, ReportError, Row, Scenario, VehicleReport, format_significant};

/// Relative tolerance of an `ok` golden row.
pub const TOLERANCE: f64 = 1e-4;

/// The spreadsheet's printed output (the paper's "BDTM Spreadsheet / Output" slide):
/// (row, printed track value, printed wheeled value). The wheeled contact area is not
/// printed (it is the hidden input 2·4·12 = 96 in²).
pub const PRINTED: [(Row, Option<f64>, Option<f64>); 22] = [
    (Row::ContactArea, Some(150.0), None),
    (Row::ThrustCohesion, Some(30.0), Some(19.2)),
    (Row::ThrustFriction, Some(519.615), Some(519.615)),
    (Row::ThrustTotal, Some(549.615), Some(538.815)),
    (Row::GroundPressure, Some(6.0), Some(9.375)),
    (Row::SoilStrength, Some(3.6641), Some(5.61266)),
    (Row::TractiveForce, Some(3.54279), Some(5.60814)),
    (Row::TractiveEffort, Some(3.12405), Some(4.17118)),
    (Row::Sinkage, Some(0.58865), Some(1.19271)),
    (Row::CompactionResistance, Some(24.0928), Some(101.7)),
    (Row::DrawbarPull, Some(525.522), Some(437.115)),
    (Row::DpPerWeight, Some(0.58391), Some(0.48568)),
    (Row::DrawbarPullGrouser, Some(572.103), Some(451.656)),
    (Row::DpGrouserPerWeight, Some(0.63567), Some(0.50184)),
    (Row::DrawbarPullTractive, Some(507.325), Some(436.682)),
    (Row::DpTractivePerWeight, Some(0.56369), Some(0.4852)),
    (Row::ConeIndex, Some(84.516), Some(84.516)),
    (Row::MobilityIndex, Some(181.32), Some(9.4723)),
    (Row::Vci1, Some(43.054), Some(10.408)),
    (Row::Vci50, Some(96.572), Some(25.252)),
    (Row::CiMinusVci1, Some(41.462), Some(74.109)),
    (Row::CiMinusVci50, Some(-12.06), Some(59.265)),
];

/// The known deviations from the paper's printed spreadsheet, the rows it marks with (*) and
/// the grouser rows no reading of eq. 24 reproduces: (row, column, reason).
const DEVIATIONS: [(Row, &str, &str); 5] = [
    (Row::DrawbarPullGrouser, "tracked", GROUSER),
    (Row::DrawbarPullGrouser, "wheeled", GROUSER),
    (Row::DpGrouserPerWeight, "tracked", GROUSER),
    (Row::DpGrouserPerWeight, "wheeled", GROUSER),
    (
        Row::CiMinusVci50,
        "tracked",
        "the standard VCI50 gives 96.5691 (printed 96.572): a one-digit typo in a spreadsheet constant is likely",
    ),
];

const GROUSER: &str =
    "eq. 24 minus Rc; no reading of eq. 24 gives the printed value, whose formula is unknown";

/// The status of one golden row.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Within [`TOLERANCE`] of the printed value.
    Ok,
    /// A known deviation, with its reason.
    Deviation(&'static str),
    /// Neither: the model has drifted from the paper.
    Fail,
    /// The paper prints no value; the row is listed so that a change in it shows.
    NotPrinted,
}

/// One computed value of the golden case.
#[derive(Debug, Clone, PartialEq)]
pub struct Computed {
    /// The row.
    pub row: Row,
    /// The column: the vehicle's name (`tracked` or `wheeled`).
    pub column: String,
    /// The model's value.
    pub value: f64,
}

/// One line of the golden table.
#[derive(Debug, Clone, PartialEq)]
pub struct GoldenRow {
    /// The computed value.
    pub computed: Computed,
    /// The printed value, when the paper prints one.
    pub printed: Option<f64>,
    /// |computed − printed| / |printed| (0 when nothing is printed).
    pub relative_error: f64,
    /// ok, deviation or FAIL.
    pub status: Status,
}

/// The golden case's computed values of the spreadsheet's rows, through the public API.
pub fn golden_values(report: &Report) -> Vec<Computed> {
    report
        .vehicles
        .iter()
        .flat_map(|vehicle| {
            vehicle
                .rows
                .iter()
                .filter(|(row, _)| row.in_spreadsheet())
                .map(|(row, value)| Computed {
                    row,
                    column: vehicle.name.clone(),
                    value,
                })
        })
        .collect()
}

/// Compares computed values with the printed ones.
pub fn golden_table(values: &[Computed]) -> Vec<GoldenRow> {
    let mut table = Vec::new();
    for (row, track, wheeled) in PRINTED {
        for (column, printed) in [("tracked", track), ("wheeled", wheeled)] {
            let computed = values
                .iter()
                .find(|c| c.row == row && c.column == column)
                .cloned()
                .unwrap_or(Computed {
                    row,
                    column: column.to_owned(),
                    value: f64::NAN,
                });
            let Some(printed) = printed else {
                table.push(GoldenRow {
                    computed,
                    printed: None,
                    relative_error: 0.0,
                    status: Status::NotPrinted,
                });
                continue;
            };
            let relative_error = (computed.value - printed).abs() / printed.abs();
            let status = if relative_error <= TOLERANCE {
                Status::Ok
            } else if let Some((_, _, reason)) = DEVIATIONS
                .iter()
                .find(|(r, c, _)| *r == row && *c == column)
            {
                Status::Deviation(reason)
            } else {
                Status::Fail
            };
            table.push(GoldenRow {
                computed,
                printed: Some(printed),
                relative_error,
                status,
            });
        }
    }
    table
}

/// A verdict on one claim of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The model gives the paper's number (to the digits the paper prints) or its statement.
    Reproduced,
    /// The model agrees within 10 % (a number) or in direction and within a factor of 2 (a
    /// ratio), not in the paper's digits.
    Partly,
    /// The model contradicts the claim.
    NotReproducible,
}

impl Verdict {
    /// The word used in the tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproducible => "not reproducible",
        }
    }

    fn parse(text: &str) -> Option<Verdict> {
        [
            Verdict::Reproduced,
            Verdict::Partly,
            Verdict::NotReproducible,
        ]
        .into_iter()
        .find(|v| v.as_str() == text)
    }
}

/// One claim of the paper and the model's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// A stable identifier (`E1.03`).
    pub id: String,
    /// The claim in a few words.
    pub claim: String,
    /// The paper's number or words.
    pub paper: String,
    /// The model's number or words.
    pub model: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in one line.
    pub reason: String,
}

/// The reports of the example scenario files, by file name.
pub struct Examples {
    /// `example1-clay-vehicles.toml`.
    pub clay: Scenario,
    /// `example1-clay-payload.toml`.
    pub clay_payload: Scenario,
    /// `example2-sand-vehicles.toml`.
    pub sand: Scenario,
    /// `example2-sand-payload.toml`.
    pub sand_payload: Scenario,
    /// `example2-sand-lighter.toml`.
    pub sand_lighter: Scenario,
}

/// The example files `validate` reads from `examples/`.
pub const EXAMPLE_FILES: [&str; 5] = [
    "example1-clay-vehicles.toml",
    "example1-clay-payload.toml",
    "example2-sand-vehicles.toml",
    "example2-sand-payload.toml",
    "example2-sand-lighter.toml",
];

impl Examples {
    /// Parses the five example files, given a function that returns a file's text.
    pub fn load(read: impl Fn(&str) -> Result<String, String>) -> Result<Examples, String> {
        let scenario = |name: &str| -> Result<Scenario, String> {
            let text = read(name)?;
            parse_scenario(&text, FileFormat::Toml).map_err(|e| format!("{name}: {e}"))
        };
        Ok(Examples {
            clay: scenario(EXAMPLE_FILES[0])?,
            clay_payload: scenario(EXAMPLE_FILES[1])?,
            sand: scenario(EXAMPLE_FILES[2])?,
            sand_payload: scenario(EXAMPLE_FILES[3])?,
            sand_lighter: scenario(EXAMPLE_FILES[4])?,
        })
    }
}

/// How the model is evaluated; tests pass a perturbed one.
pub type Evaluate<'a> = &'a dyn Fn(&Scenario) -> Result<Report, ReportError>;

/// A vehicle's row, or an error naming what is missing.
fn row(report: &Report, vehicle: &str, row: Row) -> Result<f64, String> {
    report
        .vehicles
        .iter()
        .find(|v| v.name == vehicle)
        .and_then(|v: &VehicleReport| v.rows.get(row))
        .ok_or_else(|| format!("no row {} for vehicle {vehicle}", row.key()))
}

fn num(value: f64) -> String {
    format_significant(value, 4)
}

/// Rounds to `decimals` decimals.
fn rounded(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (value * scale).round() / scale
}

/// A number the paper prints with `decimals` decimals.
fn value_claim(id: &str, claim: &str, paper: f64, decimals: i32, model: f64, unit: &str) -> Claim {
    let off = (model - paper).abs() / paper.abs();
    let (verdict, reason) = if rounded(model, decimals) == paper {
        (
            Verdict::Reproduced,
            format!("rounds to the paper's {paper}"),
        )
    } else if off <= 0.10 {
        (
            Verdict::Partly,
            format!("{:.1} % from the paper's {paper}", off * 100.0),
        )
    } else {
        (
            Verdict::NotReproducible,
            format!("{:.0} % from the paper's {paper}", off * 100.0),
        )
    };
    Claim {
        id: id.to_owned(),
        claim: claim.to_owned(),
        paper: format!("{paper} {unit}").trim_end().to_owned(),
        model: format!("{} {unit}", num(model)).trim_end().to_owned(),
        verdict,
        reason,
    }
}

/// "A is N times B" (or "N to 1"), printed with `decimals` decimals.
fn ratio_claim(
    id: &str,
    claim: &str,
    paper: f64,
    decimals: i32,
    a: f64,
    b: f64,
    what: &str,
) -> Claim {
    let (verdict, model, reason) = if a <= 0.0 || b <= 0.0 {
        let negative = if b <= 0.0 { "the second" } else { "the first" };
        (
            Verdict::NotReproducible,
            format!("{} / {}", num(a), num(b)),
            format!("{negative} {what} is not positive, so there is no such ratio"),
        )
    } else {
        let ratio = a / b;
        let model = format!("{}:1", num(ratio));
        if rounded(ratio, decimals) == paper {
            (
                Verdict::Reproduced,
                model,
                format!("ratio of {what} rounds to the paper's {paper}"),
            )
        } else if (ratio > 1.0) != (paper > 1.0) || ratio == 1.0 {
            (
                Verdict::NotReproducible,
                model,
                format!("ratio of {what} on the other side of 1"),
            )
        } else if ratio <= 2.0 * paper && ratio >= 0.5 * paper {
            (
                Verdict::Partly,
                model,
                format!(
                    "right direction, ratio of {what} {:.0} % from {paper}",
                    ((ratio - paper) / paper * 100.0).abs()
                ),
            )
        } else {
            (
                Verdict::NotReproducible,
                model,
                format!(
                    "right direction, but the ratio of {what} is more than twice or under half the paper's"
                ),
            )
        }
    };
    Claim {
        id: id.to_owned(),
        claim: claim.to_owned(),
        paper: format!("{paper}:1"),
        model,
        verdict,
        reason,
    }
}

/// A statement that holds or not.
fn statement(id: &str, claim: &str, paper: &str, holds: bool, model: String, why: &str) -> Claim {
    Claim {
        id: id.to_owned(),
        claim: claim.to_owned(),
        paper: paper.to_owned(),
        model,
        verdict: if holds {
            Verdict::Reproduced
        } else {
            Verdict::NotReproducible
        },
        reason: why.to_owned(),
    }
}

/// The smallest slip in (0, 1] at which `wheels` pull at least as hard as `track` by the
/// drawbar pull from tractive force, found on a 0.001 grid and refined by bisection.
fn crossover(
    scenario: &Scenario,
    evaluate: Evaluate,
    wheels: &str,
    track: &str,
) -> Result<Option<f64>, String> {
    let advantage = |slip: f64| -> Result<f64, String> {
        let operating = scenario
            .operating
            .with_slip(slip)
            .map_err(|e| e.to_string())?;
        let report = evaluate(&Scenario {
            operating,
            ..scenario.clone()
        })
        .map_err(|e| e.to_string())?;
        Ok(row(&report, wheels, Row::DrawbarPullTractive)?
            - row(&report, track, Row::DrawbarPullTractive)?)
    };
    let mut previous = 0.0;
    for step in 1..=1000 {
        let slip = f64::from(step) / 1000.0;
        if advantage(slip)? >= 0.0 {
            if step == 1 {
                return Ok(Some(slip));
            }
            let (mut lo, mut hi) = (previous, slip);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if advantage(mid)? >= 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            return Ok(Some(hi));
        }
        previous = slip;
    }
    Ok(None)
}

fn crossover_claim(id: &str, claim: &str, paper_percent: f64, found: Option<f64>) -> Claim {
    let (verdict, model, reason) = match found {
        Some(slip) if (slip * 100.0 - paper_percent).abs() <= 3.0 => (
            Verdict::Reproduced,
            format!("{:.1} %", slip * 100.0),
            "within 3 points of the paper's slip".to_owned(),
        ),
        Some(slip) => (
            Verdict::Partly,
            format!("{:.1} %", slip * 100.0),
            "the wheels do overtake, at another slip".to_owned(),
        ),
        None => (
            Verdict::NotReproducible,
            "none".to_owned(),
            "the track's DP from tractive force stays higher at every slip in (0, 1]".to_owned(),
        ),
    };
    Claim {
        id: id.to_owned(),
        claim: claim.to_owned(),
        paper: format!("{paper_percent} %"),
        model,
        verdict,
        reason,
    }
}

/// Every quantitative claim of Examples 1 and 2.
pub fn claims(examples: &Examples, evaluate: Evaluate) -> Result<Vec<Claim>, String> {
    let report = |s: &Scenario| evaluate(s).map_err(|e| e.to_string());
    let reports = Reports {
        examples,
        evaluate,
        clay: report(&examples.clay)?,
        clay_payload: report(&examples.clay_payload)?,
        sand: report(&examples.sand)?,
        sand_payload: report(&examples.sand_payload)?,
        sand_lighter: report(&examples.sand_lighter)?,
    };
    let mut out = Vec::new();
    clay_loadings(&reports, &mut out)?;
    clay_payload_and_six(&reports, &mut out)?;
    clay_six_wheels(&reports, &mut out)?;
    clay_track(&reports, &mut out)?;
    sand_thrust(&reports, &mut out)?;
    sand_lighter(&reports, &mut out)?;
    Ok(out)
}

/// The reports of the examples' scenarios the claims read, and the examples and the
/// evaluation themselves for the claims that evaluate a scenario again (the crossovers).
struct Reports<'a> {
    examples: &'a Examples,
    evaluate: Evaluate<'a>,
    clay: Report,
    clay_payload: Report,
    sand: Report,
    sand_payload: Report,
    sand_lighter: Report,
}

/// Example 1 (wet clay), E1.01 to E1.06: the four 3x4 wheels' pressure, area, sinkage and
/// pull, and what 200 lb more does to them.
fn clay_loadings(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports {
        clay, clay_payload, ..
    } = reports;
    let dp = Row::DrawbarPull;
    out.push(value_claim(
        "E1.01",
        "four 3x4 wheels: ground pressure",
        21.0,
        0,
        row(clay, "four-3x4", Row::GroundPressure)?,
        "psi",
    ));
    out.push(value_claim(
        "E1.02",
        "four 3x4 wheels: overall contact area",
        48.0,
        0,
        row(clay, "four-3x4", Row::ContactArea)?,
        "in^2",
    ));
    out.push(value_claim(
        "E1.03",
        "four 3x4 wheels: sinkage",
        2.3,
        1,
        row(clay, "four-3x4", Row::Sinkage)?,
        "in",
    ));
    let v = row(clay, "four-3x4", dp)?;
    out.push(statement(
        "E1.04",
        "four 3x4 wheels: DP negative, cannot move",
        "DP < 0",
        v < 0.0,
        format!("{} lb", num(v)),
        "sign of DP",
    ));
    let (before, after) = (
        row(clay, "four-3x4", Row::Sinkage)?,
        row(clay_payload, "four-3x4-payload", Row::Sinkage)?,
    );
    out.push(statement(
        "E1.05",
        "+200 lb on four 3x4: sinks deeper",
        "deeper",
        after > before,
        format!("{} -> {} in", num(before), num(after)),
        "sinkage rises with the payload",
    ));
    let (before, after) = (
        row(clay, "four-3x4", Row::CompactionResistance)?,
        row(clay_payload, "four-3x4-payload", Row::CompactionResistance)?,
    );
    out.push(statement(
        "E1.06",
        "+200 lb on four 3x4: resistance increases",
        "increases",
        after > before,
        format!("{} -> {} lb", num(before), num(after)),
        "compaction resistance rises with the payload",
    ));
    Ok(())
}

/// E1.07 to E1.10: the payload's pull, and the four 3x6 wheels.
fn clay_payload_and_six(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports {
        clay, clay_payload, ..
    } = reports;
    let dp = Row::DrawbarPull;
    let v = row(clay_payload, "four-3x4-payload", dp)?;
    out.push(statement(
        "E1.07",
        "+200 lb on four 3x4: DP still negative",
        "DP < 0",
        v < 0.0,
        format!("{} lb", num(v)),
        "sign of DP",
    ));
    out.push(value_claim(
        "E1.08",
        "four 3x6 wheels: overall contact area",
        72.0,
        0,
        row(clay, "four-3x6", Row::ContactArea)?,
        "in^2",
    ));
    out.push(value_claim(
        "E1.09",
        "four 3x6 wheels: sinkage",
        1.5,
        1,
        row(clay, "four-3x6", Row::Sinkage)?,
        "in",
    ));
    let v = row(clay, "four-3x6", dp)?;
    let minimal = v > 0.0 && v < 0.02 * 1000.0;
    out.push(statement(
        "E1.10",
        "four 3x6 wheels: DP positive but minimal",
        "0 < DP, small",
        minimal,
        format!("{} lb", num(v)),
        "DP in (0, 2 % of W); holds by the choice c = 2 psi (see the example file)",
    ));
    Ok(())
}

/// E1.11 to E1.17: the per-side reading and the six 3x6 wheels.
fn clay_six_wheels(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports { clay, .. } = reports;
    let dp = Row::DrawbarPull;
    let same = Row::ALL.iter().all(|&r| {
        clay.vehicles
            .iter()
            .find(|x| x.name == "six-3x4")
            .and_then(|x| x.rows.get(r))
            == clay
                .vehicles
                .iter()
                .find(|x| x.name == "four-3x6")
                .and_then(|x| x.rows.get(r))
    });
    out.push(statement(
        "E1.11",
        "six 3x4 wheels give the same results as four 3x6",
        "same",
        same,
        if same {
            "every row equal".to_owned()
        } else {
            "rows differ".to_owned()
        },
        "per-side reading: both are two 3 x 12 in sides",
    ));
    out.push(value_claim(
        "E1.12",
        "six 3x6 wheels: overall contact area",
        108.0,
        0,
        row(clay, "six-3x6", Row::ContactArea)?,
        "in^2",
    ));
    out.push(value_claim(
        "E1.13",
        "six 3x6 wheels: ground pressure",
        9.1,
        1,
        row(clay, "six-3x6", Row::GroundPressure)?,
        "psi",
    ));
    out.push(value_claim(
        "E1.14",
        "six 3x6 wheels: sinkage",
        1.0,
        0,
        row(clay, "six-3x6", Row::Sinkage)?,
        "in",
    ));
    out.push(ratio_claim(
        "E1.15",
        "six 3x6 vs four 3x6: DP doubled",
        2.0,
        0,
        row(clay, "six-3x6", dp)?,
        row(clay, "four-3x6", dp)?,
        "DP",
    ));
    out.push(value_claim(
        "E1.16",
        "track: ground pressure",
        6.0,
        0,
        row(clay, "track", Row::GroundPressure)?,
        "psi",
    ));
    out.push(value_claim(
        "E1.17",
        "track: sinkage",
        0.6,
        1,
        row(clay, "track", Row::Sinkage)?,
        "in",
    ));
    Ok(())
}

/// E1.18 to E1.24: the track against the wheels, and its payload.
fn clay_track(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports {
        clay, clay_payload, ..
    } = reports;
    let dp = Row::DrawbarPull;
    let track_dp = row(clay, "track", dp)?;
    out.push(ratio_claim(
        "E1.18",
        "track DP vs four 3x4 wheels",
        14.0,
        0,
        track_dp,
        row(clay, "four-3x4", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E1.19",
        "track DP vs four 3x6 (enlarged) wheels",
        4.0,
        0,
        track_dp,
        row(clay, "four-3x6", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E1.20",
        "track DP vs six 3x4 wheels",
        4.0,
        0,
        track_dp,
        row(clay, "six-3x4", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E1.21",
        "track DP vs six 3x6 wheels",
        2.0,
        0,
        track_dp,
        row(clay, "six-3x6", dp)?,
        "DP",
    ));
    let (before, after) = (
        row(clay, "track", Row::TractiveEffort)?,
        row(clay_payload, "track-payload", Row::TractiveEffort)?,
    );
    let unchanged = (after - before).abs() <= 1e-12 * before.abs();
    out.push(statement(
        "E1.22",
        "+200 lb on the track: tractive effort unchanged",
        "unchanged",
        unchanged,
        format!("{} -> {} psi", num(before), num(after)),
        "with phi = 0 the strength c does not depend on pressure",
    ));
    let after_dp = row(clay_payload, "track-payload", dp)?;
    out.push(statement(
        "E1.23",
        "+200 lb on the track: DP decreases",
        "decreases",
        after_dp < track_dp,
        format!("{} -> {} lb", num(track_dp), num(after_dp)),
        "the same thrust A*c against a larger compaction resistance",
    ));
    let (before, after) = (
        row(clay, "track", Row::Sinkage)?,
        row(clay_payload, "track-payload", Row::Sinkage)?,
    );
    out.push(statement(
        "E1.24",
        "+200 lb on the track: it sinks more",
        "sinks more",
        after > before,
        format!("{} -> {} in", num(before), num(after)),
        "sinkage rises with the payload",
    ));

    Ok(())
}

/// Example 2 (dry sand), E2.01 to E2.07: grousers, the tractive force and the track against
/// the wheels.
fn sand_thrust(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports {
        examples,
        evaluate,
        sand,
        ..
    } = reports;
    let dp = Row::DrawbarPull;
    let tractive_total = |r: &Report, v: &str| -> Result<f64, String> {
        Ok(row(r, v, Row::TractiveForce)? * row(r, v, Row::ContactArea)?)
    };
    let (wheels_h, track_h) = (
        row(sand, "four-3x4", Row::ThrustTotal)?,
        row(sand, "track", Row::ThrustTotal)?,
    );
    out.push(statement(
        "E2.01",
        "four 3x4 wheels and track: soil thrust comparable",
        "comparable",
        (wheels_h / track_h - 1.0).abs() <= 0.2,
        format!("{}:1", num(wheels_h / track_h)),
        "within 20 %",
    ));
    let (wheels_t, track_t) = (
        tractive_total(sand, "four-3x4")?,
        tractive_total(sand, "track")?,
    );
    out.push(statement(
        "E2.02",
        "four 3x4 wheels and track: tractive force comparable",
        "comparable",
        (wheels_t / track_t - 1.0).abs() <= 0.2,
        format!("{}:1", num(wheels_t / track_t)),
        "tractive force times contact area, within 20 %",
    ));
    let track_dp = row(sand, "track", dp)?;
    out.push(ratio_claim(
        "E2.03",
        "track outperforms four 3x4 wheels",
        1.5,
        1,
        track_dp,
        row(sand, "four-3x4", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E2.04",
        "track outperforms four 3x6 wheels",
        1.2,
        1,
        track_dp,
        row(sand, "four-3x6", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E2.05",
        "track vs six 3x6 wheels: almost 1 to 1",
        1.0,
        1,
        track_dp,
        row(sand, "six-3x6", dp)?,
        "DP",
    ));
    out.push(crossover_claim(
        "E2.06",
        "four 3x4 wheels overtake the track at a slip of",
        33.0,
        crossover(&examples.sand, evaluate, "four-3x4", "track")?,
    ));
    out.push(crossover_claim(
        "E2.07",
        "four 3x6 wheels overtake the track at a slip of",
        24.0,
        crossover(&examples.sand, evaluate, "four-3x6", "track")?,
    ));
    Ok(())
}

/// E2.08 to E2.11: the payload's and the lighter track's pulls.
fn sand_lighter(reports: &Reports<'_>, out: &mut Vec<Claim>) -> Result<(), String> {
    let Reports {
        sand,
        sand_payload,
        sand_lighter,
        ..
    } = reports;
    // The track's pull on the sand, as E2.03 reads it.
    let track_dp = row(sand, "track", Row::DrawbarPull)?;
    let dp = Row::DrawbarPull;
    let increased = [Row::TractiveForce, Row::ThrustTotal, dp]
        .iter()
        .map(|&r| Ok(row(sand_payload, "track-payload", r)? > row(sand, "track", r)?))
        .collect::<Result<Vec<bool>, String>>()?;
    out.push(statement(
        "E2.08",
        "+200 lb on the track: tractive force, thrust and DP increase",
        "all increase",
        increased.iter().all(|&b| b),
        format!(
            "DP {} -> {} lb",
            num(track_dp),
            num(row(sand_payload, "track-payload", dp)?)
        ),
        "W*tan(phi) grows faster than the compaction resistance",
    ));
    let up = [Row::TractiveForce, Row::ThrustTotal]
        .iter()
        .map(|&r| Ok(row(sand_payload, "four-3x4-payload", r)? > row(sand, "four-3x4", r)?))
        .collect::<Result<Vec<bool>, String>>()?;
    let (before, after) = (
        row(sand, "four-3x4", dp)?,
        row(sand_payload, "four-3x4-payload", dp)?,
    );
    out.push(statement(
        "E2.09",
        "+200 lb on four 3x4 wheels: force and thrust up, DP down",
        "up, up, down",
        up.iter().all(|&b| b) && after < before,
        format!("DP {} -> {} lb", num(before), num(after)),
        "on short prints compaction grows faster than W*tan(phi)",
    ));
    let track_dp = row(sand_lighter, "track", dp)?;
    out.push(ratio_claim(
        "E2.10",
        "800 lb four 3x4 wheels: track outperforms",
        1.3,
        1,
        track_dp,
        row(sand_lighter, "four-3x4-lighter", dp)?,
        "DP",
    ));
    out.push(ratio_claim(
        "E2.11",
        "800 lb four 3x6 wheels: track outperforms",
        1.1,
        1,
        track_dp,
        row(sand_lighter, "four-3x6-lighter", dp)?,
        "DP",
    ));
    Ok(())
}

/// The whole validation: both tables and the Markdown report.
pub struct Validation {
    /// The golden table.
    pub golden: Vec<GoldenRow>,
    /// The claims table.
    pub claims: Vec<Claim>,
}

impl Validation {
    /// Runs both checks with `evaluate`.
    pub fn run(examples: &Examples, evaluate: Evaluate) -> Result<Validation, String> {
        let golden_report = evaluate(&Scenario::spreadsheet().map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
        Ok(Validation {
            golden: golden_table(&golden_values(&golden_report)),
            claims: claims(examples, evaluate)?,
        })
    }

    /// Golden rows that are neither ok nor a known deviation.
    pub fn failures(&self) -> usize {
        self.golden
            .iter()
            .filter(|r| r.status == Status::Fail)
            .count()
    }

    /// Claims whose verdict differs from the one in `committed` (a previous report), as
    /// "id: old -> new".
    pub fn changed_verdicts(&self, committed: &str) -> Vec<String> {
        let old = committed_verdicts(committed);
        self.claims
            .iter()
            .filter_map(|c| {
                let (_, before) = old.iter().find(|(id, _)| *id == c.id)?;
                (*before != c.verdict)
                    .then(|| format!("{}: {} -> {}", c.id, before.as_str(), c.verdict.as_str()))
            })
            .collect()
    }

    /// Everything that makes `validate` fail, given the committed report (if any) and whether
    /// the committed report must equal this one (`--check`): failing golden rows, claims that
    /// changed verdict, a stale report. Empty when the validation passes.
    pub fn problems(&self, committed: Option<&str>, check: bool) -> Vec<String> {
        let mut problems = Vec::new();
        let failures = self.failures();
        if failures > 0 {
            let rows: Vec<String> = self
                .golden
                .iter()
                .filter(|r| r.status == Status::Fail)
                .map(|r| format!("{} ({})", r.computed.row.key(), r.computed.column))
                .collect();
            problems.push(format!("{failures} golden rows FAIL: {}", rows.join(", ")));
        }
        if let Some(committed) = committed {
            let changed = self.changed_verdicts(committed);
            if !changed.is_empty() {
                problems.push(format!(
                    "claims changed verdict since the committed report: {}",
                    changed.join(", ")
                ));
            }
        }
        if check && committed != Some(self.markdown().as_str()) {
            problems.push(
                "validation/REPORT.md is stale: run `cargo xtask validate` and commit it"
                    .to_owned(),
            );
        }
        problems
    }

    /// The report as Markdown (what `validation/REPORT.md` holds).
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        self.golden_markdown(&mut out);
        self.claims_markdown(&mut out);
        out
    }

    /// The report's title and the golden case's table.
    fn golden_markdown(&self, out: &mut String) {
        let count = |s: fn(&Status) -> bool| self.golden.iter().filter(|r| s(&r.status)).count();
        let ok = count(|s| *s == Status::Ok);
        let deviation = count(|s| matches!(s, Status::Deviation(_)));
        let _ = writeln!(out, "# BDTM against its paper\n");
        let _ = writeln!(
            out,
            "Generated by `cargo xtask validate` from the public API of the `bekker` crates; do not edit by hand \
             (`cargo xtask validate --check` fails when this file is stale). Every status and verdict below is \
             computed.\n"
        );
        let _ = writeln!(out, "## The spreadsheet's golden case\n");
        let _ = writeln!(
            out,
            "The inputs printed in the paper's spreadsheet, the wheeled column's hidden inputs as its outputs pin \
             them down, evaluated with the analytic peak of the shear curve. `ok` is within {TOLERANCE:e} relative \
             of the printed value.\n"
        );
        let _ = writeln!(
            out,
            "**{ok} rows ok, {deviation} known deviations, {} FAIL.**\n",
            self.failures()
        );
        let _ = writeln!(
            out,
            "| row | column | computed | printed | rel. error | status |"
        );
        let _ = writeln!(out, "|---|---|---:|---:|---:|---|");
        for r in &self.golden {
            let status = match &r.status {
                Status::Ok => "ok".to_owned(),
                Status::Deviation(reason) => format!("deviation: {reason}"),
                Status::Fail => "FAIL".to_owned(),
                Status::NotPrinted => {
                    "not printed (a hidden input: 2 sides of 4 in x 12 in)".to_owned()
                }
            };
            let (printed, error) = match r.printed {
                Some(p) => (p.to_string(), format!("{:.1e}", r.relative_error)),
                None => ("-".to_owned(), "-".to_owned()),
            };
            let _ = writeln!(
                out,
                "| {} | {} | {} | {printed} | {error} | {status} |",
                r.computed.row.key(),
                r.computed.column,
                format_significant(r.computed.value, 7),
            );
        }
    }

    /// The table of the claims of Examples 1 and 2.
    fn claims_markdown(&self, out: &mut String) {
        let verdicts = |v: Verdict| self.claims.iter().filter(|c| c.verdict == v).count();
        let _ = writeln!(out, "\n## The claims of Examples 1 and 2\n");
        let _ = writeln!(
            out,
            "The vehicles of the paper's Figure 8 on wet clay (Example 1: `examples/example1-clay-*.toml`, assumed \
             c = 2 psi, phi = 0) and dry sand (Example 2: `examples/example2-sand-*.toml`, assumed c = 0, \
             phi = 30 deg), with the spreadsheet's kc, kphi, n, K1, K2, slip and x. A number is `reproduced` when the \
             model rounds to the paper's digits and `partly` within 10 %; a ratio is `partly` when it has the \
             paper's direction and lies within a factor of 2 of it; a statement is `reproduced` or `not reproducible`. The paper's claims are not all \
             mutually consistent, so no single soil can reproduce them all; the model is never bent to them.\n"
        );
        let _ = writeln!(
            out,
            "**{} reproduced, {} partly, {} not reproducible (of {}).**\n",
            verdicts(Verdict::Reproduced),
            verdicts(Verdict::Partly),
            verdicts(Verdict::NotReproducible),
            self.claims.len()
        );
        let _ = writeln!(out, "| id | claim | paper | model | verdict | reason |");
        let _ = writeln!(out, "|---|---|---|---|---|---|");
        for c in &self.claims {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                c.id,
                c.claim,
                c.paper,
                c.model,
                c.verdict.as_str(),
                c.reason
            );
        }
    }
}

/// The (id, verdict) pairs of a committed report's claims table.
fn committed_verdicts(markdown: &str) -> Vec<(String, Verdict)> {
    markdown
        .lines()
        .filter(|line| line.starts_with("| E"))
        .filter_map(|line| {
            let cells: Vec<&str> = line.split(" | ").collect();
            let id = cells.first()?.trim_start_matches("| ").to_owned();
            Some((id, Verdict::parse(cells.get(4)?)?))
        })
        .collect()
}
