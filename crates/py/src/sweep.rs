//! `forage.sweep` and `forage.borda`: the sweep folder of forage-lab run in-process on rayon
//! (the GIL released) or cell by cell through any `concurrent.futures.Executor` (each cell a
//! picklable dict for `forage._run_cell`, the rows handed back to the folder's journal), and
//! the Borda standings of cells the Python side grouped.

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Mutex;

use forage_lab::SweepFolder;
use forage_lab::allocation::ComparePlan;
use forage_lab::folder::grid::SweepKey;
use forage_lab::folder::{FinishedRow, Progress};
use forage_lab::partition::borda::{Entry, borda};
use forage_lab::partition::grid::GridSpec;
use forage_lab::sweep::{OpenSweep, SweepPlan, SweepRequest, SweepTarget};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Value, json};

use crate::episode::options_from_dict;
use crate::errors::{Ctx, core_error, forage_error, lab_error};
use crate::json::from_json;

fn key_json(k: &SweepKey) -> Value {
    json!({
        "challenge": k.challenge, "robots": k.robots, "grid": k.grid,
        "strategy": k.strategy, "topology": k.topology, "rep": k.rep,
    })
}

/// One cell of a grid as a picklable dict: its index in the pending list, its key and the run
/// options that build its episode (with the paired seed).
fn cell_json(i: usize, spec: &GridSpec, k: &SweepKey, seed: u64, every: Option<u64>) -> Value {
    let o = spec.run_options(k, seed);
    json!({
        "index": i,
        "key": key_json(k),
        "options": {
            "scenario": o.scenario, "set": o.set, "strategy": o.strategy,
            "challenge": o.challenge, "robots": o.robots, "seed": o.seed, "steps": o.steps,
            "topology": o.topology, "timeseries_every": every,
            "scenario_hash": o.scenario_hash,
        },
    })
}

fn key_from(d: &Bound<'_, PyDict>) -> PyResult<SweepKey> {
    let get = |k: &str| {
        d.get_item(k)?.ok_or_else(|| {
            forage_error(
                d.py(),
                &format!("cell: no `{k}` in its key"),
                "cell",
                Vec::new(),
            )
        })
    };
    Ok(SweepKey {
        challenge: get("challenge")?.extract()?,
        robots: get("robots")?.extract()?,
        grid: get("grid")?.extract()?,
        strategy: get("strategy")?.extract()?,
        topology: get("topology")?.extract()?,
        rep: get("rep")?.extract()?,
    })
}

/// Runs one cell of a sweep (a dict of `folder_cells` / the executor path) and returns its
/// index, its `episodes.csv` and `timings.csv` lines and its `timeseries.csv.gz` lines (none
/// unless the cell records a time series).
#[pyfunction]
pub fn run_cell<'py>(py: Python<'py>, cell: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let field = |k: &str| {
        cell.get_item(k)?
            .ok_or_else(|| forage_error(py, &format!("cell: no `{k}`"), "cell", Vec::new()))
    };
    let index: usize = field("index")?.extract()?;
    let key = key_from(field("key")?.cast::<PyDict>()?)?;
    let options = field("options")?;
    let o = options_from_dict(options.cast::<PyDict>()?)?;
    let cfg = o
        .build()
        .map_err(|e| core_error(py, &e, Ctx::set(&o.set)))?;
    let episode =
        forage_core::Episode::new(cfg).map_err(|e| core_error(py, &e, Ctx::set(&o.set)))?;
    let r = py.detach(|| episode.run());
    let row = FinishedRow::of(&key, &r);
    from_json(
        py,
        &json!({
            "index": index, "episode": row.episode, "timing": row.timing, "series": row.series,
        }),
    )
}

/// Checks a thread count (0 = all cores) by forage-lab's rule (at most `JOBS_PER_CORE`
/// threads per core), so that the Python side refuses it before any folder is made.
#[pyfunction]
pub fn check_jobs(py: Python<'_>, jobs: usize) -> PyResult<()> {
    forage_lab::limits::check_jobs(jobs).map_err(|e| lab_error(py, &e, Ctx::default(), "jobs"))
}

/// The grid saved in a sweep folder, whether the sweep is finished, and its structures in the
/// order its Borda count breaks ties by (`candidate_order`, canonical names).
#[pyfunction]
pub fn grid_of<'py>(py: Python<'py>, out: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let f = SweepFolder::inspect(&out).map_err(|e| lab_error(py, &e, Ctx::default(), "out"))?;
    let spec = serde_json::to_value(f.spec()).unwrap_or(Value::Null);
    from_json(
        py,
        &json!({
            "grid": spec,
            "finished": f.is_finished(),
            "candidate_order": f.spec().candidate_order(),
        }),
    )
}

/// Every cell of the sweep saved in `out` (all of them, finished or not), as `run_cell` takes
/// them; `every`: record a time series every this many steps.
#[pyfunction]
#[pyo3(signature = (out, every = None))]
pub fn folder_cells<'py>(
    py: Python<'py>,
    out: PathBuf,
    every: Option<u64>,
) -> PyResult<Bound<'py, PyAny>> {
    let f = SweepFolder::inspect(&out).map_err(|e| lab_error(py, &e, Ctx::default(), "out"))?;
    let spec = f.spec();
    let keys = grid_keys(spec);
    let eps = spec
        .episodes()
        .map_err(|e| lab_error(py, &e, sweep_ctx(spec, &keys), "out"))?;
    let cells: Vec<Value> = eps
        .iter()
        .enumerate()
        .map(|(i, (k, c))| cell_json(i, spec, k, c.seed, every))
        .collect();
    from_json(py, &Value::Array(cells))
}

/// The cache-delay schedule of a challenge: (start step, delay) pieces.
#[pyfunction]
#[pyo3(signature = (scenario, set, challenge, steps = None))]
pub fn schedule_of(
    py: Python<'_>,
    scenario: &str,
    set: Vec<String>,
    challenge: &str,
    steps: Option<u64>,
) -> PyResult<Vec<(u64, u64)>> {
    let sc = forage_core::Scenario::load(scenario, &set)
        .map_err(|e| core_error(py, &e, Ctx::set(&set)))?;
    let steps = steps.unwrap_or(sc.steps);
    forage_core::Schedule::from_name(challenge, &sc, steps)
        .map(|s| s.pieces)
        .map_err(|e| core_error(py, &e, Ctx::set(&set)))
}

/// The request of `forage.sweep`'s keywords (each `None` when not given), in forage-lab's
/// words: which sweep, its defaults and its checks are forage-lab's.
fn request_from(d: &Bound<'_, PyDict>) -> PyResult<SweepRequest> {
    macro_rules! get {
        ($k:expr) => {
            match d.get_item($k)? {
                Some(v) if !v.is_none() => Some(v.extract()?),
                _ => None,
            }
        };
    }
    Ok(SweepRequest {
        scenario: get!("scenario"),
        set: get!("set"),
        challenges: get!("challenges"),
        strategies: get!("strategies"),
        topologies: get!("topologies"),
        robots: get!("robots"),
        reps: get!("reps"),
        steps: get!("steps"),
        seed: get!("seed"),
        grid: get!("grid"),
        baselines: get!("baselines"),
        bootstrap: get!("bootstrap"),
        points: get!("points"),
        curves: get!("curves"),
        timeseries_every: get!("timeseries_every"),
        plugins: forage_lab::Plugins::new(),
    })
}

/// The defaults of `forage.sweep` for `scenario` (None: the default one): the grid forage-lab
/// makes of a request that gives nothing else, and which sweep it is.
#[pyfunction]
#[pyo3(signature = (scenario = None))]
pub fn sweep_defaults<'py>(
    py: Python<'py>,
    scenario: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let req = SweepRequest {
        scenario,
        ..SweepRequest::default()
    };
    let plan =
        SweepPlan::for_request(&req).map_err(|e| lab_error(py, &e, Ctx::default(), "scenario"))?;
    let v = match plan {
        SweepPlan::Partition(grid, ranking) => json!({
            "kind": "partition", "grid": grid, "bootstrap": ranking.bootstrap,
        }),
        SweepPlan::Allocation(plan) => json!({ "kind": "allocation", "grid": plan }),
    };
    from_json(py, &v)
}

/// Runs a sweep into the folder `out` (created from `request`, or with `resume` continued),
/// in-process on `jobs` threads or (a topology sweep) through `executor`, then reports it as
/// `forage-cli sweep` does. Returns {kind: "partition", ran, borda_md} (the time series, with
/// the request's `timeseries_every`, are the folder's `timeseries.csv.gz`) or the comparison
/// ([`allocation_result`]).
#[pyfunction]
#[pyo3(signature = (request, out, resume, jobs, executor, progress, command))]
#[expect(
    clippy::too_many_arguments,
    reason = "mirrors the keyword arguments of forage.sweep"
)]
pub fn sweep_run<'py>(
    py: Python<'py>,
    request: &Bound<'py, PyDict>,
    out: PathBuf,
    resume: bool,
    jobs: usize,
    executor: Option<Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
    command: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let req = request_from(request)?;
    let set = req.set.clone().unwrap_or_default();
    let keys: Vec<String> = req.grid.iter().flatten().map(|(k, _)| k.clone()).collect();
    let ctx = Ctx {
        set: &set,
        grid: &keys,
        sweep: true,
    };
    // The curves file is read first so that its errors name `curves` (not `out`).
    if let Some(p) = &req.curves {
        forage_lab::allocation::read_curves(p).map_err(|e| lab_error(py, &e, ctx, "curves"))?;
    }
    let target = SweepTarget {
        out: (!resume).then(|| out.clone()),
        resume: resume.then(|| out.clone()),
        shard: None,
        command: command.to_string(),
    };
    // An executor is refused before the folder is made: an allocation sweep runs in-process.
    if executor.is_some() && is_allocation_sweep(&req, &target) {
        return Err(forage_error(
            py,
            "executor: not available for an allocation sweep (it runs in-process: give \
             executor=None)",
            "executor",
            vec!["None".into()],
        ));
    }
    match OpenSweep::prepare(&req, &target).map_err(|e| lab_error(py, &e, ctx, "out"))? {
        OpenSweep::Allocation(folder) => {
            let run = crate::interrupt::run(py, progress.as_ref(), |go, tick| {
                folder.run_while(jobs, episodes_to(tick), None, go)
            });
            let ran = finished_or(py, run, folder.is_finished(), || folder.report(), ctx)?;
            crate::allocation::allocation_result(py, &folder, ran, ctx)
        }
        OpenSweep::Partition(folder) => {
            partition_run(py, &folder, jobs, executor, progress.as_ref())
        }
    }
}

/// The episodes a run ran, or its error. An interrupt or an exception of the progress
/// callback (the `Err` of `run`) that came once every row was in leaves a finished folder:
/// its report is written (`report`) before the exception is raised, so the folder is whole.
fn finished_or<T>(
    py: Python<'_>,
    run: PyResult<Result<usize, forage_lab::LabError>>,
    finished: bool,
    report: impl FnOnce() -> Result<T, forage_lab::LabError>,
    ctx: Ctx<'_>,
) -> PyResult<usize> {
    match run {
        Ok(ran) => ran.map_err(|e| lab_error(py, &e, ctx, "out")),
        Err(stopped) if finished => match report() {
            Ok(_) => Err(stopped),
            Err(e) => {
                let failed = lab_error(py, &e, ctx, "out");
                failed.set_cause(py, Some(stopped));
                Err(failed)
            }
        },
        Err(stopped) => Err(stopped),
    }
}

/// Whether `req` and `target` make (or resume) a task-allocation sweep; a request whose plan
/// is refused is left to [`OpenSweep::prepare`], which reports it.
fn is_allocation_sweep(req: &SweepRequest, target: &SweepTarget) -> bool {
    match &target.resume {
        Some(dir) => forage_lab::folder::holds::<ComparePlan>(dir),
        None => matches!(SweepPlan::for_request(req), Ok(SweepPlan::Allocation(_))),
    }
}

/// Runs the topology sweep's missing episodes in-process or through `executor`, then ranks it.
fn partition_run<'py>(
    py: Python<'py>,
    folder: &SweepFolder,
    jobs: usize,
    executor: Option<Bound<'py, PyAny>>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = folder.spec().clone();
    let keys = grid_keys(&spec);
    let ctx = sweep_ctx(&spec, &keys);
    let run = match &executor {
        None => crate::interrupt::run(py, progress, |go, tick| {
            folder.run_while(jobs, episodes_to(tick), None, go)
        }),
        Some(exec) => executor_run(py, folder, exec, &spec, progress),
    };
    let rank = || folder.rank_recorded();
    let ran = finished_or(py, run, folder.is_finished(), rank, ctx)?;
    let md = rank().map_err(|e| lab_error(py, &e, ctx, "out"))?;
    from_json(
        py,
        &json!({ "kind": "partition", "ran": ran, "borda_md": md }),
    )
}

/// Runs the topology sweep's missing episodes through `executor`. The rows come back on this
/// thread, which holds the GIL: the callback is called directly, and a Ctrl-C raises in the
/// executor's Python code. The first exception of either stops the run (no further row is
/// taken; the finished ones stay in the journal) and is the `Err`.
fn executor_run(
    py: Python<'_>,
    folder: &SweepFolder,
    exec: &Bound<'_, PyAny>,
    spec: &GridSpec,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Result<usize, forage_lab::LabError>> {
    let callback = progress.map(|p| p.clone().unbind());
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let show = |p: Progress| {
        if let (Some(cb), Progress::Episode { n, total }) = (&callback, p)
            && let Ok(mut first) = raised.lock()
            && first.is_none()
        {
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, (n, total)) {
                    *first = Some(e);
                }
            });
        }
    };
    let stopped = || raised.lock().map_or(true, |r| r.is_some());
    let py_err: RefCell<Option<PyErr>> = RefCell::new(None);
    let r = folder.run_with(
        |episodes, done| {
            let res = map_cells(py, exec, spec, episodes, done, &stopped);
            res.map_err(|e| {
                *py_err.borrow_mut() = Some(e);
                forage_lab::LabError::Threads("the executor failed".into())
            })
        },
        show,
    );
    if let Some(e) = raised.into_inner().ok().flatten() {
        return Err(e);
    }
    if let Some(e) = py_err.into_inner() {
        return Err(e);
    }
    Ok(r)
}

/// The progress of a folder's run as (episodes done, total) ticks.
fn episodes_to<'a>(tick: &'a crate::interrupt::Tick<'a>) -> impl Fn(Progress) + Sync + 'a {
    move |p| {
        if let Progress::Episode { n, total } = p {
            tick(n, total);
        }
    }
}

fn grid_keys(spec: &GridSpec) -> Vec<String> {
    spec.grid.iter().map(|(k, _)| k.clone()).collect()
}

fn sweep_ctx<'a>(spec: &'a GridSpec, keys: &'a [String]) -> Ctx<'a> {
    Ctx {
        set: &spec.set,
        grid: keys,
        sweep: true,
    }
}

/// The pending episodes handed to the executor at once (`FORAGE_EXECUTOR_BATCH` in tests).
const EXECUTOR_BATCH: usize = 4096;

/// How many pending episodes are handed to the executor at once: [`EXECUTOR_BATCH`], or the
/// test hook `FORAGE_EXECUTOR_BATCH` (a whole number >= 1; never set in use).
fn executor_batch() -> usize {
    std::env::var("FORAGE_EXECUTOR_BATCH")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&n| n >= 1)
        .unwrap_or(EXECUTOR_BATCH)
}

/// Maps `forage._run_cell` over the pending episodes through `executor`
/// (`forage._executor.map_cells`), handing each row back as it comes. The cells are made and
/// handed over in batches of [`executor_batch`] in grid order, so a sweep of a million
/// episodes holds one batch, not a million cells (each batch's last cells run while the
/// executor has no more to start: a few cells' time per batch). Once `stopped()` (the
/// progress callback raised) no further row is taken and no further batch handed over.
fn map_cells(
    py: Python<'_>,
    executor: &Bound<'_, PyAny>,
    spec: &GridSpec,
    episodes: &forage_lab::folder::Episodes<'_>,
    done: &(dyn Fn(&SweepKey, FinishedRow) + Sync),
    stopped: &dyn Fn() -> bool,
) -> PyResult<()> {
    let every = spec.timeseries_every;
    let batch = executor_batch();
    let mapper = py.import("forage._executor")?.getattr("map_cells")?;
    let mut pending = episodes.iter().peekable();
    while pending.peek().is_some() && !stopped() {
        // A batch's cells, each with its index in the batch.
        let mut cells: Vec<Value> = Vec::with_capacity(batch);
        let mut keys: Vec<SweepKey> = Vec::with_capacity(batch);
        for (k, c) in pending.by_ref().take(batch) {
            cells.push(cell_json(keys.len(), spec, &k, c.seed, every));
            keys.push(k);
        }
        let results = mapper.call1((executor, from_json(py, &Value::Array(cells))?))?;
        for item in results.try_iter()? {
            if stopped() {
                return Ok(());
            }
            let item = item?;
            let d = item.cast::<PyDict>()?;
            let get = |k: &str| {
                d.get_item(k)?.ok_or_else(|| {
                    forage_error(
                        py,
                        &format!("executor: a result without `{k}`"),
                        "executor",
                        Vec::new(),
                    )
                })
            };
            let index: usize = get("index")?.extract()?;
            let key = keys.get(index).ok_or_else(|| {
                forage_error(py, "executor: a result of no cell", "executor", Vec::new())
            })?;
            done(
                key,
                FinishedRow {
                    episode: get("episode")?.extract()?,
                    timing: get("timing")?.extract()?,
                    series: get("series")?.extract()?,
                },
            );
        }
    }
    Ok(())
}

/// Borda standings (forage-lab's `borda`) of `cells`, each a list of (candidate, mean, cost);
/// `points` by rank (default: the thesis's for the number of candidates); ties after cost by
/// `order`. Best first: (candidate, rank counts, points, mean cost).
#[pyfunction]
#[pyo3(signature = (cells, points, order))]
pub fn borda_standings(
    cells: Vec<Vec<(String, f64, f64)>>,
    points: Option<Vec<f64>>,
    order: Vec<String>,
) -> Vec<(String, Vec<u32>, f64, f64)> {
    let cells: Vec<Vec<Entry>> = cells
        .into_iter()
        .map(|c| {
            c.into_iter()
                .map(|(candidate, mean, cost)| Entry {
                    candidate,
                    mean,
                    cost,
                })
                .collect()
        })
        .collect();
    let order: Vec<&str> = order.iter().map(String::as_str).collect();
    borda(&cells, points.as_deref(), &order)
        .into_iter()
        .map(|s| (s.candidate, s.rank_counts, s.points, s.cost))
        .collect()
}

/// Checks the finished sweep folder `out` (a partition or an allocation sweep) as
/// `forage-cli sweep --verify` does: every row against its digest, then `sample` re-run rows
/// (None: all) compared byte for byte. Returns the rows, the problems, the re-run count, the
/// rows that differ and the report text.
#[pyfunction]
#[pyo3(signature = (out, sample, jobs))]
pub fn sweep_verify<'py>(
    py: Python<'py>,
    out: PathBuf,
    sample: Option<usize>,
    jobs: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let sample = sample.map_or(
        forage_lab::folder::Sample::All,
        forage_lab::folder::Sample::Some,
    );
    let v = py
        .detach(|| OpenSweep::open(&out, None)?.verify(sample, jobs))
        .map_err(|e| lab_error(py, &e, Ctx::default(), "out"))?;
    let problems: Vec<Value> = v
        .problems
        .iter()
        .map(|(line, key, why)| json!({ "line": line, "key": key, "reason": why }))
        .collect();
    let differ: Vec<Value> = v
        .differ
        .iter()
        .map(|(line, key, cols)| json!({ "line": line, "key": key, "columns": cols }))
        .collect();
    from_json(
        py,
        &json!({
            "ok": v.ok(),
            "rows": v.rows,
            "rerun": v.rerun,
            "problems": problems,
            "differ": differ,
            "report": v.render(),
        }),
    )
}
