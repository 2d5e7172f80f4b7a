//! ImsPlant's variables, each declared once (value references follow the declaration order).
//! Start values equal `ims_hydraulics::PlantParams::default()` (a test keeps them equal).

use ims_hydraulics::PlantParams;

/// Default plausibility bound of |F_ext| \[N\]: about 8 times the largest hydraulic force Ps*A1 of the
/// default cylinder (127 kN); the end stops hold it within 1 mm.
pub const F_EXT_MAX_DEFAULT: f64 = 1e6;

/// What fmi2ExitInitializationMode reads: the physics crate's parameters and the FMU's own.
#[allow(non_snake_case)]
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parameters {
    pub plant: PlantParams,
    /// Relative tolerance of the integrator inside a step [-].
    pub tolerance: f64,
    /// Plausibility bound of |F_ext| \[N\].
    pub F_ext_max: f64,
}

ims_fmu::variables! {
    inputs: ims_hydraulics::PlantInputs;
    /// What the plant reports after each step.
    outputs: struct Outputs;
    parameters: Parameters;

    /// Spool command of valve 1 (head side), normalized; > 0 connects chamber 1 to supply, < 0 to
    /// tank; saturated to [-1, 1]; eq. (3)
    input u_v1: Real = 0.0, unit "1", range -1.0..=1.0;
    /// Spool command of valve 2 (rod side), normalized; > 0 connects chamber 2 to supply, < 0 to
    /// tank; saturated to [-1, 1]; eq. (3)
    input u_v2: Real = 0.0, unit "1", range -1.0..=1.0;
    /// External force on the piston in +x (a load resisting extension is negative); F of eq. (1)
    input F_ext: Real = 0.0, unit "N";
    /// Piston position, 0 = fully retracted; x_L of eq. (1)
    output x: Real, unit "m", nominal 0.6;
    /// Piston velocity
    output x_dot: Real, unit "m/s", derivative x, nominal 1.0;
    /// Head-side chamber pressure, absolute; eq. (2)
    output P1: Real, unit "Pa", display "bar", nominal 20e6;
    /// Rod-side chamber pressure, absolute; eq. (2)
    output P2: Real, unit "Pa", display "bar", nominal 20e6;
    /// Piston acceleration at the current state and inputs; eq. (1)
    output x_ddot: Real, unit "m/s2", depends [F_ext], derivative x_dot;
    /// Flow into chamber 1 through valve 1 (signed); eq. (3)
    output Q1: Real, unit "m3/s", display "l/min", depends [u_v1];
    /// Flow into chamber 2 through valve 2 (signed); eq. (3)
    output Q2: Real, unit "m3/s", display "l/min", depends [u_v2];
    /// Moving mass; eq. (1)
    parameter m => plant.m: Real = 400.0, unit "kg", range 1e-3..=1e6;
    /// Viscous friction coefficient; eq. (1)
    parameter b => plant.b: Real = 2000.0, unit "N.s/m", range 0.0..=1e8;
    /// Piston area, head side (bore 90 mm); eqs. (1)-(2)
    parameter A1 => plant.A1: Real = 6.361725123519331e-3, unit "m2", range 1e-6..=1.0;
    /// Annulus area, rod side (rod 64.8 mm); must be smaller than A1; eqs. (1)-(2)
    parameter A2 => plant.A2: Real = 0.0030638068194869107, unit "m2", range 1e-6..=1.0;
    /// Effective bulk modulus of the oil; eq. (2)
    parameter beta_e => plant.beta_e: Real = 1.0e9, unit "Pa", display "MPa", range 1e7..=1e11;
    /// Flow gain of valve 1 (head side): Q1 = kv1*u_v1*sqrt(dP1); eq. (3)
    parameter kv1 => plant.kv1: Real = 1.78e-6, unit "m3/(s.Pa0.5)", range 1e-10..=1e-3;
    /// Flow gain of valve 2 (rod side): Q2 = kv2*u_v2*sqrt(dP2); eq. (3)
    parameter kv2 => plant.kv2: Real = 1.78e-6, unit "m3/(s.Pa0.5)", range 1e-10..=1e-3;
    /// Dead volume of chamber 1 (hoses) at x = 0; eq. (2)
    parameter V01 => plant.V01: Real = 5e-4, unit "m3", range 1e-8..=1.0;
    /// Dead volume of chamber 2 (hoses) at x = x_max; eq. (2)
    parameter V02 => plant.V02: Real = 5e-4, unit "m3", range 1e-8..=1.0;
    /// Stroke; end stops at 0 and x_max; eq. (2)
    parameter x_max => plant.x_max: Real = 0.6, unit "m", range 1e-3..=100.0;
    /// Supply pressure, absolute; must exceed Pt; eq. (4)
    parameter Ps => plant.Ps: Real = 20e6, unit "Pa", display "bar", range 1e5..=1e8;
    /// Tank pressure, absolute; eq. (4)
    parameter Pt => plant.Pt: Real = 0.3e6, unit "Pa", display "bar", range 0.0..=1e8;
    /// Initial piston position; must lie in [0, x_max]
    parameter x0 => plant.x0: Real = 0.1, unit "m", range -100.0..=100.0;
    /// Initial rod-side pressure, absolute
    parameter P2_0 => plant.P2_0: Real = 2e6, unit "Pa", display "bar", range 0.0..=1e8;
    /// Time constant of a first-order spool lag; 0 = static valve as in the paper
    parameter tau_spool => plant.tau_spool: Real = 0.0, unit "s", range 0.0..=10.0;
    /// Orifice regularization pressure (a difference): below |dP| ~ p_cr the flow law turns linear, so
    /// it stays smooth at dP = 0
    parameter p_cr => plant.p_cr: Real = 1e5, unit "Pa", display "bar", range 1.0..=1e7;
    /// Cavitation floor, absolute: chamber pressures do not fall below it
    parameter p_min => plant.p_min: Real = 2e4, unit "Pa", display "bar", range 0.0..=1e7;
    /// Width (a difference) of the smooth barrier above p_min in which falling pressures are slowed
    parameter p_band => plant.p_band: Real = 1e5, unit "Pa", display "bar", range 1.0..=1e7;
    /// Smallest chamber volume the model allows
    parameter V_min => plant.V_min: Real = 1e-5, unit "m3", range 1e-10..=1.0;
    /// End-stop spring stiffness beyond [0, x_max]
    parameter k_stop => plant.k_stop: Real = 1e9, unit "N/m", range 1.0..=1e13;
    /// End-stop damping at full engagement
    parameter c_stop => plant.c_stop: Real = 1e6, unit "N.s/m", range 0.0..=1e10;
    /// Penetration over which the end-stop damping ramps in
    parameter d_stop => plant.d_stop: Real = 1e-4, unit "m", range 1e-9..=1.0;
    /// Tolerance of the error-controlled integrator inside each step (relative; absolute scaled by
    /// x_max, 1 m/s and Ps). The master's setupExperiment tolerance is not used, so a master's loose
    /// default cannot degrade the plant
    parameter tolerance: Real = 1e-11, unit "1", range 1e-14..=1e-3;
    /// Accepted internal integrator steps since the start
    output solver_steps: Integer;
    /// Rejected internal integrator steps since the start
    output solver_rejected: Integer;
    /// Right-hand-side evaluations since the start
    output rhs_evals: Integer;
    /// Start at rest in static equilibrium with the initial F_ext: P2 = P2_0 and P1 = (P2_0*A2 -
    /// F_ext)/A1; otherwise P1 = P2 = P2_0
    parameter init_equilibrium => plant.init_equilibrium: Boolean = true;
    /// Plausibility bound of the external force: an F_ext with |F_ext| > F_ext_max is refused
    /// (fmi2Discard, the previous value is kept), as are NaN and infinite inputs
    parameter F_ext_max: Real = F_EXT_MAX_DEFAULT, unit "N", range 1.0..=1e9;
    /// Coulomb friction force of the piston and rod seals, smooth: -F_c*tanh(x_dot/v_c) in eq. (1); 0 = none
    parameter F_c => plant.F_c: Real = 0.0, unit "N", range 0.0..=1e7;
    /// Velocity over which the Coulomb friction builds up (the tanh scale of F_c)
    parameter v_c => plant.v_c: Real = 1e-3, unit "m/s", range 1e-7..=1.0;
    /// Spool overlap of both valves as a fraction of the spool stroke: no flow while |u| <= overlap; the
    /// full stroke still gives the rated flow
    parameter overlap => plant.overlap: Real = 0.0, unit "1", range 0.0..=0.49;
    /// Internal leakage across the piston from chamber 1 to chamber 2, C_leak*(P1 - P2); 0 = none
    parameter C_leak => plant.C_leak: Real = 0.0, unit "m3/(s.Pa)", range 0.0..=1e-9;
    /// Spool position of valve 1, a state when tau_spool > 0. With tau_spool = 0 (static valve) the
    /// valve follows u_v1: co-simulation reports the saturated command, model exchange an inert state
    /// (derivative 0) the equations do not use
    output s1: Real, unit "1";
    /// Spool position of valve 2, as s1
    output s2: Real, unit "1";
    /// Time derivative of P1 at the current state and inputs; eq. (2)
    output der_P1: Real, unit "Pa/s", depends [u_v1], derivative P1;
    /// Time derivative of P2 at the current state and inputs; eq. (2)
    output der_P2: Real, unit "Pa/s", depends [u_v2], derivative P2;
    /// Time derivative of s1: (u_v1 - s1)/tau_spool, 0 when tau_spool = 0
    output der_s1: Real, unit "1/s", depends [u_v1], derivative s1;
    /// Time derivative of s2: (u_v2 - s2)/tau_spool, 0 when tau_spool = 0
    output der_s2: Real, unit "1/s", depends [u_v2], derivative s2;
}
