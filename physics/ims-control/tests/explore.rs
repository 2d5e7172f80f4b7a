mod common;
use common::*;
use ims_cases::Case;
use ims_control::*;

#[test]
#[ignore]
fn explore() {
    for (name, cp) in [
        ("robust", ControllerParams::default()),
        ("printed", ControllerParams::printed()),
    ] {
        for master in [Master::GaussSeidel, Master::Jacobi] {
            for mode in [Mode::C1, Mode::C2, Mode::C3] {
                for case in [Case::One, Case::Two, Case::Three] {
                    let r = simulate(case, &cp.with_mode(mode), master);
                    let fin = r.samples.last().unwrap();
                    println!(
                        "{name} {master:?} {mode:?} case{} rms[2,7]={:.3e} maxv={:.3} fhat_end={:.0} err_end={:.2e} p1[{:.2e},{:.2e}] p2[{:.2e},{:.2e}] faults={}",
                        case.number(),
                        r.rms(2.0, 7.0, |s| s.out.z1),
                        r.max_abs(0.0, 10.0, |s| s.v),
                        fin.out.f_hat,
                        fin.x - fin.x_d,
                        r.samples.iter().map(|s| s.p1).fold(f64::INFINITY, f64::min),
                        r.samples.iter().map(|s| s.p1).fold(0.0, f64::max),
                        r.samples.iter().map(|s| s.p2).fold(f64::INFINITY, f64::min),
                        r.samples.iter().map(|s| s.p2).fold(0.0, f64::max),
                        r.faults
                    );
                }
            }
        }
    }
}

#[test]
#[ignore]
fn trace() {
    let which = std::env::var("TRACE").unwrap_or_default();
    let mut cp = if which.contains("printed") {
        ControllerParams::printed()
    } else {
        ControllerParams::default()
    };
    if let Ok(w) = std::env::var("W3") {
        cp.arc.w3 = w.parse().unwrap();
    }
    if let Ok(w) = std::env::var("G3") {
        cp.arc.gamma[2] = w.parse().unwrap();
    }
    let mode = if which.contains("C2") {
        Mode::C2
    } else if which.contains("C3") {
        Mode::C3
    } else {
        Mode::C1
    };
    let case = if which.contains("case2") {
        Case::Two
    } else if which.contains("case3") {
        Case::Three
    } else {
        Case::One
    };
    let master = if which.contains("jac") {
        Master::Jacobi
    } else {
        Master::GaussSeidel
    };
    let r = simulate(case, &cp.with_mode(mode), master);
    let (t0, t1) = (
        std::env::var("T0").map(|s| s.parse().unwrap()).unwrap_or(0.0),
        std::env::var("T1").map(|s| s.parse().unwrap()).unwrap_or(99.0),
    );
    let every: usize = std::env::var("EVERY").map(|s| s.parse().unwrap()).unwrap_or(10);
    for (i, s) in r.samples.iter().enumerate() {
        if s.t < t0 || s.t > t1 || i % every != 0 {
            continue;
        }
        println!("t={:.3} xd={:.4} xr={:.4} x={:.4} v={:.3} xrd={:.3} xrdd={:.3} p1={:.2e} p2={:.2e} p2d={:.2e} u1={:.3} u2={:.3} fhat={:.0} z1={:.2e} z2={:.2e} z3={:.2e}",
            s.t, s.x_d, s.out.x_r, s.x, s.v, s.out.x_r_dot, s.out.x_r_ddot, s.p1, s.p2, s.out.p2_d, s.out.u_v1, s.out.u_v2, s.out.f_hat, s.out.z1, s.out.z2, s.out.z3);
    }
}

#[test]
#[ignore]
fn sweep_printed() {
    for g3 in [300.0, 600.0, 1000.0, 1500.0, 2500.0, 4500.0] {
        for w3 in [0.0, 3e-11, 1e-10, 3e-10] {
            let mut cp = ControllerParams::printed();
            cp.arc.gamma[2] = g3;
            cp.arc.w3 = w3;
            let r = simulate(Case::One, &cp, Master::GaussSeidel);
            let enter = r
                .samples
                .iter()
                .find(|s| s.t >= 2.0 && (s.out.f_hat + 32e3).abs() <= 1600.0)
                .map(|s| s.t);
            let worst = enter.map(|e| {
                r.window(e, 99.0)
                    .map(|s| (s.out.f_hat + 32e3).abs() / 32e3)
                    .fold(0.0, f64::max)
            });
            let r2 = simulate(Case::One, &cp.with_mode(Mode::C2), Master::GaussSeidel);
            println!(
                "g3={g3} w3={w3:e}: enter {:?} worst {:?} rms C1 {:.3e} C2 {:.3e} maxv {:.3}",
                enter.map(|e| e - 2.0),
                worst,
                r.rms(2.0, 7.0, |s| s.out.z1),
                r2.rms(2.0, 7.0, |s| s.out.z1),
                r.max_abs(0.0, 9.0, |s| s.v)
            );
        }
    }
}
