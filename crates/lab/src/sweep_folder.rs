//! The sweep folder: a sweep on disk, as `forage-cli sweep` and the Python binding write it.
//!
//! A folder holds `grid.json` (what the sweep is), `scenario.toml`, `command.txt`,
//! `provenance.txt` and, for a shard, `shard.txt`; while it runs, `episodes.partial.csv` and
//! `timings.partial.csv` (each finished episode appended and flushed); once finished, the
//! sorted `episodes.csv` and `timings.csv` and the Borda files (`borda_files`).
//!
//! **Invariant:** every finished episode is on disk before the next result is written, and
//! `episodes.csv` depends on the seeds alone: a resume, a shard merge or another thread count
//! gives the same bytes.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use forage_core::{EpisodeConfig, EpisodeResult};

use crate::borda_files::rank_and_write;
use crate::error::LabError;
use crate::output::write_atomic;
use crate::plugins::Plugins;
use crate::sweep::{GridSpec, SweepKey, episode_record, row_key, run_streaming, timing_record};
use crate::table::{self, Table};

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

/// One finished episode as the folder records it: its `episodes.csv` and `timings.csv` rows
/// (pre-formatted fields). What another process sends back for one cell of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FinishedRow {
    /// The `episodes.csv` row.
    pub episode: Vec<String>,
    /// The `timings.csv` row.
    pub timing: Vec<String>,
}

impl FinishedRow {
    /// The rows of the finished episode `k`.
    pub fn of(k: &SweepKey, r: &EpisodeResult) -> FinishedRow {
        FinishedRow {
            episode: episode_record(k, r),
            timing: timing_record(k, r),
        }
    }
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
}

/// A sweep folder (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct SweepFolder {
    dir: PathBuf,
    spec: GridSpec,
    shard: Option<Shard>,
}

const GRID: &str = "grid.json";
const SHARD: &str = "shard.txt";
const EPISODES: &str = "episodes.csv";
const PARTIAL: &str = "episodes.partial.csv";
const TIMINGS: &str = "timings.csv";
const TIMINGS_PARTIAL: &str = "timings.partial.csv";

impl SweepFolder {
    /// Creates the folder of a new sweep and writes what defines it (`grid.json`,
    /// `scenario.toml`, `command.txt`, `provenance.txt`, `shard.txt` for a shard). Refuses a
    /// folder that already holds a sweep. The grid is checked (every episode built) first.
    pub fn create(
        dir: &Path,
        spec: GridSpec,
        shard: Option<Shard>,
        command: &str,
        provenance: &str,
    ) -> Result<SweepFolder, LabError> {
        if dir.join(GRID).exists() {
            return Err(LabError::folder(
                dir,
                format!(
                    "already holds a sweep; continue it with --resume {}",
                    dir.display()
                ),
            ));
        }
        let first: Vec<String> = spec.grid.iter().map(|(_, v)| v[0].clone()).collect();
        let scenario = spec.scenario_for(&first)?;
        spec.validate_cells()?;
        std::fs::create_dir_all(dir)
            .map_err(|e| LabError::io(dir, format!("cannot create the output folder: {e}")))?;
        let json = serde_json::to_string_pretty(&spec).map_err(|e| LabError::io(dir, e))?;
        write_atomic(&dir.join(GRID), json.as_bytes())?;
        write_atomic(&dir.join("scenario.toml"), scenario.to_toml().as_bytes())?;
        write_atomic(&dir.join("command.txt"), format!("{command}\n").as_bytes())?;
        write_atomic(&dir.join("provenance.txt"), provenance.as_bytes())?;
        if let Some((k, n)) = shard {
            write_atomic(&dir.join(SHARD), format!("{k}/{n}\n").as_bytes())?;
        }
        Ok(SweepFolder {
            dir: dir.to_path_buf(),
            spec,
            shard,
        })
    }

    /// Opens the sweep saved in `dir`. The shard is `shard` when given, else the one recorded
    /// in `shard.txt`, else none.
    pub fn open(dir: &Path, shard: Option<Shard>) -> Result<SweepFolder, LabError> {
        let spec = read_grid(dir, "is this a sweep folder?")?;
        let shard_file = dir.join(SHARD);
        let shard = match shard {
            Some(s) => Some(s),
            None if shard_file.exists() => {
                let text = std::fs::read_to_string(&shard_file)
                    .map_err(|e| LabError::io(&shard_file, e))?;
                Some(parse_shard(text.trim()).map_err(|m| LabError::folder(&shard_file, m))?)
            }
            None => None,
        };
        Ok(SweepFolder {
            dir: dir.to_path_buf(),
            spec,
            shard,
        })
    }

    /// The same folder with `plugins` to resolve its strategy and topology names (a folder
    /// opened from disk knows only forage's own; a plugin sweep is resumed with its plugins).
    pub fn with_plugins(mut self, plugins: Plugins) -> SweepFolder {
        self.spec.plugins = plugins;
        self
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The grid.
    pub fn spec(&self) -> &GridSpec {
        &self.spec
    }

    /// The shard this folder runs, if any.
    pub fn shard(&self) -> Option<Shard> {
        self.shard
    }

    /// Whether `episodes.csv` is there (the sweep, or its shard, is finished).
    pub fn is_finished(&self) -> bool {
        self.dir.join(EPISODES).exists()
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

    /// Repairs the partial files (a torn last row is dropped; a missing file gets its header)
    /// and returns the episodes still to run and how many were already done. A partial file
    /// whose header is not this sweep's, or with a row the parser refuses (a wrong field
    /// count), is an error and is left untouched.
    pub fn pending(&self) -> Result<(Vec<(SweepKey, EpisodeConfig)>, usize), LabError> {
        let mut episodes = self.shard_episodes()?;
        let ngrid = self.spec.grid.len();
        let partial = self.dir.join(PARTIAL);
        let mut done = BTreeSet::new();
        for (p, header) in [
            (partial.clone(), self.spec.episode_columns()),
            (self.dir.join(TIMINGS_PARTIAL), self.spec.timing_columns()),
        ] {
            let text = if p.exists() {
                std::fs::read_to_string(&p)
                    .map_err(|e| LabError::io(&p, format!("cannot read: {e}")))?
            } else {
                String::new()
            };
            let clean = table::complete(&text);
            let found = first_record(clean);
            if p == partial && !found.is_empty() && found != header {
                return Err(LabError::folder(
                    &p,
                    "its header is not this sweep's; the file was left as it is",
                ));
            }
            let t = Table::parse(&p.display().to_string(), clean)?;
            if p == partial {
                done.extend(t.rows.iter().map(|r| row_key(r, ngrid)));
            }
            if t.header.is_empty() {
                write_atomic(&p, &Table::new(&header).to_csv(&p)?)?;
            } else {
                write_atomic(&p, clean.as_bytes())?;
            }
        }
        episodes.retain(|(k, _)| !done.contains(&k.fields()));
        Ok((episodes, done.len()))
    }

    /// Runs what is missing on `jobs` threads (0 = all cores), appending and flushing each
    /// finished episode, then sorts the partial files into `episodes.csv` and `timings.csv`.
    /// Does nothing when the folder is finished. Returns the number of episodes run.
    pub fn run<P>(&self, jobs: usize, progress: P) -> Result<usize, LabError>
    where
        P: Fn(Progress) + Sync,
    {
        self.run_with(
            |episodes, done| run_streaming(episodes, jobs, |k, r| done(k, FinishedRow::of(k, r))),
            progress,
        )
    }

    /// Runs what is missing through `exec`, then finalises as [`SweepFolder::run`] does.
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
        if self.is_finished() {
            return Ok(0);
        }
        let (episodes, done) = self.pending()?;
        let total = episodes.len();
        if done > 0 {
            progress(Progress::Resuming { done, total });
        }
        let partial = self.dir.join(PARTIAL);
        let timings_partial = self.dir.join(TIMINGS_PARTIAL);
        let open = |p: &Path| {
            std::fs::OpenOptions::new()
                .append(true)
                .open(p)
                .map(csv::Writer::from_writer)
                .map_err(|e| LabError::io(p, format!("cannot open: {e}")))
        };
        let ngrid = self.spec.grid.len();
        let waiting: BTreeSet<Vec<String>> = episodes.iter().map(|(k, _)| k.fields()).collect();
        let files = Mutex::new((open(&partial)?, open(&timings_partial)?, waiting));
        let write_error: Mutex<Option<String>> = Mutex::new(None);
        let fail = |m: String| {
            if let Ok(mut w) = write_error.lock()
                && w.is_none()
            {
                *w = Some(m);
            }
        };
        exec(episodes, &|k: &SweepKey, row: FinishedRow| {
            let Ok(mut g) = files.lock() else { return };
            let (ep, ti, waiting) = &mut *g;
            let key = k.fields();
            let row_key: Vec<String> = row
                .episode
                .iter()
                .skip(1)
                .take(5 + ngrid)
                .cloned()
                .collect();
            if row_key != key || !waiting.remove(&key) {
                fail(format!(
                    "a row for {} that is not a pending episode of this sweep",
                    key.join(",")
                ));
                return;
            }
            let mut append = || -> csv::Result<()> {
                ep.write_record(&row.episode)?;
                ep.flush()?;
                ti.write_record(&row.timing)?;
                Ok(ti.flush()?)
            };
            if let Err(e) = append() {
                fail(format!("writing failed: {e}"));
            }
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

    /// Sorts the partial files into `episodes.csv` and `timings.csv` (removing them).
    pub fn finalise(&self) -> Result<(), LabError> {
        let key_fields = 5 + self.spec.grid.len();
        finalise(
            &self.dir.join(PARTIAL),
            &self.dir.join(EPISODES),
            key_fields,
        )?;
        finalise(
            &self.dir.join(TIMINGS_PARTIAL),
            &self.dir.join(TIMINGS),
            key_fields,
        )
    }

    /// Ranks the finished sweep and writes the Borda files; returns the Markdown.
    pub fn rank(&self, bootstrap: usize, points: Option<&[f64]>) -> Result<String, LabError> {
        rank_and_write(&self.dir, &self.spec, bootstrap, points)
    }
}

/// What made a sweep: forage's version, the git commit it was built from (or "unknown"),
/// a hash of the Cargo.lock it was built from, the rapier2d version and the platform.
pub fn provenance() -> String {
    let lock = include_str!("../../../Cargo.lock");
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

fn read_grid(dir: &Path, hint: &str) -> Result<GridSpec, LabError> {
    let p = dir.join(GRID);
    let text = std::fs::read_to_string(&p)
        .map_err(|_| LabError::folder(&p, format!("cannot read ({hint})")))?;
    serde_json::from_str(&text).map_err(|_| LabError::folder(&p, "not a forage grid.json"))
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

/// Sorts the rows of the CSV file `from` by their first `key_fields` configuration fields
/// (numbers as numbers; the scenario column is skipped) into `to`, atomically; removes `from`.
fn finalise(from: &Path, to: &Path, key_fields: usize) -> Result<(), LabError> {
    write_sorted(Table::read(from)?, to, key_fields)?;
    std::fs::remove_file(from).ok();
    Ok(())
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
/// it; returns the Borda Markdown. Every shard must be of the same grid and finished, and
/// together they must hold every episode of the grid.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    crate::limits::check_bootstrap(bootstrap)?;
    crate::limits::check_points(points)?;
    let mut spec: Option<GridSpec> = None;
    let (mut episodes, mut timings) = (Table::default(), Table::default());
    for d in dirs {
        let s = read_grid(d, "is this a sweep folder?")?;
        if let Some(first) = &spec
            && *first != s
        {
            return Err(LabError::folder(
                &d.join(GRID),
                format!(
                    "a shard of another sweep (its grid differs from {})",
                    dirs[0].display()
                ),
            ));
        }
        spec = Some(s);
        for (file, all) in [(EPISODES, &mut episodes), (TIMINGS, &mut timings)] {
            let p = d.join(file);
            let text = std::fs::read_to_string(&p).map_err(|_| {
                LabError::folder(&p, "missing: finish that shard first (sweep --resume)")
            })?;
            let t = Table::parse(&p.display().to_string(), &text)?;
            all.header = t.header;
            all.rows.extend(t.rows);
        }
    }
    let spec = spec.ok_or_else(|| LabError::folder(out, "merge: no folders given"))?;
    let expected = spec.episodes()?.len();
    let ngrid = spec.grid.len();
    let keys: BTreeSet<Vec<String>> = episodes.rows.iter().map(|r| row_key(r, ngrid)).collect();
    if keys.len() != expected {
        return Err(LabError::folder(
            out,
            format!(
                "merge: the shards hold {} of the grid's {expected} episodes; a shard is missing",
                keys.len()
            ),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| LabError::io(out, format!("cannot create: {e}")))?;
    write_sorted(episodes, &out.join(EPISODES), 5 + ngrid)?;
    write_sorted(timings, &out.join(TIMINGS), 5 + ngrid)?;
    let json = serde_json::to_string_pretty(&spec).map_err(|e| LabError::io(out, e))?;
    write_atomic(&out.join(GRID), json.as_bytes())?;
    for f in ["scenario.toml", "provenance.txt"] {
        if let Ok(t) = std::fs::read(dirs[0].join(f)) {
            write_atomic(&out.join(f), &t)?;
        }
    }
    rank_and_write(out, &spec, bootstrap, points)
}

#[cfg(test)]
mod tests;
