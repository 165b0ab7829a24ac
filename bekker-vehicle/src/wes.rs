//! The WES data of a vehicle: what the WES / NRMM mobility index needs of a vehicle beyond
//! its footprint (bogies, shoes, clearance, engine, transmission, tyres). `bekker-wes` turns
//! it into a mobility index; this crate only describes and validates it.

use crate::{VehicleError, VehicleInput};

/// The transmission (the WES mobility index reads it as its transmission factor XF).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Transmission {
    /// Automatic (hydraulic) transmission: XF = 1.0 (the spreadsheet's code 1).
    Automatic,
    /// Manual transmission: XF = 1.05.
    Manual,
}

/// The WES inputs of a tracked vehicle that its footprint does not give. `Deserialize` (with
/// the `serde` feature) checks them as [`TrackWes::new`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "TrackWesFields"))]
pub struct TrackWes {
    bogies: u32,
    shoe_area: f64,
    clearance: f64,
    horsepower: f64,
    transmission: Transmission,
}

impl TrackWes {
    /// Validates: `bogies` in contact with the ground (0 for none, as on a small robot),
    /// `shoe_area` of one track shoe (in², finite, > 0), ground `clearance` (in, finite, ≥ 0),
    /// engine `horsepower` (hp, finite, ≥ 0) and the transmission.
    pub fn new(
        bogies: u32,
        shoe_area: f64,
        clearance: f64,
        horsepower: f64,
        transmission: Transmission,
    ) -> Result<TrackWes, VehicleError> {
        Ok(TrackWes {
            bogies,
            shoe_area: VehicleInput::ShoeArea.check(shoe_area)?,
            clearance: VehicleInput::Clearance.check(clearance)?,
            horsepower: VehicleInput::Horsepower.check(horsepower)?,
            transmission,
        })
    }

    /// Bogies in contact with the ground.
    pub fn bogies(&self) -> u32 {
        self.bogies
    }

    /// Area of one track shoe, in².
    pub fn shoe_area(&self) -> f64 {
        self.shoe_area
    }

    /// Ground clearance, in.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Engine power, hp.
    pub fn horsepower(&self) -> f64 {
        self.horsepower
    }

    /// The transmission.
    pub fn transmission(&self) -> Transmission {
        self.transmission
    }
}

/// The WES inputs of a wheeled vehicle that its footprint does not give. `Deserialize` (with
/// the `serde` feature) checks them as [`WheelWes::new`] and [`WheelWes::with_deflection`] do.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "WheelWesFields"))]
pub struct WheelWes {
    radius: f64,
    clearance: f64,
    horsepower: f64,
    transmission: Transmission,
    chains: bool,
    deflection: Option<f64>,
}

impl WheelWes {
    /// Validates: outside tyre `radius` (in, finite, > 0), ground `clearance` (in, finite,
    /// ≥ 0), engine `horsepower` (hp, finite, ≥ 0), the transmission and whether the tyres
    /// carry chains.
    pub fn new(
        radius: f64,
        clearance: f64,
        horsepower: f64,
        transmission: Transmission,
        chains: bool,
    ) -> Result<WheelWes, VehicleError> {
        Ok(WheelWes {
            radius: VehicleInput::Radius.check(radius)?,
            clearance: VehicleInput::Clearance.check(clearance)?,
            horsepower: VehicleInput::Horsepower.check(horsepower)?,
            transmission,
            chains,
            deflection: None,
        })
    }

    /// The same tyres with a deflection δ/h (a fraction of the section height, in (0, 1)),
    /// which NRMM's VCI reads.
    pub fn with_deflection(self, deflection: f64) -> Result<WheelWes, VehicleError> {
        Ok(WheelWes {
            deflection: Some(VehicleInput::Deflection.check(deflection)?),
            ..self
        })
    }

    /// The tyre deflection δ/h, when given.
    pub fn deflection(&self) -> Option<f64> {
        self.deflection
    }

    /// Outside tyre radius, in.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Ground clearance, in.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Engine power, hp.
    pub fn horsepower(&self) -> f64 {
        self.horsepower
    }

    /// The transmission.
    pub fn transmission(&self) -> Transmission {
        self.transmission
    }

    /// Whether the tyres carry chains.
    pub fn chains(&self) -> bool {
        self.chains
    }
}

/// [`TrackWes`]'s fields as a file gives them, before [`TrackWes::new`] checks them: what its
/// `Deserialize` reads, so that no value skips the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct TrackWesFields {
    bogies: u32,
    shoe_area: f64,
    clearance: f64,
    horsepower: f64,
    transmission: Transmission,
}

#[cfg(feature = "serde")]
impl TryFrom<TrackWesFields> for TrackWes {
    type Error = VehicleError;

    fn try_from(f: TrackWesFields) -> Result<TrackWes, VehicleError> {
        TrackWes::new(
            f.bogies,
            f.shoe_area,
            f.clearance,
            f.horsepower,
            f.transmission,
        )
    }
}

/// [`WheelWes`]'s fields as a file gives them, before [`WheelWes::new`] checks them.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct WheelWesFields {
    radius: f64,
    clearance: f64,
    horsepower: f64,
    transmission: Transmission,
    chains: bool,
    deflection: Option<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<WheelWesFields> for WheelWes {
    type Error = VehicleError;

    fn try_from(f: WheelWesFields) -> Result<WheelWes, VehicleError> {
        let tyres = WheelWes::new(
            f.radius,
            f.clearance,
            f.horsepower,
            f.transmission,
            f.chains,
        )?;
        match f.deflection {
            Some(deflection) => tyres.with_deflection(deflection),
            None => Ok(tyres),
        }
    }
}
