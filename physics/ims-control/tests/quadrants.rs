//! The default controller in all four quadrants: Case 1's trajectory (extend 0.1 -> 0.5 m, retract) and
//! Case 3's extension with constant loads that resist or assist each direction, from -32 kN (pushing the
//! rod in) to +32 kN (pulling it out), both masters, ideal sensors. The plant starts at rest for its load
//! (P2_0 = 14 MPa where the load pulls, so that the rod side can hold it).

mod common;

use common::{simulate_with, Master, Run};
use ims_cases::{Case, Reference};
use ims_control::ControllerParams;
use ims_hydraulics::PlantParams;

const LOADS: [f64; 7] = [-32e3, -16e3, -8e3, 0.0, 8e3, 16e3, 32e3];
/// Pressure floor at every sample [Pa] (absolute): no chamber near cavitation.
const P_FLOOR: f64 = 0.3e6;

fn run(case: Case, f_ext: f64, master: Master) -> Run {
    let pp = PlantParams {
        P2_0: if f_ext > 0.0 { 14e6 } else { 2e6 },
        ..PlantParams::default()
    };
    let reference = |t: f64| Reference {
        f_ext,
        ..case.reference(t)
    };
    simulate_with(case, &reference, &ControllerParams::default(), &pp, master)
}

fn pressures(r: &Run) -> (f64, f64) {
    let lo = r.samples.iter().map(|s| s.p1.min(s.p2)).fold(f64::INFINITY, f64::min);
    let hi = r.samples.iter().map(|s| s.p1.max(s.p2)).fold(0.0, f64::max);
    (lo, hi)
}

/// Retracting against +32 kN at the planner's 0.5 m/s needs P2*A2 = P1*A1 + F + b*v with P1 at least
/// Pt + (A1*v/kv1)^2 = 3.5 MPa for valve 1 to pass the head-side oil: P2 >= 18.0 MPa, above 0.9*Ps (18 MPa)
/// before any margin. Up to +16 kN the bound 0.9*Ps holds; at +32 kN the valves cannot do better than supply.
fn p_ceiling(f_ext: f64) -> f64 {
    let ps = ControllerParams::default().Ps;
    if f_ext < 32e3 {
        0.9 * ps
    } else {
        ps
    }
}

#[test]
fn case1_trajectory_tracks_with_any_constant_load() {
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for f in LOADS {
            let r = run(Case::One, f, master);
            let label = format!("{master:?} F_ext = {:+} kN", f / 1e3);
            let rms = r.rms(0.0, 7.0, |s| s.x - s.x_d);
            let max = r.max_abs(0.0, 7.0, |s| s.x - s.x_d);
            let (lo, hi) = pressures(&r);
            assert!(rms <= 0.15e-3, "{label}: RMS {:.3} mm", rms * 1e3);
            assert!(max <= 1.0e-3, "{label}: max {:.3} mm", max * 1e3);
            assert!(lo >= P_FLOOR, "{label}: lowest pressure {:.2} MPa", lo / 1e6);
            assert!(hi <= p_ceiling(f), "{label}: highest pressure {:.2} MPa", hi / 1e6);
            assert_eq!(r.faults, 0, "{label}");
        }
    }
}

#[test]
fn case3_extension_reaches_its_target_with_any_constant_load() {
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for f in LOADS {
            let r = run(Case::Three, f, master);
            let label = format!("{master:?} F_ext = {:+} kN", f / 1e3);
            let within = r
                .samples
                .iter()
                .rev()
                .take_while(|s| (s.x - s.x_d).abs() < 0.5e-3)
                .last()
                .map(|s| s.t);
            assert!(
                within.is_some_and(|t| t <= 2.5),
                "{label}: within 0.5 mm from {within:?} s"
            );
            let last = r.samples.last().expect("samples");
            assert!(
                (last.x - last.x_d).abs() < 0.1e-3,
                "{label}: final error {:.4} mm",
                (last.x - last.x_d) * 1e3
            );
            let (lo, hi) = pressures(&r);
            assert!(lo >= P_FLOOR, "{label}: lowest pressure {:.2} MPa", lo / 1e6);
            assert!(hi <= p_ceiling(f), "{label}: highest pressure {:.2} MPa", hi / 1e6);
            assert_eq!(r.faults, 0, "{label}");
        }
    }
}

#[test]
fn a_load_that_changes_sign_mid_stroke() {
    for master in [Master::GaussSeidel, Master::Jacobi] {
        let reference = |t: f64| Reference {
            f_ext: 25e3 * (2.0 * std::f64::consts::PI * 0.4 * t).sin(),
            ..Case::One.reference(t)
        };
        let r = simulate_with(
            Case::One,
            &reference,
            &ControllerParams::default(),
            &PlantParams::default(),
            master,
        );
        let rms = r.rms(0.0, 7.0, |s| s.x - s.x_d);
        let (lo, hi) = pressures(&r);
        assert!(rms <= 0.3e-3, "{master:?}: RMS {:.3} mm", rms * 1e3);
        assert!(
            lo >= P_FLOOR && hi <= 0.9 * ControllerParams::default().Ps,
            "{master:?}: {lo} .. {hi} Pa"
        );
        assert_eq!(r.faults, 0);
    }
}

/// Coulomb friction and internal leakage the controller is not told about, Cases 1 and 3 with their own
/// loads: tracking, and a final hold without hunting or a steady offset.
#[test]
fn friction_and_leakage_it_is_not_told_about() {
    let plants = [
        PlantParams {
            F_c: 300.0,
            ..PlantParams::default()
        },
        PlantParams {
            F_c: 1000.0,
            ..PlantParams::default()
        },
        PlantParams {
            C_leak: 1e-13,
            ..PlantParams::default()
        },
        PlantParams {
            F_c: 1000.0,
            C_leak: 1e-13,
            ..PlantParams::default()
        },
    ];
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for pp in &plants {
            for case in [Case::One, Case::Three] {
                let reference = |t: f64| case.reference(t);
                let r = simulate_with(case, &reference, &ControllerParams::default(), pp, master);
                let label = format!("{master:?} {case:?} F_c = {} N, C_leak = {:e}", pp.F_c, pp.C_leak);
                if case == Case::One {
                    let rms = r.rms(2.0, 7.0, |s| s.x - s.x_d);
                    assert!(rms <= 0.3e-3, "{label}: RMS {:.3} mm", rms * 1e3);
                }
                assert!(r.hold_p2p() < 20e-6, "{label}: hold p2p {:.2} um", r.hold_p2p() * 1e6);
                assert!(r.hold_tv_u1() < 0.2, "{label}: TV(u_v1) {:.3} /s", r.hold_tv_u1());
                let last = r.samples.last().expect("samples");
                assert!(
                    (last.x - last.x_d).abs() <= 50e-6,
                    "{label}: end {:.1} um",
                    (last.x - last.x_d) * 1e6
                );
                assert!(pressures(&r).0 >= P_FLOOR, "{label}");
                assert_eq!(r.faults, 0, "{label}");
            }
        }
    }
}

/// A spool overlap of 5 % on both valves that the controller is told (`overlap`), alone and together with
/// 1000 N of friction and 1e-13 m^3/(s Pa) of leakage it is not told about: the compensated commands track as
/// a zero-lapped valve does, and the integral at rest removes what the residual dead band and the leak leave.
#[test]
fn a_spool_overlap_it_is_told_about() {
    let told = ControllerParams {
        overlap: 0.05,
        ..ControllerParams::default()
    };
    let plants = [
        PlantParams {
            overlap: 0.05,
            ..PlantParams::default()
        },
        PlantParams {
            overlap: 0.05,
            F_c: 1000.0,
            C_leak: 1e-13,
            ..PlantParams::default()
        },
    ];
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for pp in &plants {
            for case in [Case::One, Case::Three] {
                let reference = |t: f64| case.reference(t);
                let r = simulate_with(case, &reference, &told, pp, master);
                let label = format!(
                    "{master:?} {case:?} overlap 5 %, F_c = {} N, C_leak = {:e}",
                    pp.F_c, pp.C_leak
                );
                if case == Case::One {
                    let rms = r.rms(2.0, 7.0, |s| s.x - s.x_d);
                    assert!(rms <= 0.3e-3, "{label}: RMS {:.3} mm", rms * 1e3);
                }
                assert!(r.hold_p2p() < 20e-6, "{label}: hold p2p {:.2} um", r.hold_p2p() * 1e6);
                assert!(r.hold_tv_u1() < 0.2, "{label}: TV(u_v1) {:.3} /s", r.hold_tv_u1());
                let last = r.samples.last().expect("samples");
                let end = (last.x - last.x_d).abs();
                assert!(end <= 50e-6, "{label}: end {:.1} um", end * 1e6);
                let (lo, hi) = pressures(&r);
                assert!(
                    lo >= P_FLOOR && hi <= 0.9 * told.Ps,
                    "{label}: pressures {lo:.0}..{hi:.0} Pa"
                );
                assert_eq!(r.faults, 0, "{label}");
            }
        }
    }
}

/// The practitioner's baseline (mode 4) in the same quadrants: its rod-pressure reference follows the load
/// the pressure sensors show (base_p1), so it too retracts without an assisting load and holds a pulling
/// one; the comparison with C1 stays fair.
#[test]
fn the_baseline_follows_the_measured_load_too() {
    let cp = ControllerParams::default().with_mode(ims_control::Mode::Baseline);
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for f in LOADS {
            let pp = PlantParams {
                P2_0: if f > 0.0 { 14e6 } else { 2e6 },
                ..PlantParams::default()
            };
            let reference = |t: f64| Reference {
                f_ext: f,
                ..Case::One.reference(t)
            };
            let r = simulate_with(Case::One, &reference, &cp, &pp, master);
            let label = format!("mode 4 {master:?} F_ext = {:+.0} kN", f / 1e3);
            let rms = r.rms(0.0, 7.0, |s| s.x - s.x_d);
            let max = r.max_abs(0.0, 7.0, |s| s.x - s.x_d);
            assert!(
                rms <= 0.3e-3 && max <= 1.0e-3,
                "{label}: RMS {:.3} mm, max {:.3} mm",
                rms * 1e3,
                max * 1e3
            );
            assert!(
                pressures(&r).0 >= P_FLOOR,
                "{label}: lowest pressure {:.0} Pa",
                pressures(&r).0
            );
            assert_eq!(r.faults, 0, "{label}");
        }
    }
}
