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

/// Share of the stroke over which [`through_overlap`] blends to zero, so the compensated command stays
/// continuous at u = 0 (a residual dead band of about this size remains).
pub const OVERLAP_BLEND: f64 = 1e-3;

/// The spool command that opens a valve whose spool overlaps by `overlap` (a dead band, as a share of the
/// stroke) as far as `u` opens one without: sign(u)*(overlap + (1 - overlap)*|u|), blended linearly to 0
/// within [`OVERLAP_BLEND`] of u = 0. `overlap = 0` returns `u`.
#[inline]
pub fn through_overlap(u: f64, overlap: f64) -> f64 {
    if overlap <= 0.0 {
        return u;
    }
    let edge = overlap + (1.0 - overlap) * OVERLAP_BLEND;
    let a = libm::fabs(u);
    let c = if a >= OVERLAP_BLEND {
        overlap + (1.0 - overlap) * a
    } else {
        a / OVERLAP_BLEND * edge
    };
    libm::copysign(c.min(1.0), u)
}

/// Share of the dead band within which [`through_overlap_steadied`] steadies a command [-]: told or
/// estimated, an overlap lies within a few per cent of the spool's (the estimate ends 0-4 % above it), so a
/// spool inside this share of it passes no flow.
pub const STEADY_INSIDE: f64 = 0.95;

/// [`through_overlap`], steadied inside the dead band: while the previous command `prev` and the new one
/// both lie within [`STEADY_INSIDE`] of the dead band, the command moves from `prev` towards the new one
/// as a first-order low-pass of corner `w` [rad/s] over the sample time `t` \[s\] does (a share
/// 1 - exp(-w*t) of the way); elsewhere the inverse is exact at once.
/// A spool there passes no flow, so holding it steadier costs the hydraulics nothing; without it the
/// inverse's blend through u = 0 (slope about overlap / [`OVERLAP_BLEND`], 50 for a 5 % overlap) puts a
/// command's measurement noise at rest onto the spool fifty times over. `w` = 0 is [`through_overlap`].
#[inline]
pub fn through_overlap_steadied(u: f64, overlap: f64, prev: f64, w: f64, t: f64) -> f64 {
    let c = through_overlap(u, overlap);
    let inside = STEADY_INSIDE * overlap;
    if libm::fabs(c) <= inside && libm::fabs(prev) <= inside {
        crate::common::low_pass(prev, c, w, t)
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plant's dead band: 0 inside, then linear up to 1 at full stroke.
    fn opening(overlap: f64, s: f64) -> f64 {
        s.signum() * ((s.abs() - overlap).max(0.0) / (1.0 - overlap))
    }

    #[test]
    fn the_overlap_inverse_opens_an_overlapped_spool_as_far_as_asked() {
        for overlap in [0.02, 0.05, 0.2] {
            for k in -100..=100 {
                let u = f64::from(k) / 100.0;
                let c = through_overlap(u, overlap);
                assert!((-1.0..=1.0).contains(&c));
                if u.abs() >= OVERLAP_BLEND {
                    assert!((opening(overlap, c) - u).abs() < 1e-12, "overlap {overlap}, u {u}");
                }
            }
            // Continuous at the blend's edge and through zero.
            let e = OVERLAP_BLEND;
            assert!((through_overlap(e * (1.0 - 1e-12), overlap) - through_overlap(e, overlap)).abs() < 1e-9);
            assert_eq!(through_overlap(0.0, overlap), 0.0);
            assert_eq!(through_overlap(-0.3, overlap), -through_overlap(0.3, overlap));
        }
        assert_eq!(through_overlap(0.37, 0.0), 0.37);
    }

    #[test]
    fn a_steadied_command_moves_slowly_only_where_the_spool_passes_no_flow() {
        let (ov, t) = (0.05, 5e-3);
        let w = -libm::log(0.9) / t; // a tenth of the way per sample
        let k = 0.1;
        // Inside the dead band: a tenth of the way from the previous command.
        let u = 0.2 * OVERLAP_BLEND;
        let c = through_overlap(u, ov);
        assert!(c.abs() < STEADY_INSIDE * ov);
        let s = through_overlap_steadied(u, ov, -c, w, t);
        assert!((s - (-c + k * 2.0 * c)).abs() < 1e-12, "{s}");
        assert_eq!(opening(ov, s), 0.0);
        // Leaving it, or coming from outside it: the exact inverse at once.
        for (u, prev) in [(0.3, 0.0), (-0.01, 0.0), (u, 0.4), (0.99 * OVERLAP_BLEND, 0.0)] {
            let c = through_overlap(u, ov);
            assert!(c.abs() > STEADY_INSIDE * ov || prev > STEADY_INSIDE * ov);
            assert_eq!(through_overlap_steadied(u, ov, prev, w, t), c, "u {u}, prev {prev}");
        }
        // No overlap, or w = 0: the plain inverse.
        assert_eq!(through_overlap_steadied(1e-4, 0.0, 0.3, w, t), 1e-4);
        assert_eq!(through_overlap_steadied(u, ov, -c, 0.0, t), c);
    }
}
