//! The sweep folder: a sweep on disk, as `forage-cli sweep` and the Python binding write it,
//! for any [`SweepGrid`] (the partition sweep's [`GridSpec`], [`SweepFolder`]; the
//! task-allocation comparison's `ComparePlan`, `allocation::AllocationFolder`).
//!
//! A folder holds `grid.json` (what the sweep is), the journal, `scenario.toml`,
//! `command.txt`, `provenance.txt`, `lock` and, for a shard, `shard.txt`; while it runs,
//! `digests.partial.csv`, `episodes.partial.csv` and `timings.partial.csv` (each finished
//! episode's digest, row and timing appended and flushed, in that order, after its time-series
//! rows in `timeseries.partial.csv` for a grid that keeps them); once finished, the sorted
//! `digests.csv`, `timings.csv` and `episodes.csv` (and `timeseries.csv.gz`) and the grid's
//! report (the Borda files, `borda_files`, or `allocation.md` / `allocation.csv`).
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

pub mod cells;
pub mod grid;
pub mod journal;
pub mod lock;
mod merge;
mod provenance;
mod resume;
mod sort;
mod verify;

pub use cells::{Bits, Episodes, ShardCells};
pub use merge::{join, read_gz_table, write_sorted, write_sorted_gz};
pub use provenance::{default_dir, provenance};
pub use resume::Pending;
pub(crate) use sort::Rows;
pub use sort::sort_file;
pub use verify::{Problems, Sample, Verification};

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use forage_core::EpisodeConfig;

use crate::batch::{ObserverFactory, run_streaming, run_streaming_while};
use crate::error::LabError;
use crate::fault;
pub use crate::folder::grid::FinishedRow;
use crate::folder::grid::SweepKey;
use crate::folder::grid::{RowMaker, SweepGrid};
use crate::folder::journal::{
    CURVES_COPY, JOURNAL, Journal, Ranking, ResumeRequest, SCENARIO_COPY, VERSION, row_digest,
    text_hash,
};
use crate::folder::lock::FolderLock;
use crate::io::output::write_atomic;
use crate::io::table::{self, Table};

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
    /// The grid (the wings set a folder's plugins through it).
    pub(crate) spec: G,
    shard: Option<Shard>,
    journal: Journal,
    /// The folder's lock, held from [`Folder::open`] or [`Folder::create`] until the last
    /// clone is dropped; `None` for a folder opened to be read ([`Folder::inspect`]).
    lock: Option<Arc<FolderLock>>,
}

const GRID: &str = "grid.json";
const SHARD: &str = "shard.txt";
const EPISODES: &str = "episodes.csv";
const PARTIAL: &str = "episodes.partial.csv";
const TIMINGS: &str = "timings.csv";
const TIMINGS_PARTIAL: &str = "timings.partial.csv";
const DIGESTS: &str = "digests.csv";
const DIGESTS_PARTIAL: &str = "digests.partial.csv";
/// The finished time series of a folder whose grid keeps them (gzip-compressed CSV).
pub const SERIES: &str = "timeseries.csv.gz";
const SERIES_PARTIAL: &str = "timeseries.partial.csv";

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
        let curves = spec.defining_file()?;
        if let Some(c) = &curves {
            spec.set_defining_file(c.clone());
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
            spec.set_defining_file((source.clone(), text));
        }
        Ok(Folder {
            dir: dir.to_path_buf(),
            spec,
            shard: journal.shard,
            journal,
            lock: None,
        })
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

    /// Writes the finished sweep's report ([`SweepGrid::report`], with the ranking the
    /// journal recorded) and returns its Markdown.
    pub fn write_report(&self) -> Result<String, LabError> {
        self.spec.report(&self.dir, &self.journal.ranking)
    }

    /// Runs what is missing on `jobs` threads (0 = all cores), appending and flushing each
    /// finished episode, then sorts the partial files into `episodes.csv` and `timings.csv`.
    /// Does nothing when the folder is finished. Returns the number of episodes run.
    pub fn run<P>(&self, jobs: usize, progress: P) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        self.run_observed(jobs, progress, None)
    }

    /// [`run`](Folder::run), every episode watched by the observers `observe` makes for its
    /// key (on its worker thread; observing does not change a row).
    pub fn run_observed<P>(
        &self,
        jobs: usize,
        progress: P,
        observe: Option<&ObserverFactory<'_, SweepKey>>,
    ) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        self.run_while(jobs, progress, observe, &|| true)
    }

    /// [`run_observed`](Folder::run_observed), starting an episode only while `go()` holds:
    /// once it turns false (an interrupt) the episodes running finish and their rows are kept,
    /// the rest never start, and the folder stays unfinished (an error saying how many did not
    /// come back; a resume runs them).
    pub fn run_while<P>(
        &self,
        jobs: usize,
        progress: P,
        observe: Option<&ObserverFactory<'_, SweepKey>>,
        go: &(dyn Fn() -> bool + Sync),
    ) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        let rows: RowMaker<'_> = self.spec.row_maker()?;
        self.run_with(
            |episodes, done| {
                run_streaming_while(episodes.par_iter(), jobs, observe, go, |k, r| {
                    done(k, rows(k, r));
                })
            },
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
        E: FnOnce(&Episodes<'_>, &(dyn Fn(&SweepKey, FinishedRow) + Sync)) -> Result<(), LabError>,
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
        let columns = self.spec.episode_columns().len();
        // The episodes not back yet, a bit each.
        let waiting = episodes.todo().clone();
        let series_partial = self.dir.join(SERIES_PARTIAL);
        let keeps_series = self.spec.series_columns().is_some();
        let series_file = match self.spec.series_columns() {
            Some(_) => Some(open(&series_partial)?),
            None => None,
        };
        let files = Mutex::new((
            open(&partial)?,
            open(&timings_partial)?,
            waiting,
            open(&digests_partial)?,
            series_file,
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
        exec(&episodes, &|k: &SweepKey, row: FinishedRow| {
            let key = k.fields();
            let bytes: Vec<&[u8]> = key.iter().map(String::as_bytes).collect();
            let not_pending = || {
                fail(format!(
                    "a row for {} that is not a pending episode of this sweep",
                    key.join(",")
                ));
            };
            let pending = episodes
                .index_of(&bytes)
                .filter(|_| row.episode.get(1..=key_len) == Some(&key[..]));
            let Some(i) = pending else {
                not_pending();
                return;
            };
            // The checks a resume makes of a row on disk (made before the files are held, so
            // that other threads' rows wait for none of it): one that fails is not written.
            let (_, cfg) = episodes.cells().grid().get(i);
            let checked = if row.episode.len() == columns {
                resume::check_cell_row(&self.spec, row.episode.iter().map(String::as_str), &cfg)
            } else {
                Err("a field is missing or extra")
            };
            if let Err(why) = checked {
                fail(format!("the row for {} is refused: {why}", key.join(",")));
                return;
            }
            // The time-series rows it must bring (0 for a grid without a series).
            let want = if keeps_series {
                self.spec
                    .series_rows(cfg.steps.unwrap_or(cfg.scenario.steps))
            } else {
                0
            };
            if row.series.len() as u64 != want
                || row
                    .series
                    .iter()
                    .any(|r| r.get(..key_len) != Some(&key[..]))
            {
                fail(format!(
                    "the row for {} came with {} time-series rows of its own, not {want}",
                    key.join(","),
                    row.series.len()
                ));
                return;
            }
            let mut drow = key.clone();
            drow.push(row_digest(&row.episode));
            let Ok(mut g) = files.lock() else { return };
            let (ep, ti, waiting, dg, ts) = &mut *g;
            // Once: a second row of one cell is not a pending episode any more.
            if !waiting.remove(i) {
                not_pending();
                return;
            }
            // The time series, then the timing, then the digest, then the row: a row on disk
            // always has its digest, its whole time series and its timing (a kill between them
            // leaves what a resume drops, and the episode runs again).
            let nth = written.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let mut append = || -> csv::Result<()> {
                if let Some(ts) = ts {
                    for r in &row.series {
                        ts.write_record(r)?;
                    }
                    ts.flush()?;
                }
                ti.write_record(&row.timing)?;
                ti.flush()?;
                dg.write_record(&drow)?;
                dg.flush()?;
                fault::strike(fault::Point::AfterDigest, nth);
                ep.write_record(&row.episode)?;
                Ok(ep.flush()?)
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
    /// either the partial files whole or the finished files whole. Refused while a cell has no
    /// row (the rows' keys are counted against the cells, a bit per cell).
    pub fn finalise(&self) -> Result<(), LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not finished",
            ));
        }
        let key_fields = self.spec.key_len();
        let cells = self.shard_cells()?;
        let mut have = cells.none();
        let mut rows = sort::Rows::open(&self.dir.join(PARTIAL))?;
        let mut bytes = Vec::new();
        // The header, then the rows.
        rows.next_into(&mut bytes)?;
        while let Some(r) = rows.next_into(&mut bytes)? {
            let key: Vec<&[u8]> = r.iter().skip(1).take(key_fields).collect();
            if let Some(i) = cells.index_of(&key) {
                have.insert(i);
            }
            bytes.clear();
        }
        let n = cells.len();
        let missing = n - have.len();
        drop((cells, have));
        if missing > 0 {
            return Err(LabError::folder(
                &self.dir,
                format!("{missing} of its {n} cells have no row yet; resume to run them"),
            ));
        }
        if self.spec.series_columns().is_some() {
            // The time series sorted by key and step; before `episodes.csv`, so a finished
            // folder has it whole.
            sort_file(
                &self.dir.join(SERIES_PARTIAL),
                &self.dir.join(SERIES),
                key_fields + 1,
                true,
            )?;
        }
        for (from, to) in [
            (DIGESTS_PARTIAL, DIGESTS),
            (TIMINGS_PARTIAL, TIMINGS),
            (PARTIAL, EPISODES),
        ] {
            sort_file(&self.dir.join(from), &self.dir.join(to), key_fields, false)?;
        }
        self.remove_leftovers();
        Ok(())
    }

    /// Removes the partial files of a finished folder.
    fn remove_leftovers(&self) {
        for f in [PARTIAL, TIMINGS_PARTIAL, DIGESTS_PARTIAL, SERIES_PARTIAL] {
            let _ = std::fs::remove_file(self.dir.join(f));
        }
        for f in [EPISODES, TIMINGS, DIGESTS, SERIES] {
            sort::remove_runs(&self.dir.join(f));
        }
    }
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

#[cfg(test)]
pub(crate) mod tests;

#[cfg(test)]
mod fuzz_tests;

#[cfg(test)]
mod series_tests;
