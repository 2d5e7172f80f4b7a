//! Robustness targets of the default controller on the physics crates (the FMU-level campaign is
//! tools/robustness.py): nominal accuracy, realistic sensing, valve dynamics, stability margins and a
//! plant-mismatch Monte Carlo subset, under the FMUs' sampled-data semantics
//! (`examples/evaluate/harness.rs`). The full set: `cargo run --release -p ims-control --example evaluate`.

#[path = "../examples/evaluate/harness.rs"]
mod harness;

use harness::*;
use ims_cases::Case;
use ims_control::{ControllerParams, Mode, VelocitySource};
use ims_hydraulics::PlantParams;
use ims_sensor::SensorParams;

const MASTERS: [Master; 2] = [Master::GaussSeidel, Master::Jacobi];

fn run(case: Case, cp: &ControllerParams, pp: &PlantParams, m: Master, sp: &SensorParams) -> Run {
    let r = simulate(case, cp, pp, m, sp, 7);
    assert!(r.complete(), "{case:?} {m:?}: the run did not complete");
    assert_eq!(r.faults, 0, "{case:?} {m:?}: fault samples");
    r
}

/// The controller as an integrator sets it up for sensing case `s`: no velocity sensor in S1 (the observer's
/// estimate), the sensor's delay told.
fn told(s: &str, sp: &SensorParams) -> ControllerParams {
    ControllerParams {
        velocity_source: if s == "S1" {
            VelocitySource::Estimated
        } else {
            VelocitySource::Input
        },
        meas_delay: sp.delay as u32,
        ..ControllerParams::default()
    }
}

#[test]
fn nominal_accuracy_and_load_estimate() {
    for m in MASTERS {
        let r = run(
            Case::One,
            &ControllerParams::default(),
            &PlantParams::default(),
            m,
            &SensorParams::default(),
        );
        let (e, te) = (r.rms_e(2.0, 7.0), r.load_entry());
        eprintln!(
            "{m:?}: case 1 RMS(x - x_d) [2, 7] s {:.4} mm, F_hat in the 5 % band {te:.3} s after the step",
            e * 1e3
        );
        let lim = if m == Master::GaussSeidel { 0.13e-3 } else { 0.20e-3 };
        assert!(e <= lim, "{m:?}: RMS {e}");
        assert!(te <= 0.75, "{m:?}: F_hat entry {te}");
        assert!(r.holds(), "{m:?}: hold p2p {}, TV {}", r.hold_p2p(), r.hold_tv_u1());
    }
}

#[test]
fn no_limit_cycle_with_realistic_sensing() {
    for s in ["S1", "S2", "S3"] {
        let sp = sensing(s);
        let cp = told(s, &sp);
        for m in MASTERS {
            let r = run(Case::One, &cp, &PlantParams::default(), m, &sp);
            eprintln!(
                "{s} {m:?}: hold p2p {:.2} um, TV(u_v1) {:.3} 1/s, RMS x - x_d {:.3} mm, F_hat entry {:.3} s",
                r.hold_p2p() * 1e6,
                r.hold_tv_u1(),
                r.rms_e(2.0, 7.0) * 1e3,
                r.load_entry()
            );
            assert!(r.hold_p2p() < 20e-6 && r.hold_tv_u1() < 0.2, "{s} {m:?}: limit cycle");
            assert!(r.load_entry() <= 1.5, "{s} {m:?}: F_hat entry {}", r.load_entry());
            // The true z1 = x - x_d (x - x_r with the recorded x_r carries v*T under Jacobi, where x_r
            // belongs to the previous instant's reference).
            assert!(
                r.rms_e(2.0, 7.0) <= 0.5e-3,
                "{s} {m:?}: RMS x - x_d {}",
                r.rms_e(2.0, 7.0)
            );
            if m == Master::GaussSeidel {
                assert!(r.rms_z1(2.0, 7.0) <= 0.5e-3, "{s} {m:?}: RMS z1 {}", r.rms_z1(2.0, 7.0));
            }
        }
    }
}

/// Cases 2 and 3 end their moves at other positions, loads and pressures than Case 1 (Case 3 at 0.5 m,
/// where the hydraulic mode is slowest); with a delayed measurement (told) their holds, too, come to rest
/// without a limit cycle and without cavitation, with and without friction, for several noise seeds.
#[test]
fn realistic_sensing_holds_every_case() {
    for s in ["S1", "S2", "S3"] {
        let sp = sensing(s);
        let cp = told(s, &sp);
        for f_c in [0.0, 1000.0] {
            let pp = PlantParams {
                F_c: f_c,
                ..PlantParams::default()
            };
            for m in MASTERS {
                for case in [Case::Two, Case::Three] {
                    for seed in [1, 5, 7] {
                        let r = simulate(case, &cp, &pp, m, &sp, seed);
                        assert!(
                            r.complete() && r.faults == 0,
                            "{s} {m:?} {case:?}: faults or incomplete"
                        );
                        let (lo, _) = r.pressure_range();
                        let at = format!("{s} {m:?} {case:?} friction {f_c} N seed {seed}");
                        assert!(
                            r.hold_p2p() < 20e-6 && r.hold_tv_u1() < 0.2,
                            "{at}: hold p2p {:.1} um, TV(u_v1) {:.3} 1/s",
                            r.hold_p2p() * 1e6,
                            r.hold_tv_u1()
                        );
                        assert!(lo >= 0.3e6, "{at}: lowest pressure {lo} Pa");
                    }
                }
            }
        }
    }
}

/// Realism "all, not told" (1000 N of friction, a 5 % overlap on both valves, leakage) with realistic
/// sensing, Case 1: the integral at rest and the overlap estimate of valve 1 must act against friction before
/// the first move although the measured (S2) or estimated (S1) velocity is noisy. Targets of the realism set:
/// RMS(x - x_d) over [2, 7] s <= 0.3 mm, |x - x_d| at the end <= 50 um, pressures within [0.3 MPa, 0.9 Ps].
#[test]
fn realistic_sensing_on_a_real_cylinder() {
    let pp = PlantParams {
        F_c: 1000.0,
        overlap: 0.05,
        C_leak: 1e-13,
        ..PlantParams::default()
    };
    for s in ["S1", "S2", "S3"] {
        let sp = sensing(s);
        let cp = told(s, &sp);
        for m in MASTERS {
            for seed in [1, 5, 7] {
                let r = simulate(Case::One, &cp, &pp, m, &sp, seed);
                let at = format!("{s} {m:?} seed {seed}");
                assert!(r.complete() && r.faults == 0, "{at}: faults or incomplete");
                let end = r.samples.last().map_or(f64::INFINITY, |x| (x.x - x.x_d).abs());
                let (lo, hi) = r.pressure_range();
                eprintln!(
                    "{at}: RMS {:.3} mm, end {:.1} um, p {:.2}..{:.2} MPa",
                    r.rms_e(2.0, 7.0) * 1e3,
                    end * 1e6,
                    lo / 1e6,
                    hi / 1e6
                );
                assert!(r.rms_e(2.0, 7.0) <= 0.3e-3, "{at}: RMS {}", r.rms_e(2.0, 7.0));
                assert!(end <= 50e-6, "{at}: |x - x_d| at the end {end}");
                assert!(lo >= 0.3e6 && hi <= 0.9 * pp.Ps, "{at}: pressures {lo}..{hi} Pa");
            }
        }
    }
}

/// A 5 % spool overlap, told or not, with realistic sensing (S1-S3), Case 1: at rest the commands carry
/// the measurements' noise, and the dead band's inverse, whose blend through u = 0 has a slope of about 50,
/// would put it on the spool (TV(u_v1) 0.43-0.64 1/s in the final hold under S1, the realism target 0.2). Inside the
/// dead band the commands are steadied (`w_db`), where the spool passes no flow.
#[test]
fn measurement_noise_does_not_move_an_overlapped_spool_at_rest() {
    let pp = PlantParams {
        overlap: 0.05,
        ..PlantParams::default()
    };
    for s in ["S1", "S2", "S3"] {
        let sp = sensing(s);
        for overlap in [0.05, 0.0] {
            let cp = ControllerParams {
                overlap,
                ..told(s, &sp)
            };
            for m in MASTERS {
                for seed in [1, 7] {
                    let r = simulate(Case::One, &cp, &pp, m, &sp, seed);
                    let at = format!("{s} overlap told {overlap} {m:?} seed {seed}");
                    assert!(r.complete() && r.faults == 0, "{at}: faults or incomplete");
                    let end = r.samples.last().map_or(f64::INFINITY, |x| (x.x - x.x_d).abs());
                    eprintln!(
                        "{at}: hold TV(u_v1) {:.3} 1/s, p2p {:.1} um, end {:.1} um",
                        r.hold_tv_u1(),
                        r.hold_p2p() * 1e6,
                        end * 1e6
                    );
                    assert!(r.hold_tv_u1() < 0.2, "{at}: TV(u_v1) {}", r.hold_tv_u1());
                    assert!(end <= 50e-6, "{at}: |x - x_d| at the end {end}");
                }
            }
        }
    }
}

#[test]
fn valve_dynamics_keep_pressures_in_range() {
    for tau in [0.01, 0.02] {
        let pp = PlantParams {
            tau_spool: tau,
            ..PlantParams::default()
        };
        for m in MASTERS {
            for case in [Case::One, Case::Three] {
                let r = run(case, &ControllerParams::default(), &pp, m, &SensorParams::default());
                let (lo, hi) = r.pressure_range();
                assert!(
                    lo >= 0.5e6 && hi <= 18e6,
                    "tau {tau} {m:?} {case:?}: pressures [{lo}, {hi}]"
                );
                assert!(
                    r.holds(),
                    "tau {tau} {m:?} {case:?}: hold p2p {}, TV {}",
                    r.hold_p2p(),
                    r.hold_tv_u1()
                );
            }
        }
    }
}

#[test]
fn stability_margins() {
    let d = PlantParams::default();
    let cp = ControllerParams::default();
    for pp in [
        PlantParams { beta_e: 0.25e9, ..d },
        PlantParams {
            beta_e: 0.4e9,
            m: 600.0,
            ..d
        },
    ] {
        for case in [Case::One, Case::Three] {
            let r = run(case, &cp, &pp, Master::GaussSeidel, &SensorParams::default());
            assert!(
                r.holds(),
                "beta {} m {} {case:?}: hold p2p {}, TV {}",
                pp.beta_e,
                pp.m,
                r.hold_p2p(),
                r.hold_tv_u1()
            );
        }
    }
    for pp in [
        PlantParams { kv2: 0.5 * d.kv2, ..d },
        PlantParams { kv1: 0.7 * d.kv1, ..d },
        PlantParams { kv1: 1.3 * d.kv1, ..d },
    ] {
        let r = run(Case::One, &cp, &pp, Master::GaussSeidel, &SensorParams::default());
        eprintln!(
            "kv1 x{:.1} kv2 x{:.1}: RMS {:.3} mm, max pressure {:.1} MPa, final F_hat error {:.2} %",
            pp.kv1 / d.kv1,
            pp.kv2 / d.kv2,
            r.rms_e(2.0, 7.0) * 1e3,
            r.pressure_range().1 / 1e6,
            r.load_final_err() * 100.0
        );
        assert!(r.rms_e(2.0, 7.0) <= 2e-3 && r.pressure_range().1 <= d.Ps && r.load_final_err() <= 0.10);
    }
}

/// The first 12 plants of the 100-plant draw (the full draw: the example's `mc`).
#[test]
fn plant_mismatch_subset() {
    let cp = ControllerParams::default();
    let base = cp.with_mode(Mode::Baseline);
    let s = SensorParams::default();
    for i in 1..=12 {
        let pp = mc_plant(i);
        let c1 = run(Case::One, &cp, &pp, Master::GaussSeidel, &s);
        let c3 = run(Case::Three, &cp, &pp, Master::GaussSeidel, &s);
        let b1 = simulate(Case::One, &base, &pp, Master::GaussSeidel, &s, 7);
        let e = c1.rms_e(2.0, 7.0);
        assert!(e <= 2e-3, "plant {i}: RMS {e}");
        assert!(
            c1.pressure_range().1.max(c3.pressure_range().1) <= 18e6,
            "plant {i}: pressure"
        );
        assert!(c1.holds() && c3.holds(), "plant {i}: limit cycle");
        assert!(c3.settle() <= 2.5, "plant {i}: case 3 settles at {}", c3.settle());
        assert!(
            e < b1.rms_e(2.0, 7.0),
            "plant {i}: C1 {e} vs mode 4 {}",
            b1.rms_e(2.0, 7.0)
        );
    }
}

/// The sets' assumed plant (around which the Monte Carlo draws) is the one the controller starts from: its
/// initial estimate theta_hat_0 = [1/m, b/m, 0, beta_e, 0, 0] (eq. 7), its volumes and valve gains.
#[test]
fn the_sets_assume_the_controllers_plant() {
    let (a, cp) = (&sets().assumed, ControllerParams::default());
    let th = cp.theta_hat_0;
    assert_eq!(a.len(), 7, "assumed: {a:?}");
    assert_eq!(1.0 / a["m"], th[0], "assumed.m");
    assert_eq!(a["b"] / a["m"], th[1], "assumed.b");
    assert_eq!(a["beta_e"], th[3], "assumed.beta_e");
    for (name, value) in [("V01", cp.V01), ("V02", cp.V02), ("kv1", cp.kv1), ("kv2", cp.kv2)] {
        assert_eq!(a[name], value, "assumed.{name}");
    }
    // Every factor names an assumed parameter, in a range around 1.
    for f in &sets().mc.factors {
        assert!(a.contains_key(&f.name) && f.range[0] < 1.0 && 1.0 < f.range[1], "{f:?}");
    }
}
