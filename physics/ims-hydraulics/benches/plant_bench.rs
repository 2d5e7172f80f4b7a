//! Wall time of 7 s of simulated time at 5 ms communication steps (the open-loop Case-1
//! profile: valve bumps and a -32 kN load step) and rhs evaluations per simulated second.
//! A plain bench binary (no criterion) keeps the build lean.
//!
//! cargo bench -p ims-hydraulics --bench plant_bench [-- <tol> <tau_spool> <profile>]

use ims_hydraulics::profiles::{by_name, COMM_STEP};
use ims_hydraulics::{Plant, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // cargo bench passes "--bench"; ignore flags.
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let tol: f64 = args
        .first()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(DEFAULT_TOLERANCE);
    let tau: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let name = args.get(2).map(String::as_str).unwrap_or("case1");
    let prof = by_name(name).ok_or("unknown profile")?;
    let params = PlantParams {
        x0: prof.x0,
        tau_spool: tau,
        ..PlantParams::default()
    };
    let tolerance = Tolerance::scaled(tol, &params);
    let n = (prof.duration / COMM_STEP).round() as usize;
    let inputs: Vec<_> = (0..n).map(|k| (prof.inputs)(k as f64 * COMM_STEP)).collect();
    let start = PlantState::initial(&params, inputs[0].F_ext)?;

    let run = || -> Result<Plant, Box<dyn std::error::Error>> {
        let mut plant = Plant::new(start);
        for u in &inputs {
            plant.advance(&params, black_box(u), COMM_STEP, &tolerance)?;
        }
        Ok(black_box(plant))
    };
    let plant = run()?;
    let reps = 30;
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        run()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let med = times[reps / 2];
    let t = plant.totals;
    println!(
        "profile {name}, tol {tol:e}, tau_spool {tau}: {:.0} ms simulated; wall median {:.3} ms (min {:.3} ms) = {:.0}x real time; \
         accepted {} rejected {} rhs {} = {:.0} rhs/s simulated, {:.1} ns/rhs",
        prof.duration * 1e3,
        med * 1e3,
        times[0] * 1e3,
        prof.duration / med,
        t.accepted,
        t.rejected,
        t.rhs_evals,
        t.rhs_evals as f64 / prof.duration,
        med / t.rhs_evals as f64 * 1e9
    );
    Ok(())
}
