//! `forage-cli reproduce`: the thesis's experiments as files (`experiments/*.toml`, built in),
//! each run as sweep folders (resumable: the journal) or as one atomic result file (curves,
//! time series, a robot's trace), and the report: every table in the thesis's layout
//! (`report.md`, one CSV per table), optionally against reference values. The report is made
//! from the files on disk alone, so a resumed run writes the same bytes; timings go to
//! `timings.csv`.

pub mod experiment;
pub mod layout;
pub mod reference;
mod render;
mod run;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

pub use experiment::Experiment;
pub use render::{markdown, table_csv};
pub use run::{Done, ExperimentDone, Log, estimate_s, run_programme};

use crate::error::LabError;

/// The built-in experiments, in the report's order: (name, file text).
pub const BUILTIN: [(&str, &str); 12] = [
    ("table-5", include_str!("../../../experiments/table-5.toml")),
    ("table-6", include_str!("../../../experiments/table-6.toml")),
    (
        "figure-27",
        include_str!("../../../experiments/figure-27.toml"),
    ),
    (
        "figures-28-29",
        include_str!("../../../experiments/figures-28-29.toml"),
    ),
    (
        "figures-30-32",
        include_str!("../../../experiments/figures-30-32.toml"),
    ),
    (
        "figure-31",
        include_str!("../../../experiments/figure-31.toml"),
    ),
    (
        "tables-7-11",
        include_str!("../../../experiments/tables-7-11.toml"),
    ),
    (
        "tables-12-14",
        include_str!("../../../experiments/tables-12-14.toml"),
    ),
    (
        "figure-33",
        include_str!("../../../experiments/figure-33.toml"),
    ),
    (
        "figure-22",
        include_str!("../../../experiments/figure-22.toml"),
    ),
    (
        "figures-23-25",
        include_str!("../../../experiments/figures-23-25.toml"),
    ),
    (
        "allocation-readings",
        include_str!("../../../experiments/allocation-readings.toml"),
    ),
];

/// The built-in experiment `name`.
pub fn builtin(name: &str) -> Option<Result<Experiment, LabError>> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| Experiment::parse(n, &format!("built-in:{n}"), text))
}

/// The experiments `names` name (each built in or a path to a `.toml` file), or every built-in
/// one for none. A name given twice is refused.
pub fn experiments(names: &[String]) -> Result<Vec<Experiment>, LabError> {
    if names.is_empty() {
        return BUILTIN
            .iter()
            .map(|(n, t)| Experiment::parse(n, &format!("built-in:{n}"), t))
            .collect();
    }
    let mut out: Vec<Experiment> = Vec::new();
    for n in names {
        let e = match builtin(n) {
            Some(e) => e?,
            None if n.ends_with(".toml") || n.contains('/') => Experiment::read(Path::new(n))?,
            None => {
                return Err(LabError::invalid(
                    "experiments",
                    format!("{n:?} is neither a built-in experiment nor a .toml file"),
                    BUILTIN
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", "),
                ));
            }
        };
        if out.iter().any(|o| o.name == e.name) {
            return Err(LabError::invalid(
                "experiments",
                format!("{:?} is given twice", e.name),
                "each experiment once",
            ));
        }
        out.push(e);
    }
    Ok(out)
}

/// What `reproduce` runs, besides the experiments.
#[derive(Clone, Debug, Default)]
pub struct Programme {
    /// The output folder.
    pub out: PathBuf,
    /// Replicates of every sweep, curve point and series in place of the files' (a quick look).
    pub reps: Option<u64>,
    /// Worker threads (0 = all cores).
    pub jobs: usize,
    /// Borda points by rank in place of the thesis's.
    pub points: Option<Vec<f64>>,
    /// Reference values to set beside forage's.
    pub reference: Option<PathBuf>,
}

/// One experiment as `--list` shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Listed {
    /// Its name.
    pub name: String,
    /// What it mirrors.
    pub mirrors: String,
    /// Its title.
    pub title: String,
    /// Its episodes.
    pub episodes: usize,
    /// Its robot-steps.
    pub robot_steps: f64,
}

/// Robot-steps per second per core this machine's kind sustains on forage's built-in
/// scenarios (the default sweep: 441 M robot-steps in 16.4 s on 2 cores), for `--list`'s
/// estimate.
pub const ROBOT_STEPS_PER_CORE_S: f64 = 13.0e6;

/// The experiments with their episodes and robot-steps at `reps` (the files' when `None`).
pub fn list(experiments: &[Experiment], reps: Option<u64>) -> Result<Vec<Listed>, LabError> {
    experiments
        .iter()
        .map(|e| {
            let (episodes, robot_steps) = run::size(e, reps)?;
            Ok(Listed {
                name: e.name.clone(),
                mirrors: e.mirrors.clone(),
                title: e.title.clone(),
                episodes,
                robot_steps,
            })
        })
        .collect()
}
