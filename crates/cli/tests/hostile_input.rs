//! Hostile input through the binary: each case exits 2 with one `error:` line naming where the
//! value came from, and changes no file or folder that existed before (issue: results that
//! cannot be lost, mixed or faked).
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot set up its temp folder or start the binary should fail loudly"
)]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn case_dir(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("forage-hostile-{}-{case}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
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
                format!("file {:?}", std::fs::read(&p).unwrap())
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
    refused(&dir, &["bench", "--jobs", "100000"], &["--jobs"]);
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
fn kill_and_resume_at_twenty_moments_gives_the_same_bytes() {
    let dir = case_dir("kill");
    // SMALL with longer episodes, so that most kills land while episodes run.
    let long: Vec<&str> = SMALL
        .iter()
        .map(|a| if *a == "800" { "4000" } else { a })
        .collect();
    let start = std::time::Instant::now();
    let mut full = long.clone();
    full.extend(["--out", "full"]);
    forage_ok(&dir, &full);
    let whole = start.elapsed();
    let files = ["episodes.csv", "borda.md", "borda.csv", "borda_cells.csv"];
    let want: Vec<String> = files
        .iter()
        .map(|f| read(&dir.join("full").join(f)))
        .collect();
    let (mut killed_before_end, mut resumed_with_rows) = (0, 0);
    for i in 1..=20u32 {
        let out = format!("k{i}");
        let mut args: Vec<&str> = long.clone();
        args.extend(["--out", &out]);
        if common::run_and_kill(&dir, &args, whole * i / 21) {
            killed_before_end += 1;
        }
        let d = dir.join(&out);
        if !d.join("grid.json").exists() {
            // Killed before the folder was made: there is nothing to resume; start again.
            forage_ok(&dir, &args);
        } else {
            let partial =
                std::fs::read_to_string(d.join("episodes.partial.csv")).unwrap_or_default();
            if partial.lines().count() > 1 {
                resumed_with_rows += 1;
            }
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
        }
        for (f, w) in files.iter().zip(&want) {
            assert_eq!(&read(&d.join(f)), w, "kill {i}: {f}");
        }
    }
    assert!(
        killed_before_end >= 10,
        "most kills hit a running sweep ({killed_before_end})"
    );
    assert!(
        resumed_with_rows >= 5,
        "kills left finished rows to keep ({resumed_with_rows})"
    );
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
