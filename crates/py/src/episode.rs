//! One episode (`forage.run`) and many (`forage.run_many`): run options from the keywords the
//! Python side has type-checked, built by forage-lab's `RunOptions`, run with the GIL
//! released; results as JSON-shaped columns for pandas.

use forage_core::{EpisodeConfig, EpisodeResult, Schedule};
use forage_lab::run_options::RunOptions;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Value, json};

use crate::errors::{Ctx, core_error, forage_error, forage_error_from, lab_error};
use crate::json::from_json;

/// Reads one keyword of an options dict (absent or `None`: `None`).
fn opt<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => Ok(Some(v.extract::<T>().map_err(|e| {
            let e: PyErr = e.into();
            forage_error(d.py(), &format!("{key}: {e}"), key, Vec::new())
        })?)),
        _ => Ok(None),
    }
}

/// The run options of a dict with `forage.run`'s keywords (checked for type in Python).
pub fn options_from_dict(d: &Bound<'_, PyDict>) -> PyResult<RunOptions> {
    Ok(RunOptions {
        scenario: opt(d, "scenario")?.unwrap_or_else(|| "partition-sweep".to_string()),
        set: opt(d, "set")?.unwrap_or_default(),
        strategy: opt(d, "strategy")?,
        challenge: opt(d, "challenge")?,
        robots: opt(d, "robots")?,
        seed: opt(d, "seed")?.unwrap_or(1),
        steps: opt(d, "steps")?,
        topology: opt(d, "topology")?,
        timeseries_every: opt(d, "timeseries_every")?,
        robot_trace: opt(d, "robot_trace")?,
        record_every: opt(d, "record_every")?,
        scenario_hash: opt(d, "scenario_hash")?,
    })
}

/// What a Python caller gets of one episode: the summary, the time series and the trace as
/// columns, the schedule, and every parameter in force.
pub fn result_json(cfg: &EpisodeConfig, r: &EpisodeResult) -> Value {
    let summary = serde_json::to_value(&r.summary).unwrap_or(Value::Null);
    let ts = &r.timeseries;
    let mut timeseries = json!({
        "step": ts.iter().map(|t| t.step).collect::<Vec<_>>(),
        "cache_delay": ts.iter().map(|t| t.cache_delay).collect::<Vec<_>>(),
        "delivered": ts.iter().map(|t| t.delivered).collect::<Vec<_>>(),
        "partitioning": ts.iter().map(|t| t.partitioning).collect::<Vec<_>>(),
    });
    for task in forage_decision::Task::ALL {
        timeseries[task.code()] = ts.iter().map(|t| t.by_task[task.index()]).collect();
    }
    // A model with rooms: the rooms' columns (the CSV's names).
    if let Some(n) = ts
        .iter()
        .find_map(|t| t.rooms.as_ref().map(|x| x.robots.len()))
    {
        let rooms: Vec<_> = ts
            .iter()
            .map(|t| t.rooms.clone().unwrap_or_default())
            .collect();
        for k in 0..n {
            // A row without rooms (none in a model with rooms) reads as zeros.
            let at = |v: &[u32]| v.get(k).copied().unwrap_or_default();
            timeseries[format!("robots_{k}")] = rooms.iter().map(|x| at(&x.robots)).collect();
            timeseries[format!("tam_robots_{k}")] = rooms
                .iter()
                .map(|x| x.tam_robots.get(k).copied().unwrap_or_default())
                .collect();
            timeseries[format!("full_sources_{k}")] =
                rooms.iter().map(|x| at(&x.full_sources)).collect();
        }
        timeseries["in_hallways"] = rooms.iter().map(|x| x.in_hallways).collect();
    }
    let tr = &r.robot_trace;
    let mut trace = json!({
        "step": tr.iter().map(|t| t.step).collect::<Vec<_>>(),
        "robot": tr.iter().map(|t| u32::from(t.robot)).collect::<Vec<_>>(),
        "pnp": tr.iter().map(|t| t.pnp).collect::<Vec<_>>(),
        "gamma": tr.iter().map(|t| t.gamma).collect::<Vec<_>>(),
        "detection": tr.iter().map(|t| t.detection.map(|d| match d {
            forage_core::Detection::Up => "up",
            forage_core::Detection::Down => "down",
        })).collect::<Vec<_>>(),
        "aimed_degree": tr.iter().map(|t| t.aimed_degree).collect::<Vec<_>>(),
        "degree": tr.iter().map(|t| t.degree).collect::<Vec<_>>(),
        "task": tr.iter().map(|t| t.task.code()).collect::<Vec<_>>(),
        "t_m": tr.iter().map(|t| t.t_m).collect::<Vec<_>>(),
        "emitter": tr.iter().map(|t| u32::from(t.emitter)).collect::<Vec<_>>(),
        "began": tr.iter().map(|t| t.began).collect::<Vec<_>>(),
        "completed": tr.iter().map(|t| t.completed).collect::<Vec<_>>(),
    });
    for task in forage_decision::Task::ALL {
        trace[format!("t_{}", task.code())] =
            tr.iter().map(|t| t.estimates[task.index()]).collect();
    }
    let steps = cfg.steps.unwrap_or(cfg.scenario.steps);
    let schedule = Schedule::from_name(&cfg.challenge, &cfg.scenario, steps)
        .map(|s| s.pieces)
        .unwrap_or_default();
    let parameters: serde_json::Map<String, Value> =
        forage_lab::scenario_keys::scenario_keys(&cfg.scenario)
            .into_iter()
            .map(|k| (k.key, k.value))
            .collect();
    json!({
        "summary": summary,
        "timeseries": timeseries,
        "trace": trace,
        "schedule": schedule,
        "change_steps": schedule.iter().skip(1).map(|p| p.0).collect::<Vec<_>>(),
        "parameters": parameters,
        "traced": cfg.robot_trace.is_some(),
        "timeseries_every": cfg.timeseries_every,
        "allocation": serde_json::to_value(r.allocation()).unwrap_or(Value::Null),
    })
}

/// Runs one episode (the options of `forage.run`; `mcap`: a path to record to).
#[pyfunction]
#[pyo3(signature = (options, mcap = None))]
pub fn run<'py>(
    py: Python<'py>,
    options: &Bound<'py, PyDict>,
    mcap: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = options_from_dict(options)?;
    let mut cfg = o
        .build()
        .map_err(|e| core_error(py, &e, Ctx::set(&o.set)))?;
    cfg.record_every = mcap.as_ref().and(o.record_every);
    let keep = cfg.clone();
    let result = match &mcap {
        // A recording streams to its file as the episode runs.
        Some(path) => py
            .detach(|| forage_lab::io::recording::record(cfg, path))
            .map_err(|e| lab_error(py, &e, Ctx::set(&o.set), "mcap"))?,
        None => {
            let episode =
                forage_core::Episode::new(cfg).map_err(|e| core_error(py, &e, Ctx::set(&o.set)))?;
            py.detach(|| episode.run())
        }
    };
    from_json(py, &result_json(&keep, &result))
}

/// Runs many episodes on rayon (`jobs` threads, 0 = all cores) with the GIL released; one
/// result per options dict, in order. An invalid dict fails before anything runs, naming its
/// index. `progress(done, total)` is called as episodes finish; a Ctrl-C stops it within about
/// a second (`KeyboardInterrupt`).
#[pyfunction]
#[pyo3(signature = (configs, jobs = 0, progress = None))]
pub fn run_many<'py>(
    py: Python<'py>,
    configs: Vec<Bound<'py, PyDict>>,
    jobs: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut built = Vec::with_capacity(configs.len());
    for (i, d) in configs.iter().enumerate() {
        let o = options_from_dict(d)?;
        let cfg = o.build().map_err(|e| {
            let err = core_error(py, &e, Ctx::set(&o.set));
            prefix(py, err, &format!("configs[{i}]: "))
        })?;
        forage_core::Episode::new(cfg.clone()).map_err(|e| {
            let err = core_error(py, &e, Ctx::set(&o.set));
            prefix(py, err, &format!("configs[{i}]: "))
        })?;
        built.push(cfg);
    }
    let total = built.len();
    let keep = built.clone();
    let results = crate::interrupt::run(py, progress.as_ref(), |go, tick| {
        forage_lab::batch::run_all_while(built, jobs, go, |n| tick(n, total))
    })?
    .map_err(|e| lab_error(py, &e, Ctx::default(), "configs"))?
    .ok_or_else(|| {
        pyo3::exceptions::PyKeyboardInterrupt::new_err("run_many stopped before every episode ran")
    })?;
    let out: Vec<Value> = keep
        .iter()
        .zip(&results)
        .map(|(c, r)| result_json(c, r))
        .collect();
    from_json(py, &Value::Array(out))
}

/// The same ForageError (key, allowed values, origin) with `prefix` before its message.
fn prefix(py: Python<'_>, err: PyErr, prefix: &str) -> PyErr {
    let v = err.value(py);
    let (Ok(key), Ok(allowed), Ok(origin)) =
        (v.getattr("key"), v.getattr("allowed"), v.getattr("origin"))
    else {
        return err;
    };
    let (Ok(key), Ok(allowed), Ok(origin)) = (
        key.extract::<String>(),
        allowed.extract::<Vec<String>>(),
        origin.extract::<Option<String>>(),
    ) else {
        return err;
    };
    forage_error_from(
        py,
        &format!("{prefix}{v}"),
        &key,
        allowed,
        origin.as_deref(),
    )
}
