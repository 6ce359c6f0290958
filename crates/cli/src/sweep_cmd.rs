//! `forage-cli sweep` (the thesis's topology sweep with the Borda ranking, MODEL.md §4, or an
//! allocation scenario's comparison, §3.5): flags to a `SweepRequest`, progress lines and the
//! printed report (`borda` and `merge` are `borda_cmd.rs`). Which sweep runs, its defaults and its checks are forage-lab's
//! (`forage_lab::sweep::sweep`, one call); this file parses and prints.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use forage_lab::folder::{Sample, Shard, parse_shard as parse_shard_text};
use forage_lab::partition::grid::parse_dimension;
use forage_lab::sweep::{OpenSweep, SweepDone, SweepRequest, SweepTarget, default_help};

/// `TEXT [default: ...]`, the defaults from forage-lab (the CLI holds none of its own).
fn with_default(text: &str, field: &str) -> String {
    format!("{text} [default: {}]", default_help(field))
}

/// Arguments of `sweep`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    #[arg(long, help = with_default("Challenge(s): a name, a comma list, or `all`", "challenges"))]
    challenge: Option<String>,
    #[arg(long, help = with_default("Scenario", "scenario"))]
    scenario: Option<String>,
    #[arg(long, value_delimiter = ',', help = with_default("Strategies", "strategies"))]
    strategies: Option<Vec<String>>,
    #[arg(long, value_delimiter = ',', help = with_default("Communication structures", "topologies"))]
    topologies: Option<Vec<String>>,
    #[arg(long, value_delimiter = ',', help = with_default("Team sizes", "robots"))]
    robots: Option<Vec<u32>>,
    #[arg(long, help = with_default("Replicates per cell", "reps"))]
    reps: Option<u64>,
    /// Episode length [default: the scenario's].
    #[arg(long)]
    steps: Option<u64>,
    #[arg(long, help = with_default("Sweep seed", "seed"))]
    seed: Option<u64>,
    /// An extra dimension KEY=V1,V2,... over any scenario key (repeatable).
    #[arg(long = "grid", value_name = "KEY=V1,V2")]
    grid: Vec<String>,
    /// Add `always` and `never` (with `none`) for the pure-switching reference.
    #[arg(long)]
    baselines: bool,
    /// Override a scenario value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder (default: runs/sweep-<unix time>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Continue the sweep saved in this folder (a partition or an allocation sweep): run only
    /// what is missing.
    #[arg(long)]
    resume: Option<PathBuf>,
    /// Run only the K-th of N deterministic slices of the grid (K/N, 1-based); `merge` joins
    /// the shard folders.
    #[arg(long)]
    shard: Option<String>,
    #[arg(long, help = with_default("Bootstrap resamples for the winners' stability (a resume uses the recorded value)", "bootstrap"))]
    bootstrap: Option<usize>,
    /// Borda points by rank, e.g. 4,3,2,0,0 [default: 4/3/2/0/0 for five structures, 3/2/1/0 for four; a resume uses the recorded ones].
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
    /// Allocation scenarios: the curves CSV whose optimum the distances are measured to
    /// [default: the built-in reference curves, docs/data/allocation-curves.csv].
    #[arg(long, value_name = "FILE")]
    curves: Option<PathBuf>,
    /// Partition sweeps: keep every episode's time series and learning (the team's mean
    /// estimates, the spread of t_DC, the degrees), a row every N steps, in the folder's
    /// timeseries.csv.gz [default: none; a resume keeps the folder's].
    #[arg(long, value_name = "N")]
    timeseries_every: Option<u64>,
    /// Check the finished sweep folder DIR: every row against its digest, then re-run a
    /// sample of its rows and compare them byte for byte (exit 1 naming each row that differs).
    #[arg(long, value_name = "DIR")]
    verify: Option<PathBuf>,
    /// With --verify: how many rows to re-run, a number or `all` [default: 20, a seeded sample].
    #[arg(long, value_name = "N|all")]
    sample: Option<String>,
}

/// A `sweep --verify` that found rows that differ: the report is printed; the exit code is 1.
#[derive(Debug)]
pub struct VerifyFailed(pub String);

impl std::fmt::Display for VerifyFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for VerifyFailed {}

fn parse_grid(items: &[String]) -> anyhow::Result<Vec<(String, Vec<String>)>> {
    items
        .iter()
        .map(|g| parse_dimension(g).map_err(|m| anyhow::anyhow!("--grid {g}: {m}")))
        .collect()
}

fn parse_shard(s: &str) -> anyhow::Result<Shard> {
    parse_shard_text(s).map_err(|m| anyhow::anyhow!("--shard {m}"))
}

/// The sweep the flags ask for, in forage-lab's words: a flag not given is `None` (the
/// sweep's default, or on a resume the folder's value).
fn request_of(a: &SweepArgs) -> anyhow::Result<SweepRequest> {
    Ok(SweepRequest {
        scenario: a.scenario.clone(),
        set: (!a.set.is_empty()).then(|| a.set.clone()),
        challenges: a
            .challenge
            .as_ref()
            .map(|c| c.split(',').map(|s| s.trim().to_string()).collect()),
        strategies: a.strategies.clone(),
        topologies: a.topologies.clone(),
        robots: a.robots.clone(),
        reps: a.reps,
        steps: a.steps,
        seed: a.seed,
        grid: if a.grid.is_empty() {
            None
        } else {
            Some(parse_grid(&a.grid)?)
        },
        baselines: a.baselines.then_some(true),
        bootstrap: a.bootstrap,
        points: a.points.clone(),
        curves: a.curves.clone(),
        timeseries_every: a.timeseries_every,
        plugins: forage_lab::Plugins::new(),
    })
}

/// The flags given beside `--verify` that it does not take.
fn verify_conflicts(a: &SweepArgs) -> Option<&'static str> {
    [
        ("--challenge", a.challenge.is_some()),
        ("--scenario", a.scenario.is_some()),
        ("--strategies", a.strategies.is_some()),
        ("--topologies", a.topologies.is_some()),
        ("--robots", a.robots.is_some()),
        ("--reps", a.reps.is_some()),
        ("--steps", a.steps.is_some()),
        ("--seed", a.seed.is_some()),
        ("--grid", !a.grid.is_empty()),
        ("--baselines", a.baselines),
        ("--set", !a.set.is_empty()),
        ("--out", a.out.is_some()),
        ("--resume", a.resume.is_some()),
        ("--shard", a.shard.is_some()),
        ("--bootstrap", a.bootstrap.is_some()),
        ("--points", a.points.is_some()),
        ("--curves", a.curves.is_some()),
        ("--timeseries-every", a.timeseries_every.is_some()),
    ]
    .into_iter()
    .find(|(_, on)| *on)
    .map(|(f, _)| f)
}

/// `sweep --verify DIR [--sample N|all]`.
fn verify(a: &SweepArgs, dir: &std::path::Path) -> anyhow::Result<()> {
    if let Some(flag) = verify_conflicts(a) {
        anyhow::bail!(
            "{flag}: not taken with --verify; allowed beside it: --sample, --jobs, --quiet"
        );
    }
    let sample = match a.sample.as_deref() {
        None => Sample::Some(20),
        Some("all") => Sample::All,
        Some(n) => match n.parse::<usize>() {
            Ok(n) if n <= forage_lab::limits::MAX_GRID_EPISODES => Sample::Some(n),
            _ => anyhow::bail!(
                "--sample {n}: not a number of rows; allowed: 0 to {} or `all`",
                forage_lab::limits::MAX_GRID_EPISODES
            ),
        },
    };
    let v = OpenSweep::open(dir, None)?.verify(sample, a.jobs)?;
    let report = v.render();
    crate::output::emit(&report)?;
    if v.ok() {
        Ok(())
    } else {
        Err(VerifyFailed(format!(
            "--verify {}: {} row(s) fail their digest, {} re-run row(s) differ",
            dir.display(),
            v.problems.len(),
            v.differ.len()
        ))
        .into())
    }
}

/// Runs `sweep`: the flags to a request, forage-lab's sweep, the report printed.
pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    if let Some(dir) = a.verify.clone() {
        forage_lab::limits::check_jobs(a.jobs)?;
        return verify(&a, &dir);
    }
    if a.sample.is_some() {
        anyhow::bail!("--sample: goes with --verify DIR only");
    }
    let req = request_of(&a)?;
    let target = SweepTarget {
        out: a.out.clone(),
        resume: a.resume.clone(),
        shard: a.shard.as_deref().map(parse_shard).transpose()?,
        command: std::env::args().collect::<Vec<_>>().join(" "),
    };
    let done = forage_lab::sweep::sweep(
        &req,
        &target,
        a.jobs,
        crate::output::sweep_progress(a.quiet, Instant::now()),
    )
    .map_err(sweep_words)?;
    crate::output::emit(&closing_text(&done))?;
    Ok(())
}

/// A refusal of `timeseries_every` in this command's words (`--timeseries-every`; `run`'s
/// flag of the same option is `--every`).
fn sweep_words(e: forage_lab::LabError) -> anyhow::Error {
    match e.refusal() {
        Some(r) if r.key == "timeseries_every" && r.origin == forage_core::Origin::Option => {
            anyhow::anyhow!("--timeseries-every {}", r.message_and_allowed())
        }
        _ => e.into(),
    }
}

/// What a finished `sweep` prints: the report, then what ran and where the results are.
fn closing_text(done: &SweepDone) -> String {
    let dir = done.folder.dir().display();
    let (ran, wall) = (done.ran, done.wall_s);
    let mut msg = done.report.clone().unwrap_or_default();
    match &done.folder {
        OpenSweep::Allocation(f) => match f.shard() {
            Some((k, n)) => {
                let _ = writeln!(
                    msg,
                    "{ran} episodes run in {wall:.1} s; shard {k}/{n} of the sweep in {dir} (merge the shards to report)"
                );
            }
            None => {
                let _ = writeln!(
                    msg,
                    "\n{ran} episodes run in {wall:.1} s; results in {dir} (allocation.md, allocation.csv)"
                );
            }
        },
        OpenSweep::Partition(_) => {
            if done.was_finished {
                let _ = writeln!(
                    msg,
                    "the sweep was already finished: nothing to run; its rows were checked and ranked again; results in {dir}"
                );
            } else {
                let _ = writeln!(
                    msg,
                    "{ran} episodes run in {wall:.1} s ({:.2} episodes/s); results in {dir}",
                    ran as f64 / wall.max(1e-9)
                );
            }
            let effects = done.folder.dir().join("grid_effects.md");
            if effects.exists() {
                let _ = writeln!(
                    msg,
                    "what the --grid dimensions change (Welch t-tests): {}",
                    effects.display()
                );
            }
        }
    }
    msg
}
