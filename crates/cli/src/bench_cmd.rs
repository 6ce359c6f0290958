//! `forage-cli bench`: robot-steps per second per core on a fixed episode set, and the parallel
//! efficiency with several worker threads. (Criterion benches in `benches/` time the pieces.)

use std::time::Instant;

use clap::Args;
use forage_core::{EpisodeConfig, Scenario, StrategyKind, TopologySpec};
use forage_lab::batch::run_all;

/// Arguments of `bench`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct BenchArgs {
    /// Episodes in the fixed set (partition-sweep, 20 robots, m-agu, gama, reoccurring, 15,000 steps, seeds 1..N).
    #[arg(long, default_value_t = 4)]
    episodes: u64,
    /// Worker threads of the parallel run.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Episode length.
    #[arg(long, default_value_t = 15_000)]
    steps: u64,
}

fn set(a: &BenchArgs) -> anyhow::Result<Vec<EpisodeConfig>> {
    let sc = Scenario::load("partition-sweep", &[])?;
    Ok((1..=a.episodes)
        .map(|seed| {
            let mut c = EpisodeConfig::new(sc.clone(), StrategyKind::MAgu, "reoccurring", seed);
            c.robots = 20;
            c.steps = Some(a.steps);
            c.topology = TopologySpec::Gama;
            c
        })
        .collect())
}

/// Runs `bench`.
pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    forage_lab::limits::check_jobs(a.jobs)?;
    if a.episodes == 0 || a.jobs == 0 || a.steps == 0 {
        anyhow::bail!("--episodes, --jobs and --steps must be >= 1");
    }
    let robot_steps = (20 * a.steps * a.episodes) as f64;
    let t = Instant::now();
    let one = run_all(set(&a)?, 1)?;
    let s1 = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let many = run_all(set(&a)?, a.jobs)?;
    let sj = t.elapsed().as_secs_f64();
    let same = one.iter().zip(&many).all(|(x, y)| x.counters == y.counters);
    let per_core = robot_steps / s1;
    let parallel = robot_steps / sj;
    let mut out = format!(
        "bench: {} episodes x 20 robots x {} steps (partition-sweep, m-agu, gama, reoccurring)\n\
         1 thread:  {s1:.2} s, {per_core:.0} robot-steps/s per core\n\
         {j} threads: {sj:.2} s, {parallel:.0} robot-steps/s, parallel efficiency {eff:.0}% ({speedup:.2}x)\n\
         results identical across thread counts: {same}\n",
        a.episodes,
        a.steps,
        j = a.jobs,
        eff = 100.0 * parallel / (per_core * a.jobs as f64),
        speedup = parallel / per_core,
    );
    // The two models' small scenarios, one core each, with their own defaults.
    for (name, strategy) in [
        ("partition-small", None),
        ("allocation-small", Some("move")),
    ] {
        let sc = Scenario::load(name, &[])?;
        let spec: forage_core::StrategySpec = strategy.unwrap_or(sc.strategy.as_str()).parse()?;
        let configs: Vec<EpisodeConfig> = (1..=a.episodes)
            .map(|seed| {
                let mut c = EpisodeConfig::new(sc.clone(), spec.clone(), &sc.challenge, seed);
                c.steps = Some(a.steps.min(sc.steps));
                c
            })
            .collect();
        let steps = (u64::from(sc.robots) * a.steps.min(sc.steps) * a.episodes) as f64;
        let t = Instant::now();
        run_all(configs, 1)?;
        let s = t.elapsed().as_secs_f64();
        out.push_str(&format!(
            "{name} ({} robots, {}, {} steps): {:.0} robot-steps/s per core\n",
            sc.robots,
            spec.name(),
            a.steps.min(sc.steps),
            steps / s
        ));
    }
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{out}");
    }
    Ok(())
}
