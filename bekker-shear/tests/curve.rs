//! Tests of the shear curve against hand derivations, limit cases and quadrature.

use bekker_shear::{PeakRule, QuadratureError, ShearCurve, ShearError, Slip, integrate};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

#[test]
fn peak_matches_eq_7_by_hand() {
    // K1 = 0.3, K2 = 2: r = √3, S_m = ln((2 + √3)/(2 − √3)) / (2·0.3·√3)
    // = ln(13.928203) / 1.0392305 = 2.6339158 / 1.0392305 = 2.5344867 in.
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    let r = 3f64.sqrt();
    let by_eq_7 = ((2.0 + r) / (2.0 - r)).ln() / (2.0 * 0.3 * r);
    assert!(rel(curve.peak_displacement(), by_eq_7) < 1e-15);
    assert!((curve.peak_displacement() - 2.5344867).abs() < 1e-7);
    // y_max = e^(a·S_m) − e^(b·S_m) with a = (−2 + √3)·0.3, b = (−2 − √3)·0.3.
    let (a, b) = ((-2.0 + r) * 0.3, (-2.0 - r) * 0.3);
    let y_max = (a * by_eq_7).exp() - (b * by_eq_7).exp();
    assert!(rel(curve.y_max(), y_max) < 1e-14);
    assert_eq!(curve.exponents().0.signum(), -1.0);
}

#[test]
fn critically_damped_limit_at_k2_equal_one() {
    // At K2 = 1 the curve is u·e^(−u) with u = K1·S, its peak at S_m = 1/K1 and
    // τ/τmax = (S/S_m)·e^(1 − S/S_m).
    let k1 = 0.5;
    let curve = ShearCurve::new(k1, 1.0).unwrap();
    assert_eq!(curve.peak_displacement(), 2.0);
    for s in [0.1, 1.0, 2.0, 3.7, 10.0, 100.0] {
        let t: f64 = s / 2.0;
        let expected: f64 = t * (1.0f64 - t).exp();
        assert!(
            rel(curve.normalized(s).unwrap(), expected) < 1e-14,
            "S = {s}"
        );
    }
    // Mean over [0, l] at slip i: with U = K1·i·l, (1/U)·∫₀^U u·e^(1−u) du
    // = e·(1 − e^(−U)·(1 + U)) / U, written with expm1 so that the expectation itself keeps
    // its digits for small U.
    for (slip, length) in [(0.2, 25.0), (1.0, 1.0), (0.01, 3.0), (1.0, 400.0)] {
        let big_u = k1 * slip * length;
        let expected = std::f64::consts::E * (-(-big_u).exp_m1() - big_u * (-big_u).exp()) / big_u;
        let got = curve
            .mean_normalized(Slip::new(slip).unwrap(), length)
            .unwrap();
        assert!(rel(got, expected) < 1e-13, "i = {slip}, l = {length}");
    }
}

#[test]
fn bracket_vanishes_at_k2_one_but_the_shape_survives() {
    let curve = ShearCurve::new(0.3, 1.0).unwrap();
    assert_eq!(curve.y(1.0).unwrap(), 0.0);
    assert!(curve.normalized(1.0).unwrap() > 0.0);
}

#[test]
fn zero_slip_gives_zero_force_and_effort() {
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    assert_eq!(curve.tractive_force(3.0, Slip::ZERO, 9.0).unwrap(), 0.0);
    assert_eq!(curve.tractive_effort(3.0, Slip::ZERO, 25.0).unwrap(), 0.0);
    assert_eq!(curve.normalized(0.0).unwrap(), 0.0);
}

#[test]
fn tabulated_peak_takes_the_best_grid_point() {
    // S_m = 2.5345 in for K1 = 0.3, K2 = 2: the 0.1 in grid's neighbours are 2.5 and 2.6,
    // and y(2.5) > y(2.6) because S_m is nearer 2.5.
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    let tabulated = curve
        .with_peak_rule(PeakRule::Tabulated { step: 0.1 })
        .unwrap();
    assert!((tabulated.reference_displacement() - 2.5).abs() < 1e-12);
    assert!(rel(tabulated.y_max(), curve.y(2.5).unwrap()) < 1e-15);
    // Normalising by a lower peak raises τ/τmax by y(S_m)/y(2.5) > 1 everywhere.
    let ratio = curve.y_max() / curve.y(2.5).unwrap();
    assert!(ratio > 1.0 && ratio < 1.0001);
    let s = 1.8;
    assert!(
        rel(
            tabulated.normalized(s).unwrap(),
            curve.normalized(s).unwrap() * ratio
        ) < 1e-14
    );
    assert!(
        curve
            .with_peak_rule(PeakRule::Tabulated { step: 0.0 })
            .is_err()
    );
}

#[test]
fn regimes_of_the_closed_form_agree_with_quadrature() {
    // One case in each branch of the closed form: the series (tiny K1·i·l), the difference
    // form (large K2), the complement form (K2 near 1, long contact) and the boundaries.
    let cases = [
        (0.3, 2.0, 1e-9, 25.0),
        (0.3, 2.0, 0.2, 25.0),
        (0.3, 1.0 + 1e-12, 0.5, 30.0),
        (0.3, 1.0 + 1e-6, 0.01, 25.0),
        (0.3, 1e4, 0.2, 25.0),
        (1e-6, 5.0, 1.0, 100.0),
        (2.0, 1.0, 1.0, 100.0),
        (0.3, 2.0, 1.0 / (0.3 * (2.0 + 3f64.sqrt()) * 25.0), 25.0),
    ];
    for (k1, k2, slip, length) in cases {
        let curve = ShearCurve::new(k1, k2).unwrap();
        let slip = Slip::new(slip).unwrap();
        let closed = curve.tractive_effort(1.0, slip, length).unwrap();
        let numeric = curve
            .tractive_effort_by_quadrature(1.0, slip, length, 1e-12)
            .unwrap();
        assert!(
            rel(closed, numeric.value) < 1e-10,
            "K1 {k1} K2 {k2} i {slip:?} l {length}: {closed} vs {}",
            numeric.value
        );
    }
}

#[test]
fn quadrature_wrapper_reports_failures() {
    assert!(integrate(|x| x, 1.0, 0.0, 1e-9).is_err());
    assert!(integrate(|x| x, 0.0, f64::INFINITY, 1e-9).is_err());
    assert!(integrate(|_| f64::NAN, 0.0, 1.0, 1e-9).is_err());
    // √x has an infinite slope at 0 that the double exponential rule handles: ∫₀¹ √x = 2/3.
    let ok = integrate(|x: f64| x.sqrt(), 0.0, 1.0, 1e-12).unwrap();
    assert!((ok.value - 2.0 / 3.0).abs() < 1e-12 && ok.error_estimate <= 1e-12);
    // A non-integrable pole at an end and a fast oscillation both exhaust the budget.
    assert!(matches!(
        integrate(|x| 1.0 / x, 0.0, 1.0, 1e-12),
        Err(QuadratureError::NotFinite { .. } | QuadratureError::NotConverged { .. })
    ));
    assert!(matches!(
        integrate(|x: f64| (1e4 * x).sin(), 0.0, 1.0, 1e-12),
        Err(QuadratureError::NotConverged { .. })
    ));
}

#[test]
fn invalid_coefficients_name_the_field() {
    let err = ShearCurve::new(0.3, 0.9).unwrap_err();
    assert!(err.to_string().contains("k2") && err.to_string().contains("[1, 1e12]"));
    let err = ShearCurve::new(0.0, 2.0).unwrap_err();
    assert!(matches!(err, ShearError::OutOfRange { field: "k1", .. }));
    assert!(Slip::new(-0.1).is_err() && Slip::new(f64::NAN).is_err());
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    assert!(curve.tractive_force(-1.0, Slip::FULL, 1.0).is_err());
    assert!(curve.tractive_force(1.0, Slip::FULL, -1.0).is_err());
    assert!(curve.tractive_effort(1.0, Slip::FULL, 0.0).is_err());
    assert!(curve.normalized(f64::INFINITY).is_err());
}

fn k1s() -> impl Strategy<Value = f64> {
    // Log-uniform over the field's range and beyond: 1e-6 to 10 per inch.
    (-6.0f64..1.0).prop_map(|e| 10f64.powf(e))
}

fn k2s() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1.0),
        (-12.0f64..0.0).prop_map(|e| 1.0 + 10f64.powf(e)),
        (0.0f64..4.0).prop_map(|e| 10f64.powf(e)),
    ]
}

/// Keeps failing cases in `proptest-regressions/` of this crate (the default location
/// cannot be found from an integration test).
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/curve.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn tau_is_zero_at_zero_bounded_and_one_at_the_peak(k1 in k1s(), k2 in k2s(), t in 0.0f64..50.0) {
        let curve = ShearCurve::new(k1, k2).unwrap();
        let s_m = curve.peak_displacement();
        prop_assert_eq!(curve.normalized(0.0).unwrap(), 0.0);
        prop_assert!((curve.normalized(s_m).unwrap() - 1.0).abs() < 1e-14);
        let tau = curve.normalized(t * s_m).unwrap();
        prop_assert!((0.0..=1.0 + 1e-15).contains(&tau), "tau {}", tau);
    }

    #[test]
    fn peak_is_the_maximum(k1 in k1s(), k2 in k2s(), t in 0.0f64..10.0) {
        let curve = ShearCurve::new(k1, k2).unwrap();
        let s_m = curve.peak_displacement();
        let tau = curve.normalized(t * s_m).unwrap();
        prop_assert!(tau <= curve.normalized(s_m).unwrap() + 1e-15);
        // Rising before the peak, falling after it.
        let later = curve.normalized(t * s_m * 1.01).unwrap();
        if t < 0.98 { prop_assert!(later >= tau); }
        if t > 1.0 { prop_assert!(later <= tau); }
    }

    #[test]
    fn closed_form_effort_equals_quadrature(
        k1 in k1s(), k2 in k2s(), slip in 0.0f64..=1.0, length in 0.5f64..200.0,
    ) {
        let curve = ShearCurve::new(k1, k2).unwrap();
        let slip = Slip::new(slip).unwrap();
        let closed = curve.tractive_effort(2.5, slip, length).unwrap();
        let numeric = curve.tractive_effort_by_quadrature(2.5, slip, length, 1e-12).unwrap();
        prop_assert!(rel(closed, numeric.value) <= 1e-9, "{} vs {}", closed, numeric.value);
        prop_assert!((0.0..=2.5 * (1.0 + 1e-15)).contains(&closed));
    }

    #[test]
    fn tau_and_effort_are_continuous_across_k2_one(
        k1 in k1s(), t in 0.0f64..20.0, slip in 0.0f64..=1.0, length in 0.5f64..200.0,
        eps_exp in -14.0f64..-8.0,
    ) {
        // Every quantity depends on K2 through r² = K2² − 1, smoothly, so moving K2 from 1
        // to 1 + ε moves it by O(ε).
        let eps = 10f64.powf(eps_exp);
        let at_one = ShearCurve::new(k1, 1.0).unwrap();
        let above = ShearCurve::new(k1, 1.0 + eps).unwrap();
        let s = t / k1;
        let slip = Slip::new(slip).unwrap();
        prop_assert!((at_one.normalized(s).unwrap() - above.normalized(s).unwrap()).abs() <= 1e3 * eps);
        let m1 = at_one.mean_normalized(slip, length).unwrap();
        let m2 = above.mean_normalized(slip, length).unwrap();
        prop_assert!((m1 - m2).abs() <= 1e3 * eps);
        prop_assert!(rel(at_one.peak_displacement(), above.peak_displacement()) <= 1e3 * eps);
    }

    #[test]
    fn any_input_is_ok_or_err_never_a_panic_nor_nan(
        k1 in any::<f64>(), k2 in any::<f64>(), slip in any::<f64>(), x in any::<f64>(),
        tau in any::<f64>(),
    ) {
        let valid_curve = k1.is_finite() && k1 > 0.0 && (1.0..=1e12).contains(&k2);
        match ShearCurve::new(k1, k2) {
            Ok(curve) => {
                prop_assert!(valid_curve);
                let slip_ok = (0.0..=1.0).contains(&slip);
                prop_assert_eq!(Slip::new(slip).is_ok(), slip_ok);
                if let Ok(slip) = Slip::new(slip) {
                    if let Ok(force) = curve.tractive_force(tau, slip, x) {
                        prop_assert!(force.is_finite());
                    }
                    if let Ok(effort) = curve.tractive_effort(tau, slip, x) {
                        prop_assert!(effort.is_finite());
                    }
                }
            }
            Err(_) => prop_assert!(!valid_curve),
        }
    }
}
