//! Plausibility of the measurements: catches inputs that are finite but cannot come from the cylinder
//! the controller is configured for (wrong unit, wrong scaling, a failed sensor), so the controller
//! closes the valves instead of acting on them.
//!
//! Pure and allocation-free like the control law: [`check`] takes the previous [`Monitor`] and one
//! sample's measurements and returns the next monitor and the finding, if any. Pressures are absolute
//! \[Pa\]; position \[m\] with 0 = fully retracted; velocity [m/s].

use serde::{Deserialize, Serialize};

use crate::{ControllerParams, Fault, Measurements};

/// Thresholds of the checks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plausibility {
    /// A position outside [-x_margin, x_max + x_margin] is implausible \[m\].
    pub x_margin: f64,
    /// A speed above x_dot_max is implausible, measured or implied by two successive positions [m/s].
    pub x_dot_max: f64,
    /// Pressures outside [-p_margin, Ps + p_margin] are implausible \[Pa\].
    pub p_margin: f64,
    /// Whether the x_dot input is used (and so checked); false when the velocity comes from elsewhere.
    pub check_x_dot: bool,
}

impl Default for Plausibility {
    fn default() -> Self {
        Plausibility {
            x_margin: X_MARGIN_DEFAULT,
            x_dot_max: X_DOT_MAX_DEFAULT,
            p_margin: P_MARGIN_DEFAULT,
            check_x_dot: true,
        }
    }
}

/// Default of [`Plausibility::x_margin`] \[m\]: far beyond end-stop penetration (~0.1 mm) and sensor noise.
pub const X_MARGIN_DEFAULT: f64 = 0.02;
/// Default of [`Plausibility::x_dot_max`] [m/s]: twice the fastest retraction the default valves can
/// drive (~2.6 m/s with an assisting load), ten times the planner's limit.
pub const X_DOT_MAX_DEFAULT: f64 = 5.0;
/// Default of [`Plausibility::p_margin`] \[Pa\]: a quarter of the default supply pressure beyond either end
/// of [0, Ps], far outside sensor noise and pressure peaks of a working circuit.
pub const P_MARGIN_DEFAULT: f64 = 5e6;
/// Pressures above Ps + p_margin up to this multiple of Ps count as an overload (fault 8): an external
/// load beyond the cylinder's capacity drives a chamber that high. Readings beyond it (or below
/// -p_margin) cannot come from the circuit: a failed sensor or a wrong unit (fault 3).
pub const OVERLOAD_CEILING: f64 = 3.0;
/// Length of the window over which low pressure levels reveal a unit error \[s\].
pub const UNIT_WINDOW: f64 = 0.05;
/// Both pressures staying below this fraction of Ps in Pa for [`UNIT_WINDOW`] means another unit:
/// Ps itself in kPa is Ps/1000, so readings in kPa, bar or MPa all stay below it, while a working
/// circuit in absolute Pa never has both chambers under 1.5e-3*Ps (0.3 bar at Ps = 200 bar).
pub const UNIT_LEVEL: f64 = 1.5e-3;

/// What the checks remember between samples.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Monitor {
    /// Position of the previous sample \[m\], if finite.
    pub x_prev: Option<f64>,
    /// Consecutive samples with both pressures below the unit level.
    pub low_run: u32,
    /// Largest |P| seen in that run (numbers as measured).
    pub low_peak: f64,
}

/// The unit a pressure level points to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PressureUnit {
    KiloPascal,
    Bar,
    MegaPascal,
    BarOrMegaPascal,
}

impl PressureUnit {
    pub fn name(self) -> &'static str {
        match self {
            PressureUnit::KiloPascal => "kPa",
            PressureUnit::Bar => "bar",
            PressureUnit::MegaPascal => "MPa",
            PressureUnit::BarOrMegaPascal => "bar or MPa",
        }
    }
}

/// Samples the unit window spans at sample time `t_s` (at least one).
pub fn unit_window_samples(t_s: f64) -> u32 {
    let n = libm::ceil(UNIT_WINDOW / t_s - 1e-9);
    if n.is_finite() && n >= 1.0 {
        n.min(1e6) as u32
    } else {
        1
    }
}

fn pressure_unit(peak: f64, p: &ControllerParams) -> PressureUnit {
    // Ps expressed in bar and in MPa, as numbers.
    let ps_bar = p.Ps / 1e5;
    let ps_mpa = p.Ps / 1e6;
    let pt_bar = p.Pt / 1e5;
    if peak > 1.5 * ps_bar {
        PressureUnit::KiloPascal
    } else if peak > 1.5 * ps_mpa {
        PressureUnit::Bar
    } else if peak < 0.5 * pt_bar {
        PressureUnit::MegaPascal
    } else {
        PressureUnit::BarOrMegaPascal
    }
}

/// Checks one sample's finite measurements `m` (non-finite ones are the control law's business) and
/// returns the monitor for the next sample and the fault (codes 3-7), if any.
pub fn check(p: &ControllerParams, q: &Plausibility, mon: &Monitor, m: &Measurements) -> (Monitor, Option<Fault>) {
    let mut next = *mon;
    next.x_prev = if m.x.is_finite() { Some(m.x) } else { mon.x_prev };
    let level = p.Ps * UNIT_LEVEL;
    let peak = libm::fabs(m.p1).max(libm::fabs(m.p2));
    if peak < level {
        next.low_run = mon.low_run.saturating_add(1);
        next.low_peak = if mon.low_run == 0 { peak } else { mon.low_peak.max(peak) };
    } else {
        next.low_run = 0;
        next.low_peak = 0.0;
    }

    let (lo, hi) = (-q.p_margin, p.Ps + q.p_margin);
    if [m.p1, m.p2].iter().any(|x| !(lo..=hi).contains(x)) {
        let ceiling = OVERLOAD_CEILING * p.Ps;
        let fault = if [m.p1, m.p2].iter().all(|x| (lo..=ceiling).contains(x)) {
            let (f_ext, f_ret) = (p.A1 * (p.Ps - p.Pt), p.A2 * (p.Ps - p.Pt));
            Fault::Overload {
                p1: m.p1,
                p2: m.p2,
                ps: p.Ps,
                p_margin: q.p_margin,
                f_ext,
                f_ret,
            }
        } else {
            Fault::PressureRange {
                p1: m.p1,
                p2: m.p2,
                lo,
                hi: ceiling,
            }
        };
        return (next, Some(fault));
    }
    let (x_max, x_margin, x_dot_max) = (p.x_max, q.x_margin, q.x_dot_max);
    let inside = |x: f64| x >= -x_margin && x <= x_max + x_margin;
    if !inside(m.x) {
        let mm = m.x / 1000.0;
        let fault = if (0.0..=x_max).contains(&mm) {
            Fault::PositionInMillimetres {
                x: m.x,
                rate: 0.0,
                x_max,
                x_dot_max,
            }
        } else {
            Fault::PositionOutsideStroke {
                x: m.x,
                x_max,
                x_margin,
            }
        };
        return (next, Some(fault));
    }
    if let Some(x_prev) = mon.x_prev {
        let rate = (m.x - x_prev) / p.T_s;
        if libm::fabs(rate) > x_dot_max {
            return (
                next,
                Some(Fault::PositionInMillimetres {
                    x: m.x,
                    rate,
                    x_max,
                    x_dot_max,
                }),
            );
        }
    }
    if q.check_x_dot && libm::fabs(m.x_dot) > x_dot_max {
        return (
            next,
            Some(Fault::Velocity {
                x_dot: m.x_dot,
                x_dot_max,
            }),
        );
    }
    if next.low_run >= unit_window_samples(p.T_s) {
        let unit = pressure_unit(next.low_peak, p);
        return (
            next,
            Some(Fault::PressureUnit {
                p1: m.p1,
                p2: m.p2,
                peak: next.low_peak,
                unit,
                ps: p.Ps,
            }),
        );
    }
    (next, None)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    fn meas(x: f64, x_dot: f64, p1: f64, p2: f64) -> Measurements {
        Measurements {
            x,
            x_dot,
            p1,
            p2,
            x_d: 0.1,
        }
    }

    fn run(m: impl Fn(usize) -> Measurements, n: usize) -> Option<(usize, Fault)> {
        let p = ControllerParams::default();
        let q = Plausibility::default();
        let mut mon = Monitor::default();
        for k in 0..n {
            let (next, f) = check(&p, &q, &mon, &m(k));
            mon = next;
            if let Some(f) = f {
                return Some((k, f));
            }
        }
        None
    }

    #[test]
    fn pressures_in_other_units_are_named_within_the_window() {
        for (scale, unit) in [(1e-3, "kPa"), (1e-5, "bar"), (1e-6, "MPa")] {
            let (k, f) = run(|k| meas(0.1, 0.0, (6e6 + 1e4 * k as f64) * scale, 0.2e6 * scale), 100).unwrap();
            assert!(k < 20, "detected after {} samples", k + 1);
            match f {
                Fault::PressureUnit { unit: u, .. } => assert!(u.name().contains(unit), "{scale}: {u:?}"),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn a_depressurised_circuit_in_absolute_pa_is_plausible() {
        // Both chambers at ambient 1 bar absolute, with 0.5 bar of noise either way.
        let noise = |k: usize| if k.is_multiple_of(2) { 0.5e5 } else { -0.5e5 };
        assert_eq!(run(|k| meas(0.3, 0.0, 1e5 + noise(k), 1e5 - noise(k)), 1000), None);
    }

    #[test]
    fn millimetres_and_implausible_motion_are_caught_at_once() {
        assert!(matches!(
            run(|_| meas(100.0, 0.0, 2e6, 2e6), 5),
            Some((0, Fault::PositionInMillimetres { .. }))
        ));
        assert!(matches!(
            run(|_| meas(-5.0, 0.0, 2e6, 2e6), 5),
            Some((0, Fault::PositionOutsideStroke { .. }))
        ));
        assert!(matches!(
            run(|_| meas(0.3, 1e6, 2e6, 2e6), 5),
            Some((0, Fault::Velocity { .. }))
        ));
        // Parked 0.3 mm from the stop, read in mm: in range until it moves at 0.05 m/s (50 mm/s).
        let f = run(
            |k| meas(if k < 10 { 0.3 } else { 0.3 + 0.25 * (k - 10) as f64 }, 0.0, 2e6, 2e6),
            50,
        );
        assert!(matches!(f, Some((11, Fault::PositionInMillimetres { .. }))), "{f:?}");
    }
}
