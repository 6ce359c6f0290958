//! Result files are written whole or not at all.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::error::LabError;

/// The temporary file a result file is written to before it is renamed into place: a hidden
/// sibling in the same folder, named after the file and this process.
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    dir.join(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, synced, then
/// renamed into place. On failure the temporary file is removed and the error names the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), LabError> {
    let tmp = temporary_sibling(path);
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all().ok();
            Ok(())
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        LabError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    })
}
