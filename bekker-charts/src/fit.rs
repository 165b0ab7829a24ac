//! A soil fit's chart: the measurements and the curves fitted to them.

use bekker_files::{FitKind, FitReport};
use bekker_report::format_significant;
use bekker_shear::ShearCurve;

use crate::{LineChart, Series, SeriesStyle, pretty_unit};

/// The estimate of `fit`'s parameter `key`, NaN where the fit has none, so that a chart is
/// always drawn from a report rather than refused for it.
fn value(fit: &FitReport, key: &str) -> f64 {
    fit.parameters
        .iter()
        .find(|p| p.key == key)
        .map_or(f64::NAN, |p| p.estimate.value)
}

/// The unit of the measurements' column `column`, as a chart shows it (with superscripts).
fn unit(fit: &FitReport, column: usize) -> String {
    pretty_unit(fit.kind.dimensions()[column].unit(fit.units))
}

/// The largest value in the measurements' column `column` (0 at least): a fitted curve is
/// drawn from 0 to it, so that it spans the points it was fitted to.
fn span(fit: &FitReport, column: usize) -> f64 {
    fit.points.iter().map(|p| p[column]).fold(0.0, f64::max)
}

/// `f` sampled at 121 evenly spaced x from 0 to `top`, the points of a fitted curve.
fn curve(f: &dyn Fn(f64) -> f64, top: f64) -> Vec<(f64, f64)> {
    (0..=120)
        .map(|i| top * f64::from(i) / 120.0)
        .map(|x| (x, f(x)))
        .collect()
}

/// The measured points of a two-column fit (x, y) as one series of markers, the same for
/// a Mohr-Coulomb fit and a shear fit.
fn measured(fit: &FitReport) -> Series {
    Series {
        name: "measured".to_owned(),
        points: fit.points.iter().map(|p| (p[0], p[1])).collect(),
        style: SeriesStyle::Markers,
        colour: 0,
    }
}

/// A Bevameter fit's series and axis titles: per plate width, in its own colour, the
/// measured pressures and the fitted curve, since kc makes each width's curve its own.
fn bevameter(fit: &FitReport) -> (Vec<Series>, String, String) {
    let mut series = Vec::new();
    let mut widths: Vec<f64> = Vec::new();
    for p in &fit.points {
        if !widths.contains(&p[0]) {
            widths.push(p[0]);
        }
    }
    let (kc, kphi, n) = (value(fit, "kc"), value(fit, "kphi"), value(fit, "n"));
    for (i, &b) in widths.iter().enumerate() {
        let name = format!("b = {} {}", format_significant(b, 4), unit(fit, 0));
        series.push(Series {
            name: format!("{name}: measured"),
            points: fit
                .points
                .iter()
                .filter(|p| p[0] == b)
                .map(|p| (p[1], p[2]))
                .collect(),
            style: SeriesStyle::Markers,
            colour: i,
        });
        series.push(Series {
            name: format!("{name}: fit"),
            points: curve(&|z| (kc / b + kphi) * z.powf(n), span(fit, 1)),
            style: SeriesStyle::Line,
            colour: i,
        });
    }
    (
        series,
        format!("sinkage z ({})", unit(fit, 1)),
        format!("pressure p ({})", unit(fit, 2)),
    )
}

/// A Mohr-Coulomb fit's series and axis titles: the measured strengths and the fitted line,
/// its legend giving c and φ.
fn mohr_coulomb(fit: &FitReport) -> (Vec<Series>, String, String) {
    let (c, phi) = (value(fit, "cohesion"), value(fit, "friction_angle_deg"));
    let line = Series {
        name: format!(
            "c = {} {}, φ = {}°",
            format_significant(c, 4),
            unit(fit, 1),
            format_significant(phi, 4)
        ),
        points: curve(&|p| c + p * phi.to_radians().tan(), span(fit, 0)),
        style: SeriesStyle::Line,
        colour: 1,
    };
    (
        vec![measured(fit), line],
        format!("normal pressure p ({})", unit(fit, 0)),
        format!("shear strength τ ({})", unit(fit, 1)),
    )
}

/// A shear fit's series and axis titles: the measured stresses, Bekker's curve (left out
/// where its K₁ and K₂ make no curve) and Janosi's, dashed, to compare the two.
fn shear(fit: &FitReport) -> (Vec<Series>, String, String) {
    let (k1, k2, tau) = (value(fit, "k1"), value(fit, "k2"), value(fit, "tau_peak"));
    let (jt, jk) = (value(fit, "janosi_tau_max"), value(fit, "shear_modulus_k"));
    let mut series = vec![measured(fit)];
    if let Ok(shape) = ShearCurve::new(k1, k2) {
        series.push(Series {
            name: format!(
                "Bekker: K₁ = {} 1/{}, K₂ = {}",
                format_significant(k1, 4),
                unit(fit, 0),
                format_significant(k2, 4)
            ),
            points: curve(
                &|s| tau * shape.normalized(s).unwrap_or(f64::NAN),
                span(fit, 0),
            ),
            style: SeriesStyle::Line,
            colour: 1,
        });
    }
    series.push(Series {
        name: format!("Janosi: K = {} {}", format_significant(jk, 4), unit(fit, 0)),
        points: curve(&|s| -jt * (-s / jk).exp_m1(), span(fit, 0)),
        style: SeriesStyle::Dashed,
        colour: 2,
    });
    (
        series,
        format!("shear displacement S ({})", unit(fit, 0)),
        format!("shear stress τ ({})", unit(fit, 1)),
    )
}

/// The measurements of `fit` and its fitted curves as a chart.
pub fn fit_chart(fit: &FitReport) -> LineChart {
    let (series, x_label, y_label) = match fit.kind {
        FitKind::Bevameter => bevameter(fit),
        FitKind::MohrCoulomb => mohr_coulomb(fit),
        FitKind::Shear => shear(fit),
    };
    // The report's title in ASCII (a text table), the chart's with its symbols.
    let title = match fit.kind {
        FitKind::Bevameter => "Bevameter fit: p = (kc/b + kφ)·zⁿ",
        FitKind::MohrCoulomb => "Mohr-Coulomb fit: τ = c + p·tan φ",
        FitKind::Shear => "Shear fit: Bekker's curve (K₁, K₂) and Janosi's (K)",
    };
    LineChart {
        title: title.to_owned(),
        x_label,
        y_label,
        series,
        vertical_marks: Vec::new(),
        horizontal_marks: Vec::new(),
        shade_below_zero: None,
        y_floor: None,
        x_names: Vec::new(),
    }
}
