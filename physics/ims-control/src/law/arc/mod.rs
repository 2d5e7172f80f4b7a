//! The paper's adaptive robust backstepping law (ARC): valve 1 tracks the planned motion in two steps
//! ([`motion`], eqs. (20)-(30)), valve 2 holds the rod-side pressure that keeps chamber 1 above P_eps
//! ([`pressure`], eqs. (31)-(35)), and the discrete projection updates the estimates
//! ([`crate::projection`], eq. (19)). Two variants: as printed (`structure = 2`) and delay-robust
//! (`structure = 1`).

pub mod motion;
pub mod pressure;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::Law;
use crate::common::Sample;
use crate::params::{check, check_vec, ControllerParams, ParamError, Structure};
use crate::{projection, valve, Outputs};

/// Which variant of the flow compensation the law uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The paper as printed, with only its misprints fixed: flow compensation on the measured velocity,
    /// the model-predicted acceleration inside dF_Ld/dt, tau3 = tau2 + w3*phi3*z3. Stable only when the
    /// output is computed from same-instant measurements (Gauss-Seidel master).
    Printed,
    /// Flow compensation on blended/planned velocities with a lead of `lead*T*xr_ddot`, no predicted
    /// acceleration in dF_Ld/dt, adaptation on tau2 alone. Stable with one sample of delay as well.
    DelayRobust,
}

/// Gains, adaptation rates and pressure-loop bounds of the ARC law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArcGains {
    /// Position-error gain k1 [1/s], eq. (20).
    pub k1: f64,
    /// Velocity-error gain k2 [1/s], eq. (23); F_Lds1 = -k2*z2/theta1_min.
    pub k2: f64,
    /// Linear robust gain ks2 [N*s/m] of F_Lds2 = -ks2*z2, eq. (24) (conditions (i), (ii) hold for
    /// ks2 >= h2^2/(4*eps2*theta1_min)).
    pub ks2: f64,
    /// Force-error gain k3 [1/s], eq. (27); Q_v1ds1 = -V1/(A1*theta4_min)*k3*z3.
    pub k3: f64,
    /// Linear robust gain ks3 [m^3/(s*N)] of Q_v1ds2 = -ks3*z3, eq. (28).
    pub ks3: f64,
    /// Pressure-error gain k_p2 [1/s], eq. (33); Q_v2ds1 = k_p2*V2/theta_beta_min*e_p2.
    pub kp2: f64,
    /// Linear robust gain ksp2 [m^3/(s*Pa)] of Q_v2ds2 = ksp2*e_p2 (flow out of chamber 2), eq. (34).
    pub ksp2: f64,
    /// Weight w3 [(m/s)/N per unit of phi3] of the force-step part in tau3 = tau2 + w3*phi3*z3,
    /// eq. (29). The paper's unweighted sum lets the z3 part dominate by ~1e4 (Printed only).
    pub w3: f64,
    /// DelayRobust only: share of the measured velocity in valve 1's flow compensation [-];
    /// the rest is the planned velocity xr_dot.
    pub blend_x2: f64,
    /// DelayRobust only: position feedback in valve 1's flow-compensation velocity [1/s]
    /// (v_comp1 = blend*x2 + (1-blend)*xr_dot - kz1_comp*z1 + lead*T*xr_ddot).
    pub kz1_comp: f64,
    /// DelayRobust only: lead of the compensated velocity, in samples [-] (lead*T*xr_ddot).
    pub lead: f64,
    /// Adaptation rates Gamma = diag(...) of theta, eq. (19) [units of theta_i^2 per unit of tau_i].
    pub gamma: SVector<f64, 6>,
    /// Adaptation rates Gamma_p = diag(...) of theta_p, eq. (19) applied to (35).
    pub gamma_p: SVector<f64, 2>,
    /// Lower bounds of theta_p = [beta_e, beta_e*Q~_v2n] [Pa, Pa*m^3/s], eq. (32).
    pub theta_p_min: SVector<f64, 2>,
    /// Upper bounds of theta_p [Pa, Pa*m^3/s].
    pub theta_p_max: SVector<f64, 2>,
    /// Initial estimate theta_p_hat(0) [Pa, Pa*m^3/s].
    pub theta_p_hat_0: SVector<f64, 2>,
}

impl Default for ArcGains {
    /// The delay-robust tuning for the project's default plant.
    fn default() -> Self {
        ArcGains {
            k1: 25.0,
            k2: 20.0,
            ks2: 0.0,
            k3: 14.0,
            ks3: 0.0,
            kp2: 20.0,
            ksp2: 0.0,
            w3: 0.0,
            blend_x2: 0.3,
            kz1_comp: 16.0,
            lead: 0.82,
            gamma: SVector::<f64, 6>::from([0.0, 0.0, 4500.0, 0.0, 0.0, 0.0]),
            gamma_p: SVector::<f64, 2>::from([0.0, 0.0]),
            theta_p_min: SVector::<f64, 2>::from([0.5e9, -2e6]),
            theta_p_max: SVector::<f64, 2>::from([1.5e9, 2e6]),
            theta_p_hat_0: SVector::<f64, 2>::from([0.8e9, 0.0]),
        }
    }
}

impl ArcGains {
    /// The printed structure's tuning for a Gauss-Seidel master (no computation delay).
    pub fn printed() -> Self {
        ArcGains {
            k1: 13.7,
            k2: 56.9,
            k3: 51.8,
            kp2: 20.3,
            w3: 1e-10,
            // The printed structure's load-step transient (predicted acceleration wrong by F/m) makes
            // the estimate overshoot by > 10 % at the delay-robust rate 4500; 300 keeps it within 5 %.
            gamma: SVector::<f64, 6>::from([0.0, 0.0, 300.0, 0.0, 0.0, 0.0]),
            ..ArcGains::default()
        }
    }

    /// Checks every field; the error names the first offending parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        let g = self;
        check(g.k1 > 0.0, "k1", g.k1, "must be > 0")?;
        check(g.k2 > 0.0, "k2", g.k2, "must be > 0")?;
        check(g.ks2 >= 0.0, "ks2", g.ks2, "must be >= 0")?;
        check(g.k3 > 0.0, "k3", g.k3, "must be > 0")?;
        check(g.ks3 >= 0.0, "ks3", g.ks3, "must be >= 0")?;
        check(g.kp2 > 0.0, "kp2", g.kp2, "must be > 0")?;
        check(g.ksp2 >= 0.0, "ksp2", g.ksp2, "must be >= 0")?;
        check(g.w3 >= 0.0, "w3", g.w3, "must be >= 0")?;
        check(
            (0.0..=1.0).contains(&g.blend_x2),
            "blend_x2",
            g.blend_x2,
            "must be in [0, 1]",
        )?;
        check(g.kz1_comp >= 0.0, "kz1_comp", g.kz1_comp, "must be >= 0")?;
        check(g.lead >= 0.0, "lead", g.lead, "must be >= 0")?;
        check_vec("gamma", &g.gamma, |_, x| x >= 0.0, "must be >= 0")?;
        check_vec("gamma_p", &g.gamma_p, |_, x| x >= 0.0, "must be >= 0")?;
        Ok(())
    }

    /// The pressure-loop bounds and initial estimate; checked after `theta_p_min` of the model bounds.
    pub fn validate_theta_p(&self) -> Result<(), ParamError> {
        let g = self;
        check_vec(
            "theta_p_max",
            &g.theta_p_max,
            |i, x| x >= g.theta_p_min[i],
            "must be >= theta_p_min",
        )?;
        check_vec(
            "theta_p_min",
            &g.theta_p_min,
            |i, x| i != 0 || x > 0.0,
            "theta_beta bound must be > 0",
        )?;
        Ok(())
    }

    /// theta_p_hat_0 inside its bounds.
    pub fn validate_theta_p_hat_0(&self) -> Result<(), ParamError> {
        let g = self;
        check_vec(
            "theta_p_hat_0",
            &g.theta_p_hat_0,
            |i, x| x >= g.theta_p_min[i] && x <= g.theta_p_max[i],
            "must lie in [theta_p_min, theta_p_max]",
        )
    }
}

/// The ARC law's own state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArcState {
    /// Estimates theta_hat, units as in [`ControllerParams::theta_min`], eq. (19).
    pub theta_hat: SVector<f64, 6>,
    /// Estimates theta_p_hat [Pa, Pa*m^3/s], eq. (19) with (35).
    pub theta_p_hat: SVector<f64, 2>,
    /// Previous desired rod pressure P2d(k-1) \[Pa\] (its rate is differenced).
    pub p2d_prev: f64,
}

fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl ArcState {
    /// The initial estimates.
    pub fn new(p: &ControllerParams) -> Self {
        ArcState {
            theta_hat: p.theta_hat_0,
            theta_p_hat: p.arc.theta_p_hat_0,
            p2d_prev: 0.0,
        }
    }

    /// One sample. `adapt` is false in C2 (the estimates stay where they are).
    pub fn step_with(
        &self,
        p: &ControllerParams,
        variant: Variant,
        adapt: bool,
        c: &Sample,
    ) -> Option<(Self, Outputs)> {
        let t = p.T_s;
        let g = &p.arc;
        let (m, traj) = (&c.m, &c.traj);
        let th = self.theta_hat;
        let thp = self.theta_p_hat;

        // Step 1 (eqs. 20-25).
        let s1 = motion::step1(p, &th, traj, m.x, m.x_dot, m.p1, m.p2);

        // Pressure loop (eqs. 31-35).
        let p2_d = pressure::p2_desired(p, s1.f_lda);
        let p2d_dot = if c.first { 0.0 } else { (p2_d - self.p2d_prev) / t };
        let pl = pressure::pressure_loop(
            p,
            &thp,
            &pressure::PressureInputs {
                p2_d,
                p2d_dot,
                x1: m.x,
                x2: m.x_dot,
                p2: m.p2,
                xr_dot: traj.xr_dot,
                xr_ddot: traj.xr_ddot,
                variant,
            },
        );
        let u_v2_open = valve::u_v2(pl.q_v2d, m.p2, p.Ps, p.Pt, p.kv2, p.dP_min);
        // Valve 1 compensates the flow valve 2 can actually deliver (its saturated command), not the
        // unreachable request.
        let q_v2_real = -valve::inflow(u_v2_open, m.p2, p.Ps, p.Pt, p.kv2, p.dP_min);
        // The spool overlap the integrator was told of, compensated.
        let u_v2 = valve::through_overlap(u_v2_open, p.overlap);

        // Adaptation of theta1..theta3 first: their rate enters dF_Ld/dt (eq. 26), and their regressor
        // entries in phi3 do not depend on Q_v1da.
        let w3 = match variant {
            Variant::Printed => g.w3,
            // Adapt on tau2 alone: the z3 part (weighted by dF_Ld/dx2 ~ -2e4 N*s/m) dominates otherwise.
            Variant::DelayRobust => 0.0,
        };
        let gamma = if adapt { g.gamma } else { SVector::<f64, 6>::zeros() };
        let tau2 = s1.phi2 * s1.z2;
        // phi3 entries 0..2 only (for the rate used inside dF_Ld/dt).
        let z3_pre = s1.f_l - s1.f_ld;
        let phi3_head = SVector::<f64, 6>::from([
            s1.z2 - s1.df_dx2 * s1.f_l,
            s1.df_dx2 * m.x_dot,
            -s1.df_dx2,
            0.0,
            0.0,
            0.0,
        ]);
        let tau_head = tau2 + phi3_head * (w3 * z3_pre);
        let th_head = projection::project(&th, &gamma, &tau_head, t, &p.theta_min, &p.theta_max);
        let mut th_dot = (th_head - th) / t;
        for i in 3..6 {
            th_dot[i] = 0.0;
        }
        let df_adapt = motion::df_ld_dt_adaptation(&s1, &th, &th_dot, m.x_dot);
        let df_ref = motion::df_ld_dt_reference(p, &th, traj);

        // Step 2 (eqs. 26-30).
        let s2 = motion::step2(
            p,
            &th,
            traj,
            &s1,
            &motion::Step2Inputs {
                x2: m.x_dot,
                x1: m.x,
                q_v2d: q_v2_real,
                df_adapt,
                df_ref,
                variant,
            },
        );
        let u_v1 = valve::through_overlap(valve::u_v1(s2.q_v1d, m.p1, p.Ps, p.Pt, p.kv1, p.dP_min), p.overlap);

        // Full adaptation, eq. (19): tau = tau2 + w3*phi3*z3 (Printed) or tau2 (DelayRobust).
        let tau = tau2 + s2.phi3 * (w3 * s2.z3);
        let th_new = projection::project(&th, &gamma, &tau, t, &p.theta_min, &p.theta_max);
        let gamma_p = if adapt { g.gamma_p } else { SVector::<f64, 2>::zeros() };
        let tau_p = pl.phi_p2 * pl.e_p2;
        let thp_new = projection::project(&thp, &gamma_p, &tau_p, t, &g.theta_p_min, &g.theta_p_max);

        let f_hat = th_new[2] / th_new[0];
        let ok = [u_v1, u_v2, f_hat, s1.z1, s1.z2, s2.z3, s1.f_ld, p2_d, pl.e_p2]
            .iter()
            .all(|v| v.is_finite())
            && all_finite(&th_new)
            && all_finite(&thp_new);
        if !ok {
            return None;
        }
        let out = Outputs {
            u_v1,
            u_v2,
            x_r: traj.x_r,
            x_r_dot: traj.xr_dot,
            x_r_ddot: traj.xr_ddot,
            f_hat,
            z1: s1.z1,
            z2: s1.z2,
            z3: s2.z3,
            f_ld: s1.f_ld,
            p2_d,
            e_p2: pl.e_p2,
            theta_hat: th_new.into(),
            theta_p_hat: thp_new.into(),
            fault: None,
        };
        Some((
            ArcState {
                theta_hat: th_new,
                theta_p_hat: thp_new,
                p2d_prev: p2_d,
            },
            out,
        ))
    }
}

impl Law for ArcState {
    fn step(&self, p: &ControllerParams, c: &Sample) -> Option<(Self, Outputs)> {
        let variant = if p.structure == Structure::Printed {
            Variant::Printed
        } else {
            Variant::DelayRobust
        };
        self.step_with(p, variant, p.mode.adapts(), c)
    }

    /// Finite, every estimate inside its bounds.
    fn check(&self, p: &ControllerParams) -> Result<(), &'static str> {
        if !(all_finite(&self.theta_hat) && all_finite(&self.theta_p_hat) && self.p2d_prev.is_finite()) {
            return Err("the control-law state holds a non-finite value");
        }
        let g = &p.arc;
        let inside = (0..6).all(|i| self.theta_hat[i] >= p.theta_min[i] && self.theta_hat[i] <= p.theta_max[i])
            && (0..2).all(|i| self.theta_p_hat[i] >= g.theta_p_min[i] && self.theta_p_hat[i] <= g.theta_p_max[i]);
        if inside {
            Ok(())
        } else {
            Err("an estimate lies outside its bounds [theta_min, theta_max]")
        }
    }
}
