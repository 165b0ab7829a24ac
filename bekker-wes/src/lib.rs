//! # bekker-wes
//!
//! One job: the Waterways Experiment Station (WES / NRMM) conversions of the Bekker Derived
//! Terramechanics Model (BDTM, TACOM 1999), which relate Bekker's soil values to NRMM's cone
//! index: Janosi's cone index from Bevameter values (eq. 25), the tracked and wheeled mobility
//! index with every factor band (eq. 20, 21), and the vehicle cone indexes VCI1 and VCI50.
//!
//! ## Units
//! These formulas are empirical and defined in inches, pounds and psi only; weights of the
//! weight factors are in pounds or kips (1000 lb), the engine factor's ton is 2000 lb.
//! NRMM was fitted to full-size military vehicles, so for small robots MI and VCI are
//! extrapolations.
//!
//! ## Invariants
//! - Inputs are checked (finite, positive sizes and weights, non-negative clearance, power
//!   and grouser height); errors name the field and its allowed range.
//! - Every factor is a documented step or linear band; MI is continuous inside each band.
//! - A VCI formula outside its domain (MI at or below the pole of its denominator) is an
//!   error, never an infinity.
//!
//! ```
//! use bekker_soil::Bevameter;
//! use bekker_wes::{TrackWes, TrackedInput, Transmission, VciKind};
//!
//! let ci = bekker_wes::cone_index(&Bevameter::new(20.0, 3.0, 0.9)?, 1.0)?;
//! let wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic)?;
//! let mi = bekker_wes::tracked_mobility_index(&TrackedInput {
//!     weight: 900.0, contact_area: 150.0, track_width: 3.0, grouser_height: 2.0, wes,
//! })?;
//! let vci = bekker_wes::vehicle_cone_index(VciKind::Tracked, mi.value)?;
//! // The soil is strong enough for one pass but not for fifty.
//! assert!(ci > vci.one_pass && ci < vci.fifty_passes);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod cone;
mod error;
mod mobility;
mod vci;

/// The WES data types live with the vehicle they describe; they are re-exported here.
pub use bekker_vehicle::{TrackWes, Transmission, WheelWes};
pub use cone::{ConeDepth, ConeTerms, cone_index};
pub use error::WesError;
pub use mobility::{
    MobilityIndex, TrackedInput, WesVehicle, WheeledInput, bogie_factor, clearance_factor,
    engine_factor, mobility_index, tracked_grouser_factor, tracked_mobility_index,
    tracked_weight_factor, transmission_factor, wheeled_grouser_factor, wheeled_mobility_index,
    wheeled_weight_factor,
};
pub use vci::{
    NRMM_DEFLECTION, Vci, VciKind, WHEELED_MI_FITTED_MAX, vehicle_cone_index,
    vehicle_cone_index_nrmm,
};
