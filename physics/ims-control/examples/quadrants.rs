//! Four-quadrant check of the controller on the physics crates: Case 1's trajectory with other loads.
#[path = "evaluate/harness.rs"]
mod harness;
use harness::*;
use ims_cases::Case;
use ims_control::{ControllerParams, Mode};
use ims_hydraulics::PlantParams;

fn report(label: &str, run: &Run, t0: f64, t1: f64) {
    let rms = run.rms(t0, t1, |s| s.x - s.x_d) * 1e3;
    let mx = run.max_abs(t0, t1, |s| s.x - s.x_d) * 1e3;
    let pmin = run.samples.iter().map(|s| s.p1.min(s.p2)).fold(f64::INFINITY, f64::min) / 1e6;
    let pmax = run.samples.iter().map(|s| s.p1.max(s.p2)).fold(0.0, f64::max) / 1e6;
    let at_p = run
        .samples
        .iter()
        .min_by(|a, b| a.p1.min(a.p2).total_cmp(&b.p1.min(b.p2)))
        .map(|s| (s.t, if s.p1 < s.p2 { 1 } else { 2 }, s.v, s.out.p2_d / 1e6))
        .unwrap_or_default();
    let at_e = run
        .window(t0, t1)
        .max_by(|a, b| (a.x - a.x_d).abs().total_cmp(&(b.x - b.x_d).abs()))
        .map(|s| s.t)
        .unwrap_or_default();
    println!("{label:<40} rms {rms:8.3} mm  max {mx:8.3} mm @{at_e:.3}  p {pmin:6.2}..{pmax:6.2} MPa (min @{:.3} chamber {} v {:.3} P2d {:.2})  faults {} err {}", at_p.0, at_p.1, at_p.2, at_p.3, run.faults, run.plant_error);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = if args.iter().any(|a| a == "--mode4") {
        Mode::Baseline
    } else {
        Mode::C1
    };
    let cp = ControllerParams::default().with_mode(mode);
    if args.iter().any(|a| a == "--realism") {
        realism(&cp);
        return;
    }
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for f in [-32e3, -16e3, -8e3, 0.0, 8e3, 16e3, 32e3] {
            let pp = PlantParams {
                P2_0: if f > 0.0 { 14e6 } else { 2e6 },
                ..PlantParams::default()
            };
            let r = |t: f64| ims_cases::Reference {
                f_ext: f,
                ..Case::One.reference(t)
            };
            let run = simulate_with(Case::One, &r, &cp, &pp, master, &sensing("ideal"), 1);
            report(&format!("{} const {:+.0} kN", master.name(), f / 1e3), &run, 0.0, 7.0);
        }
        for f in [-32e3, -16e3, 0.0, 16e3, 32e3] {
            let r = move |t: f64| {
                let c = Case::One.reference(t);
                ims_cases::Reference {
                    f_ext: if t >= 2.0 { f } else { 0.0 },
                    ..c
                }
            };
            let run = simulate_with(
                Case::One,
                &r,
                &cp,
                &PlantParams::default(),
                master,
                &sensing("ideal"),
                1,
            );
            report(&format!("{} step@2s {:+.0} kN", master.name(), f / 1e3), &run, 2.0, 7.0);
        }
        let r = |t: f64| ims_cases::Reference {
            f_ext: 25e3 * (2.0 * std::f64::consts::PI * 0.4 * t).sin(),
            ..Case::One.reference(t)
        };
        let run = simulate_with(
            Case::One,
            &r,
            &cp,
            &PlantParams::default(),
            master,
            &sensing("ideal"),
            1,
        );
        report(&format!("{} sine 25 kN", master.name()), &run, 0.0, 7.0);
        for f in [-32e3, 0.0, 16e3, 32e3] {
            let pp = PlantParams {
                P2_0: if f > 0.0 { 14e6 } else { 2e6 },
                ..PlantParams::default()
            };
            let r = |t: f64| ims_cases::Reference {
                f_ext: f,
                ..Case::Three.reference(t)
            };
            let run = simulate_with(Case::Three, &r, &cp, &pp, master, &sensing("ideal"), 1);
            let fin = run
                .samples
                .last()
                .map(|s| (s.x - s.x_d).abs() * 1e3)
                .unwrap_or(f64::NAN);
            let settle = run
                .samples
                .iter()
                .rev()
                .take_while(|s| (s.x - s.x_d).abs() < 0.5e-3)
                .last()
                .map(|s| s.t)
                .unwrap_or(f64::NAN);
            report(
                &format!(
                    "{} case3 {:+.0} kN (final {fin:.4} mm, in 0.5mm from {settle:.3}s)",
                    master.name(),
                    f / 1e3
                ),
                &run,
                0.0,
                4.0,
            );
        }
    }
}

/// What a real cylinder and its valves add (the controller not told), on Cases 1 and 3 with their own loads.
#[allow(dead_code)]
pub fn realism(cp: &ControllerParams) {
    let sets: [(&str, PlantParams); 6] = [
        (
            "friction 300 N",
            PlantParams {
                F_c: 300.0,
                ..PlantParams::default()
            },
        ),
        (
            "friction 1000 N",
            PlantParams {
                F_c: 1000.0,
                ..PlantParams::default()
            },
        ),
        (
            "overlap 5 %",
            PlantParams {
                overlap: 0.05,
                ..PlantParams::default()
            },
        ),
        (
            "leakage 1e-13",
            PlantParams {
                C_leak: 1e-13,
                ..PlantParams::default()
            },
        ),
        (
            "all together",
            PlantParams {
                F_c: 1000.0,
                overlap: 0.05,
                C_leak: 1e-13,
                ..PlantParams::default()
            },
        ),
        ("none", PlantParams::default()),
    ];
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for (name, pp) in &sets {
            for case in [Case::One, Case::Three] {
                let run = simulate(case, cp, pp, master, &sensing("ideal"), 1);
                let last = run
                    .samples
                    .last()
                    .map(|s| (s.x - s.x_d).abs() * 1e6)
                    .unwrap_or(f64::NAN);
                println!(
                    "{} {name:<16} {case:?}: rms[2,7] {:.3} mm  hold p2p {:.2} um  TV(u1) {:.3} /s  end {:.1} um",
                    master.name(),
                    run.rms(2.0, 7.0, |s| s.x - s.x_d) * 1e3,
                    run.hold_p2p() * 1e6,
                    run.hold_tv_u1(),
                    last
                );
            }
        }
    }
}
