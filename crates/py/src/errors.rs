//! forage's errors as `forage.ForageError(message, key, allowed)`: the Python keyword the
//! error is about and the allowed values, taken from the same error data the CLI prints
//! (`RunOptionError`, `CoreError`, `LabError`), in Python's words (keywords, not flags).

use forage_core::{BUILTIN_CHALLENGES, CoreError, StrategyKind, TopologySpec};
use forage_lab::LabError;
use forage_lab::run_options::RunOptionError;
use pyo3::prelude::*;

/// A `forage.ForageError` (a `ValueError`) naming `key`.
pub fn forage_error(py: Python<'_>, message: &str, key: &str, allowed: Vec<String>) -> PyErr {
    let err = py
        .import("forage._errors")
        .and_then(|m| m.getattr("ForageError"))
        .and_then(|c| c.call1((message, key, allowed)));
    match err {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}

/// The allowed values of a keyword, from the types that check it.
fn allowed_of(key: &str, problem: &str) -> Vec<String> {
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
    match key {
        "strategy" | "strategies" => names(&StrategyKind::ALL.map(StrategyKind::name)),
        "topology" | "topologies" => names(&TopologySpec::NAMES),
        "challenge" | "challenges" => match problem.split_once("is not one of ") {
            Some((_, list)) => list.split(", ").map(str::to_string).collect(),
            None => names(BUILTIN_CHALLENGES),
        },
        _ => match problem.rsplit_once("allowed: ") {
            Some((_, rule)) => vec![rule.trim_end_matches(')').to_string()],
            None => match problem.split_once("must be ") {
                Some((_, rule)) => vec![rule.to_string()],
                None => Vec::new(),
            },
        },
    }
}

/// The Python keyword of a key in an episode or grid error.
fn keyword_of(key: &str, set: &[String]) -> String {
    match key {
        "robots" | "steps" | "topology" | "challenge" | "strategy" | "strategies"
        | "topologies" | "challenges" | "reps" | "grid" | "seed" => key.to_string(),
        "trace-robots" => "robot_trace".into(),
        dotted => {
            let overridden = set.iter().any(|o| {
                let k = o.split('=').next().unwrap_or_default().trim();
                k == dotted
                    || dotted.starts_with(&format!("{k}."))
                    || k.starts_with(&format!("{dotted}."))
            });
            if overridden { "set" } else { "scenario" }.into()
        }
    }
}

/// A model error; `set` are the overrides given (they decide whether a scenario key's error is
/// about `set` or about the `scenario` itself).
pub fn core_error(py: Python<'_>, e: &CoreError, set: &[String]) -> PyErr {
    match e {
        CoreError::Scenario {
            source_name,
            key,
            problem,
        } => {
            let kw = keyword_of(key, set);
            let shown = if key == "trace-robots" {
                "robot_trace"
            } else {
                key
            };
            let msg = if source_name == "command line" {
                format!("{kw}: `{shown}` {problem}")
            } else {
                format!("{kw}: {source_name}: `{shown}` {problem}")
            };
            forage_error(py, &msg, &kw, allowed_of(key, problem))
        }
        CoreError::Parse {
            source_name,
            message,
        } => {
            let kw = if set.is_empty() { "scenario" } else { "set" };
            let message = message.replace("--set ", "set=").replace(" set=", ", set=");
            let msg = format!("{kw}: {source_name}: {message}");
            forage_error(py, &msg, kw, Vec::new())
        }
        CoreError::UnknownScenario { allowed, .. } => forage_error(
            py,
            &format!("scenario: {e}"),
            "scenario",
            allowed.split(", ").map(str::to_string).collect(),
        ),
        CoreError::Io { .. } => forage_error(py, &e.to_string(), "scenario", Vec::new()),
    }
}

/// A run-option error.
pub fn option_error(py: Python<'_>, e: &RunOptionError, set: &[String]) -> PyErr {
    match e {
        RunOptionError::Scenario(c) => core_error(py, c, set),
        RunOptionError::Option {
            option,
            message,
            allowed,
        } => forage_error(py, &format!("{option}: {message}"), option, allowed.clone()),
    }
}

/// An experiment-layer error; `path_key` is the keyword of the folder or file (`out`, ...).
pub fn lab_error(py: Python<'_>, e: &LabError, set: &[String], path_key: &str) -> PyErr {
    match e {
        LabError::Core(c) => core_error(py, c, set),
        LabError::Threads(_) => forage_error(py, &format!("jobs: {e}"), "jobs", Vec::new()),
        LabError::Recording(_) => forage_error(py, &format!("mcap: {e}"), "mcap", Vec::new()),
        LabError::Io { .. } | LabError::Content { .. } | LabError::Folder { .. } => {
            let msg = e.to_string().replace("--resume", "resume=True");
            forage_error(py, &format!("{path_key}: {msg}"), path_key, Vec::new())
        }
    }
}
