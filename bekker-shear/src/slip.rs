//! The slip ratio as a validated newtype.

use crate::error::ShearError;
use crate::input::ShearInput;

/// Travel-reduction slip i = 1 − v_actual / v_track (eq. 14), a pure number in [0, 1].
///
/// 0 is a track that does not slip, 1 a track that spins in place.
///
/// ```
/// use bekker_shear::Slip;
/// assert_eq!(Slip::new(0.2)?.get(), 0.2);
/// assert!(Slip::new(1.5).is_err());
/// # Ok::<(), bekker_shear::ShearError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Slip(pub(crate) f64);

impl Slip {
    /// No slip.
    pub const ZERO: Slip = Slip(0.0);
    /// Full slip (spinning in place).
    pub const FULL: Slip = Slip(1.0);

    /// Validates a slip ratio: a finite number in [0, 1].
    pub fn new(slip: f64) -> Result<Slip, ShearError> {
        ShearInput::Slip.check(slip).map(Slip)
    }

    /// The slip as a plain number in [0, 1].
    pub fn get(self) -> f64 {
        self.0
    }
}
