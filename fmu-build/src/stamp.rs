//! The build stamp of the packaged descriptions: the commit and its date, read from git.

use std::path::Path;
use std::process::Command;

use ims_fmu::description::BuildStamp;

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .current_dir(root)
        .env("TZ", "UTC")
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The stamp of the tree at `root`: HEAD's hash (with `-dirty` when tracked files differ from it) and
/// HEAD's committer date in UTC. Without git (e.g. an exported source tree) the commit is "unknown" and
/// there is no date: never the wall clock.
pub fn read(root: &Path) -> BuildStamp {
    let commit = git(root, &["rev-parse", "HEAD"]);
    let date = git(
        root,
        &["log", "-1", "--format=%cd", "--date=format-local:%Y-%m-%dT%H:%M:%SZ"],
    );
    match (commit, date) {
        (Some(commit), Some(date)) if !commit.is_empty() => {
            let dirty = git(root, &["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
            BuildStamp {
                commit: if dirty { format!("{commit}-dirty") } else { commit },
                date: Some(date),
            }
        }
        _ => BuildStamp {
            commit: "unknown".into(),
            date: None,
        },
    }
}
