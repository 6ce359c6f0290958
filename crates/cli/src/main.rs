//! forage-cli: the command-line front end over forage-core and forage-lab (run, calibrate,
//! detect, sweep, borda, merge, bench, curves, optimum).

mod bench_cmd;
mod borda_cmd;
mod calibrate_cmd;
mod curves_cmd;
mod detect_cmd;
mod optimum_cmd;
mod output;
mod refusal;
mod reproduce_cmd;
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
    Borda(borda_cmd::BordaArgs),
    /// Join the outputs of sweep shards (--shard K/N) into one sweep folder.
    Merge(borda_cmd::MergeArgs),
    /// The optimal distribution of a team over regions of given rates, from a curves CSV.
    Optimum(optimum_cmd::OptimumArgs),
    /// Diminishing-returns curves: f(r) and s(r) per production rate (one room alone) or for a partition arena
    Curves(curves_cmd::CurvesArgs),
    /// Robot-steps per second per core on a fixed episode set, and parallel efficiency.
    Bench(bench_cmd::BenchArgs),
    /// The thesis's experiments (experiments/*.toml): run as sweep folders, each table in the thesis's layout (report.md).
    Reproduce(reproduce_cmd::ReproduceArgs),
}

fn main() {
    if let Some(message) = non_utf8_argument(std::env::args_os().skip(1)) {
        fail(&message);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => usage_error(e),
    };
    let result = match cli.command {
        Command::Run(a) => run_cmd::run(a),
        Command::Calibrate(a) => calibrate_cmd::run(a),
        Command::Detect(a) => detect_cmd::run(a),
        Command::Sweep(a) => sweep_cmd::run(a),
        Command::Borda(a) => borda_cmd::run_borda(a),
        Command::Merge(a) => borda_cmd::run_merge(a),
        Command::Bench(a) => bench_cmd::run(a),
        Command::Optimum(a) => optimum_cmd::run(a),
        Command::Curves(a) => curves_cmd::run(a),
        Command::Reproduce(a) => reproduce_cmd::run(a),
    };
    if let Err(e) = result {
        if let Some(v) = e.downcast_ref::<sweep_cmd::VerifyFailed>() {
            report_and_exit(&v.0, 1);
        }
        fail(&one_line_error(&e));
    }
}

/// The error as one line; a refused value names where it came from in the CLI's words
/// ([`refusal::render`]).
/// The refusal of the first argument that is not UTF-8 text, naming its flag: every value
/// forage takes (a path too) is recorded as text in its result files.
fn non_utf8_argument(args: impl Iterator<Item = std::ffi::OsString>) -> Option<String> {
    let mut flag: Option<String> = None;
    for (i, a) in args.enumerate() {
        match a.to_str() {
            Some(t) => flag = t.starts_with("--").then(|| t.to_string()),
            None => {
                let lossy = a.to_string_lossy();
                let shown = match (lossy.strip_prefix("--"), &flag) {
                    (Some(rest), _) => format!("--{}", rest.split('=').next().unwrap_or(rest)),
                    (None, Some(f)) => f.clone(),
                    (None, None) => format!("argument {}", i + 1),
                };
                return Some(format!(
                    "{shown}: the value {lossy:?} is not UTF-8 text; forage takes only UTF-8 arguments (paths too)"
                ));
            }
        }
    }
    None
}

fn one_line_error(e: &anyhow::Error) -> String {
    if let Some(r) = refusal::find(e) {
        return refusal::render(r);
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
    report_and_exit(message, 2)
}

/// Prints `error: message` as one line, every control character escaped (a newline or an
/// escape sequence in a value or a path reaches the terminal as `\n`, `\u{1b}`), and exits.
fn report_and_exit(message: &str, code: i32) -> ! {
    #[expect(
        clippy::print_stderr,
        reason = "the binary reports its error on stderr"
    )]
    {
        eprintln!("error: {}", escape_controls(message));
    }
    std::process::exit(code)
}

/// `text` with every control character written as an escape.
fn escape_controls(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use forage_core::{Origin, OverrideKind};

    /// The error of the command line `args` (after `forage-cli`), run as `main` runs it.
    fn error_of(args: &[&str]) -> anyhow::Error {
        let cli = Cli::try_parse_from(std::iter::once("forage-cli").chain(args.iter().copied()))
            .expect("the command line parses");
        let result = match cli.command {
            Command::Run(a) => run_cmd::run(a),
            Command::Sweep(a) => sweep_cmd::run(a),
            Command::Borda(a) => borda_cmd::run_borda(a),
            _ => panic!("not a case of this test"),
        };
        result.expect_err("refused")
    }

    fn scratch(name: &str) -> forage_core::scratch::Scratch {
        forage_core::scratch::Scratch::new(&format!("cli-origin-{name}"))
    }

    #[test]
    fn each_refusal_surfaces_with_the_origin_of_its_value() {
        // A flag's value.
        let e = error_of(&["run", "--robots", "0"]);
        let r = refusal::find(&e).expect("a refusal");
        assert_eq!((&r.origin, r.key.as_str()), (&Origin::Option, "robots"));
        assert_eq!(r.allowed, vec!["1 to 100000 robots".to_string()]);
        assert!(
            one_line_error(&e).starts_with("--robots = 0 "),
            "{}",
            one_line_error(&e)
        );

        // A key of a scenario file.
        let d = scratch("file");
        let file = d.join("bad.toml");
        std::fs::write(
            &file,
            "name = \"s\"\nsteps = 10\nrobots = 2\n[robot]\nspeed = -1\n",
        )
        .expect("write");
        let source = file.display().to_string();
        let e = error_of(&["run", "--scenario", &source]);
        let r = refusal::find(&e).expect("a refusal");
        assert_eq!(
            r.origin,
            Origin::ScenarioFile {
                source: source.clone()
            }
        );
        assert_eq!(r.key, "robot.speed");
        assert_eq!(r.allowed, vec!["[0.0001, 0.2]".to_string()]);
        assert!(one_line_error(&e).starts_with(&format!("{source}: `robot.speed` = -1 ")));

        // A value of a --grid dimension.
        let out = d.join("o");
        let out_s = out.display().to_string();
        let e = error_of(&["sweep", "--grid", "comms.loss=0.5,1.5", "--out", &out_s]);
        let r = refusal::find(&e).expect("a refusal");
        assert_eq!(
            r.origin,
            Origin::Override {
                kind: OverrideKind::Grid,
                text: "comms.loss=1.5".into(),
                source: "built-in:partition-sweep".into(),
            }
        );
        assert_eq!(r.key, "comms.loss");
        assert!(
            !r.allowed.is_empty() && r.allowed[0].contains("[0, 1]"),
            "{r:?}"
        );
        assert!(
            one_line_error(&e).starts_with(
                "--grid comms.loss=1.5 (on built-in:partition-sweep): `comms.loss` = 1.5"
            ),
            "{}",
            one_line_error(&e)
        );
        assert!(!out.exists(), "nothing was created");

        // A row of a CSV file.
        let csv = d.join("episodes.csv");
        std::fs::write(
            &csv,
            "challenge,robots,strategy,topology,rep,delivered,mean_degree\n\
             x,4,greedy,ring,0,12,1\nx,4,greedy,ring,1,abc,1\n",
        )
        .expect("write");
        let path = csv.display().to_string();
        let e = error_of(&["borda", &path]);
        let r = refusal::find(&e).expect("a refusal");
        assert_eq!(
            r.origin,
            Origin::CsvRow {
                path: path.clone(),
                line: 3
            }
        );
        assert_eq!(r.key, "delivered");
        assert_eq!(
            one_line_error(&e),
            format!("{path}:3: `delivered` = \"abc\" is not a number; allowed: a number")
        );
        std::fs::remove_dir_all(&d).ok();
    }
}
