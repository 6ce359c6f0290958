//! Determinism: the same scenario and seed give the same state trace (every robot's position
//! and activity every 100 steps, and the event counts), bit for bit, with 1 or 2 threads.
//!
//! Each golden configuration sets every behaviour key explicitly, so a new default never
//! changes a pinned digest; a new default gets a golden of its own.

use forage::batch::run_all;
use forage::{Episode, EpisodeConfig, Scenario, StrategyKind, TopologySpec};

/// Behaviour keys every golden configuration sets: the physics modes and the Gama rule of the
/// thesis (a configuration's own keys come after these and override them).
const COMMON: &[&str] = &[
    "physics.mode=solver",
    "physics.tam_robots=parked",
    "physics.path_robots=parked",
    "physics.contacts=rapier",
    "physics.queries=rapier",
    "sensing.robots_block=true",
    "gama.rule=thesis",
    "gama.pnp_from=estimates",
    "gama.feed=all",
    "gama.min_dwell=0",
    "gama.margin=0.2",
    "decision.learn_give_ups=as-measured",
];

/// The behaviour keys of the first golden configuration (the model as it stood when the
/// digest was taken).
const PINNED_2025: &[&str] = &[
    "decision.give_up.draw=threshold",
    "arena.entrance_layout=bottom",
];

/// The behaviour keys of the per-look give-up reading (MODEL.md §2.5 revised).
const PINNED_PER_LOOK: &[&str] = &[
    "decision.give_up.draw=per-look",
    "arena.entrance_layout=bottom",
];

/// The behaviour keys of the spread path entrances (alternating bottom and top wall).
const PINNED_SPREAD: &[&str] = &[
    "decision.give_up.draw=per-look",
    "arena.entrance_layout=spread",
];

/// The behaviour keys of Gama's banded rule on completed activities (the default since the
/// tracking issue), with the per-look give-up and the spread entrances.
const PINNED_GAMA_BANDED: &[&str] = &[
    "decision.give_up.draw=per-look",
    "arena.entrance_layout=spread",
    "gama.rule=banded",
    "gama.pnp_from=completed",
    "gama.feed=all",
    "gama.min_dwell=5",
    "gama.margin=0.4",
];

fn config(keys: &[&str], strategy: StrategyKind, challenge: &str, seed: u64) -> EpisodeConfig {
    config_of(keys, strategy, challenge, seed, 10)
}

fn config_of(
    keys: &[&str],
    strategy: StrategyKind,
    challenge: &str,
    seed: u64,
    robots: u32,
) -> EpisodeConfig {
    let sets: Vec<String> = COMMON.iter().chain(keys).map(|s| s.to_string()).collect();
    let sc = Scenario::load("partition-sweep", &sets).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, strategy, challenge, seed);
    cfg.robots = robots;
    cfg.steps = Some(3_000);
    cfg.trace_every = Some(100);
    cfg
}

fn digest(keys: &[&str], strategy: StrategyKind, challenge: &str, seed: u64) -> Option<u64> {
    Episode::new(config(keys, strategy, challenge, seed))
        .expect("episode")
        .run()
        .trace_digest
}

/// The digest of `m-agu`, `reoccurring`, seed 7, 10 robots, 3,000 steps, threshold give-up.
/// Changing the model changes it: update it deliberately, with the reason in the commit.
const GOLDEN: u64 = 3_061_685_619_904_188_543;

/// The same episode under the per-look give-up reading.
const GOLDEN_PER_LOOK: u64 = 6_455_315_381_912_344_783;

#[test]
fn same_seed_same_trace_and_the_golden_digest() {
    let a = Episode::new(config(PINNED_2025, StrategyKind::MAgu, "reoccurring", 7))
        .expect("episode")
        .run();
    let b = Episode::new(config(PINNED_2025, StrategyKind::MAgu, "reoccurring", 7))
        .expect("episode")
        .run();
    assert_eq!(a.trace_digest, b.trace_digest);
    assert_eq!(a.counters, b.counters);
    let c = digest(PINNED_2025, StrategyKind::MAgu, "reoccurring", 8);
    assert_ne!(a.trace_digest, c, "another seed gives another trace");
    assert_eq!(a.trace_digest, Some(GOLDEN), "golden digest");
}

#[test]
fn the_per_look_golden_digest() {
    let d = digest(PINNED_PER_LOOK, StrategyKind::MAgu, "reoccurring", 7);
    assert_eq!(d, Some(GOLDEN_PER_LOOK), "per-look golden digest");
    assert_ne!(d, Some(GOLDEN), "the reading is in effect");
}

/// `never`, `constant-short`, seed 7, 30 robots (three entrances per region, two on the
/// bottom wall and one on the top), 3,000 steps, spread entrances, per-look give-up.
const GOLDEN_SPREAD_30: u64 = 14_244_504_767_434_618_442;

#[test]
fn the_spread_entrances_golden_digest_at_30_robots() {
    let run = |keys: &[&str]| {
        Episode::new(config_of(
            keys,
            StrategyKind::Never,
            "constant-short",
            7,
            30,
        ))
        .expect("episode")
        .run()
        .trace_digest
    };
    let d = run(PINNED_SPREAD);
    assert_eq!(d, Some(GOLDEN_SPREAD_30), "spread golden digest");
    let bottom = run(&[
        "decision.give_up.draw=per-look",
        "arena.entrance_layout=bottom",
    ]);
    assert_ne!(d, bottom, "the layout is in effect at 30 robots");
}

/// `m-agu`, `reoccurring`, seed 7, 20 robots, `gama`, 9,000 steps, with the banded rule.
const GOLDEN_GAMA_BANDED_20: u64 = 12_760_778_813_178_732_978;

#[test]
fn the_gama_banded_golden_digest_at_20_robots() {
    let run = |keys: &[&str]| {
        let mut cfg = config_of(keys, StrategyKind::MAgu, "reoccurring", 7, 20);
        cfg.topology = TopologySpec::Gama;
        cfg.steps = Some(9_000);
        Episode::new(cfg).expect("episode").run().trace_digest
    };
    let d = run(PINNED_GAMA_BANDED);
    assert_eq!(d, Some(GOLDEN_GAMA_BANDED_20), "gama banded golden digest");
    assert_ne!(d, run(PINNED_SPREAD), "the rule is in effect");
    let no_dwell: Vec<&str> = PINNED_GAMA_BANDED
        .iter()
        .copied()
        .chain(["gama.min_dwell=0"])
        .collect();
    assert_ne!(d, run(&no_dwell), "the dwell is in effect");
}

/// The physics defaults since the speed issue: forage's disc solver and the grid queries, in
/// place of the reference modes `COMMON` pins (its keys come after and override them).
const PINNED_DISCS: &[&str] = &[
    "physics.contacts=discs",
    "physics.queries=grid",
    "sensing.robots_block=true",
];

/// The banded-Gama configuration (20 robots, 9,000 steps, seed 7) under the disc solver and
/// the grid queries.
const GOLDEN_DISCS_GAMA_20: u64 = 11_905_339_635_382_173_471;

/// `allocation-small` under `move` (seed 7, 4,000 steps) with the disc solver and the grid
/// queries.
const GOLDEN_DISCS_ALLOCATION_MOVE: u64 = 677_674_708_854_291_412;

#[test]
fn the_disc_solver_golden_digests_with_1_and_2_threads() {
    let keys: Vec<&str> = PINNED_GAMA_BANDED
        .iter()
        .chain(PINNED_DISCS)
        .copied()
        .collect();
    let mut cfg = config_of(&keys, StrategyKind::MAgu, "reoccurring", 7, 20);
    cfg.topology = TopologySpec::Gama;
    cfg.steps = Some(9_000);
    let mut rooms = allocation_config(7);
    let sets: Vec<String> = PINNED_ALLOCATION
        .iter()
        .chain(PINNED_DISCS)
        .map(|s| s.to_string())
        .collect();
    rooms.scenario = Scenario::load("allocation-small", &sets)
        .expect("built-in scenario")
        .into();
    let configs = vec![cfg.clone(), rooms.clone(), cfg, rooms];
    let one = run_all(configs.clone(), 1).expect("one thread");
    let two = run_all(configs, 2).expect("two threads");
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.trace_digest, y.trace_digest);
        assert_eq!(x.counters, y.counters);
    }
    assert_ne!(
        one[0].trace_digest,
        Some(GOLDEN_GAMA_BANDED_20),
        "the solver is in effect"
    );
    assert_eq!(
        one[0].trace_digest,
        Some(GOLDEN_DISCS_GAMA_20),
        "disc solver golden digest"
    );
    assert_ne!(
        one[1].trace_digest,
        Some(GOLDEN_ALLOCATION_MOVE),
        "in effect in the rooms"
    );
    assert_eq!(
        one[1].trace_digest,
        Some(GOLDEN_DISCS_ALLOCATION_MOVE),
        "disc solver allocation golden digest"
    );
}

#[test]
fn thread_count_does_not_change_results() {
    let configs: Vec<EpisodeConfig> = (0..4)
        .map(|s| {
            config(
                &[],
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

/// The behaviour keys of the task-allocation world (MODEL.md §3): physics modes, the doors
/// and hallways, production and periods, and the world's geometry, robot and delays as they
/// stood before the world's calibration.
const PINNED_ALLOCATION: &[&str] = &[
    "physics.mode=solver",
    "physics.tam_robots=parked",
    "physics.contacts=rapier",
    "physics.queries=rapier",
    "sensing.robots_block=true",
    "allocation.door_open_steps=30",
    "allocation.hallway_timeout=600",
    "allocation.production_interval=200",
    "allocation.period=1000",
    "allocation.move_every=1",
    "allocation.move_count=1",
    // The world before its calibration (1.5 m rooms, partition-small's robot).
    "allocation.room_side=1.5",
    "allocation.tam_margin=0",
    "allocation.hallway_length=0.5",
    "allocation.hallway_width=0.3",
    "allocation.switch_offset=0.25",
    "allocation.door_search.wrong_clue=false",
    "allocation.door_search.learning=set-off",
    "robot.speed=0.0075",
    "robot.look_interval=5",
    "robot.vision_range=0.4",
    "delays.source=25",
    "delays.nest=25",
];

/// `allocation-small` under the `move` test strategy, seed 7, 4,000 steps.
const GOLDEN_ALLOCATION_MOVE: u64 = 9_917_710_126_797_879_022;

fn allocation_config(seed: u64) -> EpisodeConfig {
    let sets: Vec<String> = PINNED_ALLOCATION.iter().map(|s| s.to_string()).collect();
    let sc = Scenario::load("allocation-small", &sets).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, forage::AllocationKind::Move, "constant-short", seed);
    cfg.steps = Some(4_000);
    cfg.trace_every = Some(100);
    cfg
}

#[test]
fn the_allocation_golden_digest_with_1_and_2_threads() {
    let configs: Vec<EpisodeConfig> = (0..4).map(|s| allocation_config(7 + s)).collect();
    let one = run_all(configs.clone(), 1).expect("one thread");
    let two = run_all(configs, 2).expect("two threads");
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.trace_digest, y.trace_digest);
        assert_eq!(x.counters, y.counters);
        assert_eq!(x.allocation(), y.allocation());
    }
    assert_ne!(one[0].trace_digest, one[1].trace_digest, "seeds differ");
    let travels = one[0].allocation().map_or(0, |a| a.travels);
    assert!(travels > 0, "the move strategy moved robots");
    assert_eq!(
        one[0].trace_digest,
        Some(GOLDEN_ALLOCATION_MOVE),
        "allocation golden digest"
    );
}

/// The learning strategies' keys (MODEL.md §3.3-3.4), pinned beside the world's.
const PINNED_ALLOCATION_LEARNING: &[&str] = &[
    "allocation.decision.lambda=0.6",
    "allocation.decision.alpha=0.6",
    "allocation.decision.phi=1.0",
    "allocation.decision.phi_l=1.0",
    "allocation.decision.relay_hops=3",
    "allocation.decision.d.rule=thesis",
    "allocation.decision.d.pending=ignored",
    "allocation.decision.estimator=learned",
    "allocation.decision.curve_shape=measured",
    "allocation.decision.give_up.k=-0.6",
    "allocation.decision.give_up.m=5.0",
    "allocation.decision.give_up.o=-5.0",
    "allocation.decision.give_up.draw=per-look",
    "allocation.decision.d.min_one=true",
    "allocation.decision.p.thresholds=properties",
    "allocation.decision.d.gain_phi=1.0",
];

/// One golden digest per learning strategy family: `allocation-small`, `regular:3`, seed 7,
/// 4,000 steps.
const GOLDEN_ALLOCATION_LEARNING: [(&str, u64); 4] = [
    ("d", 1_262_828_872_749_492_552),
    ("ss", 15_226_640_843_472_444_192),
    ("ss-tam", 11_524_032_214_038_624_744),
    ("p", 4_132_496_662_940_472_920),
];

#[test]
fn the_allocation_strategies_golden_digests() {
    for (name, golden) in GOLDEN_ALLOCATION_LEARNING {
        let sets: Vec<String> = PINNED_ALLOCATION
            .iter()
            .chain(PINNED_ALLOCATION_LEARNING)
            .map(|s| s.to_string())
            .collect();
        assert_strategy_golden(&sets, name, golden);
    }
}

/// `allocation-small` with `sets` under strategy `name`, `regular:3`, seed 7, 4,000 steps:
/// the same digest and outcome with 1 and 2 threads, and the digest `golden`.
/// The reference curves are filled from the built-in ones where the keys read them
/// (`estimator = "curve"`, phi or phi_l at `"range-max"`), as `forage-cli` does.
fn assert_strategy_golden(sets: &[String], name: &str, golden: u64) -> forage::EpisodeResult {
    let mut sc = Scenario::load("allocation-small", sets).expect("built-in scenario");
    let curves = forage::lab_allocation::reference_curves().expect("built-in curves");
    forage::lab_allocation::apply_reference(&mut sc, &curves).expect("reference curves");
    let spec: forage::StrategySpec = name.parse().expect("strategy");
    let mut cfg = EpisodeConfig::new(sc, spec, "constant-short", 7);
    cfg.steps = Some(4_000);
    cfg.trace_every = Some(100);
    cfg.topology = "regular:3".parse().expect("topology");
    let one = run_all(vec![cfg.clone(), cfg.clone()], 1).expect("one thread");
    let two = run_all(vec![cfg.clone(), cfg], 2).expect("two threads");
    assert_eq!(one[0].trace_digest, two[1].trace_digest, "{name}");
    assert_eq!(one[0].allocation(), two[0].allocation(), "{name}");
    assert_eq!(one[0].trace_digest, Some(golden), "{name} golden digest");
    one.into_iter().next().expect("an episode")
}

/// D under the defaults since the gain-rule work: orders in flight counted
/// (`allocation.decision.d.pending = "counted"`), the disc solver and the grid queries;
/// `allocation-small`, `regular:3`, seed 7, 4,000 steps as the learning goldens.
const GOLDEN_D_PENDING_COUNTED: u64 = 10_339_028_740_705_680_680;

/// D on `allocation-small` with the pinned keys and `d.pending` as given.
fn d_config(pending: &str) -> EpisodeConfig {
    let sets: Vec<String> = PINNED_ALLOCATION
        .iter()
        .chain(PINNED_DISCS)
        .chain(PINNED_ALLOCATION_LEARNING)
        .filter(|s| !s.starts_with("allocation.decision.d.pending="))
        .map(|s| s.to_string())
        .chain([format!("allocation.decision.d.pending={pending}")])
        .collect();
    let sc = Scenario::load("allocation-small", &sets).expect("built-in scenario");
    let spec: forage::StrategySpec = "d".parse().expect("strategy");
    let mut cfg = EpisodeConfig::new(sc, spec, "constant-short", 7);
    cfg.steps = Some(4_000);
    cfg.trace_every = Some(100);
    cfg.topology = "regular:3".parse().expect("topology");
    cfg
}

#[test]
fn the_d_orders_in_flight_golden_digest() {
    let cfg = d_config("counted");
    let one = run_all(vec![cfg.clone(), d_config("ignored")], 1).expect("one thread");
    let two = run_all(vec![d_config("ignored"), cfg], 2).expect("two threads");
    assert_eq!(one[0].trace_digest, two[1].trace_digest);
    assert_eq!(one[0].allocation(), two[1].allocation());
    assert_ne!(
        one[0].trace_digest, one[1].trace_digest,
        "the key is in effect"
    );
    assert_eq!(
        one[0].trace_digest,
        Some(GOLDEN_D_PENDING_COUNTED),
        "D orders-in-flight golden digest"
    );
}

/// The calibrated task-allocation world (issue 24, docs/notes/allocation-calibration.md):
/// 1.0 m rooms, the TAMs clear of the wall ends, the calibrated speed and delays, the door
/// search's wrong-clue rule; the physics defaults (disc solver, grid queries).
const PINNED_CALIBRATED: &[&str] = &[
    "physics.mode=solver",
    "physics.tam_robots=parked",
    "physics.contacts=discs",
    "physics.queries=grid",
    "sensing.robots_block=true",
    "allocation.door_open_steps=30",
    "allocation.hallway_timeout=600",
    "allocation.production_interval=200",
    "allocation.period=1000",
    "allocation.move_every=1",
    "allocation.move_count=1",
    "allocation.room_side=1.0",
    "allocation.tam_margin=0.1",
    "allocation.hallway_length=0.35",
    "allocation.hallway_width=0.2",
    "allocation.switch_offset=0.25",
    "allocation.door_search.wrong_clue=true",
    "allocation.door_search.learning=set-off",
    "robot.speed=0.02",
    "robot.look_interval=5",
    "robot.vision_range=0.4",
    "delays.source=300",
    "delays.nest=300",
    // The learning keys are PINNED_ALLOCATION_LEARNING's but for D's orders in flight.
    "allocation.decision.d.pending=counted",
];

/// The calibrated world's keys: PINNED_ALLOCATION_LEARNING, then PINNED_CALIBRATED in place of
/// any key it sets.
fn calibrated_keys() -> Vec<String> {
    with_keys(PINNED_ALLOCATION_LEARNING, PINNED_CALIBRATED)
}

/// `base`, then `own` in place of any key of `base` it sets.
fn with_keys(base: &[impl AsRef<str>], own: &[&str]) -> Vec<String> {
    let key = |s: &str| s.split('=').next().unwrap_or_default().to_string();
    let replaced: Vec<String> = own.iter().map(|s| key(s)).collect();
    base.iter()
        .map(AsRef::as_ref)
        .filter(|s| !replaced.contains(&key(s)))
        .chain(own.iter().copied())
        .map(str::to_string)
        .collect()
}

/// `allocation-small` on the calibrated world, `regular:3`, seed 7, 4,000 steps: `move` and D.
const GOLDEN_CALIBRATED: [(&str, u64); 2] = [
    ("move", 16_385_863_319_562_843_995),
    ("d", 7_200_014_364_731_116_050),
];

/// D on the calibrated world with Eq. 9 as read (`d.min_one = false`, issue 25).
const GOLDEN_CALIBRATED_D_EQ9: u64 = 11_369_486_708_083_728_292;

#[test]
fn the_calibrated_allocation_world_golden_digests() {
    let sets = calibrated_keys();
    for (name, golden) in GOLDEN_CALIBRATED {
        assert_strategy_golden(&sets, name, golden);
    }
    let eq9: Vec<String> = sets
        .iter()
        .filter(|s| !s.starts_with("allocation.decision.d.min_one="))
        .cloned()
        .chain(["allocation.decision.d.min_one=false".to_string()])
        .collect();
    assert_strategy_golden(&eq9, "d", GOLDEN_CALIBRATED_D_EQ9);
}

/// The defaults of issue 25 (MODEL.md §3.4 revised) on the calibrated world: Eq. 9 as read
/// (`d.min_one = false`), phi and phi_l at the top of their range, 1/a off the built-in
/// reference curves (2.609; a recalibration of those curves changes these digests, as it
/// changes the defaults), the gain rule's phi 1, the per-look draw of Eq. 13, P's thresholds
/// by their properties.
const PINNED_ISSUE_25: &[&str] = &[
    "allocation.decision.d.min_one=false",
    "allocation.decision.phi=range-max",
    "allocation.decision.phi_l=range-max",
    "allocation.decision.d.gain_phi=1.0",
    "allocation.decision.give_up.draw=per-look",
    "allocation.decision.p.thresholds=properties",
];

/// One golden digest per learning strategy family under [`PINNED_ISSUE_25`]:
/// `allocation-small`, `regular:3`, seed 7, 4,000 steps. D's is GOLDEN_CALIBRATED_D_EQ9's
/// (phi 1): in these four periods the two phis give the same orders (the test checks that D
/// read 2.609); SS and SS-TAM read phi_l 2.609 in place of 1.
const GOLDEN_ISSUE_25: [(&str, u64); 4] = [
    ("d", 11_369_486_708_083_728_292),
    ("ss", 8_132_075_695_126_067_473),
    ("ss-tam", 6_134_111_325_954_449_626),
    ("p", 2_534_830_365_729_781_228),
];

/// The calibrated world's keys with `own` in place of any key they set.
fn calibrated_keys_with(own: &[&str]) -> Vec<String> {
    with_keys(&calibrated_keys(), own)
}

#[test]
fn the_allocation_strategies_golden_digests_under_eq_9_as_read() {
    let sets = calibrated_keys_with(PINNED_ISSUE_25);
    // phi = phi_l = 1/a off the built-in curves, as `optimum` prints it.
    let curves = forage::lab_allocation::reference_curves().expect("built-in curves");
    let keys = [20, 40, 80].map(forage::lab_allocation::CurveKey::Rate);
    let phi = forage::lab_allocation::range_max(&curves, &keys, 16)
        .expect("range-max")
        .phi;
    assert!((phi - 2.609).abs() < 5e-4, "phi {phi}");
    for (name, golden) in GOLDEN_ISSUE_25 {
        let res = assert_strategy_golden(&sets, name, golden);
        let al = res.allocation().expect("allocation");
        assert_eq!((al.phi, al.phi_l), (Some(phi), Some(phi)), "{name}");
    }
}

/// A robot looking for its door has not left its room (`allocation.door_search.learning =
/// "in-room"`, the default since the review of session 19): PINNED_ISSUE_25's keys with it.
/// D gives no search up in these four periods and SS-TAM's one give-up changes nothing it
/// reads in them, so their digests are GOLDEN_ISSUE_25's; SS's and P's are not.
const GOLDEN_DOOR_SEARCH_IN_ROOM: [(&str, u64); 4] = [
    ("d", 11_369_486_708_083_728_292),
    ("ss", 9_617_776_905_852_824_103),
    ("ss-tam", 6_134_111_325_954_449_626),
    ("p", 13_612_629_662_297_318_858),
];

#[test]
fn the_allocation_strategies_golden_digests_with_the_door_search_in_the_room() {
    let own: Vec<&str> = PINNED_ISSUE_25
        .iter()
        .copied()
        .chain(["allocation.door_search.learning=in-room"])
        .collect();
    let sets = calibrated_keys_with(&own);
    for ((name, golden), (_, before)) in GOLDEN_DOOR_SEARCH_IN_ROOM.into_iter().zip(GOLDEN_ISSUE_25)
    {
        let res = assert_strategy_golden(&sets, name, golden);
        let give_ups = res.allocation().expect("allocation").door_give_ups;
        // The reading changes a run only through a given-up search.
        assert!(give_ups > 0 || golden == before, "{name}");
    }
}
