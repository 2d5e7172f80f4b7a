//! Wall time of the longest fmi2DoStep calls of ImsPlant (the bound of the issue "every step returns
//! within 1 s"): `cargo run --release -p ims-plant-fmu --example worst_step`.

use std::time::Instant;

use ims_fmu::testing::Fmu;
use ims_fmu::Model;
use ims_plant_fmu::PlantModel;

fn main() {
    let vr = |name: &str| {
        PlantModel::info()
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.vr)
            .unwrap_or(0)
    };
    let inputs = [vr("u_v1"), vr("u_v2"), vr("F_ext")];
    for (what, h, u) in [
        ("h = 1e300, valves open", 1e300, 0.5),
        ("h = 1e300, valves closed", 1e300, 0.0),
        ("h = 1000 s, valves open (the internal step limit)", 1000.0, 0.5),
        ("h = 1e-16", 1e-16, 0.5),
    ] {
        let mut worst: f64 = 0.0;
        let mut status = 0;
        for _ in 0..3 {
            let p = Fmu::<PlantModel>::new(false);
            p.init();
            p.set_reals(&inputs, &[u, -u, -1e4]);
            let t0 = Instant::now();
            status = p.step(0.0, h);
            worst = worst.max(t0.elapsed().as_secs_f64());
        }
        println!(
            "ImsPlant fmi2DoStep(0, {what}): status {status}, worst of 3: {:.3} ms",
            worst * 1e3
        );
    }
}
