//! Runs per second of the native runner on Case 1 (1400 steps of 5 ms), one core:
//! `cargo bench -p ims-runner --bench runs -- [--runs N] [--master gauss-seidel|jacobi] [--tolerance T]`.
//!
//! Prints the best and median per-run time over repeated blocks (the machine is shared: the best block is
//! the least disturbed). Needs target/fmu (`cargo run --release -p fmu-build`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use ims_runner::{Master, RunConfig, Runner};

#[derive(Parser)]
struct Args {
    /// Runs per block.
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Blocks.
    #[arg(long, default_value_t = 5)]
    blocks: usize,
    #[arg(long, default_value = "gauss-seidel")]
    master: String,
    /// The plant's integrator tolerance (the FMU's default if absent).
    #[arg(long)]
    tolerance: Option<f64>,
    /// Record the signals the campaign metrics use (t, x, x_d, P1, P2, fault, F_hat).
    #[arg(long)]
    record: bool,
    /// Directory of the packaged FMUs (default: the workspace's target/fmu).
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Ignored: cargo bench passes it.
    #[arg(long)]
    bench: bool,
}

fn main() {
    let args = Args::parse();
    let master = match args.master.as_str() {
        "jacobi" => Master::Jacobi,
        _ => Master::GaussSeidel,
    };
    let mut cfg = RunConfig {
        case: 1,
        master,
        step: 0.005,
        stop: None,
        scenario: Default::default(),
        plant: Default::default(),
        controller: [("mode".to_owned(), ims_runner::fmu::Value::Number(1.0))].into(),
        sensor: None,
        events: vec![],
        seed: 0,
        record: vec![],
    };
    if let Some(tol) = args.tolerance {
        cfg.plant
            .insert("tolerance".into(), ims_runner::fmu::Value::Number(tol));
    }
    if args.record {
        cfg.record = ["t", "x", "x_d", "P1", "P2", "fault", "F_hat"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    let fmu_dir = args
        .fmu_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu"));
    let t0 = Instant::now();
    let mut runner = Runner::load(&fmu_dir).expect("load the FMUs");
    let load = t0.elapsed().as_secs_f64();
    runner.run(&cfg).expect("warm-up run");
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..args.blocks {
        let (t, c) = (Instant::now(), cpu_seconds());
        for _ in 0..args.runs {
            runner.run(&cfg).expect("run");
        }
        wall.push(t.elapsed().as_secs_f64() / args.runs as f64);
        cpu.push((cpu_seconds() - c) / args.runs as f64);
    }
    let (wall_best, wall_median) = best_and_median(&mut wall);
    let (cpu_best, cpu_median) = best_and_median(&mut cpu);
    println!(
        "case 1, {}, plant tolerance {}, record {}: load {:.1} ms; per run: wall best {:.3} ms ({:.0} runs/s), \
         median {:.3} ms; CPU best {:.3} ms ({:.0} runs/s per core), median {:.3} ms; {} blocks of {} runs",
        args.master,
        args.tolerance.map_or("default".to_string(), |t| format!("{t:e}")),
        args.record,
        load * 1e3,
        wall_best * 1e3,
        1.0 / wall_best,
        wall_median * 1e3,
        cpu_best * 1e3,
        1.0 / cpu_best,
        cpu_median * 1e3,
        args.blocks,
        args.runs
    );
}

fn best_and_median(v: &mut [f64]) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

/// CPU time of this process \[s\]: on a shared machine it counts only the cycles the runs got.
fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}
