//! Unit tests of the give-up readings (MODEL.md §2.5): the per-look draw against the survival
//! product of Eq. 18-19, the immediate give-up of m-agu's sign flip, no draw while approaching,
//! and identical traces under both readings for strategies without an Eq. 18-19 P_g.

use super::*;
use crate::model::partition::Partition;
use crate::rng::{stream, stream_rng};
use crate::robot::Mode;
use crate::scenario::Scenario;
use crate::tam::CacheState;
use forage_comms::TopologySpec;
use forage_decision::{CacheSide, Estimates, GiveUpCtx, StrategyKind};

fn scenario(draw: &str) -> Scenario {
    Scenario::load(
        "partition-sweep",
        &[
            format!("decision.give_up.draw={draw}"),
            // No failed searches: only G? can end the cache activity.
            "robot.search_timeout=100000000".into(),
        ],
    )
    .expect("built-in scenario")
}

/// A one-robot episode whose every cache is busy for ever: the robot never sees a free
/// receiver, so it never approaches one.
fn lonely(strategy: StrategyKind, draw: &str) -> Engine<Partition> {
    let mut cfg = EpisodeConfig::new(scenario(draw), strategy, "constant-short", 1);
    cfg.robots = 1;
    cfg.topology = TopologySpec::None;
    let mut ep = Engine::<Partition>::new(cfg).expect("episode");
    for c in &mut ep.tams.caches {
        c.state = CacheState::Receiving {
            robot: crate::RobotId(u32::MAX),
            until: u64::MAX,
        };
    }
    ep
}

// PS, DC, PC, DN, S, H: t_phi1 + t_phi2 = 200, t_Phi = 300.
const FROZEN: [f64; 6] = [50.0, 50.0, 50.0, 50.0, 150.0, 150.0];

/// The cache delay of the tests' control steps.
const CACHE_DELAY: u64 = 10;

/// The context of the robots' control steps at step `t` (cache delay 10), as the episode
/// builds it.
fn step_cx(ep: &mut Engine<Partition>, t: u64) -> StepCx<'_> {
    StepCx {
        arena: &ep.arena,
        strategy: ep.strategy.as_ref(),
        scenario: &ep.cfg.scenario,
        counters: &mut ep.counters,
        events: &mut ep.events,
        t,
        oracle_cache_delay: CACHE_DELAY,
        cos_half_fov: ep.cos_half_fov,
        per_look_give_up: ep.per_look_give_up,
        cycle: crate::robot::Cycle::Partitioned,
    }
}

/// Robot `r`'s control step at step `t` as the engine runs it: its percepts, the
/// controller, the action applied.
fn control(ep: &mut Engine<Partition>, r: &mut Robot, t: u64) {
    let d = &ep.cfg.scenario.delays;
    let delays = TamDelays {
        source: d.source,
        nest: d.nest,
        cache: CACHE_DELAY,
    };
    let action = {
        let percepts = Percepts::new(&ep.world, &ep.arena, &ep.tams, r.id, t, delays);
        let mut cx = StepCx {
            arena: &ep.arena,
            strategy: ep.strategy.as_ref(),
            scenario: &ep.cfg.scenario,
            counters: &mut ep.counters,
            events: &mut ep.events,
            t,
            oracle_cache_delay: CACHE_DELAY,
            cos_half_fov: ep.cos_half_fov,
            per_look_give_up: ep.per_look_give_up,
            cycle: crate::robot::Cycle::Partitioned,
        };
        cx.step(r, &percepts)
    };
    Actuators {
        world: &mut ep.world,
        tams: &mut ep.tams,
        arena: &ep.arena,
        t,
        delays,
    }
    .apply(r.id, &action);
}

/// Runs one dropping activity of robot 0 from step 0 with frozen estimates and give-up stream
/// `seed`; returns the index of the look at which it gave up (looks at t_M = 0, 5, 10, ...),
/// or `None` if it had not given up after `max_steps`, and the robot as it then is. The world
/// is not stepped: the robot stands where it is, and nothing but its own step can end the
/// activity.
fn run_drop(
    ep: &mut Engine<Partition>,
    est: [f64; 6],
    seed: u64,
    max_steps: u64,
) -> (Option<u64>, Robot) {
    let look = u64::from(ep.cfg.scenario.robot.look_interval);
    let mut r = ep.robots[0].clone();
    r.task = Task::DC;
    r.carrying = true;
    r.task_start = 0;
    r.search_start = 0;
    r.mode = Mode::Explore;
    r.est = Estimates { t: est };
    r.give_up_rng = stream_rng(seed, stream::GIVE_UP);
    let per_look = ep.per_look_give_up;
    for t in 0..max_steps {
        control(ep, &mut r, t);
        assert_eq!(r.est.t[0], est[0], "estimates stay frozen");
        if r.task != Task::DC {
            assert_eq!(r.task, Task::S, "a dropping robot gives up for the path");
            assert!(
                !per_look || t.is_multiple_of(look),
                "gave up at step {t}, not at a look"
            );
            return (Some(t / look), r);
        }
    }
    (None, r)
}

fn give_up_look(
    ep: &mut Engine<Partition>,
    est: [f64; 6],
    seed: u64,
    max_steps: u64,
) -> Option<u64> {
    run_drop(ep, est, seed, max_steps).0
}

/// Upper 0.1% point of the chi-square distribution with `df` degrees of freedom
/// (Wilson-Hilferty; z = 3.090232 for the upper 0.001 of the normal).
fn chi2_crit_001(df: f64) -> f64 {
    let h = 2.0 / (9.0 * df);
    df * (1.0 - h + 3.090_232 * h.sqrt()).powi(3)
}

#[test]
fn per_look_give_up_follows_the_survival_product() {
    for strategy in [StrategyKind::MAgu, StrategyKind::M2011] {
        let mut ep = lonely(strategy, "per-look");
        let look = f64::from(ep.cfg.scenario.robot.look_interval);
        let est = Estimates { t: FROZEN };
        let p_at = |j: usize| {
            ep.strategy
                .give_up_probability(&GiveUpCtx {
                    est: &est,
                    side: CacheSide::Dropping,
                    t_m: look * j as f64,
                })
                .expect("an Eq. 18-19 strategy")
        };
        // P(give up at look j) = P_g(t_j) prod_{i<j} (1 - P_g(t_i)).
        let mut expected = Vec::new();
        let mut survive = 1.0;
        while survive > 1e-6 {
            let p = p_at(expected.len());
            expected.push(survive * p);
            survive *= 1.0 - p;
        }
        let trials = 10_000u64;
        let max_steps = (expected.len() as u64 + 1) * look as u64 * 4;
        let mut counts = vec![0u64; expected.len() + 1];
        for seed in 0..trials {
            let j = give_up_look(&mut ep, FROZEN, seed, max_steps).expect("gives up") as usize;
            counts[j.min(expected.len())] += 1;
        }
        // Pool looks from the tail until each bin expects at least 5.
        let (mut chi2, mut bins) = (0.0, 0usize);
        let (mut obs, mut exp) = (0.0, 0.0);
        for j in 0..counts.len() {
            obs += counts[j] as f64;
            exp += expected.get(j).copied().unwrap_or(survive) * trials as f64;
            let rest: f64 = expected.iter().skip(j + 1).sum::<f64>() * trials as f64;
            if exp >= 5.0 && (rest >= 5.0 || j + 1 == counts.len()) {
                chi2 += (obs - exp).powi(2) / exp;
                bins += 1;
                obs = 0.0;
                exp = 0.0;
            }
        }
        if exp > 0.0 {
            chi2 += (obs - exp).powi(2) / exp;
            bins += 1;
        }
        let df = (bins - 1) as f64;
        assert!(bins >= 10, "{strategy}: {bins} bins");
        assert!(
            chi2 < chi2_crit_001(df),
            "{strategy}: chi-square {chi2:.1} on {df} df (critical {:.1}); counts {counts:?}",
            chi2_crit_001(df)
        );
    }
}

#[test]
fn m_agu_past_the_sign_flip_gives_up_at_its_first_look() {
    let mut ep = lonely(StrategyKind::MAgu, "per-look");
    // t_DC = 200 >= (t_Phi + 1) / 2 = 150.5.
    let est = [50.0, 200.0, 50.0, 50.0, 150.0, 150.0];
    for seed in 0..50 {
        assert_eq!(
            give_up_look(&mut ep, est, seed, 100),
            Some(0),
            "seed {seed}"
        );
    }
}

#[test]
fn threshold_reading_does_not_draw_per_look() {
    // The same robot under the threshold reading gives up by its per-activity draw alone: its
    // give-up stream is never touched. Under per-look it is drawn from at every look.
    for (draw, touched) in [("threshold", false), ("per-look", true)] {
        let mut ep = lonely(StrategyKind::MAgu, draw);
        for seed in 0..20 {
            let (j, r) = run_drop(&mut ep, FROZEN, seed, 20_000);
            assert!(j.is_some(), "{draw}: gives up in the end");
            let fresh = stream_rng(seed, stream::GIVE_UP);
            assert_eq!(r.give_up_rng != fresh, touched, "{draw}, seed {seed}");
        }
    }
}

#[test]
fn no_give_up_draw_while_approaching() {
    let mut ep = lonely(StrategyKind::MAgu, "per-look");
    let mut r = ep.robots[0].clone();
    r.task = Task::DC;
    r.task_start = 0;
    // P_g = 1 (past the sign flip): a draw would give up for certain.
    r.est = Estimates {
        t: [50.0, 200.0, 50.0, 50.0, 150.0, 150.0],
    };
    let mut cx = step_cx(&mut ep, 10);
    assert!(cx.per_look_give_up, "the per-look reading is in force");
    let before = r.give_up_rng.clone();
    r.mode = Mode::Approach {
        element: 0,
        last_seen: 10,
    };
    cx.give_up_after_look(&mut r);
    assert_eq!(r.task, Task::DC, "no give-up while approaching");
    assert!(r.give_up_rng == before, "no draw while approaching");
    r.mode = Mode::Queue {
        element: 0,
        since: 5,
    };
    cx.give_up_after_look(&mut r);
    assert_eq!(r.task, Task::S, "a queueing robot draws and gives up");
    assert!(
        r.give_up_rng != before,
        "the draw came from the give-up stream"
    );
}

#[test]
fn strategies_without_eq18_are_identical_under_both_readings() {
    let digest = |strategy: StrategyKind, draw: &str, challenge: &str| {
        let sc = Scenario::load(
            "partition-sweep",
            &[format!("decision.give_up.draw={draw}")],
        )
        .expect("scenario");
        let mut cfg = EpisodeConfig::new(sc, strategy, challenge, 11);
        cfg.robots = 10;
        cfg.steps = Some(3_000);
        cfg.trace_every = Some(50);
        cfg.topology = TopologySpec::Full;
        let res = Episode::new(cfg).expect("episode").run();
        (res.trace_digest, res.counters)
    };
    for strategy in [
        StrategyKind::Always,
        StrategyKind::Never,
        StrategyKind::M2013,
        StrategyKind::Greedy,
    ] {
        for challenge in ["constant-long", "step-down"] {
            let a = digest(strategy, "per-look", challenge);
            let b = digest(strategy, "threshold", challenge);
            assert_eq!(a, b, "{strategy} {challenge}");
        }
    }
    // And the reading is in effect for an Eq. 18-19 strategy.
    assert_ne!(
        digest(StrategyKind::M2011, "per-look", "constant-long"),
        digest(StrategyKind::M2011, "threshold", "constant-long")
    );
}

#[test]
fn a_give_up_teaches_only_as_measured() {
    // MODEL.md §2.3: under "as-measured" a give-up updates t_DC with the time spent (Eq. 14)
    // and is broadcast; under "ignored" it is counted but teaches nothing and is not heard.
    use forage_decision::LearnGiveUps;
    for reading in [LearnGiveUps::AsMeasured, LearnGiveUps::Ignored] {
        let mut ep = lonely(StrategyKind::MAgu, "per-look");
        std::sync::Arc::make_mut(&mut ep.cfg.scenario)
            .decision
            .learn_give_ups = reading;
        let alpha = ep.cfg.scenario.decision.alpha;
        let look = u64::from(ep.cfg.scenario.robot.look_interval);
        let (j, r) = run_drop(&mut ep, FROZEN, 3, 20_000);
        let t_m = (j.expect("gives up in the end") * look) as f64;
        assert!(t_m > 0.0, "the test wants a give-up after some waiting");
        assert_eq!(
            ep.counters.give_ups, 1,
            "{reading:?}: the give-up is counted"
        );
        let gave_up: Vec<_> = ep
            .events
            .iter()
            .filter(|e| e.kind == EndKind::GaveUp)
            .collect();
        match reading {
            LearnGiveUps::AsMeasured => {
                let want = (1.0 - alpha) * FROZEN[1] + alpha * t_m;
                assert!((r.est.t[1] - want).abs() < 1e-9, "{} vs {want}", r.est.t[1]);
                assert_eq!(gave_up.len(), 1, "broadcast once");
                assert_eq!(gave_up[0].t_m, t_m);
                assert_eq!(ep.counters.learning_events, 1);
            }
            LearnGiveUps::Ignored => {
                assert_eq!(r.est.t[1], FROZEN[1], "t_DC untouched");
                assert!(gave_up.is_empty(), "nothing broadcast");
                assert_eq!(ep.counters.learning_events, 0);
            }
        }
    }
}
