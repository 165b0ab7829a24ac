//! A small line-chart description and its SVG rendering with plotters.
//!
//! The output is a pure function of the description and the figure's size: no timestamps, no
//! random ids, so the same chart is the same bytes on every run. The picture is drawn at
//! [`SCALE`] times its shown size and scaled down by the SVG's viewBox, so that plotters'
//! whole-pixel coordinates are a quarter of a shown pixel and the curves stay smooth when
//! zoomed in; every font size is in the viewBox's units, so a text's shown size is its
//! font-size times the shown width over the viewBox's width (18 shown pixels for the tick
//! labels at the default 960 × 600, whatever the scale). Every chart has the figure's size
//! whatever its legend says: the legend stands inside the plot, in the corner where it covers
//! no point of a curve or mark, and below the plot only where no corner is free.

use plotters::prelude::*;
use plotters::series::DashedLineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::ChartError;
use super::figure::{FONT_FAMILY, FigureSize, png, text_width};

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
    /// The legend text; an empty name leaves the series out of the legend (a chart that says
    /// what its dashed curves are once, in an axis title).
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
    /// The title above the plot (wrapped onto a second or third line where it is longer
    /// than the figure is wide).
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
    /// Horizontal marks at a y, with their legend text (for example the P(GO) = 0.9 a design
    /// is read from), drawn dashed in grey.
    pub horizontal_marks: Vec<(f64, String)>,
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

/// The colour of the marks: a grey no series uses.
const MARK: RGBColor = RGBColor(110, 110, 110);

/// The colour of the legend's frame, which nothing else is drawn in (a test finds the legend
/// by it).
pub(crate) const LEGEND_FRAME: RGBColor = RGBColor(150, 150, 150);

/// A chart's plotting context: both axes plain f64 ranges.
type Plot<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// How many drawn pixels make one shown pixel.
pub const SCALE: u32 = 4;

/// The type sizes at the default figure size, in shown pixels: the title, the axes' titles,
/// and the tick labels and legend (the smallest text of a chart).
const TITLE_PX: f64 = 22.0;
const AXIS_PX: f64 = 20.0;
const TICK_PX: f64 = 18.0;
/// The height of a title line and of a legend entry, in shown pixels at the default size.
const TITLE_LINE: f64 = 28.0;
const LEGEND_LINE: f64 = 26.0;
/// The legend's swatch length and the padding inside its frame, in shown pixels.
const SWATCH: f64 = 34.0;
const PAD: f64 = 10.0;

/// plotters' SVG backend writes a font's size divided by 1.24 (its em over the line's
/// height): a font asked for at this times the wanted size is written at the wanted size.
const PLOTTERS_EM: f64 = 1.24;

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

/// How far apart two curves are over their pairs of values: the largest difference, with the
/// larger of the curves' magnitudes; `None` where one has a value the other has not, or
/// where they share no value.
pub(crate) fn apart(pairs: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    let mut far = (0.0f64, 0.0f64);
    let mut shared = false;
    for (a, b) in pairs {
        match (a.is_finite(), b.is_finite()) {
            (true, true) => {
                shared = true;
                far = (far.0.max((a - b).abs()), far.1.max(a.abs()).max(b.abs()));
            }
            (false, false) => {}
            _ => return None,
        }
    }
    shared.then_some(far)
}

/// The length of the words two names start with alike (`wheeled ` of `wheeled DP/W` and
/// `wheeled DP_tractive/W`), up to and with the space after them; 0 when the first words
/// differ, or when one name would be left empty.
fn common_words(a: &str, b: &str) -> usize {
    let mut shared = 0;
    for ((i, x), y) in a.char_indices().zip(b.chars()) {
        if x != y {
            break;
        }
        if x == ' ' {
            shared = i + 1;
        }
    }
    if shared >= a.len() { 0 } else { shared }
}

/// The power of ten, a multiple of 3, that the tick labels of an axis from `lo` to `hi` are
/// divided by and its title names (`×10³`), so that a tick reads `820`, never `820e3`; 0 for
/// an axis whose numbers read well as they are (largest magnitude from 0.001 to 100,000).
fn axis_power(lo: f64, hi: f64) -> i32 {
    let largest = lo.abs().max(hi.abs());
    if !largest.is_finite() || largest == 0.0 || (1e-3..1e5).contains(&largest) {
        return 0;
    }
    3 * (largest.log10() / 3.0).floor() as i32
}

/// An integer in superscript digits (`-3` as `⁻³`).
pub(crate) fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits: String = n
        .unsigned_abs()
        .to_string()
        .chars()
        .filter_map(|c| c.to_digit(10).map(|d| DIGITS[d as usize]))
        .collect();
    if n < 0 {
        format!("⁻{digits}")
    } else {
        digits
    }
}

/// An axis title with the factor its ticks are shown in.
fn with_power(label: &str, power: i32) -> String {
    if power == 0 {
        clean(label)
    } else {
        format!("{} (values ×10{})", clean(label), superscript(power))
    }
}

/// One legend entry's swatch: as its series or mark is drawn.
#[derive(Clone, Copy)]
enum Swatch {
    Line(RGBColor),
    Dashed(RGBColor),
    Marker(RGBColor),
    Shade(RGBAColor),
    /// A remark with no swatch.
    None,
}

/// Where the legend stands.
#[derive(Debug, Clone, PartialEq)]
enum Place {
    /// Inside the plot, in the corner to the right (or left) at the top (or bottom).
    Corner {
        /// The right-hand corners.
        right: bool,
        /// The upper corners.
        top: bool,
    },
    /// In a band below the plot, in as many columns as there are left edges here (shown
    /// pixels from the figure's left), each as wide as its widest entry.
    Below(Vec<f64>),
}

/// A figure's layout, in shown pixels (the type scale included).
struct Frame {
    /// The figure's size.
    size: FigureSize,
    /// The type scale (see [`FigureSize::type_scale`]).
    k: f64,
    /// The title's lines.
    title: Vec<String>,
    /// The height of the title's band.
    title_height: f64,
    /// The legend's width and height.
    legend: (f64, f64),
    /// Where it stands.
    place: Place,
    /// The height of the band below the plot (0 with the legend inside).
    band: f64,
    /// The widths of the y label area and the height of the x label area.
    y_area: f64,
    x_area: f64,
}

/// The margins around the plot within its area: top, right, bottom, left (shown pixels at
/// the default size; the right one leaves room for half the last x tick label).
const MARGINS: [f64; 4] = [8.0, 30.0, 8.0, 12.0];

impl Frame {
    /// The drawn pixels of `shown` pixels at the default size, scaled.
    fn drawn(&self, shown: f64) -> u32 {
        (shown * self.k * f64::from(SCALE)).round() as u32
    }

    /// A font of `shown` pixels at the default size.
    fn font(&self, shown: f64) -> FontDesc<'static> {
        (FONT_FAMILY, shown * self.k * f64::from(SCALE) * PLOTTERS_EM).into_font()
    }

    /// The plot's rectangle (left, top, right, bottom) in shown pixels, as plotters lays it
    /// out from the margins and label areas.
    fn plot(&self) -> (f64, f64, f64, f64) {
        let (w, h) = (f64::from(self.size.width()), f64::from(self.size.height()));
        let k = self.k;
        (
            (MARGINS[3] + self.y_area) * k,
            self.title_height + MARGINS[0] * k,
            w - MARGINS[1] * k,
            h - self.band - (MARGINS[2] + self.x_area) * k,
        )
    }

    /// The legend's rectangle in a corner of the plot (shown pixels).
    fn corner(&self, right: bool, top: bool) -> (f64, f64, f64, f64) {
        let (l, t, r, b) = self.plot();
        let inset = 10.0 * self.k;
        let (w, h) = self.legend;
        let x = if right { r - inset - w } else { l + inset };
        let y = if top { t + inset } else { b - inset - h };
        (x, y, x + w, y + h)
    }
}

/// The left edges of the most columns (up to three) that entries of these widths fill in
/// order, column by column, within a figure `width` wide (shown pixels); one column when no
/// more fit.
fn columns(entries: &[f64], width: f64, k: f64) -> Vec<f64> {
    let (margin, gap) = (16.0 * k, 3.0 * PAD * k);
    for count in (2..=3usize).rev() {
        let rows = entries.len().div_ceil(count);
        if rows == 0 || entries.len() <= rows * (count - 1) {
            continue;
        }
        let widths: Vec<f64> = entries
            .chunks(rows)
            .map(|c| c.iter().copied().fold(0.0, f64::max))
            .collect();
        let total: f64 = widths.iter().sum::<f64>() + gap * (widths.len() - 1) as f64;
        if total <= width - 2.0 * margin {
            let mut left = margin;
            return widths
                .iter()
                .map(|w| {
                    let edge = left;
                    left += w + gap;
                    edge
                })
                .collect();
        }
    }
    vec![margin]
}

/// Lines of at most `width` shown pixels at `size`, broken between words.
fn wrap(text: &str, width: f64, size: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if text_width(&format!("{line} {word}"), size) <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_owned()),
        }
    }
    lines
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
        for &(mark, _) in &self.horizontal_marks {
            y = (y.0.min(mark), y.1.max(mark));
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
            entries.push((clean(label), Swatch::Shade(shade())));
        }
        for (_, label) in self.vertical_marks.iter().chain(&self.horizontal_marks) {
            entries.push((clean(label), Swatch::Dashed(MARK)));
        }
        for (j, series) in self.series.iter().enumerate() {
            if series.name.is_empty() {
                continue;
            }
            let colour = PALETTE[series.colour % PALETTE.len()];
            let swatch = match series.style {
                SeriesStyle::Line => Swatch::Line(colour),
                SeriesStyle::Dashed => Swatch::Dashed(colour),
                SeriesStyle::Markers => Swatch::Marker(colour),
                SeriesStyle::Bars(_) => Swatch::Shade(colour.mix(0.75)),
            };
            let name = match self.coincides(j) {
                Some(note) => format!("{} ({note})", series.name),
                None => series.name.clone(),
            };
            entries.push((clean(&name), swatch));
        }
        if let Some(floor) = self.cuts() {
            entries.push((
                format!(
                    "below {} not drawn (the CSV has them)",
                    tick(floor, floor.abs()).replace('-', "−")
                ),
                Swatch::None,
            ));
        }
        entries
    }

    /// Where series `j` lies on an earlier series of the same x (drawn over it, so that a
    /// reader would miss the earlier one): `= NAME` where they are equal to 10⁻⁹ of their
    /// largest magnitude, `≈ NAME, Δ ≤ GAP` where they are within a thousandth of the y range
    /// shown (a fifth of a line's width), with NAME the earlier series's name less the words
    /// the two names start with alike (`wheeled DP_tractive/W (≈ DP/W, …)`).
    fn coincides(&self, j: usize) -> Option<String> {
        let ((_, _), (y0, y1)) = self.ranges()?;
        let later = &self.series[j];
        let lines = |s: &Series| !matches!(s.style, SeriesStyle::Bars(_) | SeriesStyle::Markers);
        if !lines(later) {
            return None;
        }
        self.series[..j].iter().find_map(|earlier| {
            let same_x = earlier.points.len() == later.points.len()
                && earlier
                    .points
                    .iter()
                    .zip(&later.points)
                    .all(|(a, b)| a.0 == b.0);
            if !(lines(earlier) && same_x && !earlier.name.is_empty()) {
                return None;
            }
            let (gap, size) = apart(
                earlier
                    .points
                    .iter()
                    .zip(&later.points)
                    .map(|(a, b)| (a.1, b.1)),
            )?;
            let shared = common_words(&earlier.name, &later.name);
            let name = &earlier.name[shared..];
            if gap <= 1e-9 * size {
                Some(format!("= {name}"))
            } else if gap <= 1e-3 * (y1 - y0) {
                Some(format!("≈ {name}, Δ ≤ {}", crate::short(gap)))
            } else {
                None
            }
        })
    }

    /// The chart as an SVG document of the default size, [`FigureSize::DEFAULT`].
    pub fn to_svg(&self) -> Result<String, ChartError> {
        self.to_svg_sized(FigureSize::DEFAULT)
    }

    /// The chart as an SVG document shown at `size` (its viewBox 4 times larger: the scale it
    /// is drawn at, so that the curves stay smooth when zoomed in).
    pub fn to_svg_sized(&self, size: FigureSize) -> Result<String, ChartError> {
        let fail = |reason: String| ChartError::Draw {
            title: self.title.clone(),
            reason,
        };
        let ranges = self
            .ranges()
            .ok_or_else(|| fail("no finite points".to_owned()))?;
        let legend = self.legend();
        let frame = self.frame(size, ranges, &legend);
        let (w, h) = (size.width() * SCALE, size.height() * SCALE);
        let mut svg = String::new();
        self.draw(&frame, ranges, &legend, &mut svg).map_err(fail)?;
        // Shown at a quarter of the drawn size: the viewBox keeps the drawn coordinates.
        let drawn = format!("<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\"");
        let show = format!(
            "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {w} {h}\"",
            size.width(),
            size.height()
        );
        if !svg.starts_with(&drawn) {
            return Err(fail("unexpected SVG header from plotters".to_owned()));
        }
        Ok(svg.replacen(&drawn, &show, 1))
    }

    /// The chart as a PNG of twice `size` in pixels (1920 × 1200 at the default size: 300
    /// dpi at 16 cm), drawn from its SVG with the bundled font.
    pub fn to_png(&self, size: FigureSize) -> Result<Vec<u8>, ChartError> {
        let svg = self.to_svg_sized(size)?;
        png(&svg, (2 * size.width(), 2 * size.height()), &self.title)
    }

    /// The layout of the chart at `size`: the title's lines, the label areas and where the
    /// legend goes (a free corner, else below).
    fn frame(
        &self,
        size: FigureSize,
        ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
        legend: &[(String, Swatch)],
    ) -> Frame {
        let k = size.type_scale();
        let width = f64::from(size.width());
        let title = wrap(&clean(&self.title), width - 72.0 * k, TITLE_PX * k);
        let title_height = (12.0 + TITLE_LINE * title.len() as f64) * k;
        // The y ticks' widest label, from the ends and the middle of the range (plotters'
        // ticks are rounder, so no wider).
        let power = axis_power(y0, y1);
        let unit = 10f64.powi(power);
        let widest = [y0, 0.5 * (y0 + y1), y1]
            .iter()
            .map(|v| text_width(&tick(v / unit, (y1 - y0) / unit), TICK_PX))
            .fold(0.0, f64::max);
        let y_area = widest + 16.0 + AXIS_PX * 1.3 + 8.0;
        let x_area = TICK_PX + 8.0 + AXIS_PX * 1.2 + 4.0;
        let entries: Vec<f64> = legend
            .iter()
            .map(|(t, _)| (SWATCH + 8.0) * k + text_width(t, TICK_PX * k))
            .collect();
        let entry = entries.iter().copied().fold(0.0, f64::max);
        let legend_size = (
            entry + 2.0 * PAD * k,
            (LEGEND_LINE * legend.len() as f64 + PAD) * k,
        );
        let mut frame = Frame {
            size,
            k,
            title,
            title_height,
            legend: legend_size,
            place: Place::Corner {
                right: true,
                top: true,
            },
            band: 0.0,
            y_area,
            x_area,
        };
        let (l, t, r, b) = frame.plot();
        let fits = legend_size.0 <= 0.7 * (r - l) && legend_size.1 <= 0.75 * (b - t);
        let data = ((x0, x1), (y0, y1));
        let best = [(true, true), (false, true), (true, false), (false, false)]
            .into_iter()
            .map(|(right, top)| {
                let covered = self.covered(frame.plot(), data, frame.corner(right, top), k);
                (covered, right, top)
            })
            .min_by_key(|c| c.0);
        match best {
            Some((0, right, top)) if fits => frame.place = Place::Corner { right, top },
            _ => {
                let edges = columns(&entries, width, k);
                let rows = legend.len().div_ceil(edges.len());
                frame.place = Place::Below(edges);
                frame.band = (LEGEND_LINE * rows as f64 + PAD) * k;
            }
        }
        frame
    }

    /// How many sampled points of the curves, bars and marks fall in the rectangle `area`
    /// (shown pixels, widened by a line's width) of the plot `plot` over the data ranges.
    fn covered(
        &self,
        (l, t, r, b): (f64, f64, f64, f64),
        ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
        area: (f64, f64, f64, f64),
        k: f64,
    ) -> usize {
        let margin = 6.0 * k;
        let inside = |(x, y): (f64, f64)| {
            let px = l + (x - x0) / (x1 - x0) * (r - l);
            let py = b - (y - y0) / (y1 - y0) * (b - t);
            (y0..=y1).contains(&y)
                && px >= area.0 - margin
                && px <= area.2 + margin
                && py >= area.1 - margin
                && py <= area.3 + margin
        };
        let along = |p: (f64, f64), q: (f64, f64)| {
            (0..=16).map(move |i| {
                let s = f64::from(i) / 16.0;
                (p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1))
            })
        };
        let mut count = 0;
        for series in &self.series {
            let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
            match series.style {
                SeriesStyle::Line | SeriesStyle::Dashed => {
                    for w in series.points.windows(2) {
                        if finite(&&w[0]) && finite(&&w[1]) {
                            count += along(w[0], w[1]).filter(|&p| inside(p)).count();
                        }
                    }
                }
                SeriesStyle::Markers => {
                    count += series
                        .points
                        .iter()
                        .filter(finite)
                        .filter(|p| inside(**p))
                        .count();
                }
                SeriesStyle::Bars(percent) => {
                    let half = self.bar_step().unwrap_or(1.0) * f64::from(percent) / 200.0;
                    for &(x, y) in series.points.iter().filter(finite) {
                        for dx in [-half, 0.0, half] {
                            let base = 0.0f64.clamp(y0, y1);
                            count += along((x + dx, base), (x + dx, y.clamp(y0, y1)))
                                .filter(|&p| inside(p))
                                .count();
                        }
                    }
                }
            }
        }
        for &(x, _) in &self.vertical_marks {
            count += along((x, y0), (x, y1)).filter(|&p| inside(p)).count();
        }
        for &(y, _) in &self.horizontal_marks {
            count += along((x0, y), (x1, y)).filter(|&p| inside(p)).count();
        }
        count
    }

    /// Draws the chart laid out by `frame` into `svg`, at [`SCALE`] times its shown size.
    fn draw(
        &self,
        frame: &Frame,
        ranges: ((f64, f64), (f64, f64)),
        legend: &[(String, Swatch)],
        svg: &mut String,
    ) -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let ((x0, x1), (y0, y1)) = ranges;
        let s = f64::from(SCALE);
        let (w, h) = (frame.size.width() * SCALE, frame.size.height() * SCALE);
        let root = SVGBackend::with_string(svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let centre = Pos::new(HPos::Center, VPos::Top);
        for (i, line) in frame.title.iter().enumerate() {
            let y = (8.0 + TITLE_LINE * i as f64) * frame.k * s;
            root.draw(&Text::new(
                line.as_str(),
                ((w / 2) as i32, y.round() as i32),
                frame.font(TITLE_PX).color(&BLACK).pos(centre),
            ))
            .map_err(|x| e(&x))?;
        }
        let (_, body) = root.split_vertically((frame.title_height * s).round() as u32);
        let body_height = h - (frame.title_height * s).round() as u32;
        let (plot_area, band) =
            body.split_vertically(body_height - (frame.band * s).round() as u32);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin_top(frame.drawn(MARGINS[0]))
            .margin_right(frame.drawn(MARGINS[1]))
            .margin_bottom(frame.drawn(MARGINS[2]))
            .margin_left(frame.drawn(MARGINS[3]))
            .x_label_area_size(frame.drawn(frame.x_area))
            .y_label_area_size(frame.drawn(frame.y_area))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        self.draw_mesh(&mut chart, frame, ranges)
            .map_err(|x| e(&x))?;
        self.draw_marks(&mut chart, frame, ranges)
            .map_err(|x| e(&x))?;
        for series in &self.series {
            self.draw_series(&mut chart, series, frame, (y0, y1))
                .map_err(|x| e(&x))?;
        }
        let plot = chart.plotting_area().get_pixel_range();
        let (bx, by) = band.get_base_pixel();
        draw_placed_legend(&root, plot, (bx, by), frame, legend).map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
        Ok(())
    }

    /// Draws the axes, the grid, the tick labels (divided by the axis's power of ten, which
    /// its title then names) and the axes' titles.
    fn draw_mesh<DB: DrawingBackend>(
        &self,
        chart: &mut Plot<'_, DB>,
        frame: &Frame,
        ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (x_power, y_power) = if self.x_names.is_empty() {
            (axis_power(x0, x1), axis_power(y0, y1))
        } else {
            (0, axis_power(y0, y1))
        };
        let (x_unit, y_unit) = (10f64.powi(x_power), 10f64.powi(y_power));
        let (x_span, y_span) = ((x1 - x0) / x_unit, (y1 - y0) / y_unit);
        // A minus sign, not a hyphen, before a negative tick.
        let minus = |t: String| t.replace('-', "−");
        let x_format = |v: &f64| {
            if self.x_names.is_empty() {
                return minus(tick(*v / x_unit, x_span));
            }
            // A name at each whole x that has one, nothing between.
            let k = v.round();
            if (v - k).abs() < 1e-9 && k >= 1.0 && k <= self.x_names.len() as f64 {
                clean(&self.x_names[k as usize - 1])
            } else {
                String::new()
            }
        };
        let y_format = |v: &f64| minus(tick(*v / y_unit, y_span));
        let line = frame.drawn(1.0).max(1);
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(with_power(&self.x_label, x_power))
            .y_desc(with_power(&self.y_label, y_power))
            .axis_desc_style(frame.font(AXIS_PX))
            .label_style(frame.font(TICK_PX))
            .axis_style(BLACK.stroke_width(line))
            .bold_line_style(RGBColor(215, 215, 215).stroke_width(line))
            .light_line_style(RGBColor(240, 240, 240).stroke_width(line))
            .x_label_formatter(&x_format)
            .y_label_formatter(&y_format)
            .x_labels(9)
            .y_labels(8);
        if !self.x_names.is_empty() {
            // One label place per name (plotters picks the places it labels).
            mesh.x_labels(self.x_names.len() + 1);
        }
        mesh.draw()
    }

    /// Draws the shaded NO-GO region with its zero line, and the dashed marks.
    fn draw_marks<DB: DrawingBackend>(
        &self,
        chart: &mut Plot<'_, DB>,
        frame: &Frame,
        ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        if self.shade_below_zero.is_some() {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, y0), (x1, 0.0)],
                shade().filled(),
            )))?;
            chart.draw_series(LineSeries::new(
                [(x0, 0.0), (x1, 0.0)],
                BLACK.stroke_width(frame.drawn(1.0).max(1)),
            ))?;
        }
        let marks = self
            .vertical_marks
            .iter()
            .map(|(x, _)| [(*x, y0), (*x, y1)])
            .chain(
                self.horizontal_marks
                    .iter()
                    .map(|(y, _)| [(x0, *y), (x1, *y)]),
            );
        for ends in marks {
            chart.draw_series(DashedLineSeries::new(
                ends,
                frame.drawn(8.0),
                frame.drawn(5.0),
                MARK.stroke_width(frame.drawn(2.0)),
            ))?;
        }
        Ok(())
    }

    /// Draws one series, broken where the model refuses a point and clipped to the band
    /// y0 ≤ y ≤ y1.
    fn draw_series<DB: DrawingBackend>(
        &self,
        chart: &mut Plot<'_, DB>,
        series: &Series,
        frame: &Frame,
        (y0, y1): (f64, f64),
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let colour = PALETTE[series.colour % PALETTE.len()];
        let style = colour.stroke_width(frame.drawn(2.5));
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
                    .draw_series(DashedLineSeries::new(
                        points,
                        frame.drawn(10.0),
                        frame.drawn(6.0),
                        style,
                    ))
                    .map(|_| ()),
                SeriesStyle::Markers => chart
                    .draw_series(points.map(|p| Circle::new(p, frame.drawn(4.5), colour.filled())))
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
            }?;
        }
        Ok(())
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

/// Draws the legend where the frame put it: in a corner of the plot whose drawn pixel ranges
/// are `(xs, ys)`, or in columns from the top left corner `band` of the band below it.
fn draw_placed_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    (xs, ys): (std::ops::Range<i32>, std::ops::Range<i32>),
    band: (i32, i32),
    frame: &Frame,
    legend: &[(String, Swatch)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let s = f64::from(SCALE);
    let columns = match &frame.place {
        &Place::Corner { right, top } => {
            let (lw, lh) = (
                (frame.legend.0 * s).round() as i32,
                (frame.legend.1 * s).round() as i32,
            );
            let inset = frame.drawn(10.0) as i32;
            let x = if right {
                xs.end - inset - lw
            } else {
                xs.start + inset
            };
            let y = if top {
                ys.start + inset
            } else {
                ys.end - inset - lh
            };
            draw_frame(root, (x, y), (lw, lh), frame)?;
            vec![(x, y, legend.len())]
        }
        Place::Below(edges) => {
            let rows = legend.len().div_ceil(edges.len());
            // Each column's entries start a padding in from their edge, as in a frame.
            let pad = frame.drawn(PAD) as i32;
            edges
                .iter()
                .map(|edge| (band.0 + (edge * s).round() as i32 - pad, band.1, rows))
                .collect()
        }
    };
    let mut entries = legend.iter();
    for (x, y, rows) in columns {
        let chunk: Vec<_> = entries.by_ref().take(rows).collect();
        draw_legend(root, (x, y), &chunk, frame)?;
    }
    Ok(())
}

/// The legend's frame inside the plot: white, so that no grid line runs through its text,
/// with a thin border in [`LEGEND_FRAME`].
fn draw_frame<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
    frame: &Frame,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))?;
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        LEGEND_FRAME.stroke_width(frame.drawn(1.0).max(1)),
    ))
}

/// Draws legend entries, one a line, from the top left corner `(x, y)` of their frame (in
/// drawn pixels): each swatch as its series is drawn (a dashed series has a dashed swatch).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    (x, y): (i32, i32),
    entries: &[&(String, Swatch)],
    frame: &Frame,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let d = |shown: f64| frame.drawn(shown) as i32;
    let text_style = frame
        .font(TICK_PX)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let stroke = frame.drawn(2.5);
    for (i, (text, swatch)) in entries.iter().enumerate() {
        let yc = y + d(PAD / 2.0 + LEGEND_LINE * (i as f64 + 0.5));
        let (x0, x1) = (x + d(PAD), x + d(PAD + SWATCH));
        match *swatch {
            Swatch::Line(colour) => {
                area.draw(&PathElement::new(
                    vec![(x0, yc), (x1, yc)],
                    colour.stroke_width(stroke),
                ))?;
            }
            Swatch::Dashed(colour) => {
                // Two dashes and a gap, as the dashed lines are drawn.
                for (a, b) in [(x0, x0 + d(13.0)), (x0 + d(20.0), x1)] {
                    area.draw(&PathElement::new(
                        vec![(a, yc), (b, yc)],
                        colour.stroke_width(stroke),
                    ))?;
                }
            }
            Swatch::Marker(colour) => {
                area.draw(&Circle::new(
                    ((x0 + x1) / 2, yc),
                    frame.drawn(4.5),
                    colour.filled(),
                ))?;
            }
            Swatch::Shade(colour) => {
                area.draw(&Rectangle::new(
                    [(x0, yc - d(8.0)), (x1, yc + d(8.0))],
                    colour.filled(),
                ))?;
            }
            Swatch::None => {}
        }
        area.draw(&Text::new(
            text.as_str(),
            (x1 + d(8.0), yc),
            text_style.clone(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{apart, common_words};

    #[test]
    fn curves_are_apart_by_their_largest_gap() {
        // Equal pairs, a shared gap (NaN in both) and one pair 0.25 apart, the largest
        // magnitude 2: the gap and the size.
        let pairs = [(1.0, 1.0), (f64::NAN, f64::NAN), (-2.0, -1.75)];
        assert_eq!(apart(pairs.into_iter()), Some((0.25, 2.0)));
        // A value one curve has and the other has not: not comparable; nothing shared: none.
        assert_eq!(apart([(1.0, 1.0), (0.5, f64::NAN)].into_iter()), None);
        assert_eq!(apart([(f64::NAN, f64::NAN)].into_iter()), None);
    }

    #[test]
    fn names_lose_only_whole_shared_words() {
        assert_eq!(common_words("wheeled DP/W", "wheeled DP_tractive/W"), 8);
        // "six-3x4" and "six-3x6" share "six-3x" but no whole word.
        assert_eq!(common_words("six-3x4", "six-3x6"), 0);
        assert_eq!(common_words("a b", "a b"), 2);
    }
}
