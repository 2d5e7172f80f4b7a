//! The paper's three simulation cases as pure functions of time.
//!
//! The paper shows its cases only as figures; the concrete formulas here are the project's reading of
//! them (documented in `docs/cases.md`). Every function is right-continuous: at a breakpoint the value of
//! the segment that starts there is returned. Times within [`SNAP`] of a breakpoint count as the
//! breakpoint, so a master that accumulates `t += h` (and lands a few ulps early) sees the same branch
//! as one that computes `t = k*h`.

#![forbid(unsafe_code)]

/// Times closer than this to a breakpoint are taken as the breakpoint \[s\].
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
    /// Desired position x_d \[m\].
    pub x_d: f64,
    /// Its time derivative [m/s] (zero across the dither's jumps, which are discontinuities).
    pub x_d_dot: f64,
    /// Its second time derivative [m/s^2].
    pub x_d_ddot: f64,
    /// External force F_ext on the piston \[N\], positive in +x.
    pub f_ext: f64,
}

impl Case {
    /// The paper's three cases, in order.
    pub const ALL: [Case; 3] = [Case::One, Case::Two, Case::Three];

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

    /// Length of the case \[s\]: the one source of every tool's stop time (the Python tools read it from
    /// `tools/ims_cosim/cases.json`, which fmu-build generates from here).
    pub fn stop_time(self) -> f64 {
        match self {
            Case::One => 7.0,
            Case::Two => 7.5,
            Case::Three => 4.0,
        }
    }

    /// The breakpoints of the case, ascending \[s\]: where a segment of x_d or F_ext starts (jumps of
    /// the load and of the dither, kinks and joins of the reference). Model exchange's time events.
    pub fn breakpoints(self) -> Vec<f64> {
        match self {
            Case::One => vec![2.0, 3.6, 5.2],
            Case::Two => {
                let mut b = Vec::new();
                for (t0, t1) in [(1.8, 3.2), (4.6, 6.0)] {
                    // The dither's half periods of 0.05 s over 0.2 s, then the end of the ramp.
                    b.extend((0..=4).map(|k| t0 + 0.05 * k as f64));
                    b.push(t1);
                }
                b
            }
            Case::Three => Move::CASE3.breakpoints(),
        }
    }

    /// Reference and load at time `t` \[s\].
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
    Reference {
        x_d,
        x_d_dot,
        x_d_ddot,
        f_ext,
    }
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
    Reference {
        x_d: base + dither(t, 1.8) + dither(t, 4.6),
        x_d_dot,
        x_d_ddot: 0.0,
        f_ext: -10.0e3,
    }
}

/// A user's own case: a trapezoidal (or, when too short to cruise, triangular) point-to-point move and a
/// constant load that starts at a given time. Case 3 is one of these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    /// Start and end position \[m\].
    pub x_start: f64,
    pub x_end: f64,
    /// Time the move starts \[s\].
    pub t_start: f64,
    /// Cruise speed [m/s] (> 0) and acceleration = deceleration [m/s^2] (> 0).
    pub v: f64,
    pub a: f64,
    /// External load F_ext \[N\], positive in +x, applied from `t_load` on (0 before).
    pub f_load: f64,
    pub t_load: f64,
}

impl Move {
    /// Case 3: 0.1 m to 0.5 m from 1.0 s, 1 m/s^2 up and down, cruise at 0.6 m/s, -10 kN throughout.
    pub const CASE3: Move = Move {
        x_start: 0.1,
        x_end: 0.5,
        t_start: 1.0,
        v: 0.6,
        a: 1.0,
        f_load: -10.0e3,
        t_load: 0.0,
    };

    /// Why the move cannot be run, if it cannot: every number finite, speed and acceleration > 0.
    pub fn check(&self) -> Result<(), String> {
        let all = [
            self.x_start,
            self.x_end,
            self.t_start,
            self.v,
            self.a,
            self.f_load,
            self.t_load,
        ];
        if !all.iter().all(|x| x.is_finite()) {
            return Err(format!("the move {self:?} has a non-finite value"));
        }
        if !(self.v > 0.0 && self.a > 0.0) {
            return Err(format!(
                "the move's speed {} m/s and acceleration {} m/s2 must be > 0",
                self.v, self.a
            ));
        }
        Ok(())
    }

    /// Peak speed [m/s]: the cruise speed, or less when the move is too short to reach it.
    pub fn peak_speed(&self) -> f64 {
        self.v.min((self.a * (self.x_end - self.x_start).abs()).sqrt())
    }

    /// Duration of the move from `t_start` \[s\].
    pub fn duration(&self) -> f64 {
        let d = (self.x_end - self.x_start).abs();
        let v = self.peak_speed();
        if v <= 0.0 {
            return 0.0;
        }
        v / self.a + d / v
    }

    /// Time at which the move has ended and the load has been applied \[s\].
    pub fn end_time(&self) -> f64 {
        (self.t_start + self.duration()).max(self.t_load)
    }

    /// The breakpoints of the move, ascending \[s\]: its start, the ends of acceleration, cruise and
    /// deceleration, and the time the load is applied.
    pub fn breakpoints(&self) -> Vec<f64> {
        let t_acc = self.peak_speed() / self.a;
        let t3 = self.t_start + self.duration();
        let mut b = vec![self.t_start, self.t_start + t_acc, t3 - t_acc, t3, self.t_load];
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() <= SNAP);
        b
    }

    pub fn reference(&self, t: f64) -> Reference {
        let dir = if self.x_end >= self.x_start { 1.0 } else { -1.0 };
        let a = self.a;
        let v = self.peak_speed();
        let t_acc = v / a;
        let d_acc = 0.5 * a * t_acc * t_acc;
        let t1 = self.t_start + t_acc;
        let t3 = self.t_start + self.duration();
        let t2 = t3 - t_acc;
        let (s, s_dot, s_ddot) = if !after(t, self.t_start) || v <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if !after(t, t1) {
            let u = t - self.t_start;
            (0.5 * a * u * u, a * u, a)
        } else if !after(t, t2) {
            (d_acc + v * (t - t1), v, 0.0)
        } else if !after(t, t3) {
            let u = t3 - t;
            ((self.x_end - self.x_start).abs() - 0.5 * a * u * u, a * u, -a)
        } else {
            ((self.x_end - self.x_start).abs(), 0.0, 0.0)
        };
        let f_ext = if after(t, self.t_load) { self.f_load } else { 0.0 };
        Reference {
            x_d: self.x_start + dir * s,
            x_d_dot: dir * s_dot,
            x_d_ddot: dir * s_ddot,
            f_ext,
        }
    }
}

/// Another external load on a case's trajectory: the four-quadrant checks run the paper's moves against loads
/// that pull as well as push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// The case's own load.
    Case,
    /// `f` \[N\] (positive in +x) from `t0` \[s\] on, 0 before.
    Step { f: f64, t0: f64 },
    /// `amplitude * sin(2 pi frequency (t - t0))` \[N\] from `t0` \[s\] on, 0 before; frequency in Hz.
    Sine { amplitude: f64, frequency: f64, t0: f64 },
}

impl Load {
    /// The load at time `t` in place of `r`'s.
    pub fn apply(self, r: Reference, t: f64) -> Reference {
        let f_ext = match self {
            Load::Case => return r,
            Load::Step { .. } | Load::Sine { .. } if !after(t, self.start()) => 0.0,
            Load::Step { f, .. } => f,
            Load::Sine {
                amplitude,
                frequency,
                t0,
            } => amplitude * (2.0 * core::f64::consts::PI * frequency * (t - t0)).sin(),
        };
        Reference { f_ext, ..r }
    }

    /// When the load starts \[s\] (the case's own: 0).
    pub fn start(self) -> f64 {
        match self {
            Load::Case => 0.0,
            Load::Step { t0, .. } | Load::Sine { t0, .. } => t0,
        }
    }

    /// Why the load cannot be applied, if it cannot: every number finite, the frequency >= 0.
    pub fn check(&self) -> Result<(), String> {
        let ok = match *self {
            Load::Case => true,
            Load::Step { f, t0 } => f.is_finite() && t0.is_finite(),
            Load::Sine {
                amplitude,
                frequency,
                t0,
            } => amplitude.is_finite() && frequency.is_finite() && frequency >= 0.0 && t0.is_finite(),
        };
        if ok {
            Ok(())
        } else {
            Err(format!("the load {self:?} needs finite values and a frequency >= 0"))
        }
    }
}

/// Case 3's trapezoidal move: 0.1 m to 0.5 m from 1.0 s, 1 m/s^2 up and down, cruise at 0.6 m/s.
fn case3(t: f64) -> Reference {
    Move::CASE3.reference(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// Every jump of x_d or F_ext lies at a breakpoint (dense sampling of each case and of a move).
    #[test]
    fn every_jump_lies_at_a_breakpoint() {
        let m = Move {
            x_start: 0.4,
            x_end: 0.1,
            t_start: 0.5,
            v: 0.2,
            a: 2.0,
            f_load: 5e3,
            t_load: 1.3,
        };
        type Run = (Vec<f64>, Box<dyn Fn(f64) -> Reference>, f64);
        let runs: [Run; 4] = [
            (Case::One.breakpoints(), Box::new(case1), 7.0),
            (Case::Two.breakpoints(), Box::new(case2), 7.5),
            (Case::Three.breakpoints(), Box::new(case3), 4.0),
            (m.breakpoints(), Box::new(move |t| m.reference(t)), 3.0),
        ];
        let mut jumps = 0;
        for (bps, r, stop) in runs {
            assert!(bps.windows(2).all(|w| w[0] < w[1]), "{bps:?}");
            let dt = 1e-4;
            let n = (stop / dt) as usize;
            for k in 0..n {
                let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
                let (a, b) = (r(t0), r(t1));
                if (b.x_d - a.x_d).abs() > 1e-3 || b.f_ext != a.f_ext {
                    jumps += 1;
                    assert!(
                        bps.iter().any(|&bp| bp > t0 - SNAP && bp <= t1 + SNAP),
                        "a jump in ({t0}, {t1}] without a breakpoint: {bps:?}"
                    );
                }
            }
        }
        // Case 1's load step, Case 2's 2 x 5 dither jumps, the move's load step (Case 3 has none).
        assert_eq!(jumps, 12);
    }

    #[test]
    fn a_move_reaches_its_end_with_the_given_speed_and_acceleration() {
        let m = Move {
            x_start: 0.05,
            x_end: 0.3,
            t_start: 0.5,
            v: 0.2,
            a: 2.0,
            f_load: 5e3,
            t_load: 0.4,
        };
        // 0.1 s up, 1.15 s cruise, 0.1 s down.
        assert!(close(m.duration(), 1.35, 1e-12), "{}", m.duration());
        assert!(close(m.reference(0.5 + 1.35).x_d, 0.3, 1e-12));
        assert!(close(m.reference(1.0).x_d_dot, 0.2, 1e-12));
        assert_eq!(m.reference(0.39).f_ext, 0.0);
        assert_eq!(m.reference(0.4).f_ext, 5e3);
        // Backwards and too short to cruise: a triangle peaking at sqrt(a*d).
        let back = Move {
            x_start: 0.3,
            x_end: 0.28,
            v: 1.0,
            ..m
        };
        assert!(close(back.peak_speed(), 0.2, 1e-12));
        assert!(close(back.reference(back.t_start + 0.1).x_d_dot, -0.2, 1e-12));
        assert!(close(back.reference(10.0).x_d, 0.28, 1e-12));
        assert!(Move { v: 0.0, ..m }.check().is_err());
        assert!(Move { x_end: f64::NAN, ..m }.check().is_err());
    }

    #[test]
    fn a_load_override_replaces_the_cases_load_from_its_start() {
        let r = Case::One.reference(3.0);
        assert_eq!(Load::Case.apply(r, 3.0), r);
        let step = Load::Step { f: 16e3, t0: 2.0 };
        assert_eq!(step.apply(Case::One.reference(1.0), 1.0).f_ext, 0.0);
        assert_eq!(step.apply(r, 3.0), Reference { f_ext: 16e3, ..r });
        let sine = Load::Sine {
            amplitude: 25e3,
            frequency: 0.4,
            t0: 0.0,
        };
        // A quarter period after the start: the amplitude.
        assert!(close(sine.apply(r, 0.625).f_ext, 25e3, 1e-9));
        assert!(close(sine.apply(r, 1.25).f_ext, 0.0, 1e-9));
        let backwards = Load::Sine {
            amplitude: 25e3,
            frequency: -1.0,
            t0: 0.0,
        };
        assert!(sine.check().is_ok() && backwards.check().is_err());
        assert!(Load::Step { f: f64::NAN, t0: 0.0 }.check().is_err());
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
                assert!(
                    close(fd, r.x_d_dot, 1e-5),
                    "case {:?} t {t}: {fd} vs {}",
                    case,
                    r.x_d_dot
                );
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
