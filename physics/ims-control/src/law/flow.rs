//! Observer-based flow control (`structure = 3`, the default).
//!
//! Valve 1 commands a flow, not a force: the planned velocity (with a lead over the sample-and-hold) plus
//! position feedback, plus a force-error term on the measured pressure force. No term feeds back a
//! measured or differentiated velocity, so the lightly damped hydraulic mode (omega_h ~ 240 rad/s, close
//! to the 628 rad/s Nyquist limit at 5 ms) sees only the low loop gain of a position loop, also with
//! several samples of loop delay. Valve 2 holds the rod pressure P2d with a P loop plus the rod-flow
//! feedforward A2*xr_dot. Each valve's flow gain is corrected by an adapted factor psi_i (kv_assumed/kv_true)
//! so that a valve whose real gain differs from its datasheet does not leave a velocity or pressure offset.
//! The load estimate comes from the observer on the measured pressure force ([`crate::observer`]).

use serde::{Deserialize, Serialize};

use super::overlap::{self, Asked, Chambers, FlowObserver};
use super::{Law, Report};
use crate::common::{low_pass, volumes, Sample};
use crate::observer::mechanics;
use crate::params::{check, ControllerParams, ParamError};
use crate::{valve, Outputs};

/// Gains of the flow law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowGains {
    /// position gain [1/s] of valve 1's velocity command xr_dot + lead + kx*(x_r - x).
    pub kx: f64,
    /// lead of the planned velocity in samples [-] (lead_ff*T*xr_ddot offsets the
    /// sample-and-hold).
    pub lead_ff: f64,
    /// force-error gain [1/s]; valve 1 adds V1/(beta*A1)*kf*(F_Ld - F_L), with
    /// F_Ld = m*xr_ddot + b*xr_dot - F_hat.
    pub kf: f64,
    /// rod-pressure loop gain [1/s]; valve 2 adds kp_p2*V2/beta*(P2 - P2d) outflow.
    pub kp_p2: f64,
    /// rod pressure held by valve 2 \[Pa\], raised when chamber 1 would fall below P_eps.
    pub p2_hold: f64,
    /// adaptation rate of valve 1's flow-gain correction [1/m^2]
    /// (d psi1/dt = -gamma_kv1*z1*v_ff).
    pub gamma_kv1: f64,
    /// adaptation rate of valve 2's flow-gain correction [1/(Pa*m)]
    /// (d psi2/dt = gamma_kv2*(P2 - P2d)*v_ff).
    pub gamma_kv2: f64,
    /// Lower bound of the flow-gain corrections psi = kv_assumed/kv_true [-].
    pub psi_min: f64,
    /// Upper bound of the flow-gain corrections [-].
    pub psi_max: f64,
    /// position gain at rest [1/s]; the gain blends from kx_hold (planned speed 0) to
    /// kx (planned speed >= v_sched). At rest the valves are closed and give the hydraulic mode no
    /// damping, so the position loop must be softer there than in motion.
    pub kx_hold: f64,
    /// planned speed above which the full position gain kx applies [m/s].
    pub v_sched: f64,
    /// share of the load-change compressibility volume fed forward [-]: valve 1 adds
    /// c_load*V1/(beta*A1)*dF_hat/dt (the oil that a changing load squeezes out of chamber 1).
    pub c_load: f64,
    /// lead of the force-error term in samples [-]: it acts on
    /// z3 + kf_lead*(F_L(k) - F_L(k-1)), offsetting part of the sampling delay at the hydraulic mode.
    pub kf_lead: f64,
    /// pressure error at which the rod-pressure gain has doubled \[Pa\]; the gain is
    /// kp_p2*(1 + |P2 - P2d|/p2_band): small (noise-level) errors see a soft loop, large ones (a chamber
    /// near cavitation or supply) a stiff one.
    pub p2_band: f64,
    /// force-error gain at rest [1/s]; blends to kf with the planned speed like kx_hold.
    pub kf_hold: f64,
    /// corner of a first-order low-pass on the position error fed back [rad/s]
    /// (0 = none); it lowers the position loop's gain at the hydraulic mode.
    pub z1_lp: f64,
    /// Pressure margin of the meter-out chamber \[Pa\] above what its valve needs fully open to pass the
    /// planned flow to tank: the rod-pressure reference is raised until chamber 1 (retracting) or chamber
    /// 2 (extending) holds Pt + (Q_out/kv)^2 + dp_meter_out, so the meter-out valve keeps authority
    /// whatever the load's sign.
    pub dp_meter_out: f64,
    /// Fastest fall of the rod-pressure reference [Pa/s] (0 = no limit).
    pub p2_fall: f64,
    /// Integral gain at rest [1/s^2]: while the plan is at rest, valve 1's velocity command adds
    /// v_i, dv_i/dt = -ki_hold*z1 outside the band z_i, so that a spool overlap, leakage or friction the
    /// controller is not told of leaves no steady position error (0 = none). It fades out with the
    /// planned speed like kx_hold.
    pub ki_hold: f64,
    /// Position error below which the integral at rest holds its value \[m\] (no hunting inside a dead band).
    pub z_i: f64,
    /// Bound of the integral velocity command |v_i| [m/s].
    pub v_i_max: f64,
    /// Speed below which the piston counts as stuck [m/s]: the integral at rest builds up only then, so
    /// that it answers a dead band or a leak and never feeds a motion (a lagging spool's oscillation).
    pub v_stuck: f64,
    /// Rate of the overlap estimates [1/s] (share of the stroke per second): while a steady command passes
    /// less than r_ov of the flow asked of its valve (a dead band above the estimate), the valve's estimate
    /// moves at once to the dead band that passes the observed share, and rises at gamma_ov while less
    /// than r_ov/2 passes; while more than 1/r_ov of it passes, it falls likewise ([`super::overlap`]; 0 =
    /// the told `overlap` stays).
    pub gamma_ov: f64,
    /// Upper bound of the overlap estimates [-].
    pub ov_max: f64,
    /// Corner of the low-passes of the flow observer [rad/s]: the observed and the asked flows, and the
    /// steadiness test of the commands; it must lie below the spool's bandwidth (1/tau_spool).
    pub w_ov: f64,
    /// Share of the asked flow [-] below which a valve counts as swallowing a steady command (and above
    /// whose inverse as opening beyond it); it must lie below the flow a bulk modulus, a volume or a valve
    /// gain other than assumed lets the observer see.
    pub r_ov: f64,
    /// Smallest low-passed opening asked of a valve that is judged [-].
    pub u_ov: f64,
    /// Steadiness of a judged command [-]: |u - u_f| <= s_ov*|u_f| against its low-pass u_f, same sign.
    pub s_ov: f64,
    /// How long a command must have been steady before it is judged \[s\]: longer than a lagging spool's
    /// and the observer's transients.
    pub t_ov: f64,
    /// Corner of a first-order low-pass on the rod-pressure error P2 - P2d [rad/s], used only with a
    /// delayed measurement (`meas_delay` >= 1; 0 = none). The rod-pressure loop is slow (kp_p2); at the
    /// lightly damped hydraulic mode (150-320 rad/s) a measurement that much older turns its feedback into
    /// negative damping, and Case 3's hold at 0.5 m grew into a limit cycle.
    pub w_p2: f64,
    /// Corner of the low-pass on the velocity that the stuck test (`v_stuck`) reads [rad/s] (0 = the
    /// velocity as it comes): a noisy or estimated velocity is rarely below v_stuck at rest, which kept the
    /// integral at rest, and with it the overlap estimate of valve 1, from ever acting against friction.
    pub w_stuck: f64,
    /// Corner of the low-pass that steadies each valve's command while it lies inside
    /// [`crate::valve::STEADY_INSIDE`] of its dead band (the overlap told or estimated) [rad/s] (0 = none;
    /// [`crate::valve::through_overlap_steadied`]): there the spool passes no flow, and the dead band's
    /// inverse would pass the commands' measurement noise at rest onto the spool about 50 times over.
    pub w_db: f64,
}

impl Default for FlowGains {
    fn default() -> Self {
        FlowGains {
            kx: 25.0,
            lead_ff: 1.0,
            kf: 10.0,
            kp_p2: 10.0,
            p2_hold: 3.1e6,
            gamma_kv1: 1000.0,
            gamma_kv2: 1e-6,
            psi_min: 0.5,
            psi_max: 2.0,
            kx_hold: 10.0,
            v_sched: 0.05,
            c_load: 0.0,
            kf_lead: 0.25,
            p2_band: 3e5,
            kf_hold: 2.0,
            z1_lp: 100.0,
            dp_meter_out: 0.5e6,
            p2_fall: 20e6,
            ki_hold: 50.0,
            z_i: 20e-6,
            v_i_max: 2e-3,
            v_stuck: 0.3e-3,
            gamma_ov: 0.2,
            ov_max: 0.1,
            w_ov: 30.0,
            r_ov: 0.15,
            u_ov: 1e-3,
            s_ov: 0.2,
            t_ov: 0.1,
            w_p2: 100.0,
            w_stuck: 10.0,
            w_db: 10.0,
        }
    }
}

impl FlowGains {
    /// Checks every field against the cylinder's pressures; the error names the first offending parameter.
    pub fn validate(&self, p: &ControllerParams) -> Result<(), ParamError> {
        let g = self;
        check(g.kx >= 0.0, "kx", g.kx, "must be >= 0")?;
        check(g.lead_ff >= 0.0, "lead_ff", g.lead_ff, "must be >= 0")?;
        check(g.kf >= 0.0, "kf", g.kf, "must be >= 0")?;
        check(g.kp_p2 >= 0.0, "kp_p2", g.kp_p2, "must be >= 0")?;
        check(
            g.p2_hold > p.Pt && g.p2_hold < p.Ps,
            "p2_hold",
            g.p2_hold,
            "must be in (Pt, Ps)",
        )?;
        check(g.gamma_kv1 >= 0.0, "gamma_kv1", g.gamma_kv1, "must be >= 0")?;
        check(g.gamma_kv2 >= 0.0, "gamma_kv2", g.gamma_kv2, "must be >= 0")?;
        check(
            g.psi_min > 0.0 && g.psi_min <= 1.0,
            "psi_min",
            g.psi_min,
            "must be in (0, 1]",
        )?;
        check(g.psi_max >= 1.0, "psi_max", g.psi_max, "must be >= 1")?;
        check(g.kx_hold >= 0.0, "kx_hold", g.kx_hold, "must be >= 0")?;
        check(g.v_sched > 0.0, "v_sched", g.v_sched, "must be > 0")?;
        check((0.0..=2.0).contains(&g.c_load), "c_load", g.c_load, "must be in [0, 2]")?;
        check(g.kf_lead >= 0.0, "kf_lead", g.kf_lead, "must be >= 0")?;
        check(g.p2_band > 0.0, "p2_band", g.p2_band, "must be > 0")?;
        check(g.kf_hold >= 0.0, "kf_hold", g.kf_hold, "must be >= 0")?;
        check(g.z1_lp >= 0.0, "z1_lp", g.z1_lp, "must be >= 0")?;
        check(g.p2_fall >= 0.0, "p2_fall", g.p2_fall, "must be >= 0")?;
        check(g.dp_meter_out >= 0.0, "dp_meter_out", g.dp_meter_out, "must be >= 0")?;
        check(g.ki_hold >= 0.0, "ki_hold", g.ki_hold, "must be >= 0")?;
        check(g.z_i >= 0.0, "z_i", g.z_i, "must be >= 0")?;
        check(g.v_i_max >= 0.0, "v_i_max", g.v_i_max, "must be >= 0")?;
        check(g.v_stuck >= 0.0, "v_stuck", g.v_stuck, "must be >= 0")?;
        check(g.gamma_ov >= 0.0, "gamma_ov", g.gamma_ov, "must be >= 0")?;
        check(g.w_ov > 0.0, "w_ov", g.w_ov, "must be > 0")?;
        check(g.r_ov > 0.0 && g.r_ov < 1.0, "r_ov", g.r_ov, "must be in (0, 1)")?;
        check(g.u_ov > 0.0 && g.u_ov <= 1.0, "u_ov", g.u_ov, "must be in (0, 1]")?;
        check(g.s_ov >= 0.0 && g.s_ov < 1.0, "s_ov", g.s_ov, "must be in [0, 1)")?;
        check(g.t_ov >= 0.0, "t_ov", g.t_ov, "must be >= 0")?;
        check(g.w_p2 >= 0.0, "w_p2", g.w_p2, "must be >= 0")?;
        check(g.w_stuck >= 0.0, "w_stuck", g.w_stuck, "must be >= 0")?;
        check(g.w_db >= 0.0, "w_db", g.w_db, "must be >= 0")?;
        check(
            (p.overlap..=0.5).contains(&g.ov_max),
            "ov_max",
            g.ov_max,
            "must be in [overlap, 0.5]",
        )?;
        Ok(())
    }
}

/// Pressure a meter-out chamber needs \[Pa\] to pass `q` [m^3/s] to tank through its fully open valve (true
/// gain kv/psi), plus the margin `dp_meter_out`.
fn meter_out(q: f64, psi: f64, kv: f64, pt: f64, g: &FlowGains) -> f64 {
    let r = q * psi / kv;
    pt + r * r + g.dp_meter_out
}

/// The flow law's own state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowState {
    /// Load estimate as theta3_hat = F_hat/m [m/s^2], within [theta_min_3, theta_max_3], eq. (19).
    pub theta3_hat: f64,
    /// Flow-gain corrections psi = kv_assumed/kv_true of valve 1 and valve 2 [-].
    pub psi: [f64; 2],
    /// Low-passed position error \[m\].
    pub z1_f: f64,
    /// Rod-pressure reference of the previous sample \[Pa\] (its fall is rate-limited); None before the
    /// first sample.
    pub p2_d: Option<f64>,
    /// Integral velocity command of valve 1 at rest [m/s].
    pub v_i: f64,
    /// Overlap estimates of valve 1 and valve 2 [-], within [0, ov_max]; they start at the told `overlap`.
    pub ov: [f64; 2],
    /// The flow observer behind the overlap estimates; None before the first sample.
    pub obs: Option<FlowObserver>,
    /// Rod-pressure error P2 - P2d as the rod-pressure loop uses it \[Pa\] (low-passed at `w_p2` with a
    /// delayed measurement).
    pub e_p2_f: f64,
    /// Low-passed velocity of the stuck test [m/s] (`w_stuck`).
    pub v_f: f64,
    /// The spool commands [u_v1, u_v2] sent at the previous sample [-] (`w_db`).
    pub u_sent: [f64; 2],
}

impl FlowState {
    /// The initial estimate theta_hat_0\[2\], no flow-gain correction.
    pub fn new(p: &ControllerParams) -> Self {
        FlowState {
            theta3_hat: p.theta_hat_0[2],
            psi: [1.0, 1.0],
            z1_f: 0.0,
            p2_d: None,
            v_i: 0.0,
            ov: [p.overlap; 2],
            obs: None,
            e_p2_f: 0.0,
            v_f: 0.0,
            u_sent: [0.0; 2],
        }
    }
}

impl Law for FlowState {
    /// One sample. C2 has no load estimate (theta3_hat stays) and no flow-gain adaptation.
    // Inlined into `update`: its result is then built in the next state, not copied there.
    #[inline(always)]
    fn step(&self, p: &ControllerParams, c: &Sample) -> Option<(Self, Outputs)> {
        let estimate = p.mode.adapts();
        let g = &p.flow;
        let (m, r) = (&c.m, &c.traj);
        let t = p.T_s;
        let th1 = p.theta_hat_0[0];
        let theta3_hat = if estimate {
            (c.f_obs * th1).clamp(p.theta_min[2], p.theta_max[2])
        } else {
            self.theta3_hat
        };
        let f_hat = theta3_hat / th1;
        let f_hat_prev = self.theta3_hat / th1;

        // Gains blend from their values at rest to those in motion with the planned speed.
        let w = (libm::fabs(r.xr_dot) / g.v_sched).min(1.0);
        let kx = g.kx_hold + w * (g.kx - g.kx_hold);
        let kf = g.kf_hold + w * (g.kf - g.kf_hold);
        let beta = p.theta_hat_0[3];
        let (mass, b) = mechanics(p);
        let (v1, v2) = volumes(p, m.x);
        // The measured x is meas_delay samples old: compare it with the plan of that sample.
        let z1 = m.x - c.x_r_meas;
        let v_ff = r.xr_dot + g.lead_ff * t * r.xr_ddot;
        let f_l = m.p1 * p.A1 - m.p2 * p.A2;
        let f_ld = mass * r.xr_ddot + b * r.xr_dot - f_hat;
        let z3 = f_l - f_ld;
        // Optional low-pass of the fed-back position error (exact discretization of a first-order lag).
        let z1_f = low_pass(self.z1_f, z1, g.z1_lp, t);
        // Integral action at rest only: in motion the position loop has the plan's feedforward, and an
        // offset learned at rest (a dead band's edge, a leak) would be wrong for the other direction.
        let rest = 1.0 - w;
        // The stuck test reads the velocity low-passed at w_stuck (noise averages out, a motion does not).
        let v_f = low_pass(self.v_f, m.x_dot, g.w_stuck, t);
        let stuck = libm::fabs(v_f) < g.v_stuck;
        let z_out = if stuck && libm::fabs(z1_f) > g.z_i { z1_f } else { 0.0 };
        // The integral restarts from zero when the error changes sign: through a dead band or against
        // friction, what it built up to break the piston loose would otherwise carry it past the target.
        let v_i_prev = if self.z1_f * z1_f < 0.0 { 0.0 } else { self.v_i };
        let v_i = if estimate {
            rest * (v_i_prev - t * g.ki_hold * z_out).clamp(-g.v_i_max, g.v_i_max)
        } else {
            0.0
        };
        // Flow into chamber 1: velocity command through A1, and the oil volume that moves F_L towards F_Ld.
        let q1 = p.A1 * (v_ff - kx * z1_f + v_i)
            - v1 / (beta * p.A1) * (kf * (z3 + g.kf_lead * (f_l - c.f_l_prev)) + g.c_load * (f_hat - f_hat_prev) / t);
        // Rod pressure: the held value, or higher when chamber 1 would otherwise fall below P_eps or, when
        // retracting, below what valve 1 needs to meter the head-side oil out to tank. Extending, chamber 2
        // is the meter-out side and needs the same for valve 2.
        // The flow to meter out is that of the velocity limits at most: without the planner (C3) a
        // differenced reference jump would ask for pressures beyond supply.
        let v_out = v_ff.clamp(p.v_min, p.v_max);
        let p1_min = if v_out < 0.0 {
            p.P_eps.max(meter_out(p.A1 * v_out, self.psi[0], p.kv1, p.Pt, g))
        } else {
            p.P_eps
        };
        let p2_need = (p1_min * p.A1 - f_ld) / p.A2;
        let p2_out = if v_out > 0.0 {
            meter_out(p.A2 * v_out, self.psi[1], p.kv2, p.Pt, g)
        } else {
            0.0
        };
        let p2_d = g.p2_hold.max(p2_need).max(p2_out).min(p.Ps - p.dP_min);
        // A falling reference lets the rod chamber bleed no faster than p2_fall: a sudden drop (the first
        // sample after a start at a high pressure, a load that lets go) would accelerate the piston faster
        // than valve 1 can refill chamber 1. The first sample starts from the measured P2.
        let p2_prev = self.p2_d.unwrap_or(m.p2);
        let p2_d = if g.p2_fall > 0.0 {
            p2_d.max(p2_prev - g.p2_fall * t)
        } else {
            p2_d
        };
        let e_p2 = m.p2 - p2_d;
        // With a delayed measurement the rod-pressure loop leaves the hydraulic mode alone (`w_p2`); the
        // filter starts at the error of the first sample.
        let e_p2_f = if p.meas_delay > 0 {
            let prev = if self.p2_d.is_some() { self.e_p2_f } else { e_p2 };
            low_pass(prev, e_p2, g.w_p2, t)
        } else {
            e_p2
        };
        let kp2 = g.kp_p2 * (1.0 + libm::fabs(e_p2_f) / g.p2_band);
        let q2_out = p.A2 * v_ff + kp2 * v2 / beta * e_p2_f;
        let u1_open = valve::u_v1(q1, m.p1, p.Ps, p.Pt, p.kv1 / self.psi[0], p.dP_min);
        let u2_open = valve::u_v2(q2_out, m.p2, p.Ps, p.Pt, p.kv2 / self.psi[1], p.dP_min);
        let u_v1 = valve::through_overlap_steadied(u1_open, self.ov[0], self.u_sent[0], g.w_db, t);
        let u_v2 = valve::through_overlap_steadied(u2_open, self.ov[1], self.u_sent[1], g.w_db, t);
        // The overlap estimates, from the flow each valve passed against the flow asked of it at rest. A
        // command near supply or tank pressure (within 2*dP_min) is not judged: the valve model's floor of
        // the pressure drop asks more than the valve can pass there.
        let (obs, ov) = if estimate && g.gamma_ov > 0.0 {
            let judged = |u: f64, pc: f64| {
                let dp = if u > 0.0 { p.Ps - pc } else { pc - p.Pt };
                if dp > 2.0 * p.dP_min {
                    u
                } else {
                    0.0
                }
            };
            let (j1, j2) = (judged(u1_open, m.p1), judged(u2_open, m.p2));
            let asked = Asked {
                u: [j1, j2],
                c: [if j1 == 0.0 { 0.0 } else { u_v1 }, if j2 == 0.0 { 0.0 } else { u_v2 }],
                q: [
                    valve::inflow(u1_open, m.p1, p.Ps, p.Pt, p.kv1 / self.psi[0], p.dP_min),
                    valve::inflow(u2_open, m.p2, p.Ps, p.Pt, p.kv2 / self.psi[1], p.dP_min),
                ],
            };
            let ch = Chambers { v: [v1, v2], beta };
            let (o, ov) = overlap::step(self.obs.as_ref(), self.ov, p, m, &ch, asked);
            (Some(o), ov)
        } else {
            (self.obs, self.ov)
        };
        let psi = if estimate {
            // Valve 1 short of flow shows as a position error against the planned motion; valve 2 short of
            // flow as a rod pressure off its reference in the direction of the flow.
            let s1 = self.psi[0] - t * g.gamma_kv1 * z1 * v_ff;
            let s2 = self.psi[1] + t * g.gamma_kv2 * e_p2 * v_ff;
            [s1.clamp(g.psi_min, g.psi_max), s2.clamp(g.psi_min, g.psi_max)]
        } else {
            self.psi
        };
        let z2 = m.x_dot - (r.xr_dot - g.kx * z1);
        if !(psi.iter().all(|x| x.is_finite()) && z1_f.is_finite() && e_p2_f.is_finite() && v_f.is_finite()) {
            return None;
        }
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
            FlowState {
                theta3_hat,
                psi,
                z1_f,
                p2_d: Some(p2_d),
                v_i,
                ov,
                obs,
                e_p2_f,
                v_f,
                u_sent: [u_v1, u_v2],
            },
            out,
        ))
    }

    /// Finite, the estimate inside its bounds, psi inside its bounds.
    fn check(&self, p: &ControllerParams) -> Result<(), &'static str> {
        let p2_ok = self.p2_d.is_none_or(f64::is_finite);
        let finite = self.theta3_hat.is_finite()
            && self.psi.iter().chain(&self.ov).all(|x| x.is_finite())
            && self.z1_f.is_finite()
            && self.e_p2_f.is_finite()
            && self.v_f.is_finite()
            && self.u_sent.iter().all(|u| (-1.0..=1.0).contains(u));
        let obs_ok = self.obs.as_ref().is_none_or(FlowObserver::is_finite);
        if !(finite && p2_ok && obs_ok && self.v_i.is_finite()) {
            return Err("the control-law state holds a non-finite value or a command outside [-1, 1]");
        }
        if !self.obs.as_ref().is_none_or(FlowObserver::is_consistent) {
            return Err("the flow observer's history index lies outside its history");
        }
        if !(self.theta3_hat >= p.theta_min[2] && self.theta3_hat <= p.theta_max[2]) {
            return Err("an estimate lies outside its bounds [theta_min, theta_max]");
        }
        if !self.psi.iter().all(|x| *x >= p.flow.psi_min && *x <= p.flow.psi_max) {
            return Err("a flow-gain correction psi lies outside [psi_min, psi_max]");
        }
        if !self.ov.iter().all(|o| (0.0..=p.flow.ov_max).contains(o)) {
            return Err("an overlap estimate lies outside [0, ov_max]");
        }
        if libm::fabs(self.v_i) > p.flow.v_i_max {
            return Err("the integral velocity command v_i lies outside [-v_i_max, v_i_max]");
        }
        Ok(())
    }
}
