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

/// Model exchange in the `fmi` importer: ImsPlant's six states integrated by the importer's own
/// classical Runge-Kutta (fixed 0.1 ms) with the valves held open, against the same plant in
/// co-simulation (its own Dormand-Prince at 1e-11); the nominals the importer's solver would scale with.
#[test]
fn plant_in_model_exchange_follows_co_simulation_in_the_fmi_crate_importer() {
    use fmi::fmi2::instance::ModelExchange;
    use fmi::EventFlags;

    let plant: Fmi2Import = fmi::import::from_path(fmu("ImsPlant")).expect("import plant");
    let p_in = [vr(&plant, "u_v1"), vr(&plant, "u_v2"), vr(&plant, "F_ext")];
    let u = [0.25, -0.25, -5e3];
    let x_vr = [vr(&plant, "x")];
    let t_end: f64 = 0.5;

    let mut cs = plant.instantiate_cs("cs", false, false).expect("instantiate cs");
    cs.setup_experiment(None, 0.0, None).expect("setup");
    cs.enter_initialization_mode().expect("enter init");
    cs.set_real(&p_in, &u).expect("set inputs");
    cs.exit_initialization_mode().expect("exit init");
    let h = 0.005;
    for k in 0..(t_end / h).round() as usize {
        cs.do_step(k as f64 * h, h, true).expect("step");
    }
    let mut x_cs = [0.0];
    cs.get_real(&x_vr, &mut x_cs).expect("get x");

    let mut me = plant.instantiate_me("me", false, false).expect("instantiate me");
    me.setup_experiment(None, 0.0, None).expect("setup");
    me.enter_initialization_mode().expect("enter init");
    me.set_real(&p_in, &u).expect("set inputs");
    me.exit_initialization_mode().expect("exit init");
    let mut flags = EventFlags::default();
    me.new_discrete_states(&mut flags).expect("initial event");
    assert_eq!(flags.next_event_time, None, "the plant has no time events");
    me.enter_continuous_time_mode().expect("continuous time");
    let mut nominal = [0.0; 6];
    me.get_nominals_of_continuous_states(&mut nominal).expect("nominals");
    assert_eq!(nominal, [0.6, 1.0, 20e6, 20e6, 1.0, 1.0]);
    let mut x = [0.0; 6];
    me.get_continuous_states(&mut x).expect("states");
    let f = |me: &mut fmi::fmi2::instance::InstanceME, t: f64, y: &[f64; 6]| {
        let mut d = [0.0; 6];
        me.set_time(t).expect("set time");
        me.set_continuous_states(y).expect("set states");
        me.get_derivatives(&mut d).expect("derivatives");
        d
    };
    let dt = 1e-4;
    let n = (t_end / dt).round() as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let k1 = f(&mut me, t, &x);
        let y2: [f64; 6] = std::array::from_fn(|i| x[i] + 0.5 * dt * k1[i]);
        let k2 = f(&mut me, t + 0.5 * dt, &y2);
        let y3: [f64; 6] = std::array::from_fn(|i| x[i] + 0.5 * dt * k2[i]);
        let k3 = f(&mut me, t + 0.5 * dt, &y3);
        let y4: [f64; 6] = std::array::from_fn(|i| x[i] + dt * k3[i]);
        let k4 = f(&mut me, t + dt, &y4);
        x = std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    me.set_continuous_states(&x).expect("set states");
    let mut x_me = [0.0];
    me.get_real(&x_vr, &mut x_me).expect("get x");
    assert!(x_cs[0] - 0.1 > 0.05, "the piston moved: x = {}", x_cs[0]);
    assert!(
        (x_me[0] - x_cs[0]).abs() <= 1e-6,
        "model exchange x = {} m, co-simulation x = {} m",
        x_me[0],
        x_cs[0]
    );
    me.terminate().expect("terminate");
}

/// The controller's and the scenario's time events as the `fmi` importer reads them.
#[test]
fn time_events_in_the_fmi_crate_importer() {
    use fmi::fmi2::instance::ModelExchange;
    use fmi::EventFlags;

    let ctrl: Fmi2Import = fmi::import::from_path(fmu("ImsController")).expect("import controller");
    let mut c = ctrl.instantiate_me("controller", false, false).expect("instantiate");
    c.setup_experiment(None, 0.0, None).expect("setup");
    c.enter_initialization_mode().expect("enter init");
    c.exit_initialization_mode().expect("exit init");
    let mut flags = EventFlags::default();
    let samples = [vr(&ctrl, "samples")];
    for k in 1..=20 {
        c.new_discrete_states(&mut flags).expect("event");
        let t_next = flags.next_event_time.expect("a next sample");
        assert!(
            (t_next - 0.005 * k as f64).abs() < 1e-12,
            "sample {k}: next event {t_next}"
        );
        c.enter_continuous_time_mode().expect("continuous time");
        c.set_time(t_next).expect("set time");
        c.enter_event_mode().expect("event mode");
    }
    let mut n = [0];
    c.get_integer(&samples, &mut n).expect("samples");
    assert_eq!(n, [20]);

    let scen: Fmi2Import = fmi::import::from_path(fmu("ImsScenario")).expect("import scenario");
    let mut s = scen.instantiate_me("scenario", false, false).expect("instantiate");
    s.setup_experiment(None, 0.0, None).expect("setup");
    s.enter_initialization_mode().expect("enter init");
    s.exit_initialization_mode().expect("exit init");
    let mut events = Vec::new();
    loop {
        s.new_discrete_states(&mut flags).expect("event");
        let Some(t) = flags.next_event_time else { break };
        events.push(t);
        s.enter_continuous_time_mode().expect("continuous time");
        s.set_time(t).expect("set time");
        s.enter_event_mode().expect("event mode");
    }
    assert_eq!(events, ims_cases::Case::One.breakpoints());
}
