//! Writing result files atomically: a temporary file in the same folder, renamed into place.

use std::path::Path;

/// Writes `bytes` to `path` through a temporary sibling file and a rename, so that a failed
/// run never leaves a half-written result file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    Ok(forage_lab::output::write_atomic(path, bytes)?)
}

/// Checks that a result file can be created in its folder before any work starts.
pub fn check_writable(path: &Path) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        anyhow::bail!(
            "{}: the folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}
