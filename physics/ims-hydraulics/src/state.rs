//! Plant state, inputs, derivatives and auxiliary outputs (state of paper eq. (5)).

use crate::params::{ParamError, PlantParams};
use serde::{Deserialize, Serialize};

/// Number of integrated states: x, v, P1, P2, s1, s2.
pub const N_STATES: usize = 6;

/// Continuous plant state [x1, x2, x3, x4] of eq. (5) plus the two spool positions.
#[allow(non_snake_case)]
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct PlantState {
    /// Piston position x_L \[m\], 0 = fully retracted.
    pub x: f64,
    /// Piston velocity [m/s].
    pub v: f64,
    /// Head-side pressure P1 \[Pa\].
    pub P1: f64,
    /// Rod-side pressure P2 \[Pa\].
    pub P2: f64,
    /// Spool position of valve 1 [-], a state only when tau_spool > 0 (else it mirrors the command).
    pub s1: f64,
    /// Spool position of valve 2 [-], as `s1`.
    pub s2: f64,
}

/// Inputs held over a communication step.
#[allow(non_snake_case)]
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize, Default)]
pub struct PlantInputs {
    /// Normalized spool command of valve 1, eq. (3) [-]; saturated to [-1, 1].
    pub u_v1: f64,
    /// Normalized spool command of valve 2, eq. (3) [-]; saturated to [-1, 1].
    pub u_v2: f64,
    /// External force in +x, F of eq. (1) \[N\]; a load resisting extension is negative.
    pub F_ext: f64,
}

impl PlantInputs {
    /// True when every input is finite (NaN/inf are rejected, never saturated).
    pub fn is_finite(&self) -> bool {
        self.u_v1.is_finite() && self.u_v2.is_finite() && self.F_ext.is_finite()
    }

    /// Inputs with the spool commands saturated to [-1, 1].
    pub fn saturated(&self) -> Self {
        Self {
            u_v1: self.u_v1.clamp(-1.0, 1.0),
            u_v2: self.u_v2.clamp(-1.0, 1.0),
            F_ext: self.F_ext,
        }
    }
}

/// Time derivative of [`PlantState`] (units of the state per second).
#[allow(non_snake_case)]
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct StateDerivative {
    /// dx/dt [m/s].
    pub dx: f64,
    /// dv/dt, eq. (1) [m/s^2].
    pub dv: f64,
    /// dP1/dt, eq. (2) [Pa/s].
    pub dP1: f64,
    /// dP2/dt, eq. (2) [Pa/s].
    pub dP2: f64,
    /// ds1/dt [1/s].
    pub ds1: f64,
    /// ds2/dt [1/s].
    pub ds2: f64,
}

/// Algebraic outputs at a state.
#[allow(non_snake_case)]
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct Aux {
    /// Piston acceleration, eq. (1) incl. end-stop force [m/s^2].
    pub x_ddot: f64,
    /// Flow into chamber 1, eqs (3)-(4) [m^3/s].
    pub Q1: f64,
    /// Flow into chamber 2, eqs (3)-(4) [m^3/s].
    pub Q2: f64,
}

impl PlantState {
    /// At rest at `x0` \[m\] with both chambers at `p2_0` \[Pa\] and closed spools.
    pub fn at_rest(_params: &PlantParams, x0: f64, p2_0: f64) -> Self {
        Self {
            x: x0,
            v: 0.0,
            P1: p2_0,
            P2: p2_0,
            s1: 0.0,
            s2: 0.0,
        }
    }

    /// Static equilibrium of eq. (1) at rest: P2 = `p2_0`, P1 = (p2_0*A2 - f_ext0)/A1 \[Pa\],
    /// so that P1*A1 - P2*A2 + F_ext = 0 with the initial load `f_ext0` \[N\].
    ///
    /// Fails naming the load F_ext (the culprit: P2_0 alone is valid) when that P1 would fall below the
    /// cavitation floor or rise above supply pressure: the load cannot be held at rest then.
    pub fn at_equilibrium(params: &PlantParams, x0: f64, p2_0: f64, f_ext0: f64) -> Result<Self, ParamError> {
        let p1 = Self::equilibrium_p1(params, p2_0, f_ext0);
        if !p1.is_finite() || p1 < params.p_min {
            return Err(ParamError {
                name: "F_ext",
                value: f_ext0,
                rule: "the initial load pulls too hard to be held at rest with P2_0: P1 = (P2_0*A2 - F_ext)/A1 falls below p_min",
            });
        }
        if p1 > params.Ps {
            return Err(ParamError {
                name: "F_ext",
                value: f_ext0,
                rule: "the initial load pushes too hard to be held at rest with P2_0: P1 = (P2_0*A2 - F_ext)/A1 exceeds Ps",
            });
        }
        Ok(Self {
            P1: p1,
            ..Self::at_rest(params, x0, p2_0)
        })
    }

    /// P1 of the static equilibrium with rod-side pressure `p2_0` \[Pa\] and load `f_ext0` \[N\].
    pub fn equilibrium_p1(params: &PlantParams, p2_0: f64, f_ext0: f64) -> f64 {
        (p2_0 * params.A2 - f_ext0) / params.A1
    }

    /// Initial state from the parameters (x0, P2_0, init_equilibrium) and the initial load \[N\].
    pub fn initial(params: &PlantParams, f_ext0: f64) -> Result<Self, ParamError> {
        params.validate()?;
        if params.init_equilibrium {
            Self::at_equilibrium(params, params.x0, params.P2_0, f_ext0)
        } else {
            Ok(Self::at_rest(params, params.x0, params.P2_0))
        }
    }

    /// State as the integrator's array [x, v, P1, P2, s1, s2].
    pub fn to_array(&self) -> [f64; N_STATES] {
        [self.x, self.v, self.P1, self.P2, self.s1, self.s2]
    }

    /// Inverse of [`PlantState::to_array`].
    pub fn from_array(a: &[f64; N_STATES]) -> Self {
        Self {
            x: a[0],
            v: a[1],
            P1: a[2],
            P2: a[3],
            s1: a[4],
            s2: a[5],
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|c| c.is_finite())
    }
}

impl StateDerivative {
    /// Derivative from the integrator's array.
    pub fn from_array(a: &[f64; N_STATES]) -> Self {
        Self {
            dx: a[0],
            dv: a[1],
            dP1: a[2],
            dP2: a[3],
            ds1: a[4],
            ds2: a[5],
        }
    }
}
