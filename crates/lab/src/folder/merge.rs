//! Shard folders of one sweep joined into one ([`join`], for any grid), and a table written
//! sorted by its configuration key ([`write_sorted`], or gzip-compressed, [`write_sorted_gz`],
//! as the time series are).

use super::resume::write_table_with;
use super::sort::{Rows, sort_file, sort_key, write_out};
use super::verify::check_utf8;
use super::*;

/// `table`'s rows sorted by their first `key_fields` fields after any `scenario` column
/// (numbers as numbers, [`sort_key`]), duplicates of one key kept once (the first).
fn sorted(mut table: Table, key_fields: usize) -> Table {
    let skip = usize::from(table.header.get(0) == Some("scenario"));
    let key = |r: &csv::StringRecord| sort_key(r.as_byte_record(), skip, key_fields);
    table.rows.sort_by_cached_key(key);
    table.rows.dedup_by(|a, b| key(a) == key(b));
    table
}

/// Writes `table`'s header and its rows sorted by configuration key (duplicates of one key
/// kept once) to `to`, atomically.
pub fn write_sorted(table: Table, to: &Path, key_fields: usize) -> Result<(), LabError> {
    write_atomic(to, &sorted(table, key_fields).to_csv(to)?)
}

/// [`write_sorted`], gzip-compressed.
pub fn write_sorted_gz(table: Table, to: &Path, key_fields: usize) -> Result<(), LabError> {
    let csv = sorted(table, key_fields).to_csv(to)?;
    write_out(to, true, |w| w.write_all(&csv))
}

/// Reads a gzip-compressed CSV table (at most `TABLE_CAP` bytes, compressed or not).
pub fn read_gz_table(path: &Path) -> Result<Table, LabError> {
    use std::io::Read;
    let cap = forage_core::files::TABLE_CAP;
    let bytes = forage_core::files::read_bytes(path, cap).map_err(|e| LabError::read(path, e))?;
    let mut text = String::new();
    flate2::read::GzDecoder::new(&bytes[..])
        .take(cap + 1)
        .read_to_string(&mut text)
        .map_err(|e| LabError::folder(path, format!("not a gzip-compressed CSV file: {e}")))?;
    if text.len() as u64 > cap {
        return Err(LabError::folder(
            path,
            format!("holds more than {cap} bytes of CSV; forage reads no more"),
        ));
    }
    Table::parse(&path.display().to_string(), &text)
}

/// Writes `to` (atomically): `header`, then the rows of every file of `from` in turn (each
/// read a row at a time, its own header left out; gzip-compressed with `gz`), each row's
/// field count checked against its file's header, as reading the file whole checked it.
fn concatenate(
    to: &Path,
    header: &[String],
    from: impl Iterator<Item = PathBuf>,
    gz: bool,
) -> Result<(), LabError> {
    write_table_with(to, header, |out| {
        for p in from {
            copy_rows(&p, header, gz, out)?;
        }
        Ok(())
    })
}

/// Appends the rows of the file `p` (without its header) to `out`; a file that is not UTF-8
/// text is refused as reading it whole refused it, a file whose header is not `header` as a
/// shard of another sweep.
fn copy_rows(
    p: &Path,
    header: &[String],
    gz: bool,
    out: &mut csv::Writer<&mut dyn std::io::Write>,
) -> Result<(), LabError> {
    let written = |e: csv::Error| LabError::io(p, format!("cannot write: {e}"));
    let foreign = || LabError::folder(p, "its header is not this sweep's; nothing was merged");
    let same = |h: &csv::ByteRecord| h.iter().eq(header.iter().map(String::as_bytes));
    if !gz {
        check_utf8(p)?;
        let mut rows = Rows::open(p)?;
        let mut bytes = Vec::new();
        match rows.next_into(&mut bytes)? {
            Some(h) if same(&h) => rows.check_fields(h.len()),
            _ => return Err(foreign()),
        }
        bytes.clear();
        while let Some(r) = rows.next_into(&mut bytes)? {
            bytes.clear();
            out.write_byte_record(&r).map_err(written)?;
        }
        return Ok(());
    }
    let (file, _) = forage_core::files::open_regular(p).map_err(|e| LabError::read(p, e))?;
    let decoded = flate2::read::GzDecoder::new(std::io::BufReader::new(file));
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(decoded);
    let bad = |e: csv::Error| match e.kind() {
        csv::ErrorKind::Io(_) => {
            LabError::folder(p, format!("not a gzip-compressed CSV file: {e}"))
        }
        _ => LabError::Content {
            path: p.display().to_string(),
            message: table::message(&e),
        },
    };
    let not_text = || {
        LabError::folder(
            p,
            "not a gzip-compressed CSV file: stream did not contain valid UTF-8",
        )
    };
    let found = rdr.byte_headers().map_err(bad)?;
    if !found.iter().all(|f| std::str::from_utf8(f).is_ok()) {
        return Err(not_text());
    }
    if !same(found) {
        return Err(foreign());
    }
    let mut r = csv::ByteRecord::new();
    while rdr.read_byte_record(&mut r).map_err(bad)? {
        if !r.iter().all(|f| std::str::from_utf8(f).is_ok()) {
            return Err(not_text());
        }
        out.write_byte_record(&r).map_err(written)?;
    }
    Ok(())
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
    let cells = spec.cells()?;
    // The cells the shards hold, a bit each; the shards' rows are read a row at a time, and
    // copied into the output's partial files only once every shard is checked.
    let mut held = Bits::new(cells.len());
    for (at, (d, f)) in dirs.iter().zip(&folders).enumerate() {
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
        f.check_finished()?;
        let p = d.join(EPISODES);
        let mut rows = Rows::open(&p)?;
        let mut bytes = Vec::new();
        // The header, then the rows.
        rows.next_into(&mut bytes)?;
        let mut line = 1u64;
        while let Some(r) = rows.next_into(&mut bytes)? {
            bytes.clear();
            line += 1;
            let key: Vec<&[u8]> = r.iter().skip(1).take(key_len).collect();
            let Some(i) = cells.index_of(&key) else {
                continue;
            };
            if held.has(i) {
                // The shard before this one that holds the cell (each holds every cell of
                // its shard once: checked).
                let holds = |g: &Folder<G>| g.shard().is_none_or(|(k, n)| i % n == k - 1);
                let other = dirs[..at]
                    .iter()
                    .zip(&folders)
                    .find(|(_, g)| holds(g))
                    .map_or(d, |(o, _)| o);
                return Err(LabError::folder(
                    &p,
                    format!(
                        "line {line}: a cell {} also holds; nothing was merged",
                        other.display()
                    ),
                ));
            }
            held.insert(i);
        }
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
    std::fs::create_dir_all(out).map_err(|e| LabError::io(out, format!("cannot create: {e}")))?;
    // Another process making a sweep here at the same moment holds the lock, or has made its
    // grid by the time this one has it: either way the folder is its, and left alone.
    let lock = FolderLock::acquire(out)?;
    if out.join(GRID).exists() {
        return Err(LabError::folder(
            out,
            "merge: already holds a sweep; give a new folder",
        ));
    }
    // From here the folder is this merge's: a failure takes back what it made.
    let write = || -> Result<String, LabError> {
        // Each file: the shards' rows one after the other into a partial file, sorted into
        // the finished one in bounded memory (`write_sorted`'s bytes), the partial removed.
        let mut files = vec![
            (DIGESTS, DIGESTS_PARTIAL, folders[0].digest_columns(), false),
            (TIMINGS, TIMINGS_PARTIAL, spec.timing_columns(), false),
            (EPISODES, PARTIAL, spec.episode_columns(), false),
        ];
        if let Some(header) = spec.series_columns() {
            files.insert(0, (SERIES, SERIES_PARTIAL, header, true));
        }
        for (name, partial, header, gz) in files {
            let from = out.join(partial);
            concatenate(&from, &header, dirs.iter().map(|d| d.join(name)), gz)?;
            let keys = if gz { key_len + 1 } else { key_len };
            sort_file(&from, &out.join(name), keys, gz)?;
            std::fs::remove_file(&from)
                .map_err(|e| LabError::io(&from, format!("cannot remove: {e}")))?;
        }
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
