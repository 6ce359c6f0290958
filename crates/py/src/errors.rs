//! forage's errors as `forage.ForageError(message, key, allowed, origin)`: the Python keyword
//! the error is about, the allowed values and where the value came from, taken from the same
//! error data the CLI prints (a [`Refusal`], or a `CoreError` / `LabError` that is not one), in
//! Python's words (keywords, not flags).

use forage_core::{CoreError, Origin, OverrideKind, Refusal};
use forage_lab::LabError;
use pyo3::prelude::*;

/// A `forage.ForageError` (a `ValueError`) naming `key`, with no origin.
pub fn forage_error(py: Python<'_>, message: &str, key: &str, allowed: Vec<String>) -> PyErr {
    forage_error_from(py, message, key, allowed, None)
}

/// A `forage.ForageError` naming `key` and the origin of the value (`option`, `scenario`,
/// `override`, `csv`).
pub fn forage_error_from(
    py: Python<'_>,
    message: &str,
    key: &str,
    allowed: Vec<String>,
    origin: Option<&str>,
) -> PyErr {
    let err = py
        .import("forage._errors")
        .and_then(|m| m.getattr("ForageError"))
        .and_then(|c| c.call1((message, key, allowed, origin)));
    match err {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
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

/// The Python keyword of an option (a library name: `robots`, `timeseries_every`, a sweep's
/// `challenge` is `challenges`, `robot_trace`).
fn option_keyword(key: &str, ctx: Ctx<'_>) -> String {
    match key {
        "challenge" if ctx.sweep => "challenges".into(),
        "trace-robots" => "robot_trace".into(),
        k => k.to_string(),
    }
}

/// The Python keyword of a scenario key the scenario's text holds: `grid` or `set` when one of
/// their keys holds it or is held by it (a key derived from theirs), else `scenario`.
fn scenario_keyword(dotted: &str, ctx: Ctx<'_>) -> &'static str {
    if touches(ctx.grid.iter().cloned(), dotted) {
        "grid"
    } else if touches(set_keys(ctx.set), dotted) {
        "set"
    } else {
        "scenario"
    }
}

/// A `k=v` override in Python's words: `set={"k": v}` or `grid={"k": [..., v, ...]}`.
fn override_words(kind: OverrideKind, text: &str) -> String {
    let (k, v) = text.split_once('=').unwrap_or((text, ""));
    match kind {
        OverrideKind::Set => format!("set={{\"{}\": {}}}", k.trim(), v.trim()),
        OverrideKind::Grid => format!("grid={{\"{}\": [..., {}, ...]}}", k.trim(), v.trim()),
    }
}

/// `text` in Python's words: a CLI flag as the keyword that takes its value (`--strategies
/// V1,V2,...` as `strategies=[V1, V2, ...]`, `--grid` as `` `grid` ``, a sweep's `--challenge`
/// as `` `challenges` ``, `--resume` as `` `resume=True` ``). A quoted `--` (a value echoed
/// back) is left as it is.
fn keywords(text: &str, ctx: Ctx<'_>) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("--") {
        let (head, tail) = rest.split_at(i);
        out.push_str(head);
        let after = &tail[2..];
        let len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'))
            .unwrap_or(after.len());
        let quoted = head.ends_with(['"', '\'']);
        if quoted || !after.starts_with(|c: char| c.is_ascii_lowercase()) {
            out.push_str("--");
            rest = after;
            continue;
        }
        let (name, after) = after.split_at(len);
        let kw = match name {
            "challenge" if ctx.sweep => "challenges".to_string(),
            "resume" => "resume=True".to_string(),
            n => option_keyword(n, ctx).replace('-', "_"),
        };
        match after.strip_prefix(" V1,V2,...") {
            Some(r) => {
                out.push_str(&format!("{kw}=[V1, V2, ...]"));
                rest = r;
            }
            None => {
                out.push_str(&format!("`{kw}`"));
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// A refusal in Python's words: (keyword, message). An option is its keyword (`robots: 0 must
/// be at least 1`), a scenario key `scenario: FILE: `key` ...`, an override `set: `key` ...
/// (from set={"k": v}, on FILE)` or `grid: ...`, a CSV row `PATH_KEY: FILE:LINE: `column` ...`;
/// a flag in what it says is its keyword ([`keywords`]).
pub fn python_words(r: &Refusal, ctx: Ctx<'_>, path_key: &str) -> (String, String) {
    let what = keywords(&r.message_and_allowed(), ctx);
    let key = &r.key;
    match &r.origin {
        Origin::Option => {
            let kw = option_keyword(key, ctx);
            let what = what.strip_prefix("= ").unwrap_or(&what);
            let msg = format!("{kw}: {what}");
            (kw, msg)
        }
        Origin::ScenarioFile { source } => {
            let kw = scenario_keyword(key, ctx);
            (kw.into(), format!("{kw}: {source}: `{key}` {what}"))
        }
        Origin::Override { kind, text, source } => {
            let kw = match kind {
                OverrideKind::Set => "set",
                OverrideKind::Grid => "grid",
            };
            let from = override_words(*kind, text);
            (
                kw.into(),
                format!("{kw}: `{key}` {what} (from {from}, on {source})"),
            )
        }
        Origin::CsvRow { path, line } => (
            path_key.to_string(),
            format!("{path_key}: {path}:{line}: `{key}` {what}"),
        ),
    }
}

/// A refusal as a `ForageError` (with `.origin`).
pub fn refusal_error(py: Python<'_>, r: &Refusal, ctx: Ctx<'_>, path_key: &str) -> PyErr {
    let (kw, msg) = python_words(r, ctx, path_key);
    let allowed = r.allowed.iter().map(|a| keywords(a, ctx)).collect();
    forage_error_from(py, &msg, &kw, allowed, Some(r.origin.kind_name()))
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

/// A model error; `ctx` holds the overrides given (a scenario key's error some of them touch
/// is about `set` or `grid`).
pub fn core_error(py: Python<'_>, e: &CoreError, ctx: Ctx<'_>) -> PyErr {
    match e {
        CoreError::Refused(r) => refusal_error(py, r, ctx, "scenario"),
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

/// An experiment-layer error; `path_key` is the keyword of the folder or file (`out`, ...).
pub fn lab_error(py: Python<'_>, e: &LabError, ctx: Ctx<'_>, path_key: &str) -> PyErr {
    match e {
        LabError::Core(c) => core_error(py, c, ctx),
        LabError::Invalid(r) => refusal_error(py, r, ctx, path_key),
        LabError::Threads(_) => forage_error(py, &format!("jobs: {e}"), "jobs", Vec::new()),
        LabError::Recording(_) => forage_error(py, &format!("mcap: {e}"), "mcap", Vec::new()),
        LabError::Io { .. } | LabError::Content { .. } | LabError::Folder { .. } => {
            let msg = e.to_string().replace("--resume", "resume=True");
            forage_error(py, &format!("{path_key}: {msg}"), path_key, Vec::new())
        }
    }
}
