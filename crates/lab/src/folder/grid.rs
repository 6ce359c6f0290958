//! What a sweep folder runs (`sweep_folder::Folder`): a grid of episodes with paired seeds and
//! the row layout of its `episodes.csv`. The partition sweep's `GridSpec` (Borda files) and the
//! task-allocation comparison's `ComparePlan` (`allocation.md` / `allocation.csv`) are two; the
//! folder's journal, lock, resume, shards and merge are the same for both.
//!
//! A row is the scenario, the episode's [`SweepKey`] fields, its seed, then the grid's measures;
//! a resume checks the first three against the grid and the measures with
//! [`SweepGrid::check_measures`].

use forage_core::{EpisodeConfig, EpisodeResult, Scenario};
use serde::Serialize;
use serde::de::DeserializeOwned;

use std::path::Path;

use crate::error::LabError;
use crate::folder::journal::Ranking;
use csv::StringRecord;

/// One finished episode as the folder records it: its `episodes.csv` and `timings.csv` rows
/// and, for a grid that keeps them, its time-series rows (pre-formatted fields). What another
/// process sends back for one cell of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FinishedRow {
    /// The `episodes.csv` row.
    pub episode: Vec<String>,
    /// The `timings.csv` row.
    pub timing: Vec<String>,
    /// The rows of `timeseries.csv.gz` (each the key fields, then the step and the measures);
    /// empty for a grid that keeps no time series.
    pub series: Vec<Vec<String>>,
}

/// Turns a finished episode into its rows.
pub type RowMaker<'a> = Box<dyn Fn(&SweepKey, &EpisodeResult) -> FinishedRow + Send + Sync + 'a>;

/// A grid a sweep folder can run, resume, shard and merge (saved as its `grid.json`).
pub trait SweepGrid:
    Clone + PartialEq + std::fmt::Debug + Serialize + DeserializeOwned + Sync
{
    /// The scenario as the grid names it (built-in name or path).
    fn scenario(&self) -> &str;

    /// The scenario text to run instead of loading [`scenario`](SweepGrid::scenario)
    /// (source name, text): a resumed sweep runs from the copy its folder recorded.
    fn scenario_text(&self) -> Option<&(String, String)>;

    /// Runs from this scenario text (source name, text).
    fn set_scenario_text(&mut self, source_text: (String, String));

    /// The scenario in force for the first cell (written as the folder's `scenario.toml`).
    fn scenario_in_force(&self) -> Result<Scenario, LabError>;

    /// Checks every cell as an episode (built, not run), so that a bad value is refused
    /// before a folder is made.
    fn validate_cells(&self) -> Result<(), LabError>;

    /// Every episode of the grid with its key, sorted by key: shards slice this order.
    fn episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError>;

    /// The same episodes as [`episodes`](SweepGrid::episodes), in the same order, made one at a
    /// time by index: what a folder runs, resumes and finishes, so that it holds a bit per
    /// episode, not the episode. The default lists them ([`Listed`]); a grid that can make a
    /// cell from its index alone (the partition sweep's) does not.
    fn cells(&self) -> Result<Box<dyn Cells + '_>, LabError> {
        Ok(Box::new(Listed::new(self.episodes()?)))
    }

    /// The header of `episodes.csv`.
    fn episode_columns(&self) -> Vec<String>;

    /// The header of `timings.csv`.
    fn timing_columns(&self) -> Vec<String>;

    /// How many key fields follow the scenario column of a row (`SweepKey::fields`).
    fn key_len(&self) -> usize;

    /// What turns a finished episode of this grid into its rows (made once per run).
    fn row_maker(&self) -> Result<RowMaker<'_>, LabError>;

    /// Checks a row's measure fields (after the seed) of an episode of `steps` steps: each in
    /// its type and range ([`check_kinds`]); `Err` says why the row is refused.
    fn check_measures(&self, steps: u64, measures: &[&str]) -> Result<(), &'static str>;

    /// The header of the time-series file (the key fields, `step`, then the measures) when
    /// the grid keeps one; `None` (the default): it keeps none.
    fn series_columns(&self) -> Option<Vec<String>> {
        None
    }

    /// How many time-series rows an episode of `steps` steps has (0 for a grid without).
    fn series_rows(&self, _steps: u64) -> u64 {
        0
    }

    /// A file beside the scenario that defines the rows (source name, text): the allocation
    /// comparison's curves, whose optimum the distances are measured to. The folder records
    /// it in the journal with a copy when it is made (the journal's `curves_*` fields and
    /// `curves.source.csv`, for any grid) and a resume runs from the copy. `None`: none.
    fn defining_file(&self) -> Result<Option<(String, String)>, LabError> {
        Ok(None)
    }

    /// Runs from the recorded copy of the defining file (source name, text).
    fn set_defining_file(&mut self, _source_text: (String, String)) {}

    /// Writes the report of the finished sweep in `dir` (the Borda files with `ranking`, or
    /// `allocation.md` and `allocation.csv`), each atomically, from its `episodes.csv`, and
    /// returns its Markdown.
    fn report(&self, dir: &Path, ranking: &Ranking) -> Result<String, LabError>;
}

/// Whether a measure field is a finite number.
pub fn finite(f: &str) -> bool {
    f.parse::<f64>().is_ok_and(f64::is_finite)
}

/// Where an episode sits in the grid; orders the result files.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SweepKey {
    /// Challenge.
    pub challenge: String,
    /// Team size.
    pub robots: u32,
    /// Values of the extra grid dimensions, in `GridSpec::grid` order.
    pub grid: Vec<String>,
    /// Strategy name.
    pub strategy: String,
    /// Topology name.
    pub topology: String,
    /// Replicate.
    pub rep: u64,
}

impl SweepKey {
    /// The key's fields as they open an `episodes.csv` row (after the scenario column).
    pub fn fields(&self) -> Vec<String> {
        let mut f = vec![self.challenge.clone(), self.robots.to_string()];
        f.extend(self.grid.iter().cloned());
        f.extend([
            self.strategy.clone(),
            self.topology.clone(),
            self.rep.to_string(),
        ]);
        f
    }
}

/// A grid's episodes by index, sorted by key ([`SweepGrid::cells`]).
pub trait Cells: Sync {
    /// How many episodes the grid has.
    fn len(&self) -> usize;

    /// Whether it has none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The key of episode `i` (`i < len()`).
    fn key(&self, i: usize) -> SweepKey;

    /// Episode `i` with its key (`i < len()`).
    fn get(&self, i: usize) -> (SweepKey, EpisodeConfig);

    /// The index of the episode whose key fields ([`SweepKey::fields`], as a row holds them
    /// after its scenario column) are `fields`; `None` for a key that is not a cell of the
    /// grid, or not written as [`SweepKey::fields`] writes it.
    fn index_of(&self, fields: &[&[u8]]) -> Option<usize>;
}

/// A grid's episodes listed whole (the default [`SweepGrid::cells`]).
pub struct Listed {
    episodes: Vec<(SweepKey, EpisodeConfig)>,
}

impl Listed {
    /// The episodes, sorted by key as [`SweepGrid::episodes`] gives them.
    pub fn new(episodes: Vec<(SweepKey, EpisodeConfig)>) -> Listed {
        Listed { episodes }
    }
}

impl Cells for Listed {
    fn len(&self) -> usize {
        self.episodes.len()
    }

    fn key(&self, i: usize) -> SweepKey {
        self.episodes[i].0.clone()
    }

    fn get(&self, i: usize) -> (SweepKey, EpisodeConfig) {
        self.episodes[i].clone()
    }

    fn index_of(&self, fields: &[&[u8]]) -> Option<usize> {
        let key = SweepKey::from_fields(fields)?;
        self.episodes.binary_search_by(|(k, _)| k.cmp(&key)).ok()
    }
}

impl SweepKey {
    /// The key whose [`fields`](SweepKey::fields) are `fields` (at least 5: challenge, team
    /// size, the grid's values, strategy, topology, replicate); `None` when they are not
    /// fields written that way (a number written otherwise, text that is not UTF-8).
    pub fn from_fields(fields: &[&[u8]]) -> Option<SweepKey> {
        let n = fields.len();
        if n < 5 {
            return None;
        }
        let text = |f: &[u8]| std::str::from_utf8(f).ok().map(str::to_string);
        let key = SweepKey {
            challenge: text(fields[0])?,
            robots: text(fields[1])?.parse().ok()?,
            grid: fields[2..n - 3]
                .iter()
                .map(|f| text(f))
                .collect::<Option<_>>()?,
            strategy: text(fields[n - 3])?,
            topology: text(fields[n - 2])?,
            rep: text(fields[n - 1])?.parse().ok()?,
        };
        // The numbers as `fields` writes them (no sign, no leading zero).
        let canonical = key.robots.to_string().as_bytes() == fields[1]
            && key.rep.to_string().as_bytes() == fields[n - 1];
        canonical.then_some(key)
    }
}

/// The key fields of an `episodes.csv` row with `ngrid` grid columns (after the scenario).
pub fn row_key(row: &StringRecord, ngrid: usize) -> Vec<String> {
    row.iter()
        .skip(1)
        .take(5 + ngrid)
        .map(str::to_string)
        .collect()
}
