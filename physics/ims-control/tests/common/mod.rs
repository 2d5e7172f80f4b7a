//! Closed-loop harness: the controller against the plant of `ims-hydraulics`, driven by the case
//! references of `ims-cases`, under a Gauss-Seidel or a Jacobi master.
#![allow(dead_code)]

use ims_cases::Case;
use ims_control::{update, ControllerParams, ControllerState, Measurements, Outputs};
use ims_hydraulics::{Plant, PlantInputs, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};

/// How the master orders the controller and the plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Master {
    /// u on [t_k, t_k+1] computed from the measurements (and x_d) at t_k.
    GaussSeidel,
    /// u on [t_k, t_k+1] computed from the measurements (and x_d) at t_{k-1}: one sample of delay.
    Jacobi,
}

/// One communication point.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub t: f64,
    pub x_d: f64,
    pub f_ext: f64,
    pub x: f64,
    pub v: f64,
    pub p1: f64,
    pub p2: f64,
    /// Controller outputs applied on [t, t + T].
    pub out: Outputs,
}

pub struct Run {
    pub samples: Vec<Sample>,
    pub plant: PlantParams,
    pub faults: usize,
}

/// Runs `case` to its stop time at the controller's T_s. Panics on plant solver errors (a test failure).
pub fn simulate(case: Case, cp: &ControllerParams, master: Master) -> Run {
    cp.validate().expect("controller parameters");
    let pp = PlantParams::default();
    let t_s = cp.T_s;
    let r0 = case.reference(0.0);
    // At rest at x0 = 0.1 m, in static equilibrium with F_ext(0).
    let mut plant = Plant::new(PlantState::initial(&pp, r0.f_ext).expect("plant initial state"));
    assert!((plant.state.x - 0.1).abs() < 1e-12);
    let tol = Tolerance::scaled(DEFAULT_TOLERANCE, &pp);
    let meas = |st: &PlantState, x_d: f64| Measurements { x: st.x, x_dot: st.v, p1: st.P1, p2: st.P2, x_d };
    let m0 = meas(&plant.state, r0.x_d);
    let mut cs = ControllerState::new(cp, &m0);
    let n = (case.stop_time() / t_s).round() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    let mut prev_meas = m0;
    let mut faults = 0;
    for k in 0..=n {
        let t = k as f64 * t_s;
        let r = case.reference(t);
        let m_now = meas(&plant.state, r.x_d);
        let m_used = match master {
            Master::GaussSeidel => m_now,
            Master::Jacobi => prev_meas,
        };
        let (ns, out) = update(cp, &cs, &m_used);
        if out.fault.is_some() {
            faults += 1;
        }
        cs = ns;
        prev_meas = m_now;
        samples.push(Sample {
            t,
            x_d: r.x_d,
            f_ext: r.f_ext,
            x: plant.state.x,
            v: plant.state.v,
            p1: plant.state.P1,
            p2: plant.state.P2,
            out,
        });
        if k == n {
            break;
        }
        let u = PlantInputs { u_v1: out.u_v1, u_v2: out.u_v2, F_ext: r.f_ext };
        plant.advance(&pp, &u, t_s, &tol).expect("plant step");
    }
    if std::env::var("SHOW_SOLVER").is_ok() {
        eprintln!("solver totals: {:?}", plant.totals);
    }
    Run { samples, plant: pp, faults }
}

impl Run {
    pub fn window(&self, t0: f64, t1: f64) -> impl Iterator<Item = &Sample> {
        self.samples.iter().filter(move |s| s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9)
    }

    /// RMS of z1 = x - x_r over [t0, t1] [m].
    pub fn rms_z1(&self, t0: f64, t1: f64) -> f64 {
        let (mut s, mut n) = (0.0, 0usize);
        for x in self.window(t0, t1) {
            s += x.out.z1 * x.out.z1;
            n += 1;
        }
        (s / n.max(1) as f64).sqrt()
    }

    /// Total variation of a pressure over [t0, t1] [Pa].
    pub fn total_variation(&self, t0: f64, t1: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        let v: Vec<f64> = self.window(t0, t1).map(f).collect();
        v.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
    }

    pub fn max_abs(&self, t0: f64, t1: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        self.window(t0, t1).map(|s| f(s).abs()).fold(0.0, f64::max)
    }

    pub fn at(&self, t: f64) -> &Sample {
        let i = self.samples.iter().position(|s| s.t >= t - 1e-9).unwrap_or(self.samples.len() - 1);
        &self.samples[i]
    }
}
