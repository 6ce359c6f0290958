//! Determinism: the same scenario and seed give the same state trace (every robot's position
//! and activity every 100 steps, and the event counts), bit for bit, with 1 or 2 threads.

use forage::batch::run_all;
use forage::{Episode, EpisodeConfig, Scenario, StrategyKind};

fn config(strategy: StrategyKind, challenge: &str, seed: u64) -> EpisodeConfig {
    let sc = Scenario::load("partition-sweep", &[]).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, strategy, challenge, seed);
    cfg.robots = 10;
    cfg.steps = Some(3_000);
    cfg.trace_every = Some(100);
    cfg
}

/// The digest of `m-agu`, `reoccurring`, seed 7, 10 robots, 3,000 steps. Changing the model
/// changes it: update it deliberately, with the reason in the commit.
const GOLDEN: u64 = 3_061_685_619_904_188_543;

#[test]
fn same_seed_same_trace_and_the_golden_digest() {
    let a = Episode::new(config(StrategyKind::MAgu, "reoccurring", 7))
        .expect("episode")
        .run();
    let b = Episode::new(config(StrategyKind::MAgu, "reoccurring", 7))
        .expect("episode")
        .run();
    assert_eq!(a.trace_digest, b.trace_digest);
    assert_eq!(a.counters, b.counters);
    let c = Episode::new(config(StrategyKind::MAgu, "reoccurring", 8))
        .expect("episode")
        .run();
    assert_ne!(
        a.trace_digest, c.trace_digest,
        "another seed gives another trace"
    );
    assert_eq!(a.trace_digest, Some(GOLDEN), "golden digest");
}

#[test]
fn thread_count_does_not_change_results() {
    let configs: Vec<EpisodeConfig> = (0..4)
        .map(|s| {
            config(
                if s % 2 == 0 {
                    StrategyKind::Greedy
                } else {
                    StrategyKind::MAgu
                },
                "step-down",
                100 + s,
            )
        })
        .collect();
    let one = run_all(configs.clone(), 1).expect("one thread");
    let two = run_all(configs, 2).expect("two threads");
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.trace_digest, y.trace_digest);
        assert_eq!(x.counters, y.counters);
    }
}
