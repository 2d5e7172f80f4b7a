//! The paper's three simulation cases as pure functions of time.
//!
//! The paper shows its cases only as figures; the concrete formulas here are the project's reading of
//! them (documented in `docs/cases.md`). Every function is right-continuous: at a breakpoint the value of
//! the segment that starts there is returned. Times within [`SNAP`] of a breakpoint count as the
//! breakpoint, so a master that accumulates `t += h` (and lands a few ulps early) sees the same branch
//! as one that computes `t = k*h`.

#![forbid(unsafe_code)]

/// Times closer than this to a breakpoint are taken as the breakpoint [s].
pub const SNAP: f64 = 1e-9;

/// One of the paper's three cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// Forth-and-back quintic move with a -32 kN load step at 2 s (C1 vs C2).
    One,
    /// Velocity-jumping ramps with square-wave dithers, -10 kN load (C1 vs C3).
    Two,
    /// Trapezoidal point-to-point move cruising at 0.6 m/s, above the 0.5 m/s limit, -10 kN (C1 vs C3).
    Three,
}

/// Reference and load at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// Desired position x_d [m].
    pub x_d: f64,
    /// Its time derivative [m/s] (zero across the dither's jumps, which are discontinuities).
    pub x_d_dot: f64,
    /// Its second time derivative [m/s^2].
    pub x_d_ddot: f64,
    /// External force F_ext on the piston [N], positive in +x.
    pub f_ext: f64,
}

impl Case {
    /// The case with the paper's number (1, 2 or 3).
    pub fn from_number(n: i64) -> Option<Case> {
        match n {
            1 => Some(Case::One),
            2 => Some(Case::Two),
            3 => Some(Case::Three),
            _ => None,
        }
    }

    /// The paper's number of the case.
    pub fn number(self) -> i32 {
        match self {
            Case::One => 1,
            Case::Two => 2,
            Case::Three => 3,
        }
    }

    /// Length of the case [s].
    pub fn stop_time(self) -> f64 {
        match self {
            Case::One => 7.0,
            Case::Two => 7.5,
            Case::Three => 4.0,
        }
    }

    /// Reference and load at time `t` [s].
    pub fn reference(self, t: f64) -> Reference {
        match self {
            Case::One => case1(t),
            Case::Two => case2(t),
            Case::Three => case3(t),
        }
    }
}

/// `true` when `t` is at or after breakpoint `b`, with [`SNAP`] tolerance.
fn after(t: f64, b: f64) -> bool {
    t >= b - SNAP
}

/// Position, velocity and acceleration of a minimum-jerk (quintic) move from `x0` to `x1` over
/// `[t0, t0 + dur]`.
fn quintic(t: f64, t0: f64, dur: f64, x0: f64, x1: f64) -> (f64, f64, f64) {
    let tau = ((t - t0) / dur).clamp(0.0, 1.0);
    let dx = x1 - x0;
    let s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
    let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
    (x0 + dx * s, dx * ds / dur, dx * dds / (dur * dur))
}

fn case1(t: f64) -> Reference {
    let (x_d, x_d_dot, x_d_ddot) = if !after(t, 2.0) {
        (0.1, 0.0, 0.0)
    } else if !after(t, 3.6) {
        quintic(t, 2.0, 1.6, 0.1, 0.5)
    } else if !after(t, 5.2) {
        quintic(t, 3.6, 1.6, 0.5, 0.1)
    } else {
        (0.1, 0.0, 0.0)
    };
    let f_ext = if after(t, 2.0) { -32.0e3 } else { 0.0 };
    Reference { x_d, x_d_dot, x_d_ddot, f_ext }
}

/// Case 2's square-wave dither: +5 mm / -5 mm at 10 Hz for 0.2 s from `t0`.
fn dither(t: f64, t0: f64) -> f64 {
    if !after(t, t0) || after(t, t0 + 0.2) {
        return 0.0;
    }
    // Half periods of 0.05 s: even ones are +5 mm, odd ones -5 mm.
    let half = (((t - t0) / 0.05) + SNAP / 0.05).floor().max(0.0) as i64;
    if half % 2 == 0 {
        5e-3
    } else {
        -5e-3
    }
}

fn case2(t: f64) -> Reference {
    const V: f64 = 0.3;
    let (base, x_d_dot) = if !after(t, 1.8) {
        (0.1, 0.0)
    } else if !after(t, 3.2) {
        (0.1 + V * (t - 1.8), V)
    } else if !after(t, 4.6) {
        (0.52, 0.0)
    } else if !after(t, 6.0) {
        (0.52 - V * (t - 4.6), -V)
    } else {
        (0.1, 0.0)
    };
    Reference { x_d: base + dither(t, 1.8) + dither(t, 4.6), x_d_dot, x_d_ddot: 0.0, f_ext: -10.0e3 }
}

/// Case 3's trapezoidal move: 0.1 m to 0.5 m from 1.0 s, 1 m/s^2 up and down, cruise at 0.6 m/s.
fn case3(t: f64) -> Reference {
    const A: f64 = 1.0;
    const V: f64 = 0.6;
    const T0: f64 = 1.0;
    const X0: f64 = 0.1;
    const X1: f64 = 0.5;
    let t_acc = V / A;
    let d_acc = 0.5 * A * t_acc * t_acc;
    let t_cruise = (X1 - X0 - 2.0 * d_acc) / V;
    let t1 = T0 + t_acc;
    let t2 = t1 + t_cruise;
    let t3 = t2 + t_acc;
    let (x_d, x_d_dot, x_d_ddot) = if !after(t, T0) {
        (X0, 0.0, 0.0)
    } else if !after(t, t1) {
        let s = t - T0;
        (X0 + 0.5 * A * s * s, A * s, A)
    } else if !after(t, t2) {
        (X0 + d_acc + V * (t - t1), V, 0.0)
    } else if !after(t, t3) {
        let s = t3 - t;
        (X1 - 0.5 * A * s * s, A * s, -A)
    } else {
        (X1, 0.0, 0.0)
    };
    Reference { x_d, x_d_dot, x_d_ddot, f_ext: -10.0e3 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn case1_peaks_match_the_design_figures() {
        let (mut vmax, mut amax) = (0.0f64, 0.0f64);
        for k in 0..=7000 {
            let r = Case::One.reference(k as f64 * 1e-3);
            vmax = vmax.max(r.x_d_dot.abs());
            amax = amax.max(r.x_d_ddot.abs());
        }
        assert!(close(vmax, 0.46875, 1e-6), "{vmax}");
        assert!(close(amax, 0.9021, 1e-3), "{amax}");
        assert_eq!(Case::One.reference(1.999_999_999_9).f_ext, -32e3, "snapped to the step");
        assert_eq!(Case::One.reference(1.99).f_ext, 0.0);
        assert!(close(Case::One.reference(3.6).x_d, 0.5, 1e-15));
    }

    #[test]
    fn velocity_is_the_derivative_of_position() {
        for case in [Case::One, Case::Two, Case::Three] {
            for k in 1..3999 {
                let t = k as f64 * 1e-3 + 3.7e-4;
                let h = 1e-7;
                let (a, b) = (case.reference(t - h), case.reference(t + h));
                let fd = (b.x_d - a.x_d) / (2.0 * h);
                let r = case.reference(t);
                // Skip the few samples whose stencil straddles a jump of the dither.
                if (b.x_d - a.x_d).abs() > 1e-3 {
                    continue;
                }
                assert!(close(fd, r.x_d_dot, 1e-5), "case {:?} t {t}: {fd} vs {}", case, r.x_d_dot);
            }
        }
    }

    #[test]
    fn case3_reaches_the_target_and_exceeds_the_limit() {
        let r = Case::Three.reference(1.6 + 0.03);
        assert!(close(r.x_d_dot, 0.6, 1e-12));
        let end = Case::Three.reference(2.3);
        assert!(close(end.x_d, 0.5, 1e-15) && end.x_d_dot == 0.0);
    }

    #[test]
    fn case2_dither_alternates() {
        assert!(close(Case::Two.reference(1.8).x_d, 0.105, 1e-15));
        assert!(close(Case::Two.reference(1.86).x_d, 0.1 + 0.3 * 0.06 - 5e-3, 1e-15));
        assert!(close(Case::Two.reference(2.05).x_d, 0.1 + 0.3 * 0.25, 1e-15));
        assert!(close(Case::Two.reference(6.5).x_d, 0.1, 1e-15));
    }

    #[test]
    fn unknown_case_numbers_are_rejected() {
        assert_eq!(Case::from_number(0), None);
        assert_eq!(Case::from_number(4), None);
        assert_eq!(Case::from_number(2), Some(Case::Two));
    }
}
