//! One run's settings, as the campaign tool sends them (JSON).

use std::collections::BTreeMap;

use ims_sensor::{SensorParams, Velocity};
use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::fmu::Value;

/// The co-simulation master algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Master {
    /// Per step the plant steps first with the held commands, then the sensor samples its new outputs,
    /// then the controller steps on them.
    GaussSeidel,
    /// All FMUs step, then all values are exchanged: one step of delay on every connection.
    Jacobi,
}

/// The sensor between plant and controller, by the names of the campaign spec (all optional: ideal).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    /// Position resolution \[m\]; 0 = none.
    #[serde(default)]
    pub x_quant: f64,
    /// Position noise, standard deviation \[m\].
    #[serde(default)]
    pub x_noise: f64,
    /// Pressure noise on P1 and P2, standard deviation \[Pa\].
    #[serde(default)]
    pub p_noise: f64,
    /// Velocity-sensor noise, standard deviation [m/s].
    #[serde(default)]
    pub v_noise: f64,
    /// Extra measurement delay [master steps].
    #[serde(default)]
    pub delay: f64,
    /// "measured" (default), "difference" or "unused".
    #[serde(default)]
    pub velocity: Option<String>,
}

impl SensorConfig {
    pub fn params(&self) -> Result<SensorParams, RunError> {
        let velocity = match self.velocity.as_deref() {
            None => Velocity::Measured,
            Some(name) => Velocity::from_name(name).ok_or_else(|| {
                RunError::new(format!(
                    "sensor.velocity = {name:?}: must be \"measured\", \"difference\" or \"unused\""
                ))
            })?,
        };
        if !(self.delay >= 0.0 && self.delay.fract() == 0.0 && self.delay <= ims_sensor::MAX_DELAY as f64) {
            return Err(RunError::new(format!(
                "sensor.delay = {}: must be a whole number of samples in [0, {}]",
                self.delay,
                ims_sensor::MAX_DELAY
            )));
        }
        Ok(SensorParams {
            x_quant: self.x_quant,
            x_noise: self.x_noise,
            p_noise: self.p_noise,
            v_noise: self.v_noise,
            delay: self.delay as usize,
            velocity,
        })
    }
}

/// Controller variables set at time `t` \[s\], before the sample at t.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    pub t: f64,
    pub controller: BTreeMap<String, Value>,
}

fn default_step() -> f64 {
    0.005
}

/// One closed-loop run.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// ImsScenario's case (1, 2 or 3).
    pub case: i32,
    pub master: Master,
    /// Communication step \[s\].
    #[serde(default = "default_step")]
    pub step: f64,
    /// Stop time \[s\]; default: the case's own length.
    #[serde(default)]
    pub stop: Option<f64>,
    /// Parameter overrides by variable name (ImsScenario's other than `case`: its `load` on any case, say).
    #[serde(default)]
    pub scenario: BTreeMap<String, Value>,
    #[serde(default)]
    pub plant: BTreeMap<String, Value>,
    #[serde(default)]
    pub controller: BTreeMap<String, Value>,
    /// What the machine changes while running: controller parameters (tunable ones) and inputs (`enable`)
    /// set before the controller's sample at each event's time.
    #[serde(default)]
    pub events: Vec<Event>,
    /// The sensor; absent = the controller reads the plant's outputs as they are.
    #[serde(default)]
    pub sensor: Option<SensorConfig>,
    /// Seed of the sensor's noise stream.
    #[serde(default)]
    pub seed: u64,
    /// Signals to record, one sample per communication point (see `record::Source`).
    #[serde(default)]
    pub record: Vec<String>,
}

/// Each case's length \[s\] (crate `ims-cases`).
pub fn case_stop(case: i32) -> Option<f64> {
    ims_cases::Case::from_number(case.into()).map(ims_cases::Case::stop_time)
}

impl RunConfig {
    /// Number of communication steps, after checking step and stop.
    pub fn steps(&self) -> Result<usize, RunError> {
        let stop = match self.stop {
            Some(s) => s,
            None => {
                case_stop(self.case).ok_or_else(|| RunError::new(format!("case = {}: must be 1, 2 or 3", self.case)))?
            }
        };
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(RunError::new(format!("step = {}: must be finite and > 0", self.step)));
        }
        if !(stop.is_finite() && stop >= 0.0) {
            return Err(RunError::new(format!("stop = {stop}: must be finite and >= 0")));
        }
        let n = (stop / self.step).round();
        if n > 1e8 {
            return Err(RunError::new(format!("stop / step = {n}: more than 1e8 steps")));
        }
        Ok(n as usize)
    }
}
