//! Reading the files forage is given: only regular files, and never more than a stated size.
//!
//! A named pipe, a device, a socket or a folder in place of a file would block a read forever
//! or feed it without end (`/dev/zero`), so every file forage reads goes through
//! [`read_text`]: the path (its links followed) must be a regular file of at most `cap` bytes,
//! and what is read is checked again against the cap (a file that grows while it is read).
//!
//! **Invariant:** no read of a file named by a user, a folder or a journal can block, or take
//! more memory than its cap.

use std::io::Read as _;
use std::path::Path;

/// The size cap of a small text file: a scenario, a journal, a grid, a lock (16 MiB).
pub const TEXT_CAP: u64 = 16 << 20;

/// The size cap of a table forage wrote or reads back: `episodes.csv`, a curves file, a
/// partial file (1 GiB: a million-episode sweep's rows at about 500 bytes a row, twice over).
pub const TABLE_CAP: u64 = 1 << 30;

/// Why a file could not be read; its text names the kind of file or the cap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadError {
    /// Nothing at the path.
    NotFound,
    /// Not a regular file, or too large, or not UTF-8, or an I/O error: the reason.
    Refused(String),
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::NotFound => f.write_str("cannot read: no such file"),
            ReadError::Refused(m) => f.write_str(m),
        }
    }
}

/// What kind of non-regular file `meta` is, in words (`None` for a regular file).
pub fn kind_of(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_fifo() {
            return Some("a named pipe");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

fn human(bytes: u64) -> String {
    if bytes >= 1 << 20 {
        format!("{} MiB", bytes >> 20)
    } else {
        format!("{bytes} bytes")
    }
}

/// The regular file `path` (links followed) opened to be read, with its length: a pipe, a
/// device or a folder in its place is refused, not opened.
pub fn open_regular(path: &Path) -> Result<(std::fs::File, u64), ReadError> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(ReadError::NotFound),
        Err(e) => return Err(ReadError::Refused(format!("cannot read: {e}"))),
    };
    if let Some(kind) = kind_of(&meta) {
        return Err(ReadError::Refused(format!(
            "is {kind}; forage reads only regular files"
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => ReadError::NotFound,
        _ => ReadError::Refused(format!("cannot read: {e}")),
    })?;
    // The path may have been replaced between the look and the open.
    match file.metadata() {
        Ok(m) if m.is_file() => Ok((file, m.len())),
        Ok(m) => Err(ReadError::Refused(format!(
            "is {}; forage reads only regular files",
            kind_of(&m).unwrap_or("not a regular file")
        ))),
        Err(e) => Err(ReadError::Refused(format!("cannot read: {e}"))),
    }
}

/// The bytes of the regular file `path` (links followed), at most `cap` of them.
pub fn read_bytes(path: &Path, cap: u64) -> Result<Vec<u8>, ReadError> {
    let too_large = |n: u64| {
        ReadError::Refused(format!(
            "is {} long; at most {} are read from it",
            human(n),
            human(cap)
        ))
    };
    let (file, len) = open_regular(path)?;
    if len > cap {
        return Err(too_large(len));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError::Refused(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path` (links followed), at most `cap` bytes of it.
pub fn read_text(path: &Path, cap: u64) -> Result<String, ReadError> {
    String::from_utf8(read_bytes(path, cap)?).map_err(|e| {
        ReadError::Refused(format!(
            "is not UTF-8 text (at byte {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// [`read_text`], with a missing file read as `None`.
pub fn read_text_if_there(path: &Path, cap: u64) -> Result<Option<String>, ReadError> {
    match read_text(path, cap) {
        Ok(t) => Ok(Some(t)),
        Err(ReadError::NotFound) => Ok(None),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> crate::scratch::Scratch {
        crate::scratch::Scratch::new(&format!("files-{name}"))
    }

    #[test]
    fn regular_files_are_read_whole_and_the_rest_refused() {
        let d = scratch("kinds");
        let f = d.join("a.txt");
        std::fs::write(&f, "hello").expect("write");
        assert_eq!(read_text(&f, 5).as_deref(), Ok("hello"));
        let e = read_text(&f, 4).expect_err("over the cap").to_string();
        assert_eq!(e, "is 5 bytes long; at most 4 bytes are read from it");
        assert_eq!(read_text(&d.join("none"), 9), Err(ReadError::NotFound));
        assert_eq!(read_text_if_there(&d.join("none"), 9), Ok(None));
        let e = read_text(&d, 9).expect_err("a folder").to_string();
        assert!(e.contains("is a folder"), "{e}");
        std::fs::write(d.join("bin"), [0xff_u8, 0xfe]).expect("write");
        let e = read_text(&d.join("bin"), 9)
            .expect_err("not UTF-8")
            .to_string();
        assert!(e.contains("not UTF-8"), "{e}");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink("/dev/zero", d.join("zero")).expect("link");
            let e = read_text(&d.join("zero"), TEXT_CAP)
                .expect_err("a device")
                .to_string();
            assert!(e.contains("is a device"), "{e}");
            std::os::unix::fs::symlink(&f, d.join("link")).expect("link");
            assert_eq!(read_text(&d.join("link"), 9).as_deref(), Ok("hello"));
            let fifo = d.join("fifo");
            if std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .is_ok_and(|s| s.success())
            {
                let e = read_text(&fifo, 9).expect_err("a pipe").to_string();
                assert!(e.contains("is a named pipe"), "{e}");
            }
        }
        std::fs::remove_dir_all(&d).ok();
    }
}
