//! Criterion bench: whole `partition-sweep` episodes (20 robots, m-agu, gama, reoccurring), 15,000 and 2,000 steps.
//!
//! Each iteration builds the episode (`Episode::new`) and runs it to the end, so the figure is
//! the end-to-end cost of one episode. Throughput is `Elements(robots * steps)`, so criterion
//! reports robot-steps per second. The 2,000-step variant is there for quick looks
//! (`cargo bench -p forage --bench episode -- steps/2000`).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput, criterion_main};
use forage::{Episode, EpisodeConfig, Scenario, StrategyKind, TopologySpec};

/// Team size of the bench.
const ROBOTS: u32 = 20;

fn config(steps: u64) -> EpisodeConfig {
    let scenario =
        Scenario::load("partition-sweep", &[]).expect("the built-in partition-sweep loads");
    let mut cfg = EpisodeConfig::new(scenario, StrategyKind::MAgu, "reoccurring", 7);
    cfg.robots = ROBOTS;
    cfg.steps = Some(steps);
    cfg.topology = TopologySpec::Gama;
    cfg
}

fn episode(c: &mut Criterion) {
    let mut group = c.benchmark_group("episode_partition_sweep_20_m-agu_gama_reoccurring");
    group
        .sample_size(10)
        // An episode takes a good fraction of a second: flat sampling keeps 10 samples within
        // the measurement time instead of criterion's linear 1, 2, ..., 10 iteration ramp.
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    for steps in [15_000_u64, 2_000] {
        let cfg = config(steps);
        group.throughput(Throughput::Elements(u64::from(ROBOTS) * steps));
        group.bench_function(BenchmarkId::new("steps", steps), |b| {
            b.iter(|| {
                let result = Episode::new(cfg.clone())
                    .expect("the bench configuration is valid")
                    .run();
                black_box(result.summary.delivered)
            });
        });
    }
    group.finish();
}

/// The criterion group, in a private module (the macro's `pub fn` carries no doc comment).
mod group {
    criterion::criterion_group!(benches, super::episode);
}
criterion_main!(group::benches);
