//! Social learning through the communication structures (MODEL.md §2.8): who hears whom, what
//! it costs, what it does to the team's estimates; determinism with every topology.

use forage::batch::run_all;
use forage::{EpisodeConfig, EpisodeResult, Scenario, StrategyKind, TopologySpec};

fn config(topology: &str, seed: u64) -> EpisodeConfig {
    let sc = Scenario::load("partition-sweep", &[]).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "reoccurring", seed);
    cfg.robots = 10;
    cfg.steps = Some(4_000);
    cfg.trace_every = Some(100);
    cfg.topology = topology.parse::<TopologySpec>().expect("topology name");
    cfg
}

fn run(topology: &str, seed: u64) -> EpisodeResult {
    forage::Episode::new(config(topology, seed))
        .expect("episode")
        .run()
}

#[test]
fn none_sends_nothing_and_full_hears_everything() {
    let none = run("none", 3);
    assert_eq!(
        (none.summary.messages_sent, none.summary.messages_received),
        (0, 0)
    );
    assert_eq!(
        none.summary.learning_events, none.summary.activity_ends,
        "without links only own experience"
    );
    assert_eq!(none.summary.mean_degree, 0.0);
    let full = run("full", 3);
    let s = &full.summary;
    assert!(
        (s.mean_degree - 9.0).abs() < 1e-9,
        "full: degree n-1, got {}",
        s.mean_degree
    );
    // Every activity end reaches the 9 others, one step later (the last step's are in flight).
    assert!(
        s.messages_sent <= 9 * s.activity_ends && s.messages_sent + 9 * 10 >= 9 * s.activity_ends
    );
    let heard = s.learning_events - s.activity_ends;
    assert_eq!(
        heard, s.messages_received,
        "each received update is one learning event"
    );
    assert!(
        s.learning_events as f64 > 8.0 * s.activity_ends as f64,
        "learning events {} vs own activity ends {}",
        s.learning_events,
        s.activity_ends
    );
    assert!(
        s.estimate_spread * 3.0 < none.summary.estimate_spread,
        "full {} vs none {}",
        s.estimate_spread,
        none.summary.estimate_spread
    );
}

#[test]
fn ring_holds_two_links_and_gama_traces_its_filter() {
    let ring = run("ring", 4);
    assert!((ring.summary.mean_degree - 2.0).abs() < 1e-9);
    let mut cfg = config("gama", 4);
    cfg.robot_trace = Some(vec![0, 3]);
    let gama = forage::Episode::new(cfg).expect("episode").run();
    assert!(!gama.robot_trace.is_empty());
    assert!(
        gama.robot_trace
            .iter()
            .all(|r| [0, 3].contains(&u32::from(r.robot)))
    );
    assert!(
        gama.robot_trace
            .iter()
            .all(|r| r.gamma.is_some() && r.aimed_degree.is_some())
    );
    assert!(gama.robot_trace.windows(2).all(|w| w[0].step <= w[1].step));
    assert!(gama.summary.messages_sent > 0);
}

#[test]
fn every_topology_is_deterministic_and_thread_count_free() {
    for t in [
        "none",
        "ring",
        "regular:3",
        "small-world:0.3",
        "full",
        "gama",
    ] {
        let a = run(t, 9);
        let b = run(t, 9);
        assert_eq!(a.trace_digest, b.trace_digest, "{t}");
        assert_eq!(a.summary.messages_sent, b.summary.messages_sent, "{t}");
        let configs: Vec<EpisodeConfig> = (0..2).map(|s| config(t, 20 + s)).collect();
        let one = run_all(configs.clone(), 1).expect("one thread");
        let two = run_all(configs, 2).expect("two threads");
        for (x, y) in one.iter().zip(&two) {
            assert_eq!(x.trace_digest, y.trace_digest, "{t}");
            assert_eq!(x.counters, y.counters, "{t}");
        }
    }
}

/// With `gama.pnp_from = "completed"` a given-up or abandoned activity, own or heard, does not
/// enter Gama's filter (its gamma stays where the robot's previous event left it and it makes
/// no detection); with the thesis's `estimates` it does.
#[test]
fn a_give_up_does_not_enter_the_filter_when_the_flag_says_so() {
    let gamma_moves_at_give_ups = |pnp_from: &str| {
        let sc = Scenario::load(
            "partition-sweep",
            &[
                format!("gama.pnp_from={pnp_from}"),
                "gama.rule=thesis".into(),
                "decision.give_up.draw=per-look".into(),
            ],
        )
        .expect("scenario");
        let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "constant-long", 5);
        cfg.robots = 10;
        cfg.steps = Some(4_000);
        cfg.topology = TopologySpec::Gama;
        cfg.robot_trace = Some(Vec::new());
        let res = forage::Episode::new(cfg).expect("episode").run();
        let (mut give_ups, mut moved) = (0, 0);
        let mut last = [0.0f64; 10];
        for r in &res.robot_trace {
            let g = r.gamma.expect("gama rows carry gamma");
            if !r.completed {
                give_ups += 1;
                if g != last[r.robot.index()] || r.detection.is_some() {
                    moved += 1;
                }
            }
            last[r.robot.index()] = g;
        }
        assert!(give_ups > 20, "{pnp_from}: {give_ups} give-up events");
        moved
    };
    assert_eq!(gamma_moves_at_give_ups("completed"), 0);
    assert!(gamma_moves_at_give_ups("estimates") > 0);
}
