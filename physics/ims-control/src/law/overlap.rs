//! The flow law's spool-overlap estimate: a dead band told from a lag by the flow each valve passes.
//!
//! Both chamber pressures are measured, so the continuity of each chamber, eq. (2) solved for the valve
//! flows (leakage neglected), gives the flow that actually passed each valve:
//! Q_1 = V1/beta*dP1/dt + A1*x_dot into chamber 1, Q_2 = V2/beta*dP2/dt - A2*x_dot into chamber 2.
//! Compared with the flow the command asked for:
//!
//! - a dead band passes nothing of a command smaller than itself, however long the command is held;
//! - a lagging spool passes the full flow once the command has been held a few time constants;
//! - a bulk modulus, a volume or a valve gain other than assumed scales the flow, never cancels it.
//!
//! The estimate therefore moves only while a command has been asked of the valve steadily for `t_ov`, and
//! only while the valve passes less than `r_ov` of it (a dead band above the estimate) or more than 1/r_ov
//! of it (an estimate above the dead band opens the valve by the excess at any command). It then moves at
//! once at least as far as the dead band that passes just the observed share of the command sent: exact
//! where some flow passes, a lower bound where none does; where (almost) nothing passes (less than half of
//! `r_ov`) it also rises at `gamma_ov`, and where too much passes it falls at `gamma_ov`. Commands that
//! swing (a limit cycle, a ramp, a lag's transient) are not judged.

use serde::{Deserialize, Serialize};

use super::flow::FlowGains;
use crate::params::ControllerParams;
use crate::Measurements;

/// What the flow observer keeps between samples (all low-passes at the corner `w_ov`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowObserver {
    /// Low-passed measured chamber pressures P1, P2 \[Pa\].
    pub p_f: [f64; 2],
    /// Low-passed measured piston position \[m\].
    pub x_f: f64,
    /// Low-passed openings asked of valve 1 and valve 2 [-] (commands before the overlap inverse).
    pub u_f: [f64; 2],
    /// Low-passed flows asked into chamber 1 and into chamber 2 [m^3/s].
    pub q_f: [f64; 2],
    /// Low-passed spool commands sent to valve 1 and valve 2 [-] (after the overlap inverse).
    pub c_f: [f64; 2],
    /// What the last samples asked ([`HISTORY`] of them), a ring whose newest entry is at `newest`.
    pub asked: [Asked; HISTORY],
    /// Index of the newest entry of `asked`.
    pub newest: u8,
    /// How long the command of valve 1 and of valve 2 has been steady \[s\].
    pub t_steady: [f64; 2],
}

/// Samples of asked commands kept: the measurements that show a command's flow are one sample (Gauss-Seidel)
/// or two (a Jacobi master) after it, plus `meas_delay`.
pub const HISTORY: usize = 2 + crate::params::MAX_MEAS_DELAY;

/// What a sample asks of the two valves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Asked {
    /// Openings [-], signed as the commands (> 0 into the chamber); 0 where the command is not to be judged.
    pub u: [f64; 2],
    /// Flows into chamber 1 and into chamber 2 by the controller's valve model [m^3/s].
    pub q: [f64; 2],
    /// Spool commands sent [-]: the openings through the overlap inverse of the estimates.
    pub c: [f64; 2],
}

/// The chamber geometry and fluid of the sample, as the controller assumes them.
#[derive(Clone, Copy, Debug)]
pub struct Chambers {
    /// Chamber volumes V1, V2 at the measured position [m^3].
    pub v: [f64; 2],
    /// Assumed bulk modulus beta \[Pa\].
    pub beta: f64,
}

/// One sample of the estimate: the observer's next state and the overlap estimates of valve 1 and valve 2
/// [-] within [0, ov_max]. `obs` is None at the first sample (the filters start at the measurements).
// Inlined into `update`: its result is then built in the next state, not copied there.
#[inline(always)]
pub fn step(
    obs: Option<&FlowObserver>,
    ov: [f64; 2],
    p: &ControllerParams,
    m: &Measurements,
    ch: &Chambers,
    asked: Asked,
) -> (FlowObserver, [f64; 2]) {
    let g: &FlowGains = &p.flow;
    let t = p.T_s;
    let Some(o) = obs else {
        let start = FlowObserver {
            p_f: [m.p1, m.p2],
            x_f: m.x,
            u_f: [0.0; 2],
            q_f: [0.0; 2],
            c_f: [0.0; 2],
            asked: [asked; HISTORY],
            newest: 0,
            t_steady: [0.0; 2],
        };
        return (start, ov);
    };
    // First-order low-passes, exactly discretized; the observed flows are differences of low-passed
    // signals, i.e. the low-passed flows themselves, aligned with the low-passed asked flows.
    let a = libm::exp(-g.w_ov * t);
    let lp = |f: f64, s: f64| a * f + (1.0 - a) * s;
    let p_f = [lp(o.p_f[0], m.p1), lp(o.p_f[1], m.p2)];
    let x_f = lp(o.x_f, m.x);
    // The commands are compared with the flows they can have caused by now, at the latest master (Jacobi):
    // a command not yet acting would read as one swallowed, and the fit below would chase its own output.
    let acted = o.before((1 + p.meas_delay as usize).min(HISTORY - 1));
    let u_f = [lp(o.u_f[0], acted.u[0]), lp(o.u_f[1], acted.u[1])];
    let q_f = [lp(o.q_f[0], acted.q[0]), lp(o.q_f[1], acted.q[1])];
    let c_f = [lp(o.c_f[0], acted.c[0]), lp(o.c_f[1], acted.c[1])];
    let x_dot_f = (x_f - o.x_f) / t;
    let dp_f = [(p_f[0] - o.p_f[0]) / t, (p_f[1] - o.p_f[1]) / t];
    let q_obs = [
        ch.v[0] / ch.beta * dp_f[0] + p.A1 * x_dot_f,
        ch.v[1] / ch.beta * dp_f[1] - p.A2 * x_dot_f,
    ];
    let mut next = ov;
    let mut t_steady = [0.0; 2];
    for i in 0..2 {
        let (u, uf) = (acted.u[i], u_f[i]);
        let steady = u * uf > 0.0 && libm::fabs(uf) >= g.u_ov && libm::fabs(u - uf) <= g.s_ov * libm::fabs(uf);
        t_steady[i] = if steady { (o.t_steady[i] + t).min(g.t_ov) } else { 0.0 };
        if !(t_steady[i] >= g.t_ov && q_f[i] != 0.0) {
            continue;
        }
        // The share of the asked opening |u_f| that passed; the dead band that lets exactly that pass of the
        // command sent, (|c_f| - rho*|u_f|)/(1 - rho*|u_f|), is the plant's (opening (|c| - ov)/(1 - ov)).
        // A scaled flow (bulk modulus, volume, gain) scales rho: believed only outside [r_ov, 1/r_ov].
        let rho = q_obs[i] / q_f[i];
        let fit = |r: f64| {
            let passed = r * libm::fabs(uf);
            (libm::fabs(c_f[i]) - passed) / (1.0 - passed).max(f64::EPSILON)
        };
        let step = t * g.gamma_ov;
        if rho < g.r_ov {
            // The steady rise only while (almost) nothing passes; once some flow passes the fit is exact, and
            // a rise on top of it would overshoot by what the low-passes lag.
            let rise = if rho < 0.5 * g.r_ov { step } else { 0.0 };
            next[i] = (next[i] + rise).max(fit(rho.max(0.0)));
        } else if rho * g.r_ov > 1.0 {
            next[i] = (next[i] - step).min(fit(rho));
        }
        next[i] = next[i].clamp(0.0, g.ov_max);
    }
    // The ring is written in place of a shift: the history is most of the controller's state, and the
    // update is dominated by copying it.
    let newest = (o.newest as usize + 1) % HISTORY;
    let mut ring = o.asked;
    ring[newest] = asked;
    let obs = FlowObserver {
        p_f,
        x_f,
        u_f,
        q_f,
        c_f,
        asked: ring,
        newest: newest as u8,
        t_steady,
    };
    (obs, next)
}

impl FlowObserver {
    /// What the sample `j` samples before the newest asked (0: the newest), j < [`HISTORY`].
    fn before(&self, j: usize) -> &Asked {
        &self.asked[(self.newest as usize + HISTORY - j % HISTORY) % HISTORY]
    }

    /// Whether the ring's index is inside it (a restored state is checked).
    pub fn is_consistent(&self) -> bool {
        (self.newest as usize) < HISTORY
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.p_f
            .iter()
            .chain(&self.u_f)
            .chain(&self.q_f)
            .chain(&self.c_f)
            .chain(&self.t_steady)
            .all(|v| v.is_finite())
            && self
                .asked
                .iter()
                .flat_map(|a| a.u.iter().chain(&a.q).chain(&a.c))
                .all(|v| v.is_finite())
            && self.x_f.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::valve;

    /// Chamber 1 with its piston free at constant pressure (the flow that passes valve 1 moves it), valve 1
    /// held at the opening `u` for 2 s through the estimate's overlap inverse; the plant's valve has a dead
    /// band `overlap`, a spool lag `tau` \[s\] and passes `k` times the flow the controller's model gives.
    /// Returns valve 1's estimate at the end.
    fn held(u: f64, overlap: f64, tau: f64, k: f64) -> f64 {
        let p = ControllerParams::default();
        let (p1, p2) = (3e6, 3e6);
        let (mut x, mut s, mut ov, mut obs) = (0.1, 0.0, [0.0; 2], None);
        let kv = p.kv1;
        for _ in 0..400 {
            let m = Measurements {
                x,
                x_dot: 0.0,
                p1,
                p2,
                x_d: x,
            };
            let c = valve::through_overlap(u, ov[0]);
            let asked = Asked {
                u: [u, 0.0],
                q: [valve::inflow(u, p1, p.Ps, p.Pt, kv, p.dP_min), 0.0],
                c: [c, 0.0],
            };
            let ch = Chambers {
                v: [p.V01 + p.A1 * x, p.V02],
                beta: p.theta_hat_0[3],
            };
            (obs, ov) = {
                let (o, e) = step(obs.as_ref(), ov, &p, &m, &ch, asked);
                (Some(o), e)
            };
            // The plant over one sample: the spool follows the command with its lag, the valve passes its
            // opening's flow, the piston takes it all.
            s = if tau > 0.0 {
                c + (s - c) * libm::exp(-p.T_s / tau)
            } else {
                c
            };
            let opening = s.signum() * ((s.abs() - overlap).max(0.0) / (1.0 - overlap));
            let q = k * valve::inflow(opening, p1, p.Ps, p.Pt, kv, p.dP_min);
            x += q / p.A1 * p.T_s;
        }
        ov[0]
    }

    /// A held opening u finds the dead band from below to within what the valve passes before rho reaches
    /// r_ov, (1 - r_ov)*u, and from above to within what the rise at gamma_ov adds while the low-passes
    /// (corner w_ov) catch up, gamma_ov/w_ov.
    #[test]
    fn a_held_command_that_passes_nothing_finds_the_dead_band() {
        let g = FlowGains::default();
        for overlap in [0.02, 0.05, 0.08] {
            for u in [0.005, 0.02] {
                let ov = held(u, overlap, 0.0, 1.0);
                let (lo, hi) = (overlap - (1.0 - g.r_ov) * u, overlap + g.gamma_ov / g.w_ov);
                assert!(
                    ov >= lo && ov <= hi,
                    "overlap {overlap}, u {u}: estimate {ov} outside [{lo}, {hi}]"
                );
            }
        }
    }

    /// The ring gives back what the samples asked, newest first, across its wrap.
    #[test]
    fn the_history_ring_returns_the_samples_newest_first() {
        let p = ControllerParams::default();
        let m = Measurements {
            x: 0.2,
            x_dot: 0.0,
            p1: 3e6,
            p2: 3e6,
            x_d: 0.2,
        };
        let ch = Chambers {
            v: [p.V01, p.V02],
            beta: p.theta_hat_0[3],
        };
        let asked = |k: usize| Asked {
            u: [k as f64, 0.0],
            ..Asked::default()
        };
        let mut obs: Option<FlowObserver> = None;
        for k in 0..3 * HISTORY + 1 {
            let (o, _) = step(obs.as_ref(), [0.0; 2], &p, &m, &ch, asked(k));
            for j in 0..HISTORY {
                let expected = k.saturating_sub(j) as f64;
                assert_eq!(o.before(j).u[0], expected, "sample {k}, {j} back");
            }
            obs = Some(o);
        }
    }

    #[test]
    fn a_lag_or_a_scaled_flow_leaves_the_estimate_at_zero() {
        for (tau, k) in [(0.02, 1.0), (0.05, 1.0), (0.0, 0.3), (0.0, 3.0), (0.02, 0.3)] {
            for u in [0.002, 0.02, 0.3] {
                assert_eq!(held(u, 0.0, tau, k), 0.0, "tau {tau}, k {k}, u {u}");
            }
        }
    }
}
