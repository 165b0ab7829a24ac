//! Evaluation of every BDTM row for every vehicle of a scenario.

use bekker_shear::{PeakRule, ShearCurve, Slip};
use bekker_soil::{Contact, Soil, SoilParams};
use bekker_vehicle::{Footprint, Kind, Vehicle};
use bekker_wes::{VciKind, WesVehicle};

use crate::error::{ReportError, VehicleProblem};
use crate::rows::{Row, Rows};
use crate::scenario::Scenario;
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
    let shear = scenario
        .soil
        .shear()
        .with_peak_rule(operating.peak_rule())?;
    let soil = scenario.soil.with_shear(shear);
    let cone_index = bekker_wes::cone_index(soil.bevameter(), soil.cone_depth());
    let vehicles = scenario
        .vehicles
        .iter()
        .map(|vehicle| {
            evaluate_vehicle(
                &soil,
                &shear,
                operating.slip(),
                operating.x(),
                vehicle,
                &cone_index,
            )
            .map_err(|problem| ReportError::Vehicle {
                vehicle: vehicle.name().to_owned(),
                problem,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Report {
        soil: soil.params(),
        slip: operating.slip(),
        x: operating.x(),
        peak_rule: operating.peak_rule(),
        peak_displacement: shear.reference_displacement(),
        vehicles,
        units: scenario.units,
        notes: scenario.notes.clone(),
    })
}

fn evaluate_vehicle(
    soil: &Soil,
    shear: &ShearCurve,
    slip: Slip,
    operating_x: Option<f64>,
    vehicle: &Vehicle,
    cone_index: &Result<f64, bekker_wes::WesError>,
) -> Result<VehicleReport, VehicleProblem> {
    let footprint = vehicle.footprint();
    let weight = vehicle.weight();
    let contact = Contact::new(footprint.width, footprint.length, footprint.count, weight)?;
    let x = vehicle.evaluation_x(operating_x)?;
    let area = contact.area();

    let thrust = soil.thrust(&contact)?;
    let strength = soil.strength(&contact)?;
    let tractive_force = shear.tractive_force(strength, slip, x)?;
    let tractive_effort = shear.tractive_effort(strength, slip, footprint.length)?;
    let resistance = soil.compaction_resistance(&contact)?;
    let drawbar_pull = thrust.total - resistance;
    let grouser_pull = soil.grouser_thrust(&contact, vehicle.grouser_height())? - resistance;
    let tractive_pull = tractive_force * area - resistance;
    let ci = cone_index.clone()?;

    let mut rows = Rows::default();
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
        let kind = match wes_vehicle {
            WesVehicle::Tracked(_) => VciKind::Tracked,
            WesVehicle::Wheeled(_) => VciKind::Wheeled,
        };
        let mi = bekker_wes::mobility_index(&wes_vehicle)?.value;
        let vci = bekker_wes::vehicle_cone_index(kind, mi)?;
        put(Row::MobilityIndex, mi)?;
        put(Row::Vci1, vci.one_pass)?;
        put(Row::Vci50, vci.fifty_passes)?;
        put(Row::CiMinusVci1, ci - vci.one_pass)?;
        put(Row::CiMinusVci50, ci - vci.fifty_passes)?;
    }
    Ok(VehicleReport {
        name: vehicle.name().to_owned(),
        kind: vehicle.kind(),
        footprint,
        weight,
        grouser_height: vehicle.grouser_height(),
        x,
        verdict: Verdict::of(&rows),
        rows,
    })
}
