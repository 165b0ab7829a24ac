//! Many risk analyses of one scenario, one a cell of a map: each cell with its own values of
//! some inputs (the means of the uncertain ones), its own spread of some uncertain inputs and
//! its own seed, derived from the map's seed and the cell's index in the whole map
//! ([`cell_seed`]), so that a cell's numbers do not depend on how the map is cut into parts.
//!
//! A cell's result is, to the bit, `Risk::new(cell's scenario, cell's uncertainty)?.run(..)`
//! with `sobol: false` and the cell's seed: it is that run, less the summaries a map does not
//! read (`Risk::run_cell`). What is the same for every cell
//! (the PATHs, the template of the `[uncertainty]` table, the checks of both against the
//! scenario) is done once; a cell only sets its values through [`bekker_report::inputs`]
//! (by [`super::scenario_at`]) and its spreads in a copy of the template.

use bekker_report::inputs::SweepPath;
use bekker_report::{Distribution, Scenario, Spread, Uncertain, Uncertainty};
use rand::{RngCore, SeedableRng};
use rand_xoshiro::SplitMix64;
use rayon::prelude::*;
use thiserror::Error;

use super::{Risk, RiskError, RiskOptions, VehicleRisk, fixed_ends, scenario_at};

/// The seed of the cell whose index in the whole map is `index` (row-major: `iy · nx + ix`),
/// for a map of seed `seed`: SplitMix64's output for the seed plus SplitMix64's output for
/// the index. Mixing the index first keeps two maps' cells apart (a seed one greater is not
/// the next cell's), and the risk run mixes its seed again before it seeds its samples.
///
/// ```
/// use bekker_study::cell_seed;
/// assert_ne!(cell_seed(0, 0), cell_seed(0, 1));
/// assert_ne!(cell_seed(1, 0), cell_seed(0, 1));
/// assert_eq!(cell_seed(7, 12), cell_seed(7, 12));
/// ```
pub fn cell_seed(seed: u64, index: u64) -> u64 {
    let mix = |x: u64| SplitMix64::seed_from_u64(x).next_u64();
    mix(seed.wrapping_add(mix(index)))
}

/// How a cell's spread of an uncertain input is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellSpread {
    /// A standard deviation, in the input's unit (a normal input where the scenario has no
    /// entry for it).
    Sd,
    /// A coefficient of variation (a lognormal input where the scenario has no entry for it).
    Cv,
}

/// The cells of a map: the values they set and the spreads they give, one number a cell
/// each, in the scenario's units. A NaN among a cell's numbers makes it a cell without data.
#[derive(Debug, Clone)]
pub struct Cells<'a> {
    /// The inputs the cells set, each a PATH (`soil.kc`, `operating.slope_deg`) with its
    /// values.
    pub values: Vec<(&'a str, &'a [f64])>,
    /// The uncertain inputs whose spread the cells give, each with its values. An input the
    /// scenario's `[uncertainty]` table has keeps its distribution's kind (normal or
    /// lognormal) with the cell's spread; one it has not becomes normal (with an sd) or
    /// lognormal (with a cv) around the cell's value.
    pub spreads: Vec<(&'a str, CellSpread, &'a [f64])>,
    /// Each cell's index in the whole map, from which its seed comes ([`cell_seed`]).
    pub indices: &'a [u64],
}

/// What became of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellStatus {
    /// Analysed.
    Analysed,
    /// A NaN among its values or spreads: no analysis.
    NoData,
    /// Its values or spreads are out of range: refused before any sample is drawn, so
    /// [`check_cells`] finds it without running it.
    Refused,
    /// Its values and spreads are in range, but its samples could not be drawn (the joint
    /// distribution leaves the allowed ranges so often that a sample's redraws ran out,
    /// [`RiskError::Support`]): known only by running it.
    Failed,
}

/// The cells' results: per output of [`CellResults::OUTPUTS`], vehicle-major (vehicle v's
/// value at cell c is `outputs[k][v * cells + c]`), NaN where a cell has no analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResults {
    /// The vehicles, in the scenario's order.
    pub vehicles: Vec<String>,
    /// The number of cells.
    pub cells: usize,
    /// The outputs, in the order of [`CellResults::OUTPUTS`].
    pub outputs: [Vec<f64>; 7],
    /// What became of each cell.
    pub status: Vec<CellStatus>,
    /// The first refused cell (by position in the cells given) and why.
    pub first_refusal: Option<(usize, String)>,
    /// The first cell whose samples could not be drawn ([`CellStatus::Failed`]) and why.
    pub first_failure: Option<(usize, String)>,
}

impl CellResults {
    /// The outputs' names: P(GO), its 95 % Wilson interval, the 5, 50 and 95 % quantiles of
    /// DP/W and P(CI > VCI1) (NaN for a vehicle without WES data).
    pub const OUTPUTS: [&'static str; 7] = [
        "p_go",
        "p_go_low",
        "p_go_high",
        "dp_per_weight_q05",
        "dp_per_weight_q50",
        "dp_per_weight_q95",
        "p_vci1",
    ];

    /// The refused cells.
    pub fn refused(&self) -> usize {
        self.status
            .iter()
            .filter(|s| **s == CellStatus::Refused)
            .count()
    }
}

/// Why the cells of a map cannot be analysed at all (a cell's own trouble is its refusal).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CellsError {
    /// An input's values are not one a cell.
    #[error("{input}: {len} values for {cells} cells: give one a cell")]
    Length {
        /// The input's PATH (with `_sd` or `_cv` for a spread).
        input: String,
        /// Its values.
        len: usize,
        /// The cells.
        cells: usize,
    },
    /// An input cannot be set or spread per cell.
    #[error("{input}: {message}")]
    Input {
        /// The input's PATH (with `_sd` or `_cv` for a spread).
        input: String,
        /// What is wrong.
        message: String,
    },
    /// The analysis cannot be set up for any cell (an option, the correlations, no
    /// uncertain input).
    #[error(transparent)]
    Risk(#[from] RiskError),
}

/// The risk analysis of every cell of `cells` over `scenario` and `uncertainty` (its
/// `[uncertainty]` table), `samples` samples a cell without Sobol indices, cell c's seed
/// `cell_seed(seed, cells.indices[c])`. The cells run in parallel on `pool` (the current
/// rayon pool where None), each on one thread: a one-thread pool runs them all on its one.
pub fn risk_cells(
    scenario: &Scenario,
    uncertainty: &Uncertainty,
    cells: &Cells<'_>,
    (samples, seed): (u64, u64),
    pool: Option<&rayon::ThreadPool>,
) -> Result<CellResults, CellsError> {
    let plan = Plan::new(scenario, uncertainty, cells, samples)?;
    let n = cells.indices.len();
    let run = || {
        (0..n)
            .into_par_iter()
            .map(|c| plan.cell(cells, c, seed))
            .collect::<Vec<_>>()
    };
    let outcomes = match pool {
        Some(pool) => pool.install(run),
        None => run(),
    };
    let vehicles: Vec<String> = scenario
        .vehicles
        .iter()
        .map(|v| v.name().to_owned())
        .collect();
    let mut results = CellResults {
        outputs: std::array::from_fn(|_| vec![f64::NAN; vehicles.len() * n]),
        vehicles,
        cells: n,
        status: Vec::with_capacity(n),
        first_refusal: None,
        first_failure: None,
    };
    for (c, outcome) in outcomes.into_iter().enumerate() {
        let status = match outcome {
            Outcome::Analysed(risks) => {
                for (v, risk) in risks.iter().enumerate() {
                    for (output, value) in results.outputs.iter_mut().zip(outputs(risk)) {
                        output[v * n + c] = value;
                    }
                }
                CellStatus::Analysed
            }
            Outcome::NoData => CellStatus::NoData,
            Outcome::Refused(message) => {
                results.first_refusal.get_or_insert((c, message));
                CellStatus::Refused
            }
            Outcome::Failed(message) => {
                results.first_failure.get_or_insert((c, message));
                CellStatus::Failed
            }
        };
        results.status.push(status);
    }
    Ok(results)
}

/// A vehicle's outputs in the order of [`CellResults::OUTPUTS`].
fn outputs(v: &VehicleRisk) -> [f64; 7] {
    let q = v.dp_per_weight.map_or([f64::NAN; 5], |q| q.0);
    [
        v.p_go,
        v.p_go_interval[0],
        v.p_go_interval[1],
        q[0],
        q[2],
        q[4],
        v.p_vci1.unwrap_or(f64::NAN),
    ]
}

/// One cell's analysis: each vehicle's risk, no data, why it was refused (its values), or
/// why its run failed (its samples).
enum Outcome {
    Analysed(Vec<VehicleRisk>),
    NoData,
    Refused(String),
    Failed(String),
}

/// What [`check_cells`] found: each cell's status before any sample is drawn
/// ([`CellStatus::Analysed`] for a cell in range, which its run may still find
/// [`CellStatus::Failed`]) and the first refused cell with why, as [`risk_cells`] gives them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellCheck {
    /// Each cell's status: analysed (in range), no data or refused.
    pub status: Vec<CellStatus>,
    /// The first refused cell (by position in the cells given) and why.
    pub first_refusal: Option<(usize, String)>,
}

impl CellCheck {
    /// The cells of `status`.
    pub fn count(&self, status: CellStatus) -> usize {
        self.status.iter().filter(|s| **s == status).count()
    }
}

/// The cells [`risk_cells`] would refuse for their values and those without data, found
/// without drawing a sample: the same plan and, per cell, the same test for no data, the
/// same scenario and uncertainty and the same `Risk::new`, so that a cell is refused here
/// exactly when it is refused there, with the same message. A map computed by parts (a Dask
/// array's chunks) runs this first to count its refusals before any part runs.
pub fn check_cells(
    scenario: &Scenario,
    uncertainty: &Uncertainty,
    cells: &Cells<'_>,
    samples: u64,
) -> Result<CellCheck, CellsError> {
    let plan = Plan::new(scenario, uncertainty, cells, samples)?;
    let mut check = CellCheck {
        status: Vec::with_capacity(cells.indices.len()),
        first_refusal: None,
    };
    for c in 0..cells.indices.len() {
        let status = match plan.prepare(cells, c) {
            Prepared::NoData => CellStatus::NoData,
            Prepared::Refused(message) => {
                check.first_refusal.get_or_insert((c, message));
                CellStatus::Refused
            }
            Prepared::Ready(_) => CellStatus::Analysed,
        };
        check.status.push(status);
    }
    Ok(check)
}

/// One cell made ready to run: no data, why its values are refused, or its analysis.
enum Prepared {
    NoData,
    Refused(String),
    Ready(Box<Risk>),
}

/// What every cell shares: the PATHs of the values, the template of the `[uncertainty]`
/// table with an entry for every spread, and where each spread goes in it.
struct Plan<'s> {
    scenario: &'s Scenario,
    paths: Vec<SweepPath>,
    template: Uncertainty,
    /// The template's entry of each spread of the cells, in their order.
    entries: Vec<usize>,
    options: RiskOptions,
}

impl<'s> Plan<'s> {
    /// Checks the cells' inputs against the scenario once, for every cell.
    fn new(
        scenario: &'s Scenario,
        uncertainty: &Uncertainty,
        cells: &Cells<'_>,
        samples: u64,
    ) -> Result<Plan<'s>, CellsError> {
        let options = RiskOptions {
            samples,
            seed: 0,
            sobol: false,
            target_width: None,
            max_redraws: None,
        };
        options.check()?;
        let n = cells.indices.len();
        let mut paths: Vec<SweepPath> = Vec::new();
        for &(name, values) in &cells.values {
            let path = parse(name, name, scenario)?;
            let fail = |message: String| CellsError::Input {
                input: name.to_owned(),
                message,
            };
            check_length(name.to_owned(), values.len(), n)?;
            if paths.iter().any(|p| crate::sweep::overlap(p, &path)) {
                return Err(fail("it is given twice: give each input once".to_owned()));
            }
            if let Some(message) = fixed_ends(uncertainty, &path, "the cells' values") {
                return Err(fail(message));
            }
            paths.push(path);
        }
        let (template, entries) = template(scenario, uncertainty, cells)?;
        let names: Vec<String> = template.inputs.iter().map(|e| e.name.clone()).collect();
        if names.is_empty() {
            return Err(RiskError::Empty.into());
        }
        Risk::cholesky(&template, &names)?;
        Ok(Plan {
            scenario,
            paths,
            template,
            entries,
            options,
        })
    }

    /// Cell `c`'s analysis with seed `cell_seed(seed, its index)`.
    fn cell(&self, cells: &Cells<'_>, c: usize, seed: u64) -> Outcome {
        let risk = match self.prepare(cells, c) {
            Prepared::Ready(risk) => risk,
            Prepared::NoData => return Outcome::NoData,
            Prepared::Refused(message) => return Outcome::Refused(message),
        };
        let options = RiskOptions {
            seed: cell_seed(seed, cells.indices[c]),
            ..self.options
        };
        // The options were checked in `Plan::new` (a seed is never out of range), so a run's
        // error is its samples' own: the redraws ran out.
        match risk.run_cell(&options) {
            Ok(vehicles) => Outcome::Analysed(vehicles),
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }

    /// Cell `c`'s analysis set up, not run: no data where a value or spread is NaN, its
    /// refusal where its scenario or its uncertainty cannot be made.
    fn prepare(&self, cells: &Cells<'_>, c: usize) -> Prepared {
        let values: Vec<f64> = cells.values.iter().map(|(_, v)| v[c]).collect();
        let spreads = cells.spreads.iter().map(|(_, _, v)| v[c]);
        if values
            .iter()
            .copied()
            .chain(spreads.clone())
            .any(f64::is_nan)
        {
            return Prepared::NoData;
        }
        let scenario = match scenario_at(self.scenario, &self.paths, &values) {
            Ok(scenario) => scenario,
            Err(e) => return Prepared::Refused(e.to_string()),
        };
        let mut uncertainty = self.template.clone();
        for ((&entry, (_, kind, _)), value) in self.entries.iter().zip(&cells.spreads).zip(spreads)
        {
            let distribution = &mut uncertainty.inputs[entry].distribution;
            let spread = match kind {
                CellSpread::Sd => Spread::Sd(value),
                CellSpread::Cv => Spread::Cv(value),
            };
            *distribution = match distribution {
                Distribution::Lognormal(_) => Distribution::Lognormal(spread),
                _ => Distribution::Normal(spread),
            };
        }
        match Risk::new(scenario, &uncertainty) {
            Ok(risk) => Prepared::Ready(Box::new(risk)),
            Err(e) => Prepared::Refused(e.to_string()),
        }
    }
}

/// The PATH `written` (an input named `input` in an error) of a vehicle `scenario` has.
fn parse(written: &str, input: &str, scenario: &Scenario) -> Result<SweepPath, CellsError> {
    let fail = |message: String| CellsError::Input {
        input: input.to_owned(),
        message,
    };
    let path = SweepPath::parse(written).map_err(|e| fail(e.to_string()))?;
    match bekker_report::inputs::unknown_vehicle(&path, scenario) {
        Some(message) => Err(fail(message)),
        None => Ok(path),
    }
}

/// A length error unless `len` is `cells`.
fn check_length(input: String, len: usize, cells: usize) -> Result<(), CellsError> {
    if len == cells {
        Ok(())
    } else {
        Err(CellsError::Length { input, len, cells })
    }
}

/// `uncertainty` with an entry for every spread of `cells` (a new one at the end where it
/// has none, its spread a placeholder each cell replaces), and each spread's entry.
fn template(
    scenario: &Scenario,
    uncertainty: &Uncertainty,
    cells: &Cells<'_>,
) -> Result<(Uncertainty, Vec<usize>), CellsError> {
    let n = cells.indices.len();
    let mut template = uncertainty.clone();
    let mut entries = Vec::new();
    for &(written, kind, values) in &cells.spreads {
        let suffix = match kind {
            CellSpread::Sd => "_sd",
            CellSpread::Cv => "_cv",
        };
        let name = format!("{written}{suffix}");
        let path = parse(written, &name, scenario)?;
        check_length(name.clone(), values.len(), n)?;
        let fail = |message: String| CellsError::Input {
            input: name.clone(),
            message,
        };
        if let Some(message) = fixed_ends(uncertainty, &path, "the cells' spreads") {
            return Err(fail(message));
        }
        let at = template
            .inputs
            .iter()
            .position(|e| crate::sweep::overlap(&e.path, &path));
        if let Some(at) = at {
            if entries.contains(&at) {
                return Err(fail(
                    "its spread is given twice: give one, an sd or a cv".to_owned(),
                ));
            }
            entries.push(at);
            continue;
        }
        let distribution = match kind {
            CellSpread::Sd => Distribution::Normal(Spread::Sd(1.0)),
            CellSpread::Cv => Distribution::Lognormal(Spread::Cv(0.1)),
        };
        entries.push(template.inputs.len());
        template.inputs.push(Uncertain {
            path,
            name: written.to_owned(),
            distribution,
        });
    }
    Ok((template, entries))
}
