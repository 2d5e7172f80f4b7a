//! Projection (19), valve inversion (36) against the plant's orifice law, API contracts.

use ims_control::projection::project;
use ims_control::valve;
use ims_control::{update, ControllerParams, ControllerState, Fault, Measurements, Mode, Structure, VelocitySource};
use ims_hydraulics::orifice::valve_flow_in;
use ims_hydraulics::PlantParams;
use nalgebra::SVector;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]
    /// Whatever tau and Gamma, every estimate stays within [theta_min, theta_max].
    #[test]
    fn projection_keeps_estimates_in_bounds(
        lo in prop::array::uniform6(-1e6..1e6f64),
        width in prop::array::uniform6(0.0..1e6f64),
        frac in prop::array::uniform6(0.0..=1.0f64),
        tau in prop::array::uniform6(prop_oneof![-1e12..1e12f64, Just(f64::INFINITY), Just(f64::NAN), Just(-f64::INFINITY)]),
        gamma in prop::array::uniform6(prop_oneof![0.0..1e9f64, Just(0.0)]),
        steps in 1usize..50,
    ) {
        let lo = SVector::<f64, 6>::from(lo);
        let hi = lo + SVector::<f64, 6>::from(width);
        let mut th = lo + SVector::<f64, 6>::from(width).component_mul(&SVector::<f64, 6>::from(frac));
        let (tau, gamma) = (SVector::<f64, 6>::from(tau), SVector::<f64, 6>::from(gamma));
        for _ in 0..steps {
            th = project(&th, &gamma, &tau, 5e-3, &lo, &hi);
            for i in 0..6 {
                prop_assert!(th[i] >= lo[i] && th[i] <= hi[i], "component {} = {} outside [{}, {}]", i, th[i], lo[i], hi[i]);
            }
        }
    }

    /// Inside the bounds the projection is the plain Euler step of Gamma*tau.
    #[test]
    fn projection_is_euler_inside(th0 in -1.0..1.0f64, tau in -10.0..10.0f64, g in 0.0..1.0f64) {
        let b = SVector::<f64, 1>::from([10.0]);
        let out = project(&SVector::from([th0]), &SVector::from([g]), &SVector::from([tau]), 5e-3, &(-b), &b);
        prop_assert!((out[0] - (th0 + 5e-3 * g * tau)).abs() < 1e-15);
    }

    /// The inversion reproduces the requested flow through the plant's regularized orifice law.
    #[test]
    fn valve_inversion_matches_plant_orifice(p in 0.35e6..19.9e6f64, frac in -1.0..1.0f64) {
        let pp = PlantParams::default();
        let c = ControllerParams::default();
        // A flow the valve can deliver at this pressure (fraction of full opening).
        let dp_in = (c.Ps - p).max(c.dP_min);
        let dp_out = (p - c.Pt).max(c.dP_min);
        let q = if frac > 0.0 { frac * c.kv1 * dp_in.sqrt() } else { frac * c.kv1 * dp_out.sqrt() };
        let u1 = valve::u_v1(q, p, c.Ps, c.Pt, c.kv1, c.dP_min);
        prop_assert!((-1.0..=1.0).contains(&u1));
        let q_plant = valve_flow_in(pp.kv1, u1, p, pp.Ps, pp.Pt, pp.p_cr);
        let dp = if q > 0.0 { c.Ps - p } else { p - c.Pt };
        // The plant's (dP^2 + p_cr^2)^(1/4) differs from sqrt(dP) by (1 + (p_cr/dP)^2)^(-1/4).
        let reg = (1.0 + (pp.p_cr / dp).powi(2)).powf(-0.25);
        if dp >= c.dP_min {
            prop_assert!((q_plant - q * reg).abs() <= 1e-12 * q.abs().max(1e-9), "q={} plant={} reg={}", q, q_plant, reg);
        }
        prop_assert!(q_plant * q >= 0.0);
        // Valve 2: the request is the flow OUT of chamber 2, the plant reports the flow in.
        // A deliverable outflow (frac > 0, to tank) or inflow (frac < 0, from supply).
        let q2 = if frac > 0.0 { frac * c.kv2 * dp_out.sqrt() } else { frac * c.kv2 * dp_in.sqrt() };
        let u2 = valve::u_v2(q2, p, c.Ps, c.Pt, c.kv2, c.dP_min);
        prop_assert!((-1.0..=1.0).contains(&u2));
        let q2_in = valve_flow_in(pp.kv2, u2, p, pp.Ps, pp.Pt, pp.p_cr);
        prop_assert!(q2_in * q2 <= 0.0);
        if dp_out.min(dp_in) > 2e6 {
            prop_assert!((-q2_in - q2).abs() <= 0.003 * q2.abs() + 1e-15, "q2={} -q2_in={}", q2, -q2_in);
        }
    }

    /// Any finite measurements: finite outputs, commands within [-1, 1], no fault.
    #[test]
    fn update_never_returns_nan(
        x in -1.0..2.0f64, v in -20.0..20.0f64, p1 in -1e7..1e8f64, p2 in -1e7..1e8f64, xd in -5.0..5.0f64,
        xd0 in -5.0..5.0f64, mode in 0usize..4, structure in 0usize..3, estimated in any::<bool>(),
    ) {
        let base = match structure {
            0 => ControllerParams::printed(),
            1 => ControllerParams { structure: Structure::DelayRobust, ..ControllerParams::default() },
            _ => ControllerParams::default(),
        };
        let velocity_source = if estimated { VelocitySource::Estimated } else { VelocitySource::Input };
        let c = ControllerParams { velocity_source, meas_delay: 2, ..base.with_mode([Mode::C1, Mode::C2, Mode::C3, Mode::Baseline][mode]) };
        let m0 = Measurements { x, x_dot: v, p1, p2, x_d: xd0 };
        let mut s = ControllerState::new(&c, &m0);
        for k in 0..5 {
            let m = Measurements { x_d: if k % 2 == 0 { xd } else { xd0 }, ..m0 };
            let (ns, o) = update(&c, &s, &m);
            for val in [o.u_v1, o.u_v2, o.x_r, o.x_r_dot, o.x_r_ddot, o.f_hat, o.z1, o.z2, o.z3, o.p2_d] {
                prop_assert!(val.is_finite());
            }
            prop_assert!(o.u_v1.abs() <= 1.0 && o.u_v2.abs() <= 1.0);
            prop_assert!(o.fault.is_none());
            s = ns;
        }
    }
}

#[test]
fn valve_inversion_floors_the_pressure_drop_and_saturates() {
    let c = ControllerParams::default();
    // Chamber at supply: dP floored at dP_min, no division by zero.
    let u = valve::u_v1(1e-4, c.Ps, c.Ps, c.Pt, c.kv1, c.dP_min);
    assert!((u - 1e-4 / (c.kv1 * c.dP_min.sqrt())).abs() < 1e-12);
    assert_eq!(valve::u_v1(1.0, 10e6, c.Ps, c.Pt, c.kv1, c.dP_min), 1.0);
    assert_eq!(valve::u_v1(-1.0, 10e6, c.Ps, c.Pt, c.kv1, c.dP_min), -1.0);
    // Flow out of chamber 2 opens it to tank (u < 0), flow into it to supply (u > 0).
    assert!(valve::u_v2(1e-4, 5e6, c.Ps, c.Pt, c.kv2, c.dP_min) < 0.0);
    assert!(valve::u_v2(-1e-4, 5e6, c.Ps, c.Pt, c.kv2, c.dP_min) > 0.0);
    assert_eq!(valve::u_v1(f64::NAN, 5e6, c.Ps, c.Pt, c.kv1, c.dP_min), 0.0);
}

#[test]
fn defaults_validate_and_each_rule_names_its_parameter() {
    assert_eq!(ControllerParams::default().validate(), Ok(()));
    assert_eq!(ControllerParams::printed().validate(), Ok(()));
    assert_eq!(ControllerParams::default().structure, Structure::Flow);
    let d = ControllerParams::default;
    let cases: Vec<(ControllerParams, &str, Option<usize>)> = vec![
        (ControllerParams { T_s: 0.0, ..d() }, "T_s", None),
        (ControllerParams { T_s: f64::NAN, ..d() }, "T_s", None),
        (ControllerParams { v_min: 0.0, ..d() }, "v_min", None),
        (ControllerParams { v_max: 0.0, ..d() }, "v_max", None),
        (ControllerParams { a_min: 0.1, ..d() }, "a_min", None),
        (ControllerParams { a_max: -0.1, ..d() }, "a_max", None),
        (
            ControllerParams {
                A2: ControllerParams::default().A1,
                ..d()
            },
            "A2",
            None,
        ),
        (ControllerParams { Ps: 0.2e6, ..d() }, "Ps", None),
        (
            ControllerParams {
                kv1: f64::INFINITY,
                ..d()
            },
            "kv1",
            None,
        ),
        (ControllerParams { kv2: -1.0, ..d() }, "kv2", None),
        (ControllerParams { P_eps: 25e6, ..d() }, "P_eps", None),
        (
            {
                let mut p = d();
                p.arc.k2 = -1.0;
                p
            },
            "k2",
            None,
        ),
        (ControllerParams { ff_guard: 1.0, ..d() }, "ff_guard", None),
        (
            {
                let mut p = d();
                p.theta_max[2] = p.theta_min[2] - 1.0;
                p
            },
            "theta_max",
            Some(2),
        ),
        (
            {
                let mut p = d();
                p.theta_hat_0[3] = 2e9;
                p
            },
            "theta_hat_0",
            Some(3),
        ),
        (
            {
                let mut p = d();
                p.theta_min[0] = 0.0;
                p
            },
            "theta_min",
            Some(0),
        ),
        (
            {
                let mut p = d();
                p.arc.gamma[4] = -1.0;
                p
            },
            "gamma",
            Some(4),
        ),
        (
            {
                let mut p = d();
                p.arc.theta_p_hat_0[0] = 0.1e9;
                p
            },
            "theta_p_hat_0",
            Some(0),
        ),
    ];
    for (p, name, index) in cases {
        let e = p.validate().expect_err(name);
        assert_eq!((e.name, e.index), (name, index), "{e}");
    }
}

fn some_meas() -> Measurements {
    Measurements {
        x: 0.2,
        x_dot: 0.05,
        p1: 4e6,
        p2: 2e6,
        x_d: 0.25,
    }
}

#[test]
fn update_is_pure_and_deterministic() {
    let c = ControllerParams::default();
    let s0 = ControllerState::new(&c, &some_meas());
    let copy = s0;
    let a = update(
        &c,
        &s0,
        &Measurements {
            x_d: 0.3,
            ..some_meas()
        },
    );
    let b = update(
        &c,
        &s0,
        &Measurements {
            x_d: 0.3,
            ..some_meas()
        },
    );
    assert_eq!(a, b);
    assert_eq!(s0, copy);
    assert_ne!(a.0, s0, "the returned state advances");
    assert_eq!(a.0.samples(), 1);
}

#[test]
fn non_finite_input_or_state_gives_safe_output_and_keeps_state() {
    let c = ControllerParams::default();
    let s0 = ControllerState::new(&c, &some_meas());
    for bad in [
        Measurements {
            p1: f64::NAN,
            ..some_meas()
        },
        Measurements {
            x_d: f64::INFINITY,
            ..some_meas()
        },
        Measurements {
            x_dot: f64::NEG_INFINITY,
            ..some_meas()
        },
    ] {
        let (s, o) = update(&c, &s0, &bad);
        assert_eq!(s, s0);
        assert_eq!((o.u_v1, o.u_v2), (0.0, 0.0));
        assert_eq!(o.fault.map(|f| f.code()), Some(1));
        assert!(
            matches!(o.fault, Some(Fault::NonFiniteInput(m)) if m.x == bad.x && m.x_d.is_finite() == bad.x_d.is_finite())
        );
        assert!(o.f_hat.is_finite() && o.x_r.is_finite());
    }
    let mut corrupt = s0;
    corrupt.common.obs.d = f64::NAN;
    let (s, o) = update(&c, &corrupt, &some_meas());
    assert_eq!(o.fault, Some(Fault::NonFiniteInternal));
    assert_eq!((o.u_v1, o.u_v2), (0.0, 0.0));
    assert!(s.common.obs.d.is_nan(), "state returned unchanged");
    assert_eq!(
        s.check(&c),
        Err("the planner or observer state holds a non-finite value")
    );
    assert!(o.theta_hat.iter().all(|v| v.is_finite()));
}

#[test]
fn state_round_trips_through_serde() {
    let c = ControllerParams::default();
    let mut s = ControllerState::new(&c, &some_meas());
    for k in 0..20 {
        s = update(
            &c,
            &s,
            &Measurements {
                x_d: 0.25 + 0.001 * k as f64,
                ..some_meas()
            },
        )
        .0;
    }
    let j = serde_json::to_string(&s).unwrap();
    let back: ControllerState = serde_json::from_str(&j).unwrap();
    assert_eq!(back, s);
    assert_eq!(update(&c, &back, &some_meas()), update(&c, &s, &some_meas()));
}

#[test]
fn first_sample_creates_no_fake_jump() {
    let c = ControllerParams::default();
    let m = Measurements {
        x: 0.3,
        x_dot: 0.0,
        p1: 3e6,
        p2: 2e6,
        x_d: 0.3,
    };
    let s = ControllerState::new(&c, &m);
    let (_, o) = update(&c, &s, &m);
    assert_eq!((o.x_r, o.x_r_dot, o.x_r_ddot), (0.3, 0.0, 0.0));
}

#[test]
fn c2_does_not_adapt() {
    let c = ControllerParams::default().with_mode(Mode::C2);
    let mut s = ControllerState::new(&c, &some_meas());
    for _ in 0..50 {
        s = update(
            &c,
            &s,
            &Measurements {
                x_dot: -0.3,
                ..some_meas()
            },
        )
        .0;
    }
    let (theta_hat, theta_p_hat) = s.estimates(&c);
    assert_eq!(theta_hat, <[f64; 6]>::from(c.theta_hat_0));
    assert_eq!(theta_p_hat, <[f64; 2]>::from(c.arc.theta_p_hat_0));
    let c1 = c.with_mode(Mode::C1);
    let mut s1 = ControllerState::new(&c1, &some_meas());
    for _ in 0..50 {
        s1 = update(
            &c1,
            &s1,
            &Measurements {
                x_dot: -0.3,
                ..some_meas()
            },
        )
        .0;
    }
    assert!(s1.estimates(&c1).0[2] < c1.theta_hat_0[2], "C1 adapts the load");
}

/// With `velocity_source = Estimated` the x_dot input changes nothing, in every structure and mode.
#[test]
fn estimated_velocity_ignores_the_x_dot_input() {
    for structure in [Structure::Flow, Structure::DelayRobust, Structure::Printed] {
        for mode in [Mode::C1, Mode::C2, Mode::C3, Mode::Baseline] {
            let c = ControllerParams {
                structure,
                mode,
                velocity_source: VelocitySource::Estimated,
                ..ControllerParams::default()
            };
            let m = |k: usize, v: f64| Measurements {
                x: 0.1 + 1e-4 * k as f64,
                x_dot: v,
                p1: 6e6,
                p2: 3e6,
                x_d: 0.1 + 2e-4 * k as f64,
            };
            let (mut a, mut b) = (
                ControllerState::new(&c, &m(0, 0.0)),
                ControllerState::new(&c, &m(0, 7.0)),
            );
            for k in 0..20 {
                let (na, oa) = update(&c, &a, &m(k, 0.0));
                let (nb, ob) = update(&c, &b, &m(k, -3.0 + k as f64));
                assert_eq!(oa, ob, "{structure:?} {mode:?} sample {k}");
                (a, b) = (na, nb);
            }
        }
    }
}

/// The observer finds a constant load from the measured pressure force within tens of milliseconds.
#[test]
fn observer_estimates_a_load_step_from_the_pressure_force() {
    use ims_control::observer::Observer;
    for source in [VelocitySource::Input, VelocitySource::Estimated] {
        let p = ControllerParams {
            velocity_source: source,
            ..ControllerParams::default()
        };
        // A mass at rest held by the hydraulic force against F = -32 kN: F_L = 32 kN, x and v constant.
        let mut o = Observer::new(&p, 0.1, 0.0, 0.0);
        let mut k_in = None;
        for k in 0..100 {
            o = o.step(&p, 0.1, 0.0, 32e3);
            if k_in.is_none() && (o.f_hat(&p) + 32e3).abs() <= 0.05 * 32e3 {
                k_in = Some(k);
            }
        }
        let k_in = k_in.expect("the estimate never enters the 5 % band");
        assert!(k_in <= 20, "{source:?}: {k_in} samples (0.1 s)");
        assert!((o.f_hat(&p) + 32e3).abs() < 1.0, "{source:?}: {}", o.f_hat(&p));
    }
}
