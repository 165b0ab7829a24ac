//! Sweeps: the CSV of a small sweep equals the report of each configuration, invalid
//! configurations are skipped and counted, and the summary finds the best DP/W (the
//! command's own streaming is `bdtm/tests/sweep.rs`).

use std::path::Path;
use std::sync::atomic::AtomicU64;

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Row, evaluate};
use bekker_study::{Axis, Sweep};

fn example_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/spreadsheet.toml"),
    )
    .unwrap()
}

/// The golden scenario with the track's weight and length, the slip and kφ set by editing the
/// file's text, the way a user would write each configuration by hand.
fn configuration(weight: f64, slip: f64, kphi: f64, length: f64) -> String {
    example_text()
        .replacen(
            "weight = 900                  # lb\nwidth = 3 ",
            &format!("weight = {weight:?}\nwidth = 3 "),
            1,
        )
        .replacen("slip = 0.2", &format!("slip = {slip:?}"), 1)
        .replacen("kphi = 3 ", &format!("kphi = {kphi:?} "), 1)
        .replacen("length = 25 ", &format!("length = {length:?} "), 1)
}

#[test]
fn sweep_csv_equals_bdtm_run_of_each_configuration() {
    let scenario = parse_scenario(&example_text(), FileFormat::Toml).unwrap();
    let axes = [
        "vehicle[tracked].weight=300..1500:3",
        "operating.slip=0.05..0.9:3",
        "soil.kphi=1..9:2",
        "vehicle[tracked].length=12..30:2",
    ]
    .iter()
    .map(|s| Axis::parse(s).unwrap())
    .collect();
    let sweep = Sweep::new(scenario, axes, false).unwrap();
    let mut csv = sweep.csv_header();
    let mut sink = |text: &str| -> Result<(), ()> {
        csv.push_str(text);
        Ok(())
    };
    let summary = sweep
        .run(None, Some(&mut sink), &AtomicU64::new(0))
        .unwrap();
    assert_eq!(summary.configs, 3 * 3 * 2 * 2 * 2);
    assert_eq!(summary.skipped, 0);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..5],
        [
            "vehicle",
            "vehicle[tracked].weight [lb]",
            "operating.slip [-]",
            "soil.kphi [lb/in^(n+2)]",
            "vehicle[tracked].length [in]"
        ]
    );
    let mut checked = 0;
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let value = |i: usize| fields[i].parse::<f64>().unwrap();
        let text = configuration(value(1), value(2), value(3), value(4));
        let report = evaluate(&parse_scenario(&text, FileFormat::Toml).unwrap()).unwrap();
        let vehicle = report
            .vehicles
            .iter()
            .find(|v| v.name == fields[0])
            .unwrap();
        for (column, name) in header.iter().enumerate().skip(5) {
            let key = name.split(' ').next().unwrap();
            let row = Row::from_key(key).unwrap();
            let expected = vehicle
                .rows
                .get(row)
                .map(|v| v.to_string())
                .unwrap_or_default();
            assert_eq!(fields[column], expected, "{} {key} in {line}", fields[0]);
        }
        checked += 1;
    }
    assert_eq!(checked, 72);
}

#[test]
fn invalid_configurations_are_skipped_and_counted() {
    // The track is 25 in long: x = 30 and 40 in lie beyond it. The wheels have their own x.
    let scenario = parse_scenario(&example_text(), FileFormat::Toml).unwrap();
    let axes = vec![
        Axis::parse("operating.x=0..40:5").unwrap(),
        Axis::parse("soil.k2=0.5..2:2").unwrap(),
    ];
    let summary = Sweep::new(scenario, axes, false)
        .unwrap()
        .run::<()>(None, None, &AtomicU64::new(0))
        .unwrap();
    // 5 × 2 combinations × 2 vehicles = 20; K2 = 0.5 is invalid for both (10), x beyond the
    // track for the track at K2 = 2 (2).
    assert_eq!(summary.configs, 20);
    assert_eq!(summary.skipped, 12);
    assert_eq!(summary.vehicles[0].skipped, 7);
    assert_eq!(summary.vehicles[1].skipped, 5);
}

#[test]
fn summary_names_the_best_configuration() {
    let scenario = parse_scenario(&example_text(), FileFormat::Toml).unwrap();
    let axes = vec![Axis::parse("vehicle.weight=200..2000:10").unwrap()];
    let summary = Sweep::new(scenario, axes, false)
        .unwrap()
        .run::<()>(None, None, &AtomicU64::new(0))
        .unwrap();
    // On a cohesive-frictional soil the lightest vehicle has the highest DP/W (A·c is shared
    // by fewer pounds).
    let (dpw, at) = summary.vehicles[0].best.clone().unwrap();
    assert_eq!(at, vec![200.0]);
    assert!(dpw > 0.7);
    assert_eq!(summary.vehicles[0].go_share(), 1.0);
}

#[test]
fn bad_axes_are_errors() {
    for (spec, message) in [
        ("vehicle.mass=1..2:3", "unknown PATH"),
        ("soil.kc=1..2", "expected START..END:COUNT"),
        ("soil.kc=1..x:3", "not a finite number"),
        ("soil.kc=1..2:0", "whole number >= 1"),
        ("vehicle[tank].weight=1..2:2", "no vehicle named"),
    ] {
        let scenario = parse_scenario(&example_text(), FileFormat::Toml).unwrap();
        let err = Axis::parse(spec)
            .and_then(|a| Sweep::new(scenario, vec![a], false).map(|_| ()))
            .unwrap_err();
        assert!(err.to_string().contains(message), "{spec}: {err}");
    }
}

#[test]
fn invalid_vehicle_values_recover_and_every_order_counts_the_same() {
    // The track's width runs through an invalid −1 in (outer) while the weight varies inside:
    // after each invalid configuration the vehicle must be rebuilt whole, not only its
    // changed value. Both iteration orders (with and without CSV) must agree.
    let scenario = parse_scenario(&example_text(), FileFormat::Toml).unwrap();
    let axes: Vec<Axis> = [
        "vehicle[tracked].width=-1..3:3",
        "vehicle.weight=100..900:3",
    ]
    .iter()
    .map(|s| Axis::parse(s).unwrap())
    .collect();
    let sweep = Sweep::new(scenario.clone(), axes, false).unwrap();
    let mut csv = String::new();
    let mut sink = |text: &str| -> Result<(), ()> {
        csv.push_str(text);
        Ok(())
    };
    // One thread writing lines, two counting without them: the same summary.
    let pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    };
    let with_csv = sweep
        .run(Some(&pool(1)), Some(&mut sink), &AtomicU64::new(0))
        .unwrap();
    let without = sweep
        .run::<()>(Some(&pool(2)), None, &AtomicU64::new(0))
        .unwrap();
    assert_eq!(with_csv, without);
    // Width −1 is invalid for the track at each of 3 weights; the wheels ignore the axis.
    assert_eq!(
        (with_csv.vehicles[0].skipped, with_csv.vehicles[1].skipped),
        (3, 0)
    );
    for line in csv.lines() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields[0] != "tracked" {
            continue;
        }
        let (width, weight) = (
            fields[1].parse::<f64>().unwrap(),
            fields[2].parse::<f64>().unwrap(),
        );
        let text = example_text().replacen(
            "weight = 900                  # lb\nwidth = 3 ",
            &format!("weight = {weight:?}\nwidth = {width:?} "),
            1,
        );
        let report = evaluate(&parse_scenario(&text, FileFormat::Toml).unwrap()).unwrap();
        // Column 3 is contact_area, 13 drawbar_pull: both depend on the width and the weight.
        assert_eq!(
            fields[3],
            report.vehicles[0]
                .rows
                .get(Row::ContactArea)
                .unwrap()
                .to_string()
        );
        assert_eq!(
            fields[13],
            report.vehicles[0]
                .rows
                .get(Row::DrawbarPull)
                .unwrap()
                .to_string()
        );
    }
}
