//! Constrained trajectory planner, paper Section 3.1, eqs. (7)-(18).
//!
//! A discrete-time nonlinear filter (two integrators, eq. (7)) whose input is chosen by a sliding-mode
//! law so that the planned trajectory x_r reaches the reference x_d in minimum time while
//! `a_min <= xr_ddot <= a_max` and `v_min <= xr_dot <= v_max` (eq. (6)).
//!
//! The paper omits the law for delta in eq. (17). We use the discrete time-optimal filter of Zanasi,
//! Guarino Lo Bianco and Tonielli (Automatica 2000), extended to asymmetric bounds with the
//! reference acceleration fed forward (eq. (18)); the velocity clip includes that fed-forward
//! acceleration, otherwise xr_dot would overshoot v_max by T*xd_ddot for one sample.

use nalgebra::{Matrix2, Vector2};

/// Planner bounds and sample time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Sample time T \[s\].
    pub t_s: f64,
    /// Velocity bounds [m/s] (v_min < 0 < v_max).
    pub v_min: f64,
    /// Upper velocity bound [m/s].
    pub v_max: f64,
    /// Acceleration bounds [m/s^2] (a_min < 0 < a_max).
    pub a_min: f64,
    /// Upper acceleration bound [m/s^2].
    pub a_max: f64,
    /// Feedforward guard g [-]: xd_ddot is clamped into [(1-g)*a_min, (1-g)*a_max].
    pub ff_guard: f64,
}

/// Position error below which the filter counts as on the reference \[m\] (rounding level).
pub const SNAP_X: f64 = 1e-12;
/// Velocity error below which the filter counts as on the reference [m/s] (rounding level).
pub const SNAP_V: f64 = 1e-12;

/// One planner step: the acceleration chosen at sample j and the state at sample j+1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanStep {
    /// xr_ddot(j) = v(j) + xd_ddot(j) [m/s^2], eq. (18); applied over [jT, (j+1)T].
    pub xr_ddot: f64,
    /// v(j) [m/s^2], eq. (17).
    pub v: f64,
    /// The filter state [x_r, xr_dot] at sample j+1 [m, m/s], eq. (8).
    pub next: Vector2<f64>,
}

/// A_c of eq. (9).
pub fn a_c(t: f64) -> Matrix2<f64> {
    Matrix2::new(1.0, t, 0.0, 1.0)
}

/// B_c of eq. (9) (trapezoidal position update of eq. (7)).
pub fn b_c(t: f64) -> Vector2<f64> {
    Vector2::new(0.5 * t * t, t)
}

/// W^-1 of eqs. (13)-(14), written out: W = [[T^2, -T^2/2], [0, T]].
pub fn w_inv(t: f64) -> Matrix2<f64> {
    Matrix2::new(1.0 / (t * t), 0.5 / t, 0.0, 1.0 / t)
}

fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Sliding variable delta of eq. (17) for the transformed error eta = W^-1 y (eq. (14)).
///
/// `ap`, `am` > 0 are the acceleration margins left above and below the fed-forward reference
/// acceleration; `d1`, `d2` bound delta so that the next planned velocity stays within limits.
fn delta(eta: Vector2<f64>, ap: f64, am: f64, d1: f64, d2: f64) -> f64 {
    let (eta1, eta2) = (eta[0], eta[1]);
    // y ahead of the reference: the final (braking) phase accelerates positively, bounded by ap.
    let a = if eta1 >= 0.0 { ap } else { am };
    // Number of samples of the braking phase (Zanasi et al. 2000, eq. for m).
    let m = libm::floor((1.0 + libm::sqrt(1.0 + 8.0 * libm::fabs(eta1) / a)) / 2.0);
    let d_mt = eta2 + eta1 / m + a * (m - 1.0) / 2.0 * sgn(eta1);
    // Velocity clip: v must not take xr_dot beyond [v_min, v_max] at the next sample.
    d1.max(d_mt.min(d2))
}

/// Where a plan counts as on an estimated reference: within `x` \[m\] and `v` [m/s] of it.
///
/// There the filter's acceleration margins above and below the fed-forward reference acceleration are
/// both the smaller one. An estimate's position and velocity scatter around the reference's, and the
/// filter answers each deviation at once with its margin. Near an acceleration limit the margins
/// differ tenfold (0.1 against 1.9 m/s^2 for a reference at 0.9 m/s^2 with limits of +-1 m/s^2), so
/// the deviations that the large margin corrects in a sample take the small one many samples: the
/// plan drifts behind while the reference accelerates and ahead while it brakes, by millimetres. With
/// equal margins the scatter is corrected alike in both directions and averages out. Beyond the band
/// (catching up after a start, a hold or a jump) the full margins apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Position band \[m\].
    pub x: f64,
    /// Velocity band [m/s].
    pub v: f64,
}

impl Band {
    /// No band: the full margins everywhere (an exact reference; an estimated one has `v` > 0).
    pub const NONE: Band = Band { x: 0.0, v: 0.0 };
}

/// One step of the constrained filter from state `xr = [x_r(j), xr_dot(j)]` towards the reference
/// `(x_d(j), xd_dot(j), xd_ddot(j))`.
///
/// Returns `None` only if an intermediate value is not finite.
pub fn step(lim: &Limits, xr: Vector2<f64>, x_d: f64, xd_dot: f64, xd_ddot: f64) -> Option<PlanStep> {
    step_banded(lim, xr, x_d, xd_dot, xd_ddot, Band::NONE)
}

/// [`step`] with equal acceleration margins within `band` of the reference.
pub fn step_banded(
    lim: &Limits,
    xr: Vector2<f64>,
    x_d: f64,
    xd_dot: f64,
    xd_ddot: f64,
    band: Band,
) -> Option<PlanStep> {
    let t = lim.t_s;
    let g = 1.0 - lim.ff_guard;
    // Infeasible reference accelerations (e.g. a jump seen through differences) are clamped so the
    // margins ap, am stay strictly positive; the filter absorbs the rest.
    let xd_ddot = xd_ddot.clamp(g * lim.a_min, g * lim.a_max);
    let mut ap = lim.a_max - xd_ddot;
    let mut am = xd_ddot - lim.a_min;
    // Error of eq. (10) and its transform, eq. (14).
    let r = Vector2::new(x_d, xd_dot);
    let y = xr - r;
    if libm::fabs(y[0]) < band.x && libm::fabs(y[1]) < band.v {
        let m = ap.min(am);
        ap = m;
        am = m;
    }
    // Snapping needs the reference's next velocity within the bounds, which near a stroke end shrink
    // below the reference's own speed.
    let v_ref_next = xd_dot + t * xd_ddot;
    let feasible = v_ref_next <= lim.v_max && v_ref_next >= lim.v_min;
    if feasible && libm::fabs(y[0]) <= SNAP_X && libm::fabs(y[1]) <= SNAP_V {
        // On the reference up to rounding: follow it exactly. Without this the sliding law keeps
        // correcting rounding residues (|v| ~ 1e-80) instead of resting at v = 0.
        let next = a_c(t) * r + b_c(t) * xd_ddot;
        return finite(PlanStep {
            xr_ddot: xd_ddot,
            v: 0.0,
            next,
        });
    }
    let eta = w_inv(t) * y;
    let d1 = eta[1] - (lim.v_max - xd_dot - t * xd_ddot) / t;
    let d2 = eta[1] - (lim.v_min - xd_dot - t * xd_ddot) / t;
    let dl = delta(eta, ap, am, d1, d2);
    // Eq. (17) with signed bounds: v in [-am, ap], so xr_ddot in [a_min, a_max].
    let v = if dl >= 0.0 {
        -am * sat(dl / am)
    } else {
        -ap * sat(dl / ap)
    };
    let xr_ddot = xd_ddot + v;
    // Eq. (8) with eq. (7)'s trapezoidal position update.
    let next = a_c(t) * xr + b_c(t) * xr_ddot;
    finite(PlanStep { xr_ddot, v, next })
}

/// The usable stroke [lo, hi] \[m\]: the planned position never leaves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    pub lo: f64,
    pub hi: f64,
}

impl Stroke {
    /// `x` clamped into the stroke (NaN stays NaN).
    pub fn clamp(&self, x: f64) -> f64 {
        if x < self.lo {
            self.lo
        } else if x > self.hi {
            self.hi
        } else {
            x
        }
    }

    pub fn contains(&self, x: f64) -> bool {
        x >= self.lo && x <= self.hi
    }
}

/// The largest velocity at the next sample from which the filter, starting at distance `dist` \[m\]
/// before a stroke end with velocity `v` towards it and braking with `a` > 0 from then on, still
/// stops at the end. Motion under piecewise-constant acceleration is exact, so braking from a state on
/// the curve v^2 = 2*a*dist follows it to rest: with u the next velocity and the trapezoidal position
/// update, u^2 <= 2*a*(dist - T*(v + u)/2) gives u <= (-a*T + sqrt(a^2*T^2 + 8*a*dist - 4*a*T*v))/2.
fn v_stop(dist: f64, v: f64, a: f64, t: f64) -> f64 {
    let arg = a * a * t * t + 8.0 * a * dist - 4.0 * a * t * v;
    if arg <= 0.0 {
        0.0
    } else {
        (0.5 * (libm::sqrt(arg) - a * t)).max(0.0)
    }
}

/// `xr` with its position moved into the stroke (a plan that starts outside it starts at its edge).
pub fn into_stroke(stroke: &Stroke, xr: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(stroke.clamp(xr[0]), xr[1])
}

/// Where the reference comes to rest if it brakes at the planner's own limit from its state at the next
/// sample (the acceleration clamped as [`step`] clamps it) \[m\]; `None` while it is not braking
/// (accelerating or cruising: a reference that keeps its speed must be caught in minimum time, and
/// bounding the plan by a stop that is not coming would slow that down). A braking reference within the
/// limits stops there or further on, so a plan that can stop before this point never passes the
/// reference's set-point; a reference at rest is its own stop point.
pub fn stop_point(lim: &Limits, x_d: f64, xd_dot: f64, xd_ddot: f64) -> Option<f64> {
    let t = lim.t_s;
    let g = 1.0 - lim.ff_guard;
    let a = xd_ddot.clamp(g * lim.a_min, g * lim.a_max);
    let v = xd_dot + t * a;
    let x = x_d + t * xd_dot + 0.5 * t * t * a;
    let braking = v * a < 0.0 || (v == 0.0 && a == 0.0);
    if !braking {
        None
    } else if v >= 0.0 {
        Some(x + v * v / (-2.0 * lim.a_min))
    } else {
        Some(x - v * v / (2.0 * lim.a_max))
    }
}

/// Share of the braking limit at which the plan brakes for an estimated reference's stop point. The stop
/// point x + v^2/(2a) moves by v/a times the estimate's velocity error, about 9 mm each way in Case 3 with x_d
/// in whole millimetres (0.6 m/s braking at 1 m/s^2, 15 mm/s of scatter). Braking for it at 0.8 of the
/// limit keeps a fifth of the deceleration to take back a jump towards the plan of a fifth of the braking
/// distance (11 mm at 0.3 m/s); at (1 - ff_guard) every forward jump is followed and the backward ones are
/// not, and the plan passed the stop by 5.3 mm.
pub const ESTIMATE_BRAKE: f64 = 0.8;

/// Slack of the stop-point bound \[m\]: on the reference the bound is met with equality, and rounding must
/// not make it bind (it lets the plan pass the stop point by at most this much).
const STOP_SLACK: f64 = 1e-9;

/// [`step`] kept inside `stroke` and behind the reference's stop point. The reference is expected
/// clamped into the stroke already. The velocity limits shrink to what full braking (a_min upwards,
/// a_max downwards) can still stop in time
///
/// * before each end of the stroke, so the plan decelerates before an end instead of overshooting it
///   when the reference stops abruptly (the end of a ramp);
/// * before the reference's [`stop_point`]: always while the reference is at rest, and while it brakes
///   once the plan is more than `catch_up` \[m\] behind it. So a plan that is catching up (after a hold, a
///   disabled spell, a reference faster than v_max) brakes for where the reference comes to rest, not
///   only for its speed: the tracking law alone, with the reference braking near the limit, has almost
///   no acceleration left to close the velocity gap and passes the set-point. A plan on the reference
///   is left to the tracking law: its stop point equals the reference's, and the bound would brake on
///   every small error of the reference's velocity (times v/a in the stop point). The controller passes
///   [`crate::reference::RefSample::catch_up`]. For a braking reference the bound brakes at
///   (1 - ff_guard) of the limit (for a set-point at the full limit), so the plan keeps ff_guard of its
///   deceleration for a stop point that comes closer: an estimated reference's stop point jitters with
///   its velocity, and a plan that followed every forward jitter at full braking could not take the
///   backward ones back.
///
/// Within `band` of the reference the acceleration margins are equal ([`Band`]); a band other than
/// [`Band::NONE`] also marks an estimated reference, whose stop point is braked for at [`ESTIMATE_BRAKE`].
#[allow(clippy::too_many_arguments)]
pub fn step_in_stroke(
    lim: &Limits,
    stroke: &Stroke,
    xr: Vector2<f64>,
    x_d: f64,
    xd_dot: f64,
    xd_ddot: f64,
    catch_up: f64,
    band: Band,
) -> Option<PlanStep> {
    let t = lim.t_s;
    let mut up = v_stop(stroke.hi - xr[0], xr[1], -lim.a_min, t);
    let mut down = v_stop(xr[0] - stroke.lo, -xr[1], lim.a_max, t);
    let behind = (x_d - xr[0]) * sgn(xd_dot);
    let at_rest = xd_dot == 0.0 && xd_ddot == 0.0;
    if let Some(s) = stop_point(lim, x_d, xd_dot, xd_ddot).filter(|_| at_rest || behind > catch_up) {
        let s = stroke.clamp(s);
        // A set-point's stop point is exact: brake for it at the full limit (in minimum time).
        let k = if at_rest {
            1.0
        } else if band.v > 0.0 {
            ESTIMATE_BRAKE.min(1.0 - lim.ff_guard)
        } else {
            1.0 - lim.ff_guard
        };
        up = up.min(v_stop(s - xr[0] + STOP_SLACK, xr[1], -lim.a_min * k, t));
        down = down.min(v_stop(xr[0] - s + STOP_SLACK, -xr[1], lim.a_max * k, t));
    }
    let l = Limits {
        v_max: lim.v_max.min(up),
        v_min: lim.v_min.max(-down),
        ..*lim
    };
    let mut st = step_banded(&l, xr, x_d, xd_dot, xd_ddot, band)?;
    // Braking exactly along the curve can land a rounding error beyond the end.
    st.next[0] = stroke.clamp(st.next[0]);
    Some(st)
}

fn finite(s: PlanStep) -> Option<PlanStep> {
    if s.xr_ddot.is_finite() && s.next[0].is_finite() && s.next[1].is_finite() {
        Some(s)
    } else {
        None
    }
}

/// One step of the velocity-command mode from `xr = [x_r(j), xr_dot(j)]`: the planned velocity moves
/// towards the command `v_cmd` [m/s] as fast as the acceleration bounds allow, within the velocity
/// bounds and within what full braking can still stop before each end of `stroke` (the same bound as
/// [`step_in_stroke`]), so a command into an end brakes in time and stops at the end, never past it.
pub fn step_velocity(lim: &Limits, stroke: &Stroke, xr: Vector2<f64>, v_cmd: f64) -> Option<PlanStep> {
    let t = lim.t_s;
    let up = v_stop(stroke.hi - xr[0], xr[1], -lim.a_min, t);
    let down = v_stop(xr[0] - stroke.lo, -xr[1], lim.a_max, t);
    let v_target = v_cmd.clamp(lim.v_min, lim.v_max).clamp(-down, up);
    let xr_ddot = ((v_target - xr[1]) / t).clamp(lim.a_min, lim.a_max);
    let mut next = a_c(t) * xr + b_c(t) * xr_ddot;
    next[0] = stroke.clamp(next[0]);
    if next[0] == stroke.hi && next[1] > 0.0 || next[0] == stroke.lo && next[1] < 0.0 {
        // At an end: no further motion into it.
        next[1] = 0.0;
    }
    finite(PlanStep { xr_ddot, v: 0.0, next })
}
