//! The sweep's defaults live in forage-lab (`forage_lab::sweep`): a scan of the front ends'
//! sources (`crates/cli/src`, `crates/py/src`, `crates/py/python/forage`; not their tests) finds
//! no default strategy list, structure list, team sizes or seed literal.

use std::path::{Path, PathBuf};

/// What a default written in a front end looks like (a list of the defaults' names in a row,
/// the team sizes, the seeds).
const PATTERNS: &[&str] = &[
    "\"greedy\", \"m-agu\"",
    "greedy,m-agu",
    "\"none\", \"ring\"",
    "none,ring,small-world",
    "\"d\", \"ss\"",
    "d,ss,ss-s",
    "\"full\", \"regular:3\"",
    "full,regular:3",
    "10, 14, 20, 24, 30",
    "10,14,20,24,30",
    "14,20,24,30",
    "14, 20, 24, 30",
    "2026",
    "\"seed\": 1",
    "seed=1",
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs" || x == "py") {
            out.push(p);
        }
    }
}

/// Each (file, pattern) where `text` of `file` holds a default.
fn defaults_in(file: &str, text: &str) -> Vec<String> {
    let squeezed: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    PATTERNS
        .iter()
        .filter(|p| squeezed.contains(*p))
        .map(|p| format!("{file}: {p}"))
        .collect()
}

#[test]
fn the_front_ends_hold_no_sweep_default() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in ["crates/cli/src", "crates/py/src", "crates/py/python/forage"] {
        sources(&root.join(d), &mut files);
    }
    assert!(files.len() > 20, "only {} files", files.len());
    let found: Vec<String> = files
        .iter()
        .flat_map(|f| {
            let text = std::fs::read_to_string(f).unwrap_or_default();
            defaults_in(&f.display().to_string(), &text)
        })
        .collect();
    assert!(
        found.is_empty(),
        "defaults in a front end:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_scan_finds_a_default_written_in_a_front_end() {
    let cli = "robots: a.robots.clone().unwrap_or_else(|| vec![10, 14, 20,\n 24, 30]),";
    assert!(!defaults_in("cli.rs", cli).is_empty());
    let py = "DEFAULTS = {\"seed\": 1, \"strategies\": [\"greedy\", \"m-agu\"]}";
    assert_eq!(defaults_in("_sweep.py", py).len(), 2);
    assert!(defaults_in("ok.rs", "seed: forage_lab::sweep::DEFAULT_SEED").is_empty());
}
