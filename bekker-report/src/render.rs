//! Rendering a report as the spreadsheet's aligned text table.

use std::fmt::Write as _;

use bekker_shear::PeakRule;

use crate::evaluate::{Report, VehicleReport};
use crate::rows::{Row, Section};

/// Significant digits of the text table: the spreadsheet printed five or six, and six keep the
/// table stable across machines (f64 differences sit ten digits further down).
pub const SIGNIFICANT_DIGITS: usize = 6;

/// Formats `value` with `digits` significant digits, without trailing zeros (`0.58865`,
/// `549.615`, `-12.0528`); zero prints as `0`.
///
/// ```
/// use bekker_report::format_significant;
/// assert_eq!(format_significant(549.6152422706632, 6), "549.615");
/// assert_eq!(format_significant(0.000123456789, 3), "0.000123");
/// assert_eq!(format_significant(-0.0, 6), "0");
/// ```
pub fn format_significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return if value.is_finite() {
            "0".to_owned()
        } else {
            value.to_string()
        };
    }
    let digits = digits.max(1);
    // Round first, so that 9.999996 becomes 10 with the decimals of 10.
    let rounded: f64 = format!("{value:.*e}", digits - 1).parse().unwrap_or(value);
    let magnitude = rounded.abs().log10().floor() as i64;
    let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
    let mut text = format!("{rounded:.decimals$}");
    if text.contains('.') {
        let trimmed = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(trimmed);
    }
    if text == "-0" { "0".to_owned() } else { text }
}

fn sig(value: f64) -> String {
    format_significant(value, SIGNIFICANT_DIGITS)
}

impl Report {
    /// The report as an aligned text table laid out like the spreadsheet: rows down, one
    /// column per vehicle, units shown. Numbers carry six significant digits.
    pub fn render_text(&self) -> String {
        let mut out = String::new();
        self.write_header(&mut out);
        let label_width = 28;
        let unit_width = 6;
        let width = self
            .vehicles
            .iter()
            .map(|v| v.name.chars().count() + 2)
            .max()
            .unwrap_or(0)
            .max(12);
        let line = |out: &mut String, label: &str, unit: &str, cells: Vec<String>| {
            let mut text = format!("{label:<label_width$}{unit:<unit_width$}");
            for cell in cells {
                let _ = write!(text, "{cell:>width$}");
            }
            let _ = writeln!(out, "{}", text.trim_end());
        };
        let cells = |f: &dyn Fn(&VehicleReport) -> String| -> Vec<String> {
            self.vehicles.iter().map(f).collect()
        };

        line(&mut out, "", "unit", cells(&|v| v.name.clone()));
        let _ = writeln!(out, "Inputs");
        line(
            &mut out,
            "  Kind",
            "",
            cells(&|v| v.kind.as_str().to_owned()),
        );
        line(
            &mut out,
            "  Width b",
            "in",
            cells(&|v| sig(v.footprint.width)),
        );
        line(
            &mut out,
            "  Length l (track/side)",
            "in",
            cells(&|v| sig(v.footprint.length)),
        );
        line(
            &mut out,
            "  Number N (tracks/sides)",
            "-",
            cells(&|v| v.footprint.count.to_string()),
        );
        line(&mut out, "  Weight W", "lb", cells(&|v| sig(v.weight)));
        line(
            &mut out,
            "  Grouser/Tread h",
            "in",
            cells(&|v| sig(v.grouser_height)),
        );
        line(&mut out, "  Evaluation x", "in", cells(&|v| sig(v.x)));

        let mut section: Option<Section> = None;
        for row in Row::ALL {
            if section != Some(row.section()) {
                section = Some(row.section());
                let _ = writeln!(out, "{}", row.section().title());
            }
            let label = format!("  {}", row.label());
            let values = cells(&|v| v.rows.get(row).map_or_else(|| "-".to_owned(), sig));
            line(&mut out, &label, row.unit(), values);
        }
        self.write_notes(&mut out);
        out
    }

    fn write_header(&self, out: &mut String) {
        let s = &self.soil;
        let _ = writeln!(
            out,
            "BDTM: Bekker's Derived Terramechanics Model (inches, pounds-force, psi, degrees)"
        );
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "Soil       c = {} psi, phi = {} deg, kc = {} lb/in^{}, kphi = {} lb/in^{}, n = {}",
            sig(s.cohesion),
            sig(s.friction_angle_deg),
            sig(s.kc),
            sig(s.n + 1.0),
            sig(s.kphi),
            sig(s.n + 2.0),
            sig(s.n),
        );
        let mut extra = format!("K1 = {} 1/in, K2 = {}", sig(s.k1), sig(s.k2));
        if let Some(k) = s.shear_modulus_k {
            let _ = write!(extra, ", K = {} in", sig(k));
        }
        if let Some(gamma) = s.unit_weight {
            let _ = write!(extra, ", gamma = {} lb/in^3", sig(gamma));
        }
        let _ = write!(extra, ", cone depth z = {} in", sig(s.cone_depth));
        let _ = writeln!(out, "           {extra}");
        let peak = match self.peak_rule {
            PeakRule::Analytic => "analytic peak S_m".to_owned(),
            PeakRule::Tabulated { step } => {
                format!("spreadsheet grid, step {} in", sig(step))
            }
        };
        let _ = writeln!(
            out,
            "Operating  slip = {}, x = {} in; y_max at S = {} in ({peak})",
            sig(self.slip.get()),
            sig(self.x),
            sig(self.peak_displacement),
        );
        let _ = writeln!(out);
    }

    fn write_notes(&self, out: &mut String) {
        let _ = writeln!(out);
        let _ = writeln!(out, "Notes");
        let notes = [
            "Wheeled vehicles are read per side: N = 2 \"tracks\" of length axles x print length.",
            "Compaction is the spreadsheet's form of eq. 23: total weight W over one print's length.",
            "(+)Grouser/Tread is eq. 24 minus compaction; the 1999 spreadsheet printed other values.",
            "WES rows (CI, MI, VCI) are NRMM's empirical formulas in inches, pounds and psi;",
            "for small robots they are extrapolations. '-' marks a vehicle without WES data.",
        ];
        for note in notes {
            let _ = writeln!(out, "  {note}");
        }
    }
}
