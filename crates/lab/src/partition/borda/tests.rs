//! Borda points and tie-breaking against hand-made tables.

use super::*;

fn e(c: &str, mean: f64, cost: f64) -> Entry {
    Entry {
        candidate: c.into(),
        mean,
        cost,
    }
}

const ORDER: &[&str] = &["none", "ring", "small-world", "full", "gama"];

#[test]
fn thesis_table_8_worked_example() {
    // Four candidates over five cells: N first everywhere (5 x 3 = 15 points); R, SW and F
    // share the other places so that each ends on 5 points; F is placed last by cost.
    let cell = |r: f64, sw: f64, f: f64| {
        vec![
            e("none", 10.0, 0.0),
            e("ring", r, 2.0),
            e("small-world", sw, 2.0),
            e("full", f, 9.0),
        ]
    };
    // Points of R / SW / F per cell: 2 1 0, 0 2 1, 1 0 2, 2 0 1, 0 2 1: five each.
    let cells = vec![
        cell(9.0, 8.0, 7.0),
        cell(7.0, 9.0, 8.0),
        cell(8.0, 7.0, 9.0),
        cell(9.0, 7.0, 8.0),
        cell(7.0, 9.0, 8.0),
    ];
    let t = borda(&cells, Some(&default_points(4)), ORDER);
    let names: Vec<&str> = t.iter().map(|s| s.candidate.as_str()).collect();
    let pts: Vec<f64> = t.iter().map(|s| s.points).collect();
    assert_eq!(pts, vec![15.0, 5.0, 5.0, 5.0]);
    assert_eq!(names[0], "none");
    assert_eq!(
        names[3], "full",
        "F is the most expensive of the three tied on 5 points"
    );
    assert_eq!(t[0].rank_counts, vec![5, 0, 0, 0]);
    // ring and small-world tie on points and cost: the fixed order puts ring first.
    assert_eq!(&names[1..3], &["ring", "small-world"]);
}

#[test]
fn five_candidates_score_4_3_2_0_0_and_equal_means_go_to_the_cheaper() {
    let cell = vec![
        e("gama", 5.0, 4.5),
        e("full", 5.0, 9.0),
        e("ring", 6.0, 2.0),
        e("none", 1.0, 0.0),
        e("small-world", 2.0, 2.0),
    ];
    let order = rank_cell(&cell, ORDER);
    let names: Vec<&str> = order.iter().map(|&i| cell[i].candidate.as_str()).collect();
    assert_eq!(names, vec!["ring", "gama", "full", "small-world", "none"]);
    let t = borda(&[cell], Some(&default_points(5)), ORDER);
    let pts: Vec<(&str, f64)> = t.iter().map(|s| (s.candidate.as_str(), s.points)).collect();
    assert_eq!(pts[..3], [("ring", 4.0), ("gama", 3.0), ("full", 2.0)]);
    assert_eq!(pts[3].1 + pts[4].1, 0.0);
}

fn row(topology: &str, rep: u64, delivered: f64) -> RankRow {
    RankRow {
        key: SweepKey {
            challenge: "constant-long".into(),
            robots: 4,
            grid: Vec::new(),
            strategy: "m-agu".into(),
            topology: topology.into(),
            rep,
        },
        delivered,
        mean_degree: 0.0,
    }
}

/// The winner's bootstrap share, a candidate missing a replicate included: `none` delivers
/// 10, 0, 0 over replicates 0-2, `ring` 3, 3, 3, `full` only 5, 5 (replicates 1, 2). In a
/// resample drawing replicate 0 c times, none's mean is 10c/3, full's 5 (0 when it draws
/// neither 1 nor 2), ring's 3: none wins exactly when c >= 2, so the share is that of the same
/// resamples counted directly.
#[test]
fn the_bootstrap_share_counts_the_resamples_the_winner_wins() {
    let mut rows = vec![
        row("none", 0, 10.0),
        row("none", 1, 0.0),
        row("none", 2, 0.0),
    ];
    rows.extend((0..3).map(|r| row("ring", r, 3.0)));
    rows.extend([row("full", 1, 5.0), row("full", 2, 5.0)]);
    let order = ["none", "ring", "full"].map(String::from);
    let report = borda_report(&rows, 500, 7, None, &order);
    let (table, share) = &report.overall;
    assert_eq!(
        table[0].candidate, "full",
        "full's mean 5 beats none's 3.33"
    );
    // The winner is full: it wins the resamples with c < 2.
    let want =
        crate::stats::bootstrap_share(3, 500, 7, |idx| idx.iter().filter(|&&i| i == 0).count() < 2);
    assert!((0.6..0.85).contains(&want), "{want}: about 20/27");
    assert_eq!(*share, want);
}

/// A malformed row is refused where a table's parser and the row checks would refuse it, in
/// the same order: a field count anywhere first, then the first row in file order that is
/// bad or repeats an earlier cell.
#[test]
fn rank_rows_refuse_the_first_bad_row_in_file_order() {
    let header = "challenge,robots,strategy,topology,rep,delivered,mean_degree";
    let ok = |t: &str, rep: u64| format!("c,4,m-agu,{t},{rep},5,1");
    let file = |rows: &[String]| format!("{header}\n{}\n", rows.join("\n"));
    let refused = |rows: &[String]| read_rank_rows("e.csv", &file(rows)).expect_err("refused");
    let twin_then_nan = [ok("none", 0), ok("none", 0), "c,4,m-agu,ring,0,x,1".into()];
    let e = refused(&twin_then_nan).to_string();
    assert!(
        e.contains("e.csv:3") && e.contains("a second row of one cell"),
        "{e}"
    );
    let nan_then_twin = [ok("none", 0), "c,4,m-agu,ring,0,x,1".into(), ok("none", 0)];
    let e = refused(&nan_then_twin).to_string();
    assert!(e.contains("e.csv:3") && e.contains("not a number"), "{e}");
    let short_last = [ok("none", 0), ok("none", 0), "c,4".into()];
    let e = refused(&short_last).to_string();
    assert!(e.contains("line 4: 2 fields, the header has 7"), "{e}");
    let rows = read_rank_rows("e.csv", &file(&[ok("none", 0), ok("ring", 0)])).expect("two rows");
    assert_eq!(rows.len(), 2);
    // A torn last row (no line break) is dropped, not refused.
    let torn = format!("{header}\n{}\nc,4,m-a", ok("none", 0));
    assert_eq!(read_rank_rows("e.csv", &torn).expect("torn").len(), 1);
}

/// The resamples' sums without the missing-replicate test (every candidate has every
/// replicate) are those with it, bit for bit, in two cells with fractional links held.
#[test]
fn a_whole_cell_is_resampled_to_the_same_sums_without_the_test() {
    let mut gathered = RankCells::default();
    for (strategy, scale) in [("m-agu", 1.0), ("greedy", 0.7)] {
        for (t, topology) in ["none", "ring", "gama"].iter().enumerate() {
            for rep in 0..9u64 {
                let mut r = row(topology, rep, (rep * 7 % 5 + t as u64) as f64);
                r.key.strategy = strategy.into();
                r.mean_degree = scale * (0.1 + rep as f64 / 3.0 + t as f64 / 7.0);
                gathered.add(r);
            }
        }
    }
    gathered.settle();
    let cells: BTreeMap<&CellKey, &CellData> = gathered.cells.iter().collect();
    let reps: Vec<u64> = (0..9).collect();
    let whole = Dense::new(&cells, &reps);
    assert!(whole.whole);
    let tested = Dense {
        whole: false,
        cells: whole.cells.clone(),
        width: whole.width,
        values: whole.values.clone(),
    };
    for idx in [
        vec![0, 0, 8, 3, 3, 3, 1, 5, 7],
        vec![2; 9],
        vec![8, 7, 6, 5, 4, 3, 2, 1, 0],
    ] {
        let (a, b) = (whole.resampled(&idx), tested.resampled(&idx));
        assert_eq!(a, b, "{idx:?}");
        assert!(
            a.iter().flatten().any(|e| e.cost.fract() != 0.0),
            "fractional costs"
        );
    }
}

/// A cell lacking a candidate (a partial `episodes.csv`, which `borda_of_file` ranks, or a
/// caller's table) drops no rank of the others: each standing counts every cell it was ranked
/// in, and a cell of three structures scores by the points of three (2, 1, 0), one of two by
/// those of two (1, 0).
#[test]
fn a_cell_missing_a_candidate_drops_no_rank() {
    // Team size 4: none and ring only; team size 8: all three.
    let mut rows = vec![row("none", 0, 5.0), row("ring", 0, 4.0)];
    for (t, d) in [("full", 9.0), ("ring", 8.0), ("none", 1.0)] {
        let mut r = row(t, 0, d);
        r.key.robots = 8;
        rows.push(r);
    }
    let order = ["none", "ring", "full"].map(String::from);
    let report = borda_report(&rows, 10, 7, None, &order);
    let table = &report.overall.0;
    let of = |c: &str| table.iter().find(|s| s.candidate == c).expect(c);
    assert_eq!(of("full").rank_counts, [1, 0, 0], "{table:?}");
    assert_eq!(of("ring").rank_counts, [0, 2, 0], "{table:?}");
    assert_eq!(of("none").rank_counts, [1, 0, 1], "{table:?}");
    // none: 1 (first of two) + 0 (third of three); ring: 0 + 1; full: 2.
    let points: Vec<(&str, f64)> = table
        .iter()
        .map(|s| (s.candidate.as_str(), s.points))
        .collect();
    assert_eq!(points, [("full", 2.0), ("none", 1.0), ("ring", 1.0)]);
}

/// The switching reference reads the baselines, which run with no structure: an `always` the
/// sweep also lists with a structure under `constant-short` is not averaged into it.
#[test]
fn the_baseline_mean_reads_the_rows_without_a_structure() {
    let mut cells = RankCells::default();
    for (topology, rep, delivered) in [("none", 0, 10.0), ("none", 1, 20.0), ("ring", 0, 90.0)] {
        let mut r = row(topology, rep, delivered);
        r.key.challenge = "constant-short".into();
        r.key.strategy = "always".into();
        cells.add(r);
    }
    assert_eq!(cells.baseline_mean("always", 4, &[]), Some(15.0));
    assert_eq!(cells.baseline_mean("never", 4, &[]), None);
}

/// A standing's cost is the mean over the cells that hold its candidate: `ring`, in one of
/// two cells with cost 2, holds 2 links on average, not 1 (before, every cell was counted).
#[test]
fn a_cost_is_the_mean_over_the_candidates_own_cells() {
    let e = |candidate: &str, mean: f64, cost: f64| Entry {
        candidate: candidate.into(),
        mean,
        cost,
    };
    let cells = vec![
        vec![
            e("ring", 12.0, 2.0),
            e("full", 13.0, 6.0),
            e("none", 11.0, 0.0),
        ],
        vec![e("full", 13.0, 6.0), e("none", 14.0, 0.0)],
    ];
    let table = borda(&cells, None, &["none", "ring", "full"]);
    let cost = |c: &str| table.iter().find(|s| s.candidate == c).expect(c).cost;
    assert_eq!(cost("ring"), 2.0);
    assert_eq!(cost("full"), 6.0);
    assert_eq!(cost("none"), 0.0);
}
