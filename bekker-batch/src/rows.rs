//! The closed-form soil rows of one [`Loading`] over lanes of soils.

use bekker_soil::{Soil, SoilInput};
use bekker_wes::{ConeDepth, ConeTerms, WesError};

use crate::isa::{Isa, Kernel, dispatch};
use crate::lane;
use crate::math::{
    BLOCK, EXP_FAST, exp_into, exp_one, ln_into, ln_one, ln_plus_one_into, tan_deg_into,
    tan_deg_one,
};
use crate::shear::{Fast, Poly};
use crate::{BatchError, Loading};

/// A batch of soils, one lane an index: structure of arrays, every slice as long as the
/// first, in the crate's units.
#[derive(Debug, Clone, Copy)]
pub struct SoilLanes<'a> {
    /// Cohesion c, psi, ≥ 0.
    pub cohesion: &'a [f64],
    /// Angle of internal friction φ, degrees, in [0, 90).
    pub friction_angle_deg: &'a [f64],
    /// Cohesive modulus kc, lb/in^(n+1), ≥ 0.
    pub kc: &'a [f64],
    /// Frictional modulus kφ, lb/in^(n+2), ≥ 0 (not 0 where kc is).
    pub kphi: &'a [f64],
    /// Exponent of deformation n, > 0.
    pub n: &'a [f64],
    /// Depth of the cone index (eq. 25), in, ≥ 0: the same for every lane.
    pub cone_depth: f64,
    /// The cone index's integrals for one n at `cone_depth`, when the caller has them (a
    /// sweep over kc and kφ, a report): every lane of that n uses them, any other computes
    /// its own (once a change of n). Terms of [`cone_terms`] on the batch's instruction set
    /// are the bits a lane computes; any others (std's `ConeTerms::new`) are taken as given.
    pub cone_terms: Option<&'a ConeTerms>,
    /// Each lane's kinematic factors, when each lane has its own shear curve (a risk
    /// analysis's samples of K1 and K2): they take the place of the loading's factors, which
    /// are the same for every lane. None: the loading's, where it has them.
    pub factors: Option<FactorLanes<'a>>,
}

/// The kinematic factors of each lane ([`crate::Factors`] as structure of arrays), every
/// slice as long as the batch, each value finite and ≥ 0.
#[derive(Debug, Clone, Copy)]
pub struct FactorLanes<'a> {
    /// τ/τmax at S = i·x (eq. 10).
    pub force: &'a [f64],
    /// The mean of τ/τmax over the contact (eq. 18 over τmax·A).
    pub mean: &'a [f64],
    /// Janosi's factor 1 − (1 − e^(−t))/t at t = i·l/K, when the soils have a K.
    pub janosi: Option<&'a [f64]>,
}

impl<'a> FactorLanes<'a> {
    /// The slices given, with their names.
    fn fields(&self) -> impl Iterator<Item = (&'static str, &'a [f64])> + use<'a> {
        [
            ("kinematics.force", self.force),
            ("kinematics.mean", self.mean),
        ]
        .into_iter()
        .chain(self.janosi.map(|j| ("kinematics.janosi", j)))
    }
}

/// Where a batch's kinematic factors come from: the loading's, the same for every lane, or
/// the lanes' own.
#[derive(Debug, Clone, Copy)]
enum FactorSource<'a> {
    None,
    Shared(crate::Factors),
    Lanes(FactorLanes<'a>),
}

impl<'a> FactorSource<'a> {
    fn of(loading: &Loading, soils: &SoilLanes<'a>) -> FactorSource<'a> {
        match (soils.factors, loading.spec.kinematics) {
            (Some(lanes), _) => FactorSource::Lanes(lanes),
            (None, Some(shared)) => FactorSource::Shared(shared),
            (None, None) => FactorSource::None,
        }
    }

    /// Whether the batch gives the tractive rows, and Janosi's.
    fn present(&self) -> (bool, bool) {
        match self {
            FactorSource::None => (false, false),
            FactorSource::Shared(k) => (true, k.janosi.is_some()),
            FactorSource::Lanes(k) => (true, k.janosi.is_some()),
        }
    }

    /// The factors of lanes `range` (a block of at most `shared`'s length): the lanes' own
    /// slices, or `shared`, the block's scratch that [`Scratch::share`] filled with the
    /// loading's; None without factors.
    #[inline(always)]
    fn block<'s>(
        &'s self,
        range: std::ops::Range<usize>,
        shared: &'s [&mut [f64]; 3],
    ) -> Option<FactorLanes<'s>> {
        let len = range.len();
        match self {
            FactorSource::None => None,
            FactorSource::Shared(k) => {
                let [force, mean, janosi] = shared;
                Some(FactorLanes {
                    force: &force[..len],
                    mean: &mean[..len],
                    janosi: k.janosi.map(|_| &janosi[..len]),
                })
            }
            FactorSource::Lanes(k) => Some(FactorLanes {
                force: &k.force[range.clone()],
                mean: &k.mean[range.clone()],
                janosi: k.janosi.map(|j| &j[range]),
            }),
        }
    }
}

/// The closed-form rows of every lane, one vector a row (structure of arrays). Reused
/// across batches, it allocates only when a batch is longer than every one before.
///
/// A lane whose rows are not all finite (an overflow the scalar report refuses with
/// `SoilError::Overflow` or `NotFinite`), or whose plate modulus kc/b + kφ overflows, has
/// `finite[lane] == false`; its values are then whatever the arithmetic gave and are not to
/// be used.
#[derive(Debug, Clone, Default)]
pub struct RowLanes {
    /// Soil thrust from cohesion, A·c (eq. 19), lb.
    pub thrust_cohesion: Vec<f64>,
    /// Soil thrust from friction, W·cos θ·tan φ (eq. 19), lb.
    pub thrust_friction: Vec<f64>,
    /// Soil thrust H = A·c + W·cos θ·tan φ (eq. 19), lb.
    pub thrust_total: Vec<f64>,
    /// Soil strength τmax = c + p·tan φ (eq. 8), psi.
    pub soil_strength: Vec<f64>,
    /// Sinkage z = (p/(kc/b + kφ))^(1/n) (eq. 22), in.
    pub sinkage: Vec<f64>,
    /// Compaction resistance Rc (eq. 23 with its exponent restored, in the loading's form),
    /// lb.
    pub compaction_resistance: Vec<f64>,
    /// Drawbar pull H − Rc − losses, lb.
    pub drawbar_pull: Vec<f64>,
    /// Drawbar pull over the weight, dimensionless.
    pub dp_per_weight: Vec<f64>,
    /// Drawbar pull from the grouser thrust of eq. 24, lb.
    pub drawbar_pull_grouser: Vec<f64>,
    /// That over the weight, dimensionless.
    pub dp_grouser_per_weight: Vec<f64>,
    /// Janosi's cone index of the soil (eq. 25), psi.
    pub cone_index: Vec<f64>,
    /// The rows below are empty where the loading has no kinematic factors, and the Janosi
    /// rows where those have no Janosi factor.
    ///
    /// Tractive force τmax·τ/τmax at i·x (eq. 16), psi.
    pub tractive_force: Vec<f64>,
    /// Tractive effort, the mean of τ over the contact (eq. 18), psi.
    pub tractive_effort: Vec<f64>,
    /// Drawbar pull from the tractive force, τ(i·x)·A − Rc − losses, lb.
    pub drawbar_pull_tractive: Vec<f64>,
    /// That over the weight, dimensionless.
    pub dp_tractive_per_weight: Vec<f64>,
    /// Janosi's thrust H·j, lb.
    pub thrust_janosi: Vec<f64>,
    /// Drawbar pull from Janosi's thrust, lb.
    pub drawbar_pull_janosi: Vec<f64>,
    /// Whether every row of the lane is finite.
    pub finite: Vec<bool>,
    /// The kernel's intermediate values, kept between batches.
    scratch: Vec<f64>,
}

/// The number of rows a lane gives with kinematic factors and a Janosi factor.
const ROWS: usize = 17;

/// Which of the [`ROWS`] rows a batch gives: the first 11 always, the tractive ones with
/// kinematic factors, Janosi's with a Janosi factor.
fn present_rows(factors: &FactorSource<'_>) -> [bool; ROWS] {
    let (tractive, janosi) = factors.present();
    std::array::from_fn(|i| match i {
        0..=10 => true,
        11..=14 => tractive,
        _ => janosi,
    })
}

impl RowLanes {
    /// The rows' vectors in declaration order, and the lanes' finiteness.
    fn vectors(&mut self) -> ([&mut Vec<f64>; ROWS], &mut Vec<bool>) {
        (
            [
                &mut self.thrust_cohesion,
                &mut self.thrust_friction,
                &mut self.thrust_total,
                &mut self.soil_strength,
                &mut self.sinkage,
                &mut self.compaction_resistance,
                &mut self.drawbar_pull,
                &mut self.dp_per_weight,
                &mut self.drawbar_pull_grouser,
                &mut self.dp_grouser_per_weight,
                &mut self.cone_index,
                &mut self.tractive_force,
                &mut self.tractive_effort,
                &mut self.drawbar_pull_tractive,
                &mut self.dp_tractive_per_weight,
                &mut self.thrust_janosi,
                &mut self.drawbar_pull_janosi,
            ],
            &mut self.finite,
        )
    }

    /// Sizes every row for `lanes` (the rows the batch's `factors` do not give for none).
    fn size(&mut self, lanes: usize, factors: &FactorSource<'_>) {
        let present = present_rows(factors);
        let (rows, finite) = self.vectors();
        for (row, present) in rows.into_iter().zip(present) {
            row.resize(if present { lanes } else { 0 }, 0.0);
        }
        finite.resize(lanes, false);
    }

    /// The rows of lane `i` of the last batch, as [`evaluate_one`] gives them; None past the
    /// batch's end.
    pub fn lane(&self, i: usize) -> Option<LaneRows> {
        let finite = *self.finite.get(i)?;
        let at = |row: &[f64]| row.get(i).copied();
        let tractive = match (
            at(&self.tractive_force),
            at(&self.tractive_effort),
            at(&self.drawbar_pull_tractive),
            at(&self.dp_tractive_per_weight),
        ) {
            (Some(a), Some(b), Some(c), Some(d)) => Some([a, b, c, d]),
            _ => None,
        };
        let janosi = at(&self.thrust_janosi).zip(at(&self.drawbar_pull_janosi));
        Some(LaneRows {
            thrust_cohesion: self.thrust_cohesion[i],
            thrust_friction: self.thrust_friction[i],
            thrust_total: self.thrust_total[i],
            soil_strength: self.soil_strength[i],
            sinkage: self.sinkage[i],
            compaction_resistance: self.compaction_resistance[i],
            drawbar_pull: self.drawbar_pull[i],
            dp_per_weight: self.dp_per_weight[i],
            drawbar_pull_grouser: self.drawbar_pull_grouser[i],
            dp_grouser_per_weight: self.dp_grouser_per_weight[i],
            cone_index: self.cone_index[i],
            tractive,
            janosi: janosi.map(|(a, b)| [a, b]),
            finite,
        })
    }

    /// The number of lanes of the last batch.
    pub fn len(&self) -> usize {
        self.finite.len()
    }

    /// Whether the last batch had no lanes.
    pub fn is_empty(&self) -> bool {
        self.finite.is_empty()
    }
}

/// The soil fields of a batch, with the input whose range each must lie in.
fn fields<'a>(soils: &SoilLanes<'a>) -> [(&'static str, SoilInput, &'a [f64]); 5] {
    let [c, phi, kc, kphi, n] = SOIL_INPUTS;
    [
        ("soil.cohesion", c, soils.cohesion),
        ("soil.friction_angle_deg", phi, soils.friction_angle_deg),
        ("soil.kc", kc, soils.kc),
        ("soil.kphi", kphi, soils.kphi),
        ("soil.n", n, soils.n),
    ]
}

/// The inputs of a lane of [`SoilLanes`], in its order: c, φ, kc, kφ, n.
pub const SOIL_INPUTS: [SoilInput; 5] = [
    SoilInput::Cohesion,
    SoilInput::FrictionAngleDeg,
    SoilInput::Kc,
    SoilInput::Kphi,
    SoilInput::N,
];

/// Whether one lane's soil values (c, φ, kc, kφ, n, in [`SOIL_INPUTS`]' order) pass
/// [`validate`]'s checks of a lane: every value in its range and kc, kφ not both 0. For a
/// caller that lays out lanes from values that may be out of range and keeps those that pass.
///
/// ```
/// assert!(bekker_batch::soil_valid([0.2, 30.0, 20.0, 3.0, 0.9]));
/// assert!(!bekker_batch::soil_valid([0.2, 30.0, 0.0, 0.0, 0.9]));
/// assert!(!bekker_batch::soil_valid([0.2, 95.0, 20.0, 3.0, 0.9]));
/// ```
#[inline(always)]
pub fn soil_valid(soil: [f64; 5]) -> bool {
    let in_range = SOIL_INPUTS
        .iter()
        .zip(soil)
        .fold(true, |ok, (input, v)| ok & input.contains(v));
    let [_, _, kc, kphi, _] = soil;
    in_range & !(kc == 0.0 && kphi == 0.0)
}

/// Clears `takes[i]` where lane i of the soil columns `soils` (c, φ, kc, kφ, n, in
/// [`SOIL_INPUTS`]' order) fails [`soil_valid`], on the instruction set `isa`: the same
/// checks in one pass over the lanes compiled into the kernel's build, which vectorises
/// where a call a lane does not (its comparisons cost some sixty instructions a lane). For
/// a caller that lays out whole columns and keeps the lanes that pass. Lanes beyond the
/// shortest column are cleared.
///
/// ```
/// use bekker_batch::{Isa, mark_valid};
/// let mut takes = [true; 3];
/// let soils = [&[0.2, 0.2, 0.2][..], &[30.0, 95.0, 30.0], &[20.0, 20.0, 0.0], &[3.0, 3.0, 0.0], &[0.9; 3]];
/// mark_valid(Isa::best(), soils, &mut takes);
/// assert_eq!(takes, [true, false, false]);
/// ```
pub fn mark_valid(isa: Isa, soils: [&[f64]; 5], takes: &mut [bool]) {
    let lanes = soils.iter().map(|c| c.len()).min().unwrap_or(0);
    if takes.len() > lanes {
        takes[lanes..].fill(false);
    }
    let marked = lanes.min(takes.len());
    let takes = &mut takes[..marked];
    dispatch(isa, Mark { soils, takes });
}

/// The column passes of [`mark_valid`], compiled into each build like the rows.
struct Mark<'a, 'b> {
    soils: [&'a [f64]; 5],
    takes: &'b mut [bool],
}

impl Kernel for Mark<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Mark { soils, takes } = self;
        let [c, phi, kc, kphi, n] = soils;
        let lanes = takes.len();
        let (c, phi, kc, kphi, n) = (
            &c[..lanes],
            &phi[..lanes],
            &kc[..lanes],
            &kphi[..lanes],
            &n[..lanes],
        );
        // One pass over the lanes, each lane's five values at once: the loop vectorises (a
        // pass a column, each reading and writing the flags again, did not).
        for (i, t) in takes.iter_mut().enumerate() {
            *t &= soil_valid([c[i], phi[i], kc[i], kphi[i], n[i]]);
        }
    }
}

/// Checks the batch's one cone depth.
fn check_depth(depth: f64) -> Result<(), BatchError> {
    let input = SoilInput::ConeDepth;
    if input.contains(depth) {
        Ok(())
    } else {
        Err(BatchError::Shared {
            field: "soil.cone_depth",
            value: depth,
            allowed: "[0, inf) in",
        })
    }
}

/// Checks every lane of `soils` (lengths first, the per-lane factors' included, then each
/// field over all lanes, then the moduli together, then the factors: finite and ≥ 0) and
/// returns the number of lanes; the error names the first bad lane.
///
/// ```
/// use bekker_batch::{SoilLanes, validate};
/// let soils = SoilLanes {
///     cohesion: &[0.2, 0.2], friction_angle_deg: &[30.0, 95.0], kc: &[20.0, 20.0],
///     kphi: &[3.0, 3.0], n: &[0.9, 0.9], cone_depth: 1.0, cone_terms: None,
///     factors: None,
/// };
/// let error = validate(&soils).unwrap_err();
/// assert_eq!(error.to_string(), "soil.friction_angle_deg[1] = 95 is out of range: allowed [0, 90) degrees");
/// ```
pub fn validate(soils: &SoilLanes<'_>) -> Result<usize, BatchError> {
    validate_on(Isa::best(), soils)
}

fn validate_on(isa: Isa, soils: &SoilLanes<'_>) -> Result<usize, BatchError> {
    check_depth(soils.cone_depth)?;
    let lanes = soils.cohesion.len();
    let lengths = fields(soils)
        .map(|(field, _, values)| (field, values))
        .into_iter()
        .chain(soils.factors.into_iter().flat_map(|f| f.fields()));
    for (field, values) in lengths {
        if values.len() != lanes {
            return Err(BatchError::Length {
                field,
                len: values.len(),
                lanes,
            });
        }
    }
    dispatch(isa, Validate(soils)).map(|()| lanes)
}

/// The range checks of [`validate`], compiled into each build like the rows.
struct Validate<'a, 'b>(&'a SoilLanes<'b>);

impl Kernel for Validate<'_, '_> {
    type Output = Result<(), BatchError>;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> Result<(), BatchError> {
        let soils = self.0;
        for (field, input, values) in fields(soils) {
            // A pass without early exit or branches, which vectorises, then the search for
            // the first bad lane only where there is one.
            let bounds = input.bounds();
            if values.iter().fold(true, |ok, &v| ok & bounds.contains(v)) {
                continue;
            }
            if let Some(lane) = values.iter().position(|&v| !bounds.contains(v)) {
                return Err(BatchError::OutOfRange {
                    field,
                    lane,
                    value: values[lane],
                    allowed: input.allowed(),
                    unit: input.unit(),
                });
            }
        }
        let zero = |(&kc, &kphi): (&f64, &f64)| (kc == 0.0) & (kphi == 0.0);
        let pairs = || soils.kc.iter().zip(soils.kphi);
        if pairs().fold(false, |any, p| any | zero(p))
            && let Some(lane) = pairs().position(zero)
        {
            return Err(BatchError::NoBearingStrength { lane });
        }
        for (field, values) in soils.factors.into_iter().flat_map(|f| f.fields()) {
            // Finite and ≥ 0, as `Loading::new` checks a shared factor.
            let ok = |v: f64| v >= 0.0 && v.is_finite();
            if values.iter().fold(true, |all, &v| all & ok(v)) {
                continue;
            }
            if let Some(lane) = values.iter().position(|&v| !ok(v)) {
                return Err(BatchError::OutOfRange {
                    field,
                    lane,
                    value: values[lane],
                    allowed: "[0, inf)",
                    unit: "",
                });
            }
        }
        Ok(())
    }
}

/// The closed-form rows of `loading` on every lane of `soils`, written into `out`, on the
/// instruction set `isa` (where the CPU has it; [`Isa::best`] is the fastest it has).
///
/// The inputs are validated first, in one pass, and nothing is written when one is bad.
///
/// ```
/// use bekker_batch::{Compaction, Isa, Loading, LoadingSpec, RowLanes, SoilLanes, evaluate};
/// let loading = Loading::new(LoadingSpec {
///     width: 3.0, length: 25.0, count: 2, grouser_height: 2.0, weight: 900.0,
///     slope_deg: 0.0, internal_resistance: None, compaction: Compaction::Spreadsheet,
///     kinematics: None,
/// })?;
/// let soils = SoilLanes {
///     cohesion: &[0.2, 0.0], friction_angle_deg: &[30.0, 30.0], kc: &[20.0, 20.0],
///     kphi: &[3.0, 3.0], n: &[0.9, 0.9], cone_depth: 1.0, cone_terms: None,
///     factors: None,
/// };
/// let mut rows = RowLanes::default();
/// evaluate(Isa::best(), &loading, &soils, &mut rows)?;
/// // Eq. 19 with c = 0: the thrust is the friction's alone, W·tan 30° = 519.6 lb.
/// assert_eq!(rows.thrust_cohesion[1], 0.0);
/// assert!((rows.thrust_total[1] - 900.0 * 30f64.to_radians().tan()).abs() < 1e-9);
/// # Ok::<(), bekker_batch::BatchError>(())
/// ```
pub fn evaluate(
    isa: Isa,
    loading: &Loading,
    soils: &SoilLanes<'_>,
    out: &mut RowLanes,
) -> Result<(), BatchError> {
    let valid = ValidLanes::on(isa, soils)?;
    evaluate_valid(isa, loading, &valid, out);
    Ok(())
}

/// A batch of soils that [`validate`] has accepted ([`SoilLanes::valid`]):
/// [`evaluate_valid`] evaluates it for one loading after another (a sweep's vehicles on a
/// segment's soils) without checking it again. It borrows the batch, which cannot change
/// while it lives.
#[derive(Debug, Clone, Copy)]
pub struct ValidLanes<'s, 'a> {
    soils: &'s SoilLanes<'a>,
    lanes: usize,
}

impl<'a> SoilLanes<'a> {
    /// The batch, checked as [`validate`] checks it.
    ///
    /// ```
    /// use bekker_batch::SoilLanes;
    /// let soils = SoilLanes {
    ///     cohesion: &[0.2], friction_angle_deg: &[30.0], kc: &[0.0], kphi: &[0.0],
    ///     n: &[0.9], cone_depth: 1.0, cone_terms: None, factors: None,
    /// };
    /// let error = soils.valid().unwrap_err();
    /// assert!(error.to_string().starts_with("soil.kc[0] and soil.kphi[0] are both 0"));
    /// ```
    pub fn valid(&self) -> Result<ValidLanes<'_, 'a>, BatchError> {
        ValidLanes::on(Isa::best(), self)
    }
}

impl<'s, 'a> ValidLanes<'s, 'a> {
    fn on(isa: Isa, soils: &'s SoilLanes<'a>) -> Result<ValidLanes<'s, 'a>, BatchError> {
        validate_on(isa, soils).map(|lanes| ValidLanes { soils, lanes })
    }

    /// The batch.
    pub fn soils(&self) -> &'s SoilLanes<'a> {
        self.soils
    }

    /// The number of lanes.
    pub fn len(&self) -> usize {
        self.lanes
    }

    /// Whether the batch has no lane.
    pub fn is_empty(&self) -> bool {
        self.lanes == 0
    }
}

/// [`evaluate`] on a batch validated beforehand: the same rows, to the bit.
pub fn evaluate_valid(isa: Isa, loading: &Loading, soils: &ValidLanes<'_, '_>, out: &mut RowLanes) {
    let (lanes, soils) = (soils.lanes, soils.soils);
    out.size(lanes, &FactorSource::of(loading, soils));
    dispatch(
        isa,
        RowsKernel {
            loading,
            soils,
            out,
        },
    );
}

/// The closed-form rows of one soil: those of [`RowLanes`] for a batch of one lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneRows {
    /// Soil thrust from cohesion, lb.
    pub thrust_cohesion: f64,
    /// Soil thrust from friction, lb.
    pub thrust_friction: f64,
    /// Soil thrust H, lb.
    pub thrust_total: f64,
    /// Soil strength τmax, psi.
    pub soil_strength: f64,
    /// Sinkage z, in.
    pub sinkage: f64,
    /// Compaction resistance Rc, lb.
    pub compaction_resistance: f64,
    /// Drawbar pull, lb.
    pub drawbar_pull: f64,
    /// Drawbar pull over the weight.
    pub dp_per_weight: f64,
    /// Drawbar pull from the grouser thrust, lb.
    pub drawbar_pull_grouser: f64,
    /// That over the weight.
    pub dp_grouser_per_weight: f64,
    /// The cone index, psi (NaN where its integrals overflow).
    pub cone_index: f64,
    /// With kinematic factors: the tractive force and effort (psi), the drawbar pull from
    /// the tractive force (lb) and that over the weight.
    pub tractive: Option<[f64; 4]>,
    /// With a Janosi factor: Janosi's thrust and the drawbar pull from it, lb.
    pub janosi: Option<[f64; 2]>,
    /// Whether every row is finite.
    pub finite: bool,
}

/// The closed-form rows of `loading` on one validated `soil` (its cone depth is the
/// batch's), on `isa` where the CPU has it: the code of [`evaluate`] on a batch of one,
/// without the validation a [`Soil`] has had and without allocating. `cone_terms`, when
/// given for the soil's n and cone depth, saves computing its cone index's integrals.
///
/// ```
/// use bekker_batch::{Compaction, Isa, Loading, LoadingSpec, evaluate_one};
/// use bekker_soil::{Soil, SoilParams};
/// let loading = Loading::new(LoadingSpec {
///     width: 3.0, length: 25.0, count: 2, grouser_height: 2.0, weight: 900.0,
///     slope_deg: 0.0, internal_resistance: None, compaction: Compaction::Spreadsheet,
///     kinematics: None,
/// })?;
/// let soil = Soil::new(SoilParams {
///     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9, k1: 0.3,
///     k2: 2.0, shear_modulus_k: None, unit_weight: None, cone_depth: 1.0,
/// })?;
/// let rows = evaluate_one(Isa::best(), &loading, &soil, None);
/// assert!((rows.sinkage - 0.5886546290452669).abs() < 1e-12 && rows.tractive.is_none());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn evaluate_one(
    isa: Isa,
    loading: &Loading,
    soil: &Soil,
    cone_terms: Option<&ConeTerms>,
) -> LaneRows {
    dispatch(
        isa,
        OneKernel {
            loading,
            soil,
            cone_terms,
        },
    )
}

struct OneKernel<'a> {
    loading: &'a Loading,
    soil: &'a Soil,
    cone_terms: Option<&'a ConeTerms>,
}

impl Kernel for OneKernel<'_> {
    type Output = LaneRows;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> LaneRows {
        let OneKernel {
            loading,
            soil,
            cone_terms,
        } = self;
        let bevameter = soil.bevameter();
        let (kc, kphi, n) = (bevameter.kc(), bevameter.kphi(), bevameter.n());
        let depth = soil.cone_depth();
        let fitting = cone_terms
            .filter(|t| t.n().to_bits() == n.to_bits() && t.depth().to_bits() == depth.to_bits());
        let terms = fitting
            .copied()
            .or_else(|| cone_terms_of::<FMA>(n, depth).ok());
        let modulus = lane::modulus(loading, kc, kphi);
        let ln_modulus = ln_one::<FMA>(modulus);
        let [z, rc] = lane::exponents(loading, n, ln_modulus, ln_one::<FMA>(n + 1.0));
        let mohr_coulomb = soil.mohr_coulomb();
        let one = OneLane {
            c: mohr_coulomb.cohesion(),
            tan: tan_deg_one::<FMA>(mohr_coulomb.friction().degrees()),
            sinkage: exp_one::<FMA>(z),
            compaction: exp_one::<FMA>(rc),
            cone_index: terms.map_or(f64::NAN, |t| t.cone_index_unchecked(kc, kphi)),
            modulus,
        };
        one.rows(loading)
    }
}

/// One lane's inputs of the rows: those of [`BlockLanes`] for a single soil, with its plate
/// modulus.
struct OneLane {
    c: f64,
    tan: f64,
    /// The exponentials of the sinkage and of the compaction resistance.
    sinkage: f64,
    compaction: f64,
    cone_index: f64,
    modulus: f64,
}

impl OneLane {
    /// The lane's rows, by the formulas the batch's loops call.
    #[inline(always)]
    fn rows(&self, loading: &Loading) -> LaneRows {
        let [cohesion, friction, total, strength] = lane::thrust(loading, self.c, self.tan);
        let sinkage = lane::sinkage(loading, self.sinkage);
        let resistance = lane::resistance(loading, self.compaction);
        let w = loading.spec.weight;
        let dp = lane::pull(loading, total, resistance);
        let grouser = lane::grouser_pull(loading, [cohesion, friction, total], resistance);
        let kinematics = loading.spec.kinematics;
        let tractive = kinematics.map(|k| {
            let force = strength * k.force;
            let pull = lane::tractive_pull(loading, force, resistance);
            [force, strength * k.mean, pull, pull / w]
        });
        let janosi = kinematics.and_then(|k| k.janosi).map(|j| {
            let thrust = total * j;
            [thrust, lane::pull(loading, thrust, resistance)]
        });
        let rows = LaneRows {
            thrust_cohesion: cohesion,
            thrust_friction: friction,
            thrust_total: total,
            soil_strength: strength,
            sinkage,
            compaction_resistance: resistance,
            drawbar_pull: dp,
            dp_per_weight: dp / w,
            drawbar_pull_grouser: grouser,
            dp_grouser_per_weight: grouser / w,
            cone_index: self.cone_index,
            tractive,
            janosi,
            finite: false,
        };
        // Σ v·0 is 0 exactly when every v is finite, as in the batch, which also refuses an
        // infinite plate modulus.
        let finite = rows.values().map(|v| v * 0.0).sum::<f64>() == 0.0 && self.modulus.is_finite();
        LaneRows { finite, ..rows }
    }
}

impl LaneRows {
    /// Every row's value, in [`RowLanes`]' order (the tractive and Janosi rows where given).
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        [
            self.thrust_cohesion,
            self.thrust_friction,
            self.thrust_total,
            self.soil_strength,
            self.sinkage,
            self.compaction_resistance,
            self.drawbar_pull,
            self.dp_per_weight,
            self.drawbar_pull_grouser,
            self.dp_grouser_per_weight,
            self.cone_index,
        ]
        .into_iter()
        .chain(self.tractive.into_iter().flatten())
        .chain(self.janosi.into_iter().flatten())
    }
}

/// tan φ and the cone index's integrals of the last two values of φ and n, kept because a
/// batch's lanes often share them: a sweep's outer axes (one value), a risk analysis's
/// samples A and B with Saltelli's rows between them (two values, alternating).
struct Memo {
    /// The last φ's bits and tangent, then the one before.
    phi: [(u64, f64); 2],
    /// The last n's bits, the cone index's integrals (None where they overflow: the lane is
    /// then not finite, as the report refuses its cone index) and ln(n + 1), then the one
    /// before.
    n: [(u64, Option<ConeTerms>, f64); 2],
    /// The batch's cone depth with its logarithms (None where out of range, which the
    /// validation refuses first).
    depth: Option<ConeDepth>,
    /// The caller's integrals (for one n at the batch's depth), which every lane of their n
    /// takes, whichever path computes it.
    given: Option<ConeTerms>,
}

impl Memo {
    /// An empty memo at a batch's cone depth, holding `terms` where they are for that depth.
    fn new<const FMA: bool>(depth: f64, terms: Option<&ConeTerms>) -> Memo {
        let empty = (u64::MAX, None, f64::NAN);
        let given = terms
            .filter(|t| t.depth().to_bits() == depth.to_bits())
            .copied();
        let mut memo = Memo {
            phi: [(u64::MAX, f64::NAN); 2],
            n: [empty; 2],
            depth: ConeDepth::new(depth).ok(),
            given,
        };
        if let Some(terms) = given {
            memo.n[0] = (
                terms.n().to_bits(),
                Some(terms),
                ln_one::<FMA>(terms.n() + 1.0),
            );
        }
        memo
    }

    /// tan φ (φ in degrees) by the kernel's tan, the bits of a lane of `tan_deg_into`.
    #[inline(always)]
    fn tan<const FMA: bool>(&mut self, phi_deg: f64) -> f64 {
        let bits = phi_deg.to_bits();
        if bits != self.phi[0].0 {
            self.phi.swap(0, 1);
            if bits != self.phi[0].0 {
                self.phi[0] = (bits, tan_deg_one::<FMA>(phi_deg));
            }
        }
        self.phi[0].1
    }

    /// Sets the memo to the lane's n.
    #[inline(always)]
    fn set_n<const FMA: bool>(&mut self, n: f64) {
        let bits = n.to_bits();
        if bits != self.n[0].0 {
            self.n.swap(0, 1);
            if bits != self.n[0].0 {
                let terms = match self.given {
                    Some(given) if given.n().to_bits() == bits => Some(given),
                    _ => (self.depth).and_then(|d| d.terms_with::<Fast<FMA>>(n).ok()),
                };
                self.n[0] = (bits, terms, ln_one::<FMA>(n + 1.0));
            }
        }
    }

    /// The cone index's integrals of the last n.
    #[inline(always)]
    fn cone(&self) -> Option<ConeTerms> {
        self.n[0].1
    }

    /// ln(n + 1) of the last n.
    #[inline(always)]
    fn ln_n1(&self) -> f64 {
        self.n[0].2
    }
}

/// The cone index and ln(n + 1) of lanes of n that differ, at a depth where the integrals take
/// their closed form: the integrals in one loop over the lanes (which vectorises), the memo's
/// own bits wherever every exponential's argument lies in the fast range, (n + 2)·ln ≤ 708;
/// the other lanes through the memo.
#[inline(always)]
fn per_lane_n<const FMA: bool>(
    depth: ConeDepth,
    n: &[f64],
    [kc, kphi]: [&[f64]; 2],
    [cone, ln_n1]: [&mut [f64]; 2],
    memo: &mut Memo,
) {
    let len = n.len();
    let (kc, kphi, cone, ln_n1) = (
        &kc[..len],
        &kphi[..len],
        &mut cone[..len],
        &mut ln_n1[..len],
    );
    for i in 0..len {
        let integrals = depth.closed_integrals::<Poly<FMA>>(n[i]);
        // The memo's terms are refused (NaN) where an integral is not finite.
        let finite = integrals[0].abs() <= f64::MAX && integrals[1].abs() <= f64::MAX;
        let index = ConeTerms::index_of(integrals, kc[i], kphi[i]);
        cone[i] = if finite { index } else { f64::NAN };
    }
    let largest = depth.largest_log();
    let given = memo.given.map(|t| t.n().to_bits());
    for i in 0..len {
        // A lane outside the polynomials' range, or of the caller's n, takes the memo's.
        let inside = (n[i] + 2.0) * largest <= EXP_FAST;
        if !inside || given == Some(n[i].to_bits()) {
            memo.set_n::<FMA>(n[i]);
            cone[i] =
                (memo.cone()).map_or(f64::NAN, |terms| terms.cone_index_unchecked(kc[i], kphi[i]));
        }
    }
    // ln(n + 1) by the kernel's ln: each lane's bits those of the memo's `ln_one`.
    ln_plus_one_into::<FMA>(n, ln_n1);
}

struct RowsKernel<'a, 'b> {
    loading: &'a Loading,
    soils: &'a SoilLanes<'b>,
    out: &'a mut RowLanes,
}

impl Kernel for RowsKernel<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let RowsKernel {
            loading,
            soils,
            out,
        } = self;
        let lanes = soils.cohesion.len();
        let mut memo = Memo::new::<FMA>(soils.cone_depth, soils.cone_terms);
        let factors = FactorSource::of(loading, soils);
        // The scratch space lives in `out` between batches, so that a small batch neither
        // allocates nor clears a block's worth of stack.
        let mut buffer = std::mem::take(&mut out.scratch);
        let block = lanes.min(BLOCK);
        buffer.resize(SCRATCH * block, 0.0);
        let mut scratch = Scratch::new(&mut buffer, block);
        scratch.share(&factors);
        let mut start = 0;
        while start < lanes {
            let range = start..(start + block).min(lanes);
            let (c, phi) = (
                &soils.cohesion[range.clone()],
                &soils.friction_angle_deg[range.clone()],
            );
            let (kc, kphi, n) = (
                &soils.kc[range.clone()],
                &soils.kphi[range.clone()],
                &soils.n[range.clone()],
            );
            scratch.per_phi::<FMA>(phi, &mut memo);
            scratch.per_n::<FMA>(n, kc, kphi, &mut memo);
            scratch.exponentials::<FMA>(loading, kc, kphi, n);
            let (vectors, finite) = out.vectors();
            let rows = vectors.map(|v| {
                if v.is_empty() {
                    &mut v[..]
                } else {
                    &mut v[range.clone()]
                }
            });
            let block_factors = (&factors, range.clone());
            scratch.rows(loading, block_factors, c, rows, &mut finite[range.clone()]);
            start = range.end;
        }
        out.scratch = buffer;
    }
}

/// The number of a block's intermediate vectors.
const SCRATCH: usize = 13;

/// A block's intermediate values, each a slice of the block's length.
struct Scratch<'a> {
    tan: &'a mut [f64],
    cone_index: &'a mut [f64],
    /// kc/b + kφ.
    modulus: &'a mut [f64],
    /// ln(n + 1).
    ln_n1: &'a mut [f64],
    /// The exponents of the sinkage and of the compaction.
    sink_arg: &'a mut [f64],
    comp_arg: &'a mut [f64],
    /// The sinkage, and the compaction resistance of the formula.
    sinkage: &'a mut [f64],
    compaction: &'a mut [f64],
    ln_modulus: &'a mut [f64],
    /// The sums that tell whether a lane's rows are finite.
    sums: &'a mut [f64],
    /// The kinematic factors of the block's lanes: τ/τmax at i·x, its mean, Janosi's.
    factors: [&'a mut [f64]; 3],
}

impl<'a> Scratch<'a> {
    /// Splits `buffer` (of [`SCRATCH`] · `block` values) into the block's vectors.
    fn new(buffer: &'a mut [f64], block: usize) -> Scratch<'a> {
        let (tan, rest) = buffer.split_at_mut(block);
        let (cone_index, rest) = rest.split_at_mut(block);
        let (modulus, rest) = rest.split_at_mut(block);
        let (ln_n1, rest) = rest.split_at_mut(block);
        let (sinkage, rest) = rest.split_at_mut(block);
        let (compaction, rest) = rest.split_at_mut(block);
        let (ln_modulus, rest) = rest.split_at_mut(block);
        let (sink_arg, rest) = rest.split_at_mut(block);
        let (comp_arg, rest) = rest.split_at_mut(block);
        let (sums, rest) = rest.split_at_mut(block);
        let (force, rest) = rest.split_at_mut(block);
        let (mean, janosi) = rest.split_at_mut(block);
        Scratch {
            factors: [force, mean, janosi],
            tan,
            cone_index,
            modulus,
            ln_n1,
            sinkage,
            compaction,
            ln_modulus,
            sink_arg,
            comp_arg,
            sums,
        }
    }

    /// tan φ of each lane: one tangent where the block's lanes share φ (a sweep's outer
    /// axis, a fixed input of a risk analysis), else the kernel's tan in one loop over them.
    #[inline(always)]
    fn per_phi<const FMA: bool>(&mut self, phi: &[f64], memo: &mut Memo) {
        let tan = &mut self.tan[..phi.len()];
        match phi.first() {
            Some(&first)
                if phi
                    .iter()
                    .fold(true, |same, v| same & (v.to_bits() == first.to_bits())) =>
            {
                tan.fill(memo.tan::<FMA>(first));
            }
            _ => tan_deg_into::<FMA>(phi, tan),
        }
    }

    /// The cone index and ln(n + 1) of each lane: n's terms once where the block's lanes
    /// share n, else once a change of n.
    #[inline(always)]
    fn per_n<const FMA: bool>(&mut self, n: &[f64], kc: &[f64], kphi: &[f64], memo: &mut Memo) {
        let len = n.len();
        let (cone, ln_n1) = (&mut self.cone_index[..len], &mut self.ln_n1[..len]);
        match n.first() {
            Some(&first)
                if n.iter()
                    .fold(true, |same, v| same & (v.to_bits() == first.to_bits())) =>
            {
                memo.set_n::<FMA>(first);
                ln_n1.fill(memo.ln_n1());
                match memo.cone() {
                    Some(terms) => {
                        for i in 0..len {
                            cone[i] = terms.cone_index_unchecked(kc[i], kphi[i]);
                        }
                    }
                    None => cone.fill(f64::NAN),
                }
            }
            _ => match memo.depth.filter(ConeDepth::closed_form) {
                Some(depth) => per_lane_n::<FMA>(depth, n, [kc, kphi], [cone, ln_n1], memo),
                None => {
                    for i in 0..len {
                        memo.set_n::<FMA>(n[i]);
                        cone[i] = (memo.cone())
                            .map_or(f64::NAN, |terms| terms.cone_index_unchecked(kc[i], kphi[i]));
                        ln_n1[i] = memo.ln_n1();
                    }
                }
            },
        }
    }

    /// The sinkage's and the compaction's exponentials of the block's lanes, each pass one
    /// loop over them.
    #[inline(always)]
    fn exponentials<const FMA: bool>(
        &mut self,
        loading: &Loading,
        kc: &[f64],
        kphi: &[f64],
        n: &[f64],
    ) {
        let len = n.len();
        let (kc, kphi) = (&kc[..len], &kphi[..len]);
        let modulus = &mut self.modulus[..len];
        for i in 0..len {
            modulus[i] = lane::modulus(loading, kc[i], kphi[i]);
        }
        ln_into::<FMA>(modulus, self.ln_modulus);
        let (sink_arg, comp_arg) = (&mut self.sink_arg[..len], &mut self.comp_arg[..len]);
        let (ln_modulus, ln_n1) = (&self.ln_modulus[..len], &self.ln_n1[..len]);
        for i in 0..len {
            [sink_arg[i], comp_arg[i]] = lane::exponents(loading, n[i], ln_modulus[i], ln_n1[i]);
        }
        exp_into::<FMA>(sink_arg, self.sinkage);
        exp_into::<FMA>(comp_arg, self.compaction);
    }

    /// Fills the block's factor scratch with the loading's factors where they are the same
    /// for every lane (once a batch: every block reads the same values).
    #[inline(always)]
    fn share(&mut self, source: &FactorSource<'_>) {
        if let FactorSource::Shared(k) = source {
            let [force, mean, janosi] = &mut self.factors;
            force.fill(k.force);
            mean.fill(k.mean);
            janosi.fill(k.janosi.unwrap_or(0.0));
        }
    }

    /// Writes the rows of the block's lanes into `rows` (each as long as the block, or
    /// empty where the batch does not give that row) and `finite`: a few plain loops over
    /// contiguous values, which LLVM vectorises.
    #[inline(always)]
    fn rows(
        &mut self,
        loading: &Loading,
        (factors, range): (&FactorSource<'_>, std::ops::Range<usize>),
        c: &[f64],
        rows: [&mut [f64]; ROWS],
        finite: &mut [bool],
    ) {
        let len = c.len();
        let mut rows = rows.map(|row| if row.is_empty() { row } else { &mut row[..len] });
        let lanes = BlockLanes {
            c,
            tan: &self.tan[..len],
            sinkage: &self.sinkage[..len],
            compaction: &self.compaction[..len],
            cone_index: &self.cone_index[..len],
        };
        let sums = &mut self.sums[..len];
        soil_rows(loading, &lanes, &mut rows, sums);
        if let Some(block) = factors.block(range, &self.factors) {
            kinematic_rows(loading, block, &mut rows, sums);
        }
        let finite = &mut finite[..len];
        // Σ v·0 over a lane's rows, summed as each row is written, is 0 exactly when every
        // v is finite (an infinity or a NaN makes it NaN).
        for (f, &s) in finite.iter_mut().zip(&*sums) {
            *f = s == 0.0;
        }
        // A lane whose plate modulus kc/b + kφ is infinite has finite rows (its sinkage and
        // compaction come out 0), which the model refuses all the same.
        for (f, &m) in finite.iter_mut().zip(&self.modulus[..len]) {
            *f &= m.is_finite();
        }
    }
}

/// A block's per-lane inputs of the rows, each as long as the block.
struct BlockLanes<'a> {
    c: &'a [f64],
    tan: &'a [f64],
    /// The exponentials of the sinkage and of the compaction resistance.
    sinkage: &'a [f64],
    compaction: &'a [f64],
    cone_index: &'a [f64],
}

/// The rows every loading gives (the first 11 of [`RowLanes`]' order).
#[inline(always)]
fn soil_rows(
    loading: &Loading,
    lanes: &BlockLanes<'_>,
    rows: &mut [&mut [f64]; ROWS],
    sums: &mut [f64],
) {
    let w = loading.spec.weight;
    let [
        cohesion,
        friction,
        total,
        strength,
        sinkage,
        resistance,
        dp,
        dp_w,
        grouser,
        grouser_w,
        cone,
        ..,
    ] = rows;
    let sums = &mut sums[..lanes.c.len()];
    for i in 0..lanes.c.len() {
        let thrust = lane::thrust(loading, lanes.c[i], lanes.tan[i]);
        [cohesion[i], friction[i], total[i], strength[i]] = thrust;
        sums[i] = zeros(thrust) + lanes.cone_index[i] * 0.0;
    }
    for i in 0..lanes.c.len() {
        sinkage[i] = lane::sinkage(loading, lanes.sinkage[i]);
        resistance[i] = lane::resistance(loading, lanes.compaction[i]);
        sums[i] += zeros([sinkage[i], resistance[i]]);
    }
    for i in 0..lanes.c.len() {
        dp[i] = lane::pull(loading, total[i], resistance[i]);
        dp_w[i] = dp[i] / w;
        let thrusts = [cohesion[i], friction[i], total[i]];
        grouser[i] = lane::grouser_pull(loading, thrusts, resistance[i]);
        grouser_w[i] = grouser[i] / w;
        sums[i] += zeros([dp[i], dp_w[i], grouser[i], grouser_w[i]]);
    }
    cone.copy_from_slice(lanes.cone_index);
}

/// Σ v·0 of `values`: 0 exactly when every value is finite, NaN otherwise.
#[inline(always)]
fn zeros<const N: usize>(values: [f64; N]) -> f64 {
    values.iter().fold(0.0, |sum, v| sum + v * 0.0)
}

/// The tractive rows from each lane's factors τ/τmax at i·x and its mean, and Janosi's
/// from its factor where there is one, from the soil rows.
#[inline(always)]
fn kinematic_rows(
    loading: &Loading,
    factors: FactorLanes<'_>,
    rows: &mut [&mut [f64]; ROWS],
    sums: &mut [f64],
) {
    let FactorLanes {
        force: k_force,
        mean: k_mean,
        janosi: k_janosi,
    } = factors;
    let w = loading.spec.weight;
    let [
        _,
        _,
        total,
        strength,
        _,
        resistance,
        _,
        _,
        _,
        _,
        _,
        force,
        effort,
        tractive,
        tractive_w,
        janosi_thrust,
        janosi_pull,
    ] = rows;
    let (k_force, k_mean) = (&k_force[..strength.len()], &k_mean[..strength.len()]);
    let sums = &mut sums[..strength.len()];
    for i in 0..strength.len() {
        force[i] = strength[i] * k_force[i];
        effort[i] = strength[i] * k_mean[i];
        tractive[i] = lane::tractive_pull(loading, force[i], resistance[i]);
        tractive_w[i] = tractive[i] / w;
        sums[i] += zeros([force[i], effort[i], tractive[i], tractive_w[i]]);
    }
    if let Some(j) = k_janosi {
        let j = &j[..total.len()];
        for i in 0..total.len() {
            janosi_thrust[i] = total[i] * j[i];
            janosi_pull[i] = lane::pull(loading, janosi_thrust[i], resistance[i]);
            sums[i] += zeros([janosi_thrust[i], janosi_pull[i]]);
        }
    }
}

/// The cone index's integrals (eq. 25) of an exponent `n` > 0 at a cone depth `depth` ≥ 0 (in)
/// by this crate's elementary functions, on `isa` where the CPU has it: what a batch computes
/// for lanes whose integrals its caller does not give, so that a caller who gives them (the
/// report, for its soil) has the batch's own bits. `bekker_wes::ConeTerms::new` computes the
/// same with std's functions (to a few ulps).
///
/// ```
/// use bekker_batch::{Isa, cone_terms};
/// let terms = cone_terms(Isa::best(), 0.9, 1.0)?;
/// let std = bekker_wes::ConeTerms::new(0.9, 1.0)?;
/// let (a, b) = (terms.cone_index(20.0, 3.0)?, std.cone_index(20.0, 3.0)?);
/// assert!((a - b).abs() <= 1e-13 * b);
/// assert!(cone_terms(Isa::best(), 0.9, -1.0).is_err());
/// # Ok::<(), bekker_wes::WesError>(())
/// ```
pub fn cone_terms(isa: Isa, n: f64, depth: f64) -> Result<ConeTerms, WesError> {
    dispatch(isa, TermsKernel { n, depth })
}

struct TermsKernel {
    n: f64,
    depth: f64,
}

impl Kernel for TermsKernel {
    type Output = Result<ConeTerms, WesError>;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> Self::Output {
        cone_terms_of::<FMA>(self.n, self.depth)
    }
}

/// [`cone_terms`] in the build `FMA`.
#[inline(always)]
fn cone_terms_of<const FMA: bool>(n: f64, depth: f64) -> Result<ConeTerms, WesError> {
    ConeDepth::new(depth)?.terms_with::<Fast<FMA>>(n)
}
