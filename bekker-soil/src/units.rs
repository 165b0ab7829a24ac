//! Conversions between the paper's imperial units (the internal system) and SI.
//!
//! Bekker's moduli have dimensions that depend on n: kc is in force/length^(n+1) and kφ in
//! force/length^(n+2), so their conversion factor depends on n too.

/// Metres in one inch (exact).
pub const METRES_PER_INCH: f64 = 0.0254;
/// Newtons in one pound-force.
pub const NEWTONS_PER_POUND: f64 = 4.4482216152605;
/// Pascals in one psi (one pound-force per square inch).
pub const PASCALS_PER_PSI: f64 = 6894.757293168361;

/// Converts kc from N/m^(n+1) to lb/in^(n+1).
///
/// ```
/// use bekker_soil::units::{kc_from_si, kc_to_si};
/// // LLL dry sand, kc = 0.1 lb/in^2.1 (Wong lists 0.99 kN/m^2.1).
/// assert!((kc_to_si(0.1, 1.1) / 1e3 - 0.995).abs() < 1e-3);
/// assert!((kc_from_si(kc_to_si(0.1, 1.1), 1.1) - 0.1).abs() < 1e-15);
/// ```
pub fn kc_from_si(kc: f64, n: f64) -> f64 {
    kc * METRES_PER_INCH.powf(n + 1.0) / NEWTONS_PER_POUND
}

/// Converts kc from lb/in^(n+1) to N/m^(n+1).
pub fn kc_to_si(kc: f64, n: f64) -> f64 {
    kc * NEWTONS_PER_POUND / METRES_PER_INCH.powf(n + 1.0)
}

/// Converts kφ from N/m^(n+2) to lb/in^(n+2).
///
/// ```
/// use bekker_soil::units::kphi_to_si;
/// // LLL dry sand, kφ = 3.9 lb/in^3.1 (Wong lists 1528.43 kN/m^3.1).
/// assert!((kphi_to_si(3.9, 1.1) / 1e3 - 1528.43).abs() < 0.1);
/// ```
pub fn kphi_from_si(kphi: f64, n: f64) -> f64 {
    kphi * METRES_PER_INCH.powf(n + 2.0) / NEWTONS_PER_POUND
}

/// Converts kφ from lb/in^(n+2) to N/m^(n+2).
pub fn kphi_to_si(kphi: f64, n: f64) -> f64 {
    kphi * NEWTONS_PER_POUND / METRES_PER_INCH.powf(n + 2.0)
}
