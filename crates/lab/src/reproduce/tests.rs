//! Unit tests of the experiment files (every built-in one parses and is in `experiments/`;
//! bad files are refused naming the file and the key), the layouts on hand-made rows against
//! hand-computed values, and the reference values.

use std::collections::BTreeMap;

use super::experiment::{Experiment, TableSpec};
use super::layout::{Orders, Row, lay_out};
use super::reference::{References, compare};
use super::{BUILTIN, builtin, experiments};

#[test]
fn every_experiment_file_is_built_in_and_parses() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("experiments/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .map(|n| n.trim_end_matches(".toml").to_string())
        .collect();
    files.sort();
    let mut names: Vec<String> = BUILTIN.iter().map(|(n, _)| (*n).to_string()).collect();
    names.sort();
    assert_eq!(files, names, "experiments/ and BUILTIN list the same files");
    for (n, _) in BUILTIN {
        let e = builtin(n).expect("built in").expect(n);
        assert_eq!(e.name, n);
        assert!(!e.tables.is_empty(), "{n}");
        assert!(e.source.starts_with("built-in:"), "{}", e.source);
    }
    assert_eq!(experiments(&[]).expect("all").len(), BUILTIN.len());
}

#[test]
fn every_thesis_table_the_issue_names_is_mirrored() {
    let mirrors: Vec<String> = experiments(&[])
        .expect("all")
        .iter()
        .map(|e| e.mirrors.clone())
        .collect();
    let all = mirrors.join("; ");
    for want in [
        "Table 5",
        "Table 6",
        "Figures 28-29",
        "Figure 27",
        "Figures 30, 32",
        "Figure 31",
        "Tables 7-11",
        "Tables 12-14",
        "Figure 33",
        "Figure 22",
        "Figures 23, 24, 25, Tables 3, 4",
    ] {
        assert!(all.contains(want), "{want} in {all}");
    }
}

const MINIMAL: &str = r#"
title = "t"
mirrors = "Table 0"
[[sweep]]
scenario = "partition-small"
[[table]]
name = "a"
title = "A"
layout = "grid"
rows = ["strategy"]
measure = "delivered"
"#;

fn refusal(text: &str) -> String {
    Experiment::parse("x", "experiments/x.toml", text)
        .expect_err("refused")
        .to_string()
}

#[test]
fn a_bad_experiment_file_is_refused_naming_the_file_and_the_key() {
    assert!(Experiment::parse("x", "experiments/x.toml", MINIMAL).is_ok());
    for (text, want) in [
        (
            MINIMAL.replace("title = \"t\"", "title = \"t\"\ncolour = 3"),
            "unknown field `colour`",
        ),
        (
            MINIMAL.replace("layout = \"grid\"", "layout = \"pie\""),
            "`table[0].layout`",
        ),
        (
            MINIMAL.replace("rows = [\"strategy\"]", "rows = [\"colour\"]"),
            "\"colour\" is not a dimension",
        ),
        (
            MINIMAL.replace("measure = \"delivered\"", ""),
            "`table[0].measure`",
        ),
        (
            MINIMAL.replace("layout = \"grid\"", "layout = \"best\""),
            "`table[0].candidates` is needed",
        ),
        (
            MINIMAL.replace("[[sweep]]\nscenario = \"partition-small\"", ""),
            "at least one [[sweep]]",
        ),
        (
            format!("{MINIMAL}\n[curves]\nscenario = \"allocation-small\"\nrobots = 4\nreps = 2\n"),
            "`curves` is needed by kind",
        ),
        (
            MINIMAL.replace("name = \"a\"", "name = \"A b\""),
            "`table[0].name`",
        ),
        (
            format!(
                "{MINIMAL}\n[[table]]\nname = \"a\"\ntitle = \"B\"\nlayout = \"grid\"\nmeasure = \"delivered\"\n"
            ),
            "given twice",
        ),
        (
            MINIMAL.replace(
                "rows = [\"strategy\"]",
                "rows = [\"strategy\"]\nwhere = { colour = \"red\" }",
            ),
            "\"colour\" is not a dimension",
        ),
        (
            MINIMAL.replace("[[sweep]]", "kind = \"trace\"\n[[sweep]]"),
            "`trace` is needed",
        ),
        (
            MINIMAL.replace(
                "scenario = \"partition-small\"",
                "scenario = \"partition-small\"\nreps = \"many\"",
            ),
            "`sweep[0].reps`",
        ),
    ] {
        let m = refusal(&text);
        assert!(m.starts_with("experiments/x.toml: "), "{m}");
        assert!(m.contains(want), "{want:?} in {m}");
        assert!(!m.contains('\n'), "one line: {m}");
    }
    // A type error names its line.
    let m = refusal(&MINIMAL.replace("scenario = \"partition-small\"", "scenario = 3"));
    assert!(
        m.contains("`sweep[0].scenario`") && m.contains("(line 5"),
        "{m}"
    );
}

#[test]
fn a_name_that_is_neither_built_in_nor_a_file_is_refused() {
    let e = experiments(&["table-99".into()])
        .expect_err("refused")
        .to_string();
    assert!(e.contains("table-99") && e.contains("table-5"), "{e}");
    let e = experiments(&["table-5".into(), "table-5".into()])
        .expect_err("twice")
        .to_string();
    assert!(e.contains("given twice"), "{e}");
}

fn row(fields: &[(&str, &str)]) -> Row {
    fields
        .iter()
        .map(|(k, v)| ((*k).to_string(), (*v).to_string()))
        .collect()
}

/// Two strategies x three structures x two team sizes x three replicates; delivered is
/// hand-set so that every ranking below is known.
fn rows() -> Vec<Row> {
    let mut out = Vec::new();
    // (strategy, topology, robots) -> delivered per rep; mean_degree per topology.
    let table: [(&str, &str, &str, [f64; 3]); 12] = [
        ("g", "none", "10", [10.0, 12.0, 14.0]),
        ("g", "ring", "10", [20.0, 20.0, 20.0]),
        ("g", "full", "10", [15.0, 16.0, 17.0]),
        ("g", "none", "20", [30.0, 31.0, 32.0]),
        ("g", "ring", "20", [25.0, 25.0, 25.0]),
        ("g", "full", "20", [40.0, 41.0, 42.0]),
        ("m", "none", "10", [5.0, 5.0, 5.0]),
        ("m", "ring", "10", [6.0, 6.0, 6.0]),
        ("m", "full", "10", [6.0, 6.0, 6.0]),
        ("m", "none", "20", [9.0, 9.0, 9.0]),
        ("m", "ring", "20", [8.0, 8.0, 8.0]),
        ("m", "full", "20", [7.0, 7.0, 7.0]),
    ];
    for (s, t, r, xs) in table {
        let degree = match t {
            "none" => "0",
            "ring" => "2",
            _ => "9",
        };
        for (rep, x) in xs.iter().enumerate() {
            out.push(row(&[
                ("strategy", s),
                ("topology", t),
                ("robots", r),
                ("rep", &rep.to_string()),
                ("delivered", &x.to_string()),
                ("mean_degree", degree),
                ("settling", if rep == 0 { "" } else { "4" }),
            ]));
        }
    }
    out
}

fn spec(toml_table: &str) -> TableSpec {
    let text = format!(
        "title = \"t\"\nmirrors = \"m\"\n[[sweep]]\nscenario = \"partition-small\"\n[[table]]\nname = \"t\"\ntitle = \"T\"\n{toml_table}"
    );
    Experiment::parse("x", "x.toml", &text)
        .expect("parses")
        .tables
        .remove(0)
}

fn orders() -> Orders {
    let mut o = BTreeMap::new();
    o.insert(
        "topology".to_string(),
        vec!["none".to_string(), "ring".to_string(), "full".to_string()],
    );
    o.insert(
        "strategy".to_string(),
        vec!["g".to_string(), "m".to_string()],
    );
    o
}

#[test]
fn a_grid_cell_is_the_mean_and_sd_of_its_rows() {
    let t = spec(
        "layout = \"grid\"\nrows = [\"strategy\", \"robots\"]\ncolumns = [\"topology\"]\nmeasure = \"delivered\"\ndigits = 2",
    );
    let r = lay_out(&t, &rows(), &orders(), None);
    assert_eq!(r.columns, ["none", "ring", "full"]);
    assert_eq!(r.rows.len(), 4);
    assert_eq!(r.rows[0].0, ["g", "10"]);
    // g, none, 10: 10, 12, 14: mean 12, sd 2.
    assert_eq!(r.rows[0].1[0].text, "12.00 (2.00)");
    assert_eq!(r.rows[0].1[0].value, Some(12.0));
    assert_eq!(r.rows[0].1[0].sd, Some(2.0));
    assert_eq!(r.rows[0].1[0].n, 3);
    // Team sizes sort as numbers; strategies in the experiment's order.
    assert_eq!(r.rows[3].0, ["m", "20"]);
    // Mean and 95% t interval: 12 +- 4.303 * 2 / sqrt(3) = 12 +- 4.968.
    let ci = spec(
        "layout = \"grid\"\nrows = [\"strategy\", \"robots\"]\ncolumns = [\"topology\"]\nmeasure = \"delivered\"\ncell = \"mean-ci\"\ndigits = 3",
    );
    let r = lay_out(&ci, &rows(), &orders(), None);
    assert_eq!(r.rows[0].1[0].text, "12.000 [7.032, 16.968]");
    // Present: two of three rows have a settling period, mean 4.
    let p = spec(
        "layout = \"grid\"\nrows = [\"strategy\"]\nmeasure = \"settling\"\ncell = \"present\"\nwhere = { robots = \"10\", topology = \"none\" }",
    );
    let r = lay_out(&p, &rows(), &orders(), None);
    assert_eq!(r.rows[0].1[0].text, "2/3 (4.0)");
    assert_eq!(r.rows.len(), 2, "the filter keeps both strategies");
}

#[test]
fn a_best_cell_lists_the_candidates_by_mean_and_a_tie_goes_to_the_cheaper() {
    let t = spec(
        "layout = \"best\"\nrows = [\"robots\"]\ncolumns = [\"strategy\"]\ncandidates = \"topology\"\nmeasure = \"delivered\"\nbest = 2\ntests = [\"paired\", \"welch\"]",
    );
    let r = lay_out(&t, &rows(), &orders(), None);
    assert_eq!(r.columns, ["g", "m"]);
    let cell = |i: usize, j: usize| r.rows[i].1[j].text.clone();
    // g, 10: ring 20 > full 16 > none 12; paired t of ring - full = (5, 4, 3): mean 4, sd 1,
    // t = 4 sqrt(3) = 6.93, df 2, p = 0.0202.
    assert_eq!(
        cell(0, 0),
        "ring 20.0, full 16.0 (paired p 0.020) (Welch p 0.020)"
    );
    // m, 10: ring and full tie at 6; ring holds fewer links and goes first.
    assert!(
        cell(0, 1).starts_with("ring 6.0, full 6.0"),
        "{}",
        cell(0, 1)
    );
    assert_eq!(r.rows[1].1[0].value, Some(41.0));
}

#[test]
fn places_and_points_count_the_ranks_of_every_contest() {
    // Contests (strategy, robots): g10 ring > full > none; g20 full > none > ring;
    // m10 ring = full (ring cheaper) > none; m20 none > ring > full.
    let t = spec(
        "layout = \"places\"\ncandidates = \"topology\"\nover = [\"strategy\", \"robots\"]\nmeasure = \"delivered\"",
    );
    let r = lay_out(&t, &rows(), &orders(), None);
    assert_eq!(r.columns, ["1st", "2nd", "3rd", "points"]);
    // 3 candidates: points 2/1/0. ring: 1st, 3rd, 1st, 2nd = 2+0+2+1 = 5; full: 2nd, 1st,
    // 2nd, 3rd = 1+2+1+0 = 4; none: 3rd, 2nd, 3rd, 1st = 0+1+0+2 = 3.
    let got: Vec<(String, Vec<String>)> = r
        .rows
        .iter()
        .map(|(l, c)| (l[0].clone(), c.iter().map(|c| c.text.clone()).collect()))
        .collect();
    let want = |n: &str, v: [&str; 4]| (n.to_string(), v.map(String::from).to_vec());
    assert_eq!(
        got,
        vec![
            want("ring", ["2", "1", "1", "5"]),
            want("full", ["1", "2", "1", "4"]),
            want("none", ["1", "1", "2", "3"]),
        ]
    );
    // --points 10,1,0 changes the totals: ring 10+0+10+1 = 21.
    let r = lay_out(&t, &rows(), &orders(), Some(&[10.0, 1.0, 0.0]));
    assert_eq!(r.rows[0].1[3].text, "21");
    // Per strategy, with the links: g: ring 2+0, full 1+2, none 0+1 -> full 3, ring 2, none 1.
    let p = spec(
        "layout = \"points\"\ngroup = \"strategy\"\ncandidates = \"topology\"\nover = [\"robots\"]\nmeasure = \"delivered\"",
    );
    let r = lay_out(&p, &rows(), &orders(), None);
    assert_eq!(r.columns, ["points", "1st", "2nd", "3rd", "links held"]);
    let g: Vec<(String, String, String)> = r
        .rows
        .iter()
        .filter(|(l, _)| l[0] == "g")
        .map(|(l, c)| (l[1].clone(), c[0].text.clone(), c[4].text.clone()))
        .collect();
    assert_eq!(
        g,
        vec![
            // Links held: mean degree x robots / 2, over robots 10 and 20: full 9 x 15 / 2.
            ("full".into(), "3".into(), "67.5".into()),
            ("ring".into(), "2".into(), "15.0".into()),
            ("none".into(), "1".into(), "0.0".into()),
        ]
    );
}

#[test]
fn a_named_candidate_may_come_from_another_strategy() {
    // Within strategy g, candidate "M" is strategy m's ring rows (exempt from the table's
    // strategy filter).
    let t = spec(
        "layout = \"ranked\"\nwhere = { strategy = \"g\" }\nrows = [\"robots\"]\nmeasure = \"delivered\"\n\
         [[table.candidates]]\nlabel = \"F\"\nwhere = { topology = \"full\" }\n\
         [[table.candidates]]\nlabel = \"M\"\nwhere = { strategy = \"m\", topology = \"ring\" }\nacross = [\"strategy\"]\n",
    );
    let r = lay_out(&t, &rows(), &orders(), None);
    assert_eq!(r.rows[0].1[0].text, "1. F 16.0; 2. M 6.0");
    assert_eq!(r.rows[1].1[0].text, "1. F 41.0; 2. M 8.0");
    assert!(r.notes[0].contains("F 2, M 0"), "{}", r.notes[0]);
}

#[test]
fn reference_values_sit_beside_forages_with_their_ratio() {
    let t = spec(
        "layout = \"grid\"\nrows = [\"strategy\", \"robots\"]\ncolumns = [\"topology\"]\nmeasure = \"delivered\"",
    );
    let table = lay_out(&t, &rows(), &orders(), None);
    let r = References::parse(
        "ref.toml",
        r#"
tolerance = 0.1
[[value]]
experiment = "x"
table = "t"
row = "g / 10"
column = "none"
mean = 10.0
sd = 1.5
[[value]]
experiment = "x"
table = "t"
row = "g / 20"
column = "full"
mean = 40.0
tolerance = 0.01
"#,
    )
    .expect("parses");
    let a = compare(&r, "x", &table).expect("compares").expect("lines");
    assert_eq!(a.lines.len(), 2);
    // 12 / 10 = 1.2: outside 10 %. 41 / 40 = 1.025: outside 1 %.
    assert_eq!(a.lines[0].ratio, Some(1.2));
    assert_eq!(a.lines[0].within, Some(false));
    assert_eq!(a.lines[1].ratio, Some(1.025));
    assert_eq!(a.lines[1].within, Some(false));
    let md = super::markdown(&table, Some(&a));
    assert!(
        md.contains("| g / 10 | none | 12.000 | 10.000 (1.500) | 1.200 | no (±10%) |"),
        "{md}"
    );
    // Another table of the same experiment has none.
    let mut other = table.clone();
    other.name = "u".into();
    assert!(compare(&r, "x", &other).expect("compares").is_none());
    // A row or column the table lacks, an unknown key and a bad number are refused, named.
    for (text, want) in [
        (
            "[[value]]\nexperiment = \"x\"\ntable = \"t\"\nrow = \"g / 30\"\ncolumn = \"none\"\nmean = 1.0",
            "`value[0].row`",
        ),
        (
            "[[value]]\nexperiment = \"x\"\ntable = \"t\"\nrow = \"g / 10\"\ncolumn = \"star\"\nmean = 1.0",
            "`value[0].column`",
        ),
    ] {
        let r = References::parse("ref.toml", text).expect("parses");
        let e = compare(&r, "x", &table).expect_err(want).to_string();
        assert!(e.starts_with("ref.toml: ") && e.contains(want), "{e}");
    }
    for (text, want) in [
        (
            "[[value]]\nexperiment = \"x\"\nmean = 1.0\ncolour = 2",
            "unknown field `colour`",
        ),
        ("tolerance = -1", "`tolerance`"),
        (
            "[[value]]\nexperiment = \"x\"\ntable = \"t\"\nrow = \"r\"\ncolumn = \"c\"\nmean = nan",
            "`value[0].mean`",
        ),
    ] {
        let e = References::parse("ref.toml", text)
            .expect_err(want)
            .to_string();
        assert!(e.contains(want), "{want} in {e}");
    }
    // A value naming an experiment that is neither built in nor run is refused.
    let r = References::parse(
        "ref.toml",
        "[[value]]\nexperiment = \"table-99\"\ntable = \"t\"\nrow = \"r\"\ncolumn = \"c\"\nmean = 1.0",
    )
    .expect("parses");
    let e = r.check_names(&[]).expect_err("unknown").to_string();
    assert!(e.contains("table-99"), "{e}");
}

/// Two sweeps of a series experiment that list their grid keys in other orders, or other keys,
/// write each value under its own name (the first row's order labelled the second sweep's
/// values wrongly, and a row with fewer fields failed the whole run after it ran).
#[test]
fn series_rows_are_written_by_name() {
    let row = |fields: &[(&str, &str)]| -> Vec<(String, String)> {
        fields
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    };
    let rows = vec![
        row(&[
            ("sweep", "a"),
            ("robot.speed", "0.01"),
            ("delays.nest", "5"),
        ]),
        row(&[
            ("sweep", "b"),
            ("delays.nest", "7"),
            ("robot.speed", "0.02"),
        ]),
        row(&[("sweep", "c"), ("delays.nest", "9")]),
        row(&[
            ("sweep", "d"),
            ("robot.speed", "0.03"),
            ("delays.nest", "1"),
            ("x", "2"),
        ]),
    ];
    let text = String::from_utf8(super::run::csv_of(&rows).expect("csv")).expect("text");
    assert_eq!(
        text,
        "sweep,robot.speed,delays.nest,x\na,0.01,5,\nb,0.02,7,\nc,,9,\nd,0.03,1,2\n"
    );
}

/// A trace experiment whose robot is not in a team is refused when its episodes are made,
/// before any experiment runs (it was refused in the run, after the experiments before it).
#[test]
fn a_traced_robot_outside_a_team_is_refused_before_anything_runs() {
    let (_, text) = BUILTIN
        .iter()
        .find(|(n, _)| *n == "figure-33")
        .expect("figure-33");
    let e =
        Experiment::parse("t", "t.toml", &text.replace("robot = 0", "robot = 10")).expect("parses");
    let err = super::list(&[e], None).expect_err("refused").to_string();
    assert!(
        err.contains("`trace.robot` = 10: the team of 10 has no such robot; allowed: 0 to 9"),
        "{err}"
    );
}
