//! The lock of a sweep folder: one process at a time runs, resumes, verifies or finalises it.
//!
//! The lock is a kernel lock (flock(2), `File::try_lock`) on the file `lock` in the folder,
//! so it goes when its holder goes, however it ends: a killed process, a crash or a power cut
//! leave nothing to take over. The file's text (`forage-lock 2 pid P host H`) is only the
//! message for a held lock; an empty or foreign text does not block anything. The file stays
//! in the folder (removing it would let two processes lock two different files of one name).
//!
//! A lock written by an older forage (`pid P host H`, a lock made by create-new, not a kernel
//! lock) is honoured while its process lives on this host: that process does not take the
//! kernel lock, so it is refused by its text; a dead one's is taken over.

use std::io::{Read as _, Seek as _, Write as _};
use std::path::Path;

use crate::error::LabError;

/// The lock file's name in a sweep folder.
pub const LOCK: &str = "lock";

/// The first word of a lock this version writes.
const MARK: &str = "forage-lock";

/// A held lock; released when dropped (or when the process ends, however it ends).
#[derive(Debug)]
pub struct FolderLock {
    file: std::fs::File,
}

/// This machine's host name (`unknown-host` when it cannot be read).
pub fn host() -> String {
    forage_core::files::read_text(Path::new("/proc/sys/kernel/hostname"), 4096)
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty() && !h.contains(char::is_whitespace))
        .unwrap_or_else(|| "unknown-host".into())
}

/// Whether process `pid` of this host is alive. Where that cannot be known (no `/proc`), a
/// holder is taken to be alive.
fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return true;
    }
    proc.join(pid.to_string()).exists()
}

/// A lock file's text: (whether this version wrote it, pid, host).
fn parse(text: &str) -> (bool, Option<u32>, String) {
    let mut words = text.split_whitespace().peekable();
    let ours = words.peek() == Some(&MARK);
    if ours {
        words.next();
        words.next();
    }
    match (words.next(), words.next(), words.next(), words.next()) {
        (Some("pid"), Some(pid), Some("host"), Some(host)) => {
            (ours, pid.parse().ok(), host.to_string())
        }
        _ => (ours, None, String::new()),
    }
}

/// At most 4 KiB of the open lock file's text (its holder's words).
fn text_of(file: &mut std::fs::File) -> String {
    let mut bytes = Vec::new();
    let _ = file.rewind();
    let _ = (&mut *file).take(4096).read_to_end(&mut bytes);
    String::from_utf8_lossy(&bytes).into_owned()
}

impl FolderLock {
    /// Takes the lock of the folder `dir` (making its lock file if there is none), or says who
    /// holds it. Never waits.
    pub fn acquire(dir: &Path) -> Result<FolderLock, LabError> {
        let path = dir.join(LOCK);
        if let Ok(m) = std::fs::symlink_metadata(&path) {
            let kind = if m.file_type().is_symlink() {
                Some("a symbolic link")
            } else {
                forage_core::files::kind_of(&m)
            };
            if let Some(kind) = kind {
                return Err(LabError::folder(
                    &path,
                    format!("is {kind}; a sweep folder's lock is a regular file (remove it)"),
                ));
            }
        }
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| LabError::io(&path, format!("cannot open the lock: {e}")))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let (_, pid, holder) = parse(&text_of(&mut file));
                let who = match pid {
                    Some(pid) => format!("pid {pid} on host {holder}"),
                    None => "another process".to_string(),
                };
                return Err(LabError::folder(
                    dir,
                    format!("is in use by {who}; wait for it to finish"),
                ));
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(LabError::io(&path, format!("cannot lock: {e}")));
            }
        }
        let (ours, pid, holder) = parse(&text_of(&mut file));
        if !ours && let Some(pid) = pid {
            let here = host();
            if holder != here || alive(pid) {
                return Err(LabError::folder(
                    dir,
                    format!(
                        "is in use by pid {pid} on host {holder}, an older forage (its lock is \
                         not a kernel lock); wait for it to finish, or remove {} if that \
                         process is gone",
                        path.display()
                    ),
                ));
            }
        }
        let me = format!("{MARK} 2 pid {} host {}\n", std::process::id(), host());
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| file.write_all(me.as_bytes()))
            .and_then(|()| file.sync_all())
            .map_err(|e| LabError::io(&path, format!("cannot write the lock: {e}")))?;
        Ok(FolderLock { file })
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // The text goes first, so that nobody is named as a holder once it is released.
        let _ = self.file.set_len(0);
        let _ = self.file.unlock();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> forage_core::scratch::Scratch {
        forage_core::scratch::Scratch::new(&format!("lock-{name}"))
    }

    #[test]
    fn one_holder_at_a_time_and_released_on_drop() {
        let d = temp("one");
        let held = FolderLock::acquire(&d).expect("first");
        let e = FolderLock::acquire(&d).expect_err("second").to_string();
        assert!(
            e.contains(&format!("pid {}", std::process::id())) && e.contains("host"),
            "{e}"
        );
        drop(held);
        assert_eq!(std::fs::read_to_string(d.join(LOCK)).expect("kept"), "");
        FolderLock::acquire(&d).expect("again after release");
    }

    #[test]
    fn an_empty_or_dead_lock_is_free_and_a_live_old_one_is_honoured() {
        let d = temp("stale");
        std::fs::write(d.join(LOCK), "").expect("empty");
        drop(FolderLock::acquire(&d).expect("an empty lock is free"));
        std::fs::write(d.join(LOCK), "garbage").expect("garbage");
        drop(FolderLock::acquire(&d).expect("a foreign text is free"));
        // An older forage's lock of a dead process (a pid above Linux's pid_max, 2^22).
        std::fs::write(d.join(LOCK), format!("pid 4194304000 host {}\n", host())).expect("old");
        drop(FolderLock::acquire(&d).expect("taken over"));
        // A live older forage of this host (this very process) or of another host: refused.
        std::fs::write(
            d.join(LOCK),
            format!("pid {} host {}\n", std::process::id(), host()),
        )
        .expect("old live");
        let e = FolderLock::acquire(&d).expect_err("live").to_string();
        assert!(e.contains("an older forage"), "{e}");
        std::fs::write(d.join(LOCK), "pid 1 host some-other-machine\n").expect("foreign");
        let e = FolderLock::acquire(&d).expect_err("foreign").to_string();
        assert!(e.contains("pid 1 on host some-other-machine"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_lock_that_is_not_a_regular_file_is_refused() {
        let d = temp("kinds");
        std::os::unix::fs::symlink("/dev/zero", d.join(LOCK)).expect("link");
        let e = FolderLock::acquire(&d).expect_err("a link").to_string();
        assert!(e.contains("is a symbolic link"), "{e}");
    }
}
