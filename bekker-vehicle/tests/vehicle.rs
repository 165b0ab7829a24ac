//! Tests of the footprints BDTM computes with.

use bekker_vehicle::*;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn wheels(width: f64, print: f64, axles: u32) -> Vehicle {
    Vehicle::wheeled(
        "w",
        WheeledSpec {
            tyre_width: width,
            print_length: print,
            axles,
            weight: 1000.0,
            tread_height: 1.0,
        },
    )
    .unwrap()
}

#[test]
fn six_3x4_wheels_are_four_3x6_wheels() {
    // Example 1: three axles of 3 in × 4 in prints and two axles of 3 in × 6 in prints both
    // give two sides of 3 in × 12 in, A = 72 in².
    let six = wheels(3.0, 4.0, 3).footprint();
    let four = wheels(3.0, 6.0, 2).footprint();
    assert_eq!(six, four);
    assert_eq!(
        (six.width, six.length, six.count, six.area),
        (3.0, 12.0, 2, 72.0)
    );
    // Four 3x4 wheels: 2 sides of 3 × 8 = 48 in² and 1000/48 = 20.8 psi ("21 psi").
    let small = wheels(3.0, 4.0, 2);
    assert_eq!(small.footprint().area, 48.0);
    assert!((small.ground_pressure() - 20.833333333333332).abs() < 1e-12);
}

#[test]
fn evaluation_x_defaults_and_overrides() {
    let track = Vehicle::track(
        "t",
        TrackSpec {
            width: 3.0,
            length: 25.0,
            count: 2,
            weight: 900.0,
            grouser_height: 2.0,
        },
    )
    .unwrap();
    assert_eq!(track.evaluation_x(Some(9.0)).unwrap(), 9.0);
    assert_eq!(
        track.evaluation_x(None).unwrap_err(),
        VehicleError::MissingX
    );
    assert_eq!(track.evaluation_x(Some(25.0)).unwrap(), 25.0);
    let err = track.evaluation_x(Some(26.0)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "x = 26 in is out of range: allowed [0, 25] in (the contact length l)"
    );
    let track = track.with_x(3.0).unwrap();
    assert_eq!(track.evaluation_x(Some(26.0)).unwrap(), 3.0);
    let wheeled = wheels(4.0, 6.0, 2);
    assert_eq!(wheeled.evaluation_x(Some(9.0)).unwrap(), 12.0);
    assert_eq!(
        wheeled
            .clone()
            .with_x(6.0)
            .unwrap()
            .evaluation_x(Some(9.0))
            .unwrap(),
        6.0
    );
    assert!(wheeled.with_x(12.5).is_err());
}

#[test]
fn wes_data_must_match_the_kind() {
    let wheeled = wheels(4.0, 6.0, 2);
    let track_wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic).unwrap();
    let err = wheeled
        .clone()
        .with_wes(WesData::Track(track_wes))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "WES data for a track vehicle cannot be given to a wheeled vehicle"
    );
    let wheel_wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false).unwrap();
    let with = wheeled.with_wes(WesData::Wheeled(wheel_wes)).unwrap();
    assert_eq!(with.wes(), Some(WesData::Wheeled(wheel_wes)));
}

#[test]
fn invalid_vehicles_name_the_field() {
    let spec = TrackSpec {
        width: 3.0,
        length: 25.0,
        count: 2,
        weight: 900.0,
        grouser_height: 2.0,
    };
    let cases = [
        (TrackSpec { width: 0.0, ..spec }, "width"),
        (
            TrackSpec {
                length: -1.0,
                ..spec
            },
            "length",
        ),
        (TrackSpec { count: 0, ..spec }, "count"),
        (
            TrackSpec {
                weight: f64::NAN,
                ..spec
            },
            "weight",
        ),
        (
            TrackSpec {
                grouser_height: -0.1,
                ..spec
            },
            "grouser_height",
        ),
    ];
    for (bad, field) in cases {
        let message = Vehicle::track("t", bad).unwrap_err().to_string();
        assert!(
            message.starts_with(field) && message.contains("allowed"),
            "{message}"
        );
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/vehicle.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn per_side_reading_depends_only_on_total_print_length(
        width in 0.5f64..30.0, print in 0.5f64..30.0, axles in 1u32..8, weight in 1.0f64..1e6,
    ) {
        let vehicle = Vehicle::wheeled("w", WheeledSpec {
            tyre_width: width, print_length: print, axles, weight, tread_height: 0.0,
        }).unwrap();
        let fp = vehicle.footprint();
        prop_assert_eq!(fp.count, 2);
        prop_assert!((fp.length - f64::from(axles) * print).abs() <= 1e-12 * fp.length);
        prop_assert!((fp.area - 2.0 * f64::from(axles) * width * print).abs() <= 1e-12 * fp.area);
        prop_assert!(vehicle.ground_pressure().is_finite());
    }

    #[test]
    fn any_track_input_is_valid_or_an_error(
        width in any::<f64>(), length in any::<f64>(), count in any::<u32>(),
        weight in any::<f64>(), h in any::<f64>(),
    ) {
        let result = Vehicle::track("t", TrackSpec { width, length, count, weight, grouser_height: h });
        let valid = width.is_finite() && width > 0.0 && length.is_finite() && length > 0.0
            && count >= 1 && weight.is_finite() && weight > 0.0 && h.is_finite() && h >= 0.0
            && (f64::from(count) * width * length).is_finite();
        prop_assert_eq!(result.is_ok(), valid);
    }
}
