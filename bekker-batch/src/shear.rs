//! Bekker's shear curves (eq. 2 to 10) over lanes: the curves of many K1 and K2, and their
//! factors at one operating point, by `bekker-shear`'s own formulas (`ShearCurve::new_with`
//! and `ShearCurve::factors_with`) with this crate's elementary functions in place of std's.

use bekker_shear::{Elementary, ShearCurve};

use crate::BatchError;
use crate::isa::{Isa, Kernel, dispatch};
use crate::math::{exp_one, expm1_one, log1p_one};

/// This crate's exp, e^x − 1 and ln(1 + x) (within 2 ulp, `tests/math.rs`), in the build
/// `FMA`.
struct Fast<const FMA: bool>;

impl<const FMA: bool> Elementary for Fast<FMA> {
    #[inline(always)]
    fn exp(x: f64) -> f64 {
        exp_one::<FMA>(x)
    }

    #[inline(always)]
    fn exp_m1(x: f64) -> f64 {
        expm1_one::<FMA>(x)
    }

    #[inline(always)]
    fn ln_1p(x: f64) -> f64 {
        log1p_one::<FMA>(x)
    }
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
    if k2.len() != k1.len() {
        return Err(BatchError::Length {
            field: "soil.k2",
            len: k2.len(),
            lanes: k1.len(),
        });
    }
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
    if let Some(&(field, value, _, allowed)) = checks.iter().find(|c| !c.2) {
        return Err(BatchError::Shared {
            field,
            value,
            allowed,
        });
    }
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
