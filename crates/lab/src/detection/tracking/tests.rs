//! Tracking measures against hand-made series and traces.

use super::*;
use forage_decision::Task;

fn sample(aimed: f32, high: f32, low: f32) -> DegreeSample {
    DegreeSample {
        realised: aimed,
        aimed,
        aims_high: high,
        aims_low: low,
    }
}

fn row(step: u64, robot: u32, aimed: u32) -> RobotTraceRow {
    let robot = forage_core::RobotId(robot);
    RobotTraceRow {
        step,
        robot,
        pnp: 1.0,
        gamma: Some(0.0),
        detection: None,
        aimed_degree: Some(aimed),
        degree: aimed as usize,
        task: Task::DC,
        t_m: 1.0,
        emitter: robot,
        began: 0,
        completed: true,
        estimates: [0.0; 6],
    }
}

#[test]
fn pieces_changes_and_flips() {
    // 11 robots (n - 1 = 10); a rise at 4,000 of 6,000 steps. Low (2) until 4,500, then
    // high (10) with the whole team from 4,600.
    let schedule = Schedule {
        name: "test".into(),
        pieces: vec![(0, 10), (4000, 1000)],
    };
    let series: Vec<DegreeSample> = (0..6000u64)
        .map(|t| match t {
            0..4500 => sample(2.0, 0.0, 1.0),
            4500..4600 => sample(6.0, 0.4, 0.6),
            _ => sample(10.0, 1.0, 0.0),
        })
        .collect();
    let trace = vec![
        row(10, 0, 2),
        row(4550, 0, 10),
        row(4560, 1, 10),
        row(5000, 0, 2),
    ];
    let mut t = Tracking::default();
    t.add(&series, &trace, 11, &schedule);
    let m = t.piece_means();
    // Piece 0: steps 1,500..4,000, all at 2/10.
    assert!((m[0].0 - 0.2).abs() < 1e-6, "{m:?}");
    // Piece 1: steps 5,500..6,000, all at 10/10.
    assert!((m[1].0 - 1.0).abs() < 1e-6, "{m:?}");
    assert_eq!(t.changes[0].direction, Some(Detection::Up));
    // Half the team aims high first at step 4,600: 600 steps after the change.
    assert_eq!(t.changes[0].half_right, vec![Some(600)]);
    assert_eq!(t.changes[0].median_half_right(), Some(600));
    assert_eq!(t.changes[0].share_within(2500), 1.0);
    assert_eq!(t.changes[0].share_within(500), 0.0);
    // Robot 0: 2 -> 10 -> 2 (two flips); robot 1's first event is no flip.
    assert_eq!(t.flips, 2);
    let rate = 2.0 * 5000.0 / (11.0 * 6000.0);
    assert!((t.flips_per_robot_per_5000() - rate).abs() < 1e-12);
}

#[test]
fn never_aiming_right_is_none() {
    let schedule = Schedule {
        name: "test".into(),
        pieces: vec![(0, 1000), (3000, 10)],
    };
    let series = vec![sample(10.0, 1.0, 0.0); 5000];
    let mut t = Tracking::default();
    t.add(&series, &[], 11, &schedule);
    t.add(&series, &[], 11, &schedule);
    assert_eq!(t.changes[0].direction, Some(Detection::Down));
    assert_eq!(t.changes[0].half_right, vec![None, None]);
    assert_eq!(t.changes[0].median_half_right(), None);
    assert_eq!(t.changes[0].share_within(u64::MAX - 1), 0.0);
}
