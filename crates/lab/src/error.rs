//! The errors of forage-lab: each names the file or folder it is about and what is wrong.

use std::path::Path;

use forage_core::CoreError;
use thiserror::Error;

/// An error of the experiment layer.
#[derive(Debug, Error)]
pub enum LabError {
    /// An error of the model (a scenario value, a parse error, a result file).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A file or folder could not be read, created or written.
    #[error("{path}: {message}")]
    Io {
        /// The file or folder.
        path: String,
        /// What happened.
        message: String,
    },
    /// A file's content is not what was expected (a foreign or malformed `episodes.csv`).
    #[error("{path}: {message}")]
    Content {
        /// The file.
        path: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The worker threads could not be started.
    #[error("worker threads: {0}")]
    Threads(String),
    /// A recording could not be encoded.
    #[error("MCAP recording: {0}")]
    Recording(String),
    /// An option outside what is allowed. `key` is its name in the library's words (`jobs`,
    /// `bootstrap`, `points`, `reps`, `grid`); each front end shows it its own way (`--jobs`,
    /// `jobs=`). `allowed` says what would be accepted.
    #[error("{key} {message}; allowed: {allowed}")]
    Invalid {
        /// The option.
        key: &'static str,
        /// What is wrong with the value given.
        message: String,
        /// What is allowed.
        allowed: String,
    },
    /// A sweep folder, or a file in it, is not in a state this operation accepts.
    #[error("{path}: {message}")]
    Folder {
        /// The folder or file.
        path: String,
        /// What is wrong and what to do.
        message: String,
    },
}

impl LabError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, e: impl std::fmt::Display) -> Self {
        LabError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// A folder-state error on `path`.
    pub fn folder(path: &Path, message: impl Into<String>) -> Self {
        LabError::Folder {
            path: path.display().to_string(),
            message: message.into(),
        }
    }
}
