//! A soil fit's chart: the measurements and the curves fitted to them.

use bekker_files::{FitKind, FitReport};
use bekker_report::format_significant;
use bekker_shear::ShearCurve;

use crate::{LineChart, Series, SeriesStyle, pretty_unit};

fn value(fit: &FitReport, key: &str) -> f64 {
    fit.parameters
        .iter()
        .find(|p| p.key == key)
        .map_or(f64::NAN, |p| p.estimate.value)
}

/// The measurements of `fit` and its fitted curves as a chart.
pub fn fit_chart(fit: &FitReport) -> LineChart {
    let dims = fit.kind.dimensions();
    let unit = |i: usize| pretty_unit(dims[i].unit(fit.units));
    let mut series = Vec::new();
    let span = |column: usize| fit.points.iter().map(|p| p[column]).fold(0.0, f64::max);
    let curve = |f: &dyn Fn(f64) -> f64, top: f64| -> Vec<(f64, f64)> {
        (0..=120)
            .map(|i| top * f64::from(i) / 120.0)
            .map(|x| (x, f(x)))
            .collect()
    };
    let (x_label, y_label) = match fit.kind {
        FitKind::Bevameter => {
            let mut widths: Vec<f64> = Vec::new();
            for p in &fit.points {
                if !widths.contains(&p[0]) {
                    widths.push(p[0]);
                }
            }
            let (kc, kphi, n) = (value(fit, "kc"), value(fit, "kphi"), value(fit, "n"));
            for (i, &b) in widths.iter().enumerate() {
                let name = format!("b = {} {}", format_significant(b, 4), unit(0));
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
                    points: curve(&|z| (kc / b + kphi) * z.powf(n), span(1)),
                    style: SeriesStyle::Line,
                    colour: i,
                });
            }
            (
                format!("sinkage z ({})", unit(1)),
                format!("pressure p ({})", unit(2)),
            )
        }
        FitKind::MohrCoulomb => {
            let (c, phi) = (value(fit, "cohesion"), value(fit, "friction_angle_deg"));
            series.push(Series {
                name: "measured".to_owned(),
                points: fit.points.iter().map(|p| (p[0], p[1])).collect(),
                style: SeriesStyle::Markers,
                colour: 0,
            });
            series.push(Series {
                name: format!(
                    "c = {} {}, φ = {}°",
                    format_significant(c, 4),
                    unit(1),
                    format_significant(phi, 4)
                ),
                points: curve(&|p| c + p * phi.to_radians().tan(), span(0)),
                style: SeriesStyle::Line,
                colour: 1,
            });
            (
                format!("normal pressure p ({})", unit(0)),
                format!("shear strength τ ({})", unit(1)),
            )
        }
        FitKind::Shear => {
            let (k1, k2, tau) = (value(fit, "k1"), value(fit, "k2"), value(fit, "tau_peak"));
            let (jt, jk) = (value(fit, "janosi_tau_max"), value(fit, "shear_modulus_k"));
            series.push(Series {
                name: "measured".to_owned(),
                points: fit.points.iter().map(|p| (p[0], p[1])).collect(),
                style: SeriesStyle::Markers,
                colour: 0,
            });
            if let Ok(shape) = ShearCurve::new(k1, k2) {
                series.push(Series {
                    name: format!(
                        "Bekker: K₁ = {} 1/{}, K₂ = {}",
                        format_significant(k1, 4),
                        unit(0),
                        format_significant(k2, 4)
                    ),
                    points: curve(&|s| tau * shape.normalized(s).unwrap_or(f64::NAN), span(0)),
                    style: SeriesStyle::Line,
                    colour: 1,
                });
            }
            series.push(Series {
                name: format!("Janosi: K = {} {}", format_significant(jk, 4), unit(0)),
                points: curve(&|s| -jt * (-s / jk).exp_m1(), span(0)),
                style: SeriesStyle::Dashed,
                colour: 2,
            });
            (
                format!("shear displacement S ({})", unit(0)),
                format!("shear stress τ ({})", unit(1)),
            )
        }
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
