//! The operating point at which one update is measured (`benches/update.rs`, `examples/update_count.rs`): the
//! planner mid-move, the differences non-trivial, adaptation active.

use ims_control::{update, ControllerParams, ControllerState, Measurements};

/// The state after 50 samples of a reference rising 2 mm per sample from 0.3 m, and the measurements of the
/// sample to measure.
pub fn warmed(p: &ControllerParams) -> (ControllerState, Measurements) {
    let m0 = Measurements {
        x: 0.3,
        x_dot: 0.2,
        p1: 6e6,
        p2: 1.6e6,
        x_d: 0.3,
    };
    let mut s = ControllerState::new(p, &m0);
    for k in 0..50 {
        let m = Measurements {
            x_d: 0.3 + 0.002 * k as f64,
            ..m0
        };
        s = update(p, &s, &m).0;
    }
    (s, Measurements { x_d: 0.41, ..m0 })
}
