//! `forage-cli reproduce` end to end: `--list` names every experiment; the whole programme
//! runs at 2 replicates, and a run crashed at chosen rows (`FORAGE_FAULT`, by rows, not by
//! time) resumes to the same report and tables, byte for byte; each model's tables equal what
//! the same sweep run by hand gives (its `episodes.csv`, `borda.csv`, `allocation.csv`); a user's
//! experiment file runs like a built-in one.

use forage_core::scratch::Scratch;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(name: &str) -> Scratch {
    Scratch::new(&format!("reproduce-{name}"))
}

/// Runs `forage-cli args` in `dir` with the crash `fault` (`FORAGE_FAULT`); its exit code.
fn run_with_fault(dir: &Path, args: &[&str], fault: &str) -> Option<i32> {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .env("FORAGE_FAULT", fault)
        .output()
        .expect("start forage-cli")
        .status
        .code()
}

fn cli(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run forage-cli")
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = cli(dir, args);
    assert!(
        o.status.success(),
        "forage-cli {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const BUILTIN: [&str; 12] = [
    "table-5",
    "table-6",
    "figure-27",
    "figures-28-29",
    "figures-30-32",
    "figure-31",
    "tables-7-11",
    "tables-12-14",
    "figure-33",
    "figure-22",
    "figures-23-25",
    "allocation-readings",
];

#[test]
fn list_names_every_experiment_with_its_table_and_size() {
    let dir = case_dir("list");
    let out = ok(&dir, &["reproduce", "--list"]);
    for name in BUILTIN {
        assert!(out.contains(&format!("| {name} |")), "{name} in {out}");
    }
    for mirrors in [
        "Tables 7-11",
        "Tables 12-14",
        "Figure 33",
        "Figures 23, 24, 25, Tables 3, 4",
    ] {
        assert!(out.contains(mirrors), "{mirrors} in {out}");
    }
    // The NetLogo sweep: 3 x 5 x 5 x 6 challenges x 20 replicates.
    assert!(
        out.contains("| tables-7-11 | Tables 7-11 | The NetLogo topology sweep | 9000 |"),
        "{out}"
    );
    assert!(out.contains("| all |"), "{out}");
    let quick = ok(&dir, &["reproduce", "tables-7-11", "--list", "--reps", "2"]);
    assert!(quick.contains("| 900 |"), "{quick}");
    // Nothing was written.
    assert!(!dir.join("runs").exists());
}

/// Every file of `dir` (recursively), relative, with its bytes; lock files and timings left out
/// (the lock holds a pid, the timings wall times).
fn tables(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            let parent_is_experiment = p.parent().and_then(Path::parent) == Some(dir);
            if name == "report.md" || (name.ends_with(".csv") && parent_is_experiment) {
                let rel = p.strip_prefix(dir).expect("inside").to_path_buf();
                out.insert(rel, std::fs::read(&p).expect("read"));
            }
        }
    }
    out
}

#[test]
fn the_whole_programme_runs_and_a_crashed_run_resumes_to_the_same_report() {
    let dir = case_dir("all");
    let args = ["reproduce", "--reps", "2", "--figures", "off", "--quiet"];
    let mut a: Vec<&str> = args.to_vec();
    a.extend(["--out", "a"]);
    let out = ok(&dir, &a);
    assert!(out.contains("report: a/report.md (12 experiments"), "{out}");
    let want = tables(&dir.join("a"));
    let report = String::from_utf8_lossy(&want[Path::new("report.md")]).into_owned();
    for name in BUILTIN {
        assert!(
            report.contains(&format!("\n## {name}: ")),
            "{name} in the report"
        );
    }
    // Every table of every experiment has its CSV.
    for name in BUILTIN {
        let e = forage_lab::reproduce::builtin(name)
            .expect("built in")
            .expect("parses");
        for t in &e.tables {
            let p = PathBuf::from(name).join(format!("{}.csv", t.name));
            assert!(want.contains_key(&p), "{}", p.display());
            assert!(
                report.contains(&format!("### {}\n", t.title)),
                "{}",
                t.title
            );
        }
    }
    assert!(report.contains("at 2 replicates"), "the report says --reps");
    assert!(
        !report.contains("run now") && !report.contains("wall_s"),
        "no timings in the report"
    );
    // A run crashed by rows at two moments (inside a sweep folder, then inside the next one
    // after the resume), then finished: the same bytes.
    let mut b: Vec<&str> = args.to_vec();
    b.extend(["--out", "b"]);
    for fault in ["after-digest:30", "after-row:70"] {
        assert_eq!(
            run_with_fault(&dir, &b, fault),
            Some(forage_lab::fault::EXIT),
            "{fault} struck"
        );
        assert!(
            !dir.join("b/report.md").exists(),
            "no report before the end"
        );
    }
    ok(&dir, &b);
    let got = tables(&dir.join("b"));
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        want.keys().collect::<Vec<_>>()
    );
    for (k, v) in &want {
        assert!(got[k] == *v, "{} differs after the resume", k.display());
    }
    // A finished folder run again runs nothing and writes the same report.
    let again = ok(&dir, &b);
    assert!(
        again.contains("tables-7-11: 900 episodes (0 run now)"),
        "{again}"
    );
    assert_eq!(tables(&dir.join("b")), want);
    // Another --reps on the same folder is refused, naming the field.
    let o = cli(
        &dir,
        &[
            "reproduce",
            "table-5",
            "--reps",
            "3",
            "--out",
            "b",
            "--figures",
            "off",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("reps") && err.contains("grid.json"), "{err}");
}

fn csv(path: &Path) -> Vec<BTreeMap<String, String>> {
    let t = forage_lab::io::table::Table::read(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = t.header.iter().map(String::from).collect();
    t.rows
        .iter()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(r: &BTreeMap<String, String>, k: &str) -> f64 {
    r.get(k)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{k} in {r:?}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

const USER_EXPERIMENT: &str = r#"
title = "A small topology sweep"
mirrors = "nothing: a test"
[[sweep]]
label = "s"
scenario = "partition-sweep"
strategies = ["greedy", "m-agu"]
topologies = ["none", "ring", "full"]
robots = [10, 14]
challenges = ["step-up", "reoccurring"]
reps = 3
steps = 3000
seed = 7

[[table]]
name = "grid"
title = "Delivered"
layout = "grid"
rows = ["strategy", "robots"]
columns = ["challenge", "topology"]
measure = "delivered"

[[table]]
name = "points"
title = "Points"
layout = "points"
group = "strategy"
candidates = "topology"
over = ["robots", "challenge"]
measure = "delivered"

[[table]]
name = "best"
title = "Best"
layout = "best"
rows = ["strategy", "robots"]
columns = ["challenge"]
candidates = "topology"
measure = "delivered"
best = 3
"#;

/// A user's experiment file against the same sweep run by hand: the grid's means and sds are
/// the hand-run `episodes.csv`'s, the points table is its `borda.csv` (points, places, links)
/// and each best cell lists `borda_cells.csv`'s ranks.
#[test]
fn partition_tables_equal_the_sweep_run_by_hand() {
    let dir = case_dir("partition");
    std::fs::write(dir.join("mine.toml"), USER_EXPERIMENT).expect("write");
    ok(
        &dir,
        &[
            "reproduce",
            "mine.toml",
            "--out",
            "r",
            "--figures",
            "off",
            "--quiet",
        ],
    );
    ok(
        &dir,
        &[
            "sweep",
            "--scenario",
            "partition-sweep",
            "--strategies",
            "greedy,m-agu",
            "--topologies",
            "none,ring,full",
            "--robots",
            "10,14",
            "--challenge",
            "step-up,reoccurring",
            "--reps",
            "3",
            "--steps",
            "3000",
            "--seed",
            "7",
            "--out",
            "h",
            "--quiet",
        ],
    );
    assert_eq!(
        std::fs::read(dir.join("r/mine/s/episodes.csv")).expect("reproduce's"),
        std::fs::read(dir.join("h/episodes.csv")).expect("by hand"),
        "the same sweep, the same rows"
    );
    let eps = csv(&dir.join("h/episodes.csv"));
    for cell in csv(&dir.join("r/mine/grid.csv")) {
        let (ch, topo) = cell["column"].split_once(" / ").expect("two dimensions");
        let xs: Vec<f64> = eps
            .iter()
            .filter(|r| {
                r["strategy"] == cell["strategy"]
                    && r["robots"] == cell["robots"]
                    && r["challenge"] == ch
                    && r["topology"] == topo
            })
            .map(|r| num(r, "delivered"))
            .collect();
        assert_eq!(xs.len(), 3, "{cell:?}");
        let m = xs.iter().sum::<f64>() / 3.0;
        let sd = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 2.0).sqrt();
        assert!(close(num(&cell, "value"), m), "{cell:?} vs {m}");
        assert!(close(num(&cell, "sd"), sd), "{cell:?} vs {sd}");
    }
    let points = csv(&dir.join("r/mine/points.csv"));
    let borda: Vec<_> = csv(&dir.join("h/borda.csv"))
        .into_iter()
        .filter(|r| r["strategy"] != "all")
        .collect();
    assert_eq!(
        points.len(),
        borda.len() * 5,
        "points, 1st-3rd, links per candidate"
    );
    for b in &borda {
        let mine = |col: &str| {
            points
                .iter()
                .find(|p| {
                    p["strategy"] == b["strategy"]
                        && p["candidate"] == b["topology"]
                        && p["column"] == col
                })
                .map(|p| num(p, "value"))
                .unwrap_or_else(|| panic!("{col} of {b:?}"))
        };
        assert!(close(mine("points"), num(b, "points")), "{b:?}");
        assert!(close(mine("1st"), num(b, "first")), "{b:?}");
        assert!(close(mine("2nd"), num(b, "second")), "{b:?}");
        assert!(close(mine("3rd"), num(b, "third")), "{b:?}");
        assert!(
            (mine("links held") - num(b, "links_held")).abs() < 1e-6,
            "{b:?}"
        );
    }
    let cells = csv(&dir.join("h/borda_cells.csv"));
    for best in csv(&dir.join("r/mine/best.csv")) {
        let mut ranked: Vec<&BTreeMap<String, String>> = cells
            .iter()
            .filter(|c| {
                c["strategy"] == best["strategy"]
                    && c["robots"] == best["robots"]
                    && c["challenge"] == best["column"]
            })
            .collect();
        ranked.sort_by_key(|c| c["rank"].parse::<u32>().unwrap_or(0));
        let want: Vec<String> = ranked
            .iter()
            .map(|c| format!("{} {:.1}", c["topology"], num(c, "mean_delivered")))
            .collect();
        assert_eq!(best["text"], want.join(", "), "{best:?}");
    }
}

/// The allocation tables against `allocation.csv` of the same comparison run by hand.
#[test]
fn allocation_tables_equal_the_comparison_run_by_hand() {
    let dir = case_dir("allocation");
    ok(
        &dir,
        &[
            "reproduce",
            "figures-23-25",
            "--reps",
            "2",
            "--out",
            "r",
            "--figures",
            "off",
            "--quiet",
        ],
    );
    ok(
        &dir,
        &[
            "sweep",
            "--scenario",
            "allocation-small",
            "--reps",
            "2",
            "--out",
            "h",
            "--quiet",
        ],
    );
    assert_eq!(
        std::fs::read(dir.join("r/figures-23-25/small/episodes.csv")).expect("reproduce's"),
        std::fs::read(dir.join("h/episodes.csv")).expect("by hand"),
    );
    let by_hand = csv(&dir.join("h/allocation.csv"));
    let find = |table: &str, strategy: &str, column: &str| -> BTreeMap<String, String> {
        csv(&dir.join(format!("r/figures-23-25/{table}.csv")))
            .into_iter()
            .find(|r| r["strategy"] == strategy && r["column"] == column)
            .unwrap_or_else(|| panic!("{table} {strategy} {column}"))
    };
    assert_eq!(by_hand.len(), 21);
    for h in &by_hand {
        let (s, t) = (h["strategy"].as_str(), h["topology"].as_str());
        let d = find("figure-23-delivered", s, t);
        assert!(
            close(num(&d, "value"), num(h, "delivered_mean")),
            "{h:?} {d:?}"
        );
        assert!(close(num(&d, "sd"), num(h, "delivered_sd")), "{h:?} {d:?}");
        let tr = find("figure-23-travels", s, t);
        assert!(
            close(num(&tr, "value"), num(h, "travels_mean")),
            "{h:?} {tr:?}"
        );
        let dist = find("table-3", s, t);
        assert!(
            close(num(&dist, "value"), num(h, "distance_mean")),
            "{h:?} {dist:?}"
        );
        let settled = find("figure-24", s, &format!("small / {t}"));
        assert!(
            close(num(&settled, "value"), num(h, "settled_share")),
            "{h:?} {settled:?}"
        );
    }
}

#[test]
fn a_reference_file_adds_the_published_values_and_a_bad_one_is_refused() {
    let dir = case_dir("reference");
    std::fs::write(
        dir.join("ref.toml"),
        "[[value]]\nexperiment = \"table-5\"\ntable = \"table-5\"\nrow = \"always\"\ncolumn = \"constant-short\"\nmean = 78.0\nsd = 4.7\n",
    )
    .expect("write");
    ok(
        &dir,
        &[
            "reproduce",
            "table-5",
            "--reps",
            "2",
            "--out",
            "r",
            "--figures",
            "off",
            "--quiet",
            "--reference",
            "ref.toml",
        ],
    );
    let report = std::fs::read_to_string(dir.join("r/report.md")).expect("report");
    assert!(
        report.contains("Against the reference (ref.toml):"),
        "{report}"
    );
    let line = report
        .lines()
        .find(|l| l.starts_with("| always | constant-short | "))
        .expect("the reference line");
    assert!(
        line.contains("| 78.000 (4.700) |") && line.contains("±20%"),
        "{line}"
    );
    let table = csv(&dir.join("r/table-5/table-5.csv"));
    let always = table
        .iter()
        .find(|r| r["strategy"] == "always" && r["column"] == "constant-short")
        .expect("row");
    assert!(
        close(num(always, "ratio"), num(always, "value") / 78.0),
        "{always:?}"
    );
    std::fs::write(
        dir.join("bad.toml"),
        "[[value]]\nexperiment = \"table-5\"\ntable = \"table-5\"\nrow = \"sometimes\"\ncolumn = \"constant-short\"\nmean = 1.0\n",
    )
    .expect("write");
    let o = cli(
        &dir,
        &[
            "reproduce",
            "table-5",
            "--reps",
            "2",
            "--out",
            "r2",
            "--figures",
            "off",
            "--quiet",
            "--reference",
            "bad.toml",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("`value[0].row`") && err.contains("\"always\""),
        "{err}"
    );
    assert!(
        !dir.join("r2/report.md").exists(),
        "no report from a refused reference"
    );
}

#[test]
fn a_bad_experiment_name_or_file_is_one_error_line() {
    let dir = case_dir("bad");
    std::fs::write(
        dir.join("x.toml"),
        "title = \"t\"\nmirrors = \"m\"\nkind = \"pie\"\n",
    )
    .expect("write");
    for (args, want) in [
        (vec!["reproduce", "table-99"], "table-99"),
        (
            vec!["reproduce", "x.toml"],
            "x.toml: `kind` unknown variant `pie`",
        ),
        (vec!["reproduce", "table-5", "--reps", "0"], "reps"),
    ] {
        let o = cli(&dir, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{want} in {err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
}

/// A curves (or series, trace) file is reused when its `made-by.json` matches, made again when
/// a kill left the mark without the file, and refused under another definition.
#[test]
fn a_result_file_is_reused_only_when_its_definition_matches() {
    let dir = case_dir("made-by");
    let args = [
        "reproduce",
        "figure-27",
        "figure-33",
        "--reps",
        "2",
        "--out",
        "r",
        "--figures",
        "off",
        "--quiet",
    ];
    ok(&dir, &args);
    let curves = dir.join("r/figure-27/curves.csv");
    let want = std::fs::read(&curves).expect("curves");
    let report = std::fs::read(dir.join("r/report.md")).expect("report");
    let again = ok(&dir, &args);
    assert!(
        again.contains("figure-27: 40 episodes (0 run now)"),
        "{again}"
    );
    std::fs::remove_file(&curves).expect("remove");
    let rerun = ok(&dir, &args);
    assert!(
        rerun.contains("figure-27: 40 episodes (40 run now)"),
        "{rerun}"
    );
    assert_eq!(std::fs::read(&curves).expect("curves"), want);
    assert_eq!(
        std::fs::read(dir.join("r/report.md")).expect("report"),
        report
    );
    let o = cli(
        &dir,
        &[
            "reproduce",
            "figure-27",
            "--reps",
            "3",
            "--out",
            "r",
            "--figures",
            "off",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "another --reps");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("r/figure-27") && err.contains("another definition"),
        "{err}"
    );
    std::fs::remove_file(dir.join("r/figure-33/made-by.json")).expect("remove");
    let o = cli(&dir, &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("trace.csv") && err.contains("no made-by.json"),
        "{err}"
    );
}
