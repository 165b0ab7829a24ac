//! Extreme but valid inputs: every row finite, and the rows equal to their closed forms,
//! computed here independently (naively where that is exact enough, by quadrature for the
//! slip integral), to 1e-9 relative.

use bekker_report::{Operating, Row, Scenario, evaluate};
use bekker_shear::{ShearCurve, Slip};
use bekker_soil::{Soil, SoilParams};
use bekker_vehicle::{TrackSpec, Vehicle};

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

struct Case {
    name: &'static str,
    params: SoilParams,
    slip: f64,
    x: f64,
    weight: f64,
}

/// The spreadsheet's soil, the base every case changes one value of.
fn golden() -> SoilParams {
    bekker_report::Scenario::spreadsheet()
        .unwrap()
        .soil
        .params()
}

fn cases() -> Vec<Case> {
    let g = golden();
    let case = |name, params, slip, x, weight| Case {
        name,
        params,
        slip,
        x,
        weight,
    };
    vec![
        case("slip 0", g, 0.0, 9.0, 900.0),
        case("slip 1", g, 1.0, 9.0, 900.0),
        case("x = 0", g, 0.2, 0.0, 900.0),
        case("x = l", g, 0.2, 25.0, 900.0),
        case("n = 0.1", SoilParams { n: 0.1, ..g }, 0.2, 9.0, 900.0),
        case("n = 2", SoilParams { n: 2.0, ..g }, 0.2, 9.0, 900.0),
        case("K2 = 1", SoilParams { k2: 1.0, ..g }, 0.2, 9.0, 900.0),
        case(
            "K2 = 1 + 1e-12",
            SoilParams {
                k2: 1.0 + 1e-12,
                ..g
            },
            0.2,
            9.0,
            900.0,
        ),
        case("K2 = 1e4", SoilParams { k2: 1e4, ..g }, 0.2, 9.0, 900.0),
        case("K1 = 1e-6", SoilParams { k1: 1e-6, ..g }, 0.2, 9.0, 900.0),
        case(
            "phi = 0",
            SoilParams {
                friction_angle_deg: 0.0,
                ..g
            },
            0.2,
            9.0,
            900.0,
        ),
        case(
            "phi = 89.9",
            SoilParams {
                friction_angle_deg: 89.9,
                ..g
            },
            0.2,
            9.0,
            900.0,
        ),
        case("c = 0", SoilParams { cohesion: 0.0, ..g }, 0.2, 9.0, 900.0),
        case("kc = 0", SoilParams { kc: 0.0, ..g }, 0.2, 9.0, 900.0),
        case("W = 1 lb", g, 0.2, 9.0, 1.0),
        case("W = 1e6 lb", g, 0.2, 9.0, 1e6),
    ]
}

/// τ/τmax at u = K1·S by the paper's bracket, or its critically damped limit u·e^(1−u) at
/// K2 = 1 (and within 1e-9 of it for K2 − 1 ≤ 1e-9, where the bracket cancels).
fn normalized(k1: f64, k2: f64, s: f64) -> f64 {
    let u = k1 * s;
    if k2 - 1.0 <= 1e-9 {
        return u * (1.0 - u).exp();
    }
    let r = (k2 * k2 - 1.0).sqrt();
    let (a, b) = (-k2 + r, -k2 - r);
    let um = ((k2 + r) / (k2 - r)).ln() / (2.0 * r);
    let y = |u: f64| (a * u).exp() - (b * u).exp();
    y(u) / y(um)
}

#[test]
fn extreme_inputs_give_finite_rows_equal_to_their_closed_forms() {
    let (b, l, count) = (3.0, 25.0, 2.0);
    for case in cases() {
        let p = case.params;
        let soil = Soil::new(p).unwrap();
        let vehicle = Vehicle::track(
            "t",
            TrackSpec {
                width: b,
                length: l,
                count: 2,
                weight: case.weight,
                grouser_height: 2.0,
            },
        )
        .unwrap();
        let scenario = Scenario::new(
            soil,
            Operating::new(case.slip, case.x).unwrap(),
            vec![vehicle],
        );
        let report = evaluate(&scenario).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let rows = &report.vehicles[0].rows;
        for (row, value) in rows.iter() {
            assert!(value.is_finite(), "{}: {} = {value}", case.name, row.key());
        }
        let w = case.weight;
        let tan = p.friction_angle_deg.to_radians().tan();
        let area = count * b * l;
        let pressure = w / area;
        let tau = p.cohesion + pressure * tan;
        let expected = [
            (Row::ThrustTotal, area * p.cohesion + w * tan),
            (Row::GroundPressure, pressure),
            (Row::SoilStrength, tau),
            (
                Row::Sinkage,
                (pressure / (p.kc / b + p.kphi)).powf(1.0 / p.n),
            ),
            (
                Row::CompactionResistance,
                (w / l).powf((p.n + 1.0) / p.n)
                    / ((p.n + 1.0) * (p.kc + b * p.kphi).powf(1.0 / p.n)),
            ),
            (
                Row::TractiveForce,
                tau * normalized(p.k1, p.k2, case.slip * case.x),
            ),
        ];
        for (row, value) in expected {
            let got = rows.get(row).unwrap();
            assert!(
                rel(got, value) <= 1e-9 || (got - value).abs() <= 1e-300,
                "{}: {} = {got}, closed form {value}",
                case.name,
                row.key()
            );
        }
        // The slip integral against adaptive quadrature.
        let curve = ShearCurve::new(p.k1, p.k2).unwrap();
        let numeric = curve
            .tractive_effort_by_quadrature(tau, Slip::new(case.slip).unwrap(), l, 1e-12)
            .unwrap();
        let effort = rows.get(Row::TractiveEffort).unwrap();
        assert!(
            rel(effort, numeric.value) <= 1e-9,
            "{}: effort {effort} vs quadrature {}",
            case.name,
            numeric.value
        );
        // Drawbar pull is thrust less compaction, consistently.
        let dp = rows.get(Row::ThrustTotal).unwrap() - rows.get(Row::CompactionResistance).unwrap();
        assert!(
            rel(rows.get(Row::DrawbarPull).unwrap(), dp) <= 1e-12
                || (rows.get(Row::DrawbarPull).unwrap() - dp).abs() < 1e-9,
            "{}",
            case.name
        );
    }
}

/// A library user may name a vehicle anything: every output format takes a name of 70,000
/// characters (a format width once overflowed its 16 bits), and a name with control
/// characters still gives a Markdown table on one line a row (the charts' SVG is checked in
/// bekker-charts' tests).
#[test]
fn any_name_renders_in_every_format() {
    for name in ["n".repeat(70_000), "esc\u{1b}[31m and cr\r".to_owned()] {
        let mut scenario = bekker_report::Scenario::spreadsheet().unwrap();
        let track = scenario.vehicles[0].clone();
        scenario.vehicles = vec![
            bekker_vehicle::Vehicle::track(
                name.as_str(),
                bekker_vehicle::TrackSpec {
                    width: 3.0,
                    length: 25.0,
                    count: 2,
                    weight: track.weight(),
                    grouser_height: 0.0,
                },
            )
            .unwrap(),
        ];
        let report = bekker_report::evaluate(&scenario).unwrap();
        assert!(report.render_text().contains(&name[..40.min(name.len())]));
        let markdown = report.render_markdown();
        assert!(!markdown.contains('\r') && !markdown.contains('\u{1b}'));
        assert!(!report.render_csv().is_empty());
        serde_json::to_string(&report).unwrap();
    }
}

/// A valid φ near 90° leaves out only the rows whose models cannot be computed there, with
/// a warning that says why, and keeps every other row: Terzaghi's factors (N_q grows as
/// e^(π tan φ)) exceed f64 beyond about 89.74°, so the bearing capacity and the bulldozing
/// that Bekker's rigid wheel subtracts are left out; Wong and Reece's stress integral stops
/// converging near 89.85° on the LRV's wheels. (Both reports were refused whole before, one
/// with "check their units".)
#[test]
fn a_friction_angle_near_90_leaves_out_only_the_rows_that_need_it() {
    use bekker_files::{FileFormat, parse_scenario};
    let read = |name: &str, phi: f64| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples")
            .join(name);
        let text = std::fs::read_to_string(path).unwrap();
        let text: String = text
            .lines()
            .map(|line| {
                if line.starts_with("friction_angle_deg") {
                    format!("friction_angle_deg = {phi}")
                } else {
                    line.to_owned()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        evaluate(&parse_scenario(&text, FileFormat::Toml).unwrap()).unwrap()
    };
    let every = read("every-key.toml", 89.9);
    let (tracked, wheeled) = (&every.vehicles[0], &every.vehicles[1]);
    assert_eq!(tracked.rows.get(Row::BearingCapacity), None);
    assert_eq!(wheeled.rows.get(Row::WheelBulldozingResistance), None);
    assert_eq!(wheeled.rows.get(Row::DrawbarPullRigidWheel), None);
    assert!(
        tracked
            .warnings
            .iter()
            .any(|w| w.contains("bearing capacity is left out")),
        "{:?}",
        tracked.warnings
    );
    assert!(
        wheeled
            .warnings
            .iter()
            .any(|w| w.contains("rigid-wheel rows are left out")),
        "{:?}",
        wheeled.warnings
    );
    for v in &every.vehicles {
        for row in [
            Row::DrawbarPull,
            Row::Sinkage,
            Row::TractiveEffort,
            Row::CompactionResistance,
        ] {
            assert!(v.rows.get(row).is_some_and(f64::is_finite), "{row:?}");
        }
    }
    // Below the factors' limit the rows are there.
    let below = read("every-key.toml", 89.7);
    assert!(
        below.vehicles[0]
            .rows
            .get(Row::BearingCapacity)
            .is_some_and(f64::is_finite)
    );
    let lunar = read("lrv-lunar.toml", 89.9);
    let lrv = &lunar.vehicles[0];
    assert_eq!(lrv.rows.get(Row::WrDrawbarPull), None);
    assert!(
        lrv.warnings
            .iter()
            .any(|w| w.contains("Wong and Reece's rows are left out")),
        "{:?}",
        lrv.warnings
    );
    assert!(lrv.rows.get(Row::DrawbarPull).is_some_and(f64::is_finite));
    assert!(
        read("lrv-lunar.toml", 89.5).vehicles[0]
            .rows
            .get(Row::WrDrawbarPull)
            .is_some()
    );
}
