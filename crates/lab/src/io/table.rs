//! CSV tables through the `csv` crate, both ways: rows of pre-formatted fields (a field is
//! quoted only when it holds a comma, a quote or a line break), and files read back with their
//! header, every row's field count checked by the parser, and a torn last row dropped.

use std::path::Path;

use csv::{ByteRecord, ReaderBuilder, StringRecord, WriterBuilder};

use crate::error::LabError;

/// A CSV file's header and rows, each row with its position (line) in the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// The header (empty for an empty file).
    pub header: StringRecord,
    /// The data rows.
    pub rows: Vec<StringRecord>,
}

/// `text` without a torn last row: a row that does not end with a line break was cut short by
/// an interrupted append. The parser finds where that row begins (a quoted field may hold a
/// line break).
pub fn complete(text: &str) -> &str {
    if text.is_empty() || text.ends_with('\n') {
        return text;
    }
    let mut rdr = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut record = ByteRecord::new();
    let mut last_start = 0;
    // Reading bytes with flexible rows fails only on I/O, and a byte slice has none.
    while let Ok(true) = rdr.read_byte_record(&mut record) {
        last_start = record.position().map_or(last_start, |p| p.byte() as usize);
    }
    text.get(..last_start).unwrap_or_default()
}

impl Table {
    /// A table of `header` and no rows.
    pub fn new<I, T>(header: I) -> Table
    where
        I: IntoIterator<Item = T>,
        T: AsRef<str>,
    {
        Table {
            header: header.into_iter().collect(),
            rows: Vec::new(),
        }
    }

    /// Parses CSV text (named `path` in errors): a torn last row is dropped ([`complete`]); a
    /// row whose field count is not the header's is an error naming its line.
    pub fn parse(path: &str, text: &str) -> Result<Table, LabError> {
        let err = |message: String| LabError::Content {
            path: path.to_string(),
            message,
        };
        let mut rdr = ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .from_reader(complete(text).as_bytes());
        let header = rdr.headers().map_err(|e| err(message(&e)))?.clone();
        let rows = rdr
            .records()
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| err(message(&e)))?;
        Ok(Table { header, rows })
    }

    /// Reads and parses the CSV file `path` ([`Table::parse`]).
    pub fn read(path: &Path) -> Result<Table, LabError> {
        let text = forage_core::files::read_text(path, forage_core::files::TABLE_CAP)
            .map_err(|e| LabError::read(path, e))?;
        Table::parse(&path.display().to_string(), &text)
    }

    /// The index of the header column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|c| c == name)
    }

    /// The table as CSV: the header, then the rows (`path` names the file in errors).
    pub fn to_csv(&self, path: &Path) -> Result<Vec<u8>, LabError> {
        to_csv(std::iter::once(&self.header).chain(&self.rows))
            .map_err(|e| LabError::io(path, message(&e)))
    }
}

/// Records of pre-formatted fields as CSV text, one line each. Every record must have the
/// first one's field count.
pub fn to_csv<R, F>(records: impl IntoIterator<Item = R>) -> Result<Vec<u8>, csv::Error>
where
    R: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = WriterBuilder::new().from_writer(Vec::new());
    for r in records {
        w.write_record(r)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// A `csv` error in forage's words: a wrong field count names the line and both counts.
pub(crate) fn message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => format!(
            "line {}: {len} fields, the header has {expected_len}",
            pos.as_ref().map_or(0, csv::Position::line)
        ),
        _ => e.to_string(),
    }
}

#[cfg(test)]
mod tests;
