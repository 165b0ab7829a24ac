//! # bekker-soil
//!
//! One job: the soil model of the Bekker Derived Terramechanics Model (BDTM, TACOM 1999).
//! It validates the soil inputs and computes what the soil gives a loaded contact patch:
//! Mohr-Coulomb strength τmax = c + p·tan φ (eq. 8), soil thrust A·c + W·tan φ (eq. 19),
//! Bevameter sinkage (eq. 22), the spreadsheet's compaction resistance (eq. 23) and the
//! grouser thrust (eq. 24). Beyond the spreadsheet: Janosi's thrust, Bekker's rigid wheel,
//! Terzaghi's bearing capacity and Wong and Reece's driven rigid wheel
//! ([`RigidWheel::wong_reece`]).
//!
//! ## Units
//! Inches, pounds-force, psi and degrees (the paper's system): kc in lb/in^(n+1), kφ in
//! lb/in^(n+2), K1 in 1/in. Convert other systems before building a [`Soil`].
//!
//! ## Invariants
//! - A [`Soil`] holds only valid values: c ≥ 0, 0 ≤ φ < 90°, kc, kφ ≥ 0 and not both 0,
//!   n > 0, K1 > 0, 1 ≤ K2 ≤ 10^12, z ≥ 0; a [`Contact`] has b, l, W > 0 and N ≥ 1.
//! - With c = 0 the thrust is W·tan φ; with φ = 0 it is A·c.
//! - The fits ([`fit_bevameter`], [`fit_mohr_coulomb`], [`fit_shear`]) work in the units of
//!   their data and refuse data that cannot determine their parameters.
//! - The [`CATALOGUE`] keeps each soil's numbers in their published units with their source;
//!   [`CatalogueEntry::params`] converts them.
//! - Every result is finite: a value too large for f64 is a [`SoilError::Overflow`], never
//!   an infinity; nothing panics.
//!
//! ```
//! use bekker_soil::{Contact, Soil, SoilParams};
//!
//! let soil = Soil::new(SoilParams {
//!     cohesion: 0.2, friction_angle_deg: 30.0, kc: 20.0, kphi: 3.0, n: 0.9,
//!     k1: 0.3, k2: 2.0, shear_modulus_k: Some(2.0), unit_weight: Some(0.06), cone_depth: 1.0,
//! })?;
//! // Two 3 in x 25 in tracks under 900 lb.
//! let track = Contact::new(3.0, 25.0, 2, 900.0)?;
//! let sinkage = soil.sinkage(&track)?;
//! let resistance = soil.compaction_resistance(&track)?;
//! let drawbar_pull = soil.thrust(&track)?.total - resistance;
//! assert!(sinkage > 0.5 && sinkage < 0.6);
//! assert!(drawbar_pull > 0.0);
//! # Ok::<(), bekker_soil::SoilError>(())
//! ```

mod bevameter;
mod catalogue;
mod contact;
mod error;
mod fit;
mod input;
mod mohr;
mod soil;
pub mod units;
mod wheel;
mod wong_reece;

pub use bevameter::Bevameter;
pub use catalogue::{CATALOGUE, CatalogueEntry, NativeUnits, PAPER_CONE_DEPTH, PAPER_K1, PAPER_K2};
pub use contact::Contact;
pub use error::SoilError;
pub use fit::{
    BevameterFit, Estimate, FitError, FitQuality, MohrCoulombFit, PlatePoint, ShearFit,
    fit_bevameter, fit_mohr_coulomb, fit_shear,
};
pub use input::{Bounds, SoilInput};
pub use mohr::{FrictionAngle, MohrCoulomb};
pub use soil::{Soil, SoilParams, Thrust};
pub use wheel::{NGamma, RigidWheel, WheelContact, bearing_capacity_factors, janosi_factor};
pub use wong_reece::{DrivenWheel, WheelForces, WongReece};
