//! Directional derivatives of the plant's right-hand side (forward mode, by hand): J * d for a direction
//! d in the states and the inputs, the Jacobian column by column for an importer's stiff solver (FMI's
//! fmi2GetDirectionalDerivative). Each term differentiates the corresponding term of
//! `equations::rhs`; where that is only piecewise smooth (volume floor, end stops, overlap, saturation,
//! the cavitation barrier's switch on the sign of the rate) the derivative of the branch the point lies
//! on is taken, as the right-hand side itself takes that branch.

use crate::equations::{opening, volumes};
use crate::orifice::regularized_sqrt;
use crate::params::PlantParams;
use crate::state::{PlantInputs, PlantState, N_STATES};

/// A value and its directional derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
struct D {
    v: f64,
    d: f64,
}

const fn d(v: f64, d: f64) -> D {
    D { v, d }
}

/// Derivative of `regularized_sqrt(dp, p_cr)` with respect to dp [1/sqrt(Pa)].
fn regularized_sqrt_slope(dp: f64, p_cr: f64) -> f64 {
    let s = dp * dp + p_cr * p_cr;
    (1.0 - 0.5 * dp * dp / s) / s.sqrt().sqrt()
}

/// The saturated spool command and its derivative (zero outside (-1, 1), as the clamp there).
fn saturated(u: D) -> D {
    if u.v.abs() < 1.0 {
        u
    } else {
        d(u.v.clamp(-1.0, 1.0), 0.0)
    }
}

/// The valve opening with overlap, differentiated.
fn opening_d(overlap: f64, s: D) -> D {
    let v = opening(overlap, s.v);
    if overlap > 0.0 {
        let slope = if s.v.abs() > overlap {
            1.0 / (1.0 - overlap)
        } else {
            0.0
        };
        d(v, slope * s.d)
    } else {
        d(v, s.d)
    }
}

/// `valve_flow_in`, differentiated in the opening and the chamber pressure.
fn valve_flow_in_d(kv: f64, o: D, p: D, ps: f64, pt: f64, p_cr: f64) -> D {
    let (dp, ddp) = if o.v > 0.0 { (ps - p.v, -p.d) } else { (p.v - pt, p.d) };
    let r = regularized_sqrt(dp, p_cr);
    d(
        kv * o.v * r,
        kv * (o.d * r + o.v * regularized_sqrt_slope(dp, p_cr) * ddp),
    )
}

/// `end_stop_force`, differentiated in position and velocity.
fn end_stop_force_d(p: &PlantParams, x: D, v: D) -> f64 {
    let (pen, dpen, sign) = if x.v < 0.0 {
        (-x.v, -x.d, 1.0)
    } else if x.v > p.x_max {
        (x.v - p.x_max, x.d, -1.0)
    } else {
        return 0.0;
    };
    let ramp = (pen / p.d_stop).min(1.0);
    let dramp = if pen / p.d_stop < 1.0 { dpen / p.d_stop } else { 0.0 };
    sign * p.k_stop * dpen - p.c_stop * (dramp * v.v + ramp * v.d)
}

/// `cavitation_barrier`, differentiated in the pressure and the rate.
fn cavitation_barrier_d(p: &PlantParams, pressure: D, rate: D) -> f64 {
    if rate.v >= 0.0 {
        return rate.d;
    }
    let raw = (pressure.v - p.p_min) / p.p_band;
    let xi = raw.clamp(0.0, 1.0);
    let dxi = if raw > 0.0 && raw < 1.0 {
        pressure.d / p.p_band
    } else {
        0.0
    };
    let g = xi * xi * (3.0 - 2.0 * xi);
    let dg = 6.0 * xi * (1.0 - xi) * dxi;
    rate.d * g + rate.v * dg
}

/// The directional derivative of the plant's right-hand side [x_dot, x_ddot, dP1/dt, dP2/dt, ds1/dt,
/// ds2/dt] at `state` with `inputs` (as given, before saturation), in the direction `dx` of the states
/// [x, v, P1, P2, s1, s2] and `du` of the inputs; also that of the flows into the chambers (Q1, Q2).
pub fn directional_derivative(
    p: &PlantParams,
    state: &PlantState,
    inputs: &PlantInputs,
    dx: &[f64; N_STATES],
    du: &PlantInputs,
) -> ([f64; N_STATES], [f64; 2]) {
    let y = state.to_array();
    let (x, v, p1, p2) = (d(y[0], dx[0]), d(y[1], dx[1]), d(y[2], dx[2]), d(y[3], dx[3]));
    let u1 = saturated(d(inputs.u_v1, du.u_v1));
    let u2 = saturated(d(inputs.u_v2, du.u_v2));
    let (s1, s2, ds1, ds2) = if p.tau_spool > 0.0 {
        let (s1, s2) = (d(y[4], dx[4]), d(y[5], dx[5]));
        (s1, s2, (u1.d - s1.d) / p.tau_spool, (u2.d - s2.d) / p.tau_spool)
    } else {
        (u1, u2, 0.0, 0.0)
    };

    // eq. (1) with the end stops and the smooth Coulomb friction.
    let mut dforce = p.A1 * p1.d - p.A2 * p2.d - p.b * v.d + du.F_ext + end_stop_force_d(p, x, v);
    if p.F_c > 0.0 {
        let t = (v.v / p.v_c).tanh();
        dforce -= p.F_c * (1.0 - t * t) * v.d / p.v_c;
    }
    let dacc = dforce / p.m;

    // eqs (3)-(4) and the leakage.
    let q1 = valve_flow_in_d(p.kv1, opening_d(p.overlap, s1), p1, p.Ps, p.Pt, p.p_cr);
    let q2 = valve_flow_in_d(p.kv2, opening_d(p.overlap, s2), p2, p.Ps, p.Pt, p.p_cr);
    let (q1_net, q2_net) = if p.C_leak > 0.0 {
        let leak = d(p.C_leak * (p1.v - p2.v), p.C_leak * (p1.d - p2.d));
        (d(q1.v - leak.v, q1.d - leak.d), d(q2.v + leak.v, q2.d + leak.d))
    } else {
        (q1, q2)
    };

    // eq. (2): rate = beta_e / V(x) * (flow), V floored at V_min.
    let (v1, v2) = volumes(p, x.v);
    let dv1 = if p.V01 + p.A1 * x.v > p.V_min { p.A1 * x.d } else { 0.0 };
    let dv2 = if p.V02 + p.A2 * (p.x_max - x.v) > p.V_min {
        -p.A2 * x.d
    } else {
        0.0
    };
    let flow1 = d(-p.A1 * v.v + q1_net.v, -p.A1 * v.d + q1_net.d);
    let flow2 = d(p.A2 * v.v + q2_net.v, p.A2 * v.d + q2_net.d);
    let rate1 = d(
        p.beta_e / v1 * flow1.v,
        p.beta_e * (flow1.d / v1 - flow1.v * dv1 / (v1 * v1)),
    );
    let rate2 = d(
        p.beta_e / v2 * flow2.v,
        p.beta_e * (flow2.d / v2 - flow2.v * dv2 / (v2 * v2)),
    );
    let dp1 = cavitation_barrier_d(p, p1, rate1);
    let dp2 = cavitation_barrier_d(p, p2, rate2);

    ([v.d, dacc, dp1, dp2, ds1, ds2], [q1.d, q2.d])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::derivatives;

    /// A small deterministic generator (SplitMix64) for test points.
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
    }

    /// Central differences of the right-hand side (and of Q1, Q2) in direction (dx, du).
    fn central(p: &PlantParams, s: &PlantState, u: &PlantInputs, dx: &[f64; 6], du: &PlantInputs, h: f64) -> [f64; 8] {
        let at = |e: f64| {
            let y = s.to_array();
            let ys: [f64; 6] = std::array::from_fn(|i| y[i] + e * dx[i]);
            let ue = PlantInputs {
                u_v1: u.u_v1 + e * du.u_v1,
                u_v2: u.u_v2 + e * du.u_v2,
                F_ext: u.F_ext + e * du.F_ext,
            };
            let (dd, aux) = derivatives(p, &PlantState::from_array(&ys), &ue);
            [dd.dx, dd.dv, dd.dP1, dd.dP2, dd.ds1, dd.ds2, aux.Q1, aux.Q2]
        };
        let (a, b) = (at(h), at(-h));
        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
    }

    /// Against central differences at random states in every regime: inside the stroke and in the end
    /// stops, pressures across the cavitation band and above supply, spools in and out of the overlap,
    /// with and without spool lag, friction and leakage.
    #[test]
    fn directional_derivatives_match_central_differences() {
        let mut rng = Rng(20);
        let mut checked = 0;
        for k in 0..4000 {
            let mut p = PlantParams::default();
            if k % 2 == 1 {
                p.tau_spool = 0.01;
            }
            if k % 3 == 1 {
                p.F_c = 300.0;
                p.C_leak = 1e-12;
            }
            if k % 5 == 2 {
                p.overlap = 0.1;
            }
            let s = PlantState {
                x: rng.range(-2e-4, p.x_max + 2e-4),
                v: rng.range(-0.6, 0.6),
                P1: rng.range(0.0, 1.1 * p.Ps),
                P2: rng.range(0.0, 1.1 * p.Ps),
                s1: rng.range(-1.0, 1.0),
                s2: rng.range(-1.0, 1.0),
            };
            let u = PlantInputs {
                u_v1: rng.range(-1.2, 1.2),
                u_v2: rng.range(-1.2, 1.2),
                F_ext: rng.range(-5e4, 5e4),
            };
            let dx = [
                rng.range(-1.0, 1.0) * 1e-3,
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0) * 1e6,
                rng.range(-1.0, 1.0) * 1e6,
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ];
            let du = PlantInputs {
                u_v1: rng.range(-1.0, 1.0),
                u_v2: rng.range(-1.0, 1.0),
                F_ext: rng.range(-1e4, 1e4),
            };
            let (jd, jq) = directional_derivative(&p, &s, &u, &dx, &du);
            let ours: Vec<f64> = jd.iter().chain(&jq).copied().collect();
            // Two step sizes: where both differences agree the point is away from a kink, and the
            // analytic derivative must agree with them.
            let (c1, c2) = (central(&p, &s, &u, &dx, &du, 1e-7), central(&p, &s, &u, &dx, &du, 1e-8));
            for i in 0..8 {
                let scale = c1[i].abs().max(c2[i].abs()).max(1e-12 * (1.0 + ours[i].abs()));
                if (c1[i] - c2[i]).abs() > 1e-5 * scale + 1e-9 {
                    continue; // a kink (branch switch) within the difference step
                }
                let err = (ours[i] - c1[i]).abs();
                assert!(
                    err <= 1e-5 * scale + 1e-9,
                    "component {i} at {s:?}, {u:?}, {p:?}: analytic {} vs differences {} / {}",
                    ours[i],
                    c1[i],
                    c2[i]
                );
                checked += 1;
            }
        }
        assert!(checked > 4000 * 8 * 9 / 10, "only {checked} components away from kinks");
    }
}
