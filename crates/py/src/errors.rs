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

/// What an error is about: the overrides given (`set`), the scenario keys of a sweep's extra
/// dimensions (`grid`), and whether it is a sweep's (whose keywords are plural).
#[derive(Clone, Copy, Debug, Default)]
pub struct Ctx<'a> {
    /// `key=value` overrides.
    pub set: &'a [String],
    /// The keys of the grid's extra dimensions.
    pub grid: &'a [String],
    /// A sweep's error: `challenge` is the `challenges` keyword.
    pub sweep: bool,
}

impl<'a> Ctx<'a> {
    /// The context of one episode with overrides `set`.
    pub fn set(set: &'a [String]) -> Ctx<'a> {
        Ctx {
            set,
            ..Ctx::default()
        }
    }
}

fn touches(keys: impl IntoIterator<Item = String>, dotted: &str) -> bool {
    keys.into_iter().any(|k| {
        k == dotted || dotted.starts_with(&format!("{k}.")) || k.starts_with(&format!("{dotted}."))
    })
}

fn set_keys(set: &[String]) -> impl Iterator<Item = String> + '_ {
    set.iter()
        .map(|o| o.split('=').next().unwrap_or_default().trim().to_string())
}

/// The Python keyword of a key in an episode or grid error.
fn keyword_of(key: &str, ctx: Ctx<'_>) -> String {
    match key {
        "challenge" if ctx.sweep => "challenges".into(),
        "robots" | "steps" | "topology" | "challenge" | "strategy" | "strategies"
        | "topologies" | "challenges" | "reps" | "grid" | "seed" => key.to_string(),
        "trace-robots" => "robot_trace".into(),
        dotted => if touches(ctx.grid.iter().cloned(), dotted) {
            "grid"
        } else if touches(set_keys(ctx.set), dotted) {
            "set"
        } else {
            "scenario"
        }
        .into(),
    }
}

/// The keyword of a parse error: the grid's or the overrides' key it names, else `scenario`.
fn parse_keyword(message: &str, ctx: Ctx<'_>) -> &'static str {
    let named =
        |k: &String| message.contains(&format!("`{k}")) || message.contains(&format!("{k}="));
    if ctx.grid.iter().any(named) {
        "grid"
    } else if !ctx.set.is_empty() {
        "set"
    } else if !ctx.grid.is_empty() {
        "grid"
    } else {
        "scenario"
    }
}

/// A model error; `set` are the overrides given (they decide whether a scenario key's error is
/// about `set` or about the `scenario` itself).
pub fn core_error(py: Python<'_>, e: &CoreError, ctx: Ctx<'_>) -> PyErr {
    match e {
        CoreError::Scenario {
            source_name,
            key,
            problem,
        } => {
            let kw = keyword_of(key, ctx);
            let shown = if key == "trace-robots" {
                "robot_trace"
            } else {
                key
            };
            // The override that set a value is named in Python's words.
            let problem = &problem
                .replace("(from --set ", "(from set=")
                .replace("(from --grid ", "(from grid ");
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
            let kw = parse_keyword(message, ctx);
            let message = message
                .replace("(after --set ", "(after set=")
                .replace(" --set ", ", set=")
                .replace("--set ", "set=")
                .replace("--grid ", "grid ");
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
pub fn option_error(py: Python<'_>, e: &RunOptionError, ctx: Ctx<'_>) -> PyErr {
    match e {
        RunOptionError::Scenario(c) => core_error(py, c, ctx),
        RunOptionError::Option {
            option,
            message,
            allowed,
        } => forage_error(py, &format!("{option}: {message}"), option, allowed.clone()),
    }
}

/// An experiment-layer error; `path_key` is the keyword of the folder or file (`out`, ...).
pub fn lab_error(py: Python<'_>, e: &LabError, ctx: Ctx<'_>, path_key: &str) -> PyErr {
    match e {
        LabError::Core(c) => core_error(py, c, ctx),
        LabError::Threads(_) => forage_error(py, &format!("jobs: {e}"), "jobs", Vec::new()),
        LabError::Recording(_) => forage_error(py, &format!("mcap: {e}"), "mcap", Vec::new()),
        LabError::Invalid {
            key,
            message,
            allowed,
        } => forage_error(
            py,
            &format!("{key} {message}; allowed: {allowed}"),
            key,
            vec![allowed.clone()],
        ),
        LabError::Io { .. } | LabError::Content { .. } | LabError::Folder { .. } => {
            let msg = e.to_string().replace("--resume", "resume=True");
            forage_error(py, &format!("{path_key}: {msg}"), path_key, Vec::new())
        }
    }
}
