//! Discontinuous projection, eq. (19), in discrete time.
//!
//! In continuous time a component at its bound whose update points outward is frozen. Sampled at T,
//! the same effect is an explicit Euler step of Gamma*tau followed by a clamp into
//! [theta_min, theta_max]: an estimate can never leave its bounds, and an inward update is taken
//! in full.

use nalgebra::SVector;

/// theta_hat(k+1) = clamp(theta_hat(k) + T * Gamma * tau, theta_min, theta_max), eq. (19).
///
/// `gamma` is the diagonal of Gamma. Components with a non-finite increment are left unchanged, so
/// the result is always within bounds when `theta_hat` is.
pub fn project<const N: usize>(
    theta_hat: &SVector<f64, N>,
    gamma: &SVector<f64, N>,
    tau: &SVector<f64, N>,
    t_s: f64,
    theta_min: &SVector<f64, N>,
    theta_max: &SVector<f64, N>,
) -> SVector<f64, N> {
    let mut out = *theta_hat;
    for i in 0..N {
        // A zero rate means "not adapted": skip so 0 * inf cannot poison the estimate.
        if gamma[i] == 0.0 {
            continue;
        }
        let cand = theta_hat[i] + t_s * gamma[i] * tau[i];
        if cand.is_finite() {
            out[i] = cand.max(theta_min[i]).min(theta_max[i]);
        }
    }
    out
}
