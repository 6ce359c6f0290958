//! The checks of a finished folder: every row of `episodes.csv` against its digest
//! (`audit_finished`, `check_finished`) and `--verify`'s sample of rows run again and compared
//! byte for byte.

use std::collections::BinaryHeap;

use super::resume::{CellDigests, check_row, hash_value};
use super::sort::Rows;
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
        // A cell without its row is a problem of the file, not of a row.
        let bad_rows = self.problems.iter().filter(|p| p.2 != NO_ROW).count();
        let good = self.rows - bad_rows.min(self.rows);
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
    /// digest in `digests.csv`. Returns how many rows it has and what failed, in file order.
    /// The file is read a row at a time (a bit and a digest per cell are held, not its rows).
    pub fn audit_finished(&self, digests: bool) -> Result<(usize, Problems), LabError> {
        let p = self.dir.join(EPISODES);
        let header = self.spec.episode_columns();
        check_utf8(&p)?;
        let mut rows = TextRows::open(&p, &header)?;
        let expected = self.shard_cells()?;
        let key_len = self.spec.key_len();
        let recorded = if digests {
            let dp = self.dir.join(DIGESTS);
            Some(CellDigests::read(
                &dp,
                &self.digest_columns(),
                &expected,
                key_len,
                true,
            )?)
        } else {
            None
        };
        let mut done = expected.none();
        let mut problems = Problems::new();
        let mut n = 0usize;
        while let Some(r) = rows.next()? {
            let line = line_of(&r, n as u64);
            n += 1;
            let shown = || r.iter().skip(1).take(key_len).collect::<Vec<_>>().join(",");
            let i = match check_row(&self.spec, &r, header.len(), &expected, &done) {
                Ok(i) => i,
                Err(why) => {
                    problems.push((line, shown(), why));
                    continue;
                }
            };
            done.insert(i);
            if let Some(recorded) = &recorded {
                match recorded.get(&expected, i) {
                    Some(d) if d == hash_value(&row_digest(r.iter())) => {}
                    Some(_) => problems.push((line, shown(), "differs from its digest")),
                    None => problems.push((line, shown(), "has no digest in digests.csv")),
                }
            }
        }
        if let Some(missing) = expected.indices().find(|&i| !done.has(i)) {
            problems.push((
                n as u64 + 2,
                expected.grid().key(missing).fields().join(","),
                NO_ROW,
            ));
        }
        Ok((n, problems))
    }

    /// [`Folder::audit_finished`], refused at the first problem, naming its line; the
    /// number of rows.
    pub fn check_finished(&self) -> Result<usize, LabError> {
        let (rows, problems) = self.audit_finished(true)?;
        match problems.first() {
            Some((line, key, why)) => Err(altered(&self.dir, *line, key, why)),
            None => Ok(rows),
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
        let (n, problems) = self.audit_finished(true)?;
        let key_len = self.spec.key_len();
        let expected = self.shard_cells()?;
        let header = self.spec.episode_columns();
        // Candidates: rows that are cells (a row that is not cannot be re-run), read a row at a
        // time; of a sample, the `n` whose lines come first in an order seeded by the grid (so
        // the same folder re-runs the same rows), held as they are found.
        let seed = forage_core::rng::label_hash(self.journal.grid_hash.as_deref().unwrap_or(""));
        let keep = match sample {
            Sample::All => usize::MAX,
            Sample::Some(k) => k,
        };
        let mut chosen: BinaryHeap<Candidate> = BinaryHeap::new();
        // Checked to be UTF-8 by the audit just before.
        let mut rows = TextRows::open(&self.dir.join(EPISODES), &header)?;
        let mut at = 0u64;
        while let Some(r) = rows.next()? {
            let line = line_of(&r, at);
            at += 1;
            if r.len() != header.len() {
                // A problem of the audit's: not a row to re-run.
                continue;
            }
            let key: Vec<&[u8]> = r.iter().skip(1).take(key_len).map(str::as_bytes).collect();
            let Some(cell) = expected.index_of(&key) else {
                continue;
            };
            let order = if keep == usize::MAX {
                0
            } else {
                forage_core::rng::derive(seed, line)
            };
            chosen.push(Candidate {
                order,
                line,
                cell,
                fields: r.iter().map(str::to_string).collect(),
            });
            if chosen.len() > keep {
                chosen.pop();
            }
        }
        let mut candidates = chosen.into_vec();
        candidates.sort_by_key(|c| c.line);
        let key_of = |c: &Candidate| c.fields[1..=key_len].to_vec();
        let rows: RowMaker<'_> = self.spec.row_maker()?;
        let again: Mutex<BTreeMap<Vec<String>, Vec<String>>> = Mutex::new(BTreeMap::new());
        let work: Vec<(SweepKey, EpisodeConfig)> = candidates
            .iter()
            .map(|c| expected.grid().get(c.cell))
            .collect();
        run_streaming(work, jobs, None, |k, r| {
            if let Ok(mut g) = again.lock() {
                g.insert(k.fields(), rows(k, r).episode);
            }
        })?;
        let again = again.into_inner().unwrap_or_default();
        let mut differ = Vec::new();
        for c in &candidates {
            let (line, key, fields) = (c.line, key_of(c), &c.fields);
            let cols: Vec<String> = match again.get(&key) {
                Some(new) if new == fields => continue,
                Some(new) => header
                    .iter()
                    .zip(fields.iter().zip(new))
                    .filter(|(_, (a, b))| a != b)
                    .map(|(h, _)| h.clone())
                    .collect(),
                None => vec!["(no result)".into()],
            };
            differ.push((line, key.join(","), cols));
        }
        Ok(Verification {
            rows: n,
            problems,
            rerun: candidates.len(),
            differ,
        })
    }
}

/// The audit's problem of a cell of the grid that has no row.
const NO_ROW: &str = "a cell of the grid without its row";

/// The line of the file the row `r` (the `n`-th after the header) starts on.
fn line_of(r: &csv::StringRecord, n: u64) -> u64 {
    r.position().map_or(n + 2, csv::Position::line)
}

/// A row `--verify` may re-run: its place in the seeded order, its line, its cell and its
/// fields. Ordered by place then line, so a bounded heap keeps the first of the order.
#[derive(Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Candidate {
    order: u64,
    line: u64,
    cell: usize,
    fields: Vec<String>,
}

/// The rows of a finished file read one at a time as text, refused as [`Table::read`] refuses
/// the file whole where its bytes are not UTF-8 (named by the offset of the first); a row of
/// another field count than the header's is handed out (the audit names it, with every other
/// problem); a torn last row is left out.
struct TextRows {
    rows: Rows,
    path: PathBuf,
    /// Where the next row starts.
    at: u64,
    bytes: Vec<u8>,
}

impl TextRows {
    /// Opens `path`, refused unless its header is `header`. The caller checks the whole file
    /// to be UTF-8 first ([`check_utf8`]), as reading it whole checked it before any row was
    /// parsed; a row that is not is refused here too.
    fn open(path: &Path, header: &[String]) -> Result<TextRows, LabError> {
        let mut t = TextRows {
            rows: Rows::open(path)?,
            path: path.to_path_buf(),
            at: 0,
            bytes: Vec::new(),
        };
        let found = t.next()?.unwrap_or_default();
        if !found.iter().eq(header.iter().map(String::as_str)) {
            return Err(LabError::folder(
                path,
                "its header is not this sweep's; the folder was altered",
            ));
        }
        Ok(t)
    }

    /// The next row, or `None` at the end.
    fn next(&mut self) -> Result<Option<csv::StringRecord>, LabError> {
        self.bytes.clear();
        let Some(r) = self.rows.next_into(&mut self.bytes)? else {
            return Ok(None);
        };
        if let Err(e) = std::str::from_utf8(&self.bytes) {
            let at = self.at + e.valid_up_to() as u64;
            return Err(LabError::read(
                &self.path,
                forage_core::files::ReadError::Refused(format!("is not UTF-8 text (at byte {at})")),
            ));
        }
        self.at += self.bytes.len() as u64;
        // Its bytes are UTF-8, so are its fields.
        Ok(csv::StringRecord::from_byte_record(r).ok())
    }
}

/// Refuses the file at `path` unless it is UTF-8 text, naming the offset of the first byte that
/// is not (as [`forage_core::files::read_text`] names it), read in blocks.
pub(super) fn check_utf8(path: &Path) -> Result<(), LabError> {
    use std::io::Read;
    let (mut file, _) =
        forage_core::files::open_regular(path).map_err(|e| LabError::read(path, e))?;
    let refused = |at: u64| {
        LabError::read(
            path,
            forage_core::files::ReadError::Refused(format!("is not UTF-8 text (at byte {at})")),
        )
    };
    let mut block = vec![0u8; 1 << 16];
    // The bytes of a character cut by the block's end, carried to the next block.
    let mut carried = 0usize;
    let mut base = 0u64;
    loop {
        let n = file
            .read(&mut block[carried..])
            .map_err(|e| LabError::io(path, format!("cannot read: {e}")))?;
        let filled = carried + n;
        match std::str::from_utf8(&block[..filled]) {
            Ok(_) => carried = 0,
            Err(e) => match e.error_len() {
                Some(_) => return Err(refused(base + e.valid_up_to() as u64)),
                None if n == 0 => return Err(refused(base + e.valid_up_to() as u64)),
                None => {
                    let good = e.valid_up_to();
                    block.copy_within(good..filled, 0);
                    carried = filled - good;
                    base += good as u64;
                    continue;
                }
            },
        }
        if n == 0 {
            return Ok(());
        }
        base += filled as u64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block check refuses what reading the file whole refuses, with the same offset: a
    /// character cut by a block's end is whole, a bad byte past the first block and a
    /// character cut by the end of the file are not.
    #[test]
    fn a_file_is_utf8_checked_in_blocks_as_when_read_whole() {
        let d = crate::folder::tests::tmp("utf8-blocks");
        std::fs::create_dir_all(&d).expect("dir");
        let mut cut = vec![b'a'; (1 << 16) - 1];
        cut.extend("é and more".as_bytes());
        let mut bad = cut.clone();
        bad.extend([b'x', 0xff, b'y']);
        let mut torn = b"abc".to_vec();
        torn.push(0xc3);
        for (name, bytes) in [("cut", cut), ("bad", bad), ("torn", torn)] {
            let p = d.join(name);
            std::fs::write(&p, &bytes).expect("write");
            let whole = forage_core::files::read_text(&p, 1 << 20)
                .map(|_| ())
                .map_err(|e| LabError::read(&p, e).to_string());
            let blocks = check_utf8(&p).map_err(|e| e.to_string());
            assert_eq!(blocks, whole, "{name}");
            assert_eq!(blocks.is_ok(), name == "cut", "{name}");
        }
        std::fs::remove_dir_all(&d).ok();
    }
}
