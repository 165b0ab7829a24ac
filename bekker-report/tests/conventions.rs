//! The field's conventions beside the spreadsheet's, each an option whose default is the
//! spreadsheet's form: NRMM's VCI, Janosi's thrust per rigid wheel, N_γ, the internal
//! resistance and Terzaghi's bearing capacity; and Wong and Reece's driven rigid wheel in the
//! report. Every expected number is derived by hand in the test from the published formula;
//! the wheel models' verdicts are checked against the signs of the rows they judge.

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Report, Row, evaluate};

/// The paper's golden soil (c = 0.2 psi, φ = 30°, kc = 20, kφ = 3, n = 0.9, K = 2 in,
/// γ = 0.06 lb/in³) with `operating` and `vehicles` appended to the file.
fn scenario(soil_extra: &str, operating: &str, vehicles: &str) -> String {
    format!(
        "units = \"imperial\"\n[soil]\ncohesion = 0.2\nfriction_angle_deg = 30\nkc = 20\nkphi = 3\nn = 0.9\nk1 = 0.3\nk2 = 2\nshear_modulus_k = 2\nunit_weight = 0.06\n{soil_extra}\n[operating]\nslip = 0.2\nx = 9\n{operating}\n{vehicles}"
    )
}

fn report(text: &str) -> Report {
    evaluate(&parse_scenario(text, FileFormat::Toml).unwrap()).unwrap()
}

fn row(report: &Report, vehicle: usize, row: Row) -> f64 {
    report.vehicles[vehicle].rows.get(row).unwrap()
}

const WHEELED: &str = "[[vehicle]]\nname = \"wheeled\"\nkind = \"wheeled\"\nweight = 900\nwidth = 4\nlength = 6\naxles = 2\ndiameter = 20\n";
const TRACKED: &str = "[[vehicle]]\nname = \"tracked\"\nkind = \"track\"\nweight = 900\nwidth = 3\nlength = 25\ncount = 2\ngrouser_height = 2\n";
const WES: &str =
    "[vehicle.wes]\nradius = 10\nclearance = 5\nhorsepower = 15\ntransmission = \"automatic\"\n";

fn heavy(weight: f64, deflection: &str) -> String {
    format!(
        "[[vehicle]]\nname = \"heavy\"\nkind = \"wheeled\"\nweight = {weight}\nwidth = 4\nlength = 6\naxles = 2\n{WES}{deflection}"
    )
}

/// NRMM (Priddy and Willoughby, 2006): beyond MI = 115 a wheeled VCI1 is 4.1·MI^0.446, and a
/// deflected tyre multiplies it by (0.15/(δ/h))^0.25; VCI50 stays the spreadsheet's. The
/// spreadsheet's own formula there is 11.48 + 0.2·MI − 39.2/(MI + 3.74), and its report warns.
#[test]
fn nrmm_vci_beyond_mi_115_and_the_deflection_factor() {
    let spreadsheet = report(&scenario("", "", &heavy(9000.0, "")));
    let mi = row(&spreadsheet, 0, Row::MobilityIndex);
    assert!(mi > 115.0, "{mi}");
    let vci1 = row(&spreadsheet, 0, Row::Vci1);
    assert!((vci1 - (11.48 + 0.2 * mi - 39.2 / (mi + 3.74))).abs() < 1e-9);
    assert!(
        spreadsheet.vehicles[0]
            .warnings
            .iter()
            .any(|w| w.contains("beyond 115"))
    );

    let nrmm = report(&scenario("", "vci = \"nrmm\"", &heavy(9000.0, "")));
    assert_eq!(row(&nrmm, 0, Row::MobilityIndex), mi);
    assert!((row(&nrmm, 0, Row::Vci1) - 4.1 * mi.powf(0.446)).abs() < 1e-9);
    assert_eq!(row(&nrmm, 0, Row::Vci50), row(&spreadsheet, 0, Row::Vci50));
    assert!(nrmm.vehicles[0].warnings.is_empty());

    let deflected = report(&scenario(
        "",
        "vci = \"nrmm\"",
        &heavy(9000.0, "deflection = 0.25\n"),
    ));
    let factor = (0.15f64 / 0.25).powf(0.25);
    assert!((row(&deflected, 0, Row::Vci1) - 4.1 * mi.powf(0.446) * factor).abs() < 1e-9);

    // Below MI = 115 NRMM's VCI1 is the spreadsheet's.
    let light = |operating| report(&scenario("", operating, &heavy(900.0, "")));
    assert_eq!(
        row(&light("vci = \"nrmm\""), 0, Row::Vci1),
        row(&light(""), 0, Row::Vci1)
    );
}

/// Janosi's thrust per wheel over its arc (as the LTV white paper computes it):
/// H = (N·b·l·c + W·tan φ)·(1 − (1 − e^(−t))/t), t = i·l/K, with the rigid wheel's own arc
/// l = (D/2)·acos(1 − 2z/D) from its row; DP = H − Rc_w − (bulldozing) − grade.
#[test]
fn janosi_thrust_per_wheel_over_its_arc() {
    let report = report(&scenario("", "", WHEELED));
    let arc = row(&report, 0, Row::WheelContactLength);
    let z = row(&report, 0, Row::WheelSinkage);
    assert!((arc - 10.0 * (1.0 - 2.0 * z / 20.0).acos()).abs() < 1e-12);
    let t = 0.2 * arc / 2.0;
    let factor = 1.0 - (1.0 - (-t).exp()) / t;
    let h = (4.0 * 4.0 * arc * 0.2 + 900.0 * 30f64.to_radians().tan()) * factor;
    assert!((row(&report, 0, Row::WheelThrustJanosi) - h).abs() < 1e-9 * h);
    let rc = row(&report, 0, Row::WheelCompactionResistance);
    assert!((row(&report, 0, Row::DrawbarPullRigidWheelJanosi) - (h - rc)).abs() < 1e-9 * h);
    // BDTM's per-side reading is left as it was.
    assert!(
        report.vehicles[0]
            .rows
            .get(Row::DrawbarPullRigidWheel)
            .is_some()
    );
}

/// Bekker's bulldozing: only K_γ = (2·N_γ/tan φ + 1)·cos²φ depends on N_γ, in the wedge term
/// b·sin(α + φ)/(2·sin α·cos φ)·γ·z²·K_γ. The LTV form divides Vesić's 2·N_γ/tan φ =
/// 4·(N_q + 1) by 1 + 0.4·sin 4φ, so the two front wheels' resistances differ by
/// 2·b·sin(α + φ)/(2·sin α·cos φ)·γ·z²·cos²φ·4·(N_q + 1)·(1/(1 + 0.4·sin 4φ) − 1).
#[test]
fn n_gamma_of_the_ltv_white_paper() {
    let vesic = report(&scenario("", "bulldozing = true", WHEELED));
    let ltv = report(&scenario(
        "",
        "bulldozing = true\nn_gamma = \"ltv\"",
        WHEELED,
    ));
    let phi = 30f64.to_radians();
    let z = row(&vesic, 0, Row::WheelSinkage);
    let alpha = row(&vesic, 0, Row::WheelContactLength) / 10.0;
    // Terzaghi's N_q = e^(2·(3π/4 − φ/2)·tan φ)/(2·cos²(π/4 + φ/2)) = 22.456 at 30°.
    let nq = (2.0 * (0.75 * std::f64::consts::PI - phi / 2.0) * phi.tan()).exp()
        / (2.0 * (std::f64::consts::FRAC_PI_4 + phi / 2.0).cos().powi(2));
    assert!((nq - 22.456).abs() < 1e-3);
    let delta = 4.0 * (nq + 1.0) * (1.0 / (1.0 + 0.4 * (4.0 * phi).sin()) - 1.0);
    let wedge = 4.0 * (alpha + phi).sin() / (2.0 * alpha.sin() * phi.cos())
        * 0.06
        * z
        * z
        * phi.cos().powi(2);
    let expected = 2.0 * wedge * delta;
    let got = row(&ltv, 0, Row::WheelBulldozingResistance)
        - row(&vesic, 0, Row::WheelBulldozingResistance);
    assert!(
        (got - expected).abs() < 1e-9 * expected.abs(),
        "{got} vs {expected}"
    );
    assert!(got < 0.0);
    assert!(ltv.render_text().contains("N_gamma: ltv"));
}

/// An internal resistance of f·W comes off every drawbar pull, Wong and Reece's included, and
/// shows as a row; the other rows do not move.
#[test]
fn internal_resistance_comes_off_every_drawbar_pull() {
    let with = |extra: &str| {
        let vehicles = format!("{TRACKED}{extra}\n{WHEELED}{extra}\n");
        report(&scenario("", "", &vehicles))
    };
    let plain = with("");
    let resisted = with("internal_resistance = 0.05");
    let pulls = [
        Row::DrawbarPull,
        Row::DrawbarPullGrouser,
        Row::DrawbarPullTractive,
        Row::DrawbarPullJanosi,
        Row::DrawbarPullEffortMax,
        Row::DrawbarPullRigidWheel,
        Row::DrawbarPullRigidWheelJanosi,
        Row::WrDrawbarPull,
    ];
    for v in 0..2 {
        let (a, b) = (&plain.vehicles[v].rows, &resisted.vehicles[v].rows);
        assert_eq!(b.get(Row::InternalResistance), Some(0.05 * 900.0));
        assert_eq!(a.get(Row::InternalResistance), None);
        for (row, value) in a.iter() {
            let after = b.get(row).unwrap();
            if pulls.contains(&row) {
                assert!((value - after - 45.0).abs() < 1e-9, "{row:?}");
            } else if !matches!(
                row,
                Row::DpPerWeight
                    | Row::DpGrouserPerWeight
                    | Row::DpTractivePerWeight
                    | Row::WrDpPerWeight
                    | Row::MaxSlopeDeg
            ) {
                assert_eq!(value, after, "{row:?}");
            }
        }
    }
}

/// Terzaghi's strip footing at φ = 0: N_c = 3π/2 + 1, N_q = 1, N_γ = 0, so
/// q = (3π/2 + 1)·c + γ·z with the print's own sinkage z; a print whose pressure exceeds it
/// gets a warning.
#[test]
fn terzaghi_bearing_capacity_of_a_print() {
    let clay = "cohesion = 0.5\nfriction_angle_deg = 0\n";
    let text = scenario("", "bearing_capacity = true", TRACKED)
        .replace("cohesion = 0.2\nfriction_angle_deg = 30\n", clay);
    let report = report(&text);
    let z = row(&report, 0, Row::Sinkage);
    let q = (1.5 * std::f64::consts::PI + 1.0) * 0.5 + 0.06 * z;
    assert!((row(&report, 0, Row::BearingCapacity) - q).abs() < 1e-12);
    // 900 lb on 150 in² is 6 psi, above q ≈ 2.9 psi.
    assert!(
        report.vehicles[0]
            .warnings
            .iter()
            .any(|w| w.contains("bearing capacity"))
    );
    // Off by default: the spreadsheet's report has no such row.
    let golden = evaluate(&bekker_report::Scenario::spreadsheet().unwrap()).unwrap();
    assert!(
        golden
            .vehicles
            .iter()
            .all(|v| v.rows.get(Row::BearingCapacity).is_none())
    );
}

/// Wong and Reece's rows in the report: the drawbar pull is all wheels' less the grade, the
/// sinkage is r·(1 − cos θ1), the efficiency DP_w·(1 − i)·r/T; the values stated in the
/// notes; the same scenario in SI gives the same rows, slip-sinkage included (n1 is applied to
/// depths in metres in both).
#[test]
fn wong_reece_rows_and_their_units() {
    let soil = "theta_m_a0 = 0.4\ntheta_m_a1 = 0.15\nslip_sinkage_n1 = 0.2\n";
    let report = report(&scenario(soil, "slope_deg = 5", WHEELED));
    let rows = &report.vehicles[0].rows;
    let theta1 = row(&report, 0, Row::WrEntryAngleDeg).to_radians();
    assert!((row(&report, 0, Row::WrSinkage) - 10.0 * (1.0 - theta1.cos())).abs() < 1e-12);
    let dp = row(&report, 0, Row::WrDrawbarPull);
    let per_wheel = (dp + row(&report, 0, Row::GradeResistance)) / 4.0;
    let t = row(&report, 0, Row::WrTorque);
    // This wheel on this soil pulls nothing (each wheel's DP below 0): no efficiency, and a
    // warning that says why (an efficiency, a share of the power put in, lies in [0, 1]).
    assert!(per_wheel < 0.0 && t > 0.0, "{per_wheel} {t}");
    assert_eq!(rows.get(Row::WrTractiveEfficiency), None);
    let warnings = &report.vehicles[0].warnings;
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("no Wong-Reece tractive efficiency")),
        "{warnings:?}"
    );
    // A firmer soil (c = 3 psi) pulls: DP_w·(1 − i)·r/T, in (0, 1].
    let firm = self::report(
        &scenario(soil, "slope_deg = 5", WHEELED).replace("cohesion = 0.2", "cohesion = 3"),
    );
    let firm_wheel =
        (row(&firm, 0, Row::WrDrawbarPull) + row(&firm, 0, Row::GradeResistance)) / 4.0;
    let efficiency = row(&firm, 0, Row::WrTractiveEfficiency);
    let firm_torque = row(&firm, 0, Row::WrTorque);
    assert!((efficiency - firm_wheel * 0.8 * 10.0 / firm_torque).abs() < 1e-12);
    assert!(efficiency > 0.0 && efficiency <= 1.0, "{efficiency}");
    assert!((row(&report, 0, Row::WrDpPerWeight) - dp / 900.0).abs() < 1e-15);
    assert!(
        report
            .render_text()
            .contains("theta_m = (0.4 + 0.15 i) theta1, n(i) = n + 0.2 i")
    );

    // The same scenario in SI: c in Pa, kc in N/m^1.9, kφ in N/m^2.9, lengths in m, N.
    let (pa, m, n): (f64, f64, f64) = (6894.757293168361, 0.0254, 4.4482216152605);
    let kc = 20.0 * n / m.powf(1.9);
    let kphi = 3.0 * n / m.powf(2.9);
    let si = format!(
        "units = \"si\"\n[soil]\ncohesion = {}\nfriction_angle_deg = 30\nkc = {kc}\nkphi = {kphi}\nn = 0.9\nk1 = {}\nk2 = 2\nshear_modulus_k = {}\nunit_weight = {}\n{soil}[operating]\nslip = 0.2\nslope_deg = 5\n[[vehicle]]\nname = \"wheeled\"\nkind = \"wheeled\"\nweight = {}\nwidth = {}\nlength = {}\naxles = 2\ndiameter = {}\n",
        0.2 * pa,
        0.3 / m,
        2.0 * m,
        0.06 * n / m.powi(3),
        900.0 * n,
        4.0 * m,
        6.0 * m,
        20.0 * m
    );
    let si = evaluate(&parse_scenario(&si, FileFormat::Toml).unwrap()).unwrap();
    for r in [
        Row::WrEntryAngleDeg,
        Row::WrSinkage,
        Row::WrDrawbarPull,
        Row::WrTorque,
    ] {
        let (a, b) = (row(&report, 0, r), row(&si, 0, r));
        assert!((a - b).abs() <= 1e-8 * a.abs(), "{r:?}: {a} vs {b}");
    }
    // In SI too, no efficiency where the wheels pull nothing.
    assert_eq!(si.vehicles[0].rows.get(Row::WrTractiveEfficiency), None);
}

/// A wheel that sinks past its axle is an error naming the vehicle, not a number: 2000 lb on
/// each 20 in wheel, where Bekker's sinkage is still below r (6.9 in at 1500 lb a wheel).
#[test]
fn a_wheel_that_sinks_past_its_axle_is_refused() {
    let heavy = WHEELED.replace("weight = 900", "weight = 8000");
    let text = scenario("", "", &heavy);
    let scenario = parse_scenario(&text, FileFormat::Toml).unwrap();
    let err = evaluate(&scenario).unwrap_err().to_string();
    assert!(
        err.contains("vehicle 'wheeled'") && err.contains("past its axle"),
        "{err}"
    );
}

/// A wheeled vehicle with a diameter gets a verdict per wheel model, and a warning that
/// names each model's drawbar pull where they disagree: the LETE-sand rover is GO on the
/// flat print but NO-GO with Janosi's thrust and Wong and Reece's (its report once said GO
/// alone). The spreadsheet's vehicles have no diameter: their verdicts are the three.
#[test]
fn wheel_models_get_verdicts_and_a_warning_where_they_disagree() {
    use bekker_report::{Dimension, Go, UnitSystem, format_significant};
    let read = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples")
            .join(name);
        report(&std::fs::read_to_string(path).unwrap())
    };
    let report = read("rover-lete-sand.toml");
    let rover = &report.vehicles[0];
    let verdict = &rover.verdict;
    assert_eq!(verdict.drawbar_pull, Go::Go);
    assert_eq!(verdict.rigid_wheel_janosi, Some(Go::NoGo));
    assert_eq!(verdict.wong_reece, Some(Go::NoGo));
    let dp = |row: Row| rover.rows.get(row).unwrap();
    assert!(dp(Row::DrawbarPull) > 0.0 && dp(Row::DrawbarPullRigidWheelJanosi) < 0.0);
    let warning = rover
        .warnings
        .iter()
        .find(|w| w.contains("the wheel models disagree"))
        .unwrap();
    // Each model's drawbar pull as its row gives it (the file is in SI: newtons).
    let newtons = |row: Row| Dimension::Force.from_internal(dp(row), UnitSystem::Si);
    let said = |model: &str, go: &str, row: Row| {
        format!(
            "{model} {go} (DP {} N)",
            format_significant(newtons(row), 4)
        )
    };
    for part in [
        said("BDTM's flat print", "GO", Row::DrawbarPull),
        said(
            "the rigid wheel with Janosi's thrust",
            "NO-GO",
            Row::DrawbarPullRigidWheelJanosi,
        ),
        said("Wong and Reece's driven wheel", "NO-GO", Row::WrDrawbarPull),
    ] {
        assert!(warning.contains(&part), "{part:?} not in {warning}");
    }
    let text = report.render_text();
    assert!(text.contains("Rigid wheel, Janosi") && text.contains("Wong-Reece (DP > 0)"));
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["vehicles"][0]["verdict"]["wong_reece"], "NO-GO");
    let spreadsheet = read("spreadsheet.toml");
    assert!(
        spreadsheet
            .vehicles
            .iter()
            .all(|v| v.verdict.rigid_wheel.is_none() && v.warnings.is_empty())
    );
    assert!(!spreadsheet.render_text().contains("Rigid wheel (DP > 0)"));
}
