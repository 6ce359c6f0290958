//! `forage-cli sweep` and `forage-cli borda` end to end: the result files, paired seeds,
//! identical `episodes.csv` for 1 and 2 worker threads, and clear errors on foreign files.

#![allow(
    clippy::unwrap_used,
    reason = "tests fail loudly on unexpected I/O errors"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn forage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(args)
        .output()
        .unwrap()
}

fn case_dir(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("forage-cli-sweep-{}-{case}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    dir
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
