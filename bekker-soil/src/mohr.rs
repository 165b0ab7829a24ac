//! Mohr-Coulomb strength (eq. 8) and the friction angle newtype.

use crate::error::{SoilError, check_min};
use crate::input::SoilInput;

/// An angle of internal friction φ in [0°, 90°), with its tangent computed once.
///
/// Degrees at the boundary, radians inside: the newtype exists so that a tangent is never
/// taken of an angle in the wrong unit.
///
/// ```
/// use bekker_soil::FrictionAngle;
/// let phi = FrictionAngle::from_degrees(30.0)?;
/// assert!((phi.tan() - 3f64.sqrt() / 3.0).abs() < 1e-15);
/// assert!(FrictionAngle::from_degrees(90.0).is_err());
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionAngle {
    degrees: f64,
    tan: f64,
}

impl FrictionAngle {
    /// Validates an angle in degrees: a finite number in [0, 90).
    pub fn from_degrees(degrees: f64) -> Result<FrictionAngle, SoilError> {
        let degrees = SoilInput::FrictionAngleDeg.check(degrees)?;
        Ok(FrictionAngle {
            degrees,
            tan: degrees.to_radians().tan(),
        })
    }

    /// The angle in degrees, in [0, 90).
    pub fn degrees(self) -> f64 {
        self.degrees
    }

    /// The angle in radians, in [0, π/2).
    pub fn radians(self) -> f64 {
        self.degrees.to_radians()
    }

    /// tan φ, a finite number ≥ 0.
    pub fn tan(self) -> f64 {
        self.tan
    }
}

/// The Mohr-Coulomb failure line τmax = c + p·tan φ (eq. 8).
///
/// ```
/// use bekker_soil::{FrictionAngle, MohrCoulomb};
/// let line = MohrCoulomb::new(0.2, FrictionAngle::from_degrees(30.0)?)?;
/// // τmax at the spreadsheet track's 6 psi: 0.2 + 6·tan 30° = 3.6641 psi.
/// assert!((line.strength(6.0)? - 3.664101615137754).abs() < 1e-12);
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MohrCoulomb {
    cohesion: f64,
    friction: FrictionAngle,
}

impl MohrCoulomb {
    /// Validates a cohesion c (psi, finite, ≥ 0) and pairs it with a friction angle.
    pub fn new(cohesion: f64, friction: FrictionAngle) -> Result<MohrCoulomb, SoilError> {
        let cohesion = SoilInput::Cohesion.check(cohesion)?;
        Ok(MohrCoulomb { cohesion, friction })
    }

    /// The cohesion c, in psi.
    pub fn cohesion(&self) -> f64 {
        self.cohesion
    }

    /// The friction angle φ.
    pub fn friction(&self) -> FrictionAngle {
        self.friction
    }

    /// The soil strength τmax = c + p·tan φ (psi) at a normal pressure `pressure` ≥ 0 (psi).
    pub fn strength(&self, pressure: f64) -> Result<f64, SoilError> {
        let pressure = check_min("pressure", pressure, 0.0, false, "[0, inf)", "psi")?;
        crate::error::finite(
            "soil_strength",
            self.cohesion + pressure * self.friction.tan,
        )
    }
}
