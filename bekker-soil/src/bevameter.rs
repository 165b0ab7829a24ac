//! Bevameter pressure-sinkage parameters and the sinkage and compaction they predict.

use crate::SoilInput;
use crate::error::{SoilError, check_min, finite};

/// Bekker's pressure-sinkage parameters p = (kc/b + kφ)·z^n, from Bevameter plate tests.
///
/// - `kc`: cohesive modulus, lb/in^(n+1), finite, ≥ 0;
/// - `kphi`: frictional modulus, lb/in^(n+2), finite, ≥ 0 (not both 0);
/// - `n`: exponent of deformation, dimensionless, finite, > 0.
///
/// ```
/// use bekker_soil::Bevameter;
/// let soil = Bevameter::new(20.0, 3.0, 0.9)?;
/// // The spreadsheet track: 6 psi under a 3 in wide track, z = (6 / (20/3 + 3))^(1/0.9).
/// assert!((soil.sinkage(6.0, 3.0)? - 0.5886546290452669).abs() < 1e-12);
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bevameter {
    kc: f64,
    kphi: f64,
    n: f64,
    /// ln(n + 1), used by every compaction resistance.
    ln_n1: f64,
}

impl Bevameter {
    /// Validates the three parameters (ranges in the type's documentation).
    pub fn new(kc: f64, kphi: f64, n: f64) -> Result<Bevameter, SoilError> {
        let kc = SoilInput::Kc.check(kc)?;
        let kphi = SoilInput::Kphi.check(kphi)?;
        let n = SoilInput::N.check(n)?;
        if kc == 0.0 && kphi == 0.0 {
            return Err(SoilError::NoBearingStrength);
        }
        Ok(Bevameter {
            kc,
            kphi,
            n,
            ln_n1: (n + 1.0).ln(),
        })
    }

    /// The same n with other moduli, validated as [`Bevameter::new`] validates them (the
    /// same value or the same error), without computing ln(n + 1) again.
    ///
    /// ```
    /// use bekker_soil::Bevameter;
    /// let soil = Bevameter::new(20.0, 3.0, 0.9)?;
    /// assert_eq!(soil.with_moduli(10.0, 2.0)?, Bevameter::new(10.0, 2.0, 0.9)?);
    /// assert!(soil.with_moduli(0.0, 0.0).is_err());
    /// # Ok::<(), bekker_soil::SoilError>(())
    /// ```
    pub fn with_moduli(self, kc: f64, kphi: f64) -> Result<Bevameter, SoilError> {
        let kc = SoilInput::Kc.check(kc)?;
        let kphi = SoilInput::Kphi.check(kphi)?;
        if kc == 0.0 && kphi == 0.0 {
            return Err(SoilError::NoBearingStrength);
        }
        Ok(Bevameter { kc, kphi, ..self })
    }

    /// kc, in lb/in^(n+1).
    pub fn kc(&self) -> f64 {
        self.kc
    }

    /// kφ, in lb/in^(n+2).
    pub fn kphi(&self) -> f64 {
        self.kphi
    }

    /// n, dimensionless.
    pub fn n(&self) -> f64 {
        self.n
    }

    /// The plate modulus kc/b + kφ (lb/in^(n+2)) for a plate or track of width `width` > 0 (in).
    pub fn modulus(&self, width: f64) -> Result<f64, SoilError> {
        let width = check_width(width)?;
        finite("modulus", self.kc / width + self.kphi)
    }

    /// The sinkage z = (p / (kc/b + kφ))^(1/n) (in, eq. 22) under a pressure `pressure` ≥ 0
    /// (psi) on a width `width` > 0 (in).
    pub fn sinkage(&self, pressure: f64, width: f64) -> Result<f64, SoilError> {
        let pressure = check_min("pressure", pressure, 0.0, false, "[0, inf)", "psi")?;
        let modulus = self.modulus(width)?;
        if pressure == 0.0 {
            return Ok(0.0);
        }
        // In logarithms, so that a ratio raised to a large power 1/n overflows only when the
        // sinkage itself does.
        finite(
            "sinkage",
            self.sinkage_from_logs(pressure.ln(), modulus.ln()),
        )
    }

    /// ln(n + 1), which every compaction resistance divides by (as its exponential).
    #[inline]
    pub fn ln_n_plus_1(&self) -> f64 {
        self.ln_n1
    }

    /// Bekker's compaction resistance of one track or side of width `width` > 0 (in) and
    /// contact length `length` > 0 (in) carrying `load` ≥ 0 (lb):
    /// (load/l)^((n+1)/n) / ((n+1)·(kc + b·kφ)^(1/n)), in lb.
    ///
    /// This is eq. 23 with the exponent 1/n on (kc + b·kφ) that the printed equation lost.
    pub fn compaction_resistance(
        &self,
        load: f64,
        width: f64,
        length: f64,
    ) -> Result<f64, SoilError> {
        let load = check_min("weight", load, 0.0, false, "[0, inf)", "lb")?;
        let width = check_width(width)?;
        let length = check_min("length", length, 0.0, true, "(0, inf)", "in")?;
        if load == 0.0 {
            return Ok(0.0);
        }
        let stiffness = self.kc + width * self.kphi;
        finite(
            "compaction_resistance",
            self.compaction_from_logs(load.ln(), length.ln(), stiffness.ln()),
        )
    }

    /// The sinkage exp((ln p − ln(kc/b + kφ))/n) from the two logarithms: the kernel of
    /// [`Bevameter::sinkage`], for batch evaluations that reuse logarithms (unchecked; the
    /// result may be infinite).
    pub fn sinkage_from_logs(&self, ln_pressure: f64, ln_modulus: f64) -> f64 {
        ((ln_pressure - ln_modulus) / self.n).exp()
    }

    /// The compaction resistance from ln(load), ln(length) and ln(kc + b·kφ): the kernel of
    /// [`Bevameter::compaction_resistance`], for batch evaluations that reuse logarithms
    /// (unchecked; the result may be infinite).
    pub fn compaction_from_logs(&self, ln_load: f64, ln_length: f64, ln_stiffness: f64) -> f64 {
        let n = self.n;
        ((n + 1.0) / n * (ln_load - ln_length) - ln_stiffness / n - self.ln_n1).exp()
    }
}

fn check_width(width: f64) -> Result<f64, SoilError> {
    check_min("width", width, 0.0, true, "(0, inf)", "in")
}
