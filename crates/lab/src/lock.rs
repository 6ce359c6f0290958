//! The lock of a sweep folder: one process at a time runs, resumes or finalises it.
//!
//! The lock is a file `lock` in the folder, made with create-new (atomic on every local file
//! system), holding the holder's pid and host. A lock of this host whose process is gone is
//! stale and taken over; a live holder, or any holder on another host, is refused with its
//! pid and host named. The lock goes when its [`FolderLock`] is dropped.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::error::LabError;

/// The lock file's name in a sweep folder.
pub const LOCK: &str = "lock";

/// A held lock; released (its file removed) on drop.
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
}

/// This machine's host name (`unknown-host` when it cannot be read).
pub fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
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

impl FolderLock {
    /// Takes the lock of the folder `dir`, or says who holds it.
    pub fn acquire(dir: &Path) -> Result<FolderLock, LabError> {
        let path = dir.join(LOCK);
        let me = format!("pid {} host {}\n", std::process::id(), host());
        for _ in 0..3 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    f.write_all(me.as_bytes())
                        .and_then(|()| f.sync_all())
                        .map_err(|e| LabError::io(&path, e))?;
                    return Ok(FolderLock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    let (pid, holder_host) = parse(&text);
                    let here = host();
                    match pid {
                        Some(pid) if holder_host == here && !alive(pid) => {
                            // Stale: its process is gone. Take it over.
                            std::fs::remove_file(&path).map_err(|e| LabError::io(&path, e))?;
                        }
                        Some(pid) => {
                            return Err(LabError::folder(
                                dir,
                                format!(
                                    "is in use by pid {pid} on host {holder_host}; wait for it to \
                                     finish, or remove {} if that process is gone",
                                    path.display()
                                ),
                            ));
                        }
                        None => {
                            return Err(LabError::folder(
                                &path,
                                "is not a lock this version wrote; remove it if no sweep runs here",
                            ));
                        }
                    }
                }
                Err(e) => return Err(LabError::io(&path, format!("cannot make the lock: {e}"))),
            }
        }
        Err(LabError::folder(
            dir,
            "its lock keeps changing hands; try again",
        ))
    }
}

/// (pid, host) of a lock file's text.
fn parse(text: &str) -> (Option<u32>, String) {
    let mut words = text.split_whitespace();
    match (words.next(), words.next(), words.next(), words.next()) {
        (Some("pid"), Some(pid), Some("host"), Some(host)) => (pid.parse().ok(), host.to_string()),
        _ => (None, String::new()),
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("forage-lock-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp");
        d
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
        assert!(!d.join(LOCK).exists());
        FolderLock::acquire(&d).expect("again after release");
    }

    #[test]
    fn a_stale_lock_of_this_host_is_taken_over_and_another_hosts_is_refused() {
        let d = temp("stale");
        // A pid far above any live one (Linux's pid_max is at most 2^22).
        std::fs::write(d.join(LOCK), format!("pid 4194304000 host {}\n", host())).expect("stale");
        let held = FolderLock::acquire(&d).expect("taken over");
        drop(held);
        std::fs::write(d.join(LOCK), "pid 1 host some-other-machine\n").expect("foreign");
        let e = FolderLock::acquire(&d).expect_err("foreign").to_string();
        assert!(e.contains("pid 1 on host some-other-machine"), "{e}");
        std::fs::write(d.join(LOCK), "garbage").expect("garbage");
        assert!(FolderLock::acquire(&d).is_err());
    }
}
