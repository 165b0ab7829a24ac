//! A vehicle's loads along the innermost axis as one batch of the batch kernel, when that
//! axis is a soil value the kernel reads (c, φ, kc, kφ, n): the memo's slots for the axis's
//! values are filled from one call instead of one evaluation each. A layer over the stages,
//! never a computation of its own: each slot holds what `Load::with_terms` gives for its
//! soil, to the bit (the batch kernel's lanes are its single lanes, `bekker-batch`'s tests),
//! which the sweep's differential proptest checks end to end.

use bekker_batch::{RowLanes, SoilLanes, ValidLanes};
use bekker_soil::SoilParams;

use super::{Current, Kernel, Plan, Sweep, Tally, VehiclePlan};
use crate::study::memo::Stage;

use bekker_report::inputs::{OperatingField, SoilField, SoilFields, SweepPath};
use bekker_report::stages::{
    Geometry, Kinematics, Load, Pulls, SoilContext, VehicleTerms, lanes_suffice, load_lanes,
};
use bekker_report::{Operating, UnitSystem};

/// Where one vehicle's iteration stands: what `Sweep::run_range` holds for it at a
/// configuration (its soil, operating point, plan, stages and current values).
pub(super) struct Step<'a> {
    pub(super) context: &'a SoilContext,
    pub(super) operating: &'a Operating,
    pub(super) vehicle_plan: &'a VehiclePlan,
    pub(super) kernel: &'a mut Kernel,
    pub(super) now: &'a mut Current,
    pub(super) values: &'a [f64],
    pub(super) plan: &'a Plan,
}

/// The batch's inputs and rows, kept across segments so that nothing is allocated per
/// segment once the first has run.
pub(super) struct Batched {
    /// The innermost axis and the soil field it sets.
    axis: usize,
    field: SoilField,
    fields: SoilFields,
    base: SoilParams,
    values: Vec<f64>,
    /// The lanes' soil values, and the slot (the innermost axis's index) of each lane.
    cohesion: Vec<f64>,
    phi: Vec<f64>,
    kc: Vec<f64>,
    kphi: Vec<f64>,
    n: Vec<f64>,
    slots: Vec<usize>,
    /// The configuration and the innermost values `from..to` the lanes were laid out for:
    /// every vehicle of a segment reads the same soils.
    laid: Option<(u64, usize, usize)>,
    rows: RowLanes,
}

impl Batched {
    /// The batch of `sweep`, when its innermost axis (in `plan`'s order) is a soil value the
    /// kernel reads and no row of the load needs the soil beyond it (Terzaghi's bearing
    /// capacity does).
    pub(super) fn new(sweep: &Sweep, plan: &Plan) -> Option<Batched> {
        Batched::along(sweep, *plan.order.last()?)
    }

    /// The batch along `axis`, when it is a soil value the kernel reads (see
    /// [`Batched::field`]).
    pub(super) fn along(sweep: &Sweep, axis: usize) -> Option<Batched> {
        let field = Batched::field(sweep, axis)?;
        let scenario = &sweep.scenario;
        Some(Batched {
            axis,
            field,
            fields: SoilFields::new(scenario.units, &sweep.paths),
            base: scenario.soil.params(),
            values: Vec::new(),
            cohesion: Vec::new(),
            phi: Vec::new(),
            kc: Vec::new(),
            kphi: Vec::new(),
            n: Vec::new(),
            slots: Vec::new(),
            laid: None,
            rows: RowLanes::default(),
        })
    }

    /// The soil field that `axis` sets, when it is one the kernel reads and no row of the
    /// load needs the soil beyond it: the axis can be batched as the innermost one.
    pub(super) fn field(sweep: &Sweep, axis: usize) -> Option<SoilField> {
        let field = match sweep.axes[axis].path {
            SweepPath::Soil(
                field @ (SoilField::Cohesion
                | SoilField::FrictionAngleDeg
                | SoilField::Kc
                | SoilField::Kphi
                | SoilField::N),
            ) => field,
            _ => return None,
        };
        lanes_suffice(&sweep.scenario.operating).then_some(field)
    }

    /// The axis of a block (see [`Batched::tally_block`]) in `plan`'s order: the next to
    /// innermost, when it is a soil value the kernel reads, the innermost moves only the
    /// kinematics (the slip or x) and every vehicle is staged with a kinematics slot for
    /// each innermost value.
    pub(super) fn block_axis(sweep: &Sweep, plan: &Plan) -> Option<usize> {
        let [.., axis, inner] = plan.order[..] else {
            return None;
        };
        let kinematic = matches!(
            sweep.axes[inner].path,
            SweepPath::Operating(OperatingField::Slip | OperatingField::X)
        );
        let staged = plan.vehicles.iter().all(|v| v.staged && v.kinematics.inner);
        (kinematic && staged && Batched::field(sweep, axis).is_some()).then_some(axis)
    }

    /// The outer axis of a soil block (see [`Batched::tally_soil_block`]) in `plan`'s order:
    /// the next to innermost, when it and the innermost are soil values the kernel reads and
    /// every vehicle is staged.
    pub(super) fn soil_block_axis(sweep: &Sweep, plan: &Plan) -> Option<usize> {
        let [.., outer, inner] = plan.order[..] else {
            return None;
        };
        let staged = plan.vehicles.iter().all(|v| v.staged);
        let soil = |axis| Batched::field(sweep, axis).is_some();
        (staged && soil(outer) && soil(inner)).then_some(outer)
    }

    /// Fills the load slots of the innermost axis's values from `first` to its last, for one
    /// staged vehicle whose load keeps a slot per value, when the slot of `first` is empty
    /// (the stage has just been invalidated). A value whose soil is invalid is left empty:
    /// the sweep skips its configuration before it asks for the load.
    pub(super) fn fill(&mut self, sweep: &Sweep, step: Step<'_>, first: usize) {
        let Step {
            context,
            operating,
            vehicle_plan,
            kernel,
            now,
            values,
            plan,
        } = step;
        let slot = vehicle_plan.load.slot(first);
        if !(vehicle_plan.staged && vehicle_plan.load.inner) || kernel.load.filled(slot) {
            return;
        }
        let at = (values, plan, vehicle_plan);
        let Some(staged) = StagedVehicle::of(sweep, (kernel, now), at, operating, first) else {
            return;
        };
        self.lay_out(sweep, values, (first, sweep.tables[self.axis].len()), None);
        if !self.evaluate(context, staged.terms, None) {
            return;
        }
        for (i, &slot) in self.slots.iter().enumerate() {
            let value = self.load(i, staged.vehicle, staged.terms);
            staged.load.get(slot, || value);
        }
    }

    /// The load of lane `i` of the last batch, as the report builds it (None where it is
    /// refused).
    fn load(
        &self,
        i: usize,
        vehicle: &bekker_vehicle::Vehicle,
        terms: &VehicleTerms,
    ) -> Option<Load> {
        let no_bearing = |_| Ok(None);
        let lane = self.rows.lane(i).filter(|lane| lane.finite)?;
        let geometry = Geometry::of(self.kc[i], self.kphi[i], vehicle).ok()?;
        let cone = Ok(lane.cone_index);
        Load::from_lane(&cone, vehicle, &geometry, terms, &lane, &no_bearing).ok()
    }

    /// Tallies one staged vehicle over a block of configurations (from `combo`): every value
    /// of this batch's axis, the next to innermost, times every value of the innermost axis,
    /// which moves only the kinematics (`operatings`: its operating points). One batch gives
    /// every soil's load rows (the block's soil is `context`, the first value's); a soil's
    /// configurations share its load, so one DP/W, and count as one run where each has
    /// kinematics and the pulls' bound settles them all, else one by one from its load as
    /// the report builds it.
    pub(super) fn tally_block(
        &mut self,
        sweep: &Sweep,
        step: Step<'_>,
        operatings: &[Option<Operating>],
        (tally, combo): (&mut Tally, u64),
    ) {
        let Step {
            context,
            vehicle_plan,
            kernel,
            now,
            values,
            plan,
            ..
        } = step;
        let (count, inner) = (sweep.tables[self.axis].len(), operatings.len());
        let skip_all = |tally: &mut Tally| tally.skipped += (count * inner) as u64;
        // The vehicle's terms read the slope, not the slip or x: any valid point will do.
        let Some(operating) = operatings.iter().flatten().next() else {
            return skip_all(tally);
        };
        let at = (values, plan, vehicle_plan);
        let Some(staged) = StagedVehicle::of(sweep, (kernel, now), at, operating, 0) else {
            return skip_all(tally);
        };
        let StagedVehicle {
            vehicle,
            terms,
            kinematics,
            ..
        } = staged;
        let kinematics_plan = vehicle_plan.kinematics;
        // The largest factor over the innermost values, None where one has no kinematics.
        let mut largest = Some(1.0_f64);
        for (k, operating) in operatings.iter().enumerate() {
            let factor = operating.and_then(|operating| {
                let slot = kinematics_plan.slot(k);
                let value =
                    kinematics.get(slot, || Kinematics::new(context, &operating, vehicle).ok());
                value.map(Kinematics::largest)
            });
            largest = largest
                .zip(factor)
                .map(|(m, f)| if f > m || f.is_nan() { f } else { m });
        }
        self.lay_out(sweep, values, (0, count), Some(combo));
        let acceptance = terms.acceptance();
        let (Some(acceptance), true) = (acceptance, self.evaluate(context, terms, None)) else {
            return skip_all(tally);
        };
        let mut lanes = self.slots.iter().enumerate().peekable();
        for s in 0..count {
            let first = combo + (s * inner) as u64;
            let lane = lanes.next_if(|(_, slot)| **slot == s).map(|(i, _)| i);
            let Some(i) = lane.filter(|&i| acceptance.accepts(&self.rows, i)) else {
                tally.skipped += inner as u64;
                continue;
            };
            let bound = acceptance.pull_bound(&self.rows, i);
            if largest.is_some_and(|largest| Pulls::within(bound, largest)) {
                let (dp, dpw) = (self.rows.drawbar_pull[i], self.rows.dp_per_weight[i]);
                tally.count_run(dp, dpw, first, inner as u64, &plan.ranks);
                continue;
            }
            let load = self.load(i, vehicle, terms);
            for (k, operating) in operatings.iter().enumerate() {
                let slot = kinematics_plan.slot(k);
                let kinematics = operating.and_then(|_| kinematics.value(slot));
                tally.combine(load.as_ref(), kinematics, first + k as u64, &plan.ranks);
            }
        }
    }

    /// Tallies every staged vehicle (`vehicles`, each with its plan, stages, current values
    /// and tally) over a segment of the innermost axis, its values `first..first + length`
    /// (configurations `combo..`, reached by a step from position `from`), straight from
    /// one batch a vehicle with the kinematics' factors: the segment's soils laid out and
    /// validated once, no load built and no soil but `context` (the segment's first, whose
    /// shear curve, K and cone depth every value shares). A configuration counts exactly
    /// when the report accepts it: its soil valid, its lane finite (every row the lane
    /// gives, the pulls included, and the plate modulus) and the rows of the vehicle's terms
    /// finite with its cone index.
    pub(super) fn tally_segments<'v>(
        &mut self,
        sweep: &Sweep,
        (context, operating, values): (&SoilContext, &Operating, &[f64]),
        plan: &Plan,
        vehicles: impl Iterator<Item = Vehicle<'v>>,
        (first, length, combo, from): (usize, usize, u64, usize),
    ) {
        self.lay_out(sweep, values, (first, first + length), Some(combo));
        // What the segment's steps of the innermost axis make stale.
        let inner = plan.order.len().saturating_sub(1);
        let at = (context, operating, values);
        self.tally_laid(
            sweep,
            at,
            plan,
            vehicles,
            (first, length, combo, from),
            inner,
        );
    }

    /// Tallies every staged vehicle (`vehicles`) over the configurations `combo..combo +
    /// length` from the laid-out lanes (lane slot `first + j`: configuration `combo + j`),
    /// validated once and one batch a vehicle; each vehicle's stages are brought up to date
    /// for a step from position `from`, then forgotten where the steps within the lanes,
    /// from position `stale` on, make them stale.
    fn tally_laid<'v>(
        &mut self,
        sweep: &Sweep,
        (context, operating, values): (&SoilContext, &Operating, &[f64]),
        plan: &Plan,
        vehicles: impl Iterator<Item = Vehicle<'v>>,
        (first, length, combo, from): (usize, usize, u64, usize),
        stale: usize,
    ) {
        let Batched {
            cohesion,
            phi,
            kc,
            kphi,
            n,
            slots,
            rows,
            ..
        } = self;
        let soils = soil_lanes([cohesion, phi, kc, kphi, n], context);
        let valid = soils.valid().ok();
        for (vehicle_plan, kernel, now, tally) in vehicles {
            kernel.advance(vehicle_plan, now, from);
            let step = Step {
                context,
                operating,
                vehicle_plan,
                kernel: &mut *kernel,
                now,
                values,
                plan,
            };
            let lanes = (valid.as_ref(), &mut *rows, &slots[..]);
            tally_lanes(sweep, step, lanes, (first, length), (tally, combo));
            kernel.step(vehicle_plan, stale);
        }
    }

    /// Tallies every staged vehicle over a part of a block of the two innermost axes, both
    /// soil values the kernel reads: the values `part` of `outer`, the next to innermost
    /// axis, times every value of this batch's (configurations from `combo` on, reached by a
    /// step from position `from`). One batch a vehicle of every configuration of the part
    /// (the block's soil is `context`, its first configuration's), laid out and validated
    /// once, tallied as a segment is.
    pub(super) fn tally_soil_block<'v>(
        &mut self,
        sweep: &Sweep,
        (context, operating, values): (&SoilContext, &Operating, &[f64]),
        (plan, outer, part): (&Plan, usize, std::ops::Range<usize>),
        vehicles: impl Iterator<Item = Vehicle<'v>>,
        (combo, from): (u64, usize),
    ) {
        let inner = sweep.tables[self.axis].len();
        let count = part.len();
        self.clear(values);
        self.laid = None;
        for (j, k) in part.enumerate() {
            self.values[outer] = sweep.tables[outer][k];
            self.append_run(sweep, (0, inner), j * inner);
        }
        // Slot j is the part's configuration j: the terms and the kinematics read no soil
        // value the block moves, so that their slot is the first's.
        let at = (context, operating, values);
        let stale = plan.position[outer];
        self.tally_laid(
            sweep,
            at,
            plan,
            vehicles,
            (0, count * inner, combo, from),
            stale,
        );
    }

    /// The kernel's rows of the laid-out lanes (at `context`'s cone depth, with its cone
    /// index's integrals) for `terms`, with `kinematics`' tractive and Janosi rows when given.
    fn evaluate(
        &mut self,
        context: &SoilContext,
        terms: &VehicleTerms,
        kinematics: Option<&Kinematics>,
    ) -> bool {
        let Batched {
            cohesion,
            phi,
            kc,
            kphi,
            n,
            rows,
            ..
        } = self;
        let soils = soil_lanes([cohesion, phi, kc, kphi, n], context);
        soils
            .valid()
            .is_ok_and(|valid| load_lanes(terms, kinematics, &valid, rows))
    }

    /// The lanes of the innermost axis's values `from..to` whose soil is valid, unless they
    /// are laid out already for configuration `combo` (the segment's other vehicles).
    fn lay_out(
        &mut self,
        sweep: &Sweep,
        values: &[f64],
        (from, to): (usize, usize),
        combo: Option<u64>,
    ) {
        let key = combo.map(|c| (c, from, to));
        if key.is_some() && key == self.laid {
            return;
        }
        self.laid = key;
        self.clear(values);
        self.append_run(sweep, (from, to), from);
    }

    /// Empties the lanes, and takes `values` as the axes' values they are laid out for.
    fn clear(&mut self, values: &[f64]) {
        let lanes = [
            &mut self.cohesion,
            &mut self.phi,
            &mut self.kc,
            &mut self.kphi,
            &mut self.n,
        ];
        for lane in lanes {
            lane.clear();
        }
        self.slots.clear();
        self.values.clear();
        self.values.extend_from_slice(values);
    }

    /// Appends the lanes of the innermost axis's values `from..to` whose soil is valid (the
    /// other axes' values `self.values`'), value k in slot `slot + k - from`.
    fn append_run(&mut self, sweep: &Sweep, (from, to): (usize, usize), slot: usize) {
        let table = &sweep.tables[self.axis][from..to];
        // In the internal system a value is the input itself: every lane is the segment's
        // soil with the innermost axis's field set (in SI, kc and kφ convert with n, so each
        // lane's soil is converted afresh).
        let field = self.field;
        let internal = self.fields.units() == UnitSystem::Imperial;
        let segment = self.fields.params(self.base, &self.values);
        if internal && self.lay_out_whole(segment, table, slot) {
            return;
        }
        for (slot, &value) in (slot..).zip(table) {
            let p = if internal {
                let mut p = segment;
                match field {
                    SoilField::Cohesion => p.cohesion = value,
                    SoilField::FrictionAngleDeg => p.friction_angle_deg = value,
                    SoilField::Kc => p.kc = value,
                    SoilField::Kphi => p.kphi = value,
                    _ => p.n = value,
                }
                p
            } else {
                self.values[self.axis] = value;
                self.fields.params(self.base, &self.values)
            };
            let lane = [p.cohesion, p.friction_angle_deg, p.kc, p.kphi, p.n];
            if bekker_batch::soil_valid(lane) {
                let columns = [
                    &mut self.cohesion,
                    &mut self.phi,
                    &mut self.kc,
                    &mut self.kphi,
                    &mut self.n,
                ];
                for (column, v) in columns.into_iter().zip(lane) {
                    column.push(v);
                }
                self.slots.push(slot);
            }
        }
    }
    /// The lanes in the internal system when every value of `table` gives a valid soil (the
    /// common case): whole columns at once, the segment's values and the table's; false
    /// (nothing laid out) otherwise.
    fn lay_out_whole(&mut self, segment: SoilParams, table: &[f64], slot: usize) -> bool {
        let p = segment;
        let mut columns = [p.cohesion, p.friction_angle_deg, p.kc, p.kphi, p.n];
        let inner = match self.field {
            SoilField::Cohesion => 0,
            SoilField::FrictionAngleDeg => 1,
            SoilField::Kc => 2,
            SoilField::Kphi => 3,
            _ => 4,
        };
        let inputs = bekker_batch::SOIL_INPUTS;
        // The fields the axis does not set, then the axis's values (and the moduli, not
        // both 0, where the axis sets one of them).
        columns[inner] = 1.0;
        let fixed = inputs
            .iter()
            .zip(columns)
            .all(|(input, v)| input.contains(v));
        let bounds = inputs[inner].bounds();
        let moving = table.iter().fold(true, |ok, &v| ok & bounds.contains(v));
        let other_modulus = match inner {
            2 => p.kphi,
            3 => p.kc,
            _ => 1.0,
        };
        let strength = other_modulus != 0.0 || table.iter().all(|&v| v != 0.0);
        let constant_moduli = matches!(inner, 2 | 3) || !(p.kc == 0.0 && p.kphi == 0.0);
        if !(fixed && moving && strength && constant_moduli) {
            return false;
        }
        let lanes = [
            &mut self.cohesion,
            &mut self.phi,
            &mut self.kc,
            &mut self.kphi,
            &mut self.n,
        ];
        let values = [p.cohesion, p.friction_angle_deg, p.kc, p.kphi, p.n];
        for (i, (column, value)) in lanes.into_iter().zip(values).enumerate() {
            if i == inner {
                column.extend_from_slice(table);
            } else {
                column.resize(column.len() + table.len(), value);
            }
        }
        self.slots.extend(slot..slot + table.len());
        true
    }
}

/// A staged vehicle of a batch brought up to date with the axes' values: the vehicle, its
/// terms and the stages a batch fills or reads.
struct StagedVehicle<'k> {
    vehicle: &'k bekker_vehicle::Vehicle,
    terms: &'k VehicleTerms,
    kinematics: &'k mut Stage<Kinematics>,
    load: &'k mut Stage<Load>,
}

impl<'k> StagedVehicle<'k> {
    /// The vehicle of `now` brought up to date with the axes' `values`, and its terms (on
    /// `operating`'s slope) from their slot for the innermost value `k`, computed where it
    /// is empty; None where the report refuses the vehicle (a value out of range).
    fn of(
        sweep: &Sweep,
        (kernel, now): (&'k mut Kernel, &'k mut Current),
        (values, plan, vehicle_plan): (&[f64], &Plan, &VehiclePlan),
        operating: &Operating,
        k: usize,
    ) -> Option<StagedVehicle<'k>> {
        if !sweep.apply(now, values, plan) {
            return None;
        }
        let vehicle = &now.vehicle;
        let Kernel {
            terms,
            kinematics,
            load,
            ..
        } = kernel;
        let terms = terms.get(vehicle_plan.terms.slot(k), || {
            Some(VehicleTerms::new(operating, vehicle))
        })?;
        Some(StagedVehicle {
            vehicle,
            terms,
            kinematics,
            load,
        })
    }
}

/// A staged vehicle of a segment: its plan, stages, current values and tally.
pub(super) type Vehicle<'v> = (
    &'v VehiclePlan,
    &'v mut Kernel,
    &'v mut Current,
    &'v mut Tally,
);

/// The laid-out lanes `columns` (c, φ, kc, kφ, n) at `context`'s cone depth, with its cone
/// index's integrals.
fn soil_lanes<'s>(columns: [&'s [f64]; 5], context: &'s SoilContext) -> SoilLanes<'s> {
    let [cohesion, friction_angle_deg, kc, kphi, n] = columns;
    SoilLanes {
        cohesion,
        friction_angle_deg,
        kc,
        kphi,
        n,
        cone_depth: context.soil.cone_depth(),
        cone_terms: context.cone_terms(),
        factors: None,
    }
}

/// One staged vehicle's tally over a segment (see [`Batched::tally_segments`]) from the
/// segment's validated lanes (`None`: refused), the batch's rows and each lane's slot.
fn tally_lanes(
    sweep: &Sweep,
    step: Step<'_>,
    (valid, rows, slots): (Option<&ValidLanes<'_, '_>>, &mut RowLanes, &[usize]),
    (first, length): (usize, usize),
    (tally, combo): (&mut Tally, u64),
) {
    let Step {
        context,
        operating,
        vehicle_plan,
        kernel,
        now,
        values,
        plan,
    } = step;
    let skip_all = |tally: &mut Tally| tally.skipped += length as u64;
    let at = (values, plan, vehicle_plan);
    let Some(staged) = StagedVehicle::of(sweep, (kernel, now), at, operating, first) else {
        return skip_all(tally);
    };
    let StagedVehicle {
        vehicle,
        terms,
        kinematics,
        ..
    } = staged;
    let kinematics = kinematics.get(vehicle_plan.kinematics.slot(first), || {
        Kinematics::new(context, operating, vehicle).ok()
    });
    let (Some(kinematics), Some(valid)) = (kinematics, valid) else {
        return skip_all(tally);
    };
    let acceptance = terms.acceptance();
    let (Some(acceptance), true) = (acceptance, load_lanes(terms, Some(kinematics), valid, rows))
    else {
        return skip_all(tally);
    };
    let rows = &*rows;
    let accepted = |i: usize| acceptance.accepts(rows, i);
    if slots.len() == length {
        // Every value's soil is valid: lane i is the segment's configuration i.
        tally.count_lanes((rows, length), &acceptance, combo, &plan.ranks);
        return;
    }
    let mut lanes = slots.iter().enumerate().peekable();
    for k in first..first + length {
        let j = (k - first) as u64;
        match lanes.next_if(|(_, slot)| **slot == k) {
            Some((i, _)) if accepted(i) => {
                let (dp, dpw) = (rows.drawbar_pull[i], rows.dp_per_weight[i]);
                tally.count(dp, dpw, combo + j, &plan.ranks);
            }
            _ => tally.skipped += 1,
        }
    }
}
