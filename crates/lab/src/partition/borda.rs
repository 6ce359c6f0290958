//! Borda count over cells (MODEL.md §4): in each cell the candidates (communication structures)
//! are ranked by mean delivered objects (unrounded), ties broken by cost (mean links held, the
//! more expensive loses) and then by a fixed order; points by rank are summed over the cells,
//! and point totals are tied-broken the same way.
//! The report of a finished topology sweep is here too: its rows read back ([`read_rank_rows`])
//! and [`borda_report`] (per strategy and over all, the standings with paired and Welch t-tests
//! and the winner's bootstrap share).

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::stats::{TTest, bootstrap_shares, paired_t, welch_t};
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
    /// Mean cost over the cells that hold the candidate.
    pub cost: f64,
}

/// Borda standings over `cells` (each a list of entries), best first: more points first; ties
/// by lower mean cost, then the fixed order. A cell scores by `points`, or by the
/// [`default_points`] of its own number of candidates (`None`); a cell that lacks a candidate (a
/// partial file, a table of the caller's) gives it nothing and drops no other one's rank: every
/// standing counts every place up to the largest cell's.
pub fn borda(cells: &[Vec<Entry>], points: Option<&[f64]>, order: &[&str]) -> Vec<Standing> {
    let mut table: Vec<Standing> = Vec::new();
    // By standing: the cells that hold its candidate.
    let mut held: Vec<usize> = Vec::new();
    let places = cells.iter().map(Vec::len).max().unwrap_or(0);
    // The default points by cell size, made once each.
    let mut defaults: Vec<Option<Vec<f64>>> = vec![None; places + 1];
    for cell in cells {
        let points: &[f64] = match points {
            Some(p) => p,
            None => defaults[cell.len()].get_or_insert_with(|| default_points(cell.len())),
        };
        for (rank, &i) in rank_cell(cell, order).iter().enumerate() {
            let e = &cell[i];
            let k = match table.iter().position(|s| s.candidate == e.candidate) {
                Some(k) => k,
                None => {
                    table.push(Standing {
                        candidate: e.candidate.clone(),
                        rank_counts: vec![0; places],
                        points: 0.0,
                        cost: 0.0,
                    });
                    held.push(0);
                    table.len() - 1
                }
            };
            let s = &mut table[k];
            s.rank_counts[rank] += 1;
            s.points += points.get(rank).copied().unwrap_or(0.0);
            s.cost += e.cost / cells.len() as f64;
            held[k] += 1;
        }
    }
    // The mean over the candidate's own cells (a factor of exactly 1 where it is in all).
    for (s, &n) in table.iter_mut().zip(&held) {
        if n > 0 && n != cells.len() {
            s.cost *= cells.len() as f64 / n as f64;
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
type CellData = BTreeMap<String, ByRep>;

/// One candidate's (delivered, links held) by replicate: sorted by replicate, each once (a
/// compact map, 24 bytes a replicate).
#[derive(Clone, Debug, Default)]
struct ByRep(Vec<(u64, (f64, f64))>);

impl ByRep {
    fn get(&self, rep: u64) -> Option<(f64, f64)> {
        self.0
            .binary_search_by_key(&rep, |(r, _)| *r)
            .ok()
            .map(|i| self.0[i].1)
    }

    fn len(&self) -> usize {
        self.0.len()
    }

    fn reps(&self) -> impl Iterator<Item = u64> + '_ {
        self.0.iter().map(|(r, _)| *r)
    }

    fn values(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.0.iter().map(|(_, v)| *v)
    }

    /// Sorted by replicate; of one replicate the last added is kept. Whether any replicate
    /// was added twice.
    fn settle(&mut self) -> bool {
        let n = self.0.len();
        // Reversed, then sorted stably: of one replicate the last added comes first, and
        // `dedup_by_key` keeps the first of a run.
        self.0.reverse();
        self.0.sort_by_key(|(r, _)| *r);
        self.0.dedup_by_key(|(r, _)| *r);
        self.0.len() != n
    }
}

/// What the Borda ranking needs of a sweep's rows, gathered one row at a time
/// ([`RankCells::add`]): per cell and candidate the (delivered, links held) of each replicate,
/// the candidates in the order they first appear, and the sums of the `constant-short`
/// baselines (in row order) for the switching references. No row is kept.
#[derive(Clone, Debug, Default)]
pub struct RankCells {
    cells: BTreeMap<CellKey, CellData>,
    seen: Vec<String>,
    /// (strategy, team size, grid values) -> (delivered summed in row order, rows) of the rows
    /// under `constant-short` with no structure (`none`).
    baselines: BTreeMap<(String, u32, Vec<String>), (f64, usize)>,
    rows: usize,
    twice: bool,
}

impl RankCells {
    /// Adds one row.
    pub fn add(&mut self, r: RankRow) {
        let links = r.mean_degree * f64::from(r.key.robots) / 2.0;
        let SweepKey {
            challenge,
            robots,
            grid,
            strategy,
            topology,
            rep,
        } = r.key;
        if !self.seen.contains(&topology) {
            self.seen.push(topology.clone());
        }
        // The baselines run with no structure (`--baselines`): an `always` the sweep also
        // lists with a structure is a candidate, not the reference.
        if challenge == "constant-short" && topology == "none" {
            let b = self
                .baselines
                .entry((strategy.clone(), robots, grid.clone()))
                .or_default();
            b.0 += r.delivered;
            b.1 += 1;
        }
        self.cells
            .entry((strategy, robots, grid, challenge))
            .or_default()
            .entry(topology)
            .or_default()
            .0
            .push((rep, (r.delivered, links)));
        self.rows += 1;
    }

    /// The cells ready to rank: each candidate's replicates sorted. Whether a replicate of
    /// one cell and candidate came twice.
    fn settle(&mut self) -> bool {
        for c in self.cells.values_mut() {
            for by_rep in c.values_mut() {
                self.twice |= by_rep.settle();
            }
        }
        self.twice
    }

    /// How many rows were added.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The candidates in the order they first appeared.
    pub fn candidates_seen(&self) -> &[String] {
        &self.seen
    }

    /// The team sizes and grid values of the rows, sorted, each once.
    pub fn team_cells(&self) -> Vec<(u32, Vec<String>)> {
        let mut v: Vec<(u32, Vec<String>)> =
            self.cells.keys().map(|k| (k.1, k.2.clone())).collect();
        v.sort();
        v.dedup();
        v
    }

    /// The mean delivered of strategy `s` under `constant-short` with no structure at `robots`
    /// and `grid` (`None` without such rows).
    pub fn baseline_mean(&self, s: &str, robots: u32, grid: &[String]) -> Option<f64> {
        let &(sum, n) = self
            .baselines
            .get(&(s.to_string(), robots, grid.to_vec()))?;
        (n > 0).then(|| sum / n as f64)
    }
}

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
        .map(|(t, by_rep)| mean_entry(t, by_rep.values()))
        .collect()
}

/// Every ranked cell's candidates and their (delivered, links held) by replicate index, laid
/// out replicate-major over all cells (`values[rep * width + column]`, a cell's candidates in
/// consecutive columns; NaN delivered: that candidate lacks that replicate), so that a drawn
/// replicate's values for every cell are read together.
struct Dense<'a> {
    /// Per cell: its key, its candidates, its first column.
    cells: Vec<(&'a CellKey, Vec<&'a String>, usize)>,
    width: usize,
    values: Vec<(f64, f64)>,
    /// Whether every candidate has every replicate (no NaN).
    whole: bool,
}

impl<'a> Dense<'a> {
    fn new(cells: &BTreeMap<&'a CellKey, &'a CellData>, all_reps: &[u64]) -> Dense<'a> {
        let mut width = 0;
        let mut laid = Vec::with_capacity(cells.len());
        for (&k, c) in cells {
            laid.push((k, c.keys().collect(), width));
            width += c.len();
        }
        let mut values = Vec::with_capacity(all_reps.len() * width);
        for &r in all_reps {
            for c in cells.values() {
                values.extend(
                    c.values()
                        .map(|by_rep| by_rep.get(r).unwrap_or((f64::NAN, 0.0))),
                );
            }
        }
        Dense {
            cells: laid,
            width,
            whole: values.iter().all(|(d, _)| !d.is_nan()),
            values,
        }
    }

    /// [`entries`] of every cell on one bootstrap resample `idx` (replicate indices): each
    /// candidate's sums in the order of `idx`, as [`mean_entry`] adds them.
    fn resampled(&self, idx: &[usize]) -> Vec<Vec<Entry>> {
        let w = self.width;
        let mut sums = vec![(0.0f64, 0.0f64, 0usize); w];
        if self.whole {
            // Every candidate has every replicate: the same sums without a test per value
            // (fewer instructions per drawn replicate, so more of the replicates' reads from
            // memory overlap).
            let mut pairs = vec![(0.0f64, 0.0f64); w];
            let mut drawn = 0;
            for &i in idx {
                let Some(row) = self.values.get(i * w..(i + 1) * w) else {
                    continue;
                };
                for (s, &(d, c)) in pairs.iter_mut().zip(row) {
                    s.0 += d;
                    s.1 += c;
                }
                drawn += 1;
            }
            for (s, (d, c)) in sums.iter_mut().zip(pairs) {
                *s = (d, c, drawn);
            }
        } else {
            for &i in idx {
                let Some(row) = self.values.get(i * w..(i + 1) * w) else {
                    continue;
                };
                for (s, &(d, c)) in sums.iter_mut().zip(row) {
                    if !d.is_nan() {
                        s.0 += d;
                        s.1 += c;
                        s.2 += 1;
                    }
                }
            }
        }
        self.cells
            .iter()
            .map(|(_, candidates, first)| {
                candidates
                    .iter()
                    .zip(&sums[*first..])
                    .map(|(t, &(sum, cost, k))| {
                        let k = k.max(1) as f64;
                        Entry {
                            candidate: t.to_string(),
                            mean: sum / k,
                            cost: cost / k,
                        }
                    })
                    .collect()
            })
            .collect()
    }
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
    let mut cells = RankCells::default();
    for r in rows {
        cells.add(r.clone());
    }
    cells.settle();
    borda_report_of(&cells, resamples, seed, points, order)
}

/// [`borda_report`] of rows gathered per cell ([`RankCells`], settled).
pub fn borda_report_of(
    gathered: &RankCells,
    resamples: usize,
    seed: u64,
    points: Option<&[f64]>,
    order: &[String],
) -> BordaReport {
    let order: Vec<&str> = order.iter().map(String::as_str).collect();
    let order = order.as_slice();
    let mut all_reps: Vec<u64> = gathered
        .cells
        .values()
        .flat_map(|c| c.values().flat_map(ByRep::reps))
        .collect();
    all_reps.sort_unstable();
    all_reps.dedup();
    let cells: BTreeMap<&CellKey, &CellData> = gathered
        .cells
        .iter()
        .filter(|(_, c)| c.len() >= 2)
        .collect();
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
            let common: Vec<(f64, f64)> =
                ra.0.iter()
                    .filter_map(|(k, va)| rb.get(*k).map(|vb| (va.0, vb.0)))
                    .collect();
            let xa: Vec<f64> = common.iter().map(|c| c.0).collect();
            let xb: Vec<f64> = common.iter().map(|c| c.1).collect();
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
    let dense = Dense::new(&cells, &all_reps);
    // The standings of the cells `filter` keeps, from their full means.
    let standings = |filter: &dyn Fn(&CellKey) -> bool| -> Vec<Standing> {
        let cs: Vec<Vec<Entry>> = cells
            .iter()
            .filter(|(k, _)| filter(k))
            .map(|(_, c)| entries(c))
            .collect();
        borda(&cs, points, order)
    };
    let strategies: Vec<String> = {
        let mut v: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
        v.dedup();
        v
    };
    // Each strategy's cells (`Some(strategy)`), then all of them (`None`).
    let filters: Vec<Option<&str>> = strategies
        .iter()
        .map(|s| Some(s.as_str()))
        .chain([None])
        .collect();
    let keeps = |f: &Option<&str>, k: &CellKey| f.is_none_or(|s| k.0 == s);
    let tables: Vec<Vec<Standing>> = filters
        .iter()
        .map(|f| standings(&|k| keeps(f, k)))
        .collect();
    let winners: Vec<Option<&str>> = tables
        .iter()
        .map(|t| t.first().map(|w| w.candidate.as_str()))
        .collect();
    // The winners' stability on one pass over the resamples: each resample's cells are
    // averaged once for every table (the same resamples, sums and ranks as one pass per table).
    let mut shares = bootstrap_shares(
        all_reps.len(),
        resamples,
        seed,
        filters.len(),
        |idx, won| {
            let resampled = dense.resampled(idx);
            for (j, (f, w)) in filters.iter().zip(&winners).enumerate() {
                let Some(w) = w else { continue };
                let cs: Vec<Vec<Entry>> = dense
                    .cells
                    .iter()
                    .zip(&resampled)
                    .filter(|((k, _, _), _)| keeps(f, k))
                    .map(|(_, e)| e.clone())
                    .collect();
                won[j] = borda(&cs, points, order)
                    .first()
                    .is_some_and(|s| s.candidate == *w);
            }
        },
    );
    for (share, w) in shares.iter_mut().zip(&winners) {
        if w.is_none() {
            *share = 0.0;
        }
    }
    let overall = (
        tables.last().cloned().unwrap_or_default(),
        shares.last().copied().unwrap_or(0.0),
    );
    let per_strategy = strategies
        .into_iter()
        .zip(tables)
        .zip(shares)
        .map(|((s, t), share)| (s, t, share))
        .collect();
    BordaReport {
        cells: out_cells,
        per_strategy,
        overall,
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

/// The columns of an `episodes.csv` the ranking reads, found in its header.
struct RankColumns {
    header: csv::StringRecord,
    challenge: usize,
    robots: usize,
    strategy: usize,
    topology: usize,
    delivered: usize,
    mean_degree: usize,
    rep: usize,
}

impl RankColumns {
    /// The columns of `header` (the file `path`'s), or why it is not an `episodes.csv`.
    fn find(path: &str, header: csv::StringRecord) -> Result<RankColumns, LabError> {
        let err = |m: String| LabError::Content {
            path: path.to_string(),
            message: m,
        };
        if header.is_empty() {
            return Err(err("empty file: expected the episodes.csv header".into()));
        }
        let find = |name: &str| {
            header.iter().position(|c| c == name).ok_or_else(|| {
                err(format!("not a forage episodes.csv: no `{name}` column (expected the header of `forage-cli sweep`)"))
            })
        };
        let c = RankColumns {
            challenge: find("challenge")?,
            robots: find("robots")?,
            strategy: find("strategy")?,
            topology: find("topology")?,
            delivered: find("delivered")?,
            mean_degree: find("mean_degree")?,
            rep: find("rep")?,
            header: header.clone(),
        };
        if c.strategy < c.robots {
            return Err(err(
                "not a forage episodes.csv: `strategy` comes before `robots`".into(),
            ));
        }
        Ok(c)
    }

    /// The ranking's part of row `f` at `line` of the file `path`, or why it is refused.
    fn row(&self, path: &str, f: &csv::StringRecord, line: u64) -> Result<RankRow, LabError> {
        let refuse = |i: usize, message: String, allowed: &str| {
            LabError::from(Refusal::new(
                Origin::CsvRow {
                    path: path.to_string(),
                    line,
                },
                &self.header[i],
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
        let robots = whole(self.robots, u64::from(forage_core::limits::MAX_ROBOTS))? as u32;
        let rep = whole(self.rep, crate::limits::MAX_REPS)?;
        Ok(RankRow {
            key: SweepKey {
                challenge: f[self.challenge].to_string(),
                robots,
                grid: f
                    .iter()
                    .take(self.strategy)
                    .skip(self.robots + 1)
                    .map(str::to_string)
                    .collect(),
                strategy: f[self.strategy].to_string(),
                topology: f[self.topology].to_string(),
                rep,
            },
            delivered: num(self.delivered)?,
            mean_degree: num(self.mean_degree)?,
        })
    }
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
    let columns = RankColumns::find(path, rdr.headers().map_err(parse_error)?.clone())?;
    let mut out = Vec::new();
    let mut lines: Vec<u64> = Vec::new();
    let mut failed: Option<LabError> = None;
    let mut f = csv::StringRecord::new();
    while rdr.read_record(&mut f).map_err(parse_error)? {
        let line = f.position().map_or(0, csv::Position::line);
        match columns.row(path, &f, line) {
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
            &columns.header[columns.strategy],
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

/// The rows of the `episodes.csv` file `path` gathered for the ranking ([`RankCells`]), read
/// one at a time: memory for each cell's replicates, not for the rows or the file. A file
/// that does not read whole this way (malformed, foreign, a refused row, two rows of one cell)
/// is read again as text by [`read_rank_rows`], whose error names the first problem, as before.
pub fn gather_rank_cells(path: &Path) -> Result<RankCells, LabError> {
    let shown = path.display().to_string();
    let again = || -> Result<RankCells, LabError> {
        let text = forage_core::files::read_text(path, forage_core::files::TABLE_CAP)
            .map_err(|e| LabError::read(path, e))?;
        let mut cells = RankCells::default();
        for r in read_rank_rows(&shown, &text)? {
            cells.add(r);
        }
        cells.settle();
        Ok(cells)
    };
    let Ok(mut rows) = crate::folder::Rows::open(path) else {
        return again();
    };
    let mut bytes = Vec::new();
    let header = match rows.next_into(&mut bytes) {
        Ok(Some(h)) => h,
        _ => return again(),
    };
    rows.check_fields(header.len());
    let Ok(header) = csv::StringRecord::from_byte_record(header) else {
        return again();
    };
    let Ok(columns) = RankColumns::find(&shown, header) else {
        return again();
    };
    let mut cells = RankCells::default();
    loop {
        bytes.clear();
        let r = match rows.next_into(&mut bytes) {
            Ok(Some(r)) => r,
            Ok(None) => break,
            Err(_) => return again(),
        };
        let line = r.position().map_or(0, csv::Position::line);
        let Ok(f) = csv::StringRecord::from_byte_record(r) else {
            return again();
        };
        match columns.row(&shown, &f, line) {
            Ok(row) => cells.add(row),
            Err(_) => return again(),
        }
    }
    if cells.settle() || cells.rows() == 0 {
        return again();
    }
    Ok(cells)
}

#[cfg(test)]
mod tests;
