//! Field measurements in CSV text, fitted to soil parameters, and the fits rendered as a
//! table, a `[soil]` TOML fragment, JSON or a chart.

use std::fmt::Write as _;

use bekker_soil::{
    Estimate, FitError, FitQuality, PlatePoint, fit_bevameter, fit_mohr_coulomb, fit_shear,
};
use serde::ser::{Serialize, SerializeMap, Serializer};
use thiserror::Error;

use bekker_report::format_significant;
use bekker_report::{Dimension, ModulusUnit, UnitSystem};

/// Which measurements are fitted (what each file holds is [`FitKind::summary`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitKind {
    /// Bevameter plate tests.
    Bevameter,
    /// Shear strength at several normal pressures.
    MohrCoulomb,
    /// One shear-displacement curve.
    Shear,
}

impl FitKind {
    /// Every kind, in the order the CLI lists them.
    pub const ALL: [FitKind; 3] = [FitKind::Bevameter, FitKind::MohrCoulomb, FitKind::Shear];

    /// What a file of this kind holds, in a sentence.
    ///
    /// ```
    /// use bekker_files::FitKind;
    /// assert!(FitKind::Shear.summary().contains("displacement,shear_stress"));
    /// ```
    pub fn summary(self) -> &'static str {
        match self {
            FitKind::Bevameter => {
                "Bevameter plate tests: `plate_width,sinkage,pressure`, two or more plate widths"
            }
            FitKind::MohrCoulomb => {
                "Shear strength at several normal pressures: `normal_pressure,shear_strength`"
            }
            FitKind::Shear => "One shear-displacement curve: `displacement,shear_stress`",
        }
    }

    /// The CSV columns the fit reads.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            FitKind::Bevameter => &["plate_width", "sinkage", "pressure"],
            FitKind::MohrCoulomb => &["normal_pressure", "shear_strength"],
            FitKind::Shear => &["displacement", "shear_stress"],
        }
    }

    /// The dimension of each of [`FitKind::columns`].
    pub fn dimensions(self) -> &'static [Dimension] {
        match self {
            FitKind::Bevameter => &[Dimension::Length, Dimension::Length, Dimension::Pressure],
            FitKind::MohrCoulomb => &[Dimension::Pressure, Dimension::Pressure],
            FitKind::Shear => &[Dimension::Length, Dimension::Pressure],
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FitKind::Bevameter => "bevameter",
            FitKind::MohrCoulomb => "mohr-coulomb",
            FitKind::Shear => "shear",
        }
    }
}

/// Why measurements could not be read or fitted.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MeasurementError {
    /// A line of the file is malformed.
    #[error("line {line}: {message}")]
    Line {
        /// The line number, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file has no header or no data.
    #[error("{0}")]
    Empty(String),
    /// The fit refused the data: the fit's own error, its message and source passed through.
    #[error(transparent)]
    Fit(FitError),
    /// The fit's numbers came out infinite or NaN (data at the ends of f64's range).
    #[error(
        "the fit's numbers are not finite for these readings: rescale them (another unit) and fit again"
    )]
    NotFinite,
}

/// One fitted parameter, named as in a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    /// The scenario key (`kc`, `friction_angle_deg`, `k1`, …), or a descriptive key for a
    /// parameter that scenarios do not take (`tau_peak`, `janosi_tau_max`).
    pub key: &'static str,
    /// The value and its standard error.
    pub estimate: Estimate,
    /// The unit, in the file's system.
    pub unit: String,
    /// Whether a scenario's `[soil]` table takes it.
    pub scenario_field: bool,
}

/// A fit of measurements, ready to render.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// What was fitted.
    pub kind: FitKind,
    /// The unit system of the file (and of the parameters).
    pub units: UnitSystem,
    /// The parameters.
    pub parameters: Vec<FittedParameter>,
    /// The quality of the main fit.
    pub quality: FitQuality,
    /// The unit of the residuals.
    pub residual_unit: &'static str,
    /// The quality of the comparison fit (Janosi's curve for a shear fit).
    pub comparison: Option<FitQuality>,
    /// The measured points, in the file's units, one row per point.
    pub points: Vec<Vec<f64>>,
}

/// Reads `text` as CSV with the columns of `kind` (any order; `#` comments and blank lines
/// skipped; quoted fields and a byte-order mark as spreadsheets write them; the separator
/// `,`, or `;` (then with decimal commas) or a tab where the header has one) and fits it.
/// Values are in the units of `units`; the parameters come out in them.
///
/// ```
/// use bekker_files::{FitKind, fit_measurements};
/// use bekker_report::UnitSystem;
/// let csv = "normal_pressure,shear_strength\n1,0.777\n2,1.355\n4,2.509\n";
/// let fit = fit_measurements(FitKind::MohrCoulomb, csv, UnitSystem::Imperial)?;
/// assert_eq!(fit.parameters[0].key, "cohesion");
/// assert!(fit.render_toml().contains("friction_angle_deg = "));
/// // As Excel saves it in a locale with decimal commas: the same fit.
/// let excel = "\u{feff}\"normal_pressure\";\"shear_strength\"\n1;0,777\n2;1,355\n4;2,509\n";
/// let same = fit_measurements(FitKind::MohrCoulomb, excel, UnitSystem::Imperial)?;
/// assert_eq!(same.parameters, fit.parameters);
/// # Ok::<(), bekker_files::MeasurementError>(())
/// ```
pub fn fit_measurements(
    kind: FitKind,
    text: &str,
    units: UnitSystem,
) -> Result<FitReport, MeasurementError> {
    fit_measurements_delimited(kind, text, units, None)
}

/// [`fit_measurements`] with the field separator given (`None`: found from the header).
pub fn fit_measurements_delimited(
    kind: FitKind,
    text: &str,
    units: UnitSystem,
    delimiter: Option<u8>,
) -> Result<FitReport, MeasurementError> {
    let (lines, points) = read_csv(kind, text, delimiter)?;
    let (parameters, quality, comparison, residual_unit) = match kind {
        FitKind::Bevameter => bevameter_fit(&lines, &points, units)?,
        FitKind::MohrCoulomb => mohr_coulomb_fit(&lines, &points, units)?,
        FitKind::Shear => shear_fit(&lines, &points, units)?,
    };
    all_finite(&parameters, &quality, comparison.as_ref())?;
    Ok(FitReport {
        kind,
        units,
        parameters,
        quality,
        residual_unit,
        comparison,
        points,
    })
}

/// A fit's parameters, the quality of its main fit and of its comparison fit, and the unit
/// of its residuals: what [`FitReport`] holds of the fit itself.
type Fitted = (
    Vec<FittedParameter>,
    FitQuality,
    Option<FitQuality>,
    &'static str,
);

/// The fit's error `error` with a bad point's index turned into its line of the file
/// (`lines` holds each data row's line), so that the user is told where to look.
fn in_line(lines: &[usize], error: FitError) -> MeasurementError {
    match error {
        FitError::BadPoint {
            index,
            field,
            value,
            allowed,
        } => MeasurementError::Line {
            line: lines.get(index.saturating_sub(1)).copied().unwrap_or(0),
            message: format!("{field} = {value} is out of range: allowed {allowed}"),
        },
        other => MeasurementError::Fit(other),
    }
}

/// The fitted parameter `key`, its estimate with any negative zero made a positive one, so
/// that a zero is printed as 0, never -0.
fn param(
    key: &'static str,
    estimate: Estimate,
    unit: String,
    scenario_field: bool,
) -> FittedParameter {
    FittedParameter {
        key,
        estimate: Estimate {
            value: estimate.value + 0.0,
            std_error: estimate.std_error.map(|e| e + 0.0),
        },
        unit,
        scenario_field,
    }
}

/// The Bevameter fit of `points` (plate width, sinkage, pressure) read from `lines`:
/// kc, kφ and n, in `units`.
fn bevameter_fit(
    lines: &[usize],
    points: &[Vec<f64>],
    units: UnitSystem,
) -> Result<Fitted, MeasurementError> {
    let stress = Dimension::Pressure.unit(units);
    let plates: Vec<PlatePoint> = points
        .iter()
        .map(|p| PlatePoint {
            plate_width: p[0],
            sinkage: p[1],
            pressure: p[2],
        })
        .collect();
    let fit = fit_bevameter(&plates).map_err(|e| in_line(lines, e))?;
    Ok((
        vec![
            param("kc", fit.kc, ModulusUnit::Kc.unit(units).to_owned(), true),
            param(
                "kphi",
                fit.kphi,
                ModulusUnit::Kphi.unit(units).to_owned(),
                true,
            ),
            param("n", fit.n, "-".to_owned(), true),
        ],
        fit.quality,
        None,
        stress,
    ))
}

/// The Mohr-Coulomb fit of `points` (normal pressure, shear strength) read from `lines`:
/// the cohesion and the friction angle, in `units`.
fn mohr_coulomb_fit(
    lines: &[usize],
    points: &[Vec<f64>],
    units: UnitSystem,
) -> Result<Fitted, MeasurementError> {
    let stress = Dimension::Pressure.unit(units);
    let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
    let fit = fit_mohr_coulomb(&pairs).map_err(|e| in_line(lines, e))?;
    Ok((
        vec![
            param("cohesion", fit.cohesion, stress.to_owned(), true),
            param(
                "friction_angle_deg",
                fit.friction_angle_deg,
                "deg".to_owned(),
                true,
            ),
        ],
        fit.quality,
        None,
        stress,
    ))
}

/// The shear fit of `points` (displacement, shear stress) read from `lines`: Bekker's K₁
/// and K₂ with the peak stress, and Janosi's K and maximum stress as the comparison fit.
fn shear_fit(
    lines: &[usize],
    points: &[Vec<f64>],
    units: UnitSystem,
) -> Result<Fitted, MeasurementError> {
    let length = Dimension::Length.unit(units);
    let stress = Dimension::Pressure.unit(units);
    let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
    let fit = fit_shear(&pairs).map_err(|e| in_line(lines, e))?;
    Ok((
        vec![
            param("k1", fit.k1, format!("1/{length}"), true),
            param("k2", fit.k2, "-".to_owned(), true),
            param("shear_modulus_k", fit.janosi_k, length.to_owned(), true),
            param("tau_peak", fit.tau_peak, stress.to_owned(), false),
            param(
                "janosi_tau_max",
                fit.janosi_tau_max,
                stress.to_owned(),
                false,
            ),
        ],
        fit.quality,
        Some(fit.janosi_quality),
        stress,
    ))
}

/// Refuses a fit any of whose printed numbers is not finite: a fit of readings at the ends
/// of f64's range can lose its way even with its data scaled.
fn all_finite(
    parameters: &[FittedParameter],
    quality: &FitQuality,
    comparison: Option<&FitQuality>,
) -> Result<(), MeasurementError> {
    let numbers = parameters
        .iter()
        .flat_map(|p| std::iter::once(p.estimate.value).chain(p.estimate.std_error))
        .chain([quality.r_squared, quality.rms])
        .chain(quality.residuals.iter().copied())
        .chain(comparison.iter().flat_map(|c| [c.r_squared, c.rms]));
    if numbers.clone().any(|v| !v.is_finite()) {
        return Err(MeasurementError::NotFinite);
    }
    Ok(())
}

/// The data rows of a measurement CSV with their line numbers.
type Rows = (Vec<usize>, Vec<Vec<f64>>);

/// The field separator of a measurement CSV whose reader gives none: `;` where the header
/// line has one (a spreadsheet in a locale whose decimal mark is the comma), a tab where it
/// has one, else `,`.
fn sniffed_delimiter(text: &str) -> u8 {
    let header = text
        .trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|line| !line.is_empty() && !line.starts_with('#'))
        .unwrap_or("");
    if header.contains(';') {
        b';'
    } else if header.contains('\t') && !header.contains(',') {
        b'\t'
    } else {
        b','
    }
}

/// The records of `text` (the csv crate: quoted fields, a UTF-8 byte-order mark as Excel
/// writes one, `#` comments and blank lines skipped), each with its line number.
fn records(text: &str, delimiter: u8) -> Result<Vec<(usize, Vec<String>)>, MeasurementError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .delimiter(delimiter)
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| MeasurementError::Line {
            line: e.position().map_or(0, |p| p.line() as usize),
            message: format!("not CSV: {e}"),
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        let fields: Vec<String> = record.iter().map(str::to_owned).collect();
        let blank = fields.iter().all(String::is_empty);
        if !blank && !fields[0].starts_with('#') {
            out.push((line, fields));
        }
    }
    Ok(out)
}

/// The data rows of `text`, a measurement CSV of `kind`, in the order of
/// [`FitKind::columns`] whatever the header's order, each checked to be a reading the fit
/// can take, so that a bad line is named before any fit is tried.
fn read_csv(kind: FitKind, text: &str, delimiter: Option<u8>) -> Result<Rows, MeasurementError> {
    let expected = kind.columns();
    let delimiter = delimiter.unwrap_or_else(|| sniffed_delimiter(text));
    let mut lines = records(text, delimiter)?.into_iter();
    let Some((header_line, names)) = lines.next() else {
        return Err(MeasurementError::Empty(format!(
            "the file is empty: expected a header line `{}` and data lines",
            expected.join(",")
        )));
    };
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let order = column_order(expected, header_line, &names)?;
    let mut numbers = Vec::new();
    let mut line_numbers = Vec::new();
    for (line, fields) in lines {
        if fields.len() != names.len() {
            return Err(MeasurementError::Line {
                line,
                message: format!(
                    "{} fields where the header has {}",
                    fields.len(),
                    names.len()
                ),
            });
        }
        let mut row = Vec::with_capacity(expected.len());
        for (&column, &index) in expected.iter().zip(&order) {
            row.push(reading(kind, column, &fields[index], delimiter, line)?);
        }
        numbers.push(row);
        line_numbers.push(line);
    }
    if numbers.is_empty() {
        return Err(MeasurementError::Empty(
            "the file has a header but no data lines".to_owned(),
        ));
    }
    Ok((line_numbers, numbers))
}

/// Where each of the `expected` columns is in the header `names` (on line `header_line`),
/// refusing a header that names a column twice, lacks one or has one the fit does not
/// read, since any of them would leave a reading in doubt.
fn column_order(
    expected: &[&str],
    header_line: usize,
    names: &[&str],
) -> Result<Vec<usize>, MeasurementError> {
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(MeasurementError::Line {
                line: header_line,
                message: format!("the column `{name}` is given twice: each column once"),
            });
        }
    }
    let mut order = Vec::new();
    for column in expected {
        match names.iter().position(|n| n == column) {
            Some(i) => order.push(i),
            None => {
                return Err(MeasurementError::Line {
                    line: header_line,
                    message: format!(
                        "the header has no column `{column}`: expected the columns {}",
                        expected.join(",")
                    ),
                });
            }
        }
    }
    if let Some(unknown) = names.iter().find(|n| !expected.contains(n)) {
        let hint = bekker_report::suggestion(unknown, expected)
            .map_or_else(String::new, |s| format!("; did you mean {s}?"));
        return Err(MeasurementError::Line {
            line: header_line,
            message: format!("unknown column `{unknown}`{hint}"),
        });
    }
    Ok(order)
}

/// The number in `field`, the `column` of line `line`, refused unless it is finite and in
/// the range a fit of `kind` takes (positive for a Bevameter fit, whose logarithms a zero
/// breaks; else not negative).
fn reading(
    kind: FitKind,
    column: &str,
    field: &str,
    delimiter: u8,
    line: usize,
) -> Result<f64, MeasurementError> {
    // With `;` between fields, a decimal comma is the locale's decimal mark.
    let decimal = if delimiter == b';' && !field.contains('.') {
        field.replace(',', ".")
    } else {
        field.to_owned()
    };
    let value: f64 = decimal.parse().map_err(|_| MeasurementError::Line {
        line,
        message: format!("{column} = {field:?} is not a number"),
    })?;
    if !value.is_finite() {
        return Err(MeasurementError::Line {
            line,
            message: format!("{column} = {field} is out of range: allowed a finite number"),
        });
    }
    let positive = kind == FitKind::Bevameter;
    if (positive && value <= 0.0) || value < 0.0 {
        return Err(MeasurementError::Line {
            line,
            message: if positive {
                format!(
                    "{column} = {field} is out of range: allowed (0, inf) (a zero reading cannot be fitted in logarithms; drop the line)"
                )
            } else {
                format!("{column} = {field} is out of range: allowed [0, inf)")
            },
        });
    }
    Ok(value)
}

/// An estimate's value (7 significant digits) and standard error (3, or `-` where the fit
/// has none), as the text table and the TOML fragment write them.
fn value_text(estimate: &Estimate) -> (String, String) {
    (
        format_significant(estimate.value, 7),
        estimate
            .std_error
            .map_or_else(|| "-".to_owned(), |e| format_significant(e, 3)),
    )
}

impl FitReport {
    /// The fit's title, as a table and a chart head it.
    pub fn title(&self) -> &'static str {
        match self.kind {
            FitKind::Bevameter => "Bevameter fit: p = (kc/b + kphi) z^n",
            FitKind::MohrCoulomb => "Mohr-Coulomb fit: tau = c + p tan(phi)",
            FitKind::Shear => "Shear fit: Bekker's curve (K1, K2) and Janosi's (K)",
        }
    }

    /// The fit as a text table: parameters with standard errors and units, R², RMS, notes.
    pub fn render_text(&self) -> String {
        let mut out = format!(
            "{} ({} units, {} points)\n\n",
            self.title(),
            self.units.as_str(),
            self.points.len()
        );
        let _ = writeln!(
            out,
            "{:<20}{:>16}  {:>12}  unit",
            "parameter", "value", "std error"
        );
        for p in &self.parameters {
            let (value, error) = value_text(&p.estimate);
            // Two spaces always part the columns, whatever the numbers' widths.
            let _ = writeln!(out, "{:<20}{value:>16}  {error:>12}  {}", p.key, p.unit);
        }
        let _ = writeln!(
            out,
            "\nR^2 = {}, RMS of residuals = {} {}",
            format_significant(self.quality.r_squared, 8),
            format_significant(self.quality.rms, 4),
            self.residual_unit
        );
        if let Some(janosi) = &self.comparison {
            let _ = writeln!(
                out,
                "Janosi's curve for comparison: R^2 = {}, RMS = {} {}",
                format_significant(janosi.r_squared, 8),
                format_significant(janosi.rms, 4),
                self.residual_unit
            );
            if janosi.r_squared < 0.9 {
                let _ = writeln!(
                    out,
                    "Note: Janosi's curve rises monotonically and cannot follow a peak that falls off; its K is only indicative here."
                );
            }
        }
        for note in &self.quality.notes {
            let _ = writeln!(out, "Note: {note}");
        }
        for p in self.parameters.iter().filter(|p| p.scenario_field) {
            if let Some(reason) = self.ill_determined(p) {
                let _ = writeln!(
                    out,
                    "Note: {} is ill-determined ({reason}): --format toml leaves it out.",
                    p.key
                );
            }
        }
        out
    }

    /// Why a scenario field of the fit is too poorly determined to be used, if it is: a
    /// standard error above half its value, or Janosi's K when Janosi's curve explains less
    /// than 90 % of the data's variance (the table's own warning).
    fn ill_determined(&self, parameter: &FittedParameter) -> Option<String> {
        if parameter.key == "shear_modulus_k"
            && let Some(janosi) = &self.comparison
            && !janosi.converged
        {
            return Some(
                "Janosi's curve did not converge in 500 iterations (its cost still fell)"
                    .to_owned(),
            );
        }
        if parameter.key == "shear_modulus_k"
            && let Some(janosi) = &self.comparison
            && janosi.r_squared < 0.9
        {
            return Some(format!(
                "Janosi's curve explains the data with R^2 = {} only (< 0.9)",
                format_significant(janosi.r_squared, 3)
            ));
        }
        let estimate = parameter.estimate;
        let share = |e: f64| 100.0 * e / estimate.value.abs();
        match estimate.std_error {
            Some(e) if e > 0.0 && estimate.value == 0.0 => Some(format!(
                "it is 0 within a standard error of {}",
                format_significant(e, 3)
            )),
            Some(e) if e > 0.5 * estimate.value.abs() && share(e).is_finite() => Some(format!(
                "its standard error {} is {} % of the value (> 50 %)",
                format_significant(e, 3),
                format_significant(share(e), 3)
            )),
            Some(e) if e > 0.5 * estimate.value.abs() => Some(format!(
                "its standard error {} dwarfs the value",
                format_significant(e, 3)
            )),
            _ => None,
        }
    }

    /// The scenario fields of the fit as a ready `[soil]` TOML fragment, in the file's units,
    /// with the standard errors and the fit's quality in comments. A field the data determine
    /// too poorly (see the table's notes) is written commented out, with the reason, so that
    /// pasting the fragment never puts a meaningless value into a scenario.
    pub fn render_toml(&self) -> String {
        let mut out = format!(
            "# {} (units = \"{}\"): R^2 = {}, RMS = {} {}\n[soil]\n",
            self.title(),
            self.units.as_str(),
            format_significant(self.quality.r_squared, 8),
            format_significant(self.quality.rms, 4),
            self.residual_unit
        );
        for p in self.parameters.iter().filter(|p| p.scenario_field) {
            let (_, error) = value_text(&p.estimate);
            match self.ill_determined(p) {
                None => {
                    let _ = writeln!(
                        out,
                        "{} = {:?}    # {}, std error {error}",
                        p.key, p.estimate.value, p.unit
                    );
                }
                Some(reason) => {
                    let _ = writeln!(
                        out,
                        "# {} = {:?}    # {}, std error {error}: left out, ill-determined: {reason}",
                        p.key, p.estimate.value, p.unit
                    );
                }
            }
        }
        out.push_str(&self.uncertainty_toml());
        out
    }

    /// The `[uncertainty]` fragment of the fit, for `bdtm risk`: each well-determined
    /// scenario field with a standard error as a normal distribution with that standard
    /// deviation around the fitted value, and the correlations of their estimates from the
    /// fit's covariance. Empty when no field has a standard error.
    fn uncertainty_toml(&self) -> String {
        let uncertain: Vec<&FittedParameter> = self
            .parameters
            .iter()
            .filter(|p| p.scenario_field && self.ill_determined(p).is_none())
            .filter(|p| {
                p.estimate
                    .std_error
                    .is_some_and(|e| e > 0.0 && e.is_finite())
            })
            .collect();
        if uncertain.is_empty() {
            return String::new();
        }
        let mut out = String::from(
            // The comment follows the table's head, so that a fragment cut at `[uncertainty]`
            // (the README's recipe) leaves no stray line under `[soil]`.
            "\n[uncertainty]\n# The fit's standard errors as distributions around the values above (for bdtm risk).\n",
        );
        for p in &uncertain {
            let sd = p.estimate.std_error.unwrap_or(0.0);
            let _ = writeln!(
                out,
                "\"soil.{}\" = {{ dist = \"normal\", sd = {sd:?} }}    # {}",
                p.key, p.unit
            );
        }
        let included = |key: &str| uncertain.iter().any(|p| p.key == key);
        let pairs: Vec<String> = self
            .quality
            .correlations
            .iter()
            .filter(|(a, b, _)| included(a) && included(b))
            .map(|(a, b, rho)| format!("[\"soil.{a}\", \"soil.{b}\", {rho:?}]"))
            .collect();
        if !pairs.is_empty() {
            let _ = writeln!(
                out,
                "# The correlations of the estimates, from the fit's covariance.\ncorrelation-{} = [{}]",
                self.kind.name(),
                pairs.join(", ")
            );
        }
        out
    }
}

/// The fit as JSON: the scenario fields under their scenario names, then `std_errors`,
/// `units` (of each parameter), `r_squared`, `rms`, `unit_system` and `notes`.
///
/// ```
/// use bekker_files::{FitKind, fit_measurements};
/// use bekker_report::UnitSystem;
/// let csv = "normal_pressure,shear_strength\n1,0.777\n2,1.355\n4,2.509\n";
/// let fit = fit_measurements(FitKind::MohrCoulomb, csv, UnitSystem::Imperial)?;
/// let json = serde_json::to_value(&fit)?;
/// assert_eq!(json["units"]["cohesion"], "psi");
/// assert_eq!(json["unit_system"], "imperial");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl Serialize for FitReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        FitJson {
            values: Keyed(&self.parameters, Column::Value),
            std_errors: Keyed(&self.parameters, Column::StdError),
            units: Keyed(&self.parameters, Column::Unit),
            r_squared: self.quality.r_squared,
            rms: self.quality.rms,
            unit_system: self.units.as_str(),
            notes: &self.quality.notes,
        }
        .serialize(serializer)
    }
}

/// The shape of a fit's JSON.
#[derive(serde::Serialize)]
struct FitJson<'a> {
    #[serde(flatten)]
    values: Keyed<'a>,
    std_errors: Keyed<'a>,
    units: Keyed<'a>,
    r_squared: f64,
    rms: f64,
    unit_system: &'static str,
    notes: &'a [String],
}

/// What [`Keyed`] gives of each parameter.
#[derive(Clone, Copy)]
enum Column {
    Value,
    StdError,
    Unit,
}

/// One column of every parameter, keyed by the parameter's key.
struct Keyed<'a>(&'a [FittedParameter], Column);

impl Serialize for Keyed<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for p in self.0 {
            match self.1 {
                Column::Value => map.serialize_entry(p.key, &p.estimate.value)?,
                Column::StdError => map.serialize_entry(p.key, &p.estimate.std_error)?,
                Column::Unit => map.serialize_entry(p.key, &p.unit)?,
            }
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fragment cut at its `[uncertainty]` head (the README's fit → risk recipe puts what
    /// comes before it under `[soil]`) leaves only the values and the fit's header there:
    /// the uncertainty table's comment once came before its head.
    #[test]
    fn a_fragments_soil_part_holds_no_comment_of_its_uncertainty() {
        let csv = "normal_pressure,shear_strength\n1,0.777\n2,1.355\n4,2.509\n8,4.66\n";
        let fit = fit_measurements(FitKind::MohrCoulomb, csv, UnitSystem::Imperial).unwrap();
        let toml = fit.render_toml();
        let (soil, uncertainty) = toml.split_once("[uncertainty]").unwrap();
        assert!(!soil.contains("distributions"), "{soil}");
        assert!(uncertainty.contains("distributions around the values above"));
    }
}
