//! # bekker-py
//!
//! One job: the compiled module `bekker._bekker` of the Python package `bekker`, a thin pyo3
//! layer over the bekker crates. It computes nothing of its own: each function calls the
//! library the `bdtm` command calls for the same question, in the same way (the command's
//! modules in `bdtm/src/cli/` are the reference), and hands Python the text the command
//! prints (JSON, a table, SVG), which the pure-Python package (`python/bekker/__init__.py`)
//! parses and wraps; `evaluate`, which no command has, hands it NumPy arrays of the rows
//! `bekker-study` computes over its arrays.
//!
//! - [`scenario`]: `Scenario`, a scenario file read by `bekker-files` (TOML or JSON, imperial
//!   or SI), written back as TOML or JSON.
//! - [`report`]: `run`, the report of `bdtm run` (`bekker-report`), in its four renderings.
//! - [`evaluate`]: `evaluate`, the closed-form rows of one vehicle over NumPy arrays
//!   broadcast together (`bekker-study`'s columns on the batch kernel), with the GIL
//!   released.
//! - [`scalars`]: `evaluate_scalars`, `evaluate` where every input is one value: the dicts
//!   walked in Rust, no JSON made in Python (a call of microseconds).
//! - [`risk`]: `risk`, the Monte Carlo of `bdtm risk` (`bekker-study`), with its design grid,
//!   computed with the GIL released.
//! - [`maps`]: `risk_cells`, `check_cells`, `cell_seed` and `catalogue_soil`, the risk
//!   analyses of a mobility map's cells over NumPy arrays (`bekker-study`), with the GIL
//!   released.
//! - [`fit`]: `fit`, the soil fits of `bdtm fit` over columns of numbers.
//! - [`catalogue`]: `soils` (`bdtm soils --format json`) and `chart` (`bdtm chart`'s SVG).
//!
//! ## Units
//! Every number is in the unit system of its scenario or measurements, as the command reads
//! and prints it: imperial (in, lb, psi, deg) or SI (m, N, Pa, deg); nothing is converted
//! here.
//!
//! ## Invariants
//! No Rust panic and no Rust error reaches Python as anything but an exception of the
//! package: `bekker.InputError` (a `ValueError` with the field it is about) for bad input,
//! `bekker.FileError` (an `OSError`) for a file that cannot be read ([`error`]). Its code is
//! tested from Python (`bekker-py/tests/`, run by `cargo xtask python-test`) against the
//! `bdtm` command's output.

use pyo3::prelude::*;

pub mod catalogue;
pub mod error;
pub mod evaluate;
pub mod fit;
pub mod maps;
pub mod pools;
pub mod report;
pub mod risk;
pub mod scalars;
pub mod scenario;
pub mod spare;

/// The module `bekker._bekker`: the classes and functions the package wraps. It needs the
/// GIL: an interpreter without one (a free-threaded build, which pyo3 builds for without
/// abi3) turns it back on to import the module, as `spare.rs`' count of references, among
/// others, counts on it.
#[pymodule(gil_used = true)]
fn _bekker(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<scenario::Scenario>()?;
    module.add_class::<report::Report>()?;
    module.add_function(wrap_pyfunction!(report::run, module)?)?;
    module.add_function(wrap_pyfunction!(risk::risk, module)?)?;
    module.add_function(wrap_pyfunction!(evaluate::evaluate, module)?)?;
    module.add_function(wrap_pyfunction!(scalars::evaluate_scalars, module)?)?;
    module.add_function(wrap_pyfunction!(maps::risk_cells, module)?)?;
    module.add_function(wrap_pyfunction!(maps::check_cells, module)?)?;
    module.add_function(wrap_pyfunction!(maps::cell_seed, module)?)?;
    module.add_function(wrap_pyfunction!(maps::catalogue_soil, module)?)?;
    module.add_function(wrap_pyfunction!(fit::fit, module)?)?;
    module.add_function(wrap_pyfunction!(catalogue::soils, module)?)?;
    module.add_function(wrap_pyfunction!(catalogue::chart, module)?)?;
    Ok(())
}
