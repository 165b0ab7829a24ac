//! The scenario file's keys, declared once: for each key its table, the vehicles it belongs
//! to, what it holds (a number with its input's range and its unit, a whole number, a
//! choice, a flag, text or a table), its label and its doc line. The reader's lists of known
//! keys, the unit converter's tables, [`field_units`](super::field_units), the unit comments
//! of [`scenario_toml`](super::scenario_toml), the every-key test and the calculator's form
//! (through [`scenario_schema`], which `GET /api/schema` serves) are derived from [`KEYS`];
//! the reader reads each number through its [`Field`], which carries the key's name, range
//! and unit.

use serde_json::{Map, Value};

use super::uncertainty::UncertaintyTable;
use super::{Field, Input, Unit};
use bekker_report::inputs::SweepPath;
use bekker_report::{Dimension, ModulusUnit, OperatingInput, UnitSystem};
use bekker_shear::ShearInput;
use bekker_soil::SoilInput;
use bekker_vehicle::VehicleInput;

/// A table of the scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Section {
    /// The file itself.
    Root,
    /// `[soil]`.
    Soil,
    /// `[operating]`.
    Operating,
    /// Each `[[vehicle]]`.
    Vehicle,
    /// A vehicle's `wes` table.
    Wes,
}

impl Section {
    fn name(self) -> &'static str {
        match self {
            Section::Root => "root",
            Section::Soil => "soil",
            Section::Operating => "operating",
            Section::Vehicle => "vehicle",
            Section::Wes => "wes",
        }
    }
}

/// The vehicles a vehicle's or a WES table's key belongs to (every other key: both).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kinds {
    /// Tracks and wheeled vehicles.
    Both,
    /// Track vehicles only.
    Track,
    /// Wheeled vehicles only.
    Wheeled,
}

impl Kinds {
    fn has(self, kind: Kinds) -> bool {
        self == Kinds::Both || kind == Kinds::Both || self == kind
    }

    fn names(self) -> &'static [&'static str] {
        match self {
            Kinds::Both => &["track", "wheeled"],
            Kinds::Track => &["track"],
            Kinds::Wheeled => &["wheeled"],
        }
    }
}

/// What a key holds.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Holds {
    /// A number: its input (and so its range) and its unit.
    Number(Field),
    /// A whole number of at least `min`.
    Whole { min: i64 },
    /// `true` or `false`.
    Flag,
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// A string.
    Text,
    /// A table (or an array of tables).
    Table,
}

/// One key of the scenario file.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Key {
    pub(crate) section: Section,
    pub(crate) kinds: Kinds,
    pub(crate) name: &'static str,
    pub(crate) holds: Holds,
    /// A label for a form: the quantity and its symbol.
    pub(crate) label: &'static str,
    /// One line on what the key means.
    pub(crate) doc: &'static str,
}

const fn number(input: Input, key: &'static str, unit: Unit) -> Field {
    Field { key, input, unit }
}

const fn of(dimension: Dimension) -> Unit {
    Unit::Of(dimension)
}

pub(crate) const COHESION: Field = number(
    Input::Soil(SoilInput::Cohesion),
    "cohesion",
    of(Dimension::Pressure),
);
pub(crate) const FRICTION_ANGLE: Field = number(
    Input::Soil(SoilInput::FrictionAngleDeg),
    "friction_angle_deg",
    of(Dimension::Angle),
);
pub(crate) const KC: Field = number(
    Input::Soil(SoilInput::Kc),
    "kc",
    Unit::Modulus(ModulusUnit::Kc),
);
pub(crate) const KPHI: Field = number(
    Input::Soil(SoilInput::Kphi),
    "kphi",
    Unit::Modulus(ModulusUnit::Kphi),
);
pub(crate) const N: Field = number(Input::Soil(SoilInput::N), "n", of(Dimension::Ratio));
pub(crate) const K1: Field = number(
    Input::Shear(ShearInput::K1),
    "k1",
    of(Dimension::InverseLength),
);
pub(crate) const K2: Field = number(Input::Shear(ShearInput::K2), "k2", of(Dimension::Ratio));
pub(crate) const SHEAR_MODULUS_K: Field = number(
    Input::Soil(SoilInput::ShearModulusK),
    "shear_modulus_k",
    of(Dimension::Length),
);
pub(crate) const UNIT_WEIGHT: Field = number(
    Input::Soil(SoilInput::UnitWeight),
    "unit_weight",
    of(Dimension::UnitWeight),
);
pub(crate) const CONE_DEPTH: Field = number(
    Input::Soil(SoilInput::ConeDepth),
    "cone_depth",
    of(Dimension::Length),
);
pub(crate) const THETA_M_A0: Field = number(
    Input::Soil(SoilInput::ThetaMA0),
    "theta_m_a0",
    of(Dimension::Ratio),
);
pub(crate) const THETA_M_A1: Field = number(
    Input::Soil(SoilInput::ThetaMA1),
    "theta_m_a1",
    of(Dimension::Ratio),
);
pub(crate) const SLIP_SINKAGE_N1: Field = number(
    Input::Soil(SoilInput::SlipSinkageN1),
    "slip_sinkage_n1",
    of(Dimension::Ratio),
);
pub(crate) const SLIP: Field = number(Input::Shear(ShearInput::Slip), "slip", of(Dimension::Ratio));
pub(crate) const OPERATING_X: Field = number(
    Input::Operating(OperatingInput::X),
    "x",
    of(Dimension::Length),
);
pub(crate) const SLOPE: Field = number(
    Input::Operating(OperatingInput::SlopeDeg),
    "slope_deg",
    of(Dimension::Angle),
);
const fn vehicle(input: VehicleInput, key: &'static str, dimension: Dimension) -> Field {
    number(Input::Vehicle(input), key, of(dimension))
}
pub(crate) const WEIGHT: Field = vehicle(VehicleInput::Weight, "weight", Dimension::Force);
pub(crate) const WIDTH: Field = vehicle(VehicleInput::Width, "width", Dimension::Length);
pub(crate) const LENGTH: Field = vehicle(VehicleInput::Length, "length", Dimension::Length);
pub(crate) const GROUSER_HEIGHT: Field = vehicle(
    VehicleInput::GrouserHeight,
    "grouser_height",
    Dimension::Length,
);
pub(crate) const DIAMETER: Field = vehicle(VehicleInput::Diameter, "diameter", Dimension::Length);
pub(crate) const VEHICLE_X: Field = vehicle(VehicleInput::X, "x", Dimension::Length);
pub(crate) const INTERNAL_RESISTANCE: Field = vehicle(
    VehicleInput::InternalResistance,
    "internal_resistance",
    Dimension::Ratio,
);
pub(crate) const SHOE_AREA: Field = vehicle(VehicleInput::ShoeArea, "shoe_area", Dimension::Area);
pub(crate) const CLEARANCE: Field =
    vehicle(VehicleInput::Clearance, "clearance", Dimension::Length);
pub(crate) const HORSEPOWER: Field =
    vehicle(VehicleInput::Horsepower, "horsepower", Dimension::Power);
pub(crate) const RADIUS: Field = vehicle(VehicleInput::Radius, "radius", Dimension::Length);
pub(crate) const DEFLECTION: Field =
    vehicle(VehicleInput::Deflection, "deflection", Dimension::Ratio);

/// Declares the scenario file's tables once: each table's typed struct, which serde reads
/// (`deny_unknown_fields`, every field optional so that the reader words what is missing),
/// and each of its keys in [`KEYS`], with the vehicles it belongs to, what it holds, its label
/// and its doc line; a key whose label differs by vehicle kind has one entry per kind. A
/// field's name is its key's, so the struct and the list cannot disagree.
macro_rules! tables {
    ($(
        $(#[$meta:meta])*
        struct $table:ident in $section:ident {
            $($field:ident: $type:ty => $(($kinds:ident, $holds:expr, $label:expr, $doc:expr))+,)*
        }
    )*) => {
        $(
            $(#[$meta])*
            #[derive(Debug, Default, serde::Deserialize)]
            #[cfg_attr(test, derive(serde::Serialize))]
            #[serde(deny_unknown_fields, default)]
            pub(crate) struct $table {
                $(
                    #[doc = concat!("`", stringify!($field), "`.")]
                    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
                    pub(crate) $field: Option<$type>,
                )*
            }
        )*

        /// Every key of a scenario file, in the order a file lists them (a key with a label
        /// per vehicle kind is listed once per kind).
        pub(crate) const KEYS: &[Key] = &[$($($(Key {
            section: Section::$section,
            kinds: Kinds::$kinds,
            name: stringify!($field),
            holds: $holds,
            label: $label,
            doc: $doc,
        },)+)*)*];

        impl Section {
            /// The section whose typed table is named `table` (`None` for a table of another
            /// type).
            pub(crate) fn of_table(table: &str) -> Option<Section> {
                match table {
                    $(stringify!($table) => Some(Section::$section),)*
                    _ => None,
                }
            }
        }
    };
}

tables! {
    /// The file itself.
    struct FileTable in Root {
        units: String => (Both, Holds::Choice(&["imperial", "si"]), "Units",
            "the file's unit system: imperial (in, lb, psi, deg) or si (m, N, Pa, deg)"),
        soil: SoilTable => (Both, Holds::Table, "Soil",
            "the soil's Bekker and Mohr-Coulomb values"),
        operating: OperatingTable => (Both, Holds::Table, "Operating point",
            "the slip and where the tractive force is read"),
        vehicle: Vehicles => (Both, Holds::Table, "Vehicles", "one table per vehicle"),
        uncertainty: UncertaintyTable => (Both, Holds::Table, "Uncertainty",
            "distributions of inputs for bdtm risk"),
    }

    /// `[soil]`.
    struct SoilTable in Soil {
        catalogue: String => (Both, Holds::Text, "Catalogue",
            "a soil of bdtm soils, whose values stand where the file gives none"),
        cohesion: f64 => (Both, Holds::Number(COHESION), "Cohesion c",
            "the Mohr-Coulomb cohesion (paper eq. 1)"),
        friction_angle_deg: f64 => (Both, Holds::Number(FRICTION_ANGLE), "Friction angle φ",
            "the Mohr-Coulomb angle of internal friction (paper eq. 1)"),
        kc: f64 => (Both, Holds::Number(KC), "Cohesive modulus kc",
            "Bekker's cohesive modulus of deformation (paper eq. 2)"),
        kphi: f64 => (Both, Holds::Number(KPHI), "Frictional modulus kφ",
            "Bekker's frictional modulus of deformation (paper eq. 2)"),
        n: f64 => (Both, Holds::Number(N), "Sinkage exponent n",
            "the exponent of Bekker's pressure-sinkage law (paper eq. 2)"),
        k1: f64 => (Both, Holds::Number(K1), "Slip coefficient K1",
            "the shear curve's first coefficient (paper eq. 5)"),
        k2: f64 => (Both, Holds::Number(K2), "Slip coefficient K2",
            "the shear curve's second coefficient (paper eq. 5)"),
        shear_modulus_k: f64 => (Both, Holds::Number(SHEAR_MODULUS_K), "Janosi's shear modulus K",
            "Janosi and Hanamoto's shear deformation modulus, for the rigid wheel's thrust and Wong and Reece's wheel"),
        unit_weight: f64 => (Both, Holds::Number(UNIT_WEIGHT), "Unit weight γ",
            "the soil's weight per volume, for the bearing capacity and bulldozing"),
        cone_depth: f64 => (Both, Holds::Number(CONE_DEPTH), "Cone index depth z",
            "the depth at which the cone index is read (the spreadsheet's 1 in)"),
        theta_m_a0: f64 => (Both, Holds::Number(THETA_M_A0), "Wong-Reece θm a0",
            "θm/θ1 = a0 + a1 i, where the normal stress peaks under a driven wheel (Wong and Reece)"),
        theta_m_a1: f64 => (Both, Holds::Number(THETA_M_A1), "Wong-Reece θm a1",
            "θm/θ1 = a0 + a1 i (Wong and Reece)"),
        slip_sinkage_n1: f64 => (Both, Holds::Number(SLIP_SINKAGE_N1), "Wong-Reece n1",
            "the slip-sinkage exponent of Wong and Reece's driven wheel"),
    }

    /// `[operating]`.
    struct OperatingTable in Operating {
        slip: f64 => (Both, Holds::Number(SLIP), "Slip i",
            "the slip at which every row is evaluated"),
        x: f64 => (Both, Holds::Number(OPERATING_X), "Evaluation x (behind the front)",
            "the distance behind the front of the contact at which the tractive force is read"),
        slope_deg: f64 => (Both, Holds::Number(SLOPE), "Slope θ",
            "the slope climbed: the soil carries W cos θ and every DP subtracts W sin θ"),
        compaction: String => (Both, Holds::Choice(&["spreadsheet", "per-track"]),
            "Compaction resistance",
            "spreadsheet (eq. 23 as the spreadsheet has it) or per-track (Bekker's sum over the tracks)"),
        vci: String => (Both, Holds::Choice(&["spreadsheet", "nrmm"]), "VCI formulas",
            "spreadsheet (its VCI formulas at every MI) or nrmm (Priddy and Willoughby's, with the tyre deflection factor)"),
        n_gamma: String => (Both, Holds::Choice(&["vesic", "ltv"]), "Bearing factor N_γ",
            "vesic (2 (N_q + 1) tan φ) or ltv (the LTV white paper's)"),
        bulldozing: bool => (Both, Holds::Flag, "Count bulldozing resistance",
            "subtract the bulldozing resistance from every DP"),
        bearing_capacity: bool => (Both, Holds::Flag, "Report bearing capacity",
            "add Terzaghi's bearing capacity rows"),
    }

    /// Each `[[vehicle]]`: the keys of both kinds, those of the other kind refused as the
    /// file is read (the tree's adapter knows the table's kind).
    struct VehicleTable in Vehicle {
        name: String => (Both, Holds::Text, "Name", "the vehicle's name, unique in the file"),
        kind: String => (Both, Holds::Choice(&["track", "wheeled"]), "Kind", "track or wheeled"),
        weight: f64 => (Both, Holds::Number(WEIGHT), "Weight W", "the vehicle's weight"),
        width: f64 => (Track, Holds::Number(WIDTH), "Track width b", "the width of one track")
            (Wheeled, Holds::Number(WIDTH), "Tyre print width b", "the width of one tyre's print"),
        length: f64 => (Track, Holds::Number(LENGTH), "Contact length l",
                "the contact length of one track")
            (Wheeled, Holds::Number(LENGTH), "Print length of one tyre",
                "the print length of one tyre"),
        count: f64 => (Track, Holds::Whole { min: 1 }, "Tracks N",
            "the number of tracks (2 by default)"),
        axles: f64 => (Wheeled, Holds::Whole { min: 1 }, "Axles",
            "the number of axles, two tyres each"),
        grouser_height: f64 => (Track, Holds::Number(GROUSER_HEIGHT), "Grouser height h",
                "the grousers' height, for the grouser thrust")
            (Wheeled, Holds::Number(GROUSER_HEIGHT), "Tread height h",
                "the tread's height, for the grouser thrust"),
        x: f64 => (Both, Holds::Number(VEHICLE_X), "Evaluation x (own)",
            "this vehicle's own x, instead of the operating point's"),
        diameter: f64 => (Wheeled, Holds::Number(DIAMETER), "Rigid wheel diameter D",
            "the wheel's diameter, for Bekker's rigid wheel and Wong and Reece's"),
        internal_resistance: f64 => (Both, Holds::Number(INTERNAL_RESISTANCE),
            "Internal resistance (fraction of W)",
            "the running gear's own resistance, a fraction of the weight"),
        wes: WesTable => (Both, Holds::Table, "WES data (cone index, VCI)",
            "the WES data for the cone-index rows"),
    }

    /// A vehicle's `wes` table, read with its vehicle's kind.
    struct WesTable in Wes {
        bogies: f64 => (Track, Holds::Whole { min: 0 }, "Bogies in contact",
            "the bogies in contact with the ground"),
        shoe_area: f64 => (Track, Holds::Number(SHOE_AREA), "Shoe area",
            "the area of one track shoe"),
        radius: f64 => (Wheeled, Holds::Number(RADIUS), "Tyre outside radius",
            "the tyre's outside radius"),
        clearance: f64 => (Both, Holds::Number(CLEARANCE), "Clearance", "the ground clearance"),
        horsepower: f64 => (Both, Holds::Number(HORSEPOWER), "Engine power", "the engine's power"),
        transmission: String => (Both, Holds::Choice(&["automatic", "manual"]), "Transmission",
            "automatic or manual"),
        chains: bool => (Wheeled, Holds::Flag, "Tyre chains", "whether the tyres wear chains"),
        deflection: f64 => (Wheeled, Holds::Number(DEFLECTION),
            "Tyre deflection (fraction, NRMM VCI)",
            "the tyre's deflection, a fraction of its section height (vci = nrmm only)"),
    }
}

/// The `[[vehicle]]` tables of a file.
#[derive(Debug)]
#[cfg_attr(test, derive(serde::Serialize))]
pub(crate) struct Vehicles(pub(crate) Vec<VehicleTable>);

impl<'de> serde::Deserialize<'de> for Vehicles {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vehicles, D::Error> {
        deserializer.deserialize_seq(VehiclesVisitor)
    }
}

/// Reads the `[[vehicle]]` tables; its expectation is the message for another value.
struct VehiclesVisitor;

impl<'de> serde::de::Visitor<'de> for VehiclesVisitor {
    type Value = Vehicles;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of [[vehicle]] tables")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vehicles, A::Error> {
        let mut vehicles = Vec::with_capacity(seq.size_hint().unwrap_or(0));
        while let Some(vehicle) = seq.next_element()? {
            vehicles.push(vehicle);
        }
        Ok(Vehicles(vehicles))
    }
}

/// Keys that belong to another table or vehicle kind, with the advice a refusal of them gives
/// (`phi` in `[soil]`: use `friction_angle_deg`).
const ADVICE: &[(Section, Kinds, &str, &str)] = &[
    (Section::Soil, Kinds::Both, "phi", "friction_angle_deg"),
    (Section::Soil, Kinds::Both, "c", "cohesion"),
    (
        Section::Vehicle,
        Kinds::Track,
        "axles",
        "count (a track vehicle has tracks, not axles)",
    ),
    (
        Section::Vehicle,
        Kinds::Track,
        "diameter",
        "a wheeled vehicle for rigid wheels (a track has no diameter)",
    ),
    (
        Section::Vehicle,
        Kinds::Wheeled,
        "count",
        "axles (a wheeled vehicle has 2 tyres per axle)",
    ),
    (
        Section::Wes,
        Kinds::Track,
        "radius",
        "shoe_area (radius is for wheels)",
    ),
    (
        Section::Wes,
        Kinds::Wheeled,
        "bogies",
        "radius (bogies are for tracks)",
    ),
];

/// The advice for the keys of other tables found in `section` of a vehicle of `kinds`.
pub(crate) fn advice(section: Section, kinds: Kinds) -> Vec<(&'static str, &'static str)> {
    ADVICE
        .iter()
        .filter(|(s, k, _, _)| *s == section && (*k == Kinds::Both || *k == kinds))
        .map(|&(_, _, key, advice)| (key, advice))
        .collect()
}

/// The keys of `section` for vehicles of `kinds`, each once, in the file's order.
pub(crate) fn keys(section: Section, kinds: Kinds) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for key in KEYS
        .iter()
        .filter(|k| k.section == section && k.kinds.has(kinds))
    {
        if !names.contains(&key.name) {
            names.push(key.name);
        }
    }
    names
}

/// The unit of each number key of `section` (a whole number's is the ratio), each once.
pub(crate) fn units(section: Section) -> Vec<(&'static str, Unit)> {
    let mut units: Vec<(&'static str, Unit)> = Vec::new();
    for key in KEYS.iter().filter(|k| k.section == section) {
        let unit = match key.holds {
            Holds::Number(field) => field.unit,
            Holds::Whole { .. } => Unit::Of(Dimension::Ratio),
            _ => continue,
        };
        if !units.iter().any(|(name, _)| *name == key.name) {
            units.push((key.name, unit));
        }
    }
    units
}

/// Every key of a scenario file for a front end that builds its form from them, with the
/// units of `system`: a list of `{"table", "name", "kinds", "holds", "label", "doc"}` and,
/// as a key holds them, `"unit"` (`-` for a pure number), `"allowed"` (the range in the
/// file's units), `"min"` (a whole number's least), `"choices"`, and `"uncertain"` for the
/// soil values that may carry an `[uncertainty]` entry (a PATH of `bdtm sweep`) with the
/// spread usual for it (`"cv"` for the positive moduli and slip coefficients, `"sd"` else).
///
/// ```
/// use bekker_files::scenario_schema;
/// use bekker_report::UnitSystem;
/// let schema = scenario_schema(UnitSystem::Si);
/// let kphi = schema.as_array().unwrap().iter().find(|k| k["name"] == "kphi").unwrap();
/// assert_eq!(kphi["table"], "soil");
/// assert_eq!(kphi["unit"], "N/m^(n+2)");
/// assert_eq!(kphi["uncertain"], "cv");
/// ```
pub fn scenario_schema(system: UnitSystem) -> Value {
    Value::Array(KEYS.iter().map(|key| describe(key, system)).collect())
}

fn describe(key: &Key, system: UnitSystem) -> Value {
    let mut entry = Map::new();
    let mut put = |name: &str, value: Value| {
        entry.insert(name.to_owned(), value);
    };
    put("table", key.section.name().into());
    put("name", key.name.into());
    put("kinds", key.kinds.names().to_vec().into());
    put("label", key.label.into());
    put("doc", key.doc.into());
    let holds = match key.holds {
        Holds::Number(field) => {
            put("unit", unit_label(field.unit, system).into());
            put("allowed", field.input.allowed().into());
            "number"
        }
        Holds::Whole { min } => {
            put("unit", "-".into());
            put("min", min.into());
            "whole"
        }
        Holds::Flag => "flag",
        Holds::Choice(choices) => {
            put("choices", choices.to_vec().into());
            "choice"
        }
        Holds::Text => "text",
        Holds::Table => "table",
    };
    put("holds", holds.into());
    if key.section == Section::Soil
        && matches!(key.holds, Holds::Number(_))
        && SweepPath::parse(&format!("soil.{}", key.name)).is_ok()
    {
        let lognormal = matches!(key.name, "kc" | "kphi" | "k1" | "k2");
        put("uncertain", if lognormal { "cv" } else { "sd" }.into());
    }
    Value::Object(entry)
}

/// A unit as a form labels it: `-` for a pure number.
pub(crate) fn unit_label(unit: Unit, system: UnitSystem) -> &'static str {
    match unit {
        Unit::Of(Dimension::Ratio) => "-",
        unit => unit.label(system),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lists the reader checks keys against are those the reader had before the schema
    /// (written out here as the file format documents them in README's "Scenario files").
    #[test]
    fn the_derived_key_lists_are_the_formats() {
        assert_eq!(
            keys(Section::Vehicle, Kinds::Track),
            [
                "name",
                "kind",
                "weight",
                "width",
                "length",
                "count",
                "grouser_height",
                "x",
                "internal_resistance",
                "wes"
            ]
        );
        assert_eq!(
            keys(Section::Vehicle, Kinds::Wheeled),
            [
                "name",
                "kind",
                "weight",
                "width",
                "length",
                "axles",
                "grouser_height",
                "x",
                "diameter",
                "internal_resistance",
                "wes"
            ]
        );
        assert_eq!(
            keys(Section::Wes, Kinds::Track),
            [
                "bogies",
                "shoe_area",
                "clearance",
                "horsepower",
                "transmission"
            ]
        );
        assert_eq!(
            keys(Section::Wes, Kinds::Wheeled),
            [
                "radius",
                "clearance",
                "horsepower",
                "transmission",
                "chains",
                "deflection"
            ]
        );
        assert_eq!(
            keys(Section::Root, Kinds::Both),
            ["units", "soil", "operating", "vehicle", "uncertainty"]
        );
    }

    /// Each key is declared once per table and kind, and every soil value `bdtm risk` may
    /// vary is marked uncertain.
    #[test]
    fn each_key_is_declared_once_and_the_uncertain_ones_are_the_paths() {
        for (i, a) in KEYS.iter().enumerate() {
            for b in &KEYS[..i] {
                let clash = a.section == b.section && a.name == b.name && a.kinds.has(b.kinds);
                assert!(!clash, "{} declared twice", a.name);
            }
        }
        let schema = scenario_schema(UnitSystem::Imperial);
        let uncertain: Vec<&str> = schema
            .as_array()
            .into_iter()
            .flatten()
            .filter(|k| k.get("uncertain").is_some())
            .filter_map(|k| k["name"].as_str())
            .collect();
        assert_eq!(
            uncertain,
            [
                "cohesion",
                "friction_angle_deg",
                "kc",
                "kphi",
                "n",
                "k1",
                "k2",
                "theta_m_a0",
                "theta_m_a1",
                "slip_sinkage_n1"
            ]
        );
    }
}
