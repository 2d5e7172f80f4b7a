//! Variables and equations of ImsScenario: outputs are pure functions of time (crate `ims-cases`).

use ims_cases::Case;
use ims_fmu::variables::Variable;
use ims_fmu::{Context, Model, ModelError, ModelInfo, Status, Values};
use serde::{Deserialize, Serialize};

// Value references (dense per type, in table order).
const CASE: u32 = 0; // Integer
const X_D: u32 = 0; // Real
const X_D_DOT: u32 = 1;
const F_EXT: u32 = 2;

static VARIABLES: [Variable; 4] = [
    Variable::integer_parameter("case", CASE, false, 1)
        .range(1.0, 3.0)
        .describe("Which of the paper's cases: 1 = load step and forth-and-back move (C1 vs C2), 2 = velocity jumps with dithers (C1 vs C3), 3 = point-to-point move above the velocity limit (C1 vs C3)"),
    Variable::real_output("x_d", X_D, false).unit("m").describe("Desired piston position x_d"),
    Variable::real_output("x_d_dot", X_D_DOT, false)
        .unit("m/s")
        .describe("Time derivative of x_d (zero across the dither jumps of case 2)"),
    Variable::real_output("F_ext", F_EXT, false)
        .unit("N")
        .describe("External force on the piston, positive in +x (extension); a load resisting extension is negative"),
];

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
        let r = case.reference(t);
        v.set_r(X_D, r.x_d);
        v.set_r(X_D_DOT, r.x_d_dot);
        v.set_r(F_EXT, r.f_ext);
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
        let case = self.case().or_else(|| Case::from_number(v.i(CASE).into()));
        if let Some(case) = case {
            Self::write_outputs(case, ctx.time, v);
        }
        Ok(())
    }

    fn exit_initialization(&mut self, v: &mut Values, ctx: &mut Context) -> Result<Status, ModelError> {
        let n = v.i(CASE);
        let case = Case::from_number(n.into())
            .ok_or_else(|| ModelError::error(format!("parameter 'case' = {n}: the scenario knows cases 1, 2 and 3 only")))?;
        self.case = Some(n);
        Self::write_outputs(case, ctx.time, v);
        Ok(Status::Ok)
    }

    fn do_step(&mut self, v: &mut Values, ctx: &mut Context, h: f64) -> Result<Status, ModelError> {
        let case = self.case().ok_or_else(|| ModelError::error("the scenario has no valid case"))?;
        Self::write_outputs(case, ctx.time + h, v);
        Ok(Status::Ok)
    }
}
