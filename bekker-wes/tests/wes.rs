//! Tests of every WES factor band and of the golden case's WES rows, each expected number
//! derived by hand in a comment.

use bekker_soil::Bevameter;
use bekker_wes::*;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn tracked_weight_factor_bands() {
    // 1.0 below 50,000 lb; 1.2 from 50,000 to 69,999; 1.4 to 99,999; 1.8 from 100,000.
    assert_eq!(tracked_weight_factor(900.0), 1.0);
    assert_eq!(tracked_weight_factor(49_999.0), 1.0);
    assert_eq!(tracked_weight_factor(50_000.0), 1.2);
    assert_eq!(tracked_weight_factor(69_999.0), 1.2);
    assert_eq!(tracked_weight_factor(70_000.0), 1.4);
    assert_eq!(tracked_weight_factor(99_999.0), 1.4);
    assert_eq!(tracked_weight_factor(100_000.0), 1.8);
    assert_eq!(tracked_weight_factor(1e6), 1.8);
}

#[test]
fn wheeled_weight_factor_bands() {
    // Below 2 kips: 0.553·X; the golden case's 0.45 kip axle gives 0.553·0.45 = 0.24885.
    assert!(close(wheeled_weight_factor(0.45), 0.24885));
    assert!(close(wheeled_weight_factor(1.999), 0.553 * 1.999));
    // 2 to 13.5 kips: 0.033·X + 1.050; at 2: 1.116, at 10: 1.38.
    assert!(close(wheeled_weight_factor(2.0), 1.116));
    assert!(close(wheeled_weight_factor(10.0), 1.38));
    // 13.5 to 20 kips: 0.142·X − 0.420; at 13.5: 1.497, at 15: 1.71.
    assert!(close(wheeled_weight_factor(13.5), 1.497));
    assert!(close(wheeled_weight_factor(15.0), 1.71));
    // From 20 kips: 0.278·X − 3.115; at 20: 2.445, at 30: 5.225.
    assert!(close(wheeled_weight_factor(20.0), 2.445));
    assert!(close(wheeled_weight_factor(30.0), 5.225));
}

#[test]
fn grouser_bogie_clearance_engine_and_transmission_factors() {
    // Tracked GF: 1.1 over 1.5 in, else 1.0 (1.5 itself is not "over").
    assert_eq!(tracked_grouser_factor(2.0), 1.1);
    assert_eq!(tracked_grouser_factor(1.5), 1.0);
    assert_eq!(tracked_grouser_factor(0.0), 1.0);
    // Wheeled GF: 1.05 with chains or a tread over 1.5 in.
    assert_eq!(wheeled_grouser_factor(2.0, false), 1.05);
    assert_eq!(wheeled_grouser_factor(0.5, true), 1.05);
    assert_eq!(wheeled_grouser_factor(0.5, false), 1.0);
    // BF = (W/10)/(bogies × shoe area): 20,000 lb on 10 bogies of 100 in² shoes gives
    // 2000/1000 = 2; no bogies gives 0.
    assert!(close(bogie_factor(20_000.0, 10, 100.0), 2.0));
    assert_eq!(bogie_factor(900.0, 0, 12.0), 0.0);
    // CF = clearance/10.
    assert!(close(clearance_factor(5.0), 0.5));
    // EF: 15 hp on 900 lb (0.45 ton) is 33.3 hp/ton: 1.0; 4 hp on 900 lb is 8.9: 1.05;
    // exactly 10 hp/ton (5 hp on 1000 lb) is 1.0.
    assert_eq!(engine_factor(15.0, 900.0), 1.0);
    assert_eq!(engine_factor(4.0, 900.0), 1.05);
    assert_eq!(engine_factor(5.0, 1000.0), 1.0);
    // XF: 1.0 automatic, 1.05 manual.
    assert_eq!(transmission_factor(Transmission::Automatic), 1.0);
    assert_eq!(transmission_factor(Transmission::Manual), 1.05);
}

#[test]
fn golden_tracked_mobility_index() {
    // CPF = 900/150 = 6, WF = 1.0, TF = 0.03, GF = 1.1, BF = 0, CF = 0.5, EF = XF = 1:
    // MI = 6/0.033 − 0.5 = 181.31818; VCI1 = 7 + 0.2·MI − 39.2/(MI + 5.6) = 43.05392;
    // VCI50 = 19.27 + 0.43·MI − 125.79/(MI + 7.08) = 96.56914.
    let wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic).unwrap();
    let mi = tracked_mobility_index(&TrackedInput {
        weight: 900.0,
        contact_area: 150.0,
        track_width: 3.0,
        grouser_height: 2.0,
        wes,
    })
    .unwrap();
    let expected = 6.0 / 0.033 - 0.5;
    assert!(close(mi.value, expected));
    let vci = vehicle_cone_index(VciKind::Tracked, mi.value).unwrap();
    assert!(close(
        vci.one_pass,
        7.0 + 0.2 * expected - 39.2 / (expected + 5.6)
    ));
    assert!(close(
        vci.fifty_passes,
        19.27 + 0.43 * expected - 125.79 / (expected + 7.08)
    ));
    assert!((vci.fifty_passes - 96.5691).abs() < 1e-4);
}

#[test]
fn tracked_mobility_index_with_bogies_manual_and_weak_engine() {
    // 60,000 lb, 2 tracks of 20 in × 150 in (A = 6000 in²), 2 in grousers, 10 bogies of
    // 100 in² shoes, 20 in clearance, 250 hp (8.3 hp/ton), manual:
    // CPF = 10, WF = 1.2, TF = 0.2, GF = 1.1, BF = 6000/1000 = 6, CF = 2, EF = 1.05, XF = 1.05:
    // MI = (10·1.2/(0.2·1.1) + 6 − 2)·1.05·1.05 = (54.5454… + 4)·1.1025 = 64.5464.
    let wes = TrackWes::new(10, 100.0, 20.0, 250.0, Transmission::Manual).unwrap();
    let mi = tracked_mobility_index(&TrackedInput {
        weight: 60_000.0,
        contact_area: 6000.0,
        track_width: 20.0,
        grouser_height: 2.0,
        wes,
    })
    .unwrap();
    assert!(close(mi.value, (12.0 / 0.22 + 4.0) * 1.05 * 1.05));
    assert!(close(mi.load_factor, 6.0));
}

#[test]
fn golden_wheeled_mobility_index() {
    // CPF = 900/(4·10·4) = 5.625, X = 0.45 kip, WF = 0.24885, TF = 0.14, GF = 1.05,
    // WLF = 0.9/2 = 0.45, CF = 0.5: MI = 5.625·0.24885/0.147 + 0.45 − 0.5 = 9.47232;
    // VCI1 = 11.48 + 0.2·MI − 39.2/(MI + 3.74) = 10.40754;
    // VCI50 = 28.23 + 0.43·MI − 92.67/(MI + 3.67) = 25.25183.
    let wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false).unwrap();
    let mi = wheeled_mobility_index(&WheeledInput {
        weight: 900.0,
        tyre_width: 4.0,
        tyres: 4,
        axles: 2,
        tread_height: 2.0,
        wes,
    })
    .unwrap();
    let expected = 5.625 * 0.24885 / (0.14 * 1.05) + 0.45 - 0.5;
    assert!(close(mi.value, expected));
    assert!((mi.value - 9.4723).abs() < 1e-4);
    let vci = vehicle_cone_index(VciKind::Wheeled, mi.value).unwrap();
    assert!(close(
        vci.one_pass,
        11.48 + 0.2 * expected - 39.2 / (expected + 3.74)
    ));
    assert!(close(
        vci.fifty_passes,
        28.23 + 0.43 * expected - 92.67 / (expected + 3.67)
    ));
}

#[test]
fn heavy_wheeled_vehicle_uses_the_upper_bands() {
    // 50,000 lb on 2 axles: X = 25 kips, WF = 0.278·25 − 3.115 = 3.835; 4 tyres of 15 in
    // width and 25 in radius: CPF = 50000/1500 = 33.333; TF = 0.25; no chains, 1 in tread:
    // GF = 1.0; WLF = 50/2 = 25; CF = 1.5; 300 hp on 25 tons = 12 hp/ton: EF = 1; XF = 1:
    // MI = 33.333·3.835/0.25 + 25 − 1.5 = 534.833.
    let wes = WheelWes::new(25.0, 15.0, 300.0, Transmission::Automatic, false).unwrap();
    let mi = wheeled_mobility_index(&WheeledInput {
        weight: 50_000.0,
        tyre_width: 15.0,
        tyres: 4,
        axles: 2,
        tread_height: 1.0,
        wes,
    })
    .unwrap();
    assert!(close(
        mi.value,
        50_000.0 / 1500.0 * 3.835 / 0.25 + 25.0 - 1.5
    ));
}

#[test]
fn golden_cone_index() {
    // Eq. 25 at z = 1 with kc = 20, kφ = 3, n = 0.9:
    // kc/(n+1)·(2.5^1.9 − 1) = 20/1.9·(5.70240 − 1) = 49.49894;
    // 0.517·kφ·(2.5^2.9/(1.9·2.9) + 1/2.9 − 2.5/1.9) = 1.551·(2.58741 + 0.34483 − 1.31579)
    // = 2.50733; CI = 1.625·(49.49894 + 2.50733) = 84.5102… to the digits kept here; the
    // full-precision value is computed below the same way.
    let (kc, kphi, n, z) = (20.0f64, 3.0f64, 0.9f64, 1.0f64);
    let direct = 1.625
        * (kc / (n + 1.0) * ((z + 1.5).powf(n + 1.0) - z.powf(n + 1.0))
            + 0.517
                * kphi
                * ((z + 1.5).powf(n + 2.0) / ((n + 1.0) * (n + 2.0))
                    + z.powf(n + 2.0) / (n + 2.0)
                    - (z + 1.5) * z.powf(n + 1.0) / (n + 1.0)));
    let ci = cone_index(&Bevameter::new(kc, kphi, n).unwrap(), z).unwrap();
    assert!(close(ci, direct));
    assert!((ci - 84.516).abs() < 1e-3);
}

#[test]
fn cone_index_keeps_its_digits_at_depth() {
    // At z = 1e4 in the printed form cancels; the integrals it stands for do not:
    // ∫_z^{z+1.5} ζ^n dζ ≈ 1.5·z^n·(1 + 0.75·n/z) and ∫∫ ≈ 1.125·z^n.
    let (n, z) = (1.0, 1e4);
    let ci_kc = cone_index(&Bevameter::new(1.0, 0.0, n).unwrap(), z).unwrap();
    // With n = 1 exactly: ∫ ζ dζ = ((z+1.5)² − z²)/2 = 1.5·z + 1.125.
    assert!(close(ci_kc, 1.625 * (1.5 * z + 1.125)));
    let ci_kphi = cone_index(&Bevameter::new(0.0, 1.0, n).unwrap(), z).unwrap();
    // With n = 1: ∫_z^{z+1.5} (ζ² − z²)/2 dζ = (1.5³/3 + z·1.5²)/2 = 0.5625 + 1.125·z.
    assert!(close(ci_kphi, 1.625 * 0.517 * (0.5625 + 1.125 * z)));
    // At z = 0 both brackets are plain powers of 1.5.
    let at_surface = cone_index(&Bevameter::new(1.0, 0.0, 1.0).unwrap(), 0.0).unwrap();
    assert!(close(at_surface, 1.625 * 1.125));
}

#[test]
fn vci_outside_its_domain_is_an_error() {
    // Tracked VCI1's denominator MI + 5.6 vanishes at MI = −5.6.
    let err = vehicle_cone_index(VciKind::Tracked, -5.6).unwrap_err();
    assert!(err.to_string().contains("MI > -5.6"), "{err}");
    // Wheeled VCI50's pole is at −3.67, so MI = −3.7 fails on it even though VCI1 (−3.74)
    // would not.
    assert!(vehicle_cone_index(VciKind::Wheeled, -3.7).is_err());
    assert!(vehicle_cone_index(VciKind::Wheeled, f64::NAN).is_err());
}

#[test]
fn invalid_wes_inputs_name_the_field() {
    let err = TrackWes::new(1, 0.0, 5.0, 15.0, Transmission::Automatic).unwrap_err();
    assert!(err.to_string().starts_with("shoe_area"));
    let err = WheelWes::new(-1.0, 5.0, 15.0, Transmission::Automatic, false).unwrap_err();
    assert!(err.to_string().starts_with("radius"));
    assert!(WheelWes::new(10.0, -5.0, 15.0, Transmission::Manual, true).is_err());
    assert!(TrackWes::new(0, 12.0, 5.0, f64::INFINITY, Transmission::Manual).is_err());
    let wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false).unwrap();
    let input = WheeledInput {
        weight: 900.0,
        tyre_width: 4.0,
        tyres: 4,
        axles: 0,
        tread_height: 2.0,
        wes,
    };
    assert!(
        wheeled_mobility_index(&input)
            .unwrap_err()
            .to_string()
            .starts_with("axles")
    );
}

/// Keeps failing cases in `proptest-regressions/` of this crate (the default location
/// cannot be found from an integration test).
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/wes.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn cone_index_grows_with_kc_and_kphi(
        kc in 0.0f64..100.0, kphi in 0.01f64..100.0, n in 0.1f64..2.0, z in 0.0f64..10.0,
        extra in 0.01f64..10.0,
    ) {
        let ci = cone_index(&Bevameter::new(kc, kphi, n).unwrap(), z).unwrap();
        prop_assert!(ci > 0.0 && ci.is_finite());
        prop_assert!(cone_index(&Bevameter::new(kc + extra, kphi, n).unwrap(), z).unwrap() > ci);
        prop_assert!(cone_index(&Bevameter::new(kc, kphi + extra, n).unwrap(), z).unwrap() > ci);
    }

    #[test]
    fn wheeled_mi_is_continuous_inside_a_weight_band(
        band in 0usize..4, t in 0.01f64..0.98, weight_step in 1e-9f64..1e-6,
    ) {
        // Axle loads (kips) within one band of the wheeled weight factor, two axles.
        let (lo, hi) = [(0.1, 2.0), (2.0, 13.5), (13.5, 20.0), (20.0, 60.0)][band];
        let kips = lo + t * (hi - lo);
        let wes = WheelWes::new(20.0, 10.0, 1e6, Transmission::Automatic, false).unwrap();
        let mi = |axle_kips: f64| {
            wheeled_mobility_index(&WheeledInput {
                weight: axle_kips * 2000.0, tyre_width: 10.0, tyres: 4, axles: 2,
                tread_height: 0.0, wes,
            }).unwrap().value
        };
        let a = mi(kips);
        let b = mi(kips + weight_step);
        // Inside a band MI = 12.5·X·WF(X) + X/2 − 1 here (CPF = 2.5·X, TF = 0.2, WLF = X/2,
        // CF = 1), so dMI/dX ≤ 12.5·(0.556·60 − 3.115) + 0.5 < 400 per kip up to 60 kips.
        prop_assert!((a - b).abs() <= 400.0 * weight_step, "{} vs {}", a, b);
    }
}

#[test]
fn a_wheeled_vehicle_is_read_per_tyre_and_axle() {
    use bekker_vehicle::{Vehicle, WesData, WheeledSpec};
    let wheeled = Vehicle::wheeled(
        "w",
        WheeledSpec {
            tyre_width: 4.0,
            print_length: 6.0,
            axles: 2,
            weight: 900.0,
            tread_height: 1.0,
        },
    )
    .unwrap();
    // No WES data: no WES vehicle.
    assert_eq!(WesVehicle::of(&wheeled), None);
    let wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false).unwrap();
    let with = wheeled.with_wes(WesData::Wheeled(wes)).unwrap();
    match WesVehicle::of(&with) {
        Some(WesVehicle::Wheeled(input)) => {
            // Two tyres per axle; the tread height is the vehicle's grouser height.
            assert_eq!((input.tyres, input.axles, input.tread_height), (4, 2, 1.0));
            assert_eq!((input.weight, input.tyre_width), (900.0, 4.0));
        }
        other => panic!("expected wheeled WES input, got {other:?}"),
    }
}

/// NRMM's deflection factor is refused outside the deflections it was fitted on, where it
/// once gave VCI1 = 1,196 psi against VCI50 = 26 psi (δ/h = 10^-9) and "one pass NO-GO,
/// fifty passes GO".
#[test]
fn nrmm_refuses_a_deflection_outside_its_fit() {
    for d in [1e-9, 0.01, 0.049, 0.51, 0.9] {
        match vehicle_cone_index_nrmm(VciKind::Wheeled, 40.0, Some(d)) {
            Err(WesError::OutOfRange { field, value, .. }) => {
                assert_eq!((field, value), ("deflection", d));
            }
            other => panic!("{d}: {other:?}"),
        }
    }
    // The ends are inside: (0.15/0.05)^0.25 = 3^0.25 = 1.31607 and (0.15/0.5)^0.25 = 0.74008.
    let base = vehicle_cone_index(VciKind::Wheeled, 40.0).unwrap().one_pass;
    let stiff = vehicle_cone_index_nrmm(VciKind::Wheeled, 40.0, Some(0.05)).unwrap();
    assert!(close(stiff.one_pass / base, 3f64.powf(0.25)));
    let soft = vehicle_cone_index_nrmm(VciKind::Wheeled, 40.0, Some(0.5)).unwrap();
    assert!(close(soft.one_pass / base, 0.3f64.powf(0.25)));
}

proptest! {
    #![proptest_config(config())]

    /// Fifty passes never need less strength than one: NRMM's VCI1 (with its deflection
    /// factor, and its power law beyond MI = 115) stays below VCI50 at every accepted MI and
    /// deflection.
    #[test]
    fn nrmm_vci1_never_exceeds_vci50(mi in 0.0f64..2000.0, d in 0.05f64..=0.5) {
        let vci = vehicle_cone_index_nrmm(VciKind::Wheeled, mi, Some(d)).unwrap();
        prop_assert!(vci.one_pass < vci.fifty_passes, "{vci:?}");
    }
}
