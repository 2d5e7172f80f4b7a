//! The `fault` output's codes: what each means, when it is detected and how control resumes. One table
//! for the model, the FMU's documentation/index.html and the tests that keep the docs in step.

/// One code of the `fault` output.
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
pub const FAULTS: &[FaultCode] = &[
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
