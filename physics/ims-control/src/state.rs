//! The controller's state: the shared part and the state of the law in use. Plain data: serializable,
//! copyable, checked against the parameters when restored.

use serde::{Deserialize, Serialize};

use crate::common::Common;
use crate::law::LawState;
use crate::{ControllerParams, Measurements};

/// Everything that determines the controller's future.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// Reference memories, planner, observer.
    pub common: Common,
    /// The state of the law that `mode` and `structure` select.
    pub law: LawState,
}

impl ControllerState {
    /// Initial state from the first sample: the planner starts at the measured position and (clipped)
    /// velocity, the difference memories at the first x_d, so neither creates a jump; the estimates start
    /// at their initial values.
    pub fn new(p: &ControllerParams, first: &Measurements) -> Self {
        ControllerState {
            common: Common::new(p, first),
            law: LawState::new(p),
        }
    }

    /// Number of completed samples.
    pub fn samples(&self) -> u64 {
        self.common.k
    }

    /// The estimates theta_hat and theta_p_hat as the outputs show them.
    pub fn estimates(&self, p: &ControllerParams) -> ([f64; 6], [f64; 2]) {
        self.law.estimates(p)
    }

    /// Invariants of a restored state under parameters `p`: every value finite, the law the one `p`
    /// selects, every estimate inside its bounds.
    pub fn check(&self, p: &ControllerParams) -> Result<(), &'static str> {
        self.common.check()?;
        self.law.check(p)
    }
}
