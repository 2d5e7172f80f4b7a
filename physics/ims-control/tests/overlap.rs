//! The flow law's overlap estimate (`gamma_ov`, physics/ims-control/src/law/overlap.rs) in closed loop on
//! the physics crates: it finds a spool overlap the controller is not told of, and it reads neither a
//! lagging spool nor a plant far from the assumed one as a dead band. The references are the plant's own
//! parameters (its true overlap; zero where it has none).

mod common;

use common::{simulate_with, Master, Run};
use ims_cases::Case;
use ims_control::ControllerParams;
use ims_hydraulics::PlantParams;

fn run(case: Case, pp: &PlantParams, master: Master) -> Run {
    let reference = |t: f64| case.reference(t);
    simulate_with(case, &reference, &ControllerParams::default(), pp, master)
}

/// Largest overlap estimate of either valve over the run [-].
fn largest_estimate(r: &Run) -> f64 {
    r.samples.iter().flat_map(|s| s.ov).fold(0.0, f64::max)
}

/// A plant with a dead band of 2, 5 or 8 % on both spools, both masters, Cases 1 and 3: by the end both
/// estimates lie within gamma_ov/w_ov of the plant's overlap (what the rise at gamma_ov adds while the
/// observer's low-passes catch up; from below, the commands at rest shrink as the estimate closes in).
#[test]
fn the_estimate_finds_the_plants_dead_band() {
    let g = ControllerParams::default().flow;
    let tol = g.gamma_ov / g.w_ov;
    for overlap in [0.02, 0.05, 0.08] {
        let pp = PlantParams {
            overlap,
            ..PlantParams::default()
        };
        for master in [Master::GaussSeidel, Master::Jacobi] {
            for case in [Case::One, Case::Three] {
                let r = run(case, &pp, master);
                let last = r.samples.last().expect("samples");
                for (i, ov) in last.ov.iter().enumerate() {
                    assert!(
                        (ov - overlap).abs() <= tol,
                        "{master:?} {case:?} plant overlap {overlap}: valve {} estimate {ov:.4} (within {tol:.4})",
                        i + 1
                    );
                }
            }
        }
    }
}

/// Before Case 1's move (t < 2 s) the rod-pressure loop has already found valve 2's dead band and the
/// position trim valve 1's: told or not, the move then tracks alike.
#[test]
fn the_dead_band_is_found_at_rest_before_the_move() {
    let pp = PlantParams {
        overlap: 0.05,
        ..PlantParams::default()
    };
    let r = run(Case::One, &pp, Master::GaussSeidel);
    let before = r.samples.iter().rfind(|s| s.t < 2.0).expect("samples before the move");
    for (i, ov) in before.ov.iter().enumerate() {
        assert!(*ov >= 0.6 * pp.overlap, "valve {} estimate {ov:.4} at 2 s", i + 1);
    }
    let rms = r.rms(2.0, 7.0, |s| s.x - s.x_d);
    assert!(rms <= 0.3e-3, "RMS {:.3} mm", rms * 1e3);
}

/// Zero-lapped plants that the old lag-based estimate read as a dead band: a spool lagging by 10 or 20 ms, a
/// soft oil column (0.25 GPa; 0.4 GPa with 600 kg), valve gains 30 % off. Cases 1-3, both masters: the
/// estimates stay below 0.1 % of the stroke.
#[test]
fn a_lag_or_a_soft_plant_is_not_a_dead_band() {
    let d = PlantParams::default();
    let plants = [
        ("tau_spool 10 ms", PlantParams { tau_spool: 0.010, ..d }),
        ("tau_spool 20 ms", PlantParams { tau_spool: 0.020, ..d }),
        ("beta 0.25 GPa", PlantParams { beta_e: 0.25e9, ..d }),
        (
            "beta 0.4 GPa, 600 kg",
            PlantParams {
                beta_e: 0.4e9,
                m: 600.0,
                ..d
            },
        ),
        ("kv1 x0.7", PlantParams { kv1: 0.7 * d.kv1, ..d }),
        ("kv2 x0.5", PlantParams { kv2: 0.5 * d.kv2, ..d }),
    ];
    for (name, pp) in &plants {
        for master in [Master::GaussSeidel, Master::Jacobi] {
            for case in [Case::One, Case::Two, Case::Three] {
                let r = run(case, pp, master);
                let ov = largest_estimate(&r);
                println!("{name} {master:?} {case:?}: largest estimate {ov:.5}");
                assert!(ov < 1e-3, "{name} {master:?} {case:?}: largest estimate {ov:.4}");
            }
        }
    }
}
