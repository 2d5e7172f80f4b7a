//! What every law shares at a sample: the reference's backward differences, the constrained planner
//! (Section 3.1) and the load/velocity observer. The law then turns the planned motion into valve commands.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::observer::Observer;
use crate::params::{ControllerParams, Mode, ReferenceMode, VelocitySource, MAX_MEAS_DELAY};
use crate::reference::{RefParams, RefState};
use crate::{planner, Measurements};

/// Planned trajectory at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    /// x_r \[m\].
    pub x_r: f64,
    /// xr_dot [m/s].
    pub xr_dot: f64,
    /// xr_ddot [m/s^2].
    pub xr_ddot: f64,
    /// xr_dddot (jerk) [m/s^3], needed by dF_Ld/dt|reference in eq. (26).
    pub xr_dddot: f64,
}

/// State of the shared part: plain data, serializable, copyable.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Common {
    /// Planner state [x_r, xr_dot] at the coming sample [m, m/s], eq. (8).
    pub x_r: Vector2<f64>,
    /// Planned acceleration of the previous sample [m/s^2] (for the jerk in dF_Ld/dt).
    pub xr_ddot_prev: f64,
    /// Previous reference sample x_d(k-1) \[m\] (backward differences).
    pub xd_prev: f64,
    /// Previous differenced reference velocity xd_dot(k-1) [m/s].
    pub xd_dot_prev: f64,
    /// The reference estimate the planner follows ([`crate::reference`]).
    pub reference: RefState,
    /// Number of completed samples.
    pub k: u64,
    /// Load/velocity observer ([`crate::observer`]).
    pub obs: Observer,
    /// Planned positions of the last samples, newest first \[m\] (compared with a delayed measurement).
    pub x_r_hist: [f64; MAX_MEAS_DELAY + 1],
}

/// What the shared part hands to the law at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Whether this is the first sample (differences are zero there).
    pub first: bool,
    /// The planned motion.
    pub traj: Trajectory,
    /// The measurements, with x_dot taken from the observer when `velocity_source` = Estimated.
    pub m: Measurements,
    /// The planned position at the instant the position measurement was taken \[m\] (`meas_delay`).
    pub x_r_meas: f64,
    /// The observer's load estimate after this sample \[N\].
    pub f_obs: f64,
    /// Hydraulic force F_L = P1*A1 - P2*A2 of the previous sample \[N\].
    pub f_l_prev: f64,
}

/// Chamber volumes V1, V2 [m^3] (eq. 2), floored at a tenth of the dead volumes so a position
/// measurement beyond the stroke cannot flip their sign.
pub fn volumes(p: &ControllerParams, x1: f64) -> (f64, f64) {
    let v1 = (p.V01 + p.A1 * x1).max(0.1 * p.V01);
    let v2 = (p.V02 + p.A2 * (p.x_max - x1)).max(0.1 * p.V02);
    (v1, v2)
}

/// One sample `t` \[s\] of a first-order low-pass with corner `w` [rad/s] from `prev` towards the input `x`,
/// exactly discretized (pole exp(-w*t)); `w` = 0 is no filter and returns `x`.
#[inline]
pub fn low_pass(prev: f64, x: f64, w: f64, t: f64) -> f64 {
    if w > 0.0 {
        let a = libm::exp(-w * t);
        a * prev + (1.0 - a) * x
    } else {
        x
    }
}

/// The planned position `d` samples before the newest entry of `hist` (newest first), interpolated
/// between samples and limited to the history's length \[m\].
#[inline]
fn planned_at(hist: &[f64; MAX_MEAS_DELAY + 1], d: f64) -> f64 {
    let d = d.clamp(0.0, MAX_MEAS_DELAY as f64);
    let i = libm::floor(d) as usize;
    let f = d - i as f64;
    if f == 0.0 || i >= MAX_MEAS_DELAY {
        hist[i.min(MAX_MEAS_DELAY)]
    } else {
        hist[i] + f * (hist[i + 1] - hist[i])
    }
}

impl Common {
    /// At the first sample: the planner starts at the measured position and (clipped) velocity, and the
    /// difference memories at the first x_d, so neither creates a jump.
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
        Common {
            x_r,
            xr_ddot_prev: 0.0,
            xd_prev: fin(first.x_d),
            xd_dot_prev: 0.0,
            reference: RefState::new(fin(first.x_d)),
            k: 0,
            obs: Observer::new(p, fin(first.x), v0, f_l),
            x_r_hist: [x_r[0]; MAX_MEAS_DELAY + 1],
        }
    }

    /// The shared part of one sample with finite measurements `m` (x_d inside the usable stroke in
    /// position mode) whose inputs are `age` \[s\] old (set at a communication point that long before the
    /// sample instant): the next shared state and what the law reads. `None` if a value is not finite.
    // Inlined into `update`: its result is then built in the next state, not copied there.
    #[inline(always)]
    pub fn step(&self, p: &ControllerParams, m: &Measurements, age: f64) -> Option<(Common, Sample)> {
        let t = p.T_s;
        let age = if age.is_finite() { age } else { 0.0 };
        // Backward differences of x_d (C3 follows them as the paper's comparison requires).
        let first = self.k == 0;
        let xd_dot = if first { 0.0 } else { (m.x_d - self.xd_prev) / t };
        let xd_ddot = if first { 0.0 } else { (xd_dot - self.xd_dot_prev) / t };
        // The reference the planner follows: differences where they can be trusted, else an estimate.
        let rp = RefParams {
            t_s: t,
            w: p.ref_w,
            jerk: p.ref_jerk,
        };
        let (reference, r) = self.reference.step(&rp, self.k as f64 * t, age, m.x_d);

        // Planned trajectory (C1, C2, mode 4), the raw reference (C3) or the integrated velocity command.
        let (x_r, xr_dot, xr_ddot, x_r_next) = if p.reference_mode == ReferenceMode::Velocity {
            let xr = planner::into_stroke(&p.stroke(), self.x_r);
            let st = planner::step_velocity(&p.limits(), &p.stroke(), xr, m.x_d)?;
            (xr[0], xr[1], st.xr_ddot, st.next)
        } else if p.mode.plans() {
            let xr = planner::into_stroke(&p.stroke(), self.x_r);
            let x_ref = p.stroke().clamp(r.x);
            let st = planner::step_in_stroke(
                &p.limits(),
                &p.stroke(),
                xr,
                x_ref,
                r.v,
                r.a,
                r.catch_up(p.ref_w),
                r.band(p.ref_w, p.a_max - p.a_min),
            )?;
            (xr[0], xr[1], st.xr_ddot, st.next)
        } else {
            (m.x_d, xd_dot, xd_ddot, Vector2::new(m.x_d, xd_dot))
        };
        let xr_dddot = if first { 0.0 } else { (xr_ddot - self.xr_ddot_prev) / t };
        let traj = Trajectory {
            x_r,
            xr_dot,
            xr_ddot,
            xr_dddot,
        };

        // The observer runs in every mode: it supplies the velocity when there is no velocity sensor.
        let obs = self.obs.step(p, m.x, m.x_dot, m.p1 * p.A1 - m.p2 * p.A2);
        let m = Measurements {
            x_dot: match p.velocity_source {
                VelocitySource::Input => m.x_dot,
                VelocitySource::Estimated => obs.v,
            },
            ..*m
        };
        let mut x_r_hist = self.x_r_hist;
        x_r_hist.rotate_right(1);
        x_r_hist[0] = x_r;
        let finite = [
            x_r,
            xr_dot,
            xr_ddot,
            xr_dddot,
            x_r_next[0],
            x_r_next[1],
            obs.x,
            obs.v,
            obs.d,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            return None;
        }
        let next = Common {
            x_r: x_r_next,
            xr_ddot_prev: xr_ddot,
            xd_prev: m.x_d,
            xd_dot_prev: xd_dot,
            reference,
            k: self.k.saturating_add(1),
            obs,
            x_r_hist,
        };
        let x_r_meas = planned_at(&x_r_hist, p.meas_delay as f64 + age / t);
        let sample = Sample {
            first,
            traj,
            m,
            x_r_meas,
            f_obs: obs.f_hat(p),
            f_l_prev: self.obs.f_l_prev,
        };
        Some((next, sample))
    }

    /// The shared part of a sample while the controller is disabled, with finite measurements `m`: the
    /// planner holds at the measured position (inside the usable stroke) at rest and the difference
    /// memories at x_d, so the plan starts from there, at rest, once enabled; the observer keeps running.
    pub fn held(&self, p: &ControllerParams, m: &Measurements) -> Option<Common> {
        let x = p.stroke().clamp(m.x);
        let obs = self.obs.step(p, m.x, m.x_dot, m.p1 * p.A1 - m.p2 * p.A2);
        let next = Common {
            x_r: Vector2::new(x, 0.0),
            xr_ddot_prev: 0.0,
            xd_prev: m.x_d,
            xd_dot_prev: 0.0,
            // The reference's estimate starts anew at x_d, at rest, as at the first sample.
            reference: RefState::new_at(m.x_d, self.k as f64 * p.T_s),
            k: self.k.saturating_add(1),
            obs,
            x_r_hist: [x; MAX_MEAS_DELAY + 1],
        };
        next.check().ok().map(|_| next)
    }

    /// Invariants of a restored shared state.
    pub fn check(&self) -> Result<(), &'static str> {
        let finite = self.x_r.iter().chain(self.x_r_hist.iter()).all(|x| x.is_finite())
            && [
                self.xr_ddot_prev,
                self.xd_prev,
                self.xd_dot_prev,
                self.obs.x,
                self.obs.v,
                self.obs.d,
                self.obs.f_l_prev,
            ]
            .iter()
            .all(|x| x.is_finite())
            && self.reference.is_finite();
        if finite {
            Ok(())
        } else {
            Err("the planner or observer state holds a non-finite value")
        }
    }
}
