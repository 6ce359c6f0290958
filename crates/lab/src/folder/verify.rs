//! The checks of a finished folder: every row of `episodes.csv` against its digest
//! (`audit_finished`, `check_finished`) and `--verify`'s sample of rows run again and compared
//! byte for byte.

use super::resume::{check_row, read_digests};
use super::*;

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

impl<G: SweepGrid> Folder<G> {
    /// The header of `digests.csv`: the key columns, then `digest`.
    pub(super) fn digest_columns(&self) -> Vec<String> {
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
        let expected = self.shard_cells()?;
        let recorded = if digests {
            let dp = self.dir.join(DIGESTS);
            let text = forage_core::files::read_text(&dp, forage_core::files::TABLE_CAP)
                .map_err(|e| LabError::read(&dp, e))?;
            Some(read_digests(&text, &self.digest_columns()))
        } else {
            None
        };
        let key_len = self.spec.key_len();
        let mut done = expected.none();
        let mut problems = Problems::new();
        for (i, r) in table.rows.iter().enumerate() {
            let line = i as u64 + 2;
            let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
            let shown = key.join(",");
            match check_row(&self.spec, r, header.len(), &expected, &done) {
                Ok(i) => {
                    done.insert(i);
                }
                Err(why) => {
                    problems.push((line, shown, why));
                    continue;
                }
            }
            if let Some(recorded) = &recorded {
                match recorded.get(&key_bytes(key.iter().map(String::as_bytes))) {
                    Some(d) if *d == row_digest(r.iter()) => {}
                    Some(_) => problems.push((line, shown, "differs from its digest")),
                    None => problems.push((line, shown, "has no digest in digests.csv")),
                }
            }
        }
        if let Some(missing) = expected.indices().find(|&i| !done.has(i)) {
            problems.push((
                table.rows.len() as u64 + 2,
                expected.grid().key(missing).fields().join(","),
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
        run_streaming(work, jobs, None, |k, r| {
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
}
