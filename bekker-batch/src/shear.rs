//! Bekker's shear curves (eq. 2 to 10) over lanes: the curves of many K1 and K2, and their
//! factors at one operating point, by `bekker-shear`'s own formulas (`ShearCurve::new_with`
//! and `ShearCurve::factors_with`) with this crate's elementary functions in place of std's.

use bekker_shear::{Elementary, K2_MAX, PeakRule, ShearCurve, lane};

use crate::BatchError;
use crate::isa::{Isa, Kernel, dispatch};
use crate::math::{EXP_FAST, exp_fast, exp_one, expm1_fast, expm1_one, log1p_fast, log1p_one};

/// An [`Elementary`] of this crate's functions in the build `FMA`: `$exp`, `$expm1` and
/// `$log1p`, each `#[inline(always)]` so that it is compiled into the kernel that calls it.
macro_rules! elementary {
    ($(#[$doc:meta])* $name:ident: $exp:ident, $expm1:ident, $log1p:ident) => {
        $(#[$doc])*
        pub(crate) struct $name<const FMA: bool>;

        impl<const FMA: bool> Elementary for $name<FMA> {
            #[inline(always)]
            fn exp(x: f64) -> f64 {
                $exp::<FMA>(x)
            }

            #[inline(always)]
            fn exp_m1(x: f64) -> f64 {
                $expm1::<FMA>(x)
            }

            #[inline(always)]
            fn ln_1p(x: f64) -> f64 {
                $log1p::<FMA>(x)
            }
        }
    };
}

elementary! {
    /// This crate's exp, e^x − 1 and ln(1 + x) (within 2 ulp, `tests/math.rs`), in the build
    /// `FMA`.
    Fast: exp_one, expm1_one, log1p_one
}

elementary! {
    /// This crate's exp, e^x − 1 and ln(1 + x) in their fast ranges alone, branch-free, so
    /// that a loop of the curve's formulas vectorises: [`Fast`]'s bits wherever every
    /// argument lies in those ranges (which [`lane_factors`] makes sure of before it takes a
    /// lane's values).
    Poly: exp_fast, expm1_fast, log1p_fast
}

/// The shear curve of each lane of `k1` (1/in) and `k2` (dimensionless), with the analytic
/// peak, into `out` (cleared first): what `ShearCurve::new` gives, to a few ulps, or None
/// where it refuses the lane (K1 or K2 out of range, a peak displacement that overflows).
/// The slices must have the same length.
///
/// ```
/// use bekker_batch::{Isa, shear_curves};
/// let mut curves = Vec::new();
/// shear_curves(Isa::best(), &[0.3, 0.3], &[2.0, 0.5], &mut curves)?;
/// // S_m = ln(2 + √3)/(0.3·√3) in for the spreadsheet's soil; K2 < 1 is refused.
/// let peak = curves[0].expect("a curve").peak_displacement();
/// assert!((peak - 2.534486654336488).abs() < 1e-12 && curves[1].is_none());
/// # Ok::<(), bekker_batch::BatchError>(())
/// ```
pub fn shear_curves(
    isa: Isa,
    k1: &[f64],
    k2: &[f64],
    out: &mut Vec<Option<ShearCurve>>,
) -> Result<(), BatchError> {
    check_lengths(k1, k2)?;
    out.clear();
    dispatch(isa, Curves { k1, k2, out });
    Ok(())
}

struct Curves<'a> {
    k1: &'a [f64],
    k2: &'a [f64],
    out: &'a mut Vec<Option<ShearCurve>>,
}

impl Kernel for Curves<'_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        // Plain loops over indices: an iterator adapter's closure would be compiled outside
        // the AVX2 + FMA function (and its fused multiply-adds made library calls).
        let (k1, k2) = (self.k1, &self.k2[..self.k1.len()]);
        self.out.reserve(k1.len());
        for i in 0..k1.len() {
            self.out
                .push(ShearCurve::new_with::<Fast<FMA>>(k1[i], k2[i]).ok());
        }
    }
}

/// τ/τmax at S = i·x and its mean over the contact (`ShearCurve::factors`, to a few ulps) for
/// each of `curves`, at slip `slip` in [0, 1], x in [0, `length`] and a contact length
/// `length` > 0 (in), into `force` and `mean` (resized to the curves).
///
/// ```
/// use bekker_batch::{Isa, shear_curves, shear_factors};
/// let mut curves = Vec::new();
/// shear_curves(Isa::best(), &[0.3], &[2.0], &mut curves)?;
/// let curves: Vec<_> = curves.into_iter().flatten().collect();
/// let (mut force, mut mean) = (Vec::new(), Vec::new());
/// shear_factors(Isa::best(), &curves, [0.2, 9.0, 25.0], &mut force, &mut mean)?;
/// let [f, m] = curves[0].factors(0.2, 9.0, 25.0);
/// assert!((force[0] - f).abs() < 1e-14 && (mean[0] - m).abs() < 1e-14);
/// # Ok::<(), bekker_batch::BatchError>(())
/// ```
pub fn shear_factors(
    isa: Isa,
    curves: &[ShearCurve],
    [slip, x, length]: [f64; 3],
    force: &mut Vec<f64>,
    mean: &mut Vec<f64>,
) -> Result<(), BatchError> {
    check_at([slip, x, length])?;
    dispatch(
        isa,
        Factors {
            curves,
            at: [slip, x, length],
            force,
            mean,
        },
    );
    Ok(())
}

struct Factors<'a> {
    curves: &'a [ShearCurve],
    at: [f64; 3],
    force: &'a mut Vec<f64>,
    mean: &'a mut Vec<f64>,
}

impl Kernel for Factors<'_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let [slip, x, length] = self.at;
        // Every value is written below: sized, not cleared and filled first.
        let curves = self.curves;
        self.force.resize(curves.len(), 0.0);
        self.mean.resize(curves.len(), 0.0);
        let (force, mean) = (&mut self.force[..], &mut self.mean[..curves.len()]);
        for i in 0..curves.len() {
            [force[i], mean[i]] = curves[i].factors_with::<Fast<FMA>>(slip, x, length);
        }
    }
}

/// Refuses lanes of K2 that are not as many as those of K1.
fn check_lengths(k1: &[f64], k2: &[f64]) -> Result<(), BatchError> {
    if k2.len() == k1.len() {
        return Ok(());
    }
    Err(BatchError::Length {
        field: "soil.k2",
        len: k2.len(),
        lanes: k1.len(),
    })
}

/// Refuses an operating point outside slip in [0, 1], a contact length > 0 (in) and x in
/// [0, length].
fn check_at([slip, x, length]: [f64; 3]) -> Result<(), BatchError> {
    let checks = [
        (
            "operating.slip",
            slip,
            (0.0..=1.0).contains(&slip),
            "[0, 1]",
        ),
        (
            "vehicle.length",
            length,
            length > 0.0 && length.is_finite(),
            "(0, inf) in",
        ),
        (
            "operating.x",
            x,
            (0.0..=length).contains(&x),
            "[0, length] in",
        ),
    ];
    match checks.iter().find(|c| !c.2) {
        Some(&(field, value, _, allowed)) => Err(BatchError::Shared {
            field,
            value,
            allowed,
        }),
        None => Ok(()),
    }
}

/// τ/τmax at S = i·x and its mean over the contact (what [`shear_curves`] and
/// [`shear_factors`] give, to the bit) of the shear curve with the analytic peak of each lane
/// of `k1` (1/in) and `k2` (dimensionless), at slip `slip` in [0, 1], x in [0, `length`] and a
/// contact length `length` > 0 (in), into `force` and `mean` (resized to the lanes); NaN in
/// both where the curve is refused (K1 or K2 out of range, a peak displacement that
/// overflows). The slices must have the same length.
///
/// The lanes are computed without building a curve each: the curve's formulas
/// (`bekker_shear::lane`) in one loop over the lanes, which vectorises, for every lane whose
/// exponentials' arguments lie in the fast range and whose mean is the difference form's (the
/// common case: K2 > 1, (K2 + r)·K1·i·l between 1 and a few hundred); the others (K2 = 1,
/// short contacts, small slips, far tails, refused values) curve by curve as
/// [`shear_curves`] builds them.
///
/// ```
/// use bekker_batch::{Isa, lane_factors};
/// let (mut force, mut mean) = (Vec::new(), Vec::new());
/// lane_factors(Isa::best(), &[0.3, 0.3], &[2.0, 0.5], [0.2, 9.0, 25.0], &mut force, &mut mean)?;
/// let [f, m] = bekker_shear::ShearCurve::new(0.3, 2.0)?.factors(0.2, 9.0, 25.0);
/// assert!((force[0] - f).abs() < 1e-14 && (mean[0] - m).abs() < 1e-14);
/// // K2 < 1 is refused.
/// assert!(force[1].is_nan() && mean[1].is_nan());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn lane_factors(
    isa: Isa,
    k1: &[f64],
    k2: &[f64],
    at: [f64; 3],
    force: &mut Vec<f64>,
    mean: &mut Vec<f64>,
) -> Result<(), BatchError> {
    check_lengths(k1, k2)?;
    check_at(at)?;
    force.resize(k1.len(), 0.0);
    mean.resize(k1.len(), 0.0);
    dispatch(
        isa,
        LaneFactors {
            k1,
            k2,
            at,
            force,
            mean,
        },
    );
    Ok(())
}

struct LaneFactors<'a> {
    k1: &'a [f64],
    k2: &'a [f64],
    at: [f64; 3],
    force: &'a mut [f64],
    mean: &'a mut [f64],
}

impl Kernel for LaneFactors<'_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let [slip, x, length] = self.at;
        let n = self.k1.len();
        let (k1, k2) = (self.k1, &self.k2[..n]);
        let (force, mean) = (&mut self.force[..n], &mut self.mean[..n]);
        for i in 0..n {
            [force[i], mean[i]] = plain_lane::<FMA>(k1[i], k2[i], [slip, x, length]);
        }
        for i in 0..n {
            if force[i].is_nan() {
                let curve = ShearCurve::new_with::<Fast<FMA>>(k1[i], k2[i])
                    .and_then(|c| c.with_peak_rule(PeakRule::Analytic));
                let factors = curve.map(|c| c.factors_with::<Fast<FMA>>(slip, x, length));
                [force[i], mean[i]] = factors.unwrap_or([f64::NAN; 2]);
            }
        }
    }
}

/// One lane's factors by the curve's formulas with [`Poly`], branch-free; NaN where the lane
/// is not one [`plain_lane`] can take (its values are then the curve's, built afresh).
#[inline(always)]
fn plain_lane<const FMA: bool>(k1: f64, k2: f64, [slip, x, length]: [f64; 3]) -> [f64; 2] {
    let [r, alpha, beta] = lane::shape(k2);
    let u_peak = lane::peak::<Poly<FMA>>(k2, r);
    let [h_ref, growth_ref] = lane::h_and_growth::<Poly<FMA>>(r, alpha, u_peak);
    let (u, big_u) = (k1 * slip * x, k1 * slip * length);
    let force = lane::ratio::<Poly<FMA>>(r, alpha, [u_peak, growth_ref], u);
    let [_, _, difference, condition] = lane::difference::<Poly<FMA>>(alpha, beta, r, big_u);
    let mean = difference / big_u / h_ref;
    // The largest exponential's argument is 2r·max(U, u_m) < 2|β|·max(U, u_m) (|α| ≤ 1 ≤
    // |β|, r < |β|, u ≤ U; rounding is monotone), so the bound below keeps every argument
    // inside the fast range.
    let inside = -beta * big_u.max(u_peak) * 2.0 <= EXP_FAST;
    let plain = (k1 > 0.0 && k1 <= f64::MAX)
        & (k2 > 1.0 && k2 <= K2_MAX)
        & inside
        & !lane::takes_series(beta, big_u)
        & (condition <= lane::DIFFERENCE_CONDITION)
        & (u_peak / k1 <= f64::MAX)
        & (h_ref > 0.0 && h_ref <= f64::MAX);
    if plain { [force, mean] } else { [f64::NAN; 2] }
}
