//! Right-hand side of the plant ODE: paper eqs (1)-(4) plus the robustness terms of the
//! design (volume floor, cavitation barrier, end stops, optional spool lag).

use crate::orifice::valve_flow_in;
use crate::params::PlantParams;
use crate::state::{Aux, PlantInputs, PlantState, StateDerivative, N_STATES};

/// Chamber volumes of eq. (2), floored at V_min [m^3].
#[inline]
pub fn volumes(p: &PlantParams, x: f64) -> (f64, f64) {
    let v1 = (p.V01 + p.A1 * x).max(p.V_min);
    let v2 = (p.V02 + p.A2 * (p.x_max - x)).max(p.V_min);
    (v1, v2)
}

/// End-stop force in +x \[N\]: a spring `k_stop` plus a damper whose coefficient ramps from 0 to
/// `c_stop` over the first `d_stop` of penetration (so the force is continuous at contact).
/// Zero inside the stroke [0, x_max].
#[inline]
pub fn end_stop_force(p: &PlantParams, x: f64, v: f64) -> f64 {
    if x < 0.0 {
        let d = -x;
        p.k_stop * d - p.c_stop * (d / p.d_stop).min(1.0) * v
    } else if x > p.x_max {
        let d = x - p.x_max;
        -p.k_stop * d - p.c_stop * (d / p.d_stop).min(1.0) * v
    } else {
        0.0
    }
}

/// Cavitation barrier on a pressure rate [Pa/s]: rising rates pass unchanged, falling rates are
/// scaled by a C1 smoothstep of (P - p_min)/p_band, which is 1 above p_min + p_band and 0 at
/// p_min. The pressure then approaches p_min asymptotically instead of being clamped, so the
/// right-hand side stays continuous for the error-controlled integrator.
#[inline]
pub fn cavitation_barrier(p: &PlantParams, pressure: f64, rate: f64) -> f64 {
    if rate >= 0.0 {
        return rate;
    }
    let xi = ((pressure - p.p_min) / p.p_band).clamp(0.0, 1.0);
    rate * (xi * xi * (3.0 - 2.0 * xi))
}

/// The valve's effective opening for spool position `s` with an overlap (dead band) of `overlap` of the
/// stroke: 0 inside the band, then linear up to 1 at full stroke.
#[inline]
pub fn opening(overlap: f64, s: f64) -> f64 {
    if overlap > 0.0 {
        s.signum() * ((s.abs() - overlap).max(0.0) / (1.0 - overlap))
    } else {
        s
    }
}

/// Plant ODE on the integrator's array y = [x, v, P1, P2, s1, s2] with inputs already saturated.
#[inline]
pub(crate) fn rhs(p: &PlantParams, y: &[f64; N_STATES], u: &PlantInputs) -> ([f64; N_STATES], Aux) {
    let (x, v, p1, p2) = (y[0], y[1], y[2], y[3]);
    // Spool lag is optional: with tau_spool = 0 the spool equals the command (static valve).
    let (s1, s2, ds1, ds2) = if p.tau_spool > 0.0 {
        (y[4], y[5], (u.u_v1 - y[4]) / p.tau_spool, (u.u_v2 - y[5]) / p.tau_spool)
    } else {
        (u.u_v1, u.u_v2, 0.0, 0.0)
    };

    // eq. (1) with the end stops and, when given, smooth Coulomb friction.
    let mut force = p1 * p.A1 - p2 * p.A2 - p.b * v + u.F_ext + end_stop_force(p, x, v);
    if p.F_c > 0.0 {
        force -= p.F_c * (v / p.v_c).tanh();
    }
    let acc = force / p.m;

    // eqs (3)-(4): signed flows into the chambers.
    let q1 = valve_flow_in(p.kv1, opening(p.overlap, s1), p1, p.Ps, p.Pt, p.p_cr);
    let q2 = valve_flow_in(p.kv2, opening(p.overlap, s2), p2, p.Ps, p.Pt, p.p_cr);
    // Leakage across the piston, from chamber 1 into chamber 2.
    let q_leak = if p.C_leak > 0.0 { p.C_leak * (p1 - p2) } else { 0.0 };

    // eq. (2), chamber 2 written with flow INTO the chamber (one sign convention for both valves, see README.md).
    let (v1, v2) = volumes(p, x);
    let (q1_net, q2_net) = if p.C_leak > 0.0 {
        (q1 - q_leak, q2 + q_leak)
    } else {
        (q1, q2)
    };
    let dp1 = cavitation_barrier(p, p1, p.beta_e / v1 * (-p.A1 * v + q1_net));
    let dp2 = cavitation_barrier(p, p2, p.beta_e / v2 * (p.A2 * v + q2_net));

    (
        [v, acc, dp1, dp2, ds1, ds2],
        Aux {
            x_ddot: acc,
            Q1: q1,
            Q2: q2,
        },
    )
}

/// Pure state derivative and auxiliary outputs, eqs (1)-(4); saturates the spool commands.
///
/// Inputs are used as given otherwise (no NaN check: the integrator rejects bad inputs).
pub fn derivatives(params: &PlantParams, state: &PlantState, inputs: &PlantInputs) -> (StateDerivative, Aux) {
    let (d, aux) = rhs(params, &state.to_array(), &inputs.saturated());
    (StateDerivative::from_array(&d), aux)
}
