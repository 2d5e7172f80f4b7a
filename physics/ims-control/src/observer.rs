//! Load and velocity observer on the measured pressure force.
//!
//! The pressures are measured, so the hydraulic force F_L = P1*A1 - P2*A2 is known at every sample and
//! the mechanics m*x_ddot = F_L - b*x_dot + F (eq. (1)) leave one unknown, the external force F. The
//! observer treats d = F/m as a constant acceleration bias and estimates it (and, without a velocity
//! sensor, the velocity) from the position or the velocity measurement. It only uses the mechanical
//! model (m, b from `theta_hat_0`), so errors in the valve flow gains or in beta_e do not enter the
//! load estimate. Discrete-time current estimator with every pole at z = exp(-obs_w*T):
//!
//! * `Estimated` velocity (state x, v, d, measurement x): gains alpha = 1 - p^3,
//!   beta = 2 - 3p + p^3 - (1-p)^3/2, gamma = (1-p)^3 on x, v*T, d*T^2.
//! * `Input` velocity (state v, d, measurement x_dot): alpha = 1 - p^2, beta = (1-p)^2 on v, d*T.

use crate::params::{ControllerParams, VelocitySource};
use serde::{Deserialize, Serialize};

/// Observer state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observer {
    /// Position estimate \[m\].
    pub x: f64,
    /// Velocity estimate [m/s].
    pub v: f64,
    /// External force over mass, d = F/m [m/s^2].
    pub d: f64,
    /// Hydraulic force of the previous sample \[N\] (trapezoidal prediction).
    pub f_l_prev: f64,
}

/// Assumed moving mass \[kg\] and viscous friction [N*s/m] (the initial estimates of theta1, theta2).
pub fn mechanics(p: &ControllerParams) -> (f64, f64) {
    let m = 1.0 / p.theta_hat_0[0];
    (m, p.theta_hat_0[1] * m)
}

impl Observer {
    /// At the first sample: at rest, the load balancing the measured force (F = b*v - F_L).
    pub fn new(p: &ControllerParams, x: f64, v: f64, f_l: f64) -> Self {
        let (m, b) = mechanics(p);
        Observer {
            x,
            v,
            d: (b * v - f_l) / m,
            f_l_prev: f_l,
        }
    }

    /// Load estimate F_hat = m*d \[N\].
    pub fn f_hat(&self, p: &ControllerParams) -> f64 {
        mechanics(p).0 * self.d
    }

    /// One sample with the measured position `x`, velocity `x_dot` (used only with
    /// [`VelocitySource::Input`]) and hydraulic force `f_l`.
    pub fn step(&self, p: &ControllerParams, x: f64, x_dot: f64, f_l: f64) -> Self {
        let t = p.T_s;
        let (m, b) = mechanics(p);
        let pole = libm::exp(-p.obs_w * t);
        // Acceleration over the past interval from the mean hydraulic force.
        let acc = (0.5 * (f_l + self.f_l_prev) - b * self.v) / m + self.d;
        let v_p = self.v + t * acc;
        let x_p = self.x + t * self.v + 0.5 * t * t * acc;
        let q = 1.0 - pole;
        match p.velocity_source {
            VelocitySource::Estimated => {
                let e = x - x_p;
                let alpha = 1.0 - pole * pole * pole;
                let gamma = q * q * q;
                let beta = 2.0 - 3.0 * pole + pole * pole * pole - 0.5 * gamma;
                Observer {
                    x: x_p + alpha * e,
                    v: v_p + beta * e / t,
                    d: self.d + gamma * e / (t * t),
                    f_l_prev: f_l,
                }
            }
            VelocitySource::Input => {
                let e = x_dot - v_p;
                let alpha = 1.0 - pole * pole;
                let beta = q * q;
                Observer {
                    x,
                    v: v_p + alpha * e,
                    d: self.d + beta * e / t,
                    f_l_prev: f_l,
                }
            }
        }
    }
}
