//! Helpers shared by the CLI's integration tests.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// Starts `forage-cli args` in `dir`, kills it after `after`, and says whether it was still
/// running then (the kill landed during the run).
pub fn run_and_kill(dir: &Path, args: &[&str], after: Duration) -> bool {
    let mut child = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .stderr(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("start forage-cli");
    std::thread::sleep(after);
    let running = child.try_wait().expect("poll forage-cli").is_none();
    child.kill().ok();
    child.wait().expect("reap forage-cli");
    running
}

/// Runs `forage-cli args` in `dir` with the crash `fault` (`FORAGE_FAULT`, e.g.
/// `after-row:3`) and returns its exit code ([`forage_lab::fault::EXIT`] when the fault struck).
pub fn run_with_fault(dir: &Path, args: &[&str], fault: &str) -> Option<i32> {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .env("FORAGE_FAULT", fault)
        .stderr(Stdio::null())
        .stdout(Stdio::null())
        .status()
        .expect("start forage-cli")
        .code()
}
