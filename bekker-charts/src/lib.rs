//! # bekker-charts
//!
//! One job: draw the charts of Bekker's Derived Terramechanics Model (BDTM, Laughery,
//! Gerhart and Goetz, TACOM 1999; the paper's "Charts" section, Figures 5 to 7) and the
//! project's own (wheel models against slip, shear curves, soil fits, Monte Carlo risk), each
//! as an SVG picture (plotters) plus a CSV of exactly the plotted points. The crate does no
//! IO: a chart is a file name and its text, written by the caller.
//!
//! ## Units
//! A chart's axes and its CSV columns are in its scenario's unit system, each column's header
//! naming its unit; slips and DP/W are dimensionless.
//!
//! ## Invariants
//! - Every point plotted is a point of the CSV beside it, in the scenario's unit system.
//! - A chart's curves come from the staged kernel of `bekker-report` (`bekker_report::stages`),
//!   the rows' one composition, never from a formula of its own.
//! - The same inputs draw the same bytes, whatever the number of threads.
//!
//! ```
//! use bekker_charts::{ChartKind, chart};
//! use bekker_report::Scenario;
//!
//! let files = chart(&Scenario::spreadsheet()?, ChartKind::DpwVsK)?;
//! assert_eq!(files[0].stem, "dpw-vs-k");
//! assert!(files[0].svg.starts_with("<svg") && files[0].csv.lines().count() > 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod figure;
mod fit;
mod risk;
mod svg;

use std::fmt::Write as _;

use bekker_shear::{PeakRule, Slip};
use bekker_soil::{Soil, SoilError, SoilParams};
use bekker_vehicle::{Gear, Vehicle};

pub use figure::FigureSize;
pub use fit::fit_chart;
pub use risk::{risk_charts, risk_grid_chart};
pub use svg::{LineChart, Series, SeriesStyle};

use bekker_report::csv_field;
use bekker_report::stages::{
    Geometry, Kinematics, Load, Pulls, SoilContext, WongReeceRows, closed_stages,
};
use bekker_report::{Dimension, ModulusUnit, Operating, ReportError, Scenario, VehicleProblem};

/// Why a chart could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChartError {
    /// The scenario's report, which every chart starts from, could not be made.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The chart would hold more vehicles than it can show apart.
    #[error(
        "{chart} draws at most {most} vehicles ({why}); this scenario has {vehicles}: chart a selection of them, or use bdtm sweep for many"
    )]
    TooMany {
        /// The chart's name.
        chart: &'static str,
        /// The scenario's vehicles.
        vehicles: usize,
        /// The most the chart draws.
        most: usize,
        /// Why.
        why: &'static str,
    },
    /// A figure size outside the allowed ranges ([`FigureSize::WIDTHS`],
    /// [`FigureSize::HEIGHTS`]), or not written as `WIDTHxHEIGHT`.
    #[error(
        "{asked}: a chart's size is WIDTHxHEIGHT in shown pixels, the width 480 to 3840 and the height 300 to 2400 (the default is 960x600)"
    )]
    Size {
        /// The size as asked for.
        asked: String,
    },
    /// The drawing failed.
    #[error("cannot draw the chart '{title}': {reason}")]
    Draw {
        /// The chart's title.
        title: String,
        /// What went wrong.
        reason: String,
    },
    /// A vehicle index that the chart does not have ([`chart_of_vehicle`]).
    #[error("index = {index} is out of range: {allowed}")]
    Index {
        /// The index asked for.
        index: usize,
        /// The indices there are, in words.
        allowed: String,
    },
    /// Wheel-vs-slip has nothing to draw for the vehicle ([`chart_of_vehicle`]).
    #[error(
        "wheel-vs-slip: no chart to draw for vehicle {index} (wheel-vs-slip needs a wheeled vehicle with a diameter on a soil with shear_modulus_k)"
    )]
    NoWheel {
        /// The vehicle's index.
        index: usize,
    },
}

impl ChartError {
    /// The error as the command line and the calculator say it: a report's error in the
    /// scenario's units `units`, led once by the chart's name.
    pub fn message(&self, kind: ChartKind, units: bekker_report::UnitSystem) -> String {
        let message = match self {
            ChartError::Report(e) => e.in_units(units),
            other => other.to_string(),
        };
        if message.starts_with(kind.name()) {
            message
        } else {
            format!("{}: {message}", kind.name())
        }
    }

    /// The field of `scenario` (the whole scenario a chart was asked of) the error is about:
    /// a report's field (its vehicle found by name), `index` for an index out of range, the
    /// vehicle for one with nothing to draw, else `vehicle`.
    pub fn field(&self, scenario: &Scenario) -> String {
        match self {
            ChartError::Report(e) => e.field(scenario),
            ChartError::Index { .. } => "index".to_owned(),
            ChartError::NoWheel { index } => format!("vehicle[{index}]"),
            _ => "vehicle".to_owned(),
        }
    }
}

/// The chart `kind` as the calculator and the Python package ask for it: for a chart with a
/// file per vehicle (tractive-force, wheel-vs-slip), that of vehicle `index` alone (a call
/// pays for the one chart it gets); for a chart of every vehicle, the chart, with `index` 0.
///
/// ```
/// use bekker_charts::{ChartKind, chart_of_vehicle};
/// use bekker_report::Scenario;
/// let golden = Scenario::spreadsheet()?;
/// let wheeled = chart_of_vehicle(&golden, ChartKind::TractiveForce, 1)?;
/// assert_eq!(wheeled.stem, "tractive-force-wheeled");
/// let error = chart_of_vehicle(&golden, ChartKind::DpwVsK, 1).unwrap_err();
/// assert_eq!(error.to_string(), "index = 1 is out of range: dpw-vs-k is one chart of every vehicle, index 0");
/// assert_eq!(error.field(&golden), "index");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn chart_of_vehicle(
    scenario: &Scenario,
    kind: ChartKind,
    index: usize,
) -> Result<ChartFile, ChartError> {
    let count = scenario.vehicles.len();
    let files = if kind.per_vehicle() {
        if index >= count {
            return Err(ChartError::Index {
                index,
                allowed: format!(
                    "{} draws a chart per vehicle, index 0 to {} for this scenario",
                    kind.name(),
                    count.saturating_sub(1)
                ),
            });
        }
        let mut one = scenario.clone();
        let vehicle = one.vehicles.swap_remove(index);
        one.vehicles = vec![vehicle];
        chart(&one, kind)?
    } else if index != 0 {
        return Err(ChartError::Index {
            index,
            allowed: format!("{} is one chart of every vehicle, index 0", kind.name()),
        });
    } else {
        chart(scenario, kind)?
    };
    files
        .into_iter()
        .next()
        .ok_or(ChartError::NoWheel { index })
}

/// The charts `bdtm chart` draws.
/// What each draws is [`ChartKind::summary`]'s, the one description the CLI's help shows too.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartKind {
    /// DP/W against kφ (paper Figure 5).
    DpwVsK,
    /// Tractive force along the contact (paper Figure 6).
    TractiveForce,
    /// Tractive effort against slip (paper Figure 7).
    TractiveEffortVsSlip,
    /// Drawbar pull against slip.
    DpVsSlip,
    /// Wong and Reece's rigid wheel against slip.
    WheelVsSlip,
}

impl ChartKind {
    /// Whether the chart is drawn one file per vehicle (tractive-force, wheel-vs-slip).
    pub fn per_vehicle(self) -> bool {
        matches!(self, ChartKind::TractiveForce | ChartKind::WheelVsSlip)
    }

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

    /// What the chart draws, in a sentence.
    ///
    /// ```
    /// use bekker_charts::ChartKind;
    /// assert!(ChartKind::DpwVsK.summary().ends_with("(paper Figure 5)"));
    /// ```
    pub fn summary(self) -> &'static str {
        match self {
            ChartKind::DpwVsK => {
                "DP/W and DP_tractive/W against the soil modulus kφ (kc scaled with it), one curve per vehicle (paper Figure 5)"
            }
            ChartKind::TractiveForce => {
                "Tractive force along the contact at 10, 20, 30, 40 and 100 % slip, one chart per vehicle (paper Figure 6)"
            }
            ChartKind::TractiveEffortVsSlip => {
                "Tractive effort against slip for three soils of different shear character (paper Figure 7)"
            }
            ChartKind::DpVsSlip => {
                "Drawbar pull from the tractive force at x (BDTM's DP_tractive) against slip, one curve per vehicle; its peak is not the report's optimum slip, which maximises the tractive effort (the slip integral)"
            }
            ChartKind::WheelVsSlip => {
                "Wong and Reece's driven rigid wheel against slip: DP/W, the torque coefficient T/(W₁·r) (W₁ the load on one wheel) and the sinkage ratio z/D, one chart per wheeled vehicle with a diameter on a soil with Janosi's K (none otherwise)"
            }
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

/// The colours of the palette (see [`LineChart`]): a chart with one curve per vehicle draws
/// at most this many vehicles.
const PALETTE_SIZE: usize = 7;

/// The most vehicles a chart of one file per vehicle draws in one call.
const MAX_CHART_FILES: usize = 100;

/// Evenly spaced samples a curve starts from; where it bends, more are added (see
/// [`sample`]).
const SAMPLES: usize = 101;

/// The most samples of one curve.
const MAX_SAMPLES: usize = 801;

/// Draws one kind of chart for `scenario`. A chart draws what can be drawn: where the model
/// refuses a vehicle's point (a value that is not finite, a rigid wheel past its axle) the
/// curve has a gap, and the CSV an empty cell.
///
/// ```
/// use bekker_charts::{ChartKind, chart};
/// use bekker_report::Scenario;
/// let files = chart(&Scenario::spreadsheet()?, ChartKind::TractiveForce)?;
/// // One chart per vehicle.
/// assert_eq!(files.len(), 2);
/// assert!(files[0].svg.starts_with("<svg") && files[0].csv.starts_with("slip,"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn chart(scenario: &Scenario, kind: ChartKind) -> Result<Vec<ChartFile>, ChartError> {
    if scenario.vehicles.is_empty() {
        return Err(ReportError::NoVehicles.into());
    }
    let vehicles = scenario.vehicles.len();
    let (most, why) = match kind {
        ChartKind::DpwVsK | ChartKind::DpVsSlip => (
            PALETTE_SIZE,
            "each vehicle's curve has its own colour, and the palette has seven",
        ),
        ChartKind::TractiveForce | ChartKind::WheelVsSlip => {
            (MAX_CHART_FILES, "one chart per vehicle")
        }
        ChartKind::TractiveEffortVsSlip => (usize::MAX, ""),
    };
    if vehicles > most {
        return Err(ChartError::TooMany {
            chart: kind.name(),
            vehicles,
            most,
            why,
        });
    }
    let plain = match kind {
        ChartKind::DpwVsK => vec![dpw_vs_k(scenario)?],
        ChartKind::TractiveForce => tractive_force(scenario)?,
        ChartKind::TractiveEffortVsSlip => vec![tractive_effort_vs_slip(scenario)?],
        ChartKind::DpVsSlip => vec![dp_vs_slip(scenario)?],
        ChartKind::WheelVsSlip => wheel_vs_slip(scenario)?,
    };
    plain.into_iter().map(ChartFile::drawn).collect()
}

impl ChartFile {
    /// The file of a chart named `stem` with the CSV of its points, its SVG drawn.
    fn drawn((stem, chart, csv): (String, LineChart, String)) -> Result<ChartFile, ChartError> {
        Ok(ChartFile {
            stem,
            svg: chart.to_svg()?,
            csv,
            chart,
        })
    }
}

/// Samples curves y_k(t) on t in [a, b] for a chart: [`SAMPLES`] evenly spaced values, then,
/// pass by pass, the midpoints of the intervals next to every point where a curve bends (its
/// value lies off the chord of its neighbours by more than 1/500 of the curves' range, in the
/// plotted coordinates) or where a curve starts or stops (a gap's edge), up to
/// [`MAX_SAMPLES`]. `f(t)` gives the plotted x and the curves' values, NaN where a curve has
/// no value.
fn sample<E>(
    a: f64,
    b: f64,
    mut f: impl FnMut(f64) -> Result<(f64, Vec<f64>), E>,
) -> Result<Vec<(f64, f64, Vec<f64>)>, E> {
    let mut points = Vec::with_capacity(MAX_SAMPLES);
    for t in grid(a, b, SAMPLES) {
        let (x, ys) = f(t)?;
        points.push((t, x, ys));
    }
    for _ in 0..8 {
        let finite = || {
            points
                .iter()
                .flat_map(|p| p.2.iter())
                .filter(|y| y.is_finite())
        };
        let (lo, hi) = finite().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &y| {
            (lo.min(y), hi.max(y))
        });
        let (x_lo, x_hi) = (points[0].1, points[points.len() - 1].1);
        let (y_span, x_span) = ((hi - lo).max(1e-300), (x_hi - x_lo).abs().max(1e-300));
        let mut refine = vec![false; points.len()];
        for j in 1..points.len() - 1 {
            let (p, q, r) = (&points[j - 1], &points[j], &points[j + 1]);
            let bends = (0..q.2.len()).any(|k| {
                let (y0, y1, y2) = (p.2[k], q.2[k], r.2[k]);
                if !(y0.is_finite() && y1.is_finite() && y2.is_finite()) {
                    return y0.is_finite() != y2.is_finite();
                }
                // The middle point's distance from the chord, in fractions of the plot.
                let w = (q.1 - p.1) / (r.1 - p.1);
                let chord = y0 + w * (y2 - y0);
                let off = ((y1 - chord) / y_span).abs();
                let wide = ((r.1 - p.1) / x_span).abs() > 1e-4;
                off > 2e-3 && wide
            });
            if bends {
                refine[j - 1] = true;
                refine[j] = true;
            }
        }
        let wanted = refine.iter().filter(|&&r| r).count();
        if wanted == 0 || points.len() + wanted > MAX_SAMPLES {
            break;
        }
        let mut next = Vec::with_capacity(points.len() + wanted);
        for j in 0..points.len() {
            let last = j + 1 == points.len();
            let t = points[j].0;
            next.push(points[j].clone());
            if !last && refine[j] {
                let mid = 0.5 * (t + points[j + 1].0);
                let (x, ys) = f(mid)?;
                next.push((mid, x, ys));
            }
        }
        points = next;
    }
    Ok(points)
}

/// `n` evenly spaced values from `a` to `b`, ends included.
fn grid(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

/// The soil with its Bevameter moduli kc and kφ both scaled by `scale` > 0: a softer or
/// firmer soil of the same character (n and kc/kφ kept).
fn moduli_scaled(soil: &Soil, scale: f64) -> Result<Soil, ReportError> {
    let params = soil.params();
    Ok(Soil::new(SoilParams {
        kc: params.kc * scale,
        kphi: params.kphi * scale,
        ..params
    })?
    .with_shear(*soil.shear())
    .with_wong_reece(soil.wong_reece()))
}

/// DP/W and DP_tractive/W of a vehicle, NaN where the model refuses it.
fn pulls_per_weight(context: &SoilContext, operating: &Operating, vehicle: &Vehicle) -> [f64; 2] {
    match closed_stages(context, operating, vehicle) {
        Ok((_, load, pulls)) => [
            load.dp_per_weight(),
            pulls.tractive_pull() / vehicle.weight(),
        ],
        Err(_) => [f64::NAN; 2],
    }
}

/// The modulus scale at which a vehicle's DP crosses 0, if it does: DP grows with the
/// moduli, since the compaction resistance falls as their power −1/n.
fn break_even_scale(scenario: &Scenario, vehicle: &Vehicle) -> Result<Option<f64>, ReportError> {
    let dp = |s: f64| -> Result<f64, ReportError> {
        let context = SoilContext::new(&moduli_scaled(&scenario.soil, s)?, &scenario.operating)?;
        Ok(pulls_per_weight(&context, &scenario.operating, vehicle)[0])
    };
    let (mut lo, mut hi) = (1e-9, 1e9);
    let (at_lo, at_hi) = (dp(lo)?, dp(hi)?);
    if !(at_lo < 0.0 && at_hi >= 0.0) {
        return Ok(None);
    }
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        // A refused point counts as not yet GO.
        if dp(mid)? >= 0.0 { hi = mid } else { lo = mid }
    }
    Ok(Some(hi))
}

/// A CSV cell: the value, or nothing where the model has none.
fn cell(value: f64) -> String {
    if value.is_finite() {
        value.to_string()
    } else {
        String::new()
    }
}

/// A vehicle's running gear in words, for a title: "2 tracks, 3 x 25 in" or "2 axles,
/// 4 x 6 in prints".
fn gear(vehicle: &Vehicle, units: bekker_report::UnitSystem) -> String {
    let length = |v: f64| short(Dimension::Length.from_internal(v, units));
    let unit = Dimension::Length.unit(units);
    match vehicle.gear() {
        Gear::Track {
            width,
            length: l,
            count,
        } => format!("{count} tracks, {} × {} {unit}", length(width), length(l)),
        Gear::Wheeled {
            tyre_width,
            print_length,
            axles,
        } => format!(
            "{axles} axles, {} × {} {unit} prints",
            length(tyre_width),
            length(print_length)
        ),
    }
}

/// The span of dpw_vs_k's modulus scales: from a quarter of the softest vehicle's break-even
/// scale to twice the largest of it and the scenario's own (1), or 0.05 to 2 where no vehicle
/// breaks even.
fn modulus_scales(scenario: &Scenario) -> Result<(f64, f64), ReportError> {
    let mut breaks = Vec::new();
    for vehicle in &scenario.vehicles {
        if let Some(s) = break_even_scale(scenario, vehicle)? {
            breaks.push(s);
        }
    }
    let low = breaks.iter().copied().fold(f64::INFINITY, f64::min);
    let high = breaks.iter().copied().fold(1.0, f64::max);
    Ok(if low.is_finite() {
        (0.25 * low, 2.0 * high)
    } else {
        (0.05, 2.0)
    })
}

/// dpw_vs_k's curves of every vehicle (DP/W and DP_tractive/W at each sampled point) and its
/// CSV after `header`, and whether every curve has a colour of its own.
fn pull_series(
    scenario: &Scenario,
    points: &[(f64, f64, Vec<f64>)],
    header: String,
) -> (Vec<Series>, String, bool) {
    let mut csv = header;
    let mut series: Vec<Series> = Vec::new();
    // Every curve its own colour while the palette lasts (three vehicles); beyond, each
    // vehicle its own colour, its two curves told apart by the dash, which the y axis's title
    // says once (the dashed curves are left out of the legend, which would not fit).
    let own_colours = 2 * scenario.vehicles.len() <= PALETTE_SIZE;
    for (i, v) in scenario.vehicles.iter().enumerate() {
        for (j, (suffix, style)) in [
            ("DP/W", SeriesStyle::Line),
            ("DP_tractive/W", SeriesStyle::Dashed),
        ]
        .into_iter()
        .enumerate()
        {
            let name = match (own_colours, j) {
                (true, _) => format!("{} {suffix}", v.name()),
                (false, 0) => v.name().to_owned(),
                (false, _) => String::new(),
            };
            series.push(Series {
                name,
                points: points
                    .iter()
                    .map(|(_, x, ys)| (*x, ys[2 * i + j]))
                    .collect(),
                style,
                colour: if own_colours { 2 * i + j } else { i },
            });
        }
        for (_, x, ys) in points {
            let _ = writeln!(
                csv,
                "{},{x},{},{}",
                csv_field(v.name()),
                cell(ys[2 * i]),
                cell(ys[2 * i + 1])
            );
        }
    }
    (series, csv, own_colours)
}

/// Figure 5: DP/W against the soil modulus. kc and kφ are scaled together (the soil's n and
/// kc/kφ kept), the x axis shows kφ (kc when kφ = 0), from a quarter of the softest vehicle's
/// break-even modulus to twice the largest of it and the scenario's. The chart stops at
/// DP/W = −1 and says so; the CSV has every point.
fn dpw_vs_k(scenario: &Scenario) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let operating = &scenario.operating;
    let params = scenario.soil.params();
    let (s0, s1) = modulus_scales(scenario)?;
    let on_kphi = params.kphi > 0.0;
    let (shown, internal) = if on_kphi {
        (ModulusUnit::Kphi, params.kphi)
    } else {
        (ModulusUnit::Kc, params.kc)
    };
    let modulus = shown.from_internal(internal, params.n, units);
    let unit = shown.unit(units);
    // The CSV's header keeps the ASCII names (data for programs); the chart writes symbols.
    let (name, symbol) = if on_kphi {
        ("kphi", "kφ")
    } else {
        ("kc", "kc")
    };
    // Log-spaced, so that the soft end where the vehicles turn NO-GO is resolved.
    let points = sample(0.0, 1.0, |t| -> Result<(f64, Vec<f64>), ReportError> {
        let s = s0 * (s1 / s0).powf(t);
        let context = SoilContext::new(&moduli_scaled(&scenario.soil, s)?, operating)?;
        let ys = scenario
            .vehicles
            .iter()
            .flat_map(|v| pulls_per_weight(&context, operating, v))
            .collect();
        Ok((s * modulus, ys))
    })?;
    let header = format!("vehicle,{name} [{unit}],dp_per_weight [-],dp_tractive_per_weight [-]\n");
    let (series, csv, own_colours) = pull_series(scenario, &points, header);
    // kc/kφ in the shown units has the dimension of a length.
    let other = if on_kphi {
        let ratio = ModulusUnit::Kc.from_internal(params.kc, params.n, units)
            / ModulusUnit::Kphi.from_internal(params.kphi, params.n, units);
        format!("kc/kφ = {} {}", short(ratio), Dimension::Length.unit(units))
    } else {
        "kφ = 0".to_owned()
    };
    let chart = LineChart {
        title: "Traction coefficient against soil modulus".to_owned(),
        x_label: format!(
            "{symbol} ({}), kc scaled with it; n = {}, {other}",
            pretty_unit(unit),
            short(params.n)
        ),
        y_label: if own_colours {
            "DP / W (-)".to_owned()
        } else {
            "DP/W (solid), DP_tractive/W (dashed) (-)".to_owned()
        },
        series,
        vertical_marks: vec![(modulus, format!("scenario {symbol} = {}", short(modulus)))],
        horizontal_marks: Vec::new(),
        shade_below_zero: Some("NO-GO (DP/W < 0)".to_owned()),
        y_floor: Some(-1.0),
        x_names: Vec::new(),
    };
    Ok(("dpw-vs-k".to_owned(), chart, csv))
}

/// Figure 6: the tractive force along the contact at the paper's slips, one chart per
/// vehicle.
fn tractive_force(scenario: &Scenario) -> Result<Vec<(String, LineChart, String)>, ReportError> {
    let units = scenario.units;
    let length_unit = Dimension::Length.unit(units);
    let stress_unit = Dimension::Pressure.unit(units);
    let operating = &scenario.operating;
    let context = SoilContext::new(&scenario.soil, operating)?;
    let mut out = Vec::new();
    for vehicle in &scenario.vehicles {
        let load = vehicle_load(&context, operating, vehicle)?;
        let l = vehicle.footprint().length;
        let points = sample(0.0, l, |x| -> Result<(f64, Vec<f64>), ReportError> {
            let ys = FORCE_SLIPS
                .iter()
                .map(|&slip| {
                    let kinematics = Kinematics::at(&context, slip, x, l);
                    pulls(vehicle, &load, &kinematics)
                        .map(|p| Dimension::Pressure.from_internal(p.force(), units))
                })
                .collect::<Result<Vec<f64>, ReportError>>()?;
            Ok((Dimension::Length.from_internal(x, units), ys))
        })?;
        let mut csv = format!("slip,x [{length_unit}],tractive_force [{stress_unit}]\n");
        let mut series = Vec::new();
        for (i, &slip) in FORCE_SLIPS.iter().enumerate() {
            for (_, x, ys) in &points {
                let _ = writeln!(csv, "{slip},{x},{}", cell(ys[i]));
            }
            series.push(Series {
                name: format!("{:.0} % slip", slip * 100.0),
                points: points.iter().map(|(_, x, ys)| (*x, ys[i])).collect(),
                style: SeriesStyle::Line,
                colour: i,
            });
        }
        let chart = LineChart {
            title: format!(
                "Tractive force under the contact: {} ({})",
                vehicle.name(),
                gear(vehicle, units)
            ),
            x_label: format!("distance x behind the front of the contact ({length_unit})"),
            y_label: format!("tractive force τ ({stress_unit})"),
            series,
            vertical_marks: Vec::new(),
            horizontal_marks: Vec::new(),
            shade_below_zero: None,
            y_floor: None,
            x_names: Vec::new(),
        };
        out.push((
            format!("tractive-force-{}", file_name(vehicle.name())),
            chart,
            csv,
        ));
    }
    Ok(unique_stems(out))
}

/// The charts with their file stems made unique: vehicles whose names map to one file name
/// (`a/b`, `a_b` and `a b` all give `a_b`) get `-2`, `-3`, … after the first, in order, so
/// that no chart overwrites another.
fn unique_stems(charts: Vec<(String, LineChart, String)>) -> Vec<(String, LineChart, String)> {
    let mut used = std::collections::HashSet::new();
    charts
        .into_iter()
        .map(|(stem, chart, csv)| {
            let mut unique = stem.clone();
            let mut k = 1;
            while !used.insert(unique.clone()) {
                k += 1;
                unique = format!("{stem}-{k}");
            }
            (unique, chart, csv)
        })
        .collect()
}

/// Figure 7: the slip integral against slip for three shear characters, on the first
/// vehicle's contact.
fn tractive_effort_vs_slip(
    scenario: &Scenario,
) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let stress_unit = Dimension::Pressure.unit(units);
    let vehicle = &scenario.vehicles[0];
    let l = vehicle.footprint().length;
    let params = scenario.soil.params();
    // The shear characters' curves take the analytic peak S_m of eq. 7, whatever the
    // scenario's peak rule.
    let operating = scenario.operating.with_peak_rule(PeakRule::Analytic);
    let mut csv = format!(
        "soil,k1 [{}],k2,slip,tractive_effort [{stress_unit}]\n",
        Dimension::InverseLength.unit(units)
    );
    let mut series = Vec::new();
    let mut tau_max = f64::NAN;
    for (i, (label, k1, k2)) in SHEAR_CHARACTERS.iter().enumerate() {
        let soil = Soil::new(SoilParams {
            k1: *k1,
            k2: *k2,
            ..params
        })?;
        let context = SoilContext::new(&soil, &operating)?;
        let load = vehicle_load(&context, &operating, vehicle)?;
        tau_max = load.soil_strength();
        let k1_shown = Dimension::InverseLength.from_internal(*k1, units);
        let points = sample(0.0, 1.0, |slip| -> Result<(f64, Vec<f64>), ReportError> {
            let kinematics = Kinematics::at(&context, slip, l, l);
            let effort = pulls(vehicle, &load, &kinematics)?.effort();
            Ok((
                100.0 * slip,
                vec![Dimension::Pressure.from_internal(effort, units)],
            ))
        })?;
        for (slip, _, ys) in &points {
            let _ = writeln!(
                csv,
                "{},{k1_shown},{k2},{slip},{}",
                csv_field(label),
                cell(ys[0])
            );
        }
        series.push(Series {
            name: format!(
                "{label}: K₁ = {} {}, K₂ = {k2}",
                short(k1_shown),
                Dimension::InverseLength.unit(units)
            ),
            points: points.iter().map(|(_, x, ys)| (*x, ys[0])).collect(),
            style: SeriesStyle::Line,
            colour: i,
        });
    }
    let chart = LineChart {
        title: format!(
            "Tractive effort against slip ({}: τₘₐₓ = {} {stress_unit}, l = {} {})",
            vehicle.name(),
            short(Dimension::Pressure.from_internal(tau_max, units)),
            short(Dimension::Length.from_internal(l, units)),
            Dimension::Length.unit(units)
        ),
        x_label: "slip i (%)".to_owned(),
        y_label: format!("tractive effort per unit area ({stress_unit})"),
        series,
        vertical_marks: Vec::new(),
        horizontal_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
        x_names: Vec::new(),
    };
    Ok(("tractive-effort-vs-slip".to_owned(), chart, csv))
}

/// The drawbar pull from the tractive force against slip, one curve per vehicle.
fn dp_vs_slip(scenario: &Scenario) -> Result<(String, LineChart, String), ReportError> {
    let units = scenario.units;
    let force_unit = Dimension::Force.unit(units);
    let context = SoilContext::new(&scenario.soil, &scenario.operating)?;
    let points = sample(0.0, 1.0, |slip| -> Result<(f64, Vec<f64>), ReportError> {
        let operating = scenario.operating.with_slip(slip)?;
        let ys = scenario
            .vehicles
            .iter()
            .map(|v| match closed_stages(&context, &operating, v) {
                Ok((_, _, pulls)) => Dimension::Force.from_internal(pulls.tractive_pull(), units),
                Err(_) => f64::NAN,
            })
            .collect();
        Ok((100.0 * slip, ys))
    })?;
    let mut csv = format!("vehicle,slip,drawbar_pull_tractive [{force_unit}]\n");
    let mut series = Vec::new();
    for (i, v) in scenario.vehicles.iter().enumerate() {
        for (slip, _, ys) in &points {
            let _ = writeln!(csv, "{},{slip},{}", csv_field(v.name()), cell(ys[i]));
        }
        series.push(Series {
            name: v.name().to_owned(),
            points: points.iter().map(|(_, x, ys)| (*x, ys[i])).collect(),
            style: SeriesStyle::Line,
            colour: i,
        });
    }
    let operating = 100.0 * scenario.operating.slip().get();
    let chart = LineChart {
        title: "DP_tractive = τ(i·x)·A − Rc, from the tractive force at x, against slip".to_owned(),
        x_label: "slip i (%)".to_owned(),
        y_label: format!("drawbar pull ({force_unit})"),
        series,
        vertical_marks: vec![(operating, format!("operating slip {} %", short(operating)))],
        horizontal_marks: Vec::new(),
        shade_below_zero: Some("NO-GO (DP < 0)".to_owned()),
        y_floor: None,
        x_names: Vec::new(),
    };
    Ok(("dp-vs-slip".to_owned(), chart, csv))
}

/// Wong and Reece's driven rigid wheel against slip, one chart per wheeled vehicle with a
/// diameter on a soil with K: DP/W of all wheels, one wheel's torque coefficient T/(W_w·r)
/// and its sinkage ratio z/D, all dimensionless on one axis. A slip at which the wheel would
/// sink past its axle is a gap (an empty cell in the CSV).
fn wheel_vs_slip(scenario: &Scenario) -> Result<Vec<(String, LineChart, String)>, ReportError> {
    let context = SoilContext::new(&scenario.soil, &scenario.operating)?;
    let mut out = Vec::new();
    for vehicle in &scenario.vehicles {
        if let Some(chart) = wheel_chart(scenario, &context, vehicle)? {
            out.push(chart);
        }
    }
    Ok(unique_stems(out))
}

/// [`wheel_vs_slip`]'s chart of one vehicle, None where it has no rigid wheels (a diameter
/// and axles) or the soil no Janosi K.
fn wheel_chart(
    scenario: &Scenario,
    context: &SoilContext,
    vehicle: &Vehicle,
) -> Result<Option<(String, LineChart, String)>, ReportError> {
    let units = scenario.units;
    let (force, length) = (Dimension::Force.unit(units), Dimension::Length.unit(units));
    let (Some(diameter), Some(axles)) = (vehicle.diameter(), vehicle.axles()) else {
        return Ok(None);
    };
    if context.soil.shear_modulus_k().is_none() {
        return Ok(None);
    }
    let load = vehicle_load(context, &scenario.operating, vehicle)?;
    let wheel_load = load.soil_weight() / f64::from(2 * axles);
    let (series, csv, gaps) =
        wheel_curves(scenario, context, vehicle, (&load, diameter, wheel_load))?;
    let operating = 100.0 * scenario.operating.slip().get();
    let wr = context.soil.wong_reece();
    let chart = LineChart {
        title: format!(
            "Driven rigid wheel (Wong-Reece): {}, D = {} {length}, load per wheel W₁ = {} {force}{}",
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
            "slip i (%); θₘ = ({} + {}·i)·θ₁",
            short(wr.theta_m_a0()),
            short(wr.theta_m_a1())
        ),
        y_label: "DP/W, T/(W₁·r), z/D (-)".to_owned(),
        series,
        vertical_marks: vec![(operating, format!("operating slip {} %", short(operating)))],
        horizontal_marks: Vec::new(),
        shade_below_zero: Some("DP < 0".to_owned()),
        y_floor: None,
        x_names: Vec::new(),
    };
    Ok(Some((
        format!("wheel-vs-slip-{}", file_name(vehicle.name())),
        chart,
        csv,
    )))
}

/// A rigid-wheeled vehicle's Wong-Reece curves against slip (DP/W, the torque coefficient
/// T/(W₁·r), the sinkage ratio z/D) with their CSV, and the slips that sink past the axle
/// (gaps): on its load, of wheels of `diameter` each carrying `wheel_load`.
fn wheel_curves(
    scenario: &Scenario,
    context: &SoilContext,
    vehicle: &Vehicle,
    (load, diameter, wheel_load): (&Load, f64, f64),
) -> Result<(Vec<Series>, String, usize), ReportError> {
    let units = scenario.units;
    let (torque, length) = (Dimension::Torque.unit(units), Dimension::Length.unit(units));
    let in_vehicle = |problem| ReportError::Vehicle {
        vehicle: vehicle.name().to_owned(),
        problem,
    };
    let r = diameter / 2.0;
    let mut csv = format!(
        "slip,wr_dp_per_weight [-],wr_torque [{torque}],wr_sinkage [{length}],torque_coefficient [-],sinkage_ratio [-]\n"
    );
    let names = ["DP/W (all wheels)", "torque T/(W₁·r)", "sinkage z/D"];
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
    let slips: Vec<f64> = grid(0.0, 1.0, SAMPLES).collect();
    let solve = |&slip: &f64| {
        Slip::new(slip)
            .map_err(ReportError::Shear)
            .and_then(|i| WongReeceRows::new(context, i, vehicle, load).map_err(in_vehicle))
    };
    // Each slip is a Wong-Reece solve (two quadratures in a root search), so the slips are
    // solved in parallel on rayon's threads; the results are read in order, as
    // a sequential loop would.
    let solved: Vec<_> = {
        use rayon::prelude::*;
        slips.par_iter().map(solve).collect()
    };
    for (slip, rows) in slips.into_iter().zip(solved) {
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
                for s in &mut series {
                    s.points.push((100.0 * slip, f64::NAN));
                }
                let _ = writeln!(csv, "{slip},,,,,");
            }
            Err(e) => return Err(e),
        }
    }
    Ok((series, csv, gaps))
}

/// A vehicle's load stage on the soil of `context`.
fn vehicle_load(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
) -> Result<Load, ReportError> {
    let in_vehicle = |problem| ReportError::Vehicle {
        vehicle: vehicle.name().to_owned(),
        problem,
    };
    let geometry = Geometry::new(context, vehicle).map_err(in_vehicle)?;
    Load::new(context, operating, vehicle, &geometry).map_err(in_vehicle)
}

/// The pulls of a vehicle's load at `kinematics`.
fn pulls(vehicle: &Vehicle, load: &Load, kinematics: &Kinematics) -> Result<Pulls, ReportError> {
    Pulls::new(load, kinematics).map_err(|e| ReportError::Vehicle {
        vehicle: vehicle.name().to_owned(),
        problem: e.into(),
    })
}

/// A unit as a chart writes it: powers as superscripts (`lb/in^(n+2)` as `lb/inⁿ⁺²`, `m^2`
/// as `m²`). The CSV headers keep the ASCII form, which programs read.
pub(crate) fn pretty_unit(unit: &str) -> String {
    unit.replace("^(n+1)", "ⁿ⁺¹")
        .replace("^(n+2)", "ⁿ⁺²")
        .replace("^2", "²")
        .replace("^3", "³")
}

/// A number for a legend or title: four significant digits, and a power of ten written out
/// (`5.301×10⁶`) where the number would otherwise run to many zeros (from 10⁵, below 10⁻³).
pub(crate) fn short(value: f64) -> String {
    let size = value.abs();
    if size.is_finite() && size != 0.0 && !(1e-3..1e5).contains(&size) {
        let power = size.log10().floor() as i32;
        let mantissa = value / 10f64.powi(power);
        // Rounding may carry the mantissa to 10 (9.99995 → "10"): then one power more.
        let (mantissa, power) = if bekker_report::format_significant(mantissa, 4) == "10" {
            (mantissa / 10.0, power + 1)
        } else {
            (mantissa, power)
        };
        return format!(
            "{}×10{}",
            bekker_report::format_significant(mantissa, 4),
            svg::superscript(power)
        );
    }
    bekker_report::format_significant(value, 4)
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
