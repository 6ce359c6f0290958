//! Fidelity A/B tests of the speed shortcuts, each with and without it over 20 paired
//! replicates: delivered objects, give-ups and path trips must agree within their sampling
//! error (|difference| < 3 standard errors).
//! - Substeps: one collision pass per model step with rapier's solver substeps
//!   (`physics.mode = "solver"`, the default) against a whole pipeline step per substep.
//! - TAM parking: robots inside a TAM out of the physics world (`physics.tam_robots = "parked"`,
//!   the default) against robots kept as bodies standing at the TAM's entrance.
//! - Path parking: robots on the path out of the physics world for the travel time
//!   (`physics.path_robots = "parked"`) against robots riding physical lanes (`"bodies"`),
//!   checked with `never`, whose every trip uses the path; and at 30 robots, whose entrances
//!   alternate between the bottom and the top wall (`arena.entrance_layout = "spread"`), with
//!   lanes below and above the arena.

use forage::arena::EntranceWall;
use forage::batch::{mean_sd, run_all};
use forage::rng::paired_seed;
use forage::robot::Mode;
use forage::{Episode, EpisodeConfig, EpisodeResult, Scenario, StrategyKind};
use forage_physics::RobotId;

const REPS: u64 = 20;

fn runs(set: &str) -> Vec<EpisodeResult> {
    runs_with(set, StrategyKind::MAgu)
}

fn runs_with(set: &str, strategy: StrategyKind) -> Vec<EpisodeResult> {
    runs_of(&[set], strategy, 10)
}

fn runs_of(sets: &[&str], strategy: StrategyKind, robots: u32) -> Vec<EpisodeResult> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = Scenario::load("partition-sweep", &sets).expect("scenario");
    let configs = (0..REPS)
        .map(|rep| {
            let seed = paired_seed(5, "ab", "step-down", robots, rep);
            let mut c = EpisodeConfig::new(sc.clone(), strategy, "step-down", seed);
            c.robots = robots;
            c.steps = Some(6_000);
            // The state-trace digest (positions included) tells whether the arms differ.
            c.trace_every = Some(100);
            c
        })
        .collect();
    run_all(configs, 0).expect("episodes")
}

fn agree(with: &[EpisodeResult], without: &[EpisodeResult], what: &str) {
    // The option must be in effect: with the same seeds, the two arms' state traces differ
    // (were the option ignored, every pair would be identical and the agreement below
    // trivial). The digest hashes every robot's position, so a shortcut that changes where a
    // robot is counts even when it changes no event count.
    let differ = with
        .iter()
        .zip(without)
        .filter(|(a, b)| a.trace_digest != b.trace_digest)
        .count();
    assert!(
        differ + 1 >= with.len(),
        "{what}: only {differ} of {} paired episodes differ; is the option in effect?",
        with.len()
    );
    type Measure = fn(&EpisodeResult) -> f64;
    let measures: [(&str, Measure); 3] = [
        ("delivered", |r| r.summary.delivered as f64),
        ("give_ups", |r| r.summary.give_ups as f64),
        ("path_trips", |r| r.summary.path_trips as f64),
    ];
    for (name, f) in measures {
        let (ma, sa) = mean_sd(&with.iter().map(f).collect::<Vec<_>>());
        let (mb, sb) = mean_sd(&without.iter().map(f).collect::<Vec<_>>());
        let se = ((sa * sa + sb * sb) / REPS as f64).sqrt().max(1e-9);
        assert!(
            (ma - mb).abs() < 3.0 * se,
            "{what} {name}: with {ma:.1} vs without {mb:.1} (se {se:.2})"
        );
    }
}

#[test]
fn solver_substeps_agree_with_pipeline_substeps() {
    agree(
        &runs("physics.mode=\"solver\""),
        &runs("physics.mode=\"pipeline\""),
        "substeps",
    );
}

#[test]
fn parked_tam_robots_agree_with_tam_robots_kept_as_bodies() {
    agree(
        &runs("physics.tam_robots=\"parked\""),
        &runs("physics.tam_robots=\"bodies\""),
        "TAM parking",
    );
}

#[test]
fn parked_path_riders_agree_with_riders_on_physical_lanes() {
    for strategy in [StrategyKind::Never, StrategyKind::MAgu] {
        agree(
            &runs_with("physics.path_robots=\"parked\"", strategy),
            &runs_with("physics.path_robots=\"bodies\"", strategy),
            "path parking",
        );
    }
}

#[test]
fn parked_path_riders_agree_with_riders_on_lanes_below_and_above_the_arena() {
    let spread = "arena.entrance_layout=spread";
    agree(
        &runs_of(
            &[spread, "physics.path_robots=\"parked\""],
            StrategyKind::Never,
            30,
        ),
        &runs_of(
            &[spread, "physics.path_robots=\"bodies\""],
            StrategyKind::Never,
            30,
        ),
        "path parking at 30 robots",
    );
}

/// Under the `bodies` reference a rider from an entrance on the top wall rides a lane above
/// the arena, one from the bottom wall a lane below it, and both arrive.
#[test]
fn riders_from_the_top_wall_ride_above_the_arena() {
    let sc = Scenario::load(
        "partition-sweep",
        &[
            "arena.entrance_layout=spread".into(),
            "physics.path_robots=\"bodies\"".into(),
        ],
    )
    .expect("scenario");
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::Never, "constant-short", 3);
    cfg.robots = 30;
    cfg.steps = Some(4_000);
    let mut ep = Episode::new(cfg).expect("episode");
    let h = ep.arena().bounds[0].3;
    let (mut above, mut below) = (0, 0);
    while ep.t() < ep.steps() {
        ep.step();
        for rb in ep.robots() {
            if let Mode::OnPath { entrance, .. } = rb.mode {
                let y = ep.world().position(RobotId(rb.id)).y;
                match ep.arena().entrances[entrance].wall {
                    EntranceWall::Top => {
                        assert!(y > h, "top rider at y = {y} (arena top {h})");
                        above += 1;
                    }
                    EntranceWall::Bottom => {
                        assert!(y < 0.0, "bottom rider at y = {y}");
                        below += 1;
                    }
                }
            }
        }
    }
    assert!(
        above > 1_000 && below > 1_000,
        "rider-steps above {above}, below {below}"
    );
    assert!(
        ep.counters().path_trips > 100,
        "{:?}",
        ep.counters().path_trips
    );
}
