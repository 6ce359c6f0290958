//! The Borda result files of a sweep: `borda.md` (per-strategy and overall tables, the cells
//! with their p-values and switching references), `borda.csv` and `borda_cells.csv`; the
//! pure-switching references (MODEL.md §4).

use std::fmt::Write as _;
use std::path::Path;

use forage_core::Schedule;

use crate::error::LabError;
use crate::io::output::write_atomic;
use crate::io::table::to_csv;
use crate::partition::borda::{BordaReport, borda_report_of};
use crate::partition::borda::{RankCells, RankRow, gather_rank_cells};
use crate::partition::grid::GridSpec;

/// One switching reference: (team size, grid values, challenge, delivered).
pub type Reference = (u32, Vec<String>, String, f64);

/// Pure-switching references per (team size, grid values, challenge): `always` while the delay
/// is the short one, `never` otherwise, weighted by the time each delay holds (needs the
/// baselines: `always` and `never` under `constant-short`).
pub fn references(rows: &[RankRow], spec: &GridSpec) -> Vec<Reference> {
    let mut cells = RankCells::default();
    for r in rows {
        cells.add(r.clone());
    }
    references_of(&cells, spec)
}

/// [`references`] of rows gathered per cell.
pub fn references_of(rows: &RankCells, spec: &GridSpec) -> Vec<Reference> {
    let mut out = Vec::new();
    for (robots, grid) in rows.team_cells() {
        let (Some(al), Some(nv)) = (
            rows.baseline_mean("always", robots, &grid),
            rows.baseline_mean("never", robots, &grid),
        ) else {
            continue;
        };
        let Ok(sc) = spec.scenario_for(&grid) else {
            continue;
        };
        let steps = spec.steps.unwrap_or(sc.steps);
        let short = sc.delays.short;
        for ch in &spec.challenges {
            let Ok(sched) = Schedule::from_name(ch, &sc, steps) else {
                continue;
            };
            let v = switching_reference(&sched, steps, short, al, nv);
            out.push((robots, grid.clone(), ch.clone(), v));
        }
    }
    out
}

/// The pure-switching reference of `schedule` over `steps` steps: `always` (mean delivered)
/// while the delay is at most `short`, `never` otherwise, weighted by the steps each piece
/// holds within the episode (a piece from its end on holds none).
pub fn switching_reference(
    schedule: &Schedule,
    steps: u64,
    short: u64,
    always: f64,
    never: f64,
) -> f64 {
    schedule
        .time_shares(steps)
        .iter()
        .map(|&(d, n)| n as f64 / steps as f64 * if d <= short { always } else { never })
        .sum()
}

/// Ranks the sweep folder `dir`'s `episodes.csv` and writes `borda.md`, `borda.csv` and
/// `borda_cells.csv` there (and `grid_effects.md` / `.csv` for a sweep with `--grid`
/// dimensions); returns the Borda Markdown. The rows are read one at a time
/// ([`gather_rank_cells`]).
pub fn rank_and_write(
    dir: &Path,
    spec: &GridSpec,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    crate::limits::check_bootstrap(bootstrap)?;
    crate::limits::check_points(points)?;
    let path = dir.join("episodes.csv");
    let rows = gather_rank_cells(&path)?;
    let report = borda_report_of(&rows, bootstrap, spec.seed, points, &spec.candidate_order());
    let refs = references_of(&rows, spec);
    drop(rows);
    let md = render(&report, &refs);
    write_borda(dir, &report)?;
    write_atomic(&dir.join("borda.md"), md.as_bytes())?;
    crate::partition::grid_effects::write(dir, spec)?;
    Ok(md)
}

/// The Borda Markdown of an `episodes.csv` (finished or partial), with the switching
/// references when the folder's `grid.json` is beside it.
pub fn borda_of_file(
    episodes: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    crate::limits::check_bootstrap(bootstrap)?;
    crate::limits::check_points(points)?;
    let rows = gather_rank_cells(episodes)?;
    let grid_file = episodes
        .parent()
        .unwrap_or(Path::new("."))
        .join("grid.json");
    let spec: Option<GridSpec> =
        forage_core::files::read_text(&grid_file, forage_core::files::TEXT_CAP)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
    let seed = spec.as_ref().map(|s| s.seed).unwrap_or(2026);
    // Without the grid, the candidates in the order they first appear in the file.
    let order = match &spec {
        Some(s) => s.candidate_order(),
        None => rows.candidates_seen().to_vec(),
    };
    let report = borda_report_of(&rows, bootstrap, seed, points, &order);
    let refs = spec
        .as_ref()
        .map(|s| references_of(&rows, s))
        .unwrap_or_default();
    Ok(render(&report, &refs))
}

/// Rank columns of the tables: at least five (the thesis's tables), more when more candidates
/// were ranked, so that no rank is dropped.
fn rank_columns(report: &BordaReport) -> usize {
    report
        .per_strategy
        .iter()
        .map(|(_, t, _)| t)
        .chain(std::iter::once(&report.overall.0))
        .flat_map(|t| t.iter().map(|s| s.rank_counts.len()))
        .max()
        .unwrap_or(0)
        .max(5)
}

/// The name of rank column `i` (0-based) in `borda.csv`: first ... tenth, then `rank_N`.
fn rank_word(i: usize) -> String {
    const WORDS: [&str; 10] = [
        "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
        "tenth",
    ];
    WORDS
        .get(i)
        .map_or_else(|| format!("rank_{}", i + 1), |w| (*w).to_string())
}

/// The ordinal of rank `i` (0-based) in `borda.md`: 1st, 2nd, 3rd, 4th, ..., 11th, 12th, 21st.
fn ordinal(i: usize) -> String {
    let n = i + 1;
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// Writes `borda.csv` (the tables) and `borda_cells.csv` (every ranked cell) into `out`.
pub fn write_borda(out: &Path, report: &BordaReport) -> Result<(), LabError> {
    let ranks = rank_columns(report);
    let mut table: Vec<Vec<String>> = vec![
        ["strategy", "topology"]
            .into_iter()
            .map(String::from)
            .chain((0..ranks).map(rank_word))
            .chain(["points".into(), "links_held".into()])
            .collect(),
    ];
    let tables = report
        .per_strategy
        .iter()
        .map(|(s, t, _)| (s.as_str(), t))
        .chain(std::iter::once(("all", &report.overall.0)));
    for (strategy, standings) in tables {
        for s in standings {
            let mut row = vec![strategy.to_string(), s.candidate.clone()];
            row.extend((0..ranks).map(|i| s.rank_counts.get(i).copied().unwrap_or(0).to_string()));
            row.extend([s.points.to_string(), s.cost.to_string()]);
            table.push(row);
        }
    }
    let path = out.join("borda.csv");
    write_atomic(&path, &to_csv(table).map_err(|e| LabError::io(&path, e))?)?;
    let mut cells: Vec<Vec<String>> = vec![
        [
            "strategy",
            "robots",
            "grid",
            "challenge",
            "rank",
            "topology",
            "mean_delivered",
            "links_held",
            "reps",
        ]
        .map(String::from)
        .into(),
    ];
    for c in &report.cells {
        for (i, (t, m, cost, n)) in c.ranked.iter().enumerate() {
            cells.push(vec![
                c.strategy.clone(),
                c.robots.to_string(),
                c.grid.join(";"),
                c.challenge.clone(),
                (i + 1).to_string(),
                t.clone(),
                m.to_string(),
                cost.to_string(),
                n.to_string(),
            ]);
        }
    }
    let path = out.join("borda_cells.csv");
    write_atomic(&path, &to_csv(cells).map_err(|e| LabError::io(&path, e))?)
}

/// The Borda tables and the cells as Markdown.
pub fn render(report: &BordaReport, refs: &[Reference]) -> String {
    let ranks = rank_columns(report);
    let mut s = String::new();
    let tables = report
        .per_strategy
        .iter()
        .map(|(n, t, b)| (n.as_str(), t, *b))
        .chain(std::iter::once((
            "all strategies",
            &report.overall.0,
            report.overall.1,
        )));
    for (strategy, table, share) in tables {
        let _ = writeln!(s, "\n### Borda ranking: {strategy}\n");
        let ordinals: Vec<String> = (0..ranks).map(ordinal).collect();
        let _ = writeln!(
            s,
            "| structure | {} | points | links held |",
            ordinals.join(" | ")
        );
        let _ = writeln!(s, "|---|{}---|---|", "---|".repeat(ranks));
        for st in table {
            let counts: Vec<String> = (0..ranks)
                .map(|i| st.rank_counts.get(i).copied().unwrap_or(0).to_string())
                .collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.1} |",
                st.candidate,
                counts.join(" | "),
                st.points,
                st.cost
            );
        }
        if let Some(w) = table.first() {
            let _ = writeln!(
                s,
                "\nwinner ({strategy}): {} with {} points; still wins in {:.1}% of bootstrap resamples",
                w.candidate,
                w.points,
                100.0 * share
            );
        }
    }
    let _ = writeln!(
        s,
        "\n### Cells (mean delivered; p-values first vs second: paired t, Welch t)\n"
    );
    for c in &report.cells {
        let ranked: Vec<String> = c
            .ranked
            .iter()
            .map(|(t, m, _, _)| format!("{t} {m:.1}"))
            .collect();
        let p = |t: &Option<crate::stats::TTest>| {
            t.as_ref()
                .map(|t| format!("{:.3}", t.p))
                .unwrap_or_else(|| "-".into())
        };
        let grid = if c.grid.is_empty() {
            String::new()
        } else {
            format!(" [{}]", c.grid.join(";"))
        };
        let reference = refs
            .iter()
            .find(|r| r.0 == c.robots && r.1 == c.grid && r.2 == c.challenge)
            .map(|r| format!(" | switching reference {:.1}", r.3))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "- {} {} robots {}{grid}: {} | p paired {} Welch {}{reference}",
            c.strategy,
            c.robots,
            c.challenge,
            ranked.join(" > "),
            p(&c.paired),
            p(&c.welch)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_names() {
        let o: Vec<String> = [0, 1, 2, 3, 10, 11, 12, 20, 21, 22, 110]
            .map(ordinal)
            .into();
        assert_eq!(
            o,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd", "111th"
            ]
        );
        assert_eq!(rank_word(0), "first");
        assert_eq!(rank_word(9), "tenth");
        assert_eq!(rank_word(10), "rank_11");
    }
}
