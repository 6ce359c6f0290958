//! `forage-cli sweep --scenario allocation-small` (any allocation scenario, or `--resume` of an
//! allocation sweep folder): the thesis's task-allocation comparison in a sweep folder
//! (forage_lab::allocation::AllocationFolder, with the partition sweep's journal, lock,
//! resume and shards): flags to a `ComparePlan`, progress lines, the printed `allocation.md`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use forage_lab::allocation::{AllocationFolder, ComparePlan};
use forage_lab::journal::ResumeRequest;
use forage_lab::sweep_folder::{Shard, default_dir, holds, provenance};

use crate::sweep_cmd::{print_progress, refuse_disagreeing};

/// An allocation sweep's options (`None`: not given).
pub struct AllocationSweep {
    pub scenario: Option<String>,
    pub set: Vec<String>,
    pub strategies: Option<Vec<String>>,
    pub topologies: Option<Vec<String>>,
    pub reps: Option<u64>,
    pub seed: Option<u64>,
    pub steps: Option<u64>,
    pub jobs: usize,
    pub out: Option<PathBuf>,
    pub resume: Option<PathBuf>,
    pub shard: Option<Shard>,
    pub curves: Option<PathBuf>,
    pub quiet: bool,
}

/// Whether `name` (with `set`) is an allocation scenario (a scenario that does not load is
/// left to the partition sweep, which reports it).
pub fn is_allocation(name: &str, set: &[String]) -> bool {
    forage_core::Scenario::load(name, set)
        .is_ok_and(|sc| sc.model == forage_core::scenario::ModelKind::ALLOCATION)
}

/// Whether the folder `dir` holds an allocation sweep.
pub fn holds_allocation(dir: &Path) -> bool {
    holds::<ComparePlan>(dir)
}

/// The plan of the flags, the thesis's comparison where a flag is not given.
fn plan_of(a: &AllocationSweep, scenario: &str) -> ComparePlan {
    let thesis = ComparePlan::thesis(scenario);
    ComparePlan {
        set: a.set.clone(),
        strategies: a.strategies.clone().unwrap_or(thesis.strategies.clone()),
        topologies: a.topologies.clone().unwrap_or(thesis.topologies.clone()),
        reps: a.reps.unwrap_or(thesis.reps),
        seed: a.seed.unwrap_or(thesis.seed),
        steps: a.steps,
        curves: a.curves.clone(),
        ..thesis
    }
}

/// Runs (or resumes) the comparison in its folder, writes its files and prints the report.
pub fn run(a: AllocationSweep) -> anyhow::Result<()> {
    let folder = match &a.resume {
        Some(dir) => {
            let folder = AllocationFolder::open(dir, a.shard)?;
            folder.check_resume(&ResumeRequest {
                shard: a.shard,
                out: a.out.as_deref(),
                curves: a.curves.as_deref(),
                ..ResumeRequest::default()
            })?;
            let saved = folder.spec();
            let given = [
                ("scenario", "--scenario", a.scenario.is_some()),
                ("set", "--set", !a.set.is_empty()),
                ("strategies", "--strategies", a.strategies.is_some()),
                ("topologies", "--topologies", a.topologies.is_some()),
                ("reps", "--reps", a.reps.is_some()),
                ("seed", "--seed", a.seed.is_some()),
                ("steps", "--steps", a.steps.is_some()),
            ];
            let mine = plan_of(&a, a.scenario.as_deref().unwrap_or(&saved.scenario));
            refuse_disagreeing(&given, &mine.differing_fields(saved))?;
            folder
        }
        None => {
            let scenario = a.scenario.clone().unwrap_or_default();
            let dir = a.out.clone().unwrap_or_else(default_dir);
            let command: Vec<String> = std::env::args().collect();
            AllocationFolder::create(
                &dir,
                plan_of(&a, &scenario),
                a.shard,
                &command.join(" "),
                &provenance(),
            )?
        }
    };
    let start = Instant::now();
    let ran = folder.run(a.jobs, print_progress(a.quiet, start))?;
    let wall = start.elapsed().as_secs_f64();
    if folder.shard().is_some() {
        return crate::output::emit(&format!(
            "{ran} episodes run in {wall:.1} s; shard {} of the sweep in {} (merge the shards to report)\n",
            folder
                .shard()
                .map_or_else(String::new, |(k, n)| format!("{k}/{n}")),
            folder.dir().display()
        ));
    }
    let md = folder.report()?.markdown();
    crate::output::emit(&format!(
        "{md}\n{ran} episodes run in {wall:.1} s; results in {} (allocation.md, allocation.csv)\n",
        folder.dir().display()
    ))
}
