//! `forage-cli curves`: the diminishing-returns curves (MODEL.md §3.5). For an allocation
//! scenario, one room alone per production rate and team size; for a partition scenario, its
//! arena per team size (the thesis's team-size sweep). Writes the curves CSV and Markdown and
//! prints, per curve, the optimal team size at `--level`, the inflection and the concavity
//! exceptions.

use std::path::PathBuf;

use clap::Args;
use forage_lab::allocation::{Curves, CurvesPlan, check_level, run_curves, write_curves};

/// Arguments of `curves`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct CurvesArgs {
    /// Built-in scenario name or a TOML file (allocation: one room alone; partition: the arena).
    #[arg(long, default_value = "allocation-small")]
    scenario: String,
    /// Production rates in percent, one curve each (allocation scenarios).
    #[arg(long, default_value = "20,40,60,80,100", value_delimiter = ',')]
    rates: Vec<u32>,
    /// Team sizes: `1..R` (or just R) runs 1, 2, ..., R robots.
    #[arg(long, default_value = "1..32")]
    robots: String,
    /// Replicates per rate and team size (at least 2).
    #[arg(long, default_value_t = 30)]
    reps: u64,
    /// Base seed (replicate k of team size r has the same seed at every rate).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Partition scenarios: the strategy; default: the scenario's.
    #[arg(long)]
    strategy: Option<String>,
    /// Partition scenarios: the challenge; default: the scenario's.
    #[arg(long)]
    challenge: Option<String>,
    /// Episode length; default: the scenario's.
    #[arg(long)]
    steps: Option<u64>,
    /// Level for the optimal team size: the largest r with s(r) >= level.
    #[arg(long, default_value_t = 1.0)]
    level: f64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// The curves CSV.
    #[arg(long, default_value = "curves.csv")]
    csv: PathBuf,
    /// The curves Markdown table.
    #[arg(long, default_value = "curves.md")]
    markdown: PathBuf,
    /// Override a scenario value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// `1..R`, `1-R` or `R`: the largest team size R.
pub fn parse_max_robots(s: &str) -> anyhow::Result<u32> {
    let t = s.trim();
    let upper = match t.split_once("..").or_else(|| t.split_once('-')) {
        Some((lo, hi)) => {
            if lo.trim() != "1" {
                anyhow::bail!(
                    "--robots {s}: the curves start at 1 robot (s(r) needs f(r - 1)); allowed: 1..R or R"
                );
            }
            hi.trim().trim_start_matches('=')
        }
        None => t,
    };
    upper
        .parse::<u32>()
        .map_err(|_| anyhow::anyhow!("--robots {s}: not a team size; allowed: 1..R or R, R >= 1"))
}

/// A team size, or "none".
pub fn size_text(x: Option<u32>) -> String {
    x.map_or("none".to_string(), |r| r.to_string())
}

/// A curve's concavity exceptions (`detailed`: with the rise and its SE), or "none".
pub fn exceptions_text(c: &forage_lab::allocation::Curve, detailed: bool) -> String {
    let bumps: Vec<String> = c
        .concavity_exceptions()
        .iter()
        .map(|b| {
            if detailed {
                format!("{} (+{:.2}, SE {:.2})", b.robots, b.rise, b.se)
            } else {
                b.robots.to_string()
            }
        })
        .collect();
    if bumps.is_empty() {
        "none".to_string()
    } else {
        bumps.join(", ")
    }
}

/// Runs the curves of a plan with a progress line on stderr.
pub fn run_plan(plan: &CurvesPlan, jobs: usize) -> anyhow::Result<(Curves, f64, usize)> {
    let start = std::time::Instant::now();
    let ran = run_curves(plan, jobs, |k, total| {
        if k.is_multiple_of(100) || k == total {
            #[expect(clippy::print_stderr, reason = "progress")]
            {
                eprint!("\rcurves: {k}/{total} episodes");
                if k == total {
                    eprintln!();
                }
            }
        }
    })?;
    let wall = start.elapsed().as_secs_f64();
    Ok((ran.curves, wall, ran.episodes))
}

/// Runs `curves`.
pub fn run(a: CurvesArgs) -> anyhow::Result<()> {
    check_level(a.level)?;
    forage_lab::limits::check_jobs(a.jobs)?;
    forage_lab::io::output::output_target(&a.csv).map_err(anyhow::Error::new)?;
    forage_lab::io::output::output_target(&a.markdown).map_err(anyhow::Error::new)?;
    forage_lab::io::output::distinct_outputs(&[("--csv", &a.csv), ("--markdown", &a.markdown)])?;
    let plan = CurvesPlan {
        scenario: a.scenario.clone(),
        set: a.set.clone(),
        rates: a.rates.clone(),
        max_robots: parse_max_robots(&a.robots)?,
        reps: a.reps,
        seed: a.seed,
        strategy: a.strategy.clone(),
        challenge: a.challenge.clone(),
        steps: a.steps,
        first_period: 2,
    };
    let (curves, wall, episodes) = run_plan(&plan, a.jobs)?;
    write_curves(&a.csv, Some(&a.markdown), &curves, a.level)?;
    let mut out = format!(
        "curves: {episodes} episodes in {wall:.1} s; {} and {}\n",
        a.csv.display(),
        a.markdown.display()
    );
    for c in &curves.curves {
        out.push_str(&format!(
            "{}: optimal size at level {} {}, inflection {}, f({}) = {:.2}, concavity exceptions {}\n",
            c.key,
            a.level,
            size_text(c.optimal_size(a.level)),
            size_text(c.inflection()),
            c.max_robots(),
            c.point(c.max_robots()).map_or(0.0, |p| p.f_mean),
            exceptions_text(c, true)
        ));
    }
    crate::output::emit(&out)?;
    Ok(())
}
