//! Four-quadrant check of the controller on the physics crates: Case 1's trajectory with other loads.
//!
//! ```text
//! cargo run --release -p ims-control --example quadrants -- [--mode4] [--overlap 0.05]   constant loads, load
//!                          steps, a sine load (on a plant with that spool overlap, the controller not told)
//! ... -- --realism          friction, overlap and leakage, each alone and together (the controller not told)
//! ... -- --realism-score [--overlap 0.05]   the realism targets counted, the overlap told and not told
//! ... -- --set name=value   any of the above with a controller parameter set (repeatable)
//! ... -- --step-evidence    the chamber-1 pressure a sudden pulling load needs before the controller answers
//! ... -- --step-evidence --csv FILE   the same on a 1 kN grid, and the rod pressure that retracting against
//!                          +32 kN needs, as CSV (for tools/evidence_figure.py)
//! ```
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
    let mut cp = ControllerParams::default().with_mode(mode);
    for w in args.windows(2).filter(|w| w[0] == "--set") {
        set(&mut cp, &w[1]);
    }
    let overlap: Option<f64> = args
        .windows(2)
        .find(|w| w[0] == "--overlap")
        .map(|w| w[1].parse().expect("--overlap <share of the stroke>"));
    // The loads below on a plant with a spool overlap the controller is not told of.
    let plant = PlantParams {
        overlap: overlap.unwrap_or(0.0),
        ..PlantParams::default()
    };
    if args.iter().any(|a| a == "--step-evidence") {
        match args.windows(2).find(|w| w[0] == "--csv") {
            Some(w) => evidence_csv(&w[1]),
            None => step_evidence(),
        }
        return;
    }
    if args.iter().any(|a| a == "--realism-score") {
        realism_score(&cp, overlap.unwrap_or(0.05));
        return;
    }
    if args.iter().any(|a| a == "--realism") {
        realism(&cp);
        return;
    }
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for f in [-32e3, -16e3, -8e3, 0.0, 8e3, 16e3, 32e3] {
            let pp = PlantParams {
                P2_0: if f > 0.0 { 14e6 } else { 2e6 },
                ..plant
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
            let run = simulate_with(Case::One, &r, &cp, &plant, master, &sensing("ideal"), 1);
            report(&format!("{} step@2s {:+.0} kN", master.name(), f / 1e3), &run, 2.0, 7.0);
        }
        let r = |t: f64| ims_cases::Reference {
            f_ext: 25e3 * (2.0 * std::f64::consts::PI * 0.4 * t).sin(),
            ..Case::One.reference(t)
        };
        let run = simulate_with(Case::One, &r, &cp, &plant, master, &sensing("ideal"), 1);
        report(&format!("{} sine 25 kN", master.name()), &run, 0.0, 7.0);
        for f in [-32e3, 0.0, 16e3, 32e3] {
            let pp = PlantParams {
                P2_0: if f > 0.0 { 14e6 } else { 2e6 },
                ..plant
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

/// The lowest chamber-1 pressure at Case 1's start (x = 0.1 m, at rest, no load, P2*A2 = P1*A1), on a
/// 0.05 MPa grid up to 20 MPa, that keeps P1 >= 0.3 MPa while the load steps to `f` [N] with both valves
/// closed for `window` [s]; None if none does.
fn rest_p1_needed(pp: &PlantParams, f: f64, window: f64) -> Option<f64> {
    use ims_hydraulics::{Plant, PlantInputs, PlantState, Tolerance, DEFAULT_TOLERANCE};
    let tol = Tolerance::scaled(DEFAULT_TOLERANCE, pp);
    let lowest = |p1_0: f64| {
        let st = PlantState::at_rest(pp, 0.1, p1_0 * pp.A1 / pp.A2);
        let mut plant = Plant::new(PlantState { P1: p1_0, ..st });
        let u = PlantInputs {
            u_v1: 0.0,
            u_v2: 0.0,
            F_ext: f,
        };
        let (h, mut lo) = (1e-4, p1_0);
        for _ in 0..(window / h).round() as usize {
            plant.advance(pp, &u, h, &tol).expect("plant");
            lo = lo.min(plant.state.P1);
        }
        lo
    };
    (1..=400).map(|k| k as f64 * 0.05e6).find(|&p1| lowest(p1) >= 0.3e6)
}

/// What the valves can deliver against what is needed, as CSV in `path` (columns kind, x, a, b; pressures in
/// MPa): `step_p1_rest` rows, for pulling steps x of 1-32 kN, the chamber-1 pressure at rest that rides out
/// a = one and b = two samples (5 and 10 ms) with the valves as they were (`rest_p1_needed`);
/// `retract_p2` rows, for retraction speeds x of 0-0.5 m/s, the rod pressure needed with valve 1 fully open
/// against a = +32 kN and b = +16 kN, P1 = Pt + (A1*v/kv1)^2, P2 = (P1*A1 + F + b*v)/A2; and the levels
/// they are set against (a = b): `held_at_rest` (the controller's P_eps), `rest_ceiling` (the chamber-1
/// pressure at rest whose rod pressure is 0.9 Ps), `p2_ceiling` (0.9 Ps, x the planner's v_max).
pub fn evidence_csv(path: &str) {
    let pp = PlantParams::default();
    let cp = ControllerParams::default();
    let mut out = String::from("kind,x,a,b\n");
    let mut level = |kind: &str, x: f64, p: f64| out += &format!("{kind},{x},{},{}\n", p / 1e6, p / 1e6);
    level("held_at_rest", 0.0, cp.P_eps);
    level("rest_ceiling", 0.0, 0.9 * pp.Ps * pp.A2 / pp.A1);
    level("p2_ceiling", cp.v_max, 0.9 * pp.Ps);
    for k in 1..=32 {
        let f = f64::from(k) * 1e3;
        let need = |w: f64| rest_p1_needed(&pp, f, w).map_or(f64::NAN, |p| p / 1e6);
        out += &format!("step_p1_rest,{},{},{}\n", f / 1e3, need(0.005), need(0.010));
    }
    for k in 0..=50 {
        let v = f64::from(k) * 0.01;
        let p1 = pp.Pt + (pp.A1 * v / pp.kv1).powi(2);
        let p2 = |f: f64| (p1 * pp.A1 + f + pp.b * v) / pp.A2 / 1e6;
        out += &format!("retract_p2,{v},{},{}\n", p2(32e3), p2(16e3));
    }
    std::fs::write(path, out).expect("write the CSV");
    println!("wrote {path}");
}

/// What a sudden pulling load asks of the pressure level: the plant at rest at Case 1's start (x = 0.1 m, no
/// load, P2*A2 = P1*A1), both valves closed for the `window` before the controller can answer (one sample
/// under Gauss-Seidel, two under Jacobi), the load stepping to `f` at t = 0. For each step, the lowest
/// chamber-1 pressure at rest that keeps P1 >= 0.3 MPa through the window, and the rod pressure that holds it.
pub fn step_evidence() {
    let pp = PlantParams::default();
    println!(
        "pulling step | window | lowest P1 at rest for P1 >= 0.3 MPa | its P2 at rest (0.9 Ps = {:.1} MPa)",
        0.9 * pp.Ps / 1e6
    );
    for window in [0.005, 0.010] {
        for f in [8e3, 16e3, 24e3, 32e3] {
            match rest_p1_needed(&pp, f, window) {
                Some(p1) => println!(
                    "{:+.0} kN | {:.0} ms | {:.2} MPa | {:.2} MPa",
                    f / 1e3,
                    window * 1e3,
                    p1 / 1e6,
                    p1 * pp.A1 / pp.A2 / 1e6
                ),
                None => println!("{:+.0} kN | {:.0} ms | none below 20 MPa", f / 1e3, window * 1e3),
            }
        }
    }
}

/// The realism targets of the four-quadrant work, counted: every set alone and all together, the overlap
/// told and not told, both masters. Prints each failure and the number of failures.
pub fn realism_score(cp: &ControllerParams, overlap: f64) {
    let told = ControllerParams { overlap, ..*cp };
    let plant = |f_c: f64, ov: f64, leak: f64| PlantParams {
        F_c: f_c,
        overlap: ov,
        C_leak: leak,
        ..PlantParams::default()
    };
    let sets: [(&str, PlantParams, &ControllerParams); 8] = [
        ("none", plant(0.0, 0.0, 0.0), cp),
        ("friction 300 N", plant(300.0, 0.0, 0.0), cp),
        ("friction 1000 N", plant(1000.0, 0.0, 0.0), cp),
        ("overlap told", plant(0.0, overlap, 0.0), &told),
        ("overlap not told", plant(0.0, overlap, 0.0), cp),
        ("leakage", plant(0.0, 0.0, 1e-13), cp),
        ("all, overlap told", plant(1000.0, overlap, 1e-13), &told),
        ("all, overlap not told", plant(1000.0, overlap, 1e-13), cp),
    ];
    let mut fails = 0;
    let mut worst = [0.0f64; 4];
    for master in [Master::GaussSeidel, Master::Jacobi] {
        for (name, pp, c) in &sets {
            for case in [Case::One, Case::Three] {
                let run = simulate(case, c, pp, master, &sensing("ideal"), 1);
                let mut bad = Vec::new();
                let (lo, hi) = run.pressure_range();
                let end = run.samples.last().map_or(f64::INFINITY, |s| (s.x - s.x_d).abs());
                let rms = if case == Case::One { run.rms_e(2.0, 7.0) } else { 0.0 };
                let vals = [
                    rms / 0.3e-3,
                    run.hold_p2p() / 20e-6,
                    run.hold_tv_u1() / 0.2,
                    end / 50e-6,
                ];
                for (w, v) in worst.iter_mut().zip(vals) {
                    *w = w.max(v);
                }
                if rms > 0.3e-3 {
                    bad.push(format!("rms {:.3} mm", rms * 1e3));
                }
                if run.hold_p2p() >= 20e-6 {
                    bad.push(format!("hold p2p {:.1} um", run.hold_p2p() * 1e6));
                }
                if run.hold_tv_u1() >= 0.2 {
                    bad.push(format!("TV {:.3}/s", run.hold_tv_u1()));
                }
                if end > 50e-6 {
                    bad.push(format!("end {:.1} um", end * 1e6));
                }
                if lo < 0.3e6 || hi > 0.9 * pp.Ps {
                    let at = run
                        .samples
                        .iter()
                        .min_by(|a, b| a.p1.min(a.p2).total_cmp(&b.p1.min(b.p2)))
                        .map(|s| (s.t, if s.p1 < s.p2 { 1 } else { 2 }, s.v))
                        .unwrap_or_default();
                    bad.push(format!(
                        "p {:.2}..{:.2} MPa (min at {:.3} s, chamber {}, v {:.3})",
                        lo / 1e6,
                        hi / 1e6,
                        at.0,
                        at.1,
                        at.2
                    ));
                }
                if run.faults > 0 || !run.complete() {
                    bad.push("fault or incomplete".into());
                }
                if !bad.is_empty() {
                    fails += bad.len();
                    println!("FAIL {} {name} {case:?}: {}", master.name(), bad.join(", "));
                }
            }
        }
    }
    println!(
        "failures {fails}; worst share of target: rms {:.2} hold p2p {:.2} TV {:.2} end {:.2}",
        worst[0], worst[1], worst[2], worst[3]
    );
}
