//! Why the controller closed both valves at a sample: every fault code, with the values that showed it
//! and its message.
//!
//! Codes 1-2 come from the control law ([`crate::update`]), 3-7 from the plausibility checks of the
//! measurements ([`crate::plausibility`]). While a fault lasts both valves are closed and the law's state
//! is left as it was; the first plausible sample resumes control.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::plausibility::PressureUnit;
use crate::Measurements;

/// A fault, with what a message about it needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Fault {
    /// Code 1: a measurement was not finite.
    NonFiniteInput(Measurements),
    /// Code 2: a non-finite value appeared inside the control law (e.g. a corrupted state).
    NonFiniteInternal,
    /// Code 3: sensor fault or wrong unit: a pressure outside [lo, hi] = [-P_margin, OVERLOAD_CEILING x Ps]
    /// \[Pa\], which no load can cause.
    PressureRange { p1: f64, p2: f64, lo: f64, hi: f64 },
    /// Code 4: x outside [-x_margin, x_max + x_margin], and x/1000 outside [0, x_max] too \[m\].
    PositionOutsideStroke { x: f64, x_max: f64, x_margin: f64 },
    /// Code 5: |x_dot| above x_dot_max [m/s].
    Velocity { x_dot: f64, x_dot_max: f64 },
    /// Code 6: both pressures stayed below the unit level for the whole window; `peak` is the largest |P|.
    PressureUnit {
        p1: f64,
        p2: f64,
        peak: f64,
        unit: PressureUnit,
        ps: f64,
    },
    /// Code 8: overload: a pressure above Ps + P_margin up to [`crate::plausibility::OVERLOAD_CEILING`] x Ps
    /// (the sensors are believed: a load beyond the cylinder's capacity compresses a chamber). `f_ext`,
    /// `f_ret` are the capacities A1*(Ps - Pt) and A2*(Ps - Pt) \[N\].
    Overload {
        p1: f64,
        p2: f64,
        ps: f64,
        p_margin: f64,
        f_ext: f64,
        f_ret: f64,
    },
    /// Code 7: x looks like millimetres: outside the stroke while x/1000 lies in [0, x_max] (`rate` = 0), or
    /// moving faster between two samples than x_dot_max allows (`rate` [m/s] in the units received).
    PositionInMillimetres {
        x: f64,
        rate: f64,
        x_max: f64,
        x_dot_max: f64,
    },
}

impl Fault {
    /// The FMU's `fault` output code (0 = no fault).
    pub fn code(&self) -> i32 {
        match self {
            Fault::NonFiniteInput(_) => 1,
            Fault::NonFiniteInternal => 2,
            Fault::PressureRange { .. } => 3,
            Fault::PositionOutsideStroke { .. } => 4,
            Fault::Velocity { .. } => 5,
            Fault::PressureUnit { .. } => 6,
            Fault::PositionInMillimetres { .. } => 7,
            Fault::Overload { .. } => 8,
        }
    }

    /// The message with numbers written by `num` (an FMU writes them like C's %g).
    pub fn display_with<'a, N, D>(&'a self, num: N) -> impl fmt::Display + 'a
    where
        N: Fn(f64) -> D + 'a,
        D: fmt::Display,
    {
        Message { fault: self, num }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.display_with(|x| x))
    }
}

struct Message<'a, N> {
    fault: &'a Fault,
    num: N,
}

impl<N, D> fmt::Display for Message<'_, N>
where
    N: Fn(f64) -> D,
    D: fmt::Display,
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = &self.num;
        let closed = "both valves closed until a plausible sample";
        match *self.fault {
            Fault::NonFiniteInput(m) => write!(
                f,
                "inputs x = {}, x_dot = {}, P1 = {}, P2 = {}, x_d = {} include a non-finite value: {closed}",
                g(m.x),
                g(m.x_dot),
                g(m.p1),
                g(m.p2),
                g(m.x_d)
            ),
            Fault::NonFiniteInternal => write!(f, "a non-finite value appeared inside the control law: {closed}"),
            Fault::PressureRange { p1, p2, lo, hi } => write!(
                f,
                "sensor fault or wrong unit: measured pressures P1 = {} Pa, P2 = {} Pa leave [{}, {}] Pa (-P_margin to {} x Ps), which no load on the cylinder can cause (likely cause: a failed pressure sensor or pressures not in absolute Pa): {closed}",
                g(p1),
                g(p2),
                g(lo),
                g(hi),
                g(crate::plausibility::OVERLOAD_CEILING)
            ),
            Fault::Overload { p1, p2, ps, p_margin, f_ext, f_ret } => write!(
                f,
                "overload: measured pressures P1 = {} Pa, P2 = {} Pa exceed the supply pressure Ps = {} Pa by more than P_margin = {} Pa; an external load beyond the cylinder's capacity (A1*(Ps - Pt) = {} N extending, A2*(Ps - Pt) = {} N retracting) compresses a chamber: {closed}",
                g(p1),
                g(p2),
                g(ps),
                g(p_margin),
                g(f_ext),
                g(f_ret)
            ),
            Fault::PositionOutsideStroke { x, x_max, x_margin } => write!(
                f,
                "input 'x' = {} m lies outside the stroke [0, {}] m by more than x_margin = {} m (likely cause: a position sensor offset, a wrong scale or a wrong x_max): {closed}",
                g(x),
                g(x_max),
                g(x_margin)
            ),
            Fault::PositionInMillimetres { x, rate: 0.0, x_max, .. } => write!(
                f,
                "input 'x' = {} m lies outside the stroke [0, {}] m, while {} mm would lie inside it (likely cause: the position is in mm, not m): {closed}",
                g(x),
                g(x_max),
                g(x)
            ),
            Fault::PositionInMillimetres { x, rate, x_dot_max, .. } => write!(
                f,
                "input 'x' = {} m moved at {} m/s since the previous sample, faster than x_dot_max = {} m/s (likely cause: the position is in mm, not m, or the sensor jumped): {closed}",
                g(x),
                g(rate),
                g(x_dot_max)
            ),
            Fault::Velocity { x_dot, x_dot_max } => write!(
                f,
                "input 'x_dot' = {} m/s exceeds x_dot_max = {} m/s in magnitude (likely cause: the velocity is in mm/s, or a failed sensor): {closed}",
                g(x_dot),
                g(x_dot_max)
            ),
            Fault::PressureUnit { p1, p2, peak, unit, ps } => write!(
                f,
                "inputs 'P1' = {}, 'P2' = {} (at most {} over the last {} s) are far below any working level in Pa with Ps = {} Pa (likely cause: the pressures are in {}, not in absolute Pa): {closed}",
                g(p1),
                g(p2),
                g(peak),
                g(crate::plausibility::UNIT_WINDOW),
                g(ps),
                unit.name()
            ),
        }
    }
}

/// One code of the `fault` output.
#[derive(Clone, Copy, Debug)]
pub struct FaultCode {
    pub code: i32,
    /// What the controller saw.
    pub cause: &'static str,
    /// When it is detected, from the first sample that shows it.
    pub detection: &'static str,
    /// What ends it.
    pub recovery: &'static str,
}

/// While any fault lasts both valves are closed (u_v1 = u_v2 = 0), the control law's state is kept,
/// fmi2DoStep returns fmi2Warning and the cause is logged (logStatusWarning) when the fault begins.
pub const CODES: &[FaultCode] = &[
    FaultCode {
        code: 1,
        cause: "a non-finite input (NaN or infinite x, x_dot, P1, P2 or x_d)",
        detection: "at the sample that receives it",
        recovery: "the next sample with finite inputs",
    },
    FaultCode {
        code: 2,
        cause: "a non-finite value inside the control law",
        detection: "at the sample that computes it",
        recovery: "the next sample whose update is finite",
    },
    FaultCode {
        code: 3,
        cause: "sensor fault or wrong unit: a pressure below -P_margin or above 3*Ps, which no load can cause",
        detection: "at the sample that receives it",
        recovery: "the next sample with both pressures in [-P_margin, Ps + P_margin]",
    },
    FaultCode {
        code: 4,
        cause: "a position outside [-x_margin, x_max + x_margin] (sensor offset, wrong scale or wrong x_max)",
        detection: "at the sample that receives it",
        recovery: "the next sample with a position inside the stroke",
    },
    FaultCode {
        code: 5,
        cause: "|x_dot| above x_dot_max (velocity in mm/s, or a failed sensor; not checked with velocity_source = 2)",
        detection: "at the sample that receives it",
        recovery: "the next sample with |x_dot| <= x_dot_max",
    },
    FaultCode {
        code: 6,
        cause: "both pressures below 1.5e-3*Ps: readings in kPa, bar or MPa instead of absolute Pa (the message names the likely unit)",
        detection: "after 0.05 s of such readings (ceil(0.05 s / T_s) samples: 10 at T_s = 5 ms)",
        recovery: "the next sample with a pressure at a working level in Pa",
    },
    FaultCode {
        code: 7,
        cause: "a position that looks like millimetres: outside the stroke while x/1000 lies inside it, or moving faster than x_dot_max between two samples",
        detection: "at the sample that receives it",
        recovery: "the next plausible sample (after a jump back, the sample after it)",
    },
    FaultCode {
        code: 8,
        cause: "overload: a pressure above Ps + P_margin (up to 3*Ps): an external load beyond the cylinder's capacity A1*(Ps - Pt) or A2*(Ps - Pt) compresses a chamber",
        detection: "at the sample that receives it",
        recovery: "the next sample with both pressures in [-P_margin, Ps + P_margin]",
    },
];
