//! A resume: what a folder still has to run. The rows of `episodes.partial.csv` read back
//! and checked (a cell of this grid and shard, its paired seed, every measure in its type and
//! range, its digest), the rows that fail dropped and their episodes run again; a folder of the
//! previous journal version upgraded; the values a resume is given checked against the journal.

use super::sort::Rows;
use super::*;
use crate::io::output::write_atomic_with;

/// What a resume finds in a folder: the episodes still to run, how many are done, and the
/// rows of `episodes.partial.csv` that failed their checks (line, reason).
pub struct Pending<'g> {
    /// The episodes to run.
    pub episodes: Episodes<'g>,
    /// Episodes already on disk and kept.
    pub done: usize,
    /// Rows dropped: (line, reason).
    pub dropped: Vec<(u64, &'static str)>,
}

/// The checks of one `episodes.partial.csv` row (see [`Folder::pending`]) against the cells
/// `expected` and those already `done`: its grid index, or why it is dropped.
pub(super) fn check_row<G: SweepGrid>(
    grid: &G,
    r: &csv::StringRecord,
    fields: usize,
    expected: &ShardCells<'_>,
    done: &Bits,
) -> Result<usize, &'static str> {
    if r.len() != fields {
        return Err("a field is missing or extra");
    }
    let key_len = grid.key_len();
    let key: Vec<&[u8]> = r.iter().skip(1).take(key_len).map(str::as_bytes).collect();
    let Some(i) = expected.index_of(&key) else {
        return Err("not a cell of this sweep and shard");
    };
    if done.has(i) {
        return Err("a second row for one cell");
    }
    let (_, cfg) = expected.grid().get(i);
    check_cell_row(grid, r.iter(), &cfg)?;
    Ok(i)
}

/// The checks of a row of cell `cfg` past its key (already matched): its scenario, its
/// paired seed, and its measures in their types and ranges. A resume drops a row that fails
/// them; a row an executor hands back that fails them is refused.
pub(super) fn check_cell_row<'r, G: SweepGrid>(
    grid: &G,
    mut fields: impl Iterator<Item = &'r str>,
    cfg: &EpisodeConfig,
) -> Result<(), &'static str> {
    let key_len = grid.key_len();
    if fields.next() != Some(cfg.scenario.name.as_str()) {
        return Err("another scenario's row");
    }
    if fields.nth(key_len) != Some(cfg.seed.to_string().as_str()) {
        return Err("a seed other than the cell's paired seed");
    }
    let measures: Vec<&str> = fields.collect();
    grid.check_measures(cfg.steps.unwrap_or(cfg.scenario.steps), &measures)
}

/// The value of a digest written as [`row_digest`] writes it (`fnv1a64:` and 16 lowercase
/// hexadecimal digits), `None` for any other text.
pub(super) fn hash_value(h: &str) -> Option<u64> {
    let x = h.strip_prefix("fnv1a64:")?;
    let canonical = x.len() == 16 && x.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'));
    canonical.then(|| u64::from_str_radix(x, 16).ok()).flatten()
}

/// The digests of a `digests(.partial).csv` by cell of a shard (torn, foreign, repeated or
/// not text rows left out: a row without its digest is not trusted), held as a value and two
/// bits per cell.
pub(super) struct CellDigests {
    /// By the cell's rank in its shard: its digest's value (0 where it has none).
    value: Vec<u64>,
    /// The cells with a digest row.
    seen: Bits,
    /// Those whose digest is not written as a digest (it matches no row).
    bad: Bits,
}

impl CellDigests {
    /// Reads `path` (nothing when its header is not `header`, or when it is missing and not
    /// `required`).
    pub(super) fn read(
        path: &Path,
        header: &[String],
        cells: &ShardCells<'_>,
        key_len: usize,
        required: bool,
    ) -> Result<CellDigests, LabError> {
        let mut out = CellDigests {
            value: vec![0; cells.len()],
            seen: cells.none(),
            bad: cells.none(),
        };
        let opened = open_partial(path)?;
        if required && opened.is_none() {
            // The refusal of a missing file, named as any read names it.
            Rows::open(path)?;
        }
        let Some((mut rows, found)) = opened else {
            return Ok(out);
        };
        if found != header || header.len() != key_len + 1 {
            return Ok(out);
        }
        let mut bytes = Vec::new();
        while let Some(r) = rows.next_into(&mut bytes)? {
            bytes.clear();
            if r.len() != header.len() || !is_text(&r) {
                continue;
            }
            let key: Vec<&[u8]> = r.iter().take(key_len).collect();
            let Some(i) = cells.index_of(&key) else {
                continue;
            };
            if !out.seen.insert(i) {
                continue;
            }
            let text = std::str::from_utf8(&r[key_len]).ok();
            match text.and_then(hash_value) {
                Some(v) => out.value[cells.rank(i)] = v,
                None => {
                    out.bad.insert(i);
                }
            }
        }
        Ok(out)
    }

    /// Cell `i`'s digest: `None` without one, `Some(None)` for one that is not a digest.
    pub(super) fn get(&self, cells: &ShardCells<'_>, i: usize) -> Option<Option<u64>> {
        if !self.seen.has(i) {
            return None;
        }
        Some((!self.bad.has(i)).then(|| self.value[cells.rank(i)]))
    }
}

/// The partial file at `path` opened a row at a time, with its header (`None` when there is
/// no file; an empty header for an empty file or a torn header; one that is not UTF-8 read
/// lossily, so that it is no sweep's).
fn open_partial(path: &Path) -> Result<Option<(Rows, Vec<String>)>, LabError> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        _ => {}
    }
    let mut rows = Rows::open(path)?;
    let mut bytes = Vec::new();
    // A header that is not text is read lossily: it is no sweep's (not an unread one).
    let header = match rows.next_into(&mut bytes)? {
        Some(r) => r
            .iter()
            .map(|f| String::from_utf8_lossy(f).into_owned())
            .collect(),
        None => Vec::new(),
    };
    Ok(Some((rows, header)))
}

/// Writes `path` anew, atomically: `header`, then what `write` writes. An error of `write`
/// is the one returned, and `path` is left as it was.
pub(super) fn write_table_with(
    path: &Path,
    header: &[String],
    write: impl FnOnce(&mut csv::Writer<&mut dyn std::io::Write>) -> Result<(), LabError>,
) -> Result<(), LabError> {
    let mut failed = None;
    let written = write_atomic_with(path, |w| {
        let mut out = csv::Writer::from_writer(w);
        out.write_record(header)?;
        if let Err(e) = write(&mut out) {
            failed = Some(e);
            return Err(std::io::Error::other("stopped"));
        }
        out.flush()
    });
    match failed {
        Some(e) => Err(e),
        None => written,
    }
}

/// Whether every field of a row is text (UTF-8): a row that is not is left out of a partial
/// file, as the `csv` crate's text records leave it out.
fn is_text(r: &csv::ByteRecord) -> bool {
    r.iter().all(|f| std::str::from_utf8(f).is_ok())
}

/// Writes the partial file at `path` anew, atomically: `header`, then the rows of the file
/// there now that `keep` keeps, in file order (none when the file is missing or its header is
/// neither `header` nor, with `or_unread`, one that does not read as text; a torn last row is
/// left out).
fn rewrite_partial(
    path: &Path,
    header: &[String],
    or_unread: bool,
    mut keep: impl FnMut(&csv::ByteRecord) -> Result<bool, LabError>,
) -> Result<(), LabError> {
    let source =
        open_partial(path)?.filter(|(_, found)| found == header || (or_unread && found.is_empty()));
    write_table_with(path, header, |out| {
        let Some((mut rows, _)) = source else {
            return Ok(());
        };
        let mut bytes = Vec::new();
        while let Some(r) = rows.next_into(&mut bytes)? {
            bytes.clear();
            if keep(&r)? {
                out.write_byte_record(&r)
                    .map_err(|e| LabError::io(path, format!("cannot write: {e}")))?;
            }
        }
        Ok(())
    })
}

/// The cell of a time-series row (its key fields first) among `cells`, if it is whole.
fn series_cell(
    r: &csv::ByteRecord,
    header: &[String],
    cells: &ShardCells<'_>,
    key_len: usize,
) -> Option<usize> {
    let key: Vec<&[u8]> = r.iter().take(key_len).collect();
    (r.len() == header.len() && is_text(r))
        .then(|| cells.index_of(&key))
        .flatten()
}

impl<G: SweepGrid> Folder<G> {
    /// Upgrades a version-1 folder (held): its rows, checked, get their digests
    /// (`digests.csv` of a finished folder, `digests.partial.csv` of another), and only then
    /// the journal becomes version 2 with the grid's hash. A kill at any moment leaves a folder
    /// that upgrades again.
    pub(super) fn upgrade(&mut self) -> Result<(), LabError> {
        if self.is_finished() {
            let (_, problems) = self.audit_finished(false)?;
            if let Some((line, key, why)) = problems.first() {
                return Err(altered(&self.dir, *line, key, why));
            }
            // A version-1 folder (rare, and small: it predates large sweeps) is read whole.
            let table = Table::read(&self.dir.join(EPISODES))?;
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

    /// The grid's episodes that belong to this folder's shard, in grid order, listed.
    pub fn shard_episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        let cells = self.shard_cells()?;
        Ok(cells.indices().map(|i| cells.grid().get(i)).collect())
    }

    /// The grid's episodes that belong to this folder's shard, by index (none listed).
    pub fn shard_cells(&self) -> Result<ShardCells<'_>, LabError> {
        Ok(ShardCells::new(self.spec.cells()?, self.shard))
    }

    /// Checks and repairs the partial files, and returns the episodes still to run, how many
    /// were already done, and the rows dropped. Every row of `episodes.partial.csv` is parsed
    /// and checked against the grid: its key must be a pending cell of this grid and shard, its
    /// scenario and seed the cell's, its fields complete and its numbers finite, and it must be
    /// the first row of its cell. A row that fails is dropped (its episode runs again): a torn
    /// last row silently, any other with its line and reason. A partial file whose header is
    /// not this sweep's is an error and is left untouched.
    pub fn pending(&self) -> Result<Pending<'_>, LabError> {
        self.pending_rows(false)
    }

    /// [`Folder::pending`]; `legacy`: the rows of a version-1 folder, which have no digests,
    /// are kept on their checks alone and given their digests.
    ///
    /// The partial files are read a row at a time and written anew as they are read, so a
    /// resume holds a few bits and a digest per cell, not its rows: a grid with a time series
    /// reads `episodes.partial.csv` twice (which rows to keep, then the rows kept, less those
    /// whose series is incomplete).
    pub(super) fn pending_rows(&self, legacy: bool) -> Result<Pending<'_>, LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not run",
            ));
        }
        let expected = self.shard_cells()?;
        let key_len = self.spec.key_len();
        let dpartial = self.dir.join(DIGESTS_PARTIAL);
        let dheader = self.digest_columns();
        let digests = CellDigests::read(&dpartial, &dheader, &expected, key_len, false)?;
        let partial = self.dir.join(PARTIAL);
        let header = self.spec.episode_columns();
        if let Some((_, found)) = open_partial(&partial)?
            && !found.is_empty()
            && found != header
        {
            return Err(LabError::folder(
                &partial,
                "its header is not this sweep's; the file was left as it is",
            ));
        }
        // A row's checks: its cell and digest, or why it is dropped.
        let check = |record: &csv::ByteRecord, done: &Bits| -> Result<(usize, String), &str> {
            let record =
                csv::StringRecord::from_byte_record(record.clone()).map_err(|_| "not a CSV row")?;
            let i = check_row(&self.spec, &record, header.len(), &expected, done)?;
            let d = row_digest(record.iter());
            match digests.get(&expected, i) {
                Some(x) if x == hash_value(&d) => Ok((i, d)),
                None if legacy => Ok((i, d)),
                Some(_) => Err("differs from its digest"),
                None => Err("has no digest"),
            }
        };
        let line_of = |r: &csv::ByteRecord| r.position().map_or(0, csv::Position::line);
        // With a time series, a row is kept with its whole series only: the cells whose rows
        // pass their checks, then those of them whose series is short, long or missing.
        let mut incomplete = expected.none();
        if let Some(sheader) = self.spec.series_columns() {
            let mut passed = expected.none();
            if let Some((mut rows, _)) = open_partial(&partial)? {
                let mut bytes = Vec::new();
                while let Some(r) = rows.next_into(&mut bytes)? {
                    bytes.clear();
                    if let Ok((i, _)) = check(&r, &passed) {
                        passed.insert(i);
                    }
                }
            }
            let spartial = self.dir.join(SERIES_PARTIAL);
            // Each cell's series rows, by its rank in the shard.
            let mut counts = vec![0u64; expected.len()];
            if let Some((mut rows, found)) = open_partial(&spartial)?
                && found == sheader
            {
                let mut bytes = Vec::new();
                while let Some(r) = rows.next_into(&mut bytes)? {
                    bytes.clear();
                    if let Some(i) = series_cell(&r, &sheader, &expected, key_len)
                        && passed.has(i)
                    {
                        counts[expected.rank(i)] += 1;
                    }
                }
            }
            for i in expected.indices().filter(|&i| passed.has(i)) {
                let (_, cfg) = expected.grid().get(i);
                let steps = cfg.steps.unwrap_or(cfg.scenario.steps);
                if counts[expected.rank(i)] != self.spec.series_rows(steps) {
                    incomplete.insert(i);
                }
            }
            drop(counts);
            // The series rows of the cells kept, in file order.
            rewrite_partial(&spartial, &sheader, false, |r| {
                Ok(series_cell(r, &sheader, &expected, key_len)
                    .is_some_and(|i| passed.has(i) && !incomplete.has(i)))
            })?;
        }
        let mut dropped = Vec::new();
        let mut done = expected.none();
        // The rows kept, and their digests, written as they are read.
        write_table_with(&dpartial, &dheader, |dw| {
            rewrite_partial(&partial, &header, true, |r| match check(r, &done) {
                Ok((i, _)) if incomplete.has(i) => {
                    done.insert(i);
                    dropped.push((line_of(r), "its time series is incomplete"));
                    Ok(false)
                }
                Ok((i, d)) => {
                    done.insert(i);
                    let mut drow: Vec<&[u8]> = r.iter().skip(1).take(key_len).collect();
                    drow.push(d.as_bytes());
                    dw.write_record(drow)
                        .map_err(|e| LabError::io(&dpartial, format!("cannot write: {e}")))?;
                    Ok(true)
                }
                Err(reason) => {
                    dropped.push((line_of(r), reason));
                    Ok(false)
                }
            })
        })?;
        for i in expected.indices().filter(|&i| incomplete.has(i)) {
            done.remove(i);
        }
        // Timings: the rows of the cells kept, once each; the rest is dropped without a word
        // (timings are not results).
        let tpartial = self.dir.join(TIMINGS_PARTIAL);
        let theader = self.spec.timing_columns();
        let mut seen = expected.none();
        rewrite_partial(&tpartial, &theader, false, |r| {
            let key: Vec<&[u8]> = r.iter().take(key_len).collect();
            Ok(r.len() == theader.len()
                && is_text(r)
                && expected
                    .index_of(&key)
                    .is_some_and(|i| done.has(i) && seen.insert(i)))
        })?;
        let mut todo = expected.none();
        for i in expected.indices().filter(|&i| !done.has(i)) {
            todo.insert(i);
        }
        let done = done.len();
        Ok(Pending {
            episodes: Episodes::new(expected, todo),
            done,
            dropped,
        })
    }
}
