//! Closed-loop checks of the paper's claims (docs/cases.md) with the plant of
//! `ims-hydraulics` in process, the case references of `ims-cases`, T_s = 5 ms, under a
//! Gauss-Seidel and a Jacobi (one sample of delay) master. Figures are printed (`--nocapture`).

mod common;
use common::{simulate, Master, Run};
use ims_cases::Case;
use ims_control::{ControllerParams, Mode};
use ims_hydraulics::PlantParams;

const MASTERS: [Master; 2] = [Master::GaussSeidel, Master::Jacobi];
const LOAD: f64 = -32.0e3;

/// (time the estimate enters the 5 % band after the 2 s load step, worst relative error after that).
fn load_estimate(r: &Run) -> (Option<f64>, f64) {
    let enter = r
        .samples
        .iter()
        .find(|s| s.t >= 2.0 - 1e-9 && (s.out.f_hat - LOAD).abs() <= 0.05 * LOAD.abs());
    let Some(e) = enter else { return (None, f64::INFINITY) };
    let worst = r
        .window(e.t, 99.0)
        .map(|s| (s.out.f_hat - LOAD).abs() / LOAD.abs())
        .fold(0.0, f64::max);
    (Some(e.t - 2.0), worst)
}

fn check_load_estimate(label: &str, cp: &ControllerParams, master: Master) {
    let r = simulate(Case::One, &cp.with_mode(Mode::C1), master);
    assert_eq!(r.faults, 0);
    let (enter, worst) = load_estimate(&r);
    eprintln!(
        "{label} {master:?} case 1 C1: F_hat in 5% band {enter:?} s after the step, worst error afterwards {:.2}%",
        100.0 * worst
    );
    let enter = enter.expect("F_hat never enters the 5 % band");
    assert!(
        enter <= 1.5,
        "{label} {master:?}: F_hat enters the 5 % band {enter} s after the step"
    );
    assert!(
        worst <= 0.10,
        "{label} {master:?}: F_hat leaves the 10 % band ({:.1} %)",
        100.0 * worst
    );
}

#[test]
fn case1_load_estimate_converges_default_structure() {
    for m in MASTERS {
        check_load_estimate("default", &ControllerParams::default(), m);
    }
}

#[test]
fn case1_load_estimate_converges_printed_structure_gauss_seidel() {
    check_load_estimate("printed", &ControllerParams::printed(), Master::GaussSeidel);
}

#[test]
fn case1_adaptation_halves_the_tracking_error() {
    for master in MASTERS {
        let cp = ControllerParams::default();
        let c1 = simulate(Case::One, &cp.with_mode(Mode::C1), master);
        let c2 = simulate(Case::One, &cp.with_mode(Mode::C2), master);
        let (e1, e2) = (c1.rms(2.0, 7.0, |s| s.out.z1), c2.rms(2.0, 7.0, |s| s.out.z1));
        let (m1, m2) = (c1.max_abs(2.0, 7.0, |s| s.out.z1), c2.max_abs(2.0, 7.0, |s| s.out.z1));
        eprintln!(
            "{master:?} case 1 RMS z1 [2,7] s: C1 {:.3} mm, C2 {:.3} mm (ratio {:.1}); max |z1|: C1 {:.2} mm, C2 {:.2} mm",
            1e3 * e1, 1e3 * e2, e2 / e1, 1e3 * m1, 1e3 * m2
        );
        assert!(e2 >= 2.0 * e1, "{master:?}: RMS C1 {e1}, C2 {e2}");
        // C2 does not adapt: its load estimate stays at the initial 0 N.
        assert!(c2.samples.iter().all(|s| s.out.f_hat == 0.0));
        assert!(c2
            .samples
            .iter()
            .all(|s| s.out.theta_hat == c1.samples[0].out.theta_hat || s.t < 0.0));
        // Both must stay well-behaved (no end-stop hits, final error small for C1).
        let last = c1.samples.last().unwrap();
        assert!(
            (last.x - last.x_d).abs() < 1e-4,
            "{master:?}: C1 final error {}",
            last.x - last.x_d
        );
    }
}

const JUMPS: [f64; 4] = [1.8, 3.2, 4.6, 6.0];

#[test]
fn case2_planner_respects_constraints_and_smooths_pressures() {
    for master in MASTERS {
        let cp = ControllerParams::default();
        let c1 = simulate(Case::Two, &cp.with_mode(Mode::C1), master);
        let c3 = simulate(Case::Two, &cp.with_mode(Mode::C3), master);
        assert_eq!(c1.faults + c3.faults, 0);
        for s in &c1.samples {
            assert!(
                s.out.x_r_dot.abs() <= 0.5 + 1e-9,
                "{master:?} t={}: xr_dot {}",
                s.t,
                s.out.x_r_dot
            );
            assert!(
                s.out.x_r_ddot.abs() <= 1.0 + 1e-9,
                "{master:?} t={}: xr_ddot {}",
                s.t,
                s.out.x_r_ddot
            );
        }
        for t in JUMPS {
            for (name, f) in [
                ("P1", (|s: &common::Sample| s.p1) as fn(&common::Sample) -> f64),
                ("P2", |s| s.p2),
            ] {
                let (v1, v3) = (c1.total_variation(t, t + 0.7, f), c3.total_variation(t, t + 0.7, f));
                eprintln!(
                    "{master:?} case 2 TV {name} [{t}, {:.1}] s: C1 {:.2} MPa, C3 {:.2} MPa (ratio {:.1})",
                    t + 0.7,
                    v1 / 1e6,
                    v3 / 1e6,
                    v3 / v1
                );
                assert!(v3 >= 3.0 * v1, "{master:?} {name} at {t} s: TV C1 {v1}, C3 {v3}");
            }
        }
        let pp = &PlantParams::default();
        let pmin = c1.samples.iter().map(|s| s.p1.min(s.p2)).fold(f64::INFINITY, f64::min);
        let pmax = c1.samples.iter().map(|s| s.p1.max(s.p2)).fold(0.0, f64::max);
        let p3min = c3.samples.iter().map(|s| s.p1.min(s.p2)).fold(f64::INFINITY, f64::min);
        let p3max = c3.samples.iter().map(|s| s.p1.max(s.p2)).fold(0.0, f64::max);
        eprintln!(
            "{master:?} case 2 pressures: C1 [{:.2}, {:.2}] MPa, C3 [{:.3}, {:.2}] MPa (floor {:.2}, supply {:.1})",
            pmin / 1e6,
            pmax / 1e6,
            p3min / 1e6,
            p3max / 1e6,
            pp.p_min / 1e6,
            pp.Ps / 1e6
        );
        // Never near the cavitation floor (plus its barrier band) or supply.
        assert!(
            pmin > pp.p_min + pp.p_band + 0.5e6,
            "{master:?}: C1 min pressure {pmin}"
        );
        assert!(pmax < pp.Ps - 1e6, "{master:?}: C1 max pressure {pmax}");
    }
}

#[test]
fn case3_velocity_constraint_and_minimum_time() {
    for master in MASTERS {
        let cp = ControllerParams::default();
        let c1 = simulate(Case::Three, &cp.with_mode(Mode::C1), master);
        let c3 = simulate(Case::Three, &cp.with_mode(Mode::C3), master);
        let (v1, v3) = (c1.max_abs(0.0, 4.0, |s| s.v), c3.max_abs(0.0, 4.0, |s| s.v));
        let target = Case::Three.reference(4.0).x_d;
        // First time after which C1 stays within 0.5 mm of the target.
        let settle = c1
            .samples
            .iter()
            .rposition(|s| (s.x - target).abs() > 0.5e-3)
            .map(|i| c1.samples[(i + 1).min(c1.samples.len() - 1)].t)
            .unwrap_or(0.0);
        let f1 = c1.samples.last().unwrap();
        let f3 = c3.samples.last().unwrap();
        eprintln!(
            "{master:?} case 3: max |v| C1 {v1:.4} m/s, C3 {v3:.4} m/s; C1 within 0.5 mm from {settle:.3} s; final error C1 {:.2e} m, C3 {:.2e} m",
            f1.x - f1.x_d, f3.x - f3.x_d
        );
        assert!(v1 <= 0.51, "{master:?}: C1 max velocity {v1}");
        assert!(v3 >= 0.58, "{master:?}: C3 max velocity {v3}");
        assert!(settle <= 2.35, "{master:?}: C1 within 0.5 mm only from {settle} s");
        assert!((f1.x - f1.x_d).abs() < 1e-4 && (f3.x - f3.x_d).abs() < 1e-4);
    }
}

/// The printed structure with one sample of delay: documented as unstable (physics/ims-control/README.md, "Structures"). This
/// test pins that finding so a change to either structure is noticed.
#[test]
fn printed_structure_is_unstable_with_one_sample_of_delay() {
    // Case 1 before its load step and move: holding position with no load, no adaptation.
    let r = simulate(
        Case::One,
        &ControllerParams::printed().with_mode(Mode::C2),
        Master::Jacobi,
    );
    let g = simulate(
        Case::One,
        &ControllerParams::printed().with_mode(Mode::C2),
        Master::GaussSeidel,
    );
    let (vj, vg) = (r.max_abs(1.0, 1.99, |s| s.v), g.max_abs(1.0, 1.99, |s| s.v));
    eprintln!("printed C2 case 1 at rest, [1, 2) s: max |v| Jacobi {vj:.3} m/s, Gauss-Seidel {vg:.2e} m/s");
    assert!(vg < 1e-3);
    assert!(vj > 0.05, "printed structure unexpectedly stable under Jacobi: {vj}");
}
