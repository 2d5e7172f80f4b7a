//! Valve flow law, paper eqs (3)-(4), with the project's sign convention and regularization.

/// Regularized square root of eq. (3): dP / (dP^2 + p_cr^2)^(1/4) [sqrt(Pa)].
///
/// Equals sign(dP)*sqrt(|dP|) for |dP| >> p_cr and is linear (slope 1/sqrt(p_cr)) near 0,
/// so the flow stays smooth through dP = 0 and reverses sign with dP (reverse flow).
#[inline]
pub fn regularized_sqrt(dp: f64, p_cr: f64) -> f64 {
    // sqrt(sqrt(.)) is much cheaper than powf(0.25) and exact to rounding.
    dp / (dp * dp + p_cr * p_cr).sqrt().sqrt()
}

/// Signed flow INTO chamber i through its 3/3 valve, eqs (3)-(4) [m^3/s].
///
/// `u` is the (saturated) spool position in [-1, 1]: u > 0 connects the chamber to supply
/// (dP = Ps - P), u < 0 to tank (dP = P - Pt). dP keeps its sign, so a chamber above supply
/// pushes oil back into the supply line and one below tank draws oil from the tank.
/// Both branches give 0 at u = 0, so the law is continuous in u.
#[inline]
pub fn valve_flow_in(kv: f64, u: f64, p: f64, ps: f64, pt: f64, p_cr: f64) -> f64 {
    let dp = if u > 0.0 { ps - p } else { p - pt };
    kv * u * regularized_sqrt(dp, p_cr)
}
