//! One hour of simulated closed loop (ImsController + ImsPlant, loaded from the packaged FMUs by the
//! `fmi` importer crate) under a Gauss-Seidel master that accumulates t += h: 720000 steps of 5 ms
//! with a repeating move between 0.1 m and 0.52 m and a load alternating between -10 kN and -32 kN.
//!
//! Every step commits exactly one control update, no fault appears, the piston stays inside the usable
//! stroke, and tracking and load estimation are as good in the last ten minutes as in the first.
//! Needs `target/fmu/*.fmu` (`cargo run --release -p fmu-build`); run in release (scripts/test.sh).

mod packaged;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use packaged::{fmu, vr};

/// Reference of the repeating 20 s cycle: hold 0.1 m, +0.3 m/s ramp to 0.52 m, hold, ramp back.
fn x_d(t: f64) -> f64 {
    let c = t % 20.0;
    let ramp = |t0: f64| (0.3 * (c - t0)).clamp(0.0, 0.42);
    0.1 + ramp(2.0) - ramp(10.0)
}

/// Load: -10 kN in even cycles, -32 kN in odd ones (it changes at the start of a cycle, at rest).
fn f_ext(t: f64) -> f64 {
    if ((t / 20.0).floor() as u64).is_multiple_of(2) {
        -10e3
    } else {
        -32e3
    }
}

/// Worst tracking error in the holds and worst relative load-estimate error at their ends, per cycle.
#[derive(Default, Clone, Copy, Debug)]
struct Cycle {
    hold_error: f64,
    load_error: f64,
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "an hour of simulation: scripts/test.sh runs it in release"
)]
fn one_hour_closed_loop_with_an_accumulating_master() {
    let ctrl: Fmi2Import = fmi::import::from_path(fmu("ImsController")).expect("import controller");
    let plant: Fmi2Import = fmi::import::from_path(fmu("ImsPlant")).expect("import plant");
    let mut c = ctrl.instantiate_cs("controller", false, false).expect("instantiate");
    let mut p = plant.instantiate_cs("plant", false, false).expect("instantiate");
    let p_in = [vr(&plant, "u_v1"), vr(&plant, "u_v2"), vr(&plant, "F_ext")];
    let p_out = [vr(&plant, "x"), vr(&plant, "x_dot"), vr(&plant, "P1"), vr(&plant, "P2")];
    let c_in = [
        vr(&ctrl, "x"),
        vr(&ctrl, "x_dot"),
        vr(&ctrl, "P1"),
        vr(&ctrl, "P2"),
        vr(&ctrl, "x_d"),
    ];
    let c_out = [vr(&ctrl, "u_v1"), vr(&ctrl, "u_v2"), vr(&ctrl, "F_hat")];
    let c_int = [vr(&ctrl, "fault"), vr(&ctrl, "samples")];
    p.set_real(&[p_in[2]], &[f_ext(0.0)]).expect("initial load");
    c.setup_experiment(None, 0.0, None).expect("setup");
    p.setup_experiment(None, 0.0, None).expect("setup");
    c.enter_initialization_mode().expect("init");
    p.enter_initialization_mode().expect("init");
    let (mut y, mut u, mut n) = ([0.0; 4], [0.0; 3], [0i32; 2]);
    p.get_real(&p_out, &mut y).expect("get");
    c.set_real(&c_in, &[y[0], y[1], y[2], y[3], x_d(0.0)]).expect("set");
    c.exit_initialization_mode().expect("exit");
    p.exit_initialization_mode().expect("exit");

    let h = 0.005;
    let steps = 720_000u64;
    let mut t = 0.0;
    let mut cycles = vec![Cycle::default(); 180];
    let (mut x_lo, mut x_hi) = (f64::MAX, f64::MIN);
    for k in 0..steps {
        // Gauss-Seidel: the plant's outputs at t go to the controller, its outputs at t to the plant.
        p.get_real(&p_out, &mut y).expect("plant outputs");
        let r = x_d(t);
        c.set_real(&c_in, &[y[0], y[1], y[2], y[3], r])
            .expect("controller inputs");
        c.get_real(&c_out, &mut u).expect("controller outputs");
        p.set_real(&p_in, &[u[0], u[1], f_ext(t)]).expect("plant inputs");
        c.do_step(t, h, true).expect("controller step");
        p.do_step(t, h, true).expect("plant step");
        c.get_integer(&c_int, &mut n).expect("fault, samples");
        assert_eq!(n[0], 0, "fault {} at t = {t} s", n[0]);
        assert_eq!(n[1] as u64, k + 1, "exactly one control update per step (t = {t} s)");
        x_lo = x_lo.min(y[0]);
        x_hi = x_hi.max(y[0]);
        let cyc = &mut cycles[(t / 20.0) as usize % 180];
        let phase = t % 20.0;
        if (6.0..10.0).contains(&phase) || (16.0..20.0).contains(&phase) {
            cyc.hold_error = cyc.hold_error.max((y[0] - r).abs());
        }
        if (9.0..10.0).contains(&phase) || (19.0..20.0).contains(&phase) {
            cyc.load_error = cyc.load_error.max((u[2] - f_ext(t)).abs() / f_ext(t).abs());
        }
        t += h;
    }
    // Drift of the accumulated time against k*h: what the sample grid must tolerate.
    let drift = (t - steps as f64 * h).abs();
    eprintln!(
        "x in [{x_lo}, {x_hi}] m; time drift {drift:e} s; first cycles {:?}; last {:?}",
        &cycles[..2],
        &cycles[178..]
    );
    assert!(drift > 0.0, "the master really accumulated rounding");
    assert!(
        x_lo >= 0.005 - 1e-3 && x_hi <= 0.595 + 1e-3,
        "x in [{x_lo}, {x_hi}]: outside the usable stroke"
    );
    let worst = |cs: &[Cycle], f: fn(&Cycle) -> f64| cs.iter().map(f).fold(0.0, f64::max);
    let (first, last) = (&cycles[..30], &cycles[150..]);
    for (name, f) in [
        ("hold error", (|c: &Cycle| c.hold_error) as fn(&Cycle) -> f64),
        ("load error", |c: &Cycle| c.load_error),
    ] {
        let (a, b) = (worst(first, f), worst(last, f));
        eprintln!("{name}: first 10 min {a:e}, last 10 min {b:e}");
        assert!(b <= 1.5 * a + 1e-9, "{name} grew from {a} to {b} over the hour");
    }
    assert!(
        worst(&cycles, |c| c.hold_error) < 1e-3,
        "position error in the holds above 1 mm"
    );
    assert!(
        worst(&cycles, |c| c.load_error) < 0.05,
        "load estimate off by more than 5 % at the end of a hold"
    );
}
