//! `forage-cli bench`: robot-steps per second per core under each contact structure, for the
//! sweep's team sizes (`partition-sweep`) and for large teams at constant density
//! (`partition-scale`), the parallel efficiency, `partition-small`, and each allocation scenario
//! and strategy beside the 20-robot `partition-sweep` reference.
//! (Criterion benches in `benches/` time the pieces.)

use std::fmt::Write as _;
use std::time::Instant;

use clap::Args;
use forage_core::{AllocationKind, EpisodeConfig, Scenario, StrategyKind, TopologySpec};
use forage_lab::batch::run_all;

/// Arguments of `bench`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct BenchArgs {
    /// Episodes per `partition-sweep` measurement (m-agu, gama, reoccurring, seeds 1..N).
    #[arg(long, default_value_t = 4)]
    episodes: u64,
    /// Worker threads of the parallel run.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// `partition-sweep` episode length.
    #[arg(long, default_value_t = 15_000)]
    steps: u64,
    /// `partition-scale` episode length (per team size: one episode, or for a small team as many
    /// as give 3,000,000 robot-steps, at most 100).
    #[arg(long, default_value_t = 300)]
    scale_steps: u64,
    /// `partition-scale` team sizes.
    #[arg(long, value_delimiter = ',', default_value = "100,1000,10000,100000")]
    scale_robots: Vec<u32>,
    /// Interleaved rounds of the `partition-scale` discs figures (each round times every team
    /// size once, so a busy machine slows them alike); each figure is the median of its rounds,
    /// the per-robot cost the median of the rounds' own.
    #[arg(long, default_value_t = 3)]
    scale_rounds: usize,
}

/// The most rounds of `--scale-rounds`.
const MAX_SCALE_ROUNDS: usize = 20;

/// The contact structures compared: the default first.
const CONTACTS: [(&str, &[&str]); 3] = [
    (
        "discs",
        &["physics.contacts=\"discs\"", "physics.queries=\"grid\""],
    ),
    (
        "rapier",
        &["physics.contacts=\"rapier\"", "physics.queries=\"rapier\""],
    ),
    (
        "none",
        &["physics.contacts=\"none\"", "physics.queries=\"grid\""],
    ),
];

/// `episodes` episodes of `scenario` with `sets`, `robots` robots, `steps` steps.
fn set(
    scenario: &str,
    sets: &[&str],
    robots: u32,
    steps: u64,
    episodes: u64,
) -> anyhow::Result<Vec<EpisodeConfig>> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = Scenario::load(scenario, &sets)?;
    let gama = scenario == "partition-sweep";
    Ok((1..=episodes)
        .map(|seed| {
            let challenge = if gama {
                "reoccurring"
            } else {
                "constant-short"
            };
            let mut c = EpisodeConfig::new(sc.clone(), StrategyKind::MAgu, challenge, seed);
            c.robots = robots;
            c.steps = Some(steps);
            c.topology = if gama {
                TopologySpec::Gama
            } else {
                sc.topology.clone()
            };
            c
        })
        .collect())
}

/// Robot-steps per second of `configs` on `jobs` threads, and the results' counters.
fn time(
    configs: Vec<EpisodeConfig>,
    jobs: usize,
) -> anyhow::Result<(f64, Vec<forage_core::measures::Counters>)> {
    let robot_steps: f64 = configs
        .iter()
        .map(|c| f64::from(c.robots) * c.steps.unwrap_or(0) as f64)
        .sum();
    let t = Instant::now();
    let results = run_all(configs, jobs)?;
    let s = t.elapsed().as_secs_f64();
    Ok((
        robot_steps / s.max(1e-9),
        results.into_iter().map(|r| r.counters).collect(),
    ))
}

/// Peak resident memory of this process so far (MB), where the system tells it.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Starts the peak of [`peak_rss_mb`] again from the memory held now (Linux's `clear_refs`);
/// `false` where the system does not allow it.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Robot-steps a `partition-scale` figure runs at least (a small team runs several episodes,
/// so that its figure is not a few milliseconds of a busy machine).
const SCALE_ROBOT_STEPS: u64 = 3_000_000;
/// The most episodes of a `partition-scale` figure.
const MAX_SCALE_EPISODES: u64 = 100;

/// The episodes (seeds 1..N) of a `partition-scale` figure of `robots` robots and `steps` steps.
fn scale_episodes(robots: u32, steps: u64) -> u64 {
    SCALE_ROBOT_STEPS
        .div_ceil(u64::from(robots).saturating_mul(steps).max(1))
        .clamp(1, MAX_SCALE_EPISODES)
}

/// The most episodes of one bench figure.
const MAX_BENCH_EPISODES: u64 = 10_000;

/// Runs `bench`.
pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    forage_lab::limits::check_jobs(a.jobs)?;
    if a.episodes == 0 || a.jobs == 0 || a.steps == 0 || a.scale_steps == 0 {
        anyhow::bail!("--episodes, --jobs, --steps and --scale-steps must be >= 1");
    }
    if !(1..=MAX_SCALE_ROUNDS).contains(&a.scale_rounds) {
        anyhow::bail!(
            "--scale-rounds {}: allowed 1 to {MAX_SCALE_ROUNDS}",
            a.scale_rounds
        );
    }
    if a.episodes > MAX_BENCH_EPISODES {
        anyhow::bail!(
            "--episodes {}: above the bound of {MAX_BENCH_EPISODES} episodes per figure (each is built before the figure runs)",
            a.episodes
        );
    }
    for (flag, steps) in [("--steps", a.steps), ("--scale-steps", a.scale_steps)] {
        if let Err(m) = forage_core::limits::check_steps(steps) {
            anyhow::bail!("{flag} {m}");
        }
    }
    if let Some(&n) = a.scale_robots.iter().find(|&&n| n == 0 || n > 100_000) {
        anyhow::bail!("--scale-robots: {n} is not a team size (allowed: 1 to 100000)");
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "bench: robot-steps/s per core (one thread)\n\
         partition-sweep, m-agu, gama, reoccurring, {} steps, {} episodes per figure:",
        a.steps, a.episodes
    );
    let _ = writeln!(
        out,
        "| robots | discs (default) | rapier | none |\n|---:|---:|---:|---:|"
    );
    let mut twenty = 0.0;
    for robots in [10, 20, 30] {
        let mut row = format!("| {robots} |");
        for (name, sets) in CONTACTS {
            let (rate, _) = time(
                set("partition-sweep", sets, robots, a.steps, a.episodes)?,
                1,
            )?;
            if robots == 20 && name == "discs" {
                twenty = rate;
            }
            let _ = write!(row, " {rate:.0} |");
        }
        let _ = writeln!(out, "{row}");
    }
    scale_table(&mut out, &a)?;
    if let Some(mb) = peak_rss_mb() {
        let _ = writeln!(out, "peak resident memory so far: {mb:.0} MB");
    }
    // Parallel efficiency: the 20-robot set on `jobs` threads against one.
    let episodes = a.episodes.max(a.jobs as u64);
    let sets = CONTACTS[0].1;
    let (one_rate, one) = time(set("partition-sweep", sets, 20, a.steps, episodes)?, 1)?;
    let (many_rate, many) = time(set("partition-sweep", sets, 20, a.steps, episodes)?, a.jobs)?;
    let _ = writeln!(
        out,
        "parallel: {episodes} episodes x 20 robots (discs): 1 thread {one_rate:.0}, {j} threads \
         {many_rate:.0} robot-steps/s, parallel efficiency {eff:.0}% ({speedup:.2}x)\n\
         results identical across thread counts: {same}",
        j = a.jobs,
        eff = 100.0 * many_rate / (one_rate * a.jobs as f64),
        speedup = many_rate / one_rate,
        same = one == many,
    );
    let _ = writeln!(
        out,
        "20-robot partition-sweep episode (discs): {twenty:.0} robot-steps/s per core"
    );
    // The two models' scenarios, one core each, with their own defaults.
    let (rate, _) = time(
        scenario_set("partition-small", None, a.steps, a.episodes)?,
        1,
    )?;
    let sc = Scenario::load("partition-small", &[])?;
    let _ = writeln!(
        out,
        "partition-small ({} robots, {}, {} steps): {rate:.0} robot-steps/s per core",
        sc.robots,
        sc.strategy.parse::<forage_core::StrategySpec>()?.name(),
        a.steps.min(sc.steps),
    );
    allocation_table(&mut out, &a)?;
    crate::output::emit(&out)?;
    Ok(())
}

/// Writes the `partition-scale` table: each team size's discs figure, the median (and the
/// range) of `--scale-rounds` interleaved rounds with the least peak resident memory of its
/// rounds,
/// then its rapier and none figures once; and the per-robot cost of the largest team against
/// the smallest, the median of the rounds' own ratios.
fn scale_table(out: &mut String, a: &BenchArgs) -> anyhow::Result<()> {
    let sizes = &a.scale_robots;
    let (discs, others) = CONTACTS.split_first().expect("three contact structures");
    let mut rates = vec![Vec::with_capacity(a.scale_rounds); sizes.len()];
    let mut peaks: Vec<Option<f64>> = vec![None; sizes.len()];
    for _ in 0..a.scale_rounds {
        for (i, &robots) in sizes.iter().enumerate() {
            let episodes = scale_episodes(robots, a.scale_steps);
            let configs = set("partition-scale", discs.1, robots, a.scale_steps, episodes)?;
            let reset = reset_peak_rss();
            let (rate, _) = time(configs, 1)?;
            rates[i].push(rate);
            if let Some(mb) = peak_rss_mb().filter(|_| reset) {
                // The least of the rounds' peaks: a later round starts from what the allocator
                // kept of the largest team's memory, which a reset cannot give back.
                peaks[i] = Some(peaks[i].map_or(mb, |p: f64| p.min(mb)));
            }
        }
    }
    let _ = writeln!(
        out,
        "partition-scale (constant density), m-agu, ring, constant-short, {} steps, \
         seeds 1..episodes; discs: median of {} interleaved rounds, and their range; peak MB: \
         the process's peak resident memory during the discs figure (the least of its rounds'):",
        a.scale_steps, a.scale_rounds
    );
    let _ = writeln!(
        out,
        "| robots | episodes | discs (default) | discs range | steps/s | peak MB | rapier | none |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let mut medians = Vec::with_capacity(sizes.len());
    for (i, &robots) in sizes.iter().enumerate() {
        let episodes = scale_episodes(robots, a.scale_steps);
        let (lo, hi) = rates[i]
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &r| (lo.min(r), hi.max(r)));
        let rate = median(&mut rates[i].clone());
        medians.push(rate);
        let peak = peaks[i].map_or_else(|| "-".to_string(), |mb| format!("{mb:.0}"));
        let mut row = format!(
            "| {robots} | {episodes} | {rate:.0} | {lo:.0}-{hi:.0} | {:.0} | {peak} |",
            rate / f64::from(robots)
        );
        for (_, sets) in others {
            let configs = set("partition-scale", sets, robots, a.scale_steps, episodes)?;
            let (rate, _) = time(configs, 1)?;
            let _ = write!(row, " {rate:.0} |");
        }
        let _ = writeln!(out, "{row}");
    }
    let (Some(&n0), Some(&n1)) = (sizes.first(), sizes.last()) else {
        return Ok(());
    };
    if n1 > n0 {
        let last = sizes.len() - 1;
        let mut ratios: Vec<f64> = (0..a.scale_rounds)
            .map(|r| rates[0][r] / rates[last][r].max(1e-9))
            .collect();
        let (lo, hi) = ratios
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        let _ = writeln!(
            out,
            "per-robot cost at {n1} robots: {:.2}x that at {n0} (discs; median of the rounds' \
             ratios, {lo:.2} to {hi:.2}; of the median figures {:.2})",
            median(&mut ratios),
            medians[0] / medians[last].max(1e-9),
        );
    }
    Ok(())
}

/// The allocation scenarios and the strategies `bench` times on each.
const ALLOCATION: [&str; 2] = ["allocation-small", "allocation-large"];
/// The task-allocation strategies `bench` times: the test schedule and the two learning
/// strategies the issue measures.
const ALLOCATION_STRATEGIES: [AllocationKind; 3] =
    [AllocationKind::Move, AllocationKind::D, AllocationKind::Ss];
/// Interleaved rounds of the allocation table (each figure the median of its rounds).
const ROUNDS: usize = 5;

/// `episodes` episodes (seeds 1..N) of the built-in `name` with its own defaults, `strategy`
/// (default: the scenario's), at most `steps` steps, built as `run` builds one (an allocation
/// strategy that reads the reference curves gets the built-in ones).
fn scenario_set(
    name: &str,
    strategy: Option<&str>,
    steps: u64,
    episodes: u64,
) -> anyhow::Result<Vec<EpisodeConfig>> {
    let sc = Scenario::load(name, &[])?;
    (1..=episodes)
        .map(|seed| {
            let options = forage_lab::run_options::RunOptions {
                scenario: name.to_string(),
                strategy: strategy.map(str::to_string),
                seed,
                steps: Some(steps.min(sc.steps)),
                ..Default::default()
            };
            options.build().map_err(|e| anyhow::anyhow!("{name}: {e}"))
        })
        .collect()
}

/// The median of `xs` (not empty).
fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// Writes the allocation table: robot-steps/s per core of each allocation scenario and
/// strategy beside the 20-robot partition-sweep reference, timed in `ROUNDS` interleaved
/// rounds (reference, then every figure) so a busy machine slows them alike; each figure is
/// the median of its rounds, each ratio the median of its rounds' ratios to the reference.
fn allocation_table(out: &mut String, a: &BenchArgs) -> anyhow::Result<()> {
    let sets = CONTACTS[0].1;
    let mut figures: Vec<(String, u32, String, u64)> = Vec::new();
    for name in ALLOCATION {
        let sc = Scenario::load(name, &[])?;
        for strategy in ALLOCATION_STRATEGIES {
            figures.push((
                name.to_string(),
                sc.robots,
                strategy.name().to_string(),
                a.steps.min(sc.steps),
            ));
        }
    }
    let mut reference = Vec::with_capacity(ROUNDS);
    let mut rates = vec![Vec::with_capacity(ROUNDS); figures.len()];
    let mut ratios = vec![Vec::with_capacity(ROUNDS); figures.len()];
    for _ in 0..ROUNDS {
        let (r0, _) = time(set("partition-sweep", sets, 20, a.steps, a.episodes)?, 1)?;
        reference.push(r0);
        for (i, (name, _, strategy, _)) in figures.iter().enumerate() {
            let (rate, _) = time(scenario_set(name, Some(strategy), a.steps, a.episodes)?, 1)?;
            rates[i].push(rate);
            ratios[i].push(rate / r0.max(1e-9));
        }
    }
    let _ = writeln!(
        out,
        "allocation against partition-sweep (20 robots, discs, m-agu, gama, reoccurring), \
         {} episodes per figure, median of {ROUNDS} interleaved rounds:\n\
         | scenario | robots | strategy | steps | robot-steps/s per core | vs partition-sweep |\n\
         |---|---:|---|---:|---:|---:|\n\
         | partition-sweep | 20 | m-agu | {} | {:.0} | 1.00 |",
        a.episodes,
        a.steps,
        median(&mut reference),
    );
    for (i, (name, robots, strategy, steps)) in figures.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {name} | {robots} | {strategy} | {steps} | {:.0} | {:.2} |",
            median(&mut rates[i]),
            median(&mut ratios[i]),
        );
    }
    Ok(())
}
