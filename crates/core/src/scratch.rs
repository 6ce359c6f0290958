//! A scratch folder, removed with everything in it when it is dropped: the temporary folders
//! of forage's tests (a test that fails or panics removes its folder too, as it unwinds).

use std::ffi::OsStr;
use std::ops::Deref;
use std::path::{Path, PathBuf};

/// A folder under the system's temporary folder, named `forage-{name}-{process id}`, removed
/// when dropped. It reads as a [`Path`].
#[derive(Debug)]
pub struct Scratch {
    path: PathBuf,
}

impl Scratch {
    /// An empty folder: whatever was left under its name is removed first.
    ///
    /// # Panics
    /// When the folder cannot be made (a test's set-up).
    pub fn new(name: &str) -> Scratch {
        let s = Scratch::absent(name);
        std::fs::create_dir_all(&s.path)
            .unwrap_or_else(|e| panic!("scratch folder {}: {e}", s.path.display()));
        s
    }

    /// The folder's name with nothing there (for a command that makes the folder itself).
    pub fn absent(name: &str) -> Scratch {
        let path = std::env::temp_dir().join(format!("forage-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        Scratch { path }
    }

    /// The folder's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

impl Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<OsStr> for Scratch {
    fn as_ref(&self) -> &OsStr {
        self.path.as_os_str()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scratch_folder_is_made_empty_and_removed_when_dropped() {
        let s = Scratch::new("scratch-test");
        std::fs::write(s.join("a.txt"), "x").expect("write");
        std::fs::create_dir_all(s.join("sub")).expect("sub");
        let path = s.path().to_path_buf();
        assert!(path.join("a.txt").exists());
        drop(s);
        assert!(!path.exists(), "removed");
        // Left over by a killed run: emptied.
        std::fs::create_dir_all(&path).expect("left over");
        std::fs::write(path.join("old.txt"), "x").expect("write");
        let s = Scratch::new("scratch-test");
        assert!(!s.join("old.txt").exists());
        let absent = Scratch::absent("scratch-test");
        assert!(!absent.exists());
    }
}
