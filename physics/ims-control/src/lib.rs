//! Constrained adaptive robust motion control of a hydraulic independent metering system (IMS).
//!
//! `#![no_std]`, no heap, no FFI. One call of [`update`] per sample: pure, allocation-free, never
//! mutates its inputs, never panics, never returns a non-finite output.
//!
//! Structure (paper Fig. 2): a constrained trajectory planner ([`planner`], Section 3.1) turns the
//! reference x_d into a trajectory x_r that respects the velocity and acceleration bounds; valve 1
//! tracks it by adaptive robust backstepping ([`motion`], eqs. (20)-(30)); valve 2 holds the
//! rod-side pressure that keeps chamber 1 above P_eps ([`pressure`], eqs. (31)-(35)); both flows are
//! inverted into spool commands ([`valve`], eq. (36)); the estimates are updated by the discrete
//! projection ([`projection`], eq. (19)).

#![no_std]
#![forbid(unsafe_code)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod flow;
pub mod motion;
pub mod observer;
pub mod params;
pub mod planner;
pub mod plausibility;
pub mod pressure;
pub mod projection;
pub mod valve;

pub use params::{ControllerParams, Mode, ParamError, Structure, VelocitySource};

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

/// Measurements and reference at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Piston position x1 [m].
    pub x: f64,
    /// Piston velocity x2 [m/s].
    pub x_dot: f64,
    /// Head-side pressure x3 = P1 [Pa].
    pub p1: f64,
    /// Rod-side pressure x4 = P2 [Pa].
    pub p2: f64,
    /// Reference position x_d [m] (its derivatives are estimated by backward differences).
    pub x_d: f64,
}

impl Measurements {
    fn is_finite(&self) -> bool {
        self.x.is_finite() && self.x_dot.is_finite() && self.p1.is_finite() && self.p2.is_finite() && self.x_d.is_finite()
    }
}

/// Why [`update`] returned the safe output (both valves closed) instead of the control law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fault {
    /// A measurement was not finite.
    NonFiniteInput,
    /// A non-finite value appeared inside the control law (e.g. a corrupted state).
    NonFiniteInternal,
}

/// Everything that determines the controller's future. Plain data: serializable, copyable.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// Planner state [x_r, xr_dot] at the coming sample [m, m/s], eq. (8).
    pub x_r: Vector2<f64>,
    /// Planned acceleration of the previous sample [m/s^2] (for the jerk in dF_Ld/dt).
    pub xr_ddot_prev: f64,
    /// Previous reference sample x_d(k-1) [m] (backward differences).
    pub xd_prev: f64,
    /// Previous differenced reference velocity xd_dot(k-1) [m/s].
    pub xd_dot_prev: f64,
    /// Previous desired rod pressure P2d(k-1) [Pa] (its rate is differenced).
    pub p2d_prev: f64,
    /// Estimates theta_hat, units as in [`ControllerParams::theta_min`], eq. (19).
    pub theta_hat: SVector<f64, 6>,
    /// Estimates theta_p_hat [Pa, Pa*m^3/s], eq. (19) with (35).
    pub theta_p_hat: SVector<f64, 2>,
    /// Number of completed samples.
    pub k: u64,
    /// Load/velocity observer ([`observer`]).
    pub obs: observer::Observer,
    /// Flow-gain corrections psi = kv_assumed/kv_true of valve 1 and valve 2 (Flow structure) [-].
    pub psi: [f64; 2],
    /// Low-passed position error of the Flow structure [m].
    pub z1_f: f64,
    /// Planned positions of the last samples, newest first [m] (compared with a delayed measurement).
    pub x_r_hist: [f64; params::MAX_MEAS_DELAY + 1],
}

impl ControllerState {
    /// Initial state from the first sample: the planner starts at the measured position and
    /// (clipped) velocity, and the difference memories at the first x_d, so neither creates a jump.
    pub fn new(p: &ControllerParams, first: &Measurements) -> Self {
        let fin = |v: f64| if v.is_finite() { v } else { 0.0 };
        let v0 = match p.velocity_source {
            VelocitySource::Input => fin(first.x_dot),
            VelocitySource::Estimated => 0.0,
        };
        let x_r = match p.mode {
            Mode::C3 => Vector2::new(fin(first.x_d), 0.0),
            _ => Vector2::new(fin(first.x), v0.clamp(p.v_min, p.v_max)),
        };
        let f_l = fin(first.p1) * p.A1 - fin(first.p2) * p.A2;
        ControllerState {
            x_r,
            xr_ddot_prev: 0.0,
            xd_prev: fin(first.x_d),
            xd_dot_prev: 0.0,
            p2d_prev: 0.0,
            theta_hat: p.theta_hat_0,
            theta_p_hat: p.theta_p_hat_0,
            k: 0,
            obs: observer::Observer::new(p, fin(first.x), v0, f_l),
            psi: [1.0, 1.0],
            z1_f: 0.0,
            x_r_hist: [x_r[0]; params::MAX_MEAS_DELAY + 1],
        }
    }
}

/// Controller outputs at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Valve 1 command [-] in [-1, 1] (> 0: chamber 1 to supply), eq. (36).
    pub u_v1: f64,
    /// Valve 2 command [-] in [-1, 1] (> 0: chamber 2 to supply), eq. (36).
    pub u_v2: f64,
    /// Planned position x_r [m], eq. (7).
    pub x_r: f64,
    /// Planned velocity xr_dot [m/s], eq. (7).
    pub x_r_dot: f64,
    /// Planned acceleration xr_ddot [m/s^2], eq. (18), applied over the coming sample.
    pub x_r_ddot: f64,
    /// Load estimate F_hat = theta3_hat/theta1_hat [N] (paper Fig. 5).
    pub f_hat: f64,
    /// Position error z1 [m], eq. (20).
    pub z1: f64,
    /// Velocity error z2 [m/s], eq. (20).
    pub z2: f64,
    /// Force error z3 = F_L - F_Ld [N], Step 2.
    pub z3: f64,
    /// Desired hydraulic force F_Ld [N], eq. (23).
    pub f_ld: f64,
    /// Desired rod pressure P2d [Pa], eq. (31).
    pub p2_d: f64,
    /// Pressure error e_p2 [Pa], eq. (32).
    pub e_p2: f64,
    /// Estimates after this sample, eq. (19).
    pub theta_hat: [f64; 6],
    /// Pressure-loop estimates after this sample.
    pub theta_p_hat: [f64; 2],
    /// `Some` when the safe output (valves closed) was returned; the state is then unchanged.
    pub fault: Option<Fault>,
}

impl Outputs {
    /// The safe output at state `s`: both valves closed, diagnostics from `s` (for callers that detect a
    /// fault the law itself cannot see, such as an implausible measurement).
    pub fn safe(s: &ControllerState, fault: Fault) -> Outputs {
        let fin = |v: f64| if v.is_finite() { v } else { 0.0 };
        let th = s.theta_hat;
        Outputs {
            u_v1: 0.0,
            u_v2: 0.0,
            x_r: fin(s.x_r[0]),
            x_r_dot: fin(s.x_r[1]),
            x_r_ddot: 0.0,
            f_hat: fin(th[2] / th[0]),
            z1: 0.0,
            z2: 0.0,
            z3: 0.0,
            f_ld: 0.0,
            p2_d: 0.0,
            e_p2: 0.0,
            theta_hat: [fin(th[0]), fin(th[1]), fin(th[2]), fin(th[3]), fin(th[4]), fin(th[5])],
            theta_p_hat: [fin(s.theta_p_hat[0]), fin(s.theta_p_hat[1])],
            fault: Some(fault),
        }
    }
}

fn limits(p: &ControllerParams) -> planner::Limits {
    planner::Limits {
        t_s: p.T_s,
        v_min: p.v_min,
        v_max: p.v_max,
        a_min: p.a_min,
        a_max: p.a_max,
        ff_guard: p.ff_guard,
    }
}

/// One controller sample: the new state and the outputs to apply until the next sample.
///
/// Pure: `state` is not modified, so a caller may preview the outputs and commit the state later.
/// `params` should have passed [`ControllerParams::validate`]; if anything non-finite appears the
/// safe output (u = 0) with `fault` set is returned together with an unchanged state.
pub fn update(p: &ControllerParams, s: &ControllerState, m: &Measurements) -> (ControllerState, Outputs) {
    if !m.is_finite() {
        return (*s, Outputs::safe(s, Fault::NonFiniteInput));
    }
    // The reference is followed only inside the usable stroke.
    let m = &Measurements { x_d: p.stroke().clamp(m.x_d), ..*m };
    match update_inner(p, s, m) {
        Some(r) => r,
        None => (*s, Outputs::safe(s, Fault::NonFiniteInternal)),
    }
}

fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn update_inner(p: &ControllerParams, s: &ControllerState, m: &Measurements) -> Option<(ControllerState, Outputs)> {
    let t = p.T_s;
    // Reference derivatives by backward differences (the only reference input is x_d).
    let first = s.k == 0;
    let xd_dot = if first { 0.0 } else { (m.x_d - s.xd_prev) / t };
    let xd_ddot = if first { 0.0 } else { (xd_dot - s.xd_dot_prev) / t };

    // Planned trajectory (C1, C2) or the raw reference (C3).
    let (x_r, xr_dot, xr_ddot, x_r_next) = match p.mode {
        Mode::C3 => (m.x_d, xd_dot, xd_ddot, Vector2::new(m.x_d, xd_dot)),
        Mode::C1 | Mode::C2 | Mode::Baseline => {
            let xr = planner::into_stroke(&p.stroke(), s.x_r);
            let st = planner::step_in_stroke(&limits(p), &p.stroke(), xr, m.x_d, xd_dot, xd_ddot)?;
            (xr[0], xr[1], st.xr_ddot, st.next)
        }
    };
    let xr_dddot = if first { 0.0 } else { (xr_ddot - s.xr_ddot_prev) / t };
    let traj = motion::Trajectory { x_r, xr_dot, xr_ddot, xr_dddot };

    // The observer runs in every mode: it supplies the velocity when there is no velocity sensor.
    let obs = s.obs.step(p, m.x, m.x_dot, m.p1 * p.A1 - m.p2 * p.A2);
    let m = &Measurements {
        x_dot: match p.velocity_source {
            VelocitySource::Input => m.x_dot,
            VelocitySource::Estimated => obs.v,
        },
        ..*m
    };
    let mut x_r_hist = s.x_r_hist;
    x_r_hist.rotate_right(1);
    x_r_hist[0] = x_r;
    let next = ControllerState {
        x_r_hist,
        x_r: x_r_next,
        xr_ddot_prev: xr_ddot,
        xd_prev: m.x_d,
        xd_dot_prev: xd_dot,
        obs,
        k: s.k.saturating_add(1),
        ..*s
    };
    if p.mode == Mode::Baseline || p.structure == Structure::Flow {
        return flow_update(p, s, next, &traj, m);
    }

    let th = s.theta_hat;
    let thp = s.theta_p_hat;
    let adapt = !matches!(p.mode, Mode::C2);

    // Step 1 (eqs. 20-25).
    let s1 = motion::step1(p, &th, &traj, m.x, m.x_dot, m.p1, m.p2);

    // Pressure loop (eqs. 31-35).
    let p2_d = pressure::p2_desired(p, s1.f_lda);
    let p2d_dot = if first { 0.0 } else { (p2_d - s.p2d_prev) / t };
    let pl = pressure::pressure_loop(p, &thp, p2_d, p2d_dot, m.x, m.x_dot, m.p2, xr_dot, xr_ddot);
    let u_v2 = valve::u_v2(pl.q_v2d, m.p2, p.Ps, p.Pt, p.kv2, p.dP_min);
    // Valve 1 compensates the flow valve 2 can actually deliver (its saturated command), not the
    // unreachable request.
    let q_v2_real = -valve::inflow(u_v2, m.p2, p.Ps, p.Pt, p.kv2, p.dP_min);

    // Adaptation of theta1..theta3 first: their rate enters dF_Ld/dt (eq. 26), and their regressor
    // entries in phi3 do not depend on Q_v1da.
    let zero6 = SVector::<f64, 6>::zeros();
    let (gamma, w3) = match p.structure {
        Structure::Printed => (p.gamma, p.w3),
        // Adapt on tau2 alone: the z3 part (weighted by dF_Ld/dx2 ~ -2e4 N*s/m) dominates otherwise.
        Structure::DelayRobust | Structure::Flow => (p.gamma, 0.0),
    };
    let gamma = if adapt { gamma } else { zero6 };
    let tau2 = s1.phi2 * s1.z2;
    // phi3 entries 0..2 only (for the rate used inside dF_Ld/dt).
    let z3_pre = s1.f_l - s1.f_ld;
    let phi3_head =
        SVector::<f64, 6>::from([s1.z2 - s1.df_dx2 * s1.f_l, s1.df_dx2 * m.x_dot, -s1.df_dx2, 0.0, 0.0, 0.0]);
    let tau_head = tau2 + phi3_head * (w3 * z3_pre);
    let th_head = projection::project(&th, &gamma, &tau_head, t, &p.theta_min, &p.theta_max);
    let mut th_dot = (th_head - th) / t;
    for i in 3..6 {
        th_dot[i] = 0.0;
    }
    let df_adapt = motion::df_ld_dt_adaptation(&s1, &th, &th_dot, m.x_dot);
    let df_ref = motion::df_ld_dt_reference(p, &th, &traj);

    // Step 2 (eqs. 26-30).
    let s2 = motion::step2(
        p,
        &th,
        &traj,
        &s1,
        &motion::Step2Inputs { x2: m.x_dot, x1: m.x, q_v2d: q_v2_real, df_adapt, df_ref },
    );
    let u_v1 = valve::u_v1(s2.q_v1d, m.p1, p.Ps, p.Pt, p.kv1, p.dP_min);

    // Full adaptation, eq. (19): tau = tau2 + w3*phi3*z3 (Printed) or tau2 (DelayRobust).
    let tau = tau2 + s2.phi3 * (w3 * s2.z3);
    let th_new = projection::project(&th, &gamma, &tau, t, &p.theta_min, &p.theta_max);
    let gamma_p = if adapt { p.gamma_p } else { SVector::<f64, 2>::zeros() };
    let tau_p = pl.phi_p2 * pl.e_p2;
    let thp_new = projection::project(&thp, &gamma_p, &tau_p, t, &p.theta_p_min, &p.theta_p_max);

    let f_hat = th_new[2] / th_new[0];
    let ok = [u_v1, u_v2, x_r, xr_dot, xr_ddot, f_hat, s1.z1, s1.z2, s2.z3, s1.f_ld, p2_d, pl.e_p2, xr_dddot]
        .iter()
        .all(|v| v.is_finite())
        && all_finite(&th_new)
        && all_finite(&thp_new)
        && all_finite(&x_r_next);
    if !ok {
        return None;
    }
    let new_state = ControllerState { p2d_prev: p2_d, theta_hat: th_new, theta_p_hat: thp_new, ..next };
    let out = Outputs {
        u_v1,
        u_v2,
        x_r,
        x_r_dot: xr_dot,
        x_r_ddot: xr_ddot,
        f_hat,
        z1: s1.z1,
        z2: s1.z2,
        z3: s2.z3,
        f_ld: s1.f_ld,
        p2_d,
        e_p2: pl.e_p2,
        theta_hat: [th_new[0], th_new[1], th_new[2], th_new[3], th_new[4], th_new[5]],
        theta_p_hat: [thp_new[0], thp_new[1]],
        fault: None,
    };
    Some((new_state, out))
}

/// The Flow structure (C1, C2, C3) and the mode-4 baseline, after the planner and the observer.
fn flow_update(
    p: &ControllerParams,
    s: &ControllerState,
    next: ControllerState,
    traj: &motion::Trajectory,
    m: &Measurements,
) -> Option<(ControllerState, Outputs)> {
    let baseline = p.mode == Mode::Baseline;
    // C2 has no load estimate (it keeps theta_hat_0); C1, C3 take the observer's, within the bounds of theta3.
    let estimate = !matches!(p.mode, Mode::C2);
    let th1 = s.theta_hat[0];
    let mut th = s.theta_hat;
    if estimate {
        let f_obs = next.obs.f_hat(p);
        th[2] = (f_obs * th1).clamp(p.theta_min[2], p.theta_max[2]);
    }
    let f_hat = th[2] / th1;
    // The measured x is meas_delay samples old: compare it with the plan of that sample.
    let x_r_meas = next.x_r_hist[(p.meas_delay as usize).min(params::MAX_MEAS_DELAY)];
    let plan = flow::Plan { x_r: traj.x_r, x_r_meas, xr_dot: traj.xr_dot, xr_ddot: traj.xr_ddot };
    let f_used = if baseline { 0.0 } else { f_hat };
    let f_prev = if baseline { 0.0 } else { s.theta_hat[2] / th1 };
    let o = flow::flow_law(p, s.psi, &plan, m.x, m.p1, m.p2, f_used, f_prev, s.obs.f_l_prev, s.z1_f, estimate, baseline);
    let z2 = m.x_dot - (traj.xr_dot - p.kx * o.z1);
    let ok = [o.u_v1, o.u_v2, f_hat, o.z1, z2, o.z3, o.f_ld, o.p2_d, o.e_p2, o.psi[0], o.psi[1], o.z1_f, next.obs.x, next.obs.v, next.obs.d]
        .iter()
        .all(|v| v.is_finite())
        && all_finite(&next.x_r);
    if !ok {
        return None;
    }
    let state = ControllerState { theta_hat: th, psi: o.psi, p2d_prev: o.p2_d, z1_f: o.z1_f, ..next };
    let out = Outputs {
        u_v1: o.u_v1,
        u_v2: o.u_v2,
        x_r: traj.x_r,
        x_r_dot: traj.xr_dot,
        x_r_ddot: traj.xr_ddot,
        f_hat,
        z1: o.z1,
        z2,
        z3: o.z3,
        f_ld: o.f_ld,
        p2_d: o.p2_d,
        e_p2: o.e_p2,
        theta_hat: [th[0], th[1], th[2], th[3], th[4], th[5]],
        theta_p_hat: [s.theta_p_hat[0], s.theta_p_hat[1]],
        fault: None,
    };
    Some((state, out))
}
