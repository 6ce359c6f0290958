//! Unit tests of the calibration table: rows from the scenario file, and a scenario without any.

use super::*;

fn quick() -> CalOptions {
    CalOptions {
        reps: 1,
        jobs: 1,
        seed: 2026,
        scaling_sizes: Vec::new(),
    }
}

#[test]
fn the_rows_are_the_scenario_files_in_order_with_their_targets() {
    let sc = Scenario::load("partition-small", &["steps=300".into()]).expect("scenario");
    let report = calibrate(&sc, &quick()).expect("calibrate");
    let got: Vec<(StrategyKind, &str, u32, Target)> = report
        .rows
        .iter()
        .map(|r| (r.strategy, r.challenge.as_str(), r.robots, r.target))
        .collect();
    let want: Vec<(StrategyKind, &str, u32, Target)> = sc
        .calibration_rows
        .iter()
        .map(|r| {
            (
                r.strategy.expect("a partition row"),
                r.challenge_name(),
                sc.robots,
                r.target,
            )
        })
        .collect();
    assert_eq!(got, want);
    assert_eq!(
        report.rows[0].target,
        Target::Total {
            value: 78.0,
            tolerance: 0.2
        }
    );
    for r in &report.rows {
        assert_eq!(r.pass.is_none(), r.target == Target::Record, "{r:?}");
    }
    // always and never under constant-short are there: the references and Eq. 20 follow.
    assert_eq!(report.references.len(), 2);
    assert_eq!(report.eq20.len(), 2);
}

#[test]
fn a_scenario_without_rows_is_refused_naming_the_key() {
    let sc = Scenario::from_toml("x.toml", "name = \"x\"\nsteps = 10\nrobots = 2\n", &[])
        .expect("scenario");
    let e = calibrate(&sc, &quick()).expect_err("no rows");
    assert!(
        e.to_string()
            .starts_with("x.toml: `calibration_rows` is missing"),
        "{e}"
    );
}

#[test]
fn targets_pass_inside_their_bounds_only() {
    let per_robot = Target::PerRobot {
        value: 10.0,
        tolerance: 0.2,
    };
    assert_eq!(per_robot.pass(0.0, 12.0), Some(true));
    assert_eq!(per_robot.pass(0.0, 12.1), Some(false));
    let total = Target::Total {
        value: 50.0,
        tolerance: 0.1,
    };
    assert_eq!(total.pass(45.0, 0.0), Some(true));
    assert_eq!(total.pass(44.9, 0.0), Some(false));
    let range = Target::PerRobotRange { lo: 7.6, hi: 10.6 };
    assert_eq!(range.pass(0.0, 7.6), Some(true));
    assert_eq!(range.pass(0.0, 10.7), Some(false));
    assert_eq!(Target::Record.pass(1.0, 1.0), None);
}

/// Hand-made replicate curves for three rooms at 20, 40 and 80 % up to 3 robots: two
/// replicates per team size whose second periods (the first is dropped) are `a` and `b`, so
/// f = (a + b) / 2 and SE = |a - b| / 2.
fn hand_curves() -> crate::allocation::Curves {
    use crate::allocation::{CurveKey, PeriodCounts, curves};
    let mut counts = PeriodCounts::new();
    for (rate, pairs) in [
        (20, [(2, 4), (3, 5), (4, 4)]),    // f 3, 4, 4; SE 1, 1, 0
        (40, [(4, 6), (8, 8), (9, 11)]),   // f 5, 8, 10; SE 1, 0, 1
        (80, [(5, 5), (9, 11), (14, 14)]), // f 5, 10, 14; SE 0, 1, 0
    ] {
        for (r, (a, b)) in (1..).zip(pairs) {
            counts.add(CurveKey::Rate(rate), r, vec![9, a]);
            counts.add(CurveKey::Rate(rate), r, vec![9, b]);
        }
    }
    curves(&counts, 2).expect("curves")
}

fn optimum_row(thesis: [u32; 3], max_near: u32) -> forage_core::scenario::CalibrationRow {
    forage_core::scenario::CalibrationRow {
        strategy: None,
        challenge: None,
        robots: Some(3),
        topology: TopologySpec::None,
        rates: Some(vec![20, 40, 80]),
        start: Some(vec![1, 1, 1]),
        target: Target::Optimum {
            thesis,
            distance: Some(1.5),
            max_near: Some(max_near),
        },
    }
}

/// The optimum's SE and its within-one-SE set from hand-made replicate curves: the best of 3
/// robots is 0-1-2 (5 + 10 = 15), its SE sqrt(SE_40(1)² + SE_80(2)²) = sqrt(2); within one SE
/// (total >= 15 - 1.414) only 0-0-3 (14) joins it; the distance to a thesis of 0-0-3 is
/// sqrt(2), the cap 25 (0.2 + 0.4 + 0.8) = 35, the start 1-1-1 totals 3 + 5 + 5 = 13.
#[test]
fn an_allocation_row_is_scored_on_its_curves_with_the_se_of_the_best_total() {
    let mut sc = Scenario::load("allocation-small", &[]).expect("scenario");
    sc.calibration_rows = vec![optimum_row([0, 0, 3], 2), optimum_row([0, 0, 3], 1)];
    let rows = optima::score_rows(&sc, &hand_curves()).expect("rows");
    let row = &rows[0];
    assert_eq!(row.optimum.best.distribution, vec![0, 1, 2]);
    assert!((row.optimum.best.total - 15.0).abs() < 1e-12);
    assert!(
        (row.optimum.se - 2f64.sqrt()).abs() < 1e-12,
        "{}",
        row.optimum.se
    );
    let near: Vec<(Vec<u32>, f64)> = row
        .optimum
        .near
        .iter()
        .map(|s| (s.distribution.clone(), s.total))
        .collect();
    assert_eq!(near, vec![(vec![0, 1, 2], 15.0), (vec![0, 0, 3], 14.0)]);
    assert!((row.distance - 2f64.sqrt()).abs() < 1e-12);
    assert!((row.cap - 35.0).abs() < 1e-12);
    assert_eq!(row.start, Some((vec![1, 1, 1], 13.0)));
    assert!((row.thesis_total - 14.0).abs() < 1e-12);
    assert_eq!(row.pass, Some(true));
    // The same optimum against at most one distribution within one SE: off target.
    assert_eq!(rows[1].pass, Some(false));
    // Reported only: no verdict.
    sc.calibration_rows[0].target = Target::Optimum {
        thesis: [0, 0, 3],
        distance: None,
        max_near: None,
    };
    let rows = optima::score_rows(&sc, &hand_curves()).expect("rows");
    assert_eq!(rows[0].pass, None);
}

#[test]
fn within_one_se_sets_overlap_when_they_share_a_distribution() {
    let mut sc = Scenario::load("allocation-small", &[]).expect("scenario");
    sc.calibration_rows = vec![optimum_row([0, 0, 3], 2)];
    let a = optima::score_rows(&sc, &hand_curves()).expect("rows");
    let mut b = a[0].optimum.clone();
    assert!(optima::near_sets_overlap(&a[0].optimum, &b));
    b.near.retain(|s| s.distribution == vec![0, 0, 3]);
    assert!(optima::near_sets_overlap(&a[0].optimum, &b));
    b.near[0].distribution = vec![3, 0, 0];
    assert!(!optima::near_sets_overlap(&a[0].optimum, &b));
}

/// The switching references weigh the pieces the episode holds: a change after the end never
/// comes, so step-up is `always` throughout and step-down `never` (before, the weights were
/// 2 and -1 here, and a reference could be negative).
#[test]
fn a_change_after_the_end_gives_the_references_of_one_piece() {
    let set = ["steps=1500".into(), "delays.change_step=3000".into()];
    let sc = Scenario::load("partition-small", &set).expect("scenario");
    let report = calibrate(&sc, &quick()).expect("calibrate");
    let mean = |s: StrategyKind| {
        report
            .rows
            .iter()
            .find(|r| r.strategy == s && r.challenge == "constant-short")
            .expect("a baseline row")
            .mean
    };
    let (always, never) = (mean(StrategyKind::Always), mean(StrategyKind::Never));
    assert_ne!(always, never, "a test that tells the pieces apart");
    assert_eq!(report.references[0].1, always);
    assert_eq!(report.references[1].1, never);
}
