//! The fits recover the parameters that generated synthetic measurements: exactly without
//! noise, within 3 % with 1 % noise; and refuse data that cannot determine them.

use bekker_shear::ShearCurve;
use bekker_soil::{FitError, PlatePoint, fit_bevameter, fit_mohr_coulomb, fit_shear};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// A seeded normal random generator (SplitMix64 and Box-Muller), so that the noisy tests
/// are repeatable without a random-number crate.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A factor 1 + 0.01·N(0, 1): 1 % multiplicative noise.
    fn one_percent(&mut self) -> f64 {
        let (u1, u2) = (self.uniform().max(1e-300), self.uniform());
        1.0 + 0.01 * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn plates(
    kc: f64,
    kphi: f64,
    n: f64,
    widths: &[f64],
    noise: &mut dyn FnMut() -> f64,
) -> Vec<PlatePoint> {
    let mut points = Vec::new();
    for &b in widths {
        for z in [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0] {
            points.push(PlatePoint {
                plate_width: b,
                sinkage: z,
                pressure: (kc / b + kphi) * f64::powf(z, n) * noise(),
            });
        }
    }
    points
}

/// A shear-box series at twelve normal loads from 0.1 to 8 psi: the low loads pin down c.
fn failure_line(c: f64, phi: f64, noise: &mut dyn FnMut() -> f64) -> Vec<(f64, f64)> {
    let tan = phi.to_radians().tan();
    [0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]
        .iter()
        .map(|&p| (p, (c + p * tan) * noise()))
        .collect()
}

fn shear_curve(tau: f64, k1: f64, k2: f64, noise: &mut dyn FnMut() -> f64) -> Vec<(f64, f64)> {
    let curve = ShearCurve::new(k1, k2).unwrap();
    // Displacements out to eight times the peak, 40 readings.
    let span = 8.0 * curve.peak_displacement();
    (1..=40)
        .map(|i| {
            let s = span * f64::from(i) / 40.0;
            (s, tau * curve.normalized(s).unwrap() * noise())
        })
        .collect()
}

#[test]
fn golden_soil_is_recovered_exactly_without_noise() {
    // The spreadsheet's soil: n = 0.9, kc = 20 lb/in^1.9, kφ = 3 lb/in^2.9; c = 0.2 psi,
    // φ = 30°; K1 = 0.3 /in, K2 = 2.
    let fit = fit_bevameter(&plates(20.0, 3.0, 0.9, &[2.0, 4.0, 8.0], &mut || 1.0)).unwrap();
    assert!(rel(fit.kc.value, 20.0) < 1e-9, "{}", fit.kc.value);
    assert!(rel(fit.kphi.value, 3.0) < 1e-9, "{}", fit.kphi.value);
    assert!(rel(fit.n.value, 0.9) < 1e-9, "{}", fit.n.value);
    assert!(fit.quality.r_squared > 1.0 - 1e-12);
    // Exactly two plates: Bekker's classic two-plate method.
    let two = fit_bevameter(&plates(20.0, 3.0, 0.9, &[2.0, 6.0], &mut || 1.0)).unwrap();
    assert!(rel(two.kc.value, 20.0) < 1e-9 && rel(two.kphi.value, 3.0) < 1e-9);
    let line = fit_mohr_coulomb(&failure_line(0.2, 30.0, &mut || 1.0)).unwrap();
    assert!(rel(line.cohesion.value, 0.2) < 1e-9);
    assert!(rel(line.friction_angle_deg.value, 30.0) < 1e-9);
    let shear = fit_shear(&shear_curve(3.6641, 0.3, 2.0, &mut || 1.0)).unwrap();
    assert!(rel(shear.k1.value, 0.3) < 1e-9, "{}", shear.k1.value);
    assert!(rel(shear.k2.value, 2.0) < 1e-9, "{}", shear.k2.value);
    assert!(rel(shear.tau_peak.value, 3.6641) < 1e-9);
    // Janosi's curve cannot follow the peak and the decay: it fits worse.
    assert!(shear.janosi_quality.rms > shear.quality.rms);
    assert!(shear.janosi_k.value > 0.0);
}

#[test]
fn golden_soil_is_recovered_within_3_percent_with_1_percent_noise() {
    for seed in 1..=20 {
        let mut noise = Noise(seed);
        let mut n = || noise.one_percent();
        let fit = fit_bevameter(&plates(20.0, 3.0, 0.9, &[2.0, 4.0, 8.0], &mut n)).unwrap();
        assert!(
            rel(fit.kc.value, 20.0) < 0.03,
            "seed {seed}: kc {}",
            fit.kc.value
        );
        assert!(
            rel(fit.kphi.value, 3.0) < 0.03,
            "seed {seed}: kphi {}",
            fit.kphi.value
        );
        assert!(
            rel(fit.n.value, 0.9) < 0.03,
            "seed {seed}: n {}",
            fit.n.value
        );
        // The standard errors are of the size of the errors.
        assert!(fit.n.std_error.unwrap() < 0.03);
        let line = fit_mohr_coulomb(&failure_line(0.2, 30.0, &mut n)).unwrap();
        assert!(
            rel(line.cohesion.value, 0.2) < 0.03,
            "seed {seed}: c {}",
            line.cohesion.value
        );
        assert!(
            rel(line.friction_angle_deg.value, 30.0) < 0.03,
            "seed {seed}: phi {}",
            line.friction_angle_deg.value
        );
        let shear = fit_shear(&shear_curve(3.6641, 0.3, 2.0, &mut n)).unwrap();
        assert!(
            rel(shear.k1.value, 0.3) < 0.03,
            "seed {seed}: k1 {}",
            shear.k1.value
        );
        assert!(
            rel(shear.k2.value, 2.0) < 0.03,
            "seed {seed}: k2 {}",
            shear.k2.value
        );
    }
}

#[test]
fn ill_posed_data_is_refused_with_a_reason() {
    let one_plate: Vec<PlatePoint> = plates(20.0, 3.0, 0.9, &[3.0], &mut || 1.0);
    assert!(
        matches!(fit_bevameter(&one_plate), Err(FitError::IllPosed(m)) if m.contains("one plate width"))
    );
    let few = &plates(20.0, 3.0, 0.9, &[2.0, 4.0], &mut || 1.0)[..2];
    assert!(matches!(
        fit_bevameter(few),
        Err(FitError::TooFewPoints {
            points: 2,
            parameters: 3
        })
    ));
    let same_z: Vec<PlatePoint> = [2.0, 4.0]
        .iter()
        .map(|&b| PlatePoint {
            plate_width: b,
            sinkage: 1.0,
            pressure: 5.0,
        })
        .collect::<Vec<_>>()
        .repeat(2);
    assert!(matches!(fit_bevameter(&same_z), Err(FitError::IllPosed(_))));
    let mut negative = plates(20.0, 3.0, 0.9, &[2.0, 4.0], &mut || 1.0);
    negative[3].sinkage = -1.0;
    let err = fit_bevameter(&negative).unwrap_err();
    assert_eq!(err.to_string(), "point 4 (sinkage = -1): allowed (0, inf)");
    let mut nan = failure_line(0.2, 30.0, &mut || 1.0);
    nan[0].1 = f64::NAN;
    assert!(matches!(
        fit_mohr_coulomb(&nan),
        Err(FitError::BadPoint { index: 1, .. })
    ));
    let equal: Vec<(f64, f64)> = vec![(2.0, 1.0); 5];
    assert!(matches!(
        fit_mohr_coulomb(&equal),
        Err(FitError::IllPosed(_))
    ));
    assert!(matches!(
        fit_mohr_coulomb(&[(1.0, 2.0)]),
        Err(FitError::TooFewPoints { .. })
    ));
    let falling: Vec<(f64, f64)> = (1..5)
        .map(|i| (f64::from(i), 10.0 - f64::from(i)))
        .collect();
    assert!(matches!(
        fit_mohr_coulomb(&falling),
        Err(FitError::Unphysical(_))
    ));
    let flat: Vec<(f64, f64)> = (0..10).map(|i| (f64::from(i), 0.0)).collect();
    assert!(matches!(fit_shear(&flat), Err(FitError::IllPosed(_))));
    assert!(matches!(
        fit_shear(&[(1.0, 1.0), (2.0, 1.5)]),
        Err(FitError::TooFewPoints { .. })
    ));
}

#[test]
fn a_negative_intercept_is_held_at_zero() {
    // τ = −0.1 + p·tan 30°: no soil has negative cohesion, so c is held at 0 and said so.
    let tan = 30f64.to_radians().tan();
    let points: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0]
        .iter()
        .map(|&p| (p, (-0.1 + p * tan).max(0.0)))
        .collect();
    let fit = fit_mohr_coulomb(&points).unwrap();
    assert_eq!(fit.cohesion.value, 0.0);
    assert!(fit.quality.notes[0].contains("c held at 0"));
}

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/fit.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn noiseless_bevameter_data_give_back_their_parameters(
        kc in 0.5f64..200.0, kphi in 0.05f64..50.0, n in 0.2f64..1.8,
    ) {
        let fit = fit_bevameter(&plates(kc, kphi, n, &[2.0, 5.0, 10.0], &mut || 1.0)).unwrap();
        prop_assert!(rel(fit.kc.value, kc) < 1e-6, "kc {} vs {}", fit.kc.value, kc);
        prop_assert!(rel(fit.kphi.value, kphi) < 1e-6, "kphi {} vs {}", fit.kphi.value, kphi);
        prop_assert!(rel(fit.n.value, n) < 1e-8);
    }

    #[test]
    fn noiseless_failure_lines_give_back_their_parameters(c in 0.0f64..10.0, phi in 0.0f64..60.0) {
        let fit = fit_mohr_coulomb(&failure_line(c, phi, &mut || 1.0)).unwrap();
        prop_assert!((fit.cohesion.value - c).abs() < 1e-9 * (1.0 + c));
        prop_assert!((fit.friction_angle_deg.value - phi).abs() < 1e-9 * (1.0 + phi));
    }

    #[test]
    fn noiseless_shear_curves_give_back_their_parameters(
        tau in 0.5f64..20.0, k1 in 0.05f64..3.0, k2 in 1.05f64..20.0,
    ) {
        let fit = fit_shear(&shear_curve(tau, k1, k2, &mut || 1.0)).unwrap();
        prop_assert!(rel(fit.k1.value, k1) < 1e-6, "k1 {} vs {}", fit.k1.value, k1);
        prop_assert!(rel(fit.k2.value, k2) < 1e-6, "k2 {} vs {}", fit.k2.value, k2);
        prop_assert!(rel(fit.tau_peak.value, tau) < 1e-6);
    }
}
