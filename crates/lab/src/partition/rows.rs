//! The topology sweep's rows: its measure columns and their kinds, a finished episode as its
//! `episodes.csv` and `timings.csv` records, the rows read back for the ranking, and the grid
//! as a [`SweepGrid`] of those rows.

use forage_core::{EpisodeConfig, EpisodeResult};

use super::grid::GridSpec;
use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::folder::grid::{FinishedRow, RowMaker, SweepGrid};
use crate::io::table::Table;
use crate::measure::check_kinds;
use forage_core::{Origin, Refusal};

impl FinishedRow {
    /// The rows of the finished partition-sweep episode `k`.
    pub fn of(k: &SweepKey, r: &EpisodeResult) -> FinishedRow {
        FinishedRow {
            episode: episode_record(k, r),
            timing: timing_record(k, r),
        }
    }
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

/// What the Borda ranking needs of one episode row.
#[derive(Clone, Debug, PartialEq)]
pub struct RankRow {
    /// Where the episode sits in the grid.
    pub key: SweepKey,
    /// Delivered objects.
    pub delivered: f64,
    /// Mean degree (links held = mean_degree * robots / 2).
    pub mean_degree: f64,
}

/// Reads `episodes.csv` text (named `path` in errors): a clear error for a foreign or
/// malformed file (the parser checks every row's field count); a torn last row (no line break
/// at the end) is dropped.
pub fn read_rank_rows(path: &str, text: &str) -> Result<Vec<RankRow>, LabError> {
    let err = |m: String| LabError::Content {
        path: path.to_string(),
        message: m,
    };
    let table = Table::parse(path, text)?;
    if table.header.is_empty() {
        return Err(err("empty file: expected the episodes.csv header".into()));
    }
    let find = |name: &str| {
        table.column(name).ok_or_else(|| {
            err(format!("not a forage episodes.csv: no `{name}` column (expected the header of `forage-cli sweep`)"))
        })
    };
    let (ic, ir, is, it, id, im) = (
        find("challenge")?,
        find("robots")?,
        find("strategy")?,
        find("topology")?,
        find("delivered")?,
        find("mean_degree")?,
    );
    let irep = find("rep")?;
    if is < ir {
        return Err(err(
            "not a forage episodes.csv: `strategy` comes before `robots`".into(),
        ));
    }
    let mut out = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for f in &table.rows {
        let line = f.position().map_or(0, csv::Position::line);
        let refuse = |i: usize, message: String, allowed: &str| {
            LabError::from(Refusal::new(
                Origin::CsvRow {
                    path: path.to_string(),
                    line,
                },
                &table.header[i],
                message,
                vec![allowed.into()],
            ))
        };
        // Measures: finite numbers; team sizes and replicates: whole numbers.
        let num = |i: usize| match f[i].parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(refuse(
                i,
                format!("= {:?} is not a finite number", &f[i]),
                "a finite number",
            )),
            Err(_) => Err(refuse(
                i,
                format!("= {:?} is not a number", &f[i]),
                "a number",
            )),
        };
        let whole = |i: usize, most: u64| match f[i].parse::<u64>() {
            Ok(n) if n <= most => Ok(n),
            _ => Err(refuse(
                i,
                format!("= {:?} is not a whole number in [0, {most}]", &f[i]),
                &format!("a whole number in [0, {most}]"),
            )),
        };
        let robots = whole(ir, u64::from(forage_core::limits::MAX_ROBOTS))? as u32;
        let rep = whole(irep, crate::limits::MAX_REPS)?;
        let row = RankRow {
            key: SweepKey {
                challenge: f[ic].to_string(),
                robots,
                grid: f.iter().take(is).skip(ir + 1).map(str::to_string).collect(),
                strategy: f[is].to_string(),
                topology: f[it].to_string(),
                rep,
            },
            delivered: num(id)?,
            mean_degree: num(im)?,
        };
        if !seen.insert(row.key.clone()) {
            return Err(refuse(
                is,
                "a second row of one cell (challenge, robots, grid, strategy, topology, rep)"
                    .into(),
                "one row per cell",
            ));
        }
        out.push(row);
    }
    if out.is_empty() {
        return Err(err("holds no rows (only a header): nothing to rank".into()));
    }
    Ok(out)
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
