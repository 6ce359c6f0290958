//! The errors of forage-core: every one names the file (or source), the key and what is allowed.
//!
//! A value that is refused (out of range, unknown name, malformed) is a [`Refusal`]: where the
//! value came from ([`Origin`]), the key it was given for, what is wrong, and what would be
//! allowed, as data. Every front end renders the same `Refusal` in its own words (the CLI as
//! `--robots`, `FILE: `key``, `--grid k=v`, `FILE:LINE`; Python as `robots=`, `set=`, `grid`).

use thiserror::Error;

/// Which kind of `key=value` override set a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OverrideKind {
    /// An override of the scenario (`--set k=v`, Python's `set=`).
    Set,
    /// One value of a sweep's extra dimension (`--grid k=v1,v2`, Python's `grid=`).
    Grid,
}

/// Where a refused value came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// An option of a run, sweep or other command; [`Refusal::key`] is its name in the
    /// library's words (`robots`, `steps`, `jobs`, `timeseries_every`, `strategies`, ...),
    /// which the CLI shows as a flag and Python as a keyword.
    Option,
    /// A key of a scenario as its text has it: `source` is the file, or `built-in:<name>`.
    ScenarioFile {
        /// The file (or `built-in:<name>`).
        source: String,
    },
    /// A `key=value` override applied to the scenario `source`.
    Override {
        /// `--set` or `--grid`.
        kind: OverrideKind,
        /// The override as given (`comms.loss=1.5`).
        text: String,
        /// The scenario it was applied to (file or `built-in:<name>`).
        source: String,
    },
    /// A field of a row of a CSV file.
    CsvRow {
        /// The file.
        path: String,
        /// The row's line in the file (1 is the header).
        line: u64,
    },
}

impl Origin {
    /// A short name of the variant: `option`, `scenario`, `override` or `csv`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Origin::Option => "option",
            Origin::ScenarioFile { .. } => "scenario",
            Origin::Override { .. } => "override",
            Origin::CsvRow { .. } => "csv",
        }
    }
}

/// A refused value: where it came from, its key, what is wrong and what is allowed.
///
/// `message` starts with the value when there is one (`= 0 must be at least 1`, `holds 0`,
/// `= "x" is not a known strategy`) and does not repeat the allowed set. `allowed` lists what
/// would be accepted (names, or one rule such as `an integer >= 1`); it is empty only where the
/// allowed set is not known as data (a type error from the scenario parser, a schedule's
/// shape, an arena geometry that cannot hold a team: there the message says what to change).
///
/// Its `Display` is the library's neutral form (the key as is, no flag or keyword); the front
/// ends have their own renderings.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{}", self.neutral())]
pub struct Refusal {
    /// Where the value came from.
    pub origin: Origin,
    /// The key: an option's name, or a dotted scenario key (`robot.speed`), or a CSV column.
    pub key: String,
    /// What is wrong with the value.
    pub message: String,
    /// What would be allowed (empty: not known as data; see the type's documentation).
    pub allowed: Vec<String>,
}

impl Refusal {
    /// A refusal from `origin`.
    pub fn new(
        origin: Origin,
        key: impl Into<String>,
        message: impl Into<String>,
        allowed: Vec<String>,
    ) -> Refusal {
        Refusal {
            origin,
            key: key.into(),
            message: message.into(),
            allowed,
        }
    }

    /// A refused option (`key` in the library's words) with one allowed rule or list.
    pub fn option(key: &str, message: impl Into<String>, allowed: Vec<String>) -> Refusal {
        Refusal::new(Origin::Option, key, message, allowed)
    }

    /// A refused key of the scenario `source`.
    pub fn scenario(
        source: &str,
        key: &str,
        message: impl Into<String>,
        allowed: Vec<String>,
    ) -> Refusal {
        Refusal::new(
            Origin::ScenarioFile {
                source: source.to_string(),
            },
            key,
            message,
            allowed,
        )
    }

    /// The allowed values joined by ", " (empty when not known).
    pub fn allowed_text(&self) -> String {
        self.allowed.join(", ")
    }

    /// `message`, then `; allowed: ...` when the allowed set is known.
    pub fn message_and_allowed(&self) -> String {
        if self.allowed.is_empty() {
            self.message.clone()
        } else {
            format!("{}; allowed: {}", self.message, self.allowed_text())
        }
    }

    /// The library's form: the option's name as is, a scenario's source and key, the override
    /// as given, a CSV file and line.
    fn neutral(&self) -> String {
        let what = self.message_and_allowed();
        let key = &self.key;
        match &self.origin {
            Origin::Option => format!("{key} {what}"),
            Origin::ScenarioFile { source } => format!("{source}: `{key}` {what}"),
            Origin::Override { kind, text, source } => {
                let kind = match kind {
                    OverrideKind::Set => "set",
                    OverrideKind::Grid => "grid",
                };
                format!("{kind} {text} (on {source}): `{key}` {what}")
            }
            Origin::CsvRow { path, line } => format!("{path}:{line}: `{key}` {what}"),
        }
    }
}

/// An error while loading, overriding or validating a scenario, or while writing results.
#[derive(Debug, Error)]
pub enum CoreError {
    /// A value is refused: missing, malformed or out of range, with where it came from (boxed:
    /// the `Err` of every fallible function stays small).
    #[error(transparent)]
    Refused(Box<Refusal>),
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

impl From<Refusal> for CoreError {
    fn from(r: Refusal) -> Self {
        CoreError::Refused(Box::new(r))
    }
}

impl CoreError {
    /// A refused key of the scenario `source` (its file or `built-in:<name>`).
    pub fn scenario(
        source: &str,
        key: &str,
        message: impl Into<String>,
        allowed: Vec<String>,
    ) -> Self {
        Refusal::scenario(source, key, message, allowed).into()
    }

    /// A refused option of a run (`key` in the library's words).
    pub fn option(key: &str, message: impl Into<String>, allowed: Vec<String>) -> Self {
        Refusal::option(key, message, allowed).into()
    }

    /// The refusal this error is, if it is one.
    pub fn refusal(&self) -> Option<&Refusal> {
        match self {
            CoreError::Refused(r) => Some(r.as_ref()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_neutral_form_names_every_origin() {
        let allowed = vec!["a probability in [0, 1]".to_string()];
        let cases = [
            (
                Origin::Option,
                "robots = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                Origin::ScenarioFile {
                    source: "s.toml".into(),
                },
                "s.toml: `robots` = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                Origin::Override {
                    kind: OverrideKind::Grid,
                    text: "robots=1.5".into(),
                    source: "built-in:x".into(),
                },
                "grid robots=1.5 (on built-in:x): `robots` = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                Origin::CsvRow {
                    path: "e.csv".into(),
                    line: 3,
                },
                "e.csv:3: `robots` = 1.5; allowed: a probability in [0, 1]",
            ),
        ];
        for (origin, want) in cases {
            let r = Refusal::new(origin, "robots", "= 1.5", allowed.clone());
            assert_eq!(r.to_string(), want);
        }
        let r = Refusal::option("robots", "= 0 must be at least 1", Vec::new());
        assert_eq!(r.to_string(), "robots = 0 must be at least 1");
        assert_eq!(r.origin.kind_name(), "option");
    }
}
