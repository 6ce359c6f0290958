//! `forage-cli sweep --scenario allocation-small`: the thesis's task-allocation comparison
//! (forage_lab::allocation::compare): strategies x structures x replicates with paired seeds,
//! `allocation.csv` and `allocation.md` in the output folder.

use std::path::PathBuf;

use forage_lab::allocation::{ComparePlan, read_curves, reference_curves, run_compare};

/// An allocation sweep's options.
pub struct AllocationSweep {
    pub scenario: String,
    pub set: Vec<String>,
    pub strategies: Option<Vec<String>>,
    pub topologies: Option<Vec<String>>,
    pub reps: Option<u64>,
    pub seed: Option<u64>,
    pub steps: Option<u64>,
    pub jobs: usize,
    pub out: Option<PathBuf>,
    pub curves: Option<PathBuf>,
    pub quiet: bool,
}

/// Whether `name` (with `set`) is an allocation scenario (a scenario that does not load is
/// left to the partition sweep, which reports it).
pub fn is_allocation(name: &str, set: &[String]) -> bool {
    forage_core::Scenario::load(name, set)
        .is_ok_and(|sc| sc.model == forage_core::scenario::ModelKind::Allocation)
}

/// Runs the comparison and writes its files.
pub fn run(a: AllocationSweep) -> anyhow::Result<()> {
    let (curves, source) = match &a.curves {
        Some(p) => (read_curves(p)?, p.display().to_string()),
        None => (
            reference_curves()?,
            "built-in:allocation-curves (docs/data/allocation-curves.csv)".to_string(),
        ),
    };
    let plan = ComparePlan {
        scenario: a.scenario.clone(),
        set: a.set.clone(),
        strategies: a.strategies.clone().unwrap_or_else(|| {
            ["d", "ss", "ss-s", "ss-tam", "ss-tam-s", "p", "p-s"]
                .map(String::from)
                .to_vec()
        }),
        topologies: a
            .topologies
            .clone()
            .unwrap_or_else(|| ["full", "regular:3", "ring"].map(String::from).to_vec()),
        reps: a.reps.unwrap_or(30),
        seed: a.seed.unwrap_or(1),
        steps: a.steps,
    };
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("runs/{}", a.scenario)));
    let csv_path = dir.join("allocation.csv");
    let md_path = dir.join("allocation.md");
    let start = std::time::Instant::now();
    let quiet = a.quiet;
    let cmp = run_compare(&plan, &curves, &source, a.jobs, |k, total| {
        if !quiet && (k.is_multiple_of(50) || k == total) {
            #[expect(clippy::print_stderr, reason = "progress")]
            {
                eprint!("\rallocation sweep: {k}/{total} episodes");
                if k == total {
                    eprintln!();
                }
            }
        }
    })?;
    std::fs::create_dir_all(&dir)
        .map_err(|e| anyhow::anyhow!("{}: cannot create the folder: {e}", dir.display()))?;
    let csv = cmp.csv()?;
    forage_lab::output::write_atomic(&csv_path, &csv)?;
    let md = cmp.markdown();
    forage_lab::output::write_atomic(&md_path, md.as_bytes())?;
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{md}");
        println!(
            "\n{} episodes in {:.1} s; {} and {}",
            cmp.rows.iter().map(|r| r.delivered.len()).sum::<usize>(),
            start.elapsed().as_secs_f64(),
            csv_path.display(),
            md_path.display()
        );
    }
    Ok(())
}
