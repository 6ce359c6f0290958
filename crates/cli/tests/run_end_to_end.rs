//! End-to-end runs of the `forage-cli` binary: the JSON summary, the time-series CSV, the readable summary and `calibrate`.
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot start the binary, read its files or parse its output should fail loudly"
)]

use forage_core::scratch::Scratch;

use std::process::{Command, Output};

use serde_json::{Map, Value};

/// Runs the binary with `args`, asserts exit code 0 and returns its output.
fn forage(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(args)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "args {args:?}\nstdout: {}\nstderr: {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A fresh, empty folder: `<temp>/forage-cli-e2e-<pid>-<case>`.
/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::new(&format!("cli-e2e-{case}"))
}

const JSON_RUN: &[&str] = &[
    "run",
    "--scenario",
    "partition-sweep",
    "--strategy",
    "m-agu",
    "--challenge",
    "reoccurring",
    "--robots",
    "10",
    "--seed",
    "7",
    "--steps",
    "1500",
    "--json",
];

/// Runs [`JSON_RUN`] and parses stdout, which must be exactly one JSON object on one line.
fn json_summary() -> Map<String, Value> {
    let out = forage(JSON_RUN);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "one line on stdout: {stdout}");
    let v: Value = serde_json::from_str(stdout.trim()).unwrap();
    match v {
        Value::Object(m) => m,
        other => panic!("stdout is not a JSON object: {other}"),
    }
}

fn u64_of(m: &Map<String, Value>, key: &str) -> u64 {
    m.get(key)
        .and_then(Value::as_u64)
        .unwrap_or_else(|| panic!("`{key}` is not an unsigned integer: {:?}", m.get(key)))
}

#[test]
fn json_summary_has_the_keys_and_the_requested_values() {
    let m = json_summary();
    // reoccurring over 1,500 steps changes at 500 and 1,000: one re-adaptation entry each,
    // a number of steps inside its piece or null.
    let readapt = m["readaptation_steps"].as_array().unwrap();
    assert_eq!(readapt.len(), 2, "{readapt:?}");
    assert!(
        readapt
            .iter()
            .all(|v| v.is_null() || v.as_u64().is_some_and(|n| (1..=500).contains(&n))),
        "{readapt:?}"
    );
    for key in [
        "delivered",
        "robots",
        "steps",
        "scenario",
        "strategy",
        "challenge",
        "seed",
        "give_ups",
        "abandons",
        "path_trips",
        "cache_transfers",
        "contacts",
        "blocked_sightings",
        "steps_searching",
        "steps_queueing",
        "steps_queueing_tam",
        "steps_queueing_landmark",
        "steps_in_tam",
        "steps_on_path",
        "cache_activities",
        "give_up_share",
        "mean_cache_activity_steps",
        "wall_s",
        "robot_steps_per_s",
    ] {
        assert!(m.contains_key(key), "missing key `{key}` in {m:?}");
    }
    assert_eq!(u64_of(&m, "robots"), 10);
    assert_eq!(u64_of(&m, "steps"), 1500);
    assert_eq!(u64_of(&m, "seed"), 7);
    assert_eq!(m["scenario"], "partition-sweep");
    assert_eq!(m["strategy"], "m-agu");
    assert_eq!(m["challenge"], "reoccurring");
    let share = m["give_up_share"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&share), "give_up_share {share}");
    assert!(u64_of(&m, "give_ups") <= u64_of(&m, "cache_activities"));
}

#[test]
fn json_robot_step_counts_add_up_to_robots_times_steps() {
    let m = json_summary();
    let sum: u64 = [
        "steps_searching",
        "steps_queueing",
        "steps_in_tam",
        "steps_on_path",
    ]
    .iter()
    .map(|k| u64_of(&m, k))
    .sum();
    assert_eq!(sum, u64_of(&m, "robots") * u64_of(&m, "steps"), "{m:?}");
    assert_eq!(sum, 10 * 1500);
    assert_eq!(
        u64_of(&m, "steps_queueing"),
        u64_of(&m, "steps_queueing_tam") + u64_of(&m, "steps_queueing_landmark"),
        "queueing is the TAM and the landmark queueing together"
    );
}

#[test]
fn same_command_gives_the_same_json_apart_from_timing() {
    let mut a = json_summary();
    let mut b = json_summary();
    for key in ["wall_s", "robot_steps_per_s"] {
        assert!(
            a.remove(key).is_some() && b.remove(key).is_some(),
            "`{key}`"
        );
    }
    assert_eq!(a, b);
}

/// Parses a time-series CSV: the header line and the rows as numbers.
fn read_timeseries(path: &std::path::Path) -> (String, Vec<Vec<u64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<u64>().unwrap_or_else(|_| panic!("row {l:?}")))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn timeseries_csv_is_consistent() {
    let dir = case_dir("timeseries");
    let ts = dir.join("ts.csv");
    let ts_arg = ts.to_str().unwrap();
    forage(&[
        "run",
        "--robots",
        "10",
        "--seed",
        "3",
        "--steps",
        "1000",
        "--every",
        "100",
        "--timeseries",
        ts_arg,
    ]);
    let (header, rows) = read_timeseries(&ts);
    assert_eq!(
        header,
        "step,cache_delay,delivered,partitioning,PS,DC,PC,DN,S,H"
    );
    // A row after the first step and every 100 steps: 1, 100, 200, ..., 1000.
    let steps: Vec<u64> = rows.iter().map(|r| r[0]).collect();
    let expected: Vec<u64> = std::iter::once(1)
        .chain((1..=10).map(|k| k * 100))
        .collect();
    assert_eq!(steps, expected);
    let mut last_delivered = 0;
    for r in &rows {
        assert_eq!(r.len(), 10, "row {r:?}");
        assert_eq!(
            r[4..].iter().sum::<u64>(),
            10,
            "activities sum to the team: {r:?}"
        );
        assert_eq!(
            r[3],
            r[4..8].iter().sum::<u64>(),
            "partitioning = PS+DC+PC+DN: {r:?}"
        );
        assert!(r[2] >= last_delivered, "delivered never decreases: {r:?}");
        last_delivered = r[2];
    }
    // Nothing but the result file is left in the folder (no temporary file).
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["ts.csv".to_string()]);
}

/// `reoccurring` over 900 steps: long (1000) for steps 1-300, short (10) for 301-600, long
/// again after. A row's `cache_delay` is the delay in force during its last step.
#[test]
fn timeseries_cache_delay_follows_the_challenge() {
    let dir = case_dir("timeseries-delay");
    let ts = dir.join("ts.csv");
    forage(&[
        "run",
        "--challenge",
        "reoccurring",
        "--robots",
        "10",
        "--steps",
        "900",
        "--every",
        "100",
        "--timeseries",
        ts.to_str().unwrap(),
    ]);
    let (_, rows) = read_timeseries(&ts);
    assert_eq!(rows.len(), 10, "rows at 1, 100, ..., 900");
    for r in &rows {
        let (step, delay) = (r[0], r[1]);
        let expected = if step <= 300 {
            1000
        } else if step <= 600 {
            10
        } else {
            1000
        };
        assert_eq!(delay, expected, "cache delay at step {step}");
    }
}

#[test]
fn readable_summary_mentions_delivered() {
    let out = forage(&["run", "--robots", "10", "--steps", "500"]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("delivered"), "{stdout}");
    assert!(stdout.contains("10 robots | 500 steps"), "{stdout}");
    assert!(
        serde_json::from_str::<Value>(stdout.trim()).is_err(),
        "not JSON without --json"
    );
}

#[test]
fn calibrate_prints_rows_for_always_and_never() {
    let out = forage(&[
        "calibrate",
        "--scenario",
        "partition-small",
        "--reps",
        "2",
        "--no-scaling",
        "--set",
        "steps=2000",
    ]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("== partition-small (2000 steps)"),
        "{stdout}"
    );
    for strategy in ["always", "never"] {
        let rows = stdout
            .lines()
            .filter(|l| l.trim_start().starts_with(&format!("{strategy} ")) && l.contains("n=2"))
            .count();
        assert!(rows >= 1, "no row for {strategy}:\n{stdout}");
    }
}

#[test]
fn calibrate_scores_an_allocation_scenarios_optimum_rows() {
    let out = forage(&[
        "calibrate",
        "--scenario",
        "allocation-small",
        "--reps",
        "2",
        "--set",
        "steps=3000",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    for want in [
        "== allocation-small (curves: each room alone, doors shut, no strategy; 152 episodes",
        "forward move between looks: speed 0.02 x look_interval 5 = 0.100 m",
        "rate  80%: f(1)",
        "16 robots at 20-40-80 | target 2-5-9 within 1.5, <= 5 within one SE | best ",
        "20 robots at 20-40-100 | target 4-4-12 (reported only)",
        "within one SE: ",
        "of the cap 35 per period",
        "the start 5-5-6 ",
    ] {
        assert!(stdout.contains(want), "{want}:\n{stdout}");
    }
}

#[test]
fn gama_run_reports_communication_and_writes_the_robot_trace() {
    let dir = case_dir("robot-trace");
    let trace = dir.join("trace.csv");
    let out = forage(&[
        "run",
        "--topology",
        "gama",
        "--robots",
        "6",
        "--steps",
        "2000",
        "--json",
        "--robot-trace",
        trace.to_str().unwrap(),
        "--trace-robots",
        "0,3",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["topology"], "gama");
    for key in [
        "messages_sent",
        "messages_received",
        "mean_degree",
        "learning_events",
        "detections",
        "estimate_spread",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["messages_sent"].as_u64().unwrap() > 0);
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("step,robot,pnp,gamma,detection,aimed_degree,degree,task,t_m,emitter,began,completed")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(!rows.is_empty());
    for r in &rows {
        assert_eq!(r.len(), 12);
        assert!(r[1] == "0" || r[1] == "3");
        assert!(r[11] == "0" || r[11] == "1", "completed {}", r[11]);
        assert!(["", "up", "down"].contains(&r[4]));
        assert!(r[3].parse::<f64>().is_ok() && r[5].parse::<u32>().is_ok());
        assert!(
            ["PS", "DC", "PC", "DN", "H", "S"].contains(&r[7]),
            "task {}",
            r[7]
        );
        let (step, t_m, began) = (
            r[0].parse::<u64>().unwrap(),
            r[8].parse::<f64>().unwrap(),
            r[10].parse::<u64>().unwrap(),
        );
        assert!(r[9].parse::<u32>().unwrap() < 6);
        // An own event began t_M steps before it; a heard one, a step of latency earlier.
        let lag = step - began - t_m as u64;
        if r[9] == r[1] {
            assert_eq!(lag, 0);
        } else {
            assert_eq!(lag, 1);
        }
    }
    assert!(rows.iter().any(|r| r[9] != r[1]), "some events are heard");
}

#[test]
fn bench_prints_speed_per_core_and_parallel_efficiency() {
    let out = forage(&[
        "bench",
        "--episodes",
        "2",
        "--steps",
        "500",
        "--jobs",
        "2",
        "--scale-robots",
        "20,40",
        "--scale-steps",
        "50",
        "--scale-rounds",
        "3",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("robot-steps/s per core") && text.contains("parallel efficiency"),
        "{text}"
    );
    // One row per team size, a figure per contact structure.
    for robots in ["10", "20", "30"] {
        let row = text
            .lines()
            .find(|l| l.starts_with(&format!("| {robots} |")))
            .unwrap_or_else(|| panic!("no row for {robots}: {text}"));
        assert_eq!(row.matches('|').count(), 5, "{row}");
    }
    // The per-robot cost: the median of the three rounds' ratios, within their range.
    let line = text
        .lines()
        .find(|l| l.starts_with("per-robot cost at 40 robots: "))
        .unwrap_or_else(|| panic!("no per-robot cost: {text}"));
    let numbers: Vec<f64> = line
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|w| w.trim_end_matches('.').parse().ok())
        .collect();
    let [_, ratio, _, lo, hi, _] = numbers[..] else {
        panic!("40, ratio, 20, its range, of the medians: {line}");
    };
    assert!(lo <= ratio && ratio <= hi && lo > 0.0, "{line}");
    // A small team's figure runs the most episodes (2,000 robot-steps each, far below the
    // 3,000,000 a figure runs at least); the discs figure is the median of its rounds, within
    // their range, and reports its rounds' peak memory.
    let row = text
        .lines()
        .find(|l| l.starts_with("| 40 |"))
        .unwrap_or_else(|| panic!("no scale row for 40: {text}"));
    let fields: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(
        fields.len(),
        10,
        "robots, episodes, discs, its range, steps/s, peak, rapier, none: {row}"
    );
    assert_eq!(fields[2], "100", "{row}");
    let rate: f64 = fields[3].parse().unwrap();
    let (lo, hi) = fields[4].split_once('-').unwrap();
    let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert!(lo <= rate && rate <= hi, "{row}");
    // Three rounds were timed, not one: three timings of millions of robot-steps per second
    // never agree to the unit.
    assert!(lo < hi, "one round's range: {row}");
    assert!(
        text.contains("discs: median of 3 interleaved rounds"),
        "{text}"
    );
    let steps_per_s: f64 = fields[5].parse().unwrap();
    assert!((rate / 40.0 - steps_per_s).abs() <= 1.0, "{row}");
    if fields[6] != "-" {
        let mb: f64 = fields[6].parse().unwrap();
        assert!(mb > 1.0 && mb < 4096.0, "{row}");
    }
    assert!(
        text.contains("results identical across thread counts: true"),
        "{text}"
    );
    assert!(
        text.contains("partition-small (8 robots"),
        "the partition model's small scenario: {text}"
    );
    // Each allocation scenario and strategy beside the 20-robot partition-sweep reference.
    assert!(
        text.contains("| partition-sweep | 20 | m-agu | 500 |"),
        "{text}"
    );
    for scenario in ["allocation-small | 16", "allocation-large | 32"] {
        for strategy in ["move", "d", "ss"] {
            let row = format!("| {scenario} | {strategy} | 500 |");
            let line = text
                .lines()
                .find(|l| l.starts_with(&row))
                .unwrap_or_else(|| panic!("no row {row}: {text}"));
            let ratio: f64 = line.split('|').nth(6).unwrap().trim().parse().unwrap();
            assert!(ratio > 0.0, "{line}");
        }
    }
}

#[test]
fn detect_reports_both_window_starts_and_degrees_per_piece() {
    let out = forage(&[
        "detect",
        "--reps",
        "2",
        "--robots",
        "6",
        "--set",
        "steps=3000",
        "--set",
        "delays.change_step=1500",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    for challenge in ["step-up", "step-down", "reoccurring"] {
        for start in ["from change", "from evidence"] {
            let line = text
                .lines()
                .find(|l| l.contains(challenge) && l.contains(start))
                .unwrap_or_else(|| panic!("no {challenge} {start} line in\n{text}"));
            assert!(line.contains("evidence after"), "{line}");
        }
        let degrees = text
            .lines()
            .find(|l| l.contains(challenge) && l.contains("degree aimed/held"))
            .unwrap();
        let pieces = degrees.rsplit(": ").next().unwrap().split(" | ").count();
        assert_eq!(
            pieces,
            if challenge == "reoccurring" { 3 } else { 2 },
            "{degrees}"
        );
    }
    // The 12 (robot, change) cases of step-up: 2 replicates of 6 robots.
    assert!(text.contains("/12)"), "{text}");
    assert!(text.contains("constant-long   from change   | false per robot"));
}

/// A change at or after the episode's end never happens: it is no case (before, every robot
/// counted as a missed rise of a change that never came).
#[test]
fn detect_counts_no_case_of_a_change_after_the_end() {
    let out = forage(&[
        "detect",
        "--reps",
        "1",
        "--robots",
        "4",
        "--set",
        "steps=600",
        "--set",
        "delays.change_step=900",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.contains("step-up") && l.contains("from change"))
        .unwrap_or_else(|| panic!("no step-up line in\n{text}"));
    // No change: the line of a constant challenge (false detections only).
    assert!(
        !line.contains("rises") && line.contains("false per robot"),
        "{line}"
    );
    let tracking = text
        .lines()
        .find(|l| l.contains("step-up") && l.contains("tracking"))
        .unwrap();
    assert!(!tracking.contains("half the team right"), "{tracking}");
    let degrees = text
        .lines()
        .find(|l| l.contains("step-up") && l.contains("degree aimed/held"))
        .unwrap();
    assert_eq!(
        degrees.rsplit(": ").next().unwrap().split(" | ").count(),
        1,
        "{degrees}"
    );
}

#[test]
fn run_writes_an_mcap_recording() {
    let dir = case_dir("mcap");
    let mcap = dir.join("episode.mcap");
    let out = forage(&[
        "run",
        "--robots",
        "6",
        "--steps",
        "500",
        "--topology",
        "ring",
        "--challenge",
        "constant-short",
        "--json",
        "--mcap",
        mcap.to_str().unwrap(),
        "--record-every",
        "25",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let bytes = std::fs::read(&mcap).unwrap();
    assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "MCAP magic");
    assert!(
        bytes.ends_with(b"\x89MCAP0\r\n"),
        "closed with the footer magic"
    );
    // 21 frames (step 1, then every 25 of 500 steps); the last one carries the final count.
    let text = String::from_utf8_lossy(&bytes);
    assert_eq!(text.matches("\"robots\":[").count(), 21);
    assert!(text.contains(&format!(
        "\"step\":500,\"cache_delay\":10,\"delivered\":{}",
        v["delivered"]
    )));
}

#[test]
fn detect_prints_one_trade_off_row_per_decay_and_threshold() {
    let out = forage(&[
        "detect",
        "--reps",
        "1",
        "--robots",
        "6",
        "--set",
        "steps=3000",
        "--set",
        "delays.change_step=1500",
        "--lambda",
        "0.9,0.95",
        "--beta",
        "0.4,0.6",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("0.9")).collect();
    assert_eq!(rows.len(), 4, "{text}");
    for (row, lead) in rows
        .iter()
        .zip(["0.9 0.4 |", "0.9 0.6 |", "0.95 0.4 |", "0.95 0.6 |"])
    {
        assert!(row.starts_with(lead), "{row}");
        assert_eq!(row.split(" | ").count(), 5, "{row}");
    }
}

#[test]
fn detect_rejects_a_decay_outside_its_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(["detect", "--reps", "1", "--lambda", "1.5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("gama.lambda") && err.contains("(0, 1]"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}
