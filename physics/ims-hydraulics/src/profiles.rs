//! Named open-loop input profiles (inputs sampled at communication points and held), used by
//! the tests, the benchmark and the `trajectory` example that feeds the Python comparison.
//! `tests/python/plant_profiles.py` defines the same profiles for the FMU-level test.

use crate::state::PlantInputs;

/// Communication step used with the profiles \[s\] (200 Hz, as in the paper).
pub const COMM_STEP: f64 = 0.005;

/// An open-loop scenario.
#[derive(Clone, Copy, Debug)]
pub struct Profile {
    /// Name used on the command line.
    pub name: &'static str,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Initial position \[m\] (start at static equilibrium with P2_0 and the load at t = 0).
    pub x0: f64,
    /// Inputs at time t \[s\].
    pub inputs: fn(f64) -> PlantInputs,
}

/// All profiles.
pub const PROFILES: [Profile; 7] = [
    Profile {
        name: "case1",
        duration: 7.0,
        x0: 0.1,
        inputs: case1,
    },
    Profile {
        name: "steps",
        duration: 4.0,
        x0: 0.3,
        inputs: steps,
    },
    Profile {
        name: "sines",
        duration: 4.0,
        x0: 0.3,
        inputs: sines,
    },
    Profile {
        name: "ramps",
        duration: 3.0,
        x0: 0.3,
        inputs: ramps,
    },
    Profile {
        name: "reverse",
        duration: 1.0,
        x0: 0.4,
        inputs: reverse,
    },
    Profile {
        name: "cavitation",
        duration: 1.0,
        x0: 0.4,
        inputs: cavitation,
    },
    Profile {
        name: "endstop",
        duration: 2.0,
        x0: 0.45,
        inputs: endstop,
    },
];

/// Looks a profile up by name.
pub fn by_name(name: &str) -> Option<Profile> {
    PROFILES.iter().copied().find(|p| p.name == name)
}

fn inp(u_v1: f64, u_v2: f64, f_ext: f64) -> PlantInputs {
    PlantInputs {
        u_v1,
        u_v2,
        F_ext: f_ext,
    }
}

/// sin^2 bump on [t0, t0 + d], 0 outside.
fn bump(t: f64, t0: f64, d: f64) -> f64 {
    if t < t0 || t > t0 + d {
        0.0
    } else {
        (std::f64::consts::PI * (t - t0) / d).sin().powi(2)
    }
}

/// Open-loop analogue of the paper's Case 1: closed valves, a -32 kN load step at 2 s, an
/// extension (meter-in valve 1, meter-out valve 2) over [2.0, 3.6] s, a return under the
/// assisting load over [3.6, 5.2] s, then hold to 7 s.
pub fn case1(t: f64) -> PlantInputs {
    let f = if t >= 2.0 { -32e3 } else { 0.0 };
    let u = 0.5 * bump(t, 2.0, 1.6) - 0.5 * bump(t, 3.6, 1.6);
    inp(u, -u, f)
}

/// Steps of both signs in both valves and the load, incl. both valves to supply / to tank.
pub fn steps(t: f64) -> PlantInputs {
    const TABLE: [(f64, f64, f64); 8] = [
        (0.0, 0.0, 0.0),
        (0.3, -0.3, -10e3),
        (0.0, 0.0, -10e3),
        (-0.4, 0.4, 5e3),
        (0.5, 0.5, -20e3),
        (-0.2, -0.2, -20e3),
        (0.05, -1.0, 0.0),
        (-1.0, 0.05, -30e3),
    ];
    let i = ((t / 0.5) as usize).min(TABLE.len() - 1);
    let (a, b, c) = TABLE[i];
    inp(a, b, c)
}

/// Sines of both valve commands and the load.
pub fn sines(t: f64) -> PlantInputs {
    let w = 2.0 * std::f64::consts::PI;
    inp(
        0.35 * (w * 0.7 * t).sin(),
        -0.3 * (w * 0.7 * t + 0.3).sin() + 0.05 * (w * 5.0 * t).sin(),
        -15e3 + 12e3 * (w * 1.3 * t).sin(),
    )
}

/// Ramps through zero in both valves and in the load.
pub fn ramps(t: f64) -> PlantInputs {
    let r = |t0: f64, t1: f64, a: f64, b: f64| -> f64 {
        if t <= t0 {
            a
        } else if t >= t1 {
            b
        } else {
            a + (b - a) * (t - t0) / (t1 - t0)
        }
    };
    let u1 = r(0.2, 1.2, -0.3, 0.4) + r(1.6, 2.6, 0.0, -0.6);
    let u2 = r(0.2, 1.2, 0.3, -0.4) + r(1.6, 2.6, 0.0, 0.6);
    inp(u1, u2, r(0.0, 3.0, 3e3, -40e3))
}

/// A crushing load (-160 kN > Ps*A1) drives chamber 1 above supply (reverse flow into the
/// supply line through the open valve 1) while chamber 2 expands below tank pressure.
pub fn reverse(t: f64) -> PlantInputs {
    if t < 0.2 {
        inp(0.0, 0.0, -10e3)
    } else if t < 0.5 {
        inp(0.3, -0.05, -160e3)
    } else {
        inp(0.0, 0.0, -10e3)
    }
}

/// An assisting load pulls the piston in while chamber 1 drains fast and chamber 2 is fed
/// through a barely open valve: P2 runs into the cavitation floor.
pub fn cavitation(t: f64) -> PlantInputs {
    if t < 0.1 {
        inp(0.0, 0.0, -40e3)
    } else if t < 0.4 {
        inp(-0.6, 0.02, -40e3)
    } else {
        inp(0.0, 0.3, -40e3)
    }
}

/// Drives into the upper end stop, holds against it, then into the lower one.
pub fn endstop(t: f64) -> PlantInputs {
    if t < 0.8 {
        inp(0.6, -0.6, -5e3)
    } else if t < 1.0 {
        inp(0.0, 0.0, -5e3)
    } else {
        inp(-0.8, 0.8, -5e3)
    }
}
