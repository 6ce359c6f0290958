//! Sweeps (MODEL.md §4): the grid strategy x topology x team size x challenge x replicate,
//! run in parallel with each finished episode streamed to a callback (nothing piles up), and
//! the episode rows read back for the Borda ranking.
//!
//! Seeds are paired: an episode's seed derives from (sweep seed, scenario, challenge, team size,
//! replicate), never from the strategy or the structure, so every structure meets the same
//! starting positions and initial estimates.

use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::plugins::Plugins;
use crate::run_options::RunOptions;
use forage_core::OverrideKind;
use forage_core::scenario::Scenario;

/// The grid of a sweep, as saved in its folder (`grid.json`) so that `--resume`, shards and
/// `merge` know exactly what the sweep is.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Scenario name or path.
    pub scenario: String,
    /// `--set` overrides.
    pub set: Vec<String>,
    /// Strategy names.
    pub strategies: Vec<String>,
    /// Topology names.
    pub topologies: Vec<String>,
    /// Team sizes.
    pub robots: Vec<u32>,
    /// Challenges.
    pub challenges: Vec<String>,
    /// Replicates per cell.
    pub reps: u64,
    /// Episode length (the scenario's when `None`).
    pub steps: Option<u64>,
    /// Sweep seed.
    pub seed: u64,
    /// Extra dimensions: (scenario key, values).
    pub grid: Vec<(String, Vec<String>)>,
    /// Add `always` and `never` (with `none`, under `constant-short`) for the switching reference.
    pub baselines: bool,
    /// Keep each episode's time series and learning, a row every this many steps, in the
    /// folder's `timeseries.csv.gz` (none when `None`; absent from `grid.json` then, so a
    /// folder without it reads and hashes as before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timeseries_every: Option<u64>,
    /// A user crate's strategies and topologies that the names above may also name (not
    /// saved in `grid.json`: a folder of a plugin sweep is opened with the same plugins).
    #[serde(skip)]
    pub plugins: Plugins,
    /// The scenario text to run instead of loading `scenario` (source name, text): a
    /// resumed sweep runs from the copy its folder recorded. Not saved in `grid.json`.
    #[serde(skip)]
    pub scenario_text: Option<(String, String)>,
}

impl GridSpec {
    /// The structures in the order the grid lists them, by canonical name (`small-world`
    /// is `small-world:0.2`): the tie-break order of the Borda ranking after cost. A name that
    /// does not parse is kept as written.
    pub fn candidate_order(&self) -> Vec<String> {
        self.topologies
            .iter()
            .map(|t| {
                self.plugins
                    .topology(t)
                    .map_or_else(|_| t.clone(), |s| s.to_string())
            })
            .collect()
    }

    /// The scenario of one grid combination (overrides, then the grid values).
    pub fn scenario_for(&self, combo: &[String]) -> Result<Scenario, LabError> {
        let grid: Vec<String> = self
            .grid
            .iter()
            .zip(combo)
            .map(|((k, _), v)| format!("{k}={v}"))
            .collect();
        let mut set: Vec<(OverrideKind, &str)> = self
            .set
            .iter()
            .map(|o| (OverrideKind::Set, o.as_str()))
            .collect();
        set.extend(grid.iter().map(|o| (OverrideKind::Grid, o.as_str())));
        let (source, text) = match &self.scenario_text {
            // A resumed sweep runs from the copy its folder recorded.
            Some(st) => st.clone(),
            None => forage_core::scenario::resolve(&self.scenario)?,
        };
        Ok(Scenario::from_toml_labelled(&source, &text, &set)?)
    }

    /// Checks what the names alone do not: every list of the grid has an entry, `reps` and
    /// `steps` are at least 1, every extra dimension has a key and values. The errors name the
    /// grid's field (`strategies`, `reps`, `grid`, ...), as [`GridSpec::episodes`]'s do.
    pub fn check(&self) -> Result<(), LabError> {
        let bad = |key: &'static str, message: String, allowed: &str| {
            Err(LabError::invalid(key, message, allowed))
        };
        for (key, empty) in [
            ("strategies", self.strategies.is_empty()),
            ("topologies", self.topologies.is_empty()),
            ("robots", self.robots.is_empty()),
            ("challenges", self.challenges.is_empty()),
        ] {
            if empty {
                return bad(key, "is empty".into(), "a list of at least one value");
            }
        }
        if let Some(&n) = self
            .robots
            .iter()
            .find(|&&n| forage_core::limits::check_robots(n).is_err())
        {
            return bad(
                "robots",
                format!("holds {n}"),
                &format!("team sizes 1 to {}", forage_core::limits::MAX_ROBOTS),
            );
        }
        crate::limits::check_reps(self.reps)?;
        if let Some(steps) = self.steps
            && let Err(why) = forage_core::limits::check_steps(steps)
        {
            return bad(
                "steps",
                why,
                &format!("1 to {} steps", forage_core::limits::MAX_STEPS),
            );
        }
        let given = |option: &str| option != "steps" || self.steps.is_some();
        crate::run_options::check_sources(&self.scenario, &self.set, &self.grid, &given, true)?;
        for (k, values) in &self.grid {
            if k.is_empty() {
                return bad(
                    "grid",
                    "has an empty key".into(),
                    "a scenario key, e.g. robot.speed",
                );
            }
            if values.is_empty() {
                return bad(
                    "grid",
                    format!("`{k}` has no values"),
                    "a list of at least one value",
                );
            }
            // A cell's values are joined by `;` in its seed and its Borda labels, so a value
            // holding one could make two cells one (`a;b`,`c` and `a`,`b;c`).
            if let Some(v) = values.iter().find(|v| v.contains(';')) {
                return bad(
                    "grid",
                    format!("`{k}` lists `{v}`, which holds a `;`"),
                    "values without `;` (it joins a cell's values)",
                );
            }
            // Two spellings of one value would be two cells of one configuration.
            let parsed: Vec<_> = values
                .iter()
                .map(|v| forage_core::scenario::override_value(v))
                .collect();
            for (i, a) in values.iter().enumerate() {
                if let Some(b) = values[..i]
                    .iter()
                    .zip(&parsed)
                    .find(|(b, p)| *b != a && same_value(p, &parsed[i]))
                    .map(|(b, _)| b)
                {
                    return bad(
                        "grid",
                        format!("`{k}` lists `{b}` and `{a}`, the same value"),
                        "each value once, in one spelling",
                    );
                }
            }
        }
        Ok(())
    }

    /// The run options of the episode `key` with seed `seed` of this grid: built, they give the
    /// episode's configuration (`forage.run`'s keywords, or one cell sent to another process).
    pub fn run_options(&self, key: &SweepKey, seed: u64) -> RunOptions {
        let mut set = self.set.clone();
        for ((k, _), v) in self.grid.iter().zip(&key.grid) {
            set.push(format!("{k}={v}"));
        }
        RunOptions {
            scenario: self.scenario.clone(),
            set,
            strategy: Some(key.strategy.clone()),
            challenge: Some(key.challenge.clone()),
            robots: Some(key.robots),
            seed,
            steps: self.steps,
            topology: Some(key.topology.clone()),
            timeseries_every: self.timeseries_every,
            scenario_hash: self
                .scenario_text
                .as_ref()
                .map(|(_, text)| crate::folder::journal::text_hash(text)),
            ..RunOptions::default()
        }
    }

    /// Checks the number of episodes the grid lists before it lists them; returns it (the
    /// baselines' apart).
    pub(crate) fn check_size(&self) -> Result<usize, LabError> {
        let per_combo = self.strategies.len() as u128
            * self.topologies.len() as u128
            * self.challenges.len() as u128;
        let mut cells = self.robots.len() as u128 * per_combo;
        for (_, values) in &self.grid {
            cells = cells.saturating_mul(values.len() as u128);
        }
        crate::limits::check_grid_size(cells, self.reps)?;
        Ok(usize::try_from(cells.saturating_mul(u128::from(self.reps))).unwrap_or(0))
    }
}

/// Whether two values of an override are one value to a scenario: equal, or a whole number and
/// a float of the same value (a float key reads `1` as `1.0`).
fn same_value(a: &toml::Value, b: &toml::Value) -> bool {
    use toml::Value::{Float, Integer};
    match (a, b) {
        (Integer(i), Float(f)) | (Float(f), Integer(i)) => *i as f64 == *f,
        _ => a == b,
    }
}

/// Parses one extra grid dimension, `KEY=V1,V2,...`: the values are split at the commas
/// outside brackets, braces and quotes, so that a TOML array or inline table (a schedule,
/// `[[0, 10], [500, 1000]]`) stays one value. `Err` says what is wrong.
pub fn parse_dimension(text: &str) -> Result<(String, Vec<String>), String> {
    let (k, v) = text
        .split_once('=')
        .ok_or_else(|| "expected KEY=V1,V2,...".to_string())?;
    let (mut values, mut depth, mut quoted, mut start) = (Vec::new(), 0i32, false, 0);
    let mut push = |s: &str| {
        let s = s.trim();
        if !s.is_empty() {
            values.push(s.to_string());
        }
    };
    for (i, c) in v.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                push(&v[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    push(&v[start..]);
    if values.is_empty() {
        return Err("no values".into());
    }
    Ok((k.trim().to_string(), values))
}

impl GridSpec {
    /// The fields in which `self` and `other` differ, by name (`challenges`, `scenario`,
    /// `strategies`, `topologies`, `robots`, `reps`, `steps`, `seed`, `grid`, `set`,
    /// `baselines`, `timeseries_every`): what a resume given other values would change.
    pub fn differing_fields(&self, other: &GridSpec) -> Vec<&'static str> {
        [
            ("challenges", self.challenges == other.challenges),
            ("scenario", self.scenario == other.scenario),
            ("strategies", self.strategies == other.strategies),
            ("topologies", self.topologies == other.topologies),
            ("robots", self.robots == other.robots),
            ("reps", self.reps == other.reps),
            ("steps", self.steps == other.steps),
            ("seed", self.seed == other.seed),
            ("grid", self.grid == other.grid),
            ("set", self.set == other.set),
            ("baselines", self.baselines == other.baselines),
            (
                "timeseries_every",
                self.timeseries_every == other.timeseries_every,
            ),
        ]
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
    }
}

#[cfg(test)]
mod dimension_tests {
    use super::parse_dimension;

    #[test]
    fn a_dimension_keeps_arrays_and_tables_whole() {
        assert_eq!(
            parse_dimension("robot.speed=0.02, 0.03").expect("plain"),
            ("robot.speed".into(), vec!["0.02".into(), "0.03".into()])
        );
        assert_eq!(
            parse_dimension("schedules.mine=[[0, 10], [50, 1000]],[[0, 1000]]")
                .expect("schedules")
                .1,
            vec!["[[0, 10], [50, 1000]]".to_string(), "[[0, 1000]]".into()]
        );
        assert_eq!(
            parse_dimension("k=\"a,b\",c").expect("quoted").1,
            vec!["\"a,b\"", "c"]
        );
        assert!(parse_dimension("nokey").is_err() && parse_dimension("k=,").is_err());
    }
}
