//! Wall time of the longest fmi2DoStep calls of ImsController (the bound of the issue "every step
//! returns within 1 s"): `cargo run --release -p ims-controller-fmu --example worst_step`.

use std::time::Instant;

use ims_controller_fmu::ControllerModel;
use ims_fmu::testing::Fmu;

fn main() {
    for (what, h) in [
        ("h = 1e300 (refused)", 1e300),
        ("h = 1e5 s (refused)", 1e5),
        ("h = 500 s (100000 updates, the limit)", 500.0),
    ] {
        let mut worst: f64 = 0.0;
        let mut status = 0;
        for _ in 0..5 {
            let c = Fmu::<ControllerModel>::new(false);
            c.init();
            let t0 = Instant::now();
            status = c.step(0.0, h);
            worst = worst.max(t0.elapsed().as_secs_f64());
        }
        println!(
            "ImsController fmi2DoStep(0, {what}): status {status}, worst of 5: {:.3} ms",
            worst * 1e3
        );
    }
}
