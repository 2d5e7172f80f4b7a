//! An instance's state: what fmi2GetFMUstate captures and fmi2SetFMUstate restores.

use serde::{Deserialize, Serialize};

use crate::machine::Phase;
use crate::model::Model;
use crate::values::Values;

/// Everything that determines an instance's future: what fmi2GetFMUstate captures.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Core<M: Model> {
    pub phase: Phase,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub values: Values,
    pub model: M,
    /// Values were set since calculated values were last brought up to date.
    pub dirty: bool,
    /// Set by the model when it asks the master to stop (fmi2Terminated status).
    pub terminate_requested: bool,
}

impl<M: Model> Core<M> {
    /// A new instance's state: instantiated, the table's start values, the model's `new`.
    pub fn fresh() -> Self {
        Core {
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            values: Values::from_table(M::info().variables),
            model: M::new(),
            dirty: true,
            terminate_requested: false,
        }
    }
}
