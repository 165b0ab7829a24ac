//! Tests of the soil model against hand derivations and its limit cases.

use bekker_soil::{Bevameter, Contact, FrictionAngle, Soil, SoilError, SoilParams};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

fn params(cohesion: f64, friction_angle_deg: f64) -> SoilParams {
    SoilParams {
        cohesion,
        friction_angle_deg,
        kc: 20.0,
        kphi: 3.0,
        n: 0.9,
        k1: 0.3,
        k2: 2.0,
        shear_modulus_k: Some(2.0),
        unit_weight: Some(0.06),
        cone_depth: 1.0,
    }
}

#[test]
fn spreadsheet_track_by_hand() {
    let soil = Soil::new(params(0.2, 30.0)).unwrap();
    let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
    // A = 2·3·25 = 150 in², p = 900/150 = 6 psi.
    assert_eq!(track.area(), 150.0);
    // Eq. 19: A·c = 30 lb, W·tan 30° = 900/√3 = 519.61524 lb.
    let thrust = soil.thrust(&track).unwrap();
    assert!(rel(thrust.cohesion, 30.0) < 1e-15);
    assert!(rel(thrust.friction, 900.0 / 3f64.sqrt()) < 1e-15);
    // Eq. 8: 0.2 + 6/√3 = 3.6641016 psi.
    assert!(rel(soil.strength(&track).unwrap(), 0.2 + 6.0 / 3f64.sqrt()) < 1e-15);
    // Eq. 22: (6 / (20/3 + 3))^(1/0.9) = 0.62069^1.1111 = 0.588655 in.
    let z = soil.sinkage(&track).unwrap();
    assert!(rel(z, (6.0f64 / (20.0 / 3.0 + 3.0)).powf(1.0 / 0.9)) < 1e-14);
    // Eq. 23 (spreadsheet form): (900/25)^(1.9/0.9) / (1.9·(20 + 3·3)^(1/0.9))
    // = 36^2.1111 / (1.9·29^1.1111) = 1937.24 / 80.408 = 24.0928 lb.
    let rc = soil.compaction_resistance(&track).unwrap();
    let by_hand = 36f64.powf(1.9 / 0.9) / (1.9 * 29f64.powf(1.0 / 0.9));
    assert!(rel(rc, by_hand) < 1e-14);
    assert!((rc - 24.0928).abs() < 1e-4);
    // Eq. 24: h/b = 2/3, arccot(2/3) = atan(1.5) = 0.98279 rad;
    // H_g = 30·(1 + 4/3) + 519.615·(1 + 0.64·(2/3)·0.98279) = 70 + 737.50 = 807.50 lb.
    let hg = soil.grouser_thrust(&track, 2.0).unwrap();
    let by_hand =
        30.0 * (1.0 + 4.0 / 3.0) + 900.0 / 3f64.sqrt() * (1.0 + 0.64 * (2.0 / 3.0) * 1.5f64.atan());
    assert!(rel(hg, by_hand) < 1e-14);
    assert!((hg - rc - 783.41).abs() < 0.01);
}

#[test]
fn spreadsheet_compaction_is_n_to_the_one_over_n_times_bekkers_sum() {
    // The spreadsheet's form of eq. 23 against Bekker's per-track sum: (W/l)^((n+1)/n) / [N·(W/(N·l))^((n+1)/n)] = N^((n+1)/n − 1) = N^(1/n).
    let soil = Soil::new(params(0.2, 30.0)).unwrap();
    for count in [1, 2, 3, 6] {
        let contact = Contact::new(3.0, 25.0, count, 900.0).unwrap();
        let spreadsheet = soil.compaction_resistance(&contact).unwrap();
        let per_track = soil.compaction_resistance_per_track(&contact).unwrap();
        assert!(rel(spreadsheet, f64::from(count).powf(1.0 / 0.9) * per_track) < 1e-14);
    }
}

#[test]
fn grousers_of_zero_height_add_nothing() {
    let soil = Soil::new(params(0.2, 30.0)).unwrap();
    let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
    assert!(
        rel(
            soil.grouser_thrust(&track, 0.0).unwrap(),
            soil.thrust(&track).unwrap().total
        ) < 1e-15
    );
}

#[test]
fn errors_name_the_field_and_range() {
    let cases: [(SoilParams, &str); 8] = [
        (
            SoilParams {
                cohesion: -1.0,
                ..params(0.2, 30.0)
            },
            "cohesion",
        ),
        (params(0.2, 90.0), "friction_angle_deg"),
        (params(0.2, -0.5), "friction_angle_deg"),
        (
            SoilParams {
                n: 0.0,
                ..params(0.2, 30.0)
            },
            "n",
        ),
        (
            SoilParams {
                kc: f64::NAN,
                ..params(0.2, 30.0)
            },
            "kc",
        ),
        (
            SoilParams {
                k2: 0.99,
                ..params(0.2, 30.0)
            },
            "k2",
        ),
        (
            SoilParams {
                shear_modulus_k: Some(0.0),
                ..params(0.2, 30.0)
            },
            "shear_modulus_k",
        ),
        (
            SoilParams {
                cone_depth: -1.0,
                ..params(0.2, 30.0)
            },
            "cone_depth",
        ),
    ];
    for (bad, field) in cases {
        let message = Soil::new(bad).unwrap_err().to_string();
        assert!(message.starts_with(field), "{message}");
        assert!(message.contains("allowed"), "{message}");
    }
    assert_eq!(
        Bevameter::new(0.0, 0.0, 1.0).unwrap_err(),
        SoilError::NoBearingStrength
    );
    assert!(Contact::new(3.0, 25.0, 0, 900.0).is_err());
    assert!(Contact::new(3.0, -25.0, 2, 900.0).is_err());
    assert!(Contact::new(3.0, 25.0, 2, 0.0).is_err());
}

#[test]
fn overflow_is_an_error_not_an_infinity() {
    // n = 0.001 raises the pressure ratio to the power 1000.
    let bevameter = Bevameter::new(0.0, 1e-3, 1e-3).unwrap();
    assert!(matches!(
        bevameter.sinkage(1e3, 1.0),
        Err(SoilError::Overflow {
            quantity: "sinkage"
        })
    ));
}

fn soils() -> impl Strategy<Value = SoilParams> {
    (
        0.0f64..10.0,
        0.0f64..60.0,
        0.0f64..100.0,
        0.01f64..100.0,
        0.1f64..2.0,
    )
        .prop_map(|(cohesion, phi, kc, kphi, n)| SoilParams {
            kc,
            kphi,
            n,
            ..params(cohesion, phi)
        })
}

fn contacts() -> impl Strategy<Value = Contact> {
    (0.5f64..40.0, 1.0f64..200.0, 1u32..=8, 1.0f64..1e6)
        .prop_map(|(b, l, count, w)| Contact::new(b, l, count, w).unwrap())
}

/// Keeps failing cases in `proptest-regressions/` of this crate (the default location
/// cannot be found from an integration test).
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/soil.txt",
        ))),
        ..ProptestConfig::default()
    }
}

/// A value for one field of a moved soil: the old one (kept), a valid new one, or one out of
/// range (negative, NaN).
fn moved(old: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => Just(old),
        4 => 0.01f64..80.0,
        1 => Just(-1.0),
        1 => Just(f64::NAN),
    ]
}

/// A soil and the inputs of another that keeps some of its values.
fn soil_moves() -> impl Strategy<Value = (SoilParams, SoilParams)> {
    soils().prop_flat_map(|p| {
        let fields = [
            p.cohesion,
            p.friction_angle_deg,
            p.kc,
            p.kphi,
            p.n,
            p.k1,
            p.k2,
        ];
        let moves: Vec<_> = fields.iter().map(|&v| moved(v)).collect();
        (Just(p), moves, moved(p.cone_depth)).prop_map(|(p, v, depth)| {
            let q = SoilParams {
                cohesion: v[0],
                friction_angle_deg: v[1],
                kc: v[2],
                kphi: v[3],
                n: v[4],
                k1: v[5],
                k2: v[6].max(0.5),
                cone_depth: depth,
                ..p
            };
            (p, q)
        })
    })
}

proptest! {
    #![proptest_config(config())]

    /// `Soil::set_params` reuses the parts whose inputs are unchanged; the soil it leaves is
    /// the one `Soil::new` builds, and its error the one `Soil::new` gives (the soil then
    /// unchanged).
    #[test]
    fn setting_inputs_equals_building_afresh((p, q) in soil_moves()) {
        let start = Soil::new(p).unwrap();
        let mut soil = start;
        match (soil.set_params(q), Soil::new(q)) {
            (Ok(()), Ok(fresh)) => prop_assert_eq!(soil, fresh),
            (Err(e), Err(fresh)) => {
                prop_assert_eq!(e.to_string(), fresh.to_string());
                prop_assert_eq!(soil, start);
            }
            (set, fresh) => prop_assert!(false, "set_params {set:?}, Soil::new {fresh:?}"),
        }
    }

    #[test]
    fn cohesionless_thrust_is_w_tan_phi(soil in soils(), contact in contacts()) {
        let soil = Soil::new(SoilParams { cohesion: 0.0, ..soil }).unwrap();
        let thrust = soil.thrust(&contact).unwrap();
        let phi = soil.mohr_coulomb().friction();
        prop_assert_eq!(thrust.cohesion, 0.0);
        prop_assert!(rel(thrust.total, contact.weight() * phi.radians().tan()) < 1e-15);
    }

    #[test]
    fn frictionless_thrust_is_a_c(soil in soils(), contact in contacts()) {
        let soil = Soil::new(SoilParams { friction_angle_deg: 0.0, ..soil }).unwrap();
        let thrust = soil.thrust(&contact).unwrap();
        prop_assert_eq!(thrust.friction, 0.0);
        prop_assert!(rel(thrust.total, contact.area() * soil.mohr_coulomb().cohesion()) < 1e-15);
        // And then the thrust does not depend on weight: doubling it changes nothing.
        let heavier = contact.with_weight(2.0 * contact.weight()).unwrap();
        prop_assert_eq!(soil.thrust(&heavier).unwrap().total, thrust.total);
    }

    #[test]
    fn sinkage_rises_with_pressure_and_falls_with_stiffer_soil(
        soil in soils(), contact in contacts(), factor in 1.01f64..10.0,
    ) {
        let soil = Soil::new(soil).unwrap();
        let z = soil.sinkage(&contact).unwrap();
        prop_assert!(z > 0.0 && z.is_finite());
        let heavier = contact.with_weight(contact.weight() * factor).unwrap();
        prop_assert!(soil.sinkage(&heavier).unwrap() > z);
        let p = soil.params();
        let stiffer_kc = Soil::new(SoilParams { kc: p.kc * factor + 1.0, ..p }).unwrap();
        prop_assert!(stiffer_kc.sinkage(&contact).unwrap() < z);
        let stiffer_kphi = Soil::new(SoilParams { kphi: p.kphi * factor, ..p }).unwrap();
        prop_assert!(stiffer_kphi.sinkage(&contact).unwrap() < z);
        // Sinkage is the inverse of the pressure-sinkage law: p = (kc/b + kφ)·z^n.
        let modulus = soil.bevameter().modulus(contact.width()).unwrap();
        prop_assert!(rel(modulus * z.powf(p.n), contact.pressure()) < 1e-12);
    }

    #[test]
    fn longer_contact_means_less_compaction(soil in soils(), contact in contacts(), factor in 1.01f64..10.0) {
        let soil = Soil::new(soil).unwrap();
        let longer = Contact::new(contact.width(), contact.length() * factor, contact.count(), contact.weight()).unwrap();
        let rc = soil.compaction_resistance(&contact).unwrap();
        prop_assert!(rc > 0.0 && rc.is_finite());
        prop_assert!(soil.compaction_resistance(&longer).unwrap() < rc);
    }

    #[test]
    fn grousers_only_add_thrust(soil in soils(), contact in contacts(), h in 0.0f64..10.0) {
        let soil = Soil::new(soil).unwrap();
        let plain = soil.thrust(&contact).unwrap().total;
        prop_assert!(soil.grouser_thrust(&contact, h).unwrap() >= plain);
    }

    #[test]
    fn any_soil_input_is_valid_or_an_error(
        c in any::<f64>(), phi in any::<f64>(), kc in any::<f64>(), kphi in any::<f64>(),
        n in any::<f64>(), k1 in any::<f64>(), k2 in any::<f64>(),
    ) {
        let valid = c.is_finite() && c >= 0.0
            && phi.is_finite() && (0.0..90.0).contains(&phi)
            && kc.is_finite() && kc >= 0.0 && kphi.is_finite() && kphi >= 0.0 && (kc > 0.0 || kphi > 0.0)
            && n.is_finite() && n > 0.0
            && k1.is_finite() && k1 > 0.0 && (1.0..=1e12).contains(&k2);
        let soil = Soil::new(SoilParams { cohesion: c, friction_angle_deg: phi, kc, kphi, n, k1, k2, ..params(0.2, 30.0) });
        prop_assert_eq!(soil.is_ok(), valid);
        if let Ok(soil) = soil {
            let contact = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
            let values = [
                soil.sinkage(&contact),
                soil.compaction_resistance(&contact),
                soil.strength(&contact),
            ];
            for value in values.into_iter().flatten() {
                prop_assert!(value.is_finite());
            }
        }
    }
}

#[test]
fn friction_angle_newtype_keeps_degrees_and_tangent_together() {
    let phi = FrictionAngle::from_degrees(45.0).unwrap();
    assert!((phi.tan() - 1.0).abs() < 1e-15);
    assert!((phi.radians() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
}

#[test]
fn catalogue_matches_wongs_si_table() {
    use bekker_soil::units::{kc_to_si, kphi_to_si};
    use bekker_soil::{CATALOGUE, CatalogueEntry, NativeUnits};
    // Wong's SI table lists the same soils as kc in kN/m^(n+1) and kφ in kN/m^(n+2), rounded
    // to two decimals: dry sand 0.99 and 1528.43; LLL sandy loam 5.27 and 1515.04; Thai clay
    // 13.19 and 692.15; Michigan sandy loam 52.53 and 1127.97; snow 4.37 and 196.72.
    let si = [
        ("dry-sand-lll", 0.99, 1528.43),
        ("sandy-loam-lll", 5.27, 1515.04),
        ("clayey-soil-thailand", 13.19, 692.15),
        ("sandy-loam-michigan", 52.53, 1127.97),
        ("snow-us", 4.37, 196.72),
    ];
    for (name, kc, kphi) in si {
        let entry = CatalogueEntry::find(name).unwrap();
        assert_eq!(entry.native, NativeUnits::Imperial);
        let p = entry.params();
        // The two-decimal rounding of 0.995 allows 0.6 %; the kφ column agrees to 1e-4.
        assert!(
            (kc_to_si(p.kc, p.n) / 1e3 / kc - 1.0).abs() < 6e-3,
            "{name} kc"
        );
        assert!(
            (kphi_to_si(p.kphi, p.n) / 1e3 / kphi - 1.0).abs() < 1e-4,
            "{name} kphi"
        );
    }
    // LETE sand is published in SI: c = 1.3 kPa = 0.18855 psi, K = 1.2 cm = 0.47244 in, and
    // its kc goes back to 102 kN/m^1.79.
    let lete = CatalogueEntry::find("lete-sand").unwrap().params();
    assert!((lete.cohesion - 1300.0 / 6894.757293168361).abs() < 1e-12);
    assert!((lete.shear_modulus_k.unwrap() - 0.012 / 0.0254).abs() < 1e-12);
    assert!((kc_to_si(lete.kc, lete.n) - 102e3).abs() < 1e-9);
    // Every entry is a valid soil with the paper's K1 and K2.
    for entry in CATALOGUE {
        let soil = Soil::new(entry.params()).unwrap();
        assert_eq!((soil.shear().k1(), soil.shear().k2()), (0.3, 2.0));
        assert!(!entry.source.is_empty());
    }
}

/// A Bevameter file with 20,000 plate widths (40,000 readings of p = (20/b + 3)·z^0.9): once
/// a dense design of points × plates (6.4 GB), now grouped in O(N log N); the fit recovers the
/// soil.
#[test]
fn a_bevameter_fit_of_many_plates_is_near_linear() {
    let points: Vec<bekker_soil::PlatePoint> = (0..20_000)
        .flat_map(|k| {
            let b = 1.0 + 0.001 * f64::from(k);
            [0.5, 1.0].map(|z: f64| bekker_soil::PlatePoint {
                plate_width: b,
                sinkage: z,
                pressure: (20.0 / b + 3.0) * z.powf(0.9),
            })
        })
        .collect();
    let fit = bekker_soil::fit_bevameter(&points).unwrap();
    assert!((fit.n.value - 0.9).abs() < 1e-9, "{}", fit.n.value);
    assert!((fit.kc.value - 20.0).abs() < 1e-6 && (fit.kphi.value - 3.0).abs() < 1e-6);
    assert_eq!(fit.plate_moduli.len(), 20_000);
}

#[test]
fn every_inputs_bounds_are_the_range_it_states() {
    // `allowed` is what error messages print and `bounds` what the checks use: each must say
    // the other, for every input.
    use bekker_soil::SoilInput;
    for input in [
        SoilInput::Cohesion,
        SoilInput::FrictionAngleDeg,
        SoilInput::Kc,
        SoilInput::Kphi,
        SoilInput::N,
        SoilInput::ShearModulusK,
        SoilInput::UnitWeight,
        SoilInput::ConeDepth,
        SoilInput::ThetaMA0,
        SoilInput::ThetaMA1,
        SoilInput::SlipSinkageN1,
    ] {
        let b = input.bounds();
        let upper = if b.upper.is_infinite() {
            "inf".to_string()
        } else {
            format!("{}", b.upper)
        };
        let stated = format!(
            "{}{}, {})",
            if b.lower_included { "[" } else { "(" },
            b.lower,
            upper
        );
        assert_eq!(stated, input.allowed(), "{}", input.name());
        assert_eq!(
            input.contains(b.lower),
            b.lower_included,
            "{}",
            input.name()
        );
        assert!(!input.contains(b.upper) && !input.contains(f64::NAN));
    }
}
