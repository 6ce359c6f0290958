//! The calibration table of CALIBRATION.md: target, measured mean, sd and replicates of every
//! row of the scenario's `[[calibration_rows]]`, the per-robot scaling with the team size, and
//! the M of Eq. 20 from the baselines' mean estimates.

use forage_comms::TopologySpec;
use forage_decision::{StrategyKind, Task, eq20_m};

use crate::batch::{mean_sd, run_all};
use crate::error::LabError;
use forage_core::CoreError;
use forage_core::episode::{EpisodeConfig, EpisodeResult};
use forage_core::rng::paired_seed;
use forage_core::scenario::Scenario;

/// What a row must land on (a scenario's `[[calibration_rows]]` target).
pub use forage_core::scenario::CalibrationTarget as Target;

/// What one row runs: strategy, challenge, team size, target, topology.
type RowSpec<'a> = (StrategyKind, &'a str, u32, Target, TopologySpec);

/// A row without links.
fn row(strategy: StrategyKind, challenge: &str, robots: u32, target: Target) -> RowSpec<'_> {
    (strategy, challenge, robots, target, TopologySpec::None)
}

/// One measured row.
#[derive(Clone, Debug, PartialEq)]
pub struct CalRow {
    /// Strategy.
    pub strategy: StrategyKind,
    /// Challenge.
    pub challenge: String,
    /// Communication structure.
    pub topology: String,
    /// Team size.
    pub robots: u32,
    /// The target.
    pub target: Target,
    /// Mean delivered objects per episode.
    pub mean: f64,
    /// Their sd.
    pub sd: f64,
    /// Mean delivered per robot.
    pub per_robot: f64,
    /// Replicates.
    pub reps: usize,
    /// Within the target (None for record rows).
    pub pass: Option<bool>,
    /// The runs' team-mean estimates, averaged over replicates (by `Task::index`).
    pub estimates: [f64; 6],
    /// Mean robot-steps per second of the runs.
    pub robot_steps_per_s: f64,
}

/// The whole report of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct CalReport {
    /// Scenario name.
    pub scenario: String,
    /// The calibrated values and their reasons, from the scenario file.
    pub notes: Vec<(String, String)>,
    /// Target and record rows.
    pub rows: Vec<CalRow>,
    /// Per-robot scaling rows (team sizes beyond the base one).
    pub scaling: Vec<CalRow>,
    /// (label, M) from Eq. 20.
    pub eq20: Vec<(String, f64)>,
    /// Pure-switching references: (label, value).
    pub references: Vec<(String, f64)>,
}

/// The team sizes of the per-robot scaling table (partition-sweep) when none are given.
pub const SCALING_ROBOTS: [u32; 4] = [14, 20, 24, 30];

/// Options of a calibration run.
#[derive(Clone, Debug, PartialEq)]
pub struct CalOptions {
    /// Replicates per row.
    pub reps: usize,
    /// Worker threads (0 = all).
    pub jobs: usize,
    /// Base seed.
    pub seed: u64,
    /// Team sizes of the scaling table (empty = none).
    pub scaling_sizes: Vec<u32>,
}

fn measure(sc: &Scenario, spec: &[RowSpec<'_>], o: &CalOptions) -> Result<Vec<CalRow>, LabError> {
    let mut configs = Vec::new();
    for (strategy, challenge, robots, _, topology) in spec.iter().cloned() {
        for rep in 0..o.reps {
            let mut c = EpisodeConfig::new(
                sc.clone(),
                strategy,
                challenge,
                paired_seed(o.seed, &sc.name, challenge, robots, rep as u64),
            );
            c.robots = robots;
            c.topology = topology.clone();
            configs.push(c);
        }
    }
    let results = run_all(configs, o.jobs)?;
    let mut rows = Vec::new();
    for (i, (strategy, challenge, robots, target, topology)) in spec.iter().cloned().enumerate() {
        let chunk: &[EpisodeResult] = &results[i * o.reps..(i + 1) * o.reps];
        let xs: Vec<f64> = chunk.iter().map(|r| r.summary.delivered as f64).collect();
        let (mean, sd) = mean_sd(&xs);
        let per_robot = mean / f64::from(robots);
        let mut estimates = [0.0; 6];
        for r in chunk {
            for (e, v) in estimates.iter_mut().zip(r.mean_estimates) {
                *e += v / o.reps as f64;
            }
        }
        let speed = chunk
            .iter()
            .map(|r| r.summary.robot_steps_per_s)
            .sum::<f64>()
            / o.reps as f64;
        let pass = target.pass(mean, per_robot);
        rows.push(CalRow {
            strategy,
            challenge: challenge.to_string(),
            topology: topology.to_string(),
            robots,
            target,
            mean,
            sd,
            per_robot,
            reps: o.reps,
            pass,
            estimates,
            robot_steps_per_s: speed,
        });
    }
    Ok(rows)
}

/// The calibrated values and their reasons, from the scenario file's `[calibration]` table.
pub(crate) fn notes(sc: &Scenario) -> Vec<(String, String)> {
    sc.calibration
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// M of Eq. 20 from `always` estimates (t_phi1 + t_phi2, t_DC) and `never` estimates (t_Phi).
pub fn eq20_from(always: &[f64; 6], never: &[f64; 6], o: f64) -> f64 {
    let phi = always[Task::PS.index()]
        + always[Task::DC.index()]
        + always[Task::PC.index()]
        + always[Task::DN.index()];
    let big_phi = never[Task::S.index()] + never[Task::H.index()];
    eq20_m(phi, big_phi, always[Task::DC.index()], o)
}

/// Runs the calibration rows of `sc` (its `[[calibration_rows]]`, CALIBRATION.md); a scenario
/// without any is an error naming the file and the key.
pub fn calibrate(sc: &Scenario, o: &CalOptions) -> Result<CalReport, LabError> {
    use StrategyKind::{Always, Greedy, Never};
    if sc.calibration_rows.is_empty() {
        return Err(CoreError::scenario(
            &sc.source,
            "calibration_rows",
            "is missing: calibrate runs a scenario's [[calibration_rows]] tables",
            vec![
                "[[calibration_rows]] tables of strategy, challenge and target (see scenarios/partition-sweep.toml)"
                    .into(),
            ],
        )
        .into());
    }
    let mut references = Vec::new();
    // A row without a strategy is an allocation row (`optima::calibrate_allocation`); the
    // scenario's checks refuse one in a partition scenario.
    let spec: Vec<RowSpec<'_>> = sc
        .calibration_rows
        .iter()
        .filter_map(|r| {
            Some((
                r.strategy?,
                r.challenge_name(),
                r.robots.unwrap_or(sc.robots),
                r.target,
                r.topology.clone(),
            ))
        })
        .collect();
    let rows = measure(sc, &spec, o)?;
    let find =
        |s: StrategyKind, ch: &str| rows.iter().find(|r| r.strategy == s && r.challenge == ch);
    let mut eq20 = Vec::new();
    if let (Some(never), oo) = (find(Never, "constant-short"), sc.decision.give_up.o) {
        for ch in ["constant-short", "constant-long"] {
            if let Some(a) = find(Always, ch) {
                eq20.push((
                    format!("always {ch} + never"),
                    eq20_from(&a.estimates, &never.estimates, oo),
                ));
            }
        }
    }
    if let (Some(a_s), Some(nv)) = (
        find(Always, "constant-short"),
        find(Never, "constant-short"),
    ) {
        // Pure switching: always while the delay is short, never while it is long, over the
        // pieces the episode holds (a change at or after its end never comes), as a sweep's
        // Borda report weighs them.
        let steps = sc.steps;
        for (challenge, label) in [
            ("step-up", "switching step-up (short, then long)"),
            ("step-down", "switching step-down (long, then short)"),
        ] {
            let schedule = forage_core::challenge::Schedule::from_name(challenge, sc, steps)?;
            references.push((
                label.into(),
                crate::partition::borda_files::switching_reference(
                    &schedule,
                    steps,
                    sc.delays.short,
                    a_s.mean,
                    nv.mean,
                ),
            ));
        }
    }
    let mut scaling = Vec::new();
    if !o.scaling_sizes.is_empty() {
        let mut sspec = Vec::new();
        for &m in &o.scaling_sizes {
            for (s, ch) in [(Greedy, "constant-short"), (Never, "constant-short")] {
                sspec.push(row(s, ch, m, Target::Record));
            }
        }
        scaling = measure(sc, &sspec, o)?;
    }
    Ok(CalReport {
        scenario: sc.name.clone(),
        notes: notes(sc),
        rows,
        scaling,
        eq20,
        references,
    })
}

pub mod optima;

#[cfg(test)]
mod tests;
