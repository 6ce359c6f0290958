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
    let t = borda(&cells, &default_points(4), ORDER);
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
    let t = borda(&[cell], &default_points(5), ORDER);
    let pts: Vec<(&str, f64)> = t.iter().map(|s| (s.candidate.as_str(), s.points)).collect();
    assert_eq!(pts[..3], [("ring", 4.0), ("gama", 3.0), ("full", 2.0)]);
    assert_eq!(pts[3].1 + pts[4].1, 0.0);
}
