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
        }
    }
}
