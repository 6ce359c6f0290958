//! The curves' files: a CSV (one row per curve and team size, read back by `forage-cli
//! optimum`) and a Markdown report (one table per curve, then a summary: optimal team size at
//! a level, inflection, concavity exceptions). Written whole through [`crate::io::output`]; read
//! through [`crate::io::table`], every value checked, errors naming the file and the line.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::allocation::curves::{Curve, CurveKey, Curves, check_level};
use crate::error::LabError;
use crate::io::output::{distinct_outputs, output_target, write_atomic};
use crate::io::table::{Table, complete, to_csv};

/// The header of a curves CSV. `kind` is `rate` (then `curve` is the rate in percent) or
/// `label` (then `curve` is the label); `first_period` is the same on every row.
pub const CURVE_COLUMNS: [&str; 9] = [
    "kind",
    "curve",
    "robots",
    "f_mean",
    "f_se",
    "s_mean",
    "s_se",
    "n",
    "first_period",
];

/// The curves as CSV: the header, then every curve's points in order. Numbers are written in
/// full (Rust's shortest round-trip form), so reading them back gives the same values.
pub fn curves_csv(curves: &Curves) -> Result<Vec<u8>, csv::Error> {
    let header = CURVE_COLUMNS.map(String::from).to_vec();
    let rows = curves.curves.iter().flat_map(|c| {
        let (kind, name) = c.key.csv_fields();
        c.points.iter().map(move |p| {
            vec![
                kind.to_string(),
                name.clone(),
                p.robots.to_string(),
                p.f_mean.to_string(),
                p.f_se.to_string(),
                p.s_mean.to_string(),
                p.s_se.to_string(),
                p.n.to_string(),
                curves.first_period.to_string(),
            ]
        })
    });
    to_csv(std::iter::once(header).chain(rows))
}

/// A Markdown table cell: `|` escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The curves as Markdown: per curve a table of f and s with their SEs, then a summary table
/// of the optimal team size at `level`, the inflection and the concavity exceptions.
pub fn curves_markdown(curves: &Curves, level: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Diminishing returns\n\nf(r): objects per period, periods {} to the last, mean over replicates; \
         s(r) = f(r) - f(r - 1) with f(0) = 0; SE = standard error over replicates.",
        curves.first_period
    );
    for c in &curves.curves {
        let _ = writeln!(s, "\n### {}\n", cell(&c.key.to_string()));
        let _ = writeln!(s, "| robots | f | SE | s | SE | n |");
        let _ = writeln!(s, "|---:|---:|---:|---:|---:|---:|");
        for p in &c.points {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {} |",
                p.robots, p.f_mean, p.f_se, p.s_mean, p.s_se, p.n
            );
        }
    }
    let _ = writeln!(s, "\n### Summary at level {level} objects per period\n");
    let _ = writeln!(
        s,
        "| curve | optimal team size (largest r with s(r) >= {level}) | inflection (largest s) | concavity exceptions: r where s(r+1) > s(r) + 2 SE |"
    );
    let _ = writeln!(s, "|---|---:|---:|---|");
    let or_none = |x: Option<u32>| x.map_or("none".to_string(), |r| r.to_string());
    for c in &curves.curves {
        let bumps: Vec<String> = c
            .concavity_exceptions()
            .iter()
            .map(|b| format!("{} (rise {:.3}, SE {:.3})", b.robots, b.rise, b.se))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            cell(&c.key.to_string()),
            or_none(c.optimal_size(level)),
            or_none(c.inflection()),
            if bumps.is_empty() {
                "none".to_string()
            } else {
                bumps.join("; ")
            }
        );
    }
    s
}

/// Writes the curves CSV to `csv` and, when given, the Markdown report (at `level`) to
/// `markdown`, each atomically. Both paths are checked before either is written.
pub fn write_curves(
    csv: &Path,
    markdown: Option<&Path>,
    curves: &Curves,
    level: f64,
) -> Result<(), LabError> {
    check_level(level)?;
    output_target(csv)?;
    if let Some(md) = markdown {
        output_target(md)?;
        distinct_outputs(&[("curves CSV", csv), ("curves Markdown", md)])?;
    }
    write_atomic(csv, &curves_csv(curves).map_err(|e| LabError::io(csv, e))?)?;
    if let Some(md) = markdown {
        write_atomic(md, curves_markdown(curves, level).as_bytes())?;
    }
    Ok(())
}

/// Reads the curves CSV `path` ([`parse_curves`]).
pub fn read_curves(path: &Path) -> Result<Curves, LabError> {
    let text = forage_core::files::read_text(path, forage_core::files::TABLE_CAP)
        .map_err(|e| LabError::read(path, e))?;
    parse_curves(&path.display().to_string(), &text)
}

/// The points of one curve as read: (line, robots, f_mean, f_se, s_mean, s_se, n).
type ReadPoint = (u64, u32, f64, f64, f64, f64, usize);

/// Parses a curves CSV (named `path` in errors). Refused, naming the line: a header other
/// than [`CURVE_COLUMNS`]; a row with another field count, or a last row without its line
/// break (a cut file: curves files are written whole); a `kind` other than `rate` or `label`;
/// numbers that do not parse, are not finite, or SEs below 0; `n` or `first_period` 0, or
/// `first_period` not the same on every row; a curve whose team sizes are not 1, 2, ... in
/// order; an `s_mean` or `s_se` that is not what `f_mean` and `f_se` give (module docs of
/// [`crate::allocation::curves`]); a file without rows.
pub fn parse_curves(path: &str, text: &str) -> Result<Curves, LabError> {
    let err = |message: String| LabError::Content {
        path: path.to_string(),
        message,
    };
    let whole = complete(text);
    if whole.len() != text.len() {
        let line = whole.matches('\n').count() + 1;
        return Err(err(format!(
            "line {line}: the last row does not end with a line break (a cut file; curves files are written whole)"
        )));
    }
    let table = Table::parse(path, text)?;
    if table.header.iter().ne(CURVE_COLUMNS) {
        return Err(err(format!(
            "not a forage curves file: the header is {:?}; expected {}",
            table.header.iter().collect::<Vec<_>>().join(","),
            CURVE_COLUMNS.join(",")
        )));
    }
    let mut first_period = None;
    let mut read: BTreeMap<CurveKey, Vec<ReadPoint>> = BTreeMap::new();
    for row in &table.rows {
        let line = row.position().map_or(0, csv::Position::line);
        let at = |m: String| err(format!("line {line}: {m}"));
        let field = |i: usize| row.get(i).unwrap_or_default();
        let whole_number = |i: usize| {
            field(i).parse::<u64>().map_err(|_| {
                at(format!(
                    "`{}` = {:?} is not a whole number",
                    CURVE_COLUMNS[i],
                    field(i)
                ))
            })
        };
        let number = |i: usize, least: f64| {
            let x = field(i).parse::<f64>().ok().filter(|x| x.is_finite());
            match x {
                Some(x) if x >= least => Ok(x),
                _ => Err(at(format!(
                    "`{}` = {:?} is not a finite number{}",
                    CURVE_COLUMNS[i],
                    field(i),
                    if least == 0.0 { " >= 0" } else { "" }
                ))),
            }
        };
        let key = match field(0) {
            "rate" => CurveKey::Rate(
                u32::try_from(whole_number(1)?)
                    .map_err(|_| at(format!("rate {} is too large", field(1))))?,
            ),
            "label" => CurveKey::Label(field(1).to_string()),
            other => {
                return Err(at(format!("`kind` = {other:?} is not one of rate, label")));
            }
        };
        let robots = u32::try_from(whole_number(2)?)
            .map_err(|_| at(format!("{} robots is too many", field(2))))?;
        let (n, first) = (whole_number(7)?, whole_number(8)?);
        if n == 0 || first == 0 {
            return Err(at("`n` and `first_period` must be at least 1".into()));
        }
        let first = usize::try_from(first).map_err(|_| at("`first_period` is too large".into()))?;
        if *first_period.get_or_insert(first) != first {
            return Err(at(format!(
                "`first_period` = {first}, but an earlier row has {}",
                first_period.unwrap_or(first)
            )));
        }
        let points = read.entry(key.clone()).or_default();
        if usize::try_from(robots).ok() != Some(points.len() + 1) {
            return Err(at(format!(
                "team size {robots} of {key} where {} was expected (team sizes 1, 2, ... in order)",
                points.len() + 1
            )));
        }
        points.push((
            line,
            robots,
            number(3, f64::NEG_INFINITY)?,
            number(4, 0.0)?,
            number(5, f64::NEG_INFINITY)?,
            number(6, 0.0)?,
            usize::try_from(n).unwrap_or(usize::MAX),
        ));
    }
    let first_period = first_period
        .ok_or_else(|| err("has no rows: a curves file holds at least one curve".into()))?;
    let mut curves = Vec::with_capacity(read.len());
    for (key, points) in read {
        let f: Vec<(f64, f64, usize)> = points.iter().map(|p| (p.2, p.3, p.6)).collect();
        let curve = Curve::from_f(key, &f);
        for (p, q) in points.iter().zip(&curve.points) {
            let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
            if !near(p.4, q.s_mean) || !near(p.5, q.s_se) {
                return Err(err(format!(
                    "line {}: s_mean, s_se = {}, {} are not what f gives: {}, {} (s(r) = f(r) - f(r - 1), SE in quadrature)",
                    p.0, p.4, p.5, q.s_mean, q.s_se
                )));
            }
        }
        curves.push(curve);
    }
    Ok(Curves {
        first_period,
        curves,
    })
}

#[cfg(test)]
mod tests;
