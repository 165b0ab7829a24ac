//! Invariants of the whole report over random valid and invalid scenarios.

use bekker_report::{Operating, ReportError, Row, Scenario, evaluate};
use bekker_soil::{Soil, SoilParams};
use bekker_vehicle::{TrackSpec, Vehicle, WesData, WheeledSpec};
use bekker_vehicle::{TrackWes, Transmission, WheelWes};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/properties.txt",
        ))),
        ..ProptestConfig::default()
    }
}

prop_compose! {
    /// Soils across and beyond the published range (Wong's tables span n 0.3 to 1.6,
    /// φ 0 to 40°, c 0 to 10 psi).
    fn soils()(
        cohesion in 0.0f64..20.0, phi in 0.0f64..89.9, kc in 0.0f64..500.0,
        kphi in 0.001f64..500.0, n in 0.1f64..2.0, k1 in 1e-6f64..10.0,
        k2 in prop_oneof![Just(1.0), 1.0f64..1e4], z in 0.0f64..10.0,
    ) -> SoilParams {
        SoilParams {
            cohesion, friction_angle_deg: phi, kc, kphi, n, k1, k2,
            shear_modulus_k: Some(1.0), unit_weight: Some(0.06), cone_depth: z,
        }
    }
}

prop_compose! {
    fn vehicles()(
        wheeled in any::<bool>(), width in 0.5f64..40.0, length in 1.0f64..300.0,
        count in 1u32..=4, weight in 1.0f64..1e6, h in 0.0f64..5.0, with_wes in any::<bool>(),
        bogies in 0u32..12, clearance in 0.0f64..30.0, hp in 0.0f64..1500.0,
    ) -> Vehicle {
        let vehicle = if wheeled {
            Vehicle::wheeled("w", WheeledSpec {
                tyre_width: width, print_length: length / 4.0, axles: count, weight,
                tread_height: h,
            }).unwrap()
        } else {
            Vehicle::track("t", TrackSpec { width, length, count, weight, grouser_height: h }).unwrap()
        };
        if !with_wes {
            return vehicle;
        }
        let wes = if wheeled {
            WesData::Wheeled(WheelWes::new(2.0 * width, clearance, hp, Transmission::Manual, h > 1.0).unwrap())
        } else {
            WesData::Track(TrackWes::new(bogies, width * 4.0, clearance, hp, Transmission::Automatic).unwrap())
        };
        vehicle.with_wes(wes).unwrap()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn the_rows_of_valid_input_hold_their_equations(
        soil in soils(), vehicles in proptest::collection::vec(vehicles(), 1..4),
        slip in 0.0f64..=1.0, x_fraction in 0.0f64..=1.0,
    ) {
        let params = soil;
        let soil = Soil::new(soil).unwrap();
        // x within every track's length.
        let shortest = vehicles.iter().map(|v| v.footprint().length).fold(f64::INFINITY, f64::min);
        let operating = Operating::new(slip, x_fraction * shortest).unwrap();
        let scenario = Scenario::new(soil, operating, vehicles.clone());
        match evaluate(&scenario) {
            Ok(report) => {
                let tan = params.friction_angle_deg.to_radians().tan();
                let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300);
                for (vehicle, input) in report.vehicles.iter().zip(&vehicles) {
                    let rows = &vehicle.rows;
                    let get = |row: Row| rows.get(row).unwrap();
                    let print = input.footprint();
                    let w = input.weight();
                    // Every spreadsheet row is there, the WES rows exactly when the vehicle
                    // has WES data.
                    for row in Row::SPREADSHEET {
                        prop_assert_eq!(rows.get(row).is_some(), !row.needs_wes() || input.wes().is_some(), "{}", row.key());
                    }
                    // The equations of the rows, recomputed here from the inputs: A = N·b·l,
                    // p = W/A, eq. 19, eq. 8, eq. 22 and DP = H − Rc on the flat.
                    let area = f64::from(print.count) * print.width * print.length;
                    prop_assert!(close(get(Row::ContactArea), area, 1e-15));
                    prop_assert!(close(get(Row::GroundPressure), w / area, 1e-15));
                    prop_assert!(close(get(Row::ThrustTotal), area * params.cohesion + w * tan, 1e-12));
                    prop_assert!(close(get(Row::SoilStrength), params.cohesion + w / area * tan, 1e-12));
                    let z = (w / area / (params.kc / print.width + params.kphi)).powf(1.0 / params.n);
                    prop_assert!(close(get(Row::Sinkage), z, 1e-9), "sinkage {} vs {z}", get(Row::Sinkage));
                    prop_assert_eq!(get(Row::DrawbarPull), get(Row::ThrustTotal) - get(Row::CompactionResistance));
                    prop_assert_eq!(get(Row::DpPerWeight), get(Row::DrawbarPull) / w);
                    // The tractive force and effort never exceed the soil strength, and the
                    // tractive pull is the force over the area less the resistance.
                    let strength = get(Row::SoilStrength);
                    prop_assert!(get(Row::TractiveForce) <= strength * (1.0 + 1e-12));
                    prop_assert!(get(Row::TractiveEffort) <= strength * (1.0 + 1e-12));
                    prop_assert_eq!(
                        get(Row::DrawbarPullTractive),
                        get(Row::TractiveForce) * area - get(Row::CompactionResistance)
                    );
                }
                // The table shows every vehicle's column.
                let table = report.render_text();
                prop_assert!(table.contains("Drawbar-Pull"));
                for vehicle in &report.vehicles {
                    prop_assert!(table.contains(&vehicle.name));
                }
            }
            // The only failure valid input may meet is a VCI formula outside its domain
            // (a very light vehicle with a high clearance gives MI below the fit's pole).
            Err(ReportError::Vehicle { problem, .. }) => {
                let message = problem.to_string();
                prop_assert!(message.contains("undefined for a mobility index"), "{}", message);
            }
            Err(other) => prop_assert!(false, "unexpected error {}", other),
        }
    }

    /// `stages::lane_columns` names the batch kernel's columns by their rows: on a batch of
    /// one lane (the vehicle's loading, the soil's kinematic factors) every column equals the
    /// report's closed-form row of that load to the bit, and it gives exactly the rows the
    /// report gives (the WES rows with WES data, Janosi's with a K, the internal resistance
    /// where the vehicle has one).
    #[test]
    fn lane_columns_are_the_closed_form_rows(
        soil in soils(), vehicle in vehicles(), slip in 0.0f64..=1.0, x_fraction in 0.0f64..=1.0,
        internal in prop_oneof![Just(None), (0.0f64..0.3).prop_map(Some)],
        janosi in any::<bool>(), slope in 0.0f64..40.0,
    ) {
        use bekker_report::stages::{self, Kinematics, SoilContext, VehicleTerms};
        let params = SoilParams { shear_modulus_k: janosi.then_some(1.5), ..soil };
        let soil = Soil::new(params).unwrap();
        let vehicle = match internal {
            Some(fraction) => vehicle.with_internal_resistance(fraction).unwrap(),
            None => vehicle,
        };
        let operating = Operating::new(slip, x_fraction * vehicle.footprint().length)
            .unwrap()
            .with_slope(slope)
            .unwrap();
        let context = SoilContext::new(&soil, &operating).unwrap();
        let Ok((_, load, pulls)) = stages::closed_stages(&context, &operating, &vehicle) else {
            return Ok(());
        };
        let mut expected = bekker_report::Rows::default();
        stages::closed_form_rows(&load, &pulls, &mut expected);
        let kinematics = Kinematics::new(&context, &operating, &vehicle).unwrap();
        let terms = VehicleTerms::new(&operating, &vehicle);
        let lanes = bekker_batch::SoilLanes {
            cohesion: &[params.cohesion], friction_angle_deg: &[params.friction_angle_deg],
            kc: &[params.kc], kphi: &[params.kphi], n: &[params.n],
            cone_depth: params.cone_depth, cone_terms: context.cone_terms(), factors: None,
        };
        let valid = lanes.valid().unwrap();
        let mut rows = bekker_batch::RowLanes::default();
        prop_assert!(stages::load_lanes(&terms, Some(&kinematics), &valid, &mut rows));
        prop_assert!(terms.acceptance().unwrap().accepts(&rows, 0));
        let columns = stages::lane_columns(&terms, &rows).unwrap();
        for row in Row::ALL {
            let got = columns[row.index()].map(|c| c.at(0));
            prop_assert_eq!(got.map(f64::to_bits), expected.get(row).map(f64::to_bits), "{}", row.key());
        }
    }

    #[test]
    fn arbitrary_operating_points_are_ok_or_err(slip in any::<f64>(), x in any::<f64>()) {
        let scenario = Scenario::spreadsheet().unwrap();
        match Operating::new(slip, x) {
            Ok(operating) => {
                prop_assert!((0.0..=1.0).contains(&slip) && x.is_finite() && x >= 0.0);
                let scenario = Scenario { operating, ..scenario };
                match evaluate(&scenario) {
                    Ok(report) => prop_assert!(x <= 25.0 && report.vehicles.len() == 2),
                    Err(err) => prop_assert!(x > 25.0 && err.to_string().contains("vehicle 'tracked': x ="), "{}", err),
                }
            }
            // The message names the first input out of range and its allowed range.
            Err(err) => {
                let message = err.to_string();
                if (0.0..=1.0).contains(&slip) {
                    prop_assert!(!(x.is_finite() && x >= 0.0));
                    prop_assert_eq!(message, format!("x = {x} is out of range: allowed [0, inf) in"));
                } else {
                    prop_assert_eq!(
                        message,
                        format!("operating point: slip = {slip} is out of range: allowed [0, 1] (a ratio, not a percentage)")
                    );
                }
            }
        }
    }
}

#[test]
fn limits_of_the_design_card() {
    // c = 0: thrust_total = W·tan φ; φ = 0: thrust_total = A·c, checked on the full report.
    let base = Scenario::spreadsheet().unwrap();
    let params = base.soil.params();
    for (cohesion, phi) in [(0.0, 30.0), (0.2, 0.0)] {
        let soil = Soil::new(SoilParams {
            cohesion,
            friction_angle_deg: phi,
            ..params
        })
        .unwrap();
        let report = evaluate(&Scenario {
            soil,
            ..base.clone()
        })
        .unwrap();
        for vehicle in &report.vehicles {
            let total = vehicle.rows.get(Row::ThrustTotal).unwrap();
            let expected = if cohesion == 0.0 {
                vehicle.weight * phi.to_radians().tan()
            } else {
                vehicle.footprint.area * cohesion
            };
            assert!(
                (total - expected).abs() <= 1e-12 * expected,
                "{total} vs {expected}"
            );
        }
    }
}

#[test]
fn a_scenario_without_vehicles_is_an_error() {
    let scenario = Scenario {
        vehicles: Vec::new(),
        ..Scenario::spreadsheet().unwrap()
    };
    assert_eq!(evaluate(&scenario).unwrap_err(), ReportError::NoVehicles);
}
