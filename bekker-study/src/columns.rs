//! The closed-form rows of one vehicle over columns of inputs broadcast together, as NumPy
//! broadcasts arrays: every element of the broadcast shape is one configuration (a soil, an
//! operating point and the vehicle's values), and every row comes out as one column of the
//! broadcast shape. What the Python package's `bekker.evaluate` computes, on the batch kernel.
//!
//! A layer over the stages, never a computation of its own: each element's rows are the
//! batch kernel's lanes of its vehicle's loading (`stages::load_lanes`), named by
//! `stages::lane_columns`, which the report's own closed-form rows equal to the bit
//! (`bekker-report/tests/properties.rs`); an element counts exactly when the report accepts
//! its load (`Acceptance`).
//!
//! An input's column plays one of three parts:
//! - a soil value the kernel's lanes read (c, φ, kc, kφ, n, K1, K2): one lane an element;
//! - an operating or vehicle value a PATH names (`operating.slip`, `vehicle.weight`): the
//!   loading is built again where it changes from one element to the next;
//! - any other number (a WES value, Janosi's K, the cone depth): the scenario itself is built
//!   again by the caller ([`Columns::scenario_at`]) where it changes.
//!
//! So the cost is one lane an element where only the soil moves, and one loading (a few
//! microseconds) or one scenario a change of the others, which a broadcast grid changes
//! once per row of its last axes.

use bekker_batch::{FactorLanes, Isa, RowLanes, SoilLanes, store_lanes};
use bekker_report::inputs::{self, SoilField, SoilFields, SweepPath};
use bekker_report::stages::{
    Acceptance, Kinematics, LaneColumn, SoilContext, VehicleTerms, lane_columns, lanes_suffice,
    load_lanes,
};
use bekker_report::{Row, Scenario, UnitSystem};
use bekker_shear::{PeakRule, ShearCurve};
use bekker_soil::SoilParams;
use bekker_wes::ConeTerms;
use std::sync::Mutex;
use thiserror::Error;

use crate::study::lane_values;

/// The elements a task evaluates: few enough that a task's columns stay in the cache, many
/// enough that a lane's share of the task's setup is small.
const CHUNK: usize = 2048;

/// The values of an output (rows times elements) from which its rows are written with
/// stores that bypass the cache: 8 MiB, a quarter of this machine kind's L3, beyond which
/// the output's lines would be evicted before anyone reads them (a caller of 10^6 elements
/// gets its rows 6 % sooner; a small output stays in the cache for its caller).
const STREAM_FROM: usize = 1 << 20;

/// The soil values the kernel's lanes read, in their order.
const LANE_FIELDS: [SoilField; 7] = [
    SoilField::Cohesion,
    SoilField::FrictionAngleDeg,
    SoilField::Kc,
    SoilField::Kphi,
    SoilField::N,
    SoilField::K1,
    SoilField::K2,
];

/// Why columns cannot be evaluated: a caller's mistake in laying them out, or a scenario
/// whose rows are not those of lanes.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ColumnsError {
    /// A column's strides do not fit the shape or its values.
    #[error("column {column}: {message}")]
    Layout {
        /// The column's index in [`Columns::columns`].
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The shape has more elements than memory can index.
    #[error("the broadcast shape {shape:?} has too many elements")]
    TooLarge {
        /// The shape.
        shape: Vec<usize>,
    },
    /// A row was asked for that the columns' rows do not give.
    #[error("{row} is not a row the batch gives for this vehicle: it gives {given}")]
    NotGiven {
        /// The row's key.
        row: &'static str,
        /// The keys of the rows it gives.
        given: String,
    },
    /// The output given to [`evaluate_columns_into`] is not one slice a row, each as long
    /// as the shape has elements.
    #[error("the output must be {rows} rows of {elements} values and {elements} flags")]
    Output {
        /// The rows asked for.
        rows: usize,
        /// The elements of the shape.
        elements: usize,
    },
    /// The operating point asks for Terzaghi's bearing capacity, which needs the soil as a
    /// whole, not its lane.
    #[error(
        "operating.bearing_capacity: Terzaghi's bearing capacity needs the whole soil, not the batch kernel's lanes: evaluate it with the report (bdtm run)"
    )]
    BearingCapacity,
}

/// The values of one input over the broadcast shape: element e's value is
/// `values[Σ_d e_d · strides[d]]`, e_d its index along axis d (a stride of 0 repeats the
/// value along that axis, as a NumPy array broadcast to the shape does).
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// The values, in the scenario's units.
    pub values: &'a [f64],
    /// One stride an axis of the shape, in elements.
    pub strides: &'a [usize],
}

/// What a column sets.
#[derive(Debug, Clone, PartialEq)]
pub enum Part {
    /// One of the soil values the kernel's lanes read: c, φ, kc, kφ, n, K1 or K2.
    Lane(SoilField),
    /// An operating or vehicle value a PATH names (the vehicle's PATHs with no name).
    Path(SweepPath),
    /// Any other number: the scenario is built again where it changes.
    Scenario,
}

impl Part {
    /// The part `path` plays, for a PATH of the scenario file's keys (`soil.kphi`,
    /// `operating.slip`, `vehicle.weight`); [`Part::Scenario`] for every other key.
    pub fn of(path: &str) -> Part {
        // Most keys are no PATH: they are told apart without the parser's suggestions.
        if !inputs::PATH_NAMES.contains(&path) {
            return Part::Scenario;
        }
        match SweepPath::parse(path) {
            Ok(SweepPath::Soil(field)) if LANE_FIELDS.contains(&field) => Part::Lane(field),
            Ok(p @ (SweepPath::Operating(_) | SweepPath::Vehicle(None, _))) => Part::Path(p),
            _ => Part::Scenario,
        }
    }
}

/// Columns broadcast to one shape, and the scenario (one vehicle) of any one element, which
/// the caller builds from its inputs with the scenario reader's checks.
pub struct Columns<'a> {
    /// The broadcast shape (empty for one element).
    pub shape: &'a [usize],
    /// The columns and what each sets.
    pub columns: Vec<(Part, Column<'a>)>,
    /// The unit system of the columns' values and of the rows.
    pub units: UnitSystem,
    /// The scenario of element e (by its index in C order) with every input that is not a
    /// lane's at its value there, or None where the reader refuses it (the elements with
    /// those values are then refused). The lane columns' values in it are not read (each
    /// lane sets its own): a caller puts any value the reader takes there, so that an
    /// element's lane values out of range refuse that element alone.
    pub scenario_at: &'a (dyn Fn(usize) -> Option<Scenario> + Sync),
}

/// The rows of every element: each asked-for row one column in C order, in the scenario's
/// units, NaN where the element is refused, and whether each element was taken.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// The rows, in the order asked for (in [`Row::ALL`]'s where every row was), each with
    /// its values: one allocation a row, as NumPy makes one an array, so that the allocator
    /// hands a later call the memory an earlier one freed (one allocation for every row is
    /// beyond the size it keeps, and would be mapped afresh, page by page, on every call).
    pub rows: Vec<(Row, Vec<f64>)>,
    /// Whether the report takes each element.
    pub valid: Vec<bool>,
}

impl Columns<'_> {
    /// The number of elements of the shape, after the layout's checks.
    fn elements(&self) -> Result<usize, ColumnsError> {
        let too_large = || ColumnsError::TooLarge {
            shape: self.shape.to_vec(),
        };
        let n =
            (self.shape.iter()).try_fold(1usize, |n, &d| n.checked_mul(d).ok_or_else(too_large))?;
        for (c, (part, column)) in self.columns.iter().enumerate() {
            let fail = |message: String| ColumnsError::Layout { column: c, message };
            if let Part::Lane(field) = part
                && !LANE_FIELDS.contains(field)
            {
                return Err(fail(format!(
                    "{field:?} is not a soil value the lanes read"
                )));
            }
            if column.strides.len() != self.shape.len() {
                let (s, d) = (column.strides.len(), self.shape.len());
                return Err(fail(format!("{s} strides for a shape of {d} axes")));
            }
            if n == 0 {
                continue;
            }
            let last = (self.shape.iter().zip(column.strides)).try_fold(0usize, |at, (&d, &s)| {
                at.checked_add((d - 1).checked_mul(s)?)
            });
            if last.is_none_or(|last| last >= column.values.len()) {
                return Err(fail(format!(
                    "its strides reach past its {} values",
                    column.values.len()
                )));
            }
        }
        Ok(n)
    }
}

/// Which columns play which part, resolved once for a whole evaluation.
struct Plan {
    /// The lane (in [`LANE_FIELDS`]' order) each column sets, for a lane column, and
    /// whether a column sets each of c, φ, kc, kφ, n, K1 and K2.
    lane_index: Vec<Option<usize>>,
    moves: [bool; 7],
    /// The lane columns of one value for every element (each stride 0), which the base's
    /// soil takes instead of a lane each: their fields and their values, in that order.
    constant: SoilFields,
    constant_values: Vec<f64>,
    /// Whether lanes move K1 or K2, and n.
    moves_shear: bool,
    moves_n: bool,
    /// The PATH columns' indices, and their PATHs in the same order.
    path_columns: Vec<usize>,
    paths: Vec<SweepPath>,
    /// The indices of the columns that make a new scenario.
    scenario: Vec<usize>,
    /// Whether each column has one value for every element (each stride 0): a worker
    /// gathers that value once a task, and runs of elements are not cut by it.
    fixed: Vec<bool>,
    /// The PATH and scenario columns that are not fixed: the ones whose values can end a
    /// run of elements on one scenario and loading.
    moving: Vec<usize>,
}

impl Plan {
    fn new(columns: &Columns<'_>) -> Plan {
        let mut plan = Plan {
            lane_index: vec![None; columns.columns.len()],
            moves: [false; 7],
            constant: SoilFields::new(columns.units, &[]),
            constant_values: Vec::new(),
            moves_shear: false,
            moves_n: false,
            path_columns: Vec::new(),
            paths: Vec::new(),
            scenario: Vec::new(),
            fixed: (columns.columns.iter())
                .map(|(_, column)| column.strides.iter().all(|&s| s == 0))
                .collect(),
            moving: Vec::new(),
        };
        let mut constant = Vec::new();
        for (c, (part, column)) in columns.columns.iter().enumerate() {
            match part {
                Part::Lane(field) => {
                    let lane = LANE_FIELDS.iter().position(|f| f == field);
                    let one = column.strides.iter().all(|&s| s == 0);
                    match (lane, column.values.first()) {
                        (Some(k), Some(&v)) if one => constant.push((k, v)),
                        (Some(k), _) => plan.moves[k] = true,
                        _ => {}
                    }
                    plan.lane_index[c] = lane;
                }
                Part::Path(path) => {
                    plan.path_columns.push(c);
                    plan.paths.push(path.clone());
                }
                Part::Scenario => plan.scenario.push(c),
            }
        }
        if plan.moves[4] && columns.units != UnitSystem::Imperial {
            // kc and kφ given in SI convert with each lane's n: with n moving, they move.
            let modulus = |k: usize| matches!(LANE_FIELDS[k], SoilField::Kc | SoilField::Kphi);
            for &(k, _) in constant.iter().filter(|(k, _)| modulus(*k)) {
                plan.moves[k] = true;
            }
            constant.retain(|(k, _)| !modulus(*k));
        }
        plan.moving = (plan.path_columns.iter().chain(&plan.scenario))
            .copied()
            .filter(|&c| !plan.fixed[c])
            .collect();
        let [.., n, k1, k2] = plan.moves;
        (plan.moves_shear, plan.moves_n) = (k1 || k2, n);
        let fields: Vec<SweepPath> = (constant.iter())
            .map(|&(k, _)| SweepPath::Soil(LANE_FIELDS[k]))
            .collect();
        plan.constant = SoilFields::new(columns.units, &fields);
        plan.constant_values = constant.into_iter().map(|(_, v)| v).collect();
        plan
    }

    /// The lane (in [`LANE_FIELDS`]' order) column `c` sets, if it is a lane column.
    fn lane_of(&self, c: usize) -> Option<usize> {
        self.lane_index.get(c).copied().flatten()
    }
}

/// The closed-form rows of every element of `columns` (`rows`: those asked for, None for
/// every row the vehicle gives), computed in tasks of a few thousand elements on `pool` (the
/// current rayon pool where None; one task runs on the calling thread).
pub fn evaluate_columns(
    columns: &Columns<'_>,
    rows: Option<&[Row]>,
    pool: Option<&rayon::ThreadPool>,
) -> Result<Evaluated, ColumnsError> {
    let prepared = prepare(columns, rows)?;
    let n = columns.elements()?;
    let selected = prepared.rows.clone();
    let mut out: Vec<Vec<f64>> = selected.iter().map(|_| vec![0.0; n]).collect();
    let mut valid = vec![false; n];
    let mut slices: Vec<&mut [f64]> = out.iter_mut().map(Vec::as_mut_slice).collect();
    evaluate_columns_into(prepared, (&mut slices, &mut valid), pool)?;
    Ok(Evaluated {
        rows: selected.into_iter().zip(out).collect(),
        valid,
    })
}

/// An evaluation of `columns` made ready: the rows it gives, and a worker holding the
/// scenario and loading of the first element the report takes, which the evaluation's first
/// task goes on from where it has one task (2048 elements or fewer: a call on a few elements
/// is mostly that set-up).
pub struct Prepared<'c, 'a> {
    columns: &'c Columns<'a>,
    rows: Vec<Row>,
    plan: Plan,
    worker: Worker,
}

impl Prepared<'_, '_> {
    /// The rows [`evaluate_columns`] gives: those asked for among the rows the vehicle gives
    /// (which depend on the keys of its scenario, not on their values), read from the first
    /// element the report takes, or all of those; the rows asked for where no element is
    /// taken.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }
}

/// Prepares the evaluation of `columns` with `rows` asked for (None: every row the vehicle
/// gives): an error where a row asked for is not given, where the shape is refused
/// (`TooLarge`, a column's length) or where the scenario asks for the bearing capacity,
/// which no lane computes.
pub fn prepare<'c, 'a>(
    columns: &'c Columns<'a>,
    rows: Option<&[Row]>,
) -> Result<Prepared<'c, 'a>, ColumnsError> {
    let n = columns.elements()?;
    let plan = Plan::new(columns);
    let mut worker = Worker::default();
    let given = match worker.first_given(columns, &plan, n)? {
        Some(given) => given,
        None => rows.map(<[Row]>::to_vec).unwrap_or_default(),
    };
    Ok(Prepared {
        columns,
        rows: select(&given, rows)?,
        plan,
        worker,
    })
}

/// [`evaluate_columns`] into the caller's memory, from `prepared` (by [`prepare`]): its rows
/// into `out`, one slice a row, each as long as the shape has elements, and each element's
/// validity into `valid` (an error where the lengths are not those). For a caller whose
/// memory is its own (a NumPy array, which NumPy's allocator maps in huge pages). Every
/// element of every row is written (NaN where refused), so `out` may hold anything before:
/// memory reused from an earlier call gives the same values as fresh memory.
pub fn evaluate_columns_into(
    prepared: Prepared<'_, '_>,
    (out, valid): (&mut [&mut [f64]], &mut [bool]),
    pool: Option<&rayon::ThreadPool>,
) -> Result<(), ColumnsError> {
    let Prepared {
        columns,
        rows,
        plan,
        mut worker,
    } = prepared;
    let n = columns.elements()?;
    let rows = &rows[..];
    let lengths = out.len() == rows.len() && valid.len() == n && out.iter().all(|o| o.len() == n);
    if !lengths {
        return Err(ColumnsError::Output {
            rows: rows.len(),
            elements: n,
        });
    }
    let stream = n.saturating_mul(rows.len()) >= STREAM_FROM;
    let mut tasks: Vec<Task<'_>> = (valid.chunks_mut(CHUNK).enumerate())
        .map(|(t, valid)| Task {
            start: t * CHUNK,
            rows: Vec::with_capacity(rows.len()),
            valid,
            stream,
        })
        .collect();
    for row in out.iter_mut() {
        for (task, chunk) in tasks.iter_mut().zip(row.chunks_mut(CHUNK)) {
            task.rows.push(chunk);
        }
    }
    let run = |worker: &mut Worker, task: Task<'_>| worker.run(columns, &plan, rows, task);
    // One task, or a pool of one thread, runs on the calling thread: the same tasks in the
    // same order, without waking another thread to run them while this one waits (handing
    // them to a pool of one made a one-thread call 10-300 % slower on this kind of VM).
    let one_thread = pool.is_some_and(|p| p.current_num_threads() == 1);
    if tasks.len() <= 1 || one_thread {
        tasks.into_iter().for_each(|task| run(&mut worker, task));
    } else {
        run_shared(tasks, worker, pool, &run);
    }
    Ok(())
}

/// Runs `tasks` on as many threads as `pool` has (the current rayon pool where None): the
/// calling thread and all but one of the pool's, each taking the next task as it ends one,
/// with a worker of its own (`first`, which holds the first element's scenario, for one of
/// them). A parallel iterator would split the tasks in a few runs, one a thread: where one
/// core is slowed (another process, the host), its run ends last and the other threads wait
/// (two threads were 1.53x one; the slowed core's tasks took 25 % longer in one call of
/// three). Taken one by one, a slowed core takes fewer; every element's rows are its own,
/// whichever thread computes them.
fn run_shared<'t, F>(tasks: Vec<Task<'t>>, first: Worker, pool: Option<&rayon::ThreadPool>, run: &F)
where
    F: Fn(&mut Worker, Task<'t>) + Sync,
{
    let queue = Mutex::new(tasks.into_iter());
    let first = Mutex::new(Some(first));
    // The queue's guard is let go in here, before the task runs (a `while let` on the lock
    // itself would hold it through the loop's body).
    let next = || lock(&queue).next();
    let work = || {
        let mut worker = lock(&first).take().unwrap_or_default();
        while let Some(task) = next() {
            run(&mut worker, task);
        }
    };
    // The calling thread takes tasks too, beside one job a pool thread for the others: it
    // is running already, so only they are woken (two threads gave 1.71-1.88x one in four
    // runs of docs/bench/python_evaluate.py, against 1.69-1.77x with the caller waiting).
    let threads = pool.map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    match pool {
        Some(pool) => pool.in_place_scope(|s| spawn_and_work(s, threads, &work)),
        None => rayon::in_place_scope(|s| spawn_and_work(s, threads, &work)),
    }
}

/// Spawns `work` on `threads` - 1 of the scope's pool threads, and runs it on this one.
fn spawn_and_work<'s, W: Fn() + Sync>(s: &rayon::Scope<'s>, threads: usize, work: &'s W) {
    for _ in 1..threads {
        s.spawn(|_| work());
    }
    work();
}

/// `mutex`'s guard, also where a thread that held it panicked (the queue and the worker
/// stay whole: a task is taken or it is not).
fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The rows asked for among those `given`, or all of them.
fn select(given: &[Row], rows: Option<&[Row]>) -> Result<Vec<Row>, ColumnsError> {
    let Some(rows) = rows else {
        return Ok(given.to_vec());
    };
    for row in rows {
        if !given.contains(row) {
            let keys: Vec<&str> = given.iter().map(|r| r.key()).collect();
            return Err(ColumnsError::NotGiven {
                row: row.key(),
                given: keys.join(", "),
            });
        }
    }
    Ok(rows.to_vec())
}

/// One task's part of the output: its first element, and its slice of each row and of the
/// elements' validity.
struct Task<'a> {
    start: usize,
    rows: Vec<&'a mut [f64]>,
    valid: &'a mut [bool],
    /// Whether the rows are written past the cache (the whole output far larger than it).
    stream: bool,
}

/// The scenario a run of elements is built on, and what it gives every lane.
struct Base {
    scenario: Scenario,
    params: SoilParams,
    /// The soil's context at the operating point, where no lane moves K1 or K2 (the shear
    /// curve is then the scenario's; None also where the report refuses that curve), and
    /// the cone index's integrals, where no lane moves n.
    context: Option<SoilContext>,
    cone_terms: Option<ConeTerms>,
}

/// What a run of elements with the same loading shares.
struct Loaded {
    terms: VehicleTerms,
    acceptance: Acceptance,
    /// The slip, the x at which the tractive force is taken and the contact length, in.
    at: [f64; 3],
    janosi: Option<f64>,
    /// The shear curve's factors, where no lane moves K1 or K2.
    kinematics: Option<Kinematics>,
}

/// One thread's scratch, reused from task to task.
#[derive(Default)]
struct Worker {
    /// Each column's values over the task's elements.
    gathered: Vec<Vec<f64>>,
    base: Option<Base>,
    loaded: Option<Loaded>,
    /// The bits of the scenario columns' values the base is built of, and of those and the
    /// PATH columns' values the loading is built of; a key's scratch.
    base_key: Option<Vec<u64>>,
    loaded_key: Option<Vec<u64>>,
    key: Vec<u64>,
    /// The lanes' c, φ, kc, kφ, n, K1 and K2 (internal units), and whether the model takes
    /// each lane's soil and shear curve.
    soils: [Vec<f64>; 7],
    takes: Vec<bool>,
    values: Vec<f64>,
    curves: Vec<Option<ShearCurve>>,
    valid_curves: Vec<ShearCurve>,
    curve_factors: [Vec<f64>; 2],
    factors: [Vec<f64>; 3],
    rows: RowLanes,
}

impl Worker {
    /// Evaluates `task`'s elements into its rows.
    fn run(&mut self, columns: &Columns<'_>, plan: &Plan, selected: &[Row], mut task: Task<'_>) {
        let len = task.valid.len();
        self.gather(columns, plan, task.start, len);
        let mut i = 0;
        while i < len {
            let end = self.run_end(plan, i, len);
            self.prepare(columns, plan, task.start + i, i);
            // A run the kernel did not evaluate is refused whole, so that no lanes of the
            // run before it are written in its place.
            let evaluated = self.evaluate_run((plan, columns.units), i..end);
            self.write((columns.units, evaluated), selected, i..end, &mut task);
            i = end;
        }
    }

    /// The base and the loading of the task's element `i` (element `e`), each built again
    /// only where its inputs differ from those the worker's are built of (a worker keeps
    /// them from task to task), or where there is no base.
    fn prepare(&mut self, columns: &Columns<'_>, plan: &Plan, e: usize, i: usize) {
        let mut key = std::mem::take(&mut self.key);
        key.clear();
        self.bits(plan, &plan.scenario, i, &mut key);
        // A base the reader refused is tried again at the next loading: the element's
        // scenario holds its PATH values too, which the loadings set on a base.
        let rebuilt = self.base.is_none() || self.base_key.as_ref() != Some(&key);
        if rebuilt {
            self.base = (columns.scenario_at)(e).and_then(|s| Base::new(s, plan));
            self.base_key = Some(key.clone());
        }
        self.bits(plan, &plan.path_columns, i, &mut key);
        if rebuilt || self.loaded_key.as_ref() != Some(&key) {
            self.load(columns.units, plan, i);
            self.loaded_key = Some(key.clone());
        }
        self.key = key;
    }

    /// The rows the columns' vehicle gives, from the first run whose scenario and loading
    /// the report takes, on the scenario's own soil (which rows a vehicle has depends on
    /// the keys its scenario has, not on their values); None where it takes none.
    fn first_given(
        &mut self,
        columns: &Columns<'_>,
        plan: &Plan,
        n: usize,
    ) -> Result<Option<Vec<Row>>, ColumnsError> {
        let mut tried: Option<Vec<u64>> = None;
        for e in 0..n {
            self.gather(columns, plan, e, 1);
            let mut key = Vec::new();
            self.bits(plan, &plan.scenario, 0, &mut key);
            self.bits(plan, &plan.path_columns, 0, &mut key);
            if tried.as_ref() == Some(&key) {
                continue;
            }
            tried = Some(key);
            self.prepare(columns, plan, e, 0);
            if (self.base.as_ref()).is_some_and(|b| !lanes_suffice(&b.scenario.operating)) {
                return Err(ColumnsError::BearingCapacity);
            }
            let (Some(base), Some(loaded)) = (&self.base, &self.loaded) else {
                continue;
            };
            let p = base.params;
            let soils = SoilLanes {
                cohesion: &[p.cohesion],
                friction_angle_deg: &[p.friction_angle_deg],
                kc: &[p.kc],
                kphi: &[p.kphi],
                n: &[p.n],
                cone_depth: p.cone_depth,
                cone_terms: None,
                factors: loaded.kinematics.is_none().then_some(FactorLanes {
                    force: &[0.0],
                    mean: &[0.0],
                    janosi: loaded.janosi.map(|_| &[0.0][..]),
                }),
            };
            let rows = &mut self.rows;
            let kinematics = loaded.kinematics.as_ref();
            if soils
                .valid()
                .is_ok_and(|v| load_lanes(&loaded.terms, kinematics, &v, rows))
                && let Some(given) = lane_columns(&loaded.terms, &self.rows)
            {
                return Ok(Some(
                    Row::ALL
                        .into_iter()
                        .filter(|r| given[r.index()].is_some())
                        .collect(),
                ));
            }
        }
        Ok(None)
    }

    /// Each column's values at elements `start..start + len`: a lane column's into its
    /// lanes' soil values, every other into `gathered` (a fixed column's one value alone).
    fn gather(&mut self, columns: &Columns<'_>, plan: &Plan, start: usize, len: usize) {
        self.gathered.resize_with(columns.columns.len(), Vec::new);
        for soil in &mut self.soils {
            soil.resize(len, 0.0);
        }
        for (c, (_, column)) in columns.columns.iter().enumerate() {
            let (out, len) = match plan.lane_of(c) {
                Some(k) => (&mut self.soils[k], len),
                None if plan.fixed[c] => (&mut self.gathered[c], len.min(1)),
                None => (&mut self.gathered[c], len),
            };
            gather(column, columns.shape, start..start + len, out);
        }
    }

    /// Column `c`'s value (a PATH or scenario column's) at the task's element `i`.
    fn gathered(&self, plan: &Plan, c: usize, i: usize) -> f64 {
        self.gathered[c][if plan.fixed[c] { 0 } else { i }]
    }

    /// The bits of the columns `of`'s values at the task's element `i`, onto `key`.
    fn bits(&self, plan: &Plan, of: &[usize], i: usize, key: &mut Vec<u64>) {
        key.extend(of.iter().map(|&c| self.gathered(plan, c, i).to_bits()));
    }

    /// The end of the run of elements from `i` on whose scenario and loading inputs are
    /// those of element `i`: the first element after it where a moving column's value
    /// (its bits) differs.
    fn run_end(&self, plan: &Plan, i: usize, len: usize) -> usize {
        let moving = &plan.moving;
        let same = |j: usize| {
            (moving.iter()).all(|&c| self.gathered[c][i].to_bits() == self.gathered[c][j].to_bits())
        };
        (i + 1..len).find(|&j| !same(j)).unwrap_or(len)
    }

    /// The loading of the task's element `i` on the base.
    fn load(&mut self, units: UnitSystem, plan: &Plan, i: usize) {
        let mut values = std::mem::take(&mut self.values);
        values.clear();
        values.extend(plan.path_columns.iter().map(|&c| self.gathered(plan, c, i)));
        self.values = values;
        let base = self.base.as_ref();
        let (paths, values) = (&plan.paths, &self.values);
        self.loaded = base.and_then(|base| Loaded::new(base, plan, units, paths, values));
    }

    /// The kernel's rows of the run's lanes `range` (of the task's elements) into
    /// `self.rows`, and which of them the model takes; false where the run has no loading.
    fn evaluate_run(
        &mut self,
        (plan, units): (&Plan, UnitSystem),
        range: std::ops::Range<usize>,
    ) -> bool {
        let (Some(base), Some(loaded)) = (self.base.take(), self.loaded.take()) else {
            return false;
        };
        let evaluated = self.evaluate_lanes((plan, units), &base, &loaded, range);
        (self.base, self.loaded) = (Some(base), Some(loaded));
        evaluated
    }

    /// [`Worker::evaluate_run`] on its base and loading.
    fn evaluate_lanes(
        &mut self,
        (plan, units): (&Plan, UnitSystem),
        base: &Base,
        loaded: &Loaded,
        range: std::ops::Range<usize>,
    ) -> bool {
        self.lay_out_soils(plan, units, base, range.clone());
        self.takes.clear();
        self.takes.resize(range.len(), true);
        let soil: [&[f64]; 5] = std::array::from_fn(|k| lanes(&self.soils, k, &range));
        bekker_batch::mark_valid(Isa::best(), soil, &mut self.takes);
        let base_values = lane_values(&base.params);
        for (lane, _) in self.takes.iter().enumerate().filter(|(_, t)| !**t) {
            for (column, value) in self.soils.iter_mut().zip(base_values).take(5) {
                column[range.start + lane] = value;
            }
        }
        let lanes_factors = loaded.kinematics.is_none();
        if lanes_factors {
            self.lane_factors(base.scenario.operating.peak_rule(), loaded, range.clone());
        }
        let s = &self.soils;
        let [force, mean, janosi] = &self.factors;
        let soils = SoilLanes {
            cohesion: lanes(s, 0, &range),
            friction_angle_deg: lanes(s, 1, &range),
            kc: lanes(s, 2, &range),
            kphi: lanes(s, 3, &range),
            n: lanes(s, 4, &range),
            cone_depth: base.params.cone_depth,
            cone_terms: base.cone_terms.as_ref(),
            factors: lanes_factors.then_some(FactorLanes {
                force,
                mean,
                janosi: loaded.janosi.map(|_| &janosi[..]),
            }),
        };
        let rows = &mut self.rows;
        let kinematics = loaded.kinematics.as_ref();
        soils
            .valid()
            .is_ok_and(|valid| load_lanes(&loaded.terms, kinematics, &valid, rows))
    }

    /// The soil values c, φ, kc, kφ, n, K1 and K2 of the lanes `range` in the internal
    /// system: a lane column's converted in place (kc and kφ with each lane's n, before n
    /// is read by anything else), the base's where no column sets the value.
    fn lay_out_soils(
        &mut self,
        plan: &Plan,
        units: UnitSystem,
        base: &Base,
        range: std::ops::Range<usize>,
    ) {
        for (k, value) in lane_values(&base.params).into_iter().enumerate() {
            if !plan.moves[k] {
                self.soils[k][range.clone()].fill(value);
            }
        }
        if units == UnitSystem::Imperial {
            return;
        }
        let [c, _, kc, kphi, n, k1, _] = &mut self.soils;
        let n = &n[range.clone()];
        for (k, field, column) in [
            (0, SoilField::Cohesion, c),
            (2, SoilField::Kc, kc),
            (3, SoilField::Kphi, kphi),
            (5, SoilField::K1, k1),
        ] {
            if plan.moves[k] {
                for (v, &n) in column[range.clone()].iter_mut().zip(n) {
                    *v = field.to_internal(*v, n, units);
                }
            }
        }
    }

    /// Each lane's shear-curve factors at the run's slip and x (zero, and the lane refused,
    /// where the model refuses its curve or a factor is not finite and ≥ 0), and Janosi's.
    fn lane_factors(&mut self, rule: PeakRule, loaded: &Loaded, range: std::ops::Range<usize>) {
        let (k1, k2) = (&self.soils[5][range.clone()], &self.soils[6][range]);
        let [force_of, mean_of] = &mut self.curve_factors;
        let factored = if rule == PeakRule::Analytic {
            // NaN where the curve is refused, which `usable` below refuses.
            let at = loaded.at;
            let factored = bekker_batch::lane_factors(Isa::best(), k1, k2, at, force_of, mean_of);
            if factored.is_err() {
                // `Loaded::new` checked the slip, x and length; every lane is refused anyway.
                *force_of = vec![f64::NAN; k1.len()];
                *mean_of = vec![f64::NAN; k1.len()];
            }
            factored.is_ok()
        } else {
            let buffers = (&mut self.curves, &mut self.valid_curves);
            tabulated_factors((rule, loaded.at), [k1, k2], buffers, [force_of, mean_of])
        };
        let janosi = loaded.janosi.unwrap_or(0.0);
        let janosi_usable = janosi.is_finite() && janosi >= 0.0;
        let usable = |v: f64| factored && v.is_finite() && v >= 0.0;
        let [force, mean, janosi_column] = &mut self.factors;
        force.clear();
        mean.clear();
        for (lane, takes) in self.takes.iter_mut().enumerate() {
            let (a, b) = (force_of[lane], mean_of[lane]);
            let f = (usable(a) && usable(b) && janosi_usable).then_some((a, b));
            *takes &= f.is_some();
            let (a, b) = f.unwrap_or((0.0, 0.0));
            force.push(a);
            mean.push(b);
        }
        janosi_column.clear();
        janosi_column.resize(force.len(), if janosi_usable { janosi } else { 0.0 });
    }

    /// The run's rows into the task's output, converted to `units`; NaN where refused, and
    /// throughout where the run was not `evaluated`.
    fn write(
        &self,
        (units, evaluated): (UnitSystem, bool),
        selected: &[Row],
        range: std::ops::Range<usize>,
        task: &mut Task<'_>,
    ) {
        let evaluated =
            (self.loaded.as_ref()).filter(|_| evaluated && self.rows.len() == range.len());
        let columns = evaluated.and_then(|l| Some((l, lane_columns(&l.terms, &self.rows)?)));
        let Some((loaded, columns)) = columns.filter(|_| self.base.is_some()) else {
            for row in &mut task.rows {
                row[range.clone()].fill(f64::NAN);
            }
            task.valid[range].fill(false);
            return;
        };
        let valid = &mut task.valid[range.clone()];
        let mut refused = 0;
        for (lane, valid) in valid.iter_mut().enumerate() {
            *valid = self.takes[lane] && loaded.acceptance.accepts(&self.rows, lane);
            refused += usize::from(!*valid);
        }
        for (row, out) in selected.iter().zip(&mut task.rows) {
            let out = &mut out[range.clone()];
            write_row(
                columns[row.index()],
                row.dimension().from_internal(1.0, units),
                out,
                task.stream,
            );
            if refused > 0 {
                let lanes = out.iter_mut().zip(&task.valid[range.clone()]);
                lanes
                    .filter(|(_, ok)| !**ok)
                    .for_each(|(v, _)| *v = f64::NAN);
            }
        }
    }
}

/// Each lane's shear-curve factors under a tabulated peak rule `rule` at `at` (slip, x,
/// length) into `force_of` and `mean_of`, NaN where its curve is refused; false where the
/// factors are refused (then every lane is). The tabulated rule takes the grid point below or
/// above S_m, which the last bit of S_m can move: std's curves, as the report builds them,
/// with the valid ones' factors spread back to their lanes.
fn tabulated_factors(
    (rule, at): (PeakRule, [f64; 3]),
    [k1, k2]: [&[f64]; 2],
    (curves, valid_curves): (&mut Vec<Option<ShearCurve>>, &mut Vec<ShearCurve>),
    [force_of, mean_of]: [&mut Vec<f64>; 2],
) -> bool {
    curves.clear();
    curves.extend(k1.iter().zip(k2).map(|(&a, &b)| {
        ShearCurve::new(a, b)
            .and_then(|c| c.with_peak_rule(rule))
            .ok()
    }));
    valid_curves.clear();
    valid_curves.extend(curves.iter().flatten());
    let factored =
        bekker_batch::shear_factors(Isa::best(), valid_curves, at, force_of, mean_of).is_ok();
    let mut valid = valid_curves.len();
    force_of.resize(curves.len(), f64::NAN);
    mean_of.resize(curves.len(), f64::NAN);
    for (lane, curve) in curves.iter().enumerate().rev() {
        if curve.is_some() {
            valid -= 1;
            (force_of[lane], mean_of[lane]) = (force_of[valid], mean_of[valid]);
        } else {
            (force_of[lane], mean_of[lane]) = (f64::NAN, f64::NAN);
        }
    }
    factored
}

/// One row's values over a run's lanes, times `scale` (from the internal system to the
/// caller's), every lane's (the refused ones are set to NaN afterwards), streamed past the
/// cache where `stream` (an offset of +0 and a scale of 1 copy the lanes as they are).
fn write_row(column: Option<LaneColumn<'_>>, scale: f64, out: &mut [f64], stream: bool) {
    match column {
        None => out.fill(f64::NAN),
        Some(LaneColumn::Lanes(values)) => store_lanes(Some(values), (0.0, scale), out, stream),
        Some(LaneColumn::Value(v)) => store_lanes(None, (v, scale), out, stream),
        Some(LaneColumn::ConeLess(cone, v)) => store_lanes(Some(cone), (v, scale), out, stream),
    }
}

impl Base {
    /// The base of `scenario` (its first vehicle's), or None where it has no vehicle.
    fn new(mut scenario: Scenario, plan: &Plan) -> Option<Base> {
        if scenario.vehicles.is_empty() {
            return None;
        }
        // The constant lanes' values, converted as a sweep's soil values are (n first).
        let params = (plan.constant).params(scenario.soil.params(), &plan.constant_values);
        // A refused constant refuses every element; set_params is Soil::new's to the bit.
        scenario.soil.set_params(params).ok()?;
        let context = (!plan.moves_shear)
            .then(|| SoilContext::new(&scenario.soil, &scenario.operating).ok())
            .flatten();
        let cone_terms = (!plan.moves_n)
            .then(|| bekker_batch::cone_terms(Isa::best(), params.n, params.cone_depth).ok())
            .flatten();
        Some(Base {
            scenario,
            params,
            context,
            cone_terms,
        })
    }
}

impl Loaded {
    /// What the lanes of `base` share with the PATHs' `values` (in `units`) set; None where
    /// the report refuses the vehicle whatever the soil.
    fn new(
        base: &Base,
        plan: &Plan,
        units: UnitSystem,
        paths: &[SweepPath],
        values: &[f64],
    ) -> Option<Loaded> {
        let scenario = &base.scenario;
        let operating = inputs::operating(units, scenario.operating, paths, values)?;
        let mut vehicle = scenario.vehicles[0].clone();
        if !inputs::apply_vehicle(units, &mut vehicle, paths, values, |_| false) {
            return None;
        }
        let terms = VehicleTerms::new(&operating, &vehicle);
        terms.loading().ok()?;
        let acceptance = terms.acceptance()?;
        let x = vehicle.evaluation_x(operating.x()).ok()?;
        let (slip, length) = (operating.slip().get(), vehicle.footprint().length);
        let janosi = Kinematics::janosi(base.params.shear_modulus_k, slip, length);
        let kinematics = match (&base.context, plan.moves_shear) {
            (_, true) => None,
            (Some(context), false) => Some(Kinematics::at(context, slip, x, length)),
            // No lane moves K1 or K2, and the report refuses the scenario's curve.
            (None, false) => return None,
        };
        Some(Loaded {
            terms,
            acceptance,
            at: [slip, x, length],
            janosi,
            kinematics,
        })
    }
}

/// Lanes `range` of the soil value `k` (in [`LANE_FIELDS`]' order).
fn lanes<'s>(soils: &'s [Vec<f64>; 7], k: usize, range: &std::ops::Range<usize>) -> &'s [f64] {
    &soils[k][range.clone()]
}

/// `column`'s values at the elements `range` (in C order of `shape`) into `out`.
fn gather(column: &Column<'_>, shape: &[usize], range: std::ops::Range<usize>, out: &mut Vec<f64>) {
    out.clear();
    if range.is_empty() {
        return;
    }
    let Some((&inner, outer)) = shape.split_last() else {
        out.push(column.values[0]);
        return;
    };
    let inner_stride = column.strides[outer.len()];
    let mut e = range.start;
    while e < range.end {
        // The offset of element e: its index along each axis times the axis's stride.
        let (mut rest, mut offset) = (e / inner, 0);
        for (&d, &s) in outer.iter().zip(column.strides).rev() {
            offset += (rest % d) * s;
            rest /= d;
        }
        let at = e % inner;
        let take = (inner - at).min(range.end - e);
        let start = offset + at * inner_stride;
        match inner_stride {
            0 => out.resize(out.len() + take, column.values[start]),
            1 => out.extend_from_slice(&column.values[start..start + take]),
            s => out.extend((0..take).map(|t| column.values[start + t * s])),
        }
        e += take;
    }
}
