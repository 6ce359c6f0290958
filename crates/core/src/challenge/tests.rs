//! Unit tests of the challenge schedules.

use super::*;

fn sweep() -> Scenario {
    Scenario::load("partition-sweep", &[]).expect("built-in")
}

#[test]
fn built_in_challenges_follow_model_2_7() {
    let sc = sweep();
    let re = Schedule::from_name("reoccurring", &sc, 15_000).expect("reoccurring");
    assert_eq!(re.pieces, vec![(0, 1000), (5000, 10), (10_000, 1000)]);
    assert_eq!(
        (re.delay_at(4999), re.delay_at(5000), re.delay_at(14_999)),
        (1000, 10, 1000)
    );
    let sls = Schedule::from_name("reoccurring-sls", &sc, 15_000).expect("sls");
    assert_eq!(sls.pieces, vec![(0, 10), (5000, 1000), (10_000, 10)]);
    let up = Schedule::from_name("step-up", &sc, 15_000).expect("step-up");
    assert_eq!(up.pieces, vec![(0, 10), (7500, 1000)]);
    let down = Schedule::from_name("step-down", &sc, 15_000).expect("step-down");
    assert_eq!(down.change_steps(), vec![7500]);
    assert_eq!(down.time_shares(15_000), vec![(1000, 7500), (10, 7500)]);
}

#[test]
fn webots_change_is_at_step_8100_and_file_schedules_work() {
    let small = Scenario::load("partition-small", &[]).expect("built-in");
    let up = Schedule::from_name("step-up", &small, 21_600).expect("step-up");
    assert_eq!(up.pieces, vec![(0, 75), (8100, 1000)]);
    let sc = Scenario::load(
        "partition-sweep",
        &["schedules.pulse=[[0, 10], [100, 500]]".into()],
    )
    .expect("schedule");
    let p = Schedule::from_name("pulse", &sc, 1000).expect("pulse");
    assert_eq!((p.delay_at(99), p.delay_at(100)), (10, 500));
    let err = Schedule::from_name("nope", &sc, 1000).expect_err("unknown");
    let msg = err.to_string();
    assert!(
        msg.contains("constant-short") && msg.contains("pulse"),
        "{msg}"
    );
}
