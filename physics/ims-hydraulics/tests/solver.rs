//! Integrator behaviour: accuracy and order against analytic solutions, error handling,
//! serialization and replay.

mod common;
use common::*;
use ims_hydraulics::integrator::{integrate, Limits, ORDER};
use ims_hydraulics::profiles::{by_name, COMM_STEP};
use ims_hydraulics::*;

/// Damped oscillator y'' + 2*z*w*y' + w^2*y = 0 as a first-order system, and its exact solution.
fn osc(y: &[f64; 2]) -> [f64; 2] {
    let (w, z) = (300.0, 0.05);
    [y[1], -2.0 * z * w * y[1] - w * w * y[0]]
}
fn osc_exact(t: f64) -> [f64; 2] {
    let (w, z) = (300.0f64, 0.05f64);
    let wd = w * (1.0 - z * z).sqrt();
    let e = (-z * w * t).exp();
    // y(0) = 1, y'(0) = 0
    let y = e * ((wd * t).cos() + z * w / wd * (wd * t).sin());
    let dy = -e * (w * w / wd) * (wd * t).sin();
    [y, dy]
}

#[test]
fn single_step_local_error_has_order_six() {
    // One step of size h (tolerance huge so it is accepted): local error ~ C*h^(p+1).
    let err = |h: f64| {
        let mut y = [1.0, 0.0];
        let mut hn = h;
        integrate(osc, &mut y, h, &mut hn, 1e10, &[1e10; 2], &Limits::default()).unwrap();
        let ex = osc_exact(h);
        (y[0] - ex[0]).abs()
    };
    let (e1, e2) = (err(2e-3), err(1e-3));
    let order = (e1 / e2).log2();
    assert!(
        (order - f64::from(ORDER + 1)).abs() < 0.3,
        "observed local order {order}"
    );
}

#[test]
fn adaptive_solution_meets_the_tolerance_on_an_oscillator() {
    for (tol, bound) in [(1e-8, 1e-6), (1e-11, 1e-9)] {
        let mut y = [1.0, 0.0];
        let mut hn = 0.0;
        let mut worst: f64 = 0.0;
        for k in 1..=100 {
            integrate(
                osc,
                &mut y,
                COMM_STEP,
                &mut hn,
                tol,
                &[tol, tol * 300.0],
                &Limits::default(),
            )
            .unwrap();
            let ex = osc_exact(k as f64 * COMM_STEP);
            worst = worst.max((y[0] - ex[0]).abs());
        }
        assert!(worst < bound, "tol {tol}: error {worst:e}");
    }
}

#[test]
fn global_error_shrinks_with_the_tolerance_on_the_plant() {
    // Self-convergence on the Case-1 profile up to the load step ringing (2.3 s).
    let prof = by_name("case1").unwrap();
    let run = |tol: f64| {
        let p = PlantParams {
            x0: prof.x0,
            ..PlantParams::default()
        };
        let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
        let t = Tolerance::scaled(tol, &p);
        for k in 0..460 {
            plant
                .advance(&p, &(prof.inputs)(k as f64 * COMM_STEP), COMM_STEP, &t)
                .unwrap();
        }
        plant.state
    };
    let (a, b, r) = (run(1e-8), run(1e-10), run(1e-13));
    let ea = (a.P2 - r.P2).abs();
    let eb = (b.P2 - r.P2).abs();
    assert!(eb < ea / 10.0, "P2 errors {ea:e} (1e-8) vs {eb:e} (1e-10)");
}

#[test]
fn bad_inputs_are_rejected_and_leave_the_plant_unchanged() {
    let p = PlantParams::default();
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    run_const(
        &p,
        &mut plant,
        PlantInputs {
            u_v1: 0.2,
            u_v2: -0.2,
            F_ext: -1e3,
        },
        3,
    );
    let before = plant;
    let t = tol(&p);
    let good = PlantInputs {
        u_v1: 0.2,
        u_v2: -0.2,
        F_ext: -1e3,
    };
    for bad in [
        PlantInputs { u_v1: f64::NAN, ..good },
        PlantInputs {
            u_v2: f64::INFINITY,
            ..good
        },
        PlantInputs {
            F_ext: f64::NEG_INFINITY,
            ..good
        },
    ] {
        assert_eq!(plant.advance(&p, &bad, COMM_STEP, &t), Err(SolverError::NonFiniteInput));
        assert_eq!(plant, before);
    }
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plant.advance(&p, &good, h, &t),
            Err(SolverError::BadStepSize(_))
        ));
        assert_eq!(plant, before);
    }
}

#[test]
fn solver_failure_leaves_the_plant_unchanged() {
    let p = PlantParams::default();
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    let before = plant;
    let u = PlantInputs {
        u_v1: 1.0,
        u_v2: -1.0,
        F_ext: 0.0,
    };
    let lim = Limits {
        max_steps: 2,
        ..Limits::default()
    };
    let r = plant.advance_with_limits(&p, &u, 0.05, &tol(&p), &lim);
    assert!(matches!(r, Err(SolverError::TooManySteps { .. })), "{r:?}");
    assert_eq!(plant, before);
    let lim = Limits {
        min_step_ratio: 0.5,
        ..Limits::default()
    };
    let r = plant.advance_with_limits(&p, &u, 0.05, &tol(&p), &lim);
    assert!(matches!(r, Err(SolverError::StepSizeUnderflow { .. })), "{r:?}");
    assert_eq!(plant, before);
}

#[test]
fn statistics_are_counted_per_call_and_cumulatively() {
    let p = PlantParams::default();
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    let u = PlantInputs {
        u_v1: 0.3,
        u_v2: -0.3,
        F_ext: 0.0,
    };
    let (mut acc, mut rej, mut ev) = (0u64, 0u64, 0u64);
    for k in 0..10 {
        let s = plant.advance(&p, &u, COMM_STEP, &tol(&p)).unwrap();
        assert!(s.accepted >= 1);
        // FSAL: 6 evaluations per attempted step, one at the start of each call (new inputs),
        // and one for the initial step-size guess on the very first call only.
        let first = u32::from(k == 0);
        assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected) + 1 + first);
        acc += u64::from(s.accepted);
        rej += u64::from(s.rejected);
        ev += u64::from(s.rhs_evals);
    }
    assert_eq!(
        plant.totals,
        SolverTotals {
            accepted: acc,
            rejected: rej,
            rhs_evals: ev
        }
    );
}

fn bits(p: &Plant) -> Vec<u64> {
    let mut v: Vec<u64> = p.state.to_array().iter().map(|c| c.to_bits()).collect();
    v.push(p.h_next.to_bits());
    v.extend([p.totals.accepted, p.totals.rejected, p.totals.rhs_evals]);
    v
}

#[test]
fn serde_round_trip_is_bit_identical() {
    let (p, _) = run_profile(&by_name("sines").unwrap(), 0.01);
    let mut plant = Plant::new(PlantState::initial(&p, -15e3).unwrap());
    run_const(
        &p,
        &mut plant,
        PlantInputs {
            u_v1: 0.31,
            u_v2: -0.17,
            F_ext: -12345.678,
        },
        37,
    );
    let json = serde_json::to_string(&plant).unwrap();
    let back: Plant = serde_json::from_str(&json).unwrap();
    assert_eq!(bits(&back), bits(&plant));
    let pj = serde_json::to_string(&p).unwrap();
    let pb: PlantParams = serde_json::from_str(&pj).unwrap();
    assert_eq!(pb, p);
}

#[test]
fn replay_from_a_copied_state_is_bit_identical() {
    let prof = by_name("steps").unwrap();
    let p = PlantParams {
        x0: prof.x0,
        tau_spool: 0.005,
        ..PlantParams::default()
    };
    let t = tol(&p);
    let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
    for k in 0..150 {
        plant
            .advance(&p, &(prof.inputs)(k as f64 * COMM_STEP), COMM_STEP, &t)
            .unwrap();
    }
    let saved: Plant = serde_json::from_str(&serde_json::to_string(&plant).unwrap()).unwrap();
    let copy = plant;
    let go = |mut pl: Plant| {
        for k in 150..500 {
            pl.advance(&p, &(prof.inputs)(k as f64 * COMM_STEP), COMM_STEP, &t)
                .unwrap();
        }
        pl
    };
    let a = go(plant);
    assert_eq!(bits(&go(copy)), bits(&a));
    assert_eq!(bits(&go(saved)), bits(&a));
}
