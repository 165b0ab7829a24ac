//! Bekker's aperiodic shear-displacement curve (eq. 2 to 10 of the paper) and its slip integral.

use crate::error::{ShearError, check_range};
use crate::input::ShearInput;
use crate::lane;
use crate::slip::Slip;

/// Largest K2 accepted. Above it the curve's rise is shorter than f64 can resolve against its
/// decay; published soils stay below a few hundred.
pub const K2_MAX: f64 = 1e12;

/// The elementary functions a curve's values are computed with. Every method without
/// `_with` uses [`StdMath`], std's; a caller that evaluates many curves may bring faster ones
/// (the batch kernel's, within 2 ulp of the exact values) and gets the same formulas.
pub trait Elementary {
    /// e^x.
    fn exp(x: f64) -> f64;
    /// e^x − 1, with its digits near x = 0.
    fn exp_m1(x: f64) -> f64;
    /// ln(1 + x), with its digits near x = 0.
    fn ln_1p(x: f64) -> f64;
}

/// std's elementary functions (the platform's libm: within an ulp or so of the exact values
/// on the platforms this project is tested on, though Rust does not specify their
/// precision).
#[derive(Debug, Clone, Copy, Default)]
pub struct StdMath;

impl Elementary for StdMath {
    #[inline]
    fn exp(x: f64) -> f64 {
        x.exp()
    }

    #[inline]
    fn exp_m1(x: f64) -> f64 {
        x.exp_m1()
    }

    #[inline]
    fn ln_1p(x: f64) -> f64 {
        x.ln_1p()
    }
}

/// How the peak y_max that normalises the curve is found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PeakRule {
    /// The analytic peak at S_m (eq. 7). This is the model.
    #[default]
    Analytic,
    /// The largest bracket value on a grid S = 0, step, 2·step, …, as the 1999 spreadsheet
    /// tabulated it (step 0.1 in). It sits slightly below the analytic peak, so normalised
    /// values near S_m can exceed 1 by a few parts in 10^5; use it only to match the
    /// spreadsheet's printed digits.
    Tabulated {
        /// The grid step, in the length unit of S (the spreadsheet's is 0.1 in).
        step: f64,
    },
}

/// Bekker's shear-displacement curve for slippage coefficients K1 and K2.
///
/// The paper's bracket is y(S) = e^(a·S) − e^(b·S) with r = √(K2² − 1), a = (−K2 + r)·K1 and
/// b = (−K2 − r)·K1 (eq. 6). The shear stress is τ(S) = τmax · y(S) / y_max (eq. 10), so only
/// the shape of y matters. Internally the curve is held in the dimensionless displacement
/// u = K1·S and scaled by 1/(2r): h(u) = e^(−K2·u)·sinh(r·u)/r, which is finite, non-zero and
/// continuous at K2 = 1 (the critically damped limit h = u·e^(−u)) and never overflows.
///
/// Invariants, for the analytic peak rule: τ(0) = 0, 0 ≤ τ ≤ τmax, τ = τmax exactly at S_m,
/// τ → 0 as S → ∞.
///
/// ```
/// use bekker_shear::ShearCurve;
/// // The paper's spreadsheet soil: K1 = 0.3 /in, K2 = 2.
/// let curve = ShearCurve::new(0.3, 2.0)?;
/// // S_m = ln(K2 + r) / (K1·r) = ln(2 + √3) / (0.3·√3) = 2.5344866… in.
/// assert!((curve.peak_displacement() - 2.534486654336488).abs() < 1e-12);
/// assert!((curve.normalized(curve.peak_displacement())? - 1.0).abs() < 1e-15);
/// # Ok::<(), bekker_shear::ShearError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearCurve {
    k1: f64,
    k2: f64,
    /// r = √(K2² − 1), computed as √(K2 − 1)·√(K2 + 1) so that it neither overflows nor
    /// loses digits near K2 = 1.
    r: f64,
    /// α = −K2 + r, written as −1/(K2 + r) to avoid cancellation for large K2.
    alpha: f64,
    /// β = −K2 − r.
    beta: f64,
    /// u_m = K1·S_m.
    u_peak: f64,
    /// The rule that chose `u_ref`.
    rule: PeakRule,
    /// The u at which y_max is taken (u_m for the analytic rule).
    u_ref: f64,
    /// h(u_ref), the scaled y_max.
    h_ref: f64,
    /// e^(−2r·u_ref) − 1, the denominator of every [`ShearCurve::normalized_at`] (0 at r = 0,
    /// where it is not used).
    growth_ref: f64,
}

impl ShearCurve {
    /// Builds the curve with the analytic peak.
    ///
    /// `k1` is K1 in 1/length (finite, > 0); `k2` is K2, dimensionless, in [1, 1e12]. K2 < 1
    /// makes the curve oscillate and go negative, so it is refused.
    pub fn new(k1: f64, k2: f64) -> Result<ShearCurve, ShearError> {
        ShearCurve::new_with::<StdMath>(k1, k2)
    }

    /// [`ShearCurve::new`] computed with the elementary functions `M`.
    #[inline(always)]
    pub fn new_with<M: Elementary>(k1: f64, k2: f64) -> Result<ShearCurve, ShearError> {
        let k1 = ShearInput::K1.check(k1)?;
        let k2 = ShearInput::K2.check(k2)?;
        let [r, alpha, beta] = lane::shape(k2);
        let u_peak = lane::peak::<M>(k2, r);
        let mut curve = ShearCurve {
            k1,
            k2,
            r,
            alpha,
            beta,
            u_peak,
            rule: PeakRule::Analytic,
            u_ref: u_peak,
            h_ref: 0.0,
            growth_ref: 0.0,
        };
        [curve.h_ref, curve.growth_ref] = lane::h_and_growth::<M>(r, alpha, u_peak);
        // A K1 so small that the peak's displacement S_m = u/K1 overflows has no curve to
        // speak of (every report would print S_m = inf).
        if !curve.peak_displacement().is_finite() {
            return Err(ShearError::PeakOverflow { k1 });
        }
        Ok(curve)
    }

    /// Returns the same curve normalised by the peak that `rule` finds.
    ///
    /// A tabulated step must be a finite number > 0 in the length unit of S.
    pub fn with_peak_rule(self, rule: PeakRule) -> Result<ShearCurve, ShearError> {
        let u_ref = match rule {
            // The analytic curve already holds h(u_m): the same values, without computing them
            // again.
            PeakRule::Analytic if self.rule == PeakRule::Analytic && self.u_ref == self.u_peak => {
                if !(self.h_ref > 0.0 && self.h_ref.is_finite()) {
                    return Err(ShearError::OutOfRange {
                        field: "peak_step",
                        value: 0.0,
                        allowed: "a step small enough that the tabulated peak is non-zero",
                        unit: "",
                    });
                }
                return Ok(self);
            }
            PeakRule::Analytic => self.u_peak,
            PeakRule::Tabulated { step } => {
                let step =
                    check_range("peak_step", step, 0.0, true, f64::MAX, "(0, inf)", "length")?;
                let s_peak = self.peak_displacement();
                let below = (s_peak / step).floor() * step;
                let above = below + step;
                let (u_below, u_above) = (self.k1 * below, self.k1 * above);
                if below > 0.0 && self.h::<StdMath>(u_below) >= self.h::<StdMath>(u_above) {
                    u_below
                } else {
                    u_above
                }
            }
        };
        let [h_ref, growth_ref] = lane::h_and_growth::<StdMath>(self.r, self.alpha, u_ref);
        if !(h_ref > 0.0 && h_ref.is_finite()) {
            return Err(ShearError::OutOfRange {
                field: "peak_step",
                value: match rule {
                    PeakRule::Tabulated { step } => step,
                    PeakRule::Analytic => 0.0,
                },
                allowed: "a step small enough that the tabulated peak is non-zero",
                unit: "",
            });
        }
        Ok(ShearCurve {
            rule,
            u_ref,
            h_ref,
            growth_ref,
            ..self
        })
    }

    /// The same curve for another K1 (1/length, finite, > 0): equal to
    /// `ShearCurve::new(k1, self.k2())` with this curve's peak rule, computed without the
    /// transcendental functions when the rule is the analytic one (the curve's shape in u = K1·S
    /// depends on K2 alone).
    ///
    /// ```
    /// use bekker_shear::ShearCurve;
    /// let curve = ShearCurve::new(0.3, 2.0)?;
    /// assert_eq!(curve.with_k1(0.5)?, ShearCurve::new(0.5, 2.0)?);
    /// assert!(curve.with_k1(0.0).is_err());
    /// # Ok::<(), bekker_shear::ShearError>(())
    /// ```
    pub fn with_k1(self, k1: f64) -> Result<ShearCurve, ShearError> {
        if self.rule != PeakRule::Analytic || self.u_ref != self.u_peak {
            return ShearCurve::new(k1, self.k2)?.with_peak_rule(self.rule);
        }
        let curve = ShearCurve {
            k1: ShearInput::K1.check(k1)?,
            ..self
        };
        if !curve.peak_displacement().is_finite() {
            return Err(ShearError::PeakOverflow { k1 });
        }
        Ok(curve)
    }

    /// K1, in 1/length.
    pub fn k1(&self) -> f64 {
        self.k1
    }

    /// K2, dimensionless, ≥ 1.
    pub fn k2(&self) -> f64 {
        self.k2
    }

    /// The peak rule in use.
    pub fn peak_rule(&self) -> PeakRule {
        self.rule
    }

    /// The exponents (a, b) of the paper's bracket, in 1/length: a = (−K2 + r)·K1 and
    /// b = (−K2 − r)·K1, both negative, a = b = −K1 at K2 = 1.
    pub fn exponents(&self) -> (f64, f64) {
        (self.alpha * self.k1, self.beta * self.k1)
    }

    /// The analytic peak S_m of eq. 7, in the length unit of 1/K1.
    pub fn peak_displacement(&self) -> f64 {
        self.u_peak / self.k1
    }

    /// The displacement at which y_max is taken: S_m for the analytic rule, the grid point for
    /// the tabulated one.
    pub fn reference_displacement(&self) -> f64 {
        self.u_ref / self.k1
    }

    /// The paper's bracket y(S) = e^(a·S) − e^(b·S) (dimensionless) for a displacement
    /// S ≥ 0. It is identically 0 at K2 = 1, where only [`ShearCurve::normalized`] survives.
    pub fn y(&self, s: f64) -> Result<f64, ShearError> {
        let u = self.u(s)?;
        // y = 2r·h(u) = e^(α·u)·(1 − e^(−2r·u)).
        Ok((self.alpha * u).exp() * -(-2.0 * self.r * u).exp_m1())
    }

    /// y_max = y(S_ref), the bracket at the reference displacement (dimensionless).
    pub fn y_max(&self) -> f64 {
        2.0 * self.r * self.h_ref
    }

    /// τ(S) / τmax = y(S) / y_max for a displacement S ≥ 0 (length): 0 at S = 0, 1 at the peak.
    pub fn normalized(&self, s: f64) -> Result<f64, ShearError> {
        Ok(self.ratio::<StdMath>(self.u(s)?))
    }

    /// The tractive force per unit area τ(i·x) at distance `x` ≥ 0 (length) behind the front
    /// of the contact (eq. 10 with S = i·x, eq. 16), for a soil strength `tau_max` ≥ 0
    /// (stress). The result has the unit of `tau_max`.
    pub fn tractive_force(&self, tau_max: f64, slip: Slip, x: f64) -> Result<f64, ShearError> {
        let tau_max = check_tau(tau_max)?;
        let x = check_range("x", x, 0.0, false, f64::MAX, "[0, inf)", "length")?;
        Ok(tau_max * self.normalized_at(self.k1 * slip.get() * x))
    }

    /// The mean of τ / τmax over a contact of length `length` > 0 at slip `slip`:
    /// (1/l)·∫₀ˡ y(i·x)/y_max dx, in closed form. It is 0 at zero slip.
    pub fn mean_normalized(&self, slip: Slip, length: f64) -> Result<f64, ShearError> {
        let length = check_length(length)?;
        Ok(self.mean_normalized_at(self.k1 * slip.get() * length))
    }

    /// τ/τmax at the dimensionless displacement u = K1·S (finite or infinite, ≥ 0): the
    /// kernel of [`ShearCurve::tractive_force`], for batch evaluations that have checked
    /// their inputs once.
    pub fn normalized_at(&self, u: f64) -> f64 {
        self.normalized_at_with::<StdMath>(u)
    }

    /// τ/τmax at S = i·x and its mean over the contact, at a slip i in [0, 1], x in [0, l]
    /// and a contact length l > 0 (length), which the caller has checked: the factors that
    /// τmax multiplies in the tractive force (eq. 10 at S = i·x) and effort (eq. 18 over the
    /// area), [`ShearCurve::normalized_at`] at K1·i·x and [`ShearCurve::mean_normalized_at`]
    /// at K1·i·l.
    pub fn factors(&self, slip: f64, x: f64, length: f64) -> [f64; 2] {
        self.factors_with::<StdMath>(slip, x, length)
    }

    /// [`ShearCurve::factors`] computed with the elementary functions `M`.
    #[inline(always)]
    pub fn factors_with<M: Elementary>(&self, slip: f64, x: f64, length: f64) -> [f64; 2] {
        [
            self.normalized_at_with::<M>(self.k1 * slip * x),
            self.mean_normalized_at_with::<M>(self.k1 * slip * length),
        ]
    }

    /// [`ShearCurve::normalized_at`] computed with the elementary functions `M`.
    #[inline(always)]
    pub fn normalized_at_with<M: Elementary>(&self, u: f64) -> f64 {
        self.ratio::<M>(u)
    }

    /// The mean of τ/τmax over [0, U] for U = K1·i·l ≥ 0 (0 at U = 0 and U = ∞): the kernel
    /// of [`ShearCurve::mean_normalized`], for batch evaluations that have checked their
    /// inputs once.
    pub fn mean_normalized_at(&self, big_u: f64) -> f64 {
        self.mean_normalized_at_with::<StdMath>(big_u)
    }

    /// [`ShearCurve::mean_normalized_at`] computed with the elementary functions `M`.
    #[inline(always)]
    pub fn mean_normalized_at_with<M: Elementary>(&self, big_u: f64) -> f64 {
        if big_u == 0.0 || big_u.is_infinite() {
            // Zero slip: no displacement, no force. An infinite K1·i·l: the mean of a curve
            // that decays to zero over an infinitely long contact.
            return 0.0;
        }
        self.mean_shape::<M>(big_u) / self.h_ref
    }

    /// The tractive effort per unit area (eq. 18 divided by the contact area): the mean of
    /// τ(i·x) over the contact length, (1/l)·∫₀ˡ τ(i·x) dx, in closed form, for a soil strength
    /// `tau_max` ≥ 0 (stress), slip and contact length `length` > 0. The result has the unit
    /// of `tau_max`.
    ///
    /// ```
    /// use bekker_shear::{ShearCurve, Slip};
    /// let curve = ShearCurve::new(0.3, 2.0)?;
    /// let effort = curve.tractive_effort(3.0, Slip::new(0.2)?, 25.0)?;
    /// assert!(effort > 0.0 && effort < 3.0);
    /// assert_eq!(curve.tractive_effort(3.0, Slip::ZERO, 25.0)?, 0.0);
    /// # Ok::<(), bekker_shear::ShearError>(())
    /// ```
    pub fn tractive_effort(
        &self,
        tau_max: f64,
        slip: Slip,
        length: f64,
    ) -> Result<f64, ShearError> {
        let tau_max = check_tau(tau_max)?;
        Ok(tau_max * self.mean_normalized(slip, length)?)
    }

    /// The slip in [0, 1] at which the tractive effort over a contact of length `length` > 0
    /// is largest, and that largest mean of τ/τmax.
    ///
    /// With U = K1·i·l the mean M(U) = (1/U)·∫₀^U g has dM/dU = (g(U) − M(U))/U, where g is the
    /// normalised curve at the rear of the contact. g − M is positive while the mean rises and,
    /// once negative, stays so (g only falls after its peak), so the mean is unimodal and its
    /// maximum is the one root of g − M in the bracket (0, K1·l]: bisection finds it to the last
    /// bits, where a search on the flat maximum itself would stop near √ε. A mean still rising
    /// at full slip gives 1.
    ///
    /// ```
    /// use bekker_shear::ShearCurve;
    /// let curve = ShearCurve::new(0.3, 2.0)?;
    /// let (slip, best) = curve.optimum_slip(25.0)?;
    /// for i in [0.05, 0.1, 0.3, 0.5, 1.0] {
    ///     let mean = curve.mean_normalized(bekker_shear::Slip::new(i)?, 25.0)?;
    ///     assert!(mean <= best);
    /// }
    /// assert!(slip.get() > 0.0 && slip.get() < 1.0);
    /// # Ok::<(), bekker_shear::ShearError>(())
    /// ```
    pub fn optimum_slip(&self, length: f64) -> Result<(Slip, f64), ShearError> {
        let length = check_length(length)?;
        let top = self.k1 * length;
        let rising =
            |u: f64| self.ratio::<StdMath>(u) * self.h_ref - self.mean_shape::<StdMath>(u) > 0.0;
        if !top.is_finite() || rising(top) {
            return Ok((Slip::FULL, self.mean_normalized(Slip::FULL, length)?));
        }
        let (mut lo, mut hi) = (0.0, top);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if mid > 0.0 && rising(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let slip = Slip((0.5 * (lo + hi) / top).clamp(0.0, 1.0));
        Ok((slip, self.mean_normalized(slip, length)?))
    }

    /// Converts a displacement (length) to u = K1·S after checking it.
    fn u(&self, s: f64) -> Result<f64, ShearError> {
        let s = check_range(
            "displacement",
            s,
            0.0,
            false,
            f64::MAX,
            "[0, inf)",
            "length",
        )?;
        Ok(self.k1 * s)
    }

    /// q(u) = (1 − e^(−2r·u)) / (2r), with its limit u at r = 0.
    #[inline(always)]
    fn q<M: Elementary>(&self, u: f64) -> f64 {
        if self.r > 0.0 {
            -M::exp_m1(-2.0 * self.r * u) / (2.0 * self.r)
        } else {
            u
        }
    }

    /// The scaled bracket h(u) = y/(2r) = e^(α·u)·q(u).
    #[inline(always)]
    fn h<M: Elementary>(&self, u: f64) -> f64 {
        lane::h_and_growth::<M>(self.r, self.alpha, u)[0]
    }

    /// h(u) / h(u_ref).
    #[inline(always)]
    fn ratio<M: Elementary>(&self, u: f64) -> f64 {
        lane::ratio::<M>(self.r, self.alpha, [self.u_ref, self.growth_ref], u)
    }

    /// (1/U)·∫₀^U h(u) du for a finite U > 0, accurate to a few ulps in every regime.
    ///
    /// Three forms of one closed form are used, each where it is well conditioned:
    /// - a power series when (K2 + r)·U ≤ 1 (short contact or small slip);
    /// - the difference D = (E(α) − E(β)) / (2r) with E(c) = (e^(c·U) − 1)/c;
    /// - the complement W = 1 − e^(−K2·U)·(cosh(r·U) + K2·sinh(r·U)/r), which follows from
    ///   K2² − r² = 1 and is exact at r = 0.
    ///
    /// Between the last two the one with the smaller condition number is taken.
    #[inline(always)]
    fn mean_shape<M: Elementary>(&self, big_u: f64) -> f64 {
        let (alpha, beta, r, k2) = (self.alpha, self.beta, self.r, self.k2);
        if lane::takes_series(beta, big_u) {
            return series_mean_shape(alpha, beta, big_u);
        }
        // The difference form first: it is well conditioned unless r·U is small, and costs
        // two expm1.
        let [ma, mb, difference, condition] = lane::difference::<M>(alpha, beta, r, big_u);
        if r > 0.0 && condition <= lane::DIFFERENCE_CONDITION {
            return difference / big_u;
        }
        // The complement 1 − w, exact at r = 0, where the difference cancels:
        // w = e^(−K2·U)·(cosh(r·U) + K2·sinh(r·U)/r), every term positive.
        let (e_alpha, e_beta) = (1.0 + ma, 1.0 + mb);
        let w = 0.5 * (e_alpha + e_beta) + k2 * e_alpha * self.q::<M>(big_u);
        let by_complement = (1.0 - w, w / (1.0 - w));
        if r == 0.0 {
            return by_complement.0 / big_u;
        }
        let by_difference = (difference, condition);
        let integral = if by_difference.1 <= by_complement.1 || w >= 1.0 {
            by_difference.0
        } else {
            by_complement.0
        };
        integral / big_u
    }
}

/// The series form of (1/U)·∫₀^U h(u) du.
///
/// h(u) = Σ_{m≥1} σ_{m−1}·u^m/m! with σ_j = Σ_{i=0}^{j} α^i·β^(j−i), the divided difference
/// (α^(j+1) − β^(j+1))/(α − β) written without subtraction (α and β have the same sign, so the
/// sum does not cancel). Hence (1/U)·∫₀^U h = Σ_{m≥1} σ_{m−1}·U^m/(m+1)!. With |β|·U ≤ 1 the
/// terms alternate and fall faster than 1/m!, and the sum is at least a third of its first
/// term.
fn series_mean_shape(alpha: f64, beta: f64, big_u: f64) -> f64 {
    let mut sigma = 1.0; // σ_0
    let mut alpha_pow = 1.0; // α^0
    let mut factor = big_u / 2.0; // U^1 / 2!
    let mut sum = 0.0;
    for m in 1..=60u32 {
        let term = sigma * factor;
        sum += term;
        if term.abs() <= 1e-18 * sum.abs() {
            break;
        }
        alpha_pow *= alpha;
        sigma = beta * sigma + alpha_pow;
        factor *= big_u / f64::from(m + 2);
    }
    sum
}

fn check_tau(tau_max: f64) -> Result<f64, ShearError> {
    check_range(
        "tau_max",
        tau_max,
        0.0,
        false,
        f64::MAX,
        "[0, inf)",
        "stress",
    )
}

fn check_length(length: f64) -> Result<f64, ShearError> {
    check_range("length", length, 0.0, true, f64::MAX, "(0, inf)", "length")
}
