//! BDTM's charts (paper, "Charts" section, Figures 5 to 7) and one more, each as an SVG
//! picture plus a CSV of exactly the plotted points.

mod svg;

use std::fmt::Write as _;

use bekker_shear::{PeakRule, Slip};
use bekker_soil::{Soil, SoilError, SoilParams};

pub use svg::{LineChart, Series, SeriesStyle};

use crate::model::stages::{Geometry, Kinematics, Load, Pulls, SoilContext, WongReeceRows};
use crate::model::{
    Dimension, ModulusUnit, Report, ReportError, Row, Scenario, VehicleProblem, evaluate,
};
use crate::render::csv_field;

/// Why a chart could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChartError {
    /// The scenario's report, which every chart starts from, could not be made.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The drawing failed.
    #[error("cannot draw the chart '{title}': {reason}")]
    Draw {
        /// The chart's title.
        title: String,
        /// What went wrong.
        reason: String,
    },
}

/// The charts `bdtm chart` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ChartKind {
    /// DP/W and DP_tractive/W against the soil modulus kφ (kc scaled with it), one curve per
    /// vehicle (paper Figure 5).
    DpwVsK,
    /// Tractive force along the contact at 10, 20, 30, 40 and 100 % slip, one chart per
    /// vehicle (paper Figure 6).
    TractiveForce,
    /// Tractive effort against slip for three soils of different shear character (paper
    /// Figure 7).
    TractiveEffortVsSlip,
    /// Drawbar pull from tractive force against slip, one curve per vehicle.
    DpVsSlip,
    /// Wong and Reece's driven rigid wheel against slip: DP/W, the torque coefficient
    /// T/(W_w·r) and the sinkage ratio z/D, one chart per wheeled vehicle with a diameter on a
    /// soil with Janosi's K (none otherwise).
    WheelVsSlip,
}

impl ChartKind {
    /// Every chart, in the paper's order.
    pub const ALL: [ChartKind; 5] = [
        ChartKind::DpwVsK,
        ChartKind::TractiveForce,
        ChartKind::TractiveEffortVsSlip,
        ChartKind::DpVsSlip,
        ChartKind::WheelVsSlip,
    ];

    /// The name used on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            ChartKind::DpwVsK => "dpw-vs-k",
            ChartKind::TractiveForce => "tractive-force",
            ChartKind::TractiveEffortVsSlip => "tractive-effort-vs-slip",
            ChartKind::DpVsSlip => "dp-vs-slip",
            ChartKind::WheelVsSlip => "wheel-vs-slip",
        }
    }

    /// The chart of a name.
    pub fn from_name(name: &str) -> Option<ChartKind> {
        ChartKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// One drawn chart: the picture and the points behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartFile {
    /// The file name without extension (`dpw-vs-k`, `tractive-force-tracked`, …).
    pub stem: String,
    /// The chart as an SVG document.
    pub svg: String,
    /// Exactly the plotted points, with a header that names each column and its unit.
    pub csv: String,
    /// The chart's description.
    pub chart: LineChart,
}

/// The slips of the tractive-force chart (the paper's 10, 20, 30, 40 and 100 %).
pub const FORCE_SLIPS: [f64; 5] = [0.1, 0.2, 0.3, 0.4, 1.0];

/// The three shear characters of the tractive-effort chart: (label, K1 in 1/in, K2).
pub const SHEAR_CHARACTERS: [(&str, f64, f64); 3] = [
    ("A loose frictional", 2.0, 20.0),
    ("B mixed (the spreadsheet's)", 0.3, 2.0),
    ("C cohesive or plastic", 0.05, 1.05),
];

/// Samples per curve.
const SAMPLES: usize = 101;

/// Draws one kind of chart for `scenario`.
///
/// ```
/// use bekker_report::{ChartKind, Scenario, chart};
/// let files = chart(&Scenario::spreadsheet()?, ChartKind::TractiveForce)?;
/// // One chart per vehicle.
/// assert_eq!(files.len(), 2);
/// assert!(files[0].svg.starts_with("<svg") && files[0].csv.starts_with("slip,"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn chart(scenario: &Scenario, kind: ChartKind) -> Result<Vec<ChartFile>, ChartError> {
    let base = evaluate(scenario)?;
    let plain = match kind {
        ChartKind::DpwVsK => vec![dpw_vs_k(scenario, &base)?],
        ChartKind::TractiveForce => tractive_force(scenario, &base)?,
        ChartKind::TractiveEffortVsSlip => vec![tractive_effort_vs_slip(scenario, &base)?],
        ChartKind::DpVsSlip => vec![dp_vs_slip(scenario, &base)?],
        ChartKind::WheelVsSlip => wheel_vs_slip(scenario)?,
    };
    plain
        .into_iter()
        .map(|(stem, chart, csv)| {
            Ok(ChartFile {
                stem,
                svg: chart.to_svg()?,
                csv,
                chart,
            })
        })
        .collect()
}

/// `n` evenly spaced values from `a` to `b`, ends included.
fn grid(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

/// The scenario with its Bevameter moduli kc and kφ both scaled by `scale` > 0: a softer or
/// firmer soil of the same character (n and kc/kφ kept).
fn with_moduli_scaled(scenario: &Scenario, scale: f64) -> Result<Scenario, ReportError> {
    let params = scenario.soil.params();
    let soil = Soil::new(SoilParams {
        kc: params.kc * scale,
        kphi: params.kphi * scale,
        ..params
    })?
    .with_shear(*scenario.soil.shear());
    Ok(Scenario {
        soil,
        ..scenario.clone()
    })
}

/// The scenario at another slip, every other operating setting kept.
fn with_slip(scenario: &Scenario, slip: f64) -> Result<Scenario, ReportError> {
    Ok(Scenario {
        operating: scenario.operating.with_slip(slip)?,
        ..scenario.clone()
    })
}

fn get(report: &Report, vehicle: usize, row: Row) -> f64 {
    report.vehicles[vehicle].rows.get(row).unwrap_or(f64::NAN)
}

/// The modulus scale at which a vehicle's DP crosses 0, if it does: DP grows with the
/// moduli, since the compaction resistance falls as their power −1/n.
fn break_even_scale(scenario: &Scenario, vehicle: usize) -> Result<Option<f64>, ReportError> {
    let dp = |s: f64| -> Result<f64, ReportError> {
        Ok(get(
            &evaluate(&with_moduli_scaled(scenario, s)?)?,
            vehicle,
            Row::DrawbarPull,
        ))
    };
    let (mut lo, mut hi) = (1e-9, 1e9);
    if dp(lo)? >= 0.0 || dp(hi)? < 0.0 {
        return Ok(None);
    }
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        if dp(mid)? >= 0.0 { hi = mid } else { lo = mid }
    }
    Ok(Some(hi))
}

/// Figure 5: DP/W against the soil modulus. kc and kφ are scaled together (the soil's n and
/// kc/kφ kept), the x axis shows kφ (kc when kφ = 0), from a quarter of the softest vehicle's
/// break-even modulus to twice the largest of it and the scenario's.
fn dpw_vs_k(
    scenario: &Scenario,
    base: &Report,
) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let params = scenario.soil.params();
    let mut breaks = Vec::new();
    for i in 0..base.vehicles.len() {
        if let Some(s) = break_even_scale(scenario, i)? {
            breaks.push(s);
        }
    }
    let low = breaks.iter().copied().fold(f64::INFINITY, f64::min);
    let high = breaks.iter().copied().fold(1.0, f64::max);
    let (s0, s1) = if low.is_finite() {
        (0.25 * low, 2.0 * high)
    } else {
        (0.05, 2.0)
    };
    // Below DP/W = -1 the curves only plunge: the chart stops there, the CSV does not.
    let on_kphi = params.kphi > 0.0;
    let (shown, internal) = if on_kphi {
        (ModulusUnit::Kphi, params.kphi)
    } else {
        (ModulusUnit::Kc, params.kc)
    };
    let modulus = shown.from_internal(internal, params.n, units);
    let unit = shown.unit(units);
    let name = if on_kphi { "kphi" } else { "kc" };
    let mut series: Vec<Series> = Vec::new();
    for (i, v) in base.vehicles.iter().enumerate() {
        // Two curves per vehicle, filled below: DP/W solid, DP_tractive/W dashed.
        for (suffix, style) in [
            ("DP/W", SeriesStyle::Line),
            ("DP_tractive/W", SeriesStyle::Dashed),
        ] {
            series.push(Series {
                name: format!("{} {suffix}", v.name),
                points: Vec::new(),
                style,
                colour: i,
            });
        }
    }
    let mut csv = format!("vehicle,{name} [{unit}],dp_per_weight [-],dp_tractive_per_weight [-]\n");
    // Log-spaced, so that the soft end where the vehicles turn NO-GO is resolved.
    for i in 0..SAMPLES {
        let s = s0 * (s1 / s0).powf(i as f64 / (SAMPLES - 1) as f64);
        let report = evaluate(&with_moduli_scaled(scenario, s)?)?;
        let x = s * modulus;
        for (j, v) in report.vehicles.iter().enumerate() {
            let (a, b) = (
                get(&report, j, Row::DpPerWeight),
                get(&report, j, Row::DpTractivePerWeight),
            );
            series[2 * j].points.push((x, a));
            series[2 * j + 1].points.push((x, b));
            let _ = writeln!(csv, "{},{x},{a},{b}", csv_field(&v.name));
        }
    }
    let other = if on_kphi {
        format!("kc = {} kphi", short(params.kc / params.kphi))
    } else {
        "kphi = 0".to_owned()
    };
    let chart = LineChart {
        title: "Traction coefficient against soil modulus".to_owned(),
        x_label: format!("{name} ({unit}); n = {}, {other}", short(params.n)),
        y_label: "DP / W (-)".to_owned(),
        series,
        vertical_marks: vec![(modulus, format!("scenario {name} = {}", short(modulus)))],
        shade_below_zero: Some("NO-GO (DP/W < 0)".to_owned()),
        y_floor: Some(-1.0),
    };
    Ok(("dpw-vs-k".to_owned(), chart, csv))
}

fn tractive_force(
    scenario: &Scenario,
    base: &Report,
) -> Result<Vec<(String, LineChart, String)>, ReportError> {
    let units = scenario.units;
    let length_unit = Dimension::Length.unit(units);
    let stress_unit = Dimension::Pressure.unit(units);
    let operating = &scenario.operating;
    let context = SoilContext::new(&scenario.soil, operating)?;
    let mut out = Vec::new();
    for (v, vehicle) in base.vehicles.iter().zip(&scenario.vehicles) {
        let load = vehicle_load(&context, operating, vehicle)?;
        let l = v.footprint.length;
        let mut csv = format!("slip,x [{length_unit}],tractive_force [{stress_unit}]\n");
        let mut series = Vec::new();
        for (i, &slip) in FORCE_SLIPS.iter().enumerate() {
            let mut points = Vec::new();
            for x in grid(0.0, l, SAMPLES) {
                let kinematics = Kinematics::at(&context, slip, x, l);
                let force = pulls(vehicle, &load, &kinematics)?.force();
                let (sx, sf) = (
                    Dimension::Length.from_internal(x, units),
                    Dimension::Pressure.from_internal(force, units),
                );
                points.push((sx, sf));
                let _ = writeln!(csv, "{slip},{sx},{sf}");
            }
            series.push(Series {
                name: format!("{:.0} % slip", slip * 100.0),
                points,
                style: SeriesStyle::Line,
                colour: i,
            });
        }
        let chart = LineChart {
            title: format!("Tractive force under the contact: {} ({})", v.name, v.kind),
            x_label: format!("distance x behind the front of the contact ({length_unit})"),
            y_label: format!("tractive force tau ({stress_unit})"),
            series,
            vertical_marks: Vec::new(),
            shade_below_zero: None,
            y_floor: None,
        };
        out.push((format!("tractive-force-{}", file_name(&v.name)), chart, csv));
    }
    Ok(out)
}

fn tractive_effort_vs_slip(
    scenario: &Scenario,
    base: &Report,
) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let stress_unit = Dimension::Pressure.unit(units);
    let first = &base.vehicles[0];
    let vehicle = &scenario.vehicles[0];
    let tau_max = first.rows.get(Row::SoilStrength).unwrap_or(f64::NAN);
    let l = first.footprint.length;
    let params = scenario.soil.params();
    // The shear characters' curves take the analytic peak S_m of eq. 7, whatever the
    // scenario's peak rule.
    let operating = scenario.operating.with_peak_rule(PeakRule::Analytic);
    let mut csv = format!(
        "soil,k1 [{}],k2,slip,tractive_effort [{stress_unit}]\n",
        Dimension::InverseLength.unit(units)
    );
    let mut series = Vec::new();
    for (i, (label, k1, k2)) in SHEAR_CHARACTERS.iter().enumerate() {
        let soil = Soil::new(SoilParams {
            k1: *k1,
            k2: *k2,
            ..params
        })?;
        let context = SoilContext::new(&soil, &operating)?;
        let load = vehicle_load(&context, &operating, vehicle)?;
        let k1_shown = Dimension::InverseLength.from_internal(*k1, units);
        let mut points = Vec::new();
        for slip in grid(0.0, 1.0, SAMPLES) {
            let kinematics = Kinematics::at(&context, slip, l, l);
            let effort = pulls(vehicle, &load, &kinematics)?.effort();
            let shown = Dimension::Pressure.from_internal(effort, units);
            points.push((100.0 * slip, shown));
            let _ = writeln!(csv, "{},{k1_shown},{k2},{slip},{shown}", csv_field(label));
        }
        series.push(Series {
            name: format!(
                "{label}: K1 = {} {}, K2 = {k2}",
                short(k1_shown),
                Dimension::InverseLength.unit(units)
            ),
            points,
            style: SeriesStyle::Line,
            colour: i,
        });
    }
    let chart = LineChart {
        title: format!(
            "Tractive effort against slip ({}: tau_max = {} {stress_unit}, l = {} {})",
            first.name,
            short(Dimension::Pressure.from_internal(tau_max, units)),
            short(Dimension::Length.from_internal(l, units)),
            Dimension::Length.unit(units)
        ),
        x_label: "slip i (%)".to_owned(),
        y_label: format!("tractive effort per unit area ({stress_unit})"),
        series,
        vertical_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
    };
    Ok(("tractive-effort-vs-slip".to_owned(), chart, csv))
}

fn dp_vs_slip(
    scenario: &Scenario,
    base: &Report,
) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let force_unit = Dimension::Force.unit(units);
    let mut csv = format!("vehicle,slip,drawbar_pull_tractive [{force_unit}]\n");
    let mut series: Vec<Series> = base
        .vehicles
        .iter()
        .enumerate()
        .map(|(i, v)| Series {
            name: format!("{} DP from tractive force", v.name),
            points: Vec::new(),
            style: SeriesStyle::Line,
            colour: i,
        })
        .collect();
    for slip in grid(0.0, 1.0, SAMPLES) {
        let report = evaluate(&with_slip(scenario, slip)?)?;
        for (i, v) in report.vehicles.iter().enumerate() {
            let dp =
                Dimension::Force.from_internal(get(&report, i, Row::DrawbarPullTractive), units);
            series[i].points.push((100.0 * slip, dp));
            let _ = writeln!(csv, "{},{slip},{dp}", csv_field(&v.name));
        }
    }
    let operating = 100.0 * scenario.operating.slip().get();
    let chart = LineChart {
        title: "Drawbar pull from tractive force against slip".to_owned(),
        x_label: "slip i (%)".to_owned(),
        y_label: format!("drawbar pull tau(i x) A - Rc ({force_unit})"),
        series,
        vertical_marks: vec![(operating, format!("operating slip {} %", short(operating)))],
        shade_below_zero: Some("NO-GO (DP < 0)".to_owned()),
        y_floor: None,
    };
    Ok(("dp-vs-slip".to_owned(), chart, csv))
}

/// Wong and Reece's driven rigid wheel against slip, one chart per wheeled vehicle with a
/// diameter on a soil with K: DP/W of all wheels, one wheel's torque coefficient T/(W_w·r)
/// and its sinkage ratio z/D, all dimensionless on one axis. A slip at which the wheel would
/// sink past its axle is a gap (an empty cell in the CSV).
fn wheel_vs_slip(scenario: &Scenario) -> Result<Vec<(String, LineChart, String)>, ReportError> {
    let units = scenario.units;
    let (force, torque, length) = (
        Dimension::Force.unit(units),
        Dimension::Torque.unit(units),
        Dimension::Length.unit(units),
    );
    let context = SoilContext::new(&scenario.soil, &scenario.operating)?;
    let mut out = Vec::new();
    for vehicle in &scenario.vehicles {
        let (Some(diameter), Some(axles)) = (vehicle.diameter(), vehicle.axles()) else {
            continue;
        };
        if context.soil.shear_modulus_k().is_none() {
            continue;
        }
        let in_vehicle = |problem| ReportError::Vehicle {
            vehicle: vehicle.name().to_owned(),
            problem,
        };
        let load = vehicle_load(&context, &scenario.operating, vehicle)?;
        let wheel_load = load.soil_weight() / f64::from(2 * axles);
        let r = diameter / 2.0;
        let mut csv = format!(
            "slip,wr_dp_per_weight [-],wr_torque [{torque}],wr_sinkage [{length}],torque_coefficient [-],sinkage_ratio [-]\n"
        );
        let names = ["DP/W (all wheels)", "torque T/(W_w r)", "sinkage z/D"];
        let styles = [SeriesStyle::Line, SeriesStyle::Dashed, SeriesStyle::Line];
        let mut series: Vec<Series> = (0..3)
            .map(|i| Series {
                name: names[i].to_owned(),
                points: Vec::new(),
                style: styles[i],
                colour: i,
            })
            .collect();
        let mut gaps = 0;
        for slip in grid(0.0, 1.0, SAMPLES) {
            let rows = Slip::new(slip)
                .map_err(ReportError::Shear)
                .and_then(|i| WongReeceRows::new(&context, i, vehicle, &load).map_err(in_vehicle));
            match rows {
                Ok(Some(rows)) => {
                    let values = [
                        rows.dp_per_weight(),
                        rows.torque() / (wheel_load * r),
                        rows.rut_depth() / diameter,
                    ];
                    for (s, v) in series.iter_mut().zip(values) {
                        s.points.push((100.0 * slip, v));
                    }
                    let _ = writeln!(
                        csv,
                        "{slip},{},{},{},{},{}",
                        values[0],
                        Dimension::Torque.from_internal(rows.torque(), units),
                        Dimension::Length.from_internal(rows.rut_depth(), units),
                        values[1],
                        values[2]
                    );
                }
                Ok(None) => break,
                Err(ReportError::Vehicle {
                    problem: VehicleProblem::Soil(SoilError::SinksPastAxle),
                    ..
                }) => {
                    gaps += 1;
                    let _ = writeln!(csv, "{slip},,,,,");
                }
                Err(e) => return Err(e),
            }
        }
        let operating = 100.0 * scenario.operating.slip().get();
        let wr = context.soil.wong_reece();
        let chart = LineChart {
            title: format!(
                "Driven rigid wheel (Wong-Reece): {}, D = {} {length}, W_w = {} {force}{}",
                vehicle.name(),
                short(Dimension::Length.from_internal(diameter, units)),
                short(Dimension::Force.from_internal(wheel_load, units)),
                if gaps > 0 {
                    format!("; {gaps} slips sink past the axle (gaps)")
                } else {
                    String::new()
                }
            ),
            x_label: format!(
                "slip i (%); theta_m = ({} + {} i) theta1",
                short(wr.theta_m_a0()),
                short(wr.theta_m_a1())
            ),
            y_label: "DP/W, T/(W_w r), z/D (-)".to_owned(),
            series,
            vertical_marks: vec![(operating, format!("operating slip {} %", short(operating)))],
            shade_below_zero: Some("DP < 0".to_owned()),
            y_floor: None,
        };
        out.push((
            format!("wheel-vs-slip-{}", file_name(vehicle.name())),
            chart,
            csv,
        ));
    }
    Ok(out)
}

/// A vehicle's load stage on the soil of `context`.
fn vehicle_load(
    context: &SoilContext,
    operating: &crate::model::Operating,
    vehicle: &bekker_vehicle::Vehicle,
) -> Result<Load, ReportError> {
    let in_vehicle = |problem| ReportError::Vehicle {
        vehicle: vehicle.name().to_owned(),
        problem,
    };
    let geometry = Geometry::new(context, vehicle).map_err(in_vehicle)?;
    Load::new(context, operating, vehicle, &geometry).map_err(in_vehicle)
}

/// The pulls of a vehicle's load at `kinematics`.
fn pulls(
    vehicle: &bekker_vehicle::Vehicle,
    load: &Load,
    kinematics: &Kinematics,
) -> Result<Pulls, ReportError> {
    Pulls::new(load, kinematics).map_err(|e| ReportError::Vehicle {
        vehicle: vehicle.name().to_owned(),
        problem: e.into(),
    })
}

/// A number for a legend: four significant digits.
fn short(value: f64) -> String {
    crate::render::format_significant(value, 4)
}

/// A vehicle name as a file-name part: letters, digits, `-` and `_`, the rest `_`.
fn file_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
