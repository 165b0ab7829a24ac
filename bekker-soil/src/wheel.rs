//! Beyond the spreadsheet: Janosi-Hanamoto thrust, and Bekker's rigid wheel with its
//! compaction and bulldozing resistances (Bekker's rigid wheel as Wong gives it, *Theory of
//! Ground Vehicles*, ch. 2).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use bekker_shear::Slip;

use crate::contact::Contact;
use crate::error::{SoilError, check_min, finite};
use crate::input::SoilInput;
use crate::soil::Soil;

impl Soil {
    /// Janosi-Hanamoto's thrust (lb) of a contact at slip `slip` with shear deformation modulus
    /// `modulus_k` > 0 (in): H_J = (A·c + W·tan φ)·[1 − K/(i·l)·(1 − e^(−i·l/K))], with its
    /// limit 0 at zero slip. It tends to A·c + W·tan φ as i·l/K grows.
    ///
    /// ```
    /// use bekker_shear::Slip;
    /// use bekker_soil::{Contact, Soil, SoilParams};
    /// let soil = Soil::new(SoilParams {
    ///     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: Some(2.0), unit_weight: None, cone_depth: 1.0,
    /// })?;
    /// let track = Contact::new(3.0, 25.0, 2, 900.0)?;
    /// // i·l/K = 0.2·25/2 = 2.5: 549.615·(1 − (1 − e^−2.5)/2.5) = 549.615·0.63283 = 347.81 lb.
    /// let h = soil.janosi_thrust(&track, Slip::new(0.2)?, 2.0)?;
    /// assert!((h - 347.81).abs() < 0.01);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn janosi_thrust(
        &self,
        contact: &Contact,
        slip: Slip,
        modulus_k: f64,
    ) -> Result<f64, SoilError> {
        let k = SoilInput::ShearModulusK.check(modulus_k)?;
        let total = self.thrust(contact)?.total;
        let t = slip.get() * contact.length() / k;
        finite("thrust_janosi", total * janosi_factor(t))
    }
}

/// 1 − (1 − e^(−t))/t for t ≥ 0, without cancellation: its series t/2 − t²/6 + t³/24 − …
/// (the k-th term (−1)^(k+1)·t^k/(k+1)!) below t = 0.5, the closed form above.
pub fn janosi_factor(t: f64) -> f64 {
    if t == 0.0 {
        return 0.0;
    }
    if t >= 0.5 {
        return 1.0 + (-t).exp_m1() / t;
    }
    let mut term = t / 2.0;
    let mut sum = 0.0;
    for k in 1..40u32 {
        sum += term;
        if term.abs() <= 1e-18 * sum.abs() {
            break;
        }
        term *= -t / f64::from(k + 2);
    }
    sum
}

/// Bekker's rigid wheel of diameter D and width b under a wheel load W_w, on a soil.
///
/// Valid for small sinkage and n < 3; a sinkage ([`WheelContact::sinkage`]) beyond D/4 deserves a warning,
/// and a sinkage beyond D/2 is outside the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidWheel {
    diameter: f64,
    width: f64,
    load: f64,
}

/// What a rigid wheel does to the soil.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Sinkage z_w, in.
    pub sinkage: f64,
    /// Contact angle α = arccos(1 − 2·z_w/D), radians.
    pub contact_angle: f64,
    /// Contact arc length l_w = (D/2)·α, in.
    pub contact_length: f64,
    /// Compaction resistance of the wheel, lb.
    pub compaction_resistance: f64,
}

impl RigidWheel {
    /// Validates a wheel: diameter and width (in) and load (lb), each finite and > 0.
    pub fn new(diameter: f64, width: f64, load: f64) -> Result<RigidWheel, SoilError> {
        Ok(RigidWheel {
            diameter: check_min("diameter", diameter, 0.0, true, "(0, inf)", "in")?,
            width: check_min("width", width, 0.0, true, "(0, inf)", "in")?,
            load: check_min("weight", load, 0.0, true, "(0, inf)", "lb")?,
        })
    }

    /// The diameter D, in.
    pub fn diameter(&self) -> f64 {
        self.diameter
    }

    /// The width b, in.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The wheel load W_w, lb.
    pub fn load(&self) -> f64 {
        self.load
    }

    /// Bekker's sinkage, contact and compaction resistance on `soil`:
    /// z_w = [3·W_w / ((3 − n)·(kc + b·kφ)·√D)]^(2/(2n+1)) and
    /// Rc_w = (3·W_w/((3 − n)·√D))^((2n+2)/(2n+1)) / ((n + 1)·(kc + b·kφ)^(1/(2n+1))).
    /// Fails for n ≥ 3 and for a sinkage beyond D/2, where the model has no meaning.
    ///
    /// ```
    /// use bekker_soil::{RigidWheel, Soil, SoilParams};
    /// let soil = Soil::new(SoilParams {
    ///     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: None, unit_weight: None, cone_depth: 1.0,
    /// })?;
    /// let wheel = RigidWheel::new(20.0, 4.0, 225.0)?.contact(&soil)?;
    /// assert!(wheel.sinkage > 0.0 && wheel.sinkage < 5.0);
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn contact(&self, soil: &Soil) -> Result<WheelContact, SoilError> {
        let bevameter = soil.bevameter();
        let n = bevameter.n();
        if n >= 3.0 {
            return Err(SoilError::OutOfRange {
                field: "n",
                value: n,
                allowed: "(0, 3) for Bekker's rigid wheel (its sinkage formula needs 3 − n > 0)",
                unit: "",
            });
        }
        let stiffness = bevameter.kc() + self.width * bevameter.kphi();
        // ln(3·W_w/((3 − n)·√D)), shared by both formulas.
        let log_load = (3.0 * self.load).ln() - (3.0 - n).ln() - 0.5 * self.diameter.ln();
        let sinkage = finite(
            "wheel_sinkage",
            ((log_load - stiffness.ln()) * 2.0 / (2.0 * n + 1.0)).exp(),
        )?;
        let compaction_resistance = finite(
            "wheel_compaction_resistance",
            ((2.0 * n + 2.0) / (2.0 * n + 1.0) * log_load
                - stiffness.ln() / (2.0 * n + 1.0)
                - (n + 1.0).ln())
            .exp(),
        )?;
        if sinkage > self.diameter / 2.0 {
            return Err(SoilError::OutOfRange {
                field: "wheel_sinkage",
                value: sinkage,
                allowed: "at most D/2 for Bekker's rigid wheel (a larger wheel or a lighter load is needed)",
                unit: "in",
            });
        }
        let contact_angle = (1.0 - 2.0 * sinkage / self.diameter)
            .clamp(-1.0, 1.0)
            .acos();
        Ok(WheelContact {
            sinkage,
            contact_angle,
            contact_length: self.diameter / 2.0 * contact_angle,
            compaction_resistance,
        })
    }

    /// Bekker's bulldozing resistance of the wheel (lb) at sinkage `contact.sinkage` on a soil
    /// with unit weight γ (lb/in³), with Vesić's N_γ: see
    /// [`RigidWheel::bulldozing_resistance_with`].
    pub fn bulldozing_resistance(
        &self,
        soil: &Soil,
        contact: &WheelContact,
        unit_weight: f64,
    ) -> Result<f64, SoilError> {
        self.bulldozing_resistance_with(soil, contact, unit_weight, NGamma::Vesic)
    }

    /// Bekker's bulldozing resistance of the wheel (lb) at sinkage `contact.sinkage` on a soil
    /// with unit weight γ (lb/in³):
    /// R_b = b·sin(α + φ)/(2·sin α·cos φ)·(2·z·c·K_c + γ·z²·K_γ) + (l_o³·γ/3)·(π/2 − φ)
    ///       + c·l_o²·(1 + tan(π/4 + φ/2)), with l_o = z·tan²(π/4 − φ/2),
    /// K_c = (N_c − tan φ)·cos² φ, K_γ = (2·N_γ/tan φ + 1)·cos² φ, Terzaghi's N_c, N_q (see
    /// [`bearing_capacity_factors`]) and the N_γ of `n_gamma`.
    pub fn bulldozing_resistance_with(
        &self,
        soil: &Soil,
        contact: &WheelContact,
        unit_weight: f64,
        n_gamma: NGamma,
    ) -> Result<f64, SoilError> {
        let gamma = SoilInput::UnitWeight.check(unit_weight)?;
        let c = soil.mohr_coulomb().cohesion();
        let phi = soil.mohr_coulomb().friction().radians();
        let (nc, _, _) = bearing_capacity_factors(phi);
        let two_ngamma_over_tan = n_gamma.two_over_tan(phi);
        if !(nc.is_finite() && two_ngamma_over_tan.is_finite()) {
            return Err(SoilError::BearingFactorsUndefined {
                phi_deg: soil.mohr_coulomb().friction().degrees(),
            });
        }
        let cos2 = phi.cos().powi(2);
        let kc = (nc - phi.tan()) * cos2;
        let kgamma = (two_ngamma_over_tan + 1.0) * cos2;
        let z = contact.sinkage;
        let alpha = contact.contact_angle;
        if z == 0.0 || alpha == 0.0 {
            return Ok(0.0);
        }
        let lo = z * (FRAC_PI_4 - phi / 2.0).tan().powi(2);
        let wedge = self.width * (alpha + phi).sin() / (2.0 * alpha.sin() * phi.cos())
            * (2.0 * z * c * kc + gamma * z * z * kgamma);
        let rest = lo.powi(3) * gamma / 3.0 * (FRAC_PI_2 - phi)
            + c * lo * lo * (1.0 + (FRAC_PI_4 + phi / 2.0).tan());
        finite("wheel_bulldozing_resistance", wedge + rest)
    }
}

/// Terzaghi's bearing-capacity factors at a friction angle φ (radians) in [0, π/2):
/// N_q = e^(2·(3π/4 − φ/2)·tan φ) / (2·cos²(π/4 + φ/2)), N_c = (N_q − 1)·cot φ (its limit
/// 3π/2 + 1 = 5.71 at φ = 0), and 2·N_γ/tan φ = 4·(N_q + 1) from Vesić's
/// N_γ = 2·(N_q + 1)·tan φ (returned divided by tan φ so that it stays finite at φ = 0).
/// Returns (N_c, N_q, 2·N_γ/tan φ).
///
/// ```
/// use bekker_soil::bearing_capacity_factors;
/// // Terzaghi's table: N_c = 5.7, N_q = 1.0 at 0°; N_c = 37.2, N_q = 22.5 at 30°.
/// let (nc, nq, _) = bearing_capacity_factors(0.0);
/// assert!((nc - 5.71).abs() < 0.01 && (nq - 1.0).abs() < 1e-12);
/// let (nc, nq, _) = bearing_capacity_factors(30f64.to_radians());
/// assert!((nc - 37.2).abs() < 0.1 && (nq - 22.5).abs() < 0.1);
/// ```
pub fn bearing_capacity_factors(phi: f64) -> (f64, f64, f64) {
    let nq = (2.0 * (3.0 * FRAC_PI_4 - phi / 2.0) * phi.tan()).exp()
        / (2.0 * (FRAC_PI_4 + phi / 2.0).cos().powi(2));
    let nc = if phi.abs() < 1e-6 {
        // The limit of (N_q − 1)/tan φ: 3π/2 + 1, with the first-order term.
        1.5 * std::f64::consts::PI
            + 1.0
            + phi * (9.0 * std::f64::consts::PI.powi(2) / 8.0 + 3.0 * std::f64::consts::FRAC_PI_2)
    } else {
        (nq - 1.0) / phi.tan()
    };
    (nc, nq, 4.0 * (nq + 1.0))
}

/// Which N_γ the bearing-capacity terms use, each named by its source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NGamma {
    /// Vesić's N_γ = 2·(N_q + 1)·tan φ (A. S. Vesić, "Analysis of ultimate loads of shallow
    /// foundations", J. Soil Mech. Found. Div. ASCE 99, 1973), as Wong's *Theory of Ground
    /// Vehicles* uses it for Bekker's bulldozing.
    #[default]
    Vesic,
    /// N_γ = 2·(N_q + 1)·tan φ/(1 + 0.4·sin 4φ), the form of NASA's terramechanics white paper
    /// for the Lunar Terrain Vehicle.
    Ltv,
}

impl NGamma {
    /// The name used in scenario files: `vesic` or `ltv`.
    pub fn as_str(self) -> &'static str {
        match self {
            NGamma::Vesic => "vesic",
            NGamma::Ltv => "ltv",
        }
    }

    /// 2·N_γ/tan φ at a friction angle φ (radians) in [0, π/2), which stays finite at φ = 0:
    /// 4·(N_q + 1), divided by 1 + 0.4·sin 4φ for the LTV form.
    ///
    /// ```
    /// use bekker_soil::{NGamma, bearing_capacity_factors};
    /// let phi = 30f64.to_radians();
    /// let (_, nq, vesic) = bearing_capacity_factors(phi);
    /// assert_eq!(NGamma::Vesic.two_over_tan(phi), vesic);
    /// // sin 120° = √3/2: the LTV form divides by 1 + 0.2·√3.
    /// let ltv = NGamma::Ltv.two_over_tan(phi);
    /// assert!((ltv - 4.0 * (nq + 1.0) / (1.0 + 0.2 * 3f64.sqrt())).abs() < 1e-12 * ltv);
    /// ```
    pub fn two_over_tan(self, phi: f64) -> f64 {
        let (_, nq, vesic) = bearing_capacity_factors(phi);
        debug_assert!(!vesic.is_finite() || (vesic - 4.0 * (nq + 1.0)).abs() <= 1e-12 * vesic);
        match self {
            NGamma::Vesic => vesic,
            NGamma::Ltv => vesic / (1.0 + 0.4 * (4.0 * phi).sin()),
        }
    }

    /// N_γ itself at φ (radians).
    pub fn value(self, phi: f64) -> f64 {
        self.two_over_tan(phi) * phi.tan() / 2.0
    }
}

impl Soil {
    /// Terzaghi's bearing capacity (psi) of a strip footing of width `width` (in, > 0) at the
    /// depth `depth` (in, ≥ 0) in this soil of unit weight `unit_weight` (lb/in³, ≥ 0):
    /// q = c·N_c + γ·z·N_q + ½·γ·b·N_γ, with Terzaghi's N_c, N_q and the N_γ of `n_gamma`.
    ///
    /// ```
    /// use bekker_soil::{NGamma, Soil, SoilParams};
    /// let clay = Soil::new(SoilParams {
    ///     cohesion: 1.0, friction_angle_deg: 0.0, kc: 20.0, kphi: 3.0, n: 0.9,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: None, unit_weight: None, cone_depth: 1.0,
    /// })?;
    /// // φ = 0: N_c = 3π/2 + 1, N_q = 1, N_γ = 0, so q = 5.712·c + γ·z.
    /// let q = clay.bearing_capacity(3.0, 2.0, 0.06, NGamma::Vesic)?;
    /// assert!((q - (1.5 * std::f64::consts::PI + 1.0 + 0.12)).abs() < 1e-12);
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn bearing_capacity(
        &self,
        width: f64,
        depth: f64,
        unit_weight: f64,
        n_gamma: NGamma,
    ) -> Result<f64, SoilError> {
        let b = check_min("width", width, 0.0, true, "(0, inf)", "in")?;
        let z = check_min("sinkage", depth, 0.0, false, "[0, inf)", "in")?;
        let gamma = SoilInput::UnitWeight.check(unit_weight)?;
        let phi = self.mohr_coulomb().friction().radians();
        let (nc, nq, _) = bearing_capacity_factors(phi);
        let n_g = n_gamma.value(phi);
        if !(nc.is_finite() && nq.is_finite() && n_g.is_finite()) {
            return Err(SoilError::BearingFactorsUndefined {
                phi_deg: self.mohr_coulomb().friction().degrees(),
            });
        }
        let c = self.mohr_coulomb().cohesion();
        finite(
            "bearing_capacity",
            c * nc + gamma * z * nq + 0.5 * gamma * b * n_g,
        )
    }
}
