//! A failed run: what failed, with the FMUs' own log messages of that run.

use std::cell::RefCell;
use std::fmt;

use fmi::fmi2::Fmi2Error;

#[derive(Clone, Debug, PartialEq)]
pub struct RunError {
    pub message: String,
}

impl RunError {
    pub fn new(message: impl Into<String>) -> RunError {
        RunError {
            message: message.into(),
        }
    }

    /// An FMI call that returned an error status, with the warnings and errors the FMU logged meanwhile.
    pub fn fmi(model: &str, call: &str, status: Fmi2Error) -> RunError {
        let mut message = format!("{model}: {call} returned {status}");
        let logged = LOGGED.with(|l| l.borrow().clone());
        if !logged.is_empty() {
            message.push_str(": ");
            message.push_str(&logged.join("; "));
        }
        RunError { message }
    }
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for RunError {}

/// Messages kept per thread: each worker thread runs its own FMU instances.
const KEEP: usize = 32;

thread_local! {
    static LOGGED: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// Receives the FMUs' log messages from the importer's logger callback (through `log`) and keeps the
/// last few warnings and errors of the current thread.
struct Capture;

impl log::Log for Capture {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let line = format!("[{}] {}", record.target(), record.args());
        LOGGED.with(|l| {
            let mut l = l.borrow_mut();
            if l.len() == KEEP {
                l.remove(0);
            }
            l.push(line);
        });
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capture as the process's logger (once; a logger set by the embedding program wins).
pub fn install_log_capture() {
    if log::set_logger(&CAPTURE).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}

/// The messages kept since the last call, oldest first.
pub fn take_log() -> Vec<String> {
    LOGGED.with(|l| std::mem::take(&mut *l.borrow_mut()))
}
