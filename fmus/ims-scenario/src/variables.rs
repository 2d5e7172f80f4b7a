//! ImsScenario's variables, each declared once (value references follow the declaration order).

ims_fmu::variables! {
    outputs: ims_cases::Reference;
    /// What the scenario is set up with.
    parameters: struct Parameters;

    /// Which case: the paper's 1 = load step and forth-and-back move (C1 vs C2), 2 = velocity jumps with
    /// dithers (C1 vs C3), 3 = point-to-point move above the velocity limit (C1 vs C3); 4 = your own
    /// trapezoidal move x_start -> x_end from t_start (v_move, a_move) with the load F_load from t_load
    parameter case: Integer = 1, range 1..=4;
    /// Desired piston position x_d
    output x_d: Real, unit "m";
    /// Time derivative of x_d (zero across the dither jumps of case 2)
    output x_d_dot: Real, unit "m/s";
    /// External force on the piston, positive in +x (extension); a load resisting extension is negative
    output F_ext => f_ext: Real, unit "N";
    /// Case 4: start position of the move (and x_d before it)
    parameter x_start: Real = 0.1, unit "m";
    /// Case 4: end position of the move (x_d after it)
    parameter x_end: Real = 0.5, unit "m";
    /// Case 4: time the move starts
    parameter t_start: Real = 1.0, unit "s", range 0.0..=1e6;
    /// Case 4: cruise speed of the move (the move is triangular when too short to reach it)
    parameter v_move: Real = 0.6, unit "m/s", range 1e-6..=100.0;
    /// Case 4: acceleration and deceleration of the move
    parameter a_move: Real = 1.0, unit "m/s2", range 1e-6..=1e4;
    /// Case 4: external load F_ext from t_load on, positive in +x (a load resisting extension is
    /// negative); 0 before
    parameter F_load => f_load: Real = -10e3, unit "N", range -1e9..=1e9;
    /// Case 4: time the load F_load is applied
    parameter t_load: Real = 0.0, unit "s", range 0.0..=1e6;
    /// External load in place of the case's: 1 = the case's own (case 4: F_load from t_load); 2 = F_load
    /// from t_load on, 0 before, on any case's trajectory; 3 = F_load*sin(2*pi*load_frequency*(t - t_load))
    /// from t_load on, 0 before (a load that changes sign mid-stroke)
    parameter load: Integer = 1, range 1..=3;
    /// Frequency of the sine load (load = 3), in Hz
    parameter load_frequency: Real = 0.4, unit "1/s", range 0.0..=1e3;
}
