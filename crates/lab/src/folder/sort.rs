//! The partial files of a folder read one row at a time ([`Rows`]) and sorted into the
//! finished ones ([`sort_file`]) in bounded memory: rows are sorted in runs of at most
//! [`RUN_BYTES`], the runs spilled beside the output and merged. The bytes are those of
//! sorting the whole table ([`write_sorted`]) whatever the file's size.

use std::collections::BinaryHeap;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Seek, SeekFrom, Write};

use super::*;

/// The text of a run: what a file's rows take in memory before a sorted run of them is
/// spilled to disk.
pub const RUN_BYTES: usize = 8 << 20;

/// The rows of a CSV file one at a time, each with its bytes in the file (ending in one `\n`,
/// whatever the file's line breaks); a torn last row (the file does not end with a line break:
/// an append was cut short) is left out, as [`table::complete`] leaves it out of a file's text.
pub(crate) struct Rows {
    rdr: csv::Reader<BufReader<File>>,
    raw: BufReader<File>,
    shown: String,
    /// Whether the file ends with a line break (its last row is whole).
    whole: bool,
    /// The row read ahead (a row is handed out once the next one is read, or the file is
    /// known to end whole).
    ahead: Option<(csv::ByteRecord, u64)>,
    /// Where the next row's bytes start.
    at: u64,
    /// The header's field count, to check each row against (`None`: rows of any count).
    fields: Option<usize>,
}

impl Rows {
    /// Opens `path`; its first row (the header) is the first [`next_into`](Rows::next_into)
    /// gives.
    pub(crate) fn open(path: &Path) -> Result<Rows, LabError> {
        // A regular file only (a pipe or a device is refused, never read), each time.
        let open = || {
            forage_core::files::open_regular(path)
                .map(|(f, _)| f)
                .map_err(|e| LabError::read(path, e))
        };
        let (mut tail, len) =
            forage_core::files::open_regular(path).map_err(|e| LabError::read(path, e))?;
        let mut last = [b'\n'];
        if len > 0 {
            tail.seek(SeekFrom::End(-1))
                .and_then(|_| tail.read_exact(&mut last))
                .map_err(|e| LabError::io(path, format!("cannot read: {e}")))?;
        }
        let rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(BufReader::new(open()?));
        let mut rows = Rows {
            rdr,
            raw: BufReader::new(open()?),
            shown: path.display().to_string(),
            whole: last[0] == b'\n',
            ahead: None,
            at: 0,
            fields: None,
        };
        rows.fill()?;
        Ok(rows)
    }

    /// From now on a row whose field count is not `n` is an error naming its line.
    pub(crate) fn check_fields(&mut self, n: usize) {
        self.fields = Some(n);
    }

    fn error(&self, message: String) -> LabError {
        LabError::Content {
            path: self.shown.clone(),
            message,
        }
    }

    /// Reads the next record into `ahead`.
    fn fill(&mut self) -> Result<(), LabError> {
        let mut r = csv::ByteRecord::new();
        let more = self
            .rdr
            .read_byte_record(&mut r)
            .map_err(|e| self.error(table::message(&e)))?;
        self.ahead = more.then(|| (r, self.rdr.position().byte()));
        Ok(())
    }

    /// The next whole row, its bytes appended to `bytes`; `None` at the end.
    pub(crate) fn next_into(
        &mut self,
        bytes: &mut Vec<u8>,
    ) -> Result<Option<csv::ByteRecord>, LabError> {
        let Some((r, end)) = self.ahead.take() else {
            return Ok(None);
        };
        self.fill()?;
        if self.ahead.is_none() && !self.whole {
            return Ok(None);
        }
        if let Some(want) = self.fields
            && r.len() != want
        {
            let line = r.position().map_or(0, csv::Position::line);
            return Err(self.error(format!(
                "line {line}: {} fields, the header has {want}",
                r.len()
            )));
        }
        let n = end - self.at;
        let start = bytes.len();
        (&mut self.raw)
            .take(n)
            .read_to_end(bytes)
            .map_err(|e| LabError::io(Path::new(&self.shown), format!("cannot read: {e}")))?;
        self.at = end;
        one_line_break(bytes, start);
        Ok(Some(r))
    }
}

/// Makes the row's bytes at `bytes[start..]` end in one `\n` and begin with its first field:
/// the reader's position after a row of a file with CRLF line breaks is after the `\r`, so the
/// `\n` and any blank lines before a row come with its bytes. No field starts or ends with a
/// line break but a quoted one, whose quote comes first or last.
fn one_line_break(bytes: &mut Vec<u8>, start: usize) {
    let is_break = |b: &u8| matches!(b, b'\r' | b'\n');
    let row = &bytes[start..];
    let lead = row.iter().take_while(|b| is_break(b)).count();
    let trail = row[lead..].iter().rev().take_while(|b| is_break(b)).count();
    if lead == 0 && trail == 1 && row.last() == Some(&b'\n') {
        return;
    }
    bytes.truncate(bytes.len() - trail);
    bytes.drain(start..start + lead);
    bytes.push(b'\n');
}

/// A sorted run spilled to disk: per row its key's and its bytes' lengths (4 bytes each,
/// little-endian), then the key and the bytes.
struct Run {
    file: BufReader<File>,
}

impl Run {
    /// Reads the next row into `key` and `row` (their old contents replaced); `false` at the
    /// end of the run.
    fn next(&mut self, key: &mut Vec<u8>, row: &mut Vec<u8>) -> std::io::Result<bool> {
        let mut len = [0u8; 8];
        match self.file.read_exact(&mut len) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(false),
            Err(e) => return Err(e),
        }
        let (k, b) = len.split_at(4);
        let k = u32::from_le_bytes(k.try_into().unwrap_or_default()) as usize;
        let b = u32::from_le_bytes(b.try_into().unwrap_or_default()) as usize;
        key.resize(k, 0);
        row.resize(b, 0);
        self.file.read_exact(key)?;
        self.file.read_exact(row)?;
        Ok(true)
    }
}

/// One run's rows in memory: their bytes end to end, their keys end to end, and per row the
/// spans of both (no allocation per row).
#[derive(Default)]
struct Chunk {
    bytes: Vec<u8>,
    keys: Vec<u8>,
    /// (key start, key end, row start, row end).
    rows: Vec<(usize, usize, usize, usize)>,
}

impl Chunk {
    fn key(&self, r: &(usize, usize, usize, usize)) -> &[u8] {
        &self.keys[r.0..r.1]
    }

    /// Sorted by key (stable), each key kept once (its first row).
    fn sort(&mut self) {
        let mut rows = std::mem::take(&mut self.rows);
        rows.sort_by(|a, b| self.key(a).cmp(self.key(b)));
        rows.dedup_by(|a, b| self.key(a) == self.key(b));
        self.rows = rows;
    }

    /// The rows' bytes in key order.
    fn sorted_rows(&self) -> impl Iterator<Item = &[u8]> + '_ {
        self.rows.iter().map(|r| &self.bytes[r.2..r.3])
    }

    fn spill(&mut self, path: &Path) -> std::io::Result<()> {
        self.sort();
        let mut w = BufWriter::new(File::create(path)?);
        let len = |n: usize| u32::try_from(n).unwrap_or(u32::MAX).to_le_bytes();
        for r in &self.rows {
            w.write_all(&len(r.1 - r.0))?;
            w.write_all(&len(r.3 - r.2))?;
            w.write_all(self.key(r))?;
            w.write_all(&self.bytes[r.2..r.3])?;
        }
        w.flush()?;
        self.bytes.clear();
        self.keys.clear();
        self.rows.clear();
        Ok(())
    }
}

/// The spilled runs of sorting into `to`: `<to>.run<i>.tmp`, beside it.
pub(super) fn run_path(to: &Path, i: usize) -> PathBuf {
    let mut name = to.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".run{i}.tmp"));
    to.with_file_name(name)
}

/// Removes the spilled runs a sort into `to` may have left (a kill mid-sort leaves them, as
/// many as it had spilled).
pub(super) fn remove_runs(to: &Path) {
    let (Some(dir), Some(name)) = (to.parent(), to.file_name()) else {
        return;
    };
    let prefix = format!("{}.run", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let digits = n.strip_prefix(&prefix).and_then(|r| r.strip_suffix(".tmp"));
        if digits.is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit())) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Sorts the CSV file `from` into `to` (atomically; gzip-compressed with `gz`) by its first
/// `key_fields` fields after any `scenario` column, duplicates of one key kept once (the
/// first): the bytes [`write_sorted`] writes of the same rows. Runs of at most `RUN_BYTES` of
/// rows are sorted in memory and, past the first, spilled beside `to` and merged, so the memory
/// does not grow with the file. A torn last row is dropped; a row whose field count is not the
/// header's is an error naming its line.
pub fn sort_file(from: &Path, to: &Path, key_fields: usize, gz: bool) -> Result<(), LabError> {
    sort_file_in_runs(from, to, key_fields, gz, RUN_BYTES)
}

/// [`sort_file`] with runs of at most `run_bytes` of rows.
pub(super) fn sort_file_in_runs(
    from: &Path,
    to: &Path,
    key_fields: usize,
    gz: bool,
    run_bytes: usize,
) -> Result<(), LabError> {
    let sorted = sort_in_runs(from, to, key_fields, gz, run_bytes);
    // The runs spilled go, whether the sort got through or not.
    remove_runs(to);
    sorted
}

/// [`sort_file_in_runs`], the runs it spills left for it to remove.
fn sort_in_runs(
    from: &Path,
    to: &Path,
    key_fields: usize,
    gz: bool,
    run_bytes: usize,
) -> Result<(), LabError> {
    let mut rows = Rows::open(from)?;
    let mut head = Vec::new();
    let mut skip = 0;
    if let Some(h) = rows.next_into(&mut head)? {
        rows.check_fields(h.len());
        skip = usize::from(h.get(0) == Some(b"scenario".as_slice()));
    }
    // Sized once: the file's rows, or a run of them (no doubling of a large buffer).
    let size = std::fs::metadata(from).map_or(0, |m| m.len());
    let mut chunk = Chunk {
        bytes: Vec::with_capacity(
            usize::try_from(size).unwrap_or(run_bytes).min(run_bytes) + (64 << 10),
        ),
        ..Chunk::default()
    };
    let mut runs = 0;
    let spill_error =
        |e: std::io::Error| LabError::io(to, format!("cannot spill a sorted run: {e}"));
    loop {
        let start = chunk.bytes.len();
        let Some(r) = rows.next_into(&mut chunk.bytes)? else {
            break;
        };
        let k = chunk.keys.len();
        chunk.keys.extend(sort_key(&r, skip, key_fields));
        chunk
            .rows
            .push((k, chunk.keys.len(), start, chunk.bytes.len()));
        if chunk.bytes.len() >= run_bytes {
            chunk.spill(&run_path(to, runs)).map_err(spill_error)?;
            runs += 1;
        }
    }
    if runs == 0 {
        chunk.sort();
        write_out(to, gz, |w| {
            w.write_all(&head)?;
            for row in chunk.sorted_rows() {
                w.write_all(row)?;
            }
            Ok(())
        })
    } else {
        if !chunk.rows.is_empty() {
            chunk.spill(&run_path(to, runs)).map_err(spill_error)?;
            runs += 1;
        }
        drop(chunk);
        merge_runs(to, gz, &head, runs)
    }
}

/// Merges the `runs` spilled runs of sorting into `to` after the header `head`: the smallest
/// key first, of one key the row of the earliest run (the first in file order), once.
fn merge_runs(to: &Path, gz: bool, head: &[u8], runs: usize) -> Result<(), LabError> {
    let mut open = Vec::with_capacity(runs);
    for i in 0..runs {
        let p = run_path(to, i);
        let file = File::open(&p).map_err(|e| LabError::io(&p, format!("cannot open: {e}")))?;
        open.push(Run {
            file: BufReader::new(file),
        });
    }
    write_out(to, gz, |w| {
        w.write_all(head)?;
        // Each run's next row, smallest key (then earliest run) first; a popped entry's
        // buffers take the run's next row.
        let mut heap = BinaryHeap::new();
        for (i, run) in open.iter_mut().enumerate() {
            let (mut k, mut row) = (Vec::new(), Vec::new());
            if run.next(&mut k, &mut row)? {
                heap.push(std::cmp::Reverse((k, i, row)));
            }
        }
        let mut last: Vec<u8> = Vec::new();
        let mut first = true;
        while let Some(std::cmp::Reverse((mut k, i, mut row))) = heap.pop() {
            if first || last != k {
                w.write_all(&row)?;
                last.clear();
                last.extend_from_slice(&k);
                first = false;
            }
            if open[i].next(&mut k, &mut row)? {
                heap.push(std::cmp::Reverse((k, i, row)));
            }
        }
        Ok(())
    })
}
/// Writes what `write` writes to `to` atomically, gzip-compressed with `gz` (deterministic:
/// no name and no time in the header).
pub(super) fn write_out(
    to: &Path,
    gz: bool,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), LabError> {
    if !gz {
        return crate::io::output::write_atomic_with(to, write);
    }
    crate::io::output::write_atomic_with(to, |w| {
        let mut enc = flate2::GzBuilder::new().write(w, flate2::Compression::default());
        write(&mut enc)?;
        enc.finish().map(drop)
    })
}

/// The sort key of a row's first `key_fields` fields after the first `skip`, as bytes whose
/// order is [`write_sorted`]'s: per field a tag, then a whole number's 8 big-endian bytes, or
/// the text and a 0 byte (fields hold no 0 byte; the tags and the terminator keep one field's
/// bytes from running into the next). A whole number is one written as forage writes one
/// (digits, no sign, no leading zero): two texts of one key are two keys, so `1` and `+1` (two
/// cells of a grid) never sort as one row kept once.
pub(super) fn sort_key(r: &csv::ByteRecord, skip: usize, key_fields: usize) -> Vec<u8> {
    let mut k = Vec::with_capacity(10 * key_fields);
    for f in r.iter().skip(skip).take(key_fields) {
        let canonical = match f {
            [b'0'] => true,
            [b'1'..=b'9', rest @ ..] => rest.iter().all(u8::is_ascii_digit),
            _ => false,
        };
        match std::str::from_utf8(f)
            .ok()
            .filter(|_| canonical)
            .and_then(|t| t.parse::<u64>().ok())
        {
            Some(n) => {
                k.push(0);
                k.extend(n.to_be_bytes());
            }
            None => {
                k.push(1);
                k.extend(f);
                k.push(0);
            }
        }
    }
    k
}
