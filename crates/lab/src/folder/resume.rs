//! A resume: what a folder still has to run. The rows of `episodes.partial.csv` read back
//! and checked (a cell of this grid and shard, its paired seed, every measure in its type and
//! range, its digest), the rows that fail dropped and their episodes run again; a folder of the
//! previous journal version upgraded; the values a resume is given checked against the journal.

use super::*;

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
pub(super) fn check_row<G: SweepGrid>(
    grid: &G,
    r: &csv::StringRecord,
    fields: usize,
    expected: &Cells,
    done: &BTreeSet<Vec<u8>>,
) -> Result<Vec<u8>, &'static str> {
    if r.len() != fields {
        return Err("a field is missing or extra");
    }
    let key_len = grid.key_len();
    let key = key_bytes(r.iter().skip(1).take(key_len).map(str::as_bytes));
    let Some((scenario, seed, steps)) = expected.get(&key) else {
        return Err("not a cell of this sweep and shard");
    };
    if done.contains(&key) {
        return Err("a second row for one cell");
    }
    if r.get(0) != Some(&**scenario) {
        return Err("another scenario's row");
    }
    if r.get(1 + key_len) != Some(seed.to_string().as_str()) {
        return Err("a seed other than the cell's paired seed");
    }
    let measures: Vec<&str> = r.iter().skip(2 + key_len).collect();
    grid.check_measures(*steps, &measures)?;
    Ok(key)
}

/// The cells a folder's rows must be: key ([`key_bytes`]) -> (scenario, paired seed, steps),
/// compact (one scenario name shared by the cells).
pub(super) type Cells = BTreeMap<Vec<u8>, (Arc<str>, u64, u64)>;

pub(super) fn cells_of(episodes: &[(SweepKey, EpisodeConfig)]) -> Cells {
    let mut name: Option<Arc<str>> = None;
    episodes
        .iter()
        .map(|(k, c)| {
            let steps = c.steps.unwrap_or(c.scenario.steps);
            let scenario = match &name {
                Some(n) if **n == *c.scenario.name => Arc::clone(n),
                _ => Arc::clone(name.insert(Arc::from(c.scenario.name.as_str()))),
            };
            (sweep_key_bytes(k), (scenario, c.seed, steps))
        })
        .collect()
}

/// A sweep key as [`key_bytes`].
pub(super) fn sweep_key_bytes(k: &SweepKey) -> Vec<u8> {
    key_bytes(k.fields().iter().map(String::as_bytes))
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
    pub(super) fn pending_rows(&self, legacy: bool) -> Result<Pending, LabError> {
        if self.lock.is_none() {
            return Err(LabError::folder(
                &self.dir,
                "was opened to be read, not run",
            ));
        }
        let mut episodes = self.shard_episodes()?;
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
        // The cells the rows must be, listed only when there are rows (not for a new sweep).
        let rows_there = clean.find('\n').is_some_and(|end| clean.len() > end + 1);
        let expected = if rows_there {
            cells_of(&episodes)
        } else {
            Cells::new()
        };
        let mut good = Table::new(&header);
        let mut dropped = Vec::new();
        let mut done: BTreeSet<Vec<u8>> = BTreeSet::new();
        let mut lines: BTreeMap<Vec<u8>, u64> = BTreeMap::new();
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
                    let mut drow: Vec<&str> = record.iter().skip(1).take(key_len).collect();
                    drow.push(&d);
                    dgood.rows.push(csv::StringRecord::from(drow));
                    lines.insert(key.clone(), line);
                    done.insert(key);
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
            let mut by_key: BTreeMap<Vec<u8>, Vec<csv::StringRecord>> = BTreeMap::new();
            if first_record(sclean) == sheader {
                let mut rdr = csv::ReaderBuilder::new()
                    .has_headers(true)
                    .flexible(true)
                    .from_reader(sclean.as_bytes());
                for r in rdr.records().flatten() {
                    let key = key_bytes(r.iter().take(key_len).map(str::as_bytes));
                    if r.len() == sheader.len() && done.contains(&key) {
                        by_key.entry(key).or_default().push(r);
                    }
                }
            }
            let mut incomplete = BTreeSet::new();
            for key in &done {
                let steps = expected.get(key).map_or(0, |(_, _, steps)| *steps);
                let have = by_key.get(key).map_or(0, Vec::len) as u64;
                if have != self.spec.series_rows(steps) {
                    incomplete.insert(key.clone());
                    dropped.push((lines[key], "its time series is incomplete"));
                }
            }
            if !incomplete.is_empty() {
                let key_of = |r: &csv::StringRecord, skip: usize| -> Vec<u8> {
                    key_bytes(r.iter().skip(skip).take(key_len).map(str::as_bytes))
                };
                good.rows.retain(|r| !incomplete.contains(&key_of(r, 1)));
                dgood.rows.retain(|r| !incomplete.contains(&key_of(r, 0)));
                done.retain(|k| !incomplete.contains(k));
                dropped.sort_by_key(|(line, _)| *line);
            }
            let mut sgood = Table::new(&sheader);
            for (key, rows) in by_key {
                if done.contains(&key) {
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
            let mut seen = BTreeSet::new();
            let mut rdr = csv::ReaderBuilder::new()
                .has_headers(true)
                .flexible(true)
                .from_reader(tclean.as_bytes());
            for r in rdr.records().flatten() {
                let key = key_bytes(r.iter().take(key_len).map(str::as_bytes));
                if r.len() == theader.len() && done.contains(&key) && seen.insert(key) {
                    tgood.rows.push(r);
                }
            }
        }
        write_atomic(&dpartial, &dgood.to_csv(&dpartial)?)?;
        write_atomic(&partial, &good.to_csv(&partial)?)?;
        write_atomic(&tpartial, &tgood.to_csv(&tpartial)?)?;
        episodes.retain(|(k, _)| !done.contains(&sweep_key_bytes(k)));
        Ok(Pending {
            episodes,
            done: done.len(),
            dropped,
        })
    }
}
