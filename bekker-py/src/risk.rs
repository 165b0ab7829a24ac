//! `risk`: the Monte Carlo of `bdtm risk` over a scenario's `[uncertainty]` table, and its
//! design grid (`bdtm/src/cli/risk.rs`), computed with the GIL released.

use std::sync::atomic::AtomicU64;

use bekker_study::{Axis, Risk, RiskError, RiskOptions, SweepError};
use pyo3::prelude::*;

use crate::error::{Failure, Result, json_text, raise};
use crate::pools::pool;
use crate::scenario::Scenario;

/// A risk analysis's error, named by the argument or the `[uncertainty]` entry it is about
/// (the calculator's fields, `bdtm/src/cli/serve/api.rs`).
pub(crate) fn risk_failure(error: &RiskError) -> Failure {
    match error {
        RiskError::Entry { entry, .. } => {
            Failure::input(error.to_string(), format!("uncertainty.\"{entry}\""))
        }
        RiskError::Correlation { .. } => {
            Failure::input(error.to_string(), "uncertainty.correlation")
        }
        RiskError::Option { option, .. } => Failure::input(error.to_string(), option.to_string()),
        RiskError::Axes(error) => axis_failure(error),
        RiskError::Axis { axis, message } => {
            Failure::input(format!("vary[{axis:?}]: {message}"), "vary")
        }
        RiskError::GridTooLarge { .. } => Failure::input(error.to_string(), "vary"),
        other => Failure::input(other.to_string(), "uncertainty"),
    }
}

/// A design axis's error, the axis named by its key in `vary`.
fn axis_failure(error: &SweepError) -> Failure {
    match error {
        SweepError::Spec { spec, message } => {
            let path = spec.split_once('=').map_or(spec.as_str(), |(path, _)| path);
            Failure::input(format!("vary[{path:?}]: {message}"), "vary")
        }
        other => Failure::input(other.to_string(), "vary"),
    }
}

/// The axes of `vary`, each (PATH, START, END, COUNT) as `bdtm risk --vary
/// PATH=START..END:COUNT` reads it (`Axis::parse`, so that every check and message is the
/// command's). A number's `Display` is the shortest decimal that reads back as the same
/// number, so the axis holds exactly the values given.
fn axes(vary: &[(String, f64, f64, i64)]) -> Result<Vec<Axis>> {
    vary.iter()
        .map(|(path, start, end, count)| {
            Axis::parse(&format!("{path}={start}..{end}:{count}")).map_err(|e| axis_failure(&e))
        })
        .collect()
}

/// The analysis's options as `bdtm risk` sets them from its arguments.
#[derive(Debug, Clone, Copy)]
struct Run {
    samples: u64,
    seed: u64,
    sobol: bool,
}

/// Runs the analysis: the JSON of `bdtm risk --format json`, of one analysis or (with axes)
/// of its design grid.
fn analyse(
    scenario: &Scenario,
    run: Run,
    threads: Option<usize>,
    vary: &[(String, f64, f64, i64)],
) -> Result<String> {
    let pool = pool(threads)?;
    let axes = axes(vary)?;
    let risk = Risk::new(scenario.scenario.clone(), &scenario.uncertainty)
        .map_err(|e| risk_failure(&e))?;
    let options = RiskOptions {
        samples: run.samples,
        seed: run.seed,
        sobol: run.sobol,
        target_width: None,
        max_redraws: None,
    };
    if axes.is_empty() {
        let report = risk
            .run(&options, pool.as_deref())
            .map_err(|e| risk_failure(&e))?;
        json_text(&report)
    } else {
        let grid = risk
            .run_grid(&axes, &options, pool.as_deref(), &AtomicU64::new(0))
            .map_err(|e| risk_failure(&e))?;
        json_text(&grid)
    }
}

/// The Monte Carlo analysis of the scenario's `[uncertainty]` table as `bdtm risk FILE
/// --samples N --seed S --format json` prints it (with `sobol=False`, `--no-sobol`; with
/// `vary`, `--vary PATH=START..END:COUNT` for each axis, the last fastest). The GIL is
/// released while it computes; `threads` workers (None: rayon's global pool; 0: every core).
#[pyfunction]
#[pyo3(signature = (scenario, samples, seed, threads, vary, sobol))]
pub fn risk(
    py: Python<'_>,
    scenario: &Scenario,
    samples: u64,
    seed: u64,
    threads: Option<usize>,
    vary: Vec<(String, f64, f64, i64)>,
    sobol: bool,
) -> PyResult<String> {
    let run = Run {
        samples,
        seed,
        sobol,
    };
    let result = py.detach(|| analyse(scenario, run, threads, &vary));
    raise(py, result)
}
