//! The golden case: the 1999 spreadsheet's printed output (read off the paper's
//! "BDTM Spreadsheet / Output" slide), row by row, for the tracked and the wheeled column.

use bekker_report::{Report, Row, SPREADSHEET_PEAK_STEP, Scenario, evaluate};
use bekker_shear::PeakRule;

/// The printed values, (row, track, wheeled), for every row the paper does not mark (*).
/// `contact_area` is the spreadsheet's input row "Area" (150 for the track; 96 = 2·4·12 for
/// the wheels, the hidden input its outputs pin down).
const PRINTED: [(Row, f64, f64); 19] = [
    (Row::ContactArea, 150.0, 96.0),
    (Row::ThrustCohesion, 30.0, 19.2),
    (Row::ThrustFriction, 519.615, 519.615),
    (Row::ThrustTotal, 549.615, 538.815),
    (Row::GroundPressure, 6.0, 9.375),
    (Row::SoilStrength, 3.6641, 5.61266),
    (Row::TractiveForce, 3.54279, 5.60814),
    (Row::TractiveEffort, 3.12405, 4.17118),
    (Row::Sinkage, 0.58865, 1.19271),
    (Row::CompactionResistance, 24.0928, 101.7),
    (Row::DrawbarPull, 525.522, 437.115),
    (Row::DpPerWeight, 0.58391, 0.48568),
    (Row::DrawbarPullTractive, 507.325, 436.682),
    (Row::DpTractivePerWeight, 0.56369, 0.4852),
    (Row::ConeIndex, 84.516, 84.516),
    (Row::MobilityIndex, 181.32, 9.4723),
    (Row::Vci1, 43.054, 10.408),
    (Row::Vci50, 96.572, 25.252),
    (Row::CiMinusVci1, 41.462, 74.109),
];

fn golden(peak_rule: PeakRule) -> Report {
    let mut scenario = Scenario::spreadsheet().unwrap();
    scenario.operating = scenario.operating.with_peak_rule(peak_rule);
    evaluate(&scenario).unwrap()
}

fn relative(computed: f64, printed: f64) -> f64 {
    (computed - printed).abs() / printed.abs()
}

#[test]
fn every_unstarred_row_reproduces_within_1e_4() {
    let report = golden(PeakRule::Analytic);
    let (track, wheeled) = (&report.vehicles[0].rows, &report.vehicles[1].rows);
    for (row, printed_track, printed_wheeled) in PRINTED {
        for (rows, printed, column) in [
            (track, printed_track, "track"),
            (wheeled, printed_wheeled, "wheeled"),
        ] {
            let computed = rows.get(row).unwrap();
            assert!(
                relative(computed, printed) <= 1e-4,
                "{} ({column}): computed {computed}, printed {printed}",
                row.key()
            );
        }
    }
    // The wheeled CI − VCI50 is unstarred too (59.265 printed).
    let computed = wheeled.get(Row::CiMinusVci50).unwrap();
    assert!(relative(computed, 59.265) <= 1e-4, "{computed}");
}

#[test]
fn starred_rows_follow_their_formulas() {
    let report = golden(PeakRule::Analytic);
    let (track, wheeled) = (&report.vehicles[0].rows, &report.vehicles[1].rows);
    // Grouser rows (*): the spreadsheet printed 572.103 and 451.656 (DP/W 0.63567 and
    // 0.50184), which no reading of eq. 24 reproduces. Eq. 24 itself, by hand for
    // the track: 30·(1 + 2·2/3) + 519.615·(1 + 0.64·(2/3)·atan(3/2)) − 24.0928 = 783.41; for
    // the wheels (h/b = 1/2): 19.2·2 + 519.615·(1 + 0.32·atan(2)) − 101.70 = 640.41.
    let grouser_track = track.get(Row::DrawbarPullGrouser).unwrap();
    let grouser_wheeled = wheeled.get(Row::DrawbarPullGrouser).unwrap();
    assert!((grouser_track - 783.41).abs() < 0.005, "{grouser_track}");
    assert!(
        (grouser_wheeled - 640.41).abs() < 0.005,
        "{grouser_wheeled}"
    );
    assert!((track.get(Row::DpGrouserPerWeight).unwrap() - 783.41 / 900.0).abs() < 1e-5);
    assert!((wheeled.get(Row::DpGrouserPerWeight).unwrap() - 640.41 / 900.0).abs() < 1e-5);
    // Tracked CI − VCI50 (*): printed −12.06 and VCI50 96.572, but the standard formula
    // 19.27 + 0.43·181.318 − 125.79/188.398 gives 96.5691 and so 84.5163 − 96.5691 = −12.0528;
    // a one-digit typo in one of the spreadsheet's constants is likely.
    let vci50 = track.get(Row::Vci50).unwrap();
    assert!((vci50 - 96.5691).abs() < 5e-5, "{vci50}");
    let margin = track.get(Row::CiMinusVci50).unwrap();
    assert!((margin - -12.0528).abs() < 5e-5, "{margin}");
}

#[test]
fn spreadsheet_peak_rule_matches_the_printed_tractive_digits() {
    // With y_max taken at S = 2.5 in, the 0.1 in grid point the spreadsheet used, the
    // tractive rows agree with every printed digit (to half a unit of the last one).
    let report = golden(PeakRule::Tabulated {
        step: SPREADSHEET_PEAK_STEP,
    });
    let (track, wheeled) = (&report.vehicles[0].rows, &report.vehicles[1].rows);
    let printed = [
        (Row::TractiveForce, 3.54279, 5.60814, 5e-6),
        (Row::TractiveEffort, 3.12405, 4.17118, 5e-6),
        (Row::DrawbarPullTractive, 507.325, 436.682, 5e-4),
        (Row::DpTractivePerWeight, 0.56369, 0.4852, 5e-5),
    ];
    for (row, t, w, half_unit) in printed {
        assert!(
            (track.get(row).unwrap() - t).abs() <= half_unit,
            "{} track",
            row.key()
        );
        assert!(
            (wheeled.get(row).unwrap() - w).abs() <= half_unit,
            "{} wheeled",
            row.key()
        );
    }
    // The analytic peak is higher, so its tractive rows sit about 5e-5 lower.
    let analytic = golden(PeakRule::Analytic);
    let ratio = analytic.vehicles[0].rows.get(Row::TractiveForce).unwrap()
        / track.get(Row::TractiveForce).unwrap();
    assert!(ratio < 1.0 && ratio > 1.0 - 1e-4);
}

#[test]
fn json_has_exactly_the_spec_row_keys() {
    let json = serde_json::to_value(golden(PeakRule::Analytic)).unwrap();
    let keys: Vec<&str> = Row::SPREADSHEET.iter().map(|row| row.key()).collect();
    let spec_keys = [
        "contact_area",
        "thrust_cohesion",
        "thrust_friction",
        "thrust_total",
        "ground_pressure",
        "soil_strength",
        "tractive_force",
        "tractive_effort",
        "sinkage",
        "compaction_resistance",
        "drawbar_pull",
        "dp_per_weight",
        "drawbar_pull_grouser",
        "dp_grouser_per_weight",
        "drawbar_pull_tractive",
        "dp_tractive_per_weight",
        "cone_index",
        "mobility_index",
        "vci_1",
        "vci_50",
        "ci_minus_vci_1",
        "ci_minus_vci_50",
    ];
    assert_eq!(keys, spec_keys);
    let vehicles = json["vehicles"].as_array().unwrap();
    assert_eq!(vehicles.len(), 2);
    for (vehicle, (name, kind)) in vehicles
        .iter()
        .zip([("tracked", "track"), ("wheeled", "wheeled")])
    {
        let object = vehicle.as_object().unwrap();
        // The spreadsheet's rows under "rows", exactly; the rows beyond it apart.
        assert_eq!(
            object.keys().collect::<Vec<_>>(),
            ["name", "kind", "rows", "beyond", "verdict", "warnings"]
        );
        assert_eq!(vehicle["name"], name);
        assert_eq!(vehicle["kind"], kind);
        let rows: Vec<&str> = vehicle["rows"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(rows, spec_keys);
    }
    // Every row, the spreadsheet's and those beyond it, carries its unit.
    let units = json["units"].as_object().unwrap();
    let all: Vec<&str> = Row::ALL.iter().map(|row| row.key()).collect();
    assert_eq!(units.keys().map(String::as_str).collect::<Vec<_>>(), all);
    assert_eq!(&all[..22], spec_keys);
    assert_eq!(json["units"]["sinkage"], "in");
    assert_eq!(json["unit_system"], "imperial");
    assert_eq!(json["pulls_most"], "tracked");
    // The verdicts: both vehicles move (DP > 0); the track's CI − VCI50 < 0 fails fifty passes.
    assert_eq!(vehicles[0]["verdict"]["drawbar_pull"], "GO");
    assert_eq!(vehicles[0]["verdict"]["fifty_passes"], "NO-GO");
    assert_eq!(vehicles[1]["verdict"]["fifty_passes"], "GO");
}

#[test]
fn text_report_snapshot() {
    insta::assert_snapshot!("golden_text", golden(PeakRule::Analytic).render_text());
}

#[test]
fn text_report_snapshot_spreadsheet_peak() {
    insta::assert_snapshot!(
        "golden_text_spreadsheet_peak",
        golden(PeakRule::Tabulated {
            step: SPREADSHEET_PEAK_STEP
        })
        .render_text()
    );
}
