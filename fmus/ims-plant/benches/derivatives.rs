//! The cost of one evaluation of the plant's derivatives, what an importer's solver pays per step stage
//! in model exchange: the pure equations (`ims_hydraulics::derivatives`) and the whole call through the
//! FMU's C ABI (fmi2SetTime, fmi2SetContinuousStates, fmi2GetDerivatives). States from the Case-1 profile.
//! A plain bench binary (no criterion) keeps the build lean.
//!
//! cargo bench -p ims-plant-fmu --bench derivatives

use std::hint::black_box;
use std::time::Instant;

use ims_fmu::ffi::types::{FMI2_MODEL_EXCHANGE, FMI2_OK};
use ims_fmu::testing::Fmu;
use ims_hydraulics::profiles::{case1, COMM_STEP};
use ims_hydraulics::{derivatives, Plant, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};
use ims_plant_fmu::variables::vr;
use ims_plant_fmu::PlantModel;

/// Median of `reps` timings of `f` over all `n` items, in ns per item.
fn median_ns(reps: usize, n: usize, mut f: impl FnMut()) -> (f64, f64) {
    let mut ns: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .collect();
    ns.sort_by(f64::total_cmp);
    (ns[reps / 2], ns[0])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = PlantParams::default();
    let tol = Tolerance::scaled(DEFAULT_TOLERANCE, &params);
    // The states and inputs of 7 s of the Case-1 profile at every communication point.
    let mut plant = Plant::new(PlantState::initial(&params, 0.0)?);
    let mut points = Vec::new();
    for k in 0..1400 {
        let u = case1(k as f64 * COMM_STEP);
        points.push((plant.state, u));
        plant.advance(&params, &u, COMM_STEP, &tol)?;
    }
    let n = points.len();

    let (pure, pure_min) = median_ns(201, n, || {
        for (s, u) in &points {
            black_box(derivatives(&params, black_box(s), black_box(u)));
        }
    });

    let fmu = Fmu::<PlantModel>::new_for(false, FMI2_MODEL_EXCHANGE);
    fmu.init();
    let c = fmu.c;
    let mut info = ims_fmu::ffi::types::fmi2EventInfo::default();
    // SAFETY: a live instance of this layer; the arrays are valid for the lengths given.
    unsafe {
        assert_eq!(ims_fmu::ffi::new_discrete_states::<PlantModel>(c, &mut info), FMI2_OK);
        assert_eq!(ims_fmu::ffi::enter_continuous_time_mode::<PlantModel>(c), FMI2_OK);
    }
    let u_vr = [vr::U_V1, vr::U_V2, vr::F_EXT];
    let mut dx = [0.0; 6];
    let (abi, abi_min) = median_ns(201, n, || {
        for (k, (s, u)) in points.iter().enumerate() {
            // SAFETY: as above.
            unsafe {
                if k % 50 == 0 {
                    // Inputs change at events only (a sampled controller): not part of a stage's cost.
                    ims_fmu::ffi::set_real::<PlantModel>(c, u_vr.as_ptr(), 3, [u.u_v1, u.u_v2, u.F_ext].as_ptr());
                }
                ims_fmu::ffi::set_time::<PlantModel>(c, k as f64 * COMM_STEP);
                ims_fmu::ffi::set_continuous_states::<PlantModel>(c, s.to_array().as_ptr(), 6);
                ims_fmu::ffi::get_derivatives::<PlantModel>(c, dx.as_mut_ptr(), 6);
            }
            black_box(&dx);
        }
    });
    println!(
        "plant derivatives, {n} states of the Case-1 profile: pure equations {pure:.1} ns median (min {pure_min:.1} ns); \
         through the C ABI (fmi2SetTime + fmi2SetContinuousStates + fmi2GetDerivatives) {abi:.1} ns median (min {abi_min:.1} ns)"
    );
    Ok(())
}
