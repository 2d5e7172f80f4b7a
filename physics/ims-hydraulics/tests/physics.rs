//! Physical checks of the plant (paper eqs (1)-(4) with the design's robustness terms).

mod common;
use common::*;
use ims_hydraulics::orifice::regularized_sqrt;
use ims_hydraulics::profiles::{by_name, PROFILES};
use ims_hydraulics::*;

const CLOSED: PlantInputs = PlantInputs {
    u_v1: 0.0,
    u_v2: 0.0,
    F_ext: 0.0,
};

#[test]
fn closed_valves_hold_a_load_step_with_the_hydraulic_stiffness() {
    // Rest at mid-stroke, then a -10 kN load step with both valves closed.
    let p = PlantParams {
        x0: 0.3,
        P2_0: 5e6,
        ..PlantParams::default()
    };
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    let df = -10e3;
    let states = run_const(&p, &mut plant, PlantInputs { F_ext: df, ..CLOSED }, 1200);
    let kh = p.hydraulic_stiffness(p.x0);

    // Static deflection after the ringing has decayed (6 s, decay time ~0.4 s).
    let end = states.last().unwrap();
    let expected = df / kh;
    let got = end.x - p.x0;
    assert!(
        (got / expected - 1.0).abs() < 5e-3,
        "deflection {got:e} vs {expected:e}"
    );
    assert!(end.v.abs() < 1e-6);

    // Oscillation frequency from the velocity's zero crossings over the first 0.5 s, sampled
    // finely: restart and step at 0.2 ms.
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    let t = tol(&p);
    let dt = 2e-4;
    let mut crossings = Vec::new();
    let mut prev = plant.state.v;
    for k in 0..2500 {
        plant.advance(&p, &PlantInputs { F_ext: df, ..CLOSED }, dt, &t).unwrap();
        let v = plant.state.v;
        if k > 0 && prev.signum() != v.signum() {
            // linear interpolation of the crossing time
            crossings.push(dt * (k as f64 + prev / (prev - v)));
        }
        prev = v;
    }
    let n = crossings.len();
    assert!(n > 20, "{n} crossings");
    let half_period = (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
    let omega = std::f64::consts::PI / half_period;
    let zeta = p.b / (2.0 * (kh * p.m).sqrt());
    let omega_d = (kh / p.m).sqrt() * (1.0 - zeta * zeta).sqrt();
    assert!(
        (omega / omega_d - 1.0).abs() < 2e-3,
        "omega {omega} vs analytic {omega_d}"
    );
    assert!(
        (200.0..300.0).contains(&omega),
        "mid-stroke natural frequency {omega} rad/s"
    );
}

#[test]
fn static_equilibrium_stays_at_rest() {
    for &f in &[-32e3, 0.0, 5e3] {
        let p = PlantParams {
            x0: 0.25,
            P2_0: 3e6,
            ..PlantParams::default()
        };
        let s0 = PlantState::at_equilibrium(&p, p.x0, p.P2_0, f).unwrap();
        // P1*A1 - P2*A2 + F = 0
        assert!((s0.P1 * p.A1 - s0.P2 * p.A2 + f).abs() < 1e-9);
        let (d, aux) = derivatives(&p, &s0, &PlantInputs { F_ext: f, ..CLOSED });
        assert!(aux.x_ddot.abs() < 1e-12 && d.dP1 == 0.0 && d.dP2 == 0.0);
        let mut plant = Plant::new(s0);
        let states = run_const(&p, &mut plant, PlantInputs { F_ext: f, ..CLOSED }, 200);
        for s in states {
            assert!((s.x - p.x0).abs() < 1e-12 && s.v.abs() < 1e-12);
            assert!((s.P1 - s0.P1).abs() < 1e-6 && (s.P2 - s0.P2).abs() < 1e-6);
        }
    }
}

#[test]
fn equilibrium_that_cannot_hold_the_load_is_refused() {
    let p = PlantParams::default();
    // An assisting +50 kN load would need P1 < 0 with P2 = 2 MPa.
    let e = PlantState::at_equilibrium(&p, 0.3, 2e6, 50e3).unwrap_err();
    assert_eq!(
        (e.name, e.value),
        ("F_ext", 50e3),
        "the load is the culprit, not the valid P2_0"
    );
    // A resisting -200 kN load would need P1 above supply (> Ps*A1 = 127 kN).
    let e = PlantState::at_equilibrium(&p, 0.3, 2e6, -200e3).unwrap_err();
    assert_eq!((e.name, e.value), ("F_ext", -200e3));
    assert!(e.rule.contains("exceeds Ps"));
}

#[test]
fn a_start_pressure_above_supply_is_refused() {
    let p = PlantParams {
        P2_0: 25e6,
        ..PlantParams::default()
    };
    let e = p.validate().unwrap_err();
    assert_eq!((e.name, e.value), ("P2_0", 25e6));
}

#[test]
fn pressures_stay_above_the_floor_in_every_profile() {
    for prof in PROFILES {
        for tau in [0.0, 0.01] {
            let (p, run) = run_profile(&prof, tau);
            for (t, _, s, _) in &run {
                assert!(
                    s.P1 >= p.p_min - 1e-6 && s.P2 >= p.p_min - 1e-6,
                    "{} t={t}: {s:?}",
                    prof.name
                );
                assert!(s.is_finite());
            }
        }
    }
}

#[test]
fn pressures_stay_below_supply_when_the_load_is_within_capacity() {
    // Profiles with smooth commands or stop contacts and loads well below Ps*A2: the
    // chambers may touch supply pressure but not exceed it by more than a small margin.
    for name in ["case1", "ramps", "endstop", "cavitation"] {
        let (p, run) = run_profile(&by_name(name).unwrap(), 0.0);
        let pmax = run.iter().map(|r| r.2.P1.max(r.2.P2)).fold(0.0, f64::max);
        assert!(pmax <= p.Ps + 1e6, "{name}: max pressure {pmax}");
    }
}

#[test]
fn crushing_load_drives_reverse_flow_into_supply() {
    let (p, run) = run_profile(&by_name("reverse").unwrap(), 0.0);
    // While valve 1 is open to supply (u_v1 > 0) and the -160 kN load pushes, P1 exceeds Ps
    // and the flow into chamber 1 is negative (oil returns to the supply line).
    let during: Vec<_> = run.iter().filter(|r| r.0 > 0.3 && r.0 <= 0.5).collect();
    assert!(during.iter().all(|r| r.1.u_v1 > 0.0));
    assert!(during.iter().all(|r| r.2.P1 > p.Ps && r.3.Q1 < 0.0));
    assert!(during.iter().all(|r| r.2.v < 0.0));
    // Chamber 2 expands faster than the tank can refill it: it sits on the cavitation floor.
    let p2min = during.iter().map(|r| r.2.P2).fold(f64::INFINITY, f64::min);
    assert!(p2min >= p.p_min - 1e-6 && p2min < p.p_min + p.p_band, "P2 min {p2min}");
}

#[test]
fn assisting_load_runs_the_fed_chamber_into_the_cavitation_floor() {
    let (p, run) = run_profile(&by_name("cavitation").unwrap(), 0.0);
    let p2min = run.iter().map(|r| r.2.P2).fold(f64::INFINITY, f64::min);
    assert!(
        p2min >= p.p_min - 1e-6 && p2min < p.p_min + 0.1 * p.p_band,
        "P2 min {p2min}"
    );
}

#[test]
fn end_stops_hold() {
    let (p, run) = run_profile(&by_name("endstop").unwrap(), 0.0);
    let xmax = run.iter().map(|r| r.2.x).fold(f64::NEG_INFINITY, f64::max);
    let xmin = run.iter().map(|r| r.2.x).fold(f64::INFINITY, f64::min);
    assert!(xmax > p.x_max && xmax < p.x_max + 5e-4, "x max {xmax}");
    assert!(xmin < 0.0 && xmin > -5e-4, "x min {xmin}");
    // Pressed against the upper stop with valve 1 open: at rest, the stop spring carries
    // the net hydraulic force.
    let r = run.iter().find(|r| (r.0 - 0.75).abs() < 1e-9).unwrap();
    assert!(r.2.v.abs() < 1e-6, "v at the stop {}", r.2.v);
    let f_h = r.2.P1 * p.A1 - r.2.P2 * p.A2 + r.1.F_ext - p.b * r.2.v;
    let pen = r.2.x - p.x_max;
    assert!(
        (pen * p.k_stop / f_h - 1.0).abs() < 1e-3,
        "penetration {pen} vs force {f_h}"
    );
}

#[test]
fn valve_commands_move_the_piston_in_the_expected_direction() {
    let p = PlantParams {
        x0: 0.3,
        ..PlantParams::default()
    };
    for (u1, u2, sign) in [(0.3, -0.3, 1.0), (-0.3, 0.3, -1.0)] {
        for f in [0.0, -10e3] {
            let mut plant = Plant::new(PlantState::initial(&p, f).unwrap());
            let s = run_const(
                &p,
                &mut plant,
                PlantInputs {
                    u_v1: u1,
                    u_v2: u2,
                    F_ext: f,
                },
                40,
            );
            let last = s.last().unwrap();
            assert!(sign * (last.x - p.x0) > 0.01, "u=({u1},{u2}) F={f}: x {}", last.x);
            assert!(sign * last.v > 0.05);
        }
    }
}

#[test]
fn spool_lag_is_first_order() {
    let p = PlantParams {
        tau_spool: 0.01,
        x0: 0.3,
        ..PlantParams::default()
    };
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    let s = run_const(
        &p,
        &mut plant,
        PlantInputs {
            u_v1: 0.5,
            u_v2: -2.0,
            F_ext: 0.0,
        },
        1,
    );
    let e = 1.0 - (-0.005f64 / 0.01).exp();
    assert!((s[0].s1 - 0.5 * e).abs() < 1e-10, "s1 {}", s[0].s1);
    // the command -2 saturates to -1
    assert!((s[0].s2 + e).abs() < 1e-10, "s2 {}", s[0].s2);
}

#[test]
fn orifice_law_is_regularized_and_signed() {
    let pcr = 1e5;
    assert!((regularized_sqrt(1e7, pcr) / 1e7f64.sqrt() - 1.0).abs() < 1e-4);
    assert_eq!(regularized_sqrt(-3e6, pcr), -regularized_sqrt(3e6, pcr));
    assert_eq!(regularized_sqrt(0.0, pcr), 0.0);
    // slope at zero is 1/sqrt(p_cr), finite
    let d = 1.0;
    assert!((regularized_sqrt(d, pcr) / d * pcr.sqrt() - 1.0).abs() < 1e-9);
}

#[test]
fn coulomb_friction_leakage_and_overlap_enter_as_stated() {
    let base = PlantParams::default();
    let state = PlantState {
        v: 0.2,
        ..PlantState::initial(&base, 0.0).unwrap()
    };
    let u = PlantInputs {
        u_v1: 0.3,
        u_v2: -0.3,
        F_ext: 0.0,
    };
    let (d0, aux0) = derivatives(&base, &state, &u);

    // Friction: the acceleration drops by F_c*tanh(v/v_c)/m, opposing the motion.
    let fr = PlantParams { F_c: 500.0, ..base };
    let (d, _) = derivatives(&fr, &state, &u);
    let expected = -500.0 * (0.2_f64 / fr.v_c).tanh() / fr.m;
    assert!(
        (d.dv - d0.dv - expected).abs() < 1e-9 * expected.abs(),
        "{} vs {expected}",
        d.dv - d0.dv
    );

    // Leakage: C_leak*(P1 - P2) leaves chamber 1 and enters chamber 2.
    let lk = PlantParams { C_leak: 1e-12, ..base };
    let (d, _) = derivatives(&lk, &state, &u);
    let q = 1e-12 * (state.P1 - state.P2);
    let (v1, v2) = ims_hydraulics::equations::volumes(&base, state.x);
    assert!((d.dP1 - (d0.dP1 - base.beta_e / v1 * q)).abs() < 1e-6 * d0.dP1.abs().max(1.0));
    assert!((d.dP2 - (d0.dP2 + base.beta_e / v2 * q)).abs() < 1e-6 * d0.dP2.abs().max(1.0));

    // Overlap: no flow inside the band; the full stroke still gives the rated flow.
    let ov = PlantParams { overlap: 0.05, ..base };
    let (_, aux) = derivatives(
        &ov,
        &state,
        &PlantInputs {
            u_v1: 0.049,
            u_v2: -0.049,
            F_ext: 0.0,
        },
    );
    assert_eq!((aux.Q1, aux.Q2), (0.0, 0.0));
    let full = PlantInputs {
        u_v1: 1.0,
        u_v2: -1.0,
        F_ext: 0.0,
    };
    let (_, a_ov) = derivatives(&ov, &state, &full);
    let (_, a_0) = derivatives(&base, &state, &full);
    assert_eq!((a_ov.Q1, a_ov.Q2), (a_0.Q1, a_0.Q2));
    let (_, half) = derivatives(
        &ov,
        &state,
        &PlantInputs {
            u_v1: 0.525,
            u_v2: 0.0,
            F_ext: 0.0,
        },
    );
    let (_, lin) = derivatives(
        &base,
        &state,
        &PlantInputs {
            u_v1: 0.5,
            u_v2: 0.0,
            F_ext: 0.0,
        },
    );
    assert!(
        (half.Q1 - lin.Q1).abs() < 1e-12 * lin.Q1.abs(),
        "{} vs {}",
        half.Q1,
        lin.Q1
    );
    assert!(aux0.Q1.is_finite());
}
