//! Hostile input through the binary: each case exits 2 with one `error:` line naming where the
//! value came from, and changes no file or folder that existed before (issue: results that
//! cannot be lost, mixed or faked).
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot set up its temp folder or start the binary should fail loudly"
)]

mod common;

use forage_core::scratch::Scratch;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::new(&format!("hostile-{case}"))
}

/// Every entry under `dir` with its kind and bytes (links as their target).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            let what = if meta.file_type().is_symlink() {
                format!("link {}", std::fs::read_link(&p).unwrap().display())
            } else if meta.is_dir() {
                stack.push(p.clone());
                "dir".to_string()
            } else if meta.is_file() {
                use std::os::unix::fs::PermissionsExt as _;
                format!(
                    "file {:o} {:?}",
                    meta.permissions().mode(),
                    std::fs::read(&p).unwrap()
                )
            } else {
                "special".to_string()
            };
            out.insert(p, what);
        }
    }
    out
}

/// Runs the binary in `dir` and checks the refusal contract; returns the error line.
fn refused(dir: &Path, args: &[&str], mentions: &[&str]) -> String {
    let before = snapshot(dir);
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let what = format!(
        "args {args:?}\nstdout: {}\nstderr: {stderr}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(out.status.code(), Some(2), "exit code; {what}");
    assert!(!stderr.contains("panicked"), "no panic; {what}");
    assert_eq!(stderr.lines().count(), 1, "one line; {what}");
    let line = stderr.trim_end().to_string();
    assert!(line.starts_with("error: "), "{what}");
    for m in mentions {
        assert!(line.contains(m), "expected {m:?} in: {line}");
    }
    assert_eq!(
        snapshot(dir),
        before,
        "nothing in the folder changed; {what}"
    );
    line
}

#[cfg(unix)]
#[test]
fn outputs_onto_devices_pipes_folders_and_links_to_them_are_refused() {
    use std::os::unix::fs::FileTypeExt as _;
    let dir = case_dir("outputs");
    let run = ["run", "--steps", "50"];
    let with = |flag: &str, path: &str| -> Vec<String> {
        run.iter()
            .map(|s| s.to_string())
            .chain([flag.to_string(), path.to_string()])
            .collect()
    };
    for flag in ["--timeseries", "--mcap", "--robot-trace"] {
        let args = with(flag, "/dev/full");
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&dir, &args, &[flag, "/dev/full", "is a device"]);
    }
    assert!(
        std::fs::metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    refused(
        &dir,
        &["run", "--steps", "50", "--timeseries", "sub"],
        &["--timeseries", "is a folder"],
    );
    std::os::unix::fs::symlink("/dev/null", dir.join("to-null")).unwrap();
    refused(
        &dir,
        &["run", "--steps", "50", "--mcap", "to-null"],
        &["--mcap", "is a device"],
    );
    if Command::new("mkfifo")
        .arg(dir.join("pipe"))
        .status()
        .is_ok_and(|s| s.success())
    {
        refused(
            &dir,
            &["run", "--steps", "50", "--timeseries", "pipe"],
            &["a named pipe"],
        );
    }
    std::fs::write(dir.join("kept.csv"), b"keep me").unwrap();
    refused(
        &dir,
        &[
            "run",
            "--steps",
            "50",
            "--timeseries",
            "kept.csv",
            "--mcap",
            "./kept.csv",
        ],
        &["given for both --timeseries and --mcap"],
    );
    assert_eq!(std::fs::read(dir.join("kept.csv")).unwrap(), b"keep me");
}

#[test]
fn bounds_are_checked_before_anything_is_allocated_or_created() {
    let dir = case_dir("bounds");
    refused(
        &dir,
        &["run", "--robots", "4294967295"],
        &["--robots", "100000", "GB"],
    );
    refused(
        &dir,
        &["sweep", "--reps", "18446744073709551615", "--out", "o"],
        &["--reps"],
    );
    refused(
        &dir,
        &["sweep", "--reps", "0", "--out", "o"],
        &["--reps", "allowed: 1 to 100000"],
    );
    refused(
        &dir,
        &["sweep", "--jobs", "100000", "--out", "o"],
        &["--jobs", "per core"],
    );
    refused(
        &dir,
        &["sweep", "--bootstrap", "18446744073709551615", "--out", "o"],
        &["--bootstrap"],
    );
    refused(
        &dir,
        &["sweep", "--bootstrap", "0", "--out", "o"],
        &["--bootstrap"],
    );
    refused(&dir, &["calibrate", "--reps", "0"], &["--reps"]);
    refused(&dir, &["detect", "--reps", "0"], &["--reps"]);
    refused(
        &dir,
        &["detect", "--window", "0"],
        &["--window", "1 to 10000"],
    );
    refused(
        &dir,
        &["detect", "--window", "18446744073709551615"],
        &["--window", "1 to 10000"],
    );
    // `reproduce`'s names are positional; a curve's `--reps 1` is refused before any other
    // experiment runs, and before its folder is made.
    refused(
        &dir,
        &["reproduce", "nope", "--out", "o"],
        &["experiment name \"nope\" is neither", "table-5"],
    );
    refused(
        &dir,
        &[
            "reproduce",
            "table-5",
            "figure-22",
            "--reps",
            "1",
            "--out",
            "o",
        ],
        &["--reps", "at least 2 replicates"],
    );
    refused(
        &dir,
        &["curves", "--robots", "100000", "--reps", "100000"],
        &["--robots", "makes 50000000000 episodes", "at most 1000000"],
    );
    refused(
        &dir,
        &["optimum", "--robots", "0"],
        &["--robots", "at least 1"],
    );
    let line = refused(
        &dir,
        &[
            "curves",
            "--scenario",
            "partition-small",
            "--strategy",
            "nope",
        ],
        &["--strategy = \"nope\" is not a known strategy", "m-agu"],
    );
    assert_eq!(line.matches("allowed").count(), 1, "{line}");
    refused(
        &dir,
        &["optimum", "--scenario", "partition-small", "--robots", "2"],
        &[
            "--scenario partition-small",
            "not a task-allocation scenario",
        ],
    );
    refused(&dir, &["bench", "--jobs", "100000"], &["--jobs"]);
    refused(
        &dir,
        &["bench", "--scale-rounds", "0"],
        &["--scale-rounds", "1 to 20"],
    );
    refused(
        &dir,
        &["bench", "--scale-rounds", "21"],
        &["--scale-rounds", "1 to 20"],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--robots",
            "10",
            "--strategies",
            "greedy",
            "--reps",
            "100000",
            "--steps",
            "10",
            "--grid",
            "comms.latency=1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47,48,49,50",
            "--out",
            "o",
        ],
        &["the sweep grid", "episodes", "at most 1000000"],
    );
}

#[test]
fn nan_and_infinity_are_refused_wherever_a_number_is_read() {
    let dir = case_dir("nan");
    refused(
        &dir,
        &["sweep", "--points", "nan,inf", "--out", "o"],
        &["--points", "NaN"],
    );
    refused(
        &dir,
        &["run", "--set", "gama.beta=nan"],
        &["`gama.beta`", "finite"],
    );
    refused(
        &dir,
        &["sweep", "--set", "robot.speed=inf", "--out", "o"],
        &["`robot.speed`", "finite"],
    );
    std::fs::write(
        dir.join("s.toml"),
        "name = \"s\"\nsteps = 10\nrobots = 2\nseconds_per_step = nan\n",
    )
    .unwrap();
    refused(
        &dir,
        &["run", "--scenario", "s.toml"],
        &["s.toml", "seconds_per_step", "finite"],
    );
}

#[test]
fn a_sweep_validates_its_whole_grid_before_its_folder_is_made() {
    let dir = case_dir("validate-first");
    refused(&dir, &["sweep", "--robots", "0", "--out", "o"], &["robots"]);
    refused(
        &dir,
        &["sweep", "--robots", "10,0", "--out", "o"],
        &["robots"],
    );
    refused(&dir, &["sweep", "--steps", "0", "--out", "o"], &["steps"]);
    refused(
        &dir,
        &["sweep", "--grid", "comms.loss=0.5,1.5", "--out", "o"],
        &["`comms.loss`", "[0, 1]"],
    );
    // A bad gama key is refused although no gama episode is in the grid.
    refused(
        &dir,
        &[
            "sweep",
            "--topologies",
            "ring",
            "--set",
            "gama.beta=-1",
            "--out",
            "o",
        ],
        &["`gama.beta`"],
    );
    assert!(!dir.join("o").exists());
}

#[test]
fn command_line_errors_are_one_line_and_name_their_flag() {
    let dir = case_dir("messages");
    refused(&dir, &["run", "--robots", "-1"], &["--robots", "-1"]);
    refused(
        &dir,
        &["run", "--no-such-flag"],
        &["--no-such-flag", "--help"],
    );
    refused(
        &dir,
        &["sweep", "--reps", "x", "--out", "o"],
        &["--reps", "'x'"],
    );
    refused(
        &dir,
        &["run", "--set", "comms.loss=1.5"],
        &["`comms.loss`", "[0, 1]"],
    );
}

fn forage_ok(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A small sweep (8 episodes) into `out` (relative to the case folder).
const SMALL: &[&str] = &[
    "sweep",
    "--challenge",
    "step-down",
    "--robots",
    "6",
    "--reps",
    "2",
    "--steps",
    "800",
    "--strategies",
    "greedy,m-agu",
    "--topologies",
    "none,full",
    "--quiet",
    "--jobs",
    "1",
    "--bootstrap",
    "50",
];

fn small(dir: &Path, out: &str, extra: &[&str]) {
    let mut a: Vec<&str> = SMALL.to_vec();
    a.extend(["--out", out]);
    a.extend(extra);
    forage_ok(dir, &a);
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Puts a finished folder back to "interrupted": the rows become the partial file.
fn unfinish(d: &Path) {
    std::fs::rename(d.join("episodes.csv"), d.join("episodes.partial.csv")).unwrap();
    std::fs::rename(d.join("timings.csv"), d.join("timings.partial.csv")).unwrap();
    std::fs::rename(d.join("digests.csv"), d.join("digests.partial.csv")).unwrap();
}

#[test]
fn a_resume_checks_every_row_and_the_recorded_values() {
    let dir = case_dir("resume");
    small(&dir, "full", &[]);
    let reference = read(&dir.join("full/episodes.csv"));
    let borda = read(&dir.join("full/borda.md"));
    // Appended garbage and an edited seed: dropped with a warning naming the line, rerun.
    small(&dir, "r", &[]);
    unfinish(&dir.join("r"));
    let p = dir.join("r/episodes.partial.csv");
    let mut lines: Vec<String> = read(&p).lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    f[6] = "4242".into();
    lines[2] = f.join(",");
    lines.push("garbage,that,is,not,a,row".into());
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    let warnings = forage_ok(&dir, &["sweep", "--resume", "r"]);
    assert!(
        warnings.contains("line 3 dropped (a seed other than the cell's paired seed)"),
        "{warnings}"
    );
    assert!(
        warnings.contains("line 10 dropped (a field is missing or extra)"),
        "{warnings}"
    );
    assert_eq!(read(&dir.join("r/episodes.csv")), reference);
    assert_eq!(
        read(&dir.join("r/borda.md")),
        borda,
        "the recorded --bootstrap 50 was used"
    );
    // Flags that disagree with the record are refused; nothing changes.
    unfinish(&dir.join("r"));
    refused(
        &dir,
        &["sweep", "--resume", "r", "--shard", "1/2"],
        &["--shard", "1/2", "no shard"],
    );
    refused(
        &dir,
        &["sweep", "--resume", "r", "--out", "elsewhere"],
        &["--out", "elsewhere"],
    );
    refused(
        &dir,
        &["sweep", "--resume", "r", "--bootstrap", "1000"],
        &["--bootstrap", "50"],
    );
    refused(
        &dir,
        &["sweep", "--resume", "r", "--points", "1,0"],
        &["--points"],
    );
    // A shard resumed as another shard is refused.
    small(&dir, "s1", &["--shard", "1/2"]);
    unfinish(&dir.join("s1"));
    refused(
        &dir,
        &["sweep", "--resume", "s1", "--shard", "2/2"],
        &["--shard", "2/2", "1/2"],
    );
    // An edited scenario file is refused by name.
    std::fs::write(dir.join("s.toml"), forage_core_scenario()).unwrap();
    small(&dir, "f", &["--scenario", "s.toml"]);
    unfinish(&dir.join("f"));
    std::fs::write(
        dir.join("s.toml"),
        forage_core_scenario().replace("speed = 0.03 ", "speed = 0.02 "),
    )
    .unwrap();
    refused(
        &dir,
        &["sweep", "--resume", "f"],
        &["--scenario", "s.toml", "was edited"],
    );
}

/// The built-in scenario's text, as a user would copy it.
fn forage_core_scenario() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/partition-sweep.toml"
    ))
    .unwrap()
}

#[test]
fn a_second_run_of_one_folder_is_refused() {
    let dir = case_dir("lock");
    small(&dir, "r", &[]);
    unfinish(&dir.join("r"));
    std::fs::write(dir.join("r/lock"), "pid 1 host another-machine\n").unwrap();
    refused(
        &dir,
        &["sweep", "--resume", "r"],
        &["in use by pid 1 on host another-machine"],
    );
}

#[test]
fn merge_refuses_misuse_and_leaves_no_output() {
    let dir = case_dir("merge");
    small(&dir, "s1", &["--shard", "1/2"]);
    small(&dir, "s2", &["--shard", "2/2"]);
    refused(&dir, &["merge", "s1", "s1", "--out", "m"], &["given twice"]);
    refused(
        &dir,
        &["merge", "s1", "s2", "--out", "s1"],
        &["one of the inputs"],
    );
    refused(
        &dir,
        &["merge", "s1", "--out", "m"],
        &["a shard is missing"],
    );
    // A foreign row in an input is named by file and line.
    let p = dir.join("s2/episodes.csv");
    let original = read(&p);
    let mut lines: Vec<String> = original.lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    f[2] = "99".into();
    lines[1] = f.join(",");
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    refused(
        &dir,
        &["merge", "s1", "s2", "--out", "m"],
        &["s2/episodes.csv", "line 2", "not a cell"],
    );
    std::fs::write(&p, "a,b\n1,2\n").unwrap();
    refused(
        &dir,
        &["merge", "s1", "s2", "--out", "m"],
        &["s2/episodes.csv"],
    );
    std::fs::write(&p, original).unwrap();
    forage_ok(&dir, &["merge", "s1", "s2", "--out", "m"]);
    small(&dir, "full", &[]);
    assert_eq!(
        read(&dir.join("m/episodes.csv")),
        read(&dir.join("full/episodes.csv"))
    );
}

/// Kills an uninterrupted sweep at 20 moments spread over its run (finalisation and
/// ranking included) and resumes each: the same `episodes.csv` and Borda files every time.
#[test]
fn kill_and_resume_at_every_row_gives_the_same_bytes() {
    let dir = case_dir("kill");
    let files = ["episodes.csv", "borda.md", "borda.csv", "borda_cells.csv"];
    let run = |out: &str, long: bool| -> Vec<String> {
        let mut args: Vec<&str> = SMALL
            .iter()
            .map(|a| if long && *a == "800" { "4000" } else { a })
            .collect();
        args.extend(["--out", out]);
        args.into_iter().map(String::from).collect()
    };
    let bytes =
        |out: &str| -> Vec<String> { files.iter().map(|f| read(&dir.join(out).join(f))).collect() };
    let lines = |p: std::path::PathBuf| read(&p).lines().count().saturating_sub(1);
    let mut whole = std::time::Duration::ZERO;
    for (out, long) in [("full", false), ("full-long", true)] {
        let args = run(out, long);
        let start = std::time::Instant::now();
        forage_ok(&dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
        whole = start.elapsed();
    }
    let want = bytes("full");
    // A crash at every row of the 8-episode sweep, by rows and not by time (FORAGE_FAULT):
    // after a row's digest and before the row (a digest without its row: the episode runs
    // again), and after a whole row.
    for k in 1..=7usize {
        for point in ["after-digest", "after-row"] {
            let out = format!("{point}-{k}");
            let args = run(&out, false);
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let code = common::run_with_fault(&dir, &args, &format!("{point}:{k}"));
            assert_eq!(
                code,
                Some(forage_lab::fault::EXIT),
                "{out}: the fault struck"
            );
            let d = dir.join(&out);
            assert!(!d.join("episodes.csv").exists(), "{out}: not finished");
            let rows = lines(d.join("episodes.partial.csv"));
            let digests = lines(d.join("digests.partial.csv"));
            let timings = lines(d.join("timings.partial.csv"));
            let kept = if point == "after-row" { k } else { k - 1 };
            assert_eq!(
                (rows, digests, timings),
                (kept, k, k),
                "{out}: rows, digests and timings on disk (a row's timing before its digest)"
            );
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
            assert_eq!(bytes(&out), want, "{out}");
            // Every row has its timing, once (a timing without its row was dropped).
            assert_eq!(lines(d.join("timings.csv")), 8, "{out}: timings");
        }
    }
    // Real kills at ten moments of a longer sweep (a kill may land anywhere, even inside a
    // write): whatever it left, the resumed folder holds the same bytes.
    let want = bytes("full-long");
    for i in 1..=10u32 {
        let out = format!("k{i}");
        let args = run(&out, true);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        common::run_and_kill(&dir, &args, whole * i / 11);
        if dir.join(&out).join("grid.json").exists() {
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
        } else {
            // Killed before the folder was made: there is nothing to resume; start again.
            forage_ok(&dir, &args);
        }
        assert_eq!(bytes(&out), want, "kill {i}");
        assert_eq!(
            lines(dir.join(&out).join("timings.csv")),
            8,
            "kill {i}: timings"
        );
    }
}

#[test]
fn a_refusal_names_the_file_key_or_grid_dimension_it_came_from() {
    let dir = case_dir("origins");
    let base = forage_core_scenario();
    std::fs::write(
        dir.join("bad-strategy.toml"),
        base.replace("strategy = \"m-agu\"", "strategy = \"nope\""),
    )
    .unwrap();
    refused(
        &dir,
        &["run", "--scenario", "bad-strategy.toml"],
        &["bad-strategy.toml", "`strategy`", "nope"],
    );
    std::fs::write(
        dir.join("shadow.toml"),
        format!("{base}\n[schedules]\nconstant-short = [[0, 500]]\n"),
    )
    .unwrap();
    refused(
        &dir,
        &["run", "--scenario", "shadow.toml"],
        &["shadow.toml", "`schedules.constant-short`", "built-in"],
    );
    std::fs::write(
        dir.join("late.toml"),
        format!("{base}\n[schedules]\nlate = [[100, 10]]\n"),
    )
    .unwrap();
    refused(
        &dir,
        &["run", "--scenario", "late.toml"],
        &["late.toml", "`schedules.late[0]`", "step 0"],
    );
    refused(
        &dir,
        &["sweep", "--grid", "robot.speed=abc", "--out", "o"],
        &["--grid robot.speed=abc", "`robot.speed`"],
    );
    refused(
        &dir,
        &["sweep", "--set", "robot.speed=abc", "--out", "o"],
        &["--set robot.speed=abc"],
    );
}

/// A reader that stops reading (`forage-cli run | head -1`) ends the output quietly: exit 0,
/// no panic, and the files the command writes are written whole.
#[test]
fn a_closed_output_pipe_is_not_a_panic() {
    use std::process::Stdio;
    let dir = case_dir("closed-pipe");
    let ts = dir.join("ts.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(["run", "--steps", "500", "--timeseries"])
        .arg(&ts)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the command prints anything.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
    let rows = std::fs::read_to_string(&ts).unwrap().lines().count();
    assert_eq!(
        rows,
        1 + 6,
        "the time series is whole: header and steps 0 to 500"
    );
}

// ---- Round 2 (issue: a row says what ran, a lock cannot outlive its holder, nothing hangs,
// panics or is trusted unchecked). One test per class at least.

/// Runs the binary in `dir` with `args` (as OS strings) and returns (exit code, stdout, stderr).
fn forage(dir: &Path, args: &[&std::ffi::OsStr]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Class 1: a grid dimension drives what runs or is refused; two sources of one key are refused.
#[test]
fn class1_grid_dimensions_that_would_mislabel_rows_are_refused() {
    let dir = case_dir("c1");
    for (dim, flag) in [
        ("robots=5,7", "--robots"),
        ("steps=100,200", "--steps"),
        ("strategy=greedy,m-agu", "--strategies"),
        ("topology=ring,full", "--topologies"),
        ("challenge=step-up,step-down", "--challenge"),
    ] {
        refused(
            &dir,
            &["sweep", "--robots", "6", "--grid", dim, "--out", "o"],
            &[&format!("--grid {dim}"), "not a --grid dimension", flag],
        );
    }
    refused(
        &dir,
        &["sweep", "--set", "robots=6", "--out", "o"],
        &["--set robots=6", "--robots"],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--steps",
            "100",
            "--set",
            "steps=200",
            "--out",
            "o",
        ],
        &["--set steps=200", "--steps"],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--grid",
            "robot.speed=0.02,0.03",
            "--grid",
            "robot.speed=0.04",
            "--out",
            "o",
        ],
        &["--grid robot.speed=0.04", "given again"],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--set",
            "robot.speed=0.02",
            "--grid",
            "robot.speed=0.03",
            "--out",
            "o",
        ],
        &[
            "--grid robot.speed=0.03",
            "given again",
            "--set robot.speed=0.02",
        ],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--set",
            "robot={speed = 0.02}",
            "--grid",
            "robot.speed=0.03",
            "--out",
            "o",
        ],
        &["given again"],
    );
    refused(
        &dir,
        &["run", "--robots", "6", "--set", "robots=5"],
        &["--set robots=5", "`robots`"],
    );
}

/// Class 3: no input panics: a journal shard [1, 0], non-UTF-8 paths.
#[test]
fn class3_a_journal_that_would_divide_by_zero_and_non_utf8_paths_are_refused() {
    use std::os::unix::ffi::OsStrExt as _;
    let dir = case_dir("c3");
    small(&dir, "r", &[]);
    unfinish(&dir.join("r"));
    let j = dir.join("r/journal.json");
    let text = read(&j);
    std::fs::write(&j, text.replace("\"shard\": null", "\"shard\": [1, 0]")).unwrap();
    refused(
        &dir,
        &["sweep", "--resume", "r"],
        &["journal.json", "`shard`", "[1, 0]"],
    );
    for flag in ["--out", "--curves", "--resume", "--timeseries"] {
        let cmd = if flag == "--timeseries" {
            "run"
        } else {
            "sweep"
        };
        let bad = std::ffi::OsStr::from_bytes(b"x\xffy");
        let before = snapshot(&dir);
        let (code, _, stderr) = forage(&dir, &[cmd.as_ref(), flag.as_ref(), bad]);
        assert_eq!(code, Some(2), "{flag}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with(&format!("error: {flag}: ")), "{stderr}");
        assert!(stderr.contains("not UTF-8"), "{stderr}");
        assert_eq!(snapshot(&dir), before);
    }
}

/// Class 4: a pipe or a device in place of any file forage reads is refused, never read.
#[test]
fn class4_pipes_and_devices_in_place_of_inputs_are_refused_not_read() {
    let dir = case_dir("c4");
    small(&dir, "r", &[]);
    unfinish(&dir.join("r"));
    let has_mkfifo = Command::new("mkfifo")
        .arg(dir.join("probe"))
        .status()
        .is_ok_and(|s| s.success());
    let _ = std::fs::remove_file(dir.join("probe"));
    for name in [
        "lock",
        "episodes.partial.csv",
        "grid.json",
        "journal.json",
        "scenario.source.toml",
    ] {
        for kind in ["fifo", "zero"] {
            if kind == "fifo" && !has_mkfifo {
                continue;
            }
            let case = format!("{name}-{kind}");
            let d = dir.join(&case);
            copy_dir(&dir.join("r"), &d);
            let p = d.join(name);
            std::fs::remove_file(&p).unwrap();
            if kind == "fifo" {
                assert!(Command::new("mkfifo").arg(&p).status().unwrap().success());
            } else {
                std::os::unix::fs::symlink("/dev/zero", &p).unwrap();
            }
            let line = refused(&dir, &["sweep", "--resume", &case], &[name]);
            assert!(
                line.contains("named pipe")
                    || line.contains("a device")
                    || line.contains("symbolic link"),
                "{line}"
            );
        }
    }
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.csv")).unwrap();
    refused(&dir, &["borda", "zero.csv"], &["zero.csv", "a device"]);
    refused(
        &dir,
        &["run", "--scenario", "zero.csv"],
        &["zero.csv", "a device"],
    );
    refused(
        &dir,
        &["optimum", "--curves", "zero.csv"],
        &["zero.csv", "a device"],
    );
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// Class 5: every number read has a range that makes its arithmetic safe, checked first.
#[test]
fn class5_numbers_that_would_overflow_or_take_without_bound_are_refused_first() {
    let dir = case_dir("c5");
    refused(
        &dir,
        &["run", "--set", "path.length=1e18"],
        &["--set path.length=1e18", "`path.length`", "[0.001, 1000]"],
    );
    refused(
        &dir,
        &["run", "--set", "delays.long=100000000000"],
        &["`delays.long`"],
    );
    refused(&dir, &["bench", "--episodes", "1000001"], &["--episodes"]);
    refused(
        &dir,
        &[
            "run",
            "--steps",
            "100000000",
            "--record-every",
            "1",
            "--mcap",
            "x.mcap",
        ],
        &["--record-every", "samples"],
    );
    refused(
        &dir,
        &[
            "run",
            "--steps",
            "1000000",
            "--robots",
            "30",
            "--record-every",
            "1",
            "--mcap",
            "x.mcap",
        ],
        &["--record-every", "positions"],
    );
    let mut many = forage_core_scenario();
    many.push_str("\n[schedules]\n");
    for i in 0..65 {
        many.push_str(&format!("s{i} = [[0, 10]]\n"));
    }
    std::fs::write(dir.join("many.toml"), many).unwrap();
    refused(
        &dir,
        &["run", "--scenario", "many.toml"],
        &["many.toml", "`schedules`", "at most 64"],
    );
}

/// Class 6: finished and partial data are checked, never trusted; `--verify` names a row.
#[test]
fn class6_tampered_folders_are_named_and_verify_finds_the_row() {
    let dir = case_dir("c6");
    small(&dir, "r", &[]);
    let (code, stdout, stderr) = forage(
        &dir,
        &[
            "sweep".as_ref(),
            "--verify".as_ref(),
            "r".as_ref(),
            "--sample".as_ref(),
            "all".as_ref(),
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stdout.contains("8 rows match their digests; 8 of 8 re-run rows identical"),
        "{stdout}"
    );
    // One edited number in the finished file: a resume refuses it, verify names it (exit 1).
    copy_dir(&dir.join("r"), &dir.join("t"));
    let p = dir.join("t/episodes.csv");
    let mut lines: Vec<String> = read(&p).lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[3].split(',').map(str::to_string).collect();
    let delivered: u64 = f[8].parse().unwrap();
    f[8] = (delivered + 1).to_string();
    lines[3] = f.join(",");
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    refused(
        &dir,
        &["sweep", "--resume", "t"],
        &["t/episodes.csv", "line 4", "differs from its digest"],
    );
    let (code, stdout, stderr) =
        forage(&dir, &["sweep".as_ref(), "--verify".as_ref(), "t".as_ref()]);
    assert_eq!(code, Some(1), "{stdout}{stderr}");
    assert!(stdout.contains("episodes.csv line 4"), "{stdout}");
    assert!(stdout.contains("differs from its digest"), "{stdout}");
    assert!(
        stdout.contains("7 of 8 rows match their digests"),
        "{stdout}"
    );
    assert!(
        stdout.contains("re-run gives other values in delivered"),
        "{stdout}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    // A NaN, a duplicated row, a torn row in the finished file.
    for (case, edit) in [("nan", 0usize), ("dup", 1), ("torn", 2)] {
        copy_dir(&dir.join("r"), &dir.join(case));
        let p = dir.join(case).join("episodes.csv");
        let mut lines: Vec<String> = read(&p).lines().map(str::to_string).collect();
        match edit {
            0 => {
                let mut f: Vec<String> = lines[2].split(',').map(str::to_string).collect();
                f[9] = "NaN".into();
                lines[2] = f.join(",");
            }
            1 => lines.push(lines[2].clone()),
            _ => {
                let half = lines[5].len() / 2;
                lines[5].truncate(half);
            }
        }
        std::fs::write(&p, lines.join("\n") + "\n").unwrap();
        refused(&dir, &["sweep", "--resume", case], &["episodes.csv"]);
    }
    // Verify names the torn row by its line, and the cell it leaves without a row, and checks
    // every other row.
    let (code, stdout, stderr) = forage(
        &dir,
        &["sweep".as_ref(), "--verify".as_ref(), "torn".as_ref()],
    );
    assert_eq!(code, Some(1), "{stdout}{stderr}");
    assert!(
        stdout.contains("episodes.csv line 6") && stdout.contains("a field is missing or extra"),
        "{stdout}"
    );
    assert!(
        stdout.contains("a cell of the grid without its row"),
        "{stdout}"
    );
    assert!(
        stdout.contains("7 of 8 rows match their digests"),
        "{stdout}"
    );
    // An edited grid.json (steps changed, a set added) and journal (version 99, shard 3/2).
    for (case, file, from, to, names) in [
        (
            "steps",
            "grid.json",
            "\"steps\": 800",
            "\"steps\": 900",
            "was edited",
        ),
        (
            "set",
            "grid.json",
            "\"set\": []",
            "\"set\": [\"robot.speed=0.02\"]",
            "was edited",
        ),
        (
            "v99",
            "journal.json",
            "\"version\": 2",
            "\"version\": 99",
            "`version`",
        ),
        (
            "k3",
            "journal.json",
            "\"shard\": null",
            "\"shard\": [3, 2]",
            "`shard`",
        ),
    ] {
        copy_dir(&dir.join("r"), &dir.join(case));
        unfinish(&dir.join(case));
        let p = dir.join(case).join(file);
        let text = read(&p);
        assert!(text.contains(from), "{file}: {text}");
        std::fs::write(&p, text.replace(from, to)).unwrap();
        refused(&dir, &["sweep", "--resume", case], &[file, names]);
    }
    // Impossible partial rows are dropped by line (and run again): delivered -5 and 2.5, 9 steps.
    copy_dir(&dir.join("r"), &dir.join("imp"));
    unfinish(&dir.join("imp"));
    let p = dir.join("imp/episodes.partial.csv");
    let mut lines: Vec<String> = read(&p).lines().map(str::to_string).collect();
    for (i, (col, v)) in [(8, "-5"), (8, "2.5"), (7, "9")].into_iter().enumerate() {
        let mut f: Vec<String> = lines[i + 1].split(',').map(str::to_string).collect();
        f[col] = v.into();
        lines[i + 1] = f.join(",");
    }
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    let warnings = forage_ok(&dir, &["sweep", "--resume", "imp", "--quiet"]);
    assert!(warnings.contains("line 2 dropped (a count"), "{warnings}");
    assert!(warnings.contains("line 3 dropped (a count"), "{warnings}");
    assert!(
        warnings.contains("line 4 dropped (a step count other than the episode's length)"),
        "{warnings} (--quiet keeps the warnings)"
    );
    assert_eq!(
        read(&dir.join("imp/episodes.csv")),
        read(&dir.join("r/episodes.csv"))
    );
    // borda: NaN cells, a header-only file, duplicated rows.
    let rows = read(&dir.join("r/episodes.csv"));
    let mut lines: Vec<String> = rows.lines().map(str::to_string).collect();
    std::fs::write(dir.join("header.csv"), format!("{}\n", lines[0])).unwrap();
    refused(&dir, &["borda", "header.csv"], &["header.csv", "no rows"]);
    std::fs::write(dir.join("dup.csv"), format!("{rows}{}\n", lines[1])).unwrap();
    refused(
        &dir,
        &["borda", "dup.csv"],
        &["dup.csv", "second row of one cell"],
    );
    let mut f: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    f[8] = "NaN".into();
    lines[1] = f.join(",");
    std::fs::write(dir.join("nan.csv"), lines.join("\n") + "\n").unwrap();
    refused(
        &dir,
        &["borda", "nan.csv"],
        &["nan.csv:2", "`delivered`", "finite"],
    );
}

/// Class 6: a folder of the previous version (journal 1, no digests) is upgraded on resume, and
/// its old lock of a live process is honoured.
#[test]
fn class6_a_version_1_folder_is_upgraded_on_resume() {
    let dir = case_dir("c6v1");
    small(&dir, "r", &[]);
    let reference = read(&dir.join("r/episodes.csv"));
    for finished in [true, false] {
        let case = if finished { "fin" } else { "part" };
        copy_dir(&dir.join("r"), &dir.join(case));
        let d = dir.join(case);
        if !finished {
            unfinish(&d);
            std::fs::remove_file(d.join("digests.partial.csv")).unwrap();
        } else {
            std::fs::remove_file(d.join("digests.csv")).unwrap();
        }
        let j = d.join("journal.json");
        let text = read(&j);
        let old: String = text
            .replace("\"version\": 2", "\"version\": 1")
            .lines()
            .filter(|l| !l.contains("grid_hash"))
            .collect::<Vec<_>>()
            .join("\n");
        let old = old.replace("\",\n}", "\"\n}");
        std::fs::write(&j, &old).unwrap();
        std::fs::write(d.join("lock"), "").unwrap();
        forage_ok(&dir, &["sweep", "--resume", case, "--quiet"]);
        assert_eq!(read(&d.join("episodes.csv")), reference, "{case}");
        assert!(read(&j).contains("\"version\": 2") && read(&j).contains("grid_hash"));
        let (code, stdout, _) = forage(
            &dir,
            &["sweep".as_ref(), "--verify".as_ref(), case.as_ref()],
        );
        assert_eq!(code, Some(0), "{stdout}");
    }
}

/// Class 7: every value is checked, with its real origin, before the first episode.
#[test]
fn class7_refusals_name_the_real_origin_before_any_work() {
    let dir = case_dir("c7");
    refused(
        &dir,
        &["run", "--set", "decision.give_up.k=1e308"],
        &[
            "--set decision.give_up.k=1e308",
            "`decision.give_up.k`",
            "< 0",
        ],
    );
    refused(
        &dir,
        &["calibrate", "--scaling", "0"],
        &["--scaling", "holds 0"],
    );
    refused(
        &dir,
        &["curves", "--scenario", "allocation-small", "--steps", "500"],
        &["--steps", "500", "whole period"],
    );
    refused(
        &dir,
        &[
            "curves",
            "--scenario",
            "allocation-small",
            "--csv",
            "x",
            "--markdown",
            "x",
        ],
        &["given for both"],
    );
    small(&dir, "r", &[]);
    unfinish(&dir.join("r"));
    let j = dir.join("r/journal.json");
    std::fs::write(
        &j,
        read(&j).replace("\"bootstrap\": 50", "\"bootstrap\": 0"),
    )
    .unwrap();
    refused(
        &dir,
        &["sweep", "--resume", "r"],
        &["journal.json", "`ranking.bootstrap`"],
    );
}

/// Class 8: every refusal is one line, control characters escaped, naming the flag.
#[test]
fn class8_messages_are_one_line_with_control_characters_escaped() {
    let dir = case_dir("c8");
    let line = refused(
        &dir,
        &["run", "--strategy", "a\nb\u{1b}[31mc"],
        &["--strategy", "\\n", "\\u{1b}"],
    );
    assert!(!line.contains('\u{1b}'), "{line}");
    let line = refused(
        &dir,
        &["sweep", "--out", "new\nline", "--robots", "0"],
        &["--robots"],
    );
    assert!(!line.contains('\n'));
    // --timeseries /dev/stdout into a pipe: named as a pipe.
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(&dir)
        .args(["run", "--steps", "50", "--timeseries", "/dev/stdout"])
        .stdout(std::process::Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("is a named pipe"), "{stderr}");
}

/// Class 9: a refusal changes nothing; forage writes only into folders it made; modes kept.
#[test]
fn class9_a_refusal_touches_no_file_and_a_replaced_file_keeps_its_mode() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = case_dir("c9");
    std::fs::create_dir_all(dir.join("mine")).unwrap();
    std::fs::write(dir.join("mine/notes.txt"), "my notes").unwrap();
    refused(
        &dir,
        &[
            "sweep", "--out", "mine", "--robots", "6", "--reps", "1", "--steps", "100",
        ],
        &["mine", "not a sweep's", "new or empty folder"],
    );
    small(&dir, "s1", &["--shard", "1/2"]);
    small(&dir, "s2", &["--shard", "2/2"]);
    std::fs::write(dir.join("mine/borda.md"), "my borda").unwrap();
    refused(
        &dir,
        &["merge", "s1", "s2", "--out", "mine"],
        &["mine", "new or empty folder"],
    );
    let ts = dir.join("ts.csv");
    std::fs::write(&ts, "old").unwrap();
    std::fs::set_permissions(&ts, std::fs::Permissions::from_mode(0o600)).unwrap();
    forage_ok(&dir, &["run", "--steps", "50", "--timeseries", "ts.csv"]);
    let mode = std::fs::metadata(&ts).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600, "a replaced 0600 output stays 0600");
    assert_ne!(read(&ts), "old");
}

/// Class 10: an input that has no effect is refused, naming why.
#[test]
fn class10_inputs_without_effect_are_refused() {
    let dir = case_dir("c10");
    std::fs::write(dir.join("c.csv"), "x").unwrap();
    refused(
        &dir,
        &["sweep", "--curves", "c.csv", "--out", "o"],
        &["--curves", "no effect", "task-partitioning"],
    );
    refused(
        &dir,
        &[
            "curves",
            "--scenario",
            "allocation-small",
            "--strategy",
            "m-agu",
        ],
        &["--strategy", "no effect"],
    );
    refused(
        &dir,
        &["run", "--set", "allocation.period=500"],
        &["--set allocation.period=500", "no effect"],
    );
    refused(
        &dir,
        &["run", "--every", "50"],
        &["--every", "no effect without --timeseries or --mcap"],
    );
    refused(
        &dir,
        &["run", "--record-every", "5", "--timeseries", "t.csv"],
        &["--record-every", "no effect without --mcap"],
    );
    refused(
        &dir,
        &["run", "--trace-robots", "1"],
        &["--trace-robots", "no effect"],
    );
}

/// Class 2: several resumes of one folder at once, 20 times (a lock of a dead process, an
/// empty lock, none): one runs, the others are refused in one line while it holds the folder
/// (or, started after it finished, run nothing and say so); the rows are all there, the bytes
/// those of an uninterrupted run.
#[test]
fn class2_concurrent_resumes_lose_no_row() {
    let dir = case_dir("c2");
    small(&dir, "full", &[]);
    let want = read(&dir.join("full/episodes.csv"));
    small(&dir, "template", &[]);
    unfinish(&dir.join("template"));
    // Keep half the rows, so that the resumes have work to race over.
    let p = dir.join("template/episodes.partial.csv");
    let lines: Vec<String> = read(&p).lines().map(str::to_string).collect();
    std::fs::write(&p, lines[..5].join("\n") + "\n").unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_else(|_| "unknown-host".into());
    for i in 0..20 {
        let case = format!("race{i}");
        let d = dir.join(&case);
        copy_dir(&dir.join("template"), &d);
        match i % 3 {
            0 => std::fs::write(d.join("lock"), format!("pid 4194304000 host {host}\n")).unwrap(),
            1 => std::fs::write(d.join("lock"), "").unwrap(),
            _ => {
                let _ = std::fs::remove_file(d.join("lock"));
            }
        }
        let children: Vec<std::process::Child> = (0..3)
            .map(|_| {
                Command::new(env!("CARGO_BIN_EXE_forage-cli"))
                    .current_dir(&dir)
                    .args(["sweep", "--resume", &case, "--jobs", "1"])
                    .stdout(std::process::Stdio::piped())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let mut ran = 0;
        for c in children {
            let out = c.wait_with_output().unwrap();
            let stdout = String::from_utf8_lossy(&out.stdout);
            let stderr = String::from_utf8_lossy(&out.stderr);
            match out.status.code() {
                Some(0) if stdout.contains("already finished: nothing to run") => {}
                Some(0) => ran += 1,
                Some(2) => {
                    let errors: Vec<&str> = stderr
                        .lines()
                        .filter(|l| l.starts_with("error: "))
                        .collect();
                    assert_eq!(errors.len(), 1, "{stderr}");
                    assert!(errors[0].contains("is in use by"), "{stderr}");
                }
                other => panic!("race {i}: exit {other:?}: {stderr}"),
            }
        }
        assert!(ran >= 1, "race {i}: one resume ran");
        assert_eq!(read(&d.join("episodes.csv")), want, "race {i}: every row");
    }
}

/// Class 3: a seeded fuzz of the command line (subcommands, flags, junk values, paths with
/// control characters and non-UTF-8 bytes): every run ends in exit 0, 1 or 2, never a panic.
/// The sweeps and merges write into a folder that holds a file, so nothing long ever runs.
#[test]
fn class3_a_fuzzed_command_line_never_panics() {
    use std::os::unix::ffi::OsStrExt as _;
    let dir = case_dir("c3fuzz");
    std::fs::create_dir_all(dir.join("taken")).unwrap();
    std::fs::write(dir.join("taken/x"), "x").unwrap();
    std::fs::write(dir.join("e.csv"), "a,b\n1,2\n").unwrap();
    let junk: &[&[u8]] = &[
        b"",
        b"0",
        b"-1",
        b"1e400",
        b"NaN",
        b"inf",
        b"x\ny",
        b"\x1b[31m",
        b"/dev/zero",
        b"99999999999999999999999",
        b"a,b",
        b"=",
        b"all",
        b"1/0",
        b"0/0",
        b"k=v",
        b"robots=1,2",
        b"e.csv",
        b"taken",
        b"\xff\xfe",
        b"[[0, 1]]",
        b"robot.speed=1e308",
        b"3/2",
    ];
    let flags: &[&str] = &[
        "--steps",
        "--robots",
        "--strategy",
        "--topology",
        "--challenge",
        "--set",
        "--grid",
        "--seed",
        "--shard",
        "--points",
        "--bootstrap",
        "--reps",
        "--curves",
        "--resume",
        "--sample",
        "--every",
        "--timeseries",
        "--record-every",
        "--scenario",
        "--jobs",
    ];
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    for case in 0..150 {
        let mut args: Vec<std::ffi::OsString> = Vec::new();
        match next(5) {
            0 => args.extend(["run".into(), "--steps".into(), "20".into()]),
            1 => args.extend(["sweep".into(), "--out".into(), "taken".into()]),
            2 => args.extend(["borda".into(), "e.csv".into()]),
            3 => args.extend([
                "merge".into(),
                "e.csv".into(),
                "--out".into(),
                "taken".into(),
            ]),
            _ => args.extend(["sweep".into(), "--verify".into(), "taken".into()]),
        }
        for _ in 0..next(4) {
            args.push(flags[next(flags.len())].into());
            args.push(std::ffi::OsStr::from_bytes(junk[next(junk.len())]).to_os_string());
        }
        let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
        let (code, _, stderr) = forage(&dir, &refs);
        assert!(
            matches!(code, Some(0..=2)) && !stderr.contains("panicked"),
            "case {case}: {args:?}: exit {code:?}: {stderr}"
        );
        if code == Some(2) {
            assert_eq!(stderr.lines().count(), 1, "case {case}: {args:?}: {stderr}");
        }
    }
}

/// `sweep --timeseries-every`: a crash after any row's digest or after any row (by rows,
/// `FORAGE_FAULT`), resumed, and shards merged give the uninterrupted `timeseries.csv.gz` and
/// `episodes.csv` byte for byte; the rows are those of the sweep without series; a resume
/// keeps the folder's interval and refuses another; an allocation sweep refuses the flag.
#[test]
fn a_sweeps_time_series_survive_crashes_resumes_and_shards_byte_for_byte() {
    let dir = case_dir("series");
    let files = ["timeseries.csv.gz", "episodes.csv", "borda.csv"];
    let bytes = |out: &str| -> Vec<Vec<u8>> {
        files
            .iter()
            .map(|f| std::fs::read(dir.join(out).join(f)).unwrap())
            .collect()
    };
    let args = |out: &str| -> Vec<String> {
        let mut a: Vec<String> = SMALL.iter().map(|s| (*s).to_string()).collect();
        a.extend(["--timeseries-every", "200", "--out", out].map(String::from));
        a
    };
    let run = |a: Vec<String>| forage_ok(&dir, &a.iter().map(String::as_str).collect::<Vec<_>>());
    run(args("whole"));
    small(&dir, "plain", &[]);
    assert_eq!(
        read(&dir.join("whole/episodes.csv")),
        read(&dir.join("plain/episodes.csv")),
        "recording the series changes no row"
    );
    let want = bytes("whole");
    for k in [1usize, 4, 7] {
        for point in ["after-digest", "after-row"] {
            let out = format!("{point}-{k}");
            let a = args(&out);
            let a: Vec<&str> = a.iter().map(String::as_str).collect();
            let code = common::run_with_fault(&dir, &a, &format!("{point}:{k}"));
            assert_eq!(
                code,
                Some(forage_lab::fault::EXIT),
                "{out}: the fault struck"
            );
            assert!(!dir.join(&out).join("timeseries.csv.gz").exists(), "{out}");
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
            assert_eq!(bytes(&out), want, "{out}");
        }
    }
    for s in ["1/2", "2/2"] {
        let mut a = args(&format!("s{}", &s[..1]));
        a.extend(["--shard".to_string(), s.to_string()]);
        run(a);
    }
    forage_ok(&dir, &["merge", "s1", "s2", "--out", "m"]);
    assert_eq!(bytes("m")[..2], want[..2], "merged shards: series and rows");
    forage_ok(
        &dir,
        &[
            "sweep",
            "--resume",
            "whole",
            "--timeseries-every",
            "200",
            "--quiet",
        ],
    );
    refused(
        &dir,
        &["sweep", "--resume", "whole", "--timeseries-every", "100"],
        &["--timeseries-every", "differs", "200 (the saved value)"],
    );
    refused(
        &dir,
        &[
            "sweep",
            "--scenario",
            "allocation-small",
            "--timeseries-every",
            "100",
        ],
        &["--timeseries-every", "not taken by an allocation sweep"],
    );
    let mut zero = SMALL.to_vec();
    zero.extend(["--timeseries-every", "0", "--out", "z"]);
    refused(&dir, &zero, &["--timeseries-every", "at least 1"]);
}
