//! The loaded contact patch as the soil sees it.

use crate::error::{SoilError, check_min, finite};

/// N identical rectangular prints of width b and length l carrying a total weight W.
///
/// For a tracked vehicle a print is one track; for a wheeled vehicle BDTM reads one side of
/// the vehicle as one "track" whose length is the sum of that side's tyre prints. Widths and
/// lengths are in inches (finite, > 0), the weight in pounds-force (finite, > 0), N ≥ 1.
///
/// ```
/// use bekker_soil::Contact;
/// let track = Contact::new(3.0, 25.0, 2, 900.0)?;
/// assert_eq!(track.area(), 150.0);
/// assert_eq!(track.pressure(), 6.0);
/// # Ok::<(), bekker_soil::SoilError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    width: f64,
    length: f64,
    count: u32,
    weight: f64,
    area: f64,
}

impl Contact {
    /// Validates a contact patch (ranges in the type's documentation).
    pub fn new(width: f64, length: f64, count: u32, weight: f64) -> Result<Contact, SoilError> {
        let width = check_min("width", width, 0.0, true, "(0, inf)", "in")?;
        let length = check_min("length", length, 0.0, true, "(0, inf)", "in")?;
        if count == 0 {
            return Err(SoilError::OutOfRange {
                field: "count",
                value: 0.0,
                allowed: "a whole number >= 1",
                unit: "",
            });
        }
        let weight = check_min("weight", weight, 0.0, true, "(0, inf)", "lb")?;
        let area = finite("contact_area", f64::from(count) * width * length)?;
        finite("ground_pressure", weight / area)?;
        Ok(Contact {
            width,
            length,
            count,
            weight,
            area,
        })
    }

    /// The width b of one print, in inches.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The length l of one print, in inches.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The number N of prints.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The total weight W, in pounds-force.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// The total contact area A = N·b·l, in square inches.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The mean ground pressure p = W/A, in psi.
    pub fn pressure(&self) -> f64 {
        self.weight / self.area
    }

    /// The same patch carrying another total weight (finite, > 0, lb).
    pub fn with_weight(&self, weight: f64) -> Result<Contact, SoilError> {
        Contact::new(self.width, self.length, self.count, weight)
    }
}
