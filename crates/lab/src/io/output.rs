//! Result files are written whole or not at all, and only where a result file belongs.
//!
//! A result path must be a new path or a regular file; a symlink is followed to its target,
//! and the temporary file is made beside the target, so the link survives and points at the
//! new file. A folder, a device, a pipe, a socket, or a path whose folder does not exist is
//! refused before anything is written. The temporary file and its folder are synced before and after the
//! rename; a failed sync is an error.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::LabError;

/// The temporary file a result file is written to before it is renamed into place: a hidden
/// sibling in the same folder, named after the file and this process.
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    folder_of(path).join(format!(".{name}.tmp-{}", std::process::id()))
}

/// The folder `path` is in (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

fn refused(path: &Path, message: impl Into<String>) -> LabError {
    LabError::Io {
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// What kind of file `meta` is, in words, when it is not a regular file.
fn not_regular(meta: &std::fs::Metadata) -> Option<&'static str> {
    forage_core::files::kind_of(meta)
}

/// Where a result file given as `path` is written: `path` itself, or the file a symlink
/// points to (which may be new). Refuses a path that is (or links to) a folder, a device, a
/// pipe or a socket, and a path (or link target) whose folder does not exist.
pub fn output_target(path: &Path) -> Result<PathBuf, LabError> {
    // What the kernel finds at the path first: a link the kernel resolves but a path cannot
    // (`/dev/stdout` -> `/proc/self/fd/1` -> `pipe:[...]`) is a pipe, not a missing file.
    if let Ok(m) = std::fs::metadata(path)
        && let Some(kind) = not_regular(&m)
    {
        return Err(refused(
            path,
            format!("is {kind}; result files are written only to regular files or new paths"),
        ));
    }
    let target = follow_links(path)?;
    match std::fs::metadata(&target) {
        Ok(m) => {
            if let Some(kind) = not_regular(&m) {
                return Err(refused(
                    path,
                    format!(
                        "is {kind}; result files are written only to regular files or new paths"
                    ),
                ));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dir = folder_of(&target);
            if !dir.is_dir() {
                return Err(refused(
                    path,
                    format!("the folder {} does not exist", dir.display()),
                ));
            }
        }
        Err(e) => return Err(refused(path, e.to_string())),
    }
    Ok(target)
}

/// The path a chain of symlinks from `path` ends at (`path` itself when it is no link); the
/// end need not exist. Relative links are taken from the link's folder.
fn follow_links(path: &Path) -> Result<PathBuf, LabError> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p).map_err(|e| refused(path, e.to_string()))?;
                p = if to.is_absolute() {
                    to
                } else {
                    folder_of(&p).join(to)
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(refused(path, e.to_string())),
        }
    }
    Err(refused(path, "too many levels of symlinks"))
}

/// The file `path` names, for comparing two outputs: the symlink's target, made absolute
/// through its folder.
fn identity(path: &Path) -> PathBuf {
    let target = follow_links(path).unwrap_or_else(|_| path.to_path_buf());
    let dir =
        std::fs::canonicalize(folder_of(&target)).unwrap_or_else(|_| folder_of(&target).into());
    match target.file_name() {
        Some(n) => dir.join(n),
        None => dir,
    }
}

/// Refuses one file given for two outputs. `outputs` are (how the output was given, e.g.
/// `--timeseries` or `timeseries=`, its path).
pub fn distinct_outputs(outputs: &[(&str, &Path)]) -> Result<(), LabError> {
    for (i, (a, pa)) in outputs.iter().enumerate() {
        for (b, pb) in &outputs[i + 1..] {
            if identity(pa) == identity(pb) {
                return Err(refused(
                    pb,
                    format!("given for both {a} and {b}; each output needs a file of its own"),
                ));
            }
        }
    }
    Ok(())
}

/// Syncs the folder `dir` (so a rename in it is durable). Folders cannot be opened for
/// syncing everywhere; where the open fails, there is nothing to sync.
fn sync_folder(dir: &Path) -> std::io::Result<()> {
    match std::fs::File::open(dir) {
        Ok(d) => d.sync_all(),
        Err(_) => Ok(()),
    }
}

/// Moves the finished temporary file `tmp` (already written and flushed as `file`) onto
/// `target`: the file synced, the rename, the folder synced. On failure `tmp` is removed and
/// the error names `shown` (the path as the user gave it).
pub fn commit(
    file: std::fs::File,
    tmp: &Path,
    target: &Path,
    shown: &Path,
) -> Result<(), LabError> {
    let done = file
        .sync_all()
        .map_err(|e| format!("sync failed: {e}"))
        .and_then(|()| {
            drop(file);
            std::fs::rename(tmp, target).map_err(|e| e.to_string())
        })
        .and_then(|()| {
            sync_folder(folder_of(target)).map_err(|e| format!("folder sync failed: {e}"))
        });
    done.map_err(|m| {
        let _ = std::fs::remove_file(tmp);
        refused(shown, m)
    })
}

/// Makes the temporary file `tmp` for `target`, with the mode of the file it replaces (a 0600
/// result stays 0600), or the default mode for a new one.
pub fn create_temporary(tmp: &Path, target: &Path) -> std::io::Result<std::fs::File> {
    let mode = std::fs::metadata(target).ok().map(|m| m.permissions());
    let f = std::fs::File::create(tmp)?;
    if let Some(mode) = mode {
        f.set_permissions(mode)?;
    }
    Ok(f)
}

/// Writes `bytes` to `path` atomically (see the module docs). On failure nothing at `path`
/// has changed, the temporary file is removed and the error names the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), LabError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes (through a buffer), so that a large file need not
/// be held in memory whole.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), LabError> {
    let target = output_target(path)?;
    let tmp = temporary_sibling(&target);
    let file = create_temporary(&tmp, &target).and_then(|f| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
        write(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(std::io::IntoInnerError::into_error)
    });
    match file {
        Ok(f) => commit(f, &tmp, &target, path),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(refused(path, e.to_string()))
        }
    }
}

#[cfg(test)]
mod tests;
