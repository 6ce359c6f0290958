//! `forage-cli sweep`: the thesis's topology sweep (MODEL.md §4) with the Borda ranking, and
//! `forage-cli borda`: the ranking recomputed from an `episodes.csv`.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use forage_core::sweep::{
    BordaReport, EPISODE_COLUMNS, SweepSpec, TIMING_COLUMNS, borda_report, episode_line,
    read_rank_rows, run_streaming, timing_line,
};
use forage_core::{BUILTIN_CHALLENGES, Scenario, StrategyKind, TopologySpec};

use crate::output::write_atomic;

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Challenge(s): a name, a comma list, or `all`.
    #[arg(long, default_value = "reoccurring")]
    challenge: String,
    /// Scenario.
    #[arg(long, default_value = "partition-sweep")]
    scenario: String,
    /// Strategies.
    #[arg(long, value_delimiter = ',', default_value = "greedy,m-agu,m-2011")]
    strategies: Vec<String>,
    /// Communication structures.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "none,ring,small-world,full,gama"
    )]
    topologies: Vec<String>,
    /// Team sizes.
    #[arg(long, value_delimiter = ',', default_value = "10,14,20,24,30")]
    robots: Vec<u32>,
    /// Replicates per cell.
    #[arg(long, default_value_t = 20)]
    reps: u64,
    /// Episode length (default: the scenario's).
    #[arg(long)]
    steps: Option<u64>,
    /// Sweep seed.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder (default: runs/<date-time>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
    /// Override a scenario value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// Arguments of `borda`.
#[derive(Args, Debug)]
pub struct BordaArgs {
    /// An episodes.csv written by `forage-cli sweep` (finished or partial).
    episodes: PathBuf,
}

fn default_out() -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    PathBuf::from("runs").join(format!("sweep-{secs}"))
}

/// Runs `sweep`.
pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    let scenario = Scenario::load(&a.scenario, &a.set)?;
    let strategies = a
        .strategies
        .iter()
        .map(|s| {
            s.parse::<StrategyKind>()
                .map_err(|e| anyhow::anyhow!("--strategies: {e}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let topologies = a
        .topologies
        .iter()
        .map(|s| {
            s.parse::<TopologySpec>()
                .map_err(|e| anyhow::anyhow!("--topologies: {e}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let challenges: Vec<String> = if a.challenge == "all" {
        BUILTIN_CHALLENGES
            .iter()
            .map(|s| (*s).to_string())
            .collect()
    } else {
        a.challenge
            .split(',')
            .map(|s| s.trim().to_string())
            .collect()
    };
    for c in &challenges {
        forage_core::Schedule::from_name(c, &scenario, a.steps.unwrap_or(scenario.steps))?;
    }
    if a.robots.contains(&0) {
        anyhow::bail!("--robots: 0 is not allowed (team sizes >= 1)");
    }
    if a.reps == 0 {
        anyhow::bail!("--reps: 0 is not allowed (>= 1)");
    }
    let out = a.out.clone().unwrap_or_else(default_out);
    if out.join("episodes.csv").exists() {
        anyhow::bail!(
            "{}: already holds a finished sweep (episodes.csv); choose another --out",
            out.display()
        );
    }
    std::fs::create_dir_all(&out)
        .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let spec = SweepSpec {
        scenario: scenario.clone(),
        strategies,
        topologies,
        robots: a.robots.clone(),
        challenges,
        reps: a.reps,
        steps: a.steps,
        seed: a.seed,
    };
    let episodes = spec.episodes();
    let total = episodes.len();
    write_atomic(&out.join("scenario.toml"), scenario.to_toml().as_bytes())?;
    let command: Vec<String> = std::env::args().collect();
    write_atomic(
        &out.join("command.txt"),
        format!("{}\n", command.join(" ")).as_bytes(),
    )?;
    let provenance = format!(
        "forage {}\nrapier2d 0.36\nplatform {}-{}\n",
        env!("CARGO_PKG_VERSION"),
        std::env::consts::ARCH,
        std::env::consts::OS
    );
    write_atomic(&out.join("provenance.txt"), provenance.as_bytes())?;

    // Each finished episode is appended and flushed as it ends.
    let partial = out.join("episodes.partial.csv");
    let timings_partial = out.join("timings.partial.csv");
    let open = |p: &Path, header: &str| -> anyhow::Result<std::fs::File> {
        let mut f =
            std::fs::File::create(p).with_context(|| format!("{}: cannot create", p.display()))?;
        writeln!(f, "{header}")?;
        Ok(f)
    };
    let files = Mutex::new((
        open(&partial, EPISODE_COLUMNS)?,
        open(&timings_partial, TIMING_COLUMNS)?,
        0usize,
    ));
    let start = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let quiet = a.quiet;
    let step = (total / 20).max(1);
    let write_error: Mutex<Option<String>> = Mutex::new(None);
    run_streaming(episodes, a.jobs, |k, r| {
        let Ok(mut g) = files.lock() else { return };
        let (ep, ti, done) = &mut *g;
        let res = writeln!(ep, "{}", episode_line(k, r))
            .and_then(|_| ep.flush())
            .and_then(|_| writeln!(ti, "{}", timing_line(k, r)));
        if let Err(e) = res
            && let Ok(mut w) = write_error.lock()
        {
            *w = Some(e.to_string());
        }
        *done += 1;
        if !quiet && (terminal || *done % step == 0 || *done == total) {
            let el = start.elapsed().as_secs_f64();
            let rate = *done as f64 / el.max(1e-9);
            let eta = (total - *done) as f64 / rate.max(1e-9);
            let line = format!("{done}/{total} episodes, {rate:.1}/s, ETA {eta:.0} s");
            #[expect(clippy::print_stderr, reason = "progress on the terminal")]
            {
                if terminal {
                    eprint!("\r{line}   ");
                } else {
                    eprintln!("{line}");
                }
            }
        }
    })?;
    if let Some(e) = write_error.lock().ok().and_then(|w| w.clone()) {
        anyhow::bail!("{}: writing failed: {e}", partial.display());
    }
    drop(files);
    let wall = start.elapsed().as_secs_f64();
    // Final files: sorted by configuration key, moved into place atomically.
    finalise(&partial, &out.join("episodes.csv"), 5)?;
    finalise(&timings_partial, &out.join("timings.csv"), 5)?;
    let text = std::fs::read_to_string(out.join("episodes.csv"))?;
    let report = borda_report(&read_rank_rows(
        &out.join("episodes.csv").display().to_string(),
        &text,
    )?);
    write_borda(&out, &report)?;
    let mut msg = render(&report);
    let _ = writeln!(
        msg,
        "{total} episodes in {wall:.1} s ({:.2} episodes/s); results in {}",
        total as f64 / wall.max(1e-9),
        out.display()
    );
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        if terminal && !quiet {
            eprintln_blank();
        }
        print!("{msg}");
    }
    Ok(())
}

#[expect(clippy::print_stderr, reason = "ends the progress line")]
fn eprintln_blank() {
    eprintln!();
}

/// Sorts the data lines of `from` by their first `key_fields` fields (numbers as numbers) and
/// writes them to `to` atomically; removes `from`.
fn finalise(from: &Path, to: &Path, key_fields: usize) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(from)
        .with_context(|| format!("{}: cannot read", from.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default().to_string();
    let cols: Vec<&str> = header.split(',').collect();
    let skip = usize::from(cols.first() == Some(&"scenario"));
    let mut rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
    let key = |l: &str| -> Vec<(u8, u64, String)> {
        l.split(',')
            .skip(skip)
            .take(key_fields)
            .map(|f| match f.parse::<u64>() {
                Ok(n) => (0, n, String::new()),
                Err(_) => (1, 0, f.to_string()),
            })
            .collect()
    };
    rows.sort_by_key(|l| key(l));
    let mut out = header;
    out.push('\n');
    for r in rows {
        out.push_str(r);
        out.push('\n');
    }
    write_atomic(to, out.as_bytes())?;
    std::fs::remove_file(from).ok();
    Ok(())
}

fn write_borda(out: &Path, report: &BordaReport) -> anyhow::Result<()> {
    let mut csv =
        String::from("strategy,topology,first,second,third,fourth,fifth,points,links_held\n");
    for (strategy, table) in report
        .per_strategy
        .iter()
        .map(|(s, t)| (s.as_str(), t))
        .chain(std::iter::once(("all", &report.overall)))
    {
        for s in table {
            let c = |i: usize| s.rank_counts.get(i).copied().unwrap_or(0);
            let _ = writeln!(
                csv,
                "{strategy},{},{},{},{},{},{},{},{}",
                s.candidate,
                c(0),
                c(1),
                c(2),
                c(3),
                c(4),
                s.points,
                s.cost
            );
        }
    }
    write_atomic(&out.join("borda.csv"), csv.as_bytes())?;
    let mut cells =
        String::from("strategy,robots,challenge,rank,topology,mean_delivered,links_held,reps\n");
    for c in &report.cells {
        for (i, (t, m, cost, n)) in c.ranked.iter().enumerate() {
            let _ = writeln!(
                cells,
                "{},{},{},{},{t},{m},{cost},{n}",
                c.strategy,
                c.robots,
                c.challenge,
                i + 1
            );
        }
    }
    write_atomic(&out.join("borda_cells.csv"), cells.as_bytes())?;
    write_atomic(&out.join("borda.md"), render(report).as_bytes())?;
    Ok(())
}

/// The Borda tables as text (Markdown).
fn render(report: &BordaReport) -> String {
    let mut s = String::new();
    for (strategy, table) in report
        .per_strategy
        .iter()
        .map(|(s, t)| (s.as_str(), t))
        .chain(std::iter::once(("all strategies", &report.overall)))
    {
        let _ = writeln!(s, "\n### Borda ranking: {strategy}\n");
        let _ = writeln!(
            s,
            "| structure | 1st | 2nd | 3rd | 4th | 5th | points | links held |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
        for st in table {
            let c = |i: usize| st.rank_counts.get(i).copied().unwrap_or(0);
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {:.1} |",
                st.candidate,
                c(0),
                c(1),
                c(2),
                c(3),
                c(4),
                st.points,
                st.cost
            );
        }
        if let Some(w) = table.first() {
            let _ = writeln!(
                s,
                "\nwinner ({strategy}): {} with {} points",
                w.candidate, w.points
            );
        }
    }
    s
}

/// Runs `borda`.
pub fn run_borda(a: BordaArgs) -> anyhow::Result<()> {
    let path = a.episodes.display().to_string();
    let text =
        std::fs::read_to_string(&a.episodes).with_context(|| format!("{path}: cannot read"))?;
    let report = borda_report(&read_rank_rows(&path, &text)?);
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{}", render(&report));
    }
    Ok(())
}
