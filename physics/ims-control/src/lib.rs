//! Constrained adaptive robust motion control of a hydraulic independent metering system (IMS).
//!
//! `#![no_std]`, no heap, no FFI. One call of [`update`] per sample: pure, allocation-free, never
//! mutates its inputs, never panics, never returns a non-finite output.
//!
//! Structure (paper Fig. 2): every sample first runs what all laws share ([`common`]): the reference's
//! backward differences, the constrained trajectory planner ([`planner`], Section 3.1) that turns x_d into
//! a trajectory x_r within the velocity and acceleration bounds, and the load/velocity observer
//! ([`observer`]). One control law ([`law`]) then turns the plan into the two valve commands: by default
//! the observer-based flow law ([`law::flow`], `structure = 3`); the paper's adaptive robust backstepping
//! ([`law::arc`], `structure` 2 as printed, 1 delay-robust); or the practitioner's baseline
//! ([`law::baseline`], `mode = 4`). Flows become spool commands through the valve inversion ([`valve`],
//! eq. (36)). The plausibility checks ([`plausibility`]) and the fault codes ([`Fault`]) are the
//! controller's safety policy.

#![no_std]
#![forbid(unsafe_code)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod bounds;
pub mod common;
pub mod fault;
pub mod law;
pub mod observer;
pub mod params;
pub mod planner;
pub mod plausibility;
pub mod projection;
pub mod reference;
pub mod state;
pub mod valve;

pub use fault::Fault;
pub use params::{
    ArcGains, BaselineGains, ControllerParams, FlowGains, Mode, ParamError, ReferenceMode, Structure, VelocitySource,
};
pub use state::ControllerState;

use serde::{Deserialize, Serialize};

/// Measurements and reference at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Piston position x1 \[m\].
    pub x: f64,
    /// Piston velocity x2 [m/s].
    pub x_dot: f64,
    /// Head-side pressure x3 = P1 \[Pa\].
    pub p1: f64,
    /// Rod-side pressure x4 = P2 \[Pa\].
    pub p2: f64,
    /// Reference x_d: a position \[m\] (`reference_mode` 1; its derivatives are estimated, see
    /// [`mod@reference`]) or a velocity command [m/s] (`reference_mode` 2).
    pub x_d: f64,
}

impl Measurements {
    /// Whether every measurement is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite()
            && self.x_dot.is_finite()
            && self.p1.is_finite()
            && self.p2.is_finite()
            && self.x_d.is_finite()
    }
}

/// Controller outputs at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Valve 1 command [-] in [-1, 1] (> 0: chamber 1 to supply), eq. (36).
    pub u_v1: f64,
    /// Valve 2 command [-] in [-1, 1] (> 0: chamber 2 to supply), eq. (36).
    pub u_v2: f64,
    /// Planned position x_r \[m\], eq. (7).
    pub x_r: f64,
    /// Planned velocity xr_dot [m/s], eq. (7).
    pub x_r_dot: f64,
    /// Planned acceleration xr_ddot [m/s^2], eq. (18), applied over the coming sample.
    pub x_r_ddot: f64,
    /// Load estimate F_hat = theta3_hat/theta1_hat \[N\] (paper Fig. 5).
    pub f_hat: f64,
    /// Position error z1 \[m\], eq. (20).
    pub z1: f64,
    /// Velocity error z2 [m/s], eq. (20).
    pub z2: f64,
    /// Force error z3 = F_L - F_Ld \[N\], Step 2.
    pub z3: f64,
    /// Desired hydraulic force F_Ld \[N\], eq. (23).
    pub f_ld: f64,
    /// Desired rod pressure P2d \[Pa\], eq. (31).
    pub p2_d: f64,
    /// Pressure error e_p2 \[Pa\], eq. (32).
    pub e_p2: f64,
    /// Estimates after this sample, eq. (19).
    pub theta_hat: [f64; 6],
    /// Pressure-loop estimates after this sample.
    pub theta_p_hat: [f64; 2],
    /// `Some` when the safe output (valves closed) was returned; the state is then unchanged.
    pub fault: Option<Fault>,
}

impl Outputs {
    /// The safe output at state `s`: both valves closed, diagnostics from `s` (for callers that detect a
    /// fault the law itself cannot see, such as an implausible measurement).
    pub fn safe(p: &ControllerParams, s: &ControllerState, fault: Fault) -> Outputs {
        let fin = |v: f64| if v.is_finite() { v } else { 0.0 };
        let (th, thp) = s.law.estimates(p);
        let x_r = s.common.x_r;
        Outputs {
            u_v1: 0.0,
            u_v2: 0.0,
            x_r: fin(x_r[0]),
            x_r_dot: fin(x_r[1]),
            x_r_ddot: 0.0,
            f_hat: fin(th[2] / th[0]),
            z1: 0.0,
            z2: 0.0,
            z3: 0.0,
            f_ld: 0.0,
            p2_d: 0.0,
            e_p2: 0.0,
            theta_hat: [fin(th[0]), fin(th[1]), fin(th[2]), fin(th[3]), fin(th[4]), fin(th[5])],
            theta_p_hat: [fin(thp[0]), fin(thp[1])],
            fault: Some(fault),
        }
    }
}

/// One controller sample: the new state and the outputs to apply until the next sample.
///
/// Pure: `state` is not modified, so a caller may preview the outputs and commit the state later.
/// `params` should have passed [`ControllerParams::validate`]; if anything non-finite appears the
/// safe output (u = 0) with `fault` set is returned together with an unchanged state.
pub fn update(p: &ControllerParams, s: &ControllerState, m: &Measurements) -> (ControllerState, Outputs) {
    update_aged(p, s, m, 0.0)
}

/// [`update`] with inputs `age` \[s\] old: they were set at a communication point that long before the
/// sample instant (a master step that is not T_s). The reference's value is then taken as of that
/// time and carried forward, and the measured position is compared with the plan of that time (like
/// `meas_delay`, added to it).
pub fn update_aged(
    p: &ControllerParams,
    s: &ControllerState,
    m: &Measurements,
    age: f64,
) -> (ControllerState, Outputs) {
    if !m.is_finite() {
        return (*s, Outputs::safe(p, s, Fault::NonFiniteInput(*m)));
    }
    // A position reference is followed only inside the usable stroke.
    let m = &Measurements {
        x_d: match p.reference_mode {
            ReferenceMode::Position => p.stroke().clamp(m.x_d),
            ReferenceMode::Velocity => m.x_d,
        },
        ..*m
    };
    let failed = || (*s, Outputs::safe(p, s, Fault::NonFiniteInternal));
    let Some((common, sample)) = s.common.step(p, m, age) else {
        return failed();
    };
    // `mode` may change while running: the law it selects takes over at this sample. The law in use
    // steps from its state as it is (the state is mostly copied, not computed: no copy it need not).
    let stepped = if s.law.kind() == law::Kind::of(p) {
        s.law.step(p, &sample)
    } else {
        s.law.switched(p).step(p, &sample)
    };
    match stepped {
        Some((law, out)) => (ControllerState { common, law }, out),
        None => failed(),
    }
}

/// One sample with the controller disabled (the machine's enable off): both valves closed, the planner
/// following the measured position at rest (so that the plan starts there when enabled again, and the
/// commands step no more than the planner's limits let them), the observer running, the estimates and
/// adaptations frozen. Pure, like [`update`]; non-finite measurements give the safe output with the fault.
pub fn hold(p: &ControllerParams, s: &ControllerState, m: &Measurements) -> (ControllerState, Outputs) {
    if !m.is_finite() {
        return (*s, Outputs::safe(p, s, Fault::NonFiniteInput(*m)));
    }
    let Some(common) = s.common.held(p, m) else {
        return (*s, Outputs::safe(p, s, Fault::NonFiniteInternal));
    };
    let next = ControllerState {
        common,
        law: s.law.switched(p).held(),
    };
    let out = Outputs {
        x_r: common.x_r[0],
        x_r_dot: 0.0,
        f_hat: common.obs.f_hat(p),
        fault: None,
        ..Outputs::safe(p, &next, Fault::NonFiniteInternal)
    };
    (next, out)
}
