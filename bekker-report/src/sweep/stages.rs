//! The sweep's batch kernel: one vehicle's closed-form rows split into stages by the inputs
//! they depend on, so that a sweep recomputes a stage only when one of its inputs changes.
//!
//! - [`Geometry`]: the soil and the running gear's width and length (contact area, cohesion
//!   thrust and the logarithms of the Bevameter moduli and of the length).
//! - [`Kinematics`]: the soil, the slip, x and the contact length (the shear kernels τ/τmax at
//!   x and its mean over the contact, Janosi's factor).
//! - [`Load`]: the soil, the weight, the slope, the footprint and the grousers (pressure,
//!   strength, sinkage, compaction, the soil-thrust drawbar pulls, the WES rows).
//! - [`Pulls`]: whatever combines the kinematics with the load (the tractive force and effort,
//!   the tractive and Janosi drawbar pulls), a few multiplications per configuration.
//!
//! Every value is computed by the same operations in the same order as the report's
//! `vehicle_rows` (so a sweep's rows are `bdtm run`'s to the bit), and a stage that yields a
//! row that is not finite yields `None`: the configuration is then skipped, as the report
//! would refuse it.

use bekker_vehicle::Vehicle;

use crate::evaluate::SoilContext;
use crate::rows::{Row, Rows};
use crate::scenario::Operating;

/// What depends on the soil and the footprint's width and length only.
#[derive(Debug, Clone, Copy)]
pub(super) struct Geometry {
    area: f64,
    cohesion: f64,
    ln_modulus: f64,
    ln_stiffness: f64,
    ln_length: f64,
}

impl Geometry {
    pub(super) fn new(context: &SoilContext, vehicle: &Vehicle) -> Option<Geometry> {
        let bevameter = context.soil.bevameter();
        let footprint = vehicle.footprint();
        let (b, l) = (footprint.width, footprint.length);
        let area = f64::from(footprint.count) * b * l;
        let cohesion = area * context.soil.mohr_coulomb().cohesion();
        (area.is_finite() && cohesion.is_finite()).then(|| Geometry {
            area,
            cohesion,
            ln_modulus: (bevameter.kc() / b + bevameter.kphi()).ln(),
            ln_stiffness: (bevameter.kc() + b * bevameter.kphi()).ln(),
            ln_length: l.ln(),
        })
    }
}

/// What depends on the soil, the slip, x and the contact length only: the dimensionless
/// kernels that the soil strength and the thrust multiply.
#[derive(Debug, Clone, Copy)]
pub(super) struct Kinematics {
    /// τ/τmax at i·x.
    force: f64,
    /// The mean of τ/τmax over the contact length.
    mean: f64,
    /// Janosi's factor 1 − (1 − e^(−t))/t at t = i·l/K, when the soil has a K.
    janosi: Option<f64>,
}

impl Kinematics {
    /// `None` when the x that applies lies outside the contact.
    pub(super) fn new(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
    ) -> Option<Kinematics> {
        let x = vehicle.evaluation_x(operating.x()).ok()?;
        let shear = &context.shear;
        let slip = operating.slip().get();
        let l = vehicle.footprint().length;
        let u = shear.k1() * slip * x;
        let big_u = shear.k1() * slip * l;
        Some(Kinematics {
            force: shear.normalized_at(u),
            mean: shear.mean_normalized_at(big_u),
            janosi: context
                .soil
                .shear_modulus_k()
                .map(|k| bekker_soil::janosi_factor(slip * l / k)),
        })
    }
}

/// The WES rows.
#[derive(Debug, Clone, Copy)]
struct Wes {
    mobility_index: f64,
    vci1: f64,
    vci50: f64,
}

/// What depends on the soil, the weight, the slope, the footprint and the grousers, and not
/// on the slip or x.
#[derive(Debug, Clone, Copy)]
pub(super) struct Load {
    weight: f64,
    area: f64,
    cone_index: f64,
    grade: f64,
    cohesion: f64,
    friction: f64,
    total: f64,
    pressure: f64,
    strength: f64,
    sinkage: f64,
    resistance: f64,
    drawbar_pull: f64,
    grouser_pull: f64,
    wes: Option<Wes>,
}

impl Load {
    /// `None` when a row would not be finite or the WES formulas refuse the vehicle.
    pub(super) fn new(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
        geometry: &Geometry,
    ) -> Option<Load> {
        let cone_index = *context.cone_index.as_ref().ok()?;
        let soil = &context.soil;
        let bevameter = soil.bevameter();
        let b = vehicle.footprint().width;
        let weight = vehicle.weight();
        let (cos, sin) = operating.slope_cos_sin();
        let soil_weight = weight * cos;
        let grade = weight * sin;
        let area = geometry.area;
        let c = soil.mohr_coulomb().cohesion();
        let tan = soil.mohr_coulomb().friction().tan();
        let friction = soil_weight * tan;
        let thrust = bekker_soil::Thrust {
            cohesion: geometry.cohesion,
            friction,
            total: geometry.cohesion + friction,
        };
        let pressure = soil_weight / area;
        let strength = c + pressure * tan;
        let sinkage = bevameter.sinkage_from_logs(pressure.ln(), geometry.ln_modulus);
        let resistance = bevameter.compaction_from_logs(
            soil_weight.ln(),
            geometry.ln_length,
            geometry.ln_stiffness,
        );
        let h = vehicle.grouser_height();
        let drawbar_pull = thrust.total - resistance - grade;
        let grouser_pull = thrust.with_grousers(h / b, b.atan2(h)) - resistance - grade;
        let wes = match vehicle.wes_vehicle() {
            None => None,
            Some(wes) => {
                let mi = bekker_wes::mobility_index(&wes).ok()?;
                let vci = bekker_wes::vehicle_cone_index(wes.vci_kind(), mi.value).ok()?;
                Some(Wes {
                    mobility_index: mi.value,
                    vci1: vci.one_pass,
                    vci50: vci.fifty_passes,
                })
            }
        };
        let load = Load {
            weight,
            area,
            cone_index,
            grade,
            cohesion: thrust.cohesion,
            friction: thrust.friction,
            total: thrust.total,
            pressure,
            strength,
            sinkage,
            resistance,
            drawbar_pull,
            grouser_pull,
            wes,
        };
        load.finite().then_some(load)
    }

    /// Whether every row this stage gives is finite.
    fn finite(&self) -> bool {
        self.rows().all(|(_, v)| v.is_finite())
    }

    /// The rows this stage gives, with their values.
    fn rows(&self) -> impl Iterator<Item = (Row, f64)> {
        let w = self.weight;
        let wes = self.wes.map(|wes| {
            [
                (Row::MobilityIndex, wes.mobility_index),
                (Row::Vci1, wes.vci1),
                (Row::Vci50, wes.vci50),
                (Row::CiMinusVci1, self.cone_index - wes.vci1),
                (Row::CiMinusVci50, self.cone_index - wes.vci50),
            ]
        });
        [
            (Row::ContactArea, self.area),
            (Row::ThrustCohesion, self.cohesion),
            (Row::ThrustFriction, self.friction),
            (Row::ThrustTotal, self.total),
            (Row::GroundPressure, self.pressure),
            (Row::SoilStrength, self.strength),
            (Row::Sinkage, self.sinkage),
            (Row::CompactionResistance, self.resistance),
            (Row::DrawbarPull, self.drawbar_pull),
            (Row::DpPerWeight, self.drawbar_pull / w),
            (Row::DrawbarPullGrouser, self.grouser_pull),
            (Row::DpGrouserPerWeight, self.grouser_pull / w),
            (Row::ConeIndex, self.cone_index),
            (Row::GradeResistance, self.grade),
        ]
        .into_iter()
        .chain(wes.into_iter().flatten())
    }

    /// The drawbar pull DP from the soil thrust, lb.
    pub(super) fn drawbar_pull(&self) -> f64 {
        self.drawbar_pull
    }

    /// DP/W.
    pub(super) fn dp_per_weight(&self) -> f64 {
        self.drawbar_pull / self.weight
    }
}

/// What combines the kinematics with the load.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pulls {
    force: f64,
    effort: f64,
    tractive_pull: f64,
    janosi: Option<(f64, f64)>,
}

impl Pulls {
    /// `None` when a row would not be finite.
    pub(super) fn new(load: &Load, kinematics: &Kinematics) -> Option<Pulls> {
        let force = load.strength * kinematics.force;
        let effort = load.strength * kinematics.mean;
        let tractive_pull = force * load.area - load.resistance - load.grade;
        let janosi = kinematics.janosi.map(|factor| {
            let thrust = load.total * factor;
            (thrust, thrust - load.resistance - load.grade)
        });
        let pulls = Pulls {
            force,
            effort,
            tractive_pull,
            janosi,
        };
        // The values of `rows`, checked without building them: this runs once per
        // configuration, where the iterator costs about a tenth of a sweep's instructions.
        let finite = force.is_finite()
            && effort.is_finite()
            && tractive_pull.is_finite()
            && (tractive_pull / load.weight).is_finite()
            && janosi.is_none_or(|(t, p)| t.is_finite() && p.is_finite());
        debug_assert_eq!(finite, pulls.rows(load).all(|(_, v)| v.is_finite()));
        finite.then_some(pulls)
    }

    /// The rows it gives, with their values.
    fn rows(&self, load: &Load) -> impl Iterator<Item = (Row, f64)> {
        let janosi = self
            .janosi
            .map(|(thrust, pull)| [(Row::ThrustJanosi, thrust), (Row::DrawbarPullJanosi, pull)]);
        [
            (Row::TractiveForce, self.force),
            (Row::TractiveEffort, self.effort),
            (Row::DrawbarPullTractive, self.tractive_pull),
            (Row::DpTractivePerWeight, self.tractive_pull / load.weight),
        ]
        .into_iter()
        .chain(janosi.into_iter().flatten())
    }
}

/// Writes the rows of a configuration into `rows`: exactly those the report gives with
/// `RowSet::ClosedForm`.
pub(super) fn fill_rows(load: &Load, pulls: &Pulls, rows: &mut Rows) {
    *rows = Rows::default();
    for (row, value) in load.rows().chain(pulls.rows(load)) {
        rows.set(row, value);
    }
}

/// One stage's values for one vehicle: a slot per value of the innermost axis when the stage
/// depends on it (so that the values survive while the outer axes it does not depend on
/// change), else one slot. A slot holds the generation it was computed in; a change of an
/// input starts a new generation, which empties every slot at once.
#[derive(Debug, Clone)]
pub(super) struct Stage<T> {
    generation: u64,
    slots: Vec<(u64, Option<T>)>,
}

impl<T: Copy> Stage<T> {
    pub(super) fn new(slots: usize) -> Stage<T> {
        Stage {
            generation: 1,
            slots: vec![(0, None); slots],
        }
    }

    /// Forgets every slot.
    pub(super) fn invalidate(&mut self) {
        self.generation += 1;
    }

    /// Whether `slot` holds a value of the current generation.
    #[inline]
    pub(super) fn filled(&self, slot: usize) -> bool {
        self.slots[slot].0 == self.generation
    }

    /// The value in `slot`, which must be filled (see [`Stage::filled`]).
    #[inline]
    pub(super) fn peek(&self, slot: usize) -> Option<&T> {
        debug_assert!(self.filled(slot));
        self.slots[slot].1.as_ref()
    }

    /// The value in `slot`, computed when the slot is empty.
    #[inline]
    pub(super) fn get(&mut self, slot: usize, compute: impl FnOnce() -> Option<T>) -> Option<&T> {
        let entry = &mut self.slots[slot];
        if entry.0 != self.generation {
            *entry = (self.generation, compute());
        }
        entry.1.as_ref()
    }
}

/// How one stage of one vehicle depends on the iteration: `inner` when it depends on the
/// innermost axis and keeps a slot per value of it; `last` the innermost position (in the
/// iteration order) of the other axes it depends on. A step of the odometer changes the axes
/// from some position inwards: the stage is stale when that position is at or before `last`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StagePlan {
    pub(super) inner: bool,
    pub(super) last: Option<usize>,
}

impl StagePlan {
    /// The plan of a stage that depends on the axes at `positions`, in an iteration of
    /// `axes` axes whose innermost one has `inner_count` values; a slot per value is kept only
    /// up to `max_slots` values (beyond, the stage is recomputed at every step).
    pub(super) fn new(
        positions: impl Iterator<Item = usize>,
        axes: usize,
        inner_count: usize,
        max_slots: usize,
    ) -> StagePlan {
        let positions: Vec<usize> = positions.collect();
        let innermost = axes.checked_sub(1);
        let inner = inner_count <= max_slots && innermost.is_some_and(|i| positions.contains(&i));
        let last = positions
            .into_iter()
            .filter(|&p| !(inner && Some(p) == innermost))
            .max();
        StagePlan { inner, last }
    }

    /// How many slots the stage needs.
    pub(super) fn slots(&self, inner_count: usize) -> usize {
        if self.inner { inner_count } else { 1 }
    }

    /// The slot for the innermost axis's value `k`.
    pub(super) fn slot(&self, k: usize) -> usize {
        if self.inner { k } else { 0 }
    }

    /// Whether a step that changed the axes from position `from` inwards makes it stale.
    pub(super) fn stale(&self, from: usize) -> bool {
        self.last.is_some_and(|last| last >= from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_keeps_a_slot_per_inner_value_only_when_it_depends_on_it() {
        // Three axes; the innermost (position 2) has 5 values.
        let weight_like = StagePlan::new([0, 2].into_iter(), 3, 5, 4096);
        assert_eq!(
            weight_like,
            StagePlan {
                inner: true,
                last: Some(0)
            }
        );
        assert_eq!(weight_like.slots(5), 5);
        assert!(weight_like.stale(0) && !weight_like.stale(1));
        let slip_like = StagePlan::new([1].into_iter(), 3, 5, 4096);
        assert_eq!(slip_like.slot(3), 0);
        assert!(slip_like.stale(1) && !slip_like.stale(2));
        // Too many inner values: no slots, recomputed at every step.
        let big = StagePlan::new([0, 2].into_iter(), 3, 5000, 4096);
        assert!(!big.inner && big.stale(2));
        // No dependence: never stale (computed once).
        assert!(!StagePlan::new([].into_iter(), 3, 5, 4096).stale(0));
    }

    #[test]
    fn a_new_generation_empties_every_slot() {
        let mut stage = Stage::<u32>::new(2);
        assert!(!stage.filled(1));
        assert_eq!(stage.get(1, || Some(7)), Some(&7));
        assert_eq!(stage.get(1, || Some(8)), Some(&7));
        assert!(stage.filled(1) && !stage.filled(0));
        assert_eq!(stage.peek(1), Some(&7));
        stage.invalidate();
        assert_eq!(stage.get(1, || None), None);
        assert_eq!(stage.get(1, || Some(9)), None);
    }
}
