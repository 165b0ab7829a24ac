//! Design-space sweeps: the Cartesian product of value ranges of a scenario's inputs,
//! evaluated for every vehicle, in parallel, with a bounded memory.
//!
//! The batch path computes the report's rows by the report's own operations, so a sweep's
//! numbers are `bdtm run`'s to the bit. What depends only on the soil (tan φ, the shear
//! curve's r, S_m and y_max, the cone index) is prepared once per distinct soil; the rest of a
//! vehicle's closed-form rows is split into stages by the inputs they depend on (see
//! [`stages`](bekker_report::stages)), and the iteration recomputes a stage only when it
//! moves one of those inputs. Rigid wheels, per-track compaction and the iterative rows take
//! the report's own code for every configuration. Vehicles are changed in place, and nothing
//! allocates per configuration.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicU64, Ordering};

use bekker_batch::RowLanes;
use bekker_soil::SoilParams;
use bekker_vehicle::Vehicle;
use thiserror::Error;

use crate::study;
use bekker_report::csv_field;
use bekker_report::inputs::{self, OperatingField, SoilField, SweepPath, VehicleField};
use bekker_report::stages::{
    Acceptance, Geometry, Kinematics, Load, Pulls, RowSet, SoilContext, VehicleTerms,
};
use bekker_report::{Compaction, Operating, Row, Rows, Scenario, UnitSystem};

mod cost;
mod lanes;
mod walk;

use crate::study::memo::{Stage, StagePlan};

/// Why a sweep could not be set up.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SweepError {
    /// An axis's specification is malformed or cannot be used with the scenario (the CLI
    /// names it by its `--vary`).
    #[error("axis {spec:?}: {message}")]
    Spec {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// The product of the axes is too large to count.
    #[error("the sweep has more than 2^63 configurations")]
    TooLarge,
}

/// One axis: `count` values from `start` to `end`, ends included, in the scenario's units.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What it varies.
    pub path: SweepPath,
    /// The path as written (`vehicle[rover].weight`).
    pub name: String,
    /// The first value.
    pub start: f64,
    /// The last value.
    pub end: f64,
    /// How many values (≥ 1; 1 means `start` alone).
    pub count: u32,
}

impl Axis {
    /// Parses `PATH=START..END:COUNT`.
    ///
    /// ```
    /// use bekker_report::{SweepPath, VehicleField};
    /// use bekker_study::Axis;
    /// let axis = Axis::parse("vehicle[rover].weight=200..2000:100")?;
    /// assert_eq!(axis.path, SweepPath::Vehicle(Some("rover".into()), VehicleField::Weight));
    /// assert_eq!((axis.start, axis.end, axis.count), (200.0, 2000.0, 100));
    /// # Ok::<(), bekker_study::SweepError>(())
    /// ```
    pub fn parse(spec: &str) -> Result<Axis, SweepError> {
        let fail = |message: String| SweepError::Spec {
            spec: spec.to_owned(),
            message,
        };
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| fail("expected PATH=START..END:COUNT".to_owned()))?;
        let (bounds, count) = range
            .rsplit_once(':')
            .ok_or_else(|| fail("expected START..END:COUNT after the =".to_owned()))?;
        let (start, end) = bounds
            .split_once("..")
            .ok_or_else(|| fail("expected START..END before the :".to_owned()))?;
        let number = |text: &str, what: &str| -> Result<f64, SweepError> {
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(fail(format!("{what} {text:?} is not a finite number"))),
            }
        };
        let whole: u64 = count
            .trim()
            .parse()
            .ok()
            .filter(|&c| c >= 1)
            .ok_or_else(|| fail(format!("COUNT {count:?} is not a whole number >= 1")))?;
        let count = u32::try_from(whole).map_err(|_| {
            fail(format!(
                "COUNT {whole} makes the sweep too large: an axis has at most {} values (and a sweep at most 2^63 configurations)",
                u32::MAX
            ))
        })?;
        Ok(Axis {
            path: SweepPath::parse(name.trim()).map_err(|e| fail(e.to_string()))?,
            name: name.trim().to_owned(),
            start: number(start, "START")?,
            end: number(end, "END")?,
            count,
        })
    }

    /// The k-th value, k < count.
    pub fn value(&self, k: u32) -> f64 {
        if self.count == 1 {
            self.start
        } else {
            self.start + (self.end - self.start) * f64::from(k) / f64::from(self.count - 1)
        }
    }
}

/// The summary of one vehicle's configurations.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSummary {
    /// The vehicle's name.
    pub name: String,
    /// Configurations evaluated.
    pub evaluated: u64,
    /// Configurations skipped as invalid.
    pub skipped: u64,
    /// Evaluated configurations with DP > 0.
    pub go: u64,
    /// The highest DP/W and the axis values (in the scenario's units) where it occurs.
    pub best: Option<(f64, Vec<f64>)>,
}

impl VehicleSummary {
    /// The share of evaluated configurations that are GO (DP > 0), 0 when none was evaluated.
    pub fn go_share(&self) -> f64 {
        if self.evaluated == 0 {
            0.0
        } else {
            self.go as f64 / self.evaluated as f64
        }
    }
}

/// A finished sweep's counts.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSummary {
    /// Configurations: combinations of the axes times vehicles.
    pub configs: u64,
    /// Of those, skipped as invalid.
    pub skipped: u64,
    /// One summary per vehicle.
    pub vehicles: Vec<VehicleSummary>,
}

/// A finished sweep with the axes it ran over and how long it took: what `bdtm sweep` prints
/// as text ([`SweepRun::render_text`]) or JSON (its `Serialize`: `configs`, `skipped`,
/// `seconds`, `configs_per_second`, `threads` and per vehicle `name`, `evaluated`, `skipped`,
/// `go_share` and `best` = `{dp_per_weight, at: {axis: value}}` or null).
#[derive(Debug, Clone, Copy)]
pub struct SweepRun<'a> {
    /// The counts.
    pub summary: &'a SweepSummary,
    /// The axes, in the order given.
    pub axes: &'a [Axis],
    /// The wall-clock time it took, s.
    pub seconds: f64,
    /// The worker threads it ran on.
    pub threads: usize,
}

impl SweepRun<'_> {
    /// Configurations per second (0 for a run too short to time).
    pub fn rate(&self) -> f64 {
        if self.seconds > 0.0 {
            self.summary.configs as f64 / self.seconds
        } else {
            0.0
        }
    }

    /// The summary as lines of text: the totals, then one line per vehicle with its GO share
    /// and its best DP/W with the axis values where it occurs.
    pub fn render_text(&self) -> String {
        let summary = self.summary;
        let mut out = format!(
            "{} configurations ({} skipped) in {:.3} s on {} threads: {:.3e} configurations per second\n",
            summary.configs,
            summary.skipped,
            self.seconds,
            self.threads,
            self.rate()
        );
        for v in &summary.vehicles {
            let _ = write!(
                out,
                "{}: {} evaluated, {} skipped, GO in {:.2} %",
                v.name,
                v.evaluated,
                v.skipped,
                100.0 * v.go_share()
            );
            if let Some((dpw, at)) = &v.best {
                let at: Vec<String> = self
                    .axes
                    .iter()
                    .zip(at)
                    .map(|(a, x)| format!("{} = {x}", a.name))
                    .collect();
                let _ = write!(out, "; best DP/W {dpw:.6} at {}", at.join(", "));
            }
            out.push('\n');
        }
        out
    }
}

impl serde::Serialize for SweepRun<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        RunJson {
            configs: self.summary.configs,
            skipped: self.summary.skipped,
            seconds: self.seconds,
            configs_per_second: self.rate(),
            threads: self.threads,
            vehicles: self
                .summary
                .vehicles
                .iter()
                .map(|v| VehicleJson {
                    name: &v.name,
                    evaluated: v.evaluated,
                    skipped: v.skipped,
                    go_share: v.go_share(),
                    best: v.best.as_ref().map(|(dpw, at)| BestJson {
                        dp_per_weight: *dpw,
                        at: AxisValues(self.axes, at),
                    }),
                })
                .collect(),
        }
        .serialize(serializer)
    }
}

/// The shape of a sweep's JSON summary.
#[derive(serde::Serialize)]
struct RunJson<'a> {
    configs: u64,
    skipped: u64,
    seconds: f64,
    configs_per_second: f64,
    threads: usize,
    vehicles: Vec<VehicleJson<'a>>,
}

#[derive(serde::Serialize)]
struct VehicleJson<'a> {
    name: &'a str,
    evaluated: u64,
    skipped: u64,
    go_share: f64,
    best: Option<BestJson<'a>>,
}

#[derive(serde::Serialize)]
struct BestJson<'a> {
    dp_per_weight: f64,
    at: AxisValues<'a>,
}

/// Axis values keyed by the axes' names.
struct AxisValues<'a>(&'a [Axis], &'a [f64]);

impl serde::Serialize for AxisValues<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.0.iter().zip(self.1).map(|(a, x)| (&a.name, x)))
    }
}

/// Per-vehicle tallies of a part of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tally {
    evaluated: u64,
    skipped: u64,
    go: u64,
    /// (DP/W, combination index).
    best: Option<(f64, u64)>,
}

impl Tally {
    const EMPTY: Tally = Tally {
        evaluated: 0,
        skipped: 0,
        go: 0,
        best: None,
    };

    /// Counts an evaluated configuration, number `combo`, of drawbar pull `dp` and DP/W
    /// `dpw`.
    #[inline]
    fn count(&mut self, dp: f64, dpw: f64, combo: u64, ranks: &Ranks) {
        self.count_run(dp, dpw, combo, 1, ranks);
    }

    /// Counts `length` evaluated configurations from number `combo` on, along the innermost
    /// axis, all of drawbar pull `dp` and DP/W `dpw` (the first of them comes first in the
    /// axes' order too: along any axis the order's rank grows).
    #[inline]
    fn count_run(&mut self, dp: f64, dpw: f64, combo: u64, length: u64, ranks: &Ranks) {
        self.evaluated += length;
        self.go += length * u64::from(dp > 0.0);
        if self
            .best
            .is_none_or(|best| ranks.before((dpw, combo), best))
        {
            self.best = Some((dpw, combo));
        }
    }

    /// Counts the first `lanes` lanes `i` of `rows`, configuration `combo + i`, that
    /// `acceptance` accepts, and skips the others: one pass of the batch's build for the
    /// counts and the highest DP/W, then one for the lane that has it (of equal ones the
    /// first in the axes' order: lanes that span runs of two axes are not in that order, so
    /// that ties compare ranks), then one update of the best.
    #[inline]
    fn count_lanes(
        &mut self,
        (rows, lanes): (&RowLanes, usize),
        acceptance: &Acceptance,
        combo: u64,
        ranks: &Ranks,
    ) {
        let summary = acceptance.tally(rows, lanes);
        self.skipped += lanes as u64 - summary.accepted;
        self.evaluated += summary.accepted;
        self.go += summary.pulling;
        // An accepted lane's rows are finite: with one, the highest is above -inf and some
        // accepted lane has it (of zeros, either sign).
        let mut at: Option<usize> = None;
        if summary.accepted > 0 {
            let rank = |i: usize| ranks.rank(combo + i as u64);
            let dpw = &rows.dp_per_weight[..lanes];
            let highest = |i: &usize| dpw[*i] == summary.highest;
            for i in (0..lanes)
                .filter(highest)
                .filter(|&i| acceptance.accepts(rows, i))
            {
                if at.is_none_or(|a| rank(i) < rank(a)) {
                    at = Some(i);
                }
            }
        }
        if let Some(i) = at {
            let candidate = (rows.dp_per_weight[i], combo + i as u64);
            if self.best.is_none_or(|b| ranks.before(candidate, b)) {
                self.best = Some(candidate);
            }
        }
    }

    /// Counts configuration `combo` from its stages, or skips it when one is missing (the
    /// report refuses it) or a pull is not finite.
    #[inline]
    fn combine(
        &mut self,
        load: Option<&Load>,
        kinematics: Option<&Kinematics>,
        combo: u64,
        ranks: &Ranks,
    ) {
        match (load, kinematics) {
            (Some(load), Some(kinematics)) if Pulls::all_finite(load, kinematics) => {
                self.count(load.drawbar_pull(), load.dp_per_weight(), combo, ranks);
            }
            _ => self.skipped += 1,
        }
    }

    fn merge(self, other: Tally, ranks: &Ranks) -> Tally {
        let best = match (self.best, other.best) {
            (Some(a), Some(b)) => Some(if ranks.before(b, a) { b } else { a }),
            (a, b) => a.or(b),
        };
        Tally {
            evaluated: self.evaluated + other.evaluated,
            skipped: self.skipped + other.skipped,
            go: self.go + other.go,
            best,
        }
    }
}

/// Where a combination, numbered in the iteration's order, stands in the axes' own order (the
/// CSV's, the last axis fastest): of equal DP/W the best is the first in the axes' order,
/// whatever order the iteration takes.
#[derive(Debug, Clone, PartialEq)]
struct Ranks {
    /// Each iteration position's number of values, and the stride in the axes' order of the
    /// axis at that position.
    counts: Vec<u64>,
    strides: Vec<u64>,
}

impl Ranks {
    fn new(axes: &[Axis], order: &[usize]) -> Ranks {
        // The axes' own strides: the last axis 1, each one before it the product of the
        // counts after it (the product of all is below 2^63, `check_axes`).
        let mut own = vec![1u64; axes.len()];
        for a in (0..axes.len().saturating_sub(1)).rev() {
            own[a] = own[a + 1] * u64::from(axes[a + 1].count);
        }
        Ranks {
            counts: order.iter().map(|&a| u64::from(axes[a].count)).collect(),
            strides: order.iter().map(|&a| own[a]).collect(),
        }
    }

    /// The number of combination `combo` (in the iteration's order) in the axes' order.
    fn rank(&self, mut combo: u64) -> u64 {
        let mut rank = 0;
        for (&count, &stride) in self.counts.iter().zip(&self.strides).rev() {
            rank += combo % count * stride;
            combo /= count;
        }
        rank
    }

    /// Whether `a` = (DP/W, combination) is better than `b`: a higher DP/W, or an equal one
    /// first in the axes' order (the ranks are computed only for ties, which are rare).
    #[inline]
    fn before(&self, a: (f64, u64), b: (f64, u64)) -> bool {
        a.0 > b.0 || (a.0 == b.0 && self.rank(a.1) < self.rank(b.1))
    }
}

/// Where a sweep's CSV lines go: called with each chunk of lines, in order.
pub type CsvSink<'a, E> = &'a mut dyn FnMut(&str) -> Result<(), E>;

/// A prepared sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    scenario: Scenario,
    axes: Vec<Axis>,
    /// Every axis's PATH, in the axes' order.
    paths: Vec<SweepPath>,
    /// Every axis's values, computed once.
    tables: Vec<Vec<f64>>,
    combinations: u64,
    rows: &'static [Row],
    set: RowSet,
    /// Whether vehicles may take the staged path (false: every configuration through the
    /// report's own code, the reference the tests compare the staged path with).
    staged: bool,
}

/// The rows a sweep computes by default: every row with a closed form (all but the
/// gradeability and the optimum slip, which are found iteratively).
const CLOSED_FORM: [Row; CLOSED_FORM_COUNT] = {
    let mut rows = [Row::ContactArea; CLOSED_FORM_COUNT];
    let (mut i, mut j) = (0, 0);
    while i < Row::ALL.len() {
        if !Row::ALL[i].is_iterative() {
            rows[j] = Row::ALL[i];
            j += 1;
        }
        i += 1;
    }
    rows
};

/// What a soil is built from: its parameters and Wong and Reece's [a0, a1, n1].
type SoilKey = (SoilParams, [f64; 3]);

/// How many rows have a closed form.
const CLOSED_FORM_COUNT: usize = {
    let (mut i, mut count) = (0, 0);
    while i < Row::ALL.len() {
        if !Row::ALL[i].is_iterative() {
            count += 1;
        }
        i += 1;
    }
    count
};

/// The most values of the innermost axis for which a stage keeps one slot each: a slot of the
/// load is about 150 bytes, so a vehicle's stages hold under 0.5 MB per thread.
const MAX_SLOTS: usize = 1024;

/// Which of a vehicle's stages an axis feeds.
fn feeds(path: &SweepPath, stage: StageKind) -> bool {
    match path {
        // What each stage reads of the soil (`stages`): the geometry kc and kφ, the kinematics
        // the shear curve's K1 and K2, the load every value but those and Wong and Reece's
        // coefficients (which only the rigid wheel's rows read, off the staged path).
        SweepPath::Soil(field) => match stage {
            // The vehicle's terms read no soil value.
            StageKind::Terms => false,
            StageKind::Geometry => matches!(field, SoilField::Kc | SoilField::Kphi),
            StageKind::Kinematics => matches!(field, SoilField::K1 | SoilField::K2),
            StageKind::Load => !matches!(
                field,
                SoilField::K1
                    | SoilField::K2
                    | SoilField::ThetaMA0
                    | SoilField::ThetaMA1
                    | SoilField::SlipSinkageN1
            ),
        },
        SweepPath::Operating(OperatingField::Slip | OperatingField::X) => {
            stage == StageKind::Kinematics
        }
        SweepPath::Operating(OperatingField::SlopeDeg) => {
            matches!(stage, StageKind::Load | StageKind::Terms)
        }
        SweepPath::Vehicle(_, VehicleField::Weight | VehicleField::GrouserHeight) => {
            matches!(stage, StageKind::Load | StageKind::Terms)
        }
        // The batch kernel's loading, one of the terms, holds the internal resistance.
        SweepPath::Vehicle(_, VehicleField::InternalResistance) => {
            matches!(stage, StageKind::Load | StageKind::Terms)
        }
        // The kinematics see the contact length and x, not the width.
        SweepPath::Vehicle(_, VehicleField::Width) => stage != StageKind::Kinematics,
        SweepPath::Vehicle(_, VehicleField::Length) => true,
        // The vehicles that take the staged path have no diameter and ignore the axis.
        SweepPath::Vehicle(_, VehicleField::Diameter) => false,
    }
}

/// A vehicle's stages (see [`stages`](bekker_report::stages)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StageKind {
    /// The [`VehicleTerms`] that its load takes from the vehicle and the slope.
    Terms,
    Geometry,
    Kinematics,
    Load,
}

/// How one vehicle's evaluation depends on the iteration.
#[derive(Debug, Clone)]
struct VehiclePlan {
    /// Whether it takes the staged path: not for rigid wheels, per-track compaction or the
    /// iterative rows, which go through the report's own code each configuration.
    staged: bool,
    /// The innermost position of the axes that change the vehicle.
    last: Option<usize>,
    terms: StagePlan,
    geometry: StagePlan,
    kinematics: StagePlan,
    load: StagePlan,
    /// Whether a step of the innermost axis alone leaves every stage valid (each either keeps
    /// a slot per inner value or does not depend on it): a segment then runs in two passes,
    /// one that fills the slots it reads and one that only combines them.
    steady: bool,
}

/// How a sweep's iteration runs: the order of the axes and what each step makes stale.
#[derive(Debug, Clone)]
struct Plan {
    /// The iteration order: a permutation of the axes, the last varying fastest.
    order: Vec<usize>,
    /// Each axis's position in `order`.
    position: Vec<usize>,
    /// The innermost axis's number of values (1 without axes).
    inner_count: usize,
    /// The innermost positions of the soil and of the operating axes.
    soil_last: Option<usize>,
    operating_last: Option<usize>,
    /// The innermost position of the operating axes but the innermost axis.
    operating_outer_last: Option<usize>,
    vehicles: Vec<VehiclePlan>,
    ranks: Ranks,
}

/// One vehicle's stage values in one part of a sweep.
#[derive(Debug, Clone)]
struct Kernel {
    terms: Stage<VehicleTerms>,
    geometry: Stage<Geometry>,
    kinematics: Stage<Kinematics>,
    load: Stage<Load>,
    /// The largest pull factor of the kinematics along the last segment tallied as a run,
    /// kept only where each of its configurations has kinematics (see `Walk::tally_run`), for
    /// the kinematics' generation, the segment's operating points' and the segment's first
    /// innermost value and length.
    span: Option<(SpanKey, f64)>,
}

/// What a segment's largest pull factor depends on (see [`Kernel::span`]).
type SpanKey = (u64, u64, usize, usize);

impl Kernel {
    /// No slots for a vehicle that takes the report's own path.
    fn new(plan: &VehiclePlan, inner_count: usize) -> Kernel {
        let slots = |stage: &StagePlan| {
            if plan.staged {
                stage.slots(inner_count)
            } else {
                0
            }
        };
        Kernel {
            terms: Stage::new(slots(&plan.terms)),
            geometry: Stage::new(slots(&plan.geometry)),
            kinematics: Stage::new(slots(&plan.kinematics)),
            load: Stage::new(slots(&plan.load)),
            span: None,
        }
    }

    /// A step of the iteration that changes the axes from position `from` inwards: the
    /// vehicle's values that moved are marked, the stages they make stale forgotten.
    fn advance(&mut self, plan: &VehiclePlan, now: &mut Current, from: usize) {
        if plan.last.is_some_and(|last| last >= from) {
            now.mark_moved(from);
        }
        self.step(plan, from);
    }

    /// Forgets the stages that a step changing the axes from position `from` inwards makes
    /// stale.
    fn step(&mut self, plan: &VehiclePlan, from: usize) {
        if plan.terms.stale(from) {
            self.terms.invalidate();
        }
        if plan.geometry.stale(from) {
            self.geometry.invalidate();
        }
        if plan.kinematics.stale(from) {
            self.kinematics.invalidate();
        }
        if plan.load.stale(from) {
            self.load.invalidate();
        }
    }
}

/// A vehicle of a part of a sweep, changed in place as the axes move.
#[derive(Debug, Clone)]
struct Current {
    vehicle: Vehicle,
    /// Whether `vehicle` holds the values of every axis as last applied (false at first and
    /// after an invalid value, which leaves later values unapplied).
    whole: bool,
    /// The outermost position of the vehicle's axes that moved since they were last applied.
    moved: Option<usize>,
}

impl Current {
    /// Notes that the vehicle's axes from iteration position `from` inwards moved.
    fn mark_moved(&mut self, from: usize) {
        self.moved = Some(self.moved.map_or(from, |m| m.min(from)));
    }
}

/// Checks `axes` against `scenario` (each vehicle they name exists, no value is varied twice,
/// the product can be counted) and returns their number of combinations.
pub(crate) fn check_axes(scenario: &Scenario, axes: &[Axis]) -> Result<u64, SweepError> {
    for axis in axes {
        // `Axis::parse` refuses it too; an axis built field by field may not have.
        if axis.count == 0 {
            return Err(SweepError::Spec {
                spec: axis.name.clone(),
                message: "COUNT 0 is not a whole number >= 1".to_owned(),
            });
        }
        if let Some(message) = inputs::unknown_vehicle(&axis.path, scenario) {
            return Err(SweepError::Spec {
                spec: axis.name.clone(),
                message,
            });
        }
    }
    for (i, a) in axes.iter().enumerate() {
        if let Some(b) = axes[..i].iter().find(|b| overlap(&a.path, &b.path)) {
            return Err(SweepError::Spec {
                spec: a.name.clone(),
                message: format!(
                    "it sets a value that the axis {} already sets: vary each value once",
                    b.name
                ),
            });
        }
    }
    axes.iter()
        .try_fold(1u64, |n, a| n.checked_mul(u64::from(a.count)))
        .filter(|&n| n < (1 << 63))
        .ok_or(SweepError::TooLarge)
}

/// Whether two axes set the same value of some configuration (the same soil or operating
/// input, or the same field of a vehicle that both name or that one names and the other
/// applies to every vehicle).
pub(crate) fn overlap(a: &SweepPath, b: &SweepPath) -> bool {
    match (a, b) {
        (SweepPath::Vehicle(m, f), SweepPath::Vehicle(n, g)) => {
            f == g && (m.is_none() || n.is_none() || m == n)
        }
        _ => a == b,
    }
}

/// The innermost iteration position (`position[a]`) of the axes a that `pick` picks.
fn last_position(position: &[usize], pick: impl Fn(usize) -> bool) -> Option<usize> {
    (0..position.len())
        .filter(|&a| pick(a))
        .map(|a| position[a])
        .max()
}

/// How expensive it is to change an axis's value: the iteration puts the cheapest innermost,
/// so that the memoised pieces that the outer axes feed are reused most.
fn change_cost(path: &SweepPath) -> u8 {
    match path {
        SweepPath::Vehicle(_, VehicleField::Weight)
        | SweepPath::Vehicle(_, VehicleField::GrouserHeight)
        | SweepPath::Vehicle(_, VehicleField::InternalResistance) => 0,
        SweepPath::Operating(OperatingField::SlopeDeg) => 1,
        SweepPath::Operating(OperatingField::Slip) | SweepPath::Operating(OperatingField::X) => 2,
        SweepPath::Vehicle(_, VehicleField::Length)
        | SweepPath::Vehicle(_, VehicleField::Diameter) => 3,
        SweepPath::Vehicle(_, VehicleField::Width) => 4,
        // kc and kφ move the cone index by a sum; n its integrals, K1 and K2 the shear curve.
        SweepPath::Soil(SoilField::Kc | SoilField::Kphi | SoilField::Cohesion) => 5,
        SweepPath::Soil(SoilField::FrictionAngleDeg) => 6,
        SweepPath::Soil(_) => 7,
    }
}

impl Sweep {
    /// Prepares the sweep of `axes` over `scenario`. With `all_rows` the iterative rows
    /// (gradeability and optimum slip) are computed too, at a large cost per configuration.
    pub fn new(scenario: Scenario, axes: Vec<Axis>, all_rows: bool) -> Result<Sweep, SweepError> {
        let combinations = check_axes(&scenario, &axes)?;
        let (rows, set): (&'static [Row], RowSet) = if all_rows {
            (&Row::ALL, RowSet::All)
        } else {
            (&CLOSED_FORM, RowSet::ClosedForm)
        };
        let tables = axes
            .iter()
            .map(|a| (0..a.count).map(|k| a.value(k)).collect())
            .collect();
        Ok(Sweep {
            scenario,
            paths: axes.iter().map(|a| a.path.clone()).collect(),
            axes,
            tables,
            combinations,
            rows,
            set,
            staged: true,
        })
    }

    /// The number of configurations: combinations of the axes times vehicles.
    pub fn configs(&self) -> u64 {
        self.combinations * self.scenario.vehicles.len() as u64
    }

    /// The CSV header: `vehicle`, each axis with its unit, each row with its unit.
    pub fn csv_header(&self) -> String {
        let units = self.scenario.units;
        let mut header = String::from("vehicle");
        for axis in &self.axes {
            let _ = write!(header, ",{} [{}]", axis.name, axis.path.unit(units));
        }
        for row in self.rows {
            let _ = write!(header, ",{} [{}]", row.key(), row.unit_in(units));
        }
        header.push('\n');
        header
    }

    /// Runs the sweep on `pool`'s threads (where None, on the current rayon pool: the
    /// global one, or the one whose `install` runs the call). With `csv`, every
    /// configuration's line is passed to it in order, in chunks, on the calling thread (the
    /// header is not: see [`Sweep::csv_header`]); memory stays bounded whatever the sweep's
    /// size, and the first error `csv` returns stops the sweep. `progress` counts the
    /// configurations done.
    pub fn run<E>(
        &self,
        pool: Option<&rayon::ThreadPool>,
        mut csv: Option<CsvSink<'_, E>>,
        progress: &AtomicU64,
    ) -> Result<SweepSummary, E> {
        let vehicles = self.scenario.vehicles.len();
        let chunk: u64 = if csv.is_some() { 1024 } else { 1 << 17 };
        let chunks = self.combinations.div_ceil(chunk);
        let window = study::window(pool);
        let lines = csv.is_some();
        let plan = self.plan(self.order(lines));
        let part = |c: u64| {
            let range = c * chunk..((c + 1) * chunk).min(self.combinations);
            let done = (range.end - range.start) * vehicles as u64;
            let part = self.run_range(range, lines, &plan);
            progress.fetch_add(done, Ordering::Relaxed);
            part
        };
        let merge = |a: Vec<Tally>, b: Vec<Tally>| -> Vec<Tally> {
            a.into_iter()
                .zip(b)
                .map(|(a, b)| a.merge(b, &plan.ranks))
                .collect()
        };
        let Some(csv) = csv.as_mut() else {
            // Without lines nothing needs to go out in order: every chunk in one parallel
            // pass, the tallies merged as they finish.
            let empty = || vec![Tally::EMPTY; vehicles];
            let all = || study::merged(chunks, |c| part(c).0, empty, merge);
            let total = pool.map_or_else(all, |pool| pool.install(all));
            return Ok(self.summary(&total, &plan.order));
        };
        let mut total = vec![Tally::EMPTY; vehicles];
        // The window's chunks in parallel; their lines then go out in order, so at most a
        // window of chunks is ever held.
        let none = study::Pool::default();
        study::in_order(
            (chunks, window, pool),
            (&none, &|| ()),
            |_, c| part(c),
            |(tallies, text)| {
                total = merge(std::mem::take(&mut total), tallies);
                csv(&text)
            },
        )?;
        Ok(self.summary(&total, &plan.order))
    }

    fn summary(&self, tallies: &[Tally], order: &[usize]) -> SweepSummary {
        let vehicles: Vec<VehicleSummary> = self
            .scenario
            .vehicles
            .iter()
            .zip(tallies)
            .map(|(v, t)| VehicleSummary {
                name: v.name().to_owned(),
                evaluated: t.evaluated,
                skipped: t.skipped,
                go: t.go,
                best: t.best.map(|(dpw, combo)| {
                    let index = self.decode(combo, order);
                    (
                        dpw,
                        self.axes
                            .iter()
                            .zip(index)
                            .map(|(a, k)| a.value(k))
                            .collect(),
                    )
                }),
            })
            .collect();
        SweepSummary {
            configs: self.configs(),
            skipped: vehicles.iter().map(|v| v.skipped).sum(),
            vehicles,
        }
    }

    /// The axis indices of a combination: the last axis varies fastest.
    /// The axis indices (in the axes' own order) of a combination numbered in the iteration
    /// `order` (a permutation of the axes, its last axis varying fastest).
    fn decode(&self, combo: u64, order: &[usize]) -> Vec<u32> {
        let counts: Vec<u32> = self.axes.iter().map(|a| a.count).collect();
        study::odometer(&counts, order, combo)
    }

    /// The plan of an iteration in `order`.
    fn plan(&self, order: Vec<usize>) -> Plan {
        let axes = order.len();
        let mut position = vec![0; axes];
        for (p, &a) in order.iter().enumerate() {
            position[a] = p;
        }
        let inner_count = order.last().map_or(1, |&a| self.axes[a].count as usize);
        let vehicles = self
            .scenario
            .vehicles
            .iter()
            .map(|vehicle| self.vehicle_plan(vehicle, &position, inner_count))
            .collect();
        let soil = |a: usize| matches!(self.axes[a].path, SweepPath::Soil(_));
        let operating = |a: usize| matches!(self.axes[a].path, SweepPath::Operating(_));
        Plan {
            soil_last: last_position(&position, soil),
            operating_last: last_position(&position, operating),
            operating_outer_last: last_position(&position, |a| {
                operating(a) && position[a] + 1 < axes
            }),
            ranks: Ranks::new(&self.axes, &order),
            order,
            position,
            inner_count,
            vehicles,
        }
    }

    /// How `vehicle`'s evaluation depends on an iteration that puts axis a at `position[a]`
    /// and whose innermost axis has `inner_count` values.
    fn vehicle_plan(
        &self,
        vehicle: &Vehicle,
        position: &[usize],
        inner_count: usize,
    ) -> VehiclePlan {
        let axes = position.len();
        let touches = |path: &SweepPath| match path {
            SweepPath::Vehicle(name, _) => name.as_deref().is_none_or(|n| n == vehicle.name()),
            _ => true,
        };
        let diameter_axis = self.axes.iter().any(|a| {
            matches!(a.path, SweepPath::Vehicle(_, VehicleField::Diameter)) && touches(&a.path)
        });
        let staged = self.staged
            && self.set == RowSet::ClosedForm
            && self.scenario.operating.compaction() == Compaction::Spreadsheet
            && vehicle.diameter().is_none()
            && !(diameter_axis && vehicle.kind() == bekker_vehicle::Kind::Wheeled);
        let stage = |kind: StageKind| {
            StagePlan::new(
                (0..axes)
                    .filter(|&a| {
                        let path = &self.axes[a].path;
                        touches(path) && feeds(path, kind)
                    })
                    .map(|a| position[a]),
                axes,
                inner_count,
                MAX_SLOTS,
            )
        };
        let (terms, geometry, kinematics, load) = (
            stage(StageKind::Terms),
            stage(StageKind::Geometry),
            stage(StageKind::Kinematics),
            stage(StageKind::Load),
        );
        let inner_step = axes.saturating_sub(1);
        let moves_vehicle = |a: usize| {
            let path = &self.axes[a].path;
            matches!(path, SweepPath::Vehicle(..)) && touches(path)
        };
        VehiclePlan {
            staged,
            last: last_position(position, moves_vehicle),
            steady: staged
                && [terms, geometry, kinematics, load]
                    .iter()
                    .all(|s| !s.stale(inner_step)),
            terms,
            geometry,
            kinematics,
            load,
        }
    }

    /// Evaluates the combinations of `range`, tallying per vehicle and, when `lines`, writing
    /// their CSV lines.
    fn run_range(
        &self,
        range: std::ops::Range<u64>,
        lines: bool,
        plan: &Plan,
    ) -> (Vec<Tally>, String) {
        walk::Walk::new(self, plan, lines, range.start).run(range)
    }

    /// Fills the stages one vehicle's configuration reads, when they are not already, and
    /// returns its load and kinematics; `None` for a configuration the report would refuse.
    /// The configuration is the axes' `values` at the innermost axis's index `inner`, on the
    /// soil `context` at the operating point `operating`.
    #[inline]
    fn fill_stages<'k>(
        &self,
        (context, operating): (&SoilContext, &Operating),
        plan: &VehiclePlan,
        kernel: &'k mut Kernel,
        now: &mut Current,
        (values, sweep, inner): (&[f64], &Plan, usize),
    ) -> Option<(&'k Load, &'k Kinematics)> {
        // The load first: it depends on every vehicle value, so a vehicle that one of them
        // makes invalid has no load, and the other stages are then never asked for.
        let Kernel {
            terms,
            geometry,
            kinematics,
            load,
            ..
        } = kernel;
        let load = load.get(plan.load.slot(inner), || {
            if !self.apply(now, values, sweep) {
                return None;
            }
            let geometry = geometry.get(plan.geometry.slot(inner), || {
                Geometry::new(context, &now.vehicle).ok()
            })?;
            let terms = terms.get(plan.terms.slot(inner), || {
                Some(VehicleTerms::new(operating, &now.vehicle))
            })?;
            Load::with_terms(context, operating, &now.vehicle, geometry, terms).ok()
        })?;
        let kinematics = kinematics.get(plan.kinematics.slot(inner), || {
            if !self.apply(now, values, sweep) {
                return None;
            }
            Kinematics::new(context, operating, &now.vehicle).ok()
        })?;
        Some((load, kinematics))
    }

    /// Brings a vehicle up to date with the axes' `values`: only the values that moved since
    /// the last call, unless an invalid value left it partly applied. False when a value is
    /// invalid for it (the configuration is then skipped).
    fn apply(&self, now: &mut Current, values: &[f64], plan: &Plan) -> bool {
        if let Some(moved) = now.moved.take() {
            let from = if now.whole { moved } else { 0 };
            let units = self.scenario.units;
            now.whole = inputs::apply_vehicle(units, &mut now.vehicle, &self.paths, values, |a| {
                plan.position[a] < from
            });
        }
        now.whole
    }

    fn write_line(
        &self,
        text: &mut String,
        name: &str,
        values: &[f64],
        rows: &Rows,
        units: UnitSystem,
    ) {
        text.push_str(&csv_field(name));
        for value in values {
            let _ = write!(text, ",{value}");
        }
        for &row in self.rows {
            match rows.get(row) {
                Some(value) => {
                    let _ = write!(text, ",{}", row.dimension().from_internal(value, units));
                }
                None => text.push(','),
            }
        }
        text.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bekker_files::{FileFormat, parse_scenario};
    use proptest::prelude::*;
    use proptest::test_runner::FileFailurePersistence;

    /// The golden case's soil and vehicles, a bare track (no WES data, no grousers, one track)
    /// and a rover on rigid wheels (the report's own path), with or without Janosi's K.
    fn scenario(janosi: bool) -> Scenario {
        let k = if janosi { "shear_modulus_k = 2" } else { "" };
        let text = format!(
            r#"units = "imperial"
[soil]
cohesion = 0.2
friction_angle_deg = 30
kc = 20
kphi = 3
n = 0.9
k1 = 0.3
k2 = 2.0
{k}
unit_weight = 0.06
cone_depth = 1
[operating]
slip = 0.2
x = 9
[[vehicle]]
name = "tracked"
kind = "track"
weight = 900
width = 3
length = 25
count = 2
grouser_height = 2
[vehicle.wes]
bogies = 0
shoe_area = 12
clearance = 5
horsepower = 15
transmission = "automatic"
[[vehicle]]
name = "wheeled"
kind = "wheeled"
weight = 900
width = 4
length = 6
axles = 2
grouser_height = 2
x = 12
[vehicle.wes]
radius = 10
clearance = 5
horsepower = 15
transmission = "automatic"
chains = false
[[vehicle]]
name = "bare"
kind = "track"
weight = 400
width = 5
length = 20
count = 1
[[vehicle]]
name = "rover"
kind = "wheeled"
weight = 300
width = 4
length = 5
axles = 3
diameter = 20
"#
        );
        parse_scenario(&text, FileFormat::Toml).unwrap()
    }

    /// Axis paths with ranges that reach invalid values (a negative weight, a slip above 1, x
    /// beyond a track, K2 below 1, ...).
    const POOL: [(&str, f64, f64); 22] = [
        ("soil.cohesion", -0.1, 0.6),
        ("soil.friction_angle_deg", 0.0, 40.0),
        ("soil.kc", 0.0, 40.0),
        ("soil.kphi", -1.0, 10.0),
        ("soil.n", 0.2, 1.5),
        ("soil.k1", 0.0, 1.0),
        ("soil.k2", 0.5, 3.0),
        ("operating.slip", -0.1, 1.1),
        ("operating.x", 0.0, 30.0),
        ("operating.slope_deg", 0.0, 30.0),
        ("vehicle.weight", -100.0, 2000.0),
        ("vehicle.width", 0.0, 6.0),
        ("vehicle.length", 0.0, 30.0),
        ("vehicle.grouser_height", -1.0, 3.0),
        ("vehicle.diameter", 5.0, 30.0),
        ("vehicle[tracked].weight", 200.0, 1000.0),
        ("vehicle[bare].length", 10.0, 30.0),
        ("vehicle[wheeled].width", 1.0, 8.0),
        ("vehicle.internal_resistance", -0.1, 0.3),
        ("soil.theta_m_a0", 0.0, 0.9),
        ("soil.theta_m_a1", 0.0, 0.5),
        ("soil.slip_sinkage_n1", -0.1, 0.5),
    ];

    fn axes() -> impl Strategy<Value = Vec<Axis>> {
        proptest::collection::vec((0..POOL.len(), 0.0f64..1.0, 0.0f64..1.0, 1u32..5), 0..5)
            .prop_map(|picks| {
                let mut axes: Vec<Axis> = Vec::new();
                for (i, a, b, count) in picks {
                    let (path, lo, hi) = POOL[i];
                    let (start, end) = (lo + (hi - lo) * a, lo + (hi - lo) * b);
                    let axis = Axis::parse(&format!("{path}={start}..{end}:{count}")).unwrap();
                    if !axes.iter().any(|b| overlap(&axis.path, &b.path)) {
                        axes.push(axis);
                    }
                }
                axes
            })
    }

    fn csv(sweep: &Sweep) -> (SweepSummary, String) {
        let mut text = String::new();
        let mut sink = |chunk: &str| -> Result<(), ()> {
            text.push_str(chunk);
            Ok(())
        };
        let summary = sweep
            .run(None, Some(&mut sink), &AtomicU64::new(0))
            .unwrap();
        (summary, text)
    }

    fn summary(sweep: &Sweep) -> SweepSummary {
        sweep.run::<()>(None, None, &AtomicU64::new(0)).unwrap()
    }

    /// The order of `axes` axes numbered `pick` (modulo their number of orders): each axis in
    /// turn taken from those left by the digits of `pick` in the factorial base.
    fn shuffled(axes: usize, mut pick: u64) -> Vec<usize> {
        let mut left: Vec<usize> = (0..axes).collect();
        let mut order = Vec::new();
        while !left.is_empty() {
            let i = (pick % left.len() as u64) as usize;
            pick /= left.len() as u64;
            order.push(left.remove(i));
        }
        order
    }

    /// Runs `sweep` in every order of its axes against its reference (every vehicle through
    /// the report's own code): the tallies of each order equal, and so do those of two parts
    /// cut at `cut` (a chunk that starts inside a block walks it segment by segment), merged.
    /// Returns each order's tallies and plan, for the caller's own checks.
    fn every_order(sweep: &Sweep, cut: u64) -> Vec<(Vec<Tally>, Plan)> {
        let reference = Sweep {
            staged: false,
            ..sweep.clone()
        };
        let axes = sweep.axes.len();
        let orders: u64 = (1..=axes as u64).product();
        let all = 0..sweep.combinations;
        (0..orders)
            .map(|pick| {
                let plan = sweep.plan(shuffled(axes, pick));
                let (tallies, _) = sweep.run_range(all.clone(), false, &plan);
                let (expected, _) = reference.run_range(all.clone(), false, &plan);
                assert_eq!(tallies, expected, "order {:?}", plan.order);
                let (head, _) = sweep.run_range(0..cut, false, &plan);
                let (tail, _) = sweep.run_range(cut..sweep.combinations, false, &plan);
                let merged: Vec<Tally> = head
                    .into_iter()
                    .zip(tail)
                    .map(|(h, t)| h.merge(t, &plan.ranks))
                    .collect();
                assert_eq!(merged, tallies, "order {:?}", plan.order);
                (tallies, plan)
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 200,
            failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
                "proptest-regressions/sweep.txt",
            ))),
            ..ProptestConfig::default()
        })]

        /// The staged path gives the report's own rows, to the bit, and the same skips, GO
        /// counts and best configurations, in the CSV order and in the reordered one.
        #[test]
        fn the_staged_path_is_the_reports_own(
            axes in axes(), janosi in any::<bool>(), split in 0.0f64..1.0, staged_only in any::<bool>(),
            tabulated in any::<bool>(), shuffle in any::<u64>(),
        ) {
            // Without the rover (the report's own path) every vehicle is staged, and an
            // innermost soil axis the batch kernel reads is tallied a segment at a time. The
            // spreadsheet's tabulated peak gives τ/τmax above 1 near S_m.
            let mut scenario = scenario(janosi);
            if staged_only {
                scenario.vehicles.retain(|v| v.name() != "rover");
            }
            if tabulated {
                scenario.operating = scenario
                    .operating
                    .with_peak_rule(bekker_shear::PeakRule::Tabulated { step: 0.1 });
            }
            let sweep = Sweep::new(scenario, axes, false).unwrap();
            let reference = Sweep { staged: false, ..sweep.clone() };
            let (staged_summary, staged_text) = csv(&sweep);
            let (reference_summary, reference_text) = csv(&reference);
            prop_assert_eq!(&staged_text, &reference_text);
            prop_assert_eq!(&staged_summary, &reference_summary);
            prop_assert_eq!(summary(&sweep), summary(&reference));
            // A part of the sweep that starts anywhere (a chunk's start) starts afresh.
            for lines in [true, false] {
                let plan = sweep.plan(sweep.order(lines));
                let cut = (split * sweep.combinations as f64) as u64;
                let (whole, whole_text) = sweep.run_range(0..sweep.combinations, lines, &plan);
                let (head, head_text) = sweep.run_range(0..cut, lines, &plan);
                let (tail, tail_text) = sweep.run_range(cut..sweep.combinations, lines, &plan);
                let merged: Vec<Tally> = head.into_iter().zip(tail).map(|(h, t)| h.merge(t, &plan.ranks)).collect();
                prop_assert_eq!(merged, whole);
                prop_assert_eq!(head_text + &tail_text, whole_text);
            }
            // Any order of the iteration (the planner's choice is one of them) gives the
            // reference's tallies.
            let plan = sweep.plan(shuffled(sweep.axes.len(), shuffle));
            let all = 0..sweep.combinations;
            prop_assert_eq!(
                sweep.run_range(all.clone(), false, &plan),
                reference.run_range(all, false, &plan)
            );
        }
    }

    #[test]
    fn a_tractive_force_above_the_soil_strength_is_counted_as_the_report_counts_it() {
        // Under the tabulated peak, x = 12.6724 in puts S = i·x where τ/τmax exceeds 1 (a
        // review found the batch's factors refused above 1, and a segment skipped that the
        // report evaluates).
        let mut scenario = scenario(false);
        scenario.vehicles.retain(|v| v.name() != "rover");
        scenario.operating = scenario
            .operating
            .with_peak_rule(bekker_shear::PeakRule::Tabulated { step: 0.1 })
            .with_x(12.6724)
            .unwrap();
        let axes = vec![Axis::parse("soil.kc=10..30:5").unwrap()];
        let sweep = Sweep::new(scenario, axes, false).unwrap();
        let reference = Sweep {
            staged: false,
            ..sweep.clone()
        };
        let staged = summary(&sweep);
        assert_eq!(staged, summary(&reference));
        assert_eq!(staged.vehicles[0].evaluated, 5);
    }

    #[test]
    fn si_soil_axes_are_the_reports_own() {
        // In SI a lane's kc and kφ convert with its n: the batch's lanes are converted one by
        // one, and must give the report's tallies with every innermost soil axis (with
        // invalid values: kc and kφ from 0, n from 0, c below 0).
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../examples/spreadsheet-si.toml"),
        )
        .unwrap();
        let scenario = parse_scenario(&text, FileFormat::Toml).unwrap();
        for inner in [
            "soil.kphi=0..600000:7",
            "soil.kc=0..100000:6",
            "soil.n=0..1.5:5",
            "soil.cohesion=-100..3000:5",
            "soil.friction_angle_deg=0..95:6",
        ] {
            let path = |a: &str| a.split('=').next().map(str::to_owned);
            let axes: Vec<Axis> = ["soil.n=0.5..1.2:3", "soil.kc=0..100000:3"]
                .into_iter()
                .filter(|a| path(a) != path(inner))
                .chain([inner])
                .map(|a| Axis::parse(a).unwrap())
                .collect();
            let sweep = Sweep::new(scenario.clone(), axes, false).unwrap();
            let reference = Sweep {
                staged: false,
                ..sweep.clone()
            };
            assert_eq!(summary(&sweep), summary(&reference), "{inner}");
            assert_eq!(csv(&sweep), csv(&reference), "{inner}");
        }
    }

    #[test]
    fn extreme_weights_are_skipped_as_the_report_skips_them() {
        // Subnormal weights, which the pulls' bound (`Pulls::all_finite`) cannot settle, so
        // that they take the full finiteness test; and weights up to where the compaction
        // resistance overflows. Rows that overflow must be skipped exactly as the report's
        // own path skips them.
        for weights in [
            "vehicle.weight=1e-320..1e-300:7",
            "vehicle.weight=1e120..1e150:40",
        ] {
            let axes = vec![
                Axis::parse(weights).unwrap(),
                Axis::parse("operating.slip=0..1:3").unwrap(),
                Axis::parse("soil.kc=0..40:3").unwrap(),
            ];
            let sweep = Sweep::new(scenario(true), axes, false).unwrap();
            let reference = Sweep {
                staged: false,
                ..sweep.clone()
            };
            assert_eq!(summary(&sweep), summary(&reference), "{weights}");
            assert_eq!(csv(&sweep), csv(&reference), "{weights}");
            // Every order: with the slip innermost a segment shares one load, and its
            // configurations count as one run only where the pulls' bound settles them.
            for pick in 0..6 {
                let plan = sweep.plan(shuffled(3, pick));
                let all = 0..sweep.combinations;
                let tallies = sweep.run_range(all.clone(), false, &plan);
                assert_eq!(tallies, reference.run_range(all, false, &plan), "{weights}");
            }
        }
    }

    #[test]
    fn a_run_of_one_load_counts_only_where_its_pulls_are_finite() {
        // Weights near the largest double on a stiff soil: the load's rows are finite, but
        // under the tabulated peak τ/τmax exceeds 1 near S_m, so that some slips' tractive
        // force overflows. With the slip innermost a segment shares one load and is counted
        // as one run only where the pulls' bound settles it; the others must be skipped
        // exactly as the report skips them.
        let mut scenario = scenario(false);
        scenario.vehicles.retain(|v| v.name() == "bare");
        scenario.operating = scenario
            .operating
            .with_peak_rule(bekker_shear::PeakRule::Tabulated { step: 0.1 })
            .with_x(12.6724)
            .unwrap();
        let axes: Vec<Axis> = [
            "vehicle.weight=1.03784e308..1.03789e308:30",
            "soil.kphi=1e306..1e307:3",
            "soil.friction_angle_deg=60..60:1",
            "operating.slip=0..1:41",
        ]
        .into_iter()
        .map(|a| Axis::parse(a).unwrap())
        .collect();
        let sweep = Sweep::new(scenario, axes, false).unwrap();
        // Every order: with the slip innermost and the weight or φ next a run of a segment,
        // with kφ next a block of the kernel's lanes (`lanes::Batched::tally_block`).
        let mut blocks = 0;
        for (tallies, plan) in every_order(&sweep, 100) {
            blocks += usize::from(lanes::Batched::block_axis(&sweep, &plan).is_some());
            // Both kinds are there: runs that count and configurations that overflow.
            let tally = tallies[0];
            assert!(tally.evaluated > 0 && tally.skipped > 0, "{tally:?}");
        }
        assert!(blocks > 0);
    }

    #[test]
    fn blocks_of_two_soil_axes_are_the_reports_own() {
        // Invalid soils inside blocks (kφ below 0, n = 0, kc and kφ both 0), blocks longer
        // than one batch (300 kc values: parts of three runs), in the internal system and in
        // SI (where each lane converts with its n): in every order the tallies are the
        // report's, and parts of the sweep that start inside a block agree.
        let si = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../examples/spreadsheet-si.toml"),
        )
        .unwrap();
        let cases = [
            (
                scenario(true),
                ["soil.kphi=10..-1:5", "soil.kc=0..40:300", "soil.n=0..1.5:4"],
            ),
            (
                scenario(false),
                [
                    "soil.kphi=0..10:5",
                    "soil.kc=0..40:3",
                    "soil.friction_angle_deg=0..95:4",
                ],
            ),
            (
                parse_scenario(&si, FileFormat::Toml).unwrap(),
                [
                    "soil.kphi=0..600000:4",
                    "soil.n=0..1.5:5",
                    "soil.cohesion=-100..3000:3",
                ],
            ),
        ];
        for (mut scenario, paths) in cases {
            scenario.vehicles.retain(|v| v.name() != "rover");
            let axes: Vec<Axis> = paths.iter().map(|a| Axis::parse(a).unwrap()).collect();
            let sweep = Sweep::new(scenario, axes, false).unwrap();
            let reference = Sweep {
                staged: false,
                ..sweep.clone()
            };
            let orders = every_order(&sweep, sweep.combinations / 3 + 7);
            let soil_block = |(_, plan): &(_, Plan)| lanes::Batched::soil_block_axis(&sweep, plan);
            assert_eq!(orders.iter().filter_map(soil_block).count(), 6, "{paths:?}");
            assert_eq!(summary(&sweep), summary(&reference));
        }
    }

    #[test]
    fn of_equal_dp_per_weight_a_soil_block_reports_the_first_in_the_axes_order() {
        // A review's case: the compaction resistance of the bare track falls below half an
        // ulp of its thrust at kc = 1e25 or n = 0.005, so that three of the four
        // configurations have the same DP/W to the bit. The planner iterates n outside kc
        // (one soil block, two runs of kc); the first in the axes' order (kc first, the last
        // axis fastest) is kc = 10, n = 0.005, not the block's first lane of that DP/W.
        let mut scenario = scenario(false);
        scenario.vehicles.retain(|v| v.name() == "bare");
        let axes = vec![
            Axis::parse("soil.kc=10..1e25:2").unwrap(),
            Axis::parse("soil.n=0.9..0.005:2").unwrap(),
        ];
        let sweep = Sweep::new(scenario, axes, false).unwrap();
        let plan = sweep.plan(sweep.order(false));
        assert_eq!(plan.order, [1, 0]);
        assert!(lanes::Batched::soil_block_axis(&sweep, &plan).is_some());
        let reference = Sweep {
            staged: false,
            ..sweep.clone()
        };
        let best = summary(&sweep).vehicles[0].best.clone();
        assert_eq!(best, summary(&reference).vehicles[0].best);
        let n_last = sweep.axes[1].value(1);
        assert_eq!(best.map(|(_, at)| at), Some(vec![10.0, n_last]));
    }

    #[test]
    fn an_axis_of_no_values_is_refused() {
        let mut axis = Axis::parse("soil.kc=1..2:2").unwrap();
        axis.count = 0;
        let axes = vec![axis, Axis::parse("soil.kphi=1..2:2").unwrap()];
        let error = Sweep::new(scenario(false), axes, false).unwrap_err();
        assert!(error.to_string().contains("COUNT 0"), "{error}");
    }

    #[test]
    fn blocks_of_a_soil_axis_and_the_slip_are_the_reports_own() {
        // Invalid values on every axis (a negative weight, kφ below 0 after a valid first
        // value, slips outside [0, 1] or not), with and without Janosi's K: in every order the
        // tallies are the report's, and some orders run blocks along a soil axis, where the
        // best DP/W lies in a block's run.
        for (janosi, slips) in [(false, "-0.1..1.1:7"), (true, "0..1:7"), (false, "0..1:7")] {
            let mut scenario = scenario(janosi);
            scenario.vehicles.retain(|v| v.name() != "rover");
            let slip = format!("operating.slip={slips}");
            let axes: Vec<Axis> = [
                "vehicle.weight=-100..2000:4",
                "soil.kphi=10..-1:5",
                &slip,
                "soil.kc=0..40:3",
            ]
            .into_iter()
            .map(|a| Axis::parse(a).unwrap())
            .collect();
            let sweep = Sweep::new(scenario, axes, false).unwrap();
            let reference = Sweep {
                staged: false,
                ..sweep.clone()
            };
            let orders = every_order(&sweep, 50);
            let block = |(_, plan): &(_, Plan)| lanes::Batched::block_axis(&sweep, plan);
            assert_eq!(orders.iter().filter_map(block).count(), 4);
            assert_eq!(summary(&sweep), summary(&reference));
        }
    }

    #[test]
    fn an_inner_axis_too_long_for_slots_is_recomputed_at_every_step() {
        let axes = vec![
            Axis::parse("vehicle.weight=-10..2000:5000").unwrap(),
            Axis::parse("operating.slip=0.1..0.3:2").unwrap(),
        ];
        let sweep = Sweep::new(scenario(true), axes, false).unwrap();
        // The weight innermost (the planner puts the slip there: see the next test).
        let plan = sweep.plan(vec![1, 0]);
        assert!(!plan.vehicles[0].load.inner);
        let reference = Sweep {
            staged: false,
            ..sweep.clone()
        };
        let all = 0..sweep.combinations;
        let tallies = sweep.run_range(all.clone(), false, &plan);
        assert_eq!(tallies, reference.run_range(all, false, &plan));
        assert_eq!(summary(&sweep), summary(&reference));
    }

    #[test]
    fn the_order_puts_innermost_what_saves_most_work() {
        // Workload W (`docs/bench/pairs.py`): the slip moves only the kinematics, so with it
        // innermost a segment is one run of equal DP/W, and the weight and length outside
        // kφ keep the vehicle's terms for every kφ (in the order by the cost of a change,
        // kφ outermost and the weight innermost, the terms were computed for every load).
        let axes: Vec<Axis> = [
            "vehicle.weight=200..2000:100",
            "operating.slip=0.01..1:100",
            "soil.kphi=0.5..10:100",
            "vehicle.length=10..30:10",
        ]
        .into_iter()
        .map(|a| Axis::parse(a).unwrap())
        .collect();
        let mut scenario = scenario(false);
        scenario.vehicles.retain(|v| v.name() != "rover");
        let sweep = Sweep::new(scenario.clone(), axes, false).unwrap();
        assert_eq!(sweep.order(false), [3, 0, 2, 1]);
        assert_eq!(sweep.order(true), [0, 1, 2, 3]);
        // The soil-axis sweep: one batch of the kernel along kφ or kc (not along n, whose
        // lanes each need their cone terms).
        let axes: Vec<Axis> = [
            "soil.kphi=0.5..10:100",
            "soil.kc=1..40:100",
            "soil.n=0.5..1.5:50",
        ]
        .into_iter()
        .map(|a| Axis::parse(a).unwrap())
        .collect();
        let sweep = Sweep::new(scenario, axes, false).unwrap();
        assert!(matches!(sweep.order(false).last(), Some(0 | 1)));
    }

    #[test]
    fn axes_that_set_the_same_value_are_refused() {
        for (a, b) in [
            ("soil.kc=1..2:2", "soil.kc=3..4:2"),
            ("vehicle.weight=1..2:2", "vehicle[tracked].weight=3..4:2"),
            ("vehicle[bare].length=1..2:2", "vehicle[bare].length=3..4:2"),
        ] {
            let axes = vec![Axis::parse(a).unwrap(), Axis::parse(b).unwrap()];
            let err = Sweep::new(scenario(true), axes, false).unwrap_err();
            assert!(err.to_string().contains("already sets"), "{a} {b}: {err}");
        }
        // Different vehicles' weights, or different fields, are independent.
        let axes = vec![
            Axis::parse("vehicle[tracked].weight=1..2:2").unwrap(),
            Axis::parse("vehicle[bare].weight=3..4:2").unwrap(),
            Axis::parse("vehicle.length=3..4:2").unwrap(),
        ];
        assert!(Sweep::new(scenario(true), axes, false).is_ok());
    }
}
