#![allow(dead_code)]
use ims_hydraulics::profiles::{Profile, COMM_STEP};
use ims_hydraulics::*;

pub fn tol(p: &PlantParams) -> Tolerance {
    Tolerance::scaled(DEFAULT_TOLERANCE, p)
}

/// Runs `n` communication steps with constant inputs; returns the states after each step.
pub fn run_const(p: &PlantParams, plant: &mut Plant, u: PlantInputs, n: usize) -> Vec<PlantState> {
    let t = tol(p);
    (0..n)
        .map(|_| {
            plant.advance(p, &u, COMM_STEP, &t).unwrap();
            plant.state
        })
        .collect()
}

/// Runs a profile from equilibrium; returns (t, inputs, state, aux) after each step.
pub fn run_profile(prof: &Profile, tau: f64) -> (PlantParams, Vec<(f64, PlantInputs, PlantState, Aux)>) {
    let p = PlantParams {
        x0: prof.x0,
        tau_spool: tau,
        ..PlantParams::default()
    };
    let mut plant = Plant::new(PlantState::initial(&p, (prof.inputs)(0.0).F_ext).unwrap());
    let t = tol(&p);
    let n = (prof.duration / COMM_STEP).round() as usize;
    let out = (0..n)
        .map(|k| {
            let u = (prof.inputs)(k as f64 * COMM_STEP);
            plant.advance(&p, &u, COMM_STEP, &t).unwrap();
            ((k + 1) as f64 * COMM_STEP, u, plant.state, plant.aux(&p, &u))
        })
        .collect();
    (p, out)
}
