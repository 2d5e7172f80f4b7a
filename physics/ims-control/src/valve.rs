//! Valve inversion, eq. (36), with the project's sign convention.
//!
//! Both 3/3 valves obey the same law: u > 0 connects the chamber to supply (flow into the chamber,
//! dP = Ps - P), u < 0 connects it to tank (flow out, dP = P - Pt). The paper's eq. (4) uses
//! "Ps - Pi if u > 0" for both valves while eq. (2) counts Q2 as flow out; we keep one convention for
//! the valves and let the pressure loop's Q_v2 be the flow out of chamber 2.

/// Spool command [-] in [-1, 1] that makes the flow INTO a chamber at pressure `p` \[Pa\] equal to
/// `q_in` [m^3/s]: u = q_in / (kv*sqrt(dP)), eq. (36).
///
/// The drop dP is chosen by the sign of the flow (eq. (4)) and floored at `dp_min` \[Pa\] so the
/// inversion stays bounded when the chamber approaches supply or tank pressure. Returns 0 for a
/// non-finite request.
pub fn u_for_inflow(q_in: f64, p: f64, ps: f64, pt: f64, kv: f64, dp_min: f64) -> f64 {
    let dp = if q_in > 0.0 { ps - p } else { p - pt };
    let u = q_in / (kv * libm::sqrt(dp.max(dp_min)));
    if u.is_finite() {
        u.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The flow INTO the chamber [m^3/s] that command `u` produces by the controller's model, eqs. (3)-(4)
/// (with the same dP floor as the inversion, so `inflow(u_for_inflow(q)) == q` when unsaturated).
pub fn inflow(u: f64, p: f64, ps: f64, pt: f64, kv: f64, dp_min: f64) -> f64 {
    let dp = if u > 0.0 { ps - p } else { p - pt };
    kv * u * libm::sqrt(dp.max(dp_min))
}

/// Valve 1 command for the desired flow into chamber 1, Q_v1d [m^3/s].
pub fn u_v1(q_v1d: f64, p1: f64, ps: f64, pt: f64, kv: f64, dp_min: f64) -> f64 {
    u_for_inflow(q_v1d, p1, ps, pt, kv, dp_min)
}

/// Valve 2 command for the desired flow OUT of chamber 2, Q_v2d [m^3/s]: u_v2 = -Q_v2d/(kv*sqrt(dP2)).
pub fn u_v2(q_v2d: f64, p2: f64, ps: f64, pt: f64, kv: f64, dp_min: f64) -> f64 {
    u_for_inflow(-q_v2d, p2, ps, pt, kv, dp_min)
}
