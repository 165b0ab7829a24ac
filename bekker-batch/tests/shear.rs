//! The shear curves over lanes against `bekker-shear`'s own (std's elementary functions, the
//! same formulas): the curves' peaks and factors agree to 1e-12 (the factors are ratios of
//! about 1, the peak a length), the lanes the scalar curve refuses are refused, and the
//! portable and AVX2 builds agree.

use bekker_batch::{BatchError, Isa, lane_factors, shear_curves, shear_factors};
use bekker_shear::PeakRule;
use bekker_shear::ShearCurve;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/shear.txt",
        ))),
        ..ProptestConfig::default()
    }
}

/// K1 and K2 across the published range and beyond, K2 = 1 (the critically damped curve)
/// and just above it, K2 up to its bound (every decade alike), K1 and K2 values the scalar
/// curve refuses (NaN and infinities among them).
fn k1_k2() -> impl Strategy<Value = (f64, f64)> {
    let refused = || prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0)];
    (
        prop_oneof![
            8 => 0.001f64..10.0,
            1 => 1e-300f64..1e-290,
            1 => Just(0.0),
            1 => refused(),
        ],
        prop_oneof![
            4 => 1.0f64..10.0,
            1 => Just(1.0),
            1 => 1.0f64..1.000_001,
            4 => (1.0f64..12.0).prop_map(|decade| 10f64.powf(decade)),
            1 => Just(0.5),
            1 => refused(),
        ],
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn lanes_of_curves_are_the_scalar_curves(
        lanes in proptest::collection::vec(k1_k2(), 1..200),
        slip in prop_oneof![0.0f64..=1.0, Just(0.0), Just(1.0)],
        length in 0.1f64..500.0,
        at in 0.0f64..=1.0,
    ) {
        let k1: Vec<f64> = lanes.iter().map(|l| l.0).collect();
        let k2: Vec<f64> = lanes.iter().map(|l| l.1).collect();
        let x = at * length;
        let mut builds = Vec::new();
        for isa in Isa::all_available() {
            let mut curves = Vec::new();
            shear_curves(isa, &k1, &k2, &mut curves).expect("equal lengths");
            prop_assert_eq!(curves.len(), lanes.len());
            let valid: Vec<ShearCurve> = curves.iter().flatten().copied().collect();
            let (mut force, mut mean) = (Vec::new(), Vec::new());
            shear_factors(isa, &valid, [slip, x, length], &mut force, &mut mean).expect("valid point");
            let mut v = 0;
            for (i, curve) in curves.iter().enumerate() {
                let scalar = ShearCurve::new(k1[i], k2[i]);
                prop_assert_eq!(curve.is_some(), scalar.is_ok(), "lane {}: K1 {} K2 {}", i, k1[i], k2[i]);
                let (Some(curve), Ok(scalar)) = (curve, scalar) else { continue };
                prop_assert!(close(curve.peak_displacement(), scalar.peak_displacement()));
                prop_assert!(close(curve.y_max(), scalar.y_max()), "{} vs {}", curve.y_max(), scalar.y_max());
                let [f, m] = scalar.factors(slip, x, length);
                prop_assert!(close(force[v], f) && close(mean[v], m),
                    "{:?} lane {} (K1 {}, K2 {}): {} {} vs {} {}", isa, i, k1[i], k2[i], force[v], mean[v], f, m);
                v += 1;
            }
            builds.push((force, mean));
        }
        for (force, mean) in &builds[1..] {
            for (i, (f, m)) in force.iter().zip(mean).enumerate() {
                prop_assert!(close(*f, builds[0].0[i]) && close(*m, builds[0].1[i]));
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    /// The lanes computed without a curve each are the curves' own factors, to the bit, on
    /// every instruction set: the vectorised loop's lanes and the ones it leaves to a curve
    /// (K2 = 1, short contacts and small slips, far tails, refused values) alike.
    #[test]
    fn lane_factors_are_the_curves_factors(
        lanes in proptest::collection::vec(k1_k2(), 1..200),
        slip in prop_oneof![0.0f64..=1.0, Just(0.0), Just(1.0), 1e-6f64..1e-3],
        length in prop_oneof![0.1f64..500.0, 1e3f64..1e6],
        at in 0.0f64..=1.0,
    ) {
        let k1: Vec<f64> = lanes.iter().map(|l| l.0).collect();
        let k2: Vec<f64> = lanes.iter().map(|l| l.1).collect();
        let at = [slip, at * length, length];
        for isa in Isa::all_available() {
            let mut curves = Vec::new();
            shear_curves(isa, &k1, &k2, &mut curves).expect("equal lengths");
            let ruled: Vec<_> = curves
                .iter()
                .map(|c| c.and_then(|c| c.with_peak_rule(PeakRule::Analytic).ok()))
                .collect();
            let valid: Vec<_> = ruled.iter().flatten().copied().collect();
            let (mut force, mut mean) = (Vec::new(), Vec::new());
            shear_factors(isa, &valid, at, &mut force, &mut mean).expect("valid point");
            let (mut lane_force, mut lane_mean) = (Vec::new(), Vec::new());
            lane_factors(isa, &k1, &k2, at, &mut lane_force, &mut lane_mean).expect("valid point");
            let mut v = 0;
            for (i, curve) in ruled.iter().enumerate() {
                let expected = match curve {
                    Some(_) => { v += 1; [force[v - 1], mean[v - 1]] }
                    None => [f64::NAN; 2],
                };
                prop_assert_eq!(
                    [lane_force[i].to_bits(), lane_mean[i].to_bits()],
                    expected.map(f64::to_bits),
                    "{:?} lane {} (K1 {}, K2 {})", isa, i, k1[i], k2[i]
                );
            }
        }
    }
}

#[test]
fn a_bad_operating_point_or_length_is_named() {
    let mut curves = Vec::new();
    let error = shear_curves(Isa::best(), &[0.3, 0.3], &[2.0], &mut curves).unwrap_err();
    assert_eq!(
        error.to_string(),
        "soil.k2 has 1 values where the batch has 2 lanes"
    );
    shear_curves(Isa::best(), &[0.3], &[2.0], &mut curves).expect("valid");
    let valid: Vec<ShearCurve> = curves.into_iter().flatten().collect();
    let (mut force, mut mean) = (Vec::new(), Vec::new());
    for (at, field) in [
        ([1.5, 9.0, 25.0], "operating.slip"),
        ([f64::NAN, 9.0, 25.0], "operating.slip"),
        ([0.2, 26.0, 25.0], "operating.x"),
        ([0.2, 0.0, 0.0], "vehicle.length"),
        ([0.2, 0.0, f64::INFINITY], "vehicle.length"),
    ] {
        let error = shear_factors(Isa::best(), &valid, at, &mut force, &mut mean).unwrap_err();
        assert!(
            matches!(error, BatchError::Shared { field: f, .. } if f == field),
            "{at:?}: {error}"
        );
        let error = lane_factors(Isa::best(), &[0.3], &[2.0], at, &mut force, &mut mean);
        assert!(
            matches!(error, Err(BatchError::Shared { field: f, .. }) if f == field),
            "{at:?}: {error:?}"
        );
    }
}
