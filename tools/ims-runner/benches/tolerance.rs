//! The plant's integrator tolerance: speed and accuracy of whole closed loops.
//! `cargo bench -p ims-runner --bench tolerance -- [--runs N] [--blocks B]`
//!
//! For each case (Gauss-Seidel, C1, 5 ms) and tolerance: CPU time per run (best block; the machine may be
//! shared) and, against a reference run at tolerance 1e-13, the largest deviation of the plant's position
//! and chamber pressures over the run and of the campaign's RMS(x - x_d).

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use ims_runner::fmu::Value;
use ims_runner::{Master, RunConfig, Runner, Trace};

#[derive(Parser)]
struct Args {
    #[arg(long, default_value_t = 30)]
    runs: usize,
    #[arg(long, default_value_t = 3)]
    blocks: usize,
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Ignored: cargo bench passes it.
    #[arg(long)]
    bench: bool,
}

const TOLERANCES: [f64; 7] = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
const REFERENCE: f64 = 1e-13;

fn cfg(case: i32, tol: f64) -> RunConfig {
    RunConfig {
        case,
        master: Master::GaussSeidel,
        step: 0.005,
        stop: None,
        scenario: Default::default(),
        plant: [("tolerance".to_owned(), Value::Number(tol))].into(),
        controller: [("mode".to_owned(), Value::Number(1.0))].into(),
        sensor: None,
        events: vec![],
        seed: 0,
        record: ["x", "x_d", "P1", "P2"].iter().map(|s| s.to_string()).collect(),
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn rms_e(t: &Trace) -> f64 {
    let (x, xd) = (t.get("x").unwrap(), t.get("x_d").unwrap());
    (x.iter().zip(xd).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn main() {
    let args = Args::parse();
    let dir = args
        .fmu_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu"));
    let mut runner = Runner::load(&dir).expect("load the FMUs");
    println!("| case | tolerance | CPU ms/run | runs/s/core | max abs x diff (m) | max abs P diff (Pa) | RMS(x-x_d) diff (m) |");
    println!("|---|---|---|---|---|---|---|");
    for case in [1, 2, 3] {
        let reference = runner.run(&cfg(case, REFERENCE)).expect("reference run");
        for tol in TOLERANCES {
            let c = cfg(case, tol);
            let tr = runner.run(&c).expect("run");
            let mut best = f64::INFINITY;
            let wall = Instant::now();
            for _ in 0..args.blocks {
                let t0 = cpu_seconds();
                for _ in 0..args.runs {
                    runner.run(&c).expect("run");
                }
                best = best.min((cpu_seconds() - t0) / args.runs as f64);
            }
            let _ = wall;
            let dx = max_diff(tr.get("x").unwrap(), reference.get("x").unwrap());
            let dp = max_diff(tr.get("P1").unwrap(), reference.get("P1").unwrap())
                .max(max_diff(tr.get("P2").unwrap(), reference.get("P2").unwrap()));
            let de = (rms_e(&tr) - rms_e(&reference)).abs();
            println!(
                "| {case} | {tol:e} | {:.3} | {:.0} | {dx:.2e} | {dp:.2e} | {de:.2e} |",
                best * 1e3,
                1.0 / best
            );
        }
    }
}
