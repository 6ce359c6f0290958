//! A resume: what a folder still has to run. The rows of `episodes.partial.csv` read back
//! and checked (a cell of this grid and shard, its paired seed, every measure in its type and
//! range, its digest), the rows that fail dropped and their episodes run again; a folder of the
//! previous journal version upgraded; the values a resume is given checked against the journal.

use super::*;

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
    if r.get(0) != Some(cfg.scenario.name.as_str()) {
        return Err("another scenario's row");
    }
    if r.get(1 + key_len) != Some(cfg.seed.to_string().as_str()) {
        return Err("a seed other than the cell's paired seed");
    }
    let measures: Vec<&str> = r.iter().skip(2 + key_len).collect();
    grid.check_measures(cfg.steps.unwrap_or(cfg.scenario.steps), &measures)?;
    Ok(i)
}

pub(super) fn read_or_empty(p: &Path) -> Result<String, LabError> {
    forage_core::files::read_text_if_there(p, forage_core::files::TABLE_CAP)
        .map(Option::unwrap_or_default)
        .map_err(|e| LabError::read(p, e))
}

/// The digests of a `digests(.partial).csv` text whose header is `header`: key ([`key_bytes`])
/// -> digest (torn, foreign or repeated rows left out: a row without its digest is not
/// trusted).
pub(super) fn read_digests(text: &str, header: &[String]) -> BTreeMap<Vec<u8>, String> {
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
            let key = key_bytes(r.iter().take(header.len() - 1).map(str::as_bytes));
            let d = r.get(header.len() - 1).unwrap_or_default().to_string();
            out.entry(key).or_insert(d);
        }
    }
    out
}

impl<G: SweepGrid> Folder<G> {
    /// Upgrades a version-1 folder (held): its rows, checked, get their digests
    /// (`digests.csv` of a finished folder, `digests.partial.csv` of another), and only then
    /// the journal becomes version 2 with the grid's hash. A kill at any moment leaves a folder
    /// that upgrades again.
    pub(super) fn upgrade(&mut self) -> Result<(), LabError> {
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
        let mut done = expected.none();
        // The line of each row kept, for a grid whose rows bring a time series.
        let series = self.spec.series_columns().is_some();
        let mut lines: BTreeMap<usize, u64> = BTreeMap::new();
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
                check_row(&self.spec, &record, header.len(), &expected, &done).and_then(|i| {
                    let key = key_bytes(record.iter().skip(1).take(key_len).map(str::as_bytes));
                    let d = row_digest(record.iter());
                    match digests.get(&key) {
                        Some(x) if *x == d => Ok((i, d)),
                        None if legacy => Ok((i, d)),
                        Some(_) => Err("differs from its digest"),
                        None => Err("has no digest"),
                    }
                });
            match checked {
                Ok((i, d)) => {
                    let mut drow: Vec<&str> = record.iter().skip(1).take(key_len).collect();
                    drow.push(&d);
                    dgood.rows.push(csv::StringRecord::from(drow));
                    if series {
                        lines.insert(i, line);
                    }
                    done.insert(i);
                    good.rows.push(record.clone());
                }
                Err(reason) => dropped.push((line, reason)),
            }
        }
        if let Some(sheader) = self.spec.series_columns() {
            // A row is kept with its whole time series only: the series rows of the cells kept,
            // and a kept row whose series is short, long or missing dropped (it runs again).
            let spartial = self.dir.join(SERIES_PARTIAL);
            let stext = read_or_empty(&spartial)?;
            let sclean = table::complete(&stext);
            let mut by_cell: BTreeMap<usize, Vec<csv::StringRecord>> = BTreeMap::new();
            if first_record(sclean) == sheader {
                let mut rdr = csv::ReaderBuilder::new()
                    .has_headers(true)
                    .flexible(true)
                    .from_reader(sclean.as_bytes());
                for r in rdr.records().flatten() {
                    let key: Vec<&[u8]> = r.iter().take(key_len).map(str::as_bytes).collect();
                    if r.len() == sheader.len()
                        && let Some(i) = expected.index_of(&key).filter(|&i| done.has(i))
                    {
                        by_cell.entry(i).or_default().push(r);
                    }
                }
            }
            let mut incomplete = expected.none();
            for (&i, &line) in &lines {
                let (_, cfg) = expected.grid().get(i);
                let steps = cfg.steps.unwrap_or(cfg.scenario.steps);
                let have = by_cell.get(&i).map_or(0, Vec::len) as u64;
                if have != self.spec.series_rows(steps) {
                    incomplete.insert(i);
                    dropped.push((line, "its time series is incomplete"));
                }
            }
            if !incomplete.is_empty() {
                let cell_of = |r: &csv::StringRecord, skip: usize| -> Option<usize> {
                    let key: Vec<&[u8]> = r
                        .iter()
                        .skip(skip)
                        .take(key_len)
                        .map(str::as_bytes)
                        .collect();
                    expected.index_of(&key)
                };
                good.rows
                    .retain(|r| !cell_of(r, 1).is_some_and(|i| incomplete.has(i)));
                dgood
                    .rows
                    .retain(|r| !cell_of(r, 0).is_some_and(|i| incomplete.has(i)));
                for i in lines.keys() {
                    if incomplete.has(*i) {
                        done.remove(*i);
                    }
                }
                dropped.sort_by_key(|(line, _)| *line);
            }
            let mut sgood = Table::new(&sheader);
            for (i, rows) in by_cell {
                if done.has(i) {
                    sgood.rows.extend(rows);
                }
            }
            write_atomic(&spartial, &sgood.to_csv(&spartial)?)?;
        }
        // Timings: the rows of the cells kept, once each; the rest is dropped without a word
        // (timings are not results).
        let tpartial = self.dir.join(TIMINGS_PARTIAL);
        let theader = self.spec.timing_columns();
        let ttext = read_or_empty(&tpartial)?;
        let tclean = table::complete(&ttext);
        let mut tgood = Table::new(&theader);
        if first_record(tclean) == theader {
            let mut seen = expected.none();
            let mut rdr = csv::ReaderBuilder::new()
                .has_headers(true)
                .flexible(true)
                .from_reader(tclean.as_bytes());
            for r in rdr.records().flatten() {
                let key: Vec<&[u8]> = r.iter().take(key_len).map(str::as_bytes).collect();
                if r.len() == theader.len()
                    && let Some(i) = expected.index_of(&key)
                    && done.has(i)
                    && seen.insert(i)
                {
                    tgood.rows.push(r);
                }
            }
        }
        write_atomic(&dpartial, &dgood.to_csv(&dpartial)?)?;
        write_atomic(&partial, &good.to_csv(&partial)?)?;
        write_atomic(&tpartial, &tgood.to_csv(&tpartial)?)?;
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
