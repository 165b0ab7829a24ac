//! Janosi's conversion of Bevameter values to a WES cone index (eq. 25).

use bekker_shear::{Elementary, StdMath};
use bekker_soil::Bevameter;

use crate::error::{WesError, check_min, finite};

/// The depth span of the cone's reading, 1.5 in, fixed by the conversion.
const SPAN: f64 = 1.5;

/// The WES cone index (psi) of a soil with Bevameter values `bevameter` at depth `depth` ≥ 0
/// (in), by Janosi's conversion (eq. 25):
///
/// CI = 1.625·[kc/(n+1)·((z+1.5)^(n+1) − z^(n+1))
///      + 0.517·kφ·((z+1.5)^(n+2)/((n+1)(n+2)) + z^(n+2)/(n+2) − (z+1.5)·z^(n+1)/(n+1))].
///
/// The first bracket is ∫ ζ^n dζ and the second ∫∫ t^n dt dζ over the 1.5 in span below z;
/// both are evaluated in forms that keep their digits when z is much larger than 1.5 in.
/// Defined in inches and psi only.
///
/// ```
/// use bekker_soil::Bevameter;
/// use bekker_wes::cone_index;
/// let ci = cone_index(&Bevameter::new(20.0, 3.0, 0.9)?, 1.0)?;
/// assert!((ci - 84.5163475685902).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn cone_index(bevameter: &Bevameter, depth: f64) -> Result<f64, WesError> {
    ConeTerms::new(bevameter.n(), depth)?.cone_index(bevameter.kc(), bevameter.kphi())
}

/// The part of Janosi's conversion (eq. 25) that depends on n and the depth z only: the two
/// integrals ∫ ζ^n dζ and ∫∫ t^n dt dζ over the 1.5 in span below z, which the cone index
/// weighs by kc and 0.517·kφ. A caller that evaluates many soils of one n and depth (a sweep
/// over kc and kφ, the samples of a risk analysis that keep n) computes them once;
/// [`cone_index`] is `ConeTerms::new(n, z)?.cone_index(kc, kφ)`.
///
/// ```
/// use bekker_wes::{ConeTerms, cone_index};
/// use bekker_soil::Bevameter;
/// let terms = ConeTerms::new(0.9, 1.0)?;
/// let direct = cone_index(&Bevameter::new(20.0, 3.0, 0.9)?, 1.0)?;
/// assert_eq!(terms.cone_index(20.0, 3.0)?, direct);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeTerms {
    n: f64,
    depth: f64,
    /// ∫ ζ^n dζ over [z, z + 1.5], in^(n+1).
    single: f64,
    /// ∫∫ t^n dt dζ over the same span, in^(n+2).
    double: f64,
}

impl ConeTerms {
    /// The integrals for an exponent `n` > 0 (finite; a validated [`Bevameter`]'s n) and a
    /// depth `depth` ≥ 0 (in); the error names the depth when it is out of range, and the
    /// cone index when an integral overflows.
    pub fn new(n: f64, depth: f64) -> Result<ConeTerms, WesError> {
        ConeDepth::new(depth)?.terms(n)
    }

    /// The n these terms were computed for.
    pub fn n(&self) -> f64 {
        self.n
    }

    /// The depth z (in) these terms were computed for.
    pub fn depth(&self) -> f64 {
        self.depth
    }

    /// The cone index (psi) of a soil with these terms' n and depth and the moduli `kc`
    /// (lb/in^(n+1)) and `kphi` (lb/in^(n+2)), both ≥ 0: 1.625·(kc·∫ζ^n + 0.517·kφ·∫∫t^n).
    /// The error names the cone index when it overflows.
    pub fn cone_index(&self, kc: f64, kphi: f64) -> Result<f64, WesError> {
        finite("cone_index", self.cone_index_unchecked(kc, kphi))
    }

    /// [`ConeTerms::cone_index`] without its check: the kernel of batch evaluations, which
    /// check their lanes' finiteness together (the result may be infinite).
    #[inline]
    pub fn cone_index_unchecked(&self, kc: f64, kphi: f64) -> f64 {
        ConeTerms::index_of([self.single, self.double], kc, kphi)
    }

    /// 1.625·(kc·∫ζ^n + 0.517·kφ·∫∫t^n) of the `integrals` [∫ζ^n, ∫∫t^n] (in^(n+1), in^(n+2)),
    /// unchecked: the weighing of [`ConeTerms::cone_index_unchecked`], for a batch kernel
    /// that computes the integrals of its lanes itself
    /// ([`ConeDepth::closed_integrals`]).
    #[inline(always)]
    pub fn index_of([single, double]: [f64; 2], kc: f64, kphi: f64) -> f64 {
        1.625 * (kc * single + 0.517 * kphi * double)
    }
}

/// What Janosi's conversion takes from the depth z alone (its logarithms), for a caller that
/// computes the cone index's integrals for many n at one depth: `ConeDepth::new(z)?.terms(n)`
/// is `ConeTerms::new(n, z)`, to the bit.
///
/// ```
/// use bekker_wes::{ConeDepth, ConeTerms};
/// let depth = ConeDepth::new(1.0)?;
/// assert_eq!(depth.terms(0.9)?, ConeTerms::new(0.9, 1.0)?);
/// assert!(ConeDepth::new(-1.0).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeDepth {
    /// z, in.
    z: f64,
    /// ln z and ln(1 + t) with t = 1.5/z (unused at z = 0).
    log_z: f64,
    log_1p_t: f64,
}

impl ConeDepth {
    /// The depth `depth` ≥ 0 (in); the error names it when it is out of range.
    pub fn new(depth: f64) -> Result<ConeDepth, WesError> {
        let z = check_min("cone_depth", depth, 0.0, false, "[0, inf) in")?;
        let (log_z, log_1p_t) = if z == 0.0 {
            (f64::NAN, f64::NAN)
        } else {
            (z.ln(), (SPAN / z).ln_1p())
        };
        Ok(ConeDepth { z, log_z, log_1p_t })
    }

    /// The depth z, in.
    pub fn depth(&self) -> f64 {
        self.z
    }

    /// The cone index's integrals at this depth for an exponent `n` > 0 (finite); the error
    /// names the cone index when an integral overflows.
    pub fn terms(&self, n: f64) -> Result<ConeTerms, WesError> {
        self.terms_with::<StdMath>(n)
    }

    /// [`ConeDepth::terms`] computed with the elementary functions `M` (a batch kernel's,
    /// within 2 ulp of the exact values); the same formulas.
    #[inline(always)]
    pub fn terms_with<M: Elementary>(&self, n: f64) -> Result<ConeTerms, WesError> {
        let z = self.z;
        let [single, double] = if self.closed_form() {
            self.closed_integrals::<M>(n)
        } else if z == 0.0 {
            // ∫₀^1.5 ζ^n dζ and ∫₀^1.5 ζ^(n+1)/(n+1) dζ.
            [
                SPAN.powf(n + 1.0) / (n + 1.0),
                SPAN.powf(n + 2.0) / ((n + 1.0) * (n + 2.0)),
            ]
        } else {
            let t = SPAN / z;
            let (log_z, log_1p_t) = (self.log_z, self.log_1p_t);
            [
                M::exp((n + 1.0) * log_z) * M::exp_m1((n + 1.0) * log_1p_t) / (n + 1.0),
                M::exp((n + 2.0) * log_z) * binomial_series(n + 2.0, t) / ((n + 1.0) * (n + 2.0)),
            ]
        };
        Ok(ConeTerms {
            n,
            depth: z,
            single: finite("cone_index", single)?,
            double: finite("cone_index", double)?,
        })
    }

    /// Whether the integrals take [`ConeDepth::closed_integrals`]' form: a depth z > 0 with
    /// t = 1.5/z ≥ 1/4 (z ≤ 6 in), where (1 + t)^m − 1 − m·t does not cancel. Deeper readings
    /// sum that tail's binomial series instead, and z = 0 takes the span's powers.
    pub fn closed_form(&self) -> bool {
        self.z > 0.0 && SPAN / self.z >= 0.25
    }

    /// ∫ ζ^n dζ and ∫∫ t^n dt dζ over the span at a depth where [`ConeDepth::closed_form`]
    /// holds, unchecked (an integral may overflow): with t = 1.5/z, ∫ ζ^n =
    /// z^(n+1)·((1+t)^(n+1) − 1)/(n+1) and ∫∫ t^n = z^(n+2)·((1+t)^(n+2) − 1 − (n+2)·t)/((n+1)(n+2)),
    /// each power from the depth's logarithms. Every exponential's argument is at most
    /// (n + 2)·[`ConeDepth::largest_log`] in magnitude.
    #[inline(always)]
    pub fn closed_integrals<M: Elementary>(&self, n: f64) -> [f64; 2] {
        let t = SPAN / self.z;
        let (log_z, log_1p_t) = (self.log_z, self.log_1p_t);
        [
            M::exp((n + 1.0) * log_z) * M::exp_m1((n + 1.0) * log_1p_t) / (n + 1.0),
            M::exp((n + 2.0) * log_z) * (M::exp_m1((n + 2.0) * log_1p_t) - (n + 2.0) * t)
                / ((n + 1.0) * (n + 2.0)),
        ]
    }

    /// The larger of |ln z| and ln(1 + 1.5/z) (NaN at z = 0).
    pub fn largest_log(&self) -> f64 {
        self.log_z.abs().max(self.log_1p_t)
    }
}

/// (1 + t)^m − 1 − m·t for 0 < t < 1/4 by its binomial series, where the direct form
/// cancels.
fn binomial_series(m: f64, t: f64) -> f64 {
    // Σ_{k≥2} C(m, k)·t^k with C(m, k) = C(m, k−1)·(m − k + 1)/k.
    let mut coefficient = m * (m - 1.0) / 2.0;
    let mut power = t * t;
    let mut sum = 0.0;
    for k in 2..200u32 {
        let term = coefficient * power;
        sum += term;
        if term.abs() <= 1e-18 * sum.abs() {
            break;
        }
        let next = f64::from(k + 1);
        coefficient *= (m - f64::from(k)) / next;
        power *= t;
    }
    sum
}
