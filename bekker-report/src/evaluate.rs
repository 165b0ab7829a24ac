//! Evaluation of every BDTM row for every vehicle of a scenario.

use bekker_shear::{PeakRule, ShearCurve, Slip};
use bekker_soil::{Contact, RigidWheel, Soil, SoilError, SoilParams};
use bekker_vehicle::{Footprint, Kind, Vehicle};

use crate::error::{ReportError, VehicleProblem};
use crate::rows::{Row, Rows};
use crate::scenario::{Compaction, Operating, Scenario};
use crate::units::UnitSystem;
use crate::verdict::Verdict;

/// The rows of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleReport {
    /// The vehicle's name.
    pub name: String,
    /// Track or wheeled.
    pub kind: Kind,
    /// The footprint it was evaluated with.
    pub footprint: Footprint,
    /// Its gross weight W, lb.
    pub weight: f64,
    /// Its grouser or tread height h, in.
    pub grouser_height: f64,
    /// The x at which its tractive force was evaluated, in.
    pub x: f64,
    /// Every row.
    pub rows: Rows,
    /// Its verdicts.
    pub verdict: Verdict,
    /// Warnings about the models' validity for this vehicle.
    pub warnings: Vec<String>,
}

/// A complete BDTM report: the inputs it was made from and one column per vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The soil's inputs.
    pub soil: SoilParams,
    /// The operating slip.
    pub slip: Slip,
    /// The operating x, in, when given.
    pub x: Option<f64>,
    /// The peak rule that normalised the shear curve.
    pub peak_rule: PeakRule,
    /// The slope θ, degrees.
    pub slope_deg: f64,
    /// Whether bulldozing was counted.
    pub bulldozing: bool,
    /// The compaction resistance in use.
    pub compaction: Compaction,
    /// The displacement S at which y_max was taken, in.
    pub peak_displacement: f64,
    /// One report per vehicle, in the scenario's order.
    pub vehicles: Vec<VehicleReport>,
    /// The unit system the report is printed in.
    pub units: UnitSystem,
    /// Remarks carried from the scenario.
    pub notes: Vec<String>,
}

impl Report {
    /// The vehicle with the largest drawbar pull (the first of equals).
    pub fn best_pull(&self) -> Option<&VehicleReport> {
        let pull = |v: &VehicleReport| v.rows.get(Row::DrawbarPull).unwrap_or(f64::NEG_INFINITY);
        self.vehicles
            .iter()
            .reduce(|best, v| if pull(v) > pull(best) { v } else { best })
    }
}

/// Evaluates every row for every vehicle of `scenario`.
///
/// ```
/// use bekker_report::{Row, Scenario, evaluate};
/// let report = evaluate(&Scenario::spreadsheet()?)?;
/// let track = &report.vehicles[0].rows;
/// // DP = A·c + W·tan φ − Rc is positive for the spreadsheet's track.
/// assert!(track.get(Row::DrawbarPull).unwrap() > 0.0);
/// # Ok::<(), bekker_report::ReportError>(())
/// ```
pub fn evaluate(scenario: &Scenario) -> Result<Report, ReportError> {
    if scenario.vehicles.is_empty() {
        return Err(ReportError::NoVehicles);
    }
    let operating = scenario.operating;
    let context = SoilContext::new(&scenario.soil, &operating)?;
    let vehicles = scenario
        .vehicles
        .iter()
        .map(|vehicle| {
            evaluate_vehicle(&context, &operating, vehicle).map_err(|problem| {
                ReportError::Vehicle {
                    vehicle: vehicle.name().to_owned(),
                    problem,
                }
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Report {
        soil: context.soil.params(),
        slip: operating.slip(),
        x: operating.x(),
        peak_rule: operating.peak_rule(),
        slope_deg: operating.slope_deg(),
        bulldozing: operating.bulldozing(),
        compaction: operating.compaction(),
        peak_displacement: context.shear.reference_displacement(),
        vehicles,
        units: scenario.units,
        notes: scenario.notes.clone(),
    })
}

/// What every vehicle's rows need of the soil, prepared once per soil and operating point:
/// the soil with the operating point's peak rule, its shear curve (tan φ, r, S_m and y_max
/// live in these) and its cone index.
#[derive(Debug, Clone)]
pub(crate) struct SoilContext {
    pub(crate) soil: Soil,
    pub(crate) shear: ShearCurve,
    pub(crate) cone_index: Result<f64, bekker_wes::WesError>,
}

impl SoilContext {
    pub(crate) fn new(soil: &Soil, operating: &Operating) -> Result<SoilContext, ReportError> {
        let shear = soil.shear().with_peak_rule(operating.peak_rule())?;
        let soil = soil.with_shear(shear);
        let cone_index = bekker_wes::cone_index(soil.bevameter(), soil.cone_depth());
        Ok(SoilContext {
            soil,
            shear,
            cone_index,
        })
    }
}

/// Which rows to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RowSet {
    /// Every row, the iterative ones (gradeability, optimum slip) included.
    All,
    /// Every row with a closed form; the iterative rows are left out.
    ClosedForm,
}

fn evaluate_vehicle(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
) -> Result<VehicleReport, VehicleProblem> {
    let mut warnings = Vec::new();
    let mut rows = Rows::default();
    vehicle_rows(
        context,
        operating,
        vehicle,
        RowSet::All,
        Some(&mut warnings),
        &mut rows,
    )?;
    let max_slope = rows.get(Row::MaxSlopeDeg).unwrap_or(0.0);
    let gradeability = if max_slope > 0.0 {
        format!("climbs slopes up to {max_slope:.2} deg (DP >= 0, the soil carrying W cos(theta))")
    } else {
        "cannot move on the flat (DP < 0 at 0 deg), so climbs no slope".to_owned()
    };
    Ok(VehicleReport {
        name: vehicle.name().to_owned(),
        kind: vehicle.kind(),
        footprint: vehicle.footprint(),
        weight: vehicle.weight(),
        grouser_height: vehicle.grouser_height(),
        x: vehicle.evaluation_x(operating.x())?,
        verdict: Verdict::of(&rows, gradeability),
        rows,
        warnings,
    })
}

/// The compaction resistance the operating point asks for.
fn compaction(soil: &Soil, contact: &Contact, mode: Compaction) -> Result<f64, SoilError> {
    match mode {
        Compaction::Spreadsheet => soil.compaction_resistance(contact),
        Compaction::PerTrack => soil.compaction_resistance_per_track(contact),
    }
}

/// The drawbar pull A·c + W·cos θ·tan φ − Rc(W·cos θ) − W·sin θ on a slope of θ radians.
fn drawbar_pull_on_slope(
    soil: &Soil,
    footprint: &Footprint,
    weight: f64,
    theta: f64,
    mode: Compaction,
) -> Result<f64, VehicleProblem> {
    let contact = Contact::new(
        footprint.width,
        footprint.length,
        footprint.count,
        weight * theta.cos(),
    )?;
    Ok(soil.thrust(&contact)?.total - compaction(soil, &contact, mode)? - weight * theta.sin())
}

/// The largest slope (degrees) on which the drawbar pull is ≥ 0: scanned down from just
/// under 90° in half degrees to the first slope that holds, then bisected to 1e-9 degrees
/// against the half degree above it. 0 when the vehicle cannot move on the flat.
fn max_slope_deg(
    soil: &Soil,
    footprint: &Footprint,
    weight: f64,
    mode: Compaction,
) -> Result<f64, VehicleProblem> {
    let dp = |deg: f64| drawbar_pull_on_slope(soil, footprint, weight, deg.to_radians(), mode);
    const TOP: f64 = 90.0 - 1e-9;
    if dp(TOP)? >= 0.0 {
        return Ok(TOP);
    }
    let mut above = TOP;
    let mut below = TOP;
    while below > 0.0 {
        below = (below - 0.5).max(0.0);
        if dp(below)? >= 0.0 {
            break;
        }
        above = below;
    }
    if dp(below)? < 0.0 {
        return Ok(0.0);
    }
    while above - below > 1e-9 {
        let mid = 0.5 * (above + below);
        if dp(mid)? >= 0.0 {
            below = mid;
        } else {
            above = mid;
        }
    }
    Ok(below)
}

/// Every row of one vehicle, the single code path of reports and sweeps. It allocates
/// nothing unless `warnings` is given and there is something to warn about.
pub(crate) fn vehicle_rows(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    set: RowSet,
    mut warnings: Option<&mut Vec<String>>,
    rows: &mut Rows,
) -> Result<(), VehicleProblem> {
    let (soil, shear) = (&context.soil, &context.shear);
    let slip = operating.slip();
    let mode = operating.compaction();
    let footprint = vehicle.footprint();
    let weight = vehicle.weight();
    let (cos, sin) = operating.slope_cos_sin();
    // On a slope the soil carries W·cos θ and the vehicle must also lift W·sin θ.
    let soil_weight = weight * cos;
    let grade = weight * sin;
    let contact = Contact::new(
        footprint.width,
        footprint.length,
        footprint.count,
        soil_weight,
    )?;
    let x = vehicle.evaluation_x(operating.x())?;
    let area = contact.area();

    let thrust = soil.thrust(&contact)?;
    let strength = soil.strength(&contact)?;
    let tractive_force = shear.tractive_force(strength, slip, x)?;
    let tractive_effort = shear.tractive_effort(strength, slip, footprint.length)?;
    let resistance = compaction(soil, &contact, mode)?;
    let drawbar_pull = thrust.total - resistance - grade;
    let grouser_pull =
        soil.grouser_thrust(&contact, vehicle.grouser_height())? - resistance - grade;
    let tractive_pull = tractive_force * area - resistance - grade;
    let ci = context.cone_index.clone()?;

    *rows = Rows::default();
    let mut put = |row: Row, value: f64| {
        if value.is_finite() {
            rows.set(row, value);
            Ok(())
        } else {
            Err(VehicleProblem::NotFinite { row: row.key() })
        }
    };
    put(Row::ContactArea, area)?;
    put(Row::ThrustCohesion, thrust.cohesion)?;
    put(Row::ThrustFriction, thrust.friction)?;
    put(Row::ThrustTotal, thrust.total)?;
    put(Row::GroundPressure, contact.pressure())?;
    put(Row::SoilStrength, strength)?;
    put(Row::TractiveForce, tractive_force)?;
    put(Row::TractiveEffort, tractive_effort)?;
    put(Row::Sinkage, soil.sinkage(&contact)?)?;
    put(Row::CompactionResistance, resistance)?;
    put(Row::DrawbarPull, drawbar_pull)?;
    put(Row::DpPerWeight, drawbar_pull / weight)?;
    put(Row::DrawbarPullGrouser, grouser_pull)?;
    put(Row::DpGrouserPerWeight, grouser_pull / weight)?;
    put(Row::DrawbarPullTractive, tractive_pull)?;
    put(Row::DpTractivePerWeight, tractive_pull / weight)?;
    put(Row::ConeIndex, ci)?;
    if let Some(wes_vehicle) = vehicle.wes_vehicle() {
        let mi = bekker_wes::mobility_index(&wes_vehicle)?.value;
        let vci = bekker_wes::vehicle_cone_index(wes_vehicle.vci_kind(), mi)?;
        put(Row::MobilityIndex, mi)?;
        put(Row::Vci1, vci.one_pass)?;
        put(Row::Vci50, vci.fifty_passes)?;
        put(Row::CiMinusVci1, ci - vci.one_pass)?;
        put(Row::CiMinusVci50, ci - vci.fifty_passes)?;
    }

    // Beyond the spreadsheet (SPEC §8).
    put(Row::GradeResistance, grade)?;
    if set == RowSet::All {
        put(
            Row::MaxSlopeDeg,
            max_slope_deg(soil, &footprint, weight, mode)?,
        )?;
    }
    if let Some(k) = soil.shear_modulus_k() {
        let janosi = soil.janosi_thrust(&contact, slip, k)?;
        put(Row::ThrustJanosi, janosi)?;
        put(Row::DrawbarPullJanosi, janosi - resistance - grade)?;
    }
    if set == RowSet::All {
        let (best_slip, best_mean) = shear.optimum_slip(footprint.length)?;
        put(Row::OptimumSlip, best_slip.get())?;
        put(
            Row::DrawbarPullEffortMax,
            strength * best_mean * area - resistance - grade,
        )?;
    }
    if let (Some(diameter), Some(axles)) = (vehicle.diameter(), vehicle.axles()) {
        let wheels = f64::from(2 * axles);
        let wheel = RigidWheel::new(diameter, footprint.width, soil_weight / wheels)?;
        let contact_w = wheel.contact(soil)?;
        if let (Some(warnings), true) = (warnings.as_mut(), contact_w.sinkage > diameter / 4.0) {
            warnings.push(format!(
                "rigid-wheel sinkage {:.4} in exceeds D/4 = {:.4} in: Bekker's rigid wheel assumes a small sinkage",
                contact_w.sinkage,
                diameter / 4.0
            ));
        }
        let wheel_resistance = wheels * contact_w.compaction_resistance;
        let bulldozing = if operating.bulldozing() {
            let gamma = soil.unit_weight().ok_or(VehicleProblem::Missing {
                field: "soil.unit_weight",
                reason: "bulldozing needs the soil's unit weight (lb/in^3 or N/m^3)",
            })?;
            // The leading axle's two wheels push the soil; the others run in their ruts.
            Some(2.0 * wheel.bulldozing_resistance(soil, &contact_w, gamma)?)
        } else {
            None
        };
        let arc_area = wheels * footprint.width * contact_w.contact_length;
        let arc_thrust = arc_area * soil.mohr_coulomb().cohesion()
            + soil_weight * soil.mohr_coulomb().friction().tan();
        put(Row::WheelSinkage, contact_w.sinkage)?;
        put(Row::WheelContactLength, contact_w.contact_length)?;
        put(Row::WheelCompactionResistance, wheel_resistance)?;
        if let Some(b) = bulldozing {
            put(Row::WheelBulldozingResistance, b)?;
        }
        put(
            Row::DrawbarPullRigidWheel,
            arc_thrust - wheel_resistance - bulldozing.unwrap_or(0.0) - grade,
        )?;
    }
    Ok(())
}
