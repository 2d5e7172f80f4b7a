//! A fixed number of controller updates at the operating point of `benches/update.rs` (flow_c1), for
//! counting instructions, which unlike the time does not depend on what else the machine runs:
//!
//! ```text
//! cargo build --release -p ims-control --example update_count
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/update_count 1000
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/update_count 11000
//! ```
//! The difference of the two `I refs` over 10,000 is the instructions per update.

use ims_control::{update, ControllerParams};
use std::hint::black_box;

#[path = "../benches/support/operating_point.rs"]
mod operating_point;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let p = ControllerParams::default();
    let (s, m) = operating_point::warmed(&p);
    let mut sum = 0.0;
    for _ in 0..n {
        sum += black_box(update(black_box(&p), black_box(&s), black_box(&m))).1.u_v1;
    }
    println!("{n} updates, sum of u_v1 {sum}");
}
