//! A table of an experiment laid out from its rows (each a map from a dimension or measure to
//! its field, as `episodes.csv` writes it): the grid of a measure's statistic, the best
//! candidates per cell, places and Borda points over contests, every candidate ranked. Values
//! of a dimension come in the order the experiment lists them (numbers ascending).

use std::collections::BTreeMap;

use super::experiment::{Candidates, CellFormat, Layout, OneOrMany, TableSpec, Test};
use crate::partition::borda::{Entry, borda, default_points, rank_cell};
use crate::stats::{paired_t, welch_t};

/// One row of an experiment's results: dimension or measure name to its field.
pub type Row = BTreeMap<String, String>;

/// One cell: its text, and the number a reference value is compared with.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// What the table shows.
    pub text: String,
    /// The cell's number (a mean, a count, the first candidate's mean, points).
    pub value: Option<f64>,
    /// Its sample sd, where it has one.
    pub sd: Option<f64>,
    /// The rows behind it.
    pub n: usize,
}

impl Cell {
    fn empty() -> Cell {
        Cell {
            text: "-".into(),
            value: None,
            sd: None,
            n: 0,
        }
    }

    fn count(k: f64) -> Cell {
        Cell {
            text: format!("{k}"),
            value: Some(k),
            sd: None,
            n: 1,
        }
    }
}

/// A laid-out table.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// Its file name and reference key.
    pub name: String,
    /// Its heading.
    pub title: String,
    /// The names of the row dimensions (the first columns).
    pub row_header: Vec<String>,
    /// The column labels.
    pub columns: Vec<String>,
    /// Each row: its dimension values and its cells.
    pub rows: Vec<(Vec<String>, Vec<Cell>)>,
    /// Lines under the table.
    pub notes: Vec<String>,
}

/// The order of each dimension's values: as the experiment lists them.
pub type Orders = BTreeMap<String, Vec<String>>;

/// Sorts `values` of `dim`: by position in the experiment's order, numbers ascending, then by
/// name.
fn sort_values(values: &mut [String], dim: &str, orders: &Orders) {
    let order = orders.get(dim).cloned().unwrap_or_default();
    values.sort_by(|a, b| {
        let pos = |v: &str| order.iter().position(|o| o == v).unwrap_or(order.len());
        let num = |v: &str| v.parse::<f64>().ok();
        pos(a).cmp(&pos(b)).then_with(|| match (num(a), num(b)) {
            (Some(x), Some(y)) => x.total_cmp(&y),
            _ => a.cmp(b),
        })
    });
}

/// Whether `row` passes `filter`, leaving out the dimensions in `skip`.
fn passes(row: &Row, filter: &BTreeMap<String, OneOrMany>, skip: &[String]) -> bool {
    filter.iter().all(|(k, v)| {
        skip.contains(k)
            || row
                .get(k)
                .is_some_and(|x| v.values().iter().any(|w| w == x))
    })
}

/// The distinct combinations of `dims` in `rows`, sorted dimension by dimension.
fn combos(rows: &[&Row], dims: &[String], orders: &Orders) -> Vec<Vec<String>> {
    let per_dim: Vec<Vec<String>> = dims
        .iter()
        .map(|d| {
            let mut v: Vec<String> = Vec::new();
            for r in rows {
                let x = r.get(d).cloned().unwrap_or_default();
                if !v.contains(&x) {
                    v.push(x);
                }
            }
            sort_values(&mut v, d, orders);
            v
        })
        .collect();
    let mut seen: Vec<Vec<String>> = Vec::new();
    for r in rows {
        let c: Vec<String> = dims
            .iter()
            .map(|d| r.get(d).cloned().unwrap_or_default())
            .collect();
        if !seen.contains(&c) {
            seen.push(c);
        }
    }
    let rank = |c: &Vec<String>| -> Vec<usize> {
        c.iter()
            .zip(per_dim.iter())
            .map(|(x, vs)| vs.iter().position(|v| v == x).unwrap_or(0))
            .collect()
    };
    seen.sort_by_key(|c| rank(c));
    seen
}

fn of<'a>(rows: &[&'a Row], dims: &[String], combo: &[String]) -> Vec<&'a Row> {
    rows.iter()
        .filter(|r| {
            dims.iter()
                .zip(combo)
                .all(|(d, v)| r.get(d).map(String::as_str).unwrap_or_default() == v)
        })
        .copied()
        .collect()
}

fn number(r: &Row, measure: &str) -> Option<f64> {
    r.get(measure)
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|x| x.is_finite())
}

fn mean_sd(xs: &[f64]) -> (f64, f64) {
    crate::batch::mean_sd(xs)
}

/// Two-sided 97.5% point of Student's t with `df` degrees of freedom (bisection on the CDF).
fn t975(df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 100.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if crate::stats::student_t_cdf(mid, df) < 0.975 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The statistic `format` of `measure` over `rows` (`se` for value-se).
fn stat(rows: &[&Row], measure: &str, format: CellFormat, se: Option<&str>, d: usize) -> Cell {
    let xs: Vec<f64> = rows.iter().filter_map(|r| number(r, measure)).collect();
    if format == CellFormat::Present {
        if rows.is_empty() {
            return Cell::empty();
        }
        let k = xs.len();
        let text = if k == 0 {
            format!("0/{}", rows.len())
        } else {
            format!("{k}/{} ({:.d$})", rows.len(), mean_sd(&xs).0)
        };
        return Cell {
            text,
            value: Some(k as f64 / rows.len() as f64),
            sd: None,
            n: rows.len(),
        };
    }
    if xs.is_empty() {
        return Cell::empty();
    }
    let (m, sd) = mean_sd(&xs);
    let n = xs.len();
    let text = match format {
        CellFormat::Mean | CellFormat::Present => format!("{m:.d$}"),
        CellFormat::MeanSd if n > 1 => format!("{m:.d$} ({sd:.d$})"),
        CellFormat::MeanSd => format!("{m:.d$}"),
        CellFormat::MeanCi if n > 1 => {
            let h = t975((n - 1) as f64) * sd / (n as f64).sqrt();
            format!("{m:.d$} [{:.d$}, {:.d$}]", m - h, m + h)
        }
        CellFormat::MeanCi => format!("{m:.d$}"),
        CellFormat::ValueSe => {
            let ses: Vec<f64> = rows
                .iter()
                .filter_map(|r| se.and_then(|s| number(r, s)))
                .collect();
            if ses.is_empty() {
                format!("{m:.d$}")
            } else {
                format!("{m:.d$} (SE {:.d$})", mean_sd(&ses).0)
            }
        }
    };
    Cell {
        text,
        value: Some(m),
        sd: (n > 1).then_some(sd),
        n,
    }
}

/// A candidate's cost, the Borda tie-break (the cheaper first).
enum Cost {
    /// A column of the rows.
    Column(String),
    /// The links the team holds, mean_degree * robots / 2 (the sweep's Borda ranking's).
    LinksHeld,
    /// None.
    Zero,
}

impl Cost {
    fn of(&self, r: &Row) -> Option<f64> {
        match self {
            Cost::Column(c) => number(r, c),
            Cost::LinksHeld => Some(number(r, "mean_degree")? * number(r, "robots")? / 2.0),
            Cost::Zero => Some(0.0),
        }
    }
}

/// The ranking context of a table: its candidates (label and rows) among `rows` (the table's
/// filtered rows) and `all` (every row, for candidates exempt from a filter dimension).
struct Ranking<'a> {
    candidates: Vec<(String, Vec<&'a Row>)>,
    cost: Cost,
    measure: String,
    order: Vec<String>,
}

impl<'a> Ranking<'a> {
    fn new(t: &TableSpec, rows: &[&'a Row], all: &'a [Row], orders: &Orders) -> Ranking<'a> {
        let measure = t.measure.clone().unwrap_or_default();
        let has = |c: &str| all.first().is_some_and(|r| r.contains_key(c));
        let cost = match &t.cost {
            Some(c) => Cost::Column(c.clone()),
            None if has("mean_degree") && has("robots") => Cost::LinksHeld,
            None => Cost::Zero,
        };
        let candidates: Vec<(String, Vec<&Row>)> = match t.candidates.as_ref() {
            Some(Candidates::Dimension(d)) => {
                let mut vals: Vec<String> = Vec::new();
                for r in rows {
                    if let Some(v) = r.get(d)
                        && !vals.contains(v)
                    {
                        vals.push(v.clone());
                    }
                }
                sort_values(&mut vals, d, orders);
                vals.into_iter()
                    .map(|v| {
                        let mine = rows
                            .iter()
                            .filter(|r| r.get(d) == Some(&v))
                            .copied()
                            .collect();
                        (v, mine)
                    })
                    .collect()
            }
            Some(Candidates::Named(list)) => list
                .iter()
                .map(|c| {
                    let mine = all
                        .iter()
                        .filter(|r| passes(r, &t.filter, &c.across) && passes(r, &c.filter, &[]))
                        .collect();
                    (c.label.clone(), mine)
                })
                .collect(),
            None => Vec::new(),
        };
        let order = candidates.iter().map(|(l, _)| l.clone()).collect();
        Ranking {
            candidates,
            cost,
            measure,
            order,
        }
    }

    /// Each candidate's rows in a contest given by `dims` = `combo` (dimensions a candidate is
    /// exempt from are matched too: an exempt dimension is never a contest's).
    fn contest(&self, dims: &[String], combo: &[String]) -> Vec<(String, Vec<&'a Row>)> {
        self.candidates
            .iter()
            .map(|(l, rs)| (l.clone(), of(rs, dims, combo)))
            .collect()
    }

    /// The entries of a contest (candidates without rows left out).
    fn entries(&self, contest: &[(String, Vec<&Row>)]) -> Vec<Entry> {
        contest
            .iter()
            .filter(|(_, rs)| rs.iter().any(|r| number(r, &self.measure).is_some()))
            .map(|(l, rs)| {
                let xs: Vec<f64> = rs.iter().filter_map(|r| number(r, &self.measure)).collect();
                let cost: Vec<f64> = rs.iter().filter_map(|r| self.cost.of(r)).collect();
                Entry {
                    candidate: l.clone(),
                    mean: mean_sd(&xs).0,
                    cost: if cost.is_empty() {
                        0.0
                    } else {
                        mean_sd(&cost).0
                    },
                }
            })
            .collect()
    }

    fn order(&self) -> Vec<&str> {
        self.order.iter().map(String::as_str).collect()
    }

    /// The measure's values of candidate `label` in `contest`, by replicate.
    fn by_rep(&self, contest: &[(String, Vec<&Row>)], label: &str) -> Vec<f64> {
        let mut rs: Vec<(u64, f64)> = contest
            .iter()
            .filter(|(l, _)| l == label)
            .flat_map(|(_, rs)| rs.iter())
            .filter_map(|r| {
                let rep = r
                    .get("rep")
                    .and_then(|s| s.parse::<u64>().ok())
                    .unwrap_or(0);
                number(r, &self.measure).map(|x| (rep, x))
            })
            .collect();
        rs.sort_by_key(|(rep, _)| *rep);
        rs.into_iter().map(|(_, x)| x).collect()
    }
}

/// Lays out table `t` of `all` rows; `orders` orders dimension values, `points` are the Borda
/// points by rank (the thesis's for the number of candidates when `None`).
pub fn lay_out(t: &TableSpec, all: &[Row], orders: &Orders, points: Option<&[f64]>) -> Rendered {
    let rows: Vec<&Row> = all.iter().filter(|r| passes(r, &t.filter, &[])).collect();
    let d = t.digits;
    let mut out = Rendered {
        name: t.name.clone(),
        title: t.title.clone(),
        row_header: t.rows.clone(),
        columns: Vec::new(),
        rows: Vec::new(),
        notes: t.notes.clone(),
    };
    match t.layout {
        Layout::Grid => {
            let measures: Vec<String> = match &t.measure {
                Some(m) => vec![m.clone()],
                None => t.measures.clone(),
            };
            let cols = combos(&rows, &t.columns, orders);
            for c in &cols {
                for m in &measures {
                    let mut label = c.join(" / ");
                    if measures.len() > 1 {
                        if !label.is_empty() {
                            label.push_str(" / ");
                        }
                        label.push_str(m);
                    }
                    if label.is_empty() {
                        label = m.clone();
                    }
                    out.columns.push(label);
                }
            }
            for rc in combos(&rows, &t.rows, orders) {
                let mine = of(&rows, &t.rows, &rc);
                let mut cells = Vec::new();
                for c in &cols {
                    let cell_rows = of(&mine, &t.columns, c);
                    for m in &measures {
                        cells.push(stat(&cell_rows, m, t.cell, t.se.as_deref(), d));
                    }
                }
                out.rows.push((rc, cells));
            }
        }
        Layout::Best | Layout::Ranked => {
            let rk = Ranking::new(t, &rows, all, orders);
            let cols = combos(&rows, &t.columns, orders);
            out.columns = cols.iter().map(|c| c.join(" / ")).collect();
            let mut contests = Vec::new();
            let dims: Vec<String> = t.rows.iter().chain(&t.columns).cloned().collect();
            for rc in combos(&rows, &t.rows, orders) {
                let mut cells = Vec::new();
                for c in &cols {
                    let combo: Vec<String> = rc.iter().chain(c).cloned().collect();
                    let contest = rk.contest(&dims, &combo);
                    let entries = rk.entries(&contest);
                    contests.push(entries.clone());
                    cells.push(ranking_cell(t, &rk, &contest, &entries, d));
                }
                out.rows.push((rc, cells));
            }
            if t.layout == Layout::Ranked {
                let n = rk.candidates.len();
                let pts = points.map_or_else(|| default_points(n), <[f64]>::to_vec);
                let standings = borda(&contests, Some(&pts), &rk.order());
                let list: Vec<String> = standings
                    .iter()
                    .map(|s| format!("{} {}", s.candidate, s.points))
                    .collect();
                out.notes.insert(
                    0,
                    format!(
                        "Borda points ({} by rank, over the {} cells): {}",
                        points_text(&pts),
                        contests.len(),
                        list.join(", ")
                    ),
                );
            }
        }
        Layout::Places | Layout::Points => {
            let rk = Ranking::new(t, &rows, all, orders);
            let n = rk.candidates.len();
            let pts = points.map_or_else(|| default_points(n), <[f64]>::to_vec);
            let places = t.best.unwrap_or(3).min(n.max(1));
            let groups: Vec<Vec<String>> = match &t.group {
                Some(g) => combos(&rows, std::slice::from_ref(g), orders),
                None => vec![Vec::new()],
            };
            let gdims: Vec<String> = t.group.iter().cloned().collect();
            let ranks = (1..=places).map(ordinal);
            if t.layout == Layout::Places {
                out.row_header = vec!["candidate".into()];
                out.columns = ranks.chain(["points".to_string()]).collect();
            } else {
                out.row_header = vec![t.group.clone().unwrap_or_default(), "candidate".into()];
                out.columns = ["points".to_string()]
                    .into_iter()
                    .chain(ranks)
                    .chain(["links held".to_string()])
                    .collect();
            }
            for g in &groups {
                let in_group = of(&rows, &gdims, g);
                let dims: Vec<String> = gdims.iter().chain(&t.over).cloned().collect();
                let mut contests = Vec::new();
                for oc in combos(&in_group, &t.over, orders) {
                    let combo: Vec<String> = g.iter().chain(&oc).cloned().collect();
                    let entries = rk.entries(&rk.contest(&dims, &combo));
                    if !entries.is_empty() {
                        contests.push(entries);
                    }
                }
                for s in borda(&contests, Some(&pts), &rk.order()) {
                    let counts = (0..places).map(|i| {
                        Cell::count(f64::from(s.rank_counts.get(i).copied().unwrap_or(0)))
                    });
                    let points = Cell::count(s.points);
                    let cells: Vec<Cell> = if t.layout == Layout::Places {
                        counts.chain([points]).collect()
                    } else {
                        let links = Cell {
                            text: format!("{:.d$}", s.cost),
                            value: Some(s.cost),
                            sd: None,
                            n: contests.len(),
                        };
                        [points].into_iter().chain(counts).chain([links]).collect()
                    };
                    let mut label = g.clone();
                    label.push(s.candidate.clone());
                    out.rows.push((label, cells));
                }
                if t.layout == Layout::Places {
                    out.notes.insert(
                        0,
                        format!(
                            "Places and Borda points ({} by rank) over {} contests (each a combination of {})",
                            points_text(&pts),
                            contests.len(),
                            t.over.join(", ")
                        ),
                    );
                }
            }
            if t.layout == Layout::Points {
                out.notes.insert(
                    0,
                    format!(
                        "Borda points ({} by rank) summed over the contests of each {} (each a combination of {}); links held: the team's links (mean degree x robots / 2), averaged over the contests",
                        points_text(&pts),
                        t.group.clone().unwrap_or_default(),
                        t.over.join(", ")
                    ),
                );
            }
        }
        Layout::Optimum => {}
    }
    out
}

fn ordinal(i: usize) -> String {
    match i {
        1 => "1st".into(),
        2 => "2nd".into(),
        3 => "3rd".into(),
        n => format!("{n}th"),
    }
}

fn points_text(p: &[f64]) -> String {
    p.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join("/")
}

/// A best or ranked cell: the candidates best first with their means, and the tests asked.
fn ranking_cell(
    t: &TableSpec,
    rk: &Ranking<'_>,
    contest: &[(String, Vec<&Row>)],
    entries: &[Entry],
    d: usize,
) -> Cell {
    if entries.is_empty() {
        return Cell::empty();
    }
    let ranked = rank_cell(entries, &rk.order());
    let shown = match t.layout {
        Layout::Best => t.best.unwrap_or(3),
        _ => ranked.len(),
    };
    let parts: Vec<String> = ranked
        .iter()
        .take(shown)
        .enumerate()
        .map(|(k, &i)| {
            let e = &entries[i];
            if t.layout == Layout::Ranked {
                format!("{}. {} {:.d$}", k + 1, e.candidate, e.mean)
            } else {
                format!("{} {:.d$}", e.candidate, e.mean)
            }
        })
        .collect();
    let mut text = parts.join(if t.layout == Layout::Ranked {
        "; "
    } else {
        ", "
    });
    if let [first, second, ..] = ranked[..] {
        let a = rk.by_rep(contest, &entries[first].candidate);
        let b = rk.by_rep(contest, &entries[second].candidate);
        for test in &t.tests {
            let (name, r) = match test {
                Test::Paired => (
                    "paired",
                    (a.len() == b.len()).then(|| paired_t(&a, &b)).flatten(),
                ),
                Test::Welch => ("Welch", welch_t(&a, &b)),
            };
            match r {
                Some(r) => text.push_str(&format!(" ({name} p {:.3})", r.p)),
                None => text.push_str(&format!(" ({name} p -)")),
            }
        }
    }
    let first = &entries[ranked[0]];
    Cell {
        text,
        value: Some(first.mean),
        sd: None,
        n: contest.iter().map(|(_, r)| r.len()).sum(),
    }
}
