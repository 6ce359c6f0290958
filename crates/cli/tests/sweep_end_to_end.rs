//! `forage-cli sweep` and `forage-cli borda` end to end: the result files, paired seeds,
//! identical `episodes.csv` for 1 and 2 worker threads, and clear errors on foreign files.

#![allow(
    clippy::unwrap_used,
    reason = "tests fail loudly on unexpected I/O errors"
)]

use forage_core::scratch::Scratch;
use std::path::Path;
use std::process::{Command, Output};

fn forage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(args)
        .output()
        .unwrap()
}

/// A scratch folder's name, nothing there yet for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::absent(&format!("cli-sweep-{case}"))
}

fn sweep(out: &Path, jobs: &str) -> Output {
    forage(&[
        "sweep",
        "--challenge",
        "step-down",
        "--robots",
        "6,8",
        "--reps",
        "2",
        "--steps",
        "1200",
        "--strategies",
        "greedy,m-agu",
        "--topologies",
        "none,ring,full",
        "--jobs",
        jobs,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn sweep_writes_sorted_paired_results_identical_for_one_and_two_threads() {
    let a = case_dir("jobs1");
    let b = case_dir("jobs2");
    let oa = sweep(&a, "1");
    assert_eq!(
        oa.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&oa.stderr)
    );
    assert_eq!(sweep(&b, "2").status.code(), Some(0));
    let ea = std::fs::read(a.join("episodes.csv")).unwrap();
    assert_eq!(
        ea,
        std::fs::read(b.join("episodes.csv")).unwrap(),
        "episodes.csv depends on the seeds alone"
    );
    for f in [
        "timings.csv",
        "borda.csv",
        "borda_cells.csv",
        "borda.md",
        "scenario.toml",
        "command.txt",
        "provenance.txt",
    ] {
        assert!(a.join(f).exists(), "{f}");
    }
    assert!(!a.join("episodes.partial.csv").exists());
    let text = String::from_utf8(ea).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(
        rows.len(),
        2 * 2 * 2 * 3,
        "team sizes x reps x strategies x topologies"
    );
    // step-down changes once: the last column holds one re-adaptation entry, steps or `-`.
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with(",readaptation_steps")
    );
    for r in &rows {
        let last = r.last().unwrap();
        assert!(
            *last == "-" || last.parse::<u64>().is_ok_and(|n| (1..=600).contains(&n)),
            "{last}"
        );
    }
    // Paired: the seed depends on (team size, replicate), not on the strategy or structure.
    for r in &rows {
        for q in &rows {
            if r[2] == q[2] && r[5] == q[5] {
                assert_eq!(r[6], q[6], "same cell and replicate, same seed");
            }
        }
    }
    let stdout = String::from_utf8_lossy(&oa.stdout);
    assert!(
        stdout.contains("Borda ranking: greedy") && stdout.contains("winner (all strategies)"),
        "{stdout}"
    );
    // `borda` recomputes the same ranking from the file.
    let again = forage(&["borda", a.join("episodes.csv").to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(0));
    let md = std::fs::read_to_string(a.join("borda.md")).unwrap();
    assert_eq!(String::from_utf8_lossy(&again.stdout), md);
}

#[test]
fn borda_rejects_a_foreign_csv_without_touching_it() {
    let dir = case_dir("foreign");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("other.csv");
    std::fs::write(&f, "a,b,c\n1,2,3\n").unwrap();
    let out = forage(&["borda", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("other.csv") && err.contains("not a forage episodes.csv"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "a,b,c\n1,2,3\n");
}

const SMALL: &[&str] = &[
    "sweep",
    "--challenge",
    "step-up",
    "--robots",
    "6",
    "--reps",
    "3",
    "--steps",
    "1500",
    "--strategies",
    "greedy,m-agu",
    "--topologies",
    "none,ring,gama",
    "--quiet",
];

fn small(out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&str> = SMALL.to_vec();
    args.extend(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = forage(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn resume_after_a_truncated_last_line_equals_an_uninterrupted_run() {
    let full = case_dir("uninterrupted");
    small(&full, &[]);
    let cut = case_dir("truncated");
    small(&cut, &[]);
    // Make `cut` look like a sweep killed mid-write: half its lines, then a torn line.
    let text = read(&cut.join("episodes.csv"));
    let lines: Vec<&str> = text.lines().collect();
    let mut partial = lines[..lines.len() / 2].join("\n");
    partial.push('\n');
    partial.push_str(&lines[lines.len() / 2][..20]);
    std::fs::write(cut.join("episodes.partial.csv"), partial).unwrap();
    std::fs::write(
        cut.join("timings.partial.csv"),
        read(&cut.join("timings.csv")).lines().next().unwrap(),
    )
    .unwrap();
    for f in ["episodes.csv", "timings.csv", "borda.md"] {
        std::fs::remove_file(cut.join(f)).unwrap();
    }
    let o = forage(&["sweep", "--resume", cut.to_str().unwrap(), "--quiet"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        read(&cut.join("episodes.csv")),
        read(&full.join("episodes.csv"))
    );
    assert_eq!(read(&cut.join("borda.md")), read(&full.join("borda.md")));
    // Flags that disagree with the saved grid are an error.
    let bad = forage(&["sweep", "--resume", cut.to_str().unwrap(), "--reps", "4"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--reps"));
}

#[test]
fn resume_after_a_kill_equals_an_uninterrupted_run() {
    let long: Vec<&str> = vec![
        "sweep",
        "--challenge",
        "step-up",
        "--robots",
        "10",
        "--reps",
        "4",
        "--steps",
        "6000",
        "--strategies",
        "greedy",
        "--topologies",
        "none,full",
        "--quiet",
        "--jobs",
        "1",
    ];
    let full = case_dir("kill-full");
    let mut a = long.clone();
    a.extend(["--out", full.to_str().unwrap()]);
    assert_eq!(forage(&a).status.code(), Some(0));
    let killed = case_dir("killed");
    let mut b = long.clone();
    b.extend(["--out", killed.to_str().unwrap()]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(&b)
        .spawn()
        .unwrap();
    // Kill it once a few episodes are on disk.
    let partial = killed.join("episodes.partial.csv");
    for _ in 0..400 {
        if std::fs::read_to_string(&partial)
            .map(|t| t.lines().count() >= 3)
            .unwrap_or(false)
        {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().ok();
    child.wait().unwrap();
    assert!(
        !killed.join("episodes.csv").exists(),
        "the sweep was interrupted before it finished"
    );
    let kept = read(&partial).lines().count() - 1;
    assert!(kept >= 2, "finished episodes were kept: {kept}");
    let o = forage(&["sweep", "--resume", killed.to_str().unwrap(), "--quiet"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        read(&killed.join("episodes.csv")),
        read(&full.join("episodes.csv"))
    );
    assert_eq!(read(&killed.join("borda.md")), read(&full.join("borda.md")));
}

#[test]
fn shards_merged_equal_the_unsharded_sweep() {
    let full = case_dir("unsharded");
    small(&full, &[]);
    let s1 = case_dir("shard1");
    let s2 = case_dir("shard2");
    small(&s1, &["--shard", "1/2"]);
    small(&s2, &["--shard", "2/2"]);
    let merged = case_dir("merged");
    let missing = forage(&[
        "merge",
        s1.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(
        missing.status.code(),
        Some(2),
        "one shard alone is incomplete"
    );
    let o = forage(&[
        "merge",
        s1.to_str().unwrap(),
        s2.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for f in ["episodes.csv", "borda.md", "borda.csv", "borda_cells.csv"] {
        assert_eq!(read(&merged.join(f)), read(&full.join(f)), "{f}");
    }
}

#[test]
fn a_grid_dimension_becomes_a_column_and_adding_a_value_keeps_existing_cells() {
    let one = case_dir("grid-one");
    small(&one, &["--grid", "gama.beta=0.3"]);
    let two = case_dir("grid-two");
    small(&two, &["--grid", "gama.beta=0.3,0.6"]);
    let a = read(&one.join("episodes.csv"));
    assert!(
        a.lines()
            .next()
            .unwrap()
            .contains(",robots,gama.beta,strategy,")
    );
    let b = read(&two.join("episodes.csv"));
    for line in a.lines().skip(1) {
        assert!(
            b.lines().any(|l| l == line),
            "an existing cell was reseeded or changed: {line}"
        );
    }
    assert!(read(&two.join("borda.md")).contains("[0.6]"));
}

#[test]
fn resume_of_a_foreign_partial_file_is_an_error_and_leaves_it_alone() {
    let dir = case_dir("foreign-partial");
    small(&dir, &[]);
    for f in ["episodes.csv", "timings.csv"] {
        std::fs::remove_file(dir.join(f)).unwrap();
    }
    let foreign = "x,y,z\n1,2,3\n";
    std::fs::write(dir.join("episodes.partial.csv"), foreign).unwrap();
    let o = forage(&["sweep", "--resume", dir.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("episodes.partial.csv") && err.contains("header"),
        "{err}"
    );
    assert_eq!(read(&dir.join("episodes.partial.csv")), foreign);
}

#[test]
fn baselines_print_the_switching_reference_beside_the_cells() {
    let dir = case_dir("baselines");
    let o = small(&dir, &["--baselines"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("switching reference"), "{text}");
    let csv = read(&dir.join("episodes.csv"));
    assert!(csv.contains(",always,none,") && csv.contains(",never,none,"));
    assert!(
        !read(&dir.join("borda.csv")).contains("always"),
        "baselines are not Borda candidates"
    );
}
