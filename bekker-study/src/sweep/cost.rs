//! The choice of a sweep's iteration order when no CSV line fixes it: the order whose
//! estimated work is least. A step of the odometer makes stale the stages that read an axis
//! at or outside the position that moved, so the order decides how often each stage is
//! computed, whether a segment of the innermost axis is one batch of the kernel (a soil axis)
//! or one run of equal DP/W (an axis that moves only the kinematics), and how often the soil
//! is brought up to date. The order changes no result: the counts do not depend on it, and of
//! equal DP/W the best is the first in the axes' own order (`Ranks`); the sweep's
//! differential test compares orders chosen for different plans.

use super::lanes::Batched;
use super::walk::SOIL_BLOCK;
use super::{Plan, StagePlan, Sweep, VehiclePlan, change_cost};
use bekker_report::inputs::{SoilField, SweepPath};

/// The work of each piece, in instructions: callgrind's counts on `docs/bench/pairs.py`'s
/// workloads (only their ratios matter).
mod work {
    /// The vehicle's terms (`VehicleTerms`: WES rows and the kernel's loading).
    pub(super) const TERMS: f64 = 1000.0;
    /// The geometry (the moduli over the footprint).
    pub(super) const GEOMETRY: f64 = 100.0;
    /// The kinematics (the shear curve's factors and Janosi's).
    pub(super) const KINEMATICS: f64 = 560.0;
    /// A load (a batch of one of the kernel and the rows it leaves).
    pub(super) const LOAD: f64 = 720.0;
    /// A configuration combined from its stages and tallied.
    pub(super) const COMBINE: f64 = 25.0;
    /// A configuration walked on its own (its stages looked up, its step of the odometer).
    pub(super) const STEP: f64 = 120.0;
    /// A segment tallied as one run of equal DP/W.
    pub(super) const RUN: f64 = 60.0;
    /// A segment's own work: the odometer, the soil's and the operating point's checks.
    pub(super) const SEGMENT: f64 = 200.0;
    /// A lane of the kernel, tallied; more where the lanes' n moves (each lane's cone
    /// terms).
    pub(super) const LANE: f64 = 150.0;
    pub(super) const LANE_N: f64 = 150.0;
    /// A batch's own work a vehicle: the lanes laid out and validated, the kernel set up.
    pub(super) const BATCH: f64 = 3000.0;
    /// The soil brought up to date.
    pub(super) const SOIL: f64 = 300.0;
}

/// The most axes whose every order is tried (6! = 720 plans); beyond, the orders by the
/// cost of a change with each axis innermost in turn.
const EXHAUSTIVE: usize = 6;

impl Sweep {
    /// The iteration order: the axes' own when their lines are written (the CSV follows the
    /// user's order, the last axis fastest), else the least work of the orders tried (the
    /// first of equal ones, starting with the cheapest axis to change innermost).
    pub(super) fn order(&self, lines: bool) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.axes.len()).collect();
        if lines {
            return order;
        }
        order.sort_by_key(|&a| std::cmp::Reverse(change_cost(&self.axes[a].path)));
        let mut best = (self.work(&self.plan(order.clone())), order.clone());
        for candidate in self.candidates(&order) {
            let work = self.work(&self.plan(candidate.clone()));
            if work < best.0 {
                best = (work, candidate);
            }
        }
        best.1
    }

    /// The orders to try beside `order` (by the cost of a change).
    fn candidates(&self, order: &[usize]) -> Vec<Vec<usize>> {
        let n = order.len();
        if n <= EXHAUSTIVE {
            let mut all = Vec::new();
            permutations(&mut order.to_vec(), 0, &mut all);
            return all;
        }
        (0..n)
            .map(|i| {
                let mut candidate = order.to_vec();
                let inner = candidate.remove(i);
                candidate.push(inner);
                candidate
            })
            .collect()
    }

    /// The estimated work of an iteration by `plan`, in instructions.
    fn work(&self, plan: &Plan) -> f64 {
        let count = |p: usize| f64::from(self.axes[plan.order[p]].count);
        // The number of steps that move position p or one outside it.
        let steps: Vec<f64> = (0..plan.order.len())
            .scan(1.0, |product, p| {
                *product *= count(p);
                Some(*product)
            })
            .collect();
        let combinations = steps.last().copied().unwrap_or(1.0);
        let inner = plan.order.last().copied();
        let batched = inner.and_then(|a| Batched::field(self, a));
        let batched = batched.filter(|_| plan.vehicles.iter().all(|v| v.staged));
        let segments_run = inner.is_some_and(|a| !matches!(self.axes[a].path, SweepPath::Soil(_)));
        let segments = if segments_run || batched.is_some() {
            combinations / plan.inner_count as f64
        } else {
            combinations
        };
        let evaluations = |stage: &StagePlan| {
            let generations = stage.last.map_or(1.0, |last| steps[last]);
            generations * stage.slots(plan.inner_count) as f64
        };
        if let Some(axis) = Batched::block_axis(self, plan) {
            return self.block_work(plan, &evaluations, axis);
        }
        if let Some(outer) = Batched::soil_block_axis(self, plan) {
            return self.soil_block_work(plan, &evaluations, outer);
        }
        let vehicle = |v: &VehiclePlan| {
            if !v.staged {
                // The report's own code, whatever the order.
                return 0.0;
            }
            let stages =
                evaluations(&v.terms) * work::TERMS + evaluations(&v.kinematics) * work::KINEMATICS;
            if let Some(field) = batched {
                return stages + combinations * lane_work(field) + segments * work::BATCH;
            }
            let stages = stages
                + evaluations(&v.geometry) * work::GEOMETRY
                + evaluations(&v.load) * work::LOAD;
            let tally = if !(segments_run && v.steady) {
                combinations * (work::COMBINE + work::STEP)
            } else if v.load.inner {
                combinations * work::COMBINE + segments * work::STEP
            } else {
                segments * (work::RUN + work::STEP)
            };
            stages + tally
        };
        let soil = plan.soil_last.map_or(1.0, |last| match batched {
            Some(_) if last + 1 == plan.order.len() => segments,
            _ => steps[last],
        });
        plan.vehicles.iter().map(vehicle).sum::<f64>()
            + segments * work::SEGMENT
            + soil * work::SOIL
    }
}

impl Sweep {
    /// [`Sweep::work`] of a plan that runs blocks along `axis` (see
    /// `Batched::tally_block`): a lane and a run per soil value of a block.
    fn block_work(&self, plan: &Plan, evaluations: &dyn Fn(&StagePlan) -> f64, axis: usize) -> f64 {
        let lanes = self.combinations as f64 / plan.inner_count as f64;
        let blocks = lanes / f64::from(self.axes[axis].count);
        let lane = Batched::field(self, axis).map_or(work::LANE, lane_work);
        let vehicle = |v: &VehiclePlan| {
            evaluations(&v.terms) * work::TERMS
                + evaluations(&v.kinematics) * work::KINEMATICS
                + lanes * (lane + work::RUN)
        };
        plan.vehicles.iter().map(vehicle).sum::<f64>() + blocks * (work::SEGMENT + work::SOIL)
    }
}

impl Sweep {
    /// [`Sweep::work`] of a plan that runs blocks of two soil axes, `outer` and the
    /// innermost (see `Batched::tally_soil_block`): a lane per configuration, a batch per
    /// part of a block.
    fn soil_block_work(
        &self,
        plan: &Plan,
        evaluations: &dyn Fn(&StagePlan) -> f64,
        outer: usize,
    ) -> f64 {
        let count = self.axes[outer].count as usize;
        let blocks = self.combinations as f64 / (count * plan.inner_count) as f64;
        let runs = (SOIL_BLOCK / plan.inner_count).max(1);
        let parts = blocks * count.div_ceil(runs) as f64;
        // A batch's lanes take n from either axis: its cone terms move within the batch.
        let inner = plan.order.last().copied();
        let lane = [inner, Some(outer)]
            .into_iter()
            .flatten()
            .filter_map(|a| Batched::field(self, a))
            .map(lane_work)
            .fold(work::LANE, f64::max);
        let vehicle = |v: &VehiclePlan| {
            evaluations(&v.terms) * work::TERMS
                + evaluations(&v.kinematics) * work::KINEMATICS
                + self.combinations as f64 * lane
                + parts * work::BATCH
        };
        plan.vehicles.iter().map(vehicle).sum::<f64>() + blocks * (work::SEGMENT + work::SOIL)
    }
}

/// The work of a lane of the kernel along a soil `field`.
fn lane_work(field: SoilField) -> f64 {
    work::LANE
        + if field == SoilField::N {
            work::LANE_N
        } else {
            0.0
        }
}

/// Every order of `order[from..]` after `order[..from]`, appended to `all`.
fn permutations(order: &mut Vec<usize>, from: usize, all: &mut Vec<Vec<usize>>) {
    if from + 1 >= order.len() {
        all.push(order.clone());
        return;
    }
    for i in from..order.len() {
        order.swap(from, i);
        permutations(order, from + 1, all);
        order.swap(from, i);
    }
}
