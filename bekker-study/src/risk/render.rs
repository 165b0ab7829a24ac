//! A risk report as text and CSV (its JSON is serde's, in `risk/mod.rs`).

use std::fmt::Write as _;

use bekker_report::csv_field;
use bekker_report::{Dimension, format_significant};

use super::{Grid, Quantiles, RiskReport, VehicleRisk};

fn number(value: f64) -> String {
    format_significant(value, 4)
}

fn interval([lo, hi]: [f64; 2]) -> String {
    format!("[{}, {}]", number(lo), number(hi))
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
            number(v.p_go),
            interval(v.p_go_interval)
        );
        if let (Some(one), Some(fifty)) = (v.p_vci1, v.p_vci50) {
            let _ = writeln!(out, "  P(CI > VCI1)       {}", number(one));
            let _ = writeln!(out, "  P(CI > VCI50)      {}", number(fifty));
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
            let _ = writeln!(
                out,
                "  {:<26}{:>8} {:<22}{:>8} {:<22}",
                "Sobol index of DP/W", "first", "(95 %)", "total", "(95 %)"
            );
            for (name, index) in &v.sobol {
                let _ = writeln!(
                    out,
                    "  {:<26}{:>8} {:<22}{:>8} {:<22}",
                    name,
                    number(index.first),
                    interval(index.first_interval),
                    number(index.total),
                    interval(index.total_interval)
                );
            }
            if v.sobol_dropped > 0 {
                let _ = writeln!(
                    out,
                    "  ({} design rows left out of the indices: a swapped sample fell outside an allowed range or was refused)",
                    v.sobol_dropped
                );
            }
        }
    }

    /// The CSV header of [`RiskReport::csv_line`], with `axes` (name and unit) first.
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
