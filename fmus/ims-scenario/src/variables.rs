//! ImsScenario's variables, each declared once (value references follow the declaration order).

ims_fmu::variables! {
    outputs: ims_cases::Reference;
    /// What the scenario is set up with.
    parameters: struct Parameters;

    /// Which of the paper's cases: 1 = load step and forth-and-back move (C1 vs C2), 2 = velocity jumps
    /// with dithers (C1 vs C3), 3 = point-to-point move above the velocity limit (C1 vs C3)
    parameter case: Integer = 1, range 1..=3;
    /// Desired piston position x_d
    output x_d: Real, unit "m";
    /// Time derivative of x_d (zero across the dither jumps of case 2)
    output x_d_dot: Real, unit "m/s";
    /// External force on the piston, positive in +x (extension); a load resisting extension is negative
    output F_ext => f_ext: Real, unit "N";
}
