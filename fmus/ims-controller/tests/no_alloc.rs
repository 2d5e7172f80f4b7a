//! fmi2DoStep of ImsController performs no heap allocation (a counting global allocator proves it), and
//! neither does the matching fmi2SetReal/fmi2GetReal exchange of a master at every step.

use ims_controller_fmu::ControllerModel;
use ims_fmu::ffi::types::FMI2_OK;
use ims_fmu::testing::{allocations, CountingAllocator, Fmu};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn do_step_allocates_nothing() {
    let fmu = Fmu::<ControllerModel>::new(false);
    fmu.init();
    let inputs = [0u32, 1, 2, 3, 4]; // x, x_dot, P1, P2, x_d
    let outputs = [5u32, 6, 7, 8, 9, 10];
    let mut out = [0.0; 6];
    let mut t = 0.0;
    let mut in_step = 0;
    let mut in_exchange = 0;
    for k in 0..2000 {
        let s = k as f64 * 1e-3;
        let x = 0.1 + 0.2 * s.sin();
        let vals = [x, 0.2 * s.cos(), 5e6, 3e6, 0.1 + 0.25 * (1.0 - (0.7 * s).cos())];
        let before = allocations();
        assert_eq!(fmu.set_reals(&inputs, &vals), FMI2_OK);
        assert_eq!(fmu.get_reals(&outputs, &mut out), FMI2_OK);
        let mid = allocations();
        assert_eq!(fmu.step(t, 0.005), FMI2_OK);
        in_step += allocations() - mid;
        in_exchange += mid - before;
        t += 0.005;
    }
    assert!(out.iter().all(|v| v.is_finite()));
    assert_eq!(in_step, 0, "heap allocations inside 2000 calls of fmi2DoStep");
    assert_eq!(in_exchange, 0, "heap allocations inside 2000 set/get exchanges");
}
