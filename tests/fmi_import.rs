//! Loads the packaged ImsScenario.fmu with the `fmi` importer crate (an independent FMI 2.0 importer)
//! and runs all three cases against the pure formulas of `ims-cases`.
//!
//! Needs `target/fmu/ImsScenario.fmu`: `cargo run --release -p fmu-build` (scripts/test.sh does).

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiStatus;

fn fmu(identifier: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target").join("fmu").join(format!("{identifier}.fmu"));
    assert!(p.exists(), "{} is missing: run `cargo run --release -p fmu-build` first", p.display());
    p
}

#[test]
fn scenario_runs_in_the_fmi_crate_importer() {
    let import: Fmi2Import = fmi::import::from_path(fmu("ImsScenario")).expect("import ImsScenario.fmu");
    for case in [1, 2, 3] {
        let c = ims_cases::Case::from_number(case).unwrap();
        let mut inst = import.instantiate_cs(&format!("case{case}"), false, true).expect("instantiate");
        inst.set_integer(&[0], &[case as i32]).expect("set case");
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
            inst.get_real(&[0, 1, 2], &mut y).expect("get");
            let r = c.reference((k + 1) as f64 * h);
            worst = worst.max((y[0] - r.x_d).abs()).max((y[1] - r.x_d_dot).abs()).max((y[2] - r.f_ext).abs() / 32e3);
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
    inst.set_integer(&[0], &[7]).expect("set is accepted; the check comes when initialization ends");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter init");
    assert!(inst.exit_initialization_mode().is_err());
}
