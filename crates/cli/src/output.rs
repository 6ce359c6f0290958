//! Writing result files atomically: a temporary file in the same folder, renamed into place.

use std::path::Path;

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
