//! What the CLI prints: a command's output, a sweep's progress lines; and result files written
//! atomically (a temporary file in the same folder, renamed into place).

use std::io::{IsTerminal as _, Write as _};
use std::path::Path;
use std::time::Instant;

use forage_lab::folder::Progress;

/// Prints a command's output on standard output. A reader that stopped reading (`| head`) ends
/// the output quietly: the command's work is done and its files written; only the rest of the
/// text is not wanted. Any other write error is reported.
pub fn emit(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::anyhow!("writing the output: {e}"))
        }
        _ => Ok(()),
    }
}

/// Writes `bytes` to `path` through a temporary sibling file and a rename, so that a failed
/// run never leaves a half-written result file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    Ok(forage_lab::io::output::write_atomic(path, bytes)?)
}

/// Checks, before any work starts, that each result file can be written where it is given
/// (a new path or a regular file in an existing folder; see `forage_lab::io::output`) and that no
/// file is given for two outputs. `outputs` are (flag, path).
pub fn check_outputs(outputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    for (flag, p) in outputs {
        forage_lab::io::output::output_target(p).map_err(|e| anyhow::anyhow!("{flag}: {e}"))?;
    }
    Ok(forage_lab::io::output::distinct_outputs(outputs)?)
}

/// The progress lines of a sweep's run (none when `quiet`), timed from `start`.
pub fn sweep_progress(quiet: bool, start: Instant) -> impl Fn(Progress) + Sync {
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
