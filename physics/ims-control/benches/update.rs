//! Cost of one controller sample (`update`), for each structure and mode, at a representative
//! operating point in motion (planner active, adaptation active).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ims_control::{update, ControllerParams, ControllerState, Measurements, Mode, Structure, VelocitySource};

fn bench(c: &mut Criterion) {
    let m0 = Measurements {
        x: 0.3,
        x_dot: 0.2,
        p1: 6e6,
        p2: 1.6e6,
        x_d: 0.3,
    };
    for (name, p) in [
        ("flow_c1", ControllerParams::default()),
        (
            "flow_c1_estimated_velocity",
            ControllerParams {
                velocity_source: VelocitySource::Estimated,
                ..ControllerParams::default()
            },
        ),
        ("baseline_mode4", ControllerParams::default().with_mode(Mode::Baseline)),
        (
            "delay_robust_c1",
            ControllerParams {
                structure: Structure::DelayRobust,
                ..ControllerParams::default()
            },
        ),
        ("printed_c1", ControllerParams::printed()),
        (
            "delay_robust_c3",
            ControllerParams {
                structure: Structure::DelayRobust,
                ..ControllerParams::default()
            }
            .with_mode(Mode::C3),
        ),
    ] {
        // Warm the state up so the planner is mid-move and the differences are non-trivial.
        let mut s = ControllerState::new(&p, &m0);
        for k in 0..50 {
            let m = Measurements {
                x_d: 0.3 + 0.002 * k as f64,
                ..m0
            };
            s = update(&p, &s, &m).0;
        }
        let m = Measurements { x_d: 0.41, ..m0 };
        c.bench_function(&format!("update/{name}"), |b| {
            b.iter(|| update(black_box(&p), black_box(&s), black_box(&m)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
