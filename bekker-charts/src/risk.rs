//! The charts of a risk analysis: per vehicle a histogram of DP/W with the GO line and a bar
//! chart of the Sobol indices; for a design grid, P(GO) against the first axis.

use std::fmt::Write as _;

use bekker_report::UnitSystem;
use bekker_report::csv_field;
use bekker_study::Axis;
use bekker_study::{Grid, Histogram, RiskReport, SobolIndex, VehicleRisk};

use super::{ChartError, ChartFile, LineChart, MAX_CHART_FILES, PALETTE_SIZE, Series};
use super::{SeriesStyle, file_name, short, unique_stems};

/// The Sobol chart's x axis title: the symbols that are not the scenario file's own key
/// (`c`, `φ`) said in words.
fn input_axis<'a>(paths: impl Iterator<Item = &'a str>) -> String {
    let words: Vec<&str> = paths
        .filter_map(|p| match p {
            "soil.cohesion" => Some("c cohesion"),
            "soil.friction_angle_deg" => Some("φ friction angle"),
            _ => None,
        })
        .collect();
    if words.is_empty() {
        "uncertain input".to_owned()
    } else {
        format!("uncertain input ({})", words.join(", "))
    }
}

/// An uncertain input's symbol for the Sobol chart's axis (`soil.kphi` as `kφ`), so that the
/// names fit under their bars; an input without one keeps its PATH. The CSV keeps the PATH.
fn symbol(path: &str) -> String {
    match path {
        "soil.cohesion" => "c",
        "soil.friction_angle_deg" => "φ",
        "soil.kc" => "kc",
        "soil.kphi" => "kφ",
        "soil.n" => "n",
        "soil.k1" => "K₁",
        "soil.k2" => "K₂",
        other => other,
    }
    .to_owned()
}

/// Per vehicle: `risk-dpw-NAME` (the histogram of DP/W, the GO line at 0 and P(GO) in the
/// legend) and, with Sobol indices, `risk-sobol-NAME` (first-order and total index of each
/// input).
pub fn risk_charts(report: &RiskReport) -> Result<Vec<ChartFile>, ChartError> {
    if report.vehicles.len() * 2 > MAX_CHART_FILES {
        return Err(ChartError::TooMany {
            chart: "risk",
            vehicles: report.vehicles.len(),
            most: MAX_CHART_FILES / 2,
            why: "two charts per vehicle",
        });
    }
    let mut plain = Vec::new();
    for v in &report.vehicles {
        let Some(h) = &v.histogram else {
            continue;
        };
        plain.push(dpw_chart(v, h));
        if !v.sobol.is_empty() {
            plain.push(sobol_chart(v));
        }
    }
    unique_stems(plain)
        .into_iter()
        .map(ChartFile::drawn)
        .collect()
}

/// The bins of `v`'s histogram `h` as CSV rows (each bin's ends and share of the samples)
/// and as the chart's bars (at each bin's middle), so that the two hold the same numbers.
fn histogram_bins(v: &VehicleRisk, h: &Histogram) -> (String, Vec<(f64, f64)>) {
    let total = v.evaluated.max(1) as f64;
    let mut csv = String::from("vehicle,dp_per_weight_low,dp_per_weight_high,share\n");
    let mut points = Vec::new();
    for (k, &count) in h.counts.iter().enumerate() {
        let low = h.low + h.width * k as f64;
        let share = count as f64 / total;
        let _ = writeln!(
            csv,
            "{},{low},{},{share}",
            csv_field(&v.name),
            low + h.width
        );
        points.push((low + h.width / 2.0, share));
    }
    (csv, points)
}

/// The CSV's opening comment on the samples outside `h`'s bins, or nothing where none
/// are: the chart leaves them out, and the CSV's reader should know it.
fn tails_note(h: &Histogram) -> String {
    if h.outside.iter().sum::<u64>() > 0 {
        format!(
            "# {} samples below and {} above the bins (the 0.5 % tails) are not drawn\n",
            h.outside[0], h.outside[1]
        )
    } else {
        String::new()
    }
}

/// `risk-dpw-NAME`: the histogram `h` of `v`'s DP/W as bars, the GO line at 0 and P(GO)
/// with its interval in the legend, and the bins as CSV.
fn dpw_chart(v: &VehicleRisk, h: &Histogram) -> (String, LineChart, String) {
    let (csv, points) = histogram_bins(v, h);
    let chart = LineChart {
        title: format!(
            "DP/W of '{}' over {} samples of the uncertain soil",
            v.name, v.evaluated
        ),
        x_label: "DP/W (-)".to_owned(),
        y_label: "share of the samples per bin (-)".to_owned(),
        series: vec![Series {
            name: format!(
                "P(GO) = {} (95 %: {} to {})",
                short(v.p_go),
                short(v.p_go_interval[0]),
                short(v.p_go_interval[1])
            ),
            points,
            style: SeriesStyle::Bars(100),
            colour: 0,
        }],
        vertical_marks: vec![(0.0, "GO line, DP = 0".to_owned())],
        horizontal_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
        x_names: Vec::new(),
    };
    (
        format!("risk-dpw-{}", file_name(&v.name)),
        chart,
        tails_note(h) + &csv,
    )
}

/// `v`'s Sobol indices as CSV, one row per input with both indices and their intervals,
/// which the chart's bars leave out.
fn sobol_csv(v: &VehicleRisk) -> String {
    let mut csv =
        String::from("vehicle,input,first,first_low,first_high,total,total_low,total_high\n");
    for (name, i) in &v.sobol {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            csv_field(&v.name),
            csv_field(name),
            i.first,
            i.first_interval[0],
            i.first_interval[1],
            i.total,
            i.total_interval[0],
            i.total_interval[1]
        );
    }
    csv
}

/// `risk-sobol-NAME`: `v`'s first-order and total Sobol indices as pairs of bars, one pair
/// per input at x = 1, 2, … (named by its symbol), with the indices as CSV.
fn sobol_chart(v: &VehicleRisk) -> (String, LineChart, String) {
    let csv = sobol_csv(v);
    let bars = |offset: f64, pick: fn(&SobolIndex) -> f64| {
        v.sobol
            .iter()
            .enumerate()
            .map(|(k, (_, i))| (k as f64 + 1.0 + offset, pick(i)))
            .collect::<Vec<_>>()
    };
    let chart = LineChart {
        title: format!(
            "Sobol indices of DP/W for '{}': which input's spread drives DP/W's",
            v.name
        ),
        x_label: input_axis(v.sobol.iter().map(|(name, _)| name.as_str())),
        y_label: "share of the variance of DP/W (-)".to_owned(),
        series: vec![
            Series {
                name: "first order (the input alone)".to_owned(),
                points: bars(-0.2, |i| i.first),
                style: SeriesStyle::Bars(38),
                colour: 0,
            },
            Series {
                name: "total (with its interactions)".to_owned(),
                points: bars(0.2, |i| i.total),
                style: SeriesStyle::Bars(38),
                colour: 1,
            },
        ],
        vertical_marks: Vec::new(),
        horizontal_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
        x_names: v.sobol.iter().map(|(name, _)| symbol(name)).collect(),
    };
    (format!("risk-sobol-{}", file_name(&v.name)), chart, csv)
}

/// `risk-p-go`: P(GO) against the grid's first axis, one line per vehicle (and per value of
/// the other axes, up to seven lines), with each point's 95 % interval in the CSV.
pub fn risk_grid_chart(
    grid: &Grid,
    axes: &[Axis],
    units: UnitSystem,
) -> Result<ChartFile, ChartError> {
    let first = axes.first().ok_or_else(|| ChartError::Draw {
        title: "P(GO)".to_owned(),
        reason: "no design axis".to_owned(),
    })?;
    let unit = first.path.unit(units);
    // The lines: one per vehicle and combination of the other axes' values.
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut csv = String::new();
    for (name, _) in grid.points.first().map_or(&[][..], |p| &p.at[..]) {
        let _ = write!(csv, "{},", csv_field(name));
    }
    csv.push_str("vehicle,p_go,p_go_low,p_go_high\n");
    for point in &grid.points {
        let Ok(report) = &point.result else {
            continue;
        };
        let x = point.at[0].1;
        let rest: Vec<String> = point.at[1..]
            .iter()
            .map(|(name, v)| format!("{name} = {}", short(*v)))
            .collect();
        for v in &report.vehicles {
            for (_, value) in &point.at {
                let _ = write!(csv, "{value},");
            }
            let _ = writeln!(
                csv,
                "{},{},{},{}",
                csv_field(&v.name),
                v.p_go,
                v.p_go_interval[0],
                v.p_go_interval[1]
            );
            let label = if rest.is_empty() {
                v.name.clone()
            } else {
                format!("{}, {}", v.name, rest.join(", "))
            };
            match lines.iter_mut().find(|(l, _)| *l == label) {
                Some((_, points)) => points.push((x, v.p_go)),
                None => lines.push((label, vec![(x, v.p_go)])),
            }
        }
    }
    if lines.len() > PALETTE_SIZE {
        return Err(ChartError::TooMany {
            chart: "risk-p-go",
            vehicles: lines.len(),
            most: PALETTE_SIZE,
            why: "one line per vehicle and value of the other axes, each in its own colour",
        });
    }
    let chart = LineChart {
        title: format!("P(GO) against {}", first.name),
        x_label: format!("{} ({unit})", first.name),
        y_label: "P(GO), DP > 0 (-)".to_owned(),
        series: lines
            .into_iter()
            .enumerate()
            .map(|(k, (name, points))| Series {
                name,
                points,
                style: SeriesStyle::Line,
                colour: k,
            })
            .collect(),
        vertical_marks: Vec::new(),
        horizontal_marks: vec![(0.9, "P(GO) = 0.9".to_owned())],
        shade_below_zero: None,
        y_floor: None,
        x_names: Vec::new(),
    };
    ChartFile::drawn(("risk-p-go".to_owned(), chart, csv))
}
