//! Fidelity A/B tests of the speed shortcuts, each with and without it over 20 paired
//! replicates of 15,000 steps: delivered objects, give-ups, path trips and queueing steps must
//! agree (see [`agree`]).
//! - Substeps: one collision pass per model step with rapier's solver substeps
//!   (`physics.mode = "solver"`, the default) against a whole pipeline step per substep.
//! - TAM parking: robots inside a TAM out of the physics world (`physics.tam_robots = "parked"`,
//!   the default) against robots kept as bodies standing at the TAM's entrance.
//! - Path parking: robots on the path out of the physics world for the travel time
//!   (`physics.path_robots = "parked"`) against robots riding physical lanes (`"bodies"`),
//!   checked with `never`, whose every trip uses the path; and at 30 robots, whose entrances
//!   alternate between the bottom and the top wall (`arena.entrance_layout = "spread"`), with
//!   lanes below and above the arena.
//! - Grid queries: the sensing queries through a uniform robot grid and analytic walls
//!   (`physics.queries = "grid"`) against rapier's BVH, at 10 and 30 robots.
//! - The disc solver: forage's own contact solver (`physics.contacts = "discs"`) against
//!   rapier's, at 10 and 30 robots.

#![allow(clippy::print_stderr)] // the A/B tests report their figures with --nocapture

use forage::arena::EntranceWall;
use forage::batch::{mean_sd, run_all};
use forage::rng::paired_seed;
use forage::robot::Mode;
use forage::{Episode, EpisodeConfig, EpisodeResult, Scenario, StrategyKind};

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
            c.steps = Some(15_000);
            // The state-trace digest (positions included) tells whether the arms differ.
            c.trace_every = Some(100);
            c
        })
        .collect();
    run_all(configs, 0).expect("episodes")
}

/// The paired A/B check of a partition-model shortcut: per-seed differences `with - without` on delivered
/// objects, give-ups, path trips and queueing steps must have |mean| < 3 paired standard errors
/// and < 5% of the reference (`without`) mean, the latter wherever 20 pairs can resolve 5%
/// (paired standard error at most 2.5% of the reference mean; a rare count such as the
/// landmark queueing under `never`, about 90 robot-steps an episode, cannot, and is held to the
/// 3 standard errors alone: the test prints each measure's figures and which bounds it met);
/// and the shortcut must be in effect: the state
/// traces differ in at least 19 of the 20 pairs (were the option ignored, every pair would be
/// identical and the agreement trivial). The digest hashes every robot's position, so a
/// shortcut that changes where a robot is counts even when it changes no event count.
fn agree(with: &[EpisodeResult], without: &[EpisodeResult], what: &str) {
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
    let measures: [(&str, Measure); 4] = [
        ("delivered", |r| r.summary.delivered as f64),
        ("give_ups", |r| r.summary.give_ups as f64),
        ("path_trips", |r| r.summary.path_trips as f64),
        ("queueing", |r| r.summary.steps_queueing as f64),
    ];
    agree_on(with, without, what, &measures);
}

/// One measure of an episode.
type Measure = fn(&EpisodeResult) -> f64;

/// [`agree`]'s bounds on the given measures.
fn agree_on(
    with: &[EpisodeResult],
    without: &[EpisodeResult],
    what: &str,
    measures: &[(&str, Measure)],
) {
    for &(name, f) in measures {
        let d: Vec<f64> = with.iter().zip(without).map(|(a, b)| f(a) - f(b)).collect();
        let (md, sd) = mean_sd(&d);
        let (reference, _) = mean_sd(&without.iter().map(f).collect::<Vec<_>>());
        let se = (sd / (d.len() as f64).sqrt()).max(1e-9);
        eprintln!(
            "{what} {name}: reference {reference:.1}, paired difference {md:+.2} (se {se:.2}, {:+.1}%)",
            100.0 * md / reference.max(1e-9)
        );
        assert!(
            md.abs() < 3.0 * se,
            "{what} {name}: paired difference {md:.2} >= 3 se ({se:.2}); reference {reference:.1}"
        );
        let resolves = se <= 0.025 * reference.abs();
        assert!(
            !resolves || md.abs() < 0.05 * reference.abs(),
            "{what} {name}: paired difference {md:.2} >= 5% of the reference {reference:.1}"
        );
        if !resolves {
            eprintln!("{what} {name}: 20 pairs cannot resolve 5% (se > 2.5%): 3 se only");
        }
    }
}

/// The reference contact and query structures, for the shortcuts of rapier's own modes.
const RAPIER: [&str; 2] = ["physics.contacts=\"rapier\"", "physics.queries=\"rapier\""];

#[test]
fn solver_substeps_agree_with_pipeline_substeps() {
    let [c, q] = RAPIER;
    agree(
        &runs_of(&[c, q, "physics.mode=\"solver\""], StrategyKind::MAgu, 10),
        &runs_of(&[c, q, "physics.mode=\"pipeline\""], StrategyKind::MAgu, 10),
        "substeps",
    );
}

/// The grid queries against rapier's BVH (both under rapier's contacts), at 10 and 30 robots.
#[test]
fn grid_queries_agree_with_the_bvh_queries() {
    for robots in [10, 30] {
        let c = RAPIER[0];
        agree(
            &runs_of(&[c, "physics.queries=\"grid\""], StrategyKind::MAgu, robots),
            &runs_of(
                &[c, "physics.queries=\"rapier\""],
                StrategyKind::MAgu,
                robots,
            ),
            &format!("grid queries at {robots} robots"),
        );
    }
}

/// forage's disc solver against rapier's contacts (both with the grid queries), at 10 and 30
/// robots, with the spread entrances whose landmarks queue.
#[test]
fn the_disc_solver_agrees_with_rapier_contacts() {
    for robots in [10, 30] {
        let q = "physics.queries=\"grid\"";
        agree(
            &runs_of(
                &[q, "physics.contacts=\"discs\""],
                StrategyKind::MAgu,
                robots,
            ),
            &runs_of(
                &[q, "physics.contacts=\"rapier\""],
                StrategyKind::MAgu,
                robots,
            ),
            &format!("disc solver at {robots} robots"),
        );
    }
}

/// TAM parking agrees with robots kept as bodies on delivered objects, give-ups and path
/// trips, but not on queueing: a body standing on the entrance spot hides its own TAM from the
/// robots behind it (its view point is 2 mm in front of the wall), so under `bodies` about
/// twice as many sightings are blocked and fewer robots see a busy TAM and wait at it
/// (docs/notes/physics.md: -25% queueing steps). `parked` is the booth of the thesis, whose robot is
/// inside the TAM and hides nothing; the test holds the difference to that mechanism.
#[test]
fn parked_tam_robots_agree_with_tam_robots_kept_as_bodies() {
    let parked = runs("physics.tam_robots=\"parked\"");
    let bodies = runs("physics.tam_robots=\"bodies\"");
    let measures: [(&str, Measure); 3] = [
        ("delivered", |r| r.summary.delivered as f64),
        ("give_ups", |r| r.summary.give_ups as f64),
        ("path_trips", |r| r.summary.path_trips as f64),
    ];
    agree_on(&parked, &bodies, "TAM parking", &measures);
    let total = |rs: &[EpisodeResult], f: Measure| rs.iter().map(f).sum::<f64>();
    let blocked: Measure = |r| r.summary.blocked_sightings as f64;
    let queueing: Measure = |r| r.summary.steps_queueing_tam as f64;
    let (bp, bb) = (total(&parked, blocked), total(&bodies, blocked));
    let (qp, qb) = (total(&parked, queueing), total(&bodies, queueing));
    eprintln!("TAM parking: blocked sightings {bp} vs {bb}, TAM queueing {qp} vs {qb}");
    assert!(
        bb > 1.3 * bp,
        "bodies hide their TAM: blocked sightings {bb} vs {bp}"
    );
    assert!(qp > qb, "so fewer robots wait at a busy TAM: {qp} vs {qb}");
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
                let y = ep.world().position(rb.id).y;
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

/// forage's disc solver against rapier's contacts in the three-room world (`move`, 16 robots:
/// hallway traffic through the doors), both with the grid queries: delivered objects, travels
/// and turned-back travels.
#[test]
fn the_disc_solver_agrees_with_rapier_contacts_in_the_rooms() {
    let arm = |contacts: &str| {
        let sets = vec![
            "physics.queries=\"grid\"".to_string(),
            format!("physics.contacts=\"{contacts}\""),
        ];
        let sc = Scenario::load("allocation-small", &sets).expect("scenario");
        let spec: forage::StrategySpec = "move".parse().expect("strategy");
        let configs = (0..REPS)
            .map(|rep| {
                let seed = paired_seed(5, "ab-rooms", "move", 16, rep);
                let mut c = EpisodeConfig::new(sc.clone(), spec.clone(), &sc.challenge, seed);
                c.trace_every = Some(100);
                c
            })
            .collect();
        run_all(configs, 0).expect("episodes")
    };
    let (with, without) = (arm("discs"), arm("rapier"));
    let differ = with
        .iter()
        .zip(&without)
        .filter(|(a, b)| a.trace_digest != b.trace_digest)
        .count();
    assert!(differ + 1 >= with.len(), "only {differ} pairs differ");
    let measures: [(&str, Measure); 3] = [
        ("delivered", |r| r.summary.delivered as f64),
        ("travels", |r| {
            r.allocation().map_or(0.0, |a| a.travels as f64)
        }),
        ("failed_travels", |r| {
            r.allocation().map_or(0.0, |a| a.failed_travels as f64)
        }),
    ];
    agree_on(&with, &without, "disc solver in the rooms", &measures);
}
