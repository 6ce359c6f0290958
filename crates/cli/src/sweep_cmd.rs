//! `forage-cli sweep` (the thesis's topology sweep with the Borda ranking, MODEL.md §4),
//! `forage-cli borda` (the ranking recomputed from an `episodes.csv`) and `forage-cli merge`
//! (shard outputs joined into one sweep): flags to a `GridSpec`, progress lines and the
//! printed report. The sweep folder itself is `forage_lab::sweep_folder`; an allocation
//! scenario or folder goes to `allocation_sweep`.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use forage_core::BUILTIN_CHALLENGES;
use forage_lab::borda_files::borda_of_file;
use forage_lab::journal::{Ranking, ResumeRequest};
use forage_lab::sweep::{GridSpec, parse_dimension};
use forage_lab::sweep_folder::{
    Progress, Sample, Shard, SweepFolder, default_dir, merge, parse_shard as parse_shard_text,
    provenance,
};

/// Arguments of `sweep`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Challenge(s): a name, a comma list, or `all` [default: reoccurring].
    #[arg(long)]
    challenge: Option<String>,
    /// Scenario [default: partition-sweep].
    #[arg(long)]
    scenario: Option<String>,
    /// Strategies [default: greedy,m-agu,m-2011].
    #[arg(long, value_delimiter = ',')]
    strategies: Option<Vec<String>>,
    /// Communication structures [default: none,ring,small-world,full,gama].
    #[arg(long, value_delimiter = ',')]
    topologies: Option<Vec<String>>,
    /// Team sizes [default: 10,14,20,24,30].
    #[arg(long, value_delimiter = ',')]
    robots: Option<Vec<u32>>,
    /// Replicates per cell [default: 20].
    #[arg(long)]
    reps: Option<u64>,
    /// Episode length [default: the scenario's].
    #[arg(long)]
    steps: Option<u64>,
    /// Sweep seed [default: 2026].
    #[arg(long)]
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
    /// Bootstrap resamples for the winners' stability [default: 1000; a resume uses the recorded value].
    #[arg(long)]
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

/// Arguments of `borda`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct BordaArgs {
    /// An episodes.csv written by `forage-cli sweep` (finished or partial).
    episodes: PathBuf,
    /// Bootstrap resamples.
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Borda points by rank.
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
}

/// Arguments of `merge`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MergeArgs {
    /// Shard folders of one sweep.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Folder of the merged sweep.
    #[arg(long)]
    out: PathBuf,
    /// Bootstrap resamples.
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Borda points by rank.
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
}

fn parse_grid(items: &[String]) -> anyhow::Result<Vec<(String, Vec<String>)>> {
    items
        .iter()
        .map(|g| parse_dimension(g).map_err(|m| anyhow::anyhow!("--grid {g}: {m}")))
        .collect()
}

fn parse_shard(s: &str) -> anyhow::Result<Shard> {
    parse_shard_text(s).map_err(|m| anyhow::anyhow!("--shard {m}"))
}

fn spec_from_flags(a: &SweepArgs) -> anyhow::Result<GridSpec> {
    let challenge = a.challenge.clone().unwrap_or_else(|| "reoccurring".into());
    let challenges = if challenge == "all" {
        BUILTIN_CHALLENGES
            .iter()
            .map(|s| (*s).to_string())
            .collect()
    } else {
        challenge.split(',').map(|s| s.trim().to_string()).collect()
    };
    let strings = |v: &[&str]| v.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
    Ok(GridSpec {
        scenario: a
            .scenario
            .clone()
            .unwrap_or_else(|| "partition-sweep".into()),
        set: a.set.clone(),
        strategies: a
            .strategies
            .clone()
            .unwrap_or_else(|| strings(&["greedy", "m-agu", "m-2011"])),
        topologies: a
            .topologies
            .clone()
            .unwrap_or_else(|| strings(&["none", "ring", "small-world", "full", "gama"])),
        robots: a.robots.clone().unwrap_or_else(|| vec![10, 14, 20, 24, 30]),
        challenges,
        reps: a.reps.unwrap_or(20),
        steps: a.steps,
        seed: a.seed.unwrap_or(2026),
        grid: parse_grid(&a.grid)?,
        baselines: a.baselines,
        plugins: forage_lab::Plugins::new(),
        scenario_text: None,
    })
}

/// With `--resume`, every grid flag given must agree with the saved grid: `given` lists
/// (grid field, flag, whether it was given), `differ` the fields that differ.
pub(crate) fn refuse_disagreeing(
    given: &[(&str, &str, bool)],
    differ: &[&str],
) -> anyhow::Result<()> {
    let bad: Vec<&str> = given
        .iter()
        .filter(|(field, _, given)| *given && differ.contains(field))
        .map(|(_, flag, _)| *flag)
        .collect();
    if !bad.is_empty() {
        anyhow::bail!(
            "--resume: {} differ(s) from the grid saved in grid.json; give none of them, or the same values",
            bad.join(", ")
        );
    }
    Ok(())
}

/// With `--resume`, every grid flag given must agree with the saved grid.
fn check_agrees(a: &SweepArgs, saved: &GridSpec) -> anyhow::Result<()> {
    let given = [
        ("challenges", "--challenge", a.challenge.is_some()),
        ("scenario", "--scenario", a.scenario.is_some()),
        ("strategies", "--strategies", a.strategies.is_some()),
        ("topologies", "--topologies", a.topologies.is_some()),
        ("robots", "--robots", a.robots.is_some()),
        ("reps", "--reps", a.reps.is_some()),
        ("steps", "--steps", a.steps.is_some()),
        ("seed", "--seed", a.seed.is_some()),
        ("grid", "--grid", !a.grid.is_empty()),
        ("set", "--set", !a.set.is_empty()),
        ("baselines", "--baselines", a.baselines),
    ];
    refuse_disagreeing(&given, &spec_from_flags(a)?.differing_fields(saved))
}

/// The progress lines of a sweep's run (none when `quiet`), timed from `start`.
pub(crate) fn print_progress(quiet: bool, start: Instant) -> impl Fn(Progress) + Sync {
    let terminal = std::io::stderr().is_terminal();
    move |p| {
        // A dropped row is a warning, not progress: --quiet does not hide it.
        if quiet && !matches!(p, Progress::Dropped { .. }) {
            return;
        }
        #[expect(clippy::print_stderr, reason = "progress")]
        match p {
            Progress::Resuming { done, total } => {
                eprintln!("resuming: {done} episodes already done, {total} to run");
            }
            Progress::Dropped { line, reason } => {
                eprintln!(
                    "warning: episodes.partial.csv line {line} dropped ({reason}); its episode runs again"
                );
            }
            Progress::Episode { n, total } => {
                let every = (total / 20).max(1);
                if terminal || n.is_multiple_of(every) || n == total {
                    let el = start.elapsed().as_secs_f64();
                    let rate = n as f64 / el.max(1e-9);
                    let eta = (total - n) as f64 / rate.max(1e-9);
                    let line = format!("{n}/{total} episodes, {rate:.1}/s, ETA {eta:.0} s");
                    if terminal {
                        eprint!("\r{line}   ");
                        if n == total {
                            eprintln!();
                        }
                    } else {
                        eprintln!("{line}");
                    }
                }
            }
        }
    }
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
    let v = if crate::allocation_sweep::holds_allocation(dir) {
        forage_lab::allocation::AllocationFolder::open(dir, None)?.verify(sample, a.jobs)?
    } else {
        SweepFolder::open(dir, None)?.verify(sample, a.jobs)?
    };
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

/// Runs `sweep`.
pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    forage_lab::limits::check_jobs(a.jobs)?;
    if let Some(dir) = a.verify.clone() {
        return verify(&a, &dir);
    }
    if a.sample.is_some() {
        anyhow::bail!("--sample: goes with --verify DIR only");
    }
    let allocation = match (&a.resume, a.scenario.as_deref()) {
        (Some(dir), _) => crate::allocation_sweep::holds_allocation(dir),
        (None, Some(name)) => crate::allocation_sweep::is_allocation(name, &a.set),
        (None, None) => false,
    };
    if allocation {
        let unsupported = [
            ("--grid", !a.grid.is_empty()),
            ("--baselines", a.baselines),
            ("--robots", a.robots.is_some()),
            ("--challenge", a.challenge.is_some()),
            ("--bootstrap", a.bootstrap.is_some()),
            ("--points", a.points.is_some()),
        ];
        if let Some((flag, _)) = unsupported.iter().find(|(_, on)| *on) {
            anyhow::bail!(
                "{flag}: not available for an allocation sweep; allowed: --strategies, --topologies, --reps, --steps, --seed, --set, --jobs, --out, --resume, --shard, --curves, --quiet"
            );
        }
        return crate::allocation_sweep::run(crate::allocation_sweep::AllocationSweep {
            scenario: a.scenario.clone(),
            set: a.set.clone(),
            strategies: a.strategies.clone(),
            topologies: a.topologies.clone(),
            reps: a.reps,
            seed: a.seed,
            steps: a.steps,
            jobs: a.jobs,
            out: a.out.clone(),
            resume: a.resume.clone(),
            shard: a.shard.as_deref().map(parse_shard).transpose()?,
            curves: a.curves.clone(),
            quiet: a.quiet,
        });
    }
    if a.curves.is_some() {
        anyhow::bail!(
            "--curves: has no effect on a task-partitioning sweep; it is for allocation scenarios (--scenario allocation-small, allocation-large)"
        );
    }
    if let Some(b) = a.bootstrap {
        forage_lab::limits::check_bootstrap(b)?;
    }
    forage_lab::limits::check_points(a.points.as_deref())?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let folder = match &a.resume {
        Some(dir) => {
            let folder = SweepFolder::open(dir, shard)?;
            folder.check_resume(&ResumeRequest {
                shard,
                out: a.out.as_deref(),
                bootstrap: a.bootstrap,
                points: a.points.as_deref(),
                curves: None,
            })?;
            check_agrees(&a, folder.spec())?;
            folder
        }
        None => {
            let spec = spec_from_flags(&a)?;
            let dir = a.out.clone().unwrap_or_else(default_dir);
            let command: Vec<String> = std::env::args().collect();
            let ranking = Ranking {
                bootstrap: a.bootstrap.unwrap_or(Ranking::default().bootstrap),
                points: a.points.clone(),
            };
            SweepFolder::create_with(
                &dir,
                spec,
                shard,
                ranking,
                &command.join(" "),
                &provenance(),
            )?
        }
    };
    let start = Instant::now();
    let was_finished = folder.is_finished();
    let ran = folder.run(a.jobs, print_progress(a.quiet, start))?;
    let wall = start.elapsed().as_secs_f64();
    let mut msg = folder.rank_recorded()?;
    if was_finished {
        let _ = writeln!(
            msg,
            "the sweep was already finished: nothing to run; its rows were checked and ranked again; results in {}",
            folder.dir().display()
        );
    } else {
        let _ = writeln!(
            msg,
            "{ran} episodes run in {wall:.1} s ({:.2} episodes/s); results in {}",
            ran as f64 / wall.max(1e-9),
            folder.dir().display()
        );
    }
    let effects = folder.dir().join("grid_effects.md");
    if effects.exists() {
        let _ = writeln!(
            msg,
            "what the --grid dimensions change (paired t-tests): {}",
            effects.display()
        );
    }
    crate::output::emit(&msg)?;
    Ok(())
}

/// Runs `borda`.
pub fn run_borda(a: BordaArgs) -> anyhow::Result<()> {
    let md = borda_of_file(&a.episodes, a.bootstrap, a.points.as_deref())?;
    crate::output::emit(&md)?;
    Ok(())
}

/// Runs `merge`.
pub fn run_merge(a: MergeArgs) -> anyhow::Result<()> {
    let allocation = a
        .dirs
        .first()
        .is_some_and(|d| crate::allocation_sweep::holds_allocation(d));
    let msg = if allocation {
        forage_lab::allocation::merge_allocation(&a.dirs, &a.out)?
    } else {
        merge(&a.dirs, &a.out, a.bootstrap, a.points.as_deref())?
    };
    crate::output::emit(&msg)?;
    Ok(())
}
