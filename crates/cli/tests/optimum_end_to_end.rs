//! `forage-cli optimum` end to end on a curves CSV written here: the best distribution, the
//! ones within one SE, the marginal utilities, the per-rate summary; and its refusals (no
//! `--curves`, a rate without a curve, a bad file, a bad level) as one `error:` line, exit 2.

#![allow(
    clippy::unwrap_used,
    reason = "tests fail loudly on unexpected I/O errors"
)]

use forage_core::scratch::Scratch;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn forage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forage-cli"))
        .args(args)
        .output()
        .unwrap()
}

/// An empty scratch folder for one case, removed when the test ends.
fn case_dir(case: &str) -> Scratch {
    Scratch::new(&format!("cli-optimum-{case}"))
}

/// f(r) for r = 1..=4 of rates 20, 40 and 80, every SE 1.5 (s: 4 2 1 0.5 | 8 5 3 1 | 10 9 7 4).
const CURVES: [(u32, [f64; 4]); 3] = [
    (20, [4.0, 6.0, 7.0, 7.5]),
    (40, [8.0, 13.0, 16.0, 17.0]),
    (80, [10.0, 19.0, 26.0, 30.0]),
];

/// Writes the curves CSV, s and its SE computed as forage-lab does.
fn write_curves(dir: &Path) -> PathBuf {
    let mut text = String::from("kind,curve,robots,f_mean,f_se,s_mean,s_se,n,first_period\n");
    for (rate, f) in CURVES {
        let mut prev = (0.0, 0.0f64);
        for (i, &m) in f.iter().enumerate() {
            let se = 1.5f64;
            let s_se = se.hypot(prev.1);
            text.push_str(&format!(
                "rate,{rate},{},{m},{se},{},{s_se},30,2\n",
                i + 1,
                m - prev.0
            ));
            prev = (m, se);
        }
    }
    let path = dir.join("curves.csv");
    std::fs::write(&path, text).unwrap();
    path
}

fn stdout_of(args: &[&str]) -> String {
    let out = forage(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    String::from_utf8(out.stdout).unwrap()
}

/// Runs a refused command: exit 2, nothing on stdout, one `error:` line, which is returned.
fn refused(args: &[&str]) -> String {
    let out = forage(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(2),
        "args {args:?}; stderr: {stderr}"
    );
    assert!(out.stdout.is_empty(), "args {args:?}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(
        stderr.starts_with("error: ") && !stderr.contains("panicked"),
        "{stderr}"
    );
    stderr.trim_end().to_string()
}

#[test]
fn the_optimum_of_four_robots_over_three_rates() {
    let dir = case_dir("four");
    let csv = write_curves(&dir);
    let out = stdout_of(&[
        "optimum",
        "--robots",
        "4",
        "--rates",
        "20,40,80",
        "--curves",
        csv.to_str().unwrap(),
    ]);
    // (0, 1, 3) = 8 + 26 = 34 with SE sqrt(1.5² + 1.5²) = 2.121: (0, 2, 2) = 32 is within one
    // SE, (1, 1, 2) = 31 and (0, 0, 4) = 30 are not. 15 distributions.
    let expected = [
        "15 distributions)",
        "best: 0-1-3, total 34.000 objects per period (SE 2.121)",
        "within one SE (total >= 31.879): 2 distributions",
        "  0-1-3  34.000\n  0-2-2  32.000\nbest of the concave envelopes",
        // The curves are concave: their envelopes are themselves.
        "estimator = curve): 0-1-3, measured total 34.000 (within one SE of the best)\nphi",
        // Decreases of s: 2 1 0.5 | 3 2 2 | 1 2 3; the largest, 3, first at 40 % from 1 to 2
        // robots: a = 2 f(1) - f(2), SE sqrt(4 + 1) 1.5 = 3.354, phi = 1/3, SE 3.354 / 9.
        "phi = 1/a (range-max: D's phi, SS's phi_l): 0.333 (SE 0.373); a = 3.000 (SE 3.354) \
         objects per period per robot, the fastest decrease of s on the envelopes, at rate 40% \
         from 1 to 2 robots\nmarginal",
        "  rate 20%: 0 robots, s - (SE -), next robot 4.000",
        "  rate 40%: 1 robots, s 8.000 (SE 1.500), next robot 5.000",
        "  rate 80%: 3 robots, s 7.000 (SE 2.121), next robot 4.000",
        "  rate 20%: optimal size 3, inflection 1, concavity exceptions none",
        "  rate 80%: optimal size 4, inflection 1, concavity exceptions none",
    ];
    for e in expected {
        assert!(out.contains(e), "expected {e:?} in:\n{out}");
    }
    // Two regions of rate 80 and a higher level: s(r) >= 4.5 up to r = 3 (s = 10 9 7 4).
    let out = stdout_of(&[
        "optimum",
        "--robots",
        "2",
        "--rates",
        "80,80",
        "--level",
        "4.5",
        "--curves",
        csv.to_str().unwrap(),
    ]);
    assert!(out.contains("best: 1-1, total 20.000"), "{out}");
    assert!(
        out.contains("rate 80%: optimal size 3, inflection 1"),
        "{out}"
    );
    assert_eq!(
        out.matches("optimal size").count(),
        1,
        "a repeated rate once: {out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn refusals_are_one_line() {
    let dir = case_dir("refusals");
    let csv = write_curves(&dir);
    let path = csv.to_str().unwrap();
    // Without --curves the curves are run first (crates/cli/tests/allocation_run.rs); a bad
    // number of replicates for them is refused before anything runs.
    let line = refused(&["optimum", "--robots", "4", "--reps", "1"]);
    assert!(line.contains("reps"), "{line}");
    let line = refused(&[
        "optimum", "--rates", "20,60", "--robots", "4", "--curves", path,
    ]);
    assert!(
        line.contains("rate 60%") && line.contains("rate 80%"),
        "{line}"
    );
    let line = refused(&["optimum", "--robots", "5", "--curves", path]);
    assert!(line.contains("reaches 4 robots"), "{line}");
    let line = refused(&["optimum", "--level", "NaN", "--curves", path]);
    assert!(line.starts_with("error: --level = NaN"), "{line}");
    let bad = dir.join("bad.csv");
    let text = std::fs::read_to_string(&csv)
        .unwrap()
        .replacen(",10,1.5,", ",NaN,1.5,", 1);
    std::fs::write(&bad, text).unwrap();
    let line = refused(&[
        "optimum",
        "--robots",
        "4",
        "--curves",
        bad.to_str().unwrap(),
    ]);
    assert!(
        line.contains("bad.csv: line 10: `f_mean` = \"NaN\""),
        "{line}"
    );
    let line = refused(&[
        "optimum",
        "--curves",
        dir.join("absent.csv").to_str().unwrap(),
    ]);
    assert!(line.contains("absent.csv: cannot read"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}
