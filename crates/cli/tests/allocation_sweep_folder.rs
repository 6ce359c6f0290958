//! The task-allocation comparison in a sweep folder, through the binary: killed or truncated
//! part way and resumed, or run as shards and merged, it gives the same `episodes.csv`,
//! `allocation.md` and `allocation.csv` as an uninterrupted run; a resume that disagrees with
//! the folder's record is refused naming the flag, and changes nothing.
#![allow(
    clippy::unwrap_used,
    reason = "a test that cannot set up its temp folder or start the binary should fail loudly"
)]

mod common;

use forage_core::scratch::Scratch;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::new(&format!("alloc-folder-{case}"))
}

fn forage(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn forage_ok(dir: &Path, args: &[&str]) -> String {
    let out = forage(dir, args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// A small comparison: 2 strategies x 2 structures x 2 replicates of 2,000 steps (8 episodes).
const SMALL: &[&str] = &[
    "sweep",
    "--scenario",
    "allocation-small",
    "--strategies",
    "ss,p",
    "--topologies",
    "full,ring",
    "--reps",
    "2",
    "--steps",
    "2000",
    "--jobs",
    "1",
    "--quiet",
];

/// What must come out byte for byte the same.
const RESULTS: [&str; 3] = ["episodes.csv", "allocation.md", "allocation.csv"];

fn small(dir: &Path, out: &str, extra: &[&str]) {
    let mut a: Vec<&str> = SMALL.to_vec();
    a.extend(["--out", out]);
    a.extend(extra);
    forage_ok(dir, &a);
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn results(d: &Path) -> Vec<String> {
    RESULTS.iter().map(|f| read(&d.join(f))).collect()
}

/// Puts a finished folder back to "interrupted" after `keep` episodes, the next one torn half
/// way: the rows become the partial files and the report is gone.
fn interrupt(d: &Path, keep: usize) {
    // Each row's digest is on disk before its row: the digests of every kept row are there.
    std::fs::rename(d.join("digests.csv"), d.join("digests.partial.csv")).unwrap();
    for (done, partial) in [
        ("episodes.csv", "episodes.partial.csv"),
        ("timings.csv", "timings.partial.csv"),
    ] {
        let text = read(&d.join(done));
        let lines: Vec<&str> = text.lines().collect();
        let mut kept = lines[..=keep].join("\n") + "\n";
        if let Some(torn) = lines.get(keep + 1) {
            kept.push_str(&torn[..torn.len() / 2]);
        }
        std::fs::write(d.join(partial), kept).unwrap();
        std::fs::remove_file(d.join(done)).unwrap();
    }
    for f in ["allocation.md", "allocation.csv"] {
        std::fs::remove_file(d.join(f)).unwrap();
    }
}

/// Truncated after 0, 3 and 7 of 8 episodes (a torn row after them), crashed at every row
/// (before and after the row, `FORAGE_FAULT`), and (with longer episodes) killed at eight
/// moments of its run, each resumed: the same bytes as the uninterrupted run, and never a
/// half-written report.
#[test]
fn an_interrupted_allocation_sweep_resumes_to_the_same_bytes() {
    let dir = case_dir("resume");
    small(&dir, "full", &[]);
    let want = results(&dir.join("full"));
    assert_eq!(want[0].lines().count(), 9, "8 episodes: {}", want[0]);
    for keep in [0, 3, 7] {
        let out = format!("t{keep}");
        small(&dir, &out, &[]);
        let d = dir.join(&out);
        interrupt(&d, keep);
        let said = forage_ok(&dir, &["sweep", "--resume", &out]);
        if keep > 0 {
            assert!(
                said.contains(&format!(
                    "resuming: {keep} episodes already done, {} to run",
                    8 - keep
                )),
                "{said}"
            );
        }
        assert_eq!(results(&d), want, "truncated after {keep}");
        assert!(!d.join("episodes.partial.csv").exists());
    }
    // A crash at every row, by rows and not by time (FORAGE_FAULT): after a row's digest and
    // before the row, and after a whole row.
    for k in 1..=7usize {
        for point in ["after-digest", "after-row"] {
            let out = format!("{point}-{k}");
            let mut args: Vec<&str> = SMALL.to_vec();
            args.extend(["--out", &out]);
            let code = common::run_with_fault(&dir, &args, &format!("{point}:{k}"));
            assert_eq!(
                code,
                Some(forage_lab::fault::EXIT),
                "{out}: the fault struck"
            );
            let d = dir.join(&out);
            let rows = |f: &str| read(&d.join(f)).lines().count() - 1;
            let kept = if point == "after-row" { k } else { k - 1 };
            assert_eq!(
                (rows("episodes.partial.csv"), rows("digests.partial.csv")),
                (kept, k),
                "{out}"
            );
            assert!(!d.join("allocation.md").exists(), "{out}: no report yet");
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
            assert_eq!(results(&d), want, "{out}");
        }
    }
    // SMALL with longer episodes, killed at eight moments of its run (a kill may land
    // anywhere, even inside a write): a report is whole or absent, and the resumed folder
    // holds the same bytes.
    let long: Vec<&str> = SMALL
        .iter()
        .map(|a| if *a == "2000" { "6000" } else { a })
        .collect();
    let mut full = long.clone();
    full.extend(["--out", "long"]);
    let start = std::time::Instant::now();
    forage_ok(&dir, &full);
    let whole = start.elapsed();
    let want_long = results(&dir.join("long"));
    for i in 1..=8u32 {
        let out = format!("k{i}");
        let mut args: Vec<&str> = long.clone();
        args.extend(["--out", &out]);
        common::run_and_kill(&dir, &args, whole * i / 9);
        let d = dir.join(&out);
        for (f, w) in RESULTS.iter().zip(&want_long).skip(1) {
            if let Ok(text) = std::fs::read_to_string(d.join(f)) {
                assert_eq!(&text, w, "kill {i}: a report is whole or absent");
            }
        }
        if !d.join("grid.json").exists() {
            forage_ok(&dir, &args);
        } else {
            forage_ok(&dir, &["sweep", "--resume", &out, "--quiet"]);
        }
        assert_eq!(results(&d), want_long, "kill {i}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Two shards are disjoint slices whose union is the whole grid; a shard interrupted and
/// resumed, then merged with the other, reports the bytes of the single run.
#[test]
fn allocation_shards_merge_to_the_single_run() {
    let dir = case_dir("shards");
    small(&dir, "full", &[]);
    let want = results(&dir.join("full"));
    small(&dir, "s1", &["--shard", "1/2"]);
    small(&dir, "s2", &["--shard", "2/2"]);
    let rows = |d: &str| -> BTreeSet<String> {
        read(&dir.join(d).join("episodes.csv"))
            .lines()
            .skip(1)
            .map(str::to_string)
            .collect()
    };
    let (a, b) = (rows("s1"), rows("s2"));
    assert_eq!((a.len(), b.len()), (4, 4));
    assert!(a.is_disjoint(&b));
    assert_eq!(&a | &b, rows("full"));
    assert!(
        !dir.join("s1/allocation.md").exists(),
        "a shard is not reported"
    );
    interrupt_shard(&dir.join("s1"));
    forage_ok(&dir, &["sweep", "--resume", "s1", "--shard", "1/2"]);
    forage_ok(&dir, &["merge", "s1", "s2", "--out", "m"]);
    assert_eq!(results(&dir.join("m")), want);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A shard's folder put back to "one episode done, one torn".
fn interrupt_shard(d: &Path) {
    // Each row's digest is on disk before its row: the digests of every kept row are there.
    std::fs::rename(d.join("digests.csv"), d.join("digests.partial.csv")).unwrap();
    for (done, partial) in [
        ("episodes.csv", "episodes.partial.csv"),
        ("timings.csv", "timings.partial.csv"),
    ] {
        let text = read(&d.join(done));
        let lines: Vec<&str> = text.lines().collect();
        let torn = &lines[2][..lines[2].len() / 2];
        std::fs::write(
            d.join(partial),
            format!("{}\n{}\n{torn}", lines[0], lines[1]),
        )
        .unwrap();
        std::fs::remove_file(d.join(done)).unwrap();
    }
}

/// A resume whose flags disagree with the record, or whose curves or scenario file changed
/// since, is refused in one line naming the flag; the folder is left as it was.
#[test]
fn a_mismatched_allocation_resume_is_refused() {
    let dir = case_dir("refused");
    let scenario = read(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/allocation-small.toml"
    )));
    std::fs::write(dir.join("s.toml"), &scenario).unwrap();
    let curves = read(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/data/allocation-curves.csv"
    )));
    std::fs::write(dir.join("curves.csv"), &curves).unwrap();
    let mut args: Vec<&str> = SMALL.to_vec();
    args[2] = "s.toml";
    args.extend(["--curves", "curves.csv", "--out", "r"]);
    forage_ok(&dir, &args);
    let want = results(&dir.join("r"));
    interrupt(&dir.join("r"), 2);
    let refused = |args: &[&str], mentions: &[&str]| {
        let before = snapshot(&dir);
        let out = forage(&dir, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        for m in mentions {
            assert!(err.contains(m), "{args:?}: expected {m:?} in {err}");
        }
        assert_eq!(snapshot(&dir), before, "{args:?} changed the folder");
    };
    refused(&["sweep", "--resume", "r", "--reps", "3"], &["--reps"]);
    refused(
        &["sweep", "--resume", "r", "--strategies", "ss,p,d"],
        &["--strategies"],
    );
    refused(
        &["sweep", "--resume", "r", "--shard", "1/2"],
        &["--shard", "no shard"],
    );
    refused(
        &["sweep", "--resume", "r", "--out", "elsewhere"],
        &["--out"],
    );
    refused(
        &["sweep", "--resume", "r", "--bootstrap", "50"],
        &["--bootstrap"],
    );
    let other = curves.clone() + "\n";
    std::fs::write(dir.join("other.csv"), other).unwrap();
    refused(
        &["sweep", "--resume", "r", "--curves", "other.csv"],
        &["--curves", "other.csv", "curves.csv"],
    );
    // The files the sweep began from, edited since: refused by name.
    std::fs::write(dir.join("curves.csv"), curves.replacen("0.", "1.", 1)).unwrap();
    refused(
        &["sweep", "--resume", "r"],
        &["--curves", "curves.csv", "was edited"],
    );
    std::fs::write(dir.join("curves.csv"), &curves).unwrap();
    std::fs::write(
        dir.join("s.toml"),
        scenario.replace("period = 1000", "period = 500"),
    )
    .unwrap();
    refused(
        &["sweep", "--resume", "r"],
        &["--scenario", "s.toml", "was edited"],
    );
    // Put back, the same flags given again are accepted and the run completes.
    std::fs::write(dir.join("s.toml"), &scenario).unwrap();
    forage_ok(
        &dir,
        &[
            "sweep",
            "--resume",
            "r",
            "--reps",
            "2",
            "--curves",
            "curves.csv",
        ],
    );
    assert_eq!(results(&dir.join("r")), want);
    std::fs::remove_dir_all(&dir).unwrap();
}
