//! # bekker-batch
//!
//! One job: the closed-form rows of Bekker's Derived Terramechanics Model (BDTM, Laughery,
//! Gerhart and Goetz, TACOM 1999) over batches, as structure-of-arrays lanes. For one vehicle
//! at one operating point over a batch of soils: contiguous `f64` slices of soil inputs in,
//! one contiguous vector per row out ([`evaluate`]). Soil thrust (eq. 19), strength (eq. 8),
//! sinkage (eq. 22), compaction resistance (eq. 23 with its exponent restored, in the
//! spreadsheet's or Bekker's per-track form), the drawbar pulls with grade and internal
//! resistance, grouser thrust (eq. 24), tractive force and effort (eq. 16, 18), Janosi's
//! thrust and the cone index (eq. 25). And the shear curves those rows' factors come from
//! (eq. 2 to 10) over lanes of K1 and K2 ([`shear_curves`], [`shear_factors`]), by
//! `bekker-shear`'s own formulas; and what a study reads of a batch's rows in the same
//! build, the lanes a vehicle accepts (finite rows and cone-index margins) with their GO
//! count and highest DP/W ([`tally()`]).
//!
//! The transcendental functions are this crate's own vectorised [`exp`] and [`ln`] (at most
//! 1 ulp from the exact value) and [`expm1`] and [`log1p`] (at most 2 ulp), measured at 10^7
//! arguments each against a double-double oracle in `tests/math.rs`. Every kernel is written
//! once as loops over lanes of four and compiled twice: for the target's baseline and for
//! AVX2 + FMA, chosen at run time ([`Isa`]), so a binary built for any x86-64 runs everywhere
//! and uses 256-bit lanes where it can.
//!
//! ## Units
//! The rest of `bekker`'s internal system: inches, pounds-force, psi and degrees. kc is in
//! lb/in^(n+1), kφ in lb/in^(n+2).
//!
//! ## Invariants
//! - Inputs are validated in one pass before anything is computed; the error names the first
//!   bad lane by index and field ([`BatchError`]), with the range of `bekker_soil::SoilInput`.
//! - No allocation per lane and no validated object built per lane of soils (a shear curve
//!   is built per lane of [`shear_curves`], which is its output); [`RowLanes`] is reused
//!   across batches.
//! - A lane's rows are those of the scalar model to 1e-12 relative (a property test in
//!   `bekker-report` compares them with the report's own rows); the portable and the AVX2
//!   builds agree to the same bound (`tests/rows.rs`).
//! - A lane whose rows are not all finite is flagged (`RowLanes::finite`), never passed off
//!   as a number.
//!
//! ```
//! use bekker_batch::{Compaction, Isa, Loading, LoadingSpec, RowLanes, SoilLanes, evaluate};
//! // The spreadsheet's track on its soil and on a softer one (kφ = 1).
//! let loading = Loading::new(LoadingSpec {
//!     width: 3.0, length: 25.0, count: 2, grouser_height: 2.0, weight: 900.0,
//!     slope_deg: 0.0, internal_resistance: None, compaction: Compaction::Spreadsheet,
//!     kinematics: None,
//! })?;
//! let soils = SoilLanes {
//!     cohesion: &[0.2, 0.2], friction_angle_deg: &[30.0, 30.0], kc: &[20.0, 20.0],
//!     kphi: &[3.0, 1.0], n: &[0.9, 0.9], cone_depth: 1.0, cone_terms: None,
//!     factors: None,
//! };
//! let mut rows = RowLanes::default();
//! evaluate(Isa::best(), &loading, &soils, &mut rows)?;
//! // Eq. 22: z = (6 psi / (20/3 + 3))^(1/0.9) = 0.58865 in.
//! assert!((rows.sinkage[0] - 0.5886546290452669).abs() < 1e-12);
//! // The softer soil sinks deeper and resists more.
//! assert!(rows.sinkage[1] > rows.sinkage[0]);
//! assert!(rows.compaction_resistance[1] > rows.compaction_resistance[0]);
//! # Ok::<(), bekker_batch::BatchError>(())
//! ```

mod error;
mod isa;
mod lane;
mod loading;
mod math;
mod rows;
mod shear;
mod tally;

pub use error::BatchError;
pub use isa::{Isa, store_lanes};
pub use loading::{Compaction, Factors, Loading, LoadingSpec};
pub use rows::{
    FactorLanes, LaneRows, RowLanes, SOIL_INPUTS, SoilLanes, ValidLanes, cone_terms, evaluate,
    evaluate_one, evaluate_valid, mark_valid, soil_valid, validate,
};
pub use shear::{lane_factors, shear_curves, shear_factors};
pub use tally::{LaneTally, accepted, tally};

/// e^x of every value, in place, on `isa` (where the CPU has it): at most 1 ulp from the
/// exact value for |x| ≤ 708, std's `exp` outside that range (overflow to infinity,
/// underflow to subnormals and zero, NaN).
///
/// ```
/// let mut v = [0.0, 1.0, -745.0, 710.0, f64::NAN];
/// bekker_batch::exp(bekker_batch::Isa::best(), &mut v);
/// assert_eq!(v[0], 1.0);
/// assert!((v[1] - std::f64::consts::E).abs() <= f64::EPSILON * 3.0);
/// assert!(v[2] > 0.0 && v[2] < f64::MIN_POSITIVE && v[3] == f64::INFINITY && v[4].is_nan());
/// ```
pub fn exp(isa: Isa, values: &mut [f64]) {
    isa::dispatch(isa, math::InPlace(math::Function::Exp, values));
}

/// ln x of every value, in place, on `isa` (where the CPU has it): at most 1 ulp from the
/// exact value for positive normal x, std's `ln` elsewhere (subnormals, 0 → −inf, negative
/// numbers and NaN → NaN, inf → inf).
///
/// ```
/// let mut v = [1.0, std::f64::consts::E, 0.0, -1.0, 1e-310];
/// bekker_batch::ln(bekker_batch::Isa::best(), &mut v);
/// assert_eq!(v[0], 0.0);
/// assert!((v[1] - 1.0).abs() <= f64::EPSILON);
/// assert!(v[2] == f64::NEG_INFINITY && v[3].is_nan() && (v[4] - 1e-310f64.ln()).abs() < 1e-12);
/// ```
pub fn ln(isa: Isa, values: &mut [f64]) {
    isa::dispatch(isa, math::InPlace(math::Function::Ln, values));
}

/// e^x − 1 of every value, in place, on `isa` (where the CPU has it): within 2 ulp of the
/// exact value for |x| ≤ 708 (at most 1.39 ulp measured, `tests/math.rs`), digits kept near
/// x = 0; std's `exp_m1` outside that range.
///
/// ```
/// let mut v = [0.0, 1e-10, -1.0, 800.0];
/// bekker_batch::expm1(bekker_batch::Isa::best(), &mut v);
/// assert_eq!(v[0], 0.0);
/// assert!((v[1] - 1.00000000005e-10).abs() <= 1e-25);
/// assert!((v[2] - (-1f64).exp_m1()).abs() <= f64::EPSILON);
/// assert_eq!(v[3], f64::INFINITY);
/// ```
pub fn expm1(isa: Isa, values: &mut [f64]) {
    isa::dispatch(isa, math::InPlace(math::Function::Expm1, values));
}

/// ln(1 + x) of every value, in place, on `isa` (where the CPU has it): within 2 ulp of the
/// exact value for x > −1 (at most 1.44 ulp measured from −1 to 1e300, `tests/math.rs`;
/// beyond, 1 + x rounds to x and the value is ln's), digits kept near x = 0; std's `ln_1p`
/// elsewhere (−1 → −inf, below −1 and NaN → NaN, inf → inf).
///
/// ```
/// let mut v = [0.0, 1e-10, 1.0, -1.0];
/// bekker_batch::log1p(bekker_batch::Isa::best(), &mut v);
/// assert_eq!(v[0], 0.0);
/// assert!((v[1] - 9.9999999995e-11).abs() <= 1e-25);
/// assert!((v[2] - std::f64::consts::LN_2).abs() <= f64::EPSILON);
/// assert_eq!(v[3], f64::NEG_INFINITY);
/// ```
pub fn log1p(isa: Isa, values: &mut [f64]) {
    isa::dispatch(isa, math::InPlace(math::Function::Log1p, values));
}

/// tan φ of every angle φ in degrees, in place, on `isa` (where the CPU has it): tan of the
/// radians `φ.to_radians()` rounds to (the argument std's tan is given), within 2 ulp of its
/// exact value for φ in [0, 90) (`tests/math.rs`); std's `tan` of those radians elsewhere.
///
/// ```
/// let mut v = [0.0, 30.0, 45.0, 89.0, -10.0];
/// bekker_batch::tan_deg(bekker_batch::Isa::best(), &mut v);
/// assert_eq!(v[0], 0.0);
/// assert!((v[1] - 3f64.sqrt() / 3.0).abs() <= 2.0 * f64::EPSILON);
/// assert!((v[2] - 1.0).abs() <= 2.0 * f64::EPSILON);
/// assert!((v[3] / 89f64.to_radians().tan() - 1.0).abs() <= 4.0 * f64::EPSILON);
/// assert_eq!(v[4], (-10f64).to_radians().tan());
/// ```
pub fn tan_deg(isa: Isa, values: &mut [f64]) {
    isa::dispatch(isa, math::InPlace(math::Function::TanDeg, values));
}
