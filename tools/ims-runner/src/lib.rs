//! Native closed-loop runner: ImsScenario -> ImsController <-> ImsPlant, with a sensor model between plant
//! and controller, run after run in one process.
//!
//! The three packaged FMUs are imported once (the `fmi` importer: unzip, parse, dlopen) and instantiated
//! once; every run resets the instances with fmi2Reset (a failed reset re-instantiates), sets the run's
//! parameters, initializes and steps the loop. Per step and FMU the connected Real variables go in one
//! fmi2SetReal and out in one fmi2GetReal, with value-reference lists prepared before the loop.
//! The exchange order is that of the fmpy harness `tools/ims_cosim/cosim.py`, so both give the same
//! trajectories.
//!
//! Two front ends: [`Runner`] for Rust callers and the `ims-runner` binary (JSON lines on stdin and stdout,
//! see [`protocol`]) that the campaign tool `tools/campaign.py` drives.

pub mod config;
pub mod error;
pub mod fmu;
pub mod protocol;
pub mod record;
pub mod reference;
pub mod run;

pub use config::{Master, RunConfig, SensorConfig};
pub use error::RunError;
pub use record::Trace;
pub use run::Runner;
