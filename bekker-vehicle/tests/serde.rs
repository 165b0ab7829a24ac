//! With the `serde` feature, deserialising WES data checks it as the constructors do (the
//! fields are private behind validating constructors; a derived `Deserialize` skipped them).
#![cfg(feature = "serde")]

use bekker_vehicle::{TrackWes, Transmission, WheelWes};

#[test]
fn deserialised_wes_data_is_checked_as_the_constructors_check_it() {
    let track = r#"{"bogies": 0, "shoe_area": 12.0, "clearance": 5.0, "horsepower": 15.0, "transmission": "automatic"}"#;
    let expected = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic).unwrap();
    assert_eq!(serde_json::from_str::<TrackWes>(track).unwrap(), expected);
    // What the constructor refuses: a shoe of no area, a negative clearance.
    for (good, bad, field) in [
        ("\"shoe_area\": 12.0", "\"shoe_area\": 0.0", "shoe_area"),
        ("\"clearance\": 5.0", "\"clearance\": -1.0", "clearance"),
    ] {
        let text = track.replace(good, bad);
        let error = serde_json::from_str::<TrackWes>(&text).unwrap_err();
        assert!(error.to_string().contains(field), "{text}: {error}");
    }
    let wheel = r#"{"radius": 10.0, "clearance": 5.0, "horsepower": 15.0, "transmission": "manual", "chains": false, "deflection": 0.15}"#;
    let expected = WheelWes::new(10.0, 5.0, 15.0, Transmission::Manual, false)
        .and_then(|w| w.with_deflection(0.15))
        .unwrap();
    assert_eq!(serde_json::from_str::<WheelWes>(wheel).unwrap(), expected);
    // A deflection outside (0, 1) and a tyre of no radius are refused.
    let error = serde_json::from_str::<WheelWes>(&wheel.replace("0.15", "1.5")).unwrap_err();
    assert!(error.to_string().contains("deflection"), "{error}");
    let error = serde_json::from_str::<WheelWes>(&wheel.replace("10.0", "0.0")).unwrap_err();
    assert!(error.to_string().contains("radius"), "{error}");
    // Serialising and reading back gives the same data.
    let text = serde_json::to_string(&expected).unwrap();
    assert_eq!(serde_json::from_str::<WheelWes>(&text).unwrap(), expected);
}
