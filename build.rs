//! Records the source the binary was built from (`git describe --always --dirty`, "unknown"
//! outside a git checkout) as `RCDEM_BUILD`, written to every `summary.json`, so that a run can
//! be traced to its commit.

use std::process::Command;

fn main() {
    let build = Command::new("git")
        .args(["describe", "--always", "--dirty", "--abbrev=10"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=RCDEM_BUILD={build}");
    for path in [".git/HEAD", ".git/index", ".git/refs/heads", "src"] {
        if std::path::Path::new(path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
}
