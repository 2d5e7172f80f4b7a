//! The plant as a co-simulation slave: state plus integrator memory, advanced over one
//! communication step with the inputs held.

use crate::equations::rhs;
use crate::integrator::{integrate, Limits, SolverError, StepStats};
use crate::params::PlantParams;
use crate::state::{Aux, PlantInputs, PlantState, N_STATES};
use serde::{Deserialize, Serialize};

/// Default scalar tolerance. README.md: at 1e-11 the worst relative error in x, P1, P2 over
/// the test profiles is ~3e-7 against a 1e-10 DOP853 reference (1e-10 would give ~2e-6),
/// at ~1900x real time for the Case-1 profile.
pub const DEFAULT_TOLERANCE: f64 = 1e-11;

/// Mixed error tolerance of the integrator: scale_i = atol_i + rtol*|y_i| over
/// [x, v, P1, P2, s1, s2].
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct Tolerance {
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerances in state units [m, m/s, Pa, Pa, -, -].
    pub atol: [f64; N_STATES],
}

impl Tolerance {
    /// From one scalar `tol`: rtol = tol and atol_i = tol * (natural scale of component i):
    /// x_max for x, 1 m/s for v, Ps for the pressures, 1 for the spools. A near-zero velocity
    /// or position therefore does not force the absurd accuracy a pure rtol would.
    pub fn scaled(tol: f64, params: &PlantParams) -> Self {
        Self {
            rtol: tol,
            atol: [tol * params.x_max, tol, tol * params.Ps, tol * params.Ps, tol, tol],
        }
    }
}

/// Cumulative solver statistics of a [`Plant`].
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, Serialize, Deserialize)]
pub struct SolverTotals {
    /// Accepted internal steps.
    pub accepted: u64,
    /// Rejected internal steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

/// Plant state with the integrator's memory; everything needed for bit-identical replay.
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct Plant {
    /// Continuous state.
    pub state: PlantState,
    /// Internal step size proposed by the last accepted step \[s\] (0 = choose automatically).
    pub h_next: f64,
    /// Cumulative statistics.
    pub totals: SolverTotals,
}

impl Plant {
    /// A plant at `state` with a fresh integrator.
    pub fn new(state: PlantState) -> Self {
        Self {
            state,
            h_next: 0.0,
            totals: SolverTotals::default(),
        }
    }

    /// Integrates over one communication step `h` \[s\] with `inputs` held (spools saturated).
    ///
    /// On any error (non-finite inputs, h <= 0, solver failure) the plant is left unchanged.
    pub fn advance(
        &mut self,
        params: &PlantParams,
        inputs: &PlantInputs,
        h: f64,
        tol: &Tolerance,
    ) -> Result<StepStats, SolverError> {
        self.advance_with_limits(params, inputs, h, tol, &Limits::default())
    }

    /// As [`Plant::advance`] with explicit solver limits.
    pub fn advance_with_limits(
        &mut self,
        params: &PlantParams,
        inputs: &PlantInputs,
        h: f64,
        tol: &Tolerance,
        limits: &Limits,
    ) -> Result<StepStats, SolverError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SolverError::BadStepSize(h));
        }
        if !inputs.is_finite() {
            return Err(SolverError::NonFiniteInput);
        }
        let u = inputs.saturated();
        let mut y = self.state.to_array();
        let mut h_next = self.h_next;
        let stats = integrate(
            |y| rhs(params, y, &u).0,
            &mut y,
            h,
            &mut h_next,
            tol.rtol,
            &tol.atol,
            limits,
        )?;
        if params.tau_spool <= 0.0 {
            // Static valve: report the spool at the held command.
            y[4] = u.u_v1;
            y[5] = u.u_v2;
        }
        self.state = PlantState::from_array(&y);
        self.h_next = h_next;
        self.totals.accepted += u64::from(stats.accepted);
        self.totals.rejected += u64::from(stats.rejected);
        self.totals.rhs_evals += u64::from(stats.rhs_evals);
        Ok(stats)
    }

    /// Algebraic outputs (x_ddot, Q1, Q2) at the current state with `inputs`.
    pub fn aux(&self, params: &PlantParams, inputs: &PlantInputs) -> Aux {
        rhs(params, &self.state.to_array(), &inputs.saturated()).1
    }
}
