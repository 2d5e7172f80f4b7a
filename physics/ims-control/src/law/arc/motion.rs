//! Motion control of valve 1: adaptive robust backstepping, Steps 1 and 2, eqs. (20)-(30).
//!
//! theta = [1/m, b/m, F_n/m, beta_e, beta_e*Q1~, beta_e*Q2~] (paper Section 2). Step 1 turns the
//! position error into a desired hydraulic force F_Ld; Step 2 turns the force error into the desired
//! flow into chamber 1, Q_v1d.

use super::Variant;
use crate::common::Trajectory;
use crate::params::ControllerParams;
use nalgebra::SVector;

/// Results of Step 1 (motion tracking), eqs. (20)-(25).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step1 {
    /// z1 = x1 - x_r \[m\], eq. (20).
    pub z1: f64,
    /// x_2eq = xr_dot - k1*z1 [m/s], eq. (20).
    pub x_2eq: f64,
    /// z2 = x2 - x_2eq [m/s], eq. (20).
    pub z2: f64,
    /// F_L = x3*A1 - x4*A2 \[N\], eq. (21).
    pub f_l: f64,
    /// Model compensation F_Lda \[N\], eq. (23).
    pub f_lda: f64,
    /// Feedback F_Lds = F_Lds1 + F_Lds2 \[N\], eqs. (23)-(24).
    pub f_lds: f64,
    /// F_Ld = F_Lda + F_Lds \[N\], eq. (23).
    pub f_ld: f64,
    /// Regressor phi2 = [F_Lda, -x2, 1, 0, 0, 0], eq. (25).
    pub phi2: SVector<f64, 6>,
    /// dF_Ld/dx1 [N/m].
    pub df_dx1: f64,
    /// dF_Ld/dx2 [N*s/m].
    pub df_dx2: f64,
}

/// Step 1, eqs. (20)-(25). `x1`, `x2`, `p1`, `p2` are the measured position, velocity, pressures.
pub fn step1(p: &ControllerParams, th: &SVector<f64, 6>, r: &Trajectory, x1: f64, x2: f64, p1: f64, p2: f64) -> Step1 {
    let z1 = x1 - r.x_r;
    let x_2eq = r.xr_dot - p.arc.k1 * z1;
    let z2 = x2 - x_2eq;
    // d/dt x_2eq = xr_ddot - k1*(x2 - xr_dot)
    let x_2eq_dot = r.xr_ddot - p.arc.k1 * (x2 - r.xr_dot);
    let f_l = p1 * p.A1 - p2 * p.A2;
    let f_lda = (th[1] * x2 - th[2] + x_2eq_dot) / th[0];
    // F_Lds1 = -k2*z2/theta1_min (eq. 23) and the linear robust term F_Lds2 = -ks2*z2 (eq. 24).
    let k_z2 = p.arc.k2 / p.theta_min[0] + p.arc.ks2;
    let f_lds = -k_z2 * z2;
    let phi2 = SVector::<f64, 6>::from([f_lda, -x2, 1.0, 0.0, 0.0, 0.0]);
    Step1 {
        z1,
        x_2eq,
        z2,
        f_l,
        f_lda,
        f_lds,
        f_ld: f_lda + f_lds,
        phi2,
        df_dx1: -k_z2 * p.arc.k1,
        df_dx2: (th[1] - p.arc.k1) / th[0] - k_z2,
    }
}

/// dF_Ld/dt|reference: derivative of F_Ld along the planned trajectory with the states frozen [N/s].
pub fn df_ld_dt_reference(p: &ControllerParams, th: &SVector<f64, 6>, r: &Trajectory) -> f64 {
    let k_z2 = p.arc.k2 / p.theta_min[0] + p.arc.ks2;
    (r.xr_dddot + p.arc.k1 * r.xr_ddot) / th[0] + k_z2 * (r.xr_ddot + p.arc.k1 * r.xr_dot)
}

/// dF_Ld/dtheta_hat . theta_hat_dot [N/s] (only theta1..theta3 enter F_Ld; F_Lds1 uses theta1_min).
pub fn df_ld_dt_adaptation(s1: &Step1, th: &SVector<f64, 6>, th_dot: &SVector<f64, 6>, x2: f64) -> f64 {
    let d_th1 = -s1.f_lda / th[0];
    let d_th2 = x2 / th[0];
    let d_th3 = -1.0 / th[0];
    d_th1 * th_dot[0] + d_th2 * th_dot[1] + d_th3 * th_dot[2]
}

/// Results of Step 2 (force tracking), eqs. (26)-(30).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step2 {
    /// z3 = F_L - F_Ld \[N\], Step 2.
    pub z3: f64,
    /// Calculable part of dF_Ld/dt [N/s], eq. (26).
    pub df_ldc: f64,
    /// Model compensation Q_v1da [m^3/s], eq. (27) (with the missing -(A1/V1)*theta5_hat term).
    pub q_v1da: f64,
    /// Desired flow into chamber 1, Q_v1d = Q_v1da + Q_v1ds [m^3/s], eq. (27).
    pub q_v1d: f64,
    /// Regressor phi3, eq. (30).
    pub phi3: SVector<f64, 6>,
}

/// Inputs to Step 2 that come from elsewhere in the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step2Inputs {
    /// Measured velocity x2 [m/s].
    pub x2: f64,
    /// Measured position x1 \[m\].
    pub x1: f64,
    /// Flow out of chamber 2 expected from the pressure loop, Q_v2d [m^3/s], eq. (33).
    pub q_v2d: f64,
    /// dF_Ld/dtheta_hat . theta_hat_dot [N/s].
    pub df_adapt: f64,
    /// dF_Ld/dt|reference [N/s].
    pub df_ref: f64,
    /// Printed or delay-robust flow compensation.
    pub variant: Variant,
}

/// Step 2, eqs. (26)-(30).
pub fn step2(p: &ControllerParams, th: &SVector<f64, 6>, r: &Trajectory, s1: &Step1, i: &Step2Inputs) -> Step2 {
    let (v1, v2) = crate::common::volumes(p, i.x1);
    let z3 = s1.f_l - s1.f_ld;
    let x2 = i.x2;
    // Velocity used by the flow compensation. Printed: the measured x2 (eq. 27). DelayRobust: a blend
    // leaning on the planned velocity plus a lead, because with one sample of delay the measured
    // velocity term acts as a damper of rate ~1.5*T*omega_h^2, beyond the sampled-loop limit 2/T.
    let (v_comp, predicted) = match i.variant {
        Variant::Printed => (x2, s1.df_dx2 * (th[0] * s1.f_l - th[1] * x2 + th[2])),
        Variant::DelayRobust => (
            p.arc.blend_x2 * x2 + (1.0 - p.arc.blend_x2) * r.xr_dot - p.arc.kz1_comp * s1.z1
                + p.arc.lead * p.T_s * r.xr_ddot,
            // The predicted-acceleration term is wrong by F/m until F_hat converges; dropped.
            0.0,
        ),
    };
    let df_ldc = s1.df_dx1 * x2 + predicted + i.df_ref + i.df_adapt;
    let c1 = p.A1 / v1;
    let c2 = p.A2 / v2;
    let k_xx = (p.A1 * c1 + p.A2 * c2) * th[3];
    let q_v1da =
        (k_xx * v_comp - c2 * th[3] * i.q_v2d - c1 * th[4] - c2 * th[5] + df_ldc - th[0] * s1.z2) / (c1 * th[3]);
    let q_v1ds = -(v1_over_a1_beta_min(p, v1) * p.arc.k3 + p.arc.ks3) * z3;
    let q_v1d = q_v1da + q_v1ds;
    let phi3 = SVector::<f64, 6>::from([
        s1.z2 - s1.df_dx2 * s1.f_l,
        s1.df_dx2 * x2,
        -s1.df_dx2,
        -(p.A1 * c1 + p.A2 * c2) * x2 + c1 * q_v1da + c2 * i.q_v2d,
        c1,
        c2,
    ]);
    Step2 {
        z3,
        df_ldc,
        q_v1da,
        q_v1d,
        phi3,
    }
}

/// V1/(A1*theta4_min) [m^3/(s) per N/s], the scaling of k3 in Q_v1ds1, eq. (27).
fn v1_over_a1_beta_min(p: &ControllerParams, v1: f64) -> f64 {
    v1 / (p.A1 * p.theta_min[3])
}
