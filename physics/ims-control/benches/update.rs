//! Cost of one controller sample (`update`), for each structure and mode, at a representative
//! operating point in motion (planner active, adaptation active).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ims_control::{update, ControllerParams, Mode, Structure, VelocitySource};

#[path = "support/operating_point.rs"]
mod operating_point;

fn bench(c: &mut Criterion) {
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
        let (s, m) = operating_point::warmed(&p);
        c.bench_function(&format!("update/{name}"), |b| {
            b.iter(|| update(black_box(&p), black_box(&s), black_box(&m)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
