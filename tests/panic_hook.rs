//! A panic inside an FMU call reaches the FMI logger with its text and never the host's panic hook
//! (which prints to stderr). Its own test binary: it installs a process-wide hook first.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use ims_fmu::ffi::types::*;
use ims_fmu::testing::Fmu;
use ims_fmu::variables::Variable;
use ims_fmu::{Context, Model, ModelError, ModelInfo, Status, Values};
use serde::{Deserialize, Serialize};

static VARS: [Variable; 1] = [Variable::real_input("u", 0, 0.0).describe("a step with u = 13 panics")];

static INFO: ModelInfo = ModelInfo {
    identifier: "PanicTest",
    description: "test model",
    version: "1",
    variables: &VARS,
    start_time: 0.0,
    stop_time: 1.0,
    step_size: 0.1,
    tolerance: None,
    variable_step_size: true,
    documentation: "",
};

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Panicky;

impl Model for Panicky {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn new() -> Self {
        Panicky
    }
    fn calculate(&mut self, _v: &mut Values, _ctx: &mut Context) -> Result<(), ModelError> {
        Ok(())
    }
    fn exit_initialization(&mut self, _v: &mut Values, _ctx: &mut Context) -> Result<Status, ModelError> {
        Ok(Status::Ok)
    }
    fn do_step(&mut self, v: &mut Values, _ctx: &mut Context, _h: f64) -> Result<Status, ModelError> {
        let u = v.r(0);
        if u == 13.0 {
            panic!("unlucky input u = {u}");
        }
        Ok(Status::Ok)
    }
}

#[test]
fn a_panic_goes_to_the_fmi_logger_not_to_the_host() {
    let host_hook_calls = Arc::new(AtomicUsize::new(0));
    let seen = host_hook_calls.clone();
    std::panic::set_hook(Box::new(move |_| {
        seen.fetch_add(1, Ordering::SeqCst);
    }));
    let fmu = Fmu::<Panicky>::new(false);
    fmu.init();
    assert_eq!(fmu.set_real(0, 13.0), FMI2_OK);
    assert_eq!(fmu.step(0.0, 0.1), FMI2_FATAL);
    let fatal = fmu
        .log()
        .into_iter()
        .find(|e| e.status == FMI2_FATAL)
        .expect("a fatal message");
    assert!(fatal.message.contains("unlucky input u = 13"), "{}", fatal.message);
    assert!(
        fatal.message.contains("panic_hook.rs"),
        "the location is named: {}",
        fatal.message
    );
    assert_eq!(
        host_hook_calls.load(Ordering::SeqCst),
        0,
        "the host's hook (stderr) saw nothing"
    );
    // A panic outside any FMU call still reaches the host's hook.
    let _ = std::panic::catch_unwind(|| panic!("outside"));
    assert_eq!(host_hook_calls.load(Ordering::SeqCst), 1);
}
