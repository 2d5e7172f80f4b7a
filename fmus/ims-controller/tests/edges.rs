//! ImsController at the edges, through the C ABI: bounded steps, tiny steps, an accumulating master over
//! ten million steps, the step warnings, the plausibility faults and the clamped reference.
//! Variables are looked up by name in the FMU's table.

use ims_controller_fmu::ControllerModel;
use ims_fmu::ffi::{self, types::*};
use ims_fmu::testing::Fmu;
use ims_fmu::variables::VarType;
use ims_fmu::Model;

type C = Fmu<ControllerModel>;

fn vr(name: &str) -> u32 {
    ControllerModel::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn int(c: &C, name: &str) -> i32 {
    c.get_int(vr(name)).1
}

fn real(c: &C, name: &str) -> f64 {
    c.get_real(vr(name)).1
}

/// Inputs of a slowly moving, plausible cylinder at sample k.
fn inputs(k: u64) -> [f64; 5] {
    let s = k as f64 * 1e-3;
    [
        0.3 + 0.05 * s.sin(),
        0.05 * s.cos(),
        5e6 + 1e5 * s.sin(),
        3e6,
        0.3 + 0.1 * (1.0 - (2.0 * s).cos()),
    ]
}

fn set_inputs(c: &C, m: [f64; 5]) {
    let vrs = ["x", "x_dot", "P1", "P2", "x_d"].map(vr);
    assert_eq!(c.set_reals(&vrs, &m), FMI2_OK);
}

fn started() -> C {
    let c = C::new(false);
    c.setup();
    c.enter();
    set_inputs(&c, inputs(0));
    assert_eq!(c.exit(), FMI2_OK, "{}", c.last_error());
    c
}

fn last_time(c: &C) -> f64 {
    let mut t = f64::NAN;
    assert_eq!(
        unsafe { ffi::get_real_status::<ControllerModel>(c.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
        FMI2_OK
    );
    t
}

#[test]
fn a_step_beyond_the_update_limit_is_refused_at_once_and_changes_nothing() {
    for h in [1e300, 1e5, 600.0] {
        let c = started();
        let before: Vec<f64> = ["u_v1", "u_v2", "x_r", "F_hat"].iter().map(|n| real(&c, n)).collect();
        assert_eq!(c.step(0.0, h), FMI2_DISCARD, "h = {h}");
        let e = c.last_error();
        assert!(
            e.contains("100000") && e.contains("T_s = 0.005") && e.len() < 400,
            "{e}"
        );
        assert_eq!(last_time(&c), 0.0, "fmi2LastSuccessfulTime is the step's start");
        let after: Vec<f64> = ["u_v1", "u_v2", "x_r", "F_hat"].iter().map(|n| real(&c, n)).collect();
        assert_eq!(before, after);
        assert_eq!(int(&c, "samples"), 0);
    }
    // Just inside the limit: 100000 updates in one step are run.
    let c = started();
    assert_eq!(c.step(0.0, 100_000.0 * 0.005), FMI2_WARNING, "{}", c.last_error());
    assert_eq!(int(&c, "samples"), 100_000);
    // A step whose end is not a finite time is an argument error.
    let c = C::new(false);
    assert_eq!(
        unsafe { ffi::setup_experiment::<ControllerModel>(c.c, 0, 0.0, 1e308, 0, 0.0) },
        FMI2_OK
    );
    c.enter();
    assert_eq!(c.exit(), FMI2_OK);
    assert_eq!(c.step(1e308, 1e308), FMI2_ERROR);
    assert!(c.last_error().contains("invalid argument"), "{}", c.last_error());
}

#[test]
fn tiny_steps_commit_nothing_and_spoil_nothing() {
    let c = started();
    let mut t = 0.0;
    for k in 0..200u64 {
        set_inputs(&c, inputs(k));
        for _ in 0..3 {
            assert_eq!(c.step(t, 1e-16), FMI2_OK);
            t += 1e-16;
        }
        assert_eq!(int(&c, "samples"), k as i32, "a tiny step commits no update");
        assert_eq!(c.step(t, 0.005), FMI2_OK, "{}", c.last_error());
        t += 0.005;
        assert_eq!(int(&c, "samples"), k as i32 + 1);
    }
}

/// Steps of `h` with an accumulating (`t += h`) or an exact (`t = k*h`) master, in lockstep.
#[test]
#[cfg_attr(debug_assertions, ignore = "ten million steps: scripts/test.sh runs it in release")]
fn ten_million_accumulated_steps_stay_on_the_sample_grid() {
    let steps: u64 = std::env::var("IMS_GRID_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let h = 0.005;
    let (acc, exact) = (started(), started());
    let u = [vr("u_v1"), vr("u_v2")];
    let samples = vr("samples");
    let mut t = 0.0;
    let (mut pa, mut pe, mut post) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    let mut worst_drift: f64 = 0.0;
    for k in 0..steps {
        let m = inputs(k);
        set_inputs(&acc, m);
        set_inputs(&exact, m);
        // Same-instant feedthrough: the outputs read after setting the inputs are this sample's.
        acc.get_reals(&u, &mut pa);
        exact.get_reals(&u, &mut pe);
        assert_eq!(
            acc.step(t, h),
            FMI2_OK,
            "accumulating master at k = {k}, t = {t}: {}",
            acc.last_error()
        );
        assert_eq!(exact.step(k as f64 * h, h), FMI2_OK, "exact master at k = {k}");
        acc.get_reals(&u, &mut post);
        assert_eq!(pa, post, "the preview at t = {t} is what the step committed");
        assert_eq!(pa, pe, "accumulating and exact masters agree at k = {k}");
        if k % 1000 == 999 {
            assert_eq!(
                acc.get_int(samples).1 as u64,
                k + 1,
                "one update per step up to k = {k}"
            );
        }
        t += h;
        worst_drift = worst_drift.max((t - (k + 1) as f64 * h).abs());
    }
    assert_eq!(acc.get_int(samples).1 as u64, steps);
    assert_eq!(exact.get_int(samples).1 as u64, steps);
    assert!(
        acc.log().iter().all(|e| e.status == FMI2_OK),
        "no warning: {:?}",
        acc.last_error()
    );
    eprintln!("{steps} steps: accumulated time drifted up to {worst_drift:e} s from k*h");
}

#[test]
fn step_warnings_say_h_t_s_and_the_updates_once() {
    let run = |h: f64, n: usize| {
        let c = started();
        let mut t = 0.0;
        for k in 0..n {
            set_inputs(&c, inputs(k as u64));
            assert!(c.step(t, h) <= FMI2_WARNING);
            t += h;
        }
        c.log()
            .into_iter()
            .filter(|e| e.status == FMI2_WARNING)
            .map(|e| e.message)
            .collect::<Vec<_>>()
    };
    let w = run(0.01, 50);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("h = 0.01 s") && w[0].contains("T_s = 0.005 s") && w[0].contains("ran 2 control updates"),
        "{}",
        w[0]
    );
    let w = run(0.003, 100);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("not a multiple of T_s = 0.005 s") && w[0].contains("h = 0.003 s"),
        "{}",
        w[0]
    );
    assert!(
        run(0.001, 100).is_empty(),
        "steps that divide T_s keep every sample on a communication point"
    );
    assert!(run(0.005, 100).is_empty());
}

/// Runs `n` samples of 5 ms with `m(k)`; returns (fault, u_v1, u_v2) per sample and the warnings.
fn drive(c: &C, k0: u64, n: u64, m: impl Fn(u64) -> [f64; 5]) -> (Vec<(i32, f64, f64)>, Vec<String>) {
    c.clear();
    let mut out = Vec::new();
    for k in k0..k0 + n {
        set_inputs(c, m(k));
        let _ = c.step(k as f64 * 0.005, 0.005);
        out.push((int(c, "fault"), real(c, "u_v1"), real(c, "u_v2")));
    }
    let w = c
        .log()
        .into_iter()
        .filter(|e| e.status == FMI2_WARNING)
        .map(|e| e.message)
        .collect();
    (out, w)
}

#[test]
fn pressures_in_another_unit_are_caught_within_a_tenth_of_a_second() {
    for (scale, unit) in [(1e-5, "bar"), (1e-6, "MPa"), (1e-3, "kPa")] {
        let c = started();
        let (ok, _) = drive(&c, 0, 200, inputs);
        assert!(ok.iter().all(|s| s.0 == 0));
        let scaled = |k: u64| {
            let mut m = inputs(k);
            m[2] *= scale;
            m[3] *= scale;
            m
        };
        let (run, warnings) = drive(&c, 200, 40, scaled);
        let first = run.iter().position(|s| s.0 == 6).expect("fault 6");
        assert!(
            (first + 1) as f64 * 0.005 <= 0.1,
            "{unit}: detected after {} samples",
            first + 1
        );
        assert!(
            run[first..].iter().all(|s| s.0 == 6 && s.1 == 0.0 && s.2 == 0.0),
            "{unit}: valves closed while it lasts"
        );
        assert!(
            warnings.iter().any(|w| w.contains("'P1'") && w.contains(unit)),
            "{unit}: {warnings:?}"
        );
        // Pa again: control resumes at the next sample.
        let (back, _) = drive(&c, 240, 5, inputs);
        assert_eq!(back[0].0, 0, "{unit}: recovery");
    }
}

/// A case of wrong measurements: its name, how it spoils the inputs [x, x_dot, P1, P2, x_d], the fault
/// code and a word the message must contain.
type Spoiled = (&'static str, fn([f64; 5]) -> [f64; 5], i32, &'static str);

#[test]
fn implausible_positions_and_velocities_are_faults_naming_the_input() {
    let cases: [Spoiled; 4] = [
        (
            "mm",
            |mut m| {
                m[0] *= 1000.0;
                m
            },
            7,
            "mm",
        ),
        (
            "x = -5 m",
            |mut m| {
                m[0] = -5.0;
                m
            },
            4,
            "'x' = -5",
        ),
        (
            "x_dot = 1e6",
            |mut m| {
                m[1] = 1e6;
                m
            },
            5,
            "'x_dot' = 1e+06",
        ),
        (
            "x 30 mm off between samples",
            |mut m| {
                m[0] += 0.03;
                m
            },
            7,
            "moved at",
        ),
    ];
    for (what, f, code, text) in cases {
        let c = started();
        drive(&c, 0, 100, inputs);
        let (run, warnings) = drive(&c, 100, 3, |k| f(inputs(k)));
        assert_eq!(run[0].0, code, "{what}: {warnings:?}");
        assert_eq!((run[0].1, run[0].2), (0.0, 0.0), "{what}: valves closed");
        assert!(warnings.iter().any(|w| w.contains(text)), "{what}: {warnings:?}");
        let (back, _) = drive(&c, 103, 3, inputs);
        // A jump back is itself implausible motion: the sample after it is plausible again.
        assert_eq!(back[back.len() - 1].0, 0, "{what}: recovery");
    }
}

#[test]
fn an_overload_is_told_apart_from_a_sensor_fault() {
    // Defaults: Ps = 200 bar, P_margin = 50 bar. 300 bar is an overload (fault 8), 1e9 Pa or -1 MPa cannot
    // come from the circuit (fault 3).
    let cases: [(&str, f64, i32, &str); 3] = [
        ("P1 = 300 bar", 3e7, 8, "overload"),
        ("P1 = 1e9 Pa", 1e9, 3, "sensor fault or wrong unit"),
        ("P1 = -1 MPa", -1e7, 3, "sensor fault or wrong unit"),
    ];
    for (what, p1, code, text) in cases {
        let c = started();
        drive(&c, 0, 100, inputs);
        let (run, warnings) = drive(&c, 100, 3, |k| {
            let mut m = inputs(k);
            m[2] = p1;
            m
        });
        assert!(
            run.iter().all(|s| s.0 == code && s.1 == 0.0 && s.2 == 0.0),
            "{what}: {run:?}"
        );
        assert_eq!(warnings.len(), 1, "{what}: logged once when it begins: {warnings:?}");
        assert!(warnings[0].contains(text), "{what}: {}", warnings[0]);
        if code == 8 {
            // The capacity that was exceeded, in N: A1*(Ps - Pt) of the default cylinder.
            assert!(warnings[0].contains("A1*(Ps - Pt) = 125326"), "{}", warnings[0]);
        }
        let (back, _) = drive(&c, 103, 2, inputs);
        assert_eq!(back[0].0, 0, "{what}: recovery at the next plausible sample");
    }
}

#[test]
fn a_reference_outside_the_usable_stroke_is_clamped_with_one_warning() {
    let c = started();
    drive(&c, 0, 10, inputs);
    let (run, warnings) = drive(&c, 10, 400, |k| {
        let mut m = inputs(k);
        m[4] = if k < 200 { 0.7 } else { 50.0 };
        m
    });
    assert!(run.iter().all(|s| s.0 == 0), "no fault");
    assert_eq!(warnings.len(), 1, "one warning per excursion: {warnings:?}");
    assert!(
        warnings[0].contains("'x_d' = 0.7 m") && warnings[0].contains("0.595"),
        "{}",
        warnings[0]
    );
    assert!(real(&c, "x_r") <= 0.595);
    drive(&c, 410, 10, inputs);
    let (_, again) = drive(&c, 420, 10, |k| {
        let mut m = inputs(k);
        m[4] = -1.0;
        m
    });
    assert_eq!(again.len(), 1, "a new excursion warns again: {again:?}");
}

#[test]
fn plausible_measurements_never_fault() {
    let c = started();
    let (run, w) = drive(&c, 0, 4000, inputs);
    assert!(run.iter().all(|s| s.0 == 0), "{w:?}");
    let _ = VarType::Real;
}
