//! The output rows of BDTM: their JSON keys, spreadsheet labels, units and sections.

use super::units::{Dimension, UnitSystem};

/// One output row of the BDTM spreadsheet, per vehicle, or a row beyond it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Row {
    /// A = N·b·l, in².
    ContactArea,
    /// A·c (eq. 19), lb.
    ThrustCohesion,
    /// W·tan φ (eq. 19), lb.
    ThrustFriction,
    /// A·c + W·tan φ (eq. 19, "Avg Soil"), lb.
    ThrustTotal,
    /// p = W/A, psi.
    GroundPressure,
    /// τmax = c + p·tan φ (eq. 8), psi.
    SoilStrength,
    /// τ(i·x) (eq. 10, 16), psi.
    TractiveForce,
    /// (1/l)·∫₀ˡ τ(i·x) dx (eq. 18), psi.
    TractiveEffort,
    /// z = (p/(kc/b + kφ))^(1/n) (eq. 22), in.
    Sinkage,
    /// Rc, the spreadsheet form of eq. 23, lb.
    CompactionResistance,
    /// DP = thrust_total − Rc, lb.
    DrawbarPull,
    /// DP/W.
    DpPerWeight,
    /// H_g − Rc with H_g of eq. 24, lb.
    DrawbarPullGrouser,
    /// (H_g − Rc)/W.
    DpGrouserPerWeight,
    /// τ(i·x)·A − Rc, lb.
    DrawbarPullTractive,
    /// (τ(i·x)·A − Rc)/W.
    DpTractivePerWeight,
    /// CI (eq. 25), psi.
    ConeIndex,
    /// WES mobility index MI (eq. 20, 21).
    MobilityIndex,
    /// VCI1, psi.
    Vci1,
    /// VCI50, psi.
    Vci50,
    /// CI − VCI1, psi.
    CiMinusVci1,
    /// CI − VCI50, psi.
    CiMinusVci50,
    /// Grade resistance W·sin θ on the operating slope, lb.
    GradeResistance,
    /// The running gear's internal (rolling) resistance, a given fraction of W, lb: every
    /// drawbar pull subtracts it.
    InternalResistance,
    /// Gradeability: the largest slope with drawbar pull ≥ 0, the soil carrying W·cos θ, deg.
    MaxSlopeDeg,
    /// Janosi-Hanamoto thrust, lb.
    ThrustJanosi,
    /// Janosi-Hanamoto thrust − Rc (− grade resistance), lb.
    DrawbarPullJanosi,
    /// The slip at which tractive effort × A − Rc is largest.
    OptimumSlip,
    /// The largest tractive effort × A − Rc (− grade resistance) over slip, lb.
    DrawbarPullEffortMax,
    /// Terzaghi's bearing capacity of a strip footing of the print's width at its sinkage,
    /// psi.
    BearingCapacity,
    /// Bekker's rigid-wheel sinkage of one wheel carrying W/(2·axles), in.
    WheelSinkage,
    /// The rigid wheel's contact arc length, in.
    WheelContactLength,
    /// The rigid-wheel compaction resistance of all wheels, lb.
    WheelCompactionResistance,
    /// The bulldozing resistance of the leading axle's two wheels, lb.
    WheelBulldozingResistance,
    /// Thrust on the arc contact area minus the rigid-wheel resistances, lb.
    DrawbarPullRigidWheel,
    /// Janosi-Hanamoto thrust of every rigid wheel over its own contact arc, lb.
    WheelThrustJanosi,
    /// The rigid wheels' Janosi thrust minus the rigid-wheel resistances, lb.
    DrawbarPullRigidWheelJanosi,
    /// Wong and Reece's entry angle θ1 of a driven rigid wheel, deg.
    WrEntryAngleDeg,
    /// Wong and Reece's sinkage r·(1 − cos θ1), in.
    WrSinkage,
    /// Wong and Reece's drawbar pull of all wheels (less grade and internal resistance), lb.
    WrDrawbarPull,
    /// Wong and Reece's drawbar pull over the weight.
    WrDpPerWeight,
    /// Wong and Reece's driving torque of one wheel, lb·in.
    WrTorque,
    /// Wong and Reece's tractive efficiency DP_w·(1 − i)·r/T of one wheel.
    WrTractiveEfficiency,
}

/// A group of rows as the spreadsheet lays them out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// The contact area (an input row of the spreadsheet).
    Contact,
    /// "Soil Thrust H (lb)".
    SoilThrust,
    /// "Strength & Pressure".
    StrengthPressure,
    /// "Sinkage".
    Sinkage,
    /// "Resistance".
    Resistance,
    /// "Drawbar-Pull".
    DrawbarPull,
    /// "RCI Conversion".
    RciConversion,
    /// Rows beyond the spreadsheet (Janosi, slopes, optimum slip, bearing capacity, rigid
    /// wheels by Bekker and by Wong and Reece).
    Beyond,
}

impl Section {
    /// The section's heading as the spreadsheet prints it.
    pub fn title(self) -> &'static str {
        match self {
            Section::Contact => "Contact",
            Section::SoilThrust => "Soil Thrust H",
            Section::StrengthPressure => "Strength & Pressure",
            Section::Sinkage => "Sinkage",
            Section::Resistance => "Resistance",
            Section::DrawbarPull => "Drawbar-Pull",
            Section::RciConversion => "RCI Conversion (WES, imperial units)",
            Section::Beyond => "Beyond the spreadsheet",
        }
    }
}

impl Row {
    /// The rows of the 1999 spreadsheet, in its order.
    pub const SPREADSHEET: [Row; 22] = [
        Row::ContactArea,
        Row::ThrustCohesion,
        Row::ThrustFriction,
        Row::ThrustTotal,
        Row::GroundPressure,
        Row::SoilStrength,
        Row::TractiveForce,
        Row::TractiveEffort,
        Row::Sinkage,
        Row::CompactionResistance,
        Row::DrawbarPull,
        Row::DpPerWeight,
        Row::DrawbarPullGrouser,
        Row::DpGrouserPerWeight,
        Row::DrawbarPullTractive,
        Row::DpTractivePerWeight,
        Row::ConeIndex,
        Row::MobilityIndex,
        Row::Vci1,
        Row::Vci50,
        Row::CiMinusVci1,
        Row::CiMinusVci50,
    ];

    /// The rows beyond the spreadsheet: slopes, internal resistance, Janosi's thrust, the
    /// optimum slip, the bearing capacity, Bekker's rigid wheel and Wong and Reece's driven
    /// rigid wheel.
    pub const BEYOND: [Row; 21] = [
        Row::GradeResistance,
        Row::InternalResistance,
        Row::MaxSlopeDeg,
        Row::ThrustJanosi,
        Row::DrawbarPullJanosi,
        Row::OptimumSlip,
        Row::DrawbarPullEffortMax,
        Row::BearingCapacity,
        Row::WheelSinkage,
        Row::WheelContactLength,
        Row::WheelCompactionResistance,
        Row::WheelBulldozingResistance,
        Row::DrawbarPullRigidWheel,
        Row::WheelThrustJanosi,
        Row::DrawbarPullRigidWheelJanosi,
        Row::WrEntryAngleDeg,
        Row::WrSinkage,
        Row::WrDrawbarPull,
        Row::WrDpPerWeight,
        Row::WrTorque,
        Row::WrTractiveEfficiency,
    ];

    /// How many rows there are.
    pub const COUNT: usize = 43;

    /// Every row: the spreadsheet's, then those beyond it.
    pub const ALL: [Row; Row::COUNT] = {
        let mut all = [Row::ContactArea; Row::COUNT];
        let mut i = 0;
        while i < Row::COUNT {
            all[i] = if i < 22 {
                Row::SPREADSHEET[i]
            } else {
                Row::BEYOND[i - 22]
            };
            i += 1;
        }
        all
    };

    /// Whether the row is found iteratively (gradeability, optimum slip, Wong and Reece's
    /// wheel), not in closed form.
    pub const fn is_iterative(self) -> bool {
        matches!(
            self,
            Row::MaxSlopeDeg
                | Row::OptimumSlip
                | Row::DrawbarPullEffortMax
                | Row::WrEntryAngleDeg
                | Row::WrSinkage
                | Row::WrDrawbarPull
                | Row::WrDpPerWeight
                | Row::WrTorque
                | Row::WrTractiveEfficiency
        )
    }

    /// Whether the 1999 spreadsheet has this row.
    pub fn in_spreadsheet(self) -> bool {
        self.section() != Section::Beyond
    }

    /// The row's position in [`Row::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The row's key in JSON and CSV output (`drawbar_pull`, `dp_per_weight`, …).
    pub fn key(self) -> &'static str {
        self.meta().0
    }

    /// The label the spreadsheet prints.
    pub fn label(self) -> &'static str {
        self.meta().1
    }

    /// The unit in the internal system (inches, pounds-force, psi); `-` for a pure number.
    pub fn unit(self) -> &'static str {
        self.dimension().unit(UnitSystem::Imperial)
    }

    /// The unit in `system`. WES rows stay in psi whatever the system.
    pub fn unit_in(self, system: UnitSystem) -> &'static str {
        self.dimension().unit(system)
    }

    /// The physical dimension of the row.
    pub fn dimension(self) -> Dimension {
        self.meta().2
    }

    /// The spreadsheet section the row belongs to.
    pub fn section(self) -> Section {
        self.meta().3
    }

    /// Whether the row needs the vehicle's WES data.
    pub fn needs_wes(self) -> bool {
        matches!(
            self,
            Row::MobilityIndex | Row::Vci1 | Row::Vci50 | Row::CiMinusVci1 | Row::CiMinusVci50
        )
    }

    /// The row whose JSON key is `key`.
    pub fn from_key(key: &str) -> Option<Row> {
        Row::ALL.into_iter().find(|row| row.key() == key)
    }

    fn meta(self) -> (&'static str, &'static str, Dimension, Section) {
        use Dimension::{Angle, Area, ConeIndex as Ci, Force, Length, Pressure, Ratio, Torque};
        use Section as S;
        match self {
            Row::ContactArea => ("contact_area", "Area", Area, S::Contact),
            Row::ThrustCohesion => ("thrust_cohesion", "Cohesion", Force, S::SoilThrust),
            Row::ThrustFriction => ("thrust_friction", "Friction", Force, S::SoilThrust),
            Row::ThrustTotal => ("thrust_total", "Avg Soil", Force, S::SoilThrust),
            Row::GroundPressure => (
                "ground_pressure",
                "Ground Pressure",
                Pressure,
                S::StrengthPressure,
            ),
            Row::SoilStrength => (
                "soil_strength",
                "Soil Strength",
                Pressure,
                S::StrengthPressure,
            ),
            Row::TractiveForce => (
                "tractive_force",
                "Tractive Force",
                Pressure,
                S::StrengthPressure,
            ),
            Row::TractiveEffort => (
                "tractive_effort",
                "Tractive effort",
                Pressure,
                S::StrengthPressure,
            ),
            Row::Sinkage => ("sinkage", "Veh Sinkage", Length, S::Sinkage),
            Row::CompactionResistance => {
                ("compaction_resistance", "Compaction", Force, S::Resistance)
            }
            Row::DrawbarPull => ("drawbar_pull", "DP", Force, S::DrawbarPull),
            Row::DpPerWeight => ("dp_per_weight", "DP/Weight", Ratio, S::DrawbarPull),
            Row::DrawbarPullGrouser => (
                "drawbar_pull_grouser",
                "(+)Grouser/Tread",
                Force,
                S::DrawbarPull,
            ),
            Row::DpGrouserPerWeight => (
                "dp_grouser_per_weight",
                "DP + g/t / Weight",
                Ratio,
                S::DrawbarPull,
            ),
            Row::DrawbarPullTractive => (
                "drawbar_pull_tractive",
                "DP from Tractive",
                Force,
                S::DrawbarPull,
            ),
            Row::DpTractivePerWeight => (
                "dp_tractive_per_weight",
                "DP/Weight (tractive)",
                Ratio,
                S::DrawbarPull,
            ),
            Row::ConeIndex => ("cone_index", "CI", Ci, S::RciConversion),
            Row::MobilityIndex => ("mobility_index", "MI", Ratio, S::RciConversion),
            Row::Vci1 => ("vci_1", "VCI (1)", Ci, S::RciConversion),
            Row::Vci50 => ("vci_50", "VCI (50)", Ci, S::RciConversion),
            Row::CiMinusVci1 => ("ci_minus_vci_1", "CI-VCI(1)", Ci, S::RciConversion),
            Row::CiMinusVci50 => ("ci_minus_vci_50", "CI-VCI(50)", Ci, S::RciConversion),
            Row::GradeResistance => ("grade_resistance", "Grade resistance", Force, S::Beyond),
            Row::InternalResistance => (
                "internal_resistance",
                "Internal resistance",
                Force,
                S::Beyond,
            ),
            Row::MaxSlopeDeg => (
                "max_slope_deg",
                "Gradeability (DP >= 0)",
                Dimension::Angle,
                S::Beyond,
            ),
            Row::ThrustJanosi => ("thrust_janosi", "Janosi thrust", Force, S::Beyond),
            Row::DrawbarPullJanosi => (
                "drawbar_pull_janosi",
                "DP from Janosi thrust",
                Force,
                S::Beyond,
            ),
            Row::OptimumSlip => ("optimum_slip", "Optimum slip (effort)", Ratio, S::Beyond),
            Row::DrawbarPullEffortMax => (
                "drawbar_pull_effort_max",
                "DP at optimum (effort)",
                Force,
                S::Beyond,
            ),
            Row::BearingCapacity => ("bearing_capacity", "Bearing capacity", Pressure, S::Beyond),
            Row::WheelSinkage => ("wheel_sinkage", "Rigid wheel sinkage", Length, S::Beyond),
            Row::WheelContactLength => (
                "wheel_contact_length",
                "Rigid wheel contact arc",
                Length,
                S::Beyond,
            ),
            Row::WheelCompactionResistance => (
                "wheel_compaction_resistance",
                "Rigid wheel compaction",
                Force,
                S::Beyond,
            ),
            Row::WheelBulldozingResistance => (
                "wheel_bulldozing_resistance",
                "Bulldozing (front axle)",
                Force,
                S::Beyond,
            ),
            Row::DrawbarPullRigidWheel => (
                "drawbar_pull_rigid_wheel",
                "DP of rigid wheels",
                Force,
                S::Beyond,
            ),
            Row::WheelThrustJanosi => (
                "wheel_thrust_janosi",
                "Janosi thrust (arcs)",
                Force,
                S::Beyond,
            ),
            Row::DrawbarPullRigidWheelJanosi => (
                "drawbar_pull_rigid_wheel_janosi",
                "DP rigid wheels (Janosi)",
                Force,
                S::Beyond,
            ),
            Row::WrEntryAngleDeg => (
                "wr_entry_angle_deg",
                "Wong-Reece entry angle",
                Angle,
                S::Beyond,
            ),
            Row::WrSinkage => ("wr_sinkage", "Wong-Reece sinkage", Length, S::Beyond),
            Row::WrDrawbarPull => ("wr_drawbar_pull", "Wong-Reece DP", Force, S::Beyond),
            Row::WrDpPerWeight => ("wr_dp_per_weight", "Wong-Reece DP/W", Ratio, S::Beyond),
            Row::WrTorque => ("wr_torque", "Wong-Reece torque/wheel", Torque, S::Beyond),
            Row::WrTractiveEfficiency => (
                "wr_tractive_efficiency",
                "Wong-Reece efficiency",
                Ratio,
                S::Beyond,
            ),
        }
    }
}

/// The values of every row for one vehicle; a WES row is absent when the vehicle has no WES
/// data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rows {
    values: [Option<f64>; Row::COUNT],
}

impl Default for Rows {
    fn default() -> Rows {
        Rows {
            values: [None; Row::COUNT],
        }
    }
}

impl Rows {
    /// The value of `row`, when present.
    pub fn get(&self, row: Row) -> Option<f64> {
        self.values[row.index()]
    }

    /// The present rows with their values, in the spreadsheet's order.
    pub fn iter(&self) -> impl Iterator<Item = (Row, f64)> + '_ {
        Row::ALL
            .into_iter()
            .filter_map(|row| self.get(row).map(|value| (row, value)))
    }

    /// Only the model writes rows: the compiler holds every other module to reading them.
    pub(super) fn set(&mut self, row: Row, value: f64) {
        self.values[row.index()] = Some(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Row::index` is the row's position in `Row::ALL` (the enum is declared in that order),
    /// and every label and unit fits the text table's columns (28 characters with the two of
    /// indentation, 6 for the unit).
    #[test]
    fn rows_are_declared_in_report_order_and_fit_the_table() {
        for (i, row) in Row::ALL.into_iter().enumerate() {
            assert_eq!(row.index(), i, "{row:?}");
            assert!(
                row.label().chars().count() <= 25,
                "{row:?}: {}",
                row.label()
            );
            for system in [UnitSystem::Imperial, UnitSystem::Si] {
                assert!(row.unit_in(system).len() < 6, "{row:?}");
            }
        }
        let keys: std::collections::BTreeSet<&str> = Row::ALL.iter().map(|r| r.key()).collect();
        assert_eq!(keys.len(), Row::COUNT);
    }
}
