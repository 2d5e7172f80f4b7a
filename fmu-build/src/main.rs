//! fmu-build: builds the FMUs' shared libraries with cargo and packages each into
//! `target/fmu/<modelIdentifier>.fmu` (modelDescription.xml, binaries/linux64/<id>.so,
//! documentation/index.html), all generated from the models' variable tables.

use std::process::ExitCode;

use clap::Parser;
use fmu_build::{cargo_build, descriptions, package, select, workspace_root};

#[derive(Parser)]
#[command(about = "Build and package the project's FMUs", version)]
struct Args {
    /// FMUs to build (modelIdentifiers); all when none is given.
    names: Vec<String>,
    /// Package the libraries already in target/release without running cargo.
    #[arg(long)]
    no_cargo: bool,
    /// Only rewrite modelDescription/*.xml and docs/parameters.md from the variable tables.
    #[arg(long)]
    write_descriptions: bool,
    /// Only check that modelDescription/*.xml and docs/parameters.md are up to date; fails if stale.
    #[arg(long)]
    check_descriptions: bool,
}

fn run(args: Args) -> Result<(), String> {
    let root = workspace_root();
    if args.write_descriptions || args.check_descriptions {
        let mut stale = Vec::new();
        for (path, content) in descriptions(&root)? {
            let current = std::fs::read_to_string(&path).unwrap_or_default();
            if current != content {
                if args.write_descriptions {
                    if let Some(d) = path.parent() {
                        std::fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
                    }
                    std::fs::write(&path, content).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
                    println!("wrote {}", path.display());
                } else {
                    stale.push(path.display().to_string());
                }
            }
        }
        if !stale.is_empty() {
            return Err(format!(
                "stale generated files: {} (run `cargo run -p fmu-build -- --write-descriptions`)",
                stale.join(", ")
            ));
        }
        return Ok(());
    }
    let fmus = select(&args.names)?;
    if !args.no_cargo {
        cargo_build(&root, &fmus)?;
    }
    for f in fmus {
        let path = package(&root, f)?;
        println!("{}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: error: {e}");
            ExitCode::FAILURE
        }
    }
}
