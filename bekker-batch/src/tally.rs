//! What a study reads of a batch's lanes once their rows are written: which lanes a vehicle
//! accepts, how many of those pull, and their highest DP/W — one pass over the rows, compiled
//! into each build like them (a loop with a test a lane, in a crate built for the baseline,
//! stayed scalar).

use crate::RowLanes;
use crate::isa::{Isa, Kernel, dispatch};

/// Whether lane `i` of `rows` is accepted: its rows finite and, where the vehicle has WES
/// cone indices `vci` = [VCI₁, VCI₅₀] (psi), its margins CI − VCI finite too (the cone index
/// is finite in a finite lane, so the margins are unless they overflow: (CI − a)·0 +
/// (CI − b)·0 is 0 exactly when both are finite). False for a lane `rows` does not have.
///
/// ```
/// use bekker_batch::{RowLanes, accepted};
/// let mut rows = RowLanes::default();
/// rows.finite = vec![true, false];
/// rows.cone_index = vec![1e308, 5.0];
/// assert!(accepted(&rows, 0, None) && !accepted(&rows, 0, Some([-1e308, 0.0])));
/// assert!(!accepted(&rows, 1, None) && !accepted(&rows, 2, None));
/// ```
#[inline(always)]
pub fn accepted(rows: &RowLanes, i: usize, vci: Option<[f64; 2]>) -> bool {
    let (Some(&finite), Some(&cone)) = (rows.finite.get(i), rows.cone_index.get(i)) else {
        return false;
    };
    accepts(finite, cone, vci.unwrap_or([0.0; 2]))
}

/// Whether a lane of finiteness `finite` and cone index `cone` is accepted with the cone
/// indices `[a, b]` ([0, 0] for a vehicle without them).
#[inline(always)]
fn accepts(finite: bool, cone: f64, [a, b]: [f64; 2]) -> bool {
    finite & ((cone - a) * 0.0 + (cone - b) * 0.0 == 0.0)
}

/// The summary of a batch's lanes that a study counts (see [`tally`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneTally {
    /// The lanes accepted ([`accepted`]).
    pub accepted: u64,
    /// Those of them whose drawbar pull is above 0 lb.
    pub pulling: u64,
    /// Their highest DP/W (dimensionless); −inf where none is accepted. Of zeros of either
    /// sign, either.
    pub highest: f64,
}

/// The first `lanes` lanes of `rows` (all it has, where fewer) for a vehicle of cone
/// indices `vci` (as [`accepted`] takes them): how many it accepts, how many of those pull,
/// and their highest DP/W, on the instruction set `isa` (where the CPU has it).
///
/// ```
/// use bekker_batch::{Isa, RowLanes, tally};
/// let mut rows = RowLanes::default();
/// rows.finite = vec![true, true, false, true];
/// rows.cone_index = vec![10.0; 4];
/// rows.drawbar_pull = vec![5.0, -1.0, 9.0, 2.0];
/// rows.dp_per_weight = vec![0.5, -0.1, 0.9, 0.2];
/// let t = tally(Isa::best(), &rows, 4, None);
/// assert_eq!((t.accepted, t.pulling, t.highest), (3, 2, 0.5));
/// ```
pub fn tally(isa: Isa, rows: &RowLanes, lanes: usize, vci: Option<[f64; 2]>) -> LaneTally {
    dispatch(isa, Tally { rows, lanes, vci })
}

/// The pass of [`tally`].
struct Tally<'a> {
    rows: &'a RowLanes,
    lanes: usize,
    vci: Option<[f64; 2]>,
}

impl Kernel for Tally<'_> {
    type Output = LaneTally;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> LaneTally {
        /// Accumulators a vector wide, so that the loop is one vector's operations a step.
        const WIDTH: usize = 4;
        let rows = self.rows;
        let lanes = [
            self.lanes,
            rows.finite.len(),
            rows.cone_index.len(),
            rows.drawbar_pull.len(),
            rows.dp_per_weight.len(),
        ];
        let lanes = lanes.into_iter().min().unwrap_or(0);
        let finite = &rows.finite[..lanes];
        let (cone, dp, dpw) = (
            &rows.cone_index[..lanes],
            &rows.drawbar_pull[..lanes],
            &rows.dp_per_weight[..lanes],
        );
        let vci = self.vci.unwrap_or([0.0; 2]);
        let (mut accepted, mut pulling) = ([0_u64; WIDTH], [0_u64; WIDTH]);
        let mut highest = [f64::NEG_INFINITY; WIDTH];
        let mut lane = |k: usize, finite: bool, cone: f64, dp: f64, dpw: f64| {
            let ok = accepts(finite, cone, vci);
            accepted[k] += u64::from(ok);
            pulling[k] += u64::from(ok & (dp > 0.0));
            let v = if ok { dpw } else { f64::NEG_INFINITY };
            highest[k] = if v > highest[k] { v } else { highest[k] };
        };
        let whole = lanes / WIDTH * WIDTH;
        let chunks = (finite[..whole].chunks_exact(WIDTH))
            .zip(cone[..whole].chunks_exact(WIDTH))
            .zip(dp[..whole].chunks_exact(WIDTH))
            .zip(dpw[..whole].chunks_exact(WIDTH));
        for (((f, c), p), w) in chunks {
            for k in 0..WIDTH {
                lane(k, f[k], c[k], p[k], w[k]);
            }
        }
        for i in whole..lanes {
            lane(0, finite[i], cone[i], dp[i], dpw[i]);
        }
        let top = highest
            .into_iter()
            .fold(f64::NEG_INFINITY, |t, h| if h > t { h } else { t });
        LaneTally {
            accepted: accepted.iter().sum(),
            pulling: pulling.iter().sum(),
            highest: top,
        }
    }
}
