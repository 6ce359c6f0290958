//! The experiment file (`experiments/*.toml`, docs/guide/reproduce.md): what a thesis table or
//! figure ran (sweeps, curves, time series or a robot's trace), its readings, and each table's
//! layout. Read strictly: an unknown key, a wrong type or an impossible layout is refused in one
//! line naming the file and the key.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::LabError;
use crate::sweep::SweepRequest;
use forage_core::scenario::{keyed, one_line};

/// What an experiment runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Sweep folders (one per `[[sweep]]` and reading): the tables read their `episodes.csv`.
    #[default]
    Sweep,
    /// The diminishing-returns curves of `[curves]` (`forage-cli curves`), and their optima.
    Curves,
    /// The episodes of each `[[sweep]]`, sampled over time every `[series] every` steps.
    Series,
    /// One robot's learning events (`[trace] robot`) in the first replicate of each cell.
    Trace,
}

impl Kind {
    /// The name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep",
            Kind::Curves => "curves",
            Kind::Series => "series",
            Kind::Trace => "trace",
        }
    }
}

/// One sweep of an experiment: the fields of `forage-cli sweep` (each not given takes the
/// sweep's default, as on the command line).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Its name among the experiment's sweeps (its folder); default `sweep`.
    #[serde(default = "default_label")]
    pub label: String,
    /// Scenario name or path.
    pub scenario: String,
    /// Strategies.
    pub strategies: Option<Vec<String>>,
    /// Communication structures.
    pub topologies: Option<Vec<String>>,
    /// Team sizes (partition sweeps).
    pub robots: Option<Vec<u32>>,
    /// Challenges (partition sweeps).
    pub challenges: Option<Vec<String>>,
    /// Replicates per cell.
    pub reps: Option<u64>,
    /// Sweep seed.
    pub seed: Option<u64>,
    /// Episode length.
    pub steps: Option<u64>,
    /// Scenario overrides `KEY=VALUE`.
    pub set: Option<Vec<String>>,
    /// Extra dimensions, each a scenario key and its values (partition sweeps).
    pub grid: Option<Vec<Dimension>>,
}

fn default_label() -> String {
    "sweep".to_string()
}

/// An extra grid dimension: a scenario key and its values.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dimension {
    /// The scenario key.
    pub key: String,
    /// Its values.
    pub values: Vec<String>,
}

/// A reading of the thesis (MODEL.md names them): scenario overrides under a label. Every
/// sweep of the experiment runs once per reading; its rows carry the label in `reading`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reading {
    /// The column's name.
    pub label: String,
    /// Its overrides `KEY=VALUE`.
    pub set: Vec<String>,
}

/// The curves of a `curves` experiment (the fields of `forage-cli curves`).
#[derive(Clone, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CurvesSpec {
    /// Scenario name or path.
    pub scenario: String,
    /// Production rates in percent (allocation scenarios).
    #[serde(default)]
    pub rates: Vec<u32>,
    /// The largest team size: teams 1..robots run.
    pub robots: u32,
    /// Replicates per point.
    pub reps: u64,
    /// Base seed.
    #[serde(default = "one")]
    pub seed: u64,
    /// Partition scenarios: the strategy (the scenario's when not given).
    pub strategy: Option<String>,
    /// Partition scenarios: the challenge (the scenario's when not given).
    pub challenge: Option<String>,
    /// Episode length.
    pub steps: Option<u64>,
    /// Scenario overrides.
    #[serde(default)]
    pub set: Vec<String>,
    /// Optimal distributions to print: a team over some rates.
    #[serde(default)]
    pub optima: Vec<OptimumSpec>,
}

fn one() -> u64 {
    1
}

/// A team over rooms of given rates, for the optimum table.
#[derive(Clone, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct OptimumSpec {
    /// The team.
    pub robots: u32,
    /// The rooms' rates.
    pub rates: Vec<u32>,
    /// The thesis's optimum, printed beside forage's (e.g. `2-5-9`).
    #[serde(default)]
    pub thesis: String,
}

/// The sampling of a `series` experiment.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// Steps between samples (and the first step).
    pub every: u64,
}

/// The robot of a `trace` experiment and the sampling of its events.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceSpec {
    /// The traced robot.
    pub robot: u32,
    /// The state after the robot's last learning event at or before every this many steps.
    pub every: u64,
}

/// A table's layout (docs/guide/reproduce.md has one example of each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// Rows and columns are dimensions; each cell a measure's statistic.
    Grid,
    /// Each cell the `best` best candidates, first first, with their means (Tables 7, 9, 10).
    Best,
    /// One row per candidate: its counts of first, second, ... places over the contests and its
    /// Borda points (Table 8).
    Places,
    /// Per group, each candidate's Borda points summed over the contests and the links it holds
    /// (Table 11).
    Points,
    /// Each cell every candidate ranked, with its mean, and a last row of Borda points
    /// (Tables 12-14).
    Ranked,
    /// The optimal distributions of a curves experiment's `optima` (Figure 22).
    Optimum,
}

/// A cell's statistic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CellFormat {
    /// Mean and sample sd.
    #[default]
    MeanSd,
    /// Mean alone.
    Mean,
    /// Mean and its 95% t interval.
    MeanCi,
    /// The value with the SE a `se` column holds (one row per cell: curves).
    ValueSe,
    /// How many rows have the measure (it may be empty), of how many, and the mean of those.
    Present,
}

/// One value or a list, in a `where` filter.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany {
    /// One value.
    One(String),
    /// Any of these.
    Many(Vec<String>),
}

impl OneOrMany {
    /// The values.
    pub fn values(&self) -> Vec<String> {
        match self {
            OneOrMany::One(v) => vec![v.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

/// A named candidate selected by a filter (Tables 12-14's "perfect knowledge" is another
/// strategy, not a structure).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// Its name in the table.
    pub label: String,
    /// The rows that are it.
    #[serde(rename = "where")]
    pub filter: BTreeMap<String, OneOrMany>,
    /// In these rows, the filter's value of this dimension is replaced by the cell's own: the
    /// rows of another strategy are compared inside each strategy's table.
    #[serde(default)]
    pub across: Vec<String>,
}

/// The candidates of a ranking table: a dimension's values, or named filters.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Candidates {
    /// Each value of this dimension.
    Dimension(String),
    /// These.
    Named(Vec<Candidate>),
}

/// One table of the report.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// Its file name (`DIR/<experiment>/<name>.csv`) and key in a reference file.
    pub name: String,
    /// Its heading.
    pub title: String,
    /// Its layout.
    pub layout: Layout,
    /// Only the rows whose dimension has one of these values.
    #[serde(default, rename = "where")]
    pub filter: BTreeMap<String, OneOrMany>,
    /// The row dimensions.
    #[serde(default)]
    pub rows: Vec<String>,
    /// The column dimensions.
    #[serde(default)]
    pub columns: Vec<String>,
    /// The measure (a column of the rows); `measures` for several, one column each.
    pub measure: Option<String>,
    /// Several measures (grid): the columns are the column dimensions times these.
    #[serde(default)]
    pub measures: Vec<String>,
    /// The cell's statistic (grid).
    #[serde(default)]
    pub cell: CellFormat,
    /// The column of each row's SE (`cell = "value-se"`).
    pub se: Option<String>,
    /// Digits after the point (default 1).
    #[serde(default = "one_digit")]
    pub digits: usize,
    /// The candidates of a ranking (best, places, points, ranked).
    pub candidates: Option<Candidates>,
    /// How many candidates a `best` cell lists (default 3); how many places `places` counts.
    pub best: Option<usize>,
    /// The dimensions that make one contest (places, points): each combination of their
    /// values is one ranking of the candidates.
    #[serde(default)]
    pub over: Vec<String>,
    /// The dimension of `points`' groups (e.g. `strategy`).
    pub group: Option<String>,
    /// The column of a candidate's cost: ties go to the cheaper, and `points` prints it.
    /// Default: the links the team holds (mean_degree x robots / 2) where the rows have them,
    /// as the sweep's Borda ranking.
    pub cost: Option<String>,
    /// t-tests of the first against the second candidate in each cell: `paired` (by
    /// replicate, the paired seeds) and/or `welch`.
    #[serde(default)]
    pub tests: Vec<Test>,
    /// Lines printed under the table.
    #[serde(default)]
    pub notes: Vec<String>,
}

fn one_digit() -> usize {
    1
}

/// A t-test of a ranking cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Test {
    /// Paired by replicate (the sweep's paired seeds).
    Paired,
    /// Welch's unequal-variance test.
    Welch,
}

/// An experiment file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Its heading in the report.
    pub title: String,
    /// The thesis's tables and figures it mirrors (e.g. `Tables 7-11`).
    pub mirrors: String,
    /// What it runs.
    #[serde(default)]
    pub kind: Kind,
    /// A paragraph under the heading (how forage's set-up differs from the thesis's).
    #[serde(default)]
    pub note: String,
    /// The sweeps (sweep, series and trace experiments).
    #[serde(default, rename = "sweep")]
    pub sweeps: Vec<SweepSpec>,
    /// Readings run side by side.
    #[serde(default, rename = "reading")]
    pub readings: Vec<Reading>,
    /// The curves (curves experiments).
    pub curves: Option<CurvesSpec>,
    /// The sampling (series experiments).
    pub series: Option<SeriesSpec>,
    /// The robot traced (trace experiments).
    pub trace: Option<TraceSpec>,
    /// The tables.
    #[serde(rename = "table")]
    pub tables: Vec<TableSpec>,
    /// Its name (the file's stem).
    #[serde(skip)]
    pub name: String,
    /// Where it was read from (`built-in:NAME` or the path).
    #[serde(skip)]
    pub source: String,
}

/// Whether `s` is a name for a folder or file: 1 to 64 of `a-z`, `0-9`, `-`, `_`, `.`, not
/// starting with a dot.
pub fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "-_.".contains(c))
}

/// The dimensions every sweep's rows carry besides the grid's keys.
const PARTITION_DIMENSIONS: [&str; 8] = [
    "sweep",
    "reading",
    "scenario",
    "challenge",
    "robots",
    "strategy",
    "topology",
    "rep",
];

impl Experiment {
    /// Parses the text of `source` (named `name`), then checks it ([`Experiment::check`]).
    pub fn parse(name: &str, source: &str, text: &str) -> Result<Experiment, LabError> {
        let err = |message: String| LabError::Content {
            path: source.to_string(),
            message,
        };
        let de = toml::Deserializer::parse(text).map_err(|e| err(one_line(&e.to_string())))?;
        let mut e: Experiment = serde_path_to_error::deserialize(de).map_err(
            |e: serde_path_to_error::Error<toml::de::Error>| {
                let path = e.path().to_string();
                err(keyed(&path, e.inner(), text))
            },
        )?;
        e.name = name.to_string();
        e.source = source.to_string();
        e.check().map_err(err)?;
        Ok(e)
    }

    /// Reads the experiment file `path`.
    pub fn read(path: &Path) -> Result<Experiment, LabError> {
        let text = forage_core::files::read_text(path, forage_core::files::TEXT_CAP)
            .map_err(|e| LabError::read(path, e))?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        if !is_name(&stem) {
            return Err(LabError::Content {
                path: path.display().to_string(),
                message: "an experiment file's name (without .toml) must be 1 to 64 of a-z, \
                          0-9, -, _ and ."
                    .into(),
            });
        }
        Experiment::parse(&stem, &path.display().to_string(), &text)
    }

    /// The sweep of `s` under `reading`, with `reps` in place of the file's when given.
    pub fn request(
        &self,
        s: &SweepSpec,
        reading: Option<&Reading>,
        reps: Option<u64>,
    ) -> SweepRequest {
        let mut set = s.set.clone().unwrap_or_default();
        if let Some(r) = reading {
            set.extend(r.set.iter().cloned());
        }
        SweepRequest {
            scenario: Some(s.scenario.clone()),
            set: (!set.is_empty()).then_some(set),
            challenges: s.challenges.clone(),
            strategies: s.strategies.clone(),
            topologies: s.topologies.clone(),
            robots: s.robots.clone(),
            reps: reps.or(s.reps),
            steps: s.steps,
            seed: s.seed,
            grid: s.grid.as_ref().map(|g| {
                g.iter()
                    .map(|d| (d.key.clone(), d.values.clone()))
                    .collect()
            }),
            ..SweepRequest::default()
        }
    }

    /// The dimensions the rows of this experiment carry (tables may name these and its
    /// measures).
    pub fn dimensions(&self) -> Vec<String> {
        let mut d: Vec<String> = match self.kind {
            Kind::Curves => vec!["kind".into(), "curve".into(), "robots".into()],
            _ => PARTITION_DIMENSIONS
                .iter()
                .map(|s| (*s).to_string())
                .collect(),
        };
        if matches!(self.kind, Kind::Series | Kind::Trace) {
            d.push("step".into());
        }
        for s in &self.sweeps {
            for g in s.grid.iter().flatten() {
                if !d.contains(&g.key) {
                    d.push(g.key.clone());
                }
            }
        }
        d
    }

    /// The checks a file's shape allows before anything runs: names, the sections its kind
    /// needs and no other, every table's layout complete. Each message names the key.
    pub fn check(&self) -> Result<(), String> {
        let needs = |on: bool, key: &str| -> Result<(), String> {
            if on {
                Ok(())
            } else {
                Err(format!(
                    "`{key}` is needed by kind = \"{}\" and allowed only there",
                    self.kind.name()
                ))
            }
        };
        needs(
            self.curves.is_some() == (self.kind == Kind::Curves),
            "curves",
        )?;
        needs(
            self.series.is_some() == (self.kind == Kind::Series),
            "series",
        )?;
        needs(self.trace.is_some() == (self.kind == Kind::Trace), "trace")?;
        if self.kind == Kind::Curves {
            if !self.sweeps.is_empty() || !self.readings.is_empty() {
                return Err("`sweep` and `reading` are not taken by kind = \"curves\"".into());
            }
        } else if self.sweeps.is_empty() {
            return Err(format!(
                "`sweep`: kind = \"{}\" needs at least one [[sweep]]",
                self.kind.name()
            ));
        }
        if let Some(s) = &self.series
            && s.every == 0
        {
            return Err("`series.every` must be at least 1".into());
        }
        if let Some(t) = &self.trace
            && t.every == 0
        {
            return Err("`trace.every` must be at least 1".into());
        }
        for (i, s) in self.sweeps.iter().enumerate() {
            if !is_name(&s.label) {
                return Err(format!(
                    "`sweep[{i}].label` = {:?}: must be 1 to 64 of a-z, 0-9, -, _ and .",
                    s.label
                ));
            }
            if self.sweeps[..i].iter().any(|o| o.label == s.label) {
                return Err(format!("`sweep[{i}].label` = {:?} is given twice", s.label));
            }
        }
        for (i, r) in self.readings.iter().enumerate() {
            if !is_name(&r.label) {
                return Err(format!(
                    "`reading[{i}].label` = {:?}: must be 1 to 64 of a-z, 0-9, -, _ and .",
                    r.label
                ));
            }
            if self.readings[..i].iter().any(|o| o.label == r.label) {
                return Err(format!(
                    "`reading[{i}].label` = {:?} is given twice",
                    r.label
                ));
            }
        }
        if self.tables.is_empty() {
            return Err("`table`: an experiment needs at least one [[table]]".into());
        }
        let dims = self.dimensions();
        for (i, t) in self.tables.iter().enumerate() {
            let at = |k: &str| format!("`table[{i}].{k}`");
            if !is_name(&t.name) {
                return Err(format!(
                    "{} = {:?}: must be 1 to 64 of a-z, 0-9, -, _ and .",
                    at("name"),
                    t.name
                ));
            }
            if self.tables[..i].iter().any(|o| o.name == t.name) {
                return Err(format!("{} = {:?} is given twice", at("name"), t.name));
            }
            let mut named: Vec<&String> = t.filter.keys().collect();
            if let Some(Candidates::Named(list)) = &t.candidates {
                for c in list {
                    named.extend(c.filter.keys());
                    named.extend(&c.across);
                }
            }
            if let Some(Candidates::Dimension(d)) = &t.candidates {
                named.push(d);
            }
            for d in t
                .rows
                .iter()
                .chain(&t.columns)
                .chain(&t.over)
                .chain(&t.group)
                .chain(named)
            {
                if !dims.contains(d) {
                    return Err(format!(
                        "`table[{i}]`: {d:?} is not a dimension of this experiment; allowed: {}",
                        dims.join(", ")
                    ));
                }
            }
            let ranking = matches!(
                t.layout,
                Layout::Best | Layout::Places | Layout::Points | Layout::Ranked
            );
            if ranking && t.candidates.is_none() {
                return Err(format!(
                    "{} is needed by layout {:?}",
                    at("candidates"),
                    t.layout
                ));
            }
            if !ranking && t.candidates.is_some() {
                return Err(format!(
                    "{} is taken only by the ranking layouts (best, places, points, ranked)",
                    at("candidates")
                ));
            }
            match t.layout {
                Layout::Optimum => {
                    if self.curves.as_ref().is_none_or(|c| c.optima.is_empty()) {
                        return Err(format!(
                            "{}: layout \"optimum\" needs `curves.optima`",
                            at("layout")
                        ));
                    }
                }
                Layout::Grid => {
                    if t.measure.is_some() != t.measures.is_empty() {
                        return Err(format!(
                            "{}: layout \"grid\" takes `measure` or `measures`, one of them",
                            at("measure")
                        ));
                    }
                    if (t.cell == CellFormat::ValueSe) != t.se.is_some() {
                        return Err(format!(
                            "{}: `se` is needed by cell = \"value-se\" and taken only there",
                            at("se")
                        ));
                    }
                }
                _ => {
                    if t.measure.is_none() || !t.measures.is_empty() {
                        return Err(format!(
                            "{}: a ranking layout takes one `measure`",
                            at("measure")
                        ));
                    }
                }
            }
            if matches!(t.layout, Layout::Places | Layout::Points) && t.over.is_empty() {
                return Err(format!("{} is needed by layout {:?}", at("over"), t.layout));
            }
            if (t.layout == Layout::Points) != t.group.is_some() {
                return Err(format!(
                    "{} is needed by layout \"points\" and taken only there",
                    at("group")
                ));
            }
            if t.best == Some(0) {
                return Err(format!("{} must be at least 1", at("best")));
            }
            if t.digits > 6 {
                return Err(format!("{} must be at most 6", at("digits")));
            }
        }
        Ok(())
    }
}
