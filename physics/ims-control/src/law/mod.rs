//! The control laws, one type each: what a law does with the shared part of a sample
//! ([`crate::common::Sample`]: the planned motion, the measurements, the observer's estimate).
//!
//! - [`arc`]: the paper's adaptive robust backstepping (`structure` 2 as printed, 1 delay-robust);
//! - [`flow`]: observer-based flow control (`structure` 3, the default);
//! - [`baseline`]: the practitioner's planner + P + feedforward (`mode` 4).
//!
//! `mode` 1-3 pick what adapts and whether the planner runs; `structure` picks the law of modes 1-3.

pub mod arc;
pub mod baseline;
pub mod flow;
pub mod overlap;

use serde::{Deserialize, Serialize};

use crate::common::{Sample, Trajectory};
use crate::params::{ControllerParams, Mode, Structure};
use crate::Outputs;

/// A control law's own state, stepped once per sample.
pub trait Law: Sized {
    /// The law's next state and the outputs of this sample; `None` if a value is not finite.
    fn step(&self, p: &ControllerParams, c: &Sample) -> Option<(Self, Outputs)>;
    /// Invariants of a restored state.
    fn check(&self, p: &ControllerParams) -> Result<(), &'static str>;
}

/// Which law the parameters select.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Arc,
    Flow,
    Baseline,
}

impl Kind {
    /// Mode 4 is the baseline; modes 1-3 run the law of `structure`.
    pub fn of(p: &ControllerParams) -> Kind {
        match (p.mode, p.structure) {
            (Mode::Baseline, _) => Kind::Baseline,
            (_, Structure::Printed | Structure::DelayRobust) => Kind::Arc,
            (_, Structure::Flow) => Kind::Flow,
        }
    }
}

/// The state of the law in use.
// The flow law's variant is the largest (its overlap estimate keeps the last commands); a box is not an
// option without a heap, and the state is copied once per sample.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LawState {
    Arc(arc::ArcState),
    Flow(flow::FlowState),
    Baseline(baseline::BaselineState),
}

impl LawState {
    /// The initial state of the law that `p` selects.
    pub fn new(p: &ControllerParams) -> Self {
        match Kind::of(p) {
            Kind::Arc => LawState::Arc(arc::ArcState::new(p)),
            Kind::Flow => LawState::Flow(flow::FlowState::new(p)),
            Kind::Baseline => LawState::Baseline(baseline::BaselineState::new(p)),
        }
    }

    /// Which law this state belongs to.
    pub fn kind(&self) -> Kind {
        match self {
            LawState::Arc(_) => Kind::Arc,
            LawState::Flow(_) => Kind::Flow,
            LawState::Baseline(_) => Kind::Baseline,
        }
    }

    /// One sample of the law this state belongs to.
    // Inlined into `update`: its result is then built in the next state, not copied there.
    #[inline(always)]
    pub fn step(&self, p: &ControllerParams, c: &Sample) -> Option<(Self, Outputs)> {
        match self {
            LawState::Arc(s) => s.step(p, c).map(|(s, o)| (LawState::Arc(s), o)),
            LawState::Flow(s) => s.step(p, c).map(|(s, o)| (LawState::Flow(s), o)),
            LawState::Baseline(s) => s.step(p, c).map(|(s, o)| (LawState::Baseline(s), o)),
        }
    }

    /// The state of the law `p` selects, taking over from this one (`mode` changed while running): the law
    /// in use is kept, another starts from its initial state with the load estimate carried over, so
    /// that the switch costs no more than the two laws' different feedback.
    pub fn switched(&self, p: &ControllerParams) -> Self {
        if self.kind() == Kind::of(p) {
            return *self;
        }
        let theta3_hat = self.estimates(p).0[2].clamp(p.theta_min[2], p.theta_max[2]);
        match LawState::new(p) {
            LawState::Arc(mut s) => {
                s.theta_hat[2] = theta3_hat;
                LawState::Arc(s)
            }
            LawState::Flow(s) => LawState::Flow(flow::FlowState { theta3_hat, ..s }),
            LawState::Baseline(s) => LawState::Baseline(baseline::BaselineState { theta3_hat, ..s }),
        }
    }

    /// While the controller is disabled: estimates and adaptations keep their values, the memories of the
    /// motion (integral, filters, the last references) are cleared, so the law starts afresh when enabled.
    pub fn held(&self) -> Self {
        match *self {
            LawState::Arc(s) => LawState::Arc(arc::ArcState { p2d_prev: 0.0, ..s }),
            LawState::Flow(s) => LawState::Flow(flow::FlowState {
                z1_f: 0.0,
                p2_d: None,
                v_i: 0.0,
                obs: None,
                e_p2_f: 0.0,
                v_f: 0.0,
                u_sent: [0.0; 2],
                ..s
            }),
            LawState::Baseline(s) => LawState::Baseline(baseline::BaselineState { f_m: None, ..s }),
        }
    }

    /// Invariants of a restored state. A state of another law than `p` selects is one whose `mode` was
    /// changed while running and that switches at the next sample: it is checked as its own law's.
    pub fn check(&self, p: &ControllerParams) -> Result<(), &'static str> {
        // What a change of mode can reach: the baseline, or the law of `structure`.
        let reachable = [Kind::Baseline, Kind::of(&p.with_mode(Mode::C1))];
        if !reachable.contains(&self.kind()) {
            return Err("the control-law state belongs to another law than the structure selects");
        }
        match self {
            LawState::Arc(s) => s.check(p),
            LawState::Flow(s) => s.check(p),
            LawState::Baseline(s) => s.check(p),
        }
    }

    /// The estimates as the outputs show them: theta_hat and theta_p_hat.
    pub fn estimates(&self, p: &ControllerParams) -> ([f64; 6], [f64; 2]) {
        let mut theta_hat: [f64; 6] = p.theta_hat_0.into();
        let theta_p_hat: [f64; 2] = p.arc.theta_p_hat_0.into();
        match self {
            LawState::Arc(s) => (s.theta_hat.into(), s.theta_p_hat.into()),
            LawState::Flow(flow::FlowState { theta3_hat, .. })
            | LawState::Baseline(baseline::BaselineState { theta3_hat, .. }) => {
                theta_hat[2] = *theta3_hat;
                (theta_hat, theta_p_hat)
            }
        }
    }
}

/// What the flow law and the baseline report at a sample; both keep only theta3 of the estimates.
#[derive(Clone, Copy)]
pub(crate) struct Report {
    pub u_v1: f64,
    pub u_v2: f64,
    pub f_hat: f64,
    pub z1: f64,
    pub z2: f64,
    pub z3: f64,
    pub f_ld: f64,
    pub p2_d: f64,
    pub e_p2: f64,
    pub theta3_hat: f64,
}

impl Report {
    /// The outputs along the plan `r`; `None` if a value is not finite.
    pub(crate) fn outputs(&self, p: &ControllerParams, r: &Trajectory) -> Option<Outputs> {
        let Report {
            u_v1,
            u_v2,
            f_hat,
            z1,
            z2,
            z3,
            f_ld,
            p2_d,
            e_p2,
            theta3_hat,
        } = *self;
        if ![u_v1, u_v2, f_hat, z1, z2, z3, f_ld, p2_d, e_p2, theta3_hat]
            .iter()
            .all(|v| v.is_finite())
        {
            return None;
        }
        let mut theta_hat: [f64; 6] = p.theta_hat_0.into();
        theta_hat[2] = theta3_hat;
        Some(Outputs {
            u_v1,
            u_v2,
            x_r: r.x_r,
            x_r_dot: r.xr_dot,
            x_r_ddot: r.xr_ddot,
            f_hat,
            z1,
            z2,
            z3,
            f_ld,
            p2_d,
            e_p2,
            theta_hat,
            theta_p_hat: p.arc.theta_p_hat_0.into(),
            fault: None,
        })
    }
}
