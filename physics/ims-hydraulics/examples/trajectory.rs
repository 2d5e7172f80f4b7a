//! Prints a CSV trajectory of a named open-loop profile, for comparison with the independent
//! Python reference (`tests/python/compare_trajectory.py`).
//!
//! cargo run --release -p ims-hydraulics --example trajectory -- <profile> [tol] [tau_spool]

use ims_hydraulics::profiles::{by_name, COMM_STEP, PROFILES};
use ims_hydraulics::{Plant, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("case1");
    let Some(prof) = by_name(name) else {
        let names: Vec<_> = PROFILES.iter().map(|p| p.name).collect();
        return Err(format!("unknown profile {name}; known: {names:?}").into());
    };
    let tol: f64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(DEFAULT_TOLERANCE);
    let tau: f64 = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let params = PlantParams {
        x0: prof.x0,
        tau_spool: tau,
        ..PlantParams::default()
    };
    let tolerance = Tolerance::scaled(tol, &params);
    let mut plant = Plant::new(PlantState::initial(&params, (prof.inputs)(0.0).F_ext)?);

    println!("# params {}", serde_json::to_string(&params)?);
    println!("# state0 {}", serde_json::to_string(&plant.state)?);
    println!("t,u_v1,u_v2,F_ext,x,v,P1,P2,s1,s2,x_ddot,Q1,Q2,accepted,rejected,rhs_evals");
    let n = (prof.duration / COMM_STEP).round() as usize;
    for k in 0..n {
        let t = k as f64 * COMM_STEP;
        let u = (prof.inputs)(t);
        let st = plant.advance(&params, &u, COMM_STEP, &tolerance)?;
        let s = plant.state;
        let a = plant.aux(&params, &u);
        println!(
            "{:.6},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{},{}",
            t + COMM_STEP,
            u.u_v1,
            u.u_v2,
            u.F_ext,
            s.x,
            s.v,
            s.P1,
            s.P2,
            s.s1,
            s.s2,
            a.x_ddot,
            a.Q1,
            a.Q2,
            st.accepted,
            st.rejected,
            st.rhs_evals
        );
    }
    eprintln!("{name}: totals {:?}", plant.totals);
    Ok(())
}
