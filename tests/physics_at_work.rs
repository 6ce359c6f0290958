//! The physics does its work: a crowded team touches, hides elements from one another and
//! queues (at TAMs and at path landmarks); a lone robot does none of it.

use forage::{Episode, EpisodeConfig, Scenario, StrategyKind, Summary};

fn run(robots: u32, steps: u64, strategy: StrategyKind) -> Summary {
    let sc = Scenario::load("partition-sweep", &[]).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, strategy, "constant-long", 5);
    cfg.robots = robots;
    cfg.steps = Some(steps);
    Episode::new(cfg).expect("episode").run().summary
}

#[test]
fn crowd_makes_contacts_blocked_views_and_queues_a_lone_robot_does_not() {
    let crowd = run(30, 15_000, StrategyKind::Always);
    assert!(crowd.contacts > 20, "contacts {}", crowd.contacts);
    assert!(
        crowd.blocked_sightings > 100,
        "blocked sightings {}",
        crowd.blocked_sightings
    );
    assert!(
        crowd.steps_queueing > 1_000,
        "queueing robot-steps {}",
        crowd.steps_queueing
    );
    let lone = run(1, 15_000, StrategyKind::Always);
    assert_eq!(lone.contacts, 0);
    assert_eq!(lone.blocked_sightings, 0);
    // A lone `always` robot waits only at the cache it filled itself (no partner empties it);
    // with nothing to wait for (`never`) a lone robot never queues.
    let lone_never = run(1, 15_000, StrategyKind::Never);
    assert_eq!(
        (
            lone_never.contacts,
            lone_never.blocked_sightings,
            lone_never.steps_queueing
        ),
        (0, 0, 0)
    );
    let sum =
        crowd.steps_searching + crowd.steps_queueing + crowd.steps_in_tam + crowd.steps_on_path;
    assert_eq!(sum, 30 * 15_000, "the time split covers every robot-step");
}

/// `never` at 30 robots takes the path on every trip: its robots queue at the landmarks as
/// well as at the sources and nests, and the two queueing counts make up `steps_queueing`.
#[test]
fn queueing_splits_into_tam_and_landmark_queueing() {
    let s = run(30, 15_000, StrategyKind::Never);
    assert!(
        s.steps_queueing_landmark > 0 && s.steps_queueing_tam > 0,
        "queueing at landmarks {}, at TAMs {}",
        s.steps_queueing_landmark,
        s.steps_queueing_tam
    );
    assert_eq!(
        s.steps_queueing,
        s.steps_queueing_tam + s.steps_queueing_landmark
    );
    assert_eq!(
        s.steps_searching + s.steps_queueing + s.steps_in_tam + s.steps_on_path,
        30 * 15_000
    );
    // No caches under `never`: a lone robot has nobody to queue behind, at a TAM or a landmark.
    let lone = run(1, 15_000, StrategyKind::Never);
    assert_eq!(
        (lone.steps_queueing_tam, lone.steps_queueing_landmark),
        (0, 0)
    );
}
