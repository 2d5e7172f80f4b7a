//! fmi2DoStep of ImsPlant performs no heap allocation (a counting global allocator proves it), and
//! neither does a master's set/get exchange at every step.

use ims_fmu::ffi::types::FMI2_OK;
use ims_fmu::testing::{allocations, CountingAllocator, Fmu};
use ims_plant_fmu::PlantModel;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn do_step_allocates_nothing() {
    let fmu = Fmu::<PlantModel>::new(false);
    fmu.init();
    let inputs = [0u32, 1, 2]; // u_v1, u_v2, F_ext
    let outputs = [3u32, 4, 5, 6, 7, 8, 9];
    let mut out = [0.0; 7];
    let (mut in_step, mut in_exchange) = (0, 0);
    let mut t = 0.0;
    for k in 0..1400 {
        let s = k as f64 * 0.005;
        let u = 0.3 * (2.0 * s).sin();
        let before = allocations();
        assert_eq!(
            fmu.set_reals(&inputs, &[u, -u, if s < 2.0 { 0.0 } else { -32e3 }]),
            FMI2_OK
        );
        assert_eq!(fmu.get_reals(&outputs, &mut out), FMI2_OK);
        let mid = allocations();
        assert_eq!(fmu.step(t, 0.005), FMI2_OK, "{}", fmu.last_error());
        in_step += allocations() - mid;
        in_exchange += mid - before;
        t += 0.005;
    }
    assert!(out.iter().all(|v| v.is_finite()));
    assert_eq!(in_step, 0, "heap allocations inside 1400 calls of fmi2DoStep");
    assert_eq!(in_exchange, 0, "heap allocations inside 1400 set/get exchanges");
}
