//! `fit`: soil parameters fitted to measured points, as `bdtm fit KIND FILE --format json`
//! fits the same points written as a CSV file (`bdtm/src/cli/fit.rs`).

use std::fmt::Write as _;

use bekker_files::{FitKind, MeasurementError, fit_measurements};
use bekker_report::UnitSystem;
use pyo3::prelude::*;

use crate::error::{Failure, Result, json_text, raise};

/// The unit system a `units` argument names.
pub fn unit_system(units: &str) -> Result<UnitSystem> {
    match units {
        "si" => Ok(UnitSystem::Si),
        "imperial" => Ok(UnitSystem::Imperial),
        other => Err(Failure::input(
            format!("units = {other:?} is out of range: allowed \"si\" or \"imperial\""),
            "units",
        )),
    }
}

/// The kind a `kind` argument names (`bdtm fit`'s names).
fn fit_kind(kind: &str) -> Result<FitKind> {
    FitKind::ALL
        .into_iter()
        .find(|k| k.name() == kind)
        .ok_or_else(|| {
            let names: Vec<&str> = FitKind::ALL.iter().map(|k| k.name()).collect();
            Failure::input(
                format!(
                    "kind = {kind:?} is out of range: allowed {}",
                    names.join(", ")
                ),
                "kind",
            )
        })
}

/// The CSV text `bdtm fit` reads for these points: the kind's header, then a line a point.
/// A number's `Display` is the shortest decimal that reads back as the same number (NaN and
/// infinities as `NaN` and `inf`, which the reader refuses by name), so the fit sees exactly
/// the numbers given.
fn csv_text(kind: FitKind, columns: &[Vec<f64>], names: &[String]) -> Result<String> {
    let count = columns.first().map_or(0, Vec::len);
    for (column, name) in columns.iter().zip(names) {
        if column.len() != count {
            return Err(Failure::input(
                format!(
                    "{name} has {} values where {} has {count}: give one of each per measured point",
                    column.len(),
                    names[0]
                ),
                name.as_str(),
            ));
        }
    }
    if count == 0 {
        return Err(Failure::input(
            format!("{} is empty: give the measured points", names[0]),
            names[0].as_str(),
        ));
    }
    let mut text = kind.columns().join(",");
    text.push('\n');
    for point in 0..count {
        let line: Vec<String> = columns.iter().map(|c| c[point].to_string()).collect();
        let _ = writeln!(text, "{}", line.join(","));
    }
    Ok(text)
}

/// A fit's error in the arguments' words: a point's value is named by its argument and
/// index (`sinkage[3]`), since the reader's line `k` is the point `k - 2` (after the header).
fn fit_failure(kind: FitKind, error: MeasurementError, names: &[String]) -> Failure {
    match error {
        MeasurementError::Line { line, message } => {
            let point = line.saturating_sub(2);
            let named = kind
                .columns()
                .iter()
                .zip(names)
                .find(|(column, _)| message.starts_with(&format!("{column} ")));
            match named {
                Some((column, name)) => {
                    let field = format!("{name}[{point}]");
                    let message = format!("{field}{}", &message[column.len()..]);
                    Failure::input(message, field)
                }
                None => Failure::input(format!("point {point}: {message}"), "(points)"),
            }
        }
        other => Failure::input(other.to_string(), "(points)"),
    }
}

/// Fits the points given as `columns` (in the order of the kind's CSV columns:
/// bevameter `plate_width, sinkage, pressure`; mohr-coulomb `normal_pressure,
/// shear_strength`; shear `displacement, shear_stress`), named in messages by `names`, in
/// `units` ("si" or "imperial"): the JSON of `bdtm fit KIND FILE --units UNITS --format
/// json` for a file of the same points.
#[pyfunction]
pub fn fit(
    py: Python<'_>,
    kind: &str,
    columns: Vec<Vec<f64>>,
    names: Vec<String>,
    units: &str,
) -> PyResult<String> {
    let result = (|| {
        let kind = fit_kind(kind)?;
        let units = unit_system(units)?;
        if columns.len() != kind.columns().len() || names.len() != columns.len() {
            return Err(Failure::input(
                format!(
                    "a {} fit takes the columns {}",
                    kind.name(),
                    kind.columns().join(", ")
                ),
                "columns",
            ));
        }
        let text = csv_text(kind, &columns, &names)?;
        let report =
            fit_measurements(kind, &text, units).map_err(|e| fit_failure(kind, e, &names))?;
        json_text(&report)
    })();
    raise(py, result)
}
