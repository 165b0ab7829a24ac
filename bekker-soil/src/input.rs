//! The soil inputs, each with its allowed range, stated once and unit-free: this crate
//! validates with it, and a front end checks a value in its own unit system with it before
//! converting (the bounds are 0, 90° and infinity, which no unit changes).

use crate::SoilError;

/// An allowed range of a [`SoilInput`]: finite values above `lower` (or equal to it where
/// `lower_included`) and below `upper` (never equal: every upper bound of BDTM's soil inputs is
/// open).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The lower bound, finite.
    pub lower: f64,
    /// Whether the lower bound itself is allowed.
    pub lower_included: bool,
    /// The upper bound (excluded; infinity for none).
    pub upper: f64,
}

impl Bounds {
    /// Whether `value` lies in the range (NaN and infinities never do). Without branches, so
    /// that a loop over many values vectorises: NaN fails every comparison, −inf the lower
    /// bound (which is finite) and +inf the upper one (which is excluded).
    #[inline]
    pub fn contains(&self, value: f64) -> bool {
        let above = (value > self.lower) | (self.lower_included & (value == self.lower));
        above & (value < self.upper)
    }
}

/// A soil input of BDTM (the shear curve's K1 and K2 are `bekker_shear::ShearInput`s).
///
/// ```
/// use bekker_soil::SoilInput;
/// assert_eq!(SoilInput::FrictionAngleDeg.allowed(), "[0, 90)");
/// assert!(SoilInput::Kc.contains(0.0) && !SoilInput::N.contains(0.0));
/// assert_eq!(SoilInput::Kphi.unit(), "lb/in^(n+2)");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SoilInput {
    /// Cohesion c, psi, ≥ 0.
    Cohesion,
    /// Angle of internal friction φ, degrees, in [0, 90).
    FrictionAngleDeg,
    /// Cohesive modulus kc, lb/in^(n+1), ≥ 0.
    Kc,
    /// Frictional modulus kφ, lb/in^(n+2), ≥ 0.
    Kphi,
    /// Exponent of deformation n, > 0.
    N,
    /// Janosi's shear deformation modulus K, in, > 0.
    ShearModulusK,
    /// Unit weight γ, lb/in³, ≥ 0.
    UnitWeight,
    /// Depth of the cone index, in, ≥ 0.
    ConeDepth,
    /// Wong and Reece's a0 of the angle of maximum stress θm = (a0 + a1·i)·θ1, dimensionless,
    /// in (0, 1).
    ThetaMA0,
    /// Wong and Reece's a1 of the angle of maximum stress θm = (a0 + a1·i)·θ1, dimensionless,
    /// in [0, 1).
    ThetaMA1,
    /// The slip-sinkage coefficient n1 of n(i) = n + n1·i (Ding et al.), dimensionless, ≥ 0.
    SlipSinkageN1,
}

impl SoilInput {
    /// The input's name as a user writes it (`friction_angle_deg`).
    pub fn name(self) -> &'static str {
        match self {
            SoilInput::Cohesion => "cohesion",
            SoilInput::FrictionAngleDeg => "friction_angle_deg",
            SoilInput::Kc => "kc",
            SoilInput::Kphi => "kphi",
            SoilInput::N => "n",
            SoilInput::ShearModulusK => "shear_modulus_k",
            SoilInput::UnitWeight => "unit_weight",
            SoilInput::ConeDepth => "cone_depth",
            SoilInput::ThetaMA0 => "theta_m_a0",
            SoilInput::ThetaMA1 => "theta_m_a1",
            SoilInput::SlipSinkageN1 => "slip_sinkage_n1",
        }
    }

    /// The allowed range, unit-free: `(0, inf)`, `[0, inf)`, `[0, 90)`, `(0, 1)` or `[0, 1)`.
    pub fn allowed(self) -> &'static str {
        match self {
            SoilInput::FrictionAngleDeg => "[0, 90)",
            SoilInput::ThetaMA0 => "(0, 1)",
            SoilInput::ThetaMA1 => "[0, 1)",
            SoilInput::N | SoilInput::ShearModulusK => "(0, inf)",
            SoilInput::Cohesion
            | SoilInput::Kc
            | SoilInput::Kphi
            | SoilInput::UnitWeight
            | SoilInput::ConeDepth
            | SoilInput::SlipSinkageN1 => "[0, inf)",
        }
    }

    /// Whether `value` lies in the allowed range (NaN and infinities never do).
    #[inline]
    pub fn contains(self, value: f64) -> bool {
        self.bounds().contains(value)
    }

    /// The allowed range as numbers, which [`SoilInput::contains`] checks and
    /// [`SoilInput::allowed`] writes out: for a caller that checks many values of one input
    /// (a batch's lanes) without a `match` per value.
    ///
    /// ```
    /// use bekker_soil::SoilInput;
    /// let phi = SoilInput::FrictionAngleDeg.bounds();
    /// assert!(phi.contains(0.0) && phi.contains(89.9) && !phi.contains(90.0));
    /// ```
    #[inline]
    pub const fn bounds(self) -> Bounds {
        let (lower, lower_included, upper) = match self {
            SoilInput::FrictionAngleDeg => (0.0, true, 90.0),
            SoilInput::ThetaMA0 => (0.0, false, 1.0),
            SoilInput::ThetaMA1 => (0.0, true, 1.0),
            SoilInput::N | SoilInput::ShearModulusK => (0.0, false, f64::INFINITY),
            SoilInput::Cohesion
            | SoilInput::Kc
            | SoilInput::Kphi
            | SoilInput::UnitWeight
            | SoilInput::ConeDepth
            | SoilInput::SlipSinkageN1 => (0.0, true, f64::INFINITY),
        };
        Bounds {
            lower,
            lower_included,
            upper,
        }
    }

    /// The unit of this crate's system (`psi`, `degrees`, `lb/in^(n+1)`, …).
    pub fn unit(self) -> &'static str {
        match self {
            SoilInput::Cohesion => "psi",
            SoilInput::FrictionAngleDeg => "degrees",
            SoilInput::Kc => "lb/in^(n+1)",
            SoilInput::Kphi => "lb/in^(n+2)",
            SoilInput::N | SoilInput::ThetaMA0 | SoilInput::ThetaMA1 | SoilInput::SlipSinkageN1 => {
                "(dimensionless)"
            }
            SoilInput::ShearModulusK | SoilInput::ConeDepth => "in",
            SoilInput::UnitWeight => "lb/in^3",
        }
    }

    /// `value` when it lies in the allowed range, else the error that names the input.
    pub(crate) fn check(self, value: f64) -> Result<f64, SoilError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(SoilError::OutOfRange {
                field: self.name(),
                value,
                allowed: self.allowed(),
                unit: self.unit(),
            })
        }
    }
}
