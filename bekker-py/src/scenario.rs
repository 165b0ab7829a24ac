//! `bekker.Scenario`: a scenario file read by `bekker-files`, as `bdtm run` reads it.

use std::path::{Path, PathBuf};

use bekker_files::{FileFormat, parse_scenario_and_uncertainty, scenario_toml, scenario_tree};
use bekker_report::Uncertainty;
use pyo3::prelude::*;
use serde_json::Value;

use crate::error::{Failure, Result, json_text, raise};

/// The largest scenario file read, in bytes: 16 MiB, the bound of `bdtm`'s inputs
/// (`bdtm/src/cli/output.rs`).
const MAX_INPUT_BYTES: u64 = 16 << 20;

/// A checked scenario: one soil, one operating point, any number of vehicles, and its
/// `[uncertainty]` table (empty when the file has none).
///
/// Read with `Scenario.from_file(path)`, `Scenario.from_toml(text)` or
/// `Scenario.from_json(text)`: the reader of `bdtm run` (bekker-files), so a file is
/// refused here exactly when `bdtm run` refuses it, with the same message, raised as
/// `bekker.InputError` whose `field` is the key (`vehicle[0].width`). Numbers are in the
/// file's unit system (`units`: "imperial" in, lb, psi, deg; or "si" m, N, Pa, deg) and every
/// one is range-checked before it is converted.
#[pyclass(frozen, module = "bekker._bekker")]
pub struct Scenario {
    /// The model's scenario (in the model's internal units).
    pub(crate) scenario: bekker_report::Scenario,
    /// The `[uncertainty]` table.
    pub(crate) uncertainty: Uncertainty,
    /// The file's tree as written, for writing it back.
    tree: Value,
}

impl Scenario {
    /// Reads `text` in `format`: the checked scenario and the tree it was read from.
    pub fn parse(text: &str, format: FileFormat) -> Result<Scenario> {
        let scenario_failure =
            |e: bekker_files::ScenarioError| Failure::input(e.to_string(), e.path());
        let (scenario, uncertainty) =
            parse_scenario_and_uncertainty(text, format).map_err(scenario_failure)?;
        let tree = scenario_tree(text, format).map_err(scenario_failure)?;
        Ok(Scenario {
            scenario,
            uncertainty,
            tree,
        })
    }

    /// Reads the file at `path` as `bdtm run` does: `.json` is JSON, anything else TOML.
    pub fn read(path: &Path) -> Result<Scenario> {
        use std::io::Read as _;
        let shown = path.display();
        // At most one byte past the bound (a FIFO has no length to ask for first).
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|file| file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
            .map_err(|e| Failure::File(format!("cannot read {shown}: {e}")))?;
        if bytes.len() as u64 > MAX_INPUT_BYTES {
            return Err(Failure::input(
                format!(
                    "larger than {} MiB, the most an input file may hold",
                    MAX_INPUT_BYTES >> 20
                ),
                "(file)",
            ));
        }
        let text = String::from_utf8(bytes).map_err(|_| {
            Failure::input("not UTF-8 text, so not a TOML or JSON scenario", "(file)")
        })?;
        Scenario::parse(&text, FileFormat::from_file_name(&path.to_string_lossy()))
    }
}

#[pymethods]
impl Scenario {
    /// Reads the scenario file at `path` (a str or os.PathLike): JSON when its name ends in
    /// `.json`, TOML otherwise. Raises `bekker.FileError` when the file cannot be read and
    /// `bekker.InputError` when `bdtm run` would refuse it (the same message).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
        raise(py, Scenario::read(&path))
    }

    /// Reads a scenario from the text of a TOML file. Raises `bekker.InputError` when
    /// `bdtm run` would refuse the file.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Scenario> {
        raise(py, Scenario::parse(text, FileFormat::Toml))
    }

    /// Reads a scenario from the text of a JSON file (the TOML file's structure, `"vehicle"`
    /// an array of objects). Raises `bekker.InputError` when `bdtm run` would refuse it.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Scenario> {
        raise(py, Scenario::parse(text, FileFormat::Json))
    }

    /// The scenario as the text of a TOML file, in its own unit system, each number followed
    /// by a comment naming its unit (as the calculator's download writes it); reading it back
    /// gives the same scenario.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        raise(
            py,
            scenario_toml(&self.tree).map_err(|e| Failure::input(e.to_string(), e.path())),
        )
    }

    /// The scenario as the text of a JSON file, in its own unit system.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        raise(py, json_text(&self.tree))
    }

    /// The unit system of the scenario's numbers: "imperial" (in, lb, psi, deg) or "si" (m,
    /// N, Pa, deg).
    #[getter]
    fn units(&self) -> &'static str {
        self.scenario.units.as_str()
    }

    /// The names of the scenario's vehicles, in the file's order.
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.scenario
            .vehicles
            .iter()
            .map(|v| v.name().to_owned())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(units={:?}, vehicles={:?})",
            self.units(),
            self.vehicles()
        )
    }
}
