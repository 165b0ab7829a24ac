//! The rows beyond the spreadsheet: slopes, gradeability, Janosi, optimum slip, rigid wheels
//! and the per-track compaction option, through scenarios and the report.

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Compaction, Operating, Row, Scenario, evaluate};
use bekker_soil::{Soil, SoilParams};
use bekker_vehicle::{TrackSpec, Vehicle, WheeledSpec};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn golden() -> Scenario {
    Scenario::spreadsheet().unwrap()
}

fn on_slope(scenario: &Scenario, deg: f64) -> Scenario {
    Scenario {
        operating: scenario.operating.with_slope(deg).unwrap(),
        ..scenario.clone()
    }
}

fn dp(scenario: &Scenario, vehicle: usize) -> f64 {
    evaluate(scenario).unwrap().vehicles[vehicle]
        .rows
        .get(Row::DrawbarPull)
        .unwrap()
}

#[test]
fn flat_ground_has_no_grade_resistance_and_the_bdtm_rows_are_unchanged() {
    let flat = evaluate(&golden()).unwrap();
    let explicit = evaluate(&on_slope(&golden(), 0.0)).unwrap();
    for (a, b) in flat.vehicles.iter().zip(&explicit.vehicles) {
        assert_eq!(a.rows.get(Row::GradeResistance), Some(0.0));
        for row in Row::SPREADSHEET {
            assert_eq!(a.rows.get(row), b.rows.get(row), "{}", row.key());
        }
    }
}

#[test]
fn a_slope_loads_the_soil_with_w_cos_theta_and_subtracts_w_sin_theta() {
    // At 10°: grade resistance 900·sin 10° = 156.283 lb; the soil carries 900·cos 10° =
    // 886.327 lb, so the track's friction thrust is 886.327·tan 30° = 511.721 lb.
    let report = evaluate(&on_slope(&golden(), 10.0)).unwrap();
    let track = &report.vehicles[0].rows;
    assert!(
        (track.get(Row::GradeResistance).unwrap() - 900.0 * 10f64.to_radians().sin()).abs() < 1e-9
    );
    assert!(
        (track.get(Row::ThrustFriction).unwrap() - 900.0 * 10f64.to_radians().cos() / 3f64.sqrt())
            .abs()
            < 1e-9
    );
    let h = track.get(Row::ThrustTotal).unwrap();
    let rc = track.get(Row::CompactionResistance).unwrap();
    let grade = track.get(Row::GradeResistance).unwrap();
    assert!((track.get(Row::DrawbarPull).unwrap() - (h - rc - grade)).abs() < 1e-9);
}

#[test]
fn per_track_compaction_is_the_spreadsheets_over_n_to_the_one_over_n() {
    let scenario = golden();
    let per_track = Scenario {
        operating: scenario.operating.with_compaction(Compaction::PerTrack),
        ..scenario.clone()
    };
    let (a, b) = (evaluate(&scenario).unwrap(), evaluate(&per_track).unwrap());
    for (s, p) in a.vehicles.iter().zip(&b.vehicles) {
        let expected = s.rows.get(Row::CompactionResistance).unwrap() / 2f64.powf(1.0 / 0.9);
        assert!(
            (p.rows.get(Row::CompactionResistance).unwrap() - expected).abs() < 1e-12 * expected
        );
    }
}

#[test]
fn rigid_wheels_bulldozing_and_scenario_keys() {
    let text = r#"
        units = "imperial"
        [soil]
        cohesion = 0.2
        friction_angle_deg = 30
        kc = 20
        kphi = 3
        n = 0.9
        k1 = 0.3
        k2 = 2.0
        unit_weight = 0.06
        [operating]
        slip = 0.2
        bulldozing = true
        [[vehicle]]
        name = "rover"
        kind = "wheeled"
        weight = 900
        width = 4
        length = 6
        axles = 2
        diameter = 20
    "#;
    let report = evaluate(&parse_scenario(text, FileFormat::Toml).unwrap()).unwrap();
    let rows = &report.vehicles[0].rows;
    for row in [
        Row::WheelSinkage,
        Row::WheelContactLength,
        Row::WheelCompactionResistance,
        Row::WheelBulldozingResistance,
        Row::DrawbarPullRigidWheel,
    ] {
        assert!(rows.get(row).unwrap() > 0.0, "{}", row.key());
    }
    // The hand value of the sinkage at D = 20 in: (675 / (2.1·32·√20))^(1/1.4) = 1.78244 in.
    assert!((rows.get(Row::WheelSinkage).unwrap() - 1.782_435_938).abs() < 1e-8);
    // No Janosi K in this soil: no Janosi rows.
    assert_eq!(rows.get(Row::ThrustJanosi), None);
    // The rigid-wheel drawbar pull is the arc thrust less compaction and bulldozing.
    let arc_area = 4.0 * 4.0 * rows.get(Row::WheelContactLength).unwrap();
    let thrust = arc_area * 0.2 + 900.0 / 3f64.sqrt();
    let expected = thrust
        - rows.get(Row::WheelCompactionResistance).unwrap()
        - rows.get(Row::WheelBulldozingResistance).unwrap();
    assert!((rows.get(Row::DrawbarPullRigidWheel).unwrap() - expected).abs() < 1e-9);
    // Bulldozing needs the unit weight.
    let without = text.replace("unit_weight = 0.06", "");
    let err = evaluate(&parse_scenario(&without, FileFormat::Toml).unwrap()).unwrap_err();
    assert!(err.to_string().contains("unit_weight"), "{err}");
    // Bekker's rigid-wheel sinkage of one of the four wheels, W_w = 225 lb on b = 4 in:
    // z = (3·W_w / ((3 − n)·(kc + b·kφ)·√D))^(2/(2n + 1)) = (675 / (2.1·32·√D))^(1/1.4).
    let sinkage = |d: f64| (675.0 / (2.1 * 32.0 * d.sqrt())).powf(1.0 / 1.4);
    // D = 6 in: z = 2.740 in, past D/4 = 1.5 in (a warning) but within D/2 = 3 in.
    let rut = text.replace("diameter = 20", "diameter = 6");
    let report = evaluate(&parse_scenario(&rut, FileFormat::Toml).unwrap()).unwrap();
    let z = report.vehicles[0].rows.get(Row::WheelSinkage).unwrap();
    assert!((z - sinkage(6.0)).abs() < 1e-12 * z, "{z}");
    assert!((z - 2.740).abs() < 1e-3, "{z}");
    // The deep rut's warning first; then, where a wheel model's verdict differs from the
    // flat print's, the wheel models' disagreement.
    let warnings = &report.vehicles[0].warnings;
    assert_eq!(
        warnings[0],
        format!(
            "rigid-wheel sinkage {} in exceeds D/4 = 1.5 in: Bekker's rigid wheel assumes a small sinkage",
            bekker_report::format_significant(z, 5)
        )
    );
    let flat = report.vehicles[0].rows.get(Row::DrawbarPull).unwrap();
    let rigid = report.vehicles[0]
        .rows
        .get(Row::DrawbarPullRigidWheel)
        .unwrap();
    assert_eq!(
        warnings.len(),
        1 + usize::from((flat > 0.0) != (rigid > 0.0)),
        "{warnings:?}"
    );
    // D = 3 in: z = 3.510 in, past D/2 = 1.5 in, where the model has no meaning: an error.
    let small = text.replace("diameter = 20", "diameter = 3");
    let err = evaluate(&parse_scenario(&small, FileFormat::Toml).unwrap()).unwrap_err();
    let message = err.to_string();
    let value = message
        .strip_prefix("vehicle 'rover': wheel_sinkage = ")
        .and_then(|rest| {
            rest.split_once(" is out of range: allowed at most D/2 for Bekker's rigid wheel")
        })
        .and_then(|(value, _)| value.parse::<f64>().ok());
    let value = value.unwrap_or_else(|| panic!("unexpected message: {message}"));
    assert!((value - sinkage(3.0)).abs() < 1e-12 * value, "{message}");
    let bad_slope = text.replace("bulldozing = true", "slope_deg = 95");
    assert!(
        parse_scenario(&bad_slope, FileFormat::Toml)
            .unwrap_err()
            .to_string()
            .contains("operating.slope_deg = 95")
    );
    let bad_mode = text.replace("bulldozing = true", "compaction = \"total\"");
    assert!(
        parse_scenario(&bad_mode, FileFormat::Toml)
            .unwrap_err()
            .to_string()
            .contains("per-track")
    );
}

#[test]
fn a_vehicle_that_cannot_move_on_the_flat_climbs_nothing() {
    // A heavy vehicle on tiny prints in a soft clay: DP < 0 on the flat.
    let params = SoilParams {
        cohesion: 0.2,
        friction_angle_deg: 0.0,
        ..golden().soil.params()
    };
    let soil = Soil::new(params).unwrap();
    let vehicle = Vehicle::wheeled(
        "stuck",
        WheeledSpec {
            tyre_width: 2.0,
            print_length: 2.0,
            axles: 2,
            weight: 2000.0,
            tread_height: 0.0,
        },
    )
    .unwrap();
    let report = evaluate(&Scenario::new(
        soil,
        Operating::new(0.2, 1.0).unwrap(),
        vec![vehicle],
    ))
    .unwrap();
    let v = &report.vehicles[0];
    assert!(v.rows.get(Row::DrawbarPull).unwrap() < 0.0);
    assert_eq!(v.rows.get(Row::MaxSlopeDeg), Some(0.0));
    assert!(v.verdict.gradeability.contains("cannot move on the flat"));
}

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/beyond.txt",
        ))),
        ..ProptestConfig::default()
    }
}

prop_compose! {
    fn scenarios()(
        cohesion in 0.0f64..3.0, phi in 0.0f64..45.0, kc in 0.0f64..50.0, kphi in 0.5f64..20.0,
        n in 0.3f64..1.5, k1 in 0.05f64..2.0, k2 in 1.0f64..20.0,
        width in 1.0f64..20.0, length in 5.0f64..100.0, weight in 50.0f64..5000.0,
        slip in 0.01f64..1.0,
    ) -> Scenario {
        let soil = Soil::new(SoilParams {
            cohesion, friction_angle_deg: phi, kc, kphi, n, k1, k2,
            shear_modulus_k: Some(1.0), unit_weight: None, cone_depth: 1.0,
        }).unwrap();
        let vehicle = Vehicle::track("t", TrackSpec { width, length, count: 2, weight, grouser_height: 0.0 }).unwrap();
        Scenario::new(soil, Operating::new(slip, 0.5 * length).unwrap(), vec![vehicle])
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn max_slope_is_a_real_boundary(scenario in scenarios()) {
        let report = evaluate(&scenario).unwrap();
        let max = report.vehicles[0].rows.get(Row::MaxSlopeDeg).unwrap();
        prop_assume!(max > 1e-5 && max < 89.0);
        prop_assert!(dp(&on_slope(&scenario, max - 1e-6), 0) >= 0.0);
        prop_assert!(dp(&on_slope(&scenario, max + 1e-6), 0) < 0.0);
    }

    #[test]
    fn effort_maximum_beats_every_sampled_slip(scenario in scenarios(), samples in proptest::collection::vec(0.0f64..=1.0, 8)) {
        let report = evaluate(&scenario).unwrap();
        let best = report.vehicles[0].rows.get(Row::DrawbarPullEffortMax).unwrap();
        let x = scenario.operating.x().unwrap();
        for slip in samples {
            let at = Scenario { operating: Operating::new(slip, x).unwrap(), ..scenario.clone() };
            let rows = evaluate(&at).unwrap().vehicles[0].rows;
            let value = rows.get(Row::TractiveEffort).unwrap() * rows.get(Row::ContactArea).unwrap()
                - rows.get(Row::CompactionResistance).unwrap();
            prop_assert!(value <= best + 1e-9 * best.abs().max(1.0), "slip {}: {} > {}", slip, value, best);
        }
    }

    #[test]
    fn per_track_compaction_divides_by_n_to_the_one_over_n(scenario in scenarios()) {
        let n = scenario.soil.params().n;
        let per = Scenario { operating: scenario.operating.with_compaction(Compaction::PerTrack), ..scenario.clone() };
        let a = evaluate(&scenario).unwrap().vehicles[0].rows.get(Row::CompactionResistance).unwrap();
        let b = evaluate(&per).unwrap().vehicles[0].rows.get(Row::CompactionResistance).unwrap();
        prop_assert!((b - a / 2f64.powf(1.0 / n)).abs() <= 1e-12 * a);
    }
}
