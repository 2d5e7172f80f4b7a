//! The FMI 2.0 co-simulation state machine (spec section 4.2.4): the states an instance can be in and
//! which call each state allows.

use serde::{Deserialize, Serialize};

/// The states of the FMI 2.0 co-simulation state machine (spec section 4.2.4) an instance can be in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

/// The FMI functions, for the state machine's table and for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    DoStep,
    Status,
    DirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    CancelStep,
}

impl Call {
    /// Whether the standard allows this call in `phase`: the FMI 2.0 co-simulation state table, as the
    /// Reference-FMUs' call masks encode it. `Error` counts as `Terminated` (where the Reference-FMUs
    /// put an instance after an error): values and FMU states can still be read, nothing can be set
    /// or stepped. `Fatal` allows nothing.
    pub fn allowed_in(self, phase: Phase) -> bool {
        use Phase::*;
        let p = match phase {
            Fatal => return false,
            Error => Terminated,
            p => p,
        };
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState => true,
            Call::SetupExperiment | Call::EnterInitializationMode => p == Instantiated,
            Call::ExitInitializationMode => p == InitializationMode,
            Call::Terminate => matches!(p, StepComplete | StepFailed),
            Call::Get | Call::DirectionalDerivative => p != Instantiated,
            Call::Set | Call::SetRealInputDerivatives => matches!(p, Instantiated | InitializationMode | StepComplete),
            Call::DoStep => p == StepComplete,
            Call::Status | Call::GetRealOutputDerivatives => matches!(p, StepComplete | StepFailed | Terminated),
            // Only in StepInProgress, which synchronous steps never enter.
            Call::CancelStep => false,
        }
    }

    pub fn fmi_name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::Get => "fmi2Get*",
            Call::Set => "fmi2Set*",
            Call::FmuState => "fmi2*FMUstate",
            Call::DoStep => "fmi2DoStep",
            Call::Status => "fmi2Get*Status",
            Call::DirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::CancelStep => "fmi2CancelStep",
        }
    }
}
