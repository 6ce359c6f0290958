//! Reference values (`reproduce --reference FILE`): published means (and sds) per experiment,
//! table, row and column, set beside forage's with the ratio and whether it is within a
//! relative tolerance. The file format is in docs/guide/reproduce.md; forage ships none yet.

use std::path::Path;

use serde::Deserialize;

use super::experiment::Experiment;
use super::layout::Rendered;
use crate::error::LabError;
use forage_core::scenario::{keyed, one_line};

/// One published value.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Value {
    /// The experiment (its name).
    pub experiment: String,
    /// The table (its `name`).
    pub table: String,
    /// The row, its dimension values joined by " / " as the table's CSV writes them.
    pub row: String,
    /// The column label.
    pub column: String,
    /// The published mean.
    pub mean: f64,
    /// The published sd, where given.
    pub sd: Option<f64>,
    /// The relative tolerance of this value (the file's `tolerance` when not given).
    pub tolerance: Option<f64>,
    /// Where it was published (printed nowhere; for the file's reader).
    #[serde(default)]
    pub source: String,
}

/// A reference file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct References {
    /// The relative tolerance of every value that gives none (default 0.2, CALIBRATION.md's).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The values.
    #[serde(default, rename = "value")]
    pub values: Vec<Value>,
    /// The file, for messages.
    #[serde(skip)]
    pub path: String,
}

fn default_tolerance() -> f64 {
    0.2
}

/// One reference value beside forage's.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Row label.
    pub row: String,
    /// Column label.
    pub column: String,
    /// forage's value (`None`: the cell has no number).
    pub forage: Option<f64>,
    /// The reference mean.
    pub mean: f64,
    /// The reference sd.
    pub sd: Option<f64>,
    /// forage / reference.
    pub ratio: Option<f64>,
    /// The tolerance used.
    pub tolerance: f64,
    /// Whether |ratio - 1| <= tolerance.
    pub within: Option<bool>,
}

/// A table's reference lines.
#[derive(Clone, Debug, PartialEq)]
pub struct Against {
    /// The reference file.
    pub source: String,
    /// The lines, in the file's order.
    pub lines: Vec<Line>,
}

impl References {
    /// Reads and checks `path`: unknown keys refused, every number finite, tolerances >= 0.
    pub fn read(path: &Path) -> Result<References, LabError> {
        let text = forage_core::files::read_text(path, forage_core::files::TEXT_CAP)
            .map_err(|e| LabError::read(path, e))?;
        References::parse(&path.display().to_string(), &text)
    }

    /// Parses the text of the file `path`.
    pub fn parse(path: &str, text: &str) -> Result<References, LabError> {
        let err = |message: String| LabError::Content {
            path: path.to_string(),
            message,
        };
        let de = toml::Deserializer::parse(text).map_err(|e| err(one_line(&e.to_string())))?;
        let mut r: References = serde_path_to_error::deserialize(de).map_err(
            |e: serde_path_to_error::Error<toml::de::Error>| {
                err(keyed(&e.path().to_string(), e.inner(), text))
            },
        )?;
        r.path = path.to_string();
        if !(r.tolerance.is_finite() && r.tolerance >= 0.0) {
            return Err(err(format!(
                "`tolerance` = {}: must be a finite number >= 0",
                r.tolerance
            )));
        }
        for (i, v) in r.values.iter().enumerate() {
            if !v.mean.is_finite() {
                return Err(err(format!(
                    "`value[{i}].mean` = {}: must be finite",
                    v.mean
                )));
            }
            if let Some(sd) = v.sd
                && !(sd.is_finite() && sd >= 0.0)
            {
                return Err(err(format!(
                    "`value[{i}].sd` = {sd}: must be a finite number >= 0"
                )));
            }
            if let Some(t) = v.tolerance
                && !(t.is_finite() && t >= 0.0)
            {
                return Err(err(format!(
                    "`value[{i}].tolerance` = {t}: must be a finite number >= 0"
                )));
            }
        }
        Ok(r)
    }

    /// Refuses a value whose experiment is not built in nor run, or whose table the experiment
    /// (when run) does not have.
    pub fn check_names(&self, run: &[Experiment]) -> Result<(), LabError> {
        for (i, v) in self.values.iter().enumerate() {
            let known = run.iter().find(|e| e.name == v.experiment);
            let builtin = super::BUILTIN.iter().any(|(n, _)| *n == v.experiment);
            match known {
                Some(e) if !e.tables.iter().any(|t| t.name == v.table) => {
                    return Err(LabError::Content {
                        path: self.path.clone(),
                        message: format!(
                            "`value[{i}].table` = {:?}: experiment {} has no such table; its \
                             tables: {}",
                            v.table,
                            e.name,
                            e.tables
                                .iter()
                                .map(|t| t.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    });
                }
                None if !builtin => {
                    return Err(LabError::Content {
                        path: self.path.clone(),
                        message: format!(
                            "`value[{i}].experiment` = {:?} is neither built in nor run",
                            v.experiment
                        ),
                    });
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// The reference lines of `table` of experiment `experiment` (`None` when the file has none
/// for it); a value naming a row or a column the table does not have is refused.
pub fn compare(
    r: &References,
    experiment: &str,
    table: &Rendered,
) -> Result<Option<Against>, LabError> {
    let mut lines = Vec::new();
    for (i, v) in r.values.iter().enumerate() {
        if v.experiment != experiment || v.table != table.name {
            continue;
        }
        let Some((_, cells)) = table.rows.iter().find(|(l, _)| l.join(" / ") == v.row) else {
            return Err(LabError::Content {
                path: r.path.clone(),
                message: format!(
                    "`value[{i}].row` = {:?}: {experiment}/{} has no such row; its rows: {}",
                    v.row,
                    table.name,
                    table
                        .rows
                        .iter()
                        .map(|(l, _)| format!("{:?}", l.join(" / ")))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        };
        let Some(k) = table.columns.iter().position(|c| *c == v.column) else {
            return Err(LabError::Content {
                path: r.path.clone(),
                message: format!(
                    "`value[{i}].column` = {:?}: {experiment}/{} has no such column; its \
                     columns: {}",
                    v.column,
                    table.name,
                    table
                        .columns
                        .iter()
                        .map(|c| format!("{c:?}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        };
        let forage = cells.get(k).and_then(|c| c.value);
        let tolerance = v.tolerance.unwrap_or(r.tolerance);
        let ratio = forage.filter(|_| v.mean != 0.0).map(|f| f / v.mean);
        lines.push(Line {
            row: v.row.clone(),
            column: v.column.clone(),
            forage,
            mean: v.mean,
            sd: v.sd,
            ratio,
            tolerance,
            within: ratio.map(|q| (q - 1.0).abs() <= tolerance + 1e-12),
        });
    }
    Ok((!lines.is_empty()).then(|| Against {
        source: Path::new(&r.path)
            .file_name()
            .map_or(r.path.clone(), |f| f.to_string_lossy().into_owned()),
        lines,
    }))
}
