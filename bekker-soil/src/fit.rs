//! Soil parameters from field measurements: Bevameter plate tests, the Mohr-Coulomb failure
//! line and shear-displacement curves, fitted by least squares.
//!
//! Every fit works in whatever consistent units the data are in and returns its parameters in
//! those units (kc in force/length^(n+1) of the data, K1 in 1/length of the data, …), with
//! standard errors, R² and the residuals' RMS. Data that cannot determine the parameters is
//! refused with a [`FitError`] that says why.

use bekker_shear::ShearCurve;
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why a fit was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FitError {
    /// A measurement is not a finite number > 0 (or ≥ 0 where zero is allowed).
    #[error("point {index} ({field} = {value}): allowed {allowed}")]
    BadPoint {
        /// The point's position in the data, from 1.
        index: usize,
        /// The column.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// Fewer points than the fit has parameters.
    #[error("{points} points cannot determine {parameters} parameters: give at least {parameters}")]
    TooFewPoints {
        /// How many points were given.
        points: usize,
        /// How many parameters the fit has.
        parameters: usize,
    },
    /// The data do not vary enough to determine a parameter.
    #[error("the data cannot determine the fit: {0}")]
    IllPosed(&'static str),
    /// The best fit is not physical (for example a falling failure line).
    #[error("the best fit is not physical: {0}")]
    Unphysical(String),
    /// The iterative fit did not converge.
    #[error("the fit did not converge: {0}")]
    NoConvergence(&'static str),
}

/// One fitted parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The value, in the units of the data.
    pub value: f64,
    /// Its standard error, when the data have more points than parameters.
    pub std_error: Option<f64>,
}

/// How well a fit matches its data.
#[derive(Debug, Clone, PartialEq)]
pub struct FitQuality {
    /// The coefficient of determination of the fitted quantity, 1 − SSR/SST.
    pub r_squared: f64,
    /// The root mean square of the residuals, in the unit of the fitted quantity.
    pub rms: f64,
    /// The residuals (model − measurement), in the order of the points.
    pub residuals: Vec<f64>,
    /// Remarks (for example a parameter held at a bound).
    pub notes: Vec<String>,
    /// The correlations of the fitted parameters' estimates, from the fit's covariance, each
    /// pair once by the parameters' names (`kc`, `kphi`): what a Monte Carlo over the fitted
    /// soil must keep (kc and kφ from one plate series are strongly correlated).
    pub correlations: Vec<(&'static str, &'static str, f64)>,
    /// Whether the iterations converged. Always for a main fit, which is an error otherwise;
    /// a comparison fit (Janosi's curve beside Bekker's) that ran out of iterations with its
    /// cost still falling is kept, its parameters ill-determined.
    pub converged: bool,
}

/// One Bevameter reading: plate width b, sinkage z and pressure p (all > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatePoint {
    /// Plate width b (length).
    pub plate_width: f64,
    /// Sinkage z (length).
    pub sinkage: f64,
    /// Pressure p (stress).
    pub pressure: f64,
}

/// The fit of p = (kc/b + kφ)·z^n.
#[derive(Debug, Clone, PartialEq)]
pub struct BevameterFit {
    /// kc, force/length^(n+1).
    pub kc: Estimate,
    /// kφ, force/length^(n+2).
    pub kphi: Estimate,
    /// n, dimensionless.
    pub n: Estimate,
    /// The modulus kc/b + kφ of each plate width, from the fit: (b, modulus).
    pub plate_moduli: Vec<(f64, f64)>,
    /// How well it fits (residuals in pressure).
    pub quality: FitQuality,
}

/// The fit of τ = c + p·tan φ.
#[derive(Debug, Clone, PartialEq)]
pub struct MohrCoulombFit {
    /// Cohesion c (stress).
    pub cohesion: Estimate,
    /// Friction angle φ, degrees.
    pub friction_angle_deg: Estimate,
    /// How well it fits (residuals in shear strength).
    pub quality: FitQuality,
}

/// The fits of one shear-displacement curve: Bekker's K1, K2 and Janosi's K.
#[derive(Debug, Clone, PartialEq)]
pub struct ShearFit {
    /// The peak shear stress of Bekker's curve (stress).
    pub tau_peak: Estimate,
    /// K1 (1/length).
    pub k1: Estimate,
    /// K2 (dimensionless, ≥ 1).
    pub k2: Estimate,
    /// How well Bekker's curve fits.
    pub quality: FitQuality,
    /// The asymptotic stress of Janosi's curve τmax·(1 − e^(−S/K)) (stress).
    pub janosi_tau_max: Estimate,
    /// Janosi's K (length).
    pub janosi_k: Estimate,
    /// How well Janosi's curve fits.
    pub janosi_quality: FitQuality,
}

fn check(index: usize, field: &'static str, value: f64, allow_zero: bool) -> Result<f64, FitError> {
    let ok = value.is_finite()
        && if allow_zero {
            value >= 0.0
        } else {
            value > 0.0
        };
    if ok {
        Ok(value)
    } else {
        Err(FitError::BadPoint {
            index: index + 1,
            field,
            value,
            allowed: if allow_zero { "[0, inf)" } else { "(0, inf)" },
        })
    }
}

/// Fits Bekker's pressure-sinkage law p = (kc/b + kφ)·z^n to plate tests of two or more
/// widths: n common to all plates, kc and kφ from the plate moduli.
///
/// The fit starts from the straight lines ln p = ln k_b + n·ln z (one k_b per plate, one n)
/// and k_b = kc/b + kφ, which is Bekker's two-plate method when there are two plates, then
/// minimises the relative pressure residuals over all points by Levenberg-Marquardt. A kc
/// or kφ that comes out negative is held at 0 and the fit repeated (a note says so).
///
/// ```
/// use bekker_soil::{PlatePoint, fit_bevameter};
/// // Readings of p = (20/b + 3)·z^0.9 on 2 in and 4 in plates.
/// let points: Vec<PlatePoint> = [2.0, 4.0].iter().flat_map(|&b| {
///     [0.5, 1.0, 2.0].map(move |z: f64| PlatePoint {
///         plate_width: b, sinkage: z, pressure: (20.0 / b + 3.0) * z.powf(0.9),
///     })
/// }).collect();
/// let fit = fit_bevameter(&points)?;
/// assert!((fit.n.value - 0.9).abs() < 1e-9 && (fit.kc.value - 20.0).abs() < 1e-7);
/// # Ok::<(), bekker_soil::FitError>(())
/// ```
pub fn fit_bevameter(points: &[PlatePoint]) -> Result<BevameterFit, FitError> {
    let (widths, plate) = plates(points)?;
    let (n0, start) = bevameter_start(points, &widths, &plate)?;
    let model = |kc: f64, kphi: f64, n: f64, p: &PlatePoint| {
        (kc / p.plate_width + kphi) * p.sinkage.powf(n)
    };
    let relative = |x: &DVector<f64>| -> Option<DVector<f64>> {
        let r = DVector::from_iterator(
            points.len(),
            points
                .iter()
                .map(|p| model(x[0], x[1], x[2], p) / p.pressure - 1.0),
        );
        r.iter().all(|v| v.is_finite()).then_some(r)
    };
    let mut notes = Vec::new();
    let x = levenberg_marquardt(&relative, DVector::from_vec(vec![start[0], start[1], n0]))?;
    let x = hold_negative_moduli(&relative, x, &mut notes)?;
    if x[0] < 0.0 || x[1] < 0.0 || x[2] <= 0.0 {
        return Err(FitError::Unphysical(format!(
            "kc = {}, kphi = {}, n = {} (each must be >= 0 and n > 0)",
            x[0], x[1], x[2]
        )));
    }
    let absolute = |x: &DVector<f64>| {
        DVector::from_iterator(
            points.len(),
            points
                .iter()
                .map(|p| model(x[0], x[1], x[2], p) - p.pressure),
        )
    };
    let free: Vec<usize> = (0..3).filter(|&i| !(i < 2 && x[i] == 0.0)).collect();
    let (errors, correlations) = errors_and_correlations(
        &|y: &DVector<f64>| Some(relative(y)?.component_mul(&pressures(points))),
        &x,
        &free,
    );
    let residuals: Vec<f64> = absolute(&x).iter().copied().collect();
    let measured: Vec<f64> = points.iter().map(|p| p.pressure).collect();
    Ok(BevameterFit {
        kc: Estimate {
            value: x[0],
            std_error: errors[0],
        },
        kphi: Estimate {
            value: x[1],
            std_error: errors[1],
        },
        n: Estimate {
            value: x[2],
            std_error: errors[2],
        },
        plate_moduli: widths.iter().map(|&b| (b, x[0] / b + x[1])).collect(),
        quality: FitQuality {
            correlations: named(correlations, &["kc", "kphi", "n"]),
            ..quality(&measured, residuals, notes)
        },
    })
}

/// The plate points' checks, their distinct plate widths (sorted) and each point's plate:
/// three points or more on two plates or more, O(N log N) for any number of plates.
fn plates(points: &[PlatePoint]) -> Result<(Vec<f64>, Vec<usize>), FitError> {
    for (i, p) in points.iter().enumerate() {
        check(i, "plate_width", p.plate_width, false)?;
        check(i, "sinkage", p.sinkage, false)?;
        check(i, "pressure", p.pressure, false)?;
    }
    if points.len() < 3 {
        return Err(FitError::TooFewPoints {
            points: points.len(),
            parameters: 3,
        });
    }
    let mut widths: Vec<f64> = points.iter().map(|p| p.plate_width).collect();
    widths.sort_by(f64::total_cmp);
    widths.dedup();
    if widths.len() < 2 {
        return Err(FitError::IllPosed(
            "all points have one plate width; kc and kphi need two or more",
        ));
    }
    let plate: Vec<usize> = points
        .iter()
        .map(|p| widths.partition_point(|&w| w < p.plate_width))
        .collect();
    Ok((widths, plate))
}

/// The start of the Bevameter fit: n and (kc, kφ) of the linear problem in logs.
/// ln p = ln k_j + n·ln z is linear in (ln k_1 … ln k_m, n), and its least squares has a
/// closed form: n is the pooled slope of ln p on ln z within the plates, and ln k_j the
/// plate's mean of ln p − n·ln z (the normal equations of the indicator columns); then
/// k_j = kc/b_j + kφ is linear in (kc, kφ).
fn bevameter_start(
    points: &[PlatePoint],
    widths: &[f64],
    plate: &[usize],
) -> Result<(f64, DVector<f64>), FitError> {
    let m = widths.len();
    let mut sums = vec![(0usize, 0.0f64, 0.0f64); m];
    for (p, &j) in points.iter().zip(plate) {
        let entry = &mut sums[j];
        entry.0 += 1;
        entry.1 += p.sinkage.ln();
        entry.2 += p.pressure.ln();
    }
    let means: Vec<(f64, f64)> = sums
        .iter()
        .map(|&(count, z, p)| (z / count as f64, p / count as f64))
        .collect();
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (p, &j) in points.iter().zip(plate) {
        let (dz, dp) = (p.sinkage.ln() - means[j].0, p.pressure.ln() - means[j].1);
        sxy += dz * dp;
        sxx += dz * dz;
    }
    // Relative to the spread of ln z, so that rounding in the means is not taken for data.
    let spread = points
        .iter()
        .map(|p| p.sinkage.ln().abs())
        .fold(0.0f64, f64::max)
        .max(1.0);
    if sxx.is_nan() || sxx <= 1e-24 * spread * spread * points.len() as f64 {
        return Err(FitError::IllPosed(
            "every plate has a single sinkage, so the exponent n is undetermined",
        ));
    }
    let n0 = sxy / sxx;
    let logs: Vec<f64> = means.iter().map(|&(z, p)| p - n0 * z).collect();
    let moduli_design = DMatrix::from_fn(m, 2, |i, j| if j == 0 { 1.0 / widths[i] } else { 1.0 });
    let moduli = DVector::from_iterator(m, logs.iter().map(|l| l.exp()));
    Ok((n0, least_squares(&moduli_design, &moduli)?))
}

/// `x` (kc, kφ, n) with a negative modulus held at zero and the other two fitted again,
/// each hold noted.
fn hold_negative_moduli(
    relative: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    mut x: DVector<f64>,
    notes: &mut Vec<String>,
) -> Result<DVector<f64>, FitError> {
    for (index, name) in [(0usize, "kc"), (1, "kphi")] {
        if x[index] < 0.0 {
            notes.push(format!(
                "{name} held at 0: the unconstrained fit gave {:.6} (the moduli of the plates do not support it)",
                x[index]
            ));
            let other = 1 - index;
            let reduced = |y: &DVector<f64>| {
                let mut full = DVector::from_vec(vec![0.0, 0.0, y[1]]);
                full[other] = y[0];
                relative(&full)
            };
            let y =
                levenberg_marquardt(&reduced, DVector::from_vec(vec![x[other].max(1e-12), x[2]]))?;
            x = DVector::from_vec(vec![0.0, 0.0, y[1]]);
            x[other] = y[0];
        }
    }
    Ok(x)
}

fn pressures(points: &[PlatePoint]) -> DVector<f64> {
    DVector::from_iterator(points.len(), points.iter().map(|p| p.pressure))
}

/// Fits the Mohr-Coulomb failure line τ = c + p·tan φ to (normal pressure ≥ 0, shear
/// strength ≥ 0) pairs by least squares on the relative residuals (the error of a shear-box
/// reading grows with the strength it reads), or on the plain residuals when a strength is 0.
/// A negative intercept is held at c = 0 (a note says so); a falling line is refused.
///
/// ```
/// use bekker_soil::fit_mohr_coulomb;
/// let tan30 = 30f64.to_radians().tan();
/// let points: Vec<(f64, f64)> = [1.0, 3.0, 6.0, 10.0].iter().map(|&p| (p, 0.2 + p * tan30)).collect();
/// let fit = fit_mohr_coulomb(&points)?;
/// assert!((fit.cohesion.value - 0.2).abs() < 1e-12);
/// assert!((fit.friction_angle_deg.value - 30.0).abs() < 1e-9);
/// # Ok::<(), bekker_soil::FitError>(())
/// ```
pub fn fit_mohr_coulomb(points: &[(f64, f64)]) -> Result<MohrCoulombFit, FitError> {
    check_mohr_points(points)?;
    // The fit runs in units of the largest pressure and strength, so that readings near the
    // ends of f64's range (1e-320, 1e300) neither overflow nor underflow its products.
    let original = points;
    let pressure_scale = points.iter().fold(0.0f64, |m, p| m.max(p.0));
    let strength_scale = match points.iter().fold(0.0f64, |m, p| m.max(p.1)) {
        0.0 => 1.0,
        largest => largest,
    };
    let scaled: Vec<(f64, f64)> = points
        .iter()
        .map(|&(p, tau)| (p / pressure_scale, tau / strength_scale))
        .collect();
    let points = &scaled[..];
    let mut notes = Vec::new();
    let line = mohr_line(points, strength_scale, &mut notes)?;
    let (c_scaled, slope_scaled) = (line.coefficients[0], line.coefficients[1]);
    let (c, slope) = (
        c_scaled * strength_scale,
        slope_scaled * (strength_scale / pressure_scale),
    );
    if slope < 0.0 {
        return Err(FitError::Unphysical(format!(
            "the shear strength falls with normal pressure (slope {slope:.6}): not a Mohr-Coulomb soil"
        )));
    }
    let (se_c, se_slope, correlations) = mohr_errors(&line, (pressure_scale, strength_scale));
    // φ = atan(slope); its standard error by the derivative 1/(1 + slope²), in degrees.
    let phi = slope.atan().to_degrees();
    let se_phi = se_slope.map(|s| (s / (1.0 + slope * slope)).to_degrees());
    let residuals: Vec<f64> = points
        .iter()
        .map(|&(p, tau)| (c_scaled + slope_scaled * p - tau) * strength_scale)
        .collect();
    let measured: Vec<f64> = original.iter().map(|&(_, tau)| tau).collect();
    Ok(MohrCoulombFit {
        cohesion: Estimate {
            value: c,
            std_error: se_c,
        },
        friction_angle_deg: Estimate {
            value: phi,
            std_error: se_phi,
        },
        quality: FitQuality {
            correlations,
            ..quality(&measured, residuals, notes)
        },
    })
}

/// The shear-box points' checks: each pressure and strength in range, two points or more,
/// at two normal pressures or more.
fn check_mohr_points(points: &[(f64, f64)]) -> Result<(), FitError> {
    for (i, &(p, tau)) in points.iter().enumerate() {
        check(i, "normal_pressure", p, true)?;
        check(i, "shear_strength", tau, true)?;
    }
    if points.len() < 2 {
        return Err(FitError::TooFewPoints {
            points: points.len(),
            parameters: 2,
        });
    }
    if points.iter().all(|&(p, _)| p == points[0].0) {
        return Err(FitError::IllPosed(
            "every point has the same normal pressure, so the slope tan(phi) is undetermined",
        ));
    }
    Ok(())
}

/// The Mohr-Coulomb line fitted to scaled points: its coefficients (c, slope), the
/// weighted system it solves and whether c was held at 0.
struct MohrLine {
    coefficients: DVector<f64>,
    design: DMatrix<f64>,
    target: DVector<f64>,
    through_origin: bool,
}

/// The weighted least-squares line through the scaled points (row weights 1/τ make the
/// problem one on relative residuals where every strength is above 0), held through the
/// origin where its intercept is negative (noted, in the strengths' unit `strength_scale`).
fn mohr_line(
    points: &[(f64, f64)],
    strength_scale: f64,
    notes: &mut Vec<String>,
) -> Result<MohrLine, FitError> {
    let count = points.len();
    let relative = points.iter().all(|&(_, tau)| tau > 0.0);
    let weight = |tau: f64| if relative { 1.0 / tau } else { 1.0 };
    let target = DVector::from_iterator(count, points.iter().map(|&(_, tau)| tau * weight(tau)));
    let full = DMatrix::from_fn(count, 2, |i, j| {
        weight(points[i].1) * if j == 0 { 1.0 } else { points[i].0 }
    });
    let mut line = least_squares(&full, &target)?;
    let mut design = full.clone();
    let through_origin = line[0] < 0.0;
    if through_origin {
        notes.push(format!(
            "c held at 0: the unconstrained line crosses the axis at {:.6}",
            line[0] * strength_scale
        ));
        design = full.columns(1, 1).into_owned();
        let slope = least_squares(&design, &target)?;
        line = DVector::from_vec(vec![0.0, slope[0]]);
    }
    Ok(MohrLine {
        coefficients: line,
        design,
        target,
        through_origin,
    })
}

/// The standard errors of c and of the slope, and the correlation of c and φ, where the
/// points leave degrees of freedom.
type MohrErrors = (
    Option<f64>,
    Option<f64>,
    Vec<(&'static str, &'static str, f64)>,
);

/// [`MohrErrors`] of a fitted line, in the points' own units, by σ²·(XᵀX)⁻¹ of the
/// weighted system.
fn mohr_errors(line: &MohrLine, (pressure_scale, strength_scale): (f64, f64)) -> MohrErrors {
    let MohrLine {
        coefficients,
        design,
        target,
        through_origin,
    } = line;
    let parameters = design.ncols();
    let dof = target.len().saturating_sub(parameters);
    let weighted_residuals = if *through_origin {
        design * DVector::from_vec(vec![coefficients[1]]) - target
    } else {
        design * coefficients - target
    };
    let covariance = (dof > 0)
        .then(|| (design.transpose() * design).try_inverse())
        .flatten()
        .map(|inverse| inverse * (weighted_residuals.norm_squared() / dof as f64));
    let slope_unit = strength_scale / pressure_scale;
    // φ = atan(slope) rises with the slope, so to first order c and φ correlate as c and the
    // slope do.
    let correlations = match &covariance {
        Some(cov) if !through_origin => {
            let rho = cov[(0, 1)] / (cov[(0, 0)] * cov[(1, 1)]).sqrt();
            if rho.is_finite() {
                vec![("cohesion", "friction_angle_deg", rho.clamp(-1.0, 1.0))]
            } else {
                Vec::new()
            }
        }
        _ => Vec::new(),
    };
    let (se_c, se_slope) = match covariance {
        None => (None, None),
        Some(cov) if *through_origin => (None, Some(cov[(0, 0)].sqrt() * slope_unit)),
        Some(cov) => (
            Some(cov[(0, 0)].sqrt() * strength_scale),
            Some(cov[(1, 1)].sqrt() * slope_unit),
        ),
    };
    (se_c, se_slope, correlations)
}

/// Fits Bekker's shear-displacement curve τ = τ_peak·y(S)/y_max (K1 > 0, K2 ≥ 1) and, for
/// comparison, Janosi's τ = τmax·(1 − e^(−S/K)) to (displacement ≥ 0, shear stress ≥ 0)
/// pairs measured at one normal pressure, by Levenberg-Marquardt from several starting
/// shapes (K2 = 1.01 to 100, K1 set so that the peak sits at the largest measured stress).
///
/// ```
/// use bekker_shear::ShearCurve;
/// use bekker_soil::fit_shear;
/// let curve = ShearCurve::new(0.3, 2.0)?;
/// let points: Vec<(f64, f64)> = (1..=30).map(|i| {
///     let s = 0.5 * i as f64;
///     (s, 4.0 * curve.normalized(s).unwrap())
/// }).collect();
/// let fit = fit_shear(&points)?;
/// assert!((fit.k1.value - 0.3).abs() < 1e-7 && (fit.k2.value - 2.0).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn fit_shear(points: &[(f64, f64)]) -> Result<ShearFit, FitError> {
    let (s_peak, tau_peak) = shear_peak(points)?;
    let measured: Vec<f64> = points.iter().map(|p| p.1).collect();
    let bekker = fit_bekker_curve(points, (s_peak, tau_peak))?;
    let janosi = fit_janosi_curve(points, (s_peak, tau_peak))?;
    let (x, errors) = (&bekker.values, &bekker.errors);
    let (jx, jerrors) = (&janosi.values, &janosi.errors);
    let converged = janosi.converged;
    Ok(ShearFit {
        tau_peak: Estimate {
            value: x[0],
            std_error: errors[0],
        },
        k1: Estimate {
            value: x[1],
            std_error: errors[1],
        },
        k2: Estimate {
            value: x[2],
            std_error: errors[2],
        },
        quality: FitQuality {
            correlations: named(bekker.correlations, &["tau_peak", "k1", "k2"]),
            ..quality(&measured, bekker.residuals, bekker.notes)
        },
        janosi_tau_max: Estimate {
            value: jx[0],
            std_error: jerrors[0],
        },
        janosi_k: Estimate {
            value: jx[1],
            std_error: jerrors[1],
        },
        janosi_quality: FitQuality {
            converged,
            ..quality(
                &measured,
                janosi.residuals,
                if converged {
                    Vec::new()
                } else {
                    vec!["Janosi's curve did not converge in 500 iterations (its cost still fell): its K is ill-determined".to_owned()]
                },
            )
        },
    })
}

/// One curve fitted to the shear points: its parameters and their standard errors, the
/// correlations between them, its residuals and its notes.
struct CurveFit {
    values: DVector<f64>,
    errors: Vec<Option<f64>>,
    correlations: Vec<(usize, usize, f64)>,
    residuals: Vec<f64>,
    notes: Vec<String>,
    converged: bool,
}

/// The shear points' checks, and the displacement and stress of the largest stress: the
/// points must be in range, three or more, with a stress above 0 away from S = 0, at three
/// distinct displacements or more.
fn shear_peak(points: &[(f64, f64)]) -> Result<(f64, f64), FitError> {
    for (i, &(s, tau)) in points.iter().enumerate() {
        check(i, "displacement", s, true)?;
        check(i, "shear_stress", tau, true)?;
    }
    if points.len() < 3 {
        return Err(FitError::TooFewPoints {
            points: points.len(),
            parameters: 3,
        });
    }
    let (s_peak, tau_peak) = points
        .iter()
        .copied()
        .fold((0.0, 0.0), |best, p| if p.1 > best.1 { p } else { best });
    if tau_peak <= 0.0 {
        return Err(FitError::IllPosed("every shear stress is 0"));
    }
    if s_peak <= 0.0 {
        return Err(FitError::IllPosed(
            "the largest stress is at zero displacement",
        ));
    }
    let distinct = {
        let mut s: Vec<f64> = points.iter().map(|p| p.0).collect();
        s.sort_by(f64::total_cmp);
        s.dedup();
        s.len()
    };
    if distinct < 3 {
        return Err(FitError::IllPosed(
            "fewer than three distinct displacements",
        ));
    }
    Ok((s_peak, tau_peak))
}

/// The residuals τ_peak·y(S)/y_max − τ of Bekker's curve with `tau`, K1 `k1` and K2 `k2`
/// at the points, or None where the curve is refused.
fn bekker_residuals(points: &[(f64, f64)], tau: f64, k1: f64, k2: f64) -> Option<DVector<f64>> {
    let curve = ShearCurve::new(k1, k2).ok()?;
    let r: Option<Vec<f64>> = points
        .iter()
        .map(|&(s, t)| curve.normalized(s).ok().map(|y| tau * y - t))
        .collect();
    Some(DVector::from_vec(r?))
}

/// Bekker's curve (τ_peak, K1, K2) by Levenberg-Marquardt on q = (ln τ_peak, ln K1,
/// ln(K2 − 1)) from several starting shapes, the cheapest kept, with its notes (K2 at its
/// bound 1, or run off toward Janosi's limit).
fn fit_bekker_curve(
    points: &[(f64, f64)],
    (s_peak, tau_peak): (f64, f64),
) -> Result<CurveFit, FitError> {
    let bekker = |tau: f64, k1: f64, k2: f64| bekker_residuals(points, tau, k1, k2);
    let transformed = |q: &DVector<f64>| bekker(q[0].exp(), q[1].exp(), 1.0 + q[2].exp());
    let mut best: Option<(f64, DVector<f64>, bool)> = None;
    for k2 in [1.01, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0] {
        let curve_k1 =
            ShearCurve::new(1.0, k2).map_err(|_| FitError::NoConvergence("bad start"))?;
        // Place the start's peak at the largest measured stress: S_m scales as 1/K1.
        let k1 = curve_k1.peak_displacement() / s_peak;
        let start = DVector::from_vec(vec![tau_peak.ln(), k1.ln(), (k2 - 1.0f64).ln()]);
        let fitted = bekker_from(&transformed, start)
            .and_then(|(q, limit)| transformed(&q).map(|r| (r.norm_squared(), q, limit)));
        if let Some((cost, q, limit)) = fitted
            && best.as_ref().is_none_or(|(c, _, _)| cost < *c)
        {
            best = Some((cost, q, limit));
        }
    }
    let (_, q, toward_janosi) =
        best.ok_or(FitError::NoConvergence("no starting shape converged"))?;
    let x = DVector::from_vec(vec![q[0].exp(), q[1].exp(), 1.0 + q[2].exp()]);
    let (errors, correlations) = errors_and_correlations(
        &|y: &DVector<f64>| bekker(y[0], y[1], y[2].max(1.0)),
        &x,
        &[0, 1, 2],
    );
    let residuals: Vec<f64> = bekker(x[0], x[1], x[2])
        .ok_or(FitError::NoConvergence("the fitted curve is invalid"))?
        .iter()
        .copied()
        .collect();
    let mut notes = Vec::new();
    if x[2] < 1.0 + 1e-9 {
        notes.push("K2 at its bound 1 (a critically damped curve)".to_owned());
    }
    // However the run stopped (out of iterations, or on the valley's flat floor), a K2 that
    // large is Janosi's limit.
    if toward_janosi || x[2] > JANOSI_LIMIT {
        notes.push(format!(
            "K2 runs off toward infinity (Bekker's curve tends to Janosi's exponential, which these data follow): any larger K2, with K1·K2 held, fits as well; the fit stopped at K2 = {:.3e}",
            x[2]
        ));
    }
    Ok(CurveFit {
        values: x,
        errors,
        correlations,
        residuals,
        notes,
        converged: true,
    })
}

/// Janosi's curve τmax·(1 − e^(−S/K)) for comparison, on q = (ln τmax, ln K) from the
/// largest stress and the displacement where the stress first reaches 63 % of it. Beside a
/// curve with a peak, Janosi's monotone one may run K off toward infinity without
/// converging: it is kept as the comparison, flagged (`converged` false, no standard
/// errors), not the fit's failure.
fn fit_janosi_curve(
    points: &[(f64, f64)],
    (s_peak, tau_peak): (f64, f64),
) -> Result<CurveFit, FitError> {
    let janosi = |tau: f64, k: f64| -> Option<DVector<f64>> {
        let r = DVector::from_iterator(
            points.len(),
            points.iter().map(|&(s, t)| -tau * (-s / k).exp_m1() - t),
        );
        r.iter().all(|v| v.is_finite()).then_some(r)
    };
    let rise = points
        .iter()
        .filter(|p| p.1 >= 0.63 * tau_peak)
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min)
        .max(s_peak * 1e-3);
    let (jq, converged) = match minimise(
        &|q: &DVector<f64>| janosi(q[0].exp(), q[1].exp()),
        DVector::from_vec(vec![tau_peak.ln(), rise.ln()]),
        MAX_ITERATIONS,
    )? {
        Minimum::Converged(q) => (q, true),
        Minimum::Exhausted(q) => (q, false),
    };
    let jx = DVector::from_vec(vec![jq[0].exp(), jq[1].exp()]);
    let jerrors = if converged {
        standard_errors(&|y: &DVector<f64>| janosi(y[0], y[1]), &jx, &[0, 1])
    } else {
        vec![None, None]
    };
    let jresiduals: Vec<f64> = janosi(jx[0], jx[1])
        .ok_or(FitError::NoConvergence(
            "the fitted Janosi curve is invalid",
        ))?
        .iter()
        .copied()
        .collect();
    Ok(CurveFit {
        values: jx,
        errors: jerrors,
        correlations: Vec::new(),
        residuals: jresiduals,
        notes: Vec::new(),
        converged,
    })
}

fn quality(measured: &[f64], residuals: Vec<f64>, notes: Vec<String>) -> FitQuality {
    // In units of the largest reading, so that readings near 1e300 do not overflow their
    // squares and readings near 1e-300 do not underflow them.
    let scale = measured
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let count = measured.len().max(1) as f64;
    let mean = measured.iter().map(|m| m / scale).sum::<f64>() / count;
    let sst: f64 = measured.iter().map(|m| (m / scale - mean).powi(2)).sum();
    let ssr: f64 = residuals.iter().map(|r| (r / scale).powi(2)).sum();
    FitQuality {
        r_squared: if sst > 0.0 { 1.0 - ssr / sst } else { 1.0 },
        rms: (ssr / count).sqrt() * scale,
        residuals,
        notes,
        correlations: Vec::new(),
        converged: true,
    }
}

/// Least squares of `design`·x ≈ `target` by SVD; refuses a rank-deficient design. The
/// columns and the target are first scaled to a largest entry of 1 (nalgebra's SVD loses its
/// way on entries near the ends of f64's range), and the solution scaled back.
fn least_squares(design: &DMatrix<f64>, target: &DVector<f64>) -> Result<DVector<f64>, FitError> {
    let ill = || FitError::IllPosed("the measurements do not vary enough");
    let largest_of =
        |values: &mut dyn Iterator<Item = f64>| values.fold(0.0f64, |m, v| m.max(v.abs()));
    let column_scales: Vec<f64> = design
        .column_iter()
        .map(|c| largest_of(&mut c.iter().copied()))
        .collect();
    let target_scale = largest_of(&mut target.iter().copied());
    if design.iter().chain(target.iter()).any(|v| !v.is_finite()) || column_scales.contains(&0.0) {
        return Err(ill());
    }
    let target_scale = if target_scale > 0.0 {
        target_scale
    } else {
        1.0
    };
    let mut scaled = design.clone();
    for (j, mut column) in scaled.column_iter_mut().enumerate() {
        column /= column_scales[j];
    }
    let svd = scaled.svd(true, true);
    let largest = svd.singular_values.max();
    if !largest.is_finite() || largest <= 0.0 || svd.rank(largest * 1e-12) < design.ncols() {
        return Err(ill());
    }
    let y = svd
        .solve(&(target / target_scale), largest * 1e-12)
        .map_err(|_| FitError::IllPosed("the least-squares system is singular"))?;
    let x = DVector::from_iterator(
        y.len(),
        y.iter()
            .zip(&column_scales)
            .map(|(v, s)| v * target_scale / s),
    );
    if x.iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(ill())
    }
}

/// The Jacobian of `residuals` at `x` by central differences.
fn jacobian(
    residuals: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    x: &DVector<f64>,
    r: &DVector<f64>,
) -> Option<DMatrix<f64>> {
    let mut jac = DMatrix::zeros(r.len(), x.len());
    for j in 0..x.len() {
        let h = 1e-6 * x[j].abs().max(1e-6);
        let mut plus = x.clone();
        let mut minus = x.clone();
        plus[j] += h;
        minus[j] -= h;
        let (rp, rm) = (residuals(&plus)?, residuals(&minus)?);
        jac.set_column(j, &((rp - rm) / (2.0 * h)));
    }
    Some(jac)
}

/// Bekker's curve fitted from `start` in q = (ln τ_peak, ln K1, ln(K2 − 1)), and whether
/// the fit ran off toward Janosi's limit; `None` where this start does not converge. On data
/// without a peak the best Bekker curve is a limit, not a point: K2 → 1 (the critically
/// damped curve), which is finished with K2 held at 1 (q₂ = −∞), or K2 → ∞ with K1·K2 fixed
/// (Janosi's exponential), where the fit is kept where its iterations stopped and said to
/// be ill-determined.
fn bekker_from(
    transformed: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    start: DVector<f64>,
) -> Option<(DVector<f64>, bool)> {
    match minimise(transformed, start, MAX_ITERATIONS).ok()? {
        Minimum::Converged(q) => Some((q, false)),
        Minimum::Exhausted(q) if q[2].exp() < 1e-9 => {
            let at_bound = |p: &DVector<f64>| {
                transformed(&DVector::from_vec(vec![p[0], p[1], f64::NEG_INFINITY]))
            };
            let p = levenberg_marquardt(&at_bound, DVector::from_vec(vec![q[0], q[1]])).ok()?;
            Some((
                DVector::from_vec(vec![p[0], p[1], f64::NEG_INFINITY]),
                false,
            ))
        }
        Minimum::Exhausted(q) if q[2].exp() > JANOSI_LIMIT => Some((q, true)),
        Minimum::Exhausted(_) => None,
    }
}

/// A K2 beyond which an unfinished Bekker fit is taken to run toward Janosi's limit.
const JANOSI_LIMIT: f64 = 1e3;

/// The most iterations of a fit; one that still improves then has not converged.
const MAX_ITERATIONS: usize = 500;

/// A fit has converged when its cost fell by less than a relative 1e-12 over this many
/// iterations: along a valley toward a limit, its minimum to that precision.
const FLAT: usize = 50;

/// The error of a fit whose iterations ran out with its cost still falling.
const EXHAUSTED: FitError =
    FitError::NoConvergence("the cost still fell after the fit's 500 iterations");

/// Minimises ‖r(x)‖² by Levenberg-Marquardt with Marquardt's diagonal scaling: the minimum,
/// or [`EXHAUSTED`] when [`MAX_ITERATIONS`] did not reach it.
fn levenberg_marquardt(
    residuals: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    start: DVector<f64>,
) -> Result<DVector<f64>, FitError> {
    match minimise(residuals, start, MAX_ITERATIONS)? {
        Minimum::Converged(x) => Ok(x),
        Minimum::Exhausted(_) => Err(EXHAUSTED),
    }
}

/// Where Levenberg-Marquardt stopped.
#[derive(Debug, Clone, PartialEq)]
enum Minimum {
    /// A step no longer lowers the cost by more than rounding.
    Converged(DVector<f64>),
    /// The iterations ran out with the cost still falling: the last iterate.
    Exhausted(DVector<f64>),
}

/// Levenberg-Marquardt in at most `iterations` iterations.
fn minimise(
    residuals: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    start: DVector<f64>,
    iterations: usize,
) -> Result<Minimum, FitError> {
    let mut x = start;
    let mut r = residuals(&x).ok_or(FitError::NoConvergence("the starting point is invalid"))?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    // The cost FLAT iterations ago: a valley that runs off toward a limit (Bekker's K2 → ∞
    // on data that follow Janosi's curve) lowers the cost by ever less without a minimum.
    let mut before = cost;
    for iteration in 0..iterations {
        if cost == 0.0 {
            return Ok(Minimum::Converged(x));
        }
        if iteration.is_multiple_of(FLAT) && iteration > 0 {
            if before - cost <= 1e-12 * before {
                return Ok(Minimum::Converged(x));
            }
            before = cost;
        }
        let Some(jac) = jacobian(residuals, &x, &r) else {
            return Err(FitError::NoConvergence("the Jacobian is not finite"));
        };
        let mut improved = false;
        for _ in 0..30 {
            let Some(step) = damped_step(&jac, &r, lambda) else {
                lambda *= 10.0;
                continue;
            };
            let trial = &x + &step;
            match residuals(&trial) {
                Some(rt) if rt.norm_squared() < cost => {
                    let small = step.norm() <= 1e-15 * (x.norm() + 1e-15);
                    x = trial;
                    r = rt;
                    let previous = cost;
                    cost = r.norm_squared();
                    lambda = (lambda / 10.0).max(1e-15);
                    improved = true;
                    if small || previous - cost <= 1e-30 + 1e-16 * previous {
                        return Ok(Minimum::Converged(x));
                    }
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        if !improved {
            // No step lowers the cost: a minimum to working precision.
            return Ok(Minimum::Converged(x));
        }
    }
    Ok(Minimum::Exhausted(x))
}

/// The step δ minimising ‖J δ + r‖² + λ ‖D δ‖², D² = diag(JᵀJ) (Marquardt's scaling), as the
/// least-squares solution of [J; √λ D] δ = [−r; 0] by the QR factors of that matrix
/// (Householder's, backward stable): the normal
/// equations (JᵀJ + λ D²) δ = −Jᵀr would square J's condition number, which the fits' moduli
/// (kc beside n, K1 beside K2) make large. `None` where R is singular or the step not finite.
fn damped_step(jac: &DMatrix<f64>, r: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    let (m, p) = jac.shape();
    let mut stacked = DMatrix::zeros(m + p, p);
    stacked.view_mut((0, 0), (m, p)).copy_from(jac);
    for j in 0..p {
        let scale = jac.column(j).norm().max(1e-150);
        stacked[(m + j, j)] = lambda.sqrt() * scale;
    }
    let mut rhs = DVector::zeros(m + p);
    rhs.rows_mut(0, m).copy_from(&(-r));
    let qr = stacked.qr();
    let step = qr.r().solve_upper_triangular(&(qr.q().transpose() * rhs))?;
    step.iter().all(|v| v.is_finite()).then_some(step)
}

/// Standard errors of the parameters `free` of a fit at `x`: √diag(σ²·(JᵀJ)⁻¹) with
/// σ² = SSR/(m − p); `None` where there are no degrees of freedom or JᵀJ is singular.
fn standard_errors(
    residuals: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    x: &DVector<f64>,
    free: &[usize],
) -> Vec<Option<f64>> {
    errors_and_correlations(residuals, x, free).0
}

/// The standard errors of the parameters `free` (the others held) and the correlations of
/// each pair of them (by index), from σ²·(JᵀJ)⁻¹.
#[allow(clippy::type_complexity)]
fn errors_and_correlations(
    residuals: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    x: &DVector<f64>,
    free: &[usize],
) -> (Vec<Option<f64>>, Vec<(usize, usize, f64)>) {
    let mut errors = vec![None; x.len()];
    let mut correlations = Vec::new();
    let Some(r) = residuals(x) else {
        return (errors, correlations);
    };
    let dof = r.len().saturating_sub(free.len());
    if dof == 0 {
        return (errors, correlations);
    }
    let Some(full) = jacobian(residuals, x, &r) else {
        return (errors, correlations);
    };
    let jac = full.select_columns(free);
    let Some(inverse) = (jac.transpose() * &jac).try_inverse() else {
        return (errors, correlations);
    };
    let sigma2 = r.norm_squared() / dof as f64;
    for (k, &i) in free.iter().enumerate() {
        let variance = sigma2 * inverse[(k, k)];
        if variance.is_finite() && variance >= 0.0 {
            errors[i] = Some(variance.sqrt());
        }
        for (m, &j) in free.iter().enumerate().take(k) {
            let rho = inverse[(k, m)] / (inverse[(k, k)] * inverse[(m, m)]).sqrt();
            if rho.is_finite() {
                correlations.push((j, i, rho.clamp(-1.0, 1.0)));
            }
        }
    }
    (errors, correlations)
}

/// Index pairs of `correlations` named by `names`.
fn named(
    correlations: Vec<(usize, usize, f64)>,
    names: &[&'static str],
) -> Vec<(&'static str, &'static str, f64)> {
    correlations
        .into_iter()
        .map(|(i, j, rho)| (names[i], names[j], rho))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley as residuals (10·(x1 − x0²), 1 − x0): its minimum is (1, 1) with
    /// a zero cost, reached from Rosenbrock's start (−1.2, 1) along a curved valley.
    fn rosenbrock(x: &DVector<f64>) -> Option<DVector<f64>> {
        Some(DVector::from_vec(vec![
            10.0 * (x[1] - x[0] * x[0]),
            1.0 - x[0],
        ]))
    }

    /// A fit that has not converged when its iterations run out says so (a main fit's error),
    /// not the last iterate as the minimum (which the fit once returned).
    #[test]
    fn running_out_of_iterations_is_not_a_minimum() {
        let start = DVector::from_vec(vec![-1.2, 1.0]);
        assert!(matches!(
            minimise(&rosenbrock, start.clone(), 3),
            Ok(Minimum::Exhausted(_))
        ));
        let Ok(Minimum::Converged(x)) = minimise(&rosenbrock, start, MAX_ITERATIONS) else {
            panic!("Rosenbrock's valley is not reached");
        };
        assert!(
            (x[0] - 1.0).abs() < 1e-9 && (x[1] - 1.0).abs() < 1e-9,
            "{x}"
        );
    }

    /// The damped step is the least-squares solution of the stacked system: with λ → 0 and
    /// a J of condition number 10^8 it is the Gauss-Newton step −J⁺r to ~1e-8 relative,
    /// where the normal equations (condition 10^16) lose every digit. Here J = [[1, 1],
    /// [1, 1 + 1e-8]] and r = −J·(2, 3), so the step is (2, 3) exactly.
    #[test]
    fn the_damped_step_keeps_the_jacobians_conditioning() {
        let jac = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-8]);
        let r = -(&jac * DVector::from_vec(vec![2.0, 3.0]));
        let step = damped_step(&jac, &r, 1e-30).unwrap();
        assert!(
            (step[0] - 2.0).abs() < 1e-6 && (step[1] - 3.0).abs() < 1e-6,
            "{step}"
        );
        let normal = (jac.transpose() * &jac)
            .lu()
            .solve(&(-(jac.transpose() * &r)));
        let off = normal.map_or(f64::INFINITY, |s| {
            (s[0] - 2.0).abs().max((s[1] - 3.0).abs())
        });
        assert!(
            off > 1e-3,
            "the normal equations gave {off}: the case is not ill-conditioned enough"
        );
    }
}
