//! Bad input to `forage-cli run`: exit code 2, one `error:` line naming the source, the key and what is allowed, no output file.
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot set up its temp folder or start the binary should fail loudly"
)]

use forage_core::scratch::Scratch;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh, empty folder for one case: `<temp>/forage-cli-bad-input-<pid>-<case>`.
/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::new(&format!("cli-bad-input-{case}"))
}

/// Writes a scenario file into `dir` and returns its path.
fn write_scenario(dir: &Path, file: &str, text: &str) -> PathBuf {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `forage-cli run <args> --steps 50 --timeseries <dir>/ts.csv`, checks the common contract
/// of a rejected input and returns the single stderr line.
///
/// The contract: exit code 2, nothing on stdout, exactly one stderr line starting with `error:`,
/// no panic text, and neither the time-series file nor a temporary sibling of it left behind.
fn rejected(dir: &Path, args: &[&str]) -> String {
    let ts = dir.join("ts.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .arg("run")
        .args(args)
        .args(["--steps", "50", "--timeseries"])
        .arg(&ts)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let what = format!("args {args:?}\nstdout: {stdout}\nstderr: {stderr}");
    assert_eq!(out.status.code(), Some(2), "exit code; {what}");
    assert!(stdout.is_empty(), "nothing on stdout; {what}");
    assert!(!stderr.contains("panicked"), "no panic; {what}");
    assert_eq!(stderr.lines().count(), 1, "exactly one stderr line; {what}");
    assert!(stderr.ends_with('\n'), "the line is terminated; {what}");
    let line = stderr.trim_end().to_string();
    assert!(line.starts_with("error: "), "starts with `error: `; {what}");
    assert!(!ts.exists(), "no time-series file; {what}");
    let leftovers: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("ts.csv"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "no temporary files {leftovers:?}; {what}"
    );
    line
}

/// Asserts that `line` contains every one of `parts`.
fn assert_mentions(line: &str, parts: &[&str]) {
    for p in parts {
        assert!(line.contains(p), "expected {p:?} in the error line: {line}");
    }
}

#[test]
fn unknown_scenario_lists_the_builtin_names() {
    let dir = case_dir("unknown-scenario");
    let line = rejected(&dir, &["--scenario", "no-such-scenario"]);
    assert_mentions(
        &line,
        &[
            "no-such-scenario",
            "scenario",
            "partition-sweep",
            "partition-small",
            "partition-large",
        ],
    );
}

#[test]
fn unknown_strategy_lists_the_allowed_names() {
    let dir = case_dir("unknown-strategy");
    let line = rejected(&dir, &["--strategy", "fastest"]);
    assert_mentions(
        &line,
        &[
            "fastest", "strategy", "always", "never", "m-2011", "m-2013", "m-sgu", "m-agu",
            "greedy", "oracle",
        ],
    );
}

#[test]
fn unknown_challenge_lists_the_builtin_challenges() {
    let dir = case_dir("unknown-challenge");
    let line = rejected(&dir, &["--challenge", "sometimes"]);
    assert_mentions(
        &line,
        &[
            "sometimes",
            "challenge",
            "constant-short",
            "constant-long",
            "step-up",
            "step-down",
            "reoccurring",
            "reoccurring-sls",
        ],
    );
}

#[test]
fn negative_delay_names_the_key_and_the_allowed_range() {
    let dir = case_dir("negative-delay");
    let line = rejected(&dir, &["--set", "delays.long=-5"]);
    assert_mentions(
        &line,
        &["partition-sweep", "`delays.long`", "-5", "expected u64"],
    );
}

#[test]
fn negative_delay_in_a_file_names_the_file_the_key_and_the_line() {
    let dir = case_dir("negative-delay-file");
    let path = write_scenario(
        &dir,
        "negative.toml",
        "name = \"tiny\"\nsteps = 100\nrobots = 4\n[delays]\nshort = -1\n",
    );
    let line = rejected(&dir, &["--scenario", path.to_str().unwrap()]);
    assert_mentions(
        &line,
        &[
            &path.display().to_string(),
            "`delays.short`",
            "-1",
            "expected u64",
            "line 5",
        ],
    );
}

#[test]
fn zero_robots_is_rejected() {
    let dir = case_dir("zero-robots");
    let line = rejected(&dir, &["--robots", "0"]);
    // The value came from the flag: the flag is named, with what is allowed.
    assert_mentions(
        &line,
        &["--robots", "0", "at least 1", "allowed: 1 to 100000"],
    );
}

/// The built-in scenarios size their arena to the team (`arena.sources = 0` means ceil(n/2)
/// sources, 0.25 m of region height each), so 5000 robots fit in them. Pinning the arena to the
/// 4 sources of the small Webots environment makes 5000 robots more than it can place.
#[test]
fn more_robots_than_the_arena_can_place_is_rejected() {
    let dir = case_dir("too-many-robots");
    let line = rejected(
        &dir,
        &[
            "--scenario",
            "partition-small",
            "--set",
            "arena.sources=4",
            "--set",
            "arena.caches=3",
            "--robots",
            "5000",
        ],
    );
    assert_mentions(&line, &["partition-small", "`robots`", "5000", "fit"]);
}

#[test]
fn probability_outside_unit_interval_is_rejected() {
    let dir = case_dir("greedy-eps");
    let line = rejected(&dir, &["--set", "decision.greedy_eps=1.5"]);
    assert_mentions(
        &line,
        &["partition-sweep", "decision.greedy_eps", "1.5", "[0, 1]"],
    );
}

#[test]
fn unknown_override_key_is_named() {
    let dir = case_dir("unknown-set-key");
    let line = rejected(&dir, &["--set", "robot.bogus=1"]);
    // The message names the key and lists the allowed ones (`speed` is one of them).
    assert_mentions(&line, &["partition-sweep", "bogus", "allowed: ", "speed"]);
}

#[test]
fn unknown_top_level_key_in_a_file_names_the_file_and_the_key() {
    let dir = case_dir("unknown-file-key");
    let path = write_scenario(
        &dir,
        "unknown-key.toml",
        "name = \"tiny\"\nsteps = 100\nrobots = 4\nbogus_key = 3\n",
    );
    let line = rejected(&dir, &["--scenario", path.to_str().unwrap()]);
    assert_mentions(
        &line,
        &[&path.display().to_string(), "bogus_key", "allowed: "],
    );
}

/// An error that cites a line must cite the line of the user's file: here `bogus_key` is on
/// line 4, and a message pointing at line 1 (where the file says `name = "tiny"`) misleads.
#[test]
fn unknown_key_in_a_file_cites_its_real_line() {
    let dir = case_dir("unknown-file-key-line");
    let path = write_scenario(
        &dir,
        "unknown-key.toml",
        "name = \"tiny\"\nsteps = 100\nrobots = 4\nbogus_key = 3\n",
    );
    let line = rejected(&dir, &["--scenario", path.to_str().unwrap()]);
    if let Some(at) = line.find("line ") {
        let cited: String = line[at + 5..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        assert_eq!(cited, "4", "cited line of `bogus_key`: {line}");
    }
}

#[test]
fn malformed_toml_names_the_file() {
    let dir = case_dir("malformed-toml");
    let path = write_scenario(
        &dir,
        "malformed.toml",
        "name = \"tiny\"\nsteps = = 100\n[robot\n",
    );
    let line = rejected(&dir, &["--scenario", path.to_str().unwrap()]);
    assert_mentions(&line, &[&path.display().to_string()]);
}

/// A team size from the command line is refused as the flag's value (`Origin::Option`), not
/// blamed on the scenario file; a value the file holds names the file.
#[test]
fn zero_robots_with_a_scenario_file_names_the_file() {
    let dir = case_dir("zero-robots-file");
    let path = write_scenario(
        &dir,
        "tiny.toml",
        "name = \"tiny\"\nsteps = 100\nrobots = 4\n",
    );
    let line = rejected(
        &dir,
        &["--scenario", path.to_str().unwrap(), "--robots", "0"],
    );
    assert_mentions(&line, &["--robots", "at least 1"]);
    assert!(!line.contains("tiny.toml"), "not the file's value: {line}");
    let path = write_scenario(
        &dir,
        "zero.toml",
        "name = \"tiny\"\nsteps = 100\nrobots = 0\n",
    );
    let line = rejected(&dir, &["--scenario", path.to_str().unwrap()]);
    assert_mentions(
        &line,
        &[&path.display().to_string(), "`robots`", "at least 1"],
    );
}

#[test]
fn unknown_topology_lists_the_allowed_names() {
    let dir = case_dir("unknown-topology");
    let line = rejected(&dir, &["--topology", "mesh"]);
    assert_mentions(
        &line,
        &[
            "mesh",
            "topology",
            "none",
            "ring",
            "regular:K",
            "small-world",
            "full",
            "gama",
        ],
    );
}

#[test]
fn trace_robot_outside_the_team_is_rejected() {
    let dir = case_dir("trace-robots");
    let trace = dir.join("trace.csv");
    let line = rejected(
        &dir,
        &[
            "--robots",
            "4",
            "--robot-trace",
            trace.to_str().unwrap(),
            "--trace-robots",
            "7",
        ],
    );
    assert_mentions(&line, &["trace-robots", "7", "0 to 3"]);
    assert!(!trace.exists());
}

#[test]
fn zero_record_interval_is_rejected_and_writes_no_recording() {
    let dir = case_dir("record-every");
    let mcap = dir.join("ep.mcap");
    let line = rejected(
        &dir,
        &["--mcap", mcap.to_str().unwrap(), "--record-every", "0"],
    );
    assert_mentions(&line, &["--record-every", ">= 1"]);
    assert!(!mcap.exists());
}

#[test]
fn a_recording_into_a_missing_folder_is_refused_before_the_run() {
    let dir = case_dir("mcap-missing-dir");
    let mcap = dir.join("no-such-folder").join("ep.mcap");
    let line = rejected(&dir, &["--mcap", mcap.to_str().unwrap()]);
    assert_mentions(&line, &["no-such-folder"]);
}
