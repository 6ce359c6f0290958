//! The curves CSV round trip, the Markdown report, and bad files refused with the file and
//! the line.

use super::*;
use crate::allocation::curves::{PeriodCounts, curves};

/// Two rates and a label holding a comma and a quote; s of rate 20 has a bump at r = 2.
fn sample() -> Curves {
    let mut c = PeriodCounts::new();
    for (rep, x) in [0u64, 1, 3].into_iter().enumerate() {
        let rep = rep as u64;
        c.add(CurveKey::Rate(20), 1, vec![0, 1 + rep, 2]);
        c.add(CurveKey::Rate(20), 2, vec![0, 2 + x, 3]);
        c.add(CurveKey::Rate(20), 3, vec![0, 9 + x, 10]);
        c.add(CurveKey::Rate(80), 1, vec![0, 7 + rep, 7]);
        c.add(
            CurveKey::Label("per episode, \"partition\"".into()),
            1,
            vec![5, 5 + x, 4],
        );
    }
    curves(&c, 2).expect("curves")
}

#[test]
fn the_csv_reads_back_to_the_same_curves() {
    let cs = sample();
    let bytes = curves_csv(&cs).expect("csv");
    let text = String::from_utf8(bytes).expect("utf-8");
    assert!(text.starts_with("kind,curve,robots,f_mean,f_se,s_mean,s_se,n,first_period\n"));
    assert!(text.contains("\nrate,20,1,"), "{text}");
    assert!(
        text.contains("\"per episode, \"\"partition\"\"\""),
        "quoted: {text}"
    );
    let back = parse_curves("curves.csv", &text).expect("read back");
    assert_eq!(back, cs, "bit for bit");
}

#[test]
fn the_files_are_written_and_the_markdown_summarises() {
    let dir = forage_core::scratch::Scratch::new("lab-curves");
    let (csv, md) = (dir.join("curves.csv"), dir.join("curves.md"));
    let cs = sample();
    write_curves(&csv, Some(&md), &cs, 1.0).expect("written");
    assert_eq!(read_curves(&csv).expect("read"), cs);
    let text = std::fs::read_to_string(&md).expect("markdown");
    assert!(
        text.contains("### rate 20%") && text.contains("### rate 80%"),
        "{text}"
    );
    assert!(text.contains("| 2 | "), "{text}");
    // Rate 20: f = 2, 3.167, 10.167; s = 2, 1.167, 7: optimal size 3, inflection 3, and
    // the bump at r = 2 (rise 5.833, SE 1.027).
    let summary = text.split("### Summary").nth(1).expect("summary");
    assert!(
        summary.contains("| rate 20% | 3 | 3 | 2 (rise 5.833, SE 1.027) |"),
        "{summary}"
    );
    assert!(summary.contains("| rate 80% | 1 | 1 | none |"), "{summary}");
    let e = write_curves(&csv, Some(&csv), &cs, 1.0).expect_err("same file twice");
    assert!(
        e.to_string()
            .contains("each output needs a file of its own"),
        "{e}"
    );
    assert!(write_curves(&csv, None, &cs, f64::NAN).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The error of parsing `text` as `bad.csv`; asserts it names the file and `says`.
fn refused(text: &str, says: &str) {
    let e = parse_curves("bad.csv", text).expect_err(says).to_string();
    assert!(e.starts_with("bad.csv: "), "names the file: {e}");
    assert!(e.contains(says), "expected {says:?} in: {e}");
}

const HEADER: &str = "kind,curve,robots,f_mean,f_se,s_mean,s_se,n,first_period\n";

#[test]
fn bad_files_name_the_file_and_the_line() {
    let ok = "rate,20,1,4,1,4,1,2,2\nrate,20,2,7,0,3,1,3,2\n";
    assert!(parse_curves("ok.csv", &format!("{HEADER}{ok}")).is_ok());
    refused(
        "challenge,robots,strategy\nstep-up,10,greedy\n",
        "not a forage curves file",
    );
    refused(
        &format!("{HEADER}rate,20,1,NaN,1,4,1,2,2\n"),
        "line 2: `f_mean` = \"NaN\" is not a finite",
    );
    refused(
        &format!("{HEADER}rate,20,1,4,inf,4,1,2,2\n"),
        "line 2: `f_se`",
    );
    refused(&format!("{HEADER}rate,20,1,4,-1,4,1,2,2\n"), ">= 0");
    // A torn row in the middle (too few fields) and a cut last row (no line break).
    refused(
        &format!("{HEADER}rate,20,1,4,1\n{}", &ok[22..]),
        "line 2: 5 fields, the header has 9",
    );
    refused(
        &format!("{HEADER}{ok}rate,20,3,8"),
        "line 4: the last row does not end",
    );
    refused(
        &format!("{HEADER}ratio,20,1,4,1,4,1,2,2\n"),
        "line 2: `kind` = \"ratio\"",
    );
    refused(
        &format!("{HEADER}rate,x,1,4,1,4,1,2,2\n"),
        "`curve` = \"x\" is not a whole number",
    );
    refused(
        &format!("{HEADER}rate,20,2,4,1,4,1,2,2\n"),
        "line 2: team size 2 of rate 20% where 1",
    );
    refused(
        &format!("{HEADER}rate,20,1,4,1,4,1,0,2\n"),
        "line 2: `n` and `first_period`",
    );
    refused(
        &format!("{HEADER}rate,20,1,4,1,4,1,2,2\nrate,20,2,7,0,3,1,3,1\n"),
        "line 3: `first_period` = 1, but an earlier row has 2",
    );
    refused(
        &format!("{HEADER}rate,20,1,4,1,4,1,2,2\nrate,20,2,7,0,3.5,1,3,2\n"),
        "line 3: s_mean, s_se = 3.5, 1 are not what f gives: 3, 1",
    );
    refused(HEADER, "has no rows");
    refused("", "not a forage curves file");
}
