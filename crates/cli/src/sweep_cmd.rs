//! `forage-cli sweep` (the thesis's topology sweep with the Borda ranking, MODEL.md §4),
//! `forage-cli borda` (the ranking recomputed from an `episodes.csv`) and `forage-cli merge`
//! (shard outputs joined into one sweep).
//!
//! A sweep folder holds `grid.json` (what the sweep is), `episodes.partial.csv` while it runs
//! (each finished episode appended and flushed), then the sorted final files `episodes.csv`,
//! `timings.csv`, `borda.md`, `borda.csv`, `borda_cells.csv`, with `scenario.toml`,
//! `command.txt` and `provenance.txt`.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use forage_core::{BUILTIN_CHALLENGES, Schedule};
use forage_lab::sweep::{
    BordaReport, GridSpec, RankRow, borda_report, episode_line, line_key, read_rank_rows,
    run_streaming, timing_line,
};

use crate::output::write_atomic;

/// Arguments of `sweep`.
#[derive(Args, Debug)]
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
    /// Continue the sweep saved in this folder: run only what is missing.
    #[arg(long)]
    resume: Option<PathBuf>,
    /// Run only the K-th of N deterministic slices of the grid (K/N, 1-based).
    #[arg(long)]
    shard: Option<String>,
    /// Bootstrap resamples for the winners' stability.
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Borda points by rank, e.g. 4,3,2,0,0 [default: 4/3/2/0/0 for five structures, 3/2/1/0 for four].
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
}

/// Arguments of `borda`.
#[derive(Args, Debug)]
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
        .map(|g| {
            let (k, v) = g
                .split_once('=')
                .ok_or_else(|| anyhow::anyhow!("--grid {g}: expected KEY=V1,V2,..."))?;
            let values: Vec<String> = v
                .split(',')
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty())
                .collect();
            if values.is_empty() {
                anyhow::bail!("--grid {g}: no values");
            }
            Ok((k.trim().to_string(), values))
        })
        .collect()
}

fn parse_shard(s: &str) -> anyhow::Result<(usize, usize)> {
    let bad = || anyhow::anyhow!("--shard {s}: expected K/N with 1 <= K <= N");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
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
    })
}

/// With `--resume`, every grid flag given must agree with the saved grid.
fn check_agrees(a: &SweepArgs, saved: &GridSpec) -> anyhow::Result<()> {
    let flags = spec_from_flags(a)?;
    let mut bad = Vec::new();
    let mut check = |name: &str, given: bool, same: bool| {
        if given && !same {
            bad.push(name.to_string());
        }
    };
    check(
        "--challenge",
        a.challenge.is_some(),
        flags.challenges == saved.challenges,
    );
    check(
        "--scenario",
        a.scenario.is_some(),
        flags.scenario == saved.scenario,
    );
    check(
        "--strategies",
        a.strategies.is_some(),
        flags.strategies == saved.strategies,
    );
    check(
        "--topologies",
        a.topologies.is_some(),
        flags.topologies == saved.topologies,
    );
    check("--robots", a.robots.is_some(), flags.robots == saved.robots);
    check("--reps", a.reps.is_some(), flags.reps == saved.reps);
    check("--steps", a.steps.is_some(), flags.steps == saved.steps);
    check("--seed", a.seed.is_some(), flags.seed == saved.seed);
    check("--grid", !a.grid.is_empty(), flags.grid == saved.grid);
    check("--set", !a.set.is_empty(), flags.set == saved.set);
    check("--baselines", a.baselines, saved.baselines);
    if !bad.is_empty() {
        anyhow::bail!(
            "--resume: {} differ(s) from the grid saved in grid.json; give none of them, or the same values",
            bad.join(", ")
        );
    }
    Ok(())
}

fn provenance() -> String {
    let lock = include_str!("../../../Cargo.lock");
    let rapier = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"rapier2d\""))
        .and_then(|p| p.lines().find(|l| l.starts_with("version")))
        .map(|l| {
            l.trim_start_matches("version = ")
                .trim_matches('"')
                .to_string()
        })
        .unwrap_or_else(|| "unknown".into());
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    format!(
        "forage {}\ngit commit {commit}\nCargo.lock hash {:016x}\nrapier2d {rapier}\nplatform {}-{}\n",
        env!("CARGO_PKG_VERSION"),
        forage_core::rng::label_hash(lock),
        std::env::consts::ARCH,
        std::env::consts::OS
    )
}

/// Reads a partial results file, drops a torn last line (no final newline) and returns the
/// clean text.
fn read_clean(path: &Path) -> anyhow::Result<String> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    Ok(match text.rfind('\n') {
        Some(i) if i + 1 < text.len() => text[..=i].to_string(),
        Some(_) => text,
        None => String::new(),
    })
}

/// `runs/<UTC date>T<time>-sweep`: a new dated folder.
fn default_dir() -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    PathBuf::from("runs").join(format!(
        "{year:04}-{month:02}-{day:02}T{:02}{:02}{:02}-sweep",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    ))
}

/// Runs `sweep`.
pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    let (dir, spec, fresh) = match &a.resume {
        Some(dir) => {
            let p = dir.join("grid.json");
            let text = std::fs::read_to_string(&p).with_context(|| {
                format!("{}: cannot read (is this a sweep folder?)", p.display())
            })?;
            let saved: GridSpec = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a forage grid.json", p.display()))?;
            check_agrees(&a, &saved)?;
            (dir.clone(), saved, false)
        }
        None => {
            let spec = spec_from_flags(&a)?;
            let dir = a.out.clone().unwrap_or_else(default_dir);
            if dir.join("grid.json").exists() {
                anyhow::bail!(
                    "{}: already holds a sweep; continue it with --resume {}",
                    dir.display(),
                    dir.display()
                );
            }
            (dir, spec, true)
        }
    };
    let shard_file = dir.join("shard.txt");
    let shard = match (&a.shard, a.resume.is_some()) {
        (Some(s), _) => Some(parse_shard(s)?),
        (None, true) if shard_file.exists() => {
            Some(parse_shard(std::fs::read_to_string(&shard_file)?.trim())?)
        }
        _ => None,
    };
    let mut episodes = spec.episodes()?;
    if let Some((k, n)) = shard {
        episodes = episodes
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % n == k - 1)
            .map(|(_, e)| e)
            .collect();
    }
    let ngrid = spec.grid.len();
    let final_csv = dir.join("episodes.csv");
    let partial = dir.join("episodes.partial.csv");
    let timings_partial = dir.join("timings.partial.csv");
    let start = Instant::now();
    let mut ran = 0usize;
    if !final_csv.exists() {
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("{}: cannot create the output folder", dir.display()))?;
        if fresh {
            let scenario = spec.scenario_for(
                &spec
                    .grid
                    .iter()
                    .map(|(_, v)| v[0].clone())
                    .collect::<Vec<_>>(),
            )?;
            write_atomic(
                &dir.join("grid.json"),
                serde_json::to_string_pretty(&spec)?.as_bytes(),
            )?;
            write_atomic(&dir.join("scenario.toml"), scenario.to_toml().as_bytes())?;
            let command: Vec<String> = std::env::args().collect();
            write_atomic(
                &dir.join("command.txt"),
                format!("{}\n", command.join(" ")).as_bytes(),
            )?;
            write_atomic(&dir.join("provenance.txt"), provenance().as_bytes())?;
            if let Some((k, n)) = shard {
                write_atomic(&shard_file, format!("{k}/{n}\n").as_bytes())?;
            }
        }
        let mut done = std::collections::BTreeSet::new();
        for (p, header) in [
            (&partial, spec.episode_columns()),
            (&timings_partial, spec.timing_columns()),
        ] {
            let text = if p.exists() {
                read_clean(p)?
            } else {
                String::new()
            };
            let text = if text.is_empty() {
                format!("{header}\n")
            } else {
                text
            };
            if p == &partial {
                if text.lines().next() != Some(header.as_str()) {
                    anyhow::bail!(
                        "{}: its header is not this sweep's; the file was left as it is",
                        p.display()
                    );
                }
                for l in text.lines().skip(1) {
                    done.insert(line_key(l, ngrid));
                }
            }
            write_atomic(p, text.as_bytes())?;
        }
        episodes.retain(|(k, _)| !done.contains(&k.text()));
        let total = episodes.len();
        ran = total;
        let open = |p: &Path| {
            std::fs::OpenOptions::new()
                .append(true)
                .open(p)
                .with_context(|| format!("{}: cannot open", p.display()))
        };
        let files = Mutex::new((open(&partial)?, open(&timings_partial)?, 0usize));
        let terminal = std::io::stderr().is_terminal();
        let quiet = a.quiet;
        let every = (total / 20).max(1);
        let write_error: Mutex<Option<String>> = Mutex::new(None);
        if !quiet && !done.is_empty() {
            #[expect(clippy::print_stderr, reason = "progress")]
            {
                eprintln!(
                    "resuming: {} episodes already done, {total} to run",
                    done.len()
                );
            }
        }
        run_streaming(episodes, a.jobs, |k, r| {
            let Ok(mut g) = files.lock() else { return };
            let (ep, ti, n) = &mut *g;
            let res = writeln!(ep, "{}", episode_line(k, r))
                .and_then(|_| ep.flush())
                .and_then(|_| writeln!(ti, "{}", timing_line(k, r)))
                .and_then(|_| ti.flush());
            if let Err(e) = res
                && let Ok(mut w) = write_error.lock()
            {
                *w = Some(e.to_string());
            }
            *n += 1;
            if !quiet && (terminal || (*n).is_multiple_of(every) || *n == total) {
                let el = start.elapsed().as_secs_f64();
                let rate = *n as f64 / el.max(1e-9);
                let eta = (total - *n) as f64 / rate.max(1e-9);
                let line = format!("{n}/{total} episodes, {rate:.1}/s, ETA {eta:.0} s");
                #[expect(clippy::print_stderr, reason = "progress")]
                {
                    if terminal {
                        eprint!("\r{line}   ");
                        if *n == total {
                            eprintln!();
                        }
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
        finalise(&partial, &final_csv, 5 + ngrid)?;
        finalise(&timings_partial, &dir.join("timings.csv"), 5 + ngrid)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let mut msg = rank_and_write(&dir, &spec, a.bootstrap, a.points.as_deref())?;
    let _ = writeln!(
        msg,
        "{ran} episodes run in {wall:.1} s ({:.2} episodes/s); results in {}",
        ran as f64 / wall.max(1e-9),
        dir.display()
    );
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{msg}");
    }
    Ok(())
}

/// Sorts the data lines of `from` by their first `key_fields` configuration fields (numbers as
/// numbers; the scenario column is skipped) and writes them to `to` atomically; removes `from`.
fn finalise(from: &Path, to: &Path, key_fields: usize) -> anyhow::Result<()> {
    let text = read_clean(from)?;
    write_sorted(&text, to, key_fields)?;
    std::fs::remove_file(from).ok();
    Ok(())
}

fn write_sorted(text: &str, to: &Path, key_fields: usize) -> anyhow::Result<()> {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default().to_string();
    let skip = usize::from(header.starts_with("scenario,"));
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
    rows.dedup_by(|a, b| key(a) == key(b));
    let mut out = header;
    out.push('\n');
    for r in rows {
        out.push_str(r);
        out.push('\n');
    }
    write_atomic(to, out.as_bytes())
}

/// Pure-switching references per (team size, grid values, challenge): `always` while the delay
/// is the short one, `never` otherwise, weighted by the time each delay holds (needs the
/// baselines: `always` and `never` under `constant-short`).
fn references(rows: &[RankRow], spec: &GridSpec) -> Vec<(u32, Vec<String>, String, f64)> {
    let mut out = Vec::new();
    let mean = |s: &str, robots: u32, grid: &[String]| {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| {
                r.key.strategy == s
                    && r.key.challenge == "constant-short"
                    && r.key.robots == robots
                    && r.key.grid == grid
            })
            .map(|r| r.delivered)
            .collect();
        if v.is_empty() {
            None
        } else {
            Some(v.iter().sum::<f64>() / v.len() as f64)
        }
    };
    let mut cells: Vec<(u32, Vec<String>)> = rows
        .iter()
        .map(|r| (r.key.robots, r.key.grid.clone()))
        .collect();
    cells.sort();
    cells.dedup();
    for (robots, grid) in cells {
        let (Some(al), Some(nv)) = (mean("always", robots, &grid), mean("never", robots, &grid))
        else {
            continue;
        };
        let Ok(sc) = spec.scenario_for(&grid) else {
            continue;
        };
        let steps = spec.steps.unwrap_or(sc.steps);
        let short = sc.delays.short.max(0) as u64;
        for ch in &spec.challenges {
            let Ok(sched) = Schedule::from_name(ch, &sc, steps) else {
                continue;
            };
            let v: f64 = sched
                .time_shares(steps)
                .iter()
                .map(|&(d, n)| n as f64 / steps as f64 * if d <= short { al } else { nv })
                .sum();
            out.push((robots, grid.clone(), ch.clone(), v));
        }
    }
    out
}

fn rank_and_write(
    dir: &Path,
    spec: &GridSpec,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> anyhow::Result<String> {
    let path = dir.join("episodes.csv");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let rows = read_rank_rows(&path.display().to_string(), &text)?;
    let report = borda_report(&rows, bootstrap, spec.seed, points);
    let refs = references(&rows, spec);
    let md = render(&report, &refs);
    write_borda(dir, &report)?;
    write_atomic(&dir.join("borda.md"), md.as_bytes())?;
    Ok(md)
}

fn write_borda(out: &Path, report: &BordaReport) -> anyhow::Result<()> {
    let mut csv =
        String::from("strategy,topology,first,second,third,fourth,fifth,points,links_held\n");
    let tables = report
        .per_strategy
        .iter()
        .map(|(s, t, _)| (s.as_str(), t))
        .chain(std::iter::once(("all", &report.overall.0)));
    for (strategy, table) in tables {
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
    let mut cells = String::from(
        "strategy,robots,grid,challenge,rank,topology,mean_delivered,links_held,reps\n",
    );
    for c in &report.cells {
        for (i, (t, m, cost, n)) in c.ranked.iter().enumerate() {
            let _ = writeln!(
                cells,
                "{},{},{},{},{},{t},{m},{cost},{n}",
                c.strategy,
                c.robots,
                c.grid.join(";"),
                c.challenge,
                i + 1
            );
        }
    }
    write_atomic(&out.join("borda_cells.csv"), cells.as_bytes())
}

/// The Borda tables and the cells as Markdown.
fn render(report: &BordaReport, refs: &[(u32, Vec<String>, String, f64)]) -> String {
    let mut s = String::new();
    let tables = report
        .per_strategy
        .iter()
        .map(|(n, t, b)| (n.as_str(), t, *b))
        .chain(std::iter::once((
            "all strategies",
            &report.overall.0,
            report.overall.1,
        )));
    for (strategy, table, share) in tables {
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
                "\nwinner ({strategy}): {} with {} points; still wins in {:.1}% of bootstrap resamples",
                w.candidate,
                w.points,
                100.0 * share
            );
        }
    }
    let _ = writeln!(
        s,
        "\n### Cells (mean delivered; p-values first vs second: paired t, Welch t)\n"
    );
    for c in &report.cells {
        let ranked: Vec<String> = c
            .ranked
            .iter()
            .map(|(t, m, _, _)| format!("{t} {m:.1}"))
            .collect();
        let p = |t: &Option<forage_lab::stats::TTest>| {
            t.as_ref()
                .map(|t| format!("{:.3}", t.p))
                .unwrap_or_else(|| "-".into())
        };
        let grid = if c.grid.is_empty() {
            String::new()
        } else {
            format!(" [{}]", c.grid.join(";"))
        };
        let reference = refs
            .iter()
            .find(|r| r.0 == c.robots && r.1 == c.grid && r.2 == c.challenge)
            .map(|r| format!(" | switching reference {:.1}", r.3))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "- {} {} robots {}{grid}: {} | p paired {} Welch {}{reference}",
            c.strategy,
            c.robots,
            c.challenge,
            ranked.join(" > "),
            p(&c.paired),
            p(&c.welch)
        );
    }
    s
}

/// Runs `borda`.
pub fn run_borda(a: BordaArgs) -> anyhow::Result<()> {
    let path = a.episodes.display().to_string();
    let text =
        std::fs::read_to_string(&a.episodes).with_context(|| format!("{path}: cannot read"))?;
    let rows = read_rank_rows(&path, &text)?;
    let grid_file = a
        .episodes
        .parent()
        .unwrap_or(Path::new("."))
        .join("grid.json");
    let spec: Option<GridSpec> = std::fs::read_to_string(&grid_file)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let seed = spec.as_ref().map(|s| s.seed).unwrap_or(2026);
    let report = borda_report(&rows, a.bootstrap, seed, a.points.as_deref());
    let refs = spec
        .as_ref()
        .map(|s| references(&rows, s))
        .unwrap_or_default();
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{}", render(&report, &refs));
    }
    Ok(())
}

/// Runs `merge`.
pub fn run_merge(a: MergeArgs) -> anyhow::Result<()> {
    let mut spec: Option<GridSpec> = None;
    let mut lines: Vec<String> = Vec::new();
    let mut timing_lines: Vec<String> = Vec::new();
    let (mut header, mut timing_header) = (String::new(), String::new());
    for d in &a.dirs {
        let g = d.join("grid.json");
        let s: GridSpec = serde_json::from_str(
            &std::fs::read_to_string(&g)
                .with_context(|| format!("{}: cannot read", g.display()))?,
        )
        .with_context(|| format!("{}: not a forage grid.json", g.display()))?;
        if let Some(first) = &spec
            && *first != s
        {
            anyhow::bail!(
                "{}: a shard of another sweep (its grid differs from {})",
                g.display(),
                a.dirs[0].display()
            );
        }
        spec = Some(s);
        for (file, dst, hdr) in [
            ("episodes.csv", &mut lines, &mut header),
            ("timings.csv", &mut timing_lines, &mut timing_header),
        ] {
            let p = d.join(file);
            let text = std::fs::read_to_string(&p).with_context(|| {
                format!(
                    "{}: missing: finish that shard first (sweep --resume)",
                    p.display()
                )
            })?;
            let mut it = text.lines();
            *hdr = it.next().unwrap_or_default().to_string();
            dst.extend(it.map(str::to_string));
        }
    }
    let spec = spec.ok_or_else(|| anyhow::anyhow!("merge: no folders given"))?;
    let expected = spec.episodes()?.len();
    let ngrid = spec.grid.len();
    let mut keys: Vec<String> = lines.iter().map(|l| line_key(l, ngrid)).collect();
    keys.sort();
    keys.dedup();
    if keys.len() != expected {
        anyhow::bail!(
            "merge: the shards hold {} of the grid's {expected} episodes; a shard is missing",
            keys.len()
        );
    }
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create", a.out.display()))?;
    write_sorted(
        &format!("{header}\n{}\n", lines.join("\n")),
        &a.out.join("episodes.csv"),
        5 + ngrid,
    )?;
    write_sorted(
        &format!("{timing_header}\n{}\n", timing_lines.join("\n")),
        &a.out.join("timings.csv"),
        5 + ngrid,
    )?;
    write_atomic(
        &a.out.join("grid.json"),
        serde_json::to_string_pretty(&spec)?.as_bytes(),
    )?;
    for f in ["scenario.toml", "provenance.txt"] {
        if let Ok(t) = std::fs::read(a.dirs[0].join(f)) {
            write_atomic(&a.out.join(f), &t)?;
        }
    }
    let msg = rank_and_write(&a.out, &spec, a.bootstrap, a.points.as_deref())?;
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{msg}");
    }
    Ok(())
}
