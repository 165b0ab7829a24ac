//! Monte Carlo over a scenario's uncertain inputs: the probability of GO (DP > 0) with its
//! Wilson interval, P(CI > VCI1) and P(CI > VCI50), quantiles of DP/W, sinkage and drawbar
//! pull, and the first-order and total Sobol indices of DP/W, which say which input to
//! measure better.
//!
//! Every sample is evaluated by the model's own closed-form rows, so a sample's rows are
//! `bdtm run`'s for the scenario with the sample's values: where only soil values the batch
//! kernel and the shear curve read are uncertain, 128 samples at a time as one batch of the
//! kernel per vehicle ([`lanes`]), else one sample at a time through the stages
//! ([`bekker_report::stages`]: the soil context, geometry, load, kinematics and pulls). Sample
//! i draws from Xoshiro256++ seeded from the seed and i ([`sample::Streams`]), in chunks of
//! 128 samples ([`sample::Joint::draw_chunk`]), so one seed gives the same numbers on any
//! number of threads, in blocks and chunks of any size, and by either way.
//!
//! With Sobol indices, each of the `samples` rows of Saltelli's design (2002) draws two
//! independent samples A and B and evaluates f(A), f(B) and f(A_B^i) for every input i (A
//! with its i-th latent score taken from B): (d + 2) evaluations a row. The probabilities
//! and quantiles are those of the A samples. With correlated inputs the scores swapped are
//! the independent factors of the copula's Cholesky decomposition, in the order of the
//! `[uncertainty]` table: the first input of a correlated group carries what it shares with
//! the later ones (Mara and Tarantola's "full" index), the later ones their own part only.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use bekker_soil::{SoilParams, WongReece};
use bekker_vehicle::Vehicle;
use rayon::prelude::*;
use serde::Serialize;
use serde::ser::{SerializeMap, SerializeStruct};
use thiserror::Error;

use crate::study::memo::Recent;
use crate::study::{self, Pool};
use crate::sweep::Axis;
use bekker_report::inputs::{self, SweepPath};
use bekker_report::stages::{Geometry, Kinematics, Load, Pulls, SoilContext, VehicleTerms};
use bekker_report::{Dimension, Operating, Scenario, UnitSystem};
use bekker_report::{Distribution, Uncertain, Uncertainty};

mod cells;
mod lanes;
mod render;
mod sample;
mod stats;

pub use cells::{
    CellCheck, CellResults, CellSpread, CellStatus, Cells, CellsError, cell_seed, check_cells,
    risk_cells,
};
use sample::{Joint, Marginal, Redraws, Refusal};
use stats::SobolSums;

/// Why a risk analysis could not be set up or run. Each names the `[uncertainty]` entry or
/// option it is about.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RiskError {
    /// An entry of the `[uncertainty]` table cannot be used with the scenario.
    #[error("uncertainty.\"{entry}\": {message}")]
    Entry {
        /// The entry's PATH as written.
        entry: String,
        /// What is wrong.
        message: String,
    },
    /// A correlation cannot be used.
    #[error("uncertainty.correlation: {message}")]
    Correlation {
        /// What is wrong, naming the pair.
        message: String,
    },
    /// The table has no entry.
    #[error(
        "the scenario has no [uncertainty] entry: add one, e.g. \"soil.kphi\" = {{ dist = \"normal\", cv = 0.2 }}"
    )]
    Empty,
    /// An option is out of range.
    #[error("{option} = {value} is out of range: allowed {allowed}")]
    Option {
        /// The option.
        option: RiskOption,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// The joint distribution leaves the allowed ranges so often that a sample could not be
    /// drawn.
    #[error(
        "no sample inside the allowed ranges after {tries} draws: the distributions of {inputs} leave them too often together; narrow them"
    )]
    Support {
        /// How many draws were tried.
        tries: u32,
        /// The inputs, named.
        inputs: String,
    },
    /// A design grid of more points than [`Grid::MAX_POINTS`].
    #[error(
        "the design grid has {points} points: at most {most}, each a whole analysis; vary fewer values"
    )]
    GridTooLarge {
        /// The grid's points (the product of the axes' counts).
        points: u64,
        /// The most allowed.
        most: u64,
    },
    /// The run would redraw more than [`RiskOptions::max_redraws`] draws (a bound on its
    /// work, checked per chunk of 128 samples against the chunk's share).
    #[error(
        "the distributions of {inputs} leave their allowed ranges so often together that the draws redrawn would exceed this run's bound ({most} in all, shared by its chunks of 128 samples); narrow them, or ask for fewer samples"
    )]
    Redraws {
        /// The bound on the run's redraws.
        most: u64,
        /// The inputs, named.
        inputs: String,
    },
    /// A design axis also names an uncertain input whose distribution is given by its ends,
    /// which would not move with it (the CLI names the axis by its `--vary`).
    #[error("axis {axis}: {message}")]
    Axis {
        /// The axis as written.
        axis: String,
        /// What is wrong.
        message: String,
    },
    /// The design axes cannot be used with the scenario (the sweep's own check, which names
    /// the axis).
    #[error(transparent)]
    Axes(#[from] crate::sweep::SweepError),
}

/// An option of [`RiskOptions`] that a check refuses, named as the struct names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RiskOption {
    /// [`RiskOptions::samples`].
    Samples,
    /// [`RiskOptions::target_width`].
    TargetWidth,
}

impl std::fmt::Display for RiskOption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RiskOption::Samples => "samples",
            RiskOption::TargetWidth => "target_width",
        })
    }
}

/// How to run a risk analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiskOptions {
    /// The number of samples (rows of the design), in [10, 10^8].
    pub samples: u64,
    /// The seed of the generator.
    pub seed: u64,
    /// Whether to compute the Sobol indices ((d + 2) evaluations a sample instead of 1).
    pub sobol: bool,
    /// When given, the samples grow until every P(GO) interval is narrower than this (in
    /// (0, 1)), up to [`RiskOptions::MAX_SAMPLES`].
    pub target_width: Option<f64>,
    /// When given, the most draws the run may redraw (outside an allowed range), so that its
    /// work is bounded whatever the distributions: each chunk of 128 samples may redraw its
    /// share (this × its samples / the run's samples), and a run that would redraw more
    /// stops with [`RiskError::Redraws`]. None: only a sample's own bound of 10,000 tries.
    pub max_redraws: Option<u64>,
}

impl RiskOptions {
    /// The default number of samples.
    pub const DEFAULT_SAMPLES: u64 = 100_000;
    /// The most samples a run takes (each holds three single-precision values per vehicle
    /// for the quantiles: 1.2 GB a vehicle at this count).
    pub const MAX_SAMPLES: u64 = 100_000_000;
    /// The fewest samples a run takes.
    pub const MIN_SAMPLES: u64 = 10;

    /// 10^5 samples with Sobol indices, seed 1.
    pub fn new() -> RiskOptions {
        RiskOptions {
            samples: RiskOptions::DEFAULT_SAMPLES,
            seed: 1,
            sobol: true,
            target_width: None,
            max_redraws: None,
        }
    }

    fn check(&self) -> Result<(), RiskError> {
        if !(RiskOptions::MIN_SAMPLES..=RiskOptions::MAX_SAMPLES).contains(&self.samples) {
            return Err(RiskError::Option {
                option: RiskOption::Samples,
                value: self.samples.to_string(),
                allowed: format!(
                    "[{}, {}]",
                    RiskOptions::MIN_SAMPLES,
                    RiskOptions::MAX_SAMPLES
                ),
            });
        }
        if let Some(w) = self.target_width
            && !(w > 0.0 && w < 1.0)
        {
            return Err(RiskError::Option {
                option: RiskOption::TargetWidth,
                value: w.to_string(),
                allowed: "(0, 1), the width of the 95 % interval of P(GO)".to_owned(),
            });
        }
        Ok(())
    }
}

impl Default for RiskOptions {
    fn default() -> RiskOptions {
        RiskOptions::new()
    }
}

/// The 5, 25, 50, 75 and 95 % quantiles of a quantity, in the report's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantiles(pub [f64; 5]);

impl Quantiles {
    /// The probabilities, in percent.
    pub const PERCENT: [u32; 5] = [5, 25, 50, 75, 95];
}

impl Serialize for Quantiles {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(5))?;
        for (p, v) in Quantiles::PERCENT.iter().zip(self.0) {
            map.serialize_entry(&p.to_string(), &v)?;
        }
        map.end()
    }
}

/// The Sobol indices of DP/W for one input, with their 95 % bootstrap intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SobolIndex {
    /// The first-order index S_i: the share of DP/W's variance that the input alone explains.
    pub first: f64,
    /// The total index S_Ti: the share it takes part in, interactions included.
    pub total: f64,
    /// The 95 % interval of `first`.
    pub first_interval: [f64; 2],
    /// The 95 % interval of `total`.
    pub total_interval: [f64; 2],
}

/// A histogram of the DP/W samples, for the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// The lower end of the first bin.
    pub low: f64,
    /// The width of a bin.
    pub width: f64,
    /// The number of samples in each bin.
    pub counts: Vec<u64>,
    /// Samples below the first bin and above the last (the 0.5 % tails are left out).
    pub outside: [u64; 2],
}

/// One vehicle's risk.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleRisk {
    /// The vehicle's name.
    pub name: String,
    /// The samples evaluated (of A): the others the model refused (see `refused`).
    pub evaluated: u64,
    /// Samples whose rows the model refused (a row not finite, an x beyond the contact).
    pub refused: u64,
    /// P(DP > 0).
    pub p_go: f64,
    /// Its 95 % Wilson interval.
    pub p_go_interval: [f64; 2],
    /// P(CI > VCI1), with WES data.
    pub p_vci1: Option<f64>,
    /// P(CI > VCI50), with WES data.
    pub p_vci50: Option<f64>,
    /// Quantiles of DP/W.
    pub dp_per_weight: Option<Quantiles>,
    /// Quantiles of the sinkage, in the report's length unit.
    pub sinkage: Option<Quantiles>,
    /// Quantiles of the drawbar pull, in the report's force unit.
    pub drawbar_pull: Option<Quantiles>,
    /// The Sobol indices of DP/W, per uncertain input in the table's order (empty without
    /// Sobol indices or when DP/W does not vary).
    pub sobol: Vec<(String, SobolIndex)>,
    /// Design rows left out of the Sobol sums because a swapped sample fell outside an
    /// allowed range or was refused.
    pub sobol_dropped: u64,
    /// DP/W's histogram.
    pub histogram: Option<Histogram>,
}

/// A risk analysis's result.
#[derive(Debug, Clone, PartialEq)]
pub struct RiskReport {
    /// The samples (rows of the design).
    pub samples: u64,
    /// The seed.
    pub seed: u64,
    /// Draws refused for lying outside an allowed range, and drawn again.
    pub redrawn: u64,
    /// Per uncertain input (in the table's order), the refused draws that had it outside
    /// its allowed range: why the draws were redrawn (a draw outside in two inputs counts
    /// for both).
    pub redrawn_by: Vec<(String, u64)>,
    /// What the analysis's inputs suggest is a slip of the pen (a lognormal cv of 5, which
    /// is 500 %), in words.
    pub warnings: Vec<String>,
    /// Evaluations of one vehicle for one sample, the Sobol design's included.
    pub evaluations: u64,
    /// The wall time, seconds.
    pub seconds: f64,
    /// The uncertain inputs, as written.
    pub inputs: Vec<String>,
    /// The report's unit system.
    pub units: UnitSystem,
    /// Per vehicle, in the scenario's order.
    pub vehicles: Vec<VehicleRisk>,
    /// With a target width of the P(GO) intervals ([`RiskOptions::target_width`]), whether
    /// the run reached it.
    pub target: Option<Target>,
    /// The quantiles and histograms are taken of every `quantile_stride`-th sample (by its
    /// index in the run): 1 up to [`RiskReport::MOST_KEPT`] samples × vehicles, so that a
    /// run's memory is bounded whatever its samples. An every-k-th subsample of independent
    /// samples is itself one of independent samples, of at least half that many: its
    /// quantiles' rank error is about sqrt(p (1 − p) / m) for m kept samples a vehicle,
    /// 1.7·10^-4 at the median for one vehicle (m = 2^23) and 6.9·10^-4 for sixteen (m = 2^19).
    pub quantile_stride: u64,
}

impl RiskReport {
    /// The most values kept for the quantiles over a run's vehicles (three single-precision
    /// values each: 100 MB).
    pub const MOST_KEPT: u64 = 1 << 23;

    /// The stride of the quantiles' subsample of `samples` samples of `vehicles` vehicles.
    pub fn quantile_stride(samples: u64, vehicles: usize) -> u64 {
        stride(samples, vehicles, RiskReport::MOST_KEPT)
    }
}

/// The stride that keeps at most `most` values of `samples` samples of `vehicles` vehicles.
fn stride(samples: u64, vehicles: usize, most: u64) -> u64 {
    samples
        .saturating_mul(vehicles as u64)
        .div_ceil(most.max(1))
        .max(1)
}

/// How a run with a target width of the P(GO) intervals ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// The width asked for.
    pub width: f64,
    /// The widest interval of the last run.
    pub widest: f64,
    /// Whether the widest interval is narrower than the width asked for; where it is not, the
    /// run stopped at [`RiskOptions::MAX_SAMPLES`] or after its rounds of growth.
    pub reached: bool,
}

impl RiskReport {
    /// Evaluations per second.
    pub fn samples_per_second(&self) -> f64 {
        if self.seconds > 0.0 {
            self.evaluations as f64 / self.seconds
        } else {
            0.0
        }
    }

    /// The widest P(GO) interval of the vehicles.
    pub fn widest_interval(&self) -> f64 {
        self.vehicles
            .iter()
            .map(|v| v.p_go_interval[1] - v.p_go_interval[0])
            .fold(0.0, f64::max)
    }
}

/// A prepared risk analysis: a scenario and the joint distribution of its uncertain inputs.
#[derive(Debug, Clone)]
pub struct Risk {
    scenario: Scenario,
    uncertainty: Uncertainty,
    joint: Joint,
    /// The most values kept for the quantiles ([`RiskReport::MOST_KEPT`]; smaller in tests).
    most_kept: u64,
    names: Vec<String>,
    /// [`RiskReport::warnings`], decided once from the inputs.
    warnings: Vec<String>,
    /// How samples are evaluated: by lanes of the batch kernel where they can be, else one
    /// by one through the memo (the other engines serve the test that proves them
    /// transparent).
    engine: Engine,
}

/// What a run summarises of each vehicle's kept values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Summary {
    /// Every quantile and DP/W's histogram: a report.
    Full,
    /// DP/W's quantiles alone (the sinkage's and the drawbar pull's and the histogram
    /// None): what a map's cell reads ([`cells`]).
    DpPerWeight,
}

/// How a risk analysis evaluates its samples; every engine gives the same numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Engine {
    /// A chunk of samples a batch of the kernel ([`lanes::Lanes`]) where the uncertain inputs
    /// allow it, else [`Engine::Memo`].
    Lanes,
    /// One sample at a time, each stage reused while the soil values it reads stay.
    #[cfg_attr(not(test), allow(dead_code, reason = "the tests' reference"))]
    Memo,
    /// One sample at a time, every stage computed afresh.
    #[cfg_attr(not(test), allow(dead_code, reason = "the tests' reference"))]
    Fresh,
}

impl Risk {
    /// Checks `uncertainty` against `scenario`: every entry names an input the scenario has,
    /// once; a distribution around it that leaves at least 0.1 % in the allowed range; the
    /// correlations pair two entries, once, and form a positive definite matrix.
    ///
    /// ```
    /// use bekker_report::{Distribution, Scenario, Spread, SweepPath};
    /// use bekker_study::{Risk, RiskOptions};
    /// use bekker_report::{Uncertain, Uncertainty};
    /// let uncertainty = Uncertainty {
    ///     inputs: vec![Uncertain {
    ///         path: SweepPath::parse("soil.kphi")?,
    ///         name: "soil.kphi".into(),
    ///         distribution: Distribution::Lognormal(Spread::Cv(0.3)),
    ///     }],
    ///     correlations: vec![],
    /// };
    /// let risk = Risk::new(Scenario::spreadsheet()?, &uncertainty)?;
    /// let options = RiskOptions { samples: 2000, ..RiskOptions::new() };
    /// let report = risk.run(&options, None)?;
    /// // The golden case's vehicles cross its soil whatever kφ within 30 %.
    /// assert!(report.vehicles.iter().all(|v| v.p_go > 0.99));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(scenario: Scenario, uncertainty: &Uncertainty) -> Result<Risk, RiskError> {
        if uncertainty.inputs.is_empty() {
            return Err(RiskError::Empty);
        }
        let mut marginals = Vec::new();
        for (i, entry) in uncertainty.inputs.iter().enumerate() {
            let earlier = &uncertainty.inputs[..i];
            marginals.push(Risk::marginal(&scenario, entry, earlier)?);
        }
        let paths = uncertainty.inputs.iter().map(|e| e.path.clone()).collect();
        let names: Vec<String> = uncertainty.inputs.iter().map(|e| e.name.clone()).collect();
        let cholesky = Risk::cholesky(uncertainty, &names)?;
        let warnings = names
            .iter()
            .zip(&marginals)
            .filter_map(|(name, marginal)| wide_lognormal(name, marginal))
            .collect();
        Ok(Risk {
            warnings,
            scenario,
            uncertainty: uncertainty.clone(),
            joint: Joint::new(marginals, paths, cholesky),
            most_kept: RiskReport::MOST_KEPT,
            names,
            engine: Engine::Lanes,
        })
    }

    /// The marginal of `entry` around the scenario's value, after checking that it names an
    /// input the scenario has and that no `earlier` entry sets the same value.
    fn marginal(
        scenario: &Scenario,
        entry: &Uncertain,
        earlier: &[Uncertain],
    ) -> Result<Marginal, RiskError> {
        let fail = |message: String| RiskError::Entry {
            entry: entry.name.clone(),
            message,
        };
        if let Some(message) = inputs::unknown_vehicle(&entry.path, scenario) {
            return Err(fail(message));
        }
        if let Some(other) = earlier
            .iter()
            .find(|o| crate::sweep::overlap(&o.path, &entry.path))
        {
            return Err(fail(format!(
                "it sets a value that \"{}\" already sets: give each value one distribution",
                other.name
            )));
        }
        let nominal = entry.path.nominal(scenario);
        let value = match nominal.as_slice() {
            [] => {
                return Err(fail(
                    "the scenario gives no value for it to vary around (an operating x the vehicles take from themselves, or a diameter no vehicle has)".to_owned(),
                ));
            }
            [first, rest @ ..] => {
                if rest.iter().any(|v| v != first) {
                    return Err(fail(format!(
                        "the vehicles it names have different values ({}): name one vehicle, vehicle[NAME].FIELD",
                        nominal
                            .iter()
                            .map(|v| v.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
                *first
            }
        };
        let marginal = Marginal::new(entry.distribution, value).map_err(fail)?;
        let (low, high) = entry.path.bounds();
        let mass = marginal.mass(low, high);
        if mass.is_nan() || mass < 1e-3 {
            return Err(fail(format!(
                "less than 0.1 % of the {} distribution around {value} lies in the allowed range {}",
                entry.distribution.name(),
                entry.path.allowed()
            )));
        }
        Ok(marginal)
    }

    /// The lower Cholesky factor of the correlations among the inputs `names` (None without
    /// correlations), after checking that each pairs two entries, once, with |ρ| ≤ 1, and that
    /// together they are positive definite.
    fn cholesky(
        uncertainty: &Uncertainty,
        names: &[String],
    ) -> Result<Option<Vec<f64>>, RiskError> {
        let d = names.len();
        if uncertainty.correlations.is_empty() {
            return Ok(None);
        }
        let mut matrix = vec![0.0; d * d];
        // Which pairs are given: a ρ of 0 (or -0) leaves the matrix as it was.
        let mut given = vec![false; d * d];
        for i in 0..d {
            matrix[i * d + i] = 1.0;
        }
        let index =
            |name: &str| {
                names.iter().position(|n| n == name).ok_or_else(|| RiskError::Correlation {
                message: format!(
                    "{name:?} is not an entry of the [uncertainty] table: the entries are {}",
                    names.join(", ")
                ),
            })
            };
        for c in &uncertainty.correlations {
            let (i, j) = (index(&c.a)?, index(&c.b)?);
            let pair = format!("[{:?}, {:?}, {}]", c.a, c.b, c.rho);
            if i == j {
                return Err(RiskError::Correlation {
                    message: format!("{pair} pairs an input with itself"),
                });
            }
            if c.rho.is_nan() || c.rho.abs() >= 1.0 {
                return Err(RiskError::Correlation {
                    message: format!("{pair}: ρ must lie in (-1, 1)"),
                });
            }
            if given[i * d + j] {
                return Err(RiskError::Correlation {
                    message: format!("{pair}: the pair is given twice"),
                });
            }
            given[i * d + j] = true;
            given[j * d + i] = true;
            matrix[i * d + j] = c.rho;
            matrix[j * d + i] = c.rho;
        }
        let factor = sample::cholesky(&matrix, d).map_err(|row| {
            // The pair of that row with the strongest correlation is the likeliest culprit.
            let partner = (0..row)
                .max_by(|&a, &b| {
                    matrix[row * d + a]
                        .abs()
                        .total_cmp(&matrix[row * d + b].abs())
                })
                .unwrap_or(0);
            RiskError::Correlation {
                message: format!(
                    "the correlations are not positive definite (a Cholesky factor does not exist) once \"{}\" is added: check its pair with \"{}\" (ρ = {}) and the correlations around them",
                    names[row],
                    names[partner],
                    matrix[row * d + partner]
                ),
            }
        })?;
        Ok(Some(factor))
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Runs the analysis on `pool`'s threads (where None, on the current rayon pool: the
    /// global one, or the one whose `install` runs the call). The numbers are the same on
    /// any number of threads.
    pub fn run(
        &self,
        options: &RiskOptions,
        pool: Option<&rayon::ThreadPool>,
    ) -> Result<RiskReport, RiskError> {
        self.run_counted(options, pool, &AtomicU64::new(0))
    }

    /// [`Risk::run`], adding to `progress` the samples evaluated as they are (a run with a
    /// target width counts each of its runs' samples).
    pub fn run_counted(
        &self,
        options: &RiskOptions,
        pool: Option<&rayon::ThreadPool>,
        progress: &AtomicU64,
    ) -> Result<RiskReport, RiskError> {
        options.check()?;
        let start = Instant::now();
        let mut options = *options;
        let run = |options: &RiskOptions| match pool {
            Some(pool) => pool.install(|| self.run_once(options, progress, Summary::Full)),
            None => self.run_once(options, progress, Summary::Full),
        };
        let mut report = run(&options)?;
        // With a target width, as many samples again as the widest interval asks for, from
        // the same seed: the report is then the one `--samples` of that count gives.
        if let Some(target) = options.target_width {
            for _ in 0..8 {
                let widest = report.widest_interval();
                if widest < target || options.samples == RiskOptions::MAX_SAMPLES {
                    break;
                }
                let grow = (widest / target).powi(2) * 1.1;
                options.samples = ((options.samples as f64 * grow).ceil() as u64)
                    .clamp(options.samples + 1, RiskOptions::MAX_SAMPLES);
                report = run(&options)?;
            }
        }
        report.target = options.target_width.map(|width| {
            let widest = report.widest_interval();
            Target {
                width,
                widest,
                reached: widest < width,
            }
        });
        report.seconds = start.elapsed().as_secs_f64();
        Ok(report)
    }

    /// The analysis at every point of a design grid: the scenario with the axes' values
    /// (in the scenario's units, the last axis fastest), the uncertain inputs around them.
    /// A point whose scenario is invalid carries its [`PointError`]. `progress` counts the
    /// points done; a grid has at most [`Grid::MAX_POINTS`].
    pub fn run_grid(
        &self,
        axes: &[Axis],
        options: &RiskOptions,
        pool: Option<&rayon::ThreadPool>,
        progress: &AtomicU64,
    ) -> Result<Grid, RiskError> {
        options.check()?;
        for axis in axes {
            if let Some(message) = fixed_ends(&self.uncertainty, &axis.path, "the axis") {
                return Err(RiskError::Axis {
                    axis: axis.name.clone(),
                    message,
                });
            }
        }
        // The sweep's checks of the axes (vehicle names, overlaps, size).
        let count = crate::sweep::check_axes(&self.scenario, axes)?;
        if count > Grid::MAX_POINTS {
            return Err(RiskError::GridTooLarge {
                points: count,
                most: Grid::MAX_POINTS,
            });
        }
        let start = Instant::now();
        let paths: Vec<SweepPath> = axes.iter().map(|a| a.path.clone()).collect();
        let mut points = Vec::new();
        let counts: Vec<u32> = axes.iter().map(|a| a.count).collect();
        let order: Vec<usize> = (0..axes.len()).collect();
        for combo in 0..count {
            let index = study::odometer(&counts, &order, combo);
            let values: Vec<f64> = axes.iter().zip(index).map(|(a, k)| a.value(k)).collect();
            let result = match self.at(&paths, &values) {
                Ok(risk) => risk.run(options, pool).map_err(PointError::Analysis),
                Err(message) => Err(message),
            };
            points.push(GridPoint {
                at: axes.iter().map(|a| a.name.clone()).zip(values).collect(),
                result,
            });
            progress.fetch_add(1, Ordering::Relaxed);
        }
        Ok(Grid {
            points,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// [`Risk::run`] on the current rayon pool, of which a map's cell reads each vehicle's
    /// P(GO), its interval, P(VCI1) and DP/W's quantiles: those are the report's, the
    /// sinkage's and the drawbar pull's quantiles and the histogram left out (None).
    pub(crate) fn run_cell(&self, options: &RiskOptions) -> Result<Vec<VehicleRisk>, RiskError> {
        options.check()?;
        let report = self.run_once(options, &AtomicU64::new(0), Summary::DpPerWeight)?;
        Ok(report.vehicles)
    }

    /// This analysis on the scenario with `values` of `paths` (in the scenario's units).
    fn at(&self, paths: &[SweepPath], values: &[f64]) -> Result<Risk, PointError> {
        let scenario = scenario_at(&self.scenario, paths, values)?;
        let mut risk = Risk::new(scenario, &self.uncertainty).map_err(PointError::Analysis)?;
        risk.engine = self.engine;
        Ok(risk)
    }

    /// One run of `options.samples`, on the current thread pool.
    fn run_once(
        &self,
        options: &RiskOptions,
        progress: &AtomicU64,
        summary: Summary,
    ) -> Result<RiskReport, RiskError> {
        let n = options.samples;
        let vehicles = self.scenario.vehicles.len();
        let per_sample = if options.sobol {
            self.joint.dimension() as u64 + 2
        } else {
            1
        };
        let Totals {
            vehicles: totals,
            redrawn,
        } = self.run_blocks(options, progress)?;
        let results = self
            .scenario
            .vehicles
            .par_iter()
            .zip(totals)
            .enumerate()
            .map(|(v, (vehicle, totals))| {
                self.vehicle_risk((options, summary), (v, vehicle), totals)
            })
            .collect();
        let redrawn_by = self
            .names
            .iter()
            .zip(redrawn.by_input.iter().chain(std::iter::repeat(&0)))
            .map(|(name, &count)| (name.clone(), count))
            .collect();
        Ok(RiskReport {
            samples: n,
            seed: options.seed,
            redrawn: redrawn.total,
            redrawn_by,
            warnings: self.warnings.clone(),
            evaluations: n * per_sample * vehicles as u64,
            seconds: 0.0,
            inputs: self.names.clone(),
            units: self.scenario.units,
            vehicles: results,
            target: None,
            quantile_stride: stride(n, vehicles, self.most_kept),
        })
    }

    /// Every block of `options.samples`, a window of them in parallel at a time, merged in
    /// order.
    fn run_blocks(&self, options: &RiskOptions, progress: &AtomicU64) -> Result<Totals, RiskError> {
        let n = options.samples;
        let vehicles = self.scenario.vehicles.len();
        // Whole chunks of lanes in every block but the last: a chunk as long as the one
        // before keeps the kernel's buffers as they are (a shorter one, then a longer one,
        // would fill them afresh).
        let block = n.div_ceil(256).max(8).next_multiple_of(lanes::CHUNK as u64);
        let blocks = n.div_ceil(block);
        let window = study::window(None);
        // The quantile samples, reserved at their final size (at most MOST_KEPT over the
        // vehicles): blocks are appended in order.
        let stride = stride(n, vehicles, self.most_kept);
        let capacity = usize::try_from(n.div_ceil(stride)).unwrap_or(usize::MAX);
        let mut totals = Totals {
            vehicles: (0..vehicles)
                .map(|_| VehicleTotals {
                    tally: Tally::new(self.joint.dimension()),
                    kept: Kept::with_capacity(capacity),
                    blocks: Vec::new(),
                })
                .collect(),
            redrawn: Redraws::default(),
        };
        // Lanes (and their buffers) serve every block a thread runs, and go back to the pool
        // for the next window's: they are built once per thread, not once per window.
        let pool = Pool::default();
        let new = || lanes::Lanes::new(self, options.sobol);
        study::in_order(
            (blocks, window, None),
            (&pool, &new),
            |lanes, b| {
                let range = b * block..((b + 1) * block).min(n);
                self.run_block(range, options, lanes.as_mut())
            },
            |part| {
                let part = part?;
                progress.fetch_add(part.samples, Ordering::Relaxed);
                totals.add(part);
                Ok::<(), RiskError>(())
            },
        )?;
        Ok(totals)
    }

    /// Vehicle `v`'s results from its tally, its kept values and its blocks' Sobol sums.
    fn vehicle_risk(
        &self,
        (options, summary): (&RiskOptions, Summary),
        (v, vehicle): (usize, &Vehicle),
        totals: VehicleTotals,
    ) -> VehicleRisk {
        let VehicleTotals {
            tally,
            kept,
            blocks,
        } = totals;
        let Kept {
            dp_per_weight: mut dpw,
            mut sinkage,
            drawbar_pull: mut dp,
        } = kept;
        let units = self.scenario.units;
        // The three sorts (a selection each) side by side, the histogram after the DP/W one.
        let ps = [0.05, 0.25, 0.5, 0.75, 0.95];
        let ((histogram, dpw_q), (sinkage_q, dp_q)) = match summary {
            // A quantile is the k-th smallest value, whatever order the histogram's selections
            // leave the values in: DP/W's quantiles alone are the full report's.
            Summary::DpPerWeight => ((None, stats::quantiles(&mut dpw, ps)), (None, None)),
            Summary::Full => rayon::join(
                || {
                    let histogram = histogram(&mut dpw);
                    (histogram, stats::quantiles(&mut dpw, ps))
                },
                || {
                    rayon::join(
                        || stats::quantiles(&mut sinkage, ps),
                        || stats::quantiles(&mut dp, ps),
                    )
                },
            ),
        };
        let convert = |q: Option<[f64; 5]>, dimension: Dimension| {
            q.map(|q| Quantiles(q.map(|x| dimension.from_internal(x, units))))
        };
        let share = |count: u64, of: u64| (of > 0).then(|| count as f64 / of as f64);
        VehicleRisk {
            name: vehicle.name().to_owned(),
            evaluated: tally.evaluated,
            refused: tally.refused,
            p_go: share(tally.go, tally.evaluated).unwrap_or(0.0),
            p_go_interval: stats::wilson(tally.go, tally.evaluated),
            p_vci1: share(tally.vci[0], tally.wes),
            p_vci50: share(tally.vci[1], tally.wes),
            dp_per_weight: convert(dpw_q, Dimension::Ratio),
            sinkage: convert(sinkage_q, Dimension::Length),
            drawbar_pull: convert(dp_q, Dimension::Force),
            sobol: self.sobol_indices(options, v, &tally, &blocks),
            sobol_dropped: tally.sobol_dropped,
            histogram,
        }
    }

    /// Vehicle `v`'s Sobol indices with their bootstrap intervals over its blocks, when asked
    /// for and defined.
    fn sobol_indices(
        &self,
        options: &RiskOptions,
        v: usize,
        tally: &Tally,
        blocks: &[SobolSums],
    ) -> Vec<(String, SobolIndex)> {
        let indices = match (options.sobol, tally.sobol.indices()) {
            (true, Some(indices)) => indices,
            _ => return Vec::new(),
        };
        let d = self.joint.dimension();
        let intervals = stats::bootstrap(blocks, d, options.seed ^ (v as u64) << 32);
        self.names
            .iter()
            .cloned()
            .zip(indices.into_iter().zip(intervals))
            .map(|(name, ((first, total), (fi, ti)))| {
                let index = SobolIndex {
                    first,
                    total,
                    first_interval: fi,
                    total_interval: ti,
                };
                (name, index)
            })
            .collect()
    }

    /// The samples `range` (a block): by `lanes` of the batch kernel where the uncertain
    /// inputs allow them ([`lanes::Lanes::new`]), else one sample at a time.
    fn run_block(
        &self,
        range: std::ops::Range<u64>,
        options: &RiskOptions,
        lanes: Option<&mut lanes::Lanes>,
    ) -> Result<BlockResult, RiskError> {
        let d = self.joint.dimension();
        let streams = sample::Streams::new(options.seed);
        let size = (range.end - range.start) as usize;
        let stride = stride(
            options.samples,
            self.scenario.vehicles.len(),
            self.most_kept,
        );
        let mut tallies: Vec<Tally> = (0..self.scenario.vehicles.len())
            .map(|_| Tally {
                kept: Kept::with_capacity(size.div_ceil(stride as usize)),
                next: range.start,
                stride,
                ..Tally::new(d)
            })
            .collect();
        let share = options
            .max_redraws
            .map(|most| most as f64 / options.samples as f64);
        let at = (&streams, range.start);
        let redrawn = match lanes {
            Some(lanes) => lanes.run(&self.joint, at, (size, share), &mut tallies),
            None => self.run_samples(at, (size, share), options.sobol, &mut tallies),
        };
        let redrawn = redrawn.map_err(|refusal| match refusal {
            Refusal::Support => RiskError::Support {
                tries: sample::MAX_REDRAWS,
                inputs: self.names.join(", "),
            },
            Refusal::Budget => RiskError::Redraws {
                most: options.max_redraws.unwrap_or(0),
                inputs: self.names.join(", "),
            },
        })?;
        Ok(BlockResult {
            tallies,
            redrawn,
            samples: size as u64,
        })
    }

    /// `size` samples from the run's sample `first` on, one at a time through the stages,
    /// into `tallies`, drawn from `streams` in chunks as the lanes draw them; the draws
    /// redrawn, or why the draws stopped.
    fn run_samples(
        &self,
        (streams, first): (&sample::Streams, u64),
        (size, share): (usize, Option<f64>),
        sobol: bool,
        tallies: &mut [Tally],
    ) -> Result<Redraws, Refusal> {
        let d = self.joint.dimension();
        let mut evaluator = Evaluator::new(self);
        let mut chunk = sample::Chunk::default();
        let mut scratch = SampleScratch::new(d, tallies.len());
        let mut redrawn = Redraws::default();
        let mut done = 0;
        while done < size {
            let samples = lanes::CHUNK.min(size - done);
            let at = first + done as u64;
            let total =
                self.joint
                    .draw_chunk(streams, (at, samples), (sobol, share), &mut chunk)?;
            redrawn.add(total, &chunk.refused);
            for s in 0..samples {
                let at = s * d..(s + 1) * d;
                let a = [&chunk.latent[0][at.clone()], &chunk.values[0][at.clone()]];
                let b = sobol.then(|| [&chunk.latent[1][at.clone()], &chunk.values[1][at]]);
                self.evaluate_sample(&mut evaluator, a, b, &mut scratch, tallies);
            }
            done += samples;
        }
        Ok(redrawn)
    }

    /// Evaluates and tallies one sample: A's latent scores and values, and with Sobol
    /// indices B's.
    fn evaluate_sample(
        &self,
        evaluator: &mut Evaluator<'_>,
        [la, xa]: [&[f64]; 2],
        b: Option<[&[f64]; 2]>,
        scratch: &mut SampleScratch,
        tallies: &mut [Tally],
    ) {
        let joint = &self.joint;
        let SampleScratch {
            fa,
            fb,
            fs,
            fab,
            rows_ok,
            lab,
            xab,
        } = scratch;
        let Some([lb, xb]) = b else {
            evaluator.evaluate(xa, fa, true);
            for (tally, outcome) in tallies.iter_mut().zip(fa.iter()) {
                tally.sample(outcome.as_ref(), None);
            }
            return;
        };
        // B before A, so that A's stages are the ones at hand for its rows A_B^i.
        evaluator.evaluate(xb, fb, false);
        evaluator.evaluate(xa, fa, true);
        rows_ok.iter_mut().for_each(|ok| *ok = true);
        for i in 0..joint.dimension() {
            if !joint.row([la, xa], [lb, xb], i, [lab, xab]) {
                rows_ok.iter_mut().for_each(|ok| *ok = false);
                continue;
            }
            evaluator.evaluate(xab, fs, false);
            for ((outcome, fab), ok) in fs.iter().zip(fab.iter_mut()).zip(rows_ok.iter_mut()) {
                match outcome {
                    Some(o) => fab[i] = o.dp_per_weight,
                    None => *ok = false,
                }
            }
        }
        for (v, tally) in tallies.iter_mut().enumerate() {
            let rows = rows_ok[v].then_some(&fab[v][..]);
            tally.sample(fa[v].as_ref(), Some((fb[v].as_ref(), rows)));
        }
    }
}

/// What one sample's per-sample evaluation holds, kept across samples: each vehicle's
/// outcomes of A, B and a row A_B^i, its DP/W of every row and whether all rows were
/// evaluated; one row's latent scores and values.
struct SampleScratch {
    fa: Vec<Option<Outcome>>,
    fb: Vec<Option<Outcome>>,
    fs: Vec<Option<Outcome>>,
    fab: Vec<Vec<f64>>,
    rows_ok: Vec<bool>,
    lab: Vec<f64>,
    xab: Vec<f64>,
}

impl SampleScratch {
    fn new(d: usize, vehicles: usize) -> SampleScratch {
        SampleScratch {
            fa: vec![None; vehicles],
            fb: vec![None; vehicles],
            fs: vec![None; vehicles],
            fab: vec![vec![0.0; d]; vehicles],
            rows_ok: vec![true; vehicles],
            lab: vec![0.0; d],
            xab: vec![0.0; d],
        }
    }
}

/// `s` with `values` of `paths` (in the scenario's units), each applied where
/// [`bekker_report::inputs`] applies a PATH's value: what a point of a design grid or a cell
/// of a map analyses.
pub(crate) fn scenario_at(
    s: &Scenario,
    paths: &[SweepPath],
    values: &[f64],
) -> Result<Scenario, PointError> {
    let units = s.units;
    let fields = inputs::SoilFields::new(units, paths);
    let soil = inputs::soil(
        fields.params(s.soil.params(), values),
        fields.wong_reece(s.soil.wong_reece(), values),
    )
    .map_err(PointError::Soil)?;
    let operating =
        inputs::operating(units, s.operating, paths, values).ok_or(PointError::Operating)?;
    let mut vehicles = s.vehicles.clone();
    for v in &mut vehicles {
        if !inputs::apply_vehicle(units, v, paths, values, |_| false) {
            return Err(PointError::Vehicle {
                vehicle: v.name().to_owned(),
            });
        }
    }
    Ok(Scenario {
        soil,
        operating,
        vehicles,
        units,
        notes: s.notes.clone(),
    })
}

/// Why `path` cannot move the mean of an input of `uncertainty` (named `what` in the
/// message): its entry is uniform or triangular, whose fixed ends would not move with it.
pub(crate) fn fixed_ends(
    uncertainty: &Uncertainty,
    path: &SweepPath,
    what: &str,
) -> Option<String> {
    let entry = uncertainty
        .inputs
        .iter()
        .find(|e| crate::sweep::overlap(&e.path, path))?;
    matches!(
        entry.distribution,
        Distribution::Uniform { .. } | Distribution::Triangular { .. }
    )
    .then(|| {
        format!(
            "\"{}\" is uncertain with a {} distribution between fixed ends, which would not move with {what}: give it a normal or lognormal distribution, or vary another input",
            entry.name,
            entry.distribution.name()
        )
    })
}

/// A design grid's results.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The points, the last axis fastest.
    pub points: Vec<GridPoint>,
    /// The wall time, seconds.
    pub seconds: f64,
}

impl Grid {
    /// The most points a design grid has: each is a whole analysis whose report (~5 KB)
    /// the grid keeps, so that a grid's memory stays under ~50 MB.
    pub const MAX_POINTS: u64 = 10_000;
}

/// One point of a design grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    /// The axes' values here, in the scenario's units.
    pub at: Vec<(String, f64)>,
    /// The analysis, or why there is none here.
    pub result: Result<RiskReport, PointError>,
}

/// Why a point of a design grid has no analysis.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PointError {
    /// The soil with the point's values is invalid.
    #[error("soil: {0}")]
    Soil(bekker_soil::SoilError),
    /// An operating value of the point is out of range.
    #[error("an operating value is out of range")]
    Operating,
    /// A value of the point is out of range for a vehicle.
    #[error("a value is out of range for vehicle '{vehicle}'")]
    Vehicle {
        /// The vehicle's name.
        vehicle: String,
    },
    /// The analysis of the point's scenario was refused.
    #[error(transparent)]
    Analysis(RiskError),
}

/// What one evaluation of one vehicle gives.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Outcome {
    drawbar_pull: f64,
    dp_per_weight: f64,
    sinkage: f64,
    margins: Option<(f64, f64)>,
}

/// One vehicle's counts and kept values over some samples.
#[derive(Debug, Clone)]
struct Tally {
    evaluated: u64,
    refused: u64,
    go: u64,
    /// Samples with WES rows, and how many of them have CI > VCI1 and CI > VCI50.
    wes: u64,
    vci: [u64; 2],
    /// DP/W, sinkage and drawbar pull of each evaluated A sample whose index in the run is
    /// a multiple of `stride`, in the internal system.
    kept: Kept,
    /// The index in the run of the next sample counted.
    next: u64,
    stride: u64,
    sobol: SobolSums,
    sobol_dropped: u64,
}

impl Tally {
    fn new(d: usize) -> Tally {
        Tally {
            evaluated: 0,
            refused: 0,
            go: 0,
            wes: 0,
            vci: [0; 2],
            kept: Kept::with_capacity(0),
            next: 0,
            stride: 1,
            sobol: SobolSums::new(d),
            sobol_dropped: 0,
        }
    }

    /// Counts the next sample of the run (A's outcome, None where the model refuses it).
    #[inline]
    fn count(&mut self, outcome: Option<&Outcome>) {
        let index = self.next;
        self.next += 1;
        let Some(o) = outcome else {
            self.refused += 1;
            return;
        };
        self.evaluated += 1;
        self.go += u64::from(o.drawbar_pull > 0.0);
        if let Some((one, fifty)) = o.margins {
            self.wes += 1;
            self.vci[0] += u64::from(one > 0.0);
            self.vci[1] += u64::from(fifty > 0.0);
        }
        if index.is_multiple_of(self.stride) {
            self.kept.push(o);
        }
    }

    /// Counts one sample: A's outcome (None where the model refuses it) and, with Sobol
    /// indices, B's and the DP/W of every row A_B^i (None where one row's draw left the
    /// allowed range or the model refused one).
    #[inline]
    fn sample(&mut self, a: Option<&Outcome>, sobol: Option<(Option<&Outcome>, Option<&[f64]>)>) {
        self.count(a);
        match (a, sobol) {
            (_, None) => {}
            (Some(a), Some((Some(b), Some(fab)))) => {
                self.sobol.add(a.dp_per_weight, b.dp_per_weight, fab)
            }
            _ => self.sobol_dropped += 1,
        }
    }

    /// Adds another tally's counts and Sobol sums (not its kept values, which the caller
    /// appends in order).
    fn merge(&mut self, other: &Tally) {
        self.evaluated += other.evaluated;
        self.refused += other.refused;
        self.go += other.go;
        self.wes += other.wes;
        self.vci[0] += other.vci[0];
        self.vci[1] += other.vci[1];
        self.sobol.merge(&other.sobol);
        self.sobol_dropped += other.sobol_dropped;
    }
}

/// A warning for a lognormal input whose cv exceeds 1 (100 %): so wide a spread is rare in
/// soil data (plate-sinkage moduli are known to 20-30 %), and a cv of 5 is more likely 5 %
/// written as a whole number. It says where the draws then lie relative to the value given:
/// a lognormal of mean m and log-sd σ has its median at m·exp(−σ²/2) and its 5 % and 95 %
/// quantiles at m·exp(−σ²/2 ∓ 1.645 σ).
fn wide_lognormal(name: &str, marginal: &Marginal) -> Option<String> {
    let Marginal::Lognormal { sigma, .. } = *marginal else {
        return None;
    };
    let cv = (sigma * sigma).exp_m1().sqrt();
    if cv.is_nan() || cv <= 1.0 {
        return None;
    }
    let at = |z: f64| (-sigma * sigma / 2.0 + z * sigma).exp();
    Some(format!(
        "{name}: a lognormal cv of {} is a spread of {} %: half the draws lie below {} of the value given, one in twenty below {} and one in twenty above {} times it; a cv is a fraction (0.05 is 5 %)",
        bekker_report::format_significant(cv, 4),
        bekker_report::format_significant(100.0 * cv, 4),
        bekker_report::format_significant(at(0.0), 3),
        bekker_report::format_significant(at(-1.644_853_626_951_472_2), 3),
        bekker_report::format_significant(at(1.644_853_626_951_472_2), 3),
    ))
}

struct BlockResult {
    tallies: Vec<Tally>,
    redrawn: Redraws,
    /// The block's samples.
    samples: u64,
}

/// The values the quantiles are taken of: the DP/W, sinkage and drawbar pull of each
/// evaluated A sample, in the internal system, in the samples' order.
#[derive(Debug, Clone)]
struct Kept {
    dp_per_weight: Vec<f32>,
    sinkage: Vec<f32>,
    drawbar_pull: Vec<f32>,
}

impl Kept {
    /// No values, with room for `samples` of them.
    fn with_capacity(samples: usize) -> Kept {
        Kept {
            dp_per_weight: Vec::with_capacity(samples),
            sinkage: Vec::with_capacity(samples),
            drawbar_pull: Vec::with_capacity(samples),
        }
    }

    #[inline]
    fn push(&mut self, o: &Outcome) {
        self.dp_per_weight.push(o.dp_per_weight as f32);
        self.sinkage.push(o.sinkage as f32);
        self.drawbar_pull.push(o.drawbar_pull as f32);
    }

    /// Appends `other`'s values after these.
    fn append(&mut self, other: &Kept) {
        self.dp_per_weight.extend_from_slice(&other.dp_per_weight);
        self.sinkage.extend_from_slice(&other.sinkage);
        self.drawbar_pull.extend_from_slice(&other.drawbar_pull);
    }
}

/// One vehicle's blocks merged in order: its tally, its kept values and each block's Sobol
/// sums (for the bootstrap).
struct VehicleTotals {
    tally: Tally,
    kept: Kept,
    blocks: Vec<SobolSums>,
}

/// The blocks merged in order: each vehicle's, and the draws redrawn.
struct Totals {
    vehicles: Vec<VehicleTotals>,
    redrawn: Redraws,
}

impl Totals {
    /// Appends a block's results (the blocks come in order).
    fn add(&mut self, part: BlockResult) {
        self.redrawn.add(part.redrawn.total, &part.redrawn.by_input);
        for (totals, tally) in self.vehicles.iter_mut().zip(part.tallies) {
            totals.kept.append(&tally.kept);
            totals.tally.merge(&tally);
            totals.blocks.push(tally.sobol);
        }
    }
}

/// One vehicle's stages remembered by the soil values they read, for a vehicle and an
/// operating point that no sample changes.
#[derive(Debug, Clone)]
struct VehicleMemo {
    geometry: Recent<[u64; 2], Option<Geometry>>,
    kinematics: Recent<[u64; 4], Option<Kinematics>>,
    load: Recent<[u64; 7], Option<Load>>,
}

/// Evaluates samples: the scenario's soil, operating point and vehicles with a sample's
/// values, through the model's stages. What no uncertain input changes is prepared once; the
/// soil of a sample is built from the last one's parts ([`SoilContext::update`]), and with a
/// fixed vehicle and operating point each stage runs only when a soil value it reads moved.
struct Evaluator<'r> {
    risk: &'r Risk,
    /// The soil context of the last sample, from which the next is updated: the scenario's
    /// when no soil input is uncertain (`None` where the model refuses the soil, which
    /// refuses the sample).
    last_soil: Option<SoilContext>,
    /// The last A sample's soil context, from which its rows A_B^i are updated (each moves
    /// one of its inputs).
    pinned_soil: Option<SoilContext>,
    soil_uncertain: bool,
    /// The uncertain soil inputs, and the scenario's soil values they change.
    soil_fields: inputs::SoilFields,
    base_soil: SoilParams,
    base_wheel: WongReece,
    operating_uncertain: bool,
    vehicle_uncertain: bool,
    vehicles: Vec<Vehicle>,
    /// Each vehicle's terms when neither it nor the operating point is uncertain.
    terms: Vec<Option<VehicleTerms>>,
    /// Each vehicle's stages by their soil inputs, when neither it nor the operating point is
    /// uncertain.
    memos: Vec<VehicleMemo>,
    /// Whether to use `memos` (false in the test that proves them transparent).
    memoise: bool,
}

impl<'r> Evaluator<'r> {
    fn new(risk: &'r Risk) -> Evaluator<'r> {
        let paths = &risk.joint.paths;
        let soil_fields = inputs::SoilFields::new(risk.scenario.units, paths);
        let soil_uncertain = soil_fields.any();
        let operating_uncertain = paths.iter().any(|p| matches!(p, SweepPath::Operating(_)));
        let vehicle_uncertain = paths.iter().any(|p| matches!(p, SweepPath::Vehicle(..)));
        // The WES rows and grouser geometry, once per vehicle, unless a sample changes them.
        let fixed_terms = !(operating_uncertain || vehicle_uncertain);
        let s = &risk.scenario;
        Evaluator {
            risk,
            last_soil: SoilContext::new(&s.soil, &s.operating).ok(),
            pinned_soil: None,
            soil_uncertain,
            soil_fields,
            base_soil: s.soil.params(),
            base_wheel: s.soil.wong_reece(),
            operating_uncertain,
            vehicle_uncertain,
            vehicles: s.vehicles.clone(),
            terms: s
                .vehicles
                .iter()
                .map(|v| fixed_terms.then(|| VehicleTerms::new(&s.operating, v)))
                .collect(),
            memos: vec![
                VehicleMemo {
                    geometry: Recent::EMPTY,
                    kinematics: Recent::EMPTY,
                    load: Recent::EMPTY,
                };
                s.vehicles.len()
            ],
            memoise: fixed_terms && risk.engine != Engine::Fresh,
        }
    }

    /// Each vehicle's outcome for the sample `values` (`None` where the model refuses it).
    /// `pin` keeps this sample's stages for the samples that follow (an A sample, before its
    /// rows A_B^i).
    #[inline]
    fn evaluate(&mut self, values: &[f64], out: &mut [Option<Outcome>], pin: bool) {
        let risk = self.risk;
        let s = &risk.scenario;
        let paths = &risk.joint.paths;
        let units = s.units;
        if self.soil_uncertain {
            let params = self.soil_fields.params(self.base_soil, values);
            let wheel = self.soil_fields.wong_reece(self.base_wheel, values);
            // A row A_B^i starts from its A sample's soil, which it differs from in input i.
            if !pin
                && self.memoise
                && let Some(pinned) = &self.pinned_soil
            {
                match &mut self.last_soil {
                    Some(last) => last.clone_from(pinned),
                    None => self.last_soil = Some(pinned.clone()),
                }
            }
            let updated = match &mut self.last_soil {
                Some(last) if self.memoise => last.update(params, wheel, &s.operating),
                _ => false,
            };
            if !updated {
                self.last_soil = inputs::soil(params, wheel)
                    .ok()
                    .and_then(|soil| SoilContext::new(&soil, &s.operating).ok());
            }
            if self.last_soil.is_none() {
                for slot in out.iter_mut() {
                    *slot = None;
                }
                return;
            }
            if pin && self.memoise {
                self.pinned_soil.clone_from(&self.last_soil);
            }
        }
        let context = self.last_soil.as_ref();
        let operating: Option<Operating> = if self.operating_uncertain {
            inputs::operating(units, s.operating, paths, values)
        } else {
            Some(s.operating)
        };
        for (v, slot) in out.iter_mut().enumerate() {
            let vehicle = &mut self.vehicles[v];
            let applied = !self.vehicle_uncertain
                || inputs::apply_vehicle(units, vehicle, paths, values, |_| false);
            *slot = match (context, &operating, applied) {
                (Some(context), Some(operating), true) => match &self.terms[v] {
                    Some(terms) if self.memoise => {
                        memoised(context, operating, vehicle, terms, &mut self.memos[v], pin)
                    }
                    Some(terms) => outcome(context, operating, vehicle, terms),
                    None => outcome(
                        context,
                        operating,
                        vehicle,
                        &VehicleTerms::new(operating, vehicle),
                    ),
                },
                _ => None,
            };
        }
    }
}

/// One vehicle's closed-form rows by the model's stages, reduced to what the analysis
/// keeps; `None` when the report would refuse them.
#[inline]
fn outcome(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    terms: &VehicleTerms,
) -> Option<Outcome> {
    let geometry = Geometry::new(context, vehicle).ok()?;
    let load = Load::with_terms(context, operating, vehicle, &geometry, terms).ok()?;
    let kinematics = Kinematics::new(context, operating, vehicle).ok()?;
    summary(&load, &kinematics)
}

/// [`outcome`] with each stage taken from `memo` when the soil values it reads are those of
/// a sample it remembers (the vehicle and the operating point are the same for every
/// sample).
#[inline]
fn memoised(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    terms: &VehicleTerms,
    memo: &mut VehicleMemo,
    pin: bool,
) -> Option<Outcome> {
    let geometry_key = context.geometry_key();
    // The load's soil values include the geometry's (kc, kφ).
    let load_key = context.load_key();
    let kinematics_key = context.kinematics_key();
    let VehicleMemo {
        geometry,
        kinematics,
        load,
    } = memo;
    let load = load.get(load_key, || {
        let geometry = geometry.get(geometry_key, || Geometry::new(context, vehicle).ok());
        Load::with_terms(context, operating, vehicle, geometry.as_ref()?, terms).ok()
    });
    let kinematics = kinematics.get(kinematics_key, || {
        Kinematics::new(context, operating, vehicle).ok()
    });
    let result = match (load, kinematics) {
        (Some(load), Some(kinematics)) => summary(load, kinematics),
        _ => None,
    };
    if pin {
        memo.geometry.pin(geometry_key);
        memo.load.pin(load_key);
        memo.kinematics.pin(kinematics_key);
    }
    result
}

/// What the analysis keeps of a vehicle's stages; `None` when a row the report prints is not
/// finite.
#[inline]
fn summary(load: &Load, kinematics: &Kinematics) -> Option<Outcome> {
    Pulls::all_finite(load, kinematics).then_some(Outcome {
        drawbar_pull: load.drawbar_pull(),
        dp_per_weight: load.dp_per_weight(),
        sinkage: load.sinkage_in(),
        margins: load.cone_index_margins(),
    })
}

/// DP/W's histogram: 40 bins between the 0.5 % and 99.5 % quantiles.
fn histogram(values: &mut [f32]) -> Option<Histogram> {
    let [low, high] = stats::quantiles(values, [0.005, 0.995])?;
    const BINS: usize = 40;
    let width = if high > low {
        (high - low) / BINS as f64
    } else {
        // Every sample alike: one bin around it.
        low.abs().max(1e-9) * 1e-3
    };
    let mut counts = vec![0u64; BINS];
    let mut outside = [0u64; 2];
    for &v in values.iter() {
        let k = ((f64::from(v) - low) / width).floor();
        if k < 0.0 {
            outside[0] += 1;
        } else if k >= BINS as f64 {
            // The largest value belongs to the last bin.
            if f64::from(v) <= high {
                counts[BINS - 1] += 1;
            } else {
                outside[1] += 1;
            }
        } else {
            counts[k as usize] += 1;
        }
    }
    Some(Histogram {
        low,
        width,
        counts,
        outside,
    })
}

/// Named values as a JSON object, in their order.
struct Pairs<'a, V>(&'a [(String, V)]);

impl<V: Serialize> Serialize for Pairs<'_, V> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.0.iter().map(|(name, value)| (name, value)))
    }
}

impl Serialize for RiskReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let thinned = self.quantile_stride > 1;
        let fields = 9
            + usize::from(self.target.is_some())
            + usize::from(thinned)
            + usize::from(self.redrawn > 0)
            + usize::from(!self.warnings.is_empty());
        let mut s = serializer.serialize_struct("RiskReport", fields)?;
        s.serialize_field("samples", &self.samples)?;
        s.serialize_field("seed", &self.seed)?;
        s.serialize_field("redrawn", &self.redrawn)?;
        // Why, only where draws were redrawn, so that every other report is as it was.
        if self.redrawn > 0 {
            s.serialize_field("redrawn_by", &Pairs(&self.redrawn_by))?;
        }
        if !self.warnings.is_empty() {
            s.serialize_field("warnings", &self.warnings)?;
        }
        s.serialize_field("evaluations", &self.evaluations)?;
        s.serialize_field("seconds", &self.seconds)?;
        s.serialize_field("samples_per_second", &self.samples_per_second())?;
        s.serialize_field("units", self.units.as_str())?;
        s.serialize_field("inputs", &self.inputs)?;
        s.serialize_field("vehicles", &self.vehicles)?;
        if let Some(target) = &self.target {
            s.serialize_field("target", target)?;
        }
        // Only where the quantiles are a subsample's, so that every other report is as it was.
        if thinned {
            s.serialize_field("quantile_stride", &self.quantile_stride)?;
        }
        s.end()
    }
}

impl Serialize for Target {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Target", 3)?;
        s.serialize_field("width", &self.width)?;
        s.serialize_field("widest", &self.widest)?;
        s.serialize_field("reached", &self.reached)?;
        s.end()
    }
}

impl Serialize for VehicleRisk {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        struct QuantileTable<'a>(&'a VehicleRisk);
        impl Serialize for QuantileTable<'_> {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let v = self.0;
                let mut map = serializer.serialize_map(None)?;
                map.serialize_entry("dp_per_weight", &v.dp_per_weight)?;
                map.serialize_entry("sinkage", &v.sinkage)?;
                map.serialize_entry("drawbar_pull", &v.drawbar_pull)?;
                map.end()
            }
        }
        let mut s = serializer.serialize_struct("VehicleRisk", 10)?;
        s.serialize_field("name", &self.name)?;
        s.serialize_field("evaluated", &self.evaluated)?;
        s.serialize_field("refused", &self.refused)?;
        s.serialize_field("p_go", &self.p_go)?;
        s.serialize_field("p_go_interval", &self.p_go_interval)?;
        s.serialize_field("p_vci1", &self.p_vci1)?;
        s.serialize_field("p_vci50", &self.p_vci50)?;
        s.serialize_field("quantiles", &QuantileTable(self))?;
        s.serialize_field("sobol", &Pairs(&self.sobol))?;
        s.serialize_field("sobol_dropped", &self.sobol_dropped)?;
        s.end()
    }
}

impl Serialize for Grid {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        struct Point<'a>(&'a GridPoint);
        impl Serialize for Point<'_> {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let mut map = serializer.serialize_map(None)?;
                map.serialize_entry("at", &Pairs(&self.0.at))?;
                match &self.0.result {
                    Ok(report) => {
                        map.serialize_entry("samples", &report.samples)?;
                        map.serialize_entry("seed", &report.seed)?;
                        map.serialize_entry("redrawn", &report.redrawn)?;
                        map.serialize_entry("vehicles", &report.vehicles)?;
                    }
                    Err(error) => map.serialize_entry("error", &error.to_string())?,
                }
                map.end()
            }
        }
        let evaluations: u64 = self
            .points
            .iter()
            .filter_map(|p| p.result.as_ref().ok())
            .map(|r| r.evaluations)
            .sum();
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("evaluations", &evaluations)?;
        map.serialize_entry("seconds", &self.seconds)?;
        map.serialize_entry(
            "samples_per_second",
            &if self.seconds > 0.0 {
                evaluations as f64 / self.seconds
            } else {
                0.0
            },
        )?;
        let points: Vec<Point> = self.points.iter().map(Point).collect();
        map.serialize_entry("grid", &points)?;
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bekker_files::{FileFormat, parse_scenario_and_uncertainty};

    /// The report of `risk` with its wall time zeroed, as JSON.
    fn report(risk: &Risk, samples: u64) -> String {
        let options = RiskOptions {
            samples,
            ..RiskOptions::new()
        };
        let mut report = risk.run(&options, None).unwrap();
        report.seconds = 0.0;
        serde_json::to_string(&report).unwrap()
    }

    /// A run keeps at most `most_kept` values for its quantiles: beyond, every k-th sample
    /// (by its index in the run, so the subsample is the same on any number of threads).
    /// Counted: P(GO) and the Sobol indices are the whole run's, unchanged; the kept values
    /// are exactly the samples 0, k, 2k, … of the whole run's, so their quantiles are an
    /// independent subsample's (the rank error the report's doc states).
    #[test]
    fn the_quantiles_of_a_large_run_are_a_bounded_subsamples() {
        let text = include_str!("../../../examples/uncertain-clay.toml");
        let (scenario, uncertainty) =
            parse_scenario_and_uncertainty(text, FileFormat::Toml).unwrap();
        let vehicles = scenario.vehicles.len();
        let mut risk = Risk::new(scenario, &uncertainty).unwrap();
        let options = RiskOptions {
            samples: 20_000,
            sobol: true,
            ..RiskOptions::new()
        };
        let mut whole = risk.run(&options, None).unwrap();
        assert_eq!(whole.quantile_stride, 1);
        // 20,000 samples of 3 vehicles into 6,000 values: every 10th sample.
        risk.most_kept = 6_000;
        let pool = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
        };
        let mut thinned = risk.run(&options, Some(&pool(2))).unwrap();
        let mut again = risk.run(&options, Some(&pool(1))).unwrap();
        (whole.seconds, thinned.seconds, again.seconds) = (0.0, 0.0, 0.0);
        assert_eq!(thinned, again);
        assert_eq!(thinned.quantile_stride, 10);
        assert!(
            serde_json::to_string(&thinned)
                .unwrap()
                .contains("\"quantile_stride\":10")
        );
        assert!(
            !serde_json::to_string(&whole)
                .unwrap()
                .contains("quantile_stride")
        );
        for (w, t) in whole.vehicles.iter().zip(&thinned.vehicles) {
            assert_eq!(
                (w.p_go, w.p_go_interval, &w.sobol),
                (t.p_go, t.p_go_interval, &t.sobol)
            );
            assert_eq!(
                w.evaluated, 20_000,
                "no sample refused, so kept values are samples'"
            );
        }
        // The values kept are exactly every 10th of the whole run's, in order.
        let (counted, no) = (AtomicU64::new(0), AtomicU64::new(0));
        let thinned = risk.run_blocks(&options, &counted).unwrap();
        assert_eq!(counted.into_inner(), 20_000);
        risk.most_kept = RiskReport::MOST_KEPT;
        let whole = risk.run_blocks(&options, &no).unwrap();
        for (w, t) in whole.vehicles.iter().zip(&thinned.vehicles) {
            let every_tenth: Vec<f32> = w.kept.dp_per_weight.iter().step_by(10).copied().collect();
            assert_eq!(t.kept.dp_per_weight, every_tenth);
            assert_eq!(t.kept.sinkage.len(), 2_000);
        }
        assert_eq!(vehicles, 3);
    }

    /// The lanes (a chunk of samples one batch of the kernel) and the memo (stages and soils
    /// carried from sample to sample by the values they read) change no number: the same
    /// analysis with every stage computed afresh for every sample gives the same report to
    /// the last bit. The cases: the golden case in SI with every soil input uncertain and two
    /// correlated pairs (so that Saltelli's rows move several values at once), Example 1's
    /// clay (three vehicles; normal, triangular, lognormal and uniform inputs), and a soil
    /// whose n reaches values at which the compaction resistance overflows (refused
    /// samples), and the golden case under the spreadsheet's tabulated peak. Breaking a
    /// stage's key (the geometry's without kφ) makes this test fail.
    #[test]
    fn the_lanes_and_the_memo_are_transparent() {
        let golden = format!(
            "{}\n{}",
            include_str!("../../../examples/spreadsheet-si.toml"),
            r#"
[uncertainty]
"soil.cohesion" = { dist = "normal", cv = 0.3 }
"soil.friction_angle_deg" = { dist = "uniform", low = 25, high = 35 }
"soil.kc" = { dist = "lognormal", cv = 0.3 }
"soil.kphi" = { dist = "lognormal", cv = 0.3 }
"soil.n" = { dist = "triangular", low = 0.8, mode = 0.9, high = 1.1 }
"soil.k1" = { dist = "lognormal", cv = 0.2 }
"soil.k2" = { dist = "normal", sd = 0.3 }
correlation = [["soil.kc", "soil.kphi", -0.7], ["soil.n", "soil.k2", 0.4]]
"#
        );
        let clay = include_str!("../../../examples/uncertain-clay.toml").to_owned();
        // The golden case on a soil of tiny moduli and n about 0.01: the sinkage
        // (6 psi / 0.0133)^(1/n) = exp(6.1/n) overflows for n below 6.1/709.8 = 0.0086, which
        // about a third of the samples draw (refused samples, and Saltelli rows dropped).
        let overflowing = format!(
            "{}\n{}",
            include_str!("../../../examples/spreadsheet.toml")
                .replace("n = 0.9", "n = 0.01")
                .replace("kc = 20 ", "kc = 0.01 ")
                .replace("kphi = 3 ", "kphi = 0.01 "),
            r#"
[uncertainty]
"soil.n" = { dist = "normal", sd = 0.003 }
"soil.kc" = { dist = "lognormal", cv = 0.3 }
"soil.k2" = { dist = "uniform", low = 1, high = 3 }
"#
        );
        // The golden case again under the spreadsheet's tabulated peak (a rule whose grid
        // point the last bit of S_m could move, so the lanes build std's curves for it).
        let tabulated = golden.clone();
        let cases = [
            (golden, false),
            (clay, false),
            (overflowing, false),
            (tabulated, true),
        ];
        for (text, tabulated) in cases {
            let samples = 3000;
            let (mut scenario, uncertainty) =
                parse_scenario_and_uncertainty(&text, FileFormat::Toml).unwrap();
            if tabulated {
                let rule = bekker_shear::PeakRule::Tabulated { step: 0.1 };
                scenario.operating = scenario.operating.with_peak_rule(rule);
            }
            let lanes = Risk::new(scenario, &uncertainty).unwrap();
            assert!(
                lanes::Lanes::new(&lanes, true).is_some(),
                "the case runs by lanes"
            );
            let by_lanes = report(&lanes, samples);
            if text.contains("n = 0.01") {
                let json: serde_json::Value = serde_json::from_str(&by_lanes).unwrap();
                let refused = json["vehicles"][0]["refused"].as_u64().unwrap();
                assert!(refused > 300, "{refused} refused samples");
            }
            for engine in [Engine::Memo, Engine::Fresh] {
                let other = Risk {
                    engine,
                    ..lanes.clone()
                };
                assert_eq!(by_lanes, report(&other, samples), "{engine:?}");
            }
        }
    }
}
