//! A checked wrapper around the `quadrature` crate, and the numerical slip integral that
//! cross-checks the closed form.

use std::cell::Cell;

use crate::curve::ShearCurve;
use crate::error::{QuadratureError, ShearError};
use crate::slip::Slip;

/// The result of a numerical integration that met its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integral {
    /// The integral's value.
    pub value: f64,
    /// The integrator's estimate of the absolute error (≤ the tolerance asked for).
    pub error_estimate: f64,
    /// How many times the integrand was called.
    pub evaluations: u32,
}

/// Integrates an analytic function over the finite interval [a, b] by the double exponential
/// (tanh-sinh) rule of the `quadrature` crate, to an absolute `tolerance` > 0.
///
/// Unlike the bare crate, which always returns a number, this fails when the error estimate
/// stays above the tolerance or when the integrand returns NaN or an infinity anywhere it is
/// evaluated (the ends included), so the integrand must be finite on all of [a, b].
///
/// ```
/// use bekker_shear::integrate;
/// let result = integrate(|x| x * x, 0.0, 3.0, 1e-12)?;
/// assert!((result.value - 9.0).abs() <= 1e-12);
/// assert!(integrate(|x| x * x, 0.0, 3.0, 0.0).is_err());
/// # Ok::<(), bekker_shear::QuadratureError>(())
/// ```
pub fn integrate<F: Fn(f64) -> f64>(
    f: F,
    a: f64,
    b: f64,
    tolerance: f64,
) -> Result<Integral, QuadratureError> {
    if !(a.is_finite() && b.is_finite() && a <= b) {
        return Err(QuadratureError::Interval { a, b });
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(QuadratureError::Tolerance(tolerance));
    }
    if a == b {
        return Ok(Integral {
            value: 0.0,
            error_estimate: 0.0,
            evaluations: 0,
        });
    }
    // The bare rule can pass over a NaN from the integrand, so watch every value.
    let non_finite = Cell::new(false);
    let watched = |x: f64| {
        let y = f(x);
        if !y.is_finite() {
            non_finite.set(true);
        }
        y
    };
    let out = quadrature::double_exponential::integrate(watched, a, b, tolerance);
    if non_finite.get() || !(out.integral.is_finite() && out.error_estimate.is_finite()) {
        return Err(QuadratureError::NotFinite { a, b });
    }
    if out.error_estimate > tolerance {
        return Err(QuadratureError::NotConverged {
            a,
            b,
            estimate: out.error_estimate,
            tolerance,
            evaluations: out.num_function_evaluations,
        });
    }
    Ok(Integral {
        value: out.integral,
        error_estimate: out.error_estimate,
        evaluations: out.num_function_evaluations,
    })
}

/// Integrates over consecutive pieces [p0, p1], [p1, p2], … and sums the results; the error
/// estimates add up too. `points` must be finite and non-decreasing; each piece gets
/// `tolerance / pieces`.
pub fn integrate_pieces<F: Fn(f64) -> f64>(
    f: F,
    points: &[f64],
    tolerance: f64,
) -> Result<Integral, QuadratureError> {
    let pieces = points.len().saturating_sub(1).max(1);
    let per_piece = tolerance / pieces as f64;
    let mut total = Integral {
        value: 0.0,
        error_estimate: 0.0,
        evaluations: 0,
    };
    for pair in points.windows(2) {
        let part = integrate(&f, pair[0], pair[1], per_piece)?;
        total.value += part.value;
        total.error_estimate += part.error_estimate;
        total.evaluations += part.evaluations;
    }
    Ok(total)
}

impl ShearCurve {
    /// The tractive effort per unit area (1/l)·∫₀ˡ τ(i·x) dx by numerical quadrature, to a
    /// relative tolerance `relative_tolerance` > 0. It exists to cross-check
    /// [`ShearCurve::tractive_effort`]; the closed form is faster and more accurate.
    ///
    /// The interval is split at the peak's position S_ref/i and at doublings of it, so that
    /// every piece is smooth on its own scale.
    ///
    /// ```
    /// use bekker_shear::{ShearCurve, Slip};
    /// let curve = ShearCurve::new(0.3, 2.0)?;
    /// let slip = Slip::new(0.2)?;
    /// let numeric = curve.tractive_effort_by_quadrature(3.0, slip, 25.0, 1e-12)?;
    /// let closed = curve.tractive_effort(3.0, slip, 25.0)?;
    /// assert!((numeric.value - closed).abs() <= 1e-11 * closed);
    /// # Ok::<(), bekker_shear::ShearError>(())
    /// ```
    pub fn tractive_effort_by_quadrature(
        &self,
        tau_max: f64,
        slip: Slip,
        length: f64,
        relative_tolerance: f64,
    ) -> Result<Integral, ShearError> {
        // Validate every input through the closed form's own checks.
        self.tractive_effort(tau_max, slip, length)?;
        if !(relative_tolerance.is_finite() && relative_tolerance > 0.0) {
            return Err(QuadratureError::Tolerance(relative_tolerance).into());
        }
        if slip.get() == 0.0 || tau_max == 0.0 {
            return Ok(Integral {
                value: 0.0,
                error_estimate: 0.0,
                evaluations: 0,
            });
        }
        let points = split_points(self.reference_displacement() / slip.get(), length);
        let force = |x: f64| self.normalized(slip.get() * x).unwrap_or(f64::NAN);
        // A first pass fixes the integral's magnitude, a second one meets the relative
        // tolerance on it.
        let rough = integrate_pieces(force, &points, 1e-6 * length)?;
        let target = (relative_tolerance * rough.value.abs()).max(f64::MIN_POSITIVE);
        let fine = integrate_pieces(force, &points, target)?;
        let scale = tau_max / length;
        Ok(Integral {
            value: fine.value * scale,
            error_estimate: fine.error_estimate * scale,
            evaluations: rough.evaluations + fine.evaluations,
        })
    }
}

/// 0, x_peak/8, …, x_peak, 2·x_peak, 4·x_peak, … up to `length`.
fn split_points(x_peak: f64, length: f64) -> Vec<f64> {
    let mut points = vec![0.0];
    let mut x = x_peak / 8.0;
    while x < length && points.len() < 80 {
        points.push(x);
        x *= 2.0;
    }
    points.push(length);
    points
}
