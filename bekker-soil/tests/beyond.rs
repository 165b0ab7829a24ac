//! Janosi-Hanamoto thrust and Bekker's rigid wheel against hand derivations and limits.

use bekker_shear::Slip;
use bekker_soil::{Contact, RigidWheel, Soil, SoilParams, bearing_capacity_factors, janosi_factor};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn golden() -> Soil {
    Soil::new(SoilParams {
        cohesion: 0.2,
        friction_angle_deg: 30.0,
        kc: 20.0,
        kphi: 3.0,
        n: 0.9,
        k1: 0.3,
        k2: 2.0,
        shear_modulus_k: Some(2.0),
        unit_weight: Some(0.06),
        cone_depth: 1.0,
    })
    .unwrap()
}

#[test]
fn janosi_thrust_on_the_golden_soil_by_hand() {
    // Track: A·c + W·tan φ = 30 + 519.6152 = 549.6152 lb; i·l/K = 0.2·25/2 = 2.5;
    // 1 − (1 − e^−2.5)/2.5 = 1 − 0.917915/2.5 = 1 − 0.367166 = 0.632834;
    // H_J = 549.6152·0.632834 = 347.815 lb.
    let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
    let h = golden()
        .janosi_thrust(&track, Slip::new(0.2).unwrap(), 2.0)
        .unwrap();
    let by_hand = (30.0 + 900.0 / 3f64.sqrt()) * (1.0 - (1.0 - (-2.5f64).exp()) / 2.5);
    assert!((h - by_hand).abs() < 1e-10 * by_hand);
    assert!((h - 347.815).abs() < 1e-3);
}

#[test]
fn janosi_limits() {
    let soil = golden();
    let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
    let full = soil.thrust(&track).unwrap().total;
    // No slip, no thrust.
    assert_eq!(soil.janosi_thrust(&track, Slip::ZERO, 2.0).unwrap(), 0.0);
    // i·l/K → ∞: the factor 1 − (1 − e^−t)/t → 1 − 1/t, so H_J → A·c + W·tan φ.
    let h = soil.janosi_thrust(&track, Slip::FULL, 1e-6).unwrap();
    assert!((h - full * (1.0 - 1e-6 / 25.0)).abs() < 1e-9 * full);
    // Small t: the factor is t/2 − t²/6 + …; the series and the closed form meet at t = 0.5.
    for t in [1e-12, 1e-6, 1e-3, 0.1] {
        // The next term is −t⁴/120.
        assert!(
            (janosi_factor(t) - (t / 2.0 - t * t / 6.0 + t.powi(3) / 24.0)).abs()
                <= t.powi(4) / 100.0 + 1e-15 * t
        );
    }
    let below = janosi_factor(0.5 - 1e-12);
    let above = janosi_factor(0.5);
    assert!((below - above).abs() < 1e-12);
}

#[test]
fn rigid_wheel_in_si_by_hand() {
    // An SI case (the formulas are dimensionally homogeneous): n = 1, kc = 0,
    // kφ = 1e6 N/m³, b = 0.1 m, D = 0.5 m, W_w = 1000 N. Then kc + b·kφ = 1e5 N/m²;
    // z = [3·1000/(2·1e5·√0.5)]^(2/3) = 0.0212132^(2/3) = 0.0766309 m;
    // Rc = (3·1000/(2·√0.5))^(4/3)/(2·(1e5)^(1/3)) = 2121.320^(4/3)/(2·46.4159) = 293.615 N;
    // α = arccos(1 − 2·0.0766309/0.5) = 0.804494 rad, l_w = 0.25·α = 0.201123 m.
    let soil = Soil::new(SoilParams {
        cohesion: 0.0,
        friction_angle_deg: 30.0,
        kc: 0.0,
        kphi: 1e6,
        n: 1.0,
        k1: 0.3,
        k2: 2.0,
        shear_modulus_k: None,
        unit_weight: None,
        cone_depth: 1.0,
    })
    .unwrap();
    let wheel = RigidWheel::new(0.5, 0.1, 1000.0)
        .unwrap()
        .contact(&soil)
        .unwrap();
    assert!(
        (wheel.sinkage - 0.0766309).abs() < 1e-7,
        "{}",
        wheel.sinkage
    );
    assert!(
        (wheel.compaction_resistance - 293.615).abs() < 1e-3,
        "{}",
        wheel.compaction_resistance
    );
    assert!((wheel.contact_angle - 0.804494).abs() < 1e-6);
    assert!((wheel.contact_length - 0.201123).abs() < 1e-6);
}

#[test]
fn rigid_wheel_refuses_n_of_three_and_deep_sinkage() {
    let mut params = golden().params();
    params.n = 3.0;
    let soil = Soil::new(params).unwrap();
    let err = RigidWheel::new(20.0, 4.0, 200.0)
        .unwrap()
        .contact(&soil)
        .unwrap_err();
    assert!(err.to_string().starts_with("n = 3"), "{err}");
    // A 2 in wheel under 5000 lb would sink past its axle.
    assert!(
        RigidWheel::new(2.0, 1.0, 5000.0)
            .unwrap()
            .contact(&golden())
            .is_err()
    );
}

#[test]
fn bearing_capacity_factors_match_terzaghi_and_bulldozing_is_positive() {
    // Terzaghi's table: N_q = 1.0, N_c = 5.7 at 0°; N_q = 7.44, N_c = 17.69 at 20°.
    let (nc, nq, _) = bearing_capacity_factors(20f64.to_radians());
    assert!(
        (nq - 7.44).abs() < 0.01 && (nc - 17.69).abs() < 0.02,
        "{nc} {nq}"
    );
    let soil = golden();
    let wheel = RigidWheel::new(20.0, 4.0, 225.0).unwrap();
    let contact = wheel.contact(&soil).unwrap();
    let rb = wheel.bulldozing_resistance(&soil, &contact, 0.06).unwrap();
    assert!(rb > 0.0 && rb.is_finite());
    // A purely cohesive soil (φ = 0) has finite factors: no 0/0.
    let mut params = soil.params();
    params.friction_angle_deg = 0.0;
    let clay = Soil::new(params).unwrap();
    let c = wheel.contact(&clay).unwrap();
    assert!(
        wheel
            .bulldozing_resistance(&clay, &c, 0.06)
            .unwrap()
            .is_finite()
    );
}

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/beyond.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn wheel_sinkage_grows_with_load_and_falls_with_diameter(
        load in 10.0f64..2000.0, d in 5.0f64..60.0, factor in 1.01f64..3.0,
    ) {
        let soil = golden();
        let base = RigidWheel::new(d, 4.0, load).unwrap().contact(&soil);
        prop_assume!(base.is_ok());
        let z = base.unwrap().sinkage;
        if let Ok(heavier) = RigidWheel::new(d, 4.0, load * factor).unwrap().contact(&soil) {
            prop_assert!(heavier.sinkage > z);
        }
        let bigger = RigidWheel::new(d * factor, 4.0, load).unwrap().contact(&soil).unwrap();
        prop_assert!(bigger.sinkage < z);
    }

    #[test]
    fn janosi_thrust_rises_with_slip_towards_the_full_thrust(slip in 0.0f64..1.0, k in 0.1f64..10.0) {
        let soil = golden();
        let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
        let full = soil.thrust(&track).unwrap().total;
        let h = soil.janosi_thrust(&track, Slip::new(slip).unwrap(), k).unwrap();
        let more = soil.janosi_thrust(&track, Slip::new((slip + 0.01).min(1.0)).unwrap(), k).unwrap();
        prop_assert!((0.0..=full).contains(&h) && more >= h);
    }
}
