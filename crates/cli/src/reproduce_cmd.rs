//! `forage-cli reproduce`: the thesis's experiments (`experiments/*.toml`, built in), run as
//! sweep folders under `--out` and reported in the thesis's layouts (`report.md`, a CSV per
//! table), with the figures of each sweep folder through the Python report where it is
//! installed.

use std::path::{Path, PathBuf};
use std::process::Command;

use clap::{Args, ValueEnum};
use forage_lab::reproduce::{Programme, estimate_s, experiments, list, run_programme};

/// Whether to draw the figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Figures {
    /// Where `python3 -m forage.report` can run.
    Auto,
    /// Always (an error where Python's forage is missing).
    On,
    /// Never.
    Off,
}

/// Arguments of `reproduce`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ReproduceArgs {
    /// Experiments: built-in names (`--list`) or paths to experiment files; default: every
    /// built-in one.
    names: Vec<String>,
    /// The output folder (a rerun with the same folder resumes what is missing).
    #[arg(long, default_value = "runs/reproduce")]
    out: PathBuf,
    /// Replicates of every sweep, curve point and series in place of the thesis's (a quick look).
    #[arg(long)]
    reps: Option<u64>,
    /// List the experiments, the thesis tables each mirrors, its episodes and estimated time.
    #[arg(long)]
    list: bool,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Borda points by rank in place of the thesis's (4/3/2/0/0 for five candidates, 3/2/1/0
    /// for four).
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
    /// A TOML file of published values to set beside forage's (docs/guide/reproduce.md).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// The figures of each sweep folder, through `python3 -m forage.report` (`FORAGE_PYTHON`
    /// names another interpreter).
    #[arg(long, value_enum, default_value_t = Figures::Auto)]
    figures: Figures,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
}

fn python() -> String {
    std::env::var("FORAGE_PYTHON").unwrap_or_else(|_| "python3".to_string())
}

/// Whether `python -m forage.report` can run here.
fn has_report() -> bool {
    Command::new(python())
        .args(["-c", "import forage.report"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Draws the figures of `folders` (relative to `out`) into `out/figures/`.
fn draw(out: &Path, folders: &[PathBuf]) -> anyhow::Result<usize> {
    let mut n = 0;
    for f in folders {
        let target = out.join("figures").join(f);
        let status = Command::new(python())
            .args(["-m", "forage.report"])
            .arg(out.join(f))
            .arg("--out")
            .arg(&target)
            .status()?;
        if !status.success() {
            anyhow::bail!(
                "{} -m forage.report {} failed ({status}); the report and its tables are written \
                 ({}); --figures off skips the figures",
                python(),
                out.join(f).display(),
                out.join("report.md").display()
            );
        }
        n += 1;
    }
    Ok(n)
}

/// Runs `reproduce`.
pub fn run(a: ReproduceArgs) -> anyhow::Result<()> {
    let chosen = experiments(&a.names)?;
    if a.list {
        let listed = list(&chosen, a.reps)?;
        let mut s = String::from(
            "| experiment | mirrors | title | episodes | robot-steps | estimated |\n|---|---|---|---:|---:|---:|\n",
        );
        let (mut eps, mut steps) = (0, 0.0);
        for l in &listed {
            s.push_str(&format!(
                "| {} | {} | {} | {} | {:.0} M | {:.0} s |\n",
                l.name,
                l.mirrors,
                l.title,
                l.episodes,
                l.robot_steps / 1e6,
                estimate_s(l.robot_steps)
            ));
            eps += l.episodes;
            steps += l.robot_steps;
        }
        s.push_str(&format!(
            "| all | | | {eps} | {:.0} M | {:.0} s |\n\nestimated at {:.0} M robot-steps/s per core on {} cores\n",
            steps / 1e6,
            estimate_s(steps),
            forage_lab::reproduce::ROBOT_STEPS_PER_CORE_S / 1e6,
            std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
        ));
        crate::output::emit(&s)?;
        return Ok(());
    }
    let figures = match a.figures {
        Figures::Off => false,
        Figures::On => true,
        Figures::Auto => has_report(),
    };
    let programme = Programme {
        out: a.out.clone(),
        reps: a.reps,
        jobs: a.jobs,
        points: a.points.clone(),
        reference: a.reference.clone(),
    };
    let quiet = a.quiet;
    let log = move |line: &str| {
        if !quiet {
            #[expect(clippy::print_stderr, reason = "progress")]
            {
                eprintln!("reproduce: {line}");
            }
        }
    };
    let done = run_programme(&chosen, &programme, &log)?;
    let mut s = String::new();
    let mut total = 0.0;
    for e in &done.experiments {
        s.push_str(&format!(
            "{}: {} episodes ({} run now) in {:.1} s\n",
            e.name, e.episodes, e.ran, e.wall_s
        ));
        total += e.wall_s;
    }
    s.push_str(&format!(
        "report: {} ({} experiments in {total:.1} s; tables as CSV in each experiment's folder, wall times in {})\n",
        done.report_path.display(),
        done.experiments.len(),
        a.out.join("timings.csv").display()
    ));
    if figures {
        let folders: Vec<PathBuf> = done
            .experiments
            .iter()
            .flat_map(|e| e.folders.iter().cloned())
            .collect();
        let n = draw(&a.out, &folders)?;
        s.push_str(&format!(
            "figures: {n} sweep folders drawn into {}\n",
            a.out.join("figures").display()
        ));
    } else if a.figures == Figures::Auto {
        s.push_str("figures: none (python3 -m forage.report is not installed here; the tables are complete without it)\n");
    }
    crate::output::emit(&s)?;
    Ok(())
}
