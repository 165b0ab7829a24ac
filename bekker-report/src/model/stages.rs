//! The staged kernel: the one place where a vehicle's rows are composed.
//!
//! A vehicle's rows are split into stages by the inputs they depend on, so that a caller that
//! changes one input (a sweep, a chart) recomputes only the stages that read it:
//!
//! - [`SoilContext`]: the soil and the operating point's peak rule (the shear curve with its
//!   r, S_m and y_max, tan φ, the cone index of eq. 25).
//! - [`Geometry`]: kc, kφ and the footprint's width, length and count (contact area, the
//!   logarithms of the plate modulus kc/b + kφ and of kc + b·kφ, which the sinkage of eq. 22
//!   and the compaction of eq. 23 raise to 1/n).
//! - [`VehicleTerms`]: the vehicle and the slope alone, whatever the soil (the WES rows, the
//!   grouser geometry, the logarithms of the weight, the pressure and the length).
//! - [`Kinematics`]: the soil, the slip, x and the contact length (τ/τmax at i·x, eq. 10, its
//!   mean over the contact, eq. 18, Janosi's factor).
//! - [`Load`]: the soil, the weight, the slope, the footprint and the grousers (pressure,
//!   strength, sinkage, compaction, the soil-thrust drawbar pulls of eq. 19 and 24, the WES
//!   rows).
//! - [`Pulls`]: what combines the kinematics with the load (tractive force and effort, the
//!   tractive and Janosi drawbar pulls): a few multiplications.
//! - On demand, the rows found by iteration or by another contact model: the gradeability
//!   (`max_slope_deg`, the slope at which [`Load`]'s drawbar pull reaches 0), the optimum
//!   slip (`Optimum`) and Bekker's rigid wheel (`RigidWheelRows`).
//!
//! [`vehicle_rows`] composes them into a vehicle's [`Rows`]; the report calls it once per
//! vehicle and a sweep fills the same stages with its memoisation. A stage fails with the
//! report's own error, so a sweep skips exactly the configurations whose rows (of the row set
//! it computes) the report refuses.

use bekker_batch::{
    BatchError, Compaction as BatchCompaction, Factors, Isa, LaneRows, Loading, LoadingSpec,
    RowLanes, ValidLanes,
};
use bekker_shear::{PeakRule, QuadratureError, ShearCurve, ShearError, Slip};
use bekker_soil::{Contact, RigidWheel, Soil, SoilError, SoilParams, WongReece, janosi_factor};
use bekker_vehicle::{Kind, Vehicle, WesData};
use bekker_wes::{ConeTerms, WesError, WesVehicle};

use super::error::{ReportError, VehicleProblem};
use super::rows::{Row, Rows};
use super::scenario::{Compaction, Operating, VciConvention};
use super::units::{Dimension, UnitSystem};

/// What every vehicle's rows need of the soil, prepared once per soil and operating point:
/// the soil with the operating point's peak rule, its shear curve (tan φ, r, S_m and y_max
/// live in these) and its cone index.
#[derive(Debug, Clone)]
pub struct SoilContext {
    /// The soil, its shear curve with the operating point's peak rule.
    pub soil: Soil,
    /// The part of the cone index that depends on n and the depth only.
    cone_terms: Result<ConeTerms, WesError>,
    /// The soil's cone index (eq. 25, psi), or why the WES rows cannot be computed.
    pub cone_index: Result<f64, WesError>,
}

impl SoilContext {
    /// The soil with `operating`'s peak rule, its shear curve and its cone index; an error
    /// where the peak rule cannot be applied to the soil's shear curve.
    pub fn new(soil: &Soil, operating: &Operating) -> Result<SoilContext, ReportError> {
        let shear = soil.shear().with_peak_rule(operating.peak_rule())?;
        let soil = soil.with_shear(shear);
        let cone_terms =
            bekker_batch::cone_terms(Isa::best(), soil.bevameter().n(), soil.cone_depth());
        Ok(SoilContext {
            cone_index: SoilContext::cone_index_of(&soil, &cone_terms),
            soil,
            cone_terms,
        })
    }

    /// The cone index's integrals of the soil's n and cone depth, unless they overflow.
    pub fn cone_terms(&self) -> Option<&ConeTerms> {
        self.cone_terms.as_ref().ok()
    }

    /// The soil's shear curve, with the operating point's peak rule.
    #[inline]
    pub fn shear(&self) -> &ShearCurve {
        self.soil.shear()
    }

    fn cone_index_of(soil: &Soil, terms: &Result<ConeTerms, WesError>) -> Result<f64, WesError> {
        let bevameter = soil.bevameter();
        match terms {
            Ok(terms) => terms.cone_index(bevameter.kc(), bevameter.kphi()),
            Err(e) => Err(e.clone()),
        }
    }

    /// Sets the soil to the one of `params` with Wong and Reece's coefficients `[a0, a1, n1]`
    /// (the results of `inputs::soil_params` and `inputs::wong_reece`) at `operating`'s peak
    /// rule: afterwards the context equals the one that building the soil afresh and
    /// [`SoilContext::new`] give, computed from this one's parts, so that only the parts
    /// whose inputs moved are computed again (the shear curve when K1 or K2 moved, the cone
    /// index's integrals when n did). False where building it afresh fails; the context is
    /// then not to be used.
    pub fn update(
        &mut self,
        params: SoilParams,
        [a0, a1, n1]: [f64; 3],
        operating: &Operating,
    ) -> bool {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let before = *self.soil.shear();
        if self.soil.set_params(params).is_err() {
            return false;
        }
        let wheel = self.soil.wong_reece();
        if !(same(wheel.theta_m_a0(), a0)
            && same(wheel.theta_m_a1(), a1)
            && same(wheel.slip_sinkage_n1(), n1))
        {
            match WongReece::new(a0, a1, n1) {
                Ok(wheel) => self.soil.set_wong_reece(wheel),
                Err(_) => return false,
            }
        }
        let rule = operating.peak_rule();
        // `Soil::set_params` keeps the curve, with its peak rule, when K1 and K2 did not move,
        // and otherwise rescales or builds it with the analytic peak: the curve is the one
        // before exactly when its K1, K2 and rule are (a curve is a function of them).
        let curve = self.soil.shear();
        let kept = same(curve.k1(), before.k1())
            && same(curve.k2(), before.k2())
            && curve.peak_rule() == before.peak_rule();
        if !(kept && before.peak_rule() == rule) {
            let shear = if rule == PeakRule::Analytic && curve.peak_rule() == PeakRule::Analytic {
                // The rule only checks the curve.
                curve.with_peak_rule(rule)
            } else {
                ShearCurve::new(params.k1, params.k2).and_then(|curve| curve.with_peak_rule(rule))
            };
            match shear {
                Ok(shear) => self.soil.set_shear(shear),
                Err(_) => return false,
            }
        }
        let bevameter = self.soil.bevameter();
        let terms_hold = matches!(&self.cone_terms, Ok(terms)
            if same(terms.n(), bevameter.n()) && same(terms.depth(), self.soil.cone_depth()));
        if !terms_hold {
            self.cone_terms =
                bekker_batch::cone_terms(Isa::best(), bevameter.n(), self.soil.cone_depth());
        }
        self.cone_index = SoilContext::cone_index_of(&self.soil, &self.cone_terms);
        true
    }

    /// The bits of the soil values [`Geometry::new`] reads: kc and kφ.
    pub fn geometry_key(&self) -> [u64; 2] {
        let bevameter = self.soil.bevameter();
        [bevameter.kc().to_bits(), bevameter.kphi().to_bits()]
    }

    /// The bits of the soil values [`Kinematics::new`] reads: the shear curve (K1, K2 and the
    /// peak its rule found) and Janosi's K.
    pub fn kinematics_key(&self) -> [u64; 4] {
        let shear = self.shear();
        [
            shear.k1().to_bits(),
            shear.k2().to_bits(),
            shear.reference_displacement().to_bits(),
            self.soil.shear_modulus_k().map_or(u64::MAX, f64::to_bits),
        ]
    }

    /// The bits of the soil values [`Load::with_terms`] reads: c, φ, kc, kφ, n (with them
    /// the cone index), the cone depth and the unit weight.
    pub fn load_key(&self) -> [u64; 7] {
        let p = self.soil.params();
        [
            p.cohesion.to_bits(),
            p.friction_angle_deg.to_bits(),
            p.kc.to_bits(),
            p.kphi.to_bits(),
            p.n.to_bits(),
            p.cone_depth.to_bits(),
            p.unit_weight.map_or(u64::MAX, f64::to_bits),
        ]
    }
}

/// A value that must be finite, else the soil's overflow error for `quantity` (the error the
/// checked functions of `bekker-soil` give for it).
fn finite(quantity: &'static str, value: f64) -> Result<f64, VehicleProblem> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(VehicleProblem::Soil(SoilError::Overflow { quantity }))
    }
}

/// What depends on kc, kφ and the footprint's width, length and count only: the contact
/// area, and the check that the plate modulus kc/b + kφ is finite (the batch kernel takes its
/// logarithm).
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    /// A = N·b·l, in².
    area: f64,
}

impl Geometry {
    /// The geometry of `vehicle` on the context's soil.
    pub fn new(context: &SoilContext, vehicle: &Vehicle) -> Result<Geometry, VehicleProblem> {
        let bevameter = context.soil.bevameter();
        Geometry::of(bevameter.kc(), bevameter.kphi(), vehicle)
    }

    /// The geometry of moduli `kc` and `kphi` (a lane of a batch of soils).
    pub fn of(kc: f64, kphi: f64, vehicle: &Vehicle) -> Result<Geometry, VehicleProblem> {
        let footprint = vehicle.footprint();
        let (b, l) = (footprint.width, footprint.length);
        let area = finite("contact_area", f64::from(footprint.count) * b * l)?;
        finite("modulus", kc / b + kphi)?;
        Ok(Geometry { area })
    }
}

/// What depends on the soil, the slip, x and the contact length only: the dimensionless
/// kernels that the soil strength and the thrust multiply.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    /// τ/τmax at i·x (eq. 10).
    force: f64,
    /// The mean of τ/τmax over the contact length (eq. 18 over τmax·A).
    mean: f64,
    /// Janosi's factor 1 − (1 − e^(−t))/t at t = i·l/K, when the soil has a K.
    janosi: Option<f64>,
    /// The largest of 1 and the magnitudes of the factors above (see [`Load::pull_bound`]).
    largest: f64,
}

impl Kinematics {
    /// Fails when the x that applies lies outside the contact.
    pub fn new(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
    ) -> Result<Kinematics, VehicleProblem> {
        let x = vehicle.evaluation_x(operating.x())?;
        Ok(Kinematics::at(
            context,
            operating.slip().get(),
            x,
            vehicle.footprint().length,
        ))
    }

    /// At a slip in [0, 1] and an x in [0, l] on a contact of length l > 0 (in), which the
    /// caller has checked (a chart's curve along the contact).
    pub fn at(context: &SoilContext, slip: f64, x: f64, l: f64) -> Kinematics {
        let janosi = Kinematics::janosi(context.soil.shear_modulus_k(), slip, l);
        let [force, mean] = context.shear().factors(slip, x, l);
        Kinematics {
            force,
            mean,
            janosi,
            // NaN (a factor that is not finite) makes it NaN, which no bound passes.
            largest: 1.0_f64
                .max(force.abs())
                .max(mean.abs())
                .max(janosi.unwrap_or(0.0).abs())
                + (force + mean + janosi.unwrap_or(0.0)) * 0.0,
        }
    }

    /// Janosi's factor 1 − (1 − e^(−t))/t at t = i·l/K for Janosi's K (in), when the soil
    /// has one (a risk analysis's lanes take it once per vehicle: no sample moves K).
    pub fn janosi(k: Option<f64>, slip: f64, l: f64) -> Option<f64> {
        k.map(|k| janosi_factor(slip * l / k))
    }

    /// The largest of 1 and the factors' magnitudes (NaN where a factor is not finite): the
    /// K of [`Pulls::bounded`].
    pub fn largest(&self) -> f64 {
        self.largest
    }

    /// The factors the batch kernel multiplies for the tractive and Janosi rows: those that
    /// [`Pulls`] multiplies, so that the kernel's pulls are the stages' to the bit.
    pub fn factors(&self) -> Factors {
        Factors {
            force: self.force,
            mean: self.mean,
            janosi: self.janosi,
        }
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
pub struct Load {
    weight: f64,
    /// W·cos θ, the weight the soil carries, lb.
    soil_weight: f64,
    area: f64,
    cone_index: f64,
    grade: f64,
    /// The internal resistance, lb, when the vehicle gives one.
    internal: Option<f64>,
    /// What every drawbar pull subtracts beside the soil's resistances: the grade and the
    /// internal resistance, lb.
    losses: f64,
    /// Terzaghi's bearing capacity of the print, psi, when asked for.
    bearing: Option<f64>,
    cohesion: f64,
    friction: f64,
    total: f64,
    pressure: f64,
    strength: f64,
    sinkage: f64,
    resistance: f64,
    drawbar_pull: f64,
    /// DP/W, kept because a sweep reads it for every configuration that shares this load.
    dp_per_weight: f64,
    /// A bound B such that every row of [`Pulls`] is finite with kinematics whose factors
    /// are at most K ≥ 1 in magnitude whenever K·B < 1e300 (see [`Pulls::all_finite`]).
    pull_bound: f64,
    grouser_pull: f64,
    wes: Option<Wes>,
}

/// What the load takes from the vehicle and the operating point alone, whatever the soil:
/// the WES rows and the batch kernel's [`Loading`] (the footprint, the weight on the slope, the
/// logarithms and the grouser geometry its rows share). Computed once per vehicle by a caller
/// that evaluates one vehicle on many soils.
#[derive(Debug, Clone)]
pub struct VehicleTerms {
    wes: Result<Option<Wes>, WesError>,
    loading: Result<Loading, BatchError>,
}

impl VehicleTerms {
    /// The batch kernel's loading of the vehicle (which its validation accepts: every value
    /// comes from a validated vehicle and operating point).
    pub fn loading(&self) -> Result<&Loading, VehicleProblem> {
        self.loading
            .as_ref()
            .map_err(|e| VehicleProblem::Batch(e.clone()))
    }

    /// What the report asks of a load of these terms beside its batch-kernel lane's
    /// finiteness: None when it refuses every such load (a WES error, or a row of the
    /// loading itself — contact area, ground pressure, grade or internal resistance — or of
    /// the WES that is not finite); else the VCIs whose margins CI − VCI must be finite (a
    /// sweep that tallies lanes without building their loads).
    pub fn acceptance(&self) -> Option<Acceptance> {
        let loading = self.loading.as_ref().ok()?;
        let own = [
            loading.contact_area(),
            loading.ground_pressure(),
            loading.grade_resistance(),
            loading.internal_resistance().unwrap_or(0.0),
        ];
        let wes = self.wes.as_ref().ok()?;
        let w = wes.map_or([0.0; 3], |w| [w.mobility_index, w.vci1, w.vci50]);
        own.iter()
            .chain(&w)
            .all(|v| v.is_finite())
            .then_some(Acceptance {
                vci: wes.map(|w| [w.vci1, w.vci50]),
                area: loading.contact_area(),
                losses: loading.losses(),
                weight: loading.spec().weight,
            })
    }

    /// The terms of `vehicle` at `operating`'s slope; an error in either part is kept for the
    /// rows that need it.
    pub fn new(operating: &Operating, vehicle: &Vehicle) -> VehicleTerms {
        let footprint = vehicle.footprint();
        let loading = Loading::new(LoadingSpec {
            width: footprint.width,
            length: footprint.length,
            count: footprint.count,
            grouser_height: vehicle.grouser_height(),
            weight: vehicle.weight(),
            slope_deg: operating.slope_deg(),
            internal_resistance: vehicle.internal_resistance(),
            compaction: match operating.compaction() {
                Compaction::Spreadsheet => BatchCompaction::Spreadsheet,
                Compaction::PerTrack => BatchCompaction::PerTrack,
            },
            kinematics: None,
        });
        VehicleTerms {
            wes: VehicleTerms::wes(operating, vehicle),
            loading,
        }
    }

    fn wes(operating: &Operating, vehicle: &Vehicle) -> Result<Option<Wes>, WesError> {
        Ok(match WesVehicle::of(vehicle) {
            None => None,
            Some(wes) => {
                let mi = bekker_wes::mobility_index(&wes)?.value;
                let vci = match operating.vci() {
                    VciConvention::Spreadsheet => {
                        bekker_wes::vehicle_cone_index(wes.vci_kind(), mi)?
                    }
                    VciConvention::Nrmm => {
                        let deflection = match vehicle.wes() {
                            Some(WesData::Wheeled(tyres)) => tyres.deflection(),
                            _ => None,
                        };
                        bekker_wes::vehicle_cone_index_nrmm(wes.vci_kind(), mi, deflection)?
                    }
                };
                Some(Wes {
                    mobility_index: mi,
                    vci1: vci.one_pass,
                    vci50: vci.fifty_passes,
                })
            }
        })
    }
}

/// What the report asks of a batch-kernel lane of a vehicle's terms that accepts some loads
/// ([`VehicleTerms::acceptance`]): the lane finite, and its cone index's margins CI − VCI
/// finite where the vehicle has WES rows. A sweep and a risk analysis that tally lanes
/// without building their loads accept exactly the loads the report accepts.
#[derive(Debug, Clone, Copy)]
pub struct Acceptance {
    /// VCI1 and VCI50, psi, when the vehicle has WES data.
    vci: Option<[f64; 2]>,
    /// The contact area (in²), the losses (lb) and the weight (lb) of a lane's pulls' bound.
    area: f64,
    losses: f64,
    weight: f64,
}

impl Acceptance {
    /// Whether the report accepts lane `i` of `rows`.
    #[inline]
    pub fn accepts(&self, rows: &RowLanes, i: usize) -> bool {
        bekker_batch::accepted(rows, i, self.vci)
    }

    /// How many of the first `lanes` lanes of `rows` the report accepts, how many of those
    /// pull, and their highest DP/W (one pass of the batch's build).
    #[inline]
    pub fn tally(&self, rows: &RowLanes, lanes: usize) -> bekker_batch::LaneTally {
        bekker_batch::tally(Isa::best(), rows, lanes, self.vci)
    }

    /// The pulls' bound of lane `i`'s load: the one [`Load::from_lane`] gives it, for
    /// [`Pulls::within`].
    #[inline]
    pub fn pull_bound(&self, rows: &RowLanes, i: usize) -> f64 {
        pull_bound(
            (rows.soil_strength[i], self.area),
            rows.thrust_total[i],
            rows.compaction_resistance[i],
            self.losses,
            self.weight,
        )
    }

    /// CI − VCI1 and CI − VCI50 at a cone index CI (psi), as [`Load::cone_index_margins`]
    /// gives them, when the vehicle has WES rows.
    #[inline]
    pub fn margins(&self, cone_index: f64) -> Option<(f64, f64)> {
        self.vci
            .map(|[one, fifty]| (cone_index - one, cone_index - fifty))
    }
}

/// Whether a load's rows on `operating` come from the batch kernel's lane alone: every row
/// but Terzaghi's bearing capacity, which needs the soil as a whole.
pub fn lanes_suffice(operating: &Operating) -> bool {
    !operating.bearing_capacity()
}

/// The batch kernel's rows of `terms`' loading over the validated lanes of `soils` into
/// `rows`, with the tractive and Janosi rows of `kinematics` when given; false when the
/// terms have no loading, or the kinematics' factors are refused.
pub fn load_lanes(
    terms: &VehicleTerms,
    kinematics: Option<&Kinematics>,
    soils: &ValidLanes<'_, '_>,
    rows: &mut RowLanes,
) -> bool {
    let loading = terms
        .loading
        .as_ref()
        .ok()
        .and_then(|l| l.with_kinematics(kinematics.map(Kinematics::factors)).ok());
    loading
        .map(|loading| bekker_batch::evaluate_valid(Isa::best(), &loading, soils, rows))
        .is_some()
}

/// A row of a batch of lanes of one vehicle's loading, as [`lane_columns`] names it: a
/// column of the batch kernel's rows, a value of the vehicle's own (the same for every lane),
/// or a lane's cone index less a vehicle cone index (CI − VCI).
#[derive(Debug, Clone, Copy)]
pub enum LaneColumn<'a> {
    /// One value a lane.
    Lanes(&'a [f64]),
    /// The same value for every lane.
    Value(f64),
    /// A lane's cone index less this value, psi.
    ConeLess(&'a [f64], f64),
}

impl LaneColumn<'_> {
    /// The value of lane `i`, in the internal system; `i` must be a lane of the batch.
    #[inline(always)]
    pub fn at(&self, i: usize) -> f64 {
        match *self {
            LaneColumn::Lanes(values) => values[i],
            LaneColumn::Value(v) => v,
            LaneColumn::ConeLess(cone, v) => cone[i] - v,
        }
    }
}

/// The closed-form rows of a batch of lanes of `terms`' loading (`rows`, written by
/// [`load_lanes`]), each named by its [`Row`] at its index in [`Row::ALL`] (None for a row
/// the batch does not give): the report's closed-form rows of each lane's load, as
/// [`closed_form_rows`] writes them, column by column (the test
/// `lane_columns_are_the_closed_form_rows` holds the two together). A lane's values are
/// meaningful where the report accepts it ([`Acceptance::accepts`]); None where the terms
/// have no loading.
pub fn lane_columns<'a>(
    terms: &VehicleTerms,
    rows: &'a RowLanes,
) -> Option<[Option<LaneColumn<'a>>; Row::COUNT]> {
    let loading = terms.loading.as_ref().ok()?;
    let wes = terms.wes.as_ref().ok()?;
    let mut columns = [None; Row::COUNT];
    let lanes = |v: &'a Vec<f64>| (v.len() == rows.len()).then_some(LaneColumn::Lanes(v));
    let own = [
        (
            Row::ContactArea,
            Some(LaneColumn::Value(loading.contact_area())),
        ),
        (Row::ThrustCohesion, lanes(&rows.thrust_cohesion)),
        (Row::ThrustFriction, lanes(&rows.thrust_friction)),
        (Row::ThrustTotal, lanes(&rows.thrust_total)),
        (
            Row::GroundPressure,
            Some(LaneColumn::Value(loading.ground_pressure())),
        ),
        (Row::SoilStrength, lanes(&rows.soil_strength)),
        (Row::Sinkage, lanes(&rows.sinkage)),
        (
            Row::CompactionResistance,
            lanes(&rows.compaction_resistance),
        ),
        (Row::DrawbarPull, lanes(&rows.drawbar_pull)),
        (Row::DpPerWeight, lanes(&rows.dp_per_weight)),
        (Row::DrawbarPullGrouser, lanes(&rows.drawbar_pull_grouser)),
        (Row::DpGrouserPerWeight, lanes(&rows.dp_grouser_per_weight)),
        (Row::ConeIndex, lanes(&rows.cone_index)),
        (
            Row::GradeResistance,
            Some(LaneColumn::Value(loading.grade_resistance())),
        ),
        (
            Row::InternalResistance,
            loading.internal_resistance().map(LaneColumn::Value),
        ),
        (Row::TractiveForce, lanes(&rows.tractive_force)),
        (Row::TractiveEffort, lanes(&rows.tractive_effort)),
        (Row::DrawbarPullTractive, lanes(&rows.drawbar_pull_tractive)),
        (
            Row::DpTractivePerWeight,
            lanes(&rows.dp_tractive_per_weight),
        ),
        (Row::ThrustJanosi, lanes(&rows.thrust_janosi)),
        (Row::DrawbarPullJanosi, lanes(&rows.drawbar_pull_janosi)),
    ];
    let cone = &rows.cone_index[..];
    let wes = wes.iter().flat_map(|w| {
        [
            (
                Row::MobilityIndex,
                Some(LaneColumn::Value(w.mobility_index)),
            ),
            (Row::Vci1, Some(LaneColumn::Value(w.vci1))),
            (Row::Vci50, Some(LaneColumn::Value(w.vci50))),
            (Row::CiMinusVci1, Some(LaneColumn::ConeLess(cone, w.vci1))),
            (Row::CiMinusVci50, Some(LaneColumn::ConeLess(cone, w.vci50))),
        ]
    });
    for (row, column) in own.into_iter().chain(wes) {
        columns[row.index()] = column;
    }
    Some(columns)
}

/// The bound B of a load's pulls (see [`Load::pull_bound`]) from its soil strength τmax
/// (psi) and contact area A (in²), its thrust H, compaction resistance Rc, losses and
/// weight W (lb).
#[inline]
fn pull_bound(
    (strength, area): (f64, f64),
    thrust: f64,
    resistance: f64,
    losses: f64,
    weight: f64,
) -> f64 {
    // With factors f, m, j at most K ≥ 1: |τmax·f|, |τmax·m| ≤ K·|τmax|·max(|A|, 1);
    // |τmax·f·A − Rc − losses| ≤ K·(|τmax|·max(|A|, 1) + |Rc| + |losses|), and over W at
    // most that over min(W, 1); |H·j| and |H·j − Rc − losses| ≤ K·(|H| + |Rc| + |losses|).
    // So every pull is at most K·B in magnitude, and rounding cannot carry a value below
    // 1e300 past f64::MAX.
    ((strength.abs() * area.abs().max(1.0)).max(thrust.abs()) + resistance.abs() + losses.abs())
        / weight.min(1.0)
}

/// The overflow error of the first of a lane's load rows that is not finite, in the order
/// the report checks them (the thrust, the strength, the compaction, the grousers, the cone
/// index, the sinkage); None when those are finite (a later check names any other row).
fn first_overflow(
    loading: &Loading,
    lane: &LaneRows,
    cone_index: &Result<f64, WesError>,
) -> Option<VehicleProblem> {
    let overflow = |quantity| Some(VehicleProblem::Soil(SoilError::Overflow { quantity }));
    let thrust = [
        lane.thrust_cohesion,
        lane.thrust_friction,
        lane.thrust_total,
    ];
    let ordered = [
        ("thrust_total", lane.thrust_total),
        ("soil_strength", lane.soil_strength),
        ("compaction_resistance", lane.compaction_resistance),
        ("grouser_thrust", loading.grouser_thrust(thrust)),
    ];
    if let Some((quantity, _)) = ordered.iter().find(|(_, v)| !v.is_finite()) {
        return overflow(quantity);
    }
    if let Err(e) = cone_index {
        return Some(VehicleProblem::Wes(e.clone()));
    }
    (!lane.sinkage.is_finite())
        .then(|| overflow("sinkage"))
        .flatten()
}

impl Load {
    /// Fails, as the report does, when a row would not be finite or the WES formulas refuse
    /// the vehicle.
    pub fn new(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
        geometry: &Geometry,
    ) -> Result<Load, VehicleProblem> {
        let terms = VehicleTerms::new(operating, vehicle);
        Load::with_terms(context, operating, vehicle, geometry, &terms)
    }

    /// [`Load::new`] with the vehicle's `terms` computed beforehand (for this vehicle and
    /// operating point).
    pub fn with_terms(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
        geometry: &Geometry,
        terms: &VehicleTerms,
    ) -> Result<Load, VehicleProblem> {
        let soil = &context.soil;
        // Eq. 19, 8, 22, 23 (exponent restored) and 24: the batch kernel's rows, a batch of
        // one lane.
        let lane =
            bekker_batch::evaluate_one(Isa::best(), terms.loading()?, soil, context.cone_terms());
        let bearing = |sinkage| {
            if !operating.bearing_capacity() {
                return Ok(None);
            }
            let gamma = soil.unit_weight().ok_or(VehicleProblem::Missing {
                field: "soil.unit_weight",
                reason: "the bearing capacity needs the soil's unit weight (lb/in^3 or N/m^3)",
            })?;
            let b = vehicle.footprint().width;
            // Near φ = 90° the factors themselves exceed f64, whatever the units: the row is
            // left out (vehicle_rows says why), not the report.
            match soil.bearing_capacity(b, sinkage, gamma, operating.n_gamma()) {
                Err(SoilError::BearingFactorsUndefined { .. }) => Ok(None),
                capacity => Ok(Some(capacity?)),
            }
        };
        Load::from_lane(
            &context.cone_index,
            vehicle,
            geometry,
            terms,
            &lane,
            &bearing,
        )
    }

    /// The load of one lane of the batch kernel (`lane`: the rows of `terms`' loading on one
    /// soil) with that soil's cone index and Terzaghi's `bearing` capacity at a sinkage
    /// (None where it is not asked for); fails, as the report does, naming the first row that
    /// is not finite.
    pub fn from_lane(
        cone_index: &Result<f64, WesError>,
        vehicle: &Vehicle,
        geometry: &Geometry,
        terms: &VehicleTerms,
        lane: &LaneRows,
        bearing: &dyn Fn(f64) -> Result<Option<f64>, VehicleProblem>,
    ) -> Result<Load, VehicleProblem> {
        let loading = terms.loading()?;
        let weight = vehicle.weight();
        let area = geometry.area;
        let pressure = finite("ground_pressure", loading.ground_pressure())?;
        if !lane.finite
            && let Some(problem) = first_overflow(loading, lane, cone_index)
        {
            return Err(problem);
        }
        let cone_index = cone_index.clone()?;
        let (sinkage, resistance) = (lane.sinkage, lane.compaction_resistance);
        let wes = terms.wes.clone()?;
        let (grade, internal) = (loading.grade_resistance(), loading.internal_resistance());
        let losses = loading.losses();
        let bearing = bearing(sinkage)?;
        let strength = lane.soil_strength;
        let pull_bound = pull_bound(
            (strength, area),
            lane.thrust_total,
            resistance,
            losses,
            weight,
        );
        let load = Load {
            weight,
            soil_weight: loading.soil_weight(),
            area,
            cone_index,
            grade,
            internal,
            losses,
            bearing,
            cohesion: lane.thrust_cohesion,
            friction: lane.thrust_friction,
            total: lane.thrust_total,
            pressure,
            strength,
            sinkage,
            resistance,
            drawbar_pull: lane.drawbar_pull,
            dp_per_weight: lane.dp_per_weight,
            pull_bound,
            grouser_pull: lane.drawbar_pull_grouser,
            wes,
        };
        if load.finite() {
            Ok(load)
        } else {
            Err(load.first_not_finite())
        }
    }

    /// Whether every row of [`Load::rows`] is finite, checked without building them (this
    /// runs for every sample of a risk analysis): Σ v·0 is 0 exactly when every v is finite
    /// (an infinity or a NaN makes it NaN), one pass without branches.
    #[inline]
    fn finite(&self) -> bool {
        let w = self.weight;
        let (wes, margins) = self.wes.map_or((0.0, 0.0), |wes| {
            (
                wes.mobility_index + wes.vci1 + wes.vci50,
                (self.cone_index - wes.vci1) + (self.cone_index - wes.vci50),
            )
        });
        let values = [
            self.area,
            self.cohesion,
            self.friction,
            self.total,
            self.pressure,
            self.strength,
            self.sinkage,
            self.resistance,
            self.drawbar_pull,
            self.dp_per_weight,
            self.grouser_pull,
            self.grouser_pull / w,
            self.cone_index,
            self.grade,
            self.internal.unwrap_or(0.0),
            self.bearing.unwrap_or(0.0),
        ];
        // The WES rows enter as sums: a sum of finite values may overflow, so they are
        // checked one by one when the sum is not finite.
        let finite = values.iter().map(|v| v * 0.0).sum::<f64>() == 0.0
            && ((wes + margins) * 0.0 == 0.0 || self.wes_rows_finite());
        debug_assert_eq!(finite, self.rows().all(|(_, v)| v.is_finite()));
        finite
    }

    #[cold]
    fn wes_rows_finite(&self) -> bool {
        self.wes.is_none_or(|wes| {
            [
                wes.mobility_index,
                wes.vci1,
                wes.vci50,
                self.cone_index - wes.vci1,
                self.cone_index - wes.vci50,
            ]
            .iter()
            .all(|v| v.is_finite())
        })
    }

    /// The error that names the first row that is not finite: the error path, kept out of
    /// the code that builds a load.
    #[cold]
    #[inline(never)]
    fn first_not_finite(&self) -> VehicleProblem {
        let row = self.rows().find(|(_, v)| !v.is_finite());
        VehicleProblem::NotFinite {
            row: row.map_or(Row::ContactArea.key(), |(row, _)| row.key()),
        }
    }

    /// The rows this stage gives, with their values, in the spreadsheet's order.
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
            (Row::DpPerWeight, self.dp_per_weight),
            (Row::DrawbarPullGrouser, self.grouser_pull),
            (Row::DpGrouserPerWeight, self.grouser_pull / w),
            (Row::ConeIndex, self.cone_index),
        ]
        .into_iter()
        .chain(wes.into_iter().flatten())
        .chain(std::iter::once((Row::GradeResistance, self.grade)))
        .chain(self.internal.map(|v| (Row::InternalResistance, v)))
        .chain(self.bearing.map(|v| (Row::BearingCapacity, v)))
    }

    /// The drawbar pull DP from the soil thrust, lb.
    pub fn drawbar_pull(&self) -> f64 {
        self.drawbar_pull
    }

    /// DP/W.
    pub fn dp_per_weight(&self) -> f64 {
        self.dp_per_weight
    }

    /// The sinkage z of eq. 22, in.
    pub fn sinkage_in(&self) -> f64 {
        self.sinkage
    }

    /// CI − VCI1 and CI − VCI50, psi, when the vehicle has WES data.
    pub fn cone_index_margins(&self) -> Option<(f64, f64)> {
        self.wes
            .map(|wes| (self.cone_index - wes.vci1, self.cone_index - wes.vci50))
    }

    /// W·cos θ, the weight the soil carries, lb.
    pub fn soil_weight(&self) -> f64 {
        self.soil_weight
    }

    /// The soil strength τmax = c + p·tan φ, psi.
    pub fn soil_strength(&self) -> f64 {
        self.strength
    }
}

/// A row of [`Pulls`] that came out NaN or infinite: the cheap error of the per-configuration
/// stage, which converts to the report's [`VehicleProblem::NotFinite`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotFinite(&'static str);

impl From<NotFinite> for VehicleProblem {
    fn from(NotFinite(row): NotFinite) -> VehicleProblem {
        VehicleProblem::NotFinite { row }
    }
}

/// What combines the kinematics with the load.
#[derive(Debug, Clone, Copy)]
pub struct Pulls {
    force: f64,
    effort: f64,
    tractive_pull: f64,
    janosi: Option<(f64, f64)>,
}

impl Pulls {
    /// Fails when a row would not be finite, naming the first such row.
    pub fn new(load: &Load, kinematics: &Kinematics) -> Result<Pulls, NotFinite> {
        match Pulls::combine(load, kinematics) {
            (pulls, true) => Ok(pulls),
            (pulls, false) => Err(pulls.first_not_finite(load)),
        }
    }

    /// The pulls when every row is finite: the per-configuration stage of a sweep, which only
    /// needs to know whether to skip.
    #[inline]
    pub fn finite(load: &Load, kinematics: &Kinematics) -> Option<Pulls> {
        let (pulls, finite) = Pulls::combine(load, kinematics);
        finite.then_some(pulls)
    }

    /// Whether the pulls' bound alone settles that every row they give is finite, for `load`
    /// with any kinematics whose [`Kinematics::largest`] is at most `largest` (a sweep's run of
    /// configurations that share a load): false says nothing.
    #[inline]
    pub fn bounded(load: &Load, largest: f64) -> bool {
        Pulls::within(load.pull_bound, largest)
    }

    /// [`Pulls::bounded`] for a load of pulls' bound `bound` (a lane's, [`Acceptance::pull_bound`]).
    #[inline]
    pub fn within(bound: f64, largest: f64) -> bool {
        largest * bound < 1e300
    }

    /// Whether every row the pulls give is finite, without keeping them (a sweep's tally).
    #[inline]
    pub fn all_finite(load: &Load, kinematics: &Kinematics) -> bool {
        // The bound settles nearly every configuration with one product (NaN fails it).
        let bounded = Pulls::bounded(load, kinematics.largest);
        debug_assert!(!bounded || Pulls::combine(load, kinematics).1);
        bounded || Pulls::combine(load, kinematics).1
    }

    /// The pulls, and whether every row they give is finite.
    #[inline]
    fn combine(load: &Load, kinematics: &Kinematics) -> (Pulls, bool) {
        let force = load.strength * kinematics.force;
        let effort = load.strength * kinematics.mean;
        let tractive_pull = force * load.area - load.resistance - load.losses;
        let janosi = kinematics.janosi.map(|factor| {
            let thrust = load.total * factor;
            (thrust, thrust - load.resistance - load.losses)
        });
        let pulls = Pulls {
            force,
            effort,
            tractive_pull,
            janosi,
        };
        // The values of `rows`, checked without building them and without branches (this runs
        // once per configuration of a sweep): Σ v·0 is 0 exactly when every v is finite.
        let (thrust, pull) = janosi.unwrap_or((0.0, 0.0));
        let finite = [
            force,
            effort,
            tractive_pull,
            tractive_pull / load.weight,
            thrust,
            pull,
        ]
        .iter()
        .map(|v| v * 0.0)
        .sum::<f64>()
            == 0.0;
        debug_assert_eq!(finite, pulls.rows(load).all(|(_, v)| v.is_finite()));
        (pulls, finite)
    }

    /// The first of its rows that is not finite: the error path, kept out of the
    /// per-configuration code.
    #[cold]
    #[inline(never)]
    fn first_not_finite(&self, load: &Load) -> NotFinite {
        let row = self.rows(load).find(|(_, v)| !v.is_finite());
        NotFinite(row.map_or(Row::TractiveForce.key(), |(row, _)| row.key()))
    }

    /// The tractive force τ(i·x), psi.
    pub fn force(&self) -> f64 {
        self.force
    }

    /// The tractive effort per unit area (1/l)·∫τ(i·x)dx, psi.
    pub fn effort(&self) -> f64 {
        self.effort
    }

    /// The drawbar pull from the tractive force, τ(i·x)·A − Rc (less the grade and internal
    /// resistance), lb.
    pub fn tractive_pull(&self) -> f64 {
        self.tractive_pull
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

/// Writes the closed-form rows of a configuration into `rows` (every row but the iterative
/// ones and the rigid wheel's).
pub fn closed_form_rows(load: &Load, pulls: &Pulls, rows: &mut Rows) {
    *rows = Rows::default();
    for (row, value) in load.rows().chain(pulls.rows(load)) {
        rows.set(row, value);
    }
}

/// The largest slope (degrees) on which [`Load`]'s drawbar pull is ≥ 0, the soil carrying
/// W·cos θ: scanned down from just under 90° in half degrees to the first slope that holds,
/// then bisected to 1e-9 degrees against the half degree above it. 0 when the vehicle cannot
/// move on the flat.
pub(crate) fn max_slope_deg(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    geometry: &Geometry,
) -> Result<f64, VehicleProblem> {
    let dp = |deg: f64| {
        Load::new(context, &operating.on_slope(deg), vehicle, geometry).map(|l| l.drawbar_pull)
    };
    const TOP: f64 = 90.0 - 1e-9;
    if dp(TOP)? >= 0.0 {
        return Ok(TOP);
    }
    let mut above = TOP;
    let mut below = TOP;
    while below > 0.0 {
        below = (below - 0.5).max(0.0);
        if dp(below)? >= 0.0 {
            break;
        }
        above = below;
    }
    if dp(below)? < 0.0 {
        return Ok(0.0);
    }
    while above - below > 1e-9 {
        let mid = 0.5 * (above + below);
        if dp(mid)? >= 0.0 {
            below = mid;
        } else {
            above = mid;
        }
    }
    Ok(below)
}

/// The optimum slip: the slip at which the tractive effort × A − Rc is largest, and that
/// drawbar pull (less the grade resistance).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Optimum {
    slip: f64,
    drawbar_pull: f64,
}

impl Optimum {
    pub(crate) fn new(
        context: &SoilContext,
        vehicle: &Vehicle,
        load: &Load,
    ) -> Result<Optimum, VehicleProblem> {
        let (slip, mean) = context.shear().optimum_slip(vehicle.footprint().length)?;
        Ok(Optimum {
            slip: slip.get(),
            drawbar_pull: load.strength * mean * load.area - load.resistance - load.losses,
        })
    }
}

/// Bekker's rigid wheel: each of a wheeled vehicle's 2·axles wheels carrying W·cos θ/(2·axles).
#[derive(Debug, Clone)]
pub(crate) struct RigidWheelRows {
    sinkage: f64,
    contact_length: f64,
    resistance: f64,
    bulldozing: Option<f64>,
    drawbar_pull: f64,
    /// Janosi's thrust of every wheel over its own arc, and its drawbar pull, when the soil
    /// has a K.
    janosi: Option<(f64, f64)>,
    /// The warning when the sinkage is too large for the model.
    warning: Option<Warning>,
}

impl RigidWheelRows {
    /// `None` for a vehicle without a wheel diameter.
    pub(crate) fn new(
        context: &SoilContext,
        operating: &Operating,
        vehicle: &Vehicle,
        load: &Load,
    ) -> Result<Option<RigidWheelRows>, VehicleProblem> {
        let (Some(diameter), Some(axles)) = (vehicle.diameter(), vehicle.axles()) else {
            return Ok(None);
        };
        let soil = &context.soil;
        let width = vehicle.footprint().width;
        let count = 2 * axles;
        let wheels = f64::from(count);
        let wheel = RigidWheel::new(diameter, width, load.soil_weight / wheels)?;
        let contact = wheel.contact(soil)?;
        let warning = (contact.sinkage > diameter / 4.0).then_some(Warning::DeepRigidWheel {
            sinkage: contact.sinkage,
            quarter_diameter: diameter / 4.0,
        });
        let resistance = wheels * contact.compaction_resistance;
        let bulldozing = if operating.bulldozing() {
            let gamma = soil.unit_weight().ok_or(VehicleProblem::Missing {
                field: "soil.unit_weight",
                reason: "bulldozing needs the soil's unit weight (lb/in^3 or N/m^3)",
            })?;
            // The leading axle's two wheels push the soil; the others run in their ruts.
            Some(
                2.0 * wheel.bulldozing_resistance_with(
                    soil,
                    &contact,
                    gamma,
                    operating.n_gamma(),
                )?,
            )
        } else {
            None
        };
        // Eq. 19 on the arcs' contact area. An arc the inputs make empty (a load or diameter
        // so extreme that the sinkage rounds to 0) is named as the computed quantity it is,
        // not as the vehicle's own length.
        let arcs =
            Contact::new(width, contact.contact_length, count, load.soil_weight).map_err(|e| {
                match e {
                    SoilError::OutOfRange {
                        field: "length",
                        value,
                        unit,
                        ..
                    } => SoilError::OutOfRange {
                        field: "wheel_contact_length",
                        value,
                        allowed: "(0, inf)",
                        unit,
                    },
                    other => other,
                }
            })?;
        let thrust = soil.thrust(&arcs)?.total;
        // Subtracted one by one, in the spreadsheet's order, so that the rows keep their last
        // digit.
        let less_resistances = |h: f64| h - resistance - bulldozing.unwrap_or(0.0) - load.losses;
        // Janosi's thrust per wheel over its arc l = (D/2)·acos(1 − 2z/D), summed over the
        // wheels (the arcs' contact carries every wheel's load and area, so this is the sum).
        let janosi = match soil.shear_modulus_k() {
            None => None,
            Some(k) => {
                let h = soil.janosi_thrust(&arcs, operating.slip(), k)?;
                Some((h, less_resistances(h)))
            }
        };
        Ok(Some(RigidWheelRows {
            sinkage: contact.sinkage,
            contact_length: contact.contact_length,
            resistance,
            bulldozing,
            drawbar_pull: less_resistances(thrust),
            janosi,
            warning,
        }))
    }
}

/// Wong and Reece's driven rigid wheel: each of a wheeled vehicle's 2·axles wheels carrying
/// W·cos θ/(2·axles), on a soil with Janosi's K.
#[derive(Debug, Clone, Copy)]
pub struct WongReeceRows {
    entry_angle_deg: f64,
    sinkage: f64,
    /// All wheels' drawbar pull, less the grade and internal resistance, lb.
    drawbar_pull: f64,
    dp_per_weight: f64,
    /// One wheel's torque, lb·in.
    torque: f64,
    efficiency: Option<f64>,
}

impl WongReeceRows {
    /// `None` for a vehicle without a wheel diameter or a soil without K.
    pub fn new(
        context: &SoilContext,
        slip: Slip,
        vehicle: &Vehicle,
        load: &Load,
    ) -> Result<Option<WongReeceRows>, VehicleProblem> {
        let (Some(diameter), Some(axles), Some(k)) = (
            vehicle.diameter(),
            vehicle.axles(),
            context.soil.shear_modulus_k(),
        ) else {
            return Ok(None);
        };
        let wheels = f64::from(2 * axles);
        let wheel = RigidWheel::new(
            diameter,
            vehicle.footprint().width,
            load.soil_weight / wheels,
        )?;
        let driven = wheel.wong_reece(&context.soil, slip, k)?;
        let drawbar_pull = wheels * driven.forces.drawbar_pull - load.losses;
        Ok(Some(WongReeceRows {
            entry_angle_deg: driven.entry_angle.to_degrees(),
            sinkage: driven.sinkage,
            drawbar_pull,
            dp_per_weight: drawbar_pull / load.weight,
            torque: driven.forces.torque,
            efficiency: driven.tractive_efficiency(slip, diameter / 2.0),
        }))
    }

    /// The rows it gives, with their values.
    fn rows(&self) -> impl Iterator<Item = (Row, f64)> {
        [
            (Row::WrEntryAngleDeg, self.entry_angle_deg),
            (Row::WrSinkage, self.sinkage),
            (Row::WrDrawbarPull, self.drawbar_pull),
            (Row::WrDpPerWeight, self.dp_per_weight),
            (Row::WrTorque, self.torque),
        ]
        .into_iter()
        .chain(self.efficiency.map(|e| (Row::WrTractiveEfficiency, e)))
    }

    /// All wheels' drawbar pull over the weight.
    pub fn dp_per_weight(&self) -> f64 {
        self.dp_per_weight
    }

    /// One wheel's torque, lb·in.
    pub fn torque(&self) -> f64 {
        self.torque
    }

    /// The wheel's sinkage, in.
    pub fn rut_depth(&self) -> f64 {
        self.sinkage
    }
}

/// A warning about a model's validity for one vehicle, with its numbers in the internal
/// system: [`Warning::render`] words it in a report's unit system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Warning {
    /// Bekker's rigid wheel sinks more than D/4 (in).
    DeepRigidWheel {
        /// The rigid wheel's sinkage, in.
        sinkage: f64,
        /// A quarter of its diameter, in.
        quarter_diameter: f64,
    },
    /// The print's ground pressure exceeds Terzaghi's bearing capacity (psi).
    BearingFailure {
        /// The print's ground pressure, psi.
        pressure: f64,
        /// Terzaghi's bearing capacity, psi.
        capacity: f64,
    },
    /// A wheeled MI beyond the fitted range of the spreadsheet's VCI formulas.
    MobilityIndexBeyondFit {
        /// The vehicle's mobility index.
        mobility_index: f64,
    },
    /// Terzaghi's bearing capacity was asked for, but its factors exceed f64 at this φ: the
    /// row is left out.
    BearingCapacityLeftOut {
        /// The angle of internal friction, degrees.
        phi_deg: f64,
    },
    /// Bekker's bulldozing, which the rigid wheel's pulls subtract, needs Terzaghi's factors,
    /// which exceed f64 at this φ: the rigid wheel's rows are left out.
    RigidWheelLeftOut {
        /// The angle of internal friction, degrees.
        phi_deg: f64,
    },
    /// Wong and Reece's stress integral did not converge for these inputs (as φ nears 90°):
    /// their rows are left out.
    WongReeceLeftOut {
        /// The angle of internal friction, degrees.
        phi_deg: f64,
    },
    /// Wong and Reece's wheels turn under torque but pull nothing (all wheels' DP, lb): no
    /// tractive efficiency.
    NoTractiveEfficiency {
        /// The drawbar pull of all the wheels, lb.
        drawbar_pull: f64,
    },
}

impl Warning {
    /// The warning's text, its numbers in `system` with their units.
    pub fn render(self, system: UnitSystem) -> String {
        let length = |v: f64| {
            format!(
                "{} {}",
                super::number::format_significant(Dimension::Length.from_internal(v, system), 5),
                Dimension::Length.unit(system)
            )
        };
        let pressure = |v: f64| {
            format!(
                "{} {}",
                super::number::format_significant(Dimension::Pressure.from_internal(v, system), 5),
                Dimension::Pressure.unit(system)
            )
        };
        match self {
            Warning::DeepRigidWheel {
                sinkage,
                quarter_diameter,
            } => format!(
                "rigid-wheel sinkage {} exceeds D/4 = {}: Bekker's rigid wheel assumes a small sinkage",
                length(sinkage),
                length(quarter_diameter)
            ),
            Warning::BearingFailure {
                pressure: p,
                capacity,
            } => format!(
                "the ground pressure {} exceeds Terzaghi's bearing capacity {} of the print: the soil fails in bearing",
                pressure(p),
                pressure(capacity)
            ),
            Warning::NoTractiveEfficiency { drawbar_pull } => format!(
                "no Wong-Reece tractive efficiency: the wheels' drawbar pull is {} {}, not above 0 (an efficiency is the share of the wheels' power that pulls, in [0, 1])",
                super::number::format_significant(
                    Dimension::Force.from_internal(drawbar_pull, system),
                    5
                ),
                Dimension::Force.unit(system)
            ),
            Warning::BearingCapacityLeftOut { phi_deg } => format!(
                "Terzaghi's bearing capacity is left out: its factors exceed f64 at phi = {phi_deg} degrees (N_q grows as e^(pi tan phi); they are finite up to about 89.74 degrees)"
            ),
            Warning::RigidWheelLeftOut { phi_deg } => format!(
                "Bekker's rigid-wheel rows are left out: the bulldozing resistance their pulls subtract needs Terzaghi's factors, which exceed f64 at phi = {phi_deg} degrees (they are finite up to about 89.74 degrees)"
            ),
            Warning::WongReeceLeftOut { phi_deg } => format!(
                "Wong and Reece's rows are left out: their stress integral does not converge at phi = {phi_deg} degrees (the stresses steepen without bound as phi nears 90 degrees)"
            ),
            Warning::MobilityIndexBeyondFit { mobility_index } => format!(
                "MI = {mobility_index:.2} lies beyond 115, where the spreadsheet's wheeled VCI formulas were fitted: [operating] vci = \"nrmm\" uses NRMM's 4.1 MI^0.446 there"
            ),
        }
    }
}

/// Which rows to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowSet {
    /// Every row, the iterative ones (gradeability, optimum slip) included.
    All,
    /// Every row with a closed form; the iterative rows are left out.
    ClosedForm,
}

/// A vehicle's closed-form stages at an operating point, filled once: its geometry, load and
/// pulls (what [`vehicle_rows`] starts from, and a chart's point).
pub fn closed_stages(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
) -> Result<(Geometry, Load, Pulls), VehicleProblem> {
    let geometry = Geometry::new(context, vehicle)?;
    let kinematics = Kinematics::new(context, operating, vehicle)?;
    let load = Load::new(context, operating, vehicle, &geometry)?;
    let pulls = Pulls::new(&load, &kinematics)?;
    Ok((geometry, load, pulls))
}

/// Every row of one vehicle: the stages filled once and composed. It allocates nothing
/// unless `warnings` is given and there is something to warn about.
pub fn vehicle_rows(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    set: RowSet,
    mut warnings: Option<&mut Vec<Warning>>,
    rows: &mut Rows,
) -> Result<(), VehicleProblem> {
    let (geometry, load, pulls) = closed_stages(context, operating, vehicle)?;
    closed_form_rows(&load, &pulls, rows);
    if set == RowSet::All {
        let slope = max_slope_deg(context, operating, vehicle, &geometry)?;
        put(rows, Row::MaxSlopeDeg, slope)?;
        let optimum = Optimum::new(context, vehicle, &load)?;
        put(rows, Row::OptimumSlip, optimum.slip)?;
        put(rows, Row::DrawbarPullEffortMax, optimum.drawbar_pull)?;
    }
    let stages = (context, operating, vehicle, &load);
    let rigid_left_out = rigid_wheel_rows(stages, warnings.as_deref_mut(), rows)?;
    let driven = if set == RowSet::All {
        wong_reece_rows(context, operating, vehicle, &load, rows)?
    } else {
        Driven::default()
    };
    if let Some(warnings) = warnings {
        row_warnings(stages, (rigid_left_out, &driven), rows, warnings);
    }
    Ok(())
}

/// Sets `row` to `value` where it is finite, else the problem that names the row.
fn put(rows: &mut Rows, row: Row, value: f64) -> Result<(), VehicleProblem> {
    if value.is_finite() {
        rows.set(row, value);
        Ok(())
    } else {
        Err(VehicleProblem::NotFinite { row: row.key() })
    }
}

/// A vehicle's stages: its soil context, its operating point, the vehicle and its load.
type Stages<'a> = (&'a SoilContext, &'a Operating, &'a Vehicle, &'a Load);

/// Bekker's rigid wheel's rows, where the vehicle has rigid wheels; true where they are left
/// out: near φ = 90° the bulldozing resistance, which the rigid wheel's pulls subtract, needs
/// factors that exceed f64 (a warning says so).
fn rigid_wheel_rows(
    (context, operating, vehicle, load): Stages<'_>,
    warnings: Option<&mut Vec<Warning>>,
    rows: &mut Rows,
) -> Result<bool, VehicleProblem> {
    let wheel = match RigidWheelRows::new(context, operating, vehicle, load) {
        Err(VehicleProblem::Soil(SoilError::BearingFactorsUndefined { .. })) => return Ok(true),
        wheel => wheel?,
    };
    let Some(wheel) = wheel else {
        return Ok(false);
    };
    if let (Some(warnings), Some(warning)) = (warnings, wheel.warning) {
        warnings.push(warning);
    }
    put(rows, Row::WheelSinkage, wheel.sinkage)?;
    put(rows, Row::WheelContactLength, wheel.contact_length)?;
    put(rows, Row::WheelCompactionResistance, wheel.resistance)?;
    if let Some(b) = wheel.bulldozing {
        put(rows, Row::WheelBulldozingResistance, b)?;
    }
    put(rows, Row::DrawbarPullRigidWheel, wheel.drawbar_pull)?;
    if let Some((thrust, pull)) = wheel.janosi {
        put(rows, Row::WheelThrustJanosi, thrust)?;
        put(rows, Row::DrawbarPullRigidWheelJanosi, pull)?;
    }
    Ok(false)
}

/// The warnings of a vehicle's rows: the rows left out (the rigid wheel's, Wong and Reece's,
/// the bearing capacity's), no tractive efficiency, a bearing failure, and a mobility index
/// beyond the spreadsheet's fit.
fn row_warnings(
    (context, operating, vehicle, load): Stages<'_>,
    (rigid_left_out, driven): (bool, &Driven),
    rows: &Rows,
    warnings: &mut Vec<Warning>,
) {
    let phi_deg = context.soil.mohr_coulomb().friction().degrees();
    if rigid_left_out {
        warnings.push(Warning::RigidWheelLeftOut { phi_deg });
    }
    if driven.unsolved {
        warnings.push(Warning::WongReeceLeftOut { phi_deg });
    }
    if operating.bearing_capacity() && load.bearing.is_none() {
        warnings.push(Warning::BearingCapacityLeftOut { phi_deg });
    }
    if let Some(drawbar_pull) = driven.no_efficiency {
        warnings.push(Warning::NoTractiveEfficiency { drawbar_pull });
    }
    if let Some(q) = load.bearing
        && load.pressure > q
    {
        warnings.push(Warning::BearingFailure {
            pressure: load.pressure,
            capacity: q,
        });
    }
    if let (VciConvention::Spreadsheet, Some(mi), Kind::Wheeled) = (
        operating.vci(),
        rows.get(Row::MobilityIndex),
        vehicle.kind(),
    ) && mi > bekker_wes::WHEELED_MI_FITTED_MAX
    {
        warnings.push(Warning::MobilityIndexBeyondFit { mobility_index: mi });
    }
}

/// What Wong and Reece's rows leave for the warnings.
#[derive(Debug, Default)]
struct Driven {
    /// All the wheels' drawbar pull where they turn under torque but pull nothing.
    no_efficiency: Option<f64>,
    /// Whether the stress integral did not converge (as φ nears 90°): the rows left out.
    unsolved: bool,
}

/// Wong and Reece's rows of `vehicle` into `rows`, where it has them.
fn wong_reece_rows(
    context: &SoilContext,
    operating: &Operating,
    vehicle: &Vehicle,
    load: &Load,
    rows: &mut Rows,
) -> Result<Driven, VehicleProblem> {
    match WongReeceRows::new(context, operating.slip(), vehicle, load) {
        Ok(Some(driven)) => {
            for (row, value) in driven.rows() {
                if !value.is_finite() {
                    return Err(VehicleProblem::NotFinite { row: row.key() });
                }
                rows.set(row, value);
            }
            Ok(Driven {
                no_efficiency: (driven.efficiency.is_none() && driven.torque > 0.0)
                    .then_some(driven.drawbar_pull),
                unsolved: false,
            })
        }
        Ok(None) => Ok(Driven::default()),
        // The quadrature of the stresses stops converging as φ nears 90°: these rows are
        // left out with a warning, not the report.
        Err(VehicleProblem::Soil(SoilError::Shear(ShearError::Quadrature(
            QuadratureError::NotConverged { .. },
        )))) => Ok(Driven {
            no_efficiency: None,
            unsolved: true,
        }),
        Err(e) => Err(e),
    }
}
