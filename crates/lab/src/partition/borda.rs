//! Borda count over cells (MODEL.md §4): in each cell the candidates (communication structures)
//! are ranked by mean delivered objects (unrounded), ties broken by cost (mean links held, the
//! more expensive loses) and then by a fixed order; points by rank are summed over the cells,
//! and point totals are tied-broken the same way.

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

#[cfg(test)]
mod tests;
