//! One part of a sweep, walked configuration by configuration: the odometer over the axes in
//! the plan's order, the soil and operating point rebuilt only when a value of theirs moves,
//! and each vehicle's stages filled and tallied. The innermost axis runs through segments in
//! which no other value changes; a vehicle runs a whole segment at a time where it can (a
//! batch of the kernel along a soil axis, or a fill pass and a combine pass over the memo's
//! slots), else one configuration at a time.

use bekker_soil::{SoilParams, WongReece};

use super::lanes::{Batched, Step};
use super::{Current, Kernel, Plan, SoilKey, Sweep, Tally};
use bekker_report::inputs::{self, SoilFields, SweepPath};
#[cfg(doc)]
use bekker_report::stages::Kinematics;
use bekker_report::stages::{Pulls, SoilContext, closed_form_rows, vehicle_rows};
use bekker_report::{Operating, Row, Rows};

/// The soil of the configuration at hand, rebuilt only when a soil value moves.
struct SoilState {
    fields: SoilFields,
    base: SoilParams,
    wheel: WongReece,
    /// The soil values last seen and their context (`None` where the model refuses them),
    /// updated in place.
    key: Option<SoilKey>,
    context: Option<SoilContext>,
}

impl SoilState {
    /// Brings the soil up to date with `values` when a soil axis moved (`from` is the
    /// outermost position the last step changed).
    fn update(&mut self, sweep: &Sweep, plan: &Plan, values: &[f64], from: usize) {
        if self.key.is_some() && plan.soil_last.is_none_or(|last| last < from) {
            return;
        }
        let operating = &sweep.scenario.operating;
        let params = self.fields.params(self.base, values);
        let wheel = self.fields.wong_reece(self.wheel, values);
        let key = (params, wheel);
        if self.key.is_some_and(|k| k == key) {
            return;
        }
        self.key = Some(key);
        // From the last soil, computing only the parts whose inputs moved; a context that the
        // update refuses is not used again.
        match self.context.as_mut() {
            Some(context) => {
                if !context.update(params, wheel, operating) {
                    self.context = None;
                }
            }
            None => {
                self.context = inputs::soil(params, wheel)
                    .ok()
                    .and_then(|soil| SoilContext::new(&soil, operating).ok())
            }
        }
    }
}

/// About how many lanes a part of a block of two soil axes lays out (see
/// `Walk::run_soil_block`).
pub(super) const SOIL_BLOCK: usize = 1024;

/// How the innermost axis is walked in this part.
#[derive(Debug, Clone, Copy)]
struct Inner {
    /// The innermost axis and its position in the iteration order.
    axis: Option<usize>,
    position: usize,
    /// Whether each vehicle runs whole segments: without CSV lines (which go out
    /// configuration by configuration), and unless the soil changes with the axis.
    segments: bool,
    /// Whether a segment of an innermost soil axis the batch kernel reads is tallied from
    /// one batch a vehicle (every vehicle staged).
    soil_segments: bool,
    /// Whether the innermost axis is an operating value (its points computed a segment at a
    /// time).
    operating: bool,
}

/// A part of a sweep in progress.
pub(super) struct Walk<'s> {
    sweep: &'s Sweep,
    plan: &'s Plan,
    lines: bool,
    inner: Inner,
    /// The odometer (each axis's index) and the axes' values.
    index: Vec<u32>,
    values: Vec<f64>,
    soil: SoilState,
    operating: Option<Operating>,
    /// The operating points along a segment of an innermost operating axis, and the first
    /// innermost value and length of the segment they were computed for.
    operatings: Vec<Option<Operating>>,
    operatings_key: Option<(usize, usize)>,
    /// Moves whenever the operating points (`operating` or `operatings`) are computed afresh.
    operatings_generation: u64,
    kernels: Vec<Kernel>,
    current: Vec<Current>,
    tallies: Vec<Tally>,
    rows: Rows,
    text: String,
    batched: Option<Batched>,
    /// The batch along the next to innermost axis, where the walk runs blocks of the two
    /// innermost axes (see [`Batched::tally_block`]).
    block: Option<Batched>,
    /// The next to innermost axis, where the walk runs blocks of two soil axes (see
    /// [`Batched::tally_soil_block`]).
    soil_block: Option<usize>,
}

/// Where a segment stands: its first configuration's number, and the innermost axis's values
/// `first..first + length` it runs through.
#[derive(Debug, Clone, Copy)]
struct Segment {
    combo: u64,
    first: usize,
    length: usize,
    /// The outermost position the step to it changed.
    from: usize,
}

impl<'s> Walk<'s> {
    /// The walk from configuration `start`.
    pub(super) fn new(sweep: &'s Sweep, plan: &'s Plan, lines: bool, start: u64) -> Walk<'s> {
        let scenario = &sweep.scenario;
        let index = sweep.decode(start, &plan.order);
        let values = (0..sweep.axes.len())
            .map(|a| sweep.tables[a][index[a] as usize])
            .collect();
        let batched = Batched::new(sweep, plan);
        let axis = plan.order.last().copied();
        let path = axis.map(|a| &sweep.axes[a].path);
        let segments = !lines && path.is_some_and(|p| !matches!(p, SweepPath::Soil(_)));
        Walk {
            inner: Inner {
                axis,
                position: plan.order.len().saturating_sub(1),
                segments,
                soil_segments: !lines
                    && batched.is_some()
                    && plan.vehicles.iter().all(|v| v.staged),
                operating: segments && matches!(path, Some(SweepPath::Operating(_))),
            },
            sweep,
            plan,
            lines,
            index,
            values,
            soil: SoilState {
                fields: SoilFields::new(scenario.units, &sweep.paths),
                base: scenario.soil.params(),
                wheel: scenario.soil.wong_reece(),
                key: None,
                context: None,
            },
            operating: Some(scenario.operating),
            operatings: Vec::new(),
            operatings_key: None,
            operatings_generation: 0,
            kernels: plan
                .vehicles
                .iter()
                .map(|p| Kernel::new(p, plan.inner_count))
                .collect(),
            current: scenario
                .vehicles
                .iter()
                .map(|v| Current {
                    vehicle: v.clone(),
                    whole: false,
                    moved: Some(0),
                })
                .collect(),
            tallies: vec![Tally::EMPTY; scenario.vehicles.len()],
            rows: Rows::default(),
            text: String::new(),
            batched,
            block: Batched::block_axis(sweep, plan)
                .filter(|_| !lines)
                .and_then(|axis| Batched::along(sweep, axis)),
            soil_block: Batched::soil_block_axis(sweep, plan).filter(|_| !lines),
        }
    }

    /// Evaluates the configurations of `range` (which starts where the walk does), tallying
    /// per vehicle and, with lines, writing their CSV lines.
    pub(super) fn run(mut self, range: std::ops::Range<u64>) -> (Vec<Tally>, String) {
        // The outermost position the last step changed: every axis, at first.
        let mut from = 0;
        let mut combo = range.start;
        while combo < range.end {
            let block = self.run_block(combo, range.end, from);
            if let Some(length) = block.or_else(|| self.run_soil_block(combo, range.end, from)) {
                from = self.advance_block(combo);
                combo += length as u64;
                continue;
            }
            let segment = self.segment(combo, range.end, from);
            let batch = segment.length > 1 && self.inner.soil_segments;
            if !(batch && self.tally_soil_segments(segment)) {
                for v in 0..self.tallies.len() {
                    self.run_vehicle(v, segment);
                }
            }
            from = self.advance(segment);
            combo += segment.length as u64;
        }
        (self.tallies, self.text)
    }

    /// Every vehicle over the block of the two innermost axes from configuration `combo`
    /// (changed from position `from` on), where the walk runs blocks, one starts there and
    /// ends by `end`, and its first soil is valid; returns its number of configurations.
    fn run_block(&mut self, combo: u64, end: u64, from: usize) -> Option<usize> {
        let (sweep, plan) = (self.sweep, self.plan);
        let [.., axis, inner] = plan.order[..] else {
            return None;
        };
        self.block.as_ref()?;
        let (count, inner_count) = (sweep.tables[axis].len(), plan.inner_count);
        let length = count * inner_count;
        if self.index[axis] != 0 || self.index[inner] != 0 || combo + length as u64 > end {
            return None;
        }
        self.soil.update(sweep, plan, &self.values, from);
        self.segment_operatings(0, inner_count, from);
        let Walk {
            block,
            soil,
            kernels,
            current,
            tallies,
            values,
            operatings,
            ..
        } = self;
        let (block, context) = (block.as_mut()?, soil.context.as_ref()?);
        for (v, vehicle_plan) in plan.vehicles.iter().enumerate() {
            let (kernel, now) = (&mut kernels[v], &mut current[v]);
            kernel.advance(vehicle_plan, now, from);
            let step = Step {
                context,
                operating: &sweep.scenario.operating,
                vehicle_plan,
                kernel: &mut *kernel,
                now,
                values,
                plan,
            };
            block.tally_block(sweep, step, operatings, (&mut tallies[v], combo));
            // What the block's steps of its two axes make stale.
            kernel.step(vehicle_plan, plan.position[axis]);
        }
        Some(length)
    }

    /// Every vehicle over the block of the two innermost axes, both soil values the kernel
    /// reads, from configuration `combo` (changed from position `from` on), where the walk
    /// runs such blocks, one starts there and ends by `end`, and its first soil and its
    /// operating point are valid; returns its number of configurations.
    fn run_soil_block(&mut self, combo: u64, end: u64, from: usize) -> Option<usize> {
        let (sweep, plan) = (self.sweep, self.plan);
        let (outer, inner) = (self.soil_block?, self.inner.axis?);
        let length = sweep.tables[outer].len() * plan.inner_count;
        if self.index[outer] != 0 || self.index[inner] != 0 || combo + length as u64 > end {
            return None;
        }
        self.soil.update(sweep, plan, &self.values, from);
        self.update_operating(from);
        let Walk {
            batched,
            soil,
            operating,
            kernels,
            current,
            tallies,
            values,
            ..
        } = self;
        let (batched, context) = (batched.as_mut()?, soil.context.as_ref()?);
        let operating = operating.as_ref()?;
        let at = (context, operating, &values[..]);
        // Parts of about SOIL_BLOCK lanes: long enough that a batch's own work is spread
        // over many lanes, short enough that its rows stay in the cache.
        let (count, inner_count) = (sweep.tables[outer].len(), plan.inner_count);
        let runs = (SOIL_BLOCK / inner_count).max(1);
        for first in (0..count).step_by(runs) {
            let part = first..(first + runs).min(count);
            let vehicles = plan.vehicles.iter().zip(kernels.iter_mut());
            let vehicles = vehicles.zip(current.iter_mut()).zip(tallies.iter_mut());
            let vehicles = vehicles.map(|(((p, k), c), t)| (p, k, c, t));
            // Within the block only its two axes move.
            let step = if first == 0 {
                from
            } else {
                plan.position[outer]
            };
            let start = combo + (first * inner_count) as u64;
            let where_ = (plan, outer, part);
            batched.tally_soil_block(sweep, at, where_, vehicles, (start, step));
        }
        Some(length)
    }

    /// The operating point brought up to date when a step from position `from` moved an
    /// operating axis.
    fn update_operating(&mut self, from: usize) {
        let (sweep, plan) = (self.sweep, self.plan);
        if plan.operating_last.is_some_and(|last| last >= from) {
            let scenario = &sweep.scenario;
            self.operating = inputs::operating(
                scenario.units,
                scenario.operating,
                &sweep.paths,
                &self.values,
            );
            self.operatings_generation += 1;
        }
    }

    /// Advances the odometer past the block from configuration `combo` and returns the
    /// outermost position it changed.
    fn advance_block(&mut self, combo: u64) -> usize {
        let [.., axis, _] = self.plan.order[..] else {
            return 0;
        };
        // (Either kind of block: the next to innermost axis and the innermost run through.)
        self.index[axis] = self.sweep.axes[axis].count - 1;
        let segment = Segment {
            combo,
            first: 0,
            length: self.plan.inner_count,
            from: 0,
        };
        self.advance(segment)
    }

    /// The segment from configuration `combo`: the soil and operating point brought up to
    /// date, and how far the innermost axis runs without another value moving.
    fn segment(&mut self, combo: u64, end: u64, from: usize) -> Segment {
        let (sweep, plan) = (self.sweep, self.plan);
        self.soil.update(sweep, plan, &self.values, from);
        // (Along a segment of an operating axis, the operating points are computed below.)
        if !self.inner.operating {
            self.update_operating(from);
        }
        let inner = self.inner;
        let first = inner.axis.map_or(0, |a| self.index[a] as usize);
        let whole = inner.segments || (inner.soil_segments && self.soil.context.is_some());
        let length = if whole {
            ((plan.inner_count - first) as u64).min(end - combo) as usize
        } else {
            1
        };
        if inner.operating {
            self.segment_operatings(first, length, from);
        }
        Segment {
            combo,
            first,
            length,
            from,
        }
    }

    /// The operating points along a segment of an innermost operating axis (those of the last
    /// segment, unless it ran through other values or an outer operating axis moved).
    fn segment_operatings(&mut self, first: usize, length: usize, from: usize) {
        let Some(a) = self.inner.axis else {
            return;
        };
        let moved = self
            .plan
            .operating_outer_last
            .is_some_and(|last| last >= from);
        if !moved && self.operatings_key == Some((first, length)) {
            return;
        }
        self.operatings_key = Some((first, length));
        self.operatings_generation += 1;
        let scenario = &self.sweep.scenario;
        self.operatings.clear();
        for k in first..first + length {
            self.values[a] = self.sweep.tables[a][k];
            self.operatings.push(inputs::operating(
                scenario.units,
                scenario.operating,
                &self.sweep.paths,
                &self.values,
            ));
        }
        self.values[a] = self.sweep.tables[a][first];
    }

    /// The operating point of a segment's j-th configuration.
    fn operating_at(&self, j: usize) -> Option<&Operating> {
        operating_of(self.inner.operating, &self.operatings, &self.operating, j)
    }

    /// Vehicle `v` over the segment: its configurations one at a time (all of them, or the
    /// first where the rest take the two passes).
    fn run_vehicle(&mut self, v: usize, segment: Segment) {
        let steady = self.plan.vehicles[v].steady && segment.length > 1;
        for j in 0..if steady { 1 } else { segment.length } {
            self.run_config(v, segment, j);
        }
        if steady {
            self.run_steady(v, segment);
        }
        if let Some(a) = self.inner.axis {
            self.values[a] = self.sweep.tables[a][segment.first];
        }
    }

    /// Tallies every vehicle over a segment of an innermost soil axis, one batch a vehicle
    /// on lanes laid out and validated once; false when the segment has no soil or
    /// operating point to batch (it is then walked one configuration at a time).
    fn tally_soil_segments(&mut self, segment: Segment) -> bool {
        let Walk {
            sweep,
            plan,
            batched,
            soil,
            operating,
            kernels,
            current,
            tallies,
            values,
            ..
        } = self;
        let (Some(batched), Some(context), Some(operating)) =
            (batched.as_mut(), soil.context.as_ref(), operating.as_ref())
        else {
            return false;
        };
        let vehicles = plan.vehicles.iter().zip(kernels).zip(current).zip(tallies);
        let vehicles = vehicles.map(|(((p, k), c), t)| (p, k, c, t));
        let at = (segment.first, segment.length, segment.combo, segment.from);
        batched.tally_segments(sweep, (context, operating, values), plan, vehicles, at);
        true
    }

    /// Vehicle `v` at the segment's j-th configuration: its stages brought up to date, its
    /// tally and, with lines, its CSV line.
    fn run_config(&mut self, v: usize, segment: Segment, j: usize) {
        let k = segment.first + j;
        // Within a segment only the innermost axis moves.
        let step = if j == 0 {
            segment.from
        } else {
            self.inner.position
        };
        if j > 0
            && let Some(a) = self.inner.axis
        {
            self.values[a] = self.sweep.tables[a][k];
        }
        self.kernels[v].advance(&self.plan.vehicles[v], &mut self.current[v], step);
        match self.evaluate(v, j, k) {
            Some((dp, dpw)) => {
                let ranks = &self.plan.ranks;
                self.tallies[v].count(dp, dpw, segment.combo + j as u64, ranks);
                if self.lines {
                    let name = self.sweep.scenario.vehicles[v].name();
                    let units = self.sweep.scenario.units;
                    self.sweep
                        .write_line(&mut self.text, name, &self.values, &self.rows, units);
                }
            }
            None => self.tallies[v].skipped += 1,
        }
    }

    /// Vehicle `v`'s DP and DP/W at the segment's j-th configuration (the innermost axis's
    /// value k), by its stages or the report's own code, with its rows in `rows` where lines
    /// are written; None where the report refuses it.
    fn evaluate(&mut self, v: usize, j: usize, k: usize) -> Option<(f64, f64)> {
        let operating = *self.operating_at(j)?;
        let Walk {
            sweep,
            plan,
            soil,
            kernels,
            current,
            values,
            rows,
            batched,
            lines,
            ..
        } = self;
        let context = soil.context.as_ref()?;
        let (vehicle_plan, kernel, now) = (&plan.vehicles[v], &mut kernels[v], &mut current[v]);
        if !vehicle_plan.staged {
            let evaluated = sweep.apply(now, values, plan)
                && vehicle_rows(context, &operating, &now.vehicle, sweep.set, None, rows).is_ok();
            // Every row set holds DP and DP/W.
            return evaluated
                .then(|| rows.get(Row::DrawbarPull).zip(rows.get(Row::DpPerWeight)))
                .flatten();
        }
        if let Some(batched) = batched.as_mut() {
            let step = Step {
                context,
                operating: &operating,
                vehicle_plan,
                kernel: &mut *kernel,
                now: &mut *now,
                values,
                plan,
            };
            batched.fill(sweep, step, k);
        }
        let (load, kinematics) = sweep.fill_stages(
            (context, &operating),
            vehicle_plan,
            kernel,
            now,
            (values, plan, k),
        )?;
        let pulls = Pulls::finite(load, kinematics)?;
        if *lines {
            closed_form_rows(load, &pulls, rows);
        }
        Some((load.drawbar_pull(), load.dp_per_weight()))
    }

    /// A steady vehicle's configurations of the segment after its first, in two passes: one
    /// that fills the slots the segment reads, one that combines and tallies them.
    fn run_steady(&mut self, v: usize, segment: Segment) {
        let (Some(_), Some(_)) = (self.inner.axis, self.soil.context.as_ref()) else {
            // No soil: every configuration of the segment is skipped.
            self.tallies[v].skipped += (segment.length - 1) as u64;
            return;
        };
        let vehicle_plan = &self.plan.vehicles[v];
        // The kinematics are the same along the segment when an outer axis moves them, and
        // the loads' slots are the segment's when the innermost does.
        let fixed = !(vehicle_plan.kinematics.inner || self.inner.operating);
        let kernel = &self.kernels[v];
        // With every slot of both stages filled, the first pass has nothing to do.
        let complete = kernel.load.complete() && kernel.kinematics.complete();
        if !complete {
            self.fill_steady(v, segment);
        }
        self.combine_steady(v, segment, fixed);
    }

    /// The first of [`Walk::run_steady`]'s passes: the slots the segment reads (most are
    /// filled already: a slot per inner value survives the outer axes the stage ignores).
    fn fill_steady(&mut self, v: usize, segment: Segment) {
        let (Some(a), Some(context)) = (self.inner.axis, self.soil.context.as_ref()) else {
            return;
        };
        let vehicle_plan = &self.plan.vehicles[v];
        // The vehicle's values move with the innermost axis when it is one of them.
        let moves = vehicle_plan.last == Some(self.inner.position);
        for j in 1..segment.length {
            let k = segment.first + j;
            let Some(&operating) = self.operating_at(j) else {
                continue;
            };
            let kernel = &mut self.kernels[v];
            let (l, q) = (vehicle_plan.load.slot(k), vehicle_plan.kinematics.slot(k));
            if kernel.load.filled(l)
                && (kernel.load.value(l).is_none() || kernel.kinematics.filled(q))
            {
                continue;
            }
            self.values[a] = self.sweep.tables[a][k];
            let now = &mut self.current[v];
            if moves {
                now.mark_moved(self.inner.position);
            }
            // Only the slots count here: the second pass reads them.
            self.sweep.fill_stages(
                (context, &operating),
                vehicle_plan,
                kernel,
                now,
                (&self.values, self.plan, k),
            );
        }
    }

    /// The second of [`Walk::run_steady`]'s passes: each configuration combined from its
    /// slots and tallied. With `fixed` kinematics the segment's loads are read as a run of
    /// slots, which the first pass filled unless the operating point (the same along the
    /// segment) is invalid; the loop then skips them all.
    fn combine_steady(&mut self, v: usize, segment: Segment, fixed: bool) {
        if !self.plan.vehicles[v].load.inner && self.tally_run(v, segment) {
            return;
        }
        let Segment {
            combo,
            first,
            length,
            ..
        } = segment;
        let Walk {
            plan,
            kernels,
            tallies,
            operatings,
            operating,
            inner,
            ..
        } = self;
        let valid = |j: usize| operating_of(inner.operating, operatings, operating, j).is_some();
        let vehicle_plan = &plan.vehicles[v];
        let (load_plan, kinematics_plan) = (vehicle_plan.load, vehicle_plan.kinematics);
        let kernel = &kernels[v];
        let tally = &mut tallies[v];
        if fixed && load_plan.inner && valid(1) {
            let kinematics = kernel.kinematics.value(0);
            let loads = kernel.load.values(first + 1..first + length);
            for (j, load) in (1..).zip(loads) {
                tally.combine(load, kinematics, combo + j as u64, &plan.ranks);
            }
            return;
        }
        for j in 1..length {
            let k = first + j;
            let kinematics = match valid(j) {
                false => None,
                true if fixed => kernel.kinematics.value(0),
                true => kernel.kinematics.value(kinematics_plan.slot(k)),
            };
            let load = kernel.load.value(load_plan.slot(k));
            tally.combine(load, kinematics, combo + j as u64, &plan.ranks);
        }
    }

    /// Tallies the segment's configurations after its first as one run, where the innermost
    /// axis moves the kinematics alone: they share the load, so one DP/W, and count exactly
    /// when each has kinematics and the pulls' bound settles them all (false, nothing
    /// tallied, otherwise: the loop then takes them one by one).
    fn tally_run(&mut self, v: usize, segment: Segment) -> bool {
        let rest = (segment.length - 1) as u64;
        // An empty slot: no configuration of the segment needed the load (every operating
        // point is invalid); a refused load refuses them all.
        if self.kernels[v].load.value(0).is_none() {
            self.tallies[v].skipped += rest;
            return true;
        }
        let Some(largest) = self.span_largest(v, segment) else {
            return false;
        };
        let Some(load) = self.kernels[v].load.value(0) else {
            return false;
        };
        if !Pulls::bounded(load, largest) {
            return false;
        }
        let (dp, dpw) = (load.drawbar_pull(), load.dp_per_weight());
        let (combo, ranks) = (segment.combo + 1, &self.plan.ranks);
        self.tallies[v].count_run(dp, dpw, combo, rest, ranks);
        true
    }

    /// The largest [`Kinematics::largest`] over the segment's configurations after its first,
    /// `None` where one of them has no kinematics (an invalid operating point, kinematics
    /// refused or not computed). Kept while the kinematics and the operating points stay:
    /// only a `Some` (slots are filled, never emptied, within a generation).
    fn span_largest(&mut self, v: usize, segment: Segment) -> Option<f64> {
        let Segment { first, length, .. } = segment;
        let slots = self.plan.vehicles[v].kinematics;
        let Walk {
            kernels,
            inner,
            operatings,
            operating,
            operatings_generation,
            ..
        } = self;
        let kernel = &mut kernels[v];
        let key = (
            kernel.kinematics.generation(),
            *operatings_generation,
            first,
            length,
        );
        if let Some((k, largest)) = kernel.span
            && k == key
        {
            return Some(largest);
        }
        let mut largest = 1.0_f64;
        for j in 1..length {
            operating_of(inner.operating, operatings, operating, j)?;
            let factor = kernel.kinematics.value(slots.slot(first + j))?.largest();
            // A NaN (a factor that is not finite) stays, to fail the bound (`max` drops it).
            if factor > largest || factor.is_nan() {
                largest = factor;
            }
        }
        kernel.span = Some((key, largest));
        Some(largest)
    }

    /// Advances the odometer past the segment, the iteration order's last axis fastest, and
    /// returns the outermost position it changed.
    fn advance(&mut self, segment: Segment) -> usize {
        if let Some(a) = self.inner.axis {
            self.index[a] = (segment.first + segment.length - 1) as u32;
        }
        let mut from = 0;
        for (p, &a) in self.plan.order.iter().enumerate().rev() {
            from = p;
            self.index[a] += 1;
            let wrapped = self.index[a] == self.sweep.axes[a].count;
            if wrapped {
                self.index[a] = 0;
            }
            self.values[a] = self.sweep.tables[a][self.index[a] as usize];
            if !wrapped {
                break;
            }
        }
        from
    }
}

/// The operating point of a segment's j-th configuration: the segment's own along an
/// innermost operating axis, else the one point.
fn operating_of<'a>(
    inner_operating: bool,
    operatings: &'a [Option<Operating>],
    operating: &'a Option<Operating>,
    j: usize,
) -> Option<&'a Operating> {
    if inner_operating {
        operatings[j].as_ref()
    } else {
        operating.as_ref()
    }
}
