//! Invariants across the crates, over random valid scenarios: unit round trips, the physics'
//! monotonicities, the per-side reading of wheels, and rendering that never fails.

use bekker_files::{FileFormat, parse_scenario};
use bekker_report::{Operating, Row, Scenario, evaluate};
use bekker_soil::units::{
    METRES_PER_INCH, NEWTONS_PER_POUND, PASCALS_PER_PSI, kc_to_si, kphi_to_si,
};
use bekker_soil::{Soil, SoilParams};
use bekker_vehicle::{TrackSpec, Vehicle, WheeledSpec};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/invariants.txt",
        ))),
        ..ProptestConfig::default()
    }
}

/// Random but valid inputs, imperial.
#[derive(Debug, Clone)]
struct Inputs {
    c: f64,
    phi: f64,
    kc: f64,
    kphi: f64,
    n: f64,
    k1: f64,
    k2: f64,
    k: f64,
    slip: f64,
    x_fraction: f64,
    weight: f64,
    width: f64,
    length: f64,
    tyre: f64,
    print: f64,
    axles: u32,
    slope: f64,
}

prop_compose! {
    fn inputs()(
        c in 0.0f64..5.0, phi in 0.0f64..45.0, kc in 0.0f64..100.0, kphi in 0.1f64..50.0,
        n in 0.2f64..1.6, k1 in 0.01f64..3.0, k2 in 1.0f64..30.0, k in 0.1f64..5.0,
        slip in 0.0f64..=1.0, x_fraction in 0.0f64..=1.0, weight in 10.0f64..1e5,
        width in 1.0f64..40.0, length in 5.0f64..200.0, tyre in 1.0f64..20.0,
        print in 1.0f64..20.0, axles in 1u32..5, slope in 0.0f64..30.0,
    ) -> Inputs {
        Inputs { c, phi, kc, kphi, n, k1, k2, k, slip, x_fraction, weight, width, length, tyre, print, axles, slope }
    }
}

/// The scenario as a TOML file in imperial units, or converted to SI.
fn toml(i: &Inputs, si: bool) -> String {
    let (len, force, pressure) = if si {
        (METRES_PER_INCH, NEWTONS_PER_POUND, PASCALS_PER_PSI)
    } else {
        (1.0, 1.0, 1.0)
    };
    let (kc, kphi) = if si {
        (kc_to_si(i.kc, i.n), kphi_to_si(i.kphi, i.n))
    } else {
        (i.kc, i.kphi)
    };
    format!(
        "units = \"{}\"\n[soil]\ncohesion = {:?}\nfriction_angle_deg = {:?}\nkc = {kc:?}\nkphi = {kphi:?}\nn = {:?}\nk1 = {:?}\nk2 = {:?}\nshear_modulus_k = {:?}\n\
         [operating]\nslip = {:?}\nx = {:?}\nslope_deg = {:?}\n\
         [[vehicle]]\nname = \"t\"\nkind = \"track\"\nweight = {:?}\nwidth = {:?}\nlength = {:?}\ncount = 2\n\
         [[vehicle]]\nname = \"w\"\nkind = \"wheeled\"\nweight = {:?}\nwidth = {:?}\nlength = {:?}\naxles = {}\n",
        if si { "si" } else { "imperial" },
        i.c * pressure,
        i.phi,
        i.n,
        i.k1 / len,
        i.k2,
        i.k * len,
        i.slip,
        i.x_fraction * i.length * len,
        i.slope,
        i.weight * force,
        i.width * len,
        i.length * len,
        i.weight * force,
        i.tyre * len,
        i.print * len,
        i.axles,
    )
}

fn soil(i: &Inputs) -> Soil {
    Soil::new(SoilParams {
        cohesion: i.c,
        friction_angle_deg: i.phi,
        kc: i.kc,
        kphi: i.kphi,
        n: i.n,
        k1: i.k1,
        k2: i.k2,
        shear_modulus_k: Some(i.k),
        unit_weight: None,
        cone_depth: 1.0,
    })
    .unwrap()
}

fn track(i: &Inputs, length: f64) -> Vehicle {
    Vehicle::track(
        "t",
        TrackSpec {
            width: i.width,
            length,
            count: 2,
            weight: i.weight,
            grouser_height: 0.0,
        },
    )
    .unwrap()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn si_and_imperial_files_give_the_same_rows(i in inputs()) {
        let imperial = evaluate(&parse_scenario(&toml(&i, false), FileFormat::Toml).unwrap()).unwrap();
        let si = evaluate(&parse_scenario(&toml(&i, true), FileFormat::Toml).unwrap()).unwrap();
        for (a, b) in imperial.vehicles.iter().zip(&si.vehicles) {
            for (row, x) in a.rows.iter() {
                let y = b.rows.get(row).unwrap();
                // Internal values agree to the conversions' rounding.
                prop_assert!((x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-6), "{}: {} vs {}", row.key(), x, y);
                // Printed SI values are the imperial ones converted.
                let printed = si.value(b, row).unwrap();
                let converted = row.dimension().from_internal(x, bekker_report::UnitSystem::Si);
                prop_assert!((printed - converted).abs() <= 1e-9 * printed.abs().max(converted.abs()).max(1e-6));
            }
        }
    }

    #[test]
    fn drawbar_pull_grows_with_contact_length_when_the_soil_is_cohesive(i in inputs(), factor in 1.05f64..3.0) {
        prop_assume!(i.c > 0.01);
        let operating = Operating::new(i.slip, 0.0).unwrap();
        let short = Scenario::new(soil(&i), operating, vec![track(&i, i.length)]);
        let long = Scenario::new(soil(&i), operating, vec![track(&i, i.length * factor)]);
        let dp = |s: &Scenario| evaluate(s).unwrap().vehicles[0].rows.get(Row::DrawbarPull).unwrap();
        // A·c grows with l and the compaction resistance falls with it; W·tan φ stays.
        prop_assert!(dp(&long) > dp(&short));
    }

    #[test]
    fn wheels_are_read_per_side(i in inputs()) {
        // Three axles of l_t prints and two axles of 1.5·l_t prints make the same two sides.
        let three = Vehicle::wheeled("w", WheeledSpec { tyre_width: i.tyre, print_length: i.print, axles: 3, weight: i.weight, tread_height: 0.0 }).unwrap();
        let two = Vehicle::wheeled("w", WheeledSpec { tyre_width: i.tyre, print_length: 1.5 * i.print, axles: 2, weight: i.weight, tread_height: 0.0 }).unwrap();
        let operating = Operating::without_x(i.slip).unwrap();
        let a = evaluate(&Scenario::new(soil(&i), operating, vec![three])).unwrap();
        let b = evaluate(&Scenario::new(soil(&i), operating, vec![two])).unwrap();
        for (row, x) in a.vehicles[0].rows.iter() {
            let y = b.vehicles[0].rows.get(row).unwrap();
            prop_assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{}", row.key());
        }
    }

    #[test]
    fn every_valid_report_renders_in_every_format(i in inputs()) {
        let report = evaluate(&parse_scenario(&toml(&i, false), FileFormat::Toml).unwrap()).unwrap();
        for text in [report.render_text(), report.render_markdown(), report.render_csv(), serde_json::to_value(&report).unwrap().to_string()] {
            // Each rendering carries the model's main output: the tables its section, CSV and
            // JSON its key.
            prop_assert!(text.contains("Drawbar-Pull") || text.contains("drawbar_pull"), "{}", text);
            for word in text.split(|c: char| c.is_whitespace() || c == ',' || c == '|' || c == ':' || c == '"') {
                prop_assert!(!matches!(word, "NaN" | "inf" | "-inf" | "null,"), "{} in {}", word, text);
            }
        }
    }
}
