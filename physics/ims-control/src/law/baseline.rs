//! The practitioner's baseline (mode 4): what a commissioning engineer would set up without a model.
//! The same planner; valve 1 = planned-velocity feedforward through the static orifice inversion plus P
//! position feedback; valve 2 = P loop on a rod pressure plus rod-flow feedforward, the rod pressure raised
//! from its floor base_p2 with the load the pressure sensors show, so that the head side keeps base_p1 (what
//! a commissioning engineer sets for overrunning loads). No load model, no adaptation; the observer's load
//! estimate is reported as a diagnostic only.

use serde::{Deserialize, Serialize};

use super::{Law, Report};
use crate::common::{low_pass, volumes, Sample};
use crate::observer::mechanics;
use crate::params::{check, ControllerParams, ParamError};
use crate::{valve, Outputs};

/// Gains of the baseline.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineGains {
    /// Position gain [1/s] of valve 1's velocity command xr_dot - kx*(x - x_r) (FMU `base_kx`).
    pub kx: f64,
    /// Rod-pressure loop gain [1/s]; valve 2 adds kp2*V2/beta*(P2 - p2) outflow (FMU `base_kp2`).
    pub kp2: f64,
    /// Lowest rod-pressure reference \[Pa\] (FMU `base_p2`).
    pub p2: f64,
    /// Head-side pressure the rod-pressure reference keeps at least \[Pa\] (FMU `base_p1`): the reference
    /// rises to (base_p1*A1 + F_m)/A2 with the load F_m = P2*A2 - P1*A1 read from the two pressure sensors,
    /// so that valve 1 keeps the pressure it needs to meter the head-side oil out to tank (set it from the
    /// datasheet: Pt + (A1*v_max/kv1)^2 and a margin). 0 = the fixed reference base_p2.
    pub p1: f64,
    /// Corner of the low-pass on the measured load [rad/s] (FMU `base_w_load`).
    pub w_load: f64,
}

impl Default for BaselineGains {
    fn default() -> Self {
        BaselineGains {
            kx: 16.0,
            kp2: 50.0,
            p2: 3.1e6,
            p1: 3.5e6,
            w_load: 20.0,
        }
    }
}

impl BaselineGains {
    /// Checks every field against the cylinder's pressures.
    pub fn validate(&self, p: &ControllerParams) -> Result<(), ParamError> {
        check(self.kx >= 0.0, "base_kx", self.kx, "must be >= 0")?;
        check(self.kp2 >= 0.0, "base_kp2", self.kp2, "must be >= 0")?;
        check(
            self.p2 > p.Pt && self.p2 < p.Ps,
            "base_p2",
            self.p2,
            "must be in (Pt, Ps)",
        )?;
        check(self.w_load > 0.0, "base_w_load", self.w_load, "must be > 0")?;
        check(
            self.p1 == 0.0 || (self.p1 > p.Pt && self.p1 < p.Ps),
            "base_p1",
            self.p1,
            "must be 0 or in (Pt, Ps)",
        )?;
        Ok(())
    }
}

/// The baseline keeps only the last load estimate it reported.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineState {
    /// The observer's load estimate as theta3_hat = F_hat/m [m/s^2] (a diagnostic; not used by the law).
    pub theta3_hat: f64,
    /// The load the pressure sensors show, low-passed \[N\]; None before the first sample.
    pub f_m: Option<f64>,
}

impl BaselineState {
    /// Before the first sample: the initial estimate theta_hat_0\[2\].
    pub fn new(p: &ControllerParams) -> Self {
        BaselineState {
            theta3_hat: p.theta_hat_0[2],
            f_m: None,
        }
    }
}

impl Law for BaselineState {
    fn check(&self, p: &ControllerParams) -> Result<(), &'static str> {
        match self.theta3_hat {
            t if !(t.is_finite() && self.f_m.is_none_or(f64::is_finite)) => {
                Err("the control-law state holds a non-finite value")
            }
            t if t < p.theta_min[2] || t > p.theta_max[2] => {
                Err("an estimate lies outside its bounds [theta_min, theta_max]")
            }
            _ => Ok(()),
        }
    }

    fn step(&self, p: &ControllerParams, c: &Sample) -> Option<(Self, Outputs)> {
        let g = &p.baseline;
        let (m, r) = (&c.m, &c.traj);
        let beta = p.theta_hat_0[3];
        let (mass, b) = mechanics(p);
        let (_, v2) = volumes(p, m.x);
        let z1 = m.x - c.x_r_meas;
        let v_ff = r.xr_dot;
        let f_l = m.p1 * p.A1 - m.p2 * p.A2;
        // The force a model-based law would ask for, without a load term (a diagnostic here).
        let f_ld = mass * r.xr_ddot + b * r.xr_dot;
        let z3 = f_l - f_ld;
        let q1 = p.A1 * (v_ff - g.kx * z1);
        // The load as the two pressure sensors show it (at rest or steady speed; no model), through a
        // first-order low-pass of base_w_load: the rod-pressure loop must not chase the hydraulic mode.
        let f_now = m.p2 * p.A2 - m.p1 * p.A1;
        let f_m = self.f_m.map_or(f_now, |f| low_pass(f, f_now, g.w_load, p.T_s));
        let p2_load = if g.p1 > 0.0 { (g.p1 * p.A1 + f_m) / p.A2 } else { 0.0 };
        let p2_d = g.p2.max(p2_load).min(p.Ps - p.dP_min);
        let e_p2 = m.p2 - p2_d;
        let q2_out = p.A2 * v_ff + g.kp2 * v2 / beta * e_p2;
        // The spool overlap the integrator was told of, compensated.
        let u_v1 = valve::through_overlap(valve::u_v1(q1, m.p1, p.Ps, p.Pt, p.kv1, p.dP_min), p.overlap);
        let u_v2 = valve::through_overlap(valve::u_v2(q2_out, m.p2, p.Ps, p.Pt, p.kv2, p.dP_min), p.overlap);
        let th1 = p.theta_hat_0[0];
        let theta3_hat = (c.f_obs * th1).clamp(p.theta_min[2], p.theta_max[2]);
        let f_hat = theta3_hat / th1;
        let z2 = m.x_dot - (r.xr_dot - p.flow.kx * z1);
        let out = Report {
            u_v1,
            u_v2,
            f_hat,
            z1,
            z2,
            z3,
            f_ld,
            p2_d,
            e_p2,
            theta3_hat,
        }
        .outputs(p, r)?;
        Some((
            BaselineState {
                theta3_hat,
                f_m: Some(f_m),
            },
            out,
        ))
    }
}
