//! Logging, in one place: the categories every FMU declares, the handle a model writes through, the sink
//! an instance forwards to (the C glue's is the importer's fmi2CallbackLogger, ffi/logger.rs), and the
//! filter that applies fmi2SetDebugLogging's categories.

use crate::status::Status;

/// Where models write messages. `category` must be one of the FMU's declared log categories.
pub trait Log {
    fn log(&mut self, status: Status, category: &'static str, message: &str);
}

/// Log categories every FMU of the project declares.
pub const LOG_WARNING: &str = "logStatusWarning";
pub const LOG_ERROR: &str = "logStatusError";
pub const LOG_FATAL: &str = "logStatusFatal";
/// Trace of every FMI call (debug).
pub const LOG_CALLS: &str = "logCalls";
/// Model events: samples, solver statistics, parameter summaries (debug).
pub const LOG_EVENTS: &str = "logEvents";

/// The common categories with their descriptions, in the order they are declared.
pub const COMMON_LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        LOG_WARNING,
        "Warnings: the simulation continues, but something needs attention",
    ),
    (LOG_ERROR, "Errors: a call failed and says why"),
    (
        LOG_FATAL,
        "Fatal errors: an internal failure; the instance cannot be used any more",
    ),
    (LOG_CALLS, "Debug trace of every FMI function call"),
    (
        LOG_EVENTS,
        "Debug messages of the model: samples, solver statistics, parameter summaries",
    ),
];

/// Receives every message of an instance; the C glue forwards to the importer's logger callback.
pub trait LogSink: Send {
    fn emit(&mut self, status: Status, category: &str, message: &str);
}

/// Position of `category` among the declared categories: the common ones, then the model's.
pub fn category_index(model_categories: &[(&str, &str)], category: &str) -> Option<usize> {
    COMMON_LOG_CATEGORIES
        .iter()
        .chain(model_categories.iter())
        .map(|c| c.0)
        .position(|c| c == category)
}

/// The [`Log`] an instance hands its model: forwards to the sink what the debug-logging settings let
/// through.
pub struct Filter<'a> {
    pub sink: &'a mut dyn LogSink,
    pub logging_on: bool,
    /// Enabled flags, parallel to the declared categories.
    pub enabled: &'a [bool],
    /// The model's own categories, declared after the common ones.
    pub model_categories: &'static [(&'static str, &'static str)],
}

impl Log for Filter<'_> {
    fn log(&mut self, status: Status, category: &'static str, message: &str) {
        // Refusals (discard, error, fatal) always reach the importer: the master must learn why a call
        // failed. With debug logging on, every other message goes out only in an enabled category (FMI
        // 2.0, fmi2SetDebugLogging: "only debug messages according to the categories argument shall be
        // output"); with it off, warnings still do, debug messages do not.
        let enabled =
            category_index(self.model_categories, category).is_some_and(|i| self.enabled.get(i) == Some(&true));
        let wanted = status >= Status::Discard
            || if self.logging_on {
                enabled
            } else {
                status >= Status::Warning
            };
        if wanted {
            self.sink.emit(status, category, message);
        }
    }
}
