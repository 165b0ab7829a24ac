//! The complete BDTM soil and the thrust, sinkage and resistance it gives a contact patch.

use bekker_shear::{PeakRule, ShearCurve};

use crate::bevameter::Bevameter;
use crate::contact::Contact;
use crate::error::{SoilError, check_min, finite};
use crate::input::SoilInput;
use crate::mohr::{FrictionAngle, MohrCoulomb};
use crate::wong_reece::WongReece;

/// The soil inputs of BDTM as plain numbers, before validation. Units: inches, pounds-force,
/// psi, degrees. [`Soil::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SoilParams {
    /// Cohesion c, psi, ≥ 0.
    pub cohesion: f64,
    /// Angle of internal friction φ, degrees, in [0, 90).
    pub friction_angle_deg: f64,
    /// Cohesive modulus kc, lb/in^(n+1), ≥ 0.
    pub kc: f64,
    /// Frictional modulus kφ, lb/in^(n+2), ≥ 0 (kc and kφ not both 0).
    pub kphi: f64,
    /// Exponent of deformation n, dimensionless, > 0.
    pub n: f64,
    /// Bekker slippage coefficient K1, 1/in, > 0.
    pub k1: f64,
    /// Bekker slippage coefficient K2, dimensionless, in [1, 1e12].
    pub k2: f64,
    /// Janosi's shear deformation modulus K, in, > 0 (listed by the spreadsheet, used by none
    /// of its rows).
    pub shear_modulus_k: Option<f64>,
    /// Unit weight γ, lb/in³, ≥ 0 (listed by the spreadsheet, used by none of its rows).
    pub unit_weight: Option<f64>,
    /// Depth z at which the cone index is evaluated, in, ≥ 0 (the spreadsheet's z = 1).
    pub cone_depth: f64,
}

/// The soil thrust of eq. 19, split into its two terms (pounds-force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thrust {
    /// A·c, the cohesive part.
    pub cohesion: f64,
    /// W·tan φ, the frictional part.
    pub friction: f64,
    /// A·c + W·tan φ ("Avg Soil" in the spreadsheet).
    pub total: f64,
}

impl Thrust {
    /// Eq. 24 from this thrust, the grousers' h/b and arccot(h/b) in radians:
    /// A·c·(1 + 2h/b) + W·tan φ·(1 + 0.64·(h/b)·arccot(h/b)), lb. The kernel of
    /// [`Soil::grouser_thrust`], for batch evaluations that reuse arccot(h/b).
    #[inline]
    pub fn with_grousers(&self, h_over_b: f64, arccot: f64) -> f64 {
        self.cohesion * (1.0 + 2.0 * h_over_b) + self.friction * (1.0 + 0.64 * h_over_b * arccot)
    }
}

/// A validated BDTM soil: Mohr-Coulomb strength, Bevameter parameters, the K1/K2 shear curve
/// and the spreadsheet's other soil inputs.
///
/// ```
/// use bekker_soil::{Contact, Soil, SoilParams};
/// let soil = Soil::new(SoilParams {
///     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9,
///     k1: 0.3, k2: 2.0, shear_modulus_k: Some(2.0), unit_weight: Some(0.06), cone_depth: 1.0,
/// })?;
/// let track = Contact::new(3.0, 25.0, 2, 900.0)?;
/// // Eq. 19: A·c + W·tan φ = 150·0.2 + 900·tan 30° = 549.615 lb.
/// assert!((soil.thrust(&track)?.total - 549.6152422706632).abs() < 1e-9);
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Soil {
    mohr_coulomb: MohrCoulomb,
    bevameter: Bevameter,
    shear: ShearCurve,
    shear_modulus_k: Option<f64>,
    unit_weight: Option<f64>,
    cone_depth: f64,
    wong_reece: WongReece,
}

impl Soil {
    /// Validates every soil input; the error names the first field out of range.
    pub fn new(params: SoilParams) -> Result<Soil, SoilError> {
        let friction = FrictionAngle::from_degrees(params.friction_angle_deg)?;
        let mohr_coulomb = MohrCoulomb::new(params.cohesion, friction)?;
        let bevameter = Bevameter::new(params.kc, params.kphi, params.n)?;
        let shear = ShearCurve::new(params.k1, params.k2)?;
        let shear_modulus_k = params
            .shear_modulus_k
            .map(|k| SoilInput::ShearModulusK.check(k))
            .transpose()?;
        let unit_weight = params
            .unit_weight
            .map(|g| SoilInput::UnitWeight.check(g))
            .transpose()?;
        let cone_depth = SoilInput::ConeDepth.check(params.cone_depth)?;
        Ok(Soil {
            mohr_coulomb,
            bevameter,
            shear,
            shear_modulus_k,
            unit_weight,
            cone_depth,
            wong_reece: WongReece::default(),
        })
    }

    /// Sets this soil's inputs to `params`: afterwards it equals `Soil::new(params)` with its
    /// Wong-Reece coefficients, or, when `Soil::new(params)` fails, the call returns that
    /// error and the soil is unchanged. Only the parts whose inputs changed (by their bits)
    /// are computed, so a caller that moves a few inputs of many soils (a sweep, the samples
    /// of a risk analysis) pays only for the parts it moves. The shear curve keeps its peak
    /// rule when K2 is unchanged (and K1 too, for a tabulated rule); otherwise it is built
    /// with the analytic peak.
    ///
    /// ```
    /// use bekker_soil::{Soil, SoilParams};
    /// let params = SoilParams {
    ///     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9,
    ///     k1: 0.3, k2: 2.0, shear_modulus_k: None, unit_weight: None, cone_depth: 1.0,
    /// };
    /// let mut soil = Soil::new(params)?;
    /// let wetter = SoilParams { cohesion: 0.5, kc: 10.0, ..params };
    /// soil.set_params(wetter)?;
    /// assert_eq!(soil, Soil::new(wetter)?);
    /// assert!(soil.set_params(SoilParams { n: 0.0, ..params }).is_err());
    /// assert_eq!(soil, Soil::new(wetter)?);
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn set_params(&mut self, params: SoilParams) -> Result<(), SoilError> {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let optional = |old: Option<f64>, new: Option<f64>| match (old, new) {
            (Some(a), Some(b)) => same(a, b),
            (None, None) => true,
            _ => false,
        };
        // An input out of range: the error of `Soil::new`, which names the first such field.
        let refused = |e: SoilError| Soil::new(params).err().unwrap_or(e);
        let line = self.mohr_coulomb;
        let friction = if same(line.friction().degrees(), params.friction_angle_deg) {
            line.friction()
        } else {
            FrictionAngle::from_degrees(params.friction_angle_deg).map_err(refused)?
        };
        let mohr_coulomb = if same(line.cohesion(), params.cohesion) && friction == line.friction()
        {
            line
        } else {
            MohrCoulomb::new(params.cohesion, friction).map_err(refused)?
        };
        let b = self.bevameter;
        let bevameter = if !same(b.n(), params.n) {
            Bevameter::new(params.kc, params.kphi, params.n).map_err(refused)?
        } else if same(b.kc(), params.kc) && same(b.kphi(), params.kphi) {
            b
        } else {
            b.with_moduli(params.kc, params.kphi).map_err(refused)?
        };
        let curve = self.shear;
        let shear = if !same(curve.k2(), params.k2) {
            ShearCurve::new(params.k1, params.k2).map_err(|e| refused(e.into()))?
        } else if same(curve.k1(), params.k1) {
            curve
        } else if curve.peak_rule() == PeakRule::Analytic {
            curve.with_k1(params.k1).map_err(|e| refused(e.into()))?
        } else {
            ShearCurve::new(params.k1, params.k2).map_err(|e| refused(e.into()))?
        };
        if !(optional(self.shear_modulus_k, params.shear_modulus_k)
            && optional(self.unit_weight, params.unit_weight)
            && same(self.cone_depth, params.cone_depth))
        {
            *self = Soil::new(params)?.with_wong_reece(self.wong_reece);
            return Ok(());
        }
        self.mohr_coulomb = mohr_coulomb;
        self.bevameter = bevameter;
        self.shear = shear;
        Ok(())
    }

    /// The inputs this soil was built from.
    pub fn params(&self) -> SoilParams {
        SoilParams {
            cohesion: self.mohr_coulomb.cohesion(),
            friction_angle_deg: self.mohr_coulomb.friction().degrees(),
            kc: self.bevameter.kc(),
            kphi: self.bevameter.kphi(),
            n: self.bevameter.n(),
            k1: self.shear.k1(),
            k2: self.shear.k2(),
            shear_modulus_k: self.shear_modulus_k,
            unit_weight: self.unit_weight,
            cone_depth: self.cone_depth,
        }
    }

    /// The Mohr-Coulomb failure line.
    pub fn mohr_coulomb(&self) -> &MohrCoulomb {
        &self.mohr_coulomb
    }

    /// The Bevameter parameters.
    pub fn bevameter(&self) -> &Bevameter {
        &self.bevameter
    }

    /// The K1/K2 shear-displacement curve.
    pub fn shear(&self) -> &ShearCurve {
        &self.shear
    }

    /// The same soil with another shear curve (for example one with the spreadsheet's
    /// tabulated peak rule).
    pub fn with_shear(self, shear: ShearCurve) -> Soil {
        Soil { shear, ..self }
    }

    /// Replaces the shear-displacement curve in place: [`Soil::with_shear`] for a soil that
    /// is updated sample by sample.
    pub fn set_shear(&mut self, shear: ShearCurve) {
        self.shear = shear;
    }

    /// Janosi's K in inches, when given.
    pub fn shear_modulus_k(&self) -> Option<f64> {
        self.shear_modulus_k
    }

    /// The unit weight γ in lb/in³, when given.
    pub fn unit_weight(&self) -> Option<f64> {
        self.unit_weight
    }

    /// The coefficients of Wong and Reece's driven rigid wheel (the defaults for sand unless
    /// [`Soil::with_wong_reece`] set others).
    pub fn wong_reece(&self) -> WongReece {
        self.wong_reece
    }

    /// The same soil with other coefficients for Wong and Reece's driven rigid wheel.
    pub fn with_wong_reece(self, wong_reece: WongReece) -> Soil {
        Soil { wong_reece, ..self }
    }

    /// Replaces Wong and Reece's coefficients in place (see [`Soil::with_wong_reece`]).
    pub fn set_wong_reece(&mut self, wong_reece: WongReece) {
        self.wong_reece = wong_reece;
    }

    /// The cone-index depth z, in inches.
    pub fn cone_depth(&self) -> f64 {
        self.cone_depth
    }

    /// The soil thrust H = A·c + W·tan φ of eq. 19 (lb).
    pub fn thrust(&self, contact: &Contact) -> Result<Thrust, SoilError> {
        let cohesion = contact.area() * self.mohr_coulomb.cohesion();
        let friction = contact.weight() * self.mohr_coulomb.friction().tan();
        Ok(Thrust {
            cohesion,
            friction,
            total: finite("thrust_total", cohesion + friction)?,
        })
    }

    /// The soil strength τmax = c + p·tan φ (psi, eq. 8) at the contact's mean pressure.
    pub fn strength(&self, contact: &Contact) -> Result<f64, SoilError> {
        self.mohr_coulomb.strength(contact.pressure())
    }

    /// The sinkage z = (p / (kc/b + kφ))^(1/n) of eq. 22 (in).
    pub fn sinkage(&self, contact: &Contact) -> Result<f64, SoilError> {
        self.bevameter.sinkage(contact.pressure(), contact.width())
    }

    /// The spreadsheet's compaction resistance (lb, eq. 23 with the exponent restored): the
    /// TOTAL weight W over the length l of one print,
    /// Rc = (W/l)^((n+1)/n) / ((n+1)·(kc + b·kφ)^(1/n)).
    ///
    /// This is what BDTM prints. It equals N^(1/n) times
    /// [`Soil::compaction_resistance_per_track`], Bekker's sum over N prints carrying W/N
    /// each: a quirk of the spreadsheet, kept so that its numbers reproduce.
    pub fn compaction_resistance(&self, contact: &Contact) -> Result<f64, SoilError> {
        self.bevameter
            .compaction_resistance(contact.weight(), contact.width(), contact.length())
    }

    /// Bekker's compaction resistance summed over N prints that each carry W/N (lb).
    pub fn compaction_resistance_per_track(&self, contact: &Contact) -> Result<f64, SoilError> {
        let count = f64::from(contact.count());
        let one = self.bevameter.compaction_resistance(
            contact.weight() / count,
            contact.width(),
            contact.length(),
        )?;
        finite("compaction_resistance", count * one)
    }

    /// The thrust with grousers or tread of height `grouser_height` ≥ 0 (in), eq. 24 summed
    /// over N prints that each carry W/N (lb):
    /// H_g = A·c·(1 + 2h/b) + W·tan φ·(1 + 0.64·(h/b)·arccot(h/b)), arccot in radians.
    pub fn grouser_thrust(&self, contact: &Contact, grouser_height: f64) -> Result<f64, SoilError> {
        let h = check_min(
            "grouser_height",
            grouser_height,
            0.0,
            false,
            "[0, inf)",
            "in",
        )?;
        let b = contact.width();
        let ratio = h / b;
        // arccot(h/b) = atan2(b, h), which is π/2 at h = 0 and needs no division by h.
        let arccot = b.atan2(h);
        let thrust = self.thrust(contact)?;
        finite("grouser_thrust", thrust.with_grousers(ratio, arccot))
    }
}
