//! Borda count over cells (MODEL.md §4): in each cell the candidates (communication structures)
//! are ranked by mean delivered objects (unrounded), ties broken by cost (mean links held, the
//! more expensive loses) and then by a fixed order; points by rank are summed over the cells,
//! and point totals are tied-broken the same way.
//! The report of a finished topology sweep is here too: its rows read back ([`read_rank_rows`])
//! and [`borda_report`] (per strategy and over all, the standings with paired and Welch t-tests
//! and the winner's bootstrap share).

use std::collections::BTreeMap;

use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::stats::{TTest, bootstrap_share, paired_t, welch_t};
use forage_core::{Origin, Refusal};

/// One candidate's result in one cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The candidate (e.g. a topology name).
    pub candidate: String,
    /// Mean delivered objects in the cell.
    pub mean: f64,
    /// Mean links held (its cost).
    pub cost: f64,
}

/// The points of each rank: 4/3/2/0/0 for five candidates, 3/2/1/0 for four (the thesis), else
/// n-1, n-2, ..., 0.
pub fn default_points(candidates: usize) -> Vec<f64> {
    match candidates {
        5 => vec![4.0, 3.0, 2.0, 0.0, 0.0],
        4 => vec![3.0, 2.0, 1.0, 0.0],
        n => (0..n).rev().map(|p| p as f64).collect(),
    }
}

/// Ranks one cell: indices into `entries`, best first. `order` is the fixed tie-break order
/// (a candidate not in it goes last, by name).
pub fn rank_cell(entries: &[Entry], order: &[&str]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..entries.len()).collect();
    idx.sort_by(|&a, &b| {
        let (x, y) = (&entries[a], &entries[b]);
        y.mean.total_cmp(&x.mean).then(by_cost_then_order(
            (&x.candidate, x.cost),
            (&y.candidate, y.cost),
            order,
        ))
    });
    idx
}

/// The tie-break of cells and totals: the cheaper first, then the fixed order, then the name.
fn by_cost_then_order(a: (&str, f64), b: (&str, f64), order: &[&str]) -> std::cmp::Ordering {
    let pos = |c: &str| order.iter().position(|o| *o == c).unwrap_or(order.len());
    a.1.total_cmp(&b.1)
        .then(pos(a.0).cmp(&pos(b.0)))
        .then(a.0.cmp(b.0))
}

/// A candidate's standing over all cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Standing {
    /// The candidate.
    pub candidate: String,
    /// How many cells ranked it first, second, ...
    pub rank_counts: Vec<u32>,
    /// Points summed over the cells.
    pub points: f64,
    /// Mean cost over the cells.
    pub cost: f64,
}

/// Borda standings over `cells` (each a list of entries, the same candidates in each), best
/// first: more points first; ties by lower mean cost, then the fixed order.
pub fn borda(cells: &[Vec<Entry>], points: &[f64], order: &[&str]) -> Vec<Standing> {
    let mut table: Vec<Standing> = Vec::new();
    for cell in cells {
        for (rank, &i) in rank_cell(cell, order).iter().enumerate() {
            let e = &cell[i];
            let s = match table.iter_mut().position(|s| s.candidate == e.candidate) {
                Some(k) => &mut table[k],
                None => {
                    table.push(Standing {
                        candidate: e.candidate.clone(),
                        rank_counts: vec![0; cell.len()],
                        points: 0.0,
                        cost: 0.0,
                    });
                    let k = table.len() - 1;
                    &mut table[k]
                }
            };
            if rank < s.rank_counts.len() {
                s.rank_counts[rank] += 1;
            }
            s.points += points.get(rank).copied().unwrap_or(0.0);
            s.cost += e.cost / cells.len() as f64;
        }
    }
    table.sort_by(|a, b| {
        b.points.total_cmp(&a.points).then(by_cost_then_order(
            (&a.candidate, a.cost),
            (&b.candidate, b.cost),
            order,
        ))
    });
    table
}

// The Borda report of a finished topology sweep (`borda.md`, `borda.csv`).

/// One cell's ranked result.
#[derive(Clone, Debug, PartialEq)]
pub struct CellResult {
    /// Strategy.
    pub strategy: String,
    /// Team size.
    pub robots: u32,
    /// Grid values.
    pub grid: Vec<String>,
    /// Challenge.
    pub challenge: String,
    /// (topology, mean delivered, mean links held, replicates), best first.
    pub ranked: Vec<(String, f64, f64, usize)>,
    /// Paired t-test (replicates share seeds) between the first two structures.
    pub paired: Option<TTest>,
    /// Welch's t-test between the first two structures.
    pub welch: Option<TTest>,
}

/// The Borda ranking of a sweep: per strategy and over all strategies.
#[derive(Clone, Debug, PartialEq)]
pub struct BordaReport {
    /// Every ranked cell (cells with fewer than two structures are not ranked).
    pub cells: Vec<CellResult>,
    /// Per strategy: its standings, and the share of bootstrap resamples its winner still wins.
    pub per_strategy: Vec<(String, Vec<Standing>, f64)>,
    /// Over all cells of all strategies, and the winner's bootstrap share.
    pub overall: (Vec<Standing>, f64),
}

/// A Borda cell: (strategy, team size, grid values, challenge).
type CellKey = (String, u32, Vec<String>, String);

/// Per topology: delivered and links held by replicate.
type CellData = BTreeMap<String, BTreeMap<u64, (f64, f64)>>;

/// A candidate's mean delivered and mean links held over `values`, added in their order.
fn mean_entry(candidate: &str, values: impl Iterator<Item = (f64, f64)>) -> Entry {
    let (mut sum, mut cost, mut n) = (0.0, 0.0, 0usize);
    for (d, c) in values {
        sum += d;
        cost += c;
        n += 1;
    }
    let n = n.max(1) as f64;
    Entry {
        candidate: candidate.to_string(),
        mean: sum / n,
        cost: cost / n,
    }
}

/// Each candidate's mean delivered and mean links held over its replicates.
fn entries(cands: &CellData) -> Vec<Entry> {
    cands
        .iter()
        .map(|(t, by_rep)| mean_entry(t, by_rep.values().copied()))
        .collect()
}

/// A candidate of a cell and its (delivered, links held) by replicate index (NaN: none).
type DenseCandidate<'a> = (&'a String, Vec<(f64, f64)>);

/// [`entries`] of one bootstrap resample `idx` (replicate indices) from a cell's dense
/// values: the same sums, in the same order, as the lookups by replicate.
fn resampled_entries(cands: &[DenseCandidate<'_>], idx: &[usize]) -> Vec<Entry> {
    cands
        .iter()
        .map(|(t, values)| {
            let drawn = idx.iter().filter_map(|&i| values.get(i).copied());
            mean_entry(t, drawn.filter(|(d, _)| !d.is_nan()))
        })
        .collect()
}

/// Ranks the structures in every (strategy, team size, grid values, challenge) cell, sums Borda
/// points, and measures the winners' stability over `resamples` bootstrap resamples of the
/// replicates (the same replicate indices in every cell, so the pairing is kept). `points`
/// overrides the points by rank (default: 4/3/2/0/0 for five candidates, 3/2/1/0 for four).
/// Ties after cost go by `order` (the grid's candidates as listed, [`GridSpec::candidate_order`]),
/// then by name.
pub fn borda_report(
    rows: &[RankRow],
    resamples: usize,
    seed: u64,
    points: Option<&[f64]>,
    order: &[String],
) -> BordaReport {
    let order: Vec<&str> = order.iter().map(String::as_str).collect();
    let order = order.as_slice();
    let mut cells: BTreeMap<CellKey, CellData> = BTreeMap::new();
    let mut all_reps: Vec<u64> = Vec::new();
    for r in rows {
        cells
            .entry((
                r.key.strategy.clone(),
                r.key.robots,
                r.key.grid.clone(),
                r.key.challenge.clone(),
            ))
            .or_default()
            .entry(r.key.topology.clone())
            .or_default()
            .insert(
                r.key.rep,
                (r.delivered, r.mean_degree * f64::from(r.key.robots) / 2.0),
            );
        all_reps.push(r.key.rep);
    }
    all_reps.sort_unstable();
    all_reps.dedup();
    cells.retain(|_, c| c.len() >= 2);
    let mut out_cells = Vec::new();
    for ((strategy, robots, grid, challenge), cands) in &cells {
        let e = entries(cands);
        let ranked: Vec<(String, f64, f64, usize)> = rank_cell(&e, order)
            .iter()
            .map(|&i| {
                (
                    e[i].candidate.clone(),
                    e[i].mean,
                    e[i].cost,
                    cands[&e[i].candidate].len(),
                )
            })
            .collect();
        let (mut paired, mut welch) = (None, None);
        if let (Some(a), Some(b)) = (ranked.first(), ranked.get(1)) {
            let (ra, rb) = (&cands[&a.0], &cands[&b.0]);
            let common: Vec<u64> = ra.keys().filter(|k| rb.contains_key(k)).copied().collect();
            let xa: Vec<f64> = common.iter().map(|k| ra[k].0).collect();
            let xb: Vec<f64> = common.iter().map(|k| rb[k].0).collect();
            paired = paired_t(&xa, &xb);
            let wa: Vec<f64> = ra.values().map(|v| v.0).collect();
            let wb: Vec<f64> = rb.values().map(|v| v.0).collect();
            welch = welch_t(&wa, &wb);
        }
        out_cells.push(CellResult {
            strategy: strategy.clone(),
            robots: *robots,
            grid: grid.clone(),
            challenge: challenge.clone(),
            ranked,
            paired,
            welch,
        });
    }
    // Each cell's candidates with their (delivered, links held) by replicate index, dense, for
    // the resamples (NaN where a candidate lacks that replicate; delivered is always finite):
    // the same sums in the same order as the lookups by replicate, without them.
    let dense: Vec<(&CellKey, Vec<DenseCandidate<'_>>)> = cells
        .iter()
        .map(|(k, c)| {
            let by_index = c
                .iter()
                .map(|(t, by_rep)| {
                    let v = all_reps
                        .iter()
                        .map(|r| by_rep.get(r).copied().unwrap_or((f64::NAN, 0.0)))
                        .collect();
                    (t, v)
                })
                .collect();
            (k, by_index)
        })
        .collect();
    let standings =
        |filter: &dyn Fn(&CellKey) -> bool, sample: Option<&[usize]>| -> Vec<Standing> {
            let cs: Vec<Vec<Entry>> = match sample {
                None => cells
                    .iter()
                    .filter(|(k, _)| filter(k))
                    .map(|(_, c)| entries(c))
                    .collect(),
                Some(idx) => dense
                    .iter()
                    .filter(|(k, _)| filter(k))
                    .map(|(_, c)| resampled_entries(c, idx))
                    .collect(),
            };
            let pts = match points {
                Some(p) => p.to_vec(),
                None => default_points(cs.first().map(|c| c.len()).unwrap_or(0)),
            };
            borda(&cs, &pts, order)
        };
    let stability = |filter: &dyn Fn(&CellKey) -> bool, winner: Option<String>| -> f64 {
        let Some(w) = winner else { return 0.0 };
        bootstrap_share(all_reps.len(), resamples, seed, |idx| {
            standings(filter, Some(idx))
                .first()
                .map(|s| s.candidate == w)
                .unwrap_or(false)
        })
    };
    let strategies: Vec<String> = {
        let mut v: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
        v.dedup();
        v
    };
    let per_strategy = strategies
        .into_iter()
        .map(|s| {
            let f = |k: &CellKey| k.0 == s;
            let t = standings(&f, None);
            let share = stability(&f, t.first().map(|w| w.candidate.clone()));
            (s.clone(), t, share)
        })
        .collect();
    let all = |_: &CellKey| true;
    let t = standings(&all, None);
    let share = stability(&all, t.first().map(|w| w.candidate.clone()));
    BordaReport {
        cells: out_cells,
        per_strategy,
        overall: (t, share),
    }
}

/// What the Borda ranking needs of one episode row.
#[derive(Clone, Debug, PartialEq)]
pub struct RankRow {
    /// Where the episode sits in the grid.
    pub key: SweepKey,
    /// Delivered objects.
    pub delivered: f64,
    /// Mean degree (links held = mean_degree * robots / 2).
    pub mean_degree: f64,
}

/// Reads `episodes.csv` text (named `path` in errors): a clear error for a foreign or
/// malformed file (the parser checks every row's field count); a torn last row (no line break
/// at the end) is dropped.
pub fn read_rank_rows(path: &str, text: &str) -> Result<Vec<RankRow>, LabError> {
    let err = |m: String| LabError::Content {
        path: path.to_string(),
        message: m,
    };
    // The rows are read one at a time (not held as a table): a first pass checks every row's
    // field count, as a table's parser would, so that error comes first wherever it is.
    let text = crate::io::table::complete(text);
    let reader = |flexible: bool| {
        csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(flexible)
            .from_reader(text.as_bytes())
    };
    let parse_error = |e: csv::Error| LabError::Content {
        path: path.to_string(),
        message: crate::io::table::message(&e),
    };
    let mut check = reader(false);
    let mut bytes = csv::ByteRecord::new();
    while check.read_byte_record(&mut bytes).map_err(parse_error)? {}
    let mut rdr = reader(false);
    let header = rdr.headers().map_err(parse_error)?.clone();
    if header.is_empty() {
        return Err(err("empty file: expected the episodes.csv header".into()));
    }
    let find = |name: &str| {
        header.iter().position(|c| c == name).ok_or_else(|| {
            err(format!("not a forage episodes.csv: no `{name}` column (expected the header of `forage-cli sweep`)"))
        })
    };
    let (ic, ir, is, it, id, im) = (
        find("challenge")?,
        find("robots")?,
        find("strategy")?,
        find("topology")?,
        find("delivered")?,
        find("mean_degree")?,
    );
    let irep = find("rep")?;
    if is < ir {
        return Err(err(
            "not a forage episodes.csv: `strategy` comes before `robots`".into(),
        ));
    }
    let mut out = Vec::new();
    let mut lines: Vec<u64> = Vec::new();
    let mut failed: Option<LabError> = None;
    let mut f = csv::StringRecord::new();
    while rdr.read_record(&mut f).map_err(parse_error)? {
        let f = &f;
        let line = f.position().map_or(0, csv::Position::line);
        let refuse = |i: usize, message: String, allowed: &str| {
            LabError::from(Refusal::new(
                Origin::CsvRow {
                    path: path.to_string(),
                    line,
                },
                &header[i],
                message,
                vec![allowed.into()],
            ))
        };
        // Measures: finite numbers; team sizes and replicates: whole numbers.
        let num = |i: usize| match f[i].parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(refuse(
                i,
                format!("= {:?} is not a finite number", &f[i]),
                "a finite number",
            )),
            Err(_) => Err(refuse(
                i,
                format!("= {:?} is not a number", &f[i]),
                "a number",
            )),
        };
        let whole = |i: usize, most: u64| match f[i].parse::<u64>() {
            Ok(n) if n <= most => Ok(n),
            _ => Err(refuse(
                i,
                format!("= {:?} is not a whole number in [0, {most}]", &f[i]),
                &format!("a whole number in [0, {most}]"),
            )),
        };
        let row = || -> Result<RankRow, LabError> {
            let robots = whole(ir, u64::from(forage_core::limits::MAX_ROBOTS))? as u32;
            let rep = whole(irep, crate::limits::MAX_REPS)?;
            Ok(RankRow {
                key: SweepKey {
                    challenge: f[ic].to_string(),
                    robots,
                    grid: f.iter().take(is).skip(ir + 1).map(str::to_string).collect(),
                    strategy: f[is].to_string(),
                    topology: f[it].to_string(),
                    rep,
                },
                delivered: num(id)?,
                mean_degree: num(im)?,
            })
        };
        match row() {
            Ok(r) => {
                out.push(r);
                lines.push(line);
            }
            Err(e) => {
                failed = Some(e);
                break;
            }
        }
    }
    // One row per cell, checked without a set of keys: the rows sorted by key (then file
    // order), the first row in file order with an earlier twin is refused, before any error
    // of a later row.
    let mut order: Vec<u32> = (0..out.len() as u32).collect();
    order.sort_by(|&a, &b| {
        out[a as usize]
            .key
            .cmp(&out[b as usize].key)
            .then(a.cmp(&b))
    });
    let twin = order
        .windows(2)
        .filter(|w| out[w[0] as usize].key == out[w[1] as usize].key)
        .map(|w| w[1] as usize)
        .min();
    if let Some(i) = twin {
        return Err(LabError::from(Refusal::new(
            Origin::CsvRow {
                path: path.to_string(),
                line: lines[i],
            },
            &header[is],
            "a second row of one cell (challenge, robots, grid, strategy, topology, rep)",
            vec!["one row per cell".into()],
        )));
    }
    if let Some(e) = failed {
        return Err(e);
    }
    if out.is_empty() {
        return Err(err("holds no rows (only a header): nothing to rank".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
