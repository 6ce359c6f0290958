//! The errors of forage-core: every one names the file (or source), the key and what is allowed.

use thiserror::Error;

/// An error while loading, overriding or validating a scenario, or while writing results.
#[derive(Debug, Error)]
pub enum CoreError {
    /// A value of a scenario is missing, malformed or out of range.
    #[error("{source_name}: `{key}` {problem}")]
    Scenario {
        /// The file (or `built-in:<name>`) the scenario came from.
        source_name: String,
        /// The dotted key, e.g. `robot.speed`.
        key: String,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// The scenario text is not valid TOML or has unknown / mistyped keys.
    #[error("{source_name}: {message}")]
    Parse {
        /// The file (or `built-in:<name>`).
        source_name: String,
        /// The parser's message (it names the key).
        message: String,
    },
    /// A scenario name that is neither built in nor a readable file.
    #[error(
        "unknown scenario {name:?}: not a built-in scenario ({allowed}) and not a readable file"
    )]
    UnknownScenario {
        /// What was asked for.
        name: String,
        /// The built-in names.
        allowed: String,
    },
    /// An I/O problem with a named file.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What happened.
        message: String,
    },
}

impl CoreError {
    /// A scenario value error.
    pub fn scenario(source_name: &str, key: &str, problem: impl Into<String>) -> Self {
        CoreError::Scenario {
            source_name: source_name.to_string(),
            key: key.to_string(),
            problem: problem.into(),
        }
    }
}
