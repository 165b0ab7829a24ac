//! GO / NO-GO verdicts drawn from a vehicle's rows.

use serde::Serialize;

use super::rows::{Row, Rows};

/// Whether a vehicle can do something.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Go {
    /// It can.
    #[serde(rename = "GO")]
    Go,
    /// It cannot.
    #[serde(rename = "NO-GO")]
    NoGo,
}

impl Go {
    fn from(ok: bool) -> Go {
        if ok { Go::Go } else { Go::NoGo }
    }

    /// `GO` or `NO-GO`.
    pub fn as_str(self) -> &'static str {
        match self {
            Go::Go => "GO",
            Go::NoGo => "NO-GO",
        }
    }
}

/// A vehicle's verdicts.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Verdict {
    /// GO when the drawbar pull (soil thrust minus compaction) is positive.
    pub drawbar_pull: Go,
    /// GO when CI exceeds VCI1 (one pass), when the vehicle has WES data.
    pub one_pass: Option<Go>,
    /// GO when CI exceeds VCI50 (fifty passes), when the vehicle has WES data.
    pub fifty_passes: Option<Go>,
    /// The gradeability in words, with the reason when it is 0.
    pub gradeability: String,
    /// GO when Bekker's rigid wheel pulls (its DP > 0), for wheels with a diameter.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rigid_wheel: Option<Go>,
    /// GO when the rigid wheel pulls with Janosi's thrust, where the soil gives K.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rigid_wheel_janosi: Option<Go>,
    /// GO when Wong and Reece's driven wheel pulls, where their rows are computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wong_reece: Option<Go>,
}

impl Verdict {
    /// The verdicts that `rows` support, with the gradeability in words.
    pub fn of(rows: &Rows, gradeability: String) -> Verdict {
        let positive = |row: Row| rows.get(row).map(|value| Go::from(value > 0.0));
        Verdict {
            drawbar_pull: positive(Row::DrawbarPull).unwrap_or(Go::NoGo),
            one_pass: positive(Row::CiMinusVci1),
            fifty_passes: positive(Row::CiMinusVci50),
            gradeability,
            rigid_wheel: positive(Row::DrawbarPullRigidWheel),
            rigid_wheel_janosi: positive(Row::DrawbarPullRigidWheelJanosi),
            wong_reece: positive(Row::WrDrawbarPull),
        }
    }

    /// The wheel models' verdicts that differ from the flat print's (BDTM's drawbar pull),
    /// each with its name.
    pub fn disagreeing(&self) -> Vec<(&'static str, Go)> {
        [
            ("Bekker's rigid wheel", self.rigid_wheel),
            (
                "the rigid wheel with Janosi's thrust",
                self.rigid_wheel_janosi,
            ),
            ("Wong and Reece's driven wheel", self.wong_reece),
        ]
        .into_iter()
        .filter_map(|(name, go)| {
            go.filter(|&go| go != self.drawbar_pull)
                .map(|go| (name, go))
        })
        .collect()
    }
}
