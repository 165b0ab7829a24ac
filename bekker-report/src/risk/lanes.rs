//! A block's samples as lanes of the batch kernel, when only soil values the kernel and the
//! shear curve read are uncertain (c, φ, kc, kφ, n, K1, K2) and no row needs the soil beyond
//! its lane (Terzaghi's bearing capacity does): a chunk's draws are laid out as one batch of
//! soils, each with its shear curve's factors, and every vehicle's outcomes are read from
//! one call of the kernel instead of one evaluation a sample.
//!
//! A layer over the stages, never a computation of its own: a lane's rows are the bits
//! `Load::with_terms` gives for its soil (`bekker-batch`'s tests), its shear curve's factors
//! `bekker-shear`'s formulas with the batch's elementary functions (std's curves to 1e-12,
//! `bekker-batch/tests/shear.rs`; under a tabulated peak rule the curves are std's own, since
//! the rule's grid point could flip with the last bit of S_m), and a lane counts exactly when
//! the report accepts its load ([`Acceptance`], which the sweep shares). The factors enter an
//! outcome only through the finiteness of the tractive rows; the test in `risk/mod.rs`
//! compares whole reports with the per-sample evaluation, to the bit.

use bekker_batch::{FactorLanes, Isa, RowLanes, SoilLanes};
use bekker_shear::{PeakRule, ShearCurve};
use bekker_soil::SoilParams;
use bekker_vehicle::Vehicle;
use bekker_wes::ConeTerms;

use super::sample::{Chunk, Joint, Streams};
use super::{Outcome, Risk, Tally};
use crate::inputs::{SoilField, SoilFields, SweepPath};
use crate::model::stages::{Acceptance, Kinematics, VehicleTerms, lanes_suffice, load_lanes};
use crate::model::{Operating, UnitSystem};

/// The samples of one batch: (d + 2)·128 lanes with Sobol indices, few enough that their rows
/// stay in the cache.
pub(super) const CHUNK: usize = 128;

/// What a vehicle reads of the scenario, the same for every sample; None where the report
/// refuses the vehicle whatever the soil (its x off the contact, a row of its own that is not
/// finite).
struct LaneVehicle {
    terms: VehicleTerms,
    acceptance: Acceptance,
    /// The x at which the tractive force is taken and the contact length, in.
    x: f64,
    length: f64,
    /// Janosi's factor at the scenario's K, when the soil has one (no sample moves K).
    janosi: Option<f64>,
}

impl LaneVehicle {
    /// What `vehicle` reads of the scenario at `operating` with Janosi's K `k` (in, where the
    /// soil has one); None where the report refuses the vehicle whatever the soil.
    fn new(operating: &Operating, vehicle: &Vehicle, k: Option<f64>) -> Option<LaneVehicle> {
        let terms = VehicleTerms::new(operating, vehicle);
        terms.loading().ok()?;
        let length = vehicle.footprint().length;
        Some(LaneVehicle {
            acceptance: terms.acceptance()?,
            terms,
            x: vehicle.evaluation_x(operating.x()).ok()?,
            length,
            janosi: Kinematics::janosi(k, operating.slip().get(), length),
        })
    }
}

/// For each of c, φ, kc, kφ, n, K1 and K2 (in that order), the index of the uncertain value
/// that sets it, if one does (every path is one of those soil values).
fn sources(paths: &[SweepPath]) -> [Option<usize>; 7] {
    let target = |field: &SoilField| match field {
        SoilField::Cohesion => 0,
        SoilField::FrictionAngleDeg => 1,
        SoilField::Kc => 2,
        SoilField::Kphi => 3,
        SoilField::N => 4,
        SoilField::K1 => 5,
        _ => 6,
    };
    let mut sources = [None; 7];
    for (i, path) in paths.iter().enumerate() {
        if let SweepPath::Soil(field) = path {
            sources[target(field)] = Some(i);
        }
    }
    sources
}

/// A point of Saltelli's design: where it was evaluated, or why it was not.
#[derive(Debug, Clone, Copy)]
enum Point {
    /// Its draw left an input's allowed range (a row A_B^i of correlated inputs).
    Outside,
    /// The model refuses its soil.
    Refused,
    /// Evaluated on this lane.
    Lane(usize),
}

/// A chunk's soils as lanes, with what each vehicle's batch needs, kept across chunks (and
/// a thread's blocks) so that nothing is allocated once the largest chunk has run.
pub(super) struct Lanes {
    isa: Isa,
    fields: SoilFields,
    base: SoilParams,
    /// The scenario's c, φ, kc, kφ, n, K1 and K2, and where the units are the internal
    /// system, the index of the uncertain value that sets each (if one does).
    base_values: [f64; 7],
    in_place: Option<[Option<usize>; 7]>,
    cone_terms: Option<ConeTerms>,
    rule: PeakRule,
    slip: f64,
    vehicles: Vec<Option<LaneVehicle>>,
    sobol: bool,
    /// The chunk's draws of A and B, and one row A_B^i's latent scores and values.
    drawn: Chunk,
    moved: [Vec<f64>; 2],
    /// Each sample's points: A, then with Sobol B and A_B^1 … A_B^d.
    points: Vec<Point>,
    /// The lanes' soil values c, φ, kc, kφ, n.
    soils: [Vec<f64>; 5],
    /// The chunk's distinct shear curves (a sample's rows A_B^i share A's where they keep
    /// its K1 and K2): their K1 and K2, each lane's curve, each curve's index among the
    /// valid ones (None where the model refuses it), and the valid curves.
    shear_inputs: [Vec<f64>; 2],
    curve_of: Vec<usize>,
    /// The curve each curve rescales to its own K1 (its sample's A's, where only K1 moved),
    /// and the K1 and K2 of the others, built afresh, and their curves.
    base_of: Vec<Option<usize>>,
    fresh_inputs: [Vec<f64>; 2],
    fresh: Vec<Option<ShearCurve>>,
    valid_of: Vec<Option<usize>>,
    curves: Vec<Option<ShearCurve>>,
    valid: Vec<ShearCurve>,
    /// The valid curves' factors for the vehicle at hand (τ/τmax at i·x, its mean).
    curve_factors: [Vec<f64>; 2],
    /// The lanes' factors for the vehicle at hand (τ/τmax at i·x, its mean, Janosi's), and
    /// whether they are finite (and the lane's curve valid).
    factors: [Vec<f64>; 3],
    usable: Vec<bool>,
    rows: RowLanes,
    /// The DP/W of one sample's rows A_B^i.
    fab: Vec<f64>,
}

impl Lanes {
    /// The lanes of `risk`, when its uncertain inputs and its operating point allow them and
    /// it evaluates by lanes.
    pub(super) fn new(risk: &Risk, sobol: bool) -> Option<Lanes> {
        let s = &risk.scenario;
        let soil_only = risk.joint.paths.iter().all(|p| {
            matches!(
                p,
                SweepPath::Soil(
                    SoilField::Cohesion
                        | SoilField::FrictionAngleDeg
                        | SoilField::Kc
                        | SoilField::Kphi
                        | SoilField::N
                        | SoilField::K1
                        | SoilField::K2
                )
            )
        });
        if !(risk.engine == super::Engine::Lanes && soil_only && lanes_suffice(&s.operating)) {
            return None;
        }
        let base = s.soil.params();
        let operating = &s.operating;
        let vehicles = s
            .vehicles
            .iter()
            .map(|vehicle| LaneVehicle::new(operating, vehicle, base.shear_modulus_k))
            .collect();
        let d = risk.joint.dimension();
        let in_place = (s.units == UnitSystem::Imperial).then(|| sources(&risk.joint.paths));
        let b = base;
        Some(Lanes {
            isa: Isa::best(),
            base_values: [
                b.cohesion,
                b.friction_angle_deg,
                b.kc,
                b.kphi,
                b.n,
                b.k1,
                b.k2,
            ],
            in_place,
            fields: SoilFields::new(s.units, &risk.joint.paths),
            base,
            cone_terms: ConeTerms::new(base.n, base.cone_depth).ok(),
            rule: operating.peak_rule(),
            slip: operating.slip().get(),
            vehicles,
            sobol,
            drawn: Chunk::default(),
            moved: std::array::from_fn(|_| vec![0.0; d]),
            points: Vec::new(),
            soils: std::array::from_fn(|_| Vec::new()),
            shear_inputs: [Vec::new(), Vec::new()],
            curve_of: Vec::new(),
            base_of: Vec::new(),
            fresh_inputs: [Vec::new(), Vec::new()],
            fresh: Vec::new(),
            valid_of: Vec::new(),
            curves: Vec::new(),
            valid: Vec::new(),
            curve_factors: [Vec::new(), Vec::new()],
            factors: std::array::from_fn(|_| Vec::new()),
            usable: Vec::new(),
            rows: RowLanes::default(),
            fab: vec![0.0; d],
        })
    }

    /// Draws, evaluates and tallies `size` samples from the run's sample `first` on into
    /// `tallies` (one a vehicle), in chunks of [`CHUNK`], drawn from `streams` as the
    /// per-sample evaluation draws them (`Joint::draw_chunk`), so the two give the same
    /// numbers. Returns the draws redrawn, or
    /// None when one sample found no draw inside the allowed ranges.
    pub(super) fn run(
        &mut self,
        joint: &Joint,
        (streams, first): (&Streams, u64),
        size: usize,
        tallies: &mut [Tally],
    ) -> Option<u64> {
        let mut redrawn = 0;
        let mut done = 0;
        while done < size {
            let samples = CHUNK.min(size - done);
            let at = first + done as u64;
            redrawn += joint.draw_chunk(streams, at, samples, self.sobol, &mut self.drawn)?;
            self.lay_out(joint, samples);
            for (v, tally) in tallies.iter_mut().enumerate() {
                self.tally(v, samples, tally);
            }
            done += samples;
        }
        Some(redrawn)
    }

    /// The chunk's points, each a lane where its soil is valid.
    fn lay_out(&mut self, joint: &Joint, samples: usize) {
        let d = joint.dimension();
        self.points.clear();
        self.soils.iter_mut().for_each(Vec::clear);
        self.shear_inputs.iter_mut().for_each(Vec::clear);
        self.curve_of.clear();
        self.base_of.clear();
        let drawn = std::mem::take(&mut self.drawn);
        let ([la, lb], [xa, xb]) = (&drawn.latent, &drawn.values);
        let [mut lab, mut xab] = std::mem::take(&mut self.moved);
        for s in 0..samples {
            let at = s * d..(s + 1) * d;
            let (la, xa, lb, xb) = (&la[at.clone()], &xa[at.clone()], &lb[at.clone()], &xb[at]);
            let a = self.lane(xa, [None; 2]);
            self.points.push(a);
            if !self.sobol {
                continue;
            }
            let lane_of = |point: Point| match point {
                Point::Lane(lane) => Some(lane),
                _ => None,
            };
            let b = self.lane(xb, [lane_of(a), None]);
            self.points.push(b);
            let shares = [lane_of(a), lane_of(b)];
            for i in 0..d {
                let valid = joint.row([la, xa], [lb, xb], i, [&mut lab, &mut xab]);
                let point = if valid {
                    self.lane(&xab, shares)
                } else {
                    Point::Outside
                };
                self.points.push(point);
            }
        }
        self.drawn = drawn;
        self.moved = [lab, xab];
        self.build_curves();
    }

    /// The chunk's shear curves, with the operating point's peak rule; the valid ones in
    /// `valid`.
    fn build_curves(&mut self) {
        let [k1, k2] = &self.shear_inputs;
        let [fresh_k1, fresh_k2] = &mut self.fresh_inputs;
        fresh_k1.clear();
        fresh_k2.clear();
        for c in (0..k1.len()).filter(|&c| self.base_of[c].is_none()) {
            fresh_k1.push(k1[c]);
            fresh_k2.push(k2[c]);
        }
        let fresh = &mut self.fresh;
        if self.rule != PeakRule::Analytic {
            // The tabulated rule takes the grid point below or above S_m, which the last bit
            // of S_m can move: std's curves, as the per-sample evaluation builds them.
            fresh.clear();
            let curves = fresh_k1.iter().zip(fresh_k2.iter());
            fresh.extend(curves.map(|(&k1, &k2)| ShearCurve::new(k1, k2).ok()));
        } else if bekker_batch::shear_curves(self.isa, fresh_k1, fresh_k2, fresh).is_err() {
            // The two columns are laid out together: they have the same length.
            fresh.clear();
            fresh.resize(fresh_k1.len(), None);
        }
        self.curves.clear();
        let mut next = fresh.iter();
        for (c, base) in self.base_of.iter().enumerate() {
            let curve = match base.map(|b| self.curves[b]) {
                None => next.next().copied().flatten(),
                Some(Some(curve)) => curve.with_k1(k1[c]).ok(),
                // A's curve refused (its K1 alone can be): this one is built afresh.
                Some(None) => ShearCurve::new(k1[c], k2[c]).ok(),
            };
            self.curves.push(curve);
        }
        self.valid.clear();
        self.valid_of.clear();
        for curve in &self.curves {
            let ruled = curve.and_then(|c| c.with_peak_rule(self.rule).ok());
            self.valid_of.push(ruled.map(|c| {
                self.valid.push(c);
                self.valid.len() - 1
            }));
        }
    }

    /// The soil values c, φ, kc, kφ, n, K1 and K2 of a sample's `values`, in the internal
    /// system: the scenario's with the sample's set in place where they are that system's
    /// already, else by the soil fields' conversion.
    #[inline]
    fn soil_values(&self, values: &[f64]) -> [f64; 7] {
        match &self.in_place {
            Some(sources) => {
                // Each value picked from its source, without stores at a variable index
                // (which a load of the whole array would wait for).
                let pick = |t: usize| sources[t].map_or(self.base_values[t], |j| values[j]);
                std::array::from_fn(pick)
            }
            None => {
                let p = self.fields.params(self.base, values);
                [
                    p.cohesion,
                    p.friction_angle_deg,
                    p.kc,
                    p.kphi,
                    p.n,
                    p.k1,
                    p.k2,
                ]
            }
        }
    }

    /// The lane of the soil of `values`, or why there is none; `shares` are the lanes of its
    /// sample's A and B (where laid out already), whose curve it takes where its K1 and K2
    /// are theirs, or rescales where its K2 is.
    fn lane(&mut self, values: &[f64], shares: [Option<usize>; 2]) -> Point {
        let [c, phi, kc, kphi, n, p_k1, p_k2] = self.soil_values(values);
        let load = [c, phi, kc, kphi, n];
        // The soil the report would build: every input in range (those not uncertain are
        // the scenario's, which are) and a bearing strength.
        if !bekker_batch::soil_valid(load) {
            return Point::Refused;
        }
        let lane = self.curve_of.len();
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let [k1, k2] = &mut self.shear_inputs;
        let curves = shares.map(|lane| lane.map(|j| self.curve_of[j]));
        let equal = |c: &usize| same(k1[*c], p_k1) && same(k2[*c], p_k2);
        let curve = match curves.iter().flatten().find(|c| equal(c)) {
            Some(&c) => c,
            None => {
                // A point that keeps A's or B's K2 rescales that curve (`ShearCurve::with_k1`,
                // equal to the curve built afresh, without its transcendental functions).
                let base_of = &self.base_of;
                let rescales = |c: &usize| same(k2[*c], p_k2) && base_of[*c].is_none();
                let base = curves.iter().flatten().copied().find(rescales);
                k1.push(p_k1);
                k2.push(p_k2);
                self.base_of.push(base);
                k1.len() - 1
            }
        };
        for (column, v) in self.soils.iter_mut().zip(load) {
            column.push(v);
        }
        self.curve_of.push(curve);
        Point::Lane(lane)
    }

    /// Vehicle `v`'s rows of every lane: its factors on each lane's curve, then one batch.
    /// False when there are none (the vehicle refused whatever the soil).
    fn evaluate(&mut self, v: usize) -> bool {
        let Some(vehicle) = &self.vehicles[v] else {
            return false;
        };
        let [force, mean] = &mut self.curve_factors;
        let at = [self.slip, vehicle.x, vehicle.length];
        if bekker_batch::shear_factors(self.isa, &self.valid, at, force, mean).is_err() {
            // The vehicle's x lies on its contact (`evaluation_x`) and the slip in [0, 1].
            return false;
        }
        let janosi = vehicle.janosi.unwrap_or(0.0);
        let columns = &mut self.factors;
        columns.iter_mut().for_each(Vec::clear);
        self.usable.clear();
        for &curve in &self.curve_of {
            let f = match self.valid_of[curve] {
                Some(i) => [force[i], mean[i], janosi],
                None => [f64::NAN; 3],
            };
            // The kernel takes factors that are finite and ≥ 0, as a curve's are; a lane
            // whose factor is not finite has a pull that is not, which the report refuses,
            // and so does one whose curve the model refuses.
            let usable = f.iter().all(|v| v.is_finite() && *v >= 0.0);
            let f = if usable { f } else { [0.0; 3] };
            columns.iter_mut().zip(f).for_each(|(c, v)| c.push(v));
            self.usable.push(usable);
        }
        let [c, phi, kc, kphi, n] = &self.soils;
        let [force, mean, janosi] = &self.factors;
        let soils = SoilLanes {
            cohesion: c,
            friction_angle_deg: phi,
            kc,
            kphi,
            n,
            cone_depth: self.base.cone_depth,
            cone_terms: self.cone_terms.as_ref(),
            factors: Some(FactorLanes {
                force,
                mean,
                janosi: vehicle.janosi.map(|_| &janosi[..]),
            }),
        };
        let rows = &mut self.rows;
        (soils.valid()).is_ok_and(|valid| load_lanes(&vehicle.terms, None, &valid, rows))
    }

    /// Tallies vehicle `v` over the chunk's samples.
    fn tally(&mut self, v: usize, samples: usize, tally: &mut Tally) {
        let evaluated = self.evaluate(v);
        let per = if self.sobol { self.fab.len() + 2 } else { 1 };
        let (rows, usable) = (&self.rows, &self.usable);
        let acceptance = self.vehicles[v].as_ref().map(|v| v.acceptance);
        let outcome = |point: Point| match (point, acceptance) {
            (Point::Lane(l), Some(acceptance))
                if evaluated && usable[l] && acceptance.accepts(rows, l) =>
            {
                Some(Outcome {
                    drawbar_pull: rows.drawbar_pull[l],
                    dp_per_weight: rows.dp_per_weight[l],
                    sinkage: rows.sinkage[l],
                    margins: acceptance.margins(rows.cone_index[l]),
                })
            }
            _ => None,
        };
        for points in self.points.chunks_exact(per).take(samples) {
            let a = outcome(points[0]);
            if !self.sobol {
                tally.sample(a.as_ref(), None);
                continue;
            }
            let b = outcome(points[1]);
            let all = points[2..]
                .iter()
                .zip(&mut self.fab)
                .all(|(&p, f)| outcome(p).map(|o| *f = o.dp_per_weight).is_some());
            tally.sample(a.as_ref(), Some((b.as_ref(), all.then_some(&self.fab[..]))));
        }
    }
}
