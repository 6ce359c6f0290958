//! The topology sweep's rows: its measure columns and their kinds, a finished episode as its
//! `episodes.csv` and `timings.csv` records, and the grid as a [`SweepGrid`] of those rows
//! (the rows read back for the ranking are `borda.rs`'s).

use forage_core::{EpisodeConfig, EpisodeResult};

use super::grid::GridSpec;
use std::path::Path;

use crate::error::LabError;
use crate::folder::grid::{Cells, SweepKey};
use crate::folder::grid::{FinishedRow, RowMaker, SweepGrid};
use crate::folder::journal::Ranking;
use crate::io::run_csv::{TIMESERIES_COLUMNS, time_fields};
use crate::measure::check_kinds;
use crate::partition::cells::GridCells;

impl FinishedRow {
    /// The rows of the finished partition-sweep episode `k` (its time series with it when
    /// the episode recorded one).
    pub fn of(k: &SweepKey, r: &EpisodeResult) -> FinishedRow {
        FinishedRow {
            episode: episode_record(k, r),
            timing: timing_record(k, r),
            series: series_records(k, r),
        }
    }
}

/// The learning columns of a sweep's `timeseries.csv.gz`, after the key fields and
/// [`TIMESERIES_COLUMNS`] (the step, the delay in force, objects delivered so far, robots
/// partitioning and robots per activity): the mean estimate of each activity (steps, over the
/// robots that learned it), the spread of t_DC across the team, the degrees held and aimed.
pub const LEARNING_COLUMNS: [&str; 9] = [
    "t_PS",
    "t_DC",
    "t_PC",
    "t_DN",
    "t_S",
    "t_H",
    "t_DC_sd",
    "degree",
    "aimed_degree",
];

/// The time-series rows of episode `k` (none when it recorded no time series).
pub fn series_records(k: &SweepKey, r: &EpisodeResult) -> Vec<Vec<String>> {
    let key = k.fields();
    r.timeseries
        .iter()
        .zip(&r.learning)
        .map(|(t, l)| {
            let mut f = key.clone();
            f.extend(time_fields(t));
            f.extend(l.mean_estimates.iter().map(ToString::to_string));
            f.extend([l.dc_spread, l.degree, l.aimed_degree].map(|x| x.to_string()));
            f
        })
        .collect()
}

/// The partition sweep: rows of `sweep::MEASURE_COLUMNS`, ranked with the Borda files.
impl SweepGrid for GridSpec {
    fn scenario(&self) -> &str {
        &self.scenario
    }

    fn scenario_text(&self) -> Option<&(String, String)> {
        self.scenario_text.as_ref()
    }

    fn set_scenario_text(&mut self, source_text: (String, String)) {
        self.scenario_text = Some(source_text);
    }

    fn scenario_in_force(&self) -> Result<forage_core::Scenario, LabError> {
        let first: Vec<String> = self.grid.iter().map(|(_, v)| v[0].clone()).collect();
        self.scenario_for(&first)
    }

    fn validate_cells(&self) -> Result<(), LabError> {
        GridSpec::validate_cells(self)
    }

    fn episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        GridSpec::episodes(self)
    }

    fn cells(&self) -> Result<Box<dyn Cells + '_>, LabError> {
        Ok(Box::new(GridCells::new(self)?))
    }

    fn episode_columns(&self) -> Vec<String> {
        GridSpec::episode_columns(self)
    }

    fn timing_columns(&self) -> Vec<String> {
        GridSpec::timing_columns(self)
    }

    fn key_len(&self) -> usize {
        5 + self.grid.len()
    }

    fn row_maker(&self) -> Result<RowMaker<'_>, LabError> {
        Ok(Box::new(FinishedRow::of))
    }

    fn series_columns(&self) -> Option<Vec<String>> {
        self.timeseries_every.map(|_| {
            let mut h = GridSpec::episode_columns(self)[1..=self.key_len()].to_vec();
            h.extend(
                TIMESERIES_COLUMNS
                    .iter()
                    .chain(&LEARNING_COLUMNS)
                    .map(|c| c.to_string()),
            );
            h
        })
    }

    fn series_rows(&self, steps: u64) -> u64 {
        self.timeseries_every
            .map_or(0, |every| forage_core::recorders::samples(every, steps))
    }

    fn report(&self, dir: &Path, ranking: &Ranking) -> Result<String, LabError> {
        super::borda_files::rank_and_write(dir, self, ranking.bootstrap, ranking.points.as_deref())
    }

    fn check_measures(&self, steps: u64, measures: &[&str]) -> Result<(), &'static str> {
        check_kinds(&MEASURE_KINDS, steps, measures)
    }
}

/// The measure columns of `episodes.csv` (after the configuration, the replicate and the seed).
/// `readaptation_steps` holds one entry per change of the delay, `;`-separated, `-` for none.
pub const MEASURE_COLUMNS: [&str; 29] = [
    "steps",
    "delivered",
    "delivered_per_robot",
    "give_ups",
    "abandons",
    "path_trips",
    "cache_transfers",
    "contacts",
    "blocked_sightings",
    "steps_searching",
    "steps_queueing",
    "steps_queueing_tam",
    "steps_queueing_landmark",
    "steps_in_tam",
    "steps_on_path",
    "cache_activities",
    "give_up_share",
    "median_give_up_steps",
    "mean_cache_activity_steps",
    "partitioning_share",
    "learning_events",
    "activity_ends",
    "messages_sent",
    "messages_received",
    "mean_degree",
    "detections",
    "estimate_spread",
    "substeps",
    "readaptation_steps",
];

/// The type and range of each of [`MEASURE_COLUMNS`], in order: what a row read back must
/// hold (robot-step counts are counts; the shares are in [0, 1]).
pub const MEASURE_KINDS: [crate::measure::Measure; 29] = {
    use crate::measure::Measure::{Count, NonNegative, Share, StepList, Steps};
    [
        Steps,       // steps
        Count,       // delivered
        NonNegative, // delivered_per_robot
        Count,       // give_ups
        Count,       // abandons
        Count,       // path_trips
        Count,       // cache_transfers
        Count,       // contacts
        Count,       // blocked_sightings
        Count,       // steps_searching
        Count,       // steps_queueing
        Count,       // steps_queueing_tam
        Count,       // steps_queueing_landmark
        Count,       // steps_in_tam
        Count,       // steps_on_path
        Count,       // cache_activities
        Share,       // give_up_share
        NonNegative, // median_give_up_steps
        NonNegative, // mean_cache_activity_steps
        Share,       // partitioning_share
        Count,       // learning_events
        Count,       // activity_ends
        Count,       // messages_sent
        Count,       // messages_received
        NonNegative, // mean_degree
        Count,       // detections
        NonNegative, // estimate_spread
        Count,       // substeps
        StepList,    // readaptation_steps
    ]
};

/// One `episodes.csv` row: the fields, formatted as `Display` formats them.
pub fn episode_record(k: &SweepKey, r: &EpisodeResult) -> Vec<String> {
    let s = &r.summary;
    let mut f = vec![s.scenario.clone()];
    f.extend(k.fields());
    f.extend(
        [
            &s.seed as &dyn std::fmt::Display,
            &s.steps,
            &s.delivered,
            &s.delivered_per_robot,
            &s.give_ups,
            &s.abandons,
            &s.path_trips,
            &s.cache_transfers,
            &s.contacts,
            &s.blocked_sightings,
            &s.steps_searching,
            &s.steps_queueing,
            &s.steps_queueing_tam,
            &s.steps_queueing_landmark,
            &s.steps_in_tam,
            &s.steps_on_path,
            &s.cache_activities,
            &s.give_up_share,
            &s.median_give_up_steps,
            &s.mean_cache_activity_steps,
            &s.partitioning_share,
            &s.learning_events,
            &s.activity_ends,
            &s.messages_sent,
            &s.messages_received,
            &s.mean_degree,
            &s.detections,
            &s.estimate_spread,
            &s.substeps,
        ]
        .map(ToString::to_string),
    );
    f.push(readaptation_field(&s.readaptation_steps));
    f
}

/// The `readaptation_steps` field: one entry per change, `;`-separated, `-` where the share
/// did not move half way (empty for a constant challenge).
pub fn readaptation_field(steps: &[Option<u64>]) -> String {
    steps
        .iter()
        .map(|s| s.map_or_else(|| "-".to_string(), |n| n.to_string()))
        .collect::<Vec<_>>()
        .join(";")
}

/// One `timings.csv` row.
pub fn timing_record(k: &SweepKey, r: &EpisodeResult) -> Vec<String> {
    let mut f = k.fields();
    f.push(r.summary.wall_s.to_string());
    f.push(r.summary.robot_steps_per_s.to_string());
    f
}

/// The topology sweep's file headers.
impl GridSpec {
    /// The header of `episodes.csv`.
    pub fn episode_columns(&self) -> Vec<String> {
        let mut c = vec!["scenario".to_string(), "challenge".into(), "robots".into()];
        c.extend(self.grid.iter().map(|(k, _)| k.clone()));
        c.extend([
            "strategy".into(),
            "topology".into(),
            "rep".into(),
            "seed".into(),
        ]);
        c.extend(MEASURE_COLUMNS.map(String::from));
        c
    }

    /// The header of `timings.csv`.
    pub fn timing_columns(&self) -> Vec<String> {
        let mut c = vec!["challenge".to_string(), "robots".into()];
        c.extend(self.grid.iter().map(|(k, _)| k.clone()));
        c.extend([
            "strategy".into(),
            "topology".into(),
            "rep".into(),
            "wall_s".into(),
            "robot_steps_per_s".into(),
        ]);
        c
    }
}
