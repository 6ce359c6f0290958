//! forage-cli: the command-line front end over forage-core and forage-lab (run, calibrate,
//! detect, sweep, borda, merge, bench, curves, optimum).

mod bench_cmd;
mod calibrate_cmd;
mod curves_cmd;
mod detect_cmd;
mod optimum_cmd;
mod output;
mod run_cmd;
mod sweep_cmd;

use clap::{Parser, Subcommand};

/// forage: a high-throughput swarm-robot foraging simulator.
#[derive(Parser, Debug)]
#[command(name = "forage-cli", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one episode and print its summary.
    Run(run_cmd::RunArgs),
    /// Print the calibration table of a built-in scenario (CALIBRATION.md).
    Calibrate(calibrate_cmd::CalibrateArgs),
    /// Measure Gama's change detection: delay and false-detection rate.
    Detect(detect_cmd::DetectArgs),
    /// Run the topology sweep (strategies x structures x team sizes x replicates) and rank the structures (Borda).
    Sweep(sweep_cmd::SweepArgs),
    /// Recompute the Borda ranking from an episodes.csv.
    Borda(sweep_cmd::BordaArgs),
    /// Join the outputs of sweep shards (--shard K/N) into one sweep folder.
    Merge(sweep_cmd::MergeArgs),
    /// The optimal distribution of a team over regions of given rates, from a curves CSV.
    Optimum(optimum_cmd::OptimumArgs),
    /// Diminishing-returns curves: f(r) and s(r) per production rate (one room alone) or for a partition arena
    Curves(curves_cmd::CurvesArgs),
    /// Robot-steps per second per core on a fixed episode set, and parallel efficiency.
    Bench(bench_cmd::BenchArgs),
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => usage_error(e),
    };
    let result = match cli.command {
        Command::Run(a) => run_cmd::run(a),
        Command::Calibrate(a) => calibrate_cmd::run(a),
        Command::Detect(a) => detect_cmd::run(a),
        Command::Sweep(a) => sweep_cmd::run(a),
        Command::Borda(a) => sweep_cmd::run_borda(a),
        Command::Merge(a) => sweep_cmd::run_merge(a),
        Command::Bench(a) => bench_cmd::run(a),
        Command::Optimum(a) => optimum_cmd::run(a),
        Command::Curves(a) => curves_cmd::run(a),
    };
    if let Err(e) = result {
        fail(&one_line_error(&e));
    }
}

/// The error as one line; a library option error names its flag.
fn one_line_error(e: &anyhow::Error) -> String {
    for cause in e.chain() {
        if let Some(forage_lab::LabError::Invalid {
            key,
            message,
            allowed,
        }) = cause.downcast_ref::<forage_lab::LabError>()
        {
            let flag = match *key {
                "grid" => "the sweep grid".to_string(),
                k => format!("--{}", k.replace('_', "-")),
            };
            return format!("{flag} {message}; allowed: {allowed}");
        }
    }
    let text = format!("{e:#}");
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A command-line error from clap as one line (help and version print as clap prints them).
fn usage_error(e: clap::Error) -> ! {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit()
    }
    let text = e.render().to_string();
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("bad command line");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    fail(&format!("{first} (see --help)"))
}

fn fail(message: &str) -> ! {
    #[expect(
        clippy::print_stderr,
        reason = "the binary reports its error on stderr"
    )]
    {
        eprintln!("error: {message}");
    }
    std::process::exit(2)
}
