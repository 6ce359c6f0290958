//! Records the git commit forage-lab is built from (`FORAGE_GIT_COMMIT`: HEAD when it was built,
//! "unknown" outside a git checkout), so a sweep's provenance names the code that ran, not
//! whatever folder the user runs it in.

fn main() {
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "unknown".into());
    // The build-script protocol: cargo reads these lines.
    println!("cargo:rustc-env=FORAGE_GIT_COMMIT={commit}");
    for p in [
        "../../.git/HEAD",
        "../../.git/refs/heads",
        "../../.git/packed-refs",
    ] {
        println!("cargo:rerun-if-changed={p}");
    }
}
