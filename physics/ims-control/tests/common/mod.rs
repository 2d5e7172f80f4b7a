//! The closed-loop harness of `examples/evaluate` as the paper-claim tests run it: ideal sensors, the
//! default plant, a Gauss-Seidel or a Jacobi (one sample of delay) master.
// Each test crate uses a different part of it.
#![allow(dead_code, unused_imports)]

#[path = "../../examples/evaluate/harness.rs"]
mod harness;

pub use harness::{Master, Run, Sample};
use ims_cases::Case;
use ims_control::ControllerParams;
use ims_hydraulics::PlantParams;
use ims_sensor::SensorParams;

/// Runs `case` to its stop time at the controller's T_s. Panics (a test failure) on invalid controller
/// parameters or a plant solver error.
pub fn simulate(case: Case, cp: &ControllerParams, master: Master) -> Run {
    simulate_with(case, &|t| case.reference(t), cp, &PlantParams::default(), master)
}

/// Runs `case`'s length with the reference and load of `reference(t)` on the plant `pp`.
pub fn simulate_with(
    case: Case,
    reference: &dyn Fn(f64) -> ims_cases::Reference,
    cp: &ControllerParams,
    pp: &PlantParams,
    master: Master,
) -> Run {
    cp.validate().expect("controller parameters");
    let r = harness::simulate_with(case, reference, cp, pp, master, &SensorParams::default(), 0);
    assert!(r.complete(), "{case:?} {master:?}: the plant's integrator failed");
    r
}
