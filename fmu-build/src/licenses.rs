//! The licence texts of every crate compiled into an FMU's binary, per platform, from the Cargo
//! metadata: cargo-about renders `fmu-build/licenses/third-party.hbs` with the allowed licences of
//! `about.toml` (the same list as deny.toml). A licence outside that list fails the build.
//!
//! cargo-about scans every crate's licence files (about 10 s per FMU and platform), so each text is
//! kept in `target/fmu-build/licenses/` under a hash of everything it depends on: Cargo.lock,
//! about.toml, the template, the package and the target triple.

use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

use crate::platform::Platform;
use crate::registry::FmuSpec;

/// Target triple of the plain host build (binaries/linux64).
const HOST_TRIPLE: &str = "x86_64-unknown-linux-gnu";

/// The template cargo-about renders, relative to the workspace root.
pub const TEMPLATE: &str = "fmu-build/licenses/third-party.hbs";

/// What to run when cargo-about is missing.
pub const INSTALL: &str = "cargo install --locked cargo-about --features cli";

fn triple(p: &Platform) -> &'static str {
    p.target.unwrap_or(HOST_TRIPLE)
}

/// The FMU's Cargo.toml: package `ims-plant-fmu` lives in fmus/ims-plant.
fn manifest(root: &Path, f: &FmuSpec) -> PathBuf {
    root.join("fmus")
        .join(f.package.trim_end_matches("-fmu"))
        .join("Cargo.toml")
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The licence texts of the crates in `f`'s binary for platform `p`.
pub fn third_party(root: &Path, target_dir: &Path, f: &FmuSpec, p: &Platform) -> Result<String, String> {
    let (lock, config, template) = (root.join("Cargo.lock"), root.join("about.toml"), root.join(TEMPLATE));
    let mut h = Sha256::new();
    for part in [
        read(&lock)?,
        read(&config)?,
        read(&template)?,
        f.package.as_bytes().to_vec(),
        triple(p).as_bytes().to_vec(),
    ] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(&part);
    }
    let key: String = h.finalize().iter().take(16).map(|b| format!("{b:02x}")).collect();
    let cache = target_dir.join("fmu-build").join("licenses");
    let cached = cache.join(format!("{}-{}-{key}.txt", f.identifier, p.fmi_dir));
    if let Ok(text) = std::fs::read_to_string(&cached) {
        return Ok(text);
    }
    std::fs::create_dir_all(&cache).map_err(|e| format!("cannot create {}: {e}", cache.display()))?;
    let partial = cached.with_extension("partial");
    let out = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
        .current_dir(root)
        .arg("about")
        .arg("generate")
        .args(["--frozen", "--fail", "--target", triple(p)])
        .arg("--manifest-path")
        .arg(manifest(root, f))
        .arg("--config")
        .arg(&config)
        .arg("--output-file")
        .arg(&partial)
        .arg(&template)
        .output()
        .map_err(|e| format!("cannot run cargo about ({e}); install it with `{INSTALL}`"))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let hint = if stderr.contains("no such command") {
            format!("; install it with `{INSTALL}`")
        } else {
            String::new()
        };
        return Err(format!(
            "{}: cargo about generate --target {} failed{hint} (a licence outside about.toml's accepted list fails here too):\n{stderr}",
            f.identifier,
            triple(p)
        ));
    }
    std::fs::rename(&partial, &cached).map_err(|e| format!("cannot write {}: {e}", cached.display()))?;
    std::fs::read_to_string(&cached).map_err(|e| format!("cannot read {}: {e}", cached.display()))
}

/// The archive entries of `f`'s third-party licences for `platforms`: one
/// `documentation/licenses/third-party.txt` when every platform links the same crates, otherwise one
/// `third-party-<platform>.txt` each.
pub fn entries(
    root: &Path,
    target_dir: &Path,
    f: &FmuSpec,
    platforms: &[Platform],
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let texts: Vec<(&str, String)> = platforms
        .iter()
        .map(|p| third_party(root, target_dir, f, p).map(|t| (p.fmi_dir, t)))
        .collect::<Result<_, _>>()?;
    let same = texts.windows(2).all(|w| w[0].1 == w[1].1);
    Ok(match (same, texts.first()) {
        (true, Some((_, t))) => vec![(
            "documentation/licenses/third-party.txt".to_string(),
            t.clone().into_bytes(),
        )],
        _ => texts
            .into_iter()
            .map(|(dir, t)| (format!("documentation/licenses/third-party-{dir}.txt"), t.into_bytes()))
            .collect(),
    })
}
