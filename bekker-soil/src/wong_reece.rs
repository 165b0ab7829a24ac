//! Beyond the spreadsheet: Wong and Reece's driven rigid wheel, the stress distribution under
//! a rigid wheel that every rover study uses (J. Y. Wong and A. R. Reece, "Prediction of rigid
//! wheel performance based on the analysis of soil-wheel stresses, part I: performance of
//! driven rigid wheels", J. Terramechanics 4(1), 1967; Wong, *Theory of Ground Vehicles*,
//! ch. 2), with Ding et al.'s slip-sinkage exponent n(i) = n + n1·i (L. Ding et al.,
//! J. Terramechanics 48(1), 2011).
//!
//! With r = D/2, k = kc/b + kφ, the entry angle θ1, the exit angle 0 and the angle of maximum
//! stress θm = (a0 + a1·i)·θ1:
//!
//! - σ(θ) = k·(r·(cos θ − cos θ1))ⁿ for θm ≤ θ ≤ θ1 (the front region), and
//!   σ(θ) = k·(r·(cos(θ1 − (θ/θm)·(θ1 − θm)) − cos θ1))ⁿ for 0 ≤ θ < θm (the rear region);
//! - j(θ) = r·[(θ1 − θ) − (1 − i)·(sin θ1 − sin θ)] and τ(θ) = (c + σ·tan φ)·(1 − e^(−j/K));
//! - W_w = r·b·∫(σ·cos θ + τ·sin θ)dθ, DP_w = r·b·∫(τ·cos θ − σ·sin θ)dθ and T = r²·b·∫τ dθ,
//!   over 0..θ1.
//!
//! θ1 is the root of the vertical balance W_w(θ1) = the wheel's load, bracketed in (0, π/2]
//! and refined to 1e-12 rad (and 1e-12 relative); a wheel whose balance
//! needs θ1 > π/2 sinks past its axle and is refused. The integrand has a kink at θm, so each
//! integral is the sum of two pieces, [0, θm] and [θm, θ1], each integrated by the checked
//! tanh-sinh rule of `bekker-shear` to an absolute tolerance of 1e-12 of the integral's scale
//! (the mean pressure W_w/(r·b)); both pieces' ends carry the (cos − cos θ1)ⁿ singularity that
//! the rule absorbs.
//!
//! The slip-sinkage term: Ding et al. fitted n1 with depths in metres, and a depth raised to
//! n1·i has a unit that no conversion of k can absorb. This module therefore writes the stress
//! as k·d^n·(d/1 m)^(n1·i), with the depth d in inches and k in lb/in^(n+2) (the internal
//! units), so that one scenario gives one answer in either unit system and n1 = 0 is exactly
//! Bekker's n.

use std::f64::consts::FRAC_PI_2;

use bekker_shear::{QuadratureError, ShearError, Slip, integrate};

use crate::error::{SoilError, finite};
use crate::input::SoilInput;
use crate::soil::Soil;
use crate::units::METRES_PER_INCH;
use crate::wheel::RigidWheel;

/// The coefficients of Wong and Reece's stress distribution and Ding's slip-sinkage, validated:
/// θm = (a0 + a1·i)·θ1 with a0 in (0, 1), a1 in [0, 1) and a0 + a1 ≤ 1 (so that θm ≤ θ1 at
/// every slip), and n(i) = n + n1·i with n1 ≥ 0.
///
/// ```
/// use bekker_soil::WongReece;
/// let sand = WongReece::default();
/// assert_eq!((sand.theta_m_a0(), sand.theta_m_a1(), sand.slip_sinkage_n1()), (0.43, 0.32, 0.0));
/// assert!(WongReece::new(0.43, 0.32, 0.0)? == sand);
/// assert!(WongReece::new(0.8, 0.3, 0.0).is_err()); // θm would pass θ1 at full slip.
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WongReece {
    a0: f64,
    a1: f64,
    n1: f64,
}

impl Default for WongReece {
    /// a0 = 0.43, a1 = 0.32 (the values Wong and Reece measured for sand, as Wong's *Theory of
    /// Ground Vehicles* quotes them) and n1 = 0 (no slip-sinkage).
    fn default() -> WongReece {
        WongReece {
            a0: 0.43,
            a1: 0.32,
            n1: 0.0,
        }
    }
}

impl WongReece {
    /// Validates the coefficients: `theta_m_a0` in (0, 1), `theta_m_a1` in [0, 1), their sum
    /// at most 1, `slip_sinkage_n1` ≥ 0.
    pub fn new(
        theta_m_a0: f64,
        theta_m_a1: f64,
        slip_sinkage_n1: f64,
    ) -> Result<WongReece, SoilError> {
        let a0 = SoilInput::ThetaMA0.check(theta_m_a0)?;
        let a1 = SoilInput::ThetaMA1.check(theta_m_a1)?;
        let n1 = SoilInput::SlipSinkageN1.check(slip_sinkage_n1)?;
        if a0 + a1 > 1.0 {
            return Err(SoilError::OutOfRange {
                field: "theta_m_a1",
                value: a1,
                allowed: "at most 1 - theta_m_a0 (so that theta_m = (a0 + a1 i) theta1 stays behind the entry angle at full slip)",
                unit: "",
            });
        }
        Ok(WongReece { a0, a1, n1 })
    }

    /// a0 of θm = (a0 + a1·i)·θ1.
    pub fn theta_m_a0(&self) -> f64 {
        self.a0
    }

    /// a1 of θm = (a0 + a1·i)·θ1.
    pub fn theta_m_a1(&self) -> f64 {
        self.a1
    }

    /// n1 of n(i) = n + n1·i.
    pub fn slip_sinkage_n1(&self) -> f64 {
        self.n1
    }
}

/// The three integrals of a driven rigid wheel at one entry angle, each with the absolute error
/// estimate of its quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelForces {
    /// The vertical load the stresses carry, r·b·∫(σ·cos θ + τ·sin θ)dθ, lb.
    pub vertical: f64,
    /// The drawbar pull of the wheel, r·b·∫(τ·cos θ − σ·sin θ)dθ, lb.
    pub drawbar_pull: f64,
    /// The driving torque of the wheel, r²·b·∫τ dθ, lb·in.
    pub torque: f64,
    /// The error estimates of `vertical`, `drawbar_pull` and `torque` (same units).
    pub error_estimates: [f64; 3],
    /// How many times the integrands were called.
    pub evaluations: u32,
}

/// A driven rigid wheel in equilibrium under its load, by Wong and Reece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenWheel {
    /// The entry angle θ1, radians, in (0, π/2].
    pub entry_angle: f64,
    /// The angle of maximum stress θm = (a0 + a1·i)·θ1, radians.
    pub max_stress_angle: f64,
    /// The sinkage z = r·(1 − cos θ1), in.
    pub sinkage: f64,
    /// The exponent n(i) = n + n1·i in use.
    pub exponent: f64,
    /// The forces at the solved entry angle; `forces.vertical` equals the load to about 1e-12
    /// relative.
    pub forces: WheelForces,
    /// How many vertical balances the root search evaluated.
    pub iterations: u32,
}

impl DrivenWheel {
    /// The tractive efficiency DP_w·(1 − i)·r/T at slip `slip` on a wheel of radius r (in),
    /// or `None` when the wheel transmits no torque (a soil without cohesion and friction) or
    /// pulls nothing (DP_w ≤ 0: the torque goes into the soil, and an efficiency, a share of
    /// the power put in, lies in [0, 1]).
    pub fn tractive_efficiency(&self, slip: Slip, radius: f64) -> Option<f64> {
        let (t, pull) = (self.forces.torque, self.forces.drawbar_pull);
        (t > 0.0 && pull > 0.0)
            .then(|| pull * (1.0 - slip.get()) * radius / t)
            .filter(|e| e.is_finite())
    }
}

/// The stress field of one wheel at one entry angle.
struct Field {
    r: f64,
    modulus: f64,
    n: f64,
    /// n1·i, the slip-sinkage part of the exponent (applied to the depth in metres).
    n1i: f64,
    c: f64,
    tan: f64,
    k: f64,
    slip: f64,
    theta1: f64,
    theta_m: f64,
}

impl Field {
    /// The depth r·(cos a − cos θ1) below the soil surface of the point at angle a, written
    /// as 2r·sin((θ1 + a)/2)·sin((θ1 − a)/2) so that it keeps its digits near θ1.
    fn depth(&self, a: f64) -> f64 {
        let t1 = self.theta1;
        (2.0 * self.r * (0.5 * (t1 + a)).sin() * (0.5 * (t1 - a)).sin()).max(0.0)
    }

    /// σ(θ), psi.
    fn sigma(&self, theta: f64) -> f64 {
        let a = if theta >= self.theta_m {
            theta
        } else {
            self.theta1 - theta / self.theta_m * (self.theta1 - self.theta_m)
        };
        let d = self.depth(a);
        if d == 0.0 {
            return 0.0;
        }
        let slip_part = if self.n1i == 0.0 {
            1.0
        } else {
            (METRES_PER_INCH * d).powf(self.n1i)
        };
        self.modulus * d.powf(self.n) * slip_part
    }

    /// τ(θ) given σ(θ), psi.
    fn tau(&self, theta: f64, sigma: f64) -> f64 {
        let t1 = self.theta1;
        // sin θ1 − sin θ = 2·cos((θ1 + θ)/2)·sin((θ1 − θ)/2).
        let dsin = 2.0 * (0.5 * (t1 + theta)).cos() * (0.5 * (t1 - theta)).sin();
        let j = self.r * ((t1 - theta) - (1.0 - self.slip) * dsin);
        (self.c + sigma * self.tan) * -(-j / self.k).exp_m1()
    }

    /// ∫₀^θ1 f(θ)dθ as the sum of its two pieces, to an absolute `tolerance` in all.
    fn integral(
        &self,
        f: impl Fn(f64) -> f64,
        tolerance: f64,
    ) -> Result<bekker_shear::Integral, SoilError> {
        let rear = integrate(&f, 0.0, self.theta_m, tolerance / 2.0).map_err(quadrature)?;
        let front =
            integrate(&f, self.theta_m, self.theta1, tolerance / 2.0).map_err(quadrature)?;
        Ok(bekker_shear::Integral {
            value: rear.value + front.value,
            error_estimate: rear.error_estimate + front.error_estimate,
            evaluations: rear.evaluations + front.evaluations,
        })
    }

    /// ∫(σ·cos θ + τ·sin θ)dθ, psi.
    fn vertical(&self, tolerance: f64) -> Result<bekker_shear::Integral, SoilError> {
        self.integral(
            |t| {
                let s = self.sigma(t);
                s * t.cos() + self.tau(t, s) * t.sin()
            },
            tolerance,
        )
    }
}

fn quadrature(e: QuadratureError) -> SoilError {
    SoilError::Shear(ShearError::Quadrature(e))
}

/// The relative tolerance of every integral, against its scale.
const RELATIVE_TOLERANCE: f64 = 1e-12;

impl RigidWheel {
    /// The stress field of this wheel on `soil` at slip `slip`, entry angle `theta1` (radians,
    /// in (0, π/2]) and Janosi's K `modulus_k` (in, > 0).
    fn field(
        &self,
        soil: &Soil,
        slip: Slip,
        modulus_k: f64,
        theta1: f64,
    ) -> Result<Field, SoilError> {
        let k = SoilInput::ShearModulusK.check(modulus_k)?;
        if !(theta1 > 0.0 && theta1 <= FRAC_PI_2) {
            return Err(SoilError::OutOfRange {
                field: "entry_angle",
                value: theta1,
                allowed: "(0, pi/2]",
                unit: "rad",
            });
        }
        let model = soil.wong_reece();
        let bevameter = soil.bevameter();
        let i = slip.get();
        Ok(Field {
            r: self.diameter() / 2.0,
            modulus: finite("modulus", bevameter.kc() / self.width() + bevameter.kphi())?,
            n: bevameter.n(),
            n1i: model.n1 * i,
            c: soil.mohr_coulomb().cohesion(),
            tan: soil.mohr_coulomb().friction().tan(),
            k,
            slip: i,
            theta1,
            theta_m: (model.a0 + model.a1 * i) * theta1,
        })
    }

    /// The scale of the integrals at entry angle θ1: (σ at the sinkage + c)·θ1, psi, so that
    /// a relative tolerance on it is relative to what the integrals hold.
    fn scale(field: &Field) -> f64 {
        let peak = field
            .sigma(field.theta_m.max(f64::MIN_POSITIVE))
            .max(field.sigma(0.0));
        ((peak + field.c) * field.theta1).max(f64::MIN_POSITIVE)
    }

    /// The vertical load, drawbar pull and torque of this wheel on `soil` at slip `slip` and
    /// the entry angle `theta1` (radians, in (0, π/2]), with Janosi's K `modulus_k` (in): the
    /// integrals of Wong and Reece, whatever the wheel's own load. [`RigidWheel::wong_reece`]
    /// finds the entry angle at which the vertical load is the wheel's.
    ///
    /// ```
    /// use bekker_shear::Slip;
    /// use bekker_soil::{RigidWheel, Soil, SoilParams};
    /// let soil = Soil::new(SoilParams {
    ///     cohesion: 0.0, friction_angle_deg: 0.0, kc: 0.0, kphi: 10.0, n: 1.0,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: Some(1.0), unit_weight: None, cone_depth: 1.0,
    /// })?;
    /// // Without shear strength only σ acts. With n = 1 and the entry angle π/2 on a wheel of
    /// // r = 10 in, b = 4 in, the front region's vertical load is
    /// // r·b·k·r·∫(cos θ − 0)·cos θ dθ over [θm, π/2], θm = 0.43·π/2 at zero slip.
    /// let wheel = RigidWheel::new(20.0, 4.0, 100.0)?;
    /// let forces = wheel.wong_reece_forces(&soil, Slip::new(0.0)?, 1.0, std::f64::consts::FRAC_PI_2)?;
    /// let tm = 0.43 * std::f64::consts::FRAC_PI_2;
    /// let front = 10.0 * 4.0 * 10.0 * 10.0
    ///     * ((std::f64::consts::FRAC_PI_4) - (tm / 2.0 + (2.0 * tm).sin() / 4.0));
    /// assert!(forces.vertical > front && forces.torque == 0.0);
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn wong_reece_forces(
        &self,
        soil: &Soil,
        slip: Slip,
        modulus_k: f64,
        theta1: f64,
    ) -> Result<WheelForces, SoilError> {
        let field = self.field(soil, slip, modulus_k, theta1)?;
        let tolerance = RELATIVE_TOLERANCE * RigidWheel::scale(&field);
        let vertical = field.vertical(tolerance)?;
        let drawbar = field.integral(
            |t| {
                let s = field.sigma(t);
                field.tau(t, s) * t.cos() - s * t.sin()
            },
            tolerance,
        )?;
        let torque = field.integral(|t| field.tau(t, field.sigma(t)), tolerance)?;
        let (r, b) = (field.r, self.width());
        Ok(WheelForces {
            vertical: finite("wr_vertical_load", r * b * vertical.value)?,
            drawbar_pull: finite("wr_drawbar_pull", r * b * drawbar.value)?,
            torque: finite("wr_torque", r * r * b * torque.value)?,
            error_estimates: [
                r * b * vertical.error_estimate,
                r * b * drawbar.error_estimate,
                r * r * b * torque.error_estimate,
            ],
            evaluations: vertical.evaluations + drawbar.evaluations + torque.evaluations,
        })
    }

    /// Wong and Reece's driven rigid wheel under its load on `soil` at slip `slip`, with
    /// Janosi's K `modulus_k` (in, > 0) and the soil's [`WongReece`] coefficients: the entry
    /// angle that balances the load, the sinkage, drawbar pull and torque. Fails when the
    /// wheel would sink past its axle (θ1 > π/2).
    ///
    /// ```
    /// use bekker_shear::Slip;
    /// use bekker_soil::{RigidWheel, Soil, SoilParams};
    /// // A frictional sand: c = 0, φ = 35°, kφ = 50 lb/in³, n = 1, K = 1 in.
    /// let soil = Soil::new(SoilParams {
    ///     cohesion: 0.0, friction_angle_deg: 35.0, kc: 0.0, kphi: 50.0, n: 1.0,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: Some(1.0), unit_weight: None, cone_depth: 1.0,
    /// })?;
    /// let wheel = RigidWheel::new(20.0, 4.0, 225.0)?;
    /// let rolling = wheel.wong_reece(&soil, Slip::new(0.0)?, 1.0)?;
    /// let driven = wheel.wong_reece(&soil, Slip::new(0.3)?, 1.0)?;
    /// // The load is carried, a wheel without slip only resists, slip makes it pull.
    /// assert!((driven.forces.vertical - 225.0).abs() < 1e-9 * 225.0);
    /// assert!(rolling.forces.drawbar_pull < 0.0 && driven.forces.drawbar_pull > 0.0);
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn wong_reece(
        &self,
        soil: &Soil,
        slip: Slip,
        modulus_k: f64,
    ) -> Result<DrivenWheel, SoilError> {
        let target = self.load();
        // The balance in logarithms, ln(W(θ1)/W_w) against u = ln θ1: W grows about as a
        // power of θ1, so this is nearly a straight line and the secant lands in a few steps.
        let balance = |u: f64| -> Result<f64, SoilError> {
            let theta1 = u.exp().min(FRAC_PI_2);
            let field = self.field(soil, slip, modulus_k, theta1)?;
            let tolerance = RELATIVE_TOLERANCE * RigidWheel::scale(&field);
            let vertical = field.r * self.width() * field.vertical(tolerance)?.value;
            if vertical > 0.0 {
                Ok((vertical / target).ln())
            } else {
                // Only a vanishing angle carries nothing: far below the load.
                Ok(f64::MIN)
            }
        };
        let power = 2.0 * (soil.bevameter().n() + soil.wong_reece().n1 * slip.get()) + 1.0;
        let bracket = entry_bracket(&balance, power)?;
        let (u, iterations) = entry_root(&balance, bracket)?;
        let theta1 = u.exp().min(FRAC_PI_2);
        let forces = self.wong_reece_forces(soil, slip, modulus_k, theta1)?;
        let r = self.diameter() / 2.0;
        let field = self.field(soil, slip, modulus_k, theta1)?;
        Ok(DrivenWheel {
            entry_angle: theta1,
            max_stress_angle: field.theta_m,
            sinkage: finite("wr_sinkage", 2.0 * r * (0.5 * theta1).sin().powi(2))?,
            exponent: field.n + field.n1i,
            forces,
            iterations,
        })
    }
}

/// A bracket [a, b] of the wheel's balance in u = ln θ1 (negative at a, not at b), its
/// values there and the balances taken: b at θ1 = π/2 (an error where even that carries
/// less than the load: the wheel sinks past its axle), a from a first guess of W ∝ θ1^power
/// (the front region of a wheel with a small entry angle), stepped down until the balance
/// is negative.
fn entry_bracket(
    balance: &dyn Fn(f64) -> Result<f64, SoilError>,
    power: f64,
) -> Result<([f64; 4], u32), SoilError> {
    let top = FRAC_PI_2.ln();
    let (mut b, mut fb) = (top, balance(top)?);
    let mut iterations = 1;
    if fb < 0.0 {
        return Err(SoilError::SinksPastAxle);
    }
    let mut a = top - fb / power;
    let mut fa = balance(a)?;
    iterations += 1;
    while fa >= 0.0 {
        if fa == 0.0 {
            (b, fb) = (a, 0.0);
            break;
        }
        (b, fb) = (a, fa);
        a -= 1.0;
        fa = balance(a)?;
        iterations += 1;
        if a < -745.0 {
            return Err(SoilError::Overflow {
                quantity: "wr_entry_angle_deg",
            });
        }
    }
    Ok(([a, fa, b, fb], iterations))
}

/// The root u = ln θ1 of the balance in the bracket, and the balances taken in all, by
/// Dekker's method: the secant through the last two iterates while it falls inside the
/// bracket and shrinks the balance, else a bisection of the bracket; superlinear on this
/// nearly straight line. The bracket is in ln θ1: its width times max(θ1, 1) bounds θ1's
/// error both in radians and relative, and it is refined below 1e-12.
fn entry_root(
    balance: &dyn Fn(f64) -> Result<f64, SoilError>,
    ([mut a, fa, mut b, mut fb], mut iterations): ([f64; 4], u32),
) -> Result<(f64, u32), SoilError> {
    let (mut last, mut f_last) = (b, fb);
    let (mut now, mut f_now) = (a, fa);
    let mut slow = 0;
    while (b - a) * b.exp().max(1.0) > 1e-12 && fb != 0.0 {
        if iterations > 400 {
            return Err(SoilError::Overflow {
                quantity: "wr_entry_angle_deg",
            });
        }
        let secant = now - f_now * (now - last) / (f_now - f_last);
        let x = if slow >= 2 || !(secant > a && secant < b) {
            0.5 * (a + b)
        } else {
            secant
        };
        let fx = balance(x)?;
        iterations += 1;
        // A balance within 1e-12/max(θ1, 1) holds θ1 to that over 2n + 1 ≥ 1 (the slope of
        // the line) relative, so to 1e-12 rad: as close as the quadrature can tell.
        if fx.abs() * x.exp().max(1.0) <= 1e-12 {
            (a, b, fb) = (x, x, 0.0);
            break;
        }
        if fx < 0.0 {
            a = x;
        } else {
            (b, fb) = (x, fx);
        }
        slow = if fx.abs() > 0.5 * f_now.abs() {
            slow + 1
        } else {
            0
        };
        (last, f_last, now, f_now) = (now, f_now, x, fx);
    }
    Ok((if fb == 0.0 { b } else { 0.5 * (a + b) }, iterations))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;
    use crate::SoilParams;

    fn soil(c: f64, phi: f64, kc: f64, kphi: f64, n: f64) -> Soil {
        Soil::new(SoilParams {
            cohesion: c,
            friction_angle_deg: phi,
            kc,
            kphi,
            n,
            k1: 0.3,
            k2: 2.0,
            shear_modulus_k: Some(1.0),
            unit_weight: None,
            cone_depth: 1.0,
        })
        .unwrap()
    }

    fn slip(i: f64) -> Slip {
        Slip::new(i).unwrap()
    }

    /// The golden soil of the paper's spreadsheet (c = 0.2 psi, φ = 30°, kc = 20, kφ = 3,
    /// n = 0.9).
    fn golden() -> Soil {
        soil(0.2, 30.0, 20.0, 3.0, 0.9)
    }

    /// With n = 1 and no shear strength (c = 0, φ = 0, so τ = 0) the integrals are closed
    /// forms. With s = (θ1 − θm)/θm, the rear region's σ = k·r·(cos(θ1 − s·θ) − cos θ1), and
    /// by the product-to-sum rules
    /// - ∫(cos θ − cos θ1)·cos θ dθ = θ/2 + sin 2θ/4 − cos θ1·sin θ,
    /// - ∫(cos(θ1 − sθ) − cos θ1)·cos θ dθ
    ///   = −½·[sin(θ1 − (s−1)θ)/(s−1) + sin(θ1 − (s+1)θ)/(s+1)] − cos θ1·sin θ,
    /// - ∫(cos θ − cos θ1)·sin θ dθ = sin²θ/2 + cos θ1·cos θ,
    /// - ∫(cos(θ1 − sθ) − cos θ1)·sin θ dθ
    ///   = ½·[cos(θ1 − (s−1)θ)/(s−1) − cos((s+1)θ − θ1)/(s+1)] + cos θ1·cos θ.
    ///
    /// W = r·b·k·r·(front + rear of the first two), DP = −r·b·k·r·(the last two).
    #[test]
    fn quadrature_matches_the_closed_forms_for_n_equal_to_one() {
        let (kphi, d, b) = (10.0, 20.0, 4.0);
        let s0 = soil(0.0, 0.0, 0.0, kphi, 1.0);
        let wheel = RigidWheel::new(d, b, 100.0).unwrap();
        let r = d / 2.0;
        for (i, t1) in [(0.0, 0.3), (0.5, 0.8), (1.0, 1.2), (0.2, FRAC_PI_2)] {
            let tm = (0.43 + 0.32 * i) * t1;
            let s = (t1 - tm) / tm;
            let c1 = f64::cos(t1);
            let front_cos = |t: f64| t / 2.0 + (2.0 * t).sin() / 4.0 - c1 * t.sin();
            let rear_cos = |t: f64| {
                -0.5 * ((t1 - (s - 1.0) * t).sin() / (s - 1.0)
                    + (t1 - (s + 1.0) * t).sin() / (s + 1.0))
                    - c1 * t.sin()
            };
            let front_sin = |t: f64| t.sin().powi(2) / 2.0 + c1 * t.cos();
            let rear_sin = |t: f64| {
                0.5 * ((t1 - (s - 1.0) * t).cos() / (s - 1.0)
                    - ((s + 1.0) * t - t1).cos() / (s + 1.0))
                    + c1 * t.cos()
            };
            let scale = r * b * kphi * r;
            let vertical = scale * (front_cos(t1) - front_cos(tm) + rear_cos(tm) - rear_cos(0.0));
            let drawbar = -scale * (front_sin(t1) - front_sin(tm) + rear_sin(tm) - rear_sin(0.0));
            let forces = wheel.wong_reece_forces(&s0, slip(i), 1.0, t1).unwrap();
            assert!(
                (forces.vertical - vertical).abs() <= 1e-11 * vertical,
                "{forces:?} against {vertical}"
            );
            assert!((forces.drawbar_pull - drawbar).abs() <= 1e-11 * drawbar.abs());
            assert_eq!(forces.torque, 0.0);
            assert!(forces.error_estimates[0] <= 1e-11 * vertical);
        }
    }

    #[test]
    fn the_solved_entry_angle_balances_the_load() {
        for (load, i) in [(225.0, 0.0), (225.0, 0.2), (50.0, 0.7), (400.0, 1.0)] {
            let wheel = RigidWheel::new(20.0, 4.0, load).unwrap();
            let driven = wheel.wong_reece(&golden(), slip(i), 2.0).unwrap();
            assert!(
                (driven.forces.vertical - load).abs() <= 1e-9 * load,
                "{driven:?}"
            );
            assert!(driven.entry_angle > 0.0 && driven.entry_angle < FRAC_PI_2);
            let r = 10.0;
            assert!((driven.sinkage - r * (1.0 - driven.entry_angle.cos())).abs() < 1e-12 * r);
            // θ1 is bracketed to 1e-12: 4e-12 relative either side, the load (which grows as
            // about θ1^(2n+1), 11e-12 relative here) is passed, above the quadrature's 1e-12.
            let t1 = driven.entry_angle;
            let at = |t: f64| {
                wheel
                    .wong_reece_forces(&golden(), slip(i), 2.0, t)
                    .unwrap()
                    .vertical
            };
            assert!(at(t1 * (1.0 - 4e-12)) < load && at(t1 * (1.0 + 4e-12)) > load);
            // The root search is superlinear: far fewer balances than a bisection's ~40.
            assert!(driven.iterations < 15, "{driven:?}");
        }
    }

    /// On a frictional sand (c = 0, φ = 35°, kφ = 50 lb/in³, n = 1, K = 1 in) a driven wheel
    /// resists at zero slip and pulls more, with more torque, at every larger slip. (On the
    /// paper's soft golden soil the growing sinkage wins at high slip and DP peaks near 0.7.)
    #[test]
    fn slip_turns_resistance_into_pull_and_needs_more_torque() {
        let sand = soil(0.0, 35.0, 0.0, 50.0, 1.0);
        let wheel = RigidWheel::new(20.0, 4.0, 225.0).unwrap();
        let at = |i: f64| wheel.wong_reece(&sand, slip(i), 1.0).unwrap();
        assert!(at(0.0).forces.drawbar_pull < 0.0);
        let mut last = at(0.0);
        for k in 1..=10 {
            let now = at(f64::from(k) / 10.0);
            assert!(now.forces.drawbar_pull > last.forces.drawbar_pull, "{k}");
            assert!(now.forces.torque > last.forces.torque, "{k}");
            last = now;
        }
    }

    /// φ = 0: τ = c·(1 − e^(−j/K)), and with a K far below the contact length and full slip,
    /// j = r·(θ1 − θ) ≫ K except in a sliver at θ1, so T → r²·b·c·θ1 (a uniform shear c).
    /// c = 0: τ = σ·tan φ·(1 − e^(−j/K)) → σ·tan φ, so with n = 1, T → r²·b·tan φ·∫σ dθ with
    /// ∫σ dθ = k·r·([sin θ − θ·cos θ1] over [θm, θ1] + [−sin(θ1 − sθ)/s − θ·cos θ1] over
    /// [0, θm]).
    #[test]
    fn the_cohesion_and_friction_limits() {
        let (r, b, k) = (10.0, 4.0, 1e-6);
        let wheel = RigidWheel::new(2.0 * r, b, 100.0).unwrap();
        let clay = soil(1.0, 0.0, 0.0, 10.0, 1.0);
        let t1 = 0.6;
        let forces = wheel.wong_reece_forces(&clay, slip(1.0), k, t1).unwrap();
        let uniform = r * r * b * 1.0 * t1;
        assert!(
            (forces.torque - uniform).abs() < 1e-5 * uniform,
            "{forces:?}"
        );

        let sand = soil(0.0, 30.0, 0.0, 10.0, 1.0);
        let forces = wheel.wong_reece_forces(&sand, slip(1.0), k, t1).unwrap();
        let tm = 0.75 * t1;
        let s = (t1 - tm) / tm;
        let c1 = f64::cos(t1);
        let front = |t: f64| t.sin() - t * c1;
        let rear = |t: f64| -(t1 - s * t).sin() / s - t * c1;
        let integral = 10.0 * r * (front(t1) - front(tm) + rear(tm) - rear(0.0));
        let expected = r * r * b * 30f64.to_radians().tan() * integral;
        assert!((forces.torque - expected).abs() < 1e-5 * expected);

        // Neither cohesion nor friction: no torque, only the compaction's resistance, and no
        // efficiency to speak of.
        let none = soil(0.0, 0.0, 0.0, 10.0, 1.0);
        let driven = wheel.wong_reece(&none, slip(0.5), 1.0).unwrap();
        assert_eq!(driven.forces.torque, 0.0);
        assert!(driven.forces.drawbar_pull < 0.0);
        assert_eq!(driven.tractive_efficiency(slip(0.5), r), None);
    }

    #[test]
    fn a_heavier_wheel_sinks_deeper_and_a_too_heavy_one_is_refused() {
        let mut last = 0.0;
        for load in [10.0, 50.0, 200.0, 800.0] {
            let wheel = RigidWheel::new(20.0, 4.0, load).unwrap();
            let z = wheel.wong_reece(&golden(), slip(0.2), 2.0).unwrap().sinkage;
            assert!(z > last, "{load}: {z}");
            last = z;
        }
        let wheel = RigidWheel::new(20.0, 4.0, 1e6).unwrap();
        let err = wheel.wong_reece(&golden(), slip(0.2), 2.0).unwrap_err();
        assert!(err.to_string().contains("past its axle"), "{err}");
    }

    #[test]
    fn slip_sinkage_deepens_the_rut_and_vanishes_at_zero_slip() {
        let wheel = RigidWheel::new(20.0, 4.0, 225.0).unwrap();
        let plain = wheel.wong_reece(&golden(), slip(0.5), 2.0).unwrap();
        let with_n1 = golden().with_wong_reece(WongReece::new(0.43, 0.32, 0.3).unwrap());
        let deeper = wheel.wong_reece(&with_n1, slip(0.5), 2.0).unwrap();
        // The depth in metres is below 1, so a larger exponent softens the soil.
        assert!(deeper.sinkage > plain.sinkage);
        assert!((deeper.exponent - (0.9 + 0.15)).abs() < 1e-15);
        // At zero slip n1 has no effect.
        let a = wheel.wong_reece(&golden(), slip(0.0), 2.0).unwrap();
        let b = wheel.wong_reece(&with_n1, slip(0.0), 2.0).unwrap();
        assert_eq!(a, b);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// Over random soils and wheels, loaded at a random share of what the wheel carries
        /// with its axle at the surface: the vertical load grows with θ1 (so the root is the
        /// only one in (0, π/2)), the solved θ1 balances the load, and a change of 1e-7 in the
        /// load or the slip moves θ1 and the drawbar pull by no more than a proportionate
        /// amount (the solution is continuous in its inputs).
        #[test]
        fn the_entry_angle_is_the_unique_root_and_moves_continuously(
            c in 0.0..2.0f64, phi in 0.0..45.0f64, kc in 0.0..50.0f64, kphi in 0.5..100.0f64,
            n in 0.4..1.6f64, d in 5.0..60.0f64, b in 1.0..20.0f64, share in 0.001..0.95f64,
            i in 0.0..0.99f64, k in 0.1..5.0f64,
        ) {
            let soil = soil(c, phi, kc, kphi, n);
            let slip = slip(i);
            let capacity = RigidWheel::new(d, b, 1.0).unwrap()
                .wong_reece_forces(&soil, slip, k, FRAC_PI_2).unwrap().vertical;
            let load = share * capacity;
            let wheel = RigidWheel::new(d, b, load).unwrap();
            let driven = wheel.wong_reece(&soil, slip, k).unwrap();
            proptest::prop_assert!((driven.forces.vertical - load).abs() <= 1e-9 * load);
            let t1 = driven.entry_angle;
            proptest::prop_assert!(t1 > 0.0 && t1 < FRAC_PI_2);
            let mut last = 0.0;
            for step in 1..=40 {
                let t = FRAC_PI_2 * f64::from(step) / 40.0;
                let v = wheel.wong_reece_forces(&soil, slip, k, t).unwrap().vertical;
                proptest::prop_assert!(v > last, "not increasing at {t}: {v} after {last}");
                proptest::prop_assert_eq!(v < load, t < t1);
                last = v;
            }
            let scale = load + driven.forces.drawbar_pull.abs();
            let heavier = RigidWheel::new(d, b, load * (1.0 + 1e-7)).unwrap()
                .wong_reece(&soil, slip, k).unwrap();
            proptest::prop_assert!((heavier.entry_angle - t1).abs() <= 1e-6 * t1);
            proptest::prop_assert!(heavier.entry_angle >= t1);
            proptest::prop_assert!((heavier.forces.drawbar_pull - driven.forces.drawbar_pull).abs() <= 1e-5 * scale);
            let slipping = wheel.wong_reece(&soil, Slip::new(i + 1e-7).unwrap(), k).unwrap();
            proptest::prop_assert!((slipping.entry_angle - t1).abs() <= 1e-5 * t1);
            proptest::prop_assert!((slipping.forces.drawbar_pull - driven.forces.drawbar_pull).abs() <= 1e-5 * scale);
        }
    }
}
