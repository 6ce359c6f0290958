//! What each extra grid dimension of a sweep (`--grid KEY=V1,V2,...`) changes: in every cell
//! (challenge, team size, strategy, structure and the other dimensions' values), each value
//! against the dimension's first one (the reference) on the episode measures, with Welch's
//! t-test over the replicates. A cell's seeds are mixed with its grid values
//! (docs/notes/choices.md), so the replicates under two values are independent samples, not
//! pairs. A value the grid lists twice is compared once. Written as `grid_effects.md` and
//! `grid_effects.csv` beside `borda.md`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::error::LabError;
use crate::io::output::write_atomic;
use crate::io::table::{Table, message};
use crate::partition::grid::GridSpec;
use crate::stats::welch_t;

/// The `episodes.csv` columns compared.
pub const MEASURES: [&str; 7] = [
    "delivered",
    "give_ups",
    "path_trips",
    "steps_queueing_tam",
    "steps_queueing_landmark",
    "blocked_sightings",
    "contacts",
];

/// One value of one dimension against the reference value, in one cell, on one measure.
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    /// The dimension's scenario key.
    pub dimension: String,
    /// The reference value (the dimension's first).
    pub reference: String,
    /// The compared value.
    pub value: String,
    /// The cell: challenge, team size, strategy, structure, and the other dimensions as
    /// `key=value`.
    pub cell: Vec<String>,
    /// The measure (an `episodes.csv` column).
    pub measure: String,
    /// Replicates under the reference.
    pub replicates_reference: usize,
    /// Replicates under the value.
    pub replicates_value: usize,
    /// Mean under the reference.
    pub mean_reference: f64,
    /// Mean under the value.
    pub mean_value: f64,
    /// Two-sided p-value of Welch's t-test (`None` for fewer than two replicates under either).
    pub p: Option<f64>,
}

impl Effect {
    /// The mean difference, value minus reference.
    pub fn difference(&self) -> f64 {
        self.mean_value - self.mean_reference
    }
}

/// The effects of every extra dimension of `spec` in the `episodes.csv` text (named `path` in
/// errors). Empty when the sweep has no extra dimension.
pub fn grid_effects(path: &str, text: &str, spec: &GridSpec) -> Result<Vec<Effect>, LabError> {
    if spec.grid.is_empty() {
        return Ok(Vec::new());
    }
    let table = Table::parse(path, text)?;
    effects_of(path, &table.header, spec, &mut |f| {
        table.rows.iter().for_each(f);
        Ok(())
    })
}

/// [`grid_effects`] of the finished `episodes.csv` at `path`, read a row at a time, once per
/// dimension (each dimension's measures are held, not the file).
pub fn grid_effects_of_file(path: &Path, spec: &GridSpec) -> Result<Vec<Effect>, LabError> {
    if spec.grid.is_empty() {
        return Ok(Vec::new());
    }
    let shown = path.display().to_string();
    let open = || -> Result<csv::Reader<std::io::BufReader<std::fs::File>>, LabError> {
        let (file, _) =
            forage_core::files::open_regular(path).map_err(|e| LabError::read(path, e))?;
        Ok(csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .from_reader(std::io::BufReader::new(file)))
    };
    let bad = |e: csv::Error| LabError::Content {
        path: shown.clone(),
        message: message(&e),
    };
    let header = open()?.headers().map_err(bad)?.clone();
    effects_of(&shown, &header, spec, &mut |f| {
        let mut rdr = open()?;
        let mut r = csv::StringRecord::new();
        while rdr.read_record(&mut r).map_err(bad)? {
            f(&r);
        }
        Ok(())
    })
}

/// What a source of rows is: calls its argument with every row, in file order.
type EachRow<'a> = dyn FnMut(&mut dyn FnMut(&csv::StringRecord)) -> Result<(), LabError> + 'a;

/// The effects of `spec`'s dimensions in the rows `rows` gives (once per dimension) under
/// `header`; `path` names the file in errors.
fn effects_of(
    path: &str,
    header: &csv::StringRecord,
    spec: &GridSpec,
    rows: &mut EachRow<'_>,
) -> Result<Vec<Effect>, LabError> {
    let col = |name: &str| {
        header
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| LabError::Content {
                path: path.to_string(),
                message: format!("no `{name}` column (expected the header of `forage-cli sweep`)"),
            })
    };
    let keys = ["challenge", "robots", "strategy", "topology", "rep"];
    let key_cols: Vec<usize> = keys.iter().map(|k| col(k)).collect::<Result<_, _>>()?;
    let dim_cols: Vec<usize> = spec
        .grid
        .iter()
        .map(|(k, _)| col(k))
        .collect::<Result<_, _>>()?;
    let measure_cols: Vec<usize> = MEASURES.iter().map(|m| col(m)).collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for (d, (dimension, values)) in spec.grid.iter().enumerate() {
        let Some(reference) = values.first() else {
            continue;
        };
        // cell -> value -> rep -> measures
        type Reps = BTreeMap<u64, Vec<f64>>;
        let mut cells: BTreeMap<Vec<String>, BTreeMap<String, Reps>> = BTreeMap::new();
        rows(&mut |row| {
            let mut cell: Vec<String> = key_cols[..4].iter().map(|&i| row[i].to_string()).collect();
            for (e, (k, _)) in spec.grid.iter().enumerate() {
                if e != d {
                    cell.push(format!("{k}={}", &row[dim_cols[e]]));
                }
            }
            let rep: u64 = row[key_cols[4]].parse().unwrap_or(u64::MAX);
            let vals: Vec<f64> = measure_cols
                .iter()
                .map(|&i| row[i].parse().unwrap_or(f64::NAN))
                .collect();
            cells
                .entry(cell)
                .or_default()
                .entry(row[dim_cols[d]].to_string())
                .or_default()
                .insert(rep, vals);
        })?;
        for (cell, by_value) in &cells {
            let Some(base) = by_value.get(reference) else {
                continue;
            };
            // Each value once (the grid's cells hold it once), the reference not against itself.
            let mut compared = vec![reference];
            for value in values.iter().skip(1) {
                if compared.contains(&value) {
                    continue;
                }
                compared.push(value);
                let Some(other) = by_value.get(value) else {
                    continue;
                };
                for (m, measure) in MEASURES.iter().enumerate() {
                    let a: Vec<f64> = other.values().map(|v| v[m]).collect();
                    let b: Vec<f64> = base.values().map(|v| v[m]).collect();
                    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64;
                    out.push(Effect {
                        dimension: dimension.clone(),
                        reference: reference.clone(),
                        value: value.clone(),
                        cell: cell.clone(),
                        measure: (*measure).to_string(),
                        replicates_reference: b.len(),
                        replicates_value: a.len(),
                        mean_reference: mean(&b),
                        mean_value: mean(&a),
                        p: welch_t(&a, &b).map(|t| t.p),
                    });
                }
            }
        }
    }
    Ok(out)
}

/// Percent change of `e` against its reference (`None` when the reference mean is 0).
fn percent(e: &Effect) -> Option<f64> {
    (e.mean_reference != 0.0).then(|| 100.0 * e.difference() / e.mean_reference)
}

/// The Markdown report: per dimension and value, an overview per measure (mean percent change
/// over the cells, cells with p < 0.05), then every cell.
pub fn render(effects: &[Effect]) -> String {
    let mut md = String::from("# What the grid dimensions change\n\n");
    md.push_str(
        "Each value against the dimension's first (the reference), over the replicates under \
         each (independent runs: the seeds are mixed with the grid values): mean under each, \
         difference, and Welch's t-test's two-sided p.\n",
    );
    let mut groups: BTreeMap<(String, String, String), Vec<&Effect>> = BTreeMap::new();
    for e in effects {
        groups
            .entry((e.dimension.clone(), e.reference.clone(), e.value.clone()))
            .or_default()
            .push(e);
    }
    for ((dim, reference, value), es) in &groups {
        let _ = writeln!(md, "\n## {dim} = {value} against {reference}\n");
        md.push_str(
            "| measure | mean change over cells | cells with p < 0.05 |\n|---|---:|---:|\n",
        );
        for m in MEASURES {
            let of: Vec<&&Effect> = es.iter().filter(|e| e.measure == m).collect();
            let pct: Vec<f64> = of.iter().filter_map(|e| percent(e)).collect();
            let mean = if pct.is_empty() {
                "-".to_string()
            } else {
                format!("{:+.1}%", pct.iter().sum::<f64>() / pct.len() as f64)
            };
            let sig = of.iter().filter(|e| e.p.is_some_and(|p| p < 0.05)).count();
            let _ = writeln!(md, "| {m} | {mean} | {sig} of {} |", of.len());
        }
        let _ = writeln!(
            md,
            "\n| cell | measure | {reference} | {value} | difference | change | p |\n|---|---|---:|---:|---:|---:|---:|"
        );
        for e in es {
            let pct = percent(e).map_or("-".into(), |x| format!("{x:+.1}%"));
            let p = e.p.map_or("-".into(), |p| format!("{p:.3}"));
            let _ = writeln!(
                md,
                "| {} | {} | {:.1} | {:.1} | {:+.1} | {pct} | {p} |",
                e.cell.join(" "),
                e.measure,
                e.mean_reference,
                e.mean_value,
                e.difference()
            );
        }
    }
    md
}

/// The CSV form: one row per effect.
pub fn to_csv(effects: &[Effect]) -> Result<Vec<u8>, LabError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| LabError::Content {
        path: "grid_effects.csv".into(),
        message: e.to_string(),
    };
    w.write_record([
        "dimension",
        "reference",
        "value",
        "cell",
        "measure",
        "replicates_reference",
        "replicates_value",
        "mean_reference",
        "mean_value",
        "difference",
        "p",
    ])
    .map_err(io)?;
    for e in effects {
        w.write_record([
            e.dimension.clone(),
            e.reference.clone(),
            e.value.clone(),
            e.cell.join(" "),
            e.measure.clone(),
            e.replicates_reference.to_string(),
            e.replicates_value.to_string(),
            e.mean_reference.to_string(),
            e.mean_value.to_string(),
            e.difference().to_string(),
            e.p.map_or(String::new(), |p| p.to_string()),
        ])
        .map_err(io)?;
    }
    w.into_inner().map_err(|e| LabError::Content {
        path: "grid_effects.csv".into(),
        message: e.to_string(),
    })
}

/// Writes `grid_effects.md` and `grid_effects.csv` into the sweep folder `dir` from its
/// `episodes.csv`, when the sweep has extra dimensions.
pub fn write(dir: &Path, spec: &GridSpec) -> Result<(), LabError> {
    if spec.grid.is_empty() {
        return Ok(());
    }
    let effects = grid_effects_of_file(&dir.join("episodes.csv"), spec)?;
    write_atomic(&dir.join("grid_effects.csv"), &to_csv(&effects)?)?;
    write_atomic(&dir.join("grid_effects.md"), render(&effects).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> GridSpec {
        GridSpec {
            scenario: "partition-sweep".into(),
            set: vec![],
            strategies: vec!["greedy".into()],
            topologies: vec!["none".into()],
            robots: vec![10],
            challenges: vec!["constant-short".into()],
            reps: 3,
            steps: None,
            seed: 1,
            grid: vec![(
                "physics.contacts".into(),
                vec!["rapier".into(), "none".into()],
            )],
            baselines: false,
            timeseries_every: None,
            plugins: Default::default(),
            scenario_text: None,
        }
    }

    /// An `episodes.csv` of one cell: three replicates under `rapier` (delivered 10, 20, 30) and
    /// three under `none` (11, 22, 33), every other measure constant.
    fn three_replicates_each() -> String {
        let header = "scenario,challenge,robots,physics.contacts,strategy,topology,rep,delivered,give_ups,path_trips,steps_queueing_tam,steps_queueing_landmark,blocked_sightings,contacts";
        let mut text = String::from(header);
        for (contacts, delivered) in [("rapier", [10, 20, 30]), ("none", [11, 22, 33])] {
            for (rep, d) in delivered.iter().enumerate() {
                text.push_str(&format!(
                    "\nps,constant-short,10,{contacts},greedy,none,{rep},{d},1,2,3,4,5,6"
                ));
            }
        }
        text.push('\n');
        text
    }

    /// Three replicates under each value, delivered 10, 20, 30 and 11, 22, 33 (by hand: means
    /// 20 and 22, variances 100 and 121, t = 2 / sqrt(221 / 3) = 0.233, Welch's df 3.964,
    /// p = 0.827; a paired test of the replicates' differences would say p = 0.074, as if
    /// replicate k under both values had one seed).
    #[test]
    fn compares_the_replicates_under_each_value() {
        let text = three_replicates_each();
        let effects = grid_effects("e.csv", &text, &spec()).expect("effects");
        assert_eq!(effects.len(), MEASURES.len());
        let d = &effects[0];
        assert_eq!(
            (
                d.measure.as_str(),
                d.replicates_reference,
                d.replicates_value
            ),
            ("delivered", 3, 3)
        );
        assert_eq!((d.mean_reference, d.mean_value), (20.0, 22.0));
        let p = d.p.expect("p");
        assert!((p - 0.8273).abs() < 0.001, "p = {p}");
        // A constant measure: no difference, p = 1.
        assert_eq!(effects[1].difference(), 0.0);
        assert_eq!(effects[1].p, Some(1.0));
        let md = render(&effects);
        assert!(
            md.contains("## physics.contacts = none against rapier"),
            "{md}"
        );
        assert!(md.contains("| delivered | +10.0% | 0 of 1 |"), "{md}");
        let csv = String::from_utf8(to_csv(&effects).expect("csv")).expect("utf8");
        assert_eq!(csv.lines().count(), 1 + MEASURES.len());
        // The file read a row at a time gives the same effects, and `write` the same files.
        let dir = forage_core::scratch::Scratch::new("grid-effects");
        std::fs::write(dir.join("episodes.csv"), &text).expect("write");
        let streamed = grid_effects_of_file(&dir.join("episodes.csv"), &spec()).expect("file");
        assert_eq!(streamed, effects);
        write(&dir, &spec()).expect("write");
        let read = |f: &str| std::fs::read_to_string(dir.join(f)).expect("read");
        assert_eq!(read("grid_effects.csv"), csv);
        assert_eq!(read("grid_effects.md"), md);
        // A row with a field too few is refused with its line, as the text is.
        std::fs::write(dir.join("episodes.csv"), format!("{text}ps,1\n")).expect("write");
        let e = grid_effects_of_file(&dir.join("episodes.csv"), &spec()).expect_err("short");
        let whole = grid_effects("e.csv", &format!("{text}ps,1\n"), &spec()).expect_err("short");
        assert!(e.to_string().contains("line 8"), "{e}");
        assert!(whole.to_string().contains("line 8"), "{whole}");
    }

    /// A value listed twice (one cell of the grid) is compared once, and the reference
    /// listed again is not compared with itself.
    #[test]
    fn a_value_listed_twice_is_compared_once() {
        let text = three_replicates_each();
        let mut s = spec();
        s.grid[0].1 = ["rapier", "none", "none", "rapier"]
            .map(String::from)
            .into();
        s.check().expect("a value listed twice is one cell");
        let effects = grid_effects("e.csv", &text, &s).expect("effects");
        assert_eq!(effects.len(), MEASURES.len(), "none against rapier once");
        assert!(effects.iter().all(|e| e.value == "none"));
    }

    #[test]
    fn a_sweep_without_extra_dimensions_has_no_effects() {
        let mut s = spec();
        s.grid.clear();
        assert!(grid_effects("e.csv", "", &s).expect("none").is_empty());
    }
}
