//! The binary's wire format: one request per line on stdin, one response per line on stdout.
//!
//! Request: `{"runs": [RunConfig, ...]}`. Response: the line `{"results": [RunResult, ...]}` (same order),
//! where a RunResult is `{"status": "ok", "seconds": s, "signals": [[name, samples], ...], "messages": [...]}`
//! or `{"status": "error", "error": message, "seconds": s, "messages": [...]}`, then, right after the line's
//! newline, the recorded samples as raw little-endian IEEE f64: run after run, signal after signal, as the
//! line lists them (exact, and read by numpy without parsing). A config that does not parse, a failed FMI
//! call or a panic fails that run only.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::config::RunConfig;
use crate::error::take_log;
use crate::run::Runner;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    pub runs: Vec<serde_json::Value>,
}

#[derive(Serialize, Debug)]
pub struct RunResult {
    pub status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    pub seconds: f64,
    /// (name, number of samples) of each recorded signal, in the order of the bytes that follow the line.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub signals: Vec<(String, usize)>,
    #[serde(skip)]
    pub data: Vec<Vec<f64>>,
    /// Warnings and errors the FMUs logged during the run (the last few).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub messages: Vec<String>,
}

#[derive(Serialize)]
pub struct Response {
    pub results: Vec<RunResult>,
}

impl Response {
    /// The samples that follow the response line, as little-endian f64 bytes.
    pub fn payload(&self) -> Vec<u8> {
        let n: usize = self.results.iter().flat_map(|r| r.data.iter().map(Vec::len)).sum();
        let mut bytes = Vec::with_capacity(8 * n);
        for v in self.results.iter().flat_map(|r| r.data.iter().flatten()) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes
    }
}

fn failed(error: String, seconds: f64) -> RunResult {
    RunResult {
        status: "error",
        error: Some(error),
        seconds,
        signals: Vec::new(),
        data: Vec::new(),
        messages: take_log(),
    }
}

/// Runs one config (JSON) on the runner; never fails, never panics out.
pub fn run_one(runner: &mut Runner, config: serde_json::Value) -> RunResult {
    let t0 = Instant::now();
    let cfg: RunConfig = match serde_json::from_value(config) {
        Ok(c) => c,
        Err(e) => return failed(format!("run config: {e}"), 0.0),
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| runner.run(&cfg)));
    let seconds = t0.elapsed().as_secs_f64();
    match outcome {
        Ok(Ok(trace)) => RunResult {
            status: "ok",
            error: None,
            seconds,
            signals: trace
                .names
                .iter()
                .zip(&trace.data)
                .map(|(n, d)| (n.clone(), d.len()))
                .collect(),
            data: trace.data,
            messages: take_log(),
        },
        Ok(Err(e)) => failed(e.message, seconds),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".to_owned());
            failed(format!("runner panicked: {what}"), seconds)
        }
    }
}

/// Handles one request line.
pub fn handle(runner: &mut Runner, line: &str) -> Result<Response, String> {
    let req: Request = serde_json::from_str(line).map_err(|e| format!("request: {e}"))?;
    Ok(Response {
        results: req.runs.into_iter().map(|c| run_one(runner, c)).collect(),
    })
}
