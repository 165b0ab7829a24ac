//! What every lane of a batch shares: one vehicle's footprint and load at one operating point.

use crate::BatchError;

/// Which form of the compaction resistance (eq. 23, exponent restored) the rows use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compaction {
    /// The spreadsheet's: the whole weight the soil carries over one print's width and
    /// length.
    #[default]
    Spreadsheet,
    /// Bekker's: the resistance of one of the N prints under W/N, times N.
    PerTrack,
}

/// The inputs of a [`Loading`], in the crate's units (inches, pounds-force, degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadingSpec {
    /// Width b of one print (a track, or one side's tyres), in, > 0.
    pub width: f64,
    /// Contact length l of one print, in, > 0.
    pub length: f64,
    /// Number N of prints, ≥ 1.
    pub count: u32,
    /// Grouser height h, in, ≥ 0.
    pub grouser_height: f64,
    /// Vehicle weight W, lb, > 0.
    pub weight: f64,
    /// Slope θ, degrees, in [0, 90): the soil carries W·cos θ and the vehicle lifts W·sin θ.
    pub slope_deg: f64,
    /// The vehicle's internal resistance as a fraction of its weight, ≥ 0, when it has one.
    pub internal_resistance: Option<f64>,
    /// The form of the compaction resistance.
    pub compaction: Compaction,
    /// The shear curve's factors at the operating slip and x, for the tractive and Janosi
    /// rows (None leaves those rows out: a caller that combines them with many slips itself).
    pub kinematics: Option<Factors>,
}

/// The dimensionless factors of the shear curve at one slip and x that the tractive and
/// Janosi rows multiply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// τ/τmax at S = i·x (eq. 10), finite, ≥ 0: about [0, 1], and above 1 by rounding near
    /// the peak or by parts in 10^5 under the tabulated peak rule
    /// (`bekker_shear::ShearCurve::normalized_at`).
    pub force: f64,
    /// The mean of τ/τmax over the contact (eq. 18 over τmax·A), finite, ≥ 0
    /// (`bekker_shear::ShearCurve::mean_normalized_at`).
    pub mean: f64,
    /// Janosi's factor 1 − (1 − e^(−t))/t at t = i·l/K, finite, in [0, 1], when the soil has
    /// a K (`bekker_soil::janosi_factor`).
    pub janosi: Option<f64>,
}

/// A validated [`LoadingSpec`] with what every lane reads of it computed once: the contact
/// area, the weight the soil carries, the grade and internal resistances, the logarithms of
/// the sinkage and compaction formulas, the grouser geometry of eq. 24.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loading {
    pub(crate) spec: LoadingSpec,
    /// A = N·b·l, in².
    pub(crate) area: f64,
    /// W·cos θ, lb.
    pub(crate) soil_weight: f64,
    /// W·sin θ, lb.
    pub(crate) grade: f64,
    /// The grade and internal resistances, lb.
    pub(crate) losses: f64,
    /// W·cos θ / A, psi.
    pub(crate) pressure: f64,
    /// ln(W·cos θ / A).
    pub(crate) ln_pressure: f64,
    /// ln of the load of the compaction formula (W·cos θ, or W·cos θ / N per print).
    pub(crate) ln_load: f64,
    /// ln l.
    pub(crate) ln_length: f64,
    /// ln b.
    pub(crate) ln_width: f64,
    /// h/b.
    pub(crate) grouser_ratio: f64,
    /// arccot(h/b) = atan2(b, h), π/2 at h = 0.
    pub(crate) grouser_angle: f64,
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), BatchError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(BatchError::Shared {
            field,
            value,
            allowed,
        })
    }
}

/// The factors are ratios of stresses: finite and ≥ 0, not bounded by 1, since τ/τmax near
/// the curve's peak rounds to 1 + 2^-52 and, under the spreadsheet's tabulated peak, exceeds
/// 1 by parts in 10^5 (`bekker_shear::PeakRule::Tabulated`).
fn check_kinematics(kinematics: Option<Factors>) -> Result<(), BatchError> {
    if let Some(k) = kinematics {
        for (field, value) in [
            ("kinematics.force", k.force),
            ("kinematics.mean", k.mean),
            ("kinematics.janosi", k.janosi.unwrap_or(0.0)),
        ] {
            check(field, value, value >= 0.0, "[0, inf)")?;
        }
    }
    Ok(())
}

impl Loading {
    /// Validates `spec`; the error names the first value out of range.
    ///
    /// ```
    /// use bekker_batch::{Compaction, Loading, LoadingSpec};
    /// let spec = LoadingSpec {
    ///     width: 3.0, length: 25.0, count: 2, grouser_height: 2.0, weight: 900.0,
    ///     slope_deg: 0.0, internal_resistance: None, compaction: Compaction::Spreadsheet,
    ///     kinematics: None,
    /// };
    /// let loading = Loading::new(spec)?;
    /// assert_eq!(loading.contact_area(), 150.0);
    /// assert!(Loading::new(LoadingSpec { width: 0.0, ..spec }).is_err());
    /// # Ok::<(), bekker_batch::BatchError>(())
    /// ```
    pub fn new(spec: LoadingSpec) -> Result<Loading, BatchError> {
        let s = &spec;
        check("vehicle.width", s.width, s.width > 0.0, "(0, inf) in")?;
        check("vehicle.length", s.length, s.length > 0.0, "(0, inf) in")?;
        let count = f64::from(s.count);
        check("vehicle.count", count, s.count >= 1, "[1, inf)")?;
        let h = s.grouser_height;
        check("vehicle.grouser_height", h, h >= 0.0, "[0, inf) in")?;
        check("vehicle.weight", s.weight, s.weight > 0.0, "(0, inf) lb")?;
        let slope = s.slope_deg;
        check(
            "operating.slope_deg",
            slope,
            (0.0..90.0).contains(&slope),
            "[0, 90) degrees",
        )?;
        let internal = s.internal_resistance.unwrap_or(0.0);
        check(
            "vehicle.internal_resistance",
            internal,
            internal >= 0.0,
            "[0, inf)",
        )?;
        check_kinematics(s.kinematics)?;
        Ok(Loading::prepared(spec))
    }

    fn prepared(spec: LoadingSpec) -> Loading {
        let (b, l, count) = (spec.width, spec.length, f64::from(spec.count));
        let (cos, sin) = if spec.slope_deg == 0.0 {
            (1.0, 0.0)
        } else {
            let theta = spec.slope_deg.to_radians();
            (theta.cos(), theta.sin())
        };
        let weight = spec.weight;
        let soil_weight = weight * cos;
        let grade = weight * sin;
        let area = count * b * l;
        let internal = spec.internal_resistance.map(|f| f * weight);
        let load = match spec.compaction {
            Compaction::Spreadsheet => soil_weight,
            Compaction::PerTrack => soil_weight / count,
        };
        Loading {
            spec,
            area,
            soil_weight,
            grade,
            losses: grade + internal.unwrap_or(0.0),
            pressure: soil_weight / area,
            ln_pressure: (soil_weight / area).ln(),
            ln_load: load.ln(),
            ln_length: l.ln(),
            ln_width: b.ln(),
            grouser_ratio: spec.grouser_height / b,
            grouser_angle: b.atan2(spec.grouser_height),
        }
    }

    /// The same loading with other kinematic factors (validated as [`Loading::new`] does),
    /// without computing its logarithms again: a caller that evaluates one vehicle at many
    /// slips.
    pub fn with_kinematics(&self, kinematics: Option<Factors>) -> Result<Loading, BatchError> {
        check_kinematics(kinematics)?;
        let mut loading = *self;
        loading.spec.kinematics = kinematics;
        Ok(loading)
    }

    /// The inputs.
    pub fn spec(&self) -> &LoadingSpec {
        &self.spec
    }

    /// The contact area A = N·b·l, in².
    pub fn contact_area(&self) -> f64 {
        self.area
    }

    /// The weight the soil carries, W·cos θ, lb.
    pub fn soil_weight(&self) -> f64 {
        self.soil_weight
    }

    /// Eq. 24's grouser thrust (lb) from the soil thrust's parts [A·c, W·cos θ·tan φ, H].
    #[inline]
    pub fn grouser_thrust(&self, [cohesion, friction, total]: [f64; 3]) -> f64 {
        let thrust = bekker_soil::Thrust {
            cohesion,
            friction,
            total,
        };
        thrust.with_grousers(self.grouser_ratio, self.grouser_angle)
    }

    /// The ground pressure W·cos θ / A, psi.
    pub fn ground_pressure(&self) -> f64 {
        self.pressure
    }

    /// The grade resistance W·sin θ, lb.
    pub fn grade_resistance(&self) -> f64 {
        self.grade
    }

    /// What every drawbar pull subtracts beside the compaction resistance: the grade and the
    /// internal resistance, lb.
    pub fn losses(&self) -> f64 {
        self.losses
    }

    /// The internal resistance, lb, when the vehicle has one.
    pub fn internal_resistance(&self) -> Option<f64> {
        self.spec.internal_resistance.map(|f| f * self.spec.weight)
    }
}
