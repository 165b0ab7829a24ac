//! A small line-chart description and its SVG rendering with plotters.
//!
//! The output is a pure function of the description: no timestamps, no random ids, so the
//! same chart is the same bytes on every run. The picture is drawn at [`SCALE`] times its
//! shown size and scaled down by the SVG's viewBox, so that plotters' whole-pixel coordinates
//! are a quarter of a shown pixel and the curves stay smooth when zoomed in. The legend
//! stands to the right of the plot, where it hides no curve.

use plotters::prelude::*;
use plotters::series::DashedLineSeries;

use super::ChartError;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line through the points.
    Line,
    /// A dashed line through the points.
    Dashed,
    /// A marker at each point, no line (measurements).
    Markers,
    /// A filled bar from 0 to each point's y, as wide as this percentage of the smallest
    /// step between the points' x (100: bars that touch, a histogram).
    Bars(u8),
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend text.
    pub name: String,
    /// The points, in drawing order; a point whose y is not finite is a gap in the line (a
    /// value the model refuses there).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: SeriesStyle,
    /// The palette index of its colour: give each series of a chart its own (the palette has
    /// seven colours that colour-blind readers tell apart).
    pub colour: usize,
}

/// A chart: axes with titles and units, series, and optional marks.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// The title above the plot.
    pub title: String,
    /// The x axis title, with its unit.
    pub x_label: String,
    /// The y axis title, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical marks at an x, with their legend text (for example the operating slip),
    /// drawn dashed in grey.
    pub vertical_marks: Vec<(f64, String)>,
    /// Shade the region y < 0 and label it with this text.
    pub shade_below_zero: Option<String>,
    /// The lowest y shown, when the data reach further down than is useful to see: the
    /// legend then says what is cut off (the CSV still holds every point).
    pub y_floor: Option<f64>,
    /// Names for the x values 1, 2, …, shown as the x axis's labels in place of numbers
    /// (a bar chart of named inputs); empty for a numeric axis.
    pub x_names: Vec<String>,
}

/// The palette: Okabe and Ito's colours for colour-blind readers (blue, vermillion, bluish
/// green, reddish purple, orange, sky blue, black), yellow left out for its contrast on white.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// The colour of the vertical marks: a grey no series uses.
const MARK: RGBColor = RGBColor(110, 110, 110);

/// How many drawn pixels make one shown pixel.
pub const SCALE: u32 = 4;

/// The plot's shown size in pixels (the legend is added to its right).
const PLOT: (u32, u32) = (900, 560);

/// A tick label for `value` on an axis spanning `span`: as many decimals as the tick step
/// needs, trailing zeros dropped, zero as `0` (never float noise such as
/// `-0.000000000000000222`), and engineering notation (`820e3`) for large or tiny numbers.
pub(crate) fn tick(value: f64, span: f64) -> String {
    let span = if span > 0.0 && span.is_finite() {
        span
    } else {
        value.abs().max(1.0)
    };
    if value.abs() <= 1e-9 * span || !value.is_finite() {
        return "0".to_owned();
    }
    let step = span / 10.0;
    let largest = value.abs().max(span);
    if !(1e-3..1e5).contains(&largest) {
        // Engineering notation: an exponent that is a multiple of 3 (from the tick step, so
        // that the ticks' mantissas are whole where the step is), and the mantissa's decimals
        // from the step in that unit.
        let exponent = 3 * (step.log10() / 3.0).floor() as i32;
        let unit = 10f64.powi(exponent);
        let decimals = decimals_for(step / unit);
        let mantissa = trim(format!("{:.decimals$}", value / unit));
        return if exponent == 0 {
            mantissa
        } else {
            format!("{mantissa}e{exponent}")
        };
    }
    trim(format!("{value:.*}", decimals_for(step)))
}

/// The decimals that show a step of `step` (one more than its first significant digit).
fn decimals_for(step: f64) -> usize {
    if step >= 1.0 {
        0
    } else {
        ((-step.log10()).ceil() as usize + 1).min(12)
    }
}

/// Drops trailing zeros after a decimal point, and a `-` before a zero.
fn trim(mut text: String) -> String {
    if text.contains('.') {
        let kept = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(kept);
    }
    if text.trim_start_matches('-').chars().all(|c| c == '0') {
        "0".to_owned()
    } else {
        text
    }
}

/// One legend entry: its text and how its swatch is drawn.
enum Swatch {
    Line(RGBColor),
    Dashed(RGBColor),
    Marker(RGBColor),
    Shade(RGBAColor),
    /// A remark with no swatch.
    None,
}

impl LineChart {
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = (f64::INFINITY, f64::NEG_INFINITY);
        // The x range spans the gaps too, so that a stretch the model refuses shows as one.
        for &(px, py) in self.series.iter().flat_map(|s| s.points.iter()) {
            if px.is_finite() {
                x = (x.0.min(px), x.1.max(px));
                if py.is_finite() {
                    y = (y.0.min(py), y.1.max(py));
                }
            }
        }
        for &(mark, _) in &self.vertical_marks {
            x = (x.0.min(mark), x.1.max(mark));
        }
        if !(x.0.is_finite() && y.0.is_finite()) {
            return None;
        }
        if let Some(floor) = self.y_floor {
            y.0 = y.0.max(floor);
            y.1 = y.1.max(floor);
        }
        if self.shade_below_zero.is_some() || self.has_bars() {
            y = (y.0.min(0.0), y.1.max(0.0));
        }
        if let Some(step) = self.bar_step() {
            x = (x.0 - step / 2.0, x.1 + step / 2.0);
        }
        let pad = |(lo, hi): (f64, f64)| {
            let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
            (lo - 0.05 * span, hi + 0.05 * span)
        };
        let (x0, x1) = if x.1 > x.0 { x } else { pad(x) };
        Some(((x0, x1), pad(y)))
    }

    fn has_bars(&self) -> bool {
        self.series
            .iter()
            .any(|s| matches!(s.style, SeriesStyle::Bars(_)))
    }

    /// The smallest step between consecutive x of the bar series (1 for a single bar).
    fn bar_step(&self) -> Option<f64> {
        let steps = self
            .series
            .iter()
            .filter(|s| matches!(s.style, SeriesStyle::Bars(_)))
            .flat_map(|s| s.points.windows(2).map(|w| (w[1].0 - w[0].0).abs()))
            .filter(|d| *d > 0.0 && d.is_finite())
            .fold(f64::INFINITY, f64::min);
        self.has_bars()
            .then_some(if steps.is_finite() { steps } else { 1.0 })
    }

    /// Whether the floor hides some of the data.
    fn cuts(&self) -> Option<f64> {
        let floor = self.y_floor?;
        self.series
            .iter()
            .flat_map(|s| s.points.iter())
            .any(|&(_, y)| y.is_finite() && y < floor)
            .then_some(floor)
    }

    /// The legend's entries, in drawing order.
    fn legend(&self) -> Vec<(String, Swatch)> {
        let mut entries = Vec::new();
        if let Some(label) = &self.shade_below_zero {
            entries.push((label.clone(), Swatch::Shade(shade())));
        }
        for (_, label) in &self.vertical_marks {
            entries.push((label.clone(), Swatch::Dashed(MARK)));
        }
        for series in &self.series {
            let colour = PALETTE[series.colour % PALETTE.len()];
            let swatch = match series.style {
                SeriesStyle::Line => Swatch::Line(colour),
                SeriesStyle::Dashed => Swatch::Dashed(colour),
                SeriesStyle::Markers => Swatch::Marker(colour),
                SeriesStyle::Bars(_) => Swatch::Shade(colour.mix(0.75)),
            };
            entries.push((series.name.clone(), swatch));
        }
        if let Some(floor) = self.cuts() {
            entries.push((
                format!(
                    "below {} cut off (the CSV has every point)",
                    tick(floor, floor.abs())
                ),
                Swatch::None,
            ));
        }
        entries
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> Result<String, ChartError> {
        let fail = |reason: String| ChartError::Draw {
            title: self.title.clone(),
            reason,
        };
        let ((x0, x1), (y0, y1)) = self
            .ranges()
            .ok_or_else(|| fail("no finite points".to_owned()))?;
        let legend = self.legend();
        // The legend's width from its longest text (about 7.2 shown pixels a character).
        let longest = legend
            .iter()
            .map(|(text, _)| text.chars().count())
            .max()
            .unwrap_or(0);
        let legend_width = (longest as u32 * 72 / 10 + 64).clamp(160, 520);
        let shown = (PLOT.0 + legend_width, PLOT.1);
        let s = SCALE;
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (shown.0 * s, shown.1 * s)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
            let (plot_area, legend_area) = root.split_horizontally(PLOT.0 * s);
            let font = |size: u32| ("sans-serif", size * s);
            let mut chart = ChartBuilder::on(&plot_area)
                .caption(clean(&self.title), font(20))
                .margin(18 * s)
                .x_label_area_size(52 * s)
                .y_label_area_size(78 * s)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| fail(e.to_string()))?;
            let (x_span, y_span) = (x1 - x0, y1 - y0);
            let x_format = |v: &f64| {
                if self.x_names.is_empty() {
                    return tick(*v, x_span);
                }
                // A name at each whole x that has one, nothing between.
                let k = v.round();
                if (v - k).abs() < 1e-9 && k >= 1.0 && k <= self.x_names.len() as f64 {
                    clean(&self.x_names[k as usize - 1])
                } else {
                    String::new()
                }
            };
            let y_format = |v: &f64| tick(*v, y_span);
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(clean(&self.x_label))
                .y_desc(clean(&self.y_label))
                .axis_desc_style(font(16))
                .label_style(font(14))
                .axis_style(BLACK.stroke_width(s))
                .bold_line_style(RGBColor(215, 215, 215).stroke_width(s))
                .light_line_style(RGBColor(240, 240, 240).stroke_width(s))
                .x_label_formatter(&x_format)
                .y_label_formatter(&y_format);
            if !self.x_names.is_empty() {
                // One label place per name (plotters picks the places it labels).
                mesh.x_labels(self.x_names.len() + 1);
            }
            mesh.draw().map_err(|e| fail(e.to_string()))?;
            if self.shade_below_zero.is_some() {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, 0.0)],
                        shade().filled(),
                    )))
                    .map_err(|e| fail(e.to_string()))?;
                chart
                    .draw_series(LineSeries::new(
                        [(x0, 0.0), (x1, 0.0)],
                        BLACK.stroke_width(s),
                    ))
                    .map_err(|e| fail(e.to_string()))?;
            }
            for (x, _) in &self.vertical_marks {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(*x, y0), (*x, y1)],
                        8 * s,
                        5 * s,
                        MARK.stroke_width(2 * s),
                    ))
                    .map_err(|e| fail(e.to_string()))?;
            }
            for series in &self.series {
                let colour = PALETTE[series.colour % PALETTE.len()];
                let style = colour.stroke_width(2 * s);
                // A point the model refuses (a non-finite y) breaks the line into pieces.
                for piece in series
                    .points
                    .split(|(x, y)| !(x.is_finite() && y.is_finite()))
                    .flat_map(|piece| clip(piece, y0, y1))
                {
                    let points = piece.into_iter();
                    match series.style {
                        SeriesStyle::Line => chart
                            .draw_series(LineSeries::new(points, style))
                            .map(|_| ()),
                        SeriesStyle::Dashed => chart
                            .draw_series(DashedLineSeries::new(points, 10 * s, 6 * s, style))
                            .map(|_| ()),
                        SeriesStyle::Markers => chart
                            .draw_series(points.map(|p| Circle::new(p, 4 * s, colour.filled())))
                            .map(|_| ()),
                        SeriesStyle::Bars(percent) => {
                            let half = self.bar_step().unwrap_or(1.0) * f64::from(percent) / 200.0;
                            chart
                                .draw_series(points.map(|(x, y)| {
                                    Rectangle::new(
                                        [(x - half, 0.0f64.clamp(y0, y1)), (x + half, y)],
                                        colour.mix(0.75).filled(),
                                    )
                                }))
                                .map(|_| ())
                        }
                    }
                    .map_err(|e| fail(e.to_string()))?;
                }
            }
            draw_legend(&legend_area, &legend).map_err(|e| fail(e.to_string()))?;
            root.present().map_err(|e| fail(e.to_string()))?;
        }
        // Shown at a quarter of the drawn size: the viewBox keeps the drawn coordinates.
        let drawn = format!(
            "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\"",
            shown.0 * s,
            shown.1 * s,
            shown.0 * s,
            shown.1 * s
        );
        let show = format!(
            "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\"",
            shown.0,
            shown.1,
            shown.0 * s,
            shown.1 * s
        );
        if !svg.starts_with(&drawn) {
            return Err(fail("unexpected SVG header from plotters".to_owned()));
        }
        Ok(svg.replacen(&drawn, &show, 1))
    }
}

/// A piece of a curve cut to the band y0 ≤ y ≤ y1: the parts inside, each ended where it
/// crosses an edge (so that a curve that plunges below the floor stops at the floor instead of
/// running along it).
fn clip(piece: &[(f64, f64)], y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (y0..=y1).contains(&y);
    let edge = |(xa, ya): (f64, f64), (xb, yb): (f64, f64)| {
        let target = if ya < y0 || yb < y0 { y0 } else { y1 };
        let t = (target - ya) / (yb - ya);
        (xa + t * (xb - xa), target)
    };
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in piece.iter().enumerate() {
        let previous = i.checked_sub(1).map(|j| piece[j]);
        match (previous, inside(p.1)) {
            (Some(q), true) if !inside(q.1) => current.push(edge(q, p)),
            (Some(q), false) if inside(q.1) => {
                current.push(edge(q, p));
                out.push(std::mem::take(&mut current));
            }
            _ => {}
        }
        if inside(p.1) {
            current.push(p);
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// A text for the SVG: control characters (which XML does not allow, and which a vehicle
/// name given to the library may hold) as U+FFFD.
fn clean(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { '\u{fffd}' } else { c })
        .collect()
}

/// The shade of the NO-GO region.
fn shade() -> RGBAColor {
    RGBColor(214, 39, 40).mix(0.12)
}

/// Draws the legend's entries, one a line, on the area to the right of the plot: each
/// swatch as its series is drawn (a dashed series has a dashed swatch).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, Swatch)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let s = SCALE as i32;
    let top = 60 * s;
    let line = 24 * s;
    let text_style = ("sans-serif", 14 * SCALE).into_font().color(&BLACK).pos(
        plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        ),
    );
    for (i, (text, swatch)) in entries.iter().enumerate() {
        let y = top + i as i32 * line;
        let (x0, x1) = (4 * s, 34 * s);
        match swatch {
            Swatch::Line(colour) => {
                area.draw(&PathElement::new(
                    vec![(x0, y), (x1, y)],
                    colour.stroke_width(2 * SCALE),
                ))?;
            }
            Swatch::Dashed(colour) => {
                // Two dashes and a gap, as the dashed lines are drawn.
                for (a, b) in [(x0, x0 + 12 * s), (x0 + 18 * s, x1)] {
                    area.draw(&PathElement::new(
                        vec![(a, y), (b, y)],
                        colour.stroke_width(2 * SCALE),
                    ))?;
                }
            }
            Swatch::Marker(colour) => {
                area.draw(&Circle::new(((x0 + x1) / 2, y), 4 * SCALE, colour.filled()))?;
            }
            Swatch::Shade(colour) => {
                area.draw(&Rectangle::new(
                    [(x0, y - 7 * s), (x1, y + 7 * s)],
                    colour.filled(),
                ))?;
            }
            Swatch::None => {}
        }
        area.draw(&Text::new(
            text.as_str(),
            (x1 + 8 * s, y),
            text_style.clone(),
        ))?;
    }
    Ok(())
}
