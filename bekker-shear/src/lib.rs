//! # bekker-shear
//!
//! One job: Bekker's shear-displacement kernel, the core of the Bekker Derived Terramechanics
//! Model (BDTM, Laughery, Gerhart and Goetz, TACOM 1999). It gives the aperiodic shear curve
//! y(S) of slippage coefficients K1 and K2 (eq. 6), its analytic peak S_m (eq. 7), the
//! normalised stress τ(S)/τmax (eq. 10), the tractive force at S = i·x (eq. 16) and the
//! tractive effort, the slip integral of eq. 18, in closed form.
//!
//! ## Units
//! Any consistent system: S, x and l share one length unit, K1 is in 1/length, K2 is
//! dimensionless, and a tractive force or effort has the unit of the soil strength τmax
//! passed in (psi in the rest of `bekker`, which works in inches, pounds-force and psi).
//!
//! ## Invariants
//! - K1 > 0 and 1 ≤ K2 ≤ 10^12; K2 < 1 (an oscillating curve that goes negative) is an error.
//! - τ(0) = 0, 0 ≤ τ ≤ τmax and τ(S_m) = τmax under the analytic peak rule.
//! - The closed forms are continuous at K2 = 1, never overflow, and agree with numerical
//!   quadrature ([`integrate`], a checked wrapper of the `quadrature` crate) to ~1e-12.
//! - Every function checks its inputs and returns [`ShearError`] naming the field and its
//!   allowed range; nothing panics and no result is NaN or infinite.
//!
//! ```
//! use bekker_shear::{ShearCurve, Slip};
//!
//! let curve = ShearCurve::new(0.3, 2.0)?; // K1 = 0.3 /in, K2 = 2
//! let slip = Slip::new(0.2)?;
//! let tau_max = 3.6641016151377544; // psi, c + p·tan φ of the spreadsheet's track
//! // Tractive force 9 in behind the front of the track: S = i·x = 1.8 in.
//! let force = curve.tractive_force(tau_max, slip, 9.0)?;
//! // Tractive effort over the 25 in track: the mean of the force along it.
//! let effort = curve.tractive_effort(tau_max, slip, 25.0)?;
//! assert!(0.0 < effort && effort < force && force < tau_max);
//! # Ok::<(), bekker_shear::ShearError>(())
//! ```

mod curve;
mod error;
mod input;
pub mod lane;
mod quad;
mod slip;

pub use curve::{Elementary, K2_MAX, PeakRule, ShearCurve, StdMath};
pub use error::{QuadratureError, ShearError};
pub use input::ShearInput;
pub use quad::{Integral, integrate, integrate_pieces};
pub use slip::Slip;
