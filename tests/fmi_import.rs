//! Loads the packaged ImsScenario.fmu with the `fmi` importer crate (an independent FMI 2.0 importer)
//! and runs all three cases against the pure formulas of `ims-cases`.
//!
//! Needs `target/fmu/ImsScenario.fmu`: `cargo run --release -p fmu-build` (scripts/test.sh does).

mod packaged;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiStatus;
use packaged::{fmu, vr};

#[test]
fn scenario_runs_in_the_fmi_crate_importer() {
    let import: Fmi2Import = fmi::import::from_path(fmu("ImsScenario")).expect("import ImsScenario.fmu");
    let outputs = [vr(&import, "x_d"), vr(&import, "x_d_dot"), vr(&import, "F_ext")];
    for case in [1, 2, 3] {
        let c = ims_cases::Case::from_number(case).unwrap();
        let mut inst = import
            .instantiate_cs(&format!("case{case}"), false, true)
            .expect("instantiate");
        inst.set_integer(&[vr(&import, "case")], &[case as i32])
            .expect("set case");
        inst.setup_experiment(None, 0.0, None).expect("setup");
        inst.enter_initialization_mode().expect("enter init");
        inst.exit_initialization_mode().expect("exit init");
        let h = 0.005;
        let n = (c.stop_time() / h).round() as usize;
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        for k in 0..n {
            inst.do_step(t, h, true).expect("step");
            t += h;
            let mut y = [0.0; 3];
            inst.get_real(&outputs, &mut y).expect("get");
            let r = c.reference((k + 1) as f64 * h);
            worst = worst
                .max((y[0] - r.x_d).abs())
                .max((y[1] - r.x_d_dot).abs())
                .max((y[2] - r.f_ext).abs() / 32e3);
        }
        assert!(worst <= 1e-12, "case {case}: worst deviation {worst}");
        // FMU state through the importer: serialize, restore, replay.
        let state = inst.get_fmu_state().expect("get state");
        let bytes = inst.serialize_fmu_state(&state).expect("serialize");
        let restored = inst.deserialize_fmu_state(&bytes).expect("deserialize");
        assert!(inst.set_fmu_state(&restored).ok().is_ok());
        inst.terminate().expect("terminate");
    }
}

#[test]
fn scenario_rejects_an_unknown_case_in_the_fmi_crate_importer() {
    let import: Fmi2Import = fmi::import::from_path(fmu("ImsScenario")).expect("import");
    let mut inst = import.instantiate_cs("bad", false, true).expect("instantiate");
    inst.set_integer(&[vr(&import, "case")], &[7])
        .expect("set is accepted; the check comes when initialization ends");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter init");
    assert!(inst.exit_initialization_mode().is_err());
}

/// Case 1 in closed loop entirely inside the `fmi` importer (a second, independent importer besides
/// fmpy), Jacobi master: the load estimate claim holds.
#[test]
fn closed_loop_case_1_in_the_fmi_crate_importer() {
    let scen: Fmi2Import = fmi::import::from_path(fmu("ImsScenario")).expect("import scenario");
    let ctrl: Fmi2Import = fmi::import::from_path(fmu("ImsController")).expect("import controller");
    let plant: Fmi2Import = fmi::import::from_path(fmu("ImsPlant")).expect("import plant");
    let mut s = scen.instantiate_cs("scenario", false, false).expect("instantiate");
    let mut c = ctrl.instantiate_cs("controller", false, false).expect("instantiate");
    let mut p = plant.instantiate_cs("plant", false, false).expect("instantiate");
    let s_out = [vr(&scen, "x_d"), vr(&scen, "F_ext")];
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
    s.set_integer(&[vr(&scen, "case")], &[1]).expect("case");
    c.set_integer(&[vr(&ctrl, "mode")], &[1]).expect("mode");
    s.setup_experiment(None, 0.0, None).expect("setup");
    c.setup_experiment(None, 0.0, None).expect("setup");
    p.setup_experiment(None, 0.0, None).expect("setup");
    s.enter_initialization_mode().expect("init");
    c.enter_initialization_mode().expect("init");
    p.enter_initialization_mode().expect("init");
    let (mut sv, mut y, mut u) = ([0.0; 2], [0.0; 4], [0.0; 3]);
    s.get_real(&s_out, &mut sv).expect("get");
    p.set_real(&p_in, &[0.0, 0.0, sv[1]]).expect("set");
    p.get_real(&p_out, &mut y).expect("get");
    c.set_real(&c_in, &[y[0], y[1], y[2], y[3], sv[0]]).expect("set");
    s.exit_initialization_mode().expect("exit");
    c.exit_initialization_mode().expect("exit");
    p.exit_initialization_mode().expect("exit");
    let h = 0.005;
    let mut t = 0.0;
    let mut entered: Option<f64> = None;
    let mut worst_after: f64 = 0.0;
    for _ in 0..1400 {
        // Jacobi: exchange at t, then every FMU steps.
        s.get_real(&s_out, &mut sv).expect("get");
        p.get_real(&p_out, &mut y).expect("get");
        c.get_real(&c_out, &mut u).expect("get");
        if t >= 2.0 - 1e-9 {
            let err = (u[2] - sv[1]).abs() / 32e3;
            if entered.is_none() && err <= 0.05 {
                entered = Some(t - 2.0);
            }
            if entered.is_some() {
                worst_after = worst_after.max(err);
            }
        }
        p.set_real(&p_in, &[u[0], u[1], sv[1]]).expect("set");
        c.set_real(&c_in, &[y[0], y[1], y[2], y[3], sv[0]]).expect("set");
        p.do_step(t, h, true).expect("plant step");
        c.do_step(t, h, true).expect("controller step");
        s.do_step(t, h, true).expect("scenario step");
        t += h;
    }
    let entered = entered.expect("F_hat never entered the 5 % band");
    assert!(entered <= 1.5, "F_hat entered the band {entered} s after the step");
    assert!(
        worst_after <= 0.10,
        "worst F_hat error after entering the band: {worst_after}"
    );
}
