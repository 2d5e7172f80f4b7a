//! Adaptive pressure control of valve 2 (rod chamber), eqs. (31)-(35).
//!
//! theta_p = [beta_e, beta_e*Q~_v2n]. Q_v2 here is the flow OUT of chamber 2 (paper eq. (2)), so the
//! chamber-2 dynamics read P2_dot = theta_beta/V2*(A2*x2 - Q_v2) - theta_Q/V2 (eq. (32) with its
//! misprint A2*x1 corrected to A2*x2).

use super::Variant;
use crate::params::ControllerParams;
use nalgebra::SVector;

/// Desired rod-side pressure P2d \[Pa\], eq. (31) as corrected.
///
/// The printed second branch is garbled. The intent: keep P1 >= P_eps. If the force F_Lda could be
/// produced with P2 = P_eps and P1 >= P_eps, use P2d = P_eps; otherwise hold P1 at P_eps and raise
/// P2: P2d = (P_eps*A1 - F_Lda)/A2. The result is capped below supply (Ps - dP_min): a higher target
/// cannot be reached and would only wind up the loop.
pub fn p2_desired(p: &ControllerParams, f_lda: f64) -> f64 {
    let p1_needed = (f_lda + p.P_eps * p.A2) / p.A1;
    let p2d = if p1_needed >= p.P_eps {
        p.P_eps
    } else {
        (p.P_eps * p.A1 - f_lda) / p.A2
    };
    p2d.min(p.Ps - p.dP_min).max(p.P_eps)
}

/// Result of the pressure loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureLoop {
    /// P2d \[Pa\], eq. (31).
    pub p2_d: f64,
    /// e_p2 = P2 - P2d \[Pa\], eq. (32).
    pub e_p2: f64,
    /// Model compensation Q_v2da [m^3/s] (flow out of chamber 2), eq. (33).
    pub q_v2da: f64,
    /// Desired flow out of chamber 2, Q_v2d [m^3/s], eq. (33).
    pub q_v2d: f64,
    /// Regressor phi_p2, eq. (35).
    pub phi_p2: SVector<f64, 2>,
}

/// What the pressure loop reads at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureInputs {
    /// P2d \[Pa\], eq. (31).
    pub p2_d: f64,
    /// dP2d/dt [Pa/s].
    pub p2d_dot: f64,
    /// Measured position x1 \[m\].
    pub x1: f64,
    /// Measured (or estimated) velocity x2 [m/s].
    pub x2: f64,
    /// Measured rod pressure x4 = P2 \[Pa\].
    pub p2: f64,
    /// Planned velocity xr_dot [m/s].
    pub xr_dot: f64,
    /// Planned acceleration xr_ddot [m/s^2].
    pub xr_ddot: f64,
    /// Printed or delay-robust flow compensation.
    pub variant: Variant,
}

/// The pressure loop, eqs. (32)-(35).
///
/// The caller differences P2d into `p2d_dot`; the planned velocity and acceleration feed the delay-robust
/// flow compensation.
pub fn pressure_loop(p: &ControllerParams, thp: &SVector<f64, 2>, i: &PressureInputs) -> PressureLoop {
    let PressureInputs {
        p2_d,
        p2d_dot,
        x1,
        x2,
        p2,
        xr_dot,
        xr_ddot,
        variant,
    } = *i;
    let (_, v2) = crate::common::volumes(p, x1);
    let e_p2 = p2 - p2_d;
    // Printed: measured velocity (eq. 33). DelayRobust: planned velocity with a lead; with one sample
    // of delay the measured-velocity term destabilizes the rod side when extending near the rod end.
    let v_comp = match variant {
        Variant::Printed => x2,
        Variant::DelayRobust => xr_dot + p.arc.lead * p.T_s * xr_ddot,
    };
    let q_v2da = -thp[1] / thp[0] + p.A2 * v_comp - v2 / thp[0] * p2d_dot;
    let q_v2ds = (p.arc.kp2 * v2 / p.arc.theta_p_min[0] + p.arc.ksp2) * e_p2;
    let phi_p2 = SVector::<f64, 2>::from([(p.A2 * x2 - q_v2da) / v2, -1.0 / v2]);
    PressureLoop {
        p2_d,
        e_p2,
        q_v2da,
        q_v2d: q_v2da + q_v2ds,
        phi_p2,
    }
}
