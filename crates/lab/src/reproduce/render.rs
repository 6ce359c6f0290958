//! A laid-out table as Markdown (the report's) and as a long CSV (one line per cell: the row's
//! dimensions, the column, the number, its sd and n, and the text), each with the reference
//! values beside forage's when a reference file was given.

use super::layout::Rendered;
use super::reference::Against;
use crate::error::LabError;

fn escape(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The table as Markdown: its heading, the grid, its notes, and the comparison with the
/// reference values if any.
pub fn markdown(t: &Rendered, against: Option<&Against>) -> String {
    let mut s = format!("### {}\n\n", t.title);
    if t.rows.is_empty() {
        s.push_str("(no rows)\n");
    } else {
        let header: Vec<String> = t
            .row_header
            .iter()
            .chain(&t.columns)
            .map(|h| escape(h))
            .collect();
        s.push_str(&format!("| {} |\n", header.join(" | ")));
        let align: Vec<&str> = t
            .row_header
            .iter()
            .map(|_| "---")
            .chain(t.columns.iter().map(|_| "---:"))
            .collect();
        s.push_str(&format!("|{}|\n", align.join("|")));
        for (label, cells) in &t.rows {
            let fields: Vec<String> = label
                .iter()
                .map(|l| escape(l))
                .chain(cells.iter().map(|c| escape(&c.text)))
                .collect();
            s.push_str(&format!("| {} |\n", fields.join(" | ")));
        }
    }
    if !t.notes.is_empty() {
        s.push('\n');
        for n in &t.notes {
            s.push_str(&format!("{n}\n"));
        }
    }
    if let Some(a) = against {
        s.push_str(&format!(
            "\nAgainst the reference ({}):\n\n| row | column | forage | reference | ratio | within |\n|---|---|---:|---:|---:|---|\n",
            escape(&a.source)
        ));
        for l in &a.lines {
            let forage = l.forage.map_or("-".to_string(), |x| format!("{x:.3}"));
            let reference = match l.sd {
                Some(sd) => format!("{:.3} ({sd:.3})", l.mean),
                None => format!("{:.3}", l.mean),
            };
            let ratio = l.ratio.map_or("-".to_string(), |x| format!("{x:.3}"));
            let within = match l.within {
                Some(true) => format!("yes (±{}%)", percent(l.tolerance)),
                Some(false) => format!("no (±{}%)", percent(l.tolerance)),
                None => "-".to_string(),
            };
            s.push_str(&format!(
                "| {} | {} | {forage} | {reference} | {ratio} | {within} |\n",
                escape(&l.row),
                escape(&l.column)
            ));
        }
    }
    s
}

/// A relative tolerance in percent, without trailing zeros (0.07: "7").
fn percent(t: f64) -> String {
    let s = format!("{:.4}", t * 100.0);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn num(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| format!("{x}"))
}

/// The table as a long CSV: one line per cell.
pub fn table_csv(t: &Rendered, against: Option<&Against>) -> Result<Vec<u8>, LabError> {
    let mut header: Vec<String> = t.row_header.clone();
    header.extend(["column", "value", "sd", "n", "text"].map(String::from));
    if against.is_some() {
        header.extend(["reference", "reference_sd", "ratio", "within"].map(String::from));
    }
    let mut records = vec![header];
    for (label, cells) in &t.rows {
        for (column, c) in t.columns.iter().zip(cells) {
            let mut r = label.clone();
            r.extend([
                column.clone(),
                num(c.value),
                num(c.sd),
                c.n.to_string(),
                c.text.clone(),
            ]);
            if let Some(a) = against {
                let row = label.join(" / ");
                match a.lines.iter().find(|l| l.row == row && &l.column == column) {
                    Some(l) => r.extend([
                        format!("{}", l.mean),
                        num(l.sd),
                        num(l.ratio),
                        l.within.map_or(String::new(), |w| w.to_string()),
                    ]),
                    None => r.extend([String::new(), String::new(), String::new(), String::new()]),
                }
            }
            records.push(r);
        }
    }
    crate::io::table::to_csv(records).map_err(|e| LabError::Content {
        path: format!("{}.csv", t.name),
        message: e.to_string(),
    })
}
