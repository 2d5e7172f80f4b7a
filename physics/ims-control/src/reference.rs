//! What the planner is given as the reference: x_d and its velocity and acceleration at the sample
//! instant, estimated from the samples the controller actually receives.
//!
//! Real references are held (a PLC or HMI writing at its own rate), quantized (a set-point in whole
//! millimetres), noisy (an analogue command) or refreshed by the master on another grid than T_s. Their
//! backward differences are then bursts of huge velocity and acceleration. So each sample is judged:
//!
//! * *Timestamps.* A sample carries the time its value was taken: the sample instant minus the known age
//!   of the inputs (the time since the communication point they were set at). A sample with the same
//!   timestamp as the previous one (an update inside a long communication step) brings no new value: the
//!   estimate is only carried forward to the sample instant.
//! * *Trusted differences.* Over the last four new samples the divided differences give the velocity,
//!   the acceleration and the jerk; a sample whose jerk exceeds `ref_jerk` is rough. With at most
//!   [`ROUGH_MAX`] rough samples among the last 64 (a piecewise-smooth reference: one kink or jump at a
//!   time) and no hold, the differences are used as before (bit for bit on T_s's grid: the paper's).
//! * *Estimate.* Otherwise a tracking filter on the samples takes over: a discrete current estimator of a
//!   triple integrator (position, velocity, acceleration of the reference), every pole at
//!   exp(-ref_w*dt) for the time dt between new samples, so it is exact for references of constant
//!   acceleration and lags only with their jerk. While the differences are trusted and smooth its state
//!   is set from them, so switching between the two creates no jump.
//! * *Holds.* When the value changes every n new samples twice in a row (2 <= n <= [`HOLD_MAX`]), or once
//!   after a rest, and the changes are not those of a quantized reference (three equal steps, the value a
//!   multiple of them), the reference is held by its writer: the planner is given the parabola through
//!   its last three values, one writer's period apart, evaluated half a period late (the mean age of a held
//!   value), so the plan follows the reference half a hold late. Its error is of the order of the jerk
//!   times the period cubed, where the filter fed the staircase lagged by the period times the speed. The
//!   parabola is not followed back beyond its vertex (a stop), and a value that outlasts the period by more
//!   than a sample is a rest. The filter keeps being fed the mean of the last n samples (which removes the
//!   staircase's sawtooth exactly), ready for when the hold ends.
//! * *Missed updates.* The first repetition of a value that changed at every sample before, outside a
//!   hold, is not fed to the filter; a value repeated twice or more is a constant reference and fed as such.
//! * *Set-points.* A constant value is a rest once it outlasts twice the run before it (at once after values
//!   that changed at every sample, or after a rest): its differences are zero and trusted, so the planner
//!   stops on it. Until then, a value the estimate has passed in the direction of motion is given to the
//!   planner at rest, and so is the value of a quantized reference whose estimate brakes to a stop within
//!   one quantum past it (it stops there or at the next value, which releases the plan). A noisy reference
//!   at rest (no significant slope over the last [`HOLD_MAX`] samples) holds one position.
//! * *Leaving a level.* A value exactly equal over the last [`HOLD_MAX`] samples that changes (a quantized
//!   reference starting to move, a noise-free set-point stepping) moves from then on: the estimate starts
//!   at rest half-way between the two values, which the reference crossed during the last interval, and no
//!   rest is taken before the window has seen [`HOLD_MAX`] samples of the motion.
//! * *The planner's band.* The tracking filter's estimate of a moving reference scatters; within its
//!   [`RefSample::band`] the planner corrects the scatter with equal margins ([`crate::planner::Band`]).

use serde::{Deserialize, Serialize};

use crate::planner::Band;

/// Longest hold the moving mean removes, and the window of the rest test [new samples] (80 ms at
/// T_s = 5 ms).
pub const HOLD_MAX: usize = 16;

/// Most rough samples (differenced jerk beyond `ref_jerk`) among the last 64 for the reference to
/// still count as exact: one kink of a piecewise-smooth reference makes three, one jump four.
pub const ROUGH_MAX: u32 = 8;

/// Two timestamps closer than this fraction of T_s are the same communication point.
const SAME_TIME: f64 = 1e-6;

/// Rest test: a slope within this many standard errors of zero is no motion ...
const REST_IN: f64 = 3.0;
/// ... and one beyond this many is motion again.
const REST_OUT: f64 = 5.0;

/// Reference velocity and acceleration as the planner uses them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample {
    /// x_d at the sample instant \[m\].
    pub x: f64,
    /// xd_dot [m/s].
    pub v: f64,
    /// xd_ddot [m/s^2].
    pub a: f64,
    /// Whether the reference's own differences were used (false: an estimate).
    pub trusted: bool,
    /// Whether this is the tracking filter's estimate of a moving reference (not its differences, not a
    /// held reference's parabola, not a set-point): its velocity carries the estimate's noise, which
    /// the planner corrects alike in both directions ([`crate::planner::Band`]).
    pub estimated: bool,
}

impl RefSample {
    /// How far behind this reference the plan must be for the planner's stop-point bound to apply while
    /// the reference brakes \[m\] (see `planner::step_in_stroke`): the distance the reference covers in
    /// the estimate's time constant 1/w (`w` [rad/s]). Closer than that, the plan is tracking, not
    /// catching up, and the stop point (the reference's position plus v^2/2a) moves by v/a times any
    /// error of its velocity: an estimate's, or the step from one held input's extrapolation to the next.
    pub fn catch_up(&self, w: f64) -> f64 {
        libm::fabs(self.v) / w
    }

    /// Where the planner counts as on this reference ([`Band`]): for the tracking filter's estimate,
    /// the velocity that the planner's acceleration range `a_span` = a_max - a_min [m/s^2] changes in the
    /// estimate's time constant 1/w (`w` [rad/s]), and the distance that velocity covers in 1/w, or the
    /// [`RefSample::catch_up`] distance if that is shorter; no band for any other reference. Wider, a plan
    /// catching up a reference that brakes into a stop (Case 3's, faster than v_max) would brake with the
    /// smaller margin and pass the stop.
    pub fn band(&self, w: f64, a_span: f64) -> Band {
        if self.estimated {
            Band {
                x: self.catch_up(w).min(a_span / (w * w)),
                v: a_span / w,
            }
        } else {
            Band::NONE
        }
    }
}

/// Parameters of the reference estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefParams {
    /// Controller sample time T_s \[s\].
    pub t_s: f64,
    /// Bandwidth of the tracking filter [rad/s].
    pub w: f64,
    /// Largest jerk of the differenced reference that is still trusted [m/s^3].
    pub jerk: f64,
}

/// What the estimate remembers: plain data.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefState {
    /// The last four new samples, newest first \[m\].
    pub z: [f64; 4],
    /// Their timestamps, newest first \[s\] (time since the first sample).
    pub tz: [f64; 4],
    /// New samples seen (saturating at 4).
    pub n: u32,
    /// Previous differenced velocity on T_s's grid [m/s] (the paper's backward difference).
    pub v_prev: f64,
    /// Filter state [position, velocity, acceleration] at `t_est` [m, m/s, m/s^2].
    pub est: [f64; 3],
    /// Timestamp of the filter state \[s\].
    pub t_est: f64,
    /// Length of the current run of equal values [new samples].
    pub run: u32,
    /// Lengths of the last three completed runs, newest first.
    pub runs: [u32; 3],
    /// The last three changes of value, newest first \[m\].
    pub changes: [f64; 3],
    /// The last HOLD_MAX new samples and their timestamps, newest first [m, s].
    pub recent: [f64; HOLD_MAX],
    /// Timestamps of `recent` \[s\].
    pub recent_t: [f64; HOLD_MAX],
    /// Whether the last sample used the reference's own differences.
    pub trusted: bool,
    /// Which of the last 64 new samples were rough (bit i: i samples ago). A quantized reference can
    /// step evenly for a while (its differences then look smooth), but not for 64 samples.
    pub rough: u64,
    /// Which of the last four new samples were a single repetition while moving (a missed update).
    pub missed: u32,
    /// A noisy reference at rest: the position it rests at \[m\] (None while it moves).
    pub rest: Option<f64>,
    /// New samples since the value left an exact level (saturating): it is not at rest again before
    /// the rest test's window has seen a whole [`HOLD_MAX`] samples of the motion.
    pub left: u32,
}

/// Gains [k1, k2, k3] of the current estimator with every pole at l = exp(-w*d): from
/// det(zI - (I - K H) F) = (z - l)^3 with F the triple integrator over d.
fn gains(w: f64, d: f64) -> [f64; 3] {
    let l = libm::exp(-w * d);
    let m = 1.0 - l;
    [1.0 - l * l * l, 1.5 * m * m * (1.0 + l) / d, m * m * m / (d * d)]
}

fn carry(s: [f64; 3], d: f64) -> [f64; 3] {
    [s[0] + s[1] * d + 0.5 * s[2] * d * d, s[1] + s[2] * d, s[2]]
}

/// Least-squares line through the samples `x` at times `t`: (mean, slope, standard error of the
/// slope, standard error of the mean) [m, m/s, m/s, m].
fn line(x: &[f64; HOLD_MAX], t: &[f64; HOLD_MAX]) -> (f64, f64, f64, f64) {
    let n = HOLD_MAX as f64;
    let tm = t.iter().sum::<f64>() / n;
    let xm = x.iter().sum::<f64>() / n;
    let (mut stt, mut stx) = (0.0, 0.0);
    for i in 0..HOLD_MAX {
        stt += (t[i] - tm) * (t[i] - tm);
        stx += (t[i] - tm) * (x[i] - xm);
    }
    if stt <= 0.0 {
        return (xm, 0.0, f64::INFINITY, f64::INFINITY);
    }
    let slope = stx / stt;
    let mut ss = 0.0;
    for i in 0..HOLD_MAX {
        let r = x[i] - xm - slope * (t[i] - tm);
        ss += r * r;
    }
    let var = ss / (n - 2.0);
    (xm, slope, libm::sqrt(var / stt), libm::sqrt(var / n))
}

impl RefState {
    /// At the first sample `x_d`, at rest.
    pub fn new(x_d: f64) -> Self {
        RefState::new_at(x_d, 0.0)
    }

    /// `x_d` at rest from the sample at `t` \[s\] on (after the controller was disabled).
    pub fn new_at(x_d: f64, t: f64) -> Self {
        RefState {
            z: [x_d; 4],
            tz: [t; 4],
            n: 1,
            v_prev: 0.0,
            est: [x_d, 0.0, 0.0],
            t_est: t,
            run: 1,
            runs: [0; 3],
            changes: [0.0; 3],
            recent: [x_d; HOLD_MAX],
            recent_t: [t; HOLD_MAX],
            trusted: true,
            rough: 0,
            missed: 0,
            rest: None,
            left: u32::MAX,
        }
    }

    /// Whether the last three changes of value had the same size and the value is a multiple of it: a
    /// quantized reference, not a held one (two equal changes also occur around a held reference's
    /// inflection point, and a held ramp changes evenly too).
    fn quantized(&self) -> bool {
        let [c0, c1, c2] = self.changes.map(libm::fabs);
        let eq = |a: f64, b: f64| libm::fabs(a - b) <= 1e-9 * c0;
        let levels = self.z[0] / c0;
        c0 != 0.0 && eq(c0, c1) && eq(c0, c2) && libm::fabs(levels - libm::round(levels)) <= 1e-6
    }

    /// Samples per hold of a held reference (1 when it is not held): the last two runs between changes
    /// had the same length n >= 2 (or the last one followed a rest), and the changes differ in size.
    pub fn hold(&self) -> u32 {
        let r = self.runs;
        let periodic = r[0] == r[1] || r[1] as usize > HOLD_MAX;
        if r[0] >= 2 && r[0] as usize <= HOLD_MAX && periodic && !self.quantized() {
            r[0]
        } else {
            1
        }
    }

    /// The sample at instant `t` \[s\] (time since the first sample) whose value x_d was taken at
    /// `t - age`: the next state and the reference the planner follows.
    // Inlined into `update`: its result is then built in the next state, not copied there.
    #[inline(always)]
    pub fn step(&self, p: &RefParams, t: f64, age: f64, x_d: f64) -> (RefState, RefSample) {
        let tau = t - age;
        let mut s = *self;
        let fresh = tau - self.tz[0] > SAME_TIME * p.t_s;
        if fresh {
            s.push(p, tau, x_d);
        }
        let out = s.reference(p, t, age, fresh);
        s.trusted = out.trusted;
        (s, out)
    }

    fn push(&mut self, p: &RefParams, tau: f64, x_d: f64) {
        let repeat = x_d == self.z[0];
        if repeat {
            self.run = self.run.saturating_add(1);
        } else {
            self.runs = [self.run, self.runs[0], self.runs[1]];
            self.run = 1;
            self.changes = [x_d - self.z[0], self.changes[0], self.changes[1]];
        }
        self.z = [x_d, self.z[0], self.z[1], self.z[2]];
        self.tz = [tau, self.tz[0], self.tz[1], self.tz[2]];
        self.n = (self.n + 1).min(4);
        self.recent.rotate_right(1);
        self.recent[0] = x_d;
        self.recent_t.rotate_right(1);
        self.recent_t[0] = tau;
        let n_hold = self.hold();
        // The first repetition of a value that changed at every sample before, outside a hold, is taken
        // as a missed update: no information.
        let missed = repeat && self.run == 2 && self.runs[0] == 1 && n_hold == 1;
        self.missed = ((self.missed << 1) | u32::from(missed)) & 0xf;
        if !missed {
            let n = n_hold as usize;
            let mean = self.recent[..n].iter().sum::<f64>() / n as f64;
            let d = tau - self.t_est;
            let pred = carry(self.est, d);
            let k = gains(p.w, d);
            let r = mean - pred[0];
            self.est = [pred[0] + k[0] * r, pred[1] + k[1] * r, pred[2] + k[2] * r];
            self.t_est = tau;
        }
        // A value exactly equal over the window that changes (a noise-free set-point stepping, a
        // quantized reference leaving a level) is moving from now on: no slope test can show that as
        // soon. The reference crossed the middle of the two values in the last interval, so the estimate
        // starts there, at rest, and the plan starts at this sample instead of some samples later, which
        // at the planner's acceleration limit it could not make up.
        self.left = self.left.saturating_add(1);
        let level = self.recent[1..].iter().all(|&x| x == self.recent[1]);
        if self.rest.is_some() && !repeat && level {
            self.rest = None;
            self.left = 0;
            self.est = [0.5 * (x_d + self.recent[1]), 0.0, 0.0];
            self.t_est = tau - 0.5 * (tau - self.tz[1]);
            return;
        }
        // Rest test on the last HOLD_MAX samples: no significant slope. At rest the plan holds one
        // position, moved only when the samples' mean leaves it by more than its own uncertainty.
        let (mean, slope, se, se_mean) = line(&self.recent, &self.recent_t);
        let s = libm::fabs(slope);
        let settled = self.left as usize >= HOLD_MAX;
        self.rest = match self.rest {
            Some(_) if s > REST_OUT * se || s.is_nan() => None,
            Some(x) if libm::fabs(mean - x) > REST_IN * se_mean => Some(mean),
            Some(x) => Some(x),
            None if s <= REST_IN * se && self.n >= 4 && settled => Some(mean),
            None => None,
        };
    }

    /// The reference at instant `t`; `fresh`: whether this sample brought a new value.
    fn reference(&mut self, p: &RefParams, t: f64, age: f64, fresh: bool) -> RefSample {
        let (z, tz) = (self.z, self.tz);
        let on_grid = |a: f64, b: f64| libm::fabs(a - b - p.t_s) <= SAME_TIME * p.t_s;
        if self.n < 4 {
            // Too few samples to judge: a reference at rest so far (as the first difference is taken as 0).
            let still = z[0] == z[1] && (self.n < 3 || z[1] == z[2]);
            if still || self.n == 1 {
                self.v_prev = 0.0;
                self.est = [z[0], 0.0, 0.0];
                self.t_est = tz[0];
                return RefSample {
                    x: z[0],
                    v: 0.0,
                    a: 0.0,
                    trusted: true,
                    estimated: false,
                };
            }
        }
        // Divided differences over the last four new samples.
        let v01 = (z[0] - z[1]) / (tz[0] - tz[1]);
        let (a0, trusted, smooth) = if self.n >= 4 {
            let v12 = (z[1] - z[2]) / (tz[1] - tz[2]);
            let v23 = (z[2] - z[3]) / (tz[2] - tz[3]);
            let a0 = 2.0 * (v01 - v12) / (tz[0] - tz[2]);
            let a1 = 2.0 * (v12 - v23) / (tz[1] - tz[3]);
            let jerk = (a0 - a1) / (0.5 * (tz[0] + tz[1] - tz[2] - tz[3]));
            let smooth = jerk.is_finite() && libm::fabs(jerk) <= p.jerk;
            if fresh {
                self.rough = (self.rough << 1) | u64::from(!smooth);
            }
            // Exact but for an isolated kink or jump (the differences then carry it, as the paper's do),
            // not a repeated value inside the stencil, and not a value constant for no longer than the
            // previous run (which may be a hold, not a stop) unless that run was itself a rest (a set-point
            // step).
            let exact = self.rough.count_ones() <= ROUGH_MAX;
            let r0 = self.runs[0];
            let resting = z[0] != z[1] || r0 <= 1 || r0 as usize > HOLD_MAX || self.run > (2 * r0).min(HOLD_MAX as u32);
            (a0, exact && resting && self.hold() == 1, smooth)
        } else {
            (0.0, false, false)
        };
        let regular = age == 0.0 && on_grid(tz[0], tz[1]) && on_grid(tz[1], tz[2]);
        if trusted {
            // The paper's backward differences where they are exact: on T_s's grid with fresh inputs.
            let (v, a) = if regular && fresh {
                let v = (z[0] - z[1]) / p.t_s;
                (v, (v - self.v_prev) / p.t_s)
            } else {
                (v01, a0)
            };
            if fresh {
                self.v_prev = v;
            }
            // The filter follows the differences while they are smooth (not across a kink).
            if fresh && smooth {
                let d01 = tz[0] - tz[1];
                self.est = [z[0], v01 + 0.5 * a0 * d01, a0];
                self.t_est = tz[0];
            }
            let d = t - tz[0];
            return RefSample {
                x: z[0] + v * d + 0.5 * a * d * d,
                v: v + a * d,
                a,
                trusted: true,
                estimated: false,
            };
        }
        if fresh {
            self.v_prev = v01;
        }
        if let (Some(x), 1) = (self.rest, self.hold()) {
            return RefSample {
                x,
                v: 0.0,
                a: 0.0,
                trusted: false,
                estimated: false,
            };
        }
        let n_hold = self.hold();
        if n_hold >= 2 && self.n >= 4 {
            return self.held(t, n_hold);
        }
        // The filter's estimate, carried to the instant (and half a hold late for a held reference).
        let lead = if n_hold >= 2 {
            0.5 * (n_hold as f64 - 2.0) * (tz[0] - tz[1]).max(0.0)
        } else {
            0.0
        };
        let e = carry(self.est, t - self.t_est + lead);
        // A value that outlasts the run before it shows a reference slowing down or stopping: the plan
        // does not pass it (a quantized or held set-point is approached, never overshot).
        // A quantized reference braking to a stop within one quantum past its value stops at that value
        // or at the next: the plan is given the value as a set-point, and the next value releases it.
        let q = libm::fabs(self.changes[0]);
        let about_to_stop = self.quantized() && e[1] * e[2] < 0.0 && e[1] * self.changes[0] > 0.0 && {
            let past = (e[0] - z[0] - 0.5 * e[1] * e[1] / e[2]) * libm::copysign(1.0, e[1]);
            past > 0.0 && past <= q
        };
        if about_to_stop
            || z[0] == z[1]
                && self.run > 2 * self.runs[0]
                && (e[0] - z[0]) * e[1] > 0.0
                && (e[0] - z[0]) * self.changes[0] > 0.0
        {
            return RefSample {
                x: z[0],
                v: 0.0,
                a: 0.0,
                trusted: false,
                estimated: false,
            };
        }
        RefSample {
            x: e[0],
            v: e[1],
            a: e[2],
            trusted: false,
            estimated: true,
        }
    }

    /// A reference held by a writer of period n samples, at instant `t` \[s\]: the parabola through its last
    /// three values, each written one period after the other (the one before a rest was written again one
    /// period before the first new one), evaluated half a period late, the mean age of a held value. Its
    /// error is the reference's jerk times the period cubed over ten or less, where the tracking filter fed
    /// the staircase lags by the period times the speed. A value that outlasts the period (by more than a
    /// sample: an unsynchronized writer's periods differ by one) was written again: the reference is at rest.
    fn held(&self, t: f64, n: u32) -> RefSample {
        let v0 = self.z[0];
        if self.run > n + 1 {
            return RefSample {
                x: v0,
                v: 0.0,
                a: 0.0,
                trusted: false,
                estimated: false,
            };
        }
        // The new samples' spacing, and the time the current value was first seen.
        let d = (self.tz[0] - self.tz[3]) / 3.0;
        let h = n as f64 * d;
        let t0 = self.tz[0] - (self.run - 1) as f64 * d;
        let v1 = v0 - self.changes[0];
        let v2 = v1 - self.changes[1];
        // Lagrange's parabola through (t0 - 2h, v2), (t0 - h, v1), (t0, v0), in u = (time - t0)/h.
        let x = |u: f64| 0.5 * v0 * (u + 1.0) * (u + 2.0) - v1 * u * (u + 2.0) + 0.5 * v2 * u * (u + 1.0);
        let v = |u: f64| (v0 * (u + 1.5) - v1 * (2.0 * u + 2.0) + v2 * (u + 0.5)) / h;
        let a = (v0 - 2.0 * v1 + v2) / (h * h);
        let u = (t - 0.5 * h - t0) / h;
        // Braking into a stop, the parabola turns back beyond its vertex; the values have not (yet): the
        // reference comes to rest at the vertex until a value shows it going back.
        if v(u) * self.changes[0] < 0.0 && a * self.changes[0] < 0.0 {
            let u_stop = u - v(u) / a * (1.0 / h);
            return RefSample {
                x: x(u_stop),
                v: 0.0,
                a: 0.0,
                trusted: false,
                estimated: false,
            };
        }
        RefSample {
            x: x(u),
            v: v(u),
            a,
            trusted: false,
            estimated: false,
        }
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.z
            .iter()
            .chain(self.tz.iter())
            .chain(self.est.iter())
            .chain(self.recent.iter())
            .chain(self.recent_t.iter())
            .chain(self.changes.iter())
            .all(|x| x.is_finite())
            && self.v_prev.is_finite()
            && self.t_est.is_finite()
            && self.rest.is_none_or(|x| x.is_finite())
    }
}
