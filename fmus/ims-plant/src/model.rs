//! ImsPlant's equations: the `ims_hydraulics` plant advanced over each communication step.

use ims_fmu::variables::Variable;
use ims_fmu::{Context, Incoming, Model, ModelError, ModelInfo, Status, Values, G};
use ims_hydraulics::equations::derivatives;
use ims_hydraulics::integrator::{Limits, SolverError};
use ims_hydraulics::jacobian::directional_derivative;
use ims_hydraulics::{Plant, PlantInputs, PlantParams, PlantState, Tolerance};
use serde::{Deserialize, Serialize};

use crate::variables::{read_inputs, read_parameters, vr, write_outputs, Outputs, Parameters, VARIABLES};

static INFO: ModelInfo = ModelInfo {
    identifier: "ImsPlant",
    description: "Nonlinear hydraulic cylinder driven by two 3/3 proportional valves (independent metering)",
    version: env!("CARGO_PKG_VERSION"),
    variables: &VARIABLES,
    start_time: 0.0,
    stop_time: 5.0,
    step_size: 0.005,
    tolerance: None,
    variable_step_size: true,
    documentation: "The paper's cylinder model, eqs. (1)-(4): m*x_ddot = P1*A1 - P2*A2 - b*x_dot + F_ext; V1/beta_e*dP1/dt = -A1*x_dot + Q1; V2/beta_e*dP2/dt = A2*x_dot + Q2; V1 = V01 + A1*x, V2 = V02 + A2*(x_max - x). Both valves follow one convention: u > 0 connects the chamber to supply (dP = Ps - P), u < 0 to tank (dP = P - Pt), and Q1, Q2 are the flows into the chambers.\n\n\
Made numerically robust: a regularized orifice q_i = kv_i*u_i*dP/(dP^2 + p_cr^2)^(1/4) with dP kept signed, so a chamber above supply pushes oil back; a smooth cavitation floor p_min; chamber volumes floored at V_min; end stops at 0 and x_max (spring k_stop plus damper c_stop); an optional first-order spool lag tau_spool.\n\n\
Model exchange (the same binary): the continuous states are x, x_dot, P1, P2, s1, s2 with the derivatives x_dot, x_ddot, der_P1, der_P2, der_s1, der_s2, and nominal values x_max, 1 m/s, Ps, Ps, 1, 1 for scaling; with tau_spool = 0 the spool states are inert (derivative 0). fmi2GetDirectionalDerivative gives the Jacobian of the derivatives (and of Q1, Q2) with respect to the states and the inputs, analytic (forward mode), for the importer's stiff solver. The importer's solver integrates them; the parameter tolerance and the solver statistics belong to co-simulation. There are no events: the end stops and the cavitation barrier are smooth.\n\n\
Inside each fmi2DoStep an error-controlled Dormand-Prince 5(4) integrator advances the state with the inputs held over the step; the internal step size is carried over from step to step and is part of the FMU state (a very short step does not shrink it for the next one). A step that needs more than 200000 internal steps, or internal steps shorter than 1e-12 times the communication step (the documented limits, met e.g. by a communication step of hours), is not taken: fmi2DoStep returns fmi2Discard with a message, the state stays as it was, and fmi2GetRealStatus(fmi2LastSuccessfulTime) gives the step's start.\n\n\
Inputs the plant cannot take are refused when they are set: NaN or infinite values and an F_ext beyond the plausibility bound F_ext_max make fmi2SetReal return fmi2Discard with a message naming the input and its value; the previous value is kept and the instance stays usable. Impossible parameters (e.g. P2_0 above Ps, an initial load that P2_0 cannot hold at rest) make fmi2ExitInitializationMode fail with a message naming the culprit and its value.",
};

/// ImsPlant's state beyond the variable values.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlantModel {
    /// Parameters as validated when initialization ended.
    params: PlantParams,
    tol: Tolerance,
    plant: Plant,
    initialized: bool,
}

/// Why the plant refuses `x` for input `name` (checked when set, and again before use).
fn refuse_input(v: &Values, name: &str, x: f64) -> Option<String> {
    if !x.is_finite() {
        return Some(format!("input '{name}' = {} is not a finite number", G(x)));
    }
    let bound = v.r(vr::F_EXT_MAX);
    if name == "F_ext" && x.abs() > bound {
        return Some(format!(
            "input 'F_ext' = {} N exceeds the plausibility bound F_ext_max = {} N (likely a unit error or a diverged load model)",
            G(x),
            G(bound)
        ));
    }
    None
}

/// Inputs, or an error naming the first one the plant refuses.
fn inputs_from(v: &Values) -> Result<PlantInputs, ModelError> {
    let inputs = read_inputs(v).map_err(|e| ModelError::error(e.to_string()))?;
    refuse_inputs(v, &inputs).map_err(|why| ModelError::discard(format!("{why}; the plant state is unchanged")))?;
    Ok(inputs)
}

fn refuse_inputs(v: &Values, i: &PlantInputs) -> Result<(), String> {
    for (name, x) in [("u_v1", i.u_v1), ("u_v2", i.u_v2), ("F_ext", i.F_ext)] {
        if let Some(why) = refuse_input(v, name, x) {
            return Err(why);
        }
    }
    Ok(())
}

/// The parameters as the view holds them (validated later), or an error naming a variable it cannot hold.
fn parameters(v: &Values) -> Result<Parameters, ModelError> {
    read_parameters(v).map_err(|e| ModelError::error(format!("fmi2ExitInitializationMode: {e}")))
}

/// Solver limits per communication step; the limit on internal steps bounds a step's wall time
/// (about 0.1 s on a current PC) whatever its length.
const LIMITS: Limits = Limits {
    max_steps: 200_000,
    min_step_ratio: 1e-12,
};

/// The message of a failed integration over [t, t + h].
fn solver_error(e: &SolverError, h: f64) -> ModelError {
    let what = match *e {
        SolverError::TooManySteps { t } => format!(
            "the step h = {} s needs more than {} internal integrator steps (the limit per communication step; stopped {} s into it)",
            G(h),
            LIMITS.max_steps,
            G(t)
        ),
        SolverError::StepSizeUnderflow { t, h: hs } => format!(
            "the internal step size fell to {} s, below the limit of {} x h = {} s, {} s into the step h = {} s",
            G(hs),
            G(LIMITS.min_step_ratio),
            G(LIMITS.min_step_ratio * h),
            G(t),
            G(h)
        ),
        SolverError::BadStepSize(x) => format!("the step size {} s is not a positive number", G(x)),
        SolverError::NonFiniteInput => "an input is not a finite number".into(),
        SolverError::NonFiniteState => return ModelError::error("the plant state is not finite"),
    };
    ModelError::discard(format!("{what}: the step was not taken, the plant state is unchanged"))
}

impl PlantModel {
    fn write_outputs(&self, v: &mut Values, inputs: &PlantInputs) {
        let s = &self.plant.state;
        // One evaluation of eqs. (1)-(4) gives the algebraic outputs and the state derivatives.
        let (d, aux) = derivatives(&self.params, s, inputs);
        let t = &self.plant.totals;
        let count = |n: u64| i32::try_from(n).unwrap_or(i32::MAX);
        let out = Outputs {
            x: s.x,
            x_dot: s.v,
            P1: s.P1,
            P2: s.P2,
            x_ddot: aux.x_ddot,
            Q1: aux.Q1,
            Q2: aux.Q2,
            solver_steps: count(t.accepted),
            solver_rejected: count(t.rejected),
            rhs_evals: count(t.rhs_evals),
            s1: s.s1,
            s2: s.s2,
            der_P1: d.dP1,
            der_P2: d.dP2,
            der_s1: d.ds1,
            der_s2: d.ds2,
        };
        write_outputs(v, &out);
    }

    /// Parameters, tolerance and initial plant from the values, or an error naming the parameter.
    fn prepare(v: &Values) -> Result<(PlantParams, Tolerance, Plant), ModelError> {
        let Parameters {
            plant: params,
            tolerance,
            ..
        } = parameters(v)?;
        let f0 = v.r(vr::F_EXT);
        if let Some(why) = refuse_input(v, "F_ext", f0) {
            return Err(ModelError::error(format!("fmi2ExitInitializationMode: {why}")));
        }
        let state = PlantState::initial(&params, f0).map_err(|e| {
            let msg = if e.name == "F_ext" {
                format!(
                    "input 'F_ext' = {} N at the start: {} (P2_0 = {} Pa gives P1 = {} Pa; p_min = {} Pa, Ps = {} Pa)",
                    G(e.value),
                    e.rule,
                    G(params.P2_0),
                    G(PlantState::equilibrium_p1(&params, params.P2_0, f0)),
                    G(params.p_min),
                    G(params.Ps)
                )
            } else {
                format!("parameter '{}' = {}: {}", e.name, G(e.value), e.rule)
            };
            ModelError::error(format!("fmi2ExitInitializationMode: {msg}"))
        })?;
        Ok((params, Tolerance::scaled(tolerance, &params), Plant::new(state)))
    }
}

impl Model for PlantModel {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn new() -> Self {
        let params = PlantParams::default();
        let state =
            PlantState::initial(&params, 0.0).unwrap_or_else(|_| PlantState::at_rest(&params, params.x0, params.P2_0));
        PlantModel {
            tol: Tolerance::scaled(ims_hydraulics::DEFAULT_TOLERANCE, &params),
            params,
            plant: Plant::new(state),
            initialized: false,
        }
    }

    fn calculate(&mut self, v: &mut Values, _ctx: &mut Context) -> Result<(), ModelError> {
        if !self.initialized {
            // Show the initial state the current parameters would give; invalid ones are reported
            // when initialization ends.
            if let Ok((params, tol, plant)) = Self::prepare(v) {
                *self = PlantModel {
                    params,
                    tol,
                    plant,
                    initialized: false,
                };
            }
        }
        match inputs_from(v) {
            Ok(inputs) => {
                self.write_outputs(v, &inputs);
                Ok(())
            }
            Err(e) => {
                // The state outputs stay readable; the algebraic ones would be NaN and keep their values.
                Err(ModelError {
                    status: Status::Warning,
                    message: format!("{}; x_ddot, Q1 and Q2 are not updated", e.message),
                })
            }
        }
    }

    fn check_input(v: &Values, var: &Variable, value: Incoming) -> Result<(), String> {
        match value {
            Incoming::Real(x) => refuse_input(v, var.name, x).map_or(Ok(()), Err),
            _ => Ok(()),
        }
    }

    fn validate_restored(&self, v: &Values, _time: f64, initialized: bool) -> Result<(), String> {
        if initialized != self.initialized {
            return Err("the plant's initialization flag contradicts the instance's state".into());
        }
        if !initialized {
            return Ok(());
        }
        let p = read_parameters(v).map_err(|e| e.to_string())?;
        if self.params != p.plant {
            return Err("the plant's parameters differ from the parameter values".into());
        }
        self.params
            .validate()
            .map_err(|e| format!("parameter '{}' = {}: {}", e.name, G(e.value), e.rule))?;
        if self.tol != Tolerance::scaled(p.tolerance, &self.params) {
            return Err("the integrator tolerance differs from the parameter 'tolerance'".into());
        }
        let s = &self.plant.state;
        if !s.is_finite() {
            return Err("the plant state is not finite".into());
        }
        if !(self.plant.h_next.is_finite() && self.plant.h_next >= 0.0) {
            return Err(format!(
                "the carried integrator step size {} s is not a number >= 0",
                G(self.plant.h_next)
            ));
        }
        refuse_inputs(v, &read_inputs(v).map_err(|e| e.to_string())?)
    }

    fn exit_initialization(&mut self, v: &mut Values, _ctx: &mut Context) -> Result<Status, ModelError> {
        let (params, tol, plant) = Self::prepare(v)?;
        let inputs = inputs_from(v).map_err(|e| ModelError::error(e.message))?;
        *self = PlantModel {
            params,
            tol,
            plant,
            initialized: true,
        };
        self.write_outputs(v, &inputs);
        Ok(Status::Ok)
    }

    const MODEL_EXCHANGE: bool = true;

    fn continuous_states(&self, x: &mut [f64]) {
        // The table's derivatives name the states x, x_dot, P1, P2, s1, s2: the integrator's order.
        x.copy_from_slice(&self.plant.state.to_array()[..x.len()]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let mut y = self.plant.state.to_array();
        y[..x.len()].copy_from_slice(x);
        self.plant.state = PlantState::from_array(&y);
    }

    const DIRECTIONAL_DERIVATIVES: bool = true;

    fn directional_derivative(
        &self,
        v: &Values,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), String> {
        const STATES: [u32; 6] = [vr::X, vr::X_DOT, vr::P1, vr::P2, vr::S1, vr::S2];
        let name = |r: u32| VARIABLES[r as usize].name;
        let mut dx = [0.0; 6];
        let mut du = PlantInputs::default();
        for (&k, &d) in knowns.iter().zip(dv_known) {
            match k {
                vr::U_V1 => du.u_v1 += d,
                vr::U_V2 => du.u_v2 += d,
                vr::F_EXT => du.F_ext += d,
                _ => match STATES.iter().position(|&s| s == k) {
                    Some(i) => dx[i] += d,
                    None => {
                        return Err(format!(
                            "known '{}' is neither a continuous state nor an input",
                            name(k)
                        ))
                    }
                },
            }
        }
        let inputs = read_inputs(v).map_err(|e| e.to_string())?;
        let (j, jq) = directional_derivative(&self.params, &self.plant.state, &inputs, &dx, &du);
        for (&u, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            *out = match u {
                // x_dot is der(x) and a state: both give the velocity's direction.
                vr::X_DOT => j[0],
                vr::X_DDOT => j[1],
                vr::DER_P1 => j[2],
                vr::DER_P2 => j[3],
                vr::DER_S1 => j[4],
                vr::DER_S2 => j[5],
                vr::Q1 => jq[0],
                vr::Q2 => jq[1],
                vr::X | vr::P1 | vr::P2 | vr::S1 | vr::S2 => STATES.iter().position(|&s| s == u).map_or(0.0, |i| dx[i]),
                _ => {
                    return Err(format!(
                        "unknown '{}' is not a state, a derivative or a flow of the plant",
                        name(u)
                    ))
                }
            };
        }
        Ok(())
    }

    fn nominals(&self, v: &Values, out: &mut [f64]) {
        // The scales of the integrator's own tolerance: x_max, 1 m/s, Ps, Ps, 1, 1.
        let p = read_parameters(v).map_or(self.params, |p| p.plant);
        let n = [p.x_max, 1.0, p.Ps, p.Ps, 1.0, 1.0];
        out.copy_from_slice(&n[..out.len()]);
    }

    fn do_step(&mut self, v: &mut Values, _ctx: &mut Context, h: f64) -> Result<Status, ModelError> {
        let inputs = inputs_from(v)?;
        self.plant
            .advance_with_limits(&self.params, &inputs, h, &self.tol, &LIMITS)
            .map_err(|e| solver_error(&e, h))?;
        self.write_outputs(v, &inputs);
        Ok(Status::Ok)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ims_fmu::ffi::types::{FMI2_ERROR, FMI2_OK};
    use ims_fmu::testing::Fmu;

    fn refused(spoil: impl Fn(&mut ims_fmu::Core<PlantModel>), why: &str) {
        let fmu = Fmu::<PlantModel>::new(false);
        fmu.init();
        assert_eq!(fmu.set_reals(&[vr::U_V1, vr::U_V2], &[0.3, -0.3]), FMI2_OK);
        assert_eq!(fmu.step(0.0, 0.005), FMI2_OK);
        let s = fmu.get_state();
        assert_eq!(fmu.deserialize(&fmu.serialize(s)).0, FMI2_OK);
        // SAFETY: `s` is a live state of this instance, a boxed Core.
        spoil(unsafe { &mut *(s as *mut ims_fmu::Core<PlantModel>) });
        assert_eq!(fmu.deserialize(&fmu.serialize(s)).0, FMI2_ERROR, "{why}");
        assert!(fmu.last_error().contains(why), "{why}: {}", fmu.last_error());
    }

    #[test]
    fn restored_states_are_checked_like_initialization() {
        refused(|c| c.model.params.m = 1.0, "parameters differ");
        refused(|c| c.model.plant.h_next = f64::NAN, "step size");
        refused(|c| c.model.plant.state.P1 = f64::INFINITY, "not finite");
        refused(|c| c.values.set_r(vr::F_EXT, f64::NAN), "'F_ext'");
        refused(
            |c| {
                c.model.params.P2_0 = 30e6;
                c.values.set_r(vr::P2_0, 30e6);
            },
            "P2_0",
        );
        refused(|c| c.start_time = f64::INFINITY, "not finite");
    }

    #[test]
    fn a_tiny_step_leaves_the_next_one_working() {
        let fmu = Fmu::<PlantModel>::new(false);
        fmu.init();
        assert_eq!(fmu.set_reals(&[vr::U_V1, vr::U_V2], &[0.3, -0.3]), FMI2_OK);
        let mut t = 0.0;
        for h in [1e-16, 0.005, 1e-16, 1e-300, 0.005, 1e-16, 1e-16, 0.005] {
            assert_eq!(fmu.step(t, h), FMI2_OK, "h = {h}: {}", fmu.last_error());
            t += h;
        }
    }

    #[test]
    fn a_step_beyond_the_internal_step_limit_is_refused_with_the_state_kept() {
        let fmu = Fmu::<PlantModel>::new(false);
        fmu.init();
        assert_eq!(
            fmu.set_reals(&[vr::U_V1, vr::U_V2, vr::F_EXT], &[0.5, -0.5, -1e4]),
            FMI2_OK
        );
        let before = fmu.get_real(vr::X).1;
        let st = fmu.step(0.0, 1e300);
        assert_eq!(st, ims_fmu::ffi::types::FMI2_DISCARD, "{}", fmu.last_error());
        let e = fmu.last_error();
        assert!(
            e.contains("200000 internal integrator steps") || e.contains("below the limit of 1e-12 x h"),
            "{e}"
        );
        assert_eq!(fmu.get_real(vr::X).1, before, "state unchanged");
    }

    /// fmi2GetDirectionalDerivative in model exchange: every column of the Jacobian of the derivatives
    /// with respect to the states and the inputs against central differences of fmi2GetDerivatives,
    /// through the C ABI; refused in co-simulation and for a parameter as a known.
    #[test]
    fn the_jacobian_through_the_c_abi_matches_differences_of_the_derivatives() {
        use ims_fmu::ffi::types::{fmi2EventInfo, FMI2_MODEL_EXCHANGE};
        use ims_fmu::ffi::{
            enter_continuous_time_mode, get_derivatives, get_directional_derivative, new_discrete_states,
            set_continuous_states,
        };
        let fmu = Fmu::<PlantModel>::new_for(false, FMI2_MODEL_EXCHANGE);
        assert_eq!(fmu.setup(), FMI2_OK);
        assert_eq!(fmu.enter(), FMI2_OK);
        assert_eq!(fmu.set_reals(&[vr::TAU_SPOOL, vr::F_C], &[0.01, 200.0]), FMI2_OK);
        assert_eq!(fmu.exit(), FMI2_OK);
        let c = fmu.c;
        let mut info = fmi2EventInfo::default();
        let u = [vr::U_V1, vr::U_V2, vr::F_EXT];
        let states = [vr::X, vr::X_DOT, vr::P1, vr::P2, vr::S1, vr::S2];
        let ders = [vr::X_DOT, vr::X_DDOT, vr::DER_P1, vr::DER_P2, vr::DER_S1, vr::DER_S2];
        let x = [0.3, 0.12, 7e6, 3e6, 0.2, -0.3];
        let nominal = [0.6, 1.0, 20e6, 20e6, 1.0, 1.0];
        unsafe {
            assert_eq!(new_discrete_states::<PlantModel>(c, &mut info), FMI2_OK);
            assert_eq!(fmu.set_reals(&u, &[0.4, -0.35, -8e3]), FMI2_OK);
            assert_eq!(enter_continuous_time_mode::<PlantModel>(c), FMI2_OK);
            let der_at = |y: &[f64; 6]| {
                let mut d = [0.0; 6];
                assert_eq!(set_continuous_states::<PlantModel>(c, y.as_ptr(), 6), FMI2_OK);
                assert_eq!(get_derivatives::<PlantModel>(c, d.as_mut_ptr(), 6), FMI2_OK);
                d
            };
            for (j, known) in states.iter().chain(&u).enumerate() {
                let mut col = [0.0; 6];
                assert_eq!(set_continuous_states::<PlantModel>(c, x.as_ptr(), 6), FMI2_OK);
                let st =
                    get_directional_derivative::<PlantModel>(c, ders.as_ptr(), 6, known, 1, &1.0, col.as_mut_ptr());
                assert_eq!(st, FMI2_OK, "{}", fmu.last_error());
                let fd: [f64; 6] = if j < 6 {
                    let h = 1e-7 * nominal[j];
                    let (mut a, mut b) = (x, x);
                    a[j] += h;
                    b[j] -= h;
                    let (da, db) = (der_at(&a), der_at(&b));
                    std::array::from_fn(|i| (da[i] - db[i]) / (2.0 * h))
                } else {
                    let base = [0.4, -0.35, -8e3];
                    let h = if j < 8 { 1e-7 } else { 1e-2 };
                    let (mut a, mut b) = (base, base);
                    a[j - 6] += h;
                    b[j - 6] -= h;
                    assert_eq!(fmu.set_reals(&u, &a), FMI2_OK);
                    let da = der_at(&x);
                    assert_eq!(fmu.set_reals(&u, &b), FMI2_OK);
                    let db = der_at(&x);
                    assert_eq!(fmu.set_reals(&u, &base), FMI2_OK);
                    std::array::from_fn(|i| (da[i] - db[i]) / (2.0 * h))
                };
                for i in 0..6 {
                    let scale = fd[i].abs().max(col[i].abs()).max(1e-9);
                    assert!(
                        (col[i] - fd[i]).abs() <= 1e-5 * scale + 1e-9,
                        "d {} / d {}: analytic {} vs differences {}",
                        VARIABLES[ders[i] as usize].name,
                        VARIABLES[*known as usize].name,
                        col[i],
                        fd[i]
                    );
                }
            }
            let mut out = [0.0];
            let st = get_directional_derivative::<PlantModel>(c, ders.as_ptr(), 1, &vr::M, 1, &1.0, out.as_mut_ptr());
            assert_eq!(st, FMI2_ERROR);
            assert!(fmu
                .last_error()
                .contains("known 'm' is neither a continuous state nor an input"));
        }
        let cs = Fmu::<PlantModel>::new(false);
        cs.init();
        let mut out = [0.0];
        let st = unsafe {
            get_directional_derivative::<PlantModel>(cs.c, &vr::X_DDOT, 1, &vr::F_EXT, 1, &1.0, out.as_mut_ptr())
        };
        assert_eq!(st, FMI2_ERROR);
        assert!(cs
            .last_error()
            .contains("providesDirectionalDerivative is false in co-simulation"));
    }

    #[test]
    fn table_defaults_are_the_physics_defaults() {
        let v = Values::from_table(&VARIABLES);
        let p = read_parameters(&v).unwrap();
        assert_eq!(p.plant, PlantParams::default());
        assert_eq!(p.tolerance, ims_hydraulics::DEFAULT_TOLERANCE);
    }
}
