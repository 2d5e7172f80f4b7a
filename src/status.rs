//! The severity of a model message or error, as FMI knows it.

use serde::{Deserialize, Serialize};

/// Severity of a model message or error, mapped 1:1 onto fmi2Status by the glue.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}
