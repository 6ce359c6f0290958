//! One entry point for every sweep: which sweep a scenario runs (the topology sweep of MODEL.md
//! §4 or the task-allocation comparison of §3.5), each one's default grid, the checks of what a
//! front end was given (options the sweep does not take, a resume's given values against the
//! folder's), and the walk from a request to a finished folder ([`sweep`]). `forage-cli sweep`
//! and `forage.sweep` translate their flags and keywords into a [`SweepRequest`] and print what
//! comes back; they hold no default and no check of their own.

use std::path::{Path, PathBuf};
use std::time::Instant;

use forage_core::BUILTIN_CHALLENGES;
use forage_core::scenario::ModelKind;

use crate::allocation::{AllocationFolder, ComparePlan};
use crate::batch::ObserverFactory;
use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::folder::journal::{Ranking, ResumeRequest};
use crate::folder::{Progress, Sample, Shard, Verification, default_dir, holds, provenance};
use crate::partition::SweepFolder;
use crate::partition::grid::GridSpec;
use crate::plugins::Plugins;

/// The scenario of a request that names none: the NetLogo-like topology sweep.
pub const DEFAULT_SCENARIO: &str = "partition-sweep";

/// The base seed of the topology sweep, `calibrate` and `detect` when none is given.
pub const DEFAULT_SEED: u64 = 2026;

/// The defaults of the topology sweep.
impl GridSpec {
    /// The thesis's topology sweep of `scenario` (MODEL.md §4): greedy, m-agu and m-2011 over
    /// none, ring, small-world, full and gama, teams of 10, 14, 20, 24 and 30, the
    /// reoccurring challenge, 20 replicates, seed 2026, the scenario's episode length.
    pub fn thesis(scenario: &str) -> GridSpec {
        let strings = |v: &[&str]| v.iter().map(|s| (*s).to_string()).collect::<Vec<_>>();
        GridSpec {
            scenario: scenario.to_string(),
            set: Vec::new(),
            strategies: strings(&["greedy", "m-agu", "m-2011"]),
            topologies: strings(&["none", "ring", "small-world", "full", "gama"]),
            robots: vec![10, 14, 20, 24, 30],
            challenges: strings(&["reoccurring"]),
            reps: 20,
            steps: None,
            seed: DEFAULT_SEED,
            grid: Vec::new(),
            baselines: false,
            timeseries_every: None,
            plugins: Plugins::new(),
            scenario_text: None,
        }
    }
}

/// The defaults of the task-allocation comparison.
impl ComparePlan {
    /// The thesis's comparison of `scenario`: d, ss, ss-s, ss-tam, ss-tam-s, p and p-s over
    /// full, regular:3 and ring, 30 replicates, seed 1, the built-in reference curves.
    pub fn thesis(scenario: &str) -> ComparePlan {
        ComparePlan {
            scenario: scenario.to_string(),
            set: Vec::new(),
            strategies: ["d", "ss", "ss-s", "ss-tam", "ss-tam-s", "p", "p-s"]
                .map(String::from)
                .to_vec(),
            topologies: ["full", "regular:3", "ring"].map(String::from).to_vec(),
            reps: 30,
            seed: 1,
            steps: None,
            curves: None,
            scenario_text: None,
            curves_text: None,
            plugins: Plugins::new(),
        }
    }
}

/// What a front end was given for a sweep, by the grid's field names; `None` where it was not
/// (the sweep's default then, or on a resume the folder's value).
#[derive(Clone, Debug, Default)]
pub struct SweepRequest {
    /// Scenario name or path (default [`DEFAULT_SCENARIO`]).
    pub scenario: Option<String>,
    /// Scenario overrides `KEY=VALUE`.
    pub set: Option<Vec<String>>,
    /// Challenges; `["all"]` is every built-in one (partition sweeps).
    pub challenges: Option<Vec<String>>,
    /// Strategy names.
    pub strategies: Option<Vec<String>>,
    /// Communication structures.
    pub topologies: Option<Vec<String>>,
    /// Team sizes (partition sweeps).
    pub robots: Option<Vec<u32>>,
    /// Replicates per cell.
    pub reps: Option<u64>,
    /// Episode length.
    pub steps: Option<u64>,
    /// Sweep seed.
    pub seed: Option<u64>,
    /// Extra dimensions (scenario key, values) (partition sweeps).
    pub grid: Option<Vec<(String, Vec<String>)>>,
    /// Add `always` and `never` for the switching reference (partition sweeps).
    pub baselines: Option<bool>,
    /// Bootstrap resamples of the Borda winner (partition sweeps).
    pub bootstrap: Option<usize>,
    /// Borda points by rank (partition sweeps).
    pub points: Option<Vec<f64>>,
    /// The curves CSV the distances are measured to (allocation sweeps).
    pub curves: Option<PathBuf>,
    /// Keep each episode's time series and learning, a row every this many steps, in the
    /// folder (partition sweeps; none by default).
    pub timeseries_every: Option<u64>,
    /// A user crate's strategies and topologies.
    pub plugins: Plugins,
}

/// The options only the topology sweep takes, by field name.
const PARTITION_ONLY: [&str; 7] = [
    "challenges",
    "robots",
    "grid",
    "baselines",
    "bootstrap",
    "points",
    "timeseries_every",
];

/// What an allocation sweep takes, in the library's words.
const ALLOCATION_TAKES: &str =
    "strategies, topologies, reps, steps, seed, set, curves (and the folder's out, resume, shard)";

impl SweepRequest {
    /// The fields given, by name.
    fn given(&self) -> Vec<&'static str> {
        [
            ("scenario", self.scenario.is_some()),
            ("set", self.set.is_some()),
            ("challenges", self.challenges.is_some()),
            ("strategies", self.strategies.is_some()),
            ("topologies", self.topologies.is_some()),
            ("robots", self.robots.is_some()),
            ("reps", self.reps.is_some()),
            ("steps", self.steps.is_some()),
            ("seed", self.seed.is_some()),
            ("grid", self.grid.is_some()),
            ("baselines", self.baselines.is_some()),
            ("bootstrap", self.bootstrap.is_some()),
            ("points", self.points.is_some()),
            ("curves", self.curves.is_some()),
            ("timeseries_every", self.timeseries_every.is_some()),
        ]
        .into_iter()
        .filter(|(_, on)| *on)
        .map(|(f, _)| f)
        .collect()
    }

    /// The topology sweep of this request: the thesis's grid where a field is not given.
    fn partition_grid(&self, scenario: &str) -> GridSpec {
        let d = GridSpec::thesis(scenario);
        let challenges = match self.challenges.as_deref() {
            Some([all]) if all == "all" => BUILTIN_CHALLENGES
                .iter()
                .map(|s| (*s).to_string())
                .collect(),
            Some(c) => c.to_vec(),
            None => d.challenges,
        };
        GridSpec {
            set: self.set.clone().unwrap_or(d.set),
            strategies: self.strategies.clone().unwrap_or(d.strategies),
            topologies: self.topologies.clone().unwrap_or(d.topologies),
            robots: self.robots.clone().unwrap_or(d.robots),
            challenges,
            reps: self.reps.unwrap_or(d.reps),
            steps: self.steps,
            seed: self.seed.unwrap_or(d.seed),
            grid: self.grid.clone().unwrap_or(d.grid),
            baselines: self.baselines.unwrap_or(d.baselines),
            timeseries_every: self.timeseries_every,
            plugins: self.plugins.clone(),
            ..d
        }
    }

    /// The comparison of this request: the thesis's where a field is not given.
    fn comparison(&self, scenario: &str) -> ComparePlan {
        let d = ComparePlan::thesis(scenario);
        ComparePlan {
            set: self.set.clone().unwrap_or(d.set.clone()),
            strategies: self.strategies.clone().unwrap_or(d.strategies.clone()),
            topologies: self.topologies.clone().unwrap_or(d.topologies.clone()),
            reps: self.reps.unwrap_or(d.reps),
            seed: self.seed.unwrap_or(d.seed),
            steps: self.steps,
            curves: self.curves.clone(),
            plugins: self.plugins.clone(),
            ..d
        }
    }

    /// Refuses what the sweep of `kind` does not take.
    fn check_takes(&self, allocation: bool) -> Result<(), LabError> {
        let given = self.given();
        if allocation {
            if let Some(f) = PARTITION_ONLY.iter().find(|f| given.contains(f)) {
                return Err(LabError::invalid(
                    f,
                    "is not taken by an allocation sweep",
                    ALLOCATION_TAKES,
                ));
            }
        } else if given.contains(&"curves") {
            return Err(LabError::invalid(
                "curves",
                "has no effect on a task-partitioning sweep; it is for allocation scenarios \
                 (allocation-small, allocation-large)",
                "no curves for a partition scenario",
            ));
        }
        if let Some(b) = self.bootstrap {
            crate::limits::check_bootstrap(b)?;
        }
        crate::limits::check_points(self.points.as_deref())
    }

    /// The resume request of these values and `target`.
    fn resume_request<'a>(&'a self, target: &'a SweepTarget) -> ResumeRequest<'a> {
        ResumeRequest {
            shard: target.shard,
            out: target.out.as_deref(),
            bootstrap: self.bootstrap,
            points: self.points.as_deref(),
            curves: self.curves.as_deref(),
        }
    }
}

/// Whether `name` (with `set`) is an allocation scenario; a scenario that does not load is left
/// to the topology sweep, which reports it.
fn is_allocation(name: &str, set: &[String]) -> bool {
    forage_core::Scenario::load(name, set).is_ok_and(|sc| sc.model == ModelKind::ALLOCATION)
}

/// Which sweep a request makes, with its grid.
#[derive(Clone, Debug)]
pub enum SweepPlan {
    /// The topology sweep and how its result is ranked.
    Partition(GridSpec, Ranking),
    /// The task-allocation comparison.
    Allocation(ComparePlan),
}

impl SweepPlan {
    /// The sweep of `req`: the scenario's model decides which; each field not given takes the
    /// sweep's default ([`GridSpec::thesis`], [`ComparePlan::thesis`]); an option the sweep
    /// does not take is refused, naming it.
    pub fn for_request(req: &SweepRequest) -> Result<SweepPlan, LabError> {
        let scenario = req.scenario.as_deref().unwrap_or(DEFAULT_SCENARIO);
        let allocation = is_allocation(scenario, req.set.as_deref().unwrap_or_default());
        req.check_takes(allocation)?;
        Ok(if allocation {
            SweepPlan::Allocation(req.comparison(scenario))
        } else {
            let d = Ranking::default();
            let ranking = Ranking {
                bootstrap: req.bootstrap.unwrap_or(d.bootstrap),
                points: req.points.clone(),
            };
            SweepPlan::Partition(req.partition_grid(scenario), ranking)
        })
    }
}

/// Where a sweep goes: a new folder (`out`, default `runs/sweep-<unix time>`) or the folder
/// it resumes, a shard, and the command line recorded in the folder.
#[derive(Clone, Debug, Default)]
pub struct SweepTarget {
    /// The new folder.
    pub out: Option<PathBuf>,
    /// The folder to continue.
    pub resume: Option<PathBuf>,
    /// Only the K-th of N slices of the grid.
    pub shard: Option<Shard>,
    /// The command that made it (`command.txt`).
    pub command: String,
}

/// A sweep folder of either kind, created or opened.
pub enum OpenSweep {
    /// A topology sweep's folder.
    Partition(SweepFolder),
    /// A task-allocation comparison's folder.
    Allocation(AllocationFolder),
}

/// The grid field of `differing` first given in `given`, and the saved value, as a refusal.
fn disagreement(
    dir: &Path,
    given: &[&str],
    differing: &[&'static str],
    saved: &serde_json::Value,
) -> Result<(), LabError> {
    match differing.iter().find(|f| given.contains(f)) {
        Some(f) => Err(LabError::invalid(
            f,
            format!(
                "differs from the grid saved in {}; give none of the grid's values, or the \
                 same ones",
                dir.join("grid.json").display()
            ),
            format!(
                "{} (the saved value)",
                saved.get(*f).unwrap_or(&serde_json::Value::Null)
            ),
        )),
        None => Ok(()),
    }
}

impl OpenSweep {
    /// Opens the sweep folder `dir` (its `grid.json` tells which kind) for `shard`.
    pub fn open(dir: &Path, shard: Option<Shard>) -> Result<OpenSweep, LabError> {
        Ok(if holds::<ComparePlan>(dir) {
            OpenSweep::Allocation(AllocationFolder::open(dir, shard)?)
        } else {
            OpenSweep::Partition(SweepFolder::open(dir, shard)?)
        })
    }

    /// Creates the folder of `plan` in `dir`.
    pub fn create(
        plan: SweepPlan,
        dir: &Path,
        shard: Option<Shard>,
        command: &str,
    ) -> Result<OpenSweep, LabError> {
        Ok(match plan {
            SweepPlan::Partition(grid, ranking) => OpenSweep::Partition(SweepFolder::create_with(
                dir,
                grid,
                shard,
                ranking,
                command,
                &provenance(),
            )?),
            SweepPlan::Allocation(plan) => OpenSweep::Allocation(AllocationFolder::create(
                dir,
                plan,
                shard,
                command,
                &provenance(),
            )?),
        })
    }

    /// The folder of `req` and `target`: created from the request's plan, or (with
    /// `target.resume`) opened, with what the request gives checked against it.
    pub fn prepare(req: &SweepRequest, target: &SweepTarget) -> Result<OpenSweep, LabError> {
        match &target.resume {
            Some(dir) => {
                let folder = OpenSweep::open(dir, target.shard)?.with_plugins(&req.plugins);
                folder.check_given(req, target)?;
                Ok(folder)
            }
            None => {
                let plan = SweepPlan::for_request(req)?;
                let dir = target.out.clone().unwrap_or_else(default_dir);
                OpenSweep::create(plan, &dir, target.shard, &target.command)
            }
        }
    }

    /// The same folder with `plugins` to resolve its names.
    fn with_plugins(self, plugins: &Plugins) -> OpenSweep {
        match self {
            OpenSweep::Partition(f) => OpenSweep::Partition(f.with_plugins(plugins.clone())),
            OpenSweep::Allocation(f) => OpenSweep::Allocation(f.with_plugins(plugins.clone())),
        }
    }

    /// A resume's checks: the options this kind of sweep does not take, the shard, output,
    /// ranking and curves given again (the journal's), and every grid value given (it must be
    /// the folder's).
    pub fn check_given(&self, req: &SweepRequest, target: &SweepTarget) -> Result<(), LabError> {
        let given = req.given();
        match self {
            OpenSweep::Partition(f) => {
                req.check_takes(false)?;
                f.check_resume(&req.resume_request(target))?;
                let saved = f.spec();
                let mine = req.partition_grid(req.scenario.as_deref().unwrap_or(DEFAULT_SCENARIO));
                let json = serde_json::to_value(saved).unwrap_or_default();
                disagreement(f.dir(), &given, &mine.differing_fields(saved), &json)
            }
            OpenSweep::Allocation(f) => {
                req.check_takes(true)?;
                f.check_resume(&req.resume_request(target))?;
                let saved = f.spec();
                let mine = req.comparison(req.scenario.as_deref().unwrap_or(&saved.scenario));
                let json = serde_json::to_value(saved).unwrap_or_default();
                disagreement(f.dir(), &given, &mine.differing_fields(saved), &json)
            }
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        match self {
            OpenSweep::Partition(f) => f.dir(),
            OpenSweep::Allocation(f) => f.dir(),
        }
    }

    /// The shard this run holds, if any.
    pub fn shard(&self) -> Option<Shard> {
        match self {
            OpenSweep::Partition(f) => f.shard(),
            OpenSweep::Allocation(f) => f.shard(),
        }
    }

    /// Whether every cell (of the shard) has its row.
    pub fn is_finished(&self) -> bool {
        match self {
            OpenSweep::Partition(f) => f.is_finished(),
            OpenSweep::Allocation(f) => f.is_finished(),
        }
    }

    /// Runs what is missing on `jobs` threads; the episodes run.
    pub fn run<P>(&self, jobs: usize, progress: P) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        self.run_observed(jobs, progress, None)
    }

    /// [`run`](OpenSweep::run), every episode watched by the observers `observe` makes for
    /// its key.
    pub fn run_observed<P>(
        &self,
        jobs: usize,
        progress: P,
        observe: Option<&ObserverFactory<'_, SweepKey>>,
    ) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        match self {
            OpenSweep::Partition(f) => f.run_observed(jobs, progress, observe),
            OpenSweep::Allocation(f) => f.run_observed(jobs, progress, observe),
        }
    }

    /// The finished sweep's report, written into the folder and returned as Markdown: the
    /// Borda ranking (`borda.md`, `borda.csv`) or the comparison (`allocation.md`,
    /// `allocation.csv`); `None` for a shard of a comparison (merge the shards to report).
    pub fn report(&self) -> Result<Option<String>, LabError> {
        match self {
            OpenSweep::Partition(f) => f.write_report().map(Some),
            OpenSweep::Allocation(f) if f.shard().is_some() => Ok(None),
            OpenSweep::Allocation(f) => f.write_report().map(Some),
        }
    }

    /// Checks the finished folder: every row against its digest, then a sample re-run.
    pub fn verify(&self, sample: Sample, jobs: usize) -> Result<Verification, LabError> {
        match self {
            OpenSweep::Partition(f) => f.verify(sample, jobs),
            OpenSweep::Allocation(f) => f.verify(sample, jobs),
        }
    }
}

/// What [`sweep`] did.
pub struct SweepDone {
    /// The folder.
    pub folder: OpenSweep,
    /// Episodes run now.
    pub ran: usize,
    /// Wall time of the run, seconds.
    pub wall_s: f64,
    /// Whether the folder was finished before (nothing ran; its rows were checked and its
    /// report written again).
    pub was_finished: bool,
    /// The report ([`OpenSweep::report`]).
    pub report: Option<String>,
}

/// The whole walk of a sweep: the folder of `req` and `target` (created or resumed), what is
/// missing run on `jobs` threads with `progress`, the report written.
pub fn sweep<P>(
    req: &SweepRequest,
    target: &SweepTarget,
    jobs: usize,
    progress: P,
) -> Result<SweepDone, LabError>
where
    P: Fn(Progress) + Sync,
{
    crate::limits::check_jobs(jobs)?;
    let folder = OpenSweep::prepare(req, target)?;
    let was_finished = folder.is_finished();
    let start = Instant::now();
    let ran = folder.run(jobs, progress)?;
    let wall_s = start.elapsed().as_secs_f64();
    let report = folder.report()?;
    Ok(SweepDone {
        folder,
        ran,
        wall_s,
        was_finished,
        report,
    })
}

/// Joins the shard folders `dirs` of one sweep (of either kind, by the first one's
/// `grid.json`) into `out` and reports it; `bootstrap` and `points` rank a topology sweep.
pub fn merge_any(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    if dirs.first().is_some_and(|d| holds::<ComparePlan>(d)) {
        crate::allocation::merge_allocation(dirs, out)
    } else {
        crate::partition::merge(dirs, out, bootstrap, points)
    }
}

/// A field's defaults for a front end's help text: the topology sweep's, then the
/// comparison's where it has its own (`strategies`, `topologies`, `reps`, `seed`); empty for a
/// field without a default.
pub fn default_help(field: &str) -> String {
    let p = GridSpec::thesis(DEFAULT_SCENARIO);
    let a = ComparePlan::thesis(DEFAULT_SCENARIO);
    let (partition, allocation) = match field {
        "scenario" => (p.scenario, String::new()),
        "challenges" => (p.challenges.join(","), String::new()),
        "strategies" => (p.strategies.join(","), a.strategies.join(",")),
        "topologies" => (p.topologies.join(","), a.topologies.join(",")),
        "robots" => (
            p.robots
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(","),
            String::new(),
        ),
        "reps" => (p.reps.to_string(), a.reps.to_string()),
        "seed" => (p.seed.to_string(), a.seed.to_string()),
        "bootstrap" => (Ranking::default().bootstrap.to_string(), String::new()),
        _ => (String::new(), String::new()),
    };
    if allocation.is_empty() {
        partition
    } else {
        format!("{partition}; an allocation comparison: {allocation}")
    }
}
