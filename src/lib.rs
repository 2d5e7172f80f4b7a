//! ims-fmu: the generic FMI 2.0 co-simulation export layer shared by the project's FMUs.
//!
//! A model implements [`model::Model`] (its variable table, initialization, step and state, no C types)
//! and expands [`export_fmi2!`] in its cdylib. This crate holds the state machine ([`instance`]), the C
//! ABI ([`ffi`]), the FMU-state format ([`state`]) and the generators of modelDescription.xml, the GUID
//! and the documentation ([`description`]). It knows no physics.

pub mod description;
pub mod ffi;
pub mod fmt;
pub mod instance;
pub mod model;
pub mod state;
#[doc(hidden)]
pub mod testing;
pub mod values;
pub mod variables;
pub mod views;

pub use fmt::G;
pub use instance::{Core, Incoming, Instance, LogSink, Phase};
pub use model::{Context, Log, Model, ModelError, ModelInfo, Status};
pub use values::Values;
pub use variables::{check_table, Variable};
/// Declares an FMU's variables once: value references, the table and typed views (see ims-fmu-macros).
pub use ims_fmu_macros::variables;
