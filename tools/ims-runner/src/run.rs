//! The closed loop ImsScenario -> ImsController <-> ImsPlant (with the sensor between plant and
//! controller), with the exact exchange order of the fmpy harness `tools/ims_cosim/cosim.py`.

use std::path::Path;

use fmi::fmi2::schema::Causality;
use ims_sensor::{Sensor, Signals};

use crate::config::{Master, RunConfig};
use crate::error::{take_log, RunError};
use crate::fmu::{Fmu, Kind, Value};
use crate::record::{resolve, Offer, Source, Trace};

const SCEN_OUT: [&str; 3] = ["x_d", "x_d_dot", "F_ext"];
const PLANT_IN: [&str; 3] = ["u_v1", "u_v2", "F_ext"];
/// Plant outputs the controller reads; the head of the plant's per-step get.
const PLANT_OUT: [&str; 4] = ["x", "x_dot", "P1", "P2"];
const CTRL_IN: [&str; 5] = ["x", "x_dot", "P1", "P2", "x_d"];
/// Controller outputs the plant reads; the head of the controller's per-step get.
const CTRL_OUT: [&str; 2] = ["u_v1", "u_v2"];

/// The three FMUs, loaded once, instances reused by every run.
pub struct Runner {
    scen: Fmu,
    ctrl: Fmu,
    plant: Fmu,
    /// The instances have run since their last reset.
    dirty: bool,
    offer_scen: Vec<String>,
    offer_plant: Vec<String>,
    offer_ctrl: Vec<String>,
    offer_ctrl_int: Vec<String>,
}

/// Per-step value-reference lists and buffers of one run.
struct Wiring {
    s_vr: Vec<u32>,
    p_in: Vec<u32>,
    p_out: Vec<u32>,
    c_in: Vec<u32>,
    c_out: Vec<u32>,
    c_int: Vec<u32>,
    sources: Vec<Source>,
}

impl Runner {
    /// Loads ImsScenario.fmu, ImsController.fmu and ImsPlant.fmu from `fmu_dir`.
    pub fn load(fmu_dir: &Path) -> Result<Runner, RunError> {
        crate::error::install_log_capture();
        let scen = Fmu::load(&fmu_dir.join("ImsScenario.fmu"), "scenario")?;
        let ctrl = Fmu::load(&fmu_dir.join("ImsController.fmu"), "controller")?;
        let plant = Fmu::load(&fmu_dir.join("ImsPlant.fmu"), "plant")?;
        let offer_scen = scen.names(Causality::Output, Kind::Real);
        let offer_plant = plant.names(Causality::Output, Kind::Real);
        let offer_ctrl = ctrl.names(Causality::Output, Kind::Real);
        let offer_ctrl_int = ctrl.names(Causality::Output, Kind::Integer);
        Ok(Runner {
            scen,
            ctrl,
            plant,
            dirty: false,
            offer_scen,
            offer_plant,
            offer_ctrl,
            offer_ctrl_int,
        })
    }

    /// Whether the controller has a variable `name` (e.g. a parameter of a newer controller version).
    pub fn controller_has(&self, name: &str) -> bool {
        self.ctrl.has(name)
    }

    /// Runs one closed loop; the instances are reset before the next run whatever happens. The FMUs'
    /// warnings of the run stay available to `error::take_log`; an error's message carries them.
    pub fn run(&mut self, cfg: &RunConfig) -> Result<Trace, RunError> {
        take_log();
        self.run_inner(cfg)
    }

    fn wiring(&self, record: &[String]) -> Result<Wiring, RunError> {
        let offer = Offer {
            scenario: &self.offer_scen,
            plant: &self.offer_plant,
            controller: &self.offer_ctrl,
            controller_int: &self.offer_ctrl_int,
        };
        let mut p_names: Vec<String> = PLANT_OUT.iter().map(|s| s.to_string()).collect();
        let mut c_names: Vec<String> = CTRL_OUT.iter().map(|s| s.to_string()).collect();
        let mut ci_names: Vec<String> = vec!["fault".to_owned()];
        let sources = resolve(record, &offer, &mut p_names, &mut c_names, &mut ci_names)?;
        let c_int = ci_names
            .iter()
            .map(|n| self.ctrl.var(n).map(|v| v.vr))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Wiring {
            s_vr: self.scen.real_vrs(&SCEN_OUT)?,
            p_in: self.plant.real_vrs(&PLANT_IN)?,
            p_out: self.plant.real_vrs(&refs(&p_names))?,
            c_in: self.ctrl.real_vrs(&CTRL_IN)?,
            c_out: self.ctrl.real_vrs(&refs(&c_names))?,
            c_int,
            sources,
        })
    }

    fn run_inner(&mut self, cfg: &RunConfig) -> Result<Trace, RunError> {
        let n = cfg.steps()?;
        let h = cfg.step;
        let w = self.wiring(&cfg.record)?;
        let mut sensor = match &cfg.sensor {
            Some(s) => Some(Sensor::new(s.params()?, cfg.seed).map_err(|e| RunError::new(e.to_string()))?),
            None => None,
        };
        if self.dirty {
            self.scen.reset()?;
            self.ctrl.reset()?;
            self.plant.reset()?;
        }
        self.dirty = true;
        self.scen.set_parameter("case", Value::Number(cfg.case as f64))?;
        for (name, v) in &cfg.scenario {
            self.scen.set_parameter(name, *v)?;
        }
        for (name, v) in &cfg.controller {
            self.ctrl.set_parameter(name, *v)?;
        }
        for (name, v) in &cfg.plant {
            self.plant.set_parameter(name, *v)?;
        }
        self.scen.setup_and_enter_init()?;
        self.ctrl.setup_and_enter_init()?;
        self.plant.setup_and_enter_init()?;

        let mut s = [0.0; 3];
        let mut y = vec![0.0; w.p_out.len()];
        let mut c = vec![0.0; w.c_out.len()];
        let mut ci = vec![0i32; w.c_int.len()];
        let mut u_in = [0.0; 3];
        let mut c_inp = [0.0; 5];
        // Initialization: the plant starts at equilibrium with the initial load; the controller's first
        // sample sees the (measured) initial plant state.
        self.scen.get_real(&w.s_vr, &mut s)?;
        u_in[2] = s[2];
        self.plant.set_real(&w.p_in, &u_in)?;
        self.plant.get_real(&w.p_out, &mut y)?;
        let mut m = measure(&mut sensor, &y, h, 0.0)?;
        c_inp[..4].copy_from_slice(&m);
        c_inp[4] = s[0];
        self.ctrl.set_real(&w.c_in, &c_inp)?;
        self.scen.exit_init()?;
        self.ctrl.exit_init()?;
        self.plant.exit_init()?;

        let mut data: Vec<Vec<f64>> = w.sources.iter().map(|_| Vec::with_capacity(n + 1)).collect();
        self.ctrl.get_real(&w.c_out, &mut c)?;
        self.plant.get_real(&w.p_out, &mut y)?;
        let jacobi = cfg.master == Master::Jacobi;
        let mut due = cfg.events.clone();
        due.sort_by(|a, b| a.t.total_cmp(&b.t));
        let mut events = due.iter().peekable();
        let mut t = 0.0;
        for k in 0..=n {
            if jacobi || k == 0 {
                // Exchange at t_k: everybody reads what everybody else shows now.
                self.scen.get_real(&w.s_vr, &mut s)?;
                self.plant.get_real(&w.p_out, &mut y)?;
                self.ctrl.get_real(&w.c_out, &mut c)?;
                if k == n {
                    m = [f64::NAN; 4]; // no reading is fed at the last point
                } else if k > 0 {
                    m = measure(&mut sensor, &y, h, t)?;
                }
            }
            self.ctrl.get_integer(&w.c_int, &mut ci)?;
            finite(&self.plant.model, &PLANT_OUT, &y, t)?;
            finite(&self.ctrl.model, &CTRL_OUT, &c, t)?;
            for (col, src) in data.iter_mut().zip(&w.sources) {
                col.push(match *src {
                    Source::Time => t,
                    Source::Scenario(i) => s[i],
                    Source::Plant(i) => y[i],
                    Source::Controller(i) => c[i],
                    Source::ControllerInt(i) => ci[i] as f64,
                    Source::Measured(i) => m[i],
                });
            }
            if k == n {
                break;
            }
            u_in = [c[0], c[1], s[2]];
            // The events due at the instant whose inputs are set now (t under Jacobi, t + h otherwise).
            let at = if jacobi { t } else { t + h };
            while let Some(e) = events.next_if(|e| e.t <= at + 1e-9 * h) {
                for (name, v) in &e.controller {
                    self.ctrl.set(name, *v, true)?;
                }
            }
            if jacobi {
                self.plant.set_real(&w.p_in, &u_in)?;
                c_inp[..4].copy_from_slice(&m);
                c_inp[4] = s[0];
                self.ctrl.set_real(&w.c_in, &c_inp)?;
                self.plant.do_step(t, h)?;
                self.ctrl.do_step(t, h)?;
                self.scen.do_step(t, h)?;
            } else {
                self.plant.set_real(&w.p_in, &u_in)?;
                self.plant.do_step(t, h)?;
                self.scen.do_step(t, h)?;
                self.plant.get_real(&w.p_out, &mut y)?;
                self.scen.get_real(&w.s_vr, &mut s)?;
                m = measure(&mut sensor, &y, h, t + h)?;
                c_inp[..4].copy_from_slice(&m);
                c_inp[4] = s[0];
                self.ctrl.set_real(&w.c_in, &c_inp)?;
                self.ctrl.do_step(t, h)?;
                self.ctrl.get_real(&w.c_out, &mut c)?;
            }
            t += h;
        }
        self.scen.terminate()?;
        self.ctrl.terminate()?;
        self.plant.terminate()?;
        Ok(Trace {
            names: cfg.record.clone(),
            data,
        })
    }
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(|s| s.as_str()).collect()
}

/// What the controller reads: the plant's x, x_dot, P1, P2 through the sensor (as they are without one).
fn measure(sensor: &mut Option<Sensor>, y: &[f64], h: f64, t: f64) -> Result<[f64; 4], RunError> {
    let truth = [y[0], y[1], y[2], y[3]];
    match sensor {
        None => Ok(truth),
        Some(s) => {
            let r = s
                .sample(
                    Signals {
                        x: y[0],
                        x_dot: y[1],
                        p1: y[2],
                        p2: y[3],
                    },
                    h,
                )
                .map_err(|e| RunError::new(format!("sensor at t = {t}: {e}")))?;
            Ok([r.x, r.x_dot, r.p1, r.p2])
        }
    }
}

fn finite(model: &str, names: &[&str], v: &[f64], t: f64) -> Result<(), RunError> {
    for (name, x) in names.iter().zip(v) {
        if !x.is_finite() {
            return Err(RunError::new(format!("{model}: output '{name}' = {x} at t = {t}")));
        }
    }
    Ok(())
}
