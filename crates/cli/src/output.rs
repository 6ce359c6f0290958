//! Writing result files atomically: a temporary file in the same folder, renamed into place.

use std::io::Write as _;
use std::path::Path;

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
    Ok(forage_lab::output::write_atomic(path, bytes)?)
}

/// Checks, before any work starts, that each result file can be written where it is given
/// (a new path or a regular file in an existing folder; see `forage_lab::output`) and that no
/// file is given for two outputs. `outputs` are (flag, path).
pub fn check_outputs(outputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    for (flag, p) in outputs {
        forage_lab::output::output_target(p).map_err(|e| anyhow::anyhow!("{flag}: {e}"))?;
    }
    Ok(forage_lab::output::distinct_outputs(outputs)?)
}
