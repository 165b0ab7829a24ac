//! A scenario's report: every vehicle's rows, composed by the staged kernel, with its
//! verdicts.

use bekker_shear::{PeakRule, Slip};
use bekker_soil::{NGamma, SoilParams, WongReece};
use bekker_vehicle::{Footprint, Kind, Vehicle};

use super::error::{ReportError, VehicleProblem};
use super::rows::{Row, Rows};
use super::scenario::{Compaction, Operating, Scenario, VciConvention};
use super::stages::{RowSet, SoilContext, vehicle_rows};
use super::units::{Dimension, UnitSystem};
use super::verdict::Verdict;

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
    /// The vehicle cone index convention in use.
    pub vci: VciConvention,
    /// The N_γ of the bulldozing and bearing-capacity rows.
    pub n_gamma: NGamma,
    /// Whether the bearing capacity was reported.
    pub bearing_capacity: bool,
    /// The coefficients of Wong and Reece's driven rigid wheel.
    pub wong_reece: WongReece,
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
            evaluate_vehicle(&context, &operating, vehicle, scenario.units).map_err(|problem| {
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
        vci: operating.vci(),
        n_gamma: operating.n_gamma(),
        bearing_capacity: operating.bearing_capacity(),
        wong_reece: context.soil.wong_reece(),
        peak_displacement: context.shear().reference_displacement(),
        vehicles,
        units: scenario.units,
        notes: scenario.notes.clone(),
    })
}

fn evaluate_vehicle(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    units: UnitSystem,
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
        warnings: warnings
            .into_iter()
            .map(|w| w.render(units))
            .chain(disagreement(&rows, units))
            .collect(),
        verdict: Verdict::of(&rows, gradeability),
        rows,
    })
}

/// The warning that the wheel models' verdicts disagree, with each model's drawbar pull, if
/// they do: the flat print (BDTM's) takes a tyre as a flat plate, the rigid-wheel models
/// follow its sinkage arc.
fn disagreement(rows: &Rows, units: UnitSystem) -> Option<String> {
    let verdict = Verdict::of(rows, String::new());
    if verdict.disagreeing().is_empty() {
        return None;
    }
    let force = |dp: f64| {
        format!(
            "{} {}",
            super::number::format_significant(Dimension::Force.from_internal(dp, units), 4),
            Dimension::Force.unit(units)
        )
    };
    let models = [
        ("BDTM's flat print", Row::DrawbarPull),
        ("Bekker's rigid wheel", Row::DrawbarPullRigidWheel),
        (
            "the rigid wheel with Janosi's thrust",
            Row::DrawbarPullRigidWheelJanosi,
        ),
        ("Wong and Reece's driven wheel", Row::WrDrawbarPull),
    ];
    let said: Vec<String> = models
        .iter()
        .filter_map(|&(name, row)| rows.get(row).map(|dp| (name, dp)))
        .map(|(name, dp)| {
            let go = if dp > 0.0 { "GO" } else { "NO-GO" };
            format!("{name} {go} (DP {})", force(dp))
        })
        .collect();
    Some(format!(
        "the wheel models disagree: {}. The flat print takes each tyre as a flat plate; the rigid-wheel models follow the wheel's sinkage arc, and are the ones to trust for a stiff wheel that sinks (README: which model answers which question)",
        said.join(", ")
    ))
}
