//! Shard folders of one sweep joined into one ([`join`], for any grid), and a table written
//! sorted by its configuration key ([`write_sorted`], or gzip-compressed, [`write_sorted_gz`],
//! as the time series are).

use std::io::Write;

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
/// bytes from running into the next).
pub(super) fn sort_key(r: &csv::ByteRecord, skip: usize, key_fields: usize) -> Vec<u8> {
    let mut k = Vec::with_capacity(10 * key_fields);
    for f in r.iter().skip(skip).take(key_fields) {
        match std::str::from_utf8(f)
            .ok()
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
    let cells: BTreeSet<Vec<String>> = spec.episodes()?.iter().map(|(k, _)| k.fields()).collect();
    let (mut episodes, mut timings, mut digests) = (
        Table::new(spec.episode_columns()),
        Table::new(spec.timing_columns()),
        Table::new(folders[0].digest_columns()),
    );
    let mut series = spec.series_columns().map(Table::new);
    let mut held: BTreeMap<Vec<String>, String> = BTreeMap::new();
    for (d, f) in dirs.iter().zip(&folders) {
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
        let rows = Table::read(&p)?;
        for (i, r) in rows.rows.iter().enumerate() {
            let key: Vec<String> = r.iter().skip(1).take(key_len).map(str::to_string).collect();
            if let Some(other) = held.insert(key, d.display().to_string()) {
                return Err(LabError::folder(
                    &p,
                    format!(
                        "line {}: a cell {other} also holds; nothing was merged",
                        i + 2
                    ),
                ));
            }
        }
        episodes.rows.extend(rows.rows);
        timings.rows.extend(Table::read(&d.join(TIMINGS))?.rows);
        digests.rows.extend(Table::read(&d.join(DIGESTS))?.rows);
        if let Some(s) = series.as_mut() {
            s.rows.extend(read_gz_table(&d.join(SERIES))?.rows);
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
    let write = || -> Result<String, LabError> {
        std::fs::create_dir_all(out)
            .map_err(|e| LabError::io(out, format!("cannot create: {e}")))?;
        let lock = FolderLock::acquire(out)?;
        if let Some(s) = series {
            write_sorted_gz(s, &out.join(SERIES), key_len + 1)?;
        }
        write_sorted(digests, &out.join(DIGESTS), key_len)?;
        write_sorted(timings, &out.join(TIMINGS), key_len)?;
        write_sorted(episodes, &out.join(EPISODES), key_len)?;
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
