//! `forage-example-plugins DIR [REPS] [STEPS]`: runs the example grid (a user strategy and
//! topology beside built-in ones) into the sweep folder DIR and prints its Borda tables.

use std::path::PathBuf;
use std::process::ExitCode;

#[expect(
    clippy::print_stdout,
    clippy::print_stderr,
    reason = "a command-line program: its output and its errors"
)]
fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(dir) = args.next().map(PathBuf::from) else {
        eprintln!("usage: forage-example-plugins DIR [REPS] [STEPS]");
        return ExitCode::from(2);
    };
    let number = |a: Option<String>, default: u64| a.map_or(Ok(default), |s| s.parse::<u64>());
    let (Ok(reps), Ok(steps)) = (number(args.next(), 5), number(args.next(), 5_000)) else {
        eprintln!("REPS and STEPS must be whole numbers");
        return ExitCode::from(2);
    };
    match forage_example_plugins::sweep(&dir, reps, steps, 0) {
        Ok(md) => {
            print!("{md}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
