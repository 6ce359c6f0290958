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
