//! Fidelity A/B of the solver-substep shortcut: one collision pass per model step with rapier's
//! solver substeps (`physics.mode = "solver"`, the default) against a whole rapier pipeline step
//! per substep (`"pipeline"`). Delivered objects, give-ups and path trips must agree within
//! their sampling error (|difference| < 3 standard errors) over 20 paired replicates.

use forage::batch::{mean_sd, run_all};
use forage::calibrate::paired_seed;
use forage::{EpisodeConfig, EpisodeResult, Scenario, StrategyKind};

const REPS: u64 = 20;

fn runs(mode: &str) -> Vec<EpisodeResult> {
    let sc =
        Scenario::load("partition-sweep", &[format!("physics.mode=\"{mode}\"")]).expect("scenario");
    let configs = (0..REPS)
        .map(|rep| {
            let mut c = EpisodeConfig::new(
                sc.clone(),
                StrategyKind::MAgu,
                "step-down",
                paired_seed(5, "ab", "step-down", 10, rep),
            );
            c.robots = 10;
            c.steps = Some(6_000);
            c
        })
        .collect();
    run_all(configs, 0).expect("episodes")
}

#[test]
fn solver_substeps_agree_with_pipeline_substeps() {
    let a = runs("solver");
    let b = runs("pipeline");
    type Measure = fn(&EpisodeResult) -> f64;
    let measures: [(&str, Measure); 3] = [
        ("delivered", |r| r.summary.delivered as f64),
        ("give_ups", |r| r.summary.give_ups as f64),
        ("path_trips", |r| r.summary.path_trips as f64),
    ];
    for (name, f) in measures {
        let (ma, sa) = mean_sd(&a.iter().map(f).collect::<Vec<_>>());
        let (mb, sb) = mean_sd(&b.iter().map(f).collect::<Vec<_>>());
        let se = ((sa * sa + sb * sb) / REPS as f64).sqrt().max(1e-9);
        assert!(
            (ma - mb).abs() < 3.0 * se,
            "{name}: solver {ma:.1} vs pipeline {mb:.1} (se {se:.2})"
        );
    }
}
