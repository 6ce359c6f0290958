//! Running a programme of experiments: each sweep (and reading) as a sweep folder under
//! `DIR/<experiment>/`, resumed when it is there; curves, time series and traces as one file
//! each, with the definition that made it beside it (`made-by.json`) so that a rerun reuses it
//! only when nothing changed. Every table is then laid out from the files on disk.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::experiment::{Experiment, Kind, Layout, Reading, SweepSpec};
use super::layout::{Cell, Orders, Rendered, Row, lay_out};
use super::reference::{References, compare};
use super::render::{markdown, table_csv};
use super::{Programme, ROBOT_STEPS_PER_CORE_S};
use crate::SweepGrid;
use crate::allocation::{
    CurveKey, CurvesPlan, envelope_regions_for, optimum, parse_curves, range_max, regions_for,
    run_curves,
};
use crate::error::LabError;
use crate::folder::Progress;
use crate::folder::journal::text_hash;
use crate::io::output::write_atomic;
use crate::io::table::Table;
use crate::sweep::{SweepPlan, SweepRequest, SweepTarget, sweep};

/// Where a programme reports as it goes (from worker threads too).
pub type Log<'a> = dyn Fn(&str) + Sync + 'a;

/// What one experiment did.
#[derive(Clone, Debug)]
pub struct ExperimentDone {
    /// Its name.
    pub name: String,
    /// Episodes run now (0 when every result was on disk).
    pub ran: usize,
    /// Episodes behind its tables.
    pub episodes: usize,
    /// Wall time, seconds.
    pub wall_s: f64,
    /// Its sweep folders, relative to the output folder.
    pub folders: Vec<PathBuf>,
}

/// What a programme did.
#[derive(Clone, Debug)]
pub struct Done {
    /// Each experiment.
    pub experiments: Vec<ExperimentDone>,
    /// The report (`report.md`).
    pub report: String,
    /// Its path.
    pub report_path: PathBuf,
}

/// The folder of sweep `s` under `reading` in the experiment's folder.
fn folder_of(s: &SweepSpec, reading: Option<&Reading>) -> PathBuf {
    match reading {
        Some(r) => PathBuf::from(&r.label).join(&s.label),
        None => PathBuf::from(&s.label),
    }
}

/// Each (sweep, reading) of `e`: its request and folder (relative to the experiment's).
fn runs(e: &Experiment, reps: Option<u64>) -> Vec<(SweepRequest, PathBuf, String, String)> {
    let readings: Vec<Option<&Reading>> = if e.readings.is_empty() {
        vec![None]
    } else {
        e.readings.iter().map(Some).collect()
    };
    let mut out = Vec::new();
    for r in &readings {
        for s in &e.sweeps {
            out.push((
                e.request(s, *r, reps),
                folder_of(s, *r),
                s.label.clone(),
                r.map(|r| r.label.clone()).unwrap_or_default(),
            ));
        }
    }
    out
}

/// The grid of a partition request (series and traces run on it).
fn partition_grid(
    req: &SweepRequest,
    what: &str,
) -> Result<crate::partition::grid::GridSpec, LabError> {
    match SweepPlan::for_request(req)? {
        SweepPlan::Partition(g, _) => Ok(g),
        SweepPlan::Allocation(_) => Err(LabError::invalid(
            "kind",
            format!("a {what} experiment runs task-partitioning scenarios only"),
            "kind = \"sweep\" for an allocation scenario",
        )),
    }
}

/// The curves plan of `e` at `reps`.
fn curves_plan(e: &Experiment, reps: Option<u64>) -> Option<CurvesPlan> {
    e.curves.as_ref().map(|c| CurvesPlan {
        scenario: c.scenario.clone(),
        set: c.set.clone(),
        rates: c.rates.clone(),
        max_robots: c.robots,
        reps: reps.unwrap_or(c.reps),
        seed: c.seed,
        strategy: c.strategy.clone(),
        challenge: c.challenge.clone(),
        steps: c.steps,
        first_period: 2,
    })
}

/// Episodes and robot-steps of `e` at `reps`.
pub fn size(e: &Experiment, reps: Option<u64>) -> Result<(usize, f64), LabError> {
    let mut episodes = 0;
    let mut robot_steps = 0.0;
    let mut add = |cfgs: &mut dyn Iterator<Item = &forage_core::episode::EpisodeConfig>| {
        for c in cfgs {
            episodes += 1;
            robot_steps += f64::from(c.robots) * c.steps.unwrap_or(c.scenario.steps) as f64;
        }
    };
    if let Some(plan) = curves_plan(e, reps) {
        let cells = crate::allocation::curve_configs(&plan)?;
        add(&mut cells.iter().map(|(_, _, c)| c));
        return Ok((episodes, robot_steps));
    }
    for (req, ..) in runs(e, reps) {
        let eps = match SweepPlan::for_request(&req)? {
            SweepPlan::Partition(g, _) => g.episodes()?,
            SweepPlan::Allocation(p) => p.episodes()?,
        };
        let only_first = e.kind == Kind::Trace;
        // The traced robot must be in every team, checked before anything runs.
        if let Some(t) = &e.trace
            && let Some((k, _)) = eps.iter().find(|(k, _)| t.robot >= k.robots)
        {
            return Err(LabError::Content {
                path: format!("experiment {}", e.name),
                message: format!(
                    "`trace.robot` = {}: the team of {} has no such robot; allowed: 0 to {}",
                    t.robot,
                    k.robots,
                    k.robots - 1
                ),
            });
        }
        add(&mut eps
            .iter()
            .filter(|(k, _)| !only_first || k.rep == 0)
            .map(|(_, c)| c));
    }
    Ok((episodes, robot_steps))
}

/// The estimated wall time of `robot_steps` on this machine's cores.
pub fn estimate_s(robot_steps: f64) -> f64 {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    robot_steps / (ROBOT_STEPS_PER_CORE_S * cores as f64)
}

/// The rows of a CSV file, each a map from its header's names, with `extra` added.
fn rows_of(path: &Path, extra: &[(&str, &str)]) -> Result<Vec<Row>, LabError> {
    let t = Table::read(path)?;
    let names: Vec<String> = t.header.iter().map(str::to_string).collect();
    Ok(t.rows
        .iter()
        .map(|r| {
            let mut m: Row = names
                .iter()
                .cloned()
                .zip(r.iter().map(str::to_string))
                .collect();
            for (k, v) in extra {
                m.insert((*k).to_string(), (*v).to_string());
            }
            m
        })
        .collect())
}

/// Whether `file` in `dir` was made by `made_by` (a definition's JSON): `Ok(true)` when it and
/// its `made-by.json` are there and agree, `Ok(false)` when the file is not (nor a mark of
/// another definition), else a refusal.
fn reusable(dir: &Path, file: &str, made_by: &str) -> Result<bool, LabError> {
    let mark = dir.join("made-by.json");
    let there = dir.join(file).is_file();
    match forage_core::files::read_text_if_there(&mark, forage_core::files::TEXT_CAP)
        .map_err(|e| LabError::read(&mark, e))?
    {
        // The mark is written first: a file missing after it was cut short and runs again.
        Some(saved) if saved == made_by => Ok(there),
        Some(_) => Err(LabError::folder(
            dir,
            "was made by another definition of this experiment or another --reps; give \
             another --out, or remove this folder to run it again",
        )),
        None if there => Err(LabError::folder(
            &dir.join(file),
            "is not forage's (no made-by.json beside it); give another --out",
        )),
        None => Ok(false),
    }
}

/// Writes `made-by.json` and then `file` (each atomically): a kill between them leaves the
/// mark without the file, which runs again.
fn keep(dir: &Path, file: &str, bytes: &[u8], made_by: &str) -> Result<(), LabError> {
    std::fs::create_dir_all(dir).map_err(|e| LabError::io(dir, e))?;
    write_atomic(&dir.join("made-by.json"), made_by.as_bytes())?;
    write_atomic(&dir.join(file), bytes)
}

fn progress_line<'a>(log: &'a Log<'a>, what: &'a str) -> impl Fn(Progress) + Sync + 'a {
    move |p| match p {
        Progress::Resuming { done, total } => {
            log(&format!("{what}: resuming, {done} on disk, {total} to run"));
        }
        Progress::Episode { n, total } if n == total || n % 500 == 0 => {
            log(&format!("{what}: {n}/{total} episodes"));
        }
        Progress::Episode { .. } => {}
        Progress::Dropped { line, reason } => {
            log(&format!(
                "{what}: warning: partial row at line {line} dropped ({reason})"
            ));
        }
    }
}

/// Runs the sweeps of `e` into `dir` (resuming what is there); their rows, the episodes run
/// now and the folders.
fn run_sweeps(
    e: &Experiment,
    dir: &Path,
    p: &Programme,
    log: &Log<'_>,
) -> Result<(Vec<Row>, usize, Vec<PathBuf>), LabError> {
    let mut rows = Vec::new();
    let mut ran = 0;
    let mut folders = Vec::new();
    for (req, rel, label, reading) in runs(e, p.reps) {
        let folder = dir.join(&rel);
        // A folder holds a sweep once its grid.json is there (written last); one whose making
        // was cut short is made again.
        let target = if folder.join("grid.json").is_file() {
            SweepTarget {
                resume: Some(folder.clone()),
                ..SweepTarget::default()
            }
        } else {
            SweepTarget {
                out: Some(folder.clone()),
                command: format!("forage-cli reproduce {} (sweep {label})", e.name),
                ..SweepTarget::default()
            }
        };
        let what = format!("{}/{}", e.name, rel.display());
        let done = sweep(&req, &target, p.jobs, progress_line(log, &what))?;
        ran += done.ran;
        rows.extend(rows_of(
            &folder.join("episodes.csv"),
            &[("sweep", &label), ("reading", &reading)],
        )?);
        folders.push(PathBuf::from(&e.name).join(rel));
    }
    Ok((rows, ran, folders))
}

/// The key columns of a series or trace row.
fn key_fields(
    label: &str,
    reading: &str,
    scenario: &str,
    k: &crate::folder::grid::SweepKey,
    grid: &[(String, Vec<String>)],
) -> Vec<(String, String)> {
    let mut f = vec![
        ("sweep".to_string(), label.to_string()),
        ("reading".to_string(), reading.to_string()),
        ("scenario".to_string(), scenario.to_string()),
        ("challenge".to_string(), k.challenge.clone()),
        ("robots".to_string(), k.robots.to_string()),
    ];
    for ((key, _), v) in grid.iter().zip(&k.grid) {
        f.push((key.clone(), v.clone()));
    }
    f.extend([
        ("strategy".to_string(), k.strategy.clone()),
        ("topology".to_string(), k.topology.clone()),
        ("rep".to_string(), k.rep.to_string()),
    ]);
    f
}

/// Rows of (name, field) lists as CSV. The header is every name, in the order first met; each
/// row writes its fields by name (empty where it has none): two sweeps of an experiment may
/// list their grid keys in other orders, or other keys.
pub(super) fn csv_of(rows: &[Vec<(String, String)>]) -> Result<Vec<u8>, LabError> {
    let mut header: Vec<String> = Vec::new();
    for r in rows {
        for (k, _) in r {
            if !header.contains(k) {
                header.push(k.clone());
            }
        }
    }
    let records = rows.iter().map(|r| {
        let in_order = r.len() == header.len() && r.iter().zip(&header).all(|((k, _), h)| k == h);
        if in_order {
            r.iter().map(|(_, v)| v.clone()).collect::<Vec<_>>()
        } else {
            header
                .iter()
                .map(|h| {
                    r.iter()
                        .find(|(k, _)| k == h)
                        .map(|(_, v)| v.clone())
                        .unwrap_or_default()
                })
                .collect()
        }
    });
    crate::io::table::to_csv(std::iter::once(header.clone()).chain(records)).map_err(|e| {
        LabError::Content {
            path: "series".into(),
            message: e.to_string(),
        }
    })
}

/// Runs a series or trace experiment into `dir/<file>` (or reuses it); its rows.
fn run_samples(
    e: &Experiment,
    dir: &Path,
    p: &Programme,
    log: &Log<'_>,
) -> Result<(Vec<Row>, usize), LabError> {
    let file = if e.kind == Kind::Series {
        "series.csv"
    } else {
        "trace.csv"
    };
    let mut plans = Vec::new();
    for (req, _, label, reading) in runs(e, p.reps) {
        plans.push((partition_grid(&req, e.kind.name())?, label, reading));
    }
    let made_by = serde_json::to_string_pretty(&serde_json::json!({
        "experiment": e.name,
        "kind": e.kind.name(),
        "grids": plans
            .iter()
            .map(|(g, l, r)| {
                let text = forage_core::scenario::resolve(&g.scenario).map(|(_, t)| text_hash(&t)).ok();
                serde_json::json!({"sweep": l, "reading": r, "grid": g, "scenario_hash": text})
            })
            .collect::<Vec<_>>(),
        "series_every": e.series.as_ref().map(|s| s.every),
        "trace": e.trace.as_ref().map(|t| (t.robot, t.every)),
    }))
    .unwrap_or_default();
    let mut ran = 0;
    if !reusable(dir, file, &made_by)? {
        let mut out: Vec<Vec<(String, String)>> = Vec::new();
        for (grid, label, reading) in &plans {
            let mut eps = grid.episodes()?;
            if let Some(t) = &e.trace {
                eps.retain(|(k, _)| k.rep == 0);
                for (k, c) in &mut eps {
                    if t.robot >= k.robots {
                        return Err(LabError::invalid(
                            "trace.robot",
                            format!("= {}: the team of {} has no such robot", t.robot, k.robots),
                            format!("0 to {}", k.robots - 1),
                        ));
                    }
                    c.robot_trace = Some(vec![t.robot]);
                }
            }
            if let Some(s) = &e.series {
                for (_, c) in &mut eps {
                    c.timeseries_every = Some(s.every);
                }
            }
            let keys: Vec<_> = eps.iter().map(|(k, _)| k.clone()).collect();
            let total = eps.len();
            let what = format!("{}/{}", e.name, label);
            let results = crate::batch::run_all_with(
                eps.into_iter().map(|(_, c)| c).collect(),
                p.jobs,
                |n| {
                    if n == total || n % 500 == 0 {
                        log(&format!("{what}: {n}/{total} episodes"));
                    }
                },
            )?;
            ran += total;
            for (k, r) in keys.iter().zip(&results) {
                let key = key_fields(label, reading, &grid.scenario, k, &grid.grid);
                if e.series.is_some() {
                    for t in &r.timeseries {
                        let mut row = key.clone();
                        row.push(("step".into(), t.step.to_string()));
                        row.push(("cache_delay".into(), t.cache_delay.to_string()));
                        row.push(("delivered".into(), t.delivered.to_string()));
                        row.push(("partitioning".into(), t.partitioning.to_string()));
                        row.push((
                            "partitioning_share".into(),
                            format!("{}", f64::from(t.partitioning) / f64::from(k.robots)),
                        ));
                        for (task, n) in ["PS", "DC", "PC", "DN", "S", "H"].iter().zip(t.by_task) {
                            row.push(((*task).to_string(), n.to_string()));
                        }
                        out.push(row);
                    }
                }
                if let Some(t) = &e.trace {
                    let steps = r.summary.steps;
                    let mut s = t.every;
                    while s <= steps {
                        if let Some(ev) = r.robot_trace.iter().rev().find(|ev| ev.step <= s) {
                            let mut row = key.clone();
                            let opt = |x: Option<String>| x.unwrap_or_default();
                            row.push(("step".into(), s.to_string()));
                            row.push(("event_step".into(), ev.step.to_string()));
                            row.push(("pnp".into(), format!("{}", ev.pnp)));
                            row.push(("gamma".into(), opt(ev.gamma.map(|g| format!("{g}")))));
                            row.push((
                                "aimed_degree".into(),
                                opt(ev.aimed_degree.map(|d| d.to_string())),
                            ));
                            row.push(("degree".into(), ev.degree.to_string()));
                            out.push(row);
                        }
                        s += t.every;
                    }
                }
            }
        }
        keep(dir, file, &csv_of(&out)?, &made_by)?;
    }
    Ok((rows_of(&dir.join(file), &[])?, ran))
}

/// Runs a curves experiment into `dir/curves.csv` (or reuses it); its rows, the curves' text
/// and the episodes run.
fn run_curves_file(
    e: &Experiment,
    dir: &Path,
    p: &Programme,
    log: &Log<'_>,
) -> Result<(Vec<Row>, String, usize), LabError> {
    let plan = curves_plan(e, p.reps).ok_or_else(|| {
        LabError::invalid(
            "curves",
            format!("{}: kind = \"curves\" needs a [curves] section", e.source),
            "a [curves] section",
        )
    })?;
    let scenario_hash = forage_core::scenario::resolve(&plan.scenario)
        .map(|(_, t)| text_hash(&t))
        .ok();
    let made_by = serde_json::to_string_pretty(&serde_json::json!({
        "experiment": e.name,
        "curves": e.curves,
        "reps": plan.reps,
        "scenario_hash": scenario_hash,
    }))
    .unwrap_or_default();
    let mut ran = 0;
    if !reusable(dir, "curves.csv", &made_by)? {
        let what = format!("{}/curves", e.name);
        let c = run_curves(&plan, p.jobs, |n, total| {
            if n == total || n % 500 == 0 {
                log(&format!("{what}: {n}/{total} episodes"));
            }
        })?;
        ran = c.episodes;
        let bytes = crate::allocation::curves_csv(&c.curves).map_err(|e| LabError::Content {
            path: dir.join("curves.csv").display().to_string(),
            message: e.to_string(),
        })?;
        keep(dir, "curves.csv", &bytes, &made_by)?;
    }
    let path = dir.join("curves.csv");
    let text = forage_core::files::read_text(&path, forage_core::files::TABLE_CAP)
        .map_err(|err| LabError::read(&path, err))?;
    Ok((rows_of(&path, &[])?, text, ran))
}

/// The optimum table of a curves experiment, from its curves' text.
fn optimum_table(
    e: &Experiment,
    name: &str,
    title: &str,
    notes: &[String],
    curves_text: &str,
    path: &str,
) -> Result<Rendered, LabError> {
    let curves = parse_curves(path, curves_text)?;
    let mut out = Rendered {
        name: name.to_string(),
        title: title.to_string(),
        row_header: vec!["set-up".into()],
        columns: [
            "thesis",
            "forage's optimum",
            "total (SE)",
            "within one SE",
            "concave envelopes' best",
            "phi = 1/a (SE)",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
        notes: notes.to_vec(),
    };
    let dashed = |d: &[u32]| d.iter().map(u32::to_string).collect::<Vec<_>>().join("-");
    let text = |s: String| Cell {
        text: s,
        value: None,
        sd: None,
        n: 1,
    };
    for o in e.curves.iter().flat_map(|c| &c.optima) {
        let keys: Vec<CurveKey> = o.rates.iter().map(|&r| CurveKey::Rate(r)).collect();
        let regions = regions_for(&curves, &keys, o.robots)?;
        let best = optimum(&regions, o.robots)?;
        let envelopes = envelope_regions_for(&curves, &keys, o.robots)?;
        let env = crate::allocation::envelope_best(&regions, &envelopes, o.robots, &best)?;
        let near: Vec<String> = best.near.iter().map(|s| dashed(&s.distribution)).collect();
        let phi = match range_max(&curves, &keys, o.robots) {
            Ok(m) => format!("{:.3} ({:.3})", m.phi, m.phi_se),
            Err(_) => "-".into(),
        };
        let label = format!(
            "{} robots, rates {}",
            o.robots,
            o.rates
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join("/")
        );
        out.rows.push((
            vec![label],
            vec![
                text(if o.thesis.is_empty() {
                    "-".into()
                } else {
                    o.thesis.clone()
                }),
                text(dashed(&best.best.distribution)),
                Cell {
                    text: format!("{:.3} ({:.3})", best.best.total, best.se),
                    value: Some(best.best.total),
                    sd: None,
                    n: 1,
                },
                text(format!("{}: {}", near.len(), near.join(", "))),
                text(dashed(&env.best.distribution)),
                text(phi),
            ],
        ));
    }
    Ok(out)
}

/// The episodes behind an experiment's rows, read off them: one row each for a sweep, the
/// replicates `n` of each point for curves, the distinct episode keys (every dimension but
/// `step`) of a series or trace.
fn episodes_behind(e: &Experiment, rows: &[Row]) -> usize {
    match e.kind {
        Kind::Sweep => rows.len(),
        Kind::Curves => rows
            .iter()
            .filter_map(|r| r.get("n").and_then(|n| n.parse::<usize>().ok()))
            .sum(),
        Kind::Series | Kind::Trace => {
            let dims: Vec<String> = e.dimensions().into_iter().filter(|d| d != "step").collect();
            let keys: std::collections::BTreeSet<Vec<&str>> = rows
                .iter()
                .map(|r| {
                    dims.iter()
                        .map(|d| r.get(d).map_or("", String::as_str))
                        .collect()
                })
                .collect();
            keys.len()
        }
    }
}

/// The order of each dimension's values as `e`'s sweeps list them (their defaults where a
/// sweep gives none; structures by canonical name, as the rows write them).
fn orders(e: &Experiment, reps: Option<u64>) -> Result<Orders, LabError> {
    let mut o: Orders = BTreeMap::new();
    let mut add = |k: &str, vs: &[String]| {
        let list = o.entry(k.to_string()).or_default();
        for v in vs {
            if !list.contains(v) {
                list.push(v.clone());
            }
        }
    };
    let labels: Vec<String> = e.sweeps.iter().map(|s| s.label.clone()).collect();
    add("sweep", &labels);
    let readings: Vec<String> = e.readings.iter().map(|r| r.label.clone()).collect();
    add("reading", &readings);
    for (req, ..) in runs(e, reps) {
        match SweepPlan::for_request(&req)? {
            SweepPlan::Partition(g, _) => {
                add("strategy", &g.strategies);
                add("topology", &g.candidate_order());
                add("challenge", &g.challenges);
                for (k, vs) in &g.grid {
                    add(k, vs);
                }
            }
            SweepPlan::Allocation(p) => {
                add("strategy", &p.strategies);
                add("topology", &p.topologies);
            }
        }
    }
    Ok(o)
}

/// Runs every experiment of `experiments` as `p` says and writes the report; `log` hears the
/// progress.
pub fn run_programme(
    experiments: &[Experiment],
    p: &Programme,
    log: &Log<'_>,
) -> Result<Done, LabError> {
    crate::limits::check_jobs(p.jobs)?;
    if let Some(r) = p.reps {
        crate::limits::check_reps(r)?;
    }
    crate::limits::check_points(p.points.as_deref())?;
    // Every experiment's episodes are made (not run) first: a value one of them refuses (a
    // curve's `--reps 1`) stops the programme before the first runs, not after.
    super::list(experiments, p.reps)?;
    let references = match &p.reference {
        Some(path) => Some(References::read(path)?),
        None => None,
    };
    if let Some(r) = &references {
        r.check_names(experiments)?;
    }
    std::fs::create_dir_all(&p.out).map_err(|e| LabError::io(&p.out, e))?;
    let mut report = String::from("# forage reproduce: the thesis's experiments\n\n");
    report.push_str(&match p.reps {
        Some(r) => format!(
            "Every sweep, curve point and series at {r} replicates (`--reps {r}`), not the thesis's.\n"
        ),
        None => "Replicates as the thesis ran them (each experiment says how many).\n".into(),
    });
    report.push_str(
        "A cell is forage's mean (sd) over the replicates unless its table says otherwise. Each \
         experiment's folder holds its sweep folders (episodes.csv, digests, journal: \
         `forage-cli sweep --resume` / `--verify` work on them) or its one result file, and one \
         CSV per table; wall times are in timings.csv.\n",
    );
    let mut done = Vec::new();
    let mut timings: Vec<Vec<String>> = vec![
        ["experiment", "episodes_run", "episodes", "wall_s"]
            .map(String::from)
            .to_vec(),
    ];
    for e in experiments {
        let start = Instant::now();
        let dir = p.out.join(&e.name);
        log(&format!("{}: {} ({})", e.name, e.title, e.mirrors));
        let mut curves_text = None;
        let (rows, ran, folders) = match e.kind {
            Kind::Sweep => run_sweeps(e, &dir, p, log)?,
            Kind::Series | Kind::Trace => {
                let (rows, ran) = run_samples(e, &dir, p, log)?;
                (rows, ran, Vec::new())
            }
            Kind::Curves => {
                let (rows, text, ran) = run_curves_file(e, &dir, p, log)?;
                curves_text = Some(text);
                (rows, ran, Vec::new())
            }
        };
        let episodes = episodes_behind(e, &rows);
        report.push_str(&format!(
            "\n## {}: {} (mirrors {})\n\n",
            e.name, e.title, e.mirrors
        ));
        if !e.note.is_empty() {
            report.push_str(e.note.trim());
            report.push_str("\n\n");
        }
        report.push_str(&format!("{episodes} episodes"));
        if !folders.is_empty() {
            let names: Vec<String> = folders
                .iter()
                .map(|f| format!("`{}`", f.display()))
                .collect();
            report.push_str(&format!(" in {}", names.join(", ")));
        }
        report.push_str(".\n");
        let ord = orders(e, p.reps)?;
        for t in &e.tables {
            let table = match t.layout {
                Layout::Optimum => optimum_table(
                    e,
                    &t.name,
                    &t.title,
                    &t.notes,
                    curves_text.as_deref().unwrap_or_default(),
                    &dir.join("curves.csv").display().to_string(),
                )?,
                _ => lay_out(t, &rows, &ord, p.points.as_deref()),
            };
            let against = references
                .as_ref()
                .map(|r| compare(r, &e.name, &table))
                .transpose()?
                .flatten();
            report.push('\n');
            report.push_str(&markdown(&table, against.as_ref()));
            write_atomic(
                &dir.join(format!("{}.csv", t.name)),
                &table_csv(&table, against.as_ref())?,
            )?;
        }
        let wall_s = start.elapsed().as_secs_f64();
        timings.push(vec![
            e.name.clone(),
            ran.to_string(),
            episodes.to_string(),
            format!("{wall_s:.2}"),
        ]);
        log(&format!(
            "{}: {ran} episodes run now in {wall_s:.1} s",
            e.name
        ));
        done.push(ExperimentDone {
            name: e.name.clone(),
            ran,
            episodes,
            wall_s,
            folders,
        });
    }
    let report_path = p.out.join("report.md");
    write_atomic(&report_path, report.as_bytes())?;
    let bytes = crate::io::table::to_csv(timings).map_err(|e| LabError::Content {
        path: "timings.csv".into(),
        message: e.to_string(),
    })?;
    write_atomic(&p.out.join("timings.csv"), &bytes)?;
    Ok(Done {
        experiments: done,
        report,
        report_path,
    })
}
