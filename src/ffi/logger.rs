//! Forwards messages to the importer's logger callback.

use std::ffi::CString;

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use crate::log::LogSink;
use crate::status::Status;

pub fn status_code(s: Status) -> fmi2Status {
    match s {
        Status::Ok => 0,
        Status::Warning => 1,
        Status::Discard => 2,
        Status::Error => 3,
        Status::Fatal => 4,
    }
}

/// A C string that never fails: interior NUL bytes are replaced.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).unwrap_or_default()
}

/// The importer's logger with its environment pointer and our instance name.
pub struct CLogger {
    pub logger: fmi2CallbackLogger,
    pub env: fmi2ComponentEnvironment,
    pub name: CString,
}

// The standard lets the FMU call the logger from whichever thread calls the FMU; the environment pointer
// is opaque to us and only handed back.
unsafe impl Send for CLogger {}

impl CLogger {
    /// Calls the callback with a declared, non-NULL category and the message behind a "%s" format, so a
    /// '%' in the message is never interpreted by the importer's printf-style formatting.
    pub fn call(&self, status: Status, category: &str, message: &str) {
        let cat = c_string(category);
        let msg = c_string(message);
        // SAFETY: the importer promised a valid logger for the instance's lifetime; all pointers are to
        // live NUL-terminated strings owned here for the duration of the call.
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                status_code(status),
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        }
    }
}

impl LogSink for CLogger {
    fn emit(&mut self, status: Status, category: &str, message: &str) {
        self.call(status, category, message);
    }
}
