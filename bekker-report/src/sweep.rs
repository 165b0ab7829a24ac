//! Design-space sweeps: the Cartesian product of value ranges of a scenario's inputs,
//! evaluated for every vehicle, in parallel, with a bounded memory.
//!
//! The batch path is the report's own: each configuration goes through the same row code as
//! `evaluate`, so a sweep's numbers are `bdtm run`'s to the bit. What depends only on the soil
//! (tan φ, the shear curve's r, S_m and y_max, the cone index) is prepared once per distinct
//! soil and reused while only operating or vehicle values change; vehicles are changed in
//! place of copies that share their name, so no configuration allocates.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicU64, Ordering};

use bekker_soil::units::{kc_from_si, kphi_from_si};
use bekker_soil::{Soil, SoilParams};
use bekker_vehicle::{GearField, Vehicle};
use rayon::prelude::*;
use thiserror::Error;

use crate::evaluate::{RowSet, SoilContext, vehicle_rows};
use crate::render::csv_field;
use crate::rows::{Row, Rows};
use crate::scenario::{Operating, Scenario};
use crate::units::{Dimension, UnitSystem};

/// Why a sweep could not be set up.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A `--vary` specification is malformed.
    #[error("--vary {spec:?}: {message}")]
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

/// A soil input a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SoilField {
    /// c.
    Cohesion,
    /// φ, degrees.
    FrictionAngleDeg,
    /// kc.
    Kc,
    /// kφ.
    Kphi,
    /// n.
    N,
    /// K1.
    K1,
    /// K2.
    K2,
}

/// An operating input a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatingField {
    /// The slip.
    Slip,
    /// The operating x.
    X,
    /// The slope, degrees.
    SlopeDeg,
}

/// A vehicle input a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleField {
    /// The gross weight.
    Weight,
    /// The track or tyre-print width.
    Width,
    /// The track length, or one tyre's print length.
    Length,
    /// The rigid-wheel diameter (wheeled vehicles).
    Diameter,
    /// The grouser or tread height.
    GrouserHeight,
}

/// What an axis varies.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepPath {
    /// A soil input.
    Soil(SoilField),
    /// An operating input.
    Operating(OperatingField),
    /// A vehicle input, of every vehicle (`None`) or of the one named.
    Vehicle(Option<String>, VehicleField),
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
    /// use bekker_report::{Axis, SweepPath, VehicleField};
    /// let axis = Axis::parse("vehicle[rover].weight=200..2000:100")?;
    /// assert_eq!(axis.path, SweepPath::Vehicle(Some("rover".into()), VehicleField::Weight));
    /// assert_eq!((axis.start, axis.end, axis.count), (200.0, 2000.0, 100));
    /// # Ok::<(), bekker_report::SweepError>(())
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
        let count: u32 = count
            .trim()
            .parse()
            .ok()
            .filter(|&c| c >= 1)
            .ok_or_else(|| fail(format!("COUNT {count:?} is not a whole number >= 1")))?;
        Ok(Axis {
            path: parse_path(name.trim()).map_err(fail)?,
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

const PATHS: &str = "soil.cohesion, soil.friction_angle_deg, soil.kc, soil.kphi, soil.n, soil.k1, soil.k2, operating.slip, operating.x, operating.slope_deg, vehicle.weight, vehicle.width, vehicle.length, vehicle.diameter, vehicle.grouser_height or vehicle[NAME].FIELD";

fn parse_path(name: &str) -> Result<SweepPath, String> {
    let vehicle_field = |field: &str| match field {
        "weight" => Some(VehicleField::Weight),
        "width" => Some(VehicleField::Width),
        "length" => Some(VehicleField::Length),
        "diameter" => Some(VehicleField::Diameter),
        "grouser_height" => Some(VehicleField::GrouserHeight),
        _ => None,
    };
    let path = match name {
        "soil.cohesion" => SweepPath::Soil(SoilField::Cohesion),
        "soil.friction_angle_deg" => SweepPath::Soil(SoilField::FrictionAngleDeg),
        "soil.kc" => SweepPath::Soil(SoilField::Kc),
        "soil.kphi" => SweepPath::Soil(SoilField::Kphi),
        "soil.n" => SweepPath::Soil(SoilField::N),
        "soil.k1" => SweepPath::Soil(SoilField::K1),
        "soil.k2" => SweepPath::Soil(SoilField::K2),
        "operating.slip" => SweepPath::Operating(OperatingField::Slip),
        "operating.x" => SweepPath::Operating(OperatingField::X),
        "operating.slope_deg" => SweepPath::Operating(OperatingField::SlopeDeg),
        _ => {
            if let Some(field) = name.strip_prefix("vehicle.").and_then(vehicle_field) {
                SweepPath::Vehicle(None, field)
            } else if let Some(rest) = name.strip_prefix("vehicle[") {
                let (vehicle, field) = rest
                    .split_once("].")
                    .ok_or_else(|| format!("expected vehicle[NAME].FIELD, got {name:?}"))?;
                let field = vehicle_field(field).ok_or_else(|| {
                    format!("{field:?} is not a vehicle field a sweep can vary: weight, width, length, diameter or grouser_height")
                })?;
                SweepPath::Vehicle(Some(vehicle.to_owned()), field)
            } else {
                return Err(format!("unknown PATH {name:?}: allowed {PATHS}"));
            }
        }
    };
    Ok(path)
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

    fn merge(self, other: Tally) -> Tally {
        let best = match (self.best, other.best) {
            (Some(a), Some(b)) => Some(if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) {
                b
            } else {
                a
            }),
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

/// Where a sweep's CSV lines go: called with each chunk of lines, in order.
pub type CsvSink<'a, E> = &'a mut dyn FnMut(&str) -> Result<(), E>;

/// A prepared sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    scenario: Scenario,
    axes: Vec<Axis>,
    /// Every axis's values, computed once.
    tables: Vec<Vec<f64>>,
    combinations: u64,
    rows: &'static [Row],
    set: RowSet,
}

/// The rows a sweep computes by default: every row with a closed form (all but the
/// gradeability and the optimum slip, which are found iteratively).
const CLOSED_FORM: [Row; 30] = {
    let mut rows = [Row::ContactArea; 30];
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

/// One memoised value: recomputed only when its key changes.
#[derive(Debug, Clone, Copy)]
struct Memo {
    key: (u64, u64),
    value: f64,
}

impl Memo {
    /// No key: inputs are never NaN with these bits, so the first look-up computes.
    const EMPTY: Memo = Memo {
        key: (u64::MAX, u64::MAX),
        value: 0.0,
    };

    fn get(&mut self, key: (u64, u64), compute: impl FnOnce() -> f64) -> f64 {
        if self.key != key {
            self.key = key;
            self.value = compute();
        }
        self.value
    }
}

/// A direct-mapped cache of a function's values: each key has one slot, chosen by a hash, and
/// a slot keeps the last key that landed in it. It remembers every value of an input that
/// takes only a few thousand distinct values over a sweep (a slip times a length, say), in
/// whatever order the sweep visits them.
#[derive(Debug, Clone)]
struct Table {
    slots: Box<[([u64; 4], f64)]>,
}

impl Table {
    /// Slots: a power of two.
    const SLOTS: usize = 4096;

    fn new() -> Table {
        Table {
            slots: vec![([u64::MAX; 4], 0.0); Table::SLOTS].into_boxed_slice(),
        }
    }

    fn get(&mut self, key: [u64; 4], compute: impl FnOnce() -> f64) -> f64 {
        let mixed =
            key[0] ^ key[1].rotate_left(17) ^ key[2].rotate_left(31) ^ key[3].rotate_left(47);
        let hash = mixed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let slot = &mut self.slots[(hash >> 52) as usize & (Table::SLOTS - 1)];
        if slot.0 != key {
            *slot = (key, compute());
        }
        slot.1
    }
}

/// The memoised pieces of one vehicle's rows: the logarithms, the arccot of the grousers and
/// the shear kernels, each keyed by exactly the inputs it depends on.
#[derive(Debug, Clone)]
struct Memos {
    ln_load: Table,
    ln_length: Table,
    ln_pressure: Table,
    ln_modulus: Memo,
    ln_stiffness: Memo,
    arccot: Memo,
    force: Table,
    mean: Table,
    janosi: Table,
}

impl Memos {
    fn new() -> Memos {
        Memos {
            ln_load: Table::new(),
            ln_length: Table::new(),
            ln_pressure: Table::new(),
            ln_modulus: Memo::EMPTY,
            ln_stiffness: Memo::EMPTY,
            arccot: Memo::EMPTY,
            force: Table::new(),
            mean: Table::new(),
            janosi: Table::new(),
        }
    }
}

/// The closed-form rows of one vehicle, as [`vehicle_rows`] computes them with
/// `RowSet::ClosedForm`, the same operations in the same order (so the same bits), with every
/// logarithm and shear kernel reused while its inputs do not change. `soil_version` changes
/// whenever `context` does. Vehicles with rigid wheels take the report's own path. Returns
/// false for a configuration the report would refuse.
fn fast_rows(
    context: &SoilContext,
    soil_version: u64,
    operating: &Operating,
    vehicle: &Vehicle,
    memos: &mut Memos,
    rows: &mut Rows,
) -> bool {
    if vehicle.diameter().is_some()
        || operating.compaction() != crate::scenario::Compaction::Spreadsheet
    {
        return vehicle_rows(context, operating, vehicle, RowSet::ClosedForm, None, rows).is_ok();
    }
    let Ok(cone_index) = context.cone_index else {
        return false;
    };
    let Ok(x) = vehicle.evaluation_x(operating.x()) else {
        return false;
    };
    let (soil, shear) = (&context.soil, &context.shear);
    let bevameter = soil.bevameter();
    let footprint = vehicle.footprint();
    let (b, l) = (footprint.width, footprint.length);
    let weight = vehicle.weight();
    let (cos, sin) = operating.slope_cos_sin();
    let soil_weight = weight * cos;
    let grade = weight * sin;
    let area = f64::from(footprint.count) * b * l;
    let slip = operating.slip().get();
    let c = soil.mohr_coulomb().cohesion();
    let tan = soil.mohr_coulomb().friction().tan();
    let cohesion = area * c;
    let friction = soil_weight * tan;
    let thrust = bekker_soil::Thrust {
        cohesion,
        friction,
        total: cohesion + friction,
    };
    let pressure = soil_weight / area;
    let strength = c + pressure * tan;
    let version = soil_version;
    let u = shear.k1() * slip * x;
    let force = strength
        * memos
            .force
            .get([u.to_bits(), version, 0, 0], || shear.normalized_at(u));
    let big_u = shear.k1() * slip * l;
    let effort = strength
        * memos.mean.get([big_u.to_bits(), version, 0, 0], || {
            shear.mean_normalized_at(big_u)
        });
    let ln_modulus = memos.ln_modulus.get((b.to_bits(), version), || {
        (bevameter.kc() / b + bevameter.kphi()).ln()
    });
    let ln_pressure = memos
        .ln_pressure
        .get([pressure.to_bits(), 0, 0, 0], || pressure.ln());
    let sinkage = bevameter.sinkage_from_logs(ln_pressure, ln_modulus);
    let ln_load = memos
        .ln_load
        .get([soil_weight.to_bits(), 0, 0, 0], || soil_weight.ln());
    let ln_length = memos.ln_length.get([l.to_bits(), 0, 0, 0], || l.ln());
    let ln_stiffness = memos.ln_stiffness.get((b.to_bits(), version), || {
        (bevameter.kc() + b * bevameter.kphi()).ln()
    });
    let resistance = bevameter.compaction_from_logs(ln_load, ln_length, ln_stiffness);
    let h = vehicle.grouser_height();
    let arccot = memos.arccot.get((b.to_bits(), h.to_bits()), || b.atan2(h));
    let drawbar_pull = thrust.total - resistance - grade;
    let grouser_pull = thrust.with_grousers(h / b, arccot) - resistance - grade;
    let tractive_pull = force * area - resistance - grade;
    *rows = Rows::default();
    let values = [
        (Row::ContactArea, area),
        (Row::ThrustCohesion, thrust.cohesion),
        (Row::ThrustFriction, thrust.friction),
        (Row::ThrustTotal, thrust.total),
        (Row::GroundPressure, pressure),
        (Row::SoilStrength, strength),
        (Row::TractiveForce, force),
        (Row::TractiveEffort, effort),
        (Row::Sinkage, sinkage),
        (Row::CompactionResistance, resistance),
        (Row::DrawbarPull, drawbar_pull),
        (Row::DpPerWeight, drawbar_pull / weight),
        (Row::DrawbarPullGrouser, grouser_pull),
        (Row::DpGrouserPerWeight, grouser_pull / weight),
        (Row::DrawbarPullTractive, tractive_pull),
        (Row::DpTractivePerWeight, tractive_pull / weight),
        (Row::ConeIndex, cone_index),
        (Row::GradeResistance, grade),
    ];
    for (row, value) in values {
        if !value.is_finite() {
            return false;
        }
        rows.set(row, value);
    }
    if let Some(wes) = vehicle.wes_vehicle() {
        let kind = match wes {
            bekker_wes::WesVehicle::Tracked(_) => bekker_wes::VciKind::Tracked,
            bekker_wes::WesVehicle::Wheeled(_) => bekker_wes::VciKind::Wheeled,
        };
        let Ok(mi) = bekker_wes::mobility_index(&wes) else {
            return false;
        };
        let Ok(vci) = bekker_wes::vehicle_cone_index(kind, mi.value) else {
            return false;
        };
        for (row, value) in [
            (Row::MobilityIndex, mi.value),
            (Row::Vci1, vci.one_pass),
            (Row::Vci50, vci.fifty_passes),
            (Row::CiMinusVci1, cone_index - vci.one_pass),
            (Row::CiMinusVci50, cone_index - vci.fifty_passes),
        ] {
            if !value.is_finite() {
                return false;
            }
            rows.set(row, value);
        }
    }
    if let Some(k) = soil.shear_modulus_k() {
        let t = slip * l / k;
        let janosi = thrust.total
            * memos
                .janosi
                .get([t.to_bits(), 0, 0, 0], || bekker_soil::janosi_factor(t));
        let pull = janosi - resistance - grade;
        if !(janosi.is_finite() && pull.is_finite()) {
            return false;
        }
        rows.set(Row::ThrustJanosi, janosi);
        rows.set(Row::DrawbarPullJanosi, pull);
    }
    true
}

/// How expensive it is to change an axis's value: the iteration puts the cheapest innermost,
/// so that the memoised pieces that the outer axes feed are reused most.
fn change_cost(path: &SweepPath) -> u8 {
    match path {
        SweepPath::Vehicle(_, VehicleField::Weight)
        | SweepPath::Vehicle(_, VehicleField::GrouserHeight) => 0,
        SweepPath::Operating(OperatingField::SlopeDeg) => 1,
        SweepPath::Operating(OperatingField::Slip) | SweepPath::Operating(OperatingField::X) => 2,
        SweepPath::Vehicle(_, VehicleField::Length)
        | SweepPath::Vehicle(_, VehicleField::Diameter) => 3,
        SweepPath::Vehicle(_, VehicleField::Width) => 4,
        SweepPath::Soil(_) => 5,
    }
}

impl Sweep {
    /// Prepares the sweep of `axes` over `scenario`. With `all_rows` the iterative rows
    /// (gradeability and optimum slip) are computed too, at a large cost per configuration.
    pub fn new(scenario: Scenario, axes: Vec<Axis>, all_rows: bool) -> Result<Sweep, SweepError> {
        for axis in &axes {
            if let SweepPath::Vehicle(Some(name), _) = &axis.path
                && !scenario.vehicles.iter().any(|v| v.name() == name)
            {
                let names: Vec<&str> = scenario.vehicles.iter().map(Vehicle::name).collect();
                return Err(SweepError::Spec {
                    spec: axis.name.clone(),
                    message: format!(
                        "no vehicle named {name:?}: the scenario has {}",
                        names.join(", ")
                    ),
                });
            }
        }
        let combinations = axes
            .iter()
            .try_fold(1u64, |n, a| n.checked_mul(u64::from(a.count)))
            .filter(|&n| n < (1 << 63))
            .ok_or(SweepError::TooLarge)?;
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
            axes,
            tables,
            combinations,
            rows,
            set,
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
            let _ = write!(header, ",{} [{}]", axis.name, self.axis_unit(&axis.path));
        }
        for row in self.rows {
            let _ = write!(header, ",{} [{}]", row.key(), row.unit_in(units));
        }
        header.push('\n');
        header
    }

    fn axis_unit(&self, path: &SweepPath) -> &'static str {
        let units = self.scenario.units;
        let si = units == UnitSystem::Si;
        match path {
            SweepPath::Soil(SoilField::Cohesion) => Dimension::Pressure.unit(units),
            SweepPath::Soil(SoilField::FrictionAngleDeg)
            | SweepPath::Operating(OperatingField::SlopeDeg) => "deg",
            SweepPath::Soil(SoilField::Kc) => {
                if si {
                    "N/m^(n+1)"
                } else {
                    "lb/in^(n+1)"
                }
            }
            SweepPath::Soil(SoilField::Kphi) => {
                if si {
                    "N/m^(n+2)"
                } else {
                    "lb/in^(n+2)"
                }
            }
            SweepPath::Soil(SoilField::N | SoilField::K2)
            | SweepPath::Operating(OperatingField::Slip) => "-",
            SweepPath::Soil(SoilField::K1) => Dimension::InverseLength.unit(units),
            SweepPath::Operating(OperatingField::X) => Dimension::Length.unit(units),
            SweepPath::Vehicle(_, VehicleField::Weight) => Dimension::Force.unit(units),
            SweepPath::Vehicle(_, _) => Dimension::Length.unit(units),
        }
    }

    /// Runs the sweep on `threads` threads (0: all cores). With `csv`, every configuration's
    /// line is passed to it in order, in chunks (the header is not: see
    /// [`Sweep::csv_header`]); memory stays bounded whatever the sweep's size. `progress`
    /// counts the configurations done.
    pub fn run<E>(
        &self,
        threads: usize,
        mut csv: Option<CsvSink<'_, E>>,
        progress: &AtomicU64,
    ) -> Result<Result<SweepSummary, E>, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let vehicles = self.scenario.vehicles.len();
        let chunk: u64 = if csv.is_some() { 1024 } else { 1 << 17 };
        let chunks = self.combinations.div_ceil(chunk);
        let window = (pool.current_num_threads() as u64 * 4).max(1);
        let lines = csv.is_some();
        let order = self.order(lines);
        let mut total = vec![Tally::EMPTY; vehicles];
        let mut first = 0;
        while first < chunks {
            let last = (first + window).min(chunks);
            // The window's chunks in parallel; their lines then go out in order, so at most a
            // window of chunks is ever held.
            let parts: Vec<(Vec<Tally>, String)> = pool.install(|| {
                (first..last)
                    .into_par_iter()
                    .map(|c| {
                        let range = c * chunk..((c + 1) * chunk).min(self.combinations);
                        let done = (range.end - range.start) * vehicles as u64;
                        let part = self.run_range(range, lines, &order);
                        progress.fetch_add(done, Ordering::Relaxed);
                        part
                    })
                    .collect()
            });
            for (tallies, text) in parts {
                for (t, part) in total.iter_mut().zip(tallies) {
                    *t = t.merge(part);
                }
                if let Some(sink) = csv.as_mut()
                    && let Err(e) = sink(&text)
                {
                    return Ok(Err(e));
                }
            }
            first = last;
        }
        Ok(Ok(self.summary(&total, &order)))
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
    fn decode(&self, mut combo: u64, order: &[usize]) -> Vec<u32> {
        let mut index = vec![0; self.axes.len()];
        for &a in order.iter().rev() {
            let count = u64::from(self.axes[a].count);
            index[a] = (combo % count) as u32;
            combo /= count;
        }
        index
    }

    /// The iteration order: the axes' own when their lines are written (the CSV follows the
    /// user's order, the last axis fastest), else the cheapest to change innermost.
    fn order(&self, lines: bool) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.axes.len()).collect();
        if !lines {
            order.sort_by_key(|&a| std::cmp::Reverse(change_cost(&self.axes[a].path)));
        }
        order
    }

    /// Evaluates the combinations of `range`, tallying per vehicle and, when `lines`, writing
    /// their CSV lines.
    fn run_range(
        &self,
        range: std::ops::Range<u64>,
        lines: bool,
        order: &[usize],
    ) -> (Vec<Tally>, String) {
        let scenario = &self.scenario;
        let units = scenario.units;
        let mut tallies = vec![Tally::EMPTY; scenario.vehicles.len()];
        let mut text = String::new();
        let mut index = self.decode(range.start, order);
        let mut values = vec![0.0; self.axes.len()];
        let mut memos = vec![Memos::new(); scenario.vehicles.len()];
        let mut soil_version = 0u64;
        let base_soil = scenario.soil.params();
        let mut cached: Option<(SoilParams, Option<SoilContext>)> = None;
        let mut vehicles: Vec<Vehicle> = scenario.vehicles.clone();
        let vehicle_axes = self
            .axes
            .iter()
            .any(|a| matches!(a.path, SweepPath::Vehicle(..)));
        let soil_axes = self
            .axes
            .iter()
            .any(|a| matches!(a.path, SweepPath::Soil(..)));
        let operating_axes = self
            .axes
            .iter()
            .any(|a| matches!(a.path, SweepPath::Operating(..)));
        let fixed_operating = Some(scenario.operating);
        let mut valid = vec![true; scenario.vehicles.len()];
        let mut changed = vec![true; self.axes.len()];
        let mut first = true;
        let mut rows = Rows::default();
        // Which kinds of value changed since the previous combination (all, at first).
        let (mut soil_dirty, mut operating_dirty, mut vehicle_dirty) = (true, true, true);
        let mut operating = fixed_operating;
        for combo in range {
            for ((value, table), &k) in values.iter_mut().zip(&self.tables).zip(&index) {
                *value = table[k as usize];
            }
            // The soil: rebuilt only when a soil value changes.
            let fresh = match &cached {
                None => true,
                Some(_) if !soil_axes || !soil_dirty => false,
                Some((p, _)) => *p != self.soil_params(base_soil, &values),
            };
            if fresh {
                let params = self.soil_params(base_soil, &values);
                let context = Soil::new(params)
                    .ok()
                    .and_then(|soil| SoilContext::new(&soil, &scenario.operating).ok());
                cached = Some((params, context));
                soil_version += 1;
            }
            let context = cached.as_ref().and_then(|(_, c)| c.as_ref());
            if operating_axes && operating_dirty {
                operating = self.operating(&values);
            }
            for (v, base) in scenario.vehicles.iter().enumerate() {
                if vehicle_axes && vehicle_dirty {
                    // Only the axes that moved, unless the vehicle was left invalid (then its
                    // values are not all applied and every axis is set again).
                    let only = if valid[v] && !first {
                        Some(&changed[..])
                    } else {
                        None
                    };
                    valid[v] = self.apply_vehicle(&mut vehicles[v], &values, only);
                }
                let valid = valid[v];
                let evaluated = match (context, operating, valid) {
                    (Some(c), Some(o), true) => match self.set {
                        RowSet::ClosedForm => {
                            fast_rows(c, soil_version, &o, &vehicles[v], &mut memos[v], &mut rows)
                        }
                        RowSet::All => {
                            vehicle_rows(c, &o, &vehicles[v], self.set, None, &mut rows).is_ok()
                        }
                    },
                    _ => false,
                };
                let tally = &mut tallies[v];
                if !evaluated {
                    tally.skipped += 1;
                    continue;
                }
                tally.evaluated += 1;
                if let (Some(dp), Some(dpw)) =
                    (rows.get(Row::DrawbarPull), rows.get(Row::DpPerWeight))
                {
                    if dp > 0.0 {
                        tally.go += 1;
                    }
                    if tally.best.is_none_or(|(best, _)| dpw > best) {
                        tally.best = Some((dpw, combo));
                    }
                }
                if lines {
                    self.write_line(&mut text, base.name(), &values, &rows, units);
                }
            }
            // Advance the odometer, the iteration order's last axis fastest, and note which
            // kinds of value it changes.
            (soil_dirty, operating_dirty, vehicle_dirty) = (false, false, false);
            changed.iter_mut().for_each(|c| *c = false);
            first = false;
            for &a in order.iter().rev() {
                changed[a] = true;
                match self.axes[a].path {
                    SweepPath::Soil(_) => soil_dirty = true,
                    SweepPath::Operating(_) => operating_dirty = true,
                    SweepPath::Vehicle(..) => vehicle_dirty = true,
                }
                index[a] += 1;
                if index[a] < self.axes[a].count {
                    break;
                }
                index[a] = 0;
            }
        }
        (tallies, text)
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

    /// The soil's parameters with the soil axes' values, converted to the internal system.
    fn soil_params(&self, base: SoilParams, values: &[f64]) -> SoilParams {
        let si = self.scenario.units == UnitSystem::Si;
        let mut p = base;
        let pressure = |v: f64| Dimension::Pressure.to_internal(v, self.scenario.units);
        // n first: kc and kφ convert from SI with the configuration's n.
        for (axis, &v) in self.axes.iter().zip(values) {
            if axis.path == SweepPath::Soil(SoilField::N) {
                p.n = v;
            }
        }
        for (axis, &v) in self.axes.iter().zip(values) {
            match axis.path {
                SweepPath::Soil(SoilField::Cohesion) => p.cohesion = pressure(v),
                SweepPath::Soil(SoilField::FrictionAngleDeg) => p.friction_angle_deg = v,
                SweepPath::Soil(SoilField::Kc) => p.kc = if si { kc_from_si(v, p.n) } else { v },
                SweepPath::Soil(SoilField::Kphi) => {
                    p.kphi = if si { kphi_from_si(v, p.n) } else { v }
                }
                SweepPath::Soil(SoilField::K1) => {
                    p.k1 = Dimension::InverseLength.to_internal(v, self.scenario.units)
                }
                SweepPath::Soil(SoilField::K2) => p.k2 = v,
                _ => {}
            }
        }
        p
    }

    /// The operating point with the operating axes' values; `None` when one is invalid.
    fn operating(&self, values: &[f64]) -> Option<Operating> {
        let mut operating = self.scenario.operating;
        for (axis, &v) in self.axes.iter().zip(values) {
            operating = match axis.path {
                SweepPath::Operating(OperatingField::Slip) => operating.with_slip(v).ok()?,
                SweepPath::Operating(OperatingField::X) => operating
                    .with_x(Dimension::Length.to_internal(v, self.scenario.units))
                    .ok()?,
                SweepPath::Operating(OperatingField::SlopeDeg) => operating.with_slope(v).ok()?,
                _ => operating,
            };
        }
        Some(operating)
    }

    /// Sets the vehicle axes' values that apply to `vehicle` in place; false when one is
    /// invalid for it (the configuration is then skipped).
    fn apply_vehicle(
        &self,
        vehicle: &mut Vehicle,
        values: &[f64],
        changed: Option<&[bool]>,
    ) -> bool {
        let units = self.scenario.units;
        for (a, (axis, &v)) in self.axes.iter().zip(values).enumerate() {
            let SweepPath::Vehicle(name, field) = &axis.path else {
                continue;
            };
            if changed.is_some_and(|c| !c[a]) {
                continue;
            }
            if name.as_deref().is_some_and(|n| n != vehicle.name()) {
                continue;
            }
            let length = Dimension::Length.to_internal(v, units);
            let applied = match field {
                VehicleField::Weight => vehicle.set_weight(Dimension::Force.to_internal(v, units)),
                VehicleField::Width => vehicle.set_gear_value(GearField::Width, length),
                VehicleField::Length => vehicle.set_gear_value(GearField::Length, length),
                VehicleField::GrouserHeight => {
                    vehicle.set_gear_value(GearField::GrouserHeight, length)
                }
                // A track has no wheel diameter: the axis applies to wheeled vehicles only.
                VehicleField::Diameter => match vehicle.kind() {
                    bekker_vehicle::Kind::Wheeled => vehicle.set_diameter(length),
                    bekker_vehicle::Kind::Track => Ok(()),
                },
            };
            if applied.is_err() {
                return false;
            }
        }
        true
    }
}
