//! The one-pass and fifty-pass vehicle cone indexes of NRMM.

use crate::error::{WesError, finite};

/// Which family of VCI formulas applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum VciKind {
    /// Tracked vehicles.
    Tracked,
    /// Wheeled vehicles.
    Wheeled,
}

/// VCI1 and VCI50: the cone index a vehicle needs to pass once and fifty times (psi, in cone
/// index units like CI).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Vci {
    /// VCI1, one pass.
    pub one_pass: f64,
    /// VCI50, fifty passes.
    pub fifty_passes: f64,
}

/// A formula a + b·MI − c/(MI + d).
struct Formula {
    name: &'static str,
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl Formula {
    fn eval(&self, mi: f64) -> Result<f64, WesError> {
        if !(mi.is_finite() && mi + self.d > 0.0) {
            return Err(WesError::VciDomain {
                formula: self.name,
                mobility_index: mi,
                minimum: -self.d,
            });
        }
        finite(self.name, self.a + self.b * mi - self.c / (mi + self.d))
    }
}

const TRACKED: [Formula; 2] = [
    Formula {
        name: "vci_1",
        a: 7.0,
        b: 0.2,
        c: 39.2,
        d: 5.6,
    },
    Formula {
        name: "vci_50",
        a: 19.27,
        b: 0.43,
        c: 125.79,
        d: 7.08,
    },
];

const WHEELED: [Formula; 2] = [
    Formula {
        name: "vci_1",
        a: 11.48,
        b: 0.2,
        c: 39.2,
        d: 3.74,
    },
    Formula {
        name: "vci_50",
        a: 28.23,
        b: 0.43,
        c: 92.67,
        d: 3.67,
    },
];

/// VCI1 and VCI50 from a mobility index:
/// tracked VCI1 = 7.0 + 0.2·MI − 39.2/(MI + 5.6), VCI50 = 19.27 + 0.43·MI − 125.79/(MI + 7.08);
/// wheeled VCI1 = 11.48 + 0.2·MI − 39.2/(MI + 3.74), VCI50 = 28.23 + 0.43·MI − 92.67/(MI + 3.67).
///
/// Each formula is defined while its denominator is positive; below that the error says so.
///
/// ```
/// use bekker_wes::{VciKind, vehicle_cone_index};
/// let vci = vehicle_cone_index(VciKind::Wheeled, 0.0)?;
/// // 11.48 − 39.2/3.74 and 28.23 − 92.67/3.67.
/// assert!((vci.one_pass - (11.48 - 39.2 / 3.74)).abs() < 1e-12);
/// assert!(vehicle_cone_index(VciKind::Tracked, -6.0).is_err());
/// # Ok::<(), bekker_wes::WesError>(())
/// ```
pub fn vehicle_cone_index(kind: VciKind, mobility_index: f64) -> Result<Vci, WesError> {
    let [one, fifty] = match kind {
        VciKind::Tracked => &TRACKED,
        VciKind::Wheeled => &WHEELED,
    };
    Ok(Vci {
        one_pass: one.eval(mobility_index)?,
        fifty_passes: fifty.eval(mobility_index)?,
    })
}

/// The largest mobility index on which the spreadsheet's wheeled VCI formulas were fitted;
/// NRMM switches to a power law beyond it.
pub const WHEELED_MI_FITTED_MAX: f64 = 115.0;

/// The tyre deflections δ/h on which NRMM's deflection correction factor is taken as fitted:
/// Priddy and Willoughby (2006) say that MI was fitted on vehicles whose tyres deflected
/// about 15 % of their section height, and that the factor was developed from later VCI
/// measurements of radial tyres at much higher deflections (their Fig. 2: 37 %). Outside
/// [0.05, 0.5] the factor, (0.15/(δ/h))^0.25 = 1.32 to 0.74 inside, is an extrapolation that
/// grows without bound as δ/h → 0 (VCI1 = 1,196 psi at 10^-9): refused.
pub const NRMM_DEFLECTION: [f64; 2] = [0.05, 0.5];

/// NRMM's vehicle cone indexes (A. Priddy and W. E. Willoughby, "Clarification of vehicle
/// cone index with reference to mean maximum pressure", J. Terramechanics 43, 2006): the
/// spreadsheet's formulas, except that a wheeled vehicle's VCI1 beyond MI = 115 is
/// 4.1·MI^0.446, and that a wheeled VCI1 is multiplied by the tyre deflection factor
/// (0.15/(δ/h))^0.25 when the deflection `deflection` = δ/h (in [`NRMM_DEFLECTION`]) is
/// given. VCI50 is the spreadsheet's. Inside that range of deflections VCI1 stays below
/// VCI50 at every MI ≥ 0 (the spreadsheet's VCI50 is at least 2.2 times its VCI1, and the factor
/// at most 1.32), as fifty passes need more strength than one: a property test checks it.
///
/// ```
/// use bekker_wes::{VciKind, vehicle_cone_index, vehicle_cone_index_nrmm};
/// // Below MI = 115 and with no deflection, NRMM's numbers are the spreadsheet's.
/// let low = vehicle_cone_index_nrmm(VciKind::Wheeled, 40.0, None)?;
/// assert_eq!(low, vehicle_cone_index(VciKind::Wheeled, 40.0)?);
/// // MI = 200: 4.1·200^0.446 = 4.1·e^(0.446·ln 200) = 4.1·10.623 = 43.556 psi.
/// let high = vehicle_cone_index_nrmm(VciKind::Wheeled, 200.0, None)?;
/// assert!((high.one_pass - 43.556).abs() < 0.001);
/// // A tyre deflected to 30 % of its section: (0.15/0.30)^0.25 = 0.8409.
/// let soft = vehicle_cone_index_nrmm(VciKind::Wheeled, 40.0, Some(0.3))?;
/// assert!((soft.one_pass / low.one_pass - 0.5f64.powf(0.25)).abs() < 1e-12);
/// # Ok::<(), bekker_wes::WesError>(())
/// ```
pub fn vehicle_cone_index_nrmm(
    kind: VciKind,
    mobility_index: f64,
    deflection: Option<f64>,
) -> Result<Vci, WesError> {
    let spreadsheet = vehicle_cone_index(kind, mobility_index)?;
    if kind == VciKind::Tracked {
        return Ok(spreadsheet);
    }
    let mut one_pass = if mobility_index > WHEELED_MI_FITTED_MAX {
        finite("vci_1", 4.1 * mobility_index.powf(0.446))?
    } else {
        spreadsheet.one_pass
    };
    if let Some(d) = deflection {
        let [low, high] = NRMM_DEFLECTION;
        if !(low..=high).contains(&d) {
            return Err(WesError::OutOfRange {
                field: "deflection",
                value: d,
                allowed: "[0.05, 0.5] (a fraction of the section height: the range NRMM's deflection factor was fitted on)",
            });
        }
        one_pass = finite("vci_1", one_pass * (0.15 / d).powf(0.25))?;
    }
    Ok(Vci {
        one_pass,
        fifty_passes: spreadsheet.fifty_passes,
    })
}
