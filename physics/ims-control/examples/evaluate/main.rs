//! Closed-loop evaluation of the controller against the robustness targets, on the physics crates
//! (milliseconds per run in release mode).
//!
//! ```text
//! cargo run --release -p ims-control --example evaluate -- [all|nominal|sensing|spool|mc|margins]
//!     [--mode 1|2|3|4] [--set name=value]...
//! ```
//! Prints each metric with its target and PASS/FAIL; exits with 1 when a target fails.

mod harness;

use harness::*;
use ims_cases::Case;
use ims_control::{ControllerParams, Mode, VelocitySource};
use ims_hydraulics::PlantParams;
use ims_sensor::SensorParams;

const MASTERS: [Master; 2] = [Master::GaussSeidel, Master::Jacobi];

struct Report {
    failed: usize,
}

impl Report {
    fn check(&mut self, label: &str, value: f64, ok: bool, target: &str) {
        if !ok {
            self.failed += 1;
        }
        println!(
            "{:<64} {:>12.4e}  {:<14} {}",
            label,
            value,
            target,
            if ok { "PASS" } else { "FAIL" }
        );
    }
}

fn with_sensing(cp: &ControllerParams, name: &str) -> ControllerParams {
    let mut c = *cp;
    for (k, &v) in sets().sensing.get(name).map(|s| &s.controller).into_iter().flatten() {
        match k.as_str() {
            "velocity_source" => {
                c.velocity_source = VelocitySource::try_from(v as i32).expect("sensing: velocity_source code")
            }
            other => panic!("sensing.{name}.controller: the harness does not set {other}"),
        }
    }
    if std::env::var("NO_DELAY_COMP").is_err() {
        c.meas_delay = sensing(name).delay as u32;
    }
    c
}

fn nominal(cp: &ControllerParams, rep: &mut Report) {
    for m in MASTERS {
        let r = simulate(Case::One, cp, &PlantParams::default(), m, &SensorParams::default(), 1);
        let lim = if m == Master::GaussSeidel { 0.13e-3 } else { 0.20e-3 };
        rep.check(
            &format!("nominal {} case 1 RMS(x - x_d) [2,7] s [m]", m.name()),
            r.rms_e(2.0, 7.0),
            r.rms_e(2.0, 7.0) <= lim,
            &format!("<= {lim:e}"),
        );
        rep.check(
            &format!("nominal {} F_hat in 5 % band after step [s]", m.name()),
            r.load_entry(),
            r.load_entry() <= 0.75,
            "<= 0.75",
        );
        rep.check(
            &format!("nominal {} hold p2p [m]", m.name()),
            r.hold_p2p(),
            r.hold_p2p() < 20e-6,
            "< 2e-5",
        );
        rep.check(
            &format!("nominal {} faults", m.name()),
            r.faults as f64,
            r.faults == 0 && r.complete(),
            "0",
        );
    }
}

fn sensing_cases(cp: &ControllerParams, rep: &mut Report) {
    for s in ["S1", "S2", "S3"] {
        let c = with_sensing(cp, s);
        for m in MASTERS {
            let r = simulate(Case::One, &c, &PlantParams::default(), m, &sensing(s), 7);
            let l = format!("{s} {}", m.name());
            rep.check(
                &format!("{l} hold p2p x [m]"),
                r.hold_p2p(),
                r.hold_p2p() < 20e-6,
                "< 2e-5",
            );
            rep.check(
                &format!("{l} hold TV(u_v1) [1/s]"),
                r.hold_tv_u1(),
                r.hold_tv_u1() < 0.2,
                "< 0.2",
            );
            // The true z1 is x - x_d (the planner equals the feasible reference); x - x_r with the
            // recorded x_r carries v*T under Jacobi, where x_r belongs to the previous instant's x_d.
            rep.check(
                &format!("{l} RMS z1 = x - x_d [2,7] s [m]"),
                r.rms_e(2.0, 7.0),
                r.rms_e(2.0, 7.0) <= 0.5e-3,
                "<= 5e-4",
            );
            println!(
                "{:<64} {:>12.4e}  (reported)",
                format!("{l} RMS x - x_r (recorded x_r) [2,7] s [m]"),
                r.rms_z1(2.0, 7.0)
            );
            // The controller's own z1 (its measured x against the plan of the same instant); under
            // Jacobi the recorded x_r belongs to the reference of the previous instant (reported only).
            let z1c = (r.window(2.0, 7.0).map(|s| s.out.z1 * s.out.z1).sum::<f64>()
                / r.window(2.0, 7.0).count() as f64)
                .sqrt();
            println!(
                "{:<64} {:>12.4e}  (reported)",
                format!("{l} RMS of the controller's z1 output [2,7] s [m]"),
                z1c
            );
            rep.check(
                &format!("{l} F_hat in 5 % band after step [s]"),
                r.load_entry(),
                r.load_entry() <= 1.5,
                "<= 1.5",
            );
            rep.check(
                &format!("{l} faults"),
                r.faults as f64,
                r.faults == 0 && r.complete(),
                "0",
            );
        }
    }
}

fn spool(cp: &ControllerParams, rep: &mut Report) {
    for tau in [0.01, 0.02] {
        let pp = PlantParams {
            tau_spool: tau,
            ..PlantParams::default()
        };
        for m in MASTERS {
            for case in [Case::One, Case::Two, Case::Three] {
                let r = simulate(case, cp, &pp, m, &SensorParams::default(), 1);
                let (lo, hi) = r.pressure_range();
                let l = format!("tau_spool {tau} {} case {}", m.name(), case.number());
                rep.check(&format!("{l} min pressure [Pa]"), lo, lo >= 0.5e6, ">= 5e5");
                rep.check(&format!("{l} max pressure [Pa]"), hi, hi <= 18e6, "<= 1.8e7");
                rep.check(
                    &format!("{l} hold p2p x [m]"),
                    r.hold_p2p(),
                    r.hold_p2p() < 20e-6,
                    "< 2e-5",
                );
                rep.check(
                    &format!("{l} hold TV(u_v1) [1/s]"),
                    r.hold_tv_u1(),
                    r.hold_tv_u1() < 0.2,
                    "< 0.2",
                );
            }
        }
    }
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let pos = q * (v.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos - pos.floor());
    if i + 1 < v.len() {
        v[i] * (1.0 - f) + v[i + 1] * f
    } else {
        v[i]
    }
}

fn monte_carlo(cp: &ControllerParams, rep: &mut Report, n: u64) {
    let base = cp.with_mode(Mode::Baseline);
    let (mut rms, mut worst_p, mut settled, mut bad, mut better) = (Vec::new(), 0.0f64, 0, 0, 0);
    let mut worst_plant = (0.0, 0u64);
    for i in 0..n {
        let pp = mc_plant(i + 1);
        let c1 = simulate(Case::One, cp, &pp, Master::GaussSeidel, &SensorParams::default(), 1);
        let c3 = simulate(Case::Three, cp, &pp, Master::GaussSeidel, &SensorParams::default(), 1);
        let b1 = simulate(Case::One, &base, &pp, Master::GaussSeidel, &SensorParams::default(), 1);
        let e = c1.rms_e(2.0, 7.0);
        if e > worst_plant.0 {
            worst_plant = (e, i + 1);
        }
        rms.push(e);
        worst_p = worst_p.max(c1.pressure_range().1).max(c3.pressure_range().1);
        settled += usize::from(c3.settle() <= 2.5);
        let fine = |r: &Run| r.faults == 0 && r.complete() && r.holds();
        bad += usize::from(!(fine(&c1) && fine(&c3)));
        better += usize::from(e < b1.rms_e(2.0, 7.0));
        if std::env::var("MC_VERBOSE").is_ok() {
            println!(
                "plant {:3}: m {:6.1} b {:6.0} beta {:.2e} V01 {:.2e} V02 {:.2e} kv1 {:.3} kv2 {:.3} tau {:.4}: C1 rms {:.3} mm, M4 {:.3} mm, pmax {:.1} MPa, settle {:.3}, holds {} {}, Fhat err {:.3}",
                i + 1, pp.m, pp.b, pp.beta_e, pp.V01, pp.V02, pp.kv1 / 1.78e-6, pp.kv2 / 1.78e-6, pp.tau_spool,
                e * 1e3, b1.rms_e(2.0, 7.0) * 1e3, c1.pressure_range().1.max(c3.pressure_range().1) / 1e6, c3.settle(), c1.holds(), c3.holds(), c1.load_final_err()
            );
        }
    }
    let nn = n as usize;
    let share = (0.95 * n as f64).ceil() as usize;
    let worst = rms.iter().cloned().fold(0.0, f64::max);
    let p95 = percentile(&mut rms, 0.95);
    let median = percentile(&mut rms, 0.5);
    println!("MC case 1 RMS median {median:.4e} m; worst plant {}", worst_plant.1);
    rep.check(
        &format!("MC ({n} plants) case 1 RMS p95 [m]"),
        p95,
        p95 <= 1e-3,
        "<= 1e-3",
    );
    rep.check("MC case 1 RMS worst [m]", worst, worst <= 2e-3, "<= 2e-3");
    rep.check(
        "MC peak chamber pressure, cases 1 and 3 [Pa]",
        worst_p,
        worst_p <= 18e6,
        "<= 1.8e7",
    );
    rep.check(
        "MC case 3 within 0.5 mm by 2.5 s [plants]",
        settled as f64,
        settled >= share,
        &format!(">= {share}"),
    );
    rep.check("MC plants with a fault or a limit cycle", bad as f64, bad == 0, "0");
    rep.check(
        "MC plants where C1 beats mode 4 [plants]",
        better as f64,
        better >= share.min(nn),
        &format!(">= {share}"),
    );
}

fn margins(cp: &ControllerParams, rep: &mut Report) {
    let d = PlantParams::default();
    for (label, pp) in [
        (
            "beta 0.25 GPa, 400 kg",
            PlantParams {
                beta_e: 0.25e9,
                m: 400.0,
                ..d
            },
        ),
        (
            "beta 0.4 GPa, 600 kg",
            PlantParams {
                beta_e: 0.4e9,
                m: 600.0,
                ..d
            },
        ),
    ] {
        for case in [Case::One, Case::Three] {
            let r = simulate(case, cp, &pp, Master::GaussSeidel, &SensorParams::default(), 1);
            let l = format!("margin {label} case {}", case.number());
            rep.check(
                &format!("{l} hold p2p [m]"),
                r.hold_p2p(),
                r.hold_p2p() < 20e-6,
                "< 2e-5",
            );
            rep.check(
                &format!("{l} hold TV(u_v1) [1/s]"),
                r.hold_tv_u1(),
                r.hold_tv_u1() < 0.2,
                "< 0.2",
            );
            rep.check(
                &format!("{l} faults"),
                r.faults as f64,
                r.faults == 0 && r.complete(),
                "0",
            );
        }
    }
    for (label, pp) in [
        ("kv2 x0.5", PlantParams { kv2: 0.5 * d.kv2, ..d }),
        ("kv1 x0.7", PlantParams { kv1: 0.7 * d.kv1, ..d }),
        ("kv1 x1.3", PlantParams { kv1: 1.3 * d.kv1, ..d }),
    ] {
        let r = simulate(Case::One, cp, &pp, Master::GaussSeidel, &SensorParams::default(), 1);
        let l = format!("margin {label} case 1");
        rep.check(
            &format!("{l} RMS [m]"),
            r.rms_e(2.0, 7.0),
            r.complete() && r.rms_e(2.0, 7.0) <= 2e-3,
            "<= 2e-3",
        );
        rep.check(
            &format!("{l} max pressure [Pa]"),
            r.pressure_range().1,
            r.pressure_range().1 <= 20e6,
            "<= 2e7",
        );
        rep.check(
            &format!("{l} final F_hat error / 32 kN"),
            r.load_final_err(),
            r.load_final_err() <= 0.10,
            "<= 0.1",
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut cp = ControllerParams::default();
    let mut what = "all".to_string();
    let mut n_mc = 100;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--mode" => {
                i += 1;
                cp.mode = match args[i].as_str() {
                    "2" => Mode::C2,
                    "3" => Mode::C3,
                    "4" => Mode::Baseline,
                    _ => Mode::C1,
                };
            }
            "--set" => {
                i += 1;
                set(&mut cp, &args[i]);
            }
            "--plants" => {
                i += 1;
                n_mc = args[i].parse().expect("number of plants");
            }
            a => what = a.to_string(),
        }
        i += 1;
    }
    cp.validate().expect("controller parameters");
    let mut rep = Report { failed: 0 };
    let all = what == "all";
    if all || what == "nominal" {
        nominal(&cp, &mut rep);
    }
    if all || what == "sensing" {
        sensing_cases(&cp, &mut rep);
    }
    if all || what == "spool" {
        spool(&cp, &mut rep);
    }
    if all || what == "margins" {
        margins(&cp, &mut rep);
    }
    if what == "trace" {
        // Time trace of case 1 (every EVERY-th sample), for inspection.
        let every: usize = std::env::var("EVERY").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
        let master = if std::env::var("JACOBI").is_ok() {
            Master::Jacobi
        } else {
            Master::GaussSeidel
        };
        let sens = std::env::var("SENSING").unwrap_or_default();
        let c = with_sensing(&cp, &sens);
        let beta = std::env::var("BETA").ok().and_then(|s| s.parse().ok()).unwrap_or(1e9);
        let mass = std::env::var("MASS").ok().and_then(|s| s.parse().ok()).unwrap_or(400.0);
        let tau = std::env::var("TAU").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0);
        let kv1 = std::env::var("KV1").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
        let kv2 = std::env::var("KV2").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
        let ov = std::env::var("OVERLAP")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        let f_c = std::env::var("F_C").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0);
        let c_leak = std::env::var("C_LEAK").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0);
        let d = PlantParams::default();
        let pp = PlantParams {
            beta_e: beta,
            m: mass,
            tau_spool: tau,
            kv1: kv1 * d.kv1,
            kv2: kv2 * d.kv2,
            overlap: ov,
            F_c: f_c,
            C_leak: c_leak,
            ..d
        };
        let case = match std::env::var("CASE").as_deref() {
            Ok("2") => Case::Two,
            Ok("3") => Case::Three,
            _ => Case::One,
        };
        let r = simulate(case, &c, &pp, master, &sensing(&sens), 7);
        for s in r.samples.iter().step_by(every) {
            println!(
                "t {:.3} xd {:.5} e {:+.4} mm z1 {:+.4} mm v {:+.4} p1 {:5.2} p2 {:5.2} u1 {:+.4} u2 {:+.4} fhat {:7.0} p2d {:5.2} ov {:.4} {:.4}",
                s.t, s.x_d, (s.x - s.x_d) * 1e3, (s.x - s.out.x_r) * 1e3, s.v, s.p1 / 1e6, s.p2 / 1e6, s.out.u_v1, s.out.u_v2, s.out.f_hat, s.out.p2_d / 1e6, s.ov[0], s.ov[1]
            );
        }
        return;
    }
    if all || what == "mc" {
        monte_carlo(&cp, &mut rep, n_mc);
    }
    println!("{} target(s) failed", rep.failed);
    std::process::exit(i32::from(rep.failed > 0));
}
