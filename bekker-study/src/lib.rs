//! # bekker-study
//!
//! One job: run studies over Bekker's Derived Terramechanics Model (BDTM, Laughery, Gerhart
//! and Goetz, TACOM 1999) — design-space sweeps ([`Sweep`]: the Cartesian product of value
//! ranges of a scenario's inputs, every vehicle's rows and GO share, the best configuration)
//! and Monte Carlo over soil uncertainty ([`Risk`]: P(GO) with its interval, quantiles, Sobol
//! indices, a design grid) — on one engine: parts of a run evaluated in parallel on a rayon
//! pool (the caller's or the global one), scratch lent per thread, the closed-form rows of
//! lanes of soils by the vectorised batch kernel of `bekker-batch`, and the stages of
//! `bekker-report` ([`bekker_report::stages`]) memoised where an input moves.
//!
//! The crate does no IO: a sweep writes its CSV to a caller's [`CsvSink`], and a risk
//! report renders to text or JSON.
//!
//! ## Units
//! An axis's or an uncertain input's values are in its scenario's unit system, as a scenario
//! file writes them; the model computes in its internal system (inches, pounds-force, psi,
//! degrees), and the summaries (DP/W, shares, probabilities) are dimensionless.
//!
//! ## Invariants
//! - A sweep's rows are `bdtm run`'s for the same configuration, to the bit; a risk sample's
//!   rows are the report's for the scenario with the sample's values.
//! - One seed gives the same risk report on any number of threads; a sweep's CSV is in the
//!   odometer's order whatever the threads.
//! - Memory is bounded whatever a run's size: a sweep holds a window of chunks, a risk run
//!   a window of sample blocks and the columns it summarises.
//!
//! ```
//! use bekker_report::Scenario;
//! use bekker_study::{Axis, Sweep};
//!
//! let axes = vec![Axis::parse("soil.kphi=1..10:10")?];
//! let sweep = Sweep::new(Scenario::spreadsheet()?, axes, false)?;
//! let progress = std::sync::atomic::AtomicU64::new(0);
//! let summary = sweep.run::<std::convert::Infallible>(None, None, &progress)?;
//! // Ten kφ values for each of the spreadsheet's two vehicles.
//! assert_eq!(summary.configs, 20);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod columns;
mod risk;
mod study;
mod sweep;

pub use columns::{
    Column, Columns, ColumnsError, Evaluated, Part, Prepared, evaluate_columns,
    evaluate_columns_into, prepare,
};
pub use risk::{
    CellCheck, CellResults, CellSpread, CellStatus, Cells, CellsError, Grid, GridPoint, Histogram,
    PointError, Quantiles, Risk, RiskError, RiskOption, RiskOptions, RiskReport, SobolIndex,
    Target, VehicleRisk, cell_seed, check_cells, risk_cells,
};
pub use sweep::{Axis, CsvSink, Sweep, SweepError, SweepRun, SweepSummary, VehicleSummary};
