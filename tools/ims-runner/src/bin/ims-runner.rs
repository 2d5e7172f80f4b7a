//! `ims-runner [--fmu-dir DIR]`: loads the three FMUs once, then answers request lines on stdin with
//! response lines (each followed by its samples) on stdout until stdin closes (format: `ims_runner::protocol`).

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use ims_runner::{protocol, Runner};

#[derive(Parser)]
#[command(about = "Native closed-loop runner of the packaged IMS FMUs (JSON lines on stdin/stdout)")]
struct Args {
    /// Directory with ImsScenario.fmu, ImsController.fmu and ImsPlant.fmu.
    #[arg(long, default_value = "target/fmu")]
    fmu_dir: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mut runner = match Runner::load(&args.fmu_dir) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("ims-runner: {e}");
            return ExitCode::from(2);
        }
    };
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = match line {
            Ok(l) => l,
            Err(e) => {
                eprintln!("ims-runner: reading stdin: {e}");
                return ExitCode::from(2);
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        let (reply, payload) = match protocol::handle(&mut runner, &line) {
            Ok(resp) => (serde_json::to_string(&resp), resp.payload()),
            Err(e) => (serde_json::to_string(&serde_json::json!({ "error": e })), Vec::new()),
        };
        let written = match reply {
            Ok(text) => writeln!(out, "{text}")
                .and_then(|_| out.write_all(&payload))
                .and_then(|_| out.flush()),
            Err(e) => writeln!(out, "{{\"error\": \"encoding the response: {e}\"}}").and_then(|_| out.flush()),
        };
        if written.is_err() {
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
