//! Controller parameters, their defaults and their validation.
//!
//! Equation numbers refer to the paper "Constrained Motion Control of an Independent Metering System
//! with Uncertain Loads". Units are SI throughout.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

pub use crate::law::arc::ArcGains;
pub use crate::law::baseline::BaselineGains;
pub use crate::law::flow::FlowGains;

/// Which comparative controller of the paper's Section 4 is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// C1: constrained trajectory planner + adaptive robust control.
    C1,
    /// C2: planner, adaptation off (the estimates stay at `theta_hat_0`, `theta_p_hat_0`).
    C2,
    /// C3: adaptive robust control without planner (x_r = x_d with differenced derivatives).
    C3,
    /// Mode 4, the practitioner's baseline: the same planner, valve 1 = planned-velocity feedforward
    /// through the static orifice inversion plus P position feedback (`base_kx`), valve 2 = P loop on a
    /// fixed rod pressure `base_p2` (`base_kp2`) plus rod-flow feedforward. No model, no adaptation.
    Baseline,
}

impl Mode {
    /// Whether the planner runs (all but C3, which follows x_d with differenced derivatives).
    pub fn plans(self) -> bool {
        self != Mode::C3
    }

    /// Whether the estimates adapt (all but C2, which keeps `theta_hat_0` and the datasheet flow gains).
    pub fn adapts(self) -> bool {
        self != Mode::C2
    }
}

/// Where the controller takes the piston velocity from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VelocitySource {
    /// The `x_dot` measurement.
    Input,
    /// Estimated inside the controller from x and the measured pressure force (observer, `obs_w`);
    /// the `x_dot` measurement is ignored.
    Estimated,
}

/// Which structure of the motion and pressure loops is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Structure {
    /// The paper as printed, with only its misprints fixed: flow compensation on the measured
    /// velocity, the model-predicted acceleration inside dF_Ld/dt, tau3 = tau2 + w3*phi3*z3.
    /// Stable only when the output is computed from same-instant measurements (Gauss-Seidel master).
    Printed,
    /// The delay-robust variant: flow compensation on blended/planned velocities with a lead of
    /// `lead*T*xr_ddot`, no predicted acceleration in dF_Ld/dt, adaptation on tau2 alone.
    /// Stable with one sample of computation/communication delay (Jacobi master) as well.
    DelayRobust,
    /// Observer-based flow control (default): valve 1 commands the flow of the planned velocity plus
    /// position feedback and a force-error term, the load comes from an observer on the measured
    /// pressure force, the valve flow gains are adapted, valve 2 holds a rod pressure. No feedback on a
    /// measured or differentiated velocity; see the crate README.
    Flow,
}

/// What the `x_d` input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceMode {
    /// A position reference \[m\] (held, quantized, noisy or on another grid: see [`crate::reference`]).
    Position,
    /// A velocity command [m/s] (a joystick): the planner integrates it within the velocity and
    /// acceleration limits and the usable stroke, braking in time for the stroke's ends.
    Velocity,
}

/// The integer codes of the enums, as the FMU's `mode`, `structure` and `velocity_source` carry them.
macro_rules! integer_codes {
    ($ty:ident { $($code:literal => $variant:ident),* $(,)? }) => {
        impl TryFrom<i32> for $ty {
            /// The code that names no variant.
            type Error = i32;
            fn try_from(code: i32) -> Result<Self, i32> {
                match code {
                    $($code => Ok($ty::$variant),)*
                    other => Err(other),
                }
            }
        }
        impl From<$ty> for i32 {
            fn from(x: $ty) -> i32 {
                match x {
                    $($ty::$variant => $code,)*
                }
            }
        }
    };
}

integer_codes!(Mode { 1 => C1, 2 => C2, 3 => C3, 4 => Baseline });
integer_codes!(Structure { 1 => DelayRobust, 2 => Printed, 3 => Flow });
integer_codes!(VelocitySource { 1 => Input, 2 => Estimated });
integer_codes!(ReferenceMode { 1 => Position, 2 => Velocity });

/// Everything the control law needs that is not a measurement.
///
/// Field names follow the paper's symbols. `Default` is C1 with the observer-based flow law
/// (`Structure::Flow`), tuned for the project's default plant (bore 90 mm, rod 64.8 mm, 400 kg, 20 MPa
/// supply). Each law's gains are in its own struct.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// Sampling time T \[s\] of the planner (7) and of the discrete adaptation (19).
    pub T_s: f64,
    /// Lower velocity constraint x_dot^- [m/s], eq. (6)/(37); must be < 0.
    pub v_min: f64,
    /// Upper velocity constraint x_dot^+ [m/s], eq. (6)/(37); must be > 0.
    pub v_max: f64,
    /// Lower acceleration constraint x_ddot^- [m/s^2], eq. (6)/(37); must be < 0.
    pub a_min: f64,
    /// Upper acceleration constraint x_ddot^+ [m/s^2], eq. (6)/(37); must be > 0.
    pub a_max: f64,
    /// Planner feedforward guard g [-]: the reference acceleration fed forward, eq. (18), is clamped
    /// into [(1-g)*a_min, (1-g)*a_max] so that the margins Ap, Am of the filter stay > 0.
    pub ff_guard: f64,
    /// Head-side piston area A1 [m^2], eq. (1)/(21).
    pub A1: f64,
    /// Rod-side annulus area A2 [m^2], eq. (1)/(21); must be < A1.
    pub A2: f64,
    /// Dead volume of chamber 1 V01 [m^3], V1 = V01 + A1*x1 (eq. 2).
    pub V01: f64,
    /// Dead volume of chamber 2 V02 [m^3], V2 = V02 + A2*(x_max - x1) (eq. 2).
    pub V02: f64,
    /// Stroke x_Lmax \[m\] (eq. 2).
    pub x_max: f64,
    /// Supply pressure P_s \[Pa\], eq. (4).
    pub Ps: f64,
    /// Tank pressure P_t \[Pa\], eq. (4); must be < Ps.
    pub Pt: f64,
    /// Flow gain k_v1 of valve 1 (head side) [m^3/(s*sqrt(Pa))], eq. (3)/(36).
    pub kv1: f64,
    /// Flow gain k_v2 of valve 2 (rod side) [m^3/(s*sqrt(Pa))], eq. (3)/(36).
    pub kv2: f64,
    /// Minimum working pressure P_eps \[Pa\] kept in chamber 1 by the pressure loop, eq. (31).
    pub P_eps: f64,
    /// Pressure-drop floor dP_min \[Pa\] under the square root of the valve inversion (36).
    pub dP_min: f64,
    /// Known spool overlap of both valves [-], a dead band as a share of the stroke (datasheet): every
    /// command is passed through its inverse ([`crate::valve::through_overlap`]); 0 = zero-lapped.
    pub overlap: f64,
    /// Lower bounds theta_min of theta = [1/m, b/m, F_n/m, beta_e, beta_e*Q1~, beta_e*Q2~],
    /// units [1/kg, 1/s, m/s^2, Pa, Pa*m^3/s, Pa*m^3/s].
    pub theta_min: SVector<f64, 6>,
    /// Upper bounds theta_max of theta, same units as `theta_min`.
    pub theta_max: SVector<f64, 6>,
    /// Initial estimate theta_hat(0), same units as `theta_min`.
    pub theta_hat_0: SVector<f64, 6>,
    /// Comparative controller C1/C2/C3.
    pub mode: Mode,
    /// Loop structure (paper as printed, delay-robust backstepping, or observer-based flow control).
    pub structure: Structure,
    // --- usable stroke of the planner ---
    /// Distance of the usable stroke's lower end from the retracted end stop x = 0 \[m\]: x_r and the
    /// clamped reference stay in [stroke_margin_lo, x_max - stroke_margin_hi].
    pub stroke_margin_lo: f64,
    /// Distance of the usable stroke's upper end from the extended end stop x = x_max \[m\].
    pub stroke_margin_hi: f64,
    /// Velocity used by the law: the `x_dot` input or the observer's estimate.
    pub velocity_source: VelocitySource,
    /// Bandwidth of the load/velocity observer [rad/s]: its poles sit at exp(-obs_w*T) (triple with
    /// an estimated velocity, double with a measured one).
    pub obs_w: f64,
    /// Known measurement delay \[samples\] (0..=MAX_MEAS_DELAY): the position feedback of the flow law
    /// and of mode 4 compares the measured x with the plan of that many samples earlier.
    pub meas_delay: u32,
    /// What the `x_d` input is: a position (default) or a velocity command.
    pub reference_mode: ReferenceMode,
    /// Bandwidth of the reference's tracking filter [rad/s] (poles at exp(-ref_w*dt)): used where the
    /// reference's own differences cannot be trusted (held, quantized, noisy references).
    pub ref_w: f64,
    /// Largest jerk of the differenced reference that is still trusted [m/s^3]; beyond it the tracking
    /// filter's estimate is used.
    pub ref_jerk: f64,
    /// Gains of the adaptive robust backstepping law (structures 1 and 2).
    pub arc: ArcGains,
    /// Gains of the observer-based flow law (structure 3, the default).
    pub flow: FlowGains,
    /// Gains of the practitioner's baseline (mode 4).
    pub baseline: BaselineGains,
}

/// Largest supported `meas_delay` \[samples\].
pub const MAX_MEAS_DELAY: usize = 8;

/// Head-side area of the default cylinder (bore 90 mm) [m^2].
pub const A1_DEFAULT: f64 = core::f64::consts::FRAC_PI_4 * 0.090 * 0.090;
/// Rod-side area of the default cylinder (rod 64.8 mm) [m^2].
pub const A2_DEFAULT: f64 = A1_DEFAULT - core::f64::consts::FRAC_PI_4 * 0.0648 * 0.0648;

impl Default for ControllerParams {
    /// C1 with the flow law (meets every closed-loop target under both master schemes).
    fn default() -> Self {
        ControllerParams {
            T_s: 5e-3,
            v_min: -0.5,
            v_max: 0.5,
            a_min: -1.0,
            a_max: 1.0,
            ff_guard: 0.03,
            A1: A1_DEFAULT,
            A2: A2_DEFAULT,
            V01: 5e-4,
            V02: 5e-4,
            x_max: 0.6,
            Ps: 20e6,
            Pt: 0.3e6,
            kv1: 1.78e-6,
            kv2: 1.78e-6,
            P_eps: 1.5e6,
            dP_min: 2e5,
            overlap: 0.0,
            theta_min: SVector::<f64, 6>::from([1.0 / 600.0, 0.0, -250.0, 0.5e9, -2e6, -2e6]),
            theta_max: SVector::<f64, 6>::from([1.0 / 250.0, 20.0, 250.0, 1.5e9, 2e6, 2e6]),
            theta_hat_0: SVector::<f64, 6>::from([1.0 / 400.0, 2000.0 / 400.0, 0.0, 0.8e9, 0.0, 0.0]),
            mode: Mode::C1,
            structure: Structure::Flow,
            stroke_margin_lo: STROKE_MARGIN_DEFAULT,
            stroke_margin_hi: STROKE_MARGIN_DEFAULT,
            velocity_source: VelocitySource::Input,
            obs_w: 100.0,
            meas_delay: 0,
            reference_mode: ReferenceMode::Position,
            ref_w: REF_W_DEFAULT,
            ref_jerk: REF_JERK_DEFAULT,
            arc: ArcGains::default(),
            flow: FlowGains::default(),
            baseline: BaselineGains::default(),
        }
    }
}

/// Default bandwidth of the reference's tracking filter [rad/s].
pub const REF_W_DEFAULT: f64 = 45.0;
/// Default largest trusted jerk of the differenced reference [m/s^3].
pub const REF_JERK_DEFAULT: f64 = 50.0;

/// Default distance of the usable stroke from each end stop \[m\].
pub const STROKE_MARGIN_DEFAULT: f64 = 0.005;

impl ControllerParams {
    /// The paper's structure as printed (misprints fixed), with gains tuned for a Gauss-Seidel master
    /// (no computation delay). Unstable with one sample of delay; see the crate README.
    pub fn printed() -> Self {
        ControllerParams {
            structure: Structure::Printed,
            arc: ArcGains::printed(),
            ..ControllerParams::default()
        }
    }

    /// The usable stroke of the planner, [stroke_margin_lo, x_max - stroke_margin_hi] \[m\].
    pub fn stroke(&self) -> crate::planner::Stroke {
        crate::planner::Stroke {
            lo: self.stroke_margin_lo,
            hi: self.x_max - self.stroke_margin_hi,
        }
    }

    /// The planner's bounds and sample time (eq. (6)).
    pub fn limits(&self) -> crate::planner::Limits {
        crate::planner::Limits {
            t_s: self.T_s,
            v_min: self.v_min,
            v_max: self.v_max,
            a_min: self.a_min,
            a_max: self.a_max,
            ff_guard: self.ff_guard,
        }
    }

    /// The same parameters with another comparative mode.
    pub fn with_mode(self, mode: Mode) -> Self {
        ControllerParams { mode, ..self }
    }
}

/// A parameter that failed validation: its name and the rule it broke.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ParamError {
    /// Name of the offending field (as in [`ControllerParams`]), with the index for vectors.
    pub name: &'static str,
    /// Index into a vector parameter, if any.
    pub index: Option<usize>,
    /// The value that broke the rule.
    pub value: f64,
    /// The rule, in words.
    pub rule: &'static str,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.index {
            Some(i) => write!(f, "parameter {}[{}] = {}: {}", self.name, i, self.value, self.rule),
            None => write!(f, "parameter {} = {}: {}", self.name, self.value, self.rule),
        }
    }
}

fn err(name: &'static str, value: f64, rule: &'static str) -> ParamError {
    ParamError {
        name,
        index: None,
        value,
        rule,
    }
}

pub(crate) fn check(ok: bool, name: &'static str, value: f64, rule: &'static str) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else if !value.is_finite() {
        Err(err(name, value, "must be finite"))
    } else {
        Err(err(name, value, rule))
    }
}

pub(crate) fn check_vec<const N: usize>(
    name: &'static str,
    v: &SVector<f64, N>,
    pred: impl Fn(usize, f64) -> bool,
    rule: &'static str,
) -> Result<(), ParamError> {
    for i in 0..N {
        let x = v[i];
        if !x.is_finite() {
            return Err(ParamError {
                name,
                index: Some(i),
                value: x,
                rule: "must be finite",
            });
        }
        if !pred(i, x) {
            return Err(ParamError {
                name,
                index: Some(i),
                value: x,
                rule,
            });
        }
    }
    Ok(())
}

impl ControllerParams {
    /// Checks every field; the error names the first offending parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        check(p.T_s > 0.0, "T_s", p.T_s, "must be > 0")?;
        check(p.v_min < 0.0, "v_min", p.v_min, "must be < 0")?;
        check(p.v_max > 0.0, "v_max", p.v_max, "must be > 0")?;
        check(p.a_min < 0.0, "a_min", p.a_min, "must be < 0")?;
        check(p.a_max > 0.0, "a_max", p.a_max, "must be > 0")?;
        check(
            (0.0..1.0).contains(&p.ff_guard),
            "ff_guard",
            p.ff_guard,
            "must be in [0, 1)",
        )?;
        check(p.A1 > 0.0, "A1", p.A1, "must be > 0")?;
        check(p.A2 > 0.0, "A2", p.A2, "must be > 0")?;
        check(p.A2 < p.A1, "A2", p.A2, "must be < A1")?;
        check(p.V01 > 0.0, "V01", p.V01, "must be > 0")?;
        check(p.V02 > 0.0, "V02", p.V02, "must be > 0")?;
        check(p.x_max > 0.0, "x_max", p.x_max, "must be > 0")?;
        check(p.Pt >= 0.0, "Pt", p.Pt, "must be >= 0")?;
        check(p.Ps > p.Pt, "Ps", p.Ps, "must be > Pt")?;
        check(p.kv1 > 0.0, "kv1", p.kv1, "must be > 0")?;
        check(p.kv2 > 0.0, "kv2", p.kv2, "must be > 0")?;
        check(
            p.P_eps > p.Pt && p.P_eps < p.Ps,
            "P_eps",
            p.P_eps,
            "must be in (Pt, Ps)",
        )?;
        check(p.dP_min > 0.0, "dP_min", p.dP_min, "must be > 0")?;
        check(
            (0.0..=0.5).contains(&p.overlap),
            "overlap",
            p.overlap,
            "must be in [0, 0.5]",
        )?;
        p.arc.validate()?;
        check_vec(
            "theta_max",
            &p.theta_max,
            |i, x| x >= p.theta_min[i],
            "must be >= theta_min",
        )?;
        // The model divides by theta1 and theta4: their lower bounds must be positive.
        check_vec(
            "theta_min",
            &p.theta_min,
            |i, x| i != 0 && i != 3 || x > 0.0,
            "theta1, theta4 bounds must be > 0",
        )?;
        check_vec(
            "theta_hat_0",
            &p.theta_hat_0,
            |i, x| x >= p.theta_min[i] && x <= p.theta_max[i],
            "must lie in [theta_min, theta_max]",
        )?;
        p.arc.validate_theta_p()?;
        check(
            p.obs_w > 0.0 && p.obs_w * p.T_s < 20.0,
            "obs_w",
            p.obs_w,
            "must be > 0 and < 20/T_s",
        )?;
        p.flow.validate(p)?;
        p.baseline.validate(p)?;
        check(
            p.meas_delay as usize <= MAX_MEAS_DELAY,
            "meas_delay",
            p.meas_delay as f64,
            "must be in 0..=8",
        )?;
        p.arc.validate_theta_p_hat_0()?;
        check(
            p.ref_w > 0.0 && p.ref_w * p.T_s <= 5.0,
            "ref_w",
            p.ref_w,
            "must be > 0 and <= 5/T_s",
        )?;
        check(p.ref_jerk >= 0.0, "ref_jerk", p.ref_jerk, "must be >= 0")?;
        check(
            p.stroke_margin_lo >= 0.0,
            "stroke_margin_lo",
            p.stroke_margin_lo,
            "must be >= 0",
        )?;
        check(
            p.stroke_margin_hi >= 0.0,
            "stroke_margin_hi",
            p.stroke_margin_hi,
            "must be >= 0",
        )?;
        check(
            p.stroke_margin_lo + p.stroke_margin_hi < p.x_max,
            "stroke_margin_hi",
            p.stroke_margin_hi,
            "stroke_margin_lo + stroke_margin_hi must be < x_max (the usable stroke must not be empty)",
        )?;
        Ok(())
    }
}
