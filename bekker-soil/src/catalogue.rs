//! A catalogue of measured soils: Bekker values as tabulated by Wong.

use crate::soil::SoilParams;
use crate::units::{METRES_PER_INCH, PASCALS_PER_PSI, kc_from_si, kphi_from_si};

/// The unit system in which a catalogue entry's numbers were published.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NativeUnits {
    /// kc in lb/in^(n+1), kφ in lb/in^(n+2), c in psi.
    Imperial,
    /// kc in kN/m^(n+1), kφ in kN/m^(n+2), c in kPa, K in cm.
    Si,
}

/// One measured soil, with its numbers as published.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatalogueEntry {
    /// The name a scenario file uses, for example `dry-sand-lll`.
    pub name: &'static str,
    /// A description of the soil.
    pub description: &'static str,
    /// The exponent of deformation n.
    pub n: f64,
    /// kc, in the native unit (lb/in^(n+1) or kN/m^(n+1)).
    pub kc: f64,
    /// kφ, in the native unit (lb/in^(n+2) or kN/m^(n+2)).
    pub kphi: f64,
    /// Cohesion c, in the native unit (psi or kPa).
    pub cohesion: f64,
    /// Angle of internal friction φ, degrees.
    pub friction_angle_deg: f64,
    /// Janosi's shear modulus K where published, in the native length unit (in or cm).
    pub shear_modulus_k: Option<f64>,
    /// The system the numbers above are in.
    pub native: NativeUnits,
    /// Where the numbers come from.
    pub source: &'static str,
}

/// The slippage coefficient K1 (1/in) of the paper's spreadsheet, used for catalogue soils,
/// whose tables give no K1.
pub const PAPER_K1: f64 = 0.3;
/// The slippage coefficient K2 of the paper's spreadsheet, used for catalogue soils.
pub const PAPER_K2: f64 = 2.0;
/// The cone-index depth z (in) of the paper's spreadsheet.
pub const PAPER_CONE_DEPTH: f64 = 1.0;

const WONG: &str = "Wong, Theory of Ground Vehicles, table of Bekker soil values (Bekker; Land Locomotion Laboratory)";

/// The catalogue: Bekker values as tabulated by Wong, *Theory of Ground Vehicles*, with each
/// entry's source.
pub const CATALOGUE: [CatalogueEntry; 6] = [
    CatalogueEntry {
        name: "dry-sand-lll",
        description: "dry sand (Land Locomotion Lab)",
        n: 1.1,
        kc: 0.1,
        kphi: 3.9,
        cohesion: 0.15,
        friction_angle_deg: 28.0,
        shear_modulus_k: None,
        native: NativeUnits::Imperial,
        source: WONG,
    },
    CatalogueEntry {
        name: "sandy-loam-lll",
        description: "sandy loam, 15% moisture (Land Locomotion Lab)",
        n: 0.7,
        kc: 2.3,
        kphi: 16.8,
        cohesion: 0.25,
        friction_angle_deg: 29.0,
        shear_modulus_k: None,
        native: NativeUnits::Imperial,
        source: WONG,
    },
    CatalogueEntry {
        name: "clayey-soil-thailand",
        description: "clayey soil, Thailand, 38% moisture",
        n: 0.5,
        kc: 12.0,
        kphi: 16.0,
        cohesion: 0.6,
        friction_angle_deg: 13.0,
        shear_modulus_k: None,
        native: NativeUnits::Imperial,
        source: WONG,
    },
    CatalogueEntry {
        name: "sandy-loam-michigan",
        description: "sandy loam, Michigan, 11% moisture",
        n: 0.9,
        kc: 11.0,
        kphi: 6.0,
        cohesion: 0.7,
        friction_angle_deg: 20.0,
        shear_modulus_k: None,
        native: NativeUnits::Imperial,
        source: WONG,
    },
    CatalogueEntry {
        name: "snow-us",
        description: "snow (U.S.)",
        n: 1.6,
        kc: 0.07,
        kphi: 0.08,
        cohesion: 0.15,
        friction_angle_deg: 19.7,
        shear_modulus_k: None,
        native: NativeUnits::Imperial,
        source: WONG,
    },
    CatalogueEntry {
        name: "lete-sand",
        description: "LETE sand",
        n: 0.79,
        kc: 102.0,
        kphi: 5301.0,
        cohesion: 1.3,
        friction_angle_deg: 31.1,
        shear_modulus_k: Some(1.2),
        native: NativeUnits::Si,
        source: "Wong, Theory of Ground Vehicles (SI table; Wong's measurements of LETE sand)",
    },
];

impl CatalogueEntry {
    /// The entry by name.
    pub fn find(name: &str) -> Option<&'static CatalogueEntry> {
        CATALOGUE.iter().find(|entry| entry.name == name)
    }

    /// The entry's values in the internal system (in, lb, psi), with the paper's K1, K2 and
    /// cone depth, no unit weight, and Janosi's K where published.
    pub fn params(&self) -> SoilParams {
        let (kc, kphi, cohesion, k) = match self.native {
            NativeUnits::Imperial => (self.kc, self.kphi, self.cohesion, self.shear_modulus_k),
            NativeUnits::Si => (
                kc_from_si(self.kc * 1e3, self.n),
                kphi_from_si(self.kphi * 1e3, self.n),
                self.cohesion * 1e3 / PASCALS_PER_PSI,
                self.shear_modulus_k.map(|cm| cm / 100.0 / METRES_PER_INCH),
            ),
        };
        SoilParams {
            cohesion,
            friction_angle_deg: self.friction_angle_deg,
            kc,
            kphi,
            n: self.n,
            k1: PAPER_K1,
            k2: PAPER_K2,
            shear_modulus_k: k,
            unit_weight: None,
            cone_depth: PAPER_CONE_DEPTH,
        }
    }

    /// The units of kc, kφ, c and K as published, for display.
    pub fn native_units(&self) -> [&'static str; 4] {
        match self.native {
            NativeUnits::Imperial => ["lb/in^(n+1)", "lb/in^(n+2)", "psi", "in"],
            NativeUnits::Si => ["kN/m^(n+1)", "kN/m^(n+2)", "kPa", "cm"],
        }
    }
}
