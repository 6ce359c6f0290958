//! The sweep folder: a sweep on disk, as `forage-cli sweep` and the Python binding write it,
//! for any [`SweepGrid`] (the partition sweep's [`GridSpec`], [`SweepFolder`]; the
//! task-allocation comparison's `ComparePlan`, `allocation::AllocationFolder`).
//!
//! A folder holds `grid.json` (what the sweep is), the journal, `scenario.toml`,
//! `command.txt`, `provenance.txt`, `lock` and, for a shard, `shard.txt`; while it runs,
//! `digests.partial.csv`, `episodes.partial.csv` and `timings.partial.csv` (each finished
//! episode's digest, row and timing appended and flushed, in that order); once finished, the
//! sorted `digests.csv`, `timings.csv` and `episodes.csv` and the grid's report (the Borda
//! files, `borda_files`, or `allocation.md` / `allocation.csv`).
//!
//! Everything of a folder is read under its lock ([`Folder::open`]), except by
//! [`Folder::inspect`], which reads only what never changes once the folder is made (the grid,
//! the journal, the copies) and cannot run it. Every row is checked wherever it is read back:
//! a cell of this grid and shard, its scenario and paired seed, every measure in its type and
//! range ([`SweepGrid::check_measures`]), one row per cell, and its digest (`digests.csv`,
//! [`row_digest`]); a finished folder holds exactly one such row per cell.
//!
//! **Invariant:** every finished episode is on disk before the next result is written, and
//! `episodes.csv` depends on the seeds alone: a resume, a shard merge or another thread count
//! gives the same bytes. A refused call changes nothing: forage writes only into a folder it
//! made (or one that was empty).

pub mod grid;
pub mod journal;
pub mod lock;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use forage_core::{EpisodeConfig, EpisodeResult};

use crate::error::LabError;
use crate::fault;
pub use crate::folder::grid::FinishedRow;
use crate::folder::grid::{RowMaker, SweepGrid};
use crate::folder::journal::{
    CURVES_COPY, JOURNAL, Journal, Ranking, ResumeRequest, SCENARIO_COPY, VERSION, row_digest,
    text_hash,
};
use crate::folder::lock::FolderLock;
use crate::io::output::write_atomic;
use crate::io::table::{self, Table};
use crate::measure::check_kinds;
use crate::partition::borda_files::rank_and_write;
use crate::partition::grid::{GridSpec, SweepKey, episode_record, run_streaming, timing_record};
use crate::plugins::Plugins;

/// The K-th of N deterministic slices of a grid (1-based): episode i belongs to it when
/// i mod N = K - 1.
pub type Shard = (usize, usize);

/// Parses `K/N` with 1 <= K <= N.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let bad = || format!("{s}: expected K/N with 1 <= K <= N");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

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
        check_kinds(&crate::partition::grid::MEASURE_KINDS, steps, measures)
    }
}

/// What a resume finds in a folder: the episodes still to run, how many are done, and the
/// rows of `episodes.partial.csv` that failed their checks (line, reason).
#[derive(Debug)]
pub struct Pending {
    /// The episodes to run.
    pub episodes: Vec<(SweepKey, EpisodeConfig)>,
    /// Episodes already on disk and kept.
    pub done: usize,
    /// Rows dropped: (line, reason).
    pub dropped: Vec<(u64, &'static str)>,
}

/// The checks of one `episodes.partial.csv` row (see [`Folder::pending`]); its key, or why it
/// is dropped.
fn check_row<G: SweepGrid>(
    grid: &G,
    r: &csv::StringRecord,
    fields: usize,
    expected: &Cells,
    done: &BTreeSet<Vec<String>>,
) -> Result<Vec<String>, &'static str> {
    if r.len() != fields {
        return Err("a field is missing or extra");
    }
    let key_len = grid.key_len();
    let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
    let Some((scenario, seed, steps)) = expected.get(&key) else {
        return Err("not a cell of this sweep and shard");
    };
    if done.contains(&key) {
        return Err("a second row for one cell");
    }
    if r.get(0) != Some(scenario.as_str()) {
        return Err("another scenario's row");
    }
    if r.get(1 + key_len) != Some(seed.as_str()) {
        return Err("a seed other than the cell's paired seed");
    }
    let measures: Vec<&str> = r.iter().skip(2 + key_len).collect();
    grid.check_measures(*steps, &measures)?;
    Ok(key)
}

/// The cells a folder's rows must be: key -> (scenario, paired seed, steps).
type Cells = BTreeMap<Vec<String>, (String, String, u64)>;

fn cells_of(episodes: &[(SweepKey, EpisodeConfig)]) -> Cells {
    episodes
        .iter()
        .map(|(k, c)| {
            let steps = c.steps.unwrap_or(c.scenario.steps);
            (
                k.fields(),
                (c.scenario.name.clone(), c.seed.to_string(), steps),
            )
        })
        .collect()
}

fn read_or_empty(p: &Path) -> Result<String, LabError> {
    forage_core::files::read_text_if_there(p, forage_core::files::TABLE_CAP)
        .map(Option::unwrap_or_default)
        .map_err(|e| LabError::read(p, e))
}

/// The digests of a `digests(.partial).csv` text whose header is `header`: key -> digest
/// (torn, foreign or repeated rows left out: a row without its digest is not trusted).
fn read_digests(text: &str, header: &[String]) -> BTreeMap<Vec<String>, String> {
    let clean = table::complete(text);
    let mut out = BTreeMap::new();
    if first_record(clean) != header {
        return out;
    }
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(clean.as_bytes());
    for r in rdr.records().flatten() {
        if r.len() == header.len() {
            let key: Vec<String> = r
                .iter()
                .take(header.len() - 1)
                .map(str::to_string)
                .collect();
            let d = r.get(header.len() - 1).unwrap_or_default().to_string();
            out.entry(key).or_insert(d);
        }
    }
    out
}

/// What the finished rows of a folder fail: (line, the row's key, why), in file order.
pub type Problems = Vec<(u64, String, &'static str)>;

/// What `sweep --verify` found ([`Folder::verify`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Verification {
    /// Rows in `episodes.csv`.
    pub rows: usize,
    /// Rows that fail a check or their digest: (line, key, why).
    pub problems: Problems,
    /// Rows re-run.
    pub rerun: usize,
    /// Re-run rows whose bytes differ from the file's: (line, key, the columns that differ).
    pub differ: Vec<(u64, String, Vec<String>)>,
}

impl Verification {
    /// Whether every row matched its digest and every re-run row came out identical.
    pub fn ok(&self) -> bool {
        self.problems.is_empty() && self.differ.is_empty()
    }

    /// The report: one line per row that failed, then the summary line
    /// (`1500 rows match their digests; 20 of 20 re-run rows identical`).
    pub fn render(&self) -> String {
        let mut out = String::new();
        for (line, key, why) in &self.problems {
            out.push_str(&format!("episodes.csv line {line} ({key}): {why}\n"));
        }
        for (line, key, cols) in &self.differ {
            out.push_str(&format!(
                "episodes.csv line {line} ({key}): re-run gives other values in {}\n",
                cols.join(", ")
            ));
        }
        let good = self.rows - self.problems.len().min(self.rows);
        let matched = if self.problems.is_empty() {
            format!("{} rows match their digests", self.rows)
        } else {
            format!("{good} of {} rows match their digests", self.rows)
        };
        out.push_str(&format!(
            "{matched}; {} of {} re-run rows identical\n",
            self.rerun - self.differ.len(),
            self.rerun
        ));
        out
    }
}

/// How many rows `sweep --verify` re-runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sample {
    /// Every row.
    All,
    /// At most this many, a seeded sample.
    Some(usize),
}

/// What a run reports as it goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// A resume: `done` episodes were already on disk, `total` remain to run.
    Resuming {
        /// Episodes found in the partial file.
        done: usize,
        /// Episodes left to run.
        total: usize,
    },
    /// Episode `n` of `total` has finished and is on disk.
    Episode {
        /// Episodes finished in this run.
        n: usize,
        /// Episodes to run in this run.
        total: usize,
    },
    /// A row of `episodes.partial.csv` failed the resume's checks; it was dropped and its
    /// episode runs again.
    Dropped {
        /// Its line in the file (1 is the header).
        line: u64,
        /// Why.
        reason: &'static str,
    },
}

/// A sweep folder of the grid `G` (see the module docs).
#[derive(Clone, Debug)]
pub struct Folder<G: SweepGrid> {
    dir: PathBuf,
    spec: G,
    shard: Option<Shard>,
    journal: Journal,
    /// The folder's lock, held from [`Folder::open`] or [`Folder::create`] until the last
    /// clone is dropped; `None` for a folder opened to be read ([`Folder::inspect`]).
    lock: Option<Arc<FolderLock>>,
}

/// The partition sweep's folder (ranked with the Borda files).
pub type SweepFolder = Folder<GridSpec>;

const GRID: &str = "grid.json";
const SHARD: &str = "shard.txt";
const EPISODES: &str = "episodes.csv";
const PARTIAL: &str = "episodes.partial.csv";
const TIMINGS: &str = "timings.csv";
const TIMINGS_PARTIAL: &str = "timings.partial.csv";
const DIGESTS: &str = "digests.csv";
const DIGESTS_PARTIAL: &str = "digests.partial.csv";

/// Refuses an output folder that exists and holds anything (or is not a folder): forage
/// writes only into a folder it makes, or an empty one. Returns whether the folder exists.
pub fn check_new_or_empty(dir: &Path, flag: &str) -> Result<bool, LabError> {
    match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(LabError::io(dir, e)),
        Ok(m) if !std::fs::metadata(dir).is_ok_and(|t| t.is_dir()) => Err(LabError::folder(
            dir,
            format!(
                "{flag}: is {}, not a folder; give a new folder",
                forage_core::files::kind_of(&m).unwrap_or("a file")
            ),
        )),
        Ok(_) => {
            let entries =
                std::fs::read_dir(dir).map_err(|e| LabError::io(dir, format!("{flag}: {e}")))?;
            // Only a folder whose making was cut short (a lock and the files written before
            // grid.json) may hold anything.
            let names: Vec<String> = entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            let cut_short = names.iter().any(|n| n == crate::folder::lock::LOCK)
                && names.iter().all(|n| made_while_creating(n));
            if !names.is_empty() && !cut_short {
                return Err(LabError::folder(
                    dir,
                    format!(
                        "{flag}: holds files that are not a sweep's; forage writes only into a \
                         new or empty folder"
                    ),
                ));
            }
            Ok(true)
        }
    }
}

/// Undoes a refused creation: the folder if it was made, else everything put into it (it was
/// empty).
fn undo_create(dir: &Path, existed: bool) {
    if existed {
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                let p = e.path();
                let _ = std::fs::remove_file(&p).or_else(|_| std::fs::remove_dir_all(&p));
            }
        }
    } else {
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// Refuses a folder that holds no sweep, without making or reading anything in it.
fn must_hold_a_sweep(dir: &Path) -> Result<(), LabError> {
    let p = dir.join(GRID);
    match std::fs::metadata(&p) {
        Ok(m) => match forage_core::files::kind_of(&m) {
            None => Ok(()),
            Some(kind) => Err(LabError::folder(
                &p,
                format!("is {kind}; forage reads only regular files"),
            )),
        },
        Err(_) => Err(LabError::folder(
            &p,
            "cannot read (is this a sweep folder?)",
        )),
    }
}

/// What a sweep folder holds before its `grid.json` is written (a creation that was killed
/// leaves only these, and a new sweep may take the folder over).
const CREATION_FILES: [&str; 8] = [
    crate::folder::lock::LOCK,
    JOURNAL,
    SCENARIO_COPY,
    CURVES_COPY,
    "scenario.toml",
    "command.txt",
    "provenance.txt",
    SHARD,
];

/// Whether `name` is a file forage writes while it makes a folder (or a temporary file of one,
/// `grid.json`'s included).
fn made_while_creating(name: &str) -> bool {
    CREATION_FILES.contains(&name)
        || CREATION_FILES
            .iter()
            .chain([&GRID])
            .any(|f| name.starts_with(&format!(".{f}.tmp-")))
}

impl<G: SweepGrid> Folder<G> {
    /// Creates the folder of a new sweep with the default ranking (see
    /// [`create_with`](Folder::create_with)).
    pub fn create(
        dir: &Path,
        spec: G,
        shard: Option<Shard>,
        command: &str,
        provenance: &str,
    ) -> Result<Folder<G>, LabError> {
        Folder::create_with(dir, spec, shard, Ranking::default(), command, provenance)
    }

    /// Creates the folder of a new sweep and writes what defines it: `grid.json`, the journal
    /// (shard, ranking, the scenario's source and hash, and the curves' for a grid that has
    /// them) with a copy of the scenario text (and of the curves), `scenario.toml` (the
    /// scenario in force), `command.txt`, `provenance.txt`. The whole grid is checked first
    /// (every cell built), so a bad value leaves no folder. Refuses a folder that already
    /// holds a sweep, or that another process holds.
    pub fn create_with(
        dir: &Path,
        mut spec: G,
        shard: Option<Shard>,
        ranking: Ranking,
        command: &str,
        provenance: &str,
    ) -> Result<Folder<G>, LabError> {
        crate::limits::check_bootstrap(ranking.bootstrap)?;
        crate::limits::check_points(ranking.points.as_deref())?;
        let exists = |dir: &Path| {
            LabError::folder(
                dir,
                format!(
                    "already holds a sweep; continue it with --resume {}",
                    dir.display()
                ),
            )
        };
        if dir.join(GRID).exists() {
            return Err(exists(dir));
        }
        let existed = check_new_or_empty(dir, "out")?;
        let (source, text) = match spec.scenario_text() {
            Some(st) => st.clone(),
            None => forage_core::scenario::resolve(spec.scenario())?,
        };
        spec.set_scenario_text((source.clone(), text.clone()));
        let curves = spec.curves_input()?;
        if let Some(c) = &curves {
            spec.set_curves_text(c.clone());
        }
        let scenario = spec.scenario_in_force()?;
        spec.validate_cells()?;
        std::fs::create_dir_all(dir)
            .map_err(|e| LabError::io(dir, format!("cannot create the output folder: {e}")))?;
        // Another process making a sweep here at the same moment holds the lock, or has made
        // its grid by the time this one has it: either way the folder is its, and left alone.
        let lock = FolderLock::acquire(dir)?;
        if dir.join(GRID).exists() {
            return Err(exists(dir));
        }
        let grid_json = serde_json::to_string_pretty(&spec).map_err(|e| LabError::io(dir, e))?;
        let journal = Journal {
            version: VERSION,
            shard,
            ranking,
            scenario_source: source,
            scenario_hash: text_hash(&text),
            curves_source: curves.as_ref().map(|(s, _)| s.clone()),
            curves_hash: curves.as_ref().map(|(_, t)| text_hash(t)),
            grid_hash: Some(text_hash(&grid_json)),
        };
        let write = || -> Result<(), LabError> {
            let json = serde_json::to_string_pretty(&journal).map_err(|e| LabError::io(dir, e))?;
            write_atomic(&dir.join(SCENARIO_COPY), text.as_bytes())?;
            if let Some((_, t)) = &curves {
                write_atomic(&dir.join(CURVES_COPY), t.as_bytes())?;
            }
            write_atomic(&dir.join(JOURNAL), json.as_bytes())?;
            write_atomic(&dir.join("scenario.toml"), scenario.to_toml().as_bytes())?;
            write_atomic(&dir.join("command.txt"), format!("{command}\n").as_bytes())?;
            write_atomic(&dir.join("provenance.txt"), provenance.as_bytes())?;
            if let Some((k, n)) = shard {
                write_atomic(&dir.join(SHARD), format!("{k}/{n}\n").as_bytes())?;
            }
            // grid.json last: a folder holds a sweep once it is there.
            write_atomic(&dir.join(GRID), grid_json.as_bytes())
        };
        if let Err(e) = write() {
            drop(lock);
            undo_create(dir, existed);
            return Err(e);
        }
        Ok(Folder {
            dir: dir.to_path_buf(),
            spec,
            shard,
            journal,
            lock: Some(Arc::new(lock)),
        })
    }

    /// Opens the sweep saved in `dir` to run, resume, verify or finish it: takes its lock
    /// first (refused while another process holds it), then reads and checks its journal, its
    /// grid (against the journal's hash) and its copies. A `shard` given must be the one the
    /// folder was made with (see [`check_resume`](Folder::check_resume) for the rest). The
    /// sweep runs from the scenario copy (and curves copy) the folder recorded. A folder of an
    /// older forage (journal version 1: no digests) is upgraded here: its rows are checked and
    /// given their digests, then the journal is rewritten.
    pub fn open(dir: &Path, shard: Option<Shard>) -> Result<Folder<G>, LabError> {
        must_hold_a_sweep(dir)?;
        let lock = FolderLock::acquire(dir)?;
        let mut f = Folder::read_from(dir, shard)?;
        f.lock = Some(Arc::new(lock));
        if f.journal.version < VERSION {
            f.upgrade()?;
        }
        Ok(f)
    }

    /// Opens the sweep saved in `dir` to be read, without its lock: its grid, journal and
    /// copies (what never changes once a folder is made), checked as [`Folder::open`] checks
    /// them. Such a folder cannot be run.
    pub fn inspect(dir: &Path) -> Result<Folder<G>, LabError> {
        must_hold_a_sweep(dir)?;
        Folder::read_from(dir, None)
    }

    fn read_from(dir: &Path, shard: Option<Shard>) -> Result<Folder<G>, LabError> {
        let journal = Journal::read(dir)?;
        let grid_text = read_grid_text(dir, "is this a sweep folder?")?;
        if let Some(h) = &journal.grid_hash
            && text_hash(&grid_text) != *h
        {
            return Err(LabError::folder(
                &dir.join(GRID),
                format!(
                    "was edited since the sweep began (hash {h} then, {} now); a folder runs \
                     one grid: start another grid in a new folder",
                    text_hash(&grid_text)
                ),
            ));
        }
        let mut spec: G = serde_json::from_str(&grid_text)
            .map_err(|_| LabError::folder(&dir.join(GRID), "not a forage grid.json"))?;
        journal.check_resume(
            dir,
            &ResumeRequest {
                shard,
                ..ResumeRequest::default()
            },
        )?;
        let text = read_copy(dir, SCENARIO_COPY, "scenario", &journal.scenario_hash)?;
        spec.set_scenario_text((journal.scenario_source.clone(), text));
        if let (Some(source), Some(hash)) = (&journal.curves_source, &journal.curves_hash) {
            let text = read_copy(dir, CURVES_COPY, "curves", hash)?;
            spec.set_curves_text((source.clone(), text));
        }
        Ok(Folder {
            dir: dir.to_path_buf(),
            spec,
            shard: journal.shard,
            journal,
            lock: None,
        })
    }

    /// Upgrades a version-1 folder (held): its rows, checked, get their digests
    /// (`digests.csv` of a finished folder, `digests.partial.csv` of another), and only then
    /// the journal becomes version 2 with the grid's hash. A kill at any moment leaves a folder
    /// that upgrades again.
    fn upgrade(&mut self) -> Result<(), LabError> {
        if self.is_finished() {
            let (table, problems) = self.audit_finished(false)?;
            if let Some((line, key, why)) = problems.first() {
                return Err(altered(&self.dir, *line, key, why));
            }
            let key_len = self.spec.key_len();
            let mut digests = Table::new(self.digest_columns());
            for r in &table.rows {
                let mut row: Vec<String> =
                    r.iter().skip(1).take(key_len).map(str::to_string).collect();
                row.push(row_digest(r.iter()));
                digests.rows.push(csv::StringRecord::from(row));
            }
            write_sorted(digests, &self.dir.join(DIGESTS), key_len)?;
        } else {
            self.pending_rows(true)?;
        }
        let grid_text = read_grid_text(&self.dir, "is this a sweep folder?")?;
        self.journal.version = VERSION;
        self.journal.grid_hash = Some(text_hash(&grid_text));
        let json =
            serde_json::to_string_pretty(&self.journal).map_err(|e| LabError::io(&self.dir, e))?;
        write_atomic(&self.dir.join(JOURNAL), json.as_bytes())
    }

    /// Checks a resume's other values against the journal (an output folder, the ranking,
    /// an edited scenario file); see [`Journal::check_resume`].
    pub fn check_resume(&self, req: &ResumeRequest<'_>) -> Result<(), LabError> {
        self.journal.check_resume(&self.dir, req)
    }

    /// The journal.
    pub fn journal(&self) -> &Journal {
        &self.journal
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The grid.
    pub fn spec(&self) -> &G {
        &self.spec
    }

    /// The shard this folder runs, if any.
    pub fn shard(&self) -> Option<Shard> {
        self.shard
    }

    /// Whether `episodes.csv` is there (the sweep, or its shard, is finished; its rows are
    /// checked by [`Folder::check_finished`]).
    pub fn is_finished(&self) -> bool {
        std::fs::symlink_metadata(self.dir.join(EPISODES)).is_ok()
    }

    /// The header of `digests.csv`: the key columns, then `digest`.
    fn digest_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = self.spec.episode_columns()[1..=self.spec.key_len()].to_vec();
        c.push("digest".into());
        c
    }

    /// Checks the finished `episodes.csv` as strictly as a partial one, and more: its header,
    /// every row a cell of this grid and shard with its scenario, paired seed and measures in
    /// type and range, one row per cell, every cell there, and (with `digests`) every row's
    /// digest in `digests.csv`. Returns the table and what failed, in file order.
    pub fn audit_finished(&self, digests: bool) -> Result<(Table, Problems), LabError> {
        let p = self.dir.join(EPISODES);
        let table = Table::read(&p)?;
        let header = self.spec.episode_columns();
        if !table.header.iter().eq(header.iter().map(String::as_str)) {
            return Err(LabError::folder(
                &p,
                "its header is not this sweep's; the folder was altered",
            ));
        }
        let expected = cells_of(&self.shard_episodes()?);
        let recorded = if digests {
            let dp = self.dir.join(DIGESTS);
            let text = forage_core::files::read_text(&dp, forage_core::files::TABLE_CAP)
                .map_err(|e| LabError::read(&dp, e))?;
            Some(read_digests(&text, &self.digest_columns()))
        } else {
            None
        };
        let key_len = self.spec.key_len();
        let mut done = BTreeSet::new();
        let mut problems = Problems::new();
        for (i, r) in table.rows.iter().enumerate() {
            let line = i as u64 + 2;
            let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
            let shown = key.join(",");
            match check_row(&self.spec, r, header.len(), &expected, &done) {
                Ok(k) => {
                    done.insert(k);
                }
                Err(why) => {
                    problems.push((line, shown, why));
                    continue;
                }
            }
            if let Some(recorded) = &recorded {
                match recorded.get(&key) {
                    Some(d) if *d == row_digest(r.iter()) => {}
                    Some(_) => problems.push((line, shown, "differs from its digest")),
                    None => problems.push((line, shown, "has no digest in digests.csv")),
                }
            }
        }
        if let Some(missing) = expected.keys().find(|k| !done.contains(*k)) {
            problems.push((
                table.rows.len() as u64 + 2,
                missing.join(","),
                "a cell of the grid without its row",
            ));
        }
        Ok((table, problems))
    }

    /// [`Folder::audit_finished`], refused at the first problem, naming its line.
    pub fn check_finished(&self) -> Result<Table, LabError> {
        let (table, problems) = self.audit_finished(true)?;
        match problems.first() {
            Some((line, key, why)) => Err(altered(&self.dir, *line, key, why)),
            None => Ok(table),
        }
    }

    /// Checks every row of the finished folder against its digest, then re-runs `sample`
    /// rows (a sample seeded by the grid, so the same folder re-runs the same rows) on `jobs`
    /// threads and compares each with its row, byte for byte.
    pub fn verify(&self, sample: Sample, jobs: usize) -> Result<Verification, LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not verified",
            ));
        }
        if !self.is_finished() {
            return Err(LabError::folder(
                &self.dir,
                "is not finished (no episodes.csv); resume it first, or verify a finished folder",
            ));
        }
        let (table, problems) = self.audit_finished(true)?;
        let key_len = self.spec.key_len();
        let episodes: BTreeMap<Vec<String>, (SweepKey, EpisodeConfig)> = self
            .shard_episodes()?
            .into_iter()
            .map(|(k, c)| (k.fields(), (k, c)))
            .collect();
        // Candidates: rows that are cells (a row that is not cannot be re-run).
        let mut candidates: Vec<(u64, Vec<String>, Vec<String>)> = table
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
                (i as u64 + 2, key, r.iter().map(str::to_string).collect())
            })
            .filter(|(_, key, _)| episodes.contains_key(key))
            .collect();
        let seed = forage_core::rng::label_hash(self.journal.grid_hash.as_deref().unwrap_or(""));
        if let Sample::Some(n) = sample
            && n < candidates.len()
        {
            candidates.sort_by_key(|(line, _, _)| forage_core::rng::derive(seed, *line));
            candidates.truncate(n);
            candidates.sort_by_key(|(line, _, _)| *line);
        }
        let rows: RowMaker<'_> = self.spec.row_maker()?;
        let again: Mutex<BTreeMap<Vec<String>, Vec<String>>> = Mutex::new(BTreeMap::new());
        let work: Vec<(SweepKey, EpisodeConfig)> = candidates
            .iter()
            .filter_map(|(_, key, _)| episodes.get(key).cloned())
            .collect();
        run_streaming(work, jobs, |k, r| {
            if let Ok(mut g) = again.lock() {
                g.insert(k.fields(), rows(k, r).episode);
            }
        })?;
        let again = again.into_inner().unwrap_or_default();
        let header = self.spec.episode_columns();
        let mut differ = Vec::new();
        for (line, key, fields) in &candidates {
            let cols: Vec<String> = match again.get(key) {
                Some(new) if new == fields => continue,
                Some(new) => header
                    .iter()
                    .zip(fields.iter().zip(new))
                    .filter(|(_, (a, b))| a != b)
                    .map(|(h, _)| h.clone())
                    .collect(),
                None => vec!["(no result)".into()],
            };
            differ.push((*line, key.join(","), cols));
        }
        Ok(Verification {
            rows: table.rows.len(),
            problems,
            rerun: candidates.len(),
            differ,
        })
    }

    /// The grid's episodes that belong to this folder's shard, in grid order.
    pub fn shard_episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        let episodes = self.spec.episodes()?;
        Ok(match self.shard {
            Some((k, n)) => episodes
                .into_iter()
                .enumerate()
                .filter(|(i, _)| i % n == k - 1)
                .map(|(_, e)| e)
                .collect(),
            None => episodes,
        })
    }

    /// Checks and repairs the partial files, and returns the episodes still to run, how many
    /// were already done, and the rows dropped. Every row of `episodes.partial.csv` is parsed
    /// and checked against the grid: its key must be a pending cell of this grid and shard, its
    /// scenario and seed the cell's, its fields complete and its numbers finite, and it must be
    /// the first row of its cell. A row that fails is dropped (its episode runs again): a torn
    /// last row silently, any other with its line and reason. A partial file whose header is
    /// not this sweep's is an error and is left untouched.
    pub fn pending(&self) -> Result<Pending, LabError> {
        self.pending_rows(false)
    }

    /// [`Folder::pending`]; `legacy`: the rows of a version-1 folder, which have no digests,
    /// are kept on their checks alone and given their digests.
    fn pending_rows(&self, legacy: bool) -> Result<Pending, LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not run",
            ));
        }
        let mut episodes = self.shard_episodes()?;
        let key_len = self.spec.key_len();
        let expected = cells_of(&episodes);
        let dpartial = self.dir.join(DIGESTS_PARTIAL);
        let dheader = self.digest_columns();
        let digests = read_digests(&read_or_empty(&dpartial)?, &dheader);
        let mut dgood = Table::new(&dheader);
        let partial = self.dir.join(PARTIAL);
        let header = self.spec.episode_columns();
        let text = read_or_empty(&partial)?;
        let clean = table::complete(&text);
        let found = first_record(clean);
        if !found.is_empty() && found != header {
            return Err(LabError::folder(
                &partial,
                "its header is not this sweep's; the file was left as it is",
            ));
        }
        let mut good = Table::new(&header);
        let mut dropped = Vec::new();
        let mut done: BTreeSet<Vec<String>> = BTreeSet::new();
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(clean.as_bytes());
        let mut record = csv::StringRecord::new();
        loop {
            let line = rdr.position().line();
            match rdr.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(_) => {
                    dropped.push((line, "not a CSV row"));
                    continue;
                }
            }
            let line = record.position().map_or(line, |p| p.line());
            let checked =
                check_row(&self.spec, &record, header.len(), &expected, &done).and_then(|key| {
                    let d = row_digest(record.iter());
                    match digests.get(&key) {
                        Some(x) if *x == d => Ok((key, d)),
                        None if legacy => Ok((key, d)),
                        Some(_) => Err("differs from its digest"),
                        None => Err("has no digest"),
                    }
                });
            match checked {
                Ok((key, d)) => {
                    let mut drow = key.clone();
                    drow.push(d);
                    dgood.rows.push(csv::StringRecord::from(drow));
                    done.insert(key);
                    good.rows.push(record.clone());
                }
                Err(reason) => dropped.push((line, reason)),
            }
        }
        // Timings: the rows of the cells kept, once each; the rest is dropped without a word
        // (timings are not results).
        let tpartial = self.dir.join(TIMINGS_PARTIAL);
        let theader = self.spec.timing_columns();
        let ttext = read_or_empty(&tpartial)?;
        let tclean = table::complete(&ttext);
        let mut tgood = Table::new(&theader);
        if first_record(tclean) == theader {
            let mut seen = BTreeSet::new();
            let mut rdr = csv::ReaderBuilder::new()
                .has_headers(true)
                .flexible(true)
                .from_reader(tclean.as_bytes());
            for r in rdr.records().flatten() {
                let key: Vec<String> = r.iter().take(key_len).map(str::to_string).collect();
                if r.len() == theader.len() && done.contains(&key) && seen.insert(key) {
                    tgood.rows.push(r);
                }
            }
        }
        write_atomic(&dpartial, &dgood.to_csv(&dpartial)?)?;
        write_atomic(&partial, &good.to_csv(&partial)?)?;
        write_atomic(&tpartial, &tgood.to_csv(&tpartial)?)?;
        episodes.retain(|(k, _)| !done.contains(&k.fields()));
        Ok(Pending {
            episodes,
            done: done.len(),
            dropped,
        })
    }

    /// Runs what is missing on `jobs` threads (0 = all cores), appending and flushing each
    /// finished episode, then sorts the partial files into `episodes.csv` and `timings.csv`.
    /// Does nothing when the folder is finished. Returns the number of episodes run.
    pub fn run<P>(&self, jobs: usize, progress: P) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        let rows: RowMaker<'_> = self.spec.row_maker()?;
        self.run_with(
            |episodes, done| run_streaming(episodes, jobs, |k, r| done(k, rows(k, r))),
            progress,
        )
    }

    /// Runs what is missing through `exec`, then finalises as [`Folder::run`] does.
    /// `exec` is handed the pending episodes and calls `done` once for each finished one (from
    /// any thread, in any order); each row is appended and flushed as it comes. A row that is
    /// not of a pending episode, or pending episodes that never came back, are an error and
    /// leave the folder unfinished (a resume runs what is missing). Returns the number run.
    pub fn run_with<E, P>(&self, exec: E, progress: P) -> Result<usize, LabError>
    where
        E: FnOnce(
            Vec<(SweepKey, EpisodeConfig)>,
            &(dyn Fn(&SweepKey, FinishedRow) + Sync),
        ) -> Result<(), LabError>,
        P: Fn(Progress) + Sync,
    {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not run",
            ));
        }
        if self.is_finished() {
            self.check_finished()?;
            self.remove_leftovers();
            return Ok(0);
        }
        let Pending {
            episodes,
            done,
            dropped,
        } = self.pending()?;
        for (line, reason) in dropped {
            progress(Progress::Dropped { line, reason });
        }
        let total = episodes.len();
        if done > 0 {
            progress(Progress::Resuming { done, total });
        }
        let partial = self.dir.join(PARTIAL);
        let timings_partial = self.dir.join(TIMINGS_PARTIAL);
        let digests_partial = self.dir.join(DIGESTS_PARTIAL);
        let open = |p: &Path| {
            std::fs::OpenOptions::new()
                .append(true)
                .open(p)
                .map(csv::Writer::from_writer)
                .map_err(|e| LabError::io(p, format!("cannot open: {e}")))
        };
        let key_len = self.spec.key_len();
        let waiting: BTreeSet<Vec<String>> = episodes.iter().map(|(k, _)| k.fields()).collect();
        let files = Mutex::new((
            open(&partial)?,
            open(&timings_partial)?,
            waiting,
            open(&digests_partial)?,
        ));
        let write_error: Mutex<Option<String>> = Mutex::new(None);
        let fail = |m: String| {
            if let Ok(mut w) = write_error.lock()
                && w.is_none()
            {
                *w = Some(m);
            }
        };
        let written = std::sync::atomic::AtomicUsize::new(0);
        exec(episodes, &|k: &SweepKey, row: FinishedRow| {
            let Ok(mut g) = files.lock() else { return };
            let (ep, ti, waiting, dg) = &mut *g;
            let key = k.fields();
            let row_key: Vec<String> = row.episode.iter().skip(1).take(key_len).cloned().collect();
            if row_key != key || !waiting.remove(&key) {
                fail(format!(
                    "a row for {} that is not a pending episode of this sweep",
                    key.join(",")
                ));
                return;
            }
            // The digest first: a row on disk always has its digest (a kill between the two
            // leaves a digest without its row, and the episode runs again).
            let mut drow = key.clone();
            drow.push(row_digest(&row.episode));
            let nth = written.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let mut append = || -> csv::Result<()> {
                dg.write_record(&drow)?;
                dg.flush()?;
                fault::strike(fault::Point::AfterDigest, nth);
                ep.write_record(&row.episode)?;
                ep.flush()?;
                ti.write_record(&row.timing)?;
                Ok(ti.flush()?)
            };
            if let Err(e) = append() {
                fail(format!("writing failed: {e}"));
            }
            fault::strike(fault::Point::AfterRow, nth);
            progress(Progress::Episode {
                n: total - waiting.len(),
                total,
            });
        })?;
        if let Some(e) = write_error.lock().ok().and_then(|w| w.clone()) {
            return Err(LabError::io(&partial, e));
        }
        let missing = files.lock().map(|g| g.2.len()).unwrap_or(total);
        drop(files);
        if missing > 0 {
            return Err(LabError::folder(
                &self.dir,
                format!("{missing} of {total} episodes did not come back; resume to run them"),
            ));
        }
        self.finalise()?;
        Ok(total)
    }

    /// Sorts the partial files into `timings.csv` and then `episodes.csv` (whose presence
    /// marks the folder finished), and only then removes them: a kill at any moment leaves
    /// either the partial files whole or the finished files whole.
    pub fn finalise(&self) -> Result<(), LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not finished",
            ));
        }
        let key_fields = self.spec.key_len();
        let rows = Table::read(&self.dir.join(PARTIAL))?;
        let have: BTreeSet<Vec<String>> = rows
            .rows
            .iter()
            .map(|r| {
                r.iter()
                    .skip(1)
                    .take(key_fields)
                    .map(str::to_string)
                    .collect()
            })
            .collect();
        let cells = self.shard_episodes()?;
        let missing = cells
            .iter()
            .filter(|(k, _)| !have.contains(&k.fields()))
            .count();
        if missing > 0 {
            return Err(LabError::folder(
                &self.dir,
                format!(
                    "{missing} of its {} cells have no row yet; resume to run them",
                    cells.len()
                ),
            ));
        }
        write_sorted(
            Table::read(&self.dir.join(DIGESTS_PARTIAL))?,
            &self.dir.join(DIGESTS),
            key_fields,
        )?;
        write_sorted(
            Table::read(&self.dir.join(TIMINGS_PARTIAL))?,
            &self.dir.join(TIMINGS),
            key_fields,
        )?;
        write_sorted(rows, &self.dir.join(EPISODES), key_fields)?;
        self.remove_leftovers();
        Ok(())
    }

    /// Removes the partial files of a finished folder.
    fn remove_leftovers(&self) {
        for f in [PARTIAL, TIMINGS_PARTIAL, DIGESTS_PARTIAL] {
            let _ = std::fs::remove_file(self.dir.join(f));
        }
    }
}

impl SweepFolder {
    /// The same folder with `plugins` to resolve its strategy and topology names (a folder
    /// opened from disk knows only forage's own; a plugin sweep is resumed with its plugins).
    pub fn with_plugins(mut self, plugins: Plugins) -> SweepFolder {
        self.spec.plugins = plugins;
        self
    }
}

impl crate::allocation::AllocationFolder {
    /// The same folder with `plugins` to resolve its strategy and topology names, as
    /// [`SweepFolder::with_plugins`].
    pub fn with_plugins(mut self, plugins: Plugins) -> crate::allocation::AllocationFolder {
        self.spec.plugins = plugins;
        self
    }
}

impl SweepFolder {
    /// Ranks the finished sweep and writes the Borda files; returns the Markdown.
    pub fn rank(&self, bootstrap: usize, points: Option<&[f64]>) -> Result<String, LabError> {
        rank_and_write(&self.dir, &self.spec, bootstrap, points)
    }

    /// Ranks with the points and resamples the folder was made with.
    pub fn rank_recorded(&self) -> Result<String, LabError> {
        let r = &self.journal.ranking;
        self.rank(r.bootstrap, r.points.as_deref())
    }
}

/// What made a sweep: forage's version, the git commit it was built from (or "unknown"),
/// a hash of the Cargo.lock it was built from, the rapier2d version and the platform.
pub fn provenance() -> String {
    let lock = include_str!("../../../../Cargo.lock");
    let rapier = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"rapier2d\""))
        .and_then(|p| p.lines().find(|l| l.starts_with("version")))
        .map(|l| {
            l.trim_start_matches("version = ")
                .trim_matches('"')
                .to_string()
        })
        .unwrap_or_else(|| "unknown".into());
    let commit = env!("FORAGE_GIT_COMMIT");
    format!(
        "forage {}\ngit commit {commit}\nCargo.lock hash {:016x}\nrapier2d {rapier}\nplatform {}-{}\n",
        env!("CARGO_PKG_VERSION"),
        forage_core::rng::label_hash(lock),
        std::env::consts::ARCH,
        std::env::consts::OS
    )
}

/// `runs/<UTC date>T<time>-sweep`: a new dated folder.
pub fn default_dir() -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    PathBuf::from("runs").join(format!(
        "{year:04}-{month:02}-{day:02}T{:02}{:02}{:02}-sweep",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    ))
}

fn read_grid_text(dir: &Path, hint: &str) -> Result<String, LabError> {
    let p = dir.join(GRID);
    forage_core::files::read_text(&p, forage_core::files::TEXT_CAP).map_err(|e| match e {
        forage_core::files::ReadError::NotFound => {
            LabError::folder(&p, format!("cannot read ({hint})"))
        }
        e => LabError::read(&p, e),
    })
}

fn read_grid<G: SweepGrid>(dir: &Path, hint: &str) -> Result<G, LabError> {
    let text = read_grid_text(dir, hint)?;
    serde_json::from_str(&text)
        .map_err(|_| LabError::folder(&dir.join(GRID), "not a forage grid.json"))
}

/// The refusal of a finished folder whose row at `line` fails `why`.
fn altered(dir: &Path, line: u64, key: &str, why: &str) -> LabError {
    LabError::folder(
        &dir.join(EPISODES),
        format!(
            "line {line} ({key}): {why}; the finished file was altered (forage-cli sweep \
             --verify {} names every such row)",
            dir.display()
        ),
    )
}

/// Whether the folder `dir` holds a sweep of the grid `G` (its `grid.json` reads as one).
pub fn holds<G: SweepGrid>(dir: &Path) -> bool {
    read_grid::<G>(dir, "").is_ok()
}

/// The recorded copy `name` of the folder `dir`, checked against the journal's `hash`.
fn read_copy(dir: &Path, name: &str, what: &str, hash: &str) -> Result<String, LabError> {
    let copy = dir.join(name);
    let text = forage_core::files::read_text(&copy, forage_core::files::TABLE_CAP).map_err(
        |e| match e {
            forage_core::files::ReadError::NotFound => {
                LabError::folder(&copy, format!("missing: the folder's {what} copy is gone"))
            }
            e => LabError::read(&copy, e),
        },
    )?;
    if text_hash(&text) != hash {
        return Err(LabError::folder(
            &copy,
            format!("does not hold the text the journal recorded ({hash}); the folder was altered"),
        ));
    }
    Ok(text)
}

/// The first record of CSV text (empty for empty text): a file's header, read without the
/// rows.
fn first_record(text: &str) -> Vec<String> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut r = csv::StringRecord::new();
    match rdr.read_record(&mut r) {
        Ok(true) => r.iter().map(str::to_string).collect(),
        _ => Vec::new(),
    }
}

/// Writes `table`'s header and its rows sorted by configuration key (duplicates of one key
/// kept once) to `to`, atomically.
pub fn write_sorted(mut table: Table, to: &Path, key_fields: usize) -> Result<(), LabError> {
    let skip = usize::from(table.header.get(0) == Some("scenario"));
    let key = |r: &csv::StringRecord| -> Vec<(u8, u64, String)> {
        r.iter()
            .skip(skip)
            .take(key_fields)
            .map(|f| match f.parse::<u64>() {
                Ok(n) => (0, n, String::new()),
                Err(_) => (1, 0, f.to_string()),
            })
            .collect()
    };
    table.rows.sort_by_cached_key(key);
    table.rows.dedup_by(|a, b| key(a) == key(b));
    write_atomic(to, &table.to_csv(to)?)
}

/// Joins the finished shard folders `dirs` of one sweep into the sweep folder `out` and ranks
/// it; returns the Borda Markdown. Refused, before anything is written: a folder given twice,
/// an output that is one of the inputs or already holds a sweep, shards of different grids or
/// journals, a file with a foreign header, a row that is not a cell of the recorded grid
/// (named by file and line), a cell held twice, a shard missing. A failure leaves no output.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    merge_with(dirs, out, bootstrap, points, &Plugins::new())
}

/// [`merge`] of the shards of a sweep that names a user crate's strategies or topologies
/// (`plugins` resolves them, as [`SweepFolder::with_plugins`] does).
pub fn merge_with(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
    plugins: &Plugins,
) -> Result<String, LabError> {
    crate::limits::check_bootstrap(bootstrap)?;
    crate::limits::check_points(points)?;
    join(
        dirs,
        out,
        |d| Ok(SweepFolder::open(d, None)?.with_plugins(plugins.clone())),
        |merged| rank_and_write(merged.dir(), merged.spec(), bootstrap, points),
    )
}

/// Joins the finished shard folders `dirs` of one sweep (each opened by `open`) into the sweep
/// folder `out`, then calls `report` on the joined folder and returns what it returns. The
/// refusals and guarantees of [`merge`], for any grid: a failure leaves no output.
pub fn join<G, O, R>(dirs: &[PathBuf], out: &Path, open: O, report: R) -> Result<String, LabError>
where
    G: SweepGrid,
    O: Fn(&Path) -> Result<Folder<G>, LabError>,
    R: FnOnce(&Folder<G>) -> Result<String, LabError>,
{
    let real = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let mut seen = BTreeSet::new();
    for d in dirs {
        if !seen.insert(real(d)) {
            return Err(LabError::folder(
                d,
                "merge: given twice; give each shard once",
            ));
        }
    }
    if seen.contains(&real(out)) {
        return Err(LabError::folder(
            out,
            "merge: the output is one of the inputs; give a new folder",
        ));
    }
    if out.join(GRID).exists() {
        return Err(LabError::folder(
            out,
            "merge: already holds a sweep; give a new folder",
        ));
    }
    let existed = check_new_or_empty(out, "merge --out")?;
    let first = dirs
        .first()
        .ok_or_else(|| LabError::folder(out, "merge: no folders given"))?;
    // Every input is held while it is read.
    let mut folders = Vec::with_capacity(dirs.len());
    for d in dirs {
        folders.push(open(d)?);
    }
    let spec = folders[0].spec().clone();
    let journal = folders[0].journal().clone();
    let key_len = spec.key_len();
    let cells: BTreeSet<Vec<String>> = spec.episodes()?.iter().map(|(k, _)| k.fields()).collect();
    let (mut episodes, mut timings, mut digests) = (
        Table::new(spec.episode_columns()),
        Table::new(spec.timing_columns()),
        Table::new(folders[0].digest_columns()),
    );
    let mut held: BTreeMap<Vec<String>, String> = BTreeMap::new();
    for (d, f) in dirs.iter().zip(&folders) {
        if f.spec() != &spec {
            return Err(LabError::folder(
                &d.join(GRID),
                format!(
                    "a shard of another sweep (its grid differs from {})",
                    first.display()
                ),
            ));
        }
        let j = f.journal();
        if (j.ranking != journal.ranking)
            || j.scenario_hash != journal.scenario_hash
            || j.curves_hash != journal.curves_hash
        {
            return Err(LabError::folder(
                &d.join(JOURNAL),
                format!(
                    "a shard of another sweep (its ranking, scenario or curves differ from {})",
                    first.display()
                ),
            ));
        }
        if !f.is_finished() {
            return Err(LabError::folder(
                &d.join(EPISODES),
                "missing: finish that shard first (sweep --resume)",
            ));
        }
        // Every row of the shard: a cell of its shard, its seed and measures, its digest.
        let rows = f.check_finished()?;
        let p = d.join(EPISODES);
        for (i, r) in rows.rows.iter().enumerate() {
            let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
            if let Some(other) = held.insert(key, d.display().to_string()) {
                return Err(LabError::folder(
                    &p,
                    format!(
                        "line {}: a cell {other} also holds; nothing was merged",
                        i + 2
                    ),
                ));
            }
        }
        episodes.rows.extend(rows.rows);
        timings.rows.extend(Table::read(&d.join(TIMINGS))?.rows);
        digests.rows.extend(Table::read(&d.join(DIGESTS))?.rows);
    }
    if held.len() != cells.len() {
        return Err(LabError::folder(
            out,
            format!(
                "merge: the shards hold {} of the grid's {} episodes; a shard is missing",
                held.len(),
                cells.len()
            ),
        ));
    }
    let write = || -> Result<String, LabError> {
        std::fs::create_dir_all(out)
            .map_err(|e| LabError::io(out, format!("cannot create: {e}")))?;
        let lock = FolderLock::acquire(out)?;
        write_sorted(digests, &out.join(DIGESTS), key_len)?;
        write_sorted(timings, &out.join(TIMINGS), key_len)?;
        write_sorted(episodes, &out.join(EPISODES), key_len)?;
        let grid_json = serde_json::to_string_pretty(&spec).map_err(|e| LabError::io(out, e))?;
        let merged = Journal {
            shard: None,
            version: VERSION,
            grid_hash: Some(text_hash(&grid_json)),
            ..journal.clone()
        };
        let json = serde_json::to_string_pretty(&merged).map_err(|e| LabError::io(out, e))?;
        write_atomic(&out.join(JOURNAL), json.as_bytes())?;
        for f in [
            SCENARIO_COPY,
            CURVES_COPY,
            "scenario.toml",
            "provenance.txt",
        ] {
            if let Ok(t) =
                forage_core::files::read_bytes(&first.join(f), forage_core::files::TABLE_CAP)
            {
                write_atomic(&out.join(f), &t)?;
            }
        }
        write_atomic(&out.join(GRID), grid_json.as_bytes())?;
        report(&Folder {
            dir: out.to_path_buf(),
            spec: spec.clone(),
            shard: None,
            journal: merged,
            lock: Some(Arc::new(lock)),
        })
    };
    write().inspect_err(|_| undo_create(out, existed))
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod fuzz_tests;
