//! The closed-form soil rows of one [`Loading`] over lanes of soils.

use bekker_soil::{SoilInput, Thrust};
use bekker_wes::ConeTerms;

use crate::isa::{Isa, Kernel, dispatch};
use crate::math::{BLOCK, exp_into, ln_into};
use crate::{BatchError, Compaction, Loading};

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
}

/// The closed-form rows of every lane, one vector a row (structure of arrays). Reused
/// across batches, it allocates only when a batch is longer than every one before.
///
/// A lane whose rows are not all finite (an overflow the scalar report refuses with
/// `SoilError::Overflow` or `NotFinite`) has `finite[lane] == false`; its values are then
/// whatever the arithmetic gave and are not to be used.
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
    /// Tractive force τmax·τ/τmax at i·x (eq. 16), psi.
    pub tractive_force: Vec<f64>,
    /// Tractive effort, the mean of τ over the contact (eq. 18), psi.
    pub tractive_effort: Vec<f64>,
    /// Drawbar pull from the tractive force, τ(i·x)·A − Rc − losses, lb.
    pub drawbar_pull_tractive: Vec<f64>,
    /// That over the weight, dimensionless.
    pub dp_tractive_per_weight: Vec<f64>,
    /// Janosi's thrust H·j, lb (empty without a Janosi factor).
    pub thrust_janosi: Vec<f64>,
    /// Drawbar pull from Janosi's thrust, lb (empty without a Janosi factor).
    pub drawbar_pull_janosi: Vec<f64>,
    /// Whether every row of the lane is finite.
    pub finite: Vec<bool>,
    /// The kernel's intermediate values, kept between batches.
    scratch: Vec<f64>,
}

/// The number of rows a lane gives with a Janosi factor.
const ROWS: usize = 17;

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

    /// Sizes every row for `lanes` (the Janosi rows for none when `janosi` is false).
    fn size(&mut self, lanes: usize, janosi: bool) {
        let (rows, finite) = self.vectors();
        for (i, row) in rows.into_iter().enumerate() {
            row.resize(if i >= ROWS - 2 && !janosi { 0 } else { lanes }, 0.0);
        }
        finite.resize(lanes, false);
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
    [
        ("soil.cohesion", SoilInput::Cohesion, soils.cohesion),
        (
            "soil.friction_angle_deg",
            SoilInput::FrictionAngleDeg,
            soils.friction_angle_deg,
        ),
        ("soil.kc", SoilInput::Kc, soils.kc),
        ("soil.kphi", SoilInput::Kphi, soils.kphi),
        ("soil.n", SoilInput::N, soils.n),
    ]
}

/// Checks every lane of `soils` (lengths first, then each field over all lanes, then the
/// moduli together) and returns the number of lanes; the error names the first bad lane.
///
/// ```
/// use bekker_batch::{SoilLanes, validate};
/// let soils = SoilLanes {
///     cohesion: &[0.2, 0.2], friction_angle_deg: &[30.0, 95.0], kc: &[20.0, 20.0],
///     kphi: &[3.0, 3.0], n: &[0.9, 0.9],
/// };
/// let error = validate(&soils).unwrap_err();
/// assert_eq!(error.to_string(), "soil.friction_angle_deg[1] = 95 is out of range: allowed [0, 90) degrees");
/// ```
pub fn validate(soils: &SoilLanes<'_>) -> Result<usize, BatchError> {
    validate_on(Isa::best(), soils)
}

fn validate_on(isa: Isa, soils: &SoilLanes<'_>) -> Result<usize, BatchError> {
    let lanes = soils.cohesion.len();
    for (field, _, values) in fields(soils) {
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
///     force_factor: 0.9, mean_factor: 0.8, janosi_factor: None, cone_depth: 1.0,
/// })?;
/// let soils = SoilLanes {
///     cohesion: &[0.2, 0.0], friction_angle_deg: &[30.0, 30.0], kc: &[20.0, 20.0],
///     kphi: &[3.0, 3.0], n: &[0.9, 0.9],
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
    let lanes = validate_on(isa, soils)?;
    let janosi = loading.spec.janosi_factor.is_some();
    out.size(lanes, janosi);
    dispatch(
        isa,
        RowsKernel {
            loading,
            soils,
            out,
        },
    );
    Ok(())
}

/// tan φ and the cone index's integrals of the last lane, kept because a batch's lanes
/// often share φ and n (a sweep's outer axes): recomputed only when the lane's value moves.
struct Memo {
    phi_bits: u64,
    tan: f64,
    n_bits: u64,
    cone: Option<ConeTerms>,
    /// ln(n + 1) of the last n.
    ln_n1: f64,
    depth: f64,
}

impl Memo {
    fn new(depth: f64) -> Memo {
        Memo {
            phi_bits: u64::MAX,
            tan: f64::NAN,
            n_bits: u64::MAX,
            cone: None,
            ln_n1: f64::NAN,
            depth,
        }
    }

    #[inline(always)]
    fn tan(&mut self, phi_deg: f64) -> f64 {
        if phi_deg.to_bits() != self.phi_bits {
            self.phi_bits = phi_deg.to_bits();
            self.tan = phi_deg.to_radians().tan();
        }
        self.tan
    }

    /// Sets the memo to the lane's n: the cone index's integrals (None where they overflow:
    /// the lane is then not finite, as the report refuses its cone index) and ln(n + 1).
    #[inline(always)]
    fn set_n(&mut self, n: f64) {
        if n.to_bits() != self.n_bits {
            self.n_bits = n.to_bits();
            self.cone = ConeTerms::new(n, self.depth).ok();
            self.ln_n1 = (n + 1.0).ln();
        }
    }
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
        let mut memo = Memo::new(loading.spec.cone_depth);
        // The scratch space lives in `out` between batches, so that a small batch (a report
        // is a batch of one) neither allocates nor clears a block's worth of stack.
        let mut buffer = std::mem::take(&mut out.scratch);
        let block = lanes.min(BLOCK);
        buffer.resize(SCRATCH * block, 0.0);
        let mut scratch = Scratch::new(&mut buffer, block);
        let mut start = 0;
        while start < lanes {
            let end = (start + block).min(lanes);
            scratch.block::<FMA>(loading, soils, start..end, &mut memo);
            scratch.rows(loading, soils, out, start..end);
            start = end;
        }
        out.scratch = buffer;
    }
}

/// The number of a block's intermediate vectors.
const SCRATCH: usize = 8;

/// A block's intermediate values, each a slice of the block's length.
struct Scratch<'a> {
    tan: &'a mut [f64],
    cone_index: &'a mut [f64],
    /// kc/b + kφ, then the exponents of the sinkage and the compaction in turn.
    modulus: &'a mut [f64],
    /// ln(n + 1).
    ln_n1: &'a mut [f64],
    /// The sinkage's exponent, then the sinkage.
    sinkage: &'a mut [f64],
    /// The compaction's exponent, then the compaction resistance of the formula.
    compaction: &'a mut [f64],
    ln_modulus: &'a mut [f64],
    /// The sums that tell whether a lane's rows are finite.
    sums: &'a mut [f64],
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
        let (ln_modulus, sums) = rest.split_at_mut(block);
        Scratch {
            tan,
            cone_index,
            modulus,
            ln_n1,
            sinkage,
            compaction,
            ln_modulus,
            sums,
        }
    }

    /// tan φ of each lane: one tangent where the block's lanes share φ (a sweep's outer
    /// axis, a fixed input of a risk analysis), else one a change of φ.
    #[inline(always)]
    fn per_phi(&mut self, phi: &[f64], memo: &mut Memo) {
        let tan = &mut self.tan[..phi.len()];
        match phi.first() {
            Some(&first)
                if phi
                    .iter()
                    .fold(true, |same, v| same & (v.to_bits() == first.to_bits())) =>
            {
                tan.fill(memo.tan(first));
            }
            _ => {
                for (t, &phi) in tan.iter_mut().zip(phi) {
                    *t = memo.tan(phi);
                }
            }
        }
    }

    /// The cone index and ln(n + 1) of each lane: n's terms once where the block's lanes
    /// share n, else once a change of n.
    #[inline(always)]
    fn per_n(&mut self, n: &[f64], kc: &[f64], kphi: &[f64], memo: &mut Memo) {
        let len = n.len();
        let (cone, ln_n1) = (&mut self.cone_index[..len], &mut self.ln_n1[..len]);
        match n.first() {
            Some(&first)
                if n.iter()
                    .fold(true, |same, v| same & (v.to_bits() == first.to_bits())) =>
            {
                memo.set_n(first);
                ln_n1.fill(memo.ln_n1);
                match memo.cone {
                    Some(terms) => {
                        for i in 0..len {
                            cone[i] = terms.cone_index_unchecked(kc[i], kphi[i]);
                        }
                    }
                    None => cone.fill(f64::NAN),
                }
            }
            _ => {
                for i in 0..len {
                    memo.set_n(n[i]);
                    cone[i] = memo
                        .cone
                        .map_or(f64::NAN, |terms| terms.cone_index_unchecked(kc[i], kphi[i]));
                    ln_n1[i] = memo.ln_n1;
                }
            }
        }
    }

    /// The block's tan φ, cone index, sinkage and compaction, each pass one loop over the
    /// block's lanes.
    #[inline(always)]
    fn block<const FMA: bool>(
        &mut self,
        loading: &Loading,
        soils: &SoilLanes<'_>,
        lanes: std::ops::Range<usize>,
        memo: &mut Memo,
    ) {
        let len = lanes.len();
        let (phi, kc) = (
            &soils.friction_angle_deg[lanes.clone()],
            &soils.kc[lanes.clone()],
        );
        let (kphi, n) = (&soils.kphi[lanes.clone()], &soils.n[lanes]);
        self.per_phi(phi, memo);
        self.per_n(n, kc, kphi, memo);
        let b = loading.spec.width;
        let modulus = &mut self.modulus[..len];
        for i in 0..len {
            modulus[i] = kc[i] / b + kphi[i];
        }
        ln_into::<FMA>(modulus, self.ln_modulus);
        let (sinkage, compaction) = (&mut self.sinkage[..len], &mut self.compaction[..len]);
        let (ln_modulus, ln_n1) = (&self.ln_modulus[..len], &self.ln_n1[..len]);
        let ln_per_length = loading.ln_load - loading.ln_length;
        for i in 0..len {
            let n = n[i];
            // Eq. 22: z = exp((ln p − ln(kc/b + kφ))/n).
            sinkage[i] = (loading.ln_pressure - ln_modulus[i]) / n;
            // Eq. 23: (load/l)^((n+1)/n) / ((n+1)·(kc + b·kφ)^(1/n)), in logarithms, with
            // ln(kc + b·kφ) = ln b + ln(kc/b + kφ).
            let ln_stiffness = loading.ln_width + ln_modulus[i];
            compaction[i] = (n + 1.0) / n * ln_per_length - ln_stiffness / n - ln_n1[i];
        }
        self.modulus[..len].copy_from_slice(sinkage);
        exp_into::<FMA>(&self.modulus[..len], self.sinkage);
        self.modulus[..len].copy_from_slice(compaction);
        exp_into::<FMA>(&self.modulus[..len], self.compaction);
    }

    /// Writes the rows of the block's lanes: a few plain loops over contiguous values, which
    /// LLVM vectorises.
    #[inline(always)]
    fn rows(
        &mut self,
        loading: &Loading,
        soils: &SoilLanes<'_>,
        out: &mut RowLanes,
        lanes: std::ops::Range<usize>,
    ) {
        let len = lanes.len();
        let (spec, area, losses) = (&loading.spec, loading.area, loading.losses);
        let (soil_weight, pressure, w) = (loading.soil_weight, loading.pressure, spec.weight);
        let c = &soils.cohesion[lanes.clone()][..len];
        let (tan, z, rc) = (
            &self.tan[..len],
            &self.sinkage[..len],
            &self.compaction[..len],
        );
        let (vectors, finite) = out.vectors();
        // The Janosi rows are empty without a Janosi factor, and stay so.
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
            force,
            effort,
            tractive,
            tractive_w,
            janosi_thrust,
            janosi_pull,
        ] = vectors.map(|v| {
            if v.is_empty() {
                &mut v[..]
            } else {
                &mut v[lanes.clone()][..len]
            }
        });
        for i in 0..len {
            // Eq. 19: H = A·c + W·cos θ·tan φ; eq. 8: τmax = c + p·tan φ.
            cohesion[i] = area * c[i];
            friction[i] = soil_weight * tan[i];
            total[i] = cohesion[i] + friction[i];
            strength[i] = c[i] + pressure * tan[i];
        }
        // Eq. 23's load is 0 only for a vehicle the soil does not carry (no sinkage either).
        let (loaded, count) = (soil_weight != 0.0, f64::from(spec.count));
        for i in 0..len {
            sinkage[i] = if pressure == 0.0 { 0.0 } else { z[i] };
            resistance[i] = match (loaded, spec.compaction) {
                (false, _) => 0.0,
                (true, Compaction::Spreadsheet) => rc[i],
                (true, Compaction::PerTrack) => count * rc[i],
            };
        }
        let (ratio, angle) = (loading.grouser_ratio, loading.grouser_angle);
        for i in 0..len {
            dp[i] = total[i] - resistance[i] - losses;
            dp_w[i] = dp[i] / w;
            let thrust = Thrust {
                cohesion: cohesion[i],
                friction: friction[i],
                total: total[i],
            };
            // Eq. 24.
            grouser[i] = thrust.with_grousers(ratio, angle) - resistance[i] - losses;
            grouser_w[i] = grouser[i] / w;
            force[i] = strength[i] * spec.force_factor;
            effort[i] = strength[i] * spec.mean_factor;
            tractive[i] = force[i] * area - resistance[i] - losses;
            tractive_w[i] = tractive[i] / w;
        }
        cone.copy_from_slice(&self.cone_index[..len]);
        if let Some(j) = spec.janosi_factor {
            let (janosi_thrust, janosi_pull) = (&mut janosi_thrust[..len], &mut janosi_pull[..len]);
            for i in 0..len {
                janosi_thrust[i] = total[i] * j;
                janosi_pull[i] = janosi_thrust[i] - resistance[i] - losses;
            }
        }
        let finite = &mut finite[lanes][..len];
        let rows = [
            &*cohesion,
            &*friction,
            &*total,
            &*strength,
            &*sinkage,
            &*resistance,
            &*dp,
            &*dp_w,
            &*grouser,
            &*grouser_w,
            &*cone,
            &*force,
            &*effort,
            &*tractive,
            &*tractive_w,
            &*janosi_thrust,
            &*janosi_pull,
        ];
        lanes_finite(finite, &rows, self.sums);
    }
}

/// Whether every row of each lane is finite: Σ v·0 is 0 exactly when every v is finite (an
/// infinity or a NaN makes it NaN). Empty rows (Janosi's, without a factor) are left out.
#[inline(always)]
fn lanes_finite(finite: &mut [bool], rows: &[&[f64]; ROWS], sum: &mut [f64]) {
    let sum = &mut sum[..finite.len()];
    sum.fill(0.0);
    for row in rows.iter().filter(|row| !row.is_empty()) {
        let row = &row[..sum.len()];
        for (s, &v) in sum.iter_mut().zip(row) {
            *s += v * 0.0;
        }
    }
    for (f, &s) in finite.iter_mut().zip(&*sum) {
        *f = s == 0.0;
    }
}
