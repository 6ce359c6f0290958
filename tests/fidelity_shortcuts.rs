//! Fidelity A/B tests of the speed shortcuts, each with and without it over 20 paired
//! replicates: delivered objects, give-ups and path trips must agree within their sampling
//! error (|difference| < 3 standard errors).
//! - Substeps: one collision pass per model step with rapier's solver substeps
//!   (`physics.mode = "solver"`, the default) against a whole pipeline step per substep.
//! - TAM parking: robots inside a TAM out of the physics world (`physics.tam_robots = "parked"`,
//!   the default) against robots kept as bodies standing at the TAM's entrance.
//! - Path parking: robots on the path out of the physics world for the travel time
//!   (`physics.path_robots = "parked"`) against robots riding physical lanes (`"bodies"`),
//!   checked with `never`, whose every trip uses the path.

use forage::batch::{mean_sd, run_all};
use forage::calibrate::paired_seed;
use forage::{EpisodeConfig, EpisodeResult, Scenario, StrategyKind};

const REPS: u64 = 20;

fn runs(set: &str) -> Vec<EpisodeResult> {
    runs_with(set, StrategyKind::MAgu)
}

fn runs_with(set: &str, strategy: StrategyKind) -> Vec<EpisodeResult> {
    let sc = Scenario::load("partition-sweep", &[set.to_string()]).expect("scenario");
    let configs = (0..REPS)
        .map(|rep| {
            let seed = paired_seed(5, "ab", "step-down", 10, rep);
            let mut c = EpisodeConfig::new(sc.clone(), strategy, "step-down", seed);
            c.robots = 10;
            c.steps = Some(6_000);
            c
        })
        .collect();
    run_all(configs, 0).expect("episodes")
}

fn agree(with: &[EpisodeResult], without: &[EpisodeResult], what: &str) {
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
