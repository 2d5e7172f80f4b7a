//! The signals a run can record, one sample per communication point, and the recorded trace.

use crate::error::RunError;

/// Measured signals (the sensor's output, what the controller received at that communication point;
/// NaN where it received none: the last point under Jacobi), by name.
pub const MEASURED: [&str; 4] = ["x_meas", "x_dot_meas", "P1_meas", "P2_meas"];

/// Where a recorded signal comes from. Names are resolved in this order: `t`, the scenario's outputs,
/// the plant's outputs, the controller's Real then Integer outputs, the measured signals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    Time,
    Scenario(usize),
    Plant(usize),
    Controller(usize),
    ControllerInt(usize),
    Measured(usize),
}

/// Index of `name` in `list`, appending it if absent.
pub fn slot(list: &mut Vec<String>, name: &str) -> usize {
    match list.iter().position(|n| n == name) {
        Some(i) => i,
        None => {
            list.push(name.to_owned());
            list.len() - 1
        }
    }
}

/// The names every FMU offers, used to resolve a requested signal.
pub struct Offer<'a> {
    pub scenario: &'a [String],
    pub plant: &'a [String],
    pub controller: &'a [String],
    pub controller_int: &'a [String],
}

/// Resolves the requested names; `plant`, `controller` and `controller_int` are the per-step get lists,
/// extended with what the recording needs.
pub fn resolve(
    names: &[String],
    offer: &Offer,
    plant: &mut Vec<String>,
    controller: &mut Vec<String>,
    controller_int: &mut Vec<String>,
) -> Result<Vec<Source>, RunError> {
    names
        .iter()
        .map(|n| {
            let has = |l: &[String]| l.iter().any(|x| x == n);
            if n == "t" {
                Ok(Source::Time)
            } else if let Some(i) = offer.scenario.iter().position(|x| x == n) {
                Ok(Source::Scenario(i))
            } else if has(offer.plant) {
                Ok(Source::Plant(slot(plant, n)))
            } else if has(offer.controller) {
                Ok(Source::Controller(slot(controller, n)))
            } else if has(offer.controller_int) {
                Ok(Source::ControllerInt(slot(controller_int, n)))
            } else if let Some(i) = MEASURED.iter().position(|x| x == n) {
                Ok(Source::Measured(i))
            } else {
                Err(RunError::new(format!(
                    "record: no signal '{n}' (t, the outputs of ImsScenario, ImsPlant and ImsController, or {})",
                    MEASURED.join(", ")
                )))
            }
        })
        .collect()
}

/// The recorded signals of one run, in the requested order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    pub names: Vec<String>,
    pub data: Vec<Vec<f64>>,
}

impl Trace {
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.data[i].as_slice())
    }
}
