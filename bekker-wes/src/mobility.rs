//! The WES mobility index of tracked and wheeled vehicles (eq. 20, 21) and its factors.

use bekker_vehicle::{Gear, TrackWes, Transmission, Vehicle, WesData, WheelWes};

use crate::error::{WesError, check_min, finite};
use crate::vci::VciKind;

/// The transmission factor XF of the mobility index: 1.0 automatic, 1.05 manual.
///
/// ```
/// use bekker_wes::{Transmission, transmission_factor};
/// assert_eq!(transmission_factor(Transmission::Manual), 1.05);
/// ```
pub fn transmission_factor(transmission: Transmission) -> f64 {
    match transmission {
        Transmission::Automatic => 1.0,
        Transmission::Manual => 1.05,
    }
}

/// Pounds in one short ton, the ton of NRMM's horsepower-per-ton engine factor.
const POUNDS_PER_TON: f64 = 2000.0;

/// What the tracked mobility index needs of the vehicle's geometry, plus its WES data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedInput {
    /// Gross weight W, lb, > 0.
    pub weight: f64,
    /// Total track contact area A, in², > 0.
    pub contact_area: f64,
    /// Width of one track, in, > 0.
    pub track_width: f64,
    /// Grouser height, in, ≥ 0.
    pub grouser_height: f64,
    /// The WES data.
    pub wes: TrackWes,
}

/// What the wheeled mobility index needs of the vehicle's geometry, plus its WES data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledInput {
    /// Gross weight W, lb, > 0.
    pub weight: f64,
    /// Tyre (print) width, in, > 0.
    pub tyre_width: f64,
    /// Number of tyres, ≥ 1.
    pub tyres: u32,
    /// Number of axles, ≥ 1.
    pub axles: u32,
    /// Tread height, in, ≥ 0.
    pub tread_height: f64,
    /// The WES data.
    pub wes: WheelWes,
}

/// A vehicle as the mobility index sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WesVehicle {
    /// A tracked vehicle (eq. 20).
    Tracked(TrackedInput),
    /// A wheeled vehicle (eq. 21).
    Wheeled(WheeledInput),
}

impl WesVehicle {
    /// The vehicle as the mobility index sees it, when it has WES data (its WES data is always
    /// of its own kind: `Vehicle::with_wes` refuses the other).
    ///
    /// ```
    /// use bekker_vehicle::{TrackSpec, TrackWes, Transmission, Vehicle, WesData};
    /// use bekker_wes::WesVehicle;
    /// let track = Vehicle::track("tracked", TrackSpec {
    ///     width: 3.0, length: 25.0, count: 2, weight: 900.0, grouser_height: 2.0,
    /// })?;
    /// assert_eq!(WesVehicle::of(&track), None);
    /// let wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic)?;
    /// let Some(WesVehicle::Tracked(input)) = WesVehicle::of(&track.with_wes(WesData::Track(wes))?)
    /// else { unreachable!() };
    /// assert_eq!((input.contact_area, input.track_width), (150.0, 3.0));
    /// # Ok::<(), bekker_vehicle::VehicleError>(())
    /// ```
    pub fn of(vehicle: &Vehicle) -> Option<WesVehicle> {
        match (vehicle.wes()?, vehicle.gear()) {
            (WesData::Track(wes), Gear::Track { width, .. }) => {
                Some(WesVehicle::Tracked(TrackedInput {
                    weight: vehicle.weight(),
                    contact_area: vehicle.footprint().area,
                    track_width: width,
                    grouser_height: vehicle.grouser_height(),
                    wes,
                }))
            }
            (
                WesData::Wheeled(wes),
                Gear::Wheeled {
                    tyre_width, axles, ..
                },
            ) => Some(WesVehicle::Wheeled(WheeledInput {
                weight: vehicle.weight(),
                tyre_width,
                tyres: 2 * axles,
                axles,
                tread_height: vehicle.grouser_height(),
                wes,
            })),
            _ => None,
        }
    }

    /// Which of the VCI regressions applies to its mobility index.
    ///
    /// ```
    /// use bekker_wes::{Transmission, VciKind, WesVehicle, WheelWes, WheeledInput};
    /// let wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false)?;
    /// let vehicle = WesVehicle::Wheeled(WheeledInput {
    ///     weight: 900.0, tyre_width: 4.0, tyres: 4, axles: 2, tread_height: 2.0, wes,
    /// });
    /// assert_eq!(vehicle.vci_kind(), VciKind::Wheeled);
    /// # Ok::<(), bekker_vehicle::VehicleError>(())
    /// ```
    pub fn vci_kind(&self) -> VciKind {
        match self {
            WesVehicle::Tracked(_) => VciKind::Tracked,
            WesVehicle::Wheeled(_) => VciKind::Wheeled,
        }
    }
}

/// A mobility index with every factor that went into it (all dimensionless but CPF in psi).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MobilityIndex {
    /// CPF, contact pressure factor (psi).
    pub contact_pressure_factor: f64,
    /// WF, weight factor.
    pub weight_factor: f64,
    /// TF, track or tyre factor.
    pub track_factor: f64,
    /// GF, grouser factor.
    pub grouser_factor: f64,
    /// BF for a tracked vehicle (bogie factor), WLF for a wheeled one (wheel load factor).
    pub load_factor: f64,
    /// CF, clearance factor.
    pub clearance_factor: f64,
    /// EF, engine factor.
    pub engine_factor: f64,
    /// XF, transmission factor.
    pub transmission_factor: f64,
    /// MI = (CPF·WF/(TF·GF) + BF or WLF − CF)·EF·XF.
    pub value: f64,
}

/// The tracked weight factor WF by gross weight (lb): 1.0 below 50,000 lb, 1.2 below 70,000,
/// 1.4 below 100,000, 1.8 from 100,000 on.
pub fn tracked_weight_factor(weight: f64) -> f64 {
    if weight < 50_000.0 {
        1.0
    } else if weight < 70_000.0 {
        1.2
    } else if weight < 100_000.0 {
        1.4
    } else {
        1.8
    }
}

/// The wheeled weight factor WF by axle load X (kips = 1000 lb per axle): 0.553·X below 2,
/// 0.033·X + 1.050 below 13.5, 0.142·X − 0.420 below 20, 0.278·X − 3.115 from 20 on.
pub fn wheeled_weight_factor(axle_load_kips: f64) -> f64 {
    let x = axle_load_kips;
    if x < 2.0 {
        0.553 * x
    } else if x < 13.5 {
        0.033 * x + 1.050
    } else if x < 20.0 {
        0.142 * x - 0.420
    } else {
        0.278 * x - 3.115
    }
}

/// The tracked grouser factor GF: 1.1 for grousers over 1.5 in, else 1.0.
pub fn tracked_grouser_factor(grouser_height: f64) -> f64 {
    if grouser_height > 1.5 { 1.1 } else { 1.0 }
}

/// The wheeled grouser factor GF: 1.05 with chains or a tread over 1.5 in, else 1.0.
pub fn wheeled_grouser_factor(tread_height: f64, chains: bool) -> f64 {
    if chains || tread_height > 1.5 {
        1.05
    } else {
        1.0
    }
}

/// The bogie factor BF = (W/10)/(bogies × shoe area) (W in lb, area in in²); 0 with no bogies.
pub fn bogie_factor(weight: f64, bogies: u32, shoe_area: f64) -> f64 {
    if bogies == 0 {
        0.0
    } else {
        weight / 10.0 / (f64::from(bogies) * shoe_area)
    }
}

/// The clearance factor CF = clearance / 10 (clearance in inches).
pub fn clearance_factor(clearance: f64) -> f64 {
    clearance / 10.0
}

/// The engine factor EF: 1.0 at 10 hp per short ton or more, else 1.05.
pub fn engine_factor(horsepower: f64, weight: f64) -> f64 {
    if horsepower / (weight / POUNDS_PER_TON) >= 10.0 {
        1.0
    } else {
        1.05
    }
}

/// The mobility index of a tracked vehicle (eq. 20):
/// MI = (CPF·WF/(TF·GF) + BF − CF)·EF·XF with CPF = W/A and TF = track width / 100.
///
/// ```
/// use bekker_wes::{TrackWes, TrackedInput, Transmission, tracked_mobility_index};
/// let wes = TrackWes::new(0, 12.0, 5.0, 15.0, Transmission::Automatic)?;
/// let mi = tracked_mobility_index(&TrackedInput {
///     weight: 900.0, contact_area: 150.0, track_width: 3.0, grouser_height: 2.0, wes,
/// })?;
/// // 6 psi · 1.0 / (0.03 · 1.1) + 0 − 0.5 = 181.318…
/// assert!((mi.value - (6.0 / 0.033 - 0.5)).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tracked_mobility_index(input: &TrackedInput) -> Result<MobilityIndex, WesError> {
    let weight = check_weight(input.weight)?;
    let area = check_min(
        "contact_area",
        input.contact_area,
        0.0,
        true,
        "(0, inf) in^2",
    )?;
    let width = check_min("track_width", input.track_width, 0.0, true, "(0, inf) in")?;
    let grouser = check_grouser(input.grouser_height)?;
    let wes = &input.wes;
    let factors = MobilityIndex {
        contact_pressure_factor: weight / area,
        weight_factor: tracked_weight_factor(weight),
        track_factor: width / 100.0,
        grouser_factor: tracked_grouser_factor(grouser),
        load_factor: bogie_factor(weight, wes.bogies(), wes.shoe_area()),
        clearance_factor: clearance_factor(wes.clearance()),
        engine_factor: engine_factor(wes.horsepower(), weight),
        transmission_factor: transmission_factor(wes.transmission()),
        value: 0.0,
    };
    combine(factors)
}

/// The mobility index of a wheeled vehicle (eq. 21):
/// MI = (CPF·WF/(TF·GF) + WLF − CF)·EF·XF with CPF = W/(tyre width × outside radius × tyres),
/// WF by the axle load in kips, TF = (10 + tyre width)/100 and WLF = W in kips / axles.
///
/// ```
/// use bekker_wes::{Transmission, WheelWes, WheeledInput, wheeled_mobility_index};
/// let wes = WheelWes::new(10.0, 5.0, 15.0, Transmission::Automatic, false)?;
/// let mi = wheeled_mobility_index(&WheeledInput {
///     weight: 900.0, tyre_width: 4.0, tyres: 4, axles: 2, tread_height: 2.0, wes,
/// })?;
/// // 5.625 psi · (0.553 · 0.45) / (0.14 · 1.05) + 0.45 − 0.5 = 9.47232…
/// assert!((mi.value - (5.625 * 0.553 * 0.45 / (0.14 * 1.05) - 0.05)).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn wheeled_mobility_index(input: &WheeledInput) -> Result<MobilityIndex, WesError> {
    let weight = check_weight(input.weight)?;
    let tyre_width = check_min("tyre_width", input.tyre_width, 0.0, true, "(0, inf) in")?;
    let tyres = check_count("tyres", input.tyres)?;
    let axles = check_count("axles", input.axles)?;
    let tread = check_grouser(input.tread_height)?;
    let wes = &input.wes;
    let kips = weight / 1000.0;
    let factors = MobilityIndex {
        contact_pressure_factor: weight / (tyre_width * wes.radius() * tyres),
        weight_factor: wheeled_weight_factor(kips / axles),
        track_factor: (10.0 + tyre_width) / 100.0,
        grouser_factor: wheeled_grouser_factor(tread, wes.chains()),
        load_factor: kips / axles,
        clearance_factor: clearance_factor(wes.clearance()),
        engine_factor: engine_factor(wes.horsepower(), weight),
        transmission_factor: transmission_factor(wes.transmission()),
        value: 0.0,
    };
    combine(factors)
}

/// The mobility index of either kind of vehicle.
pub fn mobility_index(vehicle: &WesVehicle) -> Result<MobilityIndex, WesError> {
    match vehicle {
        WesVehicle::Tracked(input) => tracked_mobility_index(input),
        WesVehicle::Wheeled(input) => wheeled_mobility_index(input),
    }
}

fn combine(factors: MobilityIndex) -> Result<MobilityIndex, WesError> {
    let f = factors;
    let value = (f.contact_pressure_factor * f.weight_factor / (f.track_factor * f.grouser_factor)
        + f.load_factor
        - f.clearance_factor)
        * f.engine_factor
        * f.transmission_factor;
    Ok(MobilityIndex {
        value: finite("mobility_index", value)?,
        ..factors
    })
}

fn check_weight(weight: f64) -> Result<f64, WesError> {
    check_min("weight", weight, 0.0, true, "(0, inf) lb")
}

fn check_grouser(height: f64) -> Result<f64, WesError> {
    check_min("grouser_height", height, 0.0, false, "[0, inf) in")
}

fn check_count(field: &'static str, count: u32) -> Result<f64, WesError> {
    if count == 0 {
        Err(WesError::OutOfRange {
            field,
            value: 0.0,
            allowed: "a whole number >= 1",
        })
    } else {
        Ok(f64::from(count))
    }
}
