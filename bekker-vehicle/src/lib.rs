//! # bekker-vehicle
//!
//! One job: describe a vehicle's running gear the way the Bekker Derived Terramechanics Model
//! (BDTM, TACOM 1999) sees it, and reduce it to a footprint: N prints of width b and length l.
//!
//! - A tracked vehicle has N tracks (usually 2) of width b and contact length l.
//! - A wheeled vehicle has `axles` axles with two tyres each, every tyre leaving a print of
//!   width b and length l_t. BDTM reads each side of the vehicle as one "track" of length
//!   axles·l_t: N = 2, l = axles·l_t and A = 2·axles·b·l_t. This per-side reading is the only
//!   one consistent with the spreadsheet's printed wheeled column and with the paper's
//!   Example 1 ("six 3x4 wheels give the same result as four 3x6").
//! - The tractive force is evaluated at a distance x behind the front of the contact: a track
//!   uses the operating point's x, a wheeled vehicle the rear of its side print (x = l),
//!   unless the vehicle sets its own x.
//!
//! ## Units
//! Inches and pounds-force.
//!
//! ## Invariants
//! A [`Vehicle`] holds only valid values: weight, widths and lengths finite and > 0, counts
//! ≥ 1, grouser height ≥ 0, its own x (when set) in [0, l], WES data of its own kind.
//!
//! ```
//! use bekker_vehicle::{TrackSpec, Vehicle, WheeledSpec};
//!
//! let track = Vehicle::track("tracked", TrackSpec {
//!     width: 3.0, length: 25.0, count: 2, weight: 900.0, grouser_height: 2.0,
//! })?;
//! assert_eq!(track.footprint().area, 150.0);
//! // Two axles of 4 in x 6 in prints: each side is a 4 in x 12 in "track".
//! let wheeled = Vehicle::wheeled("wheeled", WheeledSpec {
//!     tyre_width: 4.0, print_length: 6.0, axles: 2, weight: 900.0, tread_height: 2.0,
//! })?;
//! let print = wheeled.footprint();
//! assert_eq!((print.width, print.length, print.count, print.area), (4.0, 12.0, 2, 96.0));
//! // Wheels are evaluated at the rear of the side print, tracks at the operating x.
//! assert_eq!(wheeled.evaluation_x(Some(9.0))?, 12.0);
//! assert_eq!(track.evaluation_x(Some(9.0))?, 9.0);
//! # Ok::<(), bekker_vehicle::VehicleError>(())
//! ```

use std::sync::Arc;

use thiserror::Error;

mod input;
mod wes;

pub use input::VehicleInput;
pub use wes::{TrackWes, Transmission, WheelWes};

/// Why a vehicle was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// An input lies outside its allowed range (this includes NaN and infinities).
    #[error("{field} = {value} is out of range: allowed {allowed}{}{unit}", if unit.is_empty() { "" } else { " " })]
    OutOfRange {
        /// The input's name, as a user writes it (for example `width`).
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range or set, unit-free (`(0, inf)`).
        allowed: &'static str,
        /// The unit of the value and the range (`in`), empty for none.
        unit: &'static str,
    },
    /// The evaluation distance x lies beyond the contact.
    #[error("x = {x} in is out of range: allowed [0, {length}] in (the contact length l)")]
    XBeyondContact {
        /// The x that was asked for, in.
        x: f64,
        /// The contact length l, in.
        length: f64,
    },
    /// A track vehicle without its own x needs the operating point's x, and none was given.
    #[error(
        "x is missing: a track vehicle needs the distance x behind the front of the track at which the tractive force is read, either its own or the operating point's"
    )]
    MissingX,
    /// WES data of one kind given to a vehicle of the other kind.
    #[error("WES data for a {data} vehicle cannot be given to a {vehicle} vehicle")]
    WesKind {
        /// The kind of the WES data.
        data: Kind,
        /// The kind of the vehicle.
        vehicle: Kind,
    },
}

/// The kind of running gear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Kind {
    /// Tracks.
    Track,
    /// Wheels.
    Wheeled,
}

impl Kind {
    /// The lowercase name used in scenario files and JSON: `track` or `wheeled`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Track => "track",
            Kind::Wheeled => "wheeled",
        }
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The inputs of a tracked vehicle, before validation (inches, pounds-force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSpec {
    /// Width b of one track, in, > 0.
    pub width: f64,
    /// Contact length l of one track, in, > 0.
    pub length: f64,
    /// Number of tracks N, ≥ 1.
    pub count: u32,
    /// Gross weight W, lb, > 0.
    pub weight: f64,
    /// Grouser height h, in, ≥ 0.
    pub grouser_height: f64,
}

/// The inputs of a wheeled vehicle, before validation (inches, pounds-force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledSpec {
    /// Width b of one tyre's print, in, > 0.
    pub tyre_width: f64,
    /// Length l_t of one tyre's print, in, > 0.
    pub print_length: f64,
    /// Number of axles, two tyres each, ≥ 1.
    pub axles: u32,
    /// Gross weight W, lb, > 0.
    pub weight: f64,
    /// Tread height h, in, ≥ 0.
    pub tread_height: f64,
}

/// A value of the running gear that [`Vehicle::with_gear_value`] can change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GearField {
    /// The width of a track or of a tyre print.
    Width,
    /// The contact length of a track, or the print length of one tyre.
    Length,
    /// The grouser or tread height.
    GrouserHeight,
}

/// The running gear, as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gear {
    /// Tracks: width, length and number of one track.
    Track {
        /// Width b of one track, in.
        width: f64,
        /// Contact length l of one track, in.
        length: f64,
        /// Number of tracks N.
        count: u32,
    },
    /// Wheels: one tyre's print and the number of axles.
    Wheeled {
        /// Width b of one tyre's print, in.
        tyre_width: f64,
        /// Length l_t of one tyre's print, in.
        print_length: f64,
        /// Number of axles (two tyres each).
        axles: u32,
    },
}

/// The WES data of a vehicle, of the vehicle's own kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WesData {
    /// Data of a tracked vehicle.
    Track(TrackWes),
    /// Data of a wheeled vehicle.
    Wheeled(WheelWes),
}

/// The footprint BDTM computes with: `count` prints of `width` × `length`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Footprint {
    /// Width b of one print (track or tyre), in.
    pub width: f64,
    /// Length l of one track or one side, in.
    pub length: f64,
    /// Number N of tracks or sides.
    pub count: u32,
    /// Total contact area A = N·b·l, in².
    pub area: f64,
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    name: Arc<str>,
    gear: Gear,
    weight: f64,
    grouser_height: f64,
    x: Option<f64>,
    wes: Option<WesData>,
    diameter: Option<f64>,
    internal_resistance: Option<f64>,
    footprint: Footprint,
}

impl Vehicle {
    /// Validates a tracked vehicle.
    pub fn track(name: impl Into<Arc<str>>, spec: TrackSpec) -> Result<Vehicle, VehicleError> {
        let width = VehicleInput::Width.check(spec.width)?;
        let length = VehicleInput::Length.check(spec.length)?;
        let count = at_least_one("count", spec.count)?;
        Vehicle::build(
            name.into(),
            Gear::Track {
                width,
                length,
                count,
            },
            spec.weight,
            spec.grouser_height,
            Footprint {
                width,
                length,
                count,
                area: f64::from(count) * width * length,
            },
        )
    }

    /// Validates a wheeled vehicle.
    pub fn wheeled(name: impl Into<Arc<str>>, spec: WheeledSpec) -> Result<Vehicle, VehicleError> {
        let tyre_width = VehicleInput::Width.check(spec.tyre_width)?;
        let print_length = VehicleInput::Length.check(spec.print_length)?;
        let axles = at_least_one("axles", spec.axles)?;
        let side_length = f64::from(axles) * print_length;
        Vehicle::build(
            name.into(),
            Gear::Wheeled {
                tyre_width,
                print_length,
                axles,
            },
            spec.weight,
            spec.tread_height,
            Footprint {
                width: tyre_width,
                length: side_length,
                count: 2,
                area: 2.0 * tyre_width * side_length,
            },
        )
    }

    fn build(
        name: Arc<str>,
        gear: Gear,
        weight: f64,
        grouser_height: f64,
        footprint: Footprint,
    ) -> Result<Vehicle, VehicleError> {
        let weight = VehicleInput::Weight.check(weight)?;
        let grouser_height = VehicleInput::GrouserHeight.check(grouser_height)?;
        for (field, value) in [
            ("length", footprint.length),
            ("contact_area", footprint.area),
        ] {
            finite_product(field, value)?;
        }
        Ok(Vehicle {
            name,
            gear,
            weight,
            grouser_height,
            x: None,
            wes: None,
            diameter: None,
            internal_resistance: None,
            footprint,
        })
    }

    /// Sets the vehicle's own evaluation distance x (in, in [0, l]), overriding the default.
    pub fn with_x(mut self, x: f64) -> Result<Vehicle, VehicleError> {
        self.x = Some(self.check_x(x)?);
        Ok(self)
    }

    /// Attaches WES data, which must be of the vehicle's kind.
    pub fn with_wes(mut self, wes: WesData) -> Result<Vehicle, VehicleError> {
        let data = match wes {
            WesData::Track(_) => Kind::Track,
            WesData::Wheeled(_) => Kind::Wheeled,
        };
        if data != self.kind() {
            return Err(VehicleError::WesKind {
                data,
                vehicle: self.kind(),
            });
        }
        self.wes = Some(wes);
        Ok(self)
    }

    /// Gives a wheeled vehicle rigid wheels of outside diameter `diameter` (in, finite, > 0),
    /// for Bekker's rigid-wheel rows. A track has no wheel diameter.
    pub fn with_diameter(mut self, diameter: f64) -> Result<Vehicle, VehicleError> {
        if self.kind() != Kind::Wheeled {
            return Err(VehicleError::OutOfRange {
                field: "diameter",
                value: diameter,
                allowed: "only on wheeled vehicles",
                unit: "",
            });
        }
        self.diameter = Some(VehicleInput::Diameter.check(diameter)?);
        Ok(self)
    }

    /// Gives the vehicle an internal (rolling) resistance of `fraction` of its weight (in
    /// [0, 1)), which every drawbar pull then subtracts.
    pub fn with_internal_resistance(mut self, fraction: f64) -> Result<Vehicle, VehicleError> {
        self.internal_resistance = Some(VehicleInput::InternalResistance.check(fraction)?);
        Ok(self)
    }

    /// Sets the internal resistance (a fraction of the weight, in [0, 1)) in place.
    pub fn set_internal_resistance(&mut self, fraction: f64) -> Result<(), VehicleError> {
        self.internal_resistance = Some(VehicleInput::InternalResistance.check(fraction)?);
        Ok(())
    }

    /// The internal resistance as a fraction of the weight, when given.
    pub fn internal_resistance(&self) -> Option<f64> {
        self.internal_resistance
    }

    /// The rigid-wheel diameter D, in, when given.
    pub fn diameter(&self) -> Option<f64> {
        self.diameter
    }

    /// The number of axles of a wheeled vehicle.
    pub fn axles(&self) -> Option<u32> {
        match self.gear {
            Gear::Wheeled { axles, .. } => Some(axles),
            Gear::Track { .. } => None,
        }
    }

    /// A copy of the vehicle with one value of its running gear changed, as
    /// [`Vehicle::set_gear_value`] changes it in place: `width` (of a track or a tyre print, in), `length` (of a track, or of one tyre
    /// print, in) or `grouser_height` (in). The name is shared, not copied, so this does not
    /// allocate; the vehicle's own x must still lie on the new contact.
    pub fn with_gear_value(&self, field: GearField, value: f64) -> Result<Vehicle, VehicleError> {
        let mut changed = self.clone();
        changed.set_gear_value(field, value)?;
        Ok(changed)
    }

    /// Sets the gross weight in place (lb, finite, > 0); on an error the vehicle is unchanged.
    pub fn set_weight(&mut self, weight: f64) -> Result<(), VehicleError> {
        self.weight = VehicleInput::Weight.check(weight)?;
        Ok(())
    }

    /// Sets one value of the running gear in place, as [`Vehicle::with_gear_value`] does; on an
    /// error the vehicle is unchanged.
    pub fn set_gear_value(&mut self, field: GearField, value: f64) -> Result<(), VehicleError> {
        let (gear, footprint) = match (self.gear, field) {
            (_, GearField::GrouserHeight) => {
                self.grouser_height = VehicleInput::GrouserHeight.check(value)?;
                return Ok(());
            }
            (
                Gear::Track {
                    width,
                    length,
                    count,
                },
                field,
            ) => {
                let (width, length) = match field {
                    GearField::Width => (VehicleInput::Width.check(value)?, length),
                    _ => (width, VehicleInput::Length.check(value)?),
                };
                let area = finite_product("contact_area", f64::from(count) * width * length)?;
                (
                    Gear::Track {
                        width,
                        length,
                        count,
                    },
                    Footprint {
                        width,
                        length,
                        count,
                        area,
                    },
                )
            }
            (
                Gear::Wheeled {
                    tyre_width,
                    print_length,
                    axles,
                },
                field,
            ) => {
                let (tyre_width, print_length) = match field {
                    GearField::Width => (VehicleInput::Width.check(value)?, print_length),
                    _ => (tyre_width, VehicleInput::Length.check(value)?),
                };
                let side = finite_product("length", f64::from(axles) * print_length)?;
                let area = finite_product("contact_area", 2.0 * tyre_width * side)?;
                (
                    Gear::Wheeled {
                        tyre_width,
                        print_length,
                        axles,
                    },
                    Footprint {
                        width: tyre_width,
                        length: side,
                        count: 2,
                        area,
                    },
                )
            }
        };
        if let Some(x) = self.x {
            check_x(x, footprint.length)?;
        }
        self.gear = gear;
        self.footprint = footprint;
        Ok(())
    }

    /// Sets the rigid-wheel diameter in place, as [`Vehicle::with_diameter`] does; on an error
    /// the vehicle is unchanged.
    pub fn set_diameter(&mut self, diameter: f64) -> Result<(), VehicleError> {
        let with = self.clone().with_diameter(diameter)?;
        self.diameter = with.diameter;
        Ok(())
    }

    /// The same vehicle with another gross weight (lb, finite, > 0).
    pub fn with_weight(mut self, weight: f64) -> Result<Vehicle, VehicleError> {
        self.weight = VehicleInput::Weight.check(weight)?;
        Ok(self)
    }

    /// The vehicle's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Track or wheeled.
    pub fn kind(&self) -> Kind {
        match self.gear {
            Gear::Track { .. } => Kind::Track,
            Gear::Wheeled { .. } => Kind::Wheeled,
        }
    }

    /// The running gear as given.
    pub fn gear(&self) -> Gear {
        self.gear
    }

    /// Gross weight W, lb.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Grouser or tread height h, in.
    pub fn grouser_height(&self) -> f64 {
        self.grouser_height
    }

    /// The vehicle's own evaluation distance x, in, when it sets one.
    pub fn x(&self) -> Option<f64> {
        self.x
    }

    /// The WES data, when given.
    pub fn wes(&self) -> Option<WesData> {
        self.wes
    }

    /// The footprint BDTM computes with (per-side reading for wheels).
    pub fn footprint(&self) -> Footprint {
        self.footprint
    }

    /// The mean ground pressure W/A, psi.
    pub fn ground_pressure(&self) -> f64 {
        self.weight / self.footprint.area
    }

    /// The distance x (in) at which the tractive force is evaluated: the vehicle's own x if it
    /// sets one, else `operating_x` for a track and the contact length l for wheels. Fails
    /// when the x that applies lies outside [0, l], or when a track has neither.
    pub fn evaluation_x(&self, operating_x: Option<f64>) -> Result<f64, VehicleError> {
        match (self.x, self.gear) {
            (Some(x), _) => Ok(x),
            (None, Gear::Track { .. }) => self.check_x(operating_x.ok_or(VehicleError::MissingX)?),
            (None, Gear::Wheeled { .. }) => Ok(self.footprint.length),
        }
    }

    fn check_x(&self, x: f64) -> Result<f64, VehicleError> {
        check_x(x, self.footprint.length)
    }
}

/// `x` when it lies on a contact of length `length`: in [`VehicleInput::X`]'s range and at most
/// the length.
fn check_x(x: f64, length: f64) -> Result<f64, VehicleError> {
    if VehicleInput::X.contains(x) && x <= length {
        Ok(x)
    } else {
        Err(VehicleError::XBeyondContact { x, length })
    }
}

/// `value` when finite: a product of valid sizes that did not overflow.
fn finite_product(field: &'static str, value: f64) -> Result<f64, VehicleError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(VehicleError::OutOfRange {
            field,
            value,
            allowed: "a finite product of the print's sizes",
            unit: "",
        })
    }
}

fn at_least_one(field: &'static str, count: u32) -> Result<u32, VehicleError> {
    if count >= 1 {
        Ok(count)
    } else {
        Err(VehicleError::OutOfRange {
            field,
            value: 0.0,
            allowed: "a whole number >= 1",
            unit: "",
        })
    }
}
