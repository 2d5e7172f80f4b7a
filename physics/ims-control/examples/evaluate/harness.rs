//! Closed-loop evaluation on the physics crates: `ims_control::update` against `ims_hydraulics::Plant`,
//! driven by the `ims_cases` references, through the `ims_sensor` measurement chain, with the FMUs'
//! sampled-data semantics (fmus/ims-controller/src/model.rs):
//!
//! * Gauss-Seidel: at t_k the controller reads the sensor's reading of the plant at t_k, and its
//!   outputs drive the plant over [t_k, t_k+1].
//! * Jacobi: the outputs at t_k come from the inputs exchanged at t_{k-1} (one more sample of delay),
//!   the reference x_d included; the plant's load F_ext(t_k) is a function of time and is not delayed.
//!
//! The metrics follow tools/ims_cosim/robust_metrics.py (the FMU campaign) one to one.
#![allow(dead_code)]

use ims_cases::Case;
use ims_control::law::LawState;
use ims_control::{hold, update, ControllerParams, ControllerState, Measurements, Outputs};
use ims_hydraulics::{Plant, PlantInputs, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};
use ims_sensor::{Sensor, SensorParams, Signals, Velocity};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Master {
    GaussSeidel,
    Jacobi,
}

impl Master {
    pub fn name(self) -> &'static str {
        match self {
            Master::GaussSeidel => "gauss-seidel",
            Master::Jacobi => "jacobi",
        }
    }
}

/// One communication point: the plant's true signals and what the controller output.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub t: f64,
    pub x_d: f64,
    pub f_ext: f64,
    pub x: f64,
    pub v: f64,
    pub p1: f64,
    pub p2: f64,
    pub out: Outputs,
    /// The flow law's overlap estimates of valve 1 and valve 2 after the sample [-] (0 for other laws).
    pub ov: [f64; 2],
}

pub struct Run {
    pub case: Case,
    pub samples: Vec<Sample>,
    pub faults: usize,
    /// The plant's integrator failed (the run stopped there).
    pub plant_error: bool,
}

/// The robustness campaign's sets, the file the FMU campaign (tools/robustness.py) reads too.
const SETS_TOML: &str = include_str!("../../../../tools/ims_cosim/robustness.toml");

/// What the harness takes from the sets; the rest of the file is the FMU campaign's.
#[derive(Debug, Deserialize)]
pub struct Sets {
    pub hold: Hold,
    /// The controller's assumed plant, by parameter name.
    pub assumed: BTreeMap<String, f64>,
    pub sensing: BTreeMap<String, Sensing>,
    pub mc: MonteCarlo,
}

/// The final hold of each case and the no-limit-cycle criterion.
#[derive(Debug, Deserialize)]
pub struct Hold {
    /// The last `length` seconds of the case \[s\].
    pub length: f64,
    /// Peak-to-peak of x, strictly below \[m\].
    pub p2p_max: f64,
    /// TV(u_v1) per second, strictly below [1/s].
    pub tv_max: f64,
}

/// One sensing case: the measurement chain and the controller parameters set for it.
#[derive(Debug, Deserialize)]
pub struct Sensing {
    pub sensor: SensorSpec,
    #[serde(default)]
    pub controller: BTreeMap<String, f64>,
}

/// [`SensorParams`] as the sets write them (absent fields: the ideal sensor's).
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorSpec {
    x_quant: f64,
    x_noise: f64,
    p_noise: f64,
    v_noise: f64,
    delay: usize,
    velocity: Option<String>,
}

/// The plant-mismatch Monte Carlo: factors on the assumed values, drawn in order, then tau_spool.
#[derive(Debug, Deserialize)]
pub struct MonteCarlo {
    pub tau_spool_max: f64,
    pub factors: Vec<Factor>,
}

#[derive(Debug, Deserialize)]
pub struct Factor {
    pub name: String,
    pub range: [f64; 2],
}

/// The sets, parsed once (the file is part of the source: a broken one fails every test that uses it).
pub fn sets() -> &'static Sets {
    static SETS: OnceLock<Sets> = OnceLock::new();
    SETS.get_or_init(|| toml::from_str(SETS_TOML).expect("tools/ims_cosim/robustness.toml"))
}

/// A sensing case of the sets by name (S1, S2, S3); any other name is the ideal sensor.
pub fn sensing(name: &str) -> SensorParams {
    let Some(s) = sets().sensing.get(name) else {
        return SensorParams::default();
    };
    let s = &s.sensor;
    let velocity = s.velocity.as_deref().map_or(Velocity::Measured, |v| {
        Velocity::from_name(v).unwrap_or_else(|| panic!("sensing.{name}: velocity {v:?}"))
    });
    SensorParams {
        x_quant: s.x_quant,
        x_noise: s.x_noise,
        p_noise: s.p_noise,
        v_noise: s.v_noise,
        delay: s.delay,
        velocity,
    }
}

/// Runs `case` to its stop time with the controller's T_s as the master step.
pub fn simulate(
    case: Case,
    cp: &ControllerParams,
    pp: &PlantParams,
    master: Master,
    sp: &SensorParams,
    seed: u64,
) -> Run {
    simulate_with(case, &|t| case.reference(t), cp, pp, master, sp, seed)
}

/// Runs `case`'s length with the reference and load of `reference(t)` (another load on a case's
/// trajectory, say).
pub fn simulate_with(
    case: Case,
    reference: &dyn Fn(f64) -> ims_cases::Reference,
    cp: &ControllerParams,
    pp: &PlantParams,
    master: Master,
    sp: &SensorParams,
    seed: u64,
) -> Run {
    let schedule = Schedule {
        params: &|_| *cp,
        enable: &|_| true,
    };
    simulate_scheduled(case, reference, &schedule, pp, master, sp, seed)
}

/// What the machine changes while running: the parameters (tunable ones) and the enable input at time t,
/// as a master sets them before the sample at t.
pub struct Schedule<'a> {
    pub params: &'a dyn Fn(f64) -> ControllerParams,
    pub enable: &'a dyn Fn(f64) -> bool,
}

/// As [`simulate_with`], with the parameters and the enable input of `schedule`.
pub fn simulate_scheduled(
    case: Case,
    reference: &dyn Fn(f64) -> ims_cases::Reference,
    schedule: &Schedule,
    pp: &PlantParams,
    master: Master,
    sp: &SensorParams,
    seed: u64,
) -> Run {
    let cp = &(schedule.params)(0.0);
    let t_s = cp.T_s;
    let r0 = reference(0.0);
    let mut plant = Plant::new(PlantState::initial(pp, r0.f_ext).expect("plant initial state"));
    let tol = Tolerance::scaled(DEFAULT_TOLERANCE, pp);
    let mut sensor = Sensor::new(*sp, seed).expect("sensor");
    let truth = |st: &PlantState| Signals {
        x: st.x,
        x_dot: st.v,
        p1: st.P1,
        p2: st.P2,
    };
    let meas = |s: Signals, x_d: f64| Measurements {
        x: s.x,
        x_dot: s.x_dot,
        p1: s.p1,
        p2: s.p2,
        x_d,
    };
    let m0 = meas(sensor.sample(truth(&plant.state), t_s).expect("sensor"), r0.x_d);
    let mut cs = ControllerState::new(cp, &m0);
    let n = (case.stop_time() / t_s).round() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    let mut prev = m0;
    let (mut faults, mut plant_error) = (0, false);
    for k in 0..=n {
        let t = k as f64 * t_s;
        let r = reference(t);
        let now = if k == 0 {
            m0
        } else {
            meas(sensor.sample(truth(&plant.state), t_s).expect("sensor"), r.x_d)
        };
        let used = match master {
            Master::GaussSeidel => now,
            Master::Jacobi => prev,
        };
        let cp = (schedule.params)(t);
        let (ns, out) = if (schedule.enable)(t) {
            update(&cp, &cs, &used)
        } else {
            hold(&cp, &cs, &used)
        };
        faults += usize::from(out.fault.is_some());
        cs = ns;
        prev = now;
        let st = plant.state;
        samples.push(Sample {
            t,
            x_d: r.x_d,
            f_ext: r.f_ext,
            x: st.x,
            v: st.v,
            p1: st.P1,
            p2: st.P2,
            out,
            ov: match cs.law {
                LawState::Flow(f) => f.ov,
                _ => [0.0; 2],
            },
        });
        if k == n {
            break;
        }
        let u = PlantInputs {
            u_v1: out.u_v1,
            u_v2: out.u_v2,
            F_ext: r.f_ext,
        };
        if plant.advance(pp, &u, t_s, &tol).is_err() {
            plant_error = true;
            break;
        }
    }
    Run {
        case,
        samples,
        faults,
        plant_error,
    }
}

const EPS_T: f64 = 1e-9;
pub const F_LOAD: f64 = 32e3;

impl Run {
    pub fn window(&self, t0: f64, t1: f64) -> impl Iterator<Item = &Sample> {
        self.samples
            .iter()
            .filter(move |s| s.t >= t0 - EPS_T && s.t <= t1 + EPS_T)
    }

    /// RMS of `f` over [t0, t1].
    pub fn rms(&self, t0: f64, t1: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        let (mut s, mut n) = (0.0, 0usize);
        for x in self.window(t0, t1) {
            s += f(x) * f(x);
            n += 1;
        }
        (s / n.max(1) as f64).sqrt()
    }

    /// Largest |f| over [t0, t1].
    pub fn max_abs(&self, t0: f64, t1: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        self.window(t0, t1).map(|s| f(s).abs()).fold(0.0, f64::max)
    }

    /// Total variation of `f` over [t0, t1].
    pub fn total_variation(&self, t0: f64, t1: f64, f: impl Fn(&Sample) -> f64) -> f64 {
        let v: Vec<f64> = self.window(t0, t1).map(f).collect();
        v.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
    }

    /// RMS(x - x_d) with the plant's true x \[m\].
    pub fn rms_e(&self, t0: f64, t1: f64) -> f64 {
        self.rms(t0, t1, |s| s.x - s.x_d)
    }

    /// RMS(x - x_r) with the plant's true x \[m\].
    pub fn rms_z1(&self, t0: f64, t1: f64) -> f64 {
        self.rms(t0, t1, |s| s.x - s.out.x_r)
    }

    /// The final hold: the sets' last `hold.length` seconds of the case, at rest \[s\].
    pub fn hold_window(&self) -> (f64, f64) {
        let t1 = self.case.stop_time();
        (t1 - sets().hold.length, t1)
    }

    /// Peak-to-peak of the plant's x in the final hold \[m\].
    pub fn hold_p2p(&self) -> f64 {
        let (t0, t1) = self.hold_window();
        let (lo, hi) = self
            .window(t0, t1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| (a.min(s.x), b.max(s.x)));
        hi - lo
    }

    /// TV(u_v1) per second in the final hold [1/s].
    pub fn hold_tv_u1(&self) -> f64 {
        let (t0, t1) = self.hold_window();
        self.total_variation(t0, t1, |s| s.out.u_v1) / (t1 - t0)
    }

    pub fn holds(&self) -> bool {
        let hold = &sets().hold;
        self.hold_p2p() < hold.p2p_max && self.hold_tv_u1() < hold.tv_max
    }

    /// (min, max) of both chamber pressures over the run \[Pa\].
    pub fn pressure_range(&self) -> (f64, f64) {
        self.samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s.p1.min(s.p2)), b.max(s.p1.max(s.p2)))
            })
    }

    /// Time after the 2 s load step at which F_hat first is within 5 % of 32 kN of F_ext \[s\] (inf: never).
    pub fn load_entry(&self) -> f64 {
        self.samples
            .iter()
            .find(|s| s.t >= 2.0 - EPS_T && (s.out.f_hat - s.f_ext).abs() <= 0.05 * F_LOAD)
            .map_or(f64::INFINITY, |s| s.t - 2.0)
    }

    /// |F_hat - F_ext| / 32 kN at the last sample.
    pub fn load_final_err(&self) -> f64 {
        self.samples
            .last()
            .map_or(f64::INFINITY, |s| (s.out.f_hat - s.f_ext).abs() / F_LOAD)
    }

    /// First time after which |x - 0.5| <= 0.5 mm for every later sample (Case 3) \[s\].
    pub fn settle(&self) -> f64 {
        match self.samples.iter().rposition(|s| (s.x - 0.5).abs() > 0.5e-3) {
            None => 0.0,
            Some(i) if i + 1 < self.samples.len() => self.samples[i + 1].t,
            Some(_) => f64::INFINITY,
        }
    }

    /// Ran to the end without a plant error, with finite signals.
    pub fn complete(&self) -> bool {
        !self.plant_error
            && self
                .samples
                .iter()
                .all(|s| s.x.is_finite() && s.p1.is_finite() && s.p2.is_finite())
    }
}

/// A small deterministic generator for the Monte Carlo plants (xorshift64*), so the draw is reproducible
/// without extra dependencies.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [a, b).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        a + (b - a) * ((r >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Plant `seed` of the mismatch Monte Carlo: each factor of the sets drawn uniformly in its range, in order,
/// times the assumed value; then tau_spool uniformly in [0, tau_spool_max].
pub fn mc_plant(seed: u64) -> PlantParams {
    let sets = sets();
    let mut r = Rng::new(seed);
    let mut p = PlantParams::default();
    for f in &sets.mc.factors {
        let x = sets.assumed[&f.name] * r.uniform(f.range[0], f.range[1]);
        let field = match f.name.as_str() {
            "m" => &mut p.m,
            "b" => &mut p.b,
            "beta_e" => &mut p.beta_e,
            "V01" => &mut p.V01,
            "V02" => &mut p.V02,
            "kv1" => &mut p.kv1,
            "kv2" => &mut p.kv2,
            other => panic!("mc.factors: no plant parameter {other}"),
        };
        *field = x;
    }
    p.tau_spool = r.uniform(0.0, sets.mc.tau_spool_max);
    p
}

/// Sets one controller parameter from `name=value` (the examples' `--set`).
pub fn set(cp: &mut ControllerParams, kv: &str) {
    let (k, v) = kv.split_once('=').expect("--set name=value");
    let x: f64 = v.parse().expect("number");
    match k {
        "kx" => cp.flow.kx = x,
        "lead_ff" => cp.flow.lead_ff = x,
        "kf" => cp.flow.kf = x,
        "kp_p2" => cp.flow.kp_p2 = x,
        "p2_hold" => cp.flow.p2_hold = x,
        "obs_w" => cp.obs_w = x,
        "gamma_kv1" => cp.flow.gamma_kv1 = x,
        "gamma_kv2" => cp.flow.gamma_kv2 = x,
        "psi_min" => cp.flow.psi_min = x,
        "psi_max" => cp.flow.psi_max = x,
        "base_kx" => cp.baseline.kx = x,
        "base_kp2" => cp.baseline.kp2 = x,
        "base_p2" => cp.baseline.p2 = x,
        "meas_delay" => cp.meas_delay = x as u32,
        "kx_hold" => cp.flow.kx_hold = x,
        "v_sched" => cp.flow.v_sched = x,
        "c_load" => cp.flow.c_load = x,
        "kf_lead" => cp.flow.kf_lead = x,
        "p2_band" => cp.flow.p2_band = x,
        "kf_hold" => cp.flow.kf_hold = x,
        "z1_lp" => cp.flow.z1_lp = x,
        "dp_meter_out" => cp.flow.dp_meter_out = x,
        "p2_fall" => cp.flow.p2_fall = x,
        "ki_hold" => cp.flow.ki_hold = x,
        "z_i" => cp.flow.z_i = x,
        "v_i_max" => cp.flow.v_i_max = x,
        "v_stuck" => cp.flow.v_stuck = x,
        "gamma_ov" => cp.flow.gamma_ov = x,
        "ov_max" => cp.flow.ov_max = x,
        "w_ov" => cp.flow.w_ov = x,
        "r_ov" => cp.flow.r_ov = x,
        "u_ov" => cp.flow.u_ov = x,
        "s_ov" => cp.flow.s_ov = x,
        "t_ov" => cp.flow.t_ov = x,
        "overlap" => cp.overlap = x,
        "P_eps" => cp.P_eps = x,
        "w_p2" => cp.flow.w_p2 = x,
        "w_stuck" => cp.flow.w_stuck = x,
        "w_db" => cp.flow.w_db = x,
        _ => panic!("unknown parameter {k}"),
    }
}
