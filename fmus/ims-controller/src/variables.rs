//! ImsController's variables, each declared once (value references follow the declaration order;
//! new variables go at the end). Start values equal `ims_control::ControllerParams::default()` (a test
//! keeps them equal).

use ims_control::plausibility::Plausibility;
use ims_control::{ControllerParams, Measurements, Outputs};

use ims_control::bounds::MassAndLoad;

/// What fmi2ExitInitializationMode reads: the control law's parameters and the FMU's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parameters {
    pub control: ControllerParams,
    /// Thresholds of the plausibility checks (`check_x_dot` follows `velocity_source`, see the model).
    pub plausibility: Plausibility,
    /// Mass and load ranges the theta bounds may be derived from.
    pub mass_and_load: MassAndLoad,
    pub bounds_from_mass_and_load: bool,
    /// When the inputs set before a communication step were taken: 1 = at its start, 2 = at its end.
    pub input_time: u32,
}

/// What a sample reads: the measurements and the reference, and the machine's enable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    pub m: Measurements,
    pub enable: bool,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            m: Measurements::default(),
            enable: true,
        }
    }
}

/// What a sample reports: the control law's outputs, the fault code and the number of updates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    pub control: Outputs,
    /// 0, or the code of the reason both valves are closed.
    pub fault: i32,
    /// Control updates committed since the start.
    pub samples: u64,
}

ims_fmu::variables! {
    inputs: Inputs;
    outputs: Report;
    parameters: Parameters;

    let THETA = ["theta1 = 1/m", "theta2 = b/m", "theta3 = F_n/m (load over mass)", "theta4 = beta_e",
        "theta5 = beta_e*Q1 deviation", "theta6 = beta_e*Q2 deviation"];
    let THETA_UNITS = ["1/kg", "1/s", "m/s2", "Pa", "Pa.m3/s", "Pa.m3/s"];
    let THETA_P = ["theta_p1 = beta_e", "theta_p2 = beta_e*Q_v2 deviation"];
    let THETA_P_UNITS = ["Pa", "Pa.m3/s"];

    /// Measured piston position x1 (0 = fully retracted)
    input x => m.x: Real = 0.1, unit "m";
    /// Measured piston velocity x2
    input x_dot => m.x_dot: Real = 0.0, unit "m/s";
    /// Measured head-side chamber pressure x3, absolute
    input P1 => m.p1: Real = 2e6, unit "Pa", display "bar";
    /// Measured rod-side chamber pressure x4, absolute
    input P2 => m.p2: Real = 2e6, unit "Pa", display "bar";
    /// Operator reference: a position (reference_mode = 1; held, quantized or noisy values are
    /// handled, see ref_w) or a velocity command in m/s (reference_mode = 2)
    input x_d => m.x_d: Real = 0.1, unit "m";
    // Every output depends directly on every input: a sample's outputs are computed from the inputs set
    // at that instant.
    /// Valve 1 (head side) spool command in [-1, 1]; > 0 connects chamber 1 to supply; eq. (36)
    output u_v1 => control.u_v1: Real discrete, unit "1", depends inputs;
    /// Valve 2 (rod side) spool command in [-1, 1]; > 0 connects chamber 2 to supply; eq. (36)
    output u_v2 => control.u_v2: Real discrete, unit "1", depends inputs;
    /// Planned (constrained) position; eq. (7)
    output x_r => control.x_r: Real discrete, unit "m", depends inputs;
    /// Planned velocity; eq. (7)
    output x_r_dot => control.x_r_dot: Real discrete, unit "m/s", depends inputs;
    /// Planned acceleration over the coming sample; eq. (18)
    output x_r_ddot => control.x_r_ddot: Real discrete, unit "m/s2", depends inputs;
    /// Load estimate theta3_hat/theta1_hat (the paper's Fig. 5)
    output F_hat => control.f_hat: Real discrete, unit "N", depends inputs;
    /// Position error x - x_r; eq. (20)
    output z1 => control.z1: Real discrete, unit "m", depends inputs;
    /// Velocity error x_dot - x_2eq; eq. (20)
    output z2 => control.z2: Real discrete, unit "m/s", depends inputs;
    /// Force error F_L - F_Ld; eq. (26)
    output z3 => control.z3: Real discrete, unit "N", depends inputs;
    /// Desired hydraulic force; eq. (23)
    output F_Ld => control.f_ld: Real discrete, unit "N", depends inputs;
    /// Desired rod-side pressure, absolute; eq. (31), corrected
    output P2_d => control.p2_d: Real discrete, unit "Pa", display "bar", depends inputs;
    /// Pressure error P2 - P2_d (a difference); eq. (32)
    output e_p2 => control.e_p2: Real discrete, unit "Pa", display "bar", depends inputs;
    /// Estimate of {THETA}; eq. (19)
    output theta_hat => control.theta_hat: Real[6] discrete, unit THETA_UNITS, depends inputs;
    /// Estimate of the pressure loop's {THETA_P}; eq. (35)
    output theta_p_hat => control.theta_p_hat: Real[2] discrete, unit THETA_P_UNITS, depends inputs;
    /// Sampling time T of the control law; updates happen at t0 + k*T_s; eq. (7)
    parameter T_s => control.T_s: Real = 0.005, unit "s", range 1e-4..=0.1;
    /// Lower velocity constraint of the planner; eq. (37)
    parameter v_min => control.v_min: Real tunable = -0.5, unit "m/s", range -10.0..=-1e-6;
    /// Upper velocity constraint of the planner; eq. (37)
    parameter v_max => control.v_max: Real tunable = 0.5, unit "m/s", range 1e-6..=10.0;
    /// Lower acceleration constraint of the planner; eq. (37)
    parameter a_min => control.a_min: Real tunable = -1.0, unit "m/s2", range -100.0..=-1e-6;
    /// Upper acceleration constraint of the planner; eq. (37)
    parameter a_max => control.a_max: Real tunable = 1.0, unit "m/s2", range 1e-6..=100.0;
    /// Planner feedforward guard: the reference acceleration fed forward is clamped to (1 - ff_guard) times
    /// the limits; eq. (18)
    parameter ff_guard => control.ff_guard: Real = 0.03, unit "1", range 0.0..=0.5;
    /// Head-side piston area the controller assumes; eq. (21)
    parameter A1 => control.A1: Real = 6.361725123519331e-3, unit "m2", range 1e-5..=1.0;
    /// Rod-side annulus area the controller assumes (< A1); eq. (21)
    parameter A2 => control.A2: Real = 0.0030638068194869107, unit "m2", range 1e-5..=1.0;
    /// Dead volume of chamber 1 at x = 0; eq. (2)
    parameter V01 => control.V01: Real = 5e-4, unit "m3", range 1e-6..=1.0;
    /// Dead volume of chamber 2 at x = x_max; eq. (2)
    parameter V02 => control.V02: Real = 5e-4, unit "m3", range 1e-6..=1.0;
    /// Stroke; eq. (2)
    parameter x_max => control.x_max: Real = 0.6, unit "m", range 1e-3..=10.0;
    /// Supply pressure, absolute; eq. (4)
    parameter Ps => control.Ps: Real = 20e6, unit "Pa", display "bar", range 1e5..=1e8;
    /// Tank pressure, absolute (< Ps); eq. (4)
    parameter Pt => control.Pt: Real = 0.3e6, unit "Pa", display "bar", range 0.0..=1e7;
    /// Flow gain of valve 1 (head side) used to invert its orifice law; eqs. (3), (36)
    parameter kv1 => control.kv1: Real = 1.78e-6, unit "m3/(s.Pa0.5)", range 1e-9..=1e-3;
    /// Flow gain of valve 2 (rod side) used to invert its orifice law; eqs. (3), (36)
    parameter kv2 => control.kv2: Real = 1.78e-6, unit "m3/(s.Pa0.5)", range 1e-9..=1e-3;
    /// Minimum working pressure kept in chamber 1 by valve 2, absolute; eq. (31)
    parameter P_eps => control.P_eps: Real tunable = 1.5e6, unit "Pa", display "bar", range 1e5..=1e8;
    /// Floor of the pressure drop (a difference) under the square root of the valve inversion; eq. (36)
    parameter dP_min => control.dP_min: Real = 2e5, unit "Pa", display "bar", range 1e3..=1e7;
    /// Margin (a difference): measured absolute pressures outside [-P_margin, Ps + P_margin] are
    /// implausible: both valves close and the step returns fmi2Warning
    parameter P_margin => plausibility.p_margin: Real = 5e6, unit "Pa", display "bar", range 0.0..=1e8;
    /// Position-error gain; eq. (20)
    parameter k1 => control.arc.k1: Real tunable = 25.0, unit "1/s", range 0.0..=1e3;
    /// Velocity-error gain, F_Lds1 = -k2*z2/theta1_min; eq. (23)
    parameter k2 => control.arc.k2: Real tunable = 20.0, unit "1/s", range 0.0..=1e3;
    /// Linear robust gain of F_Lds2 = -ks2*z2; eq. (24)
    parameter ks2 => control.arc.ks2: Real tunable = 0.0, unit "N.s/m", range 0.0..=1e6;
    /// Force-error gain; eq. (27)
    parameter k3 => control.arc.k3: Real tunable = 14.0, unit "1/s", range 0.0..=1e3;
    /// Linear robust gain of Q_v1ds2 = -ks3*z3; eq. (28)
    parameter ks3 => control.arc.ks3: Real tunable = 0.0, unit "m3/(s.N)", range 0.0..=1e-3;
    /// Pressure-error gain of valve 2; eq. (33)
    parameter kp2 => control.arc.kp2: Real tunable = 20.0, unit "1/s", range 0.0..=1e3;
    /// Linear robust gain of Q_v2ds2; eq. (34)
    parameter ksp2 => control.arc.ksp2: Real tunable = 0.0, unit "m3/(s.Pa)", range 0.0..=1e-6;
    /// Weight of phi3*z3 in tau3 = tau2 + w3*phi3*z3 (printed structure only); eq. (29)
    parameter w3 => control.arc.w3: Real tunable = 0.0, unit "m/(s.N)", range 0.0..=1.0;
    /// Delay-robust structure: share of the measured velocity in valve 1's flow compensation (the rest is
    /// the planned velocity)
    parameter blend_x2 => control.arc.blend_x2: Real tunable = 0.3, unit "1", range 0.0..=1.0;
    /// Delay-robust structure: position-error term in valve 1's flow-compensation velocity
    parameter kz1_comp => control.arc.kz1_comp: Real tunable = 16.0, unit "1/s", range 0.0..=1e3;
    /// Delay-robust structure: lead of the compensated velocity, in samples (lead*T_s*x_r_ddot)
    parameter lead => control.arc.lead: Real tunable = 0.82, unit "1", range 0.0..=5.0;
    /// Adaptation rate Gamma_{i} of theta{i}; 0 freezes it; eq. (19)
    parameter gamma => control.arc.gamma: Real[6] tunable = [0.0, 0.0, 4500.0, 0.0, 0.0, 0.0],
        unit ["s2/(kg2.m2)", "1/m2", "1/s2", "Pa.s/m3", "Pa.m3/s", "Pa.m3/s"],
        range 0.0..=1e12;
    /// Adaptation rate of the pressure loop's theta_p{i}; eqs. (19), (35)
    parameter gamma_p => control.arc.gamma_p: Real[2] tunable = [0.0, 0.0], unit ["1", "m6/s2"], range 0.0..=1e12;
    /// Lower bound of {THETA}; eq. (19)
    parameter theta_min => control.theta_min: Real[6] = [1.0 / 600.0, 0.0, -250.0, 0.5e9, -2e6, -2e6],
        unit THETA_UNITS,
        range -1e12..=1e12;
    /// Upper bound of {THETA}; eq. (19)
    parameter theta_max => control.theta_max: Real[6] = [1.0 / 250.0, 20.0, 250.0, 1.5e9, 2e6, 2e6],
        unit THETA_UNITS,
        range -1e12..=1e12;
    /// Initial estimate of {THETA} (within its bounds); eq. (19)
    parameter theta_hat_0 => control.theta_hat_0: Real[6] = [1.0 / 400.0, 5.0, 0.0, 0.8e9, 0.0, 0.0],
        unit THETA_UNITS,
        range -1e12..=1e12;
    /// Lower bound of the pressure loop's {THETA_P}; eqs. (32)-(35)
    parameter theta_p_min => control.arc.theta_p_min: Real[2] = [0.5e9, -2e6],
        unit THETA_P_UNITS,
        range -1e12..=1e12;
    /// Upper bound of the pressure loop's {THETA_P}; eqs. (32)-(35)
    parameter theta_p_max => control.arc.theta_p_max: Real[2] = [1.5e9, 2e6],
        unit THETA_P_UNITS,
        range -1e12..=1e12;
    /// Initial estimate of the pressure loop's {THETA_P}; eqs. (32)-(35)
    parameter theta_p_hat_0 => control.arc.theta_p_hat_0: Real[2] = [0.8e9, 0.0],
        unit THETA_P_UNITS,
        range -1e12..=1e12;
    /// Controller: 1 = C1 constrained adaptive robust (planner + load estimation + flow-gain adaptation), 2
    /// = C2 constrained deterministic robust (planner, no estimation or adaptation), 3 = C3 adaptive robust
    /// without the planner, 4 = practitioner's baseline (planner, P position feedback base_kx with
    /// planned-velocity feedforward through the orifice inversion, valve 2 holding base_p2 with a P loop
    /// base_kp2; for commissioning and as a fallback)
    parameter mode => control.mode: Integer tunable = 1, range 1..=4;
    /// Loop structure of modes 1-3: 1 = delay-robust backstepping (stable with one sample of loop delay), 2
    /// = the paper as printed (needs same-instant measurements, i.e. a Gauss-Seidel master, and the gains
    /// listed in the documentation), 3 = observer-based flow control (default: load from the measured
    /// pressure force, adapted valve gains, no velocity feedback)
    parameter structure => control.structure: Integer = 3, range 1..=3;
    /// 0 = normal; 1 = a non-finite input, 2 = a non-finite value inside the control law, 3 = a pressure
    /// below -P_margin or above 3*Ps (sensor fault or wrong unit), 4 = a position outside the stroke by
    /// more than x_margin, 5 = |x_dot| above x_dot_max, 6 = pressure levels that show another unit than Pa
    /// (kPa, bar, MPa), 7 = a position that looks like millimetres (or jumps faster than x_dot_max), 8 =
    /// overload: a pressure above Ps + P_margin (up to 3*Ps) from a load beyond the cylinder's capacity:
    /// in each fault case both valves are closed for that sample
    output fault => fault: Integer, depends inputs;
    /// Control updates committed since the start
    output samples => samples: Integer, depends inputs;
    // Adaptation bounds in kg and N: with bounds_from_mass_and_load = true they replace theta_min_1,
    // theta_max_1, theta_min_3 and theta_max_3. The defaults give exactly the default theta bounds.
    /// Smallest moving mass (piston, rod and load) the machine can have; theta_max_1 = 1/m_min when
    /// bounds_from_mass_and_load
    parameter m_min => mass_and_load.m_min: Real = 250.0, unit "kg", range 1e-3..=1e7;
    /// Largest moving mass; theta_min_1 = 1/m_max when bounds_from_mass_and_load
    parameter m_max => mass_and_load.m_max: Real = 600.0, unit "kg", range 1e-3..=1e7;
    /// Most negative external load in +x (a load resisting extension is negative); theta3 bounds = extremes
    /// of F/m over [F_min, F_max] x [m_min, m_max] when bounds_from_mass_and_load
    parameter F_min => mass_and_load.f_min: Real = -62.5e3, unit "N", range -1e9..=1e9;
    /// Most positive external load in +x; see F_min
    parameter F_max => mass_and_load.f_max: Real = 62.5e3, unit "N", range -1e9..=1e9;
    /// true: theta_min_1, theta_max_1, theta_min_3, theta_max_3 are derived from m_min, m_max, F_min, F_max
    /// (kg, N) and their own values are ignored; false: the theta bounds apply as given
    parameter bounds_from_mass_and_load => bounds_from_mass_and_load: Boolean = false;
    /// Usable stroke of the planner: [stroke_margin_lo, x_max - stroke_margin_hi]; x_r never leaves it and
    /// brakes in time for its ends, and an x_d outside it is clamped (one warning per excursion)
    parameter stroke_margin_lo => control.stroke_margin_lo: Real = 0.005, unit "m", range 0.0..=10.0;
    /// Distance of the usable stroke's upper end below x_max (see stroke_margin_lo)
    parameter stroke_margin_hi => control.stroke_margin_hi: Real = 0.005, unit "m", range 0.0..=10.0;
    /// Plausibility: a measured position outside [-x_margin, x_max + x_margin] closes both valves (fault 4,
    /// or 7 when it looks like millimetres)
    parameter x_margin => plausibility.x_margin: Real = 0.02, unit "m", range 0.0..=10.0;
    /// Plausibility: a measured |x_dot| above it (fault 5), or a position moving faster than it between two
    /// samples (fault 7), closes both valves
    parameter x_dot_max => plausibility.x_dot_max: Real = 5.0, unit "m/s", range 1e-3..=1e3;
    /// Bandwidth of the load/velocity observer on the measured pressure force (poles at exp(-obs_w*T_s));
    /// it gives F_hat (structure 3) and the velocity when velocity_source = 2
    parameter obs_w => control.obs_w: Real = 100.0, unit "rad/s", range 1.0..=1e3;
    /// Structure 3: position gain of valve 1's velocity command x_r_dot + lead_ff*T_s*x_r_ddot - kx*(x -
    /// x_r)
    parameter kx => control.flow.kx: Real tunable = 25.0, unit "1/s", range 0.0..=1e3;
    /// Structure 3: lead of the planned velocity, in samples, offsetting the sample-and-hold and loop delay
    parameter lead_ff => control.flow.lead_ff: Real tunable = 1.0, unit "1", range 0.0..=5.0;
    /// Structure 3: force-error gain; valve 1 adds V1/(beta*A1)*kf*(F_Ld - F_L) with F_Ld = m*x_r_ddot +
    /// b*x_r_dot - F_hat
    parameter kf => control.flow.kf: Real tunable = 10.0, unit "1/s", range 0.0..=1e3;
    /// Structure 3: rod-pressure loop gain of valve 2 (outflow kp_p2*V2/beta*(P2 - P2_d) plus A2*x_r_dot)
    parameter kp_p2 => control.flow.kp_p2: Real tunable = 10.0, unit "1/s", range 0.0..=1e3;
    /// Structure 3: rod pressure held by valve 2, absolute, raised when chamber 1 would fall below P_eps
    parameter p2_hold => control.flow.p2_hold: Real tunable = 3.1e6, unit "Pa", display "bar", range 1e5..=1e8;
    /// Structure 3, C1/C3: adaptation rate of valve 1's flow-gain correction psi1 (d psi1/dt =
    /// -gamma_kv1*z1*v_ff); 0 freezes it at 1
    parameter gamma_kv1 => control.flow.gamma_kv1: Real tunable = 1000.0, unit "1/m2", range 0.0..=1e6;
    /// Structure 3, C1/C3: adaptation rate of valve 2's flow-gain correction psi2 (d psi2/dt =
    /// gamma_kv2*e_p2*v_ff); 0 freezes it at 1
    parameter gamma_kv2 => control.flow.gamma_kv2: Real tunable = 1e-6, unit "1/(Pa.m)", range 0.0..=1e-3;
    /// Lower bound of the flow-gain corrections psi = kv_assumed/kv_true
    parameter psi_min => control.flow.psi_min: Real = 0.5, unit "1", range 0.01..=1.0;
    /// Upper bound of the flow-gain corrections psi = kv_assumed/kv_true
    parameter psi_max => control.flow.psi_max: Real = 2.0, unit "1", range 1.0..=100.0;
    /// Mode 4 baseline: position gain of valve 1's velocity command x_r_dot - base_kx*(x - x_r)
    parameter base_kx => control.baseline.kx: Real tunable = 16.0, unit "1/s", range 0.0..=1e3;
    /// Mode 4 baseline: rod-pressure loop gain of valve 2
    parameter base_kp2 => control.baseline.kp2: Real tunable = 50.0, unit "1/s", range 0.0..=1e3;
    /// Mode 4 baseline: fixed rod-pressure reference, absolute
    parameter base_p2 => control.baseline.p2: Real tunable = 3.1e6, unit "Pa", display "bar", range 1e5..=1e8;
    /// Piston velocity: 1 = the x_dot input, 2 = estimated inside the controller from x and the measured
    /// pressure force (the x_dot input is then ignored)
    parameter velocity_source => control.velocity_source: Integer = 1, range 1..=2;
    /// Known delay of the measurements in samples (sensor and bus, not the master's exchange): structure 3
    /// and mode 4 compare the measured x with the plan of that many samples earlier
    parameter meas_delay => control.meas_delay: Integer = 0, range 0..=8;
    /// Structure 3: position gain at rest; the gain blends from kx_hold (planned speed 0) to kx (planned
    /// speed >= v_sched), because closed valves give the hydraulic mode no damping
    parameter kx_hold => control.flow.kx_hold: Real tunable = 10.0, unit "1/s", range 0.0..=1e3;
    /// Structure 3: planned speed from which the full position gain kx applies
    parameter v_sched => control.flow.v_sched: Real tunable = 0.05, unit "m/s", range 1e-4..=10.0;
    /// Structure 3: share of the load-change compressibility volume fed forward,
    /// c_load*V1/(beta*A1)*dF_hat/dt
    parameter c_load => control.flow.c_load: Real tunable = 0.0, unit "1", range 0.0..=2.0;
    /// Structure 3: lead of the force-error term in samples, kf*(z3 + kf_lead*(F_L(k) - F_L(k-1)))
    parameter kf_lead => control.flow.kf_lead: Real tunable = 0.25, unit "1", range 0.0..=5.0;
    /// Structure 3: rod-pressure error (a difference) at which the pressure gain has doubled; the gain is
    /// kp_p2*(1 + |P2 - P2_d|/p2_band), soft for noise, stiff near cavitation or supply
    parameter p2_band => control.flow.p2_band: Real tunable = 3e5, unit "Pa", display "bar", range 1e3..=1e8;
    /// Structure 3: force-error gain at rest; blends to kf with the planned speed like kx_hold
    parameter kf_hold => control.flow.kf_hold: Real tunable = 2.0, unit "1/s", range 0.0..=1e3;
    /// Structure 3: corner of a first-order low-pass on the fed-back position error (0 = none); lowers the
    /// position loop's gain at the hydraulic mode of a soft (low beta_e, heavy) plant
    parameter z1_lp => control.flow.z1_lp: Real tunable = 100.0, unit "rad/s", range 0.0..=1e4;
    /// Structure 3: pressure margin (a difference) of the meter-out chamber above what its fully open valve
    /// needs to pass the planned flow to tank; P2_d rises until chamber 1 (retracting) or chamber 2
    /// (extending) holds Pt + (Q_out/kv)^2 + dp_meter_out, so either direction works whatever the load's sign
    parameter dp_meter_out => control.flow.dp_meter_out: Real tunable = 0.5e6, unit "Pa", display "bar", range 0.0..=1e8;
    /// Structure 3: fastest fall of the rod-pressure reference P2_d (0 = no limit): a sudden drop would let
    /// the rod chamber bleed faster than valve 1 can refill chamber 1
    parameter p2_fall => control.flow.p2_fall: Real tunable = 20e6, unit "Pa/s", range 0.0..=1e12;
    /// Known spool overlap of both valves (datasheet), a dead band as a share of the stroke: every command is
    /// passed through its inverse, so the overlapped valves open as far as the law asks (0 = zero-lapped)
    parameter overlap => control.overlap: Real = 0.0, unit "1", range 0.0..=0.5;
    /// Structure 3: integral gain at rest: while the plan is at rest and the piston stuck (|x_dot| <
    /// v_stuck), valve 1 adds the velocity command v_i, dv_i/dt = -ki_hold*z1 (|z1| > z_i), against what a
    /// leak or a residual dead band leaves (0 = none)
    parameter ki_hold => control.flow.ki_hold: Real tunable = 50.0, unit "1/s2", range 0.0..=1e4;
    /// Structure 3: position error below which the integral at rest holds its value
    parameter z_i => control.flow.z_i: Real tunable = 20e-6, unit "m", range 0.0..=1.0;
    /// Structure 3: bound of the integral velocity command at rest (a trim: it does not push through a dead
    /// band the controller is not told of)
    parameter v_i_max => control.flow.v_i_max: Real = 2e-3, unit "m/s", range 0.0..=1.0;
    /// Structure 3: speed below which the piston counts as stuck for the integral at rest
    parameter v_stuck => control.flow.v_stuck: Real tunable = 0.3e-3, unit "m/s", range 0.0..=1.0;
    /// Structure 3: rate of the overlap estimates (share of the stroke per second): a valve that passes less
    /// than r_ov of the flow a steady command asks of it (the flow observed from both chamber pressures and the
    /// position) moves its estimate at once to the dead band that passes the observed share, and raises it at
    /// this rate while less than r_ov/2 passes; one that passes more than 1/r_ov of it lowers it likewise (0 =
    /// the told overlap stays)
    parameter gamma_ov => control.flow.gamma_ov: Real tunable = 0.2, unit "1/s", range 0.0..=100.0;
    /// Structure 3: upper bound of the overlap estimates (>= overlap)
    parameter ov_max => control.flow.ov_max: Real = 0.1, unit "1", range 0.0..=0.5;
    /// Structure 3: corner of the low-passes of the overlap estimate's flow observer (below the spool's bandwidth)
    parameter w_ov => control.flow.w_ov: Real tunable = 30.0, unit "rad/s", range 1e-3..=1e4;
    /// Structure 3: share of the asked flow below which a valve counts as swallowing a steady command (above
    /// its inverse, as opening beyond it); below what a bulk modulus, volume or gain other than assumed shows
    parameter r_ov => control.flow.r_ov: Real tunable = 0.15, unit "1", range 1e-3..=0.999;
    /// Structure 3: smallest low-passed opening asked of a valve that the overlap estimate judges
    parameter u_ov => control.flow.u_ov: Real tunable = 1e-3, unit "1", range 1e-6..=1.0;
    /// Structure 3: steadiness of a judged command: |u - u_f| <= s_ov*|u_f| against its low-pass, same sign
    parameter s_ov => control.flow.s_ov: Real tunable = 0.2, unit "1", range 0.0..=0.999;
    /// Structure 3: how long a command must have been steady before the overlap estimate judges it (longer
    /// than a lagging spool's and the observer's transients)
    parameter t_ov => control.flow.t_ov: Real tunable = 0.1, unit "s", range 0.0..=100.0;
    /// Mode 4: head-side pressure, absolute, that the rod-pressure reference keeps at least, from the load the
    /// pressure sensors show: P2_d = max(base_p2, (base_p1*A1 + P2*A2 - P1*A1)/A2) (0 = base_p2 alone)
    parameter base_p1 => control.baseline.p1: Real tunable = 3.5e6, unit "Pa", display "bar", range 0.0..=1e8;
    /// Mode 4: corner of the low-pass on the measured load
    parameter base_w_load => control.baseline.w_load: Real tunable = 20.0, unit "rad/s", range 1e-3..=1e4;
    /// The machine's enable: while false both valves are closed, the plan follows the measured position at
    /// rest and the estimates and adaptations are frozen; when it turns true the plan starts from the measured
    /// position at rest, so the commands change no faster than the planner's limits allow
    input enable: Boolean = true;
    /// What the x_d input is: 1 = a position reference (m); 2 = a velocity command (m/s, e.g. a joystick)
    /// that the planner integrates within v_min..v_max, a_min..a_max and the usable stroke, braking in time
    /// for the stroke's ends
    parameter reference_mode => control.reference_mode: Integer = 1, range 1..=2;
    /// Bandwidth of the reference's tracking filter (poles at exp(-ref_w*dt)), used where x_d's own
    /// differences cannot be trusted (held, quantized, noisy references or missed updates)
    parameter ref_w => control.ref_w: Real = 45.0, unit "rad/s", range 1.0..=1e3;
    /// Largest jerk of the differenced x_d that is still trusted; beyond it the tracking filter's estimate
    /// replaces the differences
    parameter ref_jerk => control.ref_jerk: Real = 50.0, unit "m/s3", range 0.0..=1e6;
    /// When the inputs set before a communication step were taken, for steps other than T_s: 1 = at the
    /// step's start (FMI's meaning: a Jacobi master, or Gauss-Seidel stepping the controller first); 2 = at its
    /// end (Gauss-Seidel stepping the plant first, then passing its new outputs). Their age inside the step is
    /// compensated as a known delay
    parameter input_time => input_time: Integer = 1, range 1..=2;
    /// Structure 3: corner of a low-pass on the rod-pressure error P2 - P2_d, used only with a delayed
    /// measurement (meas_delay >= 1), so that the slow rod-pressure loop leaves the lightly damped hydraulic
    /// mode alone (0 = none)
    parameter w_p2 => control.flow.w_p2: Real tunable = 100.0, unit "rad/s", range 0.0..=1e4;
    /// Structure 3: corner of the low-pass on the velocity that the stuck test of the integral at rest reads
    /// (v_stuck), so that velocity noise does not keep the integral from acting against friction (0 = none)
    parameter w_stuck => control.flow.w_stuck: Real tunable = 10.0, unit "rad/s", range 0.0..=1e4;
    /// Structure 3: corner of the low-pass that steadies each valve's command while it lies inside its dead
    /// band (overlap, told or estimated), where the spool passes no flow, so that measurement noise at rest
    /// does not move the spool through the dead band's inverse (0 = none)
    parameter w_db => control.flow.w_db: Real tunable = 10.0, unit "rad/s", range 0.0..=1e4;
}
