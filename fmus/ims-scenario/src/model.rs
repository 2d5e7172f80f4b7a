//! ImsScenario's equations: outputs are pure functions of time (crate `ims-cases`).

use ims_cases::Case;
use ims_fmu::{Context, Model, ModelError, ModelInfo, Status, Values};
use serde::{Deserialize, Serialize};

use crate::variables::{read_parameters, write_outputs, VARIABLES};

static INFO: ModelInfo = ModelInfo {
    identifier: "ImsScenario",
    description: "Reference trajectories and external loads of the three cases of the constrained ARC IMS study",
    version: env!("CARGO_PKG_VERSION"),
    variables: &VARIABLES,
    start_time: 0.0,
    stop_time: 7.0,
    step_size: 0.005,
    tolerance: None,
    variable_step_size: true,
    documentation: "Outputs depend on time only and are exact at every communication point, whatever the step size. \
Case 1: x_d = 0.1 m until 2.0 s, a minimum-jerk (quintic) rise to 0.5 m over [2.0, 3.6] s, a quintic return to 0.1 m over [3.6, 5.2] s, then hold; F_ext = 0 before 2.0 s and -32 kN from 2.0 s. Run it to 7 s.\n\n\
Case 2: F_ext = -10 kN; x_d = 0.1 m until 1.8 s, a +0.3 m/s ramp to 0.52 m at 3.2 s, hold, a -0.3 m/s ramp from 4.6 s back to 0.1 m at 6.0 s, hold; a +5/-5 mm square-wave dither at 10 Hz lasting 0.2 s is added from 1.8 s and from 4.6 s (positive half first). Run it to 7.5 s.\n\n\
Case 3: F_ext = -10 kN; a trapezoidal move from 0.1 m to 0.5 m starting at 1.0 s with 1 m/s2 acceleration and deceleration and a 0.6 m/s cruise (above the 0.5 m/s limit). Run it to 4 s.\n\n\
All functions are right-continuous; a time within 1e-9 s of a breakpoint counts as the breakpoint, so masters that accumulate t += h see the same values as masters that compute t = k*h.",
};

/// ImsScenario's state: the validated case (time lives in the FMI layer).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Scenario {
    case: Option<i32>,
}

impl Scenario {
    fn write_outputs(case: Case, t: f64, v: &mut Values) {
        write_outputs(v, &case.reference(t));
    }

    /// The case the `case` parameter names, or why it names none.
    fn case_of(v: &Values) -> Result<Case, String> {
        let n = read_parameters(v).map_err(|e| e.to_string())?.case;
        Case::from_number(n.into()).ok_or_else(|| format!("parameter 'case' = {n}: the scenario knows cases 1, 2 and 3 only"))
    }

    fn case(&self) -> Option<Case> {
        self.case.and_then(|n| Case::from_number(n.into()))
    }
}

impl Model for Scenario {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn new() -> Self {
        Scenario { case: None }
    }

    fn calculate(&mut self, v: &mut Values, ctx: &mut Context) -> Result<(), ModelError> {
        // Before initialization ends the parameter may still be invalid: show what it would give.
        let case = self.case().or_else(|| Self::case_of(v).ok());
        if let Some(case) = case {
            Self::write_outputs(case, ctx.time, v);
        }
        Ok(())
    }

    fn exit_initialization(&mut self, v: &mut Values, ctx: &mut Context) -> Result<Status, ModelError> {
        let case = Self::case_of(v).map_err(ModelError::error)?;
        self.case = Some(case.number());
        Self::write_outputs(case, ctx.time, v);
        Ok(Status::Ok)
    }

    fn do_step(&mut self, v: &mut Values, ctx: &mut Context, h: f64) -> Result<Status, ModelError> {
        let case = self.case().ok_or_else(|| ModelError::error("the scenario has no valid case"))?;
        Self::write_outputs(case, ctx.time + h, v);
        Ok(Status::Ok)
    }
}
