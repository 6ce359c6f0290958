//! The errors of forage-lab: each names the file or folder it is about and what is wrong.

use std::path::Path;

use forage_core::{CoreError, Refusal};
use thiserror::Error;

/// An error of the experiment layer.
#[derive(Debug, Error)]
pub enum LabError {
    /// An error of the model other than a refused value (a parse error, an unknown scenario,
    /// a result file). A `CoreError::Refused` converts to [`LabError::Invalid`].
    #[error(transparent)]
    Core(CoreError),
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
    /// A refused value: an option outside what is allowed (`Origin::Option`, its key in the
    /// library's words: `jobs`, `bootstrap`, `points`, `reps`, `grid`, `strategies`, ...), a
    /// scenario key, an override or a CSV row's field. Each front end shows it its own way
    /// (`--jobs`, `jobs=`).
    #[error(transparent)]
    Invalid(Box<Refusal>),
    /// A sweep folder, or a file in it, is not in a state this operation accepts.
    #[error("{path}: {message}")]
    Folder {
        /// The folder or file.
        path: String,
        /// What is wrong and what to do.
        message: String,
    },
}

impl From<CoreError> for LabError {
    fn from(e: CoreError) -> Self {
        match e {
            CoreError::Refused(r) => LabError::Invalid(r),
            other => LabError::Core(other),
        }
    }
}

impl From<Refusal> for LabError {
    fn from(r: Refusal) -> Self {
        LabError::Invalid(Box::new(r))
    }
}

impl LabError {
    /// A refused option `key` (in the library's words) with what would be allowed.
    pub fn invalid(key: &str, message: impl Into<String>, allowed: impl Into<String>) -> Self {
        Refusal::option(key, message, vec![allowed.into()]).into()
    }

    /// The refusal this error is, if it is one.
    pub fn refusal(&self) -> Option<&Refusal> {
        match self {
            LabError::Invalid(r) => Some(r.as_ref()),
            LabError::Core(c) => c.refusal(),
            _ => None,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, e: impl std::fmt::Display) -> Self {
        LabError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// A file that could not be read ([`forage_core::files`]), named.
    pub fn read(path: &Path, e: forage_core::files::ReadError) -> Self {
        LabError::io(path, e)
    }

    /// A folder-state error on `path`.
    pub fn folder(path: &Path, message: impl Into<String>) -> Self {
        LabError::Folder {
            path: path.display().to_string(),
            message: message.into(),
        }
    }
}
