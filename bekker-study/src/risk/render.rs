//! A risk report as text and CSV (its JSON is serde's, in `risk/mod.rs`).

use std::fmt::Write as _;

use bekker_report::csv_field;
use bekker_report::{Dimension, format_significant};

use super::{Grid, Quantiles, RiskReport, VehicleRisk};

fn number(value: f64) -> String {
    format_significant(value, 4)
}

/// A probability: four significant digits, but never rounded to 0 or 1 when it is not one
/// (0.99996 stays 0.99996, not 1), and exact zeros and ones as 0 and 1.
fn probability(p: f64) -> String {
    if p <= 0.0 || p >= 1.0 {
        return number(p.clamp(0.0, 1.0));
    }
    let shown = number(p);
    if shown != "1" {
        return shown;
    }
    // The first digit of 1 − p, and one more.
    let decimals = ((-(1.0 - p).log10()).ceil() as usize + 1).min(15);
    let text = format!("{p:.decimals$}");
    text.trim_end_matches('0').to_owned()
}

fn interval([lo, hi]: [f64; 2]) -> String {
    format!("[{}, {}]", probability(lo), probability(hi))
}

/// A Sobol index as shown: an estimate below 0 (sampling noise around an index of 0) or
/// above 1 is shown at its bound, which the table's note says; the JSON keeps the estimate.
fn index(value: f64) -> String {
    number(value.clamp(0.0, 1.0))
}

fn index_interval([lo, hi]: [f64; 2]) -> String {
    format!("[{}, {}]", index(lo), index(hi))
}

impl RiskReport {
    /// The report as text: the run's counts, then per vehicle the probabilities, the
    /// quantiles and the Sobol indices.
    pub fn render_text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Risk over {} uncertain input{} ({}): {} samples, seed {}, {} draws redrawn (outside an allowed range)",
            self.inputs.len(),
            if self.inputs.len() == 1 { "" } else { "s" },
            self.inputs.join(", "),
            self.samples,
            self.seed,
            self.redrawn
        );
        let why: Vec<String> = self
            .redrawn_by
            .iter()
            .filter(|(_, count)| *count > 0)
            .map(|(input, count)| format!("{input} in {count}"))
            .collect();
        if !why.is_empty() {
            let _ = writeln!(
                out,
                "Redrawn because an input lay outside its allowed range: {}",
                why.join(", ")
            );
        }
        for warning in &self.warnings {
            let _ = writeln!(out, "Warning: {warning}");
        }
        let _ = writeln!(
            out,
            "{} evaluations in {:.3} s ({} a second)",
            self.evaluations,
            self.seconds,
            format_significant(self.samples_per_second(), 3)
        );
        if let Some(t) = self.target.filter(|t| !t.reached) {
            let _ = writeln!(
                out,
                "Target not reached: the widest P(GO) interval is {} wide after {} samples, not under the {} asked for",
                format_significant(t.widest, 3),
                self.samples,
                format_significant(t.width, 3),
            );
        }
        if self.quantile_stride > 1 {
            let _ = writeln!(
                out,
                "Quantiles and histograms of one sample in {} ({} a vehicle), to bound the memory: a rank error of about {} at the median",
                self.quantile_stride,
                self.samples.div_ceil(self.quantile_stride),
                format_significant(
                    0.5 / (self.samples.div_ceil(self.quantile_stride) as f64).sqrt(),
                    2
                ),
            );
        }
        for vehicle in &self.vehicles {
            out.push('\n');
            self.vehicle_text(&mut out, vehicle);
        }
        out
    }

    fn vehicle_text(&self, out: &mut String, v: &VehicleRisk) {
        let units = self.units;
        let _ = writeln!(out, "Vehicle '{}'", v.name);
        if v.refused > 0 {
            let _ = writeln!(
                out,
                "  {} of {} samples refused by the model (a row not finite, an x beyond the contact); the figures are of the other {}",
                v.refused,
                v.refused + v.evaluated,
                v.evaluated
            );
        }
        let _ = writeln!(
            out,
            "  P(GO), DP > 0      {:<8} 95 % interval {}",
            probability(v.p_go),
            interval(v.p_go_interval)
        );
        if let (Some(one), Some(fifty)) = (v.p_vci1, v.p_vci50) {
            let _ = writeln!(out, "  P(CI > VCI1)       {}", probability(one));
            let _ = writeln!(out, "  P(CI > VCI50)      {}", probability(fifty));
        }
        let _ = writeln!(
            out,
            "  {:<22}{:>11}{:>11}{:>11}{:>11}{:>11}",
            "Quantile", "5 %", "25 %", "50 %", "75 %", "95 %"
        );
        let rows: [(String, Option<Quantiles>); 3] = [
            ("DP/W".to_owned(), v.dp_per_weight),
            (
                format!("Sinkage ({})", Dimension::Length.unit(units)),
                v.sinkage,
            ),
            (
                format!("Drawbar pull ({})", Dimension::Force.unit(units)),
                v.drawbar_pull,
            ),
        ];
        for (label, q) in rows {
            if let Some(Quantiles(q)) = q {
                let _ = write!(out, "  {label:<22}");
                for value in q {
                    let _ = write!(out, "{:>11}", number(value));
                }
                out.push('\n');
            }
        }
        if !v.sobol.is_empty() {
            sobol_text(out, v);
            if v.sobol_dropped > 0 {
                let _ = writeln!(
                    out,
                    "  ({} design rows left out of the indices: a swapped sample fell outside an allowed range or was refused)",
                    v.sobol_dropped
                );
            }
        }
    }

    /// The CSV header of [`RiskReport::csv_lines`], with `axes` (name and unit) first.
    pub(crate) fn csv_header(&self, axes: &[(String, &str)]) -> String {
        let units = self.units;
        let mut header = String::new();
        for (name, unit) in axes {
            let _ = write!(header, "{} [{unit}],", csv_field(name));
        }
        header.push_str("vehicle,evaluated,refused,p_go,p_go_low,p_go_high,p_vci1,p_vci50");
        for (key, unit) in [
            ("dp_per_weight", "-"),
            ("sinkage", Dimension::Length.unit(units)),
            ("drawbar_pull", Dimension::Force.unit(units)),
        ] {
            for p in Quantiles::PERCENT {
                let _ = write!(header, ",{key}_q{p} [{unit}]");
            }
        }
        for name in &self.inputs {
            for what in [
                "first",
                "first_low",
                "first_high",
                "total",
                "total_low",
                "total_high",
            ] {
                let _ = write!(header, ",{}", csv_field(&format!("sobol_{what}[{name}]")));
            }
        }
        header.push('\n');
        header
    }

    /// One CSV line per vehicle, the `at` values first.
    pub(crate) fn csv_lines(&self, at: &[f64], out: &mut String) {
        let cell = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
        for v in &self.vehicles {
            for value in at {
                let _ = write!(out, "{value},");
            }
            let _ = write!(
                out,
                "{},{},{},{},{},{},{},{}",
                csv_field(&v.name),
                v.evaluated,
                v.refused,
                v.p_go,
                v.p_go_interval[0],
                v.p_go_interval[1],
                cell(v.p_vci1),
                cell(v.p_vci50)
            );
            for q in [v.dp_per_weight, v.sinkage, v.drawbar_pull] {
                for k in 0..5 {
                    let _ = write!(out, ",{}", cell(q.map(|q| q.0[k])));
                }
            }
            for name in &self.inputs {
                let index = v.sobol.iter().find(|(n, _)| n == name).map(|(_, i)| i);
                let values = index.map(|i| {
                    [
                        i.first,
                        i.first_interval[0],
                        i.first_interval[1],
                        i.total,
                        i.total_interval[0],
                        i.total_interval[1],
                    ]
                });
                for k in 0..6 {
                    let _ = write!(out, ",{}", cell(values.map(|v| v[k])));
                }
            }
            out.push('\n');
        }
    }

    /// The report as CSV: one line per vehicle.
    pub fn render_csv(&self) -> String {
        let mut out = self.csv_header(&[]);
        self.csv_lines(&[], &mut out);
        out
    }
}

impl Grid {
    /// The grid as text: one line per point and vehicle with P(GO) and its interval.
    pub fn render_text(&self) -> String {
        let mut out = String::new();
        let Some(first) = self.points.first() else {
            return out;
        };
        for (name, _) in &first.at {
            let _ = write!(out, "{name:>16} ");
        }
        let _ = writeln!(
            out,
            "{:<20} {:>8} {:<22} {:>10}",
            "vehicle", "P(GO)", "(95 %)", "DP/W 50 %"
        );
        for point in &self.points {
            let lead: String = point
                .at
                .iter()
                .map(|(_, v)| format!("{:>16} ", number(*v)))
                .collect();
            match &point.result {
                Ok(report) => {
                    for v in &report.vehicles {
                        let _ = writeln!(
                            out,
                            "{lead}{:<20} {:>8} {:<22} {:>10}",
                            v.name,
                            number(v.p_go),
                            interval(v.p_go_interval),
                            v.dp_per_weight.map_or_else(String::new, |q| number(q.0[2]))
                        );
                    }
                }
                Err(message) => {
                    let _ = writeln!(out, "{lead}(no analysis: {message})");
                }
            }
        }
        out
    }

    /// The grid as CSV: the axes' values, then the columns of a risk report's CSV, one line
    /// per point and vehicle; a point whose scenario is invalid has no line.
    pub fn render_csv(&self, units: &[&str]) -> String {
        let mut out = String::new();
        let Some(report) = self.points.iter().find_map(|p| p.result.as_ref().ok()) else {
            return out;
        };
        let axes: Vec<(String, &str)> = self.points[0]
            .at
            .iter()
            .zip(units)
            .map(|((name, _), &unit)| (name.clone(), unit))
            .collect();
        out.push_str(&report.csv_header(&axes));
        for point in &self.points {
            if let Ok(report) = &point.result {
                let at: Vec<f64> = point.at.iter().map(|(_, v)| *v).collect();
                report.csv_lines(&at, &mut out);
            }
        }
        out
    }
}

/// Vehicle `v`'s Sobol indices as an aligned table, then the input to measure next.
fn sobol_text(out: &mut String, v: &VehicleRisk) {
    let rows: Vec<[String; 5]> = v
        .sobol
        .iter()
        .map(|(name, i)| {
            [
                name.clone(),
                index(i.first),
                index_interval(i.first_interval),
                index(i.total),
                index_interval(i.total_interval),
            ]
        })
        .collect();
    let head = [
        "Sobol index of DP/W",
        "first",
        "95 % interval",
        "total",
        "95 % interval",
    ];
    let width = |k: usize| {
        rows.iter()
            .map(|r| r[k].chars().count())
            .chain([head[k].chars().count()])
            .max()
            .unwrap_or(0)
    };
    let w: Vec<usize> = (0..5).map(width).collect();
    for row in std::iter::once(head.map(str::to_owned)).chain(rows) {
        let line = format!(
            "  {:<a$}  {:>b$} {:<c$}  {:>d$} {}",
            row[0],
            row[1],
            row[2],
            row[3],
            row[4],
            a = w[0],
            b = w[1],
            c = w[2],
            d = w[3],
        );
        let _ = writeln!(out, "{}", line.trim_end());
    }
    let clamped = v.sobol.iter().any(|(_, i)| {
        [
            i.first,
            i.total,
            i.first_interval[0],
            i.first_interval[1],
            i.total_interval[0],
            i.total_interval[1],
        ]
        .iter()
        .any(|x| !(0.0..=1.0).contains(x))
    });
    if clamped {
        let _ = writeln!(
            out,
            "  (an index is a share in [0, 1]: estimates beyond it, sampling noise around 0 or 1, are shown at the bound; the JSON keeps them)"
        );
    }
    measure_next(out, v);
}

/// The input of vehicle `v`'s largest total Sobol index, in a line a person can act on.
fn measure_next(out: &mut String, v: &VehicleRisk) {
    if let Some((name, i)) = v
        .sobol
        .iter()
        .max_by(|a, b| a.1.total.total_cmp(&b.1.total))
        && i.total > 0.0
    {
        let certain = v.p_go_interval[1] < 0.01 || v.p_go_interval[0] > 0.99;
        let _ = writeln!(
            out,
            "  Measure next: {name} ({} % of the variance of DP/W comes from it, its interactions included){}",
            format_significant(100.0 * i.total.min(1.0), 2),
            if certain {
                "; at these spreads the verdict is already certain, so measuring narrows DP/W, not the verdict"
            } else {
                ""
            }
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A probability is never rounded to 0 or 1 unless it is one: 0.99996 once printed as
    /// "1 [1, 1]".
    #[test]
    fn probabilities_keep_the_digits_that_tell_them_from_1() {
        assert_eq!(probability(0.99996), "0.99996");
        assert_eq!(probability(0.999962), "0.999962");
        assert_eq!(probability(0.73062), "0.7306");
        assert_eq!(probability(0.00004), "0.00004");
        assert_eq!(
            (probability(1.0), probability(0.0)),
            ("1".to_owned(), "0".to_owned())
        );
        assert_eq!(index(-0.002181), "0");
        assert_eq!(index(1.02), "1");
    }
}
