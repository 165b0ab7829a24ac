//! A small line-chart description and its SVG rendering with plotters.
//!
//! The output is a pure function of the description: no timestamps, no random ids, so the
//! same chart is the same bytes on every run.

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
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend text.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: SeriesStyle,
    /// The palette index of its colour (series that belong together share one).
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
    /// Vertical marks at an x, with their legend text (for example the operating slip).
    pub vertical_marks: Vec<(f64, String)>,
    /// Shade the region y < 0 and label it with this text.
    pub shade_below_zero: Option<String>,
    /// The lowest y shown, when the data reach further down than is useful to see (the CSV
    /// still holds every point).
    pub y_floor: Option<f64>,
}

/// The palette: eight colours that stay distinct in print and for common colour blindness.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// A tick label: four significant digits, no `-0`.
fn tick(value: f64) -> String {
    crate::render::format_significant(value, 4)
}

/// The picture's size in pixels.
const SIZE: (u32, u32) = (900, 560);

impl LineChart {
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let points = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut y = (f64::INFINITY, f64::NEG_INFINITY);
        for &(px, py) in points {
            x = (x.0.min(px), x.1.max(px));
            y = (y.0.min(py), y.1.max(py));
        }
        for &(mark, _) in &self.vertical_marks {
            x = (x.0.min(mark), x.1.max(mark));
        }
        if !(x.0.is_finite() && y.0.is_finite()) {
            return None;
        }
        if let Some(floor) = self.y_floor {
            y.0 = y.0.max(floor);
        }
        if self.shade_below_zero.is_some() {
            y = (y.0.min(0.0), y.1.max(0.0));
        }
        let pad = |(lo, hi): (f64, f64)| {
            let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
            (lo - 0.05 * span, hi + 0.05 * span)
        };
        let (x0, x1) = if x.1 > x.0 { x } else { pad(x) };
        Some(((x0, x1), pad(y)))
    }

    /// The corner where a legend box would cover the least of the curves (measured along
    /// them, so that a steep stretch with few samples still counts).
    fn legend_corner(&self, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
        let entries = self.series.len()
            + self.vertical_marks.len()
            + usize::from(self.shade_below_zero.is_some());
        let (width, height) = (0.42, (0.05 * entries as f64 + 0.04).min(0.9));
        let normal = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
        let mut along = Vec::new();
        for series in &self.series {
            for pair in series.points.windows(2) {
                let (a, b) = (normal(pair[0]), normal(pair[1]));
                for k in 0..16 {
                    let t = f64::from(k) / 16.0;
                    along.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
        }
        let corners = [
            (
                SeriesLabelPosition::UpperRight,
                (1.0 - width, 1.0),
                (1.0 - height, 1.0),
            ),
            (
                SeriesLabelPosition::LowerRight,
                (1.0 - width, 1.0),
                (0.0, height),
            ),
            (
                SeriesLabelPosition::UpperLeft,
                (0.0, width),
                (1.0 - height, 1.0),
            ),
            (SeriesLabelPosition::LowerLeft, (0.0, width), (0.0, height)),
        ];
        let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
        for (position, (ax, bx), (ay, by)) in corners {
            let covered = along
                .iter()
                .filter(|(x, y)| (ax..=bx).contains(x) && (ay..=by).contains(y))
                .count();
            if covered < best.1 {
                best = (position, covered);
            }
        }
        best.0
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
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 24))
                .margin(18)
                .x_label_area_size(52)
                .y_label_area_size(78)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| fail(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .axis_desc_style(("sans-serif", 17))
                .label_style(("sans-serif", 14))
                .light_line_style(RGBColor(235, 235, 235))
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .draw()
                .map_err(|e| fail(e.to_string()))?;
            if let Some(label) = &self.shade_below_zero {
                let shade = RGBColor(214, 39, 40).mix(0.12);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, 0.0)],
                        shade.filled(),
                    )))
                    .map_err(|e| fail(e.to_string()))?
                    .label(label.as_str())
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 20, y + 6)], shade.filled())
                    });
                chart
                    .draw_series(LineSeries::new(
                        [(x0, 0.0), (x1, 0.0)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(|e| fail(e.to_string()))?;
            }
            for (i, (x, label)) in self.vertical_marks.iter().enumerate() {
                let colour = PALETTE[(6 + i) % PALETTE.len()];
                chart
                    .draw_series(DashedLineSeries::new(
                        [(*x, y0), (*x, y1)],
                        8,
                        5,
                        colour.stroke_width(2),
                    ))
                    .map_err(|e| fail(e.to_string()))?
                    .label(label.as_str())
                    .legend(move |(lx, ly)| {
                        PathElement::new(vec![(lx, ly), (lx + 20, ly)], colour.stroke_width(2))
                    });
            }
            for series in &self.series {
                let colour = PALETTE[series.colour % PALETTE.len()];
                let points = series
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite());
                let drawn = match series.style {
                    SeriesStyle::Line => chart
                        .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                        .map_err(|e| fail(e.to_string()))?,
                    SeriesStyle::Dashed => chart
                        .draw_series(DashedLineSeries::new(points, 10, 6, colour.stroke_width(2)))
                        .map_err(|e| fail(e.to_string()))?,
                    SeriesStyle::Markers => chart
                        .draw_series(points.map(|p| Circle::new(p, 4, colour.filled())))
                        .map_err(|e| fail(e.to_string()))?,
                };
                let drawn = drawn.label(series.name.as_str());
                match series.style {
                    SeriesStyle::Markers => {
                        drawn.legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
                    }
                    SeriesStyle::Line | SeriesStyle::Dashed => {
                        drawn.legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                    }
                }
            }
            chart
                .configure_series_labels()
                .position(self.legend_corner((x0, x1), (y0, y1)))
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(|e| fail(e.to_string()))?;
            root.present().map_err(|e| fail(e.to_string()))?;
        }
        Ok(svg)
    }
}
