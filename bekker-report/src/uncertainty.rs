//! The `[uncertainty]` table of a scenario: a distribution around the nominal value of each
//! uncertain input, keyed by the inputs' PATHs, and the correlations between them. Plain data,
//! in the scenario's units; the scenario file checks each entry's own numbers, and
//! `bekker_study::Risk` checks the entries against the scenario and samples them.

use crate::inputs::SweepPath;

/// How much a normal or lognormal input spreads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    /// A standard deviation, in the input's unit, > 0.
    Sd(f64),
    /// A coefficient of variation sd / nominal, dimensionless, > 0.
    Cv(f64),
}

/// The distribution of one uncertain input, in the scenario's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with the nominal value as its mean.
    Normal(Spread),
    /// Lognormal with the nominal value (> 0) as its mean: ln x is normal with
    /// σ² = ln(1 + cv²) and mean ln(nominal) − σ²/2.
    Lognormal(Spread),
    /// Uniform on [low, high], low < high, the nominal value inside.
    Uniform {
        /// The lower end.
        low: f64,
        /// The upper end.
        high: f64,
    },
    /// Triangular on [low, high] with its peak at `mode`, low ≤ mode ≤ high, low < high, the
    /// nominal value inside.
    Triangular {
        /// The lower end.
        low: f64,
        /// The most likely value.
        mode: f64,
        /// The upper end.
        high: f64,
    },
}

impl Distribution {
    /// The name a scenario file gives it (`normal`, `lognormal`, `uniform`, `triangular`).
    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Normal(_) => "normal",
            Distribution::Lognormal(_) => "lognormal",
            Distribution::Uniform { .. } => "uniform",
            Distribution::Triangular { .. } => "triangular",
        }
    }
}

/// One uncertain input.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertain {
    /// The input.
    pub path: SweepPath,
    /// The PATH as written (`soil.kphi`).
    pub name: String,
    /// Its distribution.
    pub distribution: Distribution,
}

/// The correlation of two uncertain inputs, through a Gaussian copula: ρ is the correlation
/// of the normal scores of the two inputs (for two normal inputs, their correlation).
#[derive(Debug, Clone, PartialEq)]
pub struct Correlation {
    /// The first input's PATH as written.
    pub a: String,
    /// The second input's PATH as written.
    pub b: String,
    /// ρ, in (-1, 1) (at ±1 two inputs are one).
    pub rho: f64,
}

/// A scenario's uncertain inputs and their correlations (independent when not given).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Uncertainty {
    /// The uncertain inputs, in the order of the file.
    pub inputs: Vec<Uncertain>,
    /// The correlations given.
    pub correlations: Vec<Correlation>,
}
