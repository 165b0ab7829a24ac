//! A BDTM scenario: one soil, one operating point, any number of vehicles.

use bekker_shear::{PeakRule, Slip};
use bekker_soil::{NGamma, Soil, SoilParams};
use bekker_vehicle::{TrackSpec, TrackWes, Transmission, Vehicle, WesData, WheelWes, WheeledSpec};

use super::error::{ReportError, VehicleProblem};
use super::units::UnitSystem;

/// The grid step (in) on which the 1999 spreadsheet tabulated the shear curve to find y_max.
pub const SPREADSHEET_PEAK_STEP: f64 = 0.1;

/// Which compaction resistance the drawbar pulls subtract.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compaction {
    /// The spreadsheet's eq. 23: the total weight W over one print's length (the golden form).
    #[default]
    Spreadsheet,
    /// Bekker's resistance summed over N prints carrying W/N each: the spreadsheet's value
    /// divided by N^(1/n).
    PerTrack,
}

impl Compaction {
    /// The name used in scenario files: `spreadsheet` or `per-track`.
    pub fn as_str(self) -> &'static str {
        match self {
            Compaction::Spreadsheet => "spreadsheet",
            Compaction::PerTrack => "per-track",
        }
    }
}

/// Which vehicle cone index formulas the WES rows use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VciConvention {
    /// The spreadsheet's formulas (Rula and Nuttall's) at every mobility index: the golden
    /// form. A wheeled vehicle with MI beyond 115, where the formulas were not fitted, gets a
    /// warning.
    #[default]
    Spreadsheet,
    /// NRMM's: VCI1 = 4.1·MI^0.446 for wheeled vehicles with MI > 115, and the tyre
    /// deflection factor (0.15/(δ/h))^0.25 on a wheeled VCI1 when the deflection is given
    /// (Priddy and Willoughby, J. Terramechanics 43, 2006).
    Nrmm,
}

impl VciConvention {
    /// The name used in scenario files: `spreadsheet` or `nrmm`.
    pub fn as_str(self) -> &'static str {
        match self {
            VciConvention::Spreadsheet => "spreadsheet",
            VciConvention::Nrmm => "nrmm",
        }
    }
}

/// An input of the operating point (the slip is `bekker_shear::ShearInput::Slip`), with its
/// allowed range, stated once and unit-free: [`Operating`] validates with it, and scenario
/// files check a value in their own unit system with it before converting.
///
/// ```
/// use bekker_report::OperatingInput;
/// assert_eq!(OperatingInput::SlopeDeg.allowed(), "[0, 90)");
/// assert!(OperatingInput::X.contains(0.0) && !OperatingInput::X.contains(-1.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatingInput {
    /// The distance x behind the front of a track at which the tractive force is read, in,
    /// ≥ 0.
    X,
    /// The slope θ, degrees, in [0, 90).
    SlopeDeg,
}

impl OperatingInput {
    /// The input's name as a user writes it (`slope_deg`).
    pub fn name(self) -> &'static str {
        match self {
            OperatingInput::X => "x",
            OperatingInput::SlopeDeg => "slope_deg",
        }
    }

    /// The allowed range, unit-free.
    pub fn allowed(self) -> &'static str {
        match self {
            OperatingInput::X => "[0, inf)",
            OperatingInput::SlopeDeg => "[0, 90)",
        }
    }

    /// Whether `value` lies in the allowed range (NaN and infinities never do).
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                OperatingInput::X => value >= 0.0,
                OperatingInput::SlopeDeg => (0.0..90.0).contains(&value),
            }
    }

    /// The unit of the internal system: `in` or `degrees`.
    pub fn unit(self) -> &'static str {
        match self {
            OperatingInput::X => "in",
            OperatingInput::SlopeDeg => "degrees",
        }
    }

    /// `value` when it lies in the allowed range, else the error that names the input.
    fn check(self, value: f64) -> Result<f64, ReportError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(ReportError::OutOfRange {
                field: self.name(),
                value,
                allowed: self.allowed(),
                unit: self.unit(),
            })
        }
    }
}

/// The operating point shared by every vehicle of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operating {
    slip: Slip,
    x: Option<f64>,
    peak_rule: PeakRule,
    slope_deg: f64,
    /// (cos θ, sin θ) of the slope, computed once.
    slope_trig: (f64, f64),
    bulldozing: bool,
    compaction: Compaction,
    vci: VciConvention,
    n_gamma: NGamma,
    bearing_capacity: bool,
}

impl Operating {
    /// Validates an operating point: slip i in [0, 1] and the distance `x` (in, finite, ≥ 0)
    /// behind the front of a track at which its tractive force is evaluated. The peak rule is
    /// the analytic one.
    pub fn new(slip: f64, x: f64) -> Result<Operating, ReportError> {
        Operating::without_x(slip)?.with_x(x)
    }

    /// An operating point without an x, for scenarios whose vehicles are all wheeled or set
    /// their own x.
    pub fn without_x(slip: f64) -> Result<Operating, ReportError> {
        Ok(Operating {
            slip: Slip::new(slip)?,
            x: None,
            peak_rule: PeakRule::Analytic,
            slope_deg: 0.0,
            slope_trig: (1.0, 0.0),
            bulldozing: false,
            compaction: Compaction::Spreadsheet,
            vci: VciConvention::Spreadsheet,
            n_gamma: NGamma::Vesic,
            bearing_capacity: false,
        })
    }

    /// The same operating point at another slip in [0, 1], every other setting kept.
    pub fn with_slip(self, slip: f64) -> Result<Operating, ReportError> {
        Ok(Operating {
            slip: Slip::new(slip)?,
            ..self
        })
    }

    /// The same operating point with another operating x (in, finite, ≥ 0), every other
    /// setting kept.
    pub fn with_x(self, x: f64) -> Result<Operating, ReportError> {
        let x = OperatingInput::X.check(x)?;
        Ok(Operating { x: Some(x), ..self })
    }

    /// The same operating point with another peak rule for y_max.
    pub fn with_peak_rule(self, peak_rule: PeakRule) -> Operating {
        Operating { peak_rule, ..self }
    }

    /// The same operating point on a slope of `slope_deg` degrees, in [0, 90). The soil then
    /// carries W·cos θ and every drawbar pull subtracts the grade resistance W·sin θ.
    pub fn with_slope(self, slope_deg: f64) -> Result<Operating, ReportError> {
        Ok(self.on_slope(OperatingInput::SlopeDeg.check(slope_deg)?))
    }

    /// The same operating point with the rigid wheels' bulldozing resistance counted (it
    /// needs the soil's unit weight).
    pub fn with_bulldozing(self, bulldozing: bool) -> Operating {
        Operating { bulldozing, ..self }
    }

    /// The same operating point with another compaction resistance.
    pub fn with_compaction(self, compaction: Compaction) -> Operating {
        Operating { compaction, ..self }
    }

    /// The same operating point with another convention for the vehicle cone indexes.
    pub fn with_vci(self, vci: VciConvention) -> Operating {
        Operating { vci, ..self }
    }

    /// The same operating point with another N_γ for the bulldozing and bearing-capacity
    /// rows.
    pub fn with_n_gamma(self, n_gamma: NGamma) -> Operating {
        Operating { n_gamma, ..self }
    }

    /// The same operating point with Terzaghi's bearing capacity of every print reported
    /// (it needs the soil's unit weight), and a warning where the ground pressure exceeds it.
    pub fn with_bearing_capacity(self, bearing_capacity: bool) -> Operating {
        Operating {
            bearing_capacity,
            ..self
        }
    }

    /// The vehicle cone index convention.
    pub fn vci(&self) -> VciConvention {
        self.vci
    }

    /// The N_γ in use.
    pub fn n_gamma(&self) -> NGamma {
        self.n_gamma
    }

    /// Whether the bearing capacity is reported.
    pub fn bearing_capacity(&self) -> bool {
        self.bearing_capacity
    }

    /// The same operating point on a slope of `slope_deg` degrees that the caller knows to lie
    /// in [0, 90) (the gradeability search).
    pub(crate) fn on_slope(self, slope_deg: f64) -> Operating {
        debug_assert!((0.0..90.0).contains(&slope_deg));
        let theta = slope_deg.to_radians();
        Operating {
            slope_deg,
            slope_trig: (theta.cos(), theta.sin()),
            ..self
        }
    }

    /// The slope θ, degrees.
    pub fn slope_deg(&self) -> f64 {
        self.slope_deg
    }

    /// (cos θ, sin θ) of the slope.
    pub fn slope_cos_sin(&self) -> (f64, f64) {
        self.slope_trig
    }

    /// Whether bulldozing is counted.
    pub fn bulldozing(&self) -> bool {
        self.bulldozing
    }

    /// The compaction resistance in use.
    pub fn compaction(&self) -> Compaction {
        self.compaction
    }

    /// The slip.
    pub fn slip(&self) -> Slip {
        self.slip
    }

    /// The operating x, in, when given.
    pub fn x(&self) -> Option<f64> {
        self.x
    }

    /// The peak rule for y_max.
    pub fn peak_rule(&self) -> PeakRule {
        self.peak_rule
    }
}

/// One soil, one operating point and the vehicles to compare on them.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The soil.
    pub soil: Soil,
    /// The operating point.
    pub operating: Operating,
    /// The vehicles, reported in this order (at least one).
    pub vehicles: Vec<Vehicle>,
    /// The unit system the report is printed in (the computation is always internal).
    pub units: UnitSystem,
    /// Remarks the report should carry (for example where a default value came from).
    pub notes: Vec<String>,
}

impl Scenario {
    /// A scenario printed in imperial units, with no notes.
    pub fn new(soil: Soil, operating: Operating, vehicles: Vec<Vehicle>) -> Scenario {
        Scenario {
            soil,
            operating,
            vehicles,
            units: UnitSystem::Imperial,
            notes: Vec::new(),
        }
    }

    /// The golden case: the inputs printed in the paper's spreadsheet, with the wheeled
    /// column's unprinted inputs as its printed outputs pin them down (validation/REPORT.md
    /// lists every printed number and how it is reproduced).
    ///
    /// Soil: c = 0.2 psi, φ = 30°, γ = 0.06 lb/in³, z = 1 in, kφ = 3, kc = 20, n = 0.9,
    /// K1 = 0.3 /in, K2 = 2, K = 2 in; slip 0.2 at X = 9 in. A 900 lb vehicle on two
    /// 3 in × 25 in tracks with 2 in grousers, and the same weight on two axles of
    /// 4 in × 6 in tyre prints (outside radius 10 in, 2 in tread). WES: no bogies, 12 in²
    /// shoes, 5 in clearance, 15 hp, automatic transmission.
    pub fn spreadsheet() -> Result<Scenario, ReportError> {
        let soil = Soil::new(SoilParams {
            cohesion: 0.2,
            friction_angle_deg: 30.0,
            kc: 20.0,
            kphi: 3.0,
            n: 0.9,
            k1: 0.3,
            k2: 2.0,
            shear_modulus_k: Some(2.0),
            unit_weight: Some(0.06),
            cone_depth: 1.0,
        })?;
        let operating = Operating::new(0.2, 9.0)?;
        let in_vehicle = |name: &str| {
            let name = name.to_owned();
            move |problem: VehicleProblem| ReportError::Vehicle {
                vehicle: name.clone(),
                problem,
            }
        };
        let track_wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic)
            .map_err(VehicleProblem::from)
            .map_err(in_vehicle("tracked"))?;
        let tracked = Vehicle::track(
            "tracked",
            TrackSpec {
                width: 3.0,
                length: 25.0,
                count: 2,
                weight: 900.0,
                grouser_height: 2.0,
            },
        )
        .and_then(|v| v.with_wes(WesData::Track(track_wes)))
        .map_err(VehicleProblem::from)
        .map_err(in_vehicle("tracked"))?;
        let wheel_wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false)
            .map_err(VehicleProblem::from)
            .map_err(in_vehicle("wheeled"))?;
        let wheeled = Vehicle::wheeled(
            "wheeled",
            WheeledSpec {
                tyre_width: 4.0,
                print_length: 6.0,
                axles: 2,
                weight: 900.0,
                tread_height: 2.0,
            },
        )
        .and_then(|v| v.with_wes(WesData::Wheeled(wheel_wes)))
        .map_err(VehicleProblem::from)
        .map_err(in_vehicle("wheeled"))?;
        Ok(Scenario::new(soil, operating, vec![tracked, wheeled]))
    }
}
