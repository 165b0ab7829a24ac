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

use crate::study::lane_values;

use super::sample::{Chunk, Joint, Redraws, Refusal, Streams};
use super::{Outcome, Risk, Tally};
use bekker_report::inputs::{SoilField, SoilFields, SweepPath};
use bekker_report::stages::{Acceptance, Kinematics, VehicleTerms, lanes_suffice, load_lanes};
use bekker_report::{Operating, UnitSystem};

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

/// Whether `path` is a soil value that the kernel's lanes and the shear curve read (and no
/// row needs beyond its lane).
fn read_by_lanes(path: &SweepPath) -> bool {
    matches!(
        path,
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

/// Every lane's soil has its sample's place: sample s's points are the lanes s·per..(s+1)·per
/// (A, then with Sobol B and A_B^1 … A_B^d), whether the model takes them or not. A lane
/// the model refuses (a draw outside an allowed range, a soil without bearing strength) is
/// evaluated on the scenario's own soil, which it takes, and never counted: so each pass over
/// the lanes is one pass over whole columns, with no lane moved or looked up.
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
    /// The chunk's draws of A and B, and one row A_B^i's latent scores.
    drawn: Chunk,
    moved: Vec<f64>,
    /// Every point's values (d a point), and whether the model takes its soil.
    values: Vec<f64>,
    takes: Vec<bool>,
    /// The lanes' soil values c, φ, kc, kφ, n, K1, K2.
    soils: [Vec<f64>; 7],
    /// The chunk's distinct shear curves (a sample's rows A_B^i share A's where they keep
    /// its K1 and K2): their K1 and K2, each lane's curve, each curve's index among the
    /// valid ones (None where the model refuses it), and the valid curves.
    shear_inputs: [Vec<f64>; 2],
    curve_of: Vec<usize>,
    /// Under the tabulated peak rule (the analytic rule's factors need no curve): the curve
    /// each curve rescales to its own K1 (its sample's A's, where only K1 moved), and the K1
    /// and K2 of the others, built afresh, and their curves.
    base_of: Vec<Option<usize>>,
    fresh_inputs: [Vec<f64>; 2],
    fresh: Vec<Option<ShearCurve>>,
    valid_of: Vec<Option<usize>>,
    curves: Vec<Option<ShearCurve>>,
    valid: Vec<ShearCurve>,
    /// The valid curves' factors for the vehicle at hand (τ/τmax at i·x, its mean), then
    /// each curve's (0 where the curve or its factors are not usable) and whether usable.
    curve_factors: [Vec<f64>; 2],
    factors_of: [Vec<f64>; 2],
    usable_of: Vec<bool>,
    /// The lanes' factors for the vehicle at hand (τ/τmax at i·x, its mean, Janosi's), and
    /// whether the lane counts (the model takes its soil, its curve and its factors).
    factors: [Vec<f64>; 3],
    usable: Vec<bool>,
    rows: RowLanes,
    /// The DP/W of one sample's rows A_B^i.
    fab: Vec<f64>,
    /// For each row A_B^i, whether it keeps A's K1 and K2 (the values are set in place and
    /// its move reaches neither), so that it takes A's shear curve without a comparison.
    keeps_curve: Vec<bool>,
}

impl Lanes {
    /// The lanes of `risk`, when its uncertain inputs and its operating point allow them and
    /// it evaluates by lanes.
    pub(super) fn new(risk: &Risk, sobol: bool) -> Option<Lanes> {
        let s = &risk.scenario;
        let soil_only = risk.joint.paths.iter().all(read_by_lanes);
        if !(risk.engine == super::Engine::Lanes && soil_only && lanes_suffice(&s.operating)) {
            return None;
        }
        let b = s.soil.params();
        let base_values = lane_values(&b);
        // The scenario's soil stands in for the lanes the model refuses: it must be one the
        // kernel takes (a scenario's soil is, by the same checks).
        let [c, phi, kc, kphi, n, ..] = base_values;
        if !bekker_batch::soil_valid([c, phi, kc, kphi, n]) {
            return None;
        }
        let operating = &s.operating;
        let vehicles = s
            .vehicles
            .iter()
            .map(|vehicle| LaneVehicle::new(operating, vehicle, b.shear_modulus_k))
            .collect();
        let d = risk.joint.dimension();
        let in_place = (s.units == UnitSystem::Imperial).then(|| sources(&risk.joint.paths));
        let keeps_curve = (0..d)
            .map(|i| {
                // Where the values are converted (SI), every row compares its K1 and K2 with
                // A's: the sources stand in as `i` itself, which its row always reaches.
                let [.., k1, k2] = in_place.unwrap_or([Some(i); 7]);
                [k1, k2]
                    .iter()
                    .flatten()
                    .all(|&j| !risk.joint.reaches(i, j))
            })
            .collect();
        let isa = Isa::best();
        Some(Lanes {
            keeps_curve,
            isa,
            base_values,
            in_place,
            fields: SoilFields::new(s.units, &risk.joint.paths),
            base: b,
            cone_terms: bekker_batch::cone_terms(isa, b.n, b.cone_depth).ok(),
            rule: operating.peak_rule(),
            slip: operating.slip().get(),
            vehicles,
            sobol,
            drawn: Chunk::default(),
            moved: vec![0.0; d],
            values: Vec::new(),
            takes: Vec::new(),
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
            factors_of: [Vec::new(), Vec::new()],
            usable_of: Vec::new(),
            factors: std::array::from_fn(|_| Vec::new()),
            usable: Vec::new(),
            rows: RowLanes::default(),
            fab: vec![0.0; d],
        })
    }

    /// The points of a sample: A, then with Sobol B and every A_B^i.
    fn per(&self) -> usize {
        if self.sobol { self.fab.len() + 2 } else { 1 }
    }

    /// Draws, evaluates and tallies `size` samples from the run's sample `first` on into
    /// `tallies` (one a vehicle), in chunks of [`CHUNK`], drawn from `streams` as the
    /// per-sample evaluation draws them (`Joint::draw_chunk`), so the two give the same
    /// numbers. Returns the draws redrawn, or why the draws stopped (`share`: the redraws
    /// allowed a sample, as `Joint::draw_chunk` takes it).
    pub(super) fn run(
        &mut self,
        joint: &Joint,
        (streams, first): (&Streams, u64),
        (size, share): (usize, Option<f64>),
        tallies: &mut [Tally],
    ) -> Result<Redraws, Refusal> {
        let mut redrawn = Redraws::default();
        let mut done = 0;
        while done < size {
            let samples = CHUNK.min(size - done);
            let at = first + done as u64;
            let sobol = (self.sobol, share);
            let total = joint.draw_chunk(streams, (at, samples), sobol, &mut self.drawn)?;
            redrawn.add(total, &self.drawn.refused);
            self.lay_out(joint, samples);
            for (v, tally) in tallies.iter_mut().enumerate() {
                self.tally(v, samples, tally);
            }
            done += samples;
        }
        Ok(redrawn)
    }

    /// The chunk's points as lanes: their values, their soils, which the model takes, and
    /// their shear curves.
    fn lay_out(&mut self, joint: &Joint, samples: usize) {
        let d = joint.dimension();
        let per = self.per();
        let lanes = samples * per;
        self.values.resize(lanes * d, 0.0);
        self.takes.clear();
        // A and B are inside every allowed range (`draw_chunk` draws them again until they
        // are); a row A_B^i may not be.
        self.takes.resize(lanes, true);
        let ([la, lb], [xa, xb]) = (&self.drawn.latent, &self.drawn.values);
        let points = self.values.chunks_exact_mut(per * d);
        for (s, point) in points.take(samples).enumerate() {
            let at = s * d..(s + 1) * d;
            let (la, xa, lb, xb) = (&la[at.clone()], &xa[at.clone()], &lb[at.clone()], &xb[at]);
            let (a, rest) = point.split_at_mut(d);
            a.copy_from_slice(xa);
            if per == 1 {
                continue;
            }
            let (b, rows) = rest.split_at_mut(d);
            b.copy_from_slice(xb);
            for (i, row) in rows.chunks_exact_mut(d).enumerate() {
                let inside = joint.row([la, xa], [lb, xb], i, [&mut self.moved, row]);
                self.takes[s * per + 2 + i] = inside;
            }
        }
        self.soil_columns(d);
        self.check_soils();
        self.assign_curves(samples, per);
        self.build_curves();
    }

    /// Each lane's soil values c, φ, kc, kφ, n, K1 and K2 in the internal system, from its
    /// point's values: the scenario's with the point's set in place where they are that
    /// system's already (a column copied or filled), else by the soil fields' conversion.
    fn soil_columns(&mut self, d: usize) {
        let points = self.values.chunks_exact(d);
        let lanes = points.len();
        self.soils.iter_mut().for_each(Vec::clear);
        match &self.in_place {
            Some(sources) => {
                for ((column, source), base) in
                    self.soils.iter_mut().zip(sources).zip(self.base_values)
                {
                    column.resize(lanes, base);
                    if let Some(j) = *source {
                        let values = points.clone().map(|v| v[j]);
                        column.iter_mut().zip(values).for_each(|(c, v)| *c = v);
                    }
                }
            }
            None => {
                for values in points {
                    let soil = lane_values(&self.fields.params(self.base, values));
                    self.soils.iter_mut().zip(soil).for_each(|(c, v)| c.push(v));
                }
            }
        }
    }

    /// Which lanes the model takes: inside every allowed range (those not uncertain are the
    /// scenario's, which are) with a soil of bearing strength, as the report would build it;
    /// the others take the scenario's soil, on which the kernel's rows are defined.
    fn check_soils(&mut self) {
        let [c, phi, kc, kphi, n, ..] = &mut self.soils;
        bekker_batch::mark_valid(self.isa, [c, phi, kc, kphi, n], &mut self.takes);
        let refused = self.takes.iter().enumerate().filter(|(_, t)| !**t);
        for (lane, _) in refused {
            for (column, base) in self.soils.iter_mut().zip(self.base_values).take(5) {
                column[lane] = base;
            }
        }
    }

    /// Each lane's shear curve: a sample's B and rows A_B^i share its A's or B's where their
    /// K1 and K2 are the same bits; a row the model refuses takes A's, which it never reads.
    fn assign_curves(&mut self, samples: usize, per: usize) {
        self.shear_inputs.iter_mut().for_each(Vec::clear);
        self.curve_of.clear();
        self.base_of.clear();
        for s in 0..samples {
            let first = s * per;
            let a = self.curve(first, [None; 2]);
            if per == 1 {
                continue;
            }
            let b = self.curve(first + 1, [Some(a), None]);
            for (i, lane) in (first + 2..first + per).enumerate() {
                if self.takes[lane] && !self.keeps_curve[i] {
                    self.curve(lane, [Some(a), Some(b)]);
                } else {
                    self.curve_of.push(a);
                }
            }
        }
    }

    /// The curve of `lane`'s K1 and K2, which is one of the curves `shares` (its sample's
    /// A's and B's, where laid out already) where its K1 and K2 are theirs, else a new one
    /// that rescales one of them where its K2 is.
    fn curve(&mut self, lane: usize, shares: [Option<usize>; 2]) -> usize {
        let (p_k1, p_k2) = (self.soils[5][lane], self.soils[6][lane]);
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let [k1, k2] = &mut self.shear_inputs;
        let equal = |c: &usize| same(k1[*c], p_k1) && same(k2[*c], p_k2);
        let curve = match shares.iter().flatten().find(|c| equal(c)) {
            Some(&c) => c,
            None => {
                // A point that keeps A's or B's K2 rescales that curve (`ShearCurve::with_k1`,
                // equal to the curve built afresh, without its transcendental functions),
                // under the tabulated rule: the analytic rule's factors are the lanes' own
                // (`curve_factors`), built of no curve.
                let base_of = &self.base_of;
                let rescales = |c: &usize| same(k2[*c], p_k2) && base_of[*c].is_none();
                let tabulated = self.rule != PeakRule::Analytic;
                let base = (shares.iter().flatten().copied())
                    .filter(|_| tabulated)
                    .find(rescales);
                k1.push(p_k1);
                k2.push(p_k2);
                self.base_of.push(base);
                k1.len() - 1
            }
        };
        self.curve_of.push(curve);
        curve
    }

    /// The chunk's shear curves, with the operating point's tabulated peak rule; the valid
    /// ones in `valid` (the analytic rule's factors need no curve: `curve_factors`).
    fn build_curves(&mut self) {
        if self.rule == PeakRule::Analytic {
            // `curve_factors` computes the factors from the curves' K1 and K2 directly.
            return;
        }
        let [k1, k2] = &self.shear_inputs;
        let [fresh_k1, fresh_k2] = &mut self.fresh_inputs;
        fresh_k1.clear();
        fresh_k2.clear();
        for c in (0..k1.len()).filter(|&c| self.base_of[c].is_none()) {
            fresh_k1.push(k1[c]);
            fresh_k2.push(k2[c]);
        }
        // The tabulated rule takes the grid point below or above S_m, which the last bit of
        // S_m can move: std's curves, as the per-sample evaluation builds them.
        let fresh = &mut self.fresh;
        fresh.clear();
        let curves = fresh_k1.iter().zip(fresh_k2.iter());
        fresh.extend(curves.map(|(&k1, &k2)| ShearCurve::new(k1, k2).ok()));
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

    /// Each curve's factors for vehicle `v` (τ/τmax at i·x and its mean; zero, and not
    /// usable, where the curve is refused or a factor is not finite and ≥ 0, as the kernel
    /// takes them); false when the vehicle has none.
    fn curve_factors(&mut self, v: usize) -> bool {
        let Some(vehicle) = &self.vehicles[v] else {
            return false;
        };
        let [force, mean] = &mut self.curve_factors;
        let at = [self.slip, vehicle.x, vehicle.length];
        if self.rule == PeakRule::Analytic {
            // Each curve's factors from its K1 and K2 (NaN where the model refuses the
            // curve), vectorised: the bits of the curves' own factors.
            let [k1, k2] = &self.shear_inputs;
            let [force_of, mean_of] = &mut self.factors_of;
            if bekker_batch::lane_factors(self.isa, k1, k2, at, force_of, mean_of).is_err() {
                return false;
            }
            let usable = |v: f64| v.is_finite() && v >= 0.0;
            self.usable_of.clear();
            for (force, mean) in force_of.iter_mut().zip(mean_of.iter_mut()) {
                let ok = usable(*force) && usable(*mean);
                self.usable_of.push(ok);
                if !ok {
                    (*force, *mean) = (0.0, 0.0);
                }
            }
            return true;
        }
        if bekker_batch::shear_factors(self.isa, &self.valid, at, force, mean).is_err() {
            // The vehicle's x lies on its contact (`evaluation_x`) and the slip in [0, 1].
            return false;
        }
        let [force_of, mean_of] = &mut self.factors_of;
        force_of.clear();
        mean_of.clear();
        self.usable_of.clear();
        let usable = |v: f64| v.is_finite() && v >= 0.0;
        for valid in &self.valid_of {
            let f = match *valid {
                Some(i) if usable(force[i]) && usable(mean[i]) => Some((force[i], mean[i])),
                _ => None,
            };
            let (force, mean) = f.unwrap_or((0.0, 0.0));
            force_of.push(force);
            mean_of.push(mean);
            self.usable_of.push(f.is_some());
        }
        true
    }

    /// Vehicle `v`'s rows of every lane: its factors on each lane's curve, then one batch.
    /// False when there are none (the vehicle refused whatever the soil).
    fn evaluate(&mut self, v: usize) -> bool {
        if !self.curve_factors(v) {
            return false;
        }
        let Some(vehicle) = &self.vehicles[v] else {
            return false;
        };
        // The kernel takes factors that are finite and ≥ 0, as a curve's are; a lane whose
        // factor is not finite has a pull that is not, which the report refuses, and so
        // does one whose curve or soil the model refuses.
        let janosi = vehicle.janosi.unwrap_or(0.0);
        let janosi_usable = janosi.is_finite() && janosi >= 0.0;
        let janosi = if janosi_usable { janosi } else { 0.0 };
        let [force, mean, janosi_column] = &mut self.factors;
        let [force_of, mean_of] = &self.factors_of;
        force.clear();
        force.extend(self.curve_of.iter().map(|&c| force_of[c]));
        mean.clear();
        mean.extend(self.curve_of.iter().map(|&c| mean_of[c]));
        janosi_column.clear();
        janosi_column.resize(self.curve_of.len(), janosi);
        self.usable.clear();
        let lanes = self.curve_of.iter().zip(&self.takes);
        let usable_of = &self.usable_of;
        self.usable
            .extend(lanes.map(|(&c, &takes)| takes & usable_of[c] & janosi_usable));
        let [c, phi, kc, kphi, n, ..] = &self.soils;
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
        let per = self.per();
        let (rows, usable) = (&self.rows, &self.usable);
        let acceptance = self.vehicles[v].as_ref().map(|v| v.acceptance);
        let outcome = |lane: usize| match acceptance {
            Some(acceptance) if evaluated && usable[lane] && acceptance.accepts(rows, lane) => {
                Some(Outcome {
                    drawbar_pull: rows.drawbar_pull[lane],
                    dp_per_weight: rows.dp_per_weight[lane],
                    sinkage: rows.sinkage[lane],
                    margins: acceptance.margins(rows.cone_index[lane]),
                })
            }
            _ => None,
        };
        for s in 0..samples {
            let first = s * per;
            let a = outcome(first);
            if per == 1 {
                tally.sample(a.as_ref(), None);
                continue;
            }
            let b = outcome(first + 1);
            let all = (first + 2..first + per)
                .zip(&mut self.fab)
                .all(|(lane, f)| outcome(lane).map(|o| *f = o.dp_per_weight).is_some());
            tally.sample(a.as_ref(), Some((b.as_ref(), all.then_some(&self.fab[..]))));
        }
    }
}
