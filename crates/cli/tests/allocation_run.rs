//! The task-allocation world through the binary (MODEL.md §3): `run` on both built-in
//! allocation scenarios, and the bad input of the second model (a rate outside 0..100, a start
//! that does not add up to the team, a strategy of the other model): exit 2, one line naming
//! the key, no output file.
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot start the binary or parse its output should fail loudly"
)]

use std::process::Command;

fn forage(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn run_prints_the_rooms_travels_and_periods_of_both_scenarios() {
    for (scenario, robots, start) in [
        ("allocation-small", 16, [5, 5, 6]),
        ("allocation-large", 32, [1, 15, 16]),
    ] {
        let out = forage(&[
            "run",
            "--scenario",
            scenario,
            "--strategy",
            "move",
            "--steps",
            "3000",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["robots"], robots);
        let al = &v["allocation"];
        let periods = al["periods"].as_array().unwrap();
        assert_eq!(periods.len(), 3, "{scenario}: three periods of 1,000 steps");
        assert_eq!(periods[0]["end_step"], 1000);
        let delivered: u64 = al["delivered_per_room"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_u64().unwrap())
            .sum();
        assert_eq!(v["delivered"].as_u64().unwrap(), delivered);
        let final_robots: u64 = al["final_robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_u64().unwrap())
            .sum();
        assert!(
            final_robots <= robots,
            "{scenario}: robots in rooms {final_robots}"
        );
        assert!(
            al["travels"].as_u64().unwrap() > 0,
            "{scenario}: move moved robots"
        );
        // The stay strategy keeps the start distribution at every period end.
        let out = forage(&["run", "--scenario", scenario, "--steps", "2000", "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for p in v["allocation"]["periods"].as_array().unwrap() {
            assert_eq!(
                p["robots"],
                serde_json::json!(start),
                "{scenario} under stay"
            );
            assert_eq!(p["tam_robots"], serde_json::json!(start));
        }
        // The text summary has one line per period.
        let out = forage(&["run", "--scenario", scenario, "--steps", "2000"]);
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("travels"), "{text}");
        assert_eq!(
            text.lines()
                .filter(|l| l.trim_start().starts_with("2  "))
                .count(),
            1,
            "{text}"
        );
    }
}

#[test]
fn bad_allocation_input_is_one_line_naming_the_key_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("forage-alloc-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ts = dir.join("ts.csv");
    let ts = ts.to_str().unwrap();
    for (args, names) in [
        (
            vec!["--set", "allocation.rates=[20,40,180]"],
            "`allocation.rates[2]` = 180; allowed: a percentage 0 to 100",
        ),
        (
            vec!["--set", "allocation.start=[5,5,5]"],
            "`allocation.start`",
        ),
        (vec!["--robots", "17"], "`allocation.start`"),
        (vec!["--strategy", "m-agu"], "allowed: stay, move"),
        (
            vec!["--set", "allocation.rates=[20,40]"],
            "exactly 3, one per room",
        ),
        (
            vec![
                "--set",
                "allocation.source_walls=[\"right\",\"right\",\"top\"]",
            ],
            "holds a door",
        ),
        (
            vec![
                "--strategy",
                "d",
                "--set",
                "allocation.decision.relay_hops=100",
            ],
            "relay_hops",
        ),
        (
            vec!["--strategy", "p", "--set", "allocation.decision.alpha=0"],
            "allocation.decision.alpha",
        ),
        (
            vec![
                "--strategy",
                "d",
                "--set",
                "allocation.decision.d.rule=fancy",
            ],
            "allowed: thesis, gain",
        ),
        (
            vec![
                "--strategy",
                "ss-s",
                "--set",
                "allocation.decision.estimator=exact",
            ],
            "allowed: learned, curve",
        ),
        (
            vec!["--strategy", "d", "--set", "allocation.decision.phi=0"],
            "a finite number > 0 or \"range-max\"",
        ),
        // The built-in curves have no 30 %: phi = 1/a cannot be read, and D and SS say which
        // key to give.
        (
            vec!["--strategy", "d", "--set", "allocation.rates=[30,40,80]"],
            "`allocation.decision.phi` = \"range-max\"",
        ),
        (
            vec!["--strategy", "ss", "--set", "allocation.rates=[30,40,80]"],
            "`allocation.decision.phi_l` = \"range-max\"",
        ),
    ] {
        let mut all = vec!["run", "--scenario", "allocation-small", "--timeseries", ts];
        all.extend(args.iter().copied());
        let out = forage(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err}");
        assert!(!std::path::Path::new(ts).exists(), "{args:?} wrote {ts}");
    }
    // A strategy that reads neither phi nor phi_l runs at rates the built-in curves lack; so do
    // D and SS given a number.
    for args in [
        &["--strategy", "stay"][..],
        &["--strategy", "p"][..],
        &["--strategy", "d", "--set", "allocation.decision.phi=2"][..],
        &["--strategy", "ss", "--set", "allocation.decision.phi_l=2"][..],
    ] {
        let mut all = vec![
            "run",
            "--scenario",
            "allocation-small",
            "--steps",
            "1000",
            "--set",
            "allocation.rates=[30,40,80]",
        ];
        all.extend(args);
        let out = forage(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    }
    let out = forage(&["run", "--scenario", "partition-small", "--strategy", "move"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("task-allocation strategy"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `curves` on one room per rate and on a partition arena, then `optimum` from its file and
/// without one: the CSV has a row per (rate, team size) with n replicates, the Markdown and the
/// summary lines are there, and the optimum is one of the enumerated distributions.
#[test]
fn curves_then_optimum_end_to_end() {
    let dir = std::env::temp_dir().join(format!("forage-curves-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("c.csv");
    let md = dir.join("c.md");
    let out = forage(&[
        "curves",
        "--rates",
        "20,100",
        "--robots",
        "1..4",
        "--reps",
        "2",
        "--steps",
        "3000",
        "--csv",
        csv.to_str().unwrap(),
        "--markdown",
        md.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("rate 20%: optimal size"), "{text}");
    assert!(text.contains("rate 100%: optimal size"), "{text}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    let data: Vec<&str> = rows.lines().skip(1).collect();
    assert_eq!(data.len(), 8, "2 rates x 4 team sizes: {rows}");
    assert!(
        data.iter().all(|l| l.split(',').nth(7) == Some("2")),
        "{rows}"
    );
    assert!(std::fs::read_to_string(&md).unwrap().contains('|'));
    let out = forage(&[
        "optimum",
        "--robots",
        "4",
        "--rates",
        "20,100,100",
        "--curves",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("best: "), "{text}");
    assert!(
        text.contains("15 distributions"),
        "C(6, 2) = 15 ways for 4 robots: {text}"
    );
    // Without a file the curves are run first.
    let out = forage(&[
        "optimum", "--robots", "3", "--rates", "20,40", "--reps", "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("curves run now")
    );
    // A partition arena: the team-size sweep, one curve labelled by the scenario.
    let out = forage(&[
        "curves",
        "--scenario",
        "partition-small",
        "--robots",
        "3",
        "--reps",
        "2",
        "--steps",
        "2000",
        "--csv",
        csv.to_str().unwrap(),
        "--markdown",
        md.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("partition-small: optimal size")
    );
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 4, "{rows}");
    // Bad input: one reading of a replicate is no standard error; a rate above 100.
    for (args, names) in [
        (vec!["--reps", "1"], "reps"),
        (vec!["--rates", "20,140"], "rates"),
        (vec!["--robots", "2..5"], "--robots 2..5"),
    ] {
        let bad = dir.join("bad.csv");
        let mut all = vec!["curves", "--steps", "100", "--csv", bad.to_str().unwrap()];
        all.extend(args.iter().copied());
        let out = forage(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(!bad.exists(), "{args:?} wrote {}", bad.display());
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `sweep --scenario allocation-small`: the comparison's files, one row per configuration,
/// D identical over its structures, the optimum stated; partition-only flags refused.
#[test]
fn the_allocation_sweep_writes_its_comparison() {
    let dir = std::env::temp_dir().join(format!("forage-alloc-sweep-{}", std::process::id()));
    let out = forage(&[
        "sweep",
        "--scenario",
        "allocation-small",
        "--reps",
        "2",
        "--steps",
        "3000",
        "--strategies",
        "d,ss,p",
        "--topologies",
        "full,ring",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.join("allocation.md")).unwrap();
    assert!(
        md.contains("Optimum (from built-in:allocation-curves"),
        "{md}"
    );
    // The optimum of the built-in curves (docs/data/allocation-curves.csv, the calibrated world).
    assert!(md.contains("**3-5-8**"), "{md}");
    let csv = std::fs::read_to_string(dir.join("allocation.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 6, "3 strategies x 2 structures: {csv}");
    let d: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == "d").collect();
    assert_eq!(
        d[0][3..8],
        d[1][3..8],
        "D: the same trajectories over full and ring"
    );
    for (flag, value) in [("--bootstrap", "50"), ("--robots", "10")] {
        let out = forage(&["sweep", "--scenario", "allocation-small", flag, value]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(flag) && err.lines().count() == 1, "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
