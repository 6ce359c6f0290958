//! Sweeps (MODEL.md §4): the grid strategy x topology x team size x challenge x replicate,
//! run in parallel with each finished episode streamed to a callback (nothing piles up), and
//! the episode rows read back for the Borda ranking.
//!
//! Seeds are paired: an episode's seed derives from (sweep seed, scenario, challenge, team size,
//! replicate), never from the strategy or the structure, so every structure meets the same
//! starting positions and initial estimates.

use csv::StringRecord;
use forage_comms::TopologySpec;
use forage_decision::{StrategyKind, StrategySpec};
use rayon::prelude::*;

use std::collections::BTreeMap;

use crate::error::LabError;
use crate::io::table::Table;
use crate::partition::borda::{Entry, Standing, borda, default_points, rank_cell};
use crate::plugins::Plugins;
use crate::run_options::RunOptions;
use crate::stats::{TTest, bootstrap_share, paired_t, welch_t};
use forage_core::episode::{Episode, EpisodeConfig, EpisodeResult};
use forage_core::rng::paired_seed;
use forage_core::rng::{derive, label_hash};
use forage_core::scenario::Scenario;
use forage_core::{Origin, OverrideKind, Refusal};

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
    /// A user crate's strategies and topologies that the names above may also name (not
    /// saved in `grid.json`: a folder of a plugin sweep is opened with the same plugins).
    #[serde(skip)]
    pub plugins: Plugins,
    /// The scenario text to run instead of loading `scenario` (source name, text): a
    /// resumed sweep runs from the copy its folder recorded. Not saved in `grid.json`.
    #[serde(skip)]
    pub scenario_text: Option<(String, String)>,
}

/// Where an episode sits in the grid; orders the result files.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SweepKey {
    /// Challenge.
    pub challenge: String,
    /// Team size.
    pub robots: u32,
    /// Values of the extra grid dimensions, in `GridSpec::grid` order.
    pub grid: Vec<String>,
    /// Strategy name.
    pub strategy: String,
    /// Topology name.
    pub topology: String,
    /// Replicate.
    pub rep: u64,
}

impl SweepKey {
    /// The key's fields as they open an `episodes.csv` row (after the scenario column).
    pub fn fields(&self) -> Vec<String> {
        let mut f = vec![self.challenge.clone(), self.robots.to_string()];
        f.extend(self.grid.iter().cloned());
        f.extend([
            self.strategy.clone(),
            self.topology.clone(),
            self.rep.to_string(),
        ]);
        f
    }
}

/// The key fields of an `episodes.csv` row with `ngrid` grid columns (after the scenario).
pub fn row_key(row: &StringRecord, ngrid: usize) -> Vec<String> {
    row.iter()
        .skip(1)
        .take(5 + ngrid)
        .map(str::to_string)
        .collect()
}

/// The measure columns of `episodes.csv` (after the configuration, the replicate and the seed).
/// `readaptation_steps` holds one entry per change of the delay, `;`-separated, `-` for none.
pub const MEASURE_COLUMNS: [&str; 29] = [
    "steps",
    "delivered",
    "delivered_per_robot",
    "give_ups",
    "abandons",
    "path_trips",
    "cache_transfers",
    "contacts",
    "blocked_sightings",
    "steps_searching",
    "steps_queueing",
    "steps_queueing_tam",
    "steps_queueing_landmark",
    "steps_in_tam",
    "steps_on_path",
    "cache_activities",
    "give_up_share",
    "median_give_up_steps",
    "mean_cache_activity_steps",
    "partitioning_share",
    "learning_events",
    "activity_ends",
    "messages_sent",
    "messages_received",
    "mean_degree",
    "detections",
    "estimate_spread",
    "substeps",
    "readaptation_steps",
];

/// The type and range of each of [`MEASURE_COLUMNS`], in order: what a row read back must
/// hold (robot-step counts are counts; the shares are in [0, 1]).
pub const MEASURE_KINDS: [crate::measure::Measure; 29] = {
    use crate::measure::Measure::{Count, NonNegative, Share, StepList, Steps};
    [
        Steps,       // steps
        Count,       // delivered
        NonNegative, // delivered_per_robot
        Count,       // give_ups
        Count,       // abandons
        Count,       // path_trips
        Count,       // cache_transfers
        Count,       // contacts
        Count,       // blocked_sightings
        Count,       // steps_searching
        Count,       // steps_queueing
        Count,       // steps_queueing_tam
        Count,       // steps_queueing_landmark
        Count,       // steps_in_tam
        Count,       // steps_on_path
        Count,       // cache_activities
        Share,       // give_up_share
        NonNegative, // median_give_up_steps
        NonNegative, // mean_cache_activity_steps
        Share,       // partitioning_share
        Count,       // learning_events
        Count,       // activity_ends
        Count,       // messages_sent
        Count,       // messages_received
        NonNegative, // mean_degree
        Count,       // detections
        NonNegative, // estimate_spread
        Count,       // substeps
        StepList,    // readaptation_steps
    ]
};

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

    /// The header of `episodes.csv`.
    pub fn episode_columns(&self) -> Vec<String> {
        let mut c = vec!["scenario".to_string(), "challenge".into(), "robots".into()];
        c.extend(self.grid.iter().map(|(k, _)| k.clone()));
        c.extend([
            "strategy".into(),
            "topology".into(),
            "rep".into(),
            "seed".into(),
        ]);
        c.extend(MEASURE_COLUMNS.map(String::from));
        c
    }

    /// The header of `timings.csv`.
    pub fn timing_columns(&self) -> Vec<String> {
        let mut c = vec!["challenge".to_string(), "robots".into()];
        c.extend(self.grid.iter().map(|(k, _)| k.clone()));
        c.extend([
            "strategy".into(),
            "topology".into(),
            "rep".into(),
            "wall_s".into(),
            "robot_steps_per_s".into(),
        ]);
        c
    }

    fn combos(&self) -> Vec<Vec<String>> {
        let mut out = vec![Vec::new()];
        for (_, values) in &self.grid {
            out = out
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut n = c.clone();
                        n.push(v.clone());
                        n
                    })
                })
                .collect();
        }
        out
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
            ..RunOptions::default()
        }
    }

    /// Every episode of the grid with its key, sorted by key (baselines included).
    pub fn episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        self.check()?;
        let per_combo = self.strategies.len() as u128
            * self.topologies.len() as u128
            * self.challenges.len() as u128;
        let mut cells = self.robots.len() as u128 * per_combo;
        for (_, values) in &self.grid {
            cells = cells.saturating_mul(values.len() as u128);
        }
        crate::limits::check_grid_size(cells, self.reps)?;
        let bad = |key: &str, name: &str, e: String| {
            LabError::from(crate::run_options::name_refusal(key, name, &e))
        };
        let strategies = self
            .strategies
            .iter()
            .map(|s| {
                self.plugins
                    .strategy(s)
                    .map_err(|e| bad("strategies", s, e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let topologies = self
            .topologies
            .iter()
            .map(|s| {
                self.plugins
                    .topology(s)
                    .map_err(|e| bad("topologies", s, e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut out: Vec<(SweepKey, EpisodeConfig)> = Vec::new();
        for combo in self.combos() {
            let sc = self.scenario_for(&combo)?;
            let steps = self.steps.unwrap_or(sc.steps);
            let mut cells: Vec<(String, Vec<(StrategySpec, TopologySpec)>)> = Vec::new();
            for ch in &self.challenges {
                forage_core::challenge::Schedule::from_name(ch, &sc, steps)?;
                let pairs = strategies
                    .iter()
                    .flat_map(|s| topologies.iter().map(move |t| (s.clone(), t.clone())))
                    .collect();
                cells.push((ch.clone(), pairs));
            }
            if self.baselines {
                cells.push((
                    "constant-short".into(),
                    vec![
                        (StrategyKind::Always.into(), TopologySpec::None),
                        (StrategyKind::Never.into(), TopologySpec::None),
                    ],
                ));
            }
            for (ch, pairs) in cells {
                for &robots in &self.robots {
                    for rep in 0..self.reps {
                        let mut seed = paired_seed(self.seed, &sc.name, &ch, robots, rep);
                        if !combo.is_empty() {
                            seed = derive(seed, label_hash(&combo.join(";")));
                        }
                        for (strategy, topology) in &pairs {
                            let mut c = EpisodeConfig::new(sc.clone(), strategy.clone(), &ch, seed);
                            c.robots = robots;
                            c.steps = self.steps;
                            c.topology = topology.clone();
                            let key = SweepKey {
                                challenge: ch.clone(),
                                robots,
                                grid: combo.clone(),
                                strategy: strategy.name().to_string(),
                                topology: topology.to_string(),
                                rep,
                            };
                            out.push((key, c));
                        }
                    }
                }
            }
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out.dedup_by(|a, b| a.0 == b.0);
        Ok(out)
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
    /// `baselines`): what a resume given other values would change.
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
        ]
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
    }

    /// Checks every cell of the grid as an episode (its first replicate is built, not run):
    /// every value of every dimension and every scenario key for every topology, so that a
    /// bad value is refused before a sweep folder is made.
    pub fn validate_cells(&self) -> Result<(), LabError> {
        for (key, cfg) in self.episodes()? {
            if key.rep == 0 {
                Episode::new(cfg)?;
            }
        }
        Ok(())
    }
}

/// Runs the episodes on `jobs` threads (0 = all cores), calling `done` as each one finishes
/// (from the worker thread). Stops at the first error.
pub fn run_streaming<F>(
    episodes: Vec<(SweepKey, EpisodeConfig)>,
    jobs: usize,
    done: F,
) -> Result<(), LabError>
where
    F: Fn(&SweepKey, &EpisodeResult) + Sync,
{
    crate::limits::check_jobs(jobs)?;
    let work = || {
        episodes
            .into_par_iter()
            .try_for_each(|(key, cfg)| -> Result<(), LabError> {
                let r = Episode::new(cfg)?.run();
                done(&key, &r);
                Ok(())
            })
    };
    if jobs == 0 {
        return work();
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| LabError::Threads(e.to_string()))?
        .install(work)
}

/// One `episodes.csv` row: the fields, formatted as `Display` formats them.
pub fn episode_record(k: &SweepKey, r: &EpisodeResult) -> Vec<String> {
    let s = &r.summary;
    let mut f = vec![s.scenario.clone()];
    f.extend(k.fields());
    f.extend(
        [
            &s.seed as &dyn std::fmt::Display,
            &s.steps,
            &s.delivered,
            &s.delivered_per_robot,
            &s.give_ups,
            &s.abandons,
            &s.path_trips,
            &s.cache_transfers,
            &s.contacts,
            &s.blocked_sightings,
            &s.steps_searching,
            &s.steps_queueing,
            &s.steps_queueing_tam,
            &s.steps_queueing_landmark,
            &s.steps_in_tam,
            &s.steps_on_path,
            &s.cache_activities,
            &s.give_up_share,
            &s.median_give_up_steps,
            &s.mean_cache_activity_steps,
            &s.partitioning_share,
            &s.learning_events,
            &s.activity_ends,
            &s.messages_sent,
            &s.messages_received,
            &s.mean_degree,
            &s.detections,
            &s.estimate_spread,
            &s.substeps,
        ]
        .map(ToString::to_string),
    );
    f.push(readaptation_field(&s.readaptation_steps));
    f
}

/// The `readaptation_steps` field: one entry per change, `;`-separated, `-` where the share
/// did not move half way (empty for a constant challenge).
pub fn readaptation_field(steps: &[Option<u64>]) -> String {
    steps
        .iter()
        .map(|s| s.map_or_else(|| "-".to_string(), |n| n.to_string()))
        .collect::<Vec<_>>()
        .join(";")
}

/// One `timings.csv` row.
pub fn timing_record(k: &SweepKey, r: &EpisodeResult) -> Vec<String> {
    let mut f = k.fields();
    f.push(r.summary.wall_s.to_string());
    f.push(r.summary.robot_steps_per_s.to_string());
    f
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

/// Reads `episodes.csv` text (named `path` in errors): a clear error for a foreign or
/// malformed file (the parser checks every row's field count); a torn last row (no line break
/// at the end) is dropped.
pub fn read_rank_rows(path: &str, text: &str) -> Result<Vec<RankRow>, LabError> {
    let err = |m: String| LabError::Content {
        path: path.to_string(),
        message: m,
    };
    let table = Table::parse(path, text)?;
    if table.header.is_empty() {
        return Err(err("empty file: expected the episodes.csv header".into()));
    }
    let find = |name: &str| {
        table.column(name).ok_or_else(|| {
            err(format!("not a forage episodes.csv: no `{name}` column (expected the header of `forage-cli sweep`)"))
        })
    };
    let (ic, ir, is, it, id, im) = (
        find("challenge")?,
        find("robots")?,
        find("strategy")?,
        find("topology")?,
        find("delivered")?,
        find("mean_degree")?,
    );
    let irep = find("rep")?;
    if is < ir {
        return Err(err(
            "not a forage episodes.csv: `strategy` comes before `robots`".into(),
        ));
    }
    let mut out = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for f in &table.rows {
        let line = f.position().map_or(0, csv::Position::line);
        let refuse = |i: usize, message: String, allowed: &str| {
            LabError::from(Refusal::new(
                Origin::CsvRow {
                    path: path.to_string(),
                    line,
                },
                &table.header[i],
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
        let robots = whole(ir, u64::from(forage_core::limits::MAX_ROBOTS))? as u32;
        let rep = whole(irep, crate::limits::MAX_REPS)?;
        let row = RankRow {
            key: SweepKey {
                challenge: f[ic].to_string(),
                robots,
                grid: f.iter().take(is).skip(ir + 1).map(str::to_string).collect(),
                strategy: f[is].to_string(),
                topology: f[it].to_string(),
                rep,
            },
            delivered: num(id)?,
            mean_degree: num(im)?,
        };
        if !seen.insert(row.key.clone()) {
            return Err(refuse(
                is,
                "a second row of one cell (challenge, robots, grid, strategy, topology, rep)"
                    .into(),
                "one row per cell",
            ));
        }
        out.push(row);
    }
    if out.is_empty() {
        return Err(err("holds no rows (only a header): nothing to rank".into()));
    }
    Ok(out)
}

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
type CellData = BTreeMap<String, BTreeMap<u64, (f64, f64)>>;

fn entries(cands: &CellData, sample: Option<&[usize]>, reps: &[u64]) -> Vec<Entry> {
    cands
        .iter()
        .map(|(t, by_rep)| {
            let (mut sum, mut cost, mut n) = (0.0, 0.0, 0usize);
            match sample {
                None => {
                    for (d, c) in by_rep.values() {
                        sum += d;
                        cost += c;
                        n += 1;
                    }
                }
                Some(idx) => {
                    for &i in idx {
                        if let Some((d, c)) = reps.get(i).and_then(|r| by_rep.get(r)) {
                            sum += d;
                            cost += c;
                            n += 1;
                        }
                    }
                }
            }
            let n = n.max(1) as f64;
            Entry {
                candidate: t.clone(),
                mean: sum / n,
                cost: cost / n,
            }
        })
        .collect()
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
    let order: Vec<&str> = order.iter().map(String::as_str).collect();
    let order = order.as_slice();
    let mut cells: BTreeMap<CellKey, CellData> = BTreeMap::new();
    let mut all_reps: Vec<u64> = Vec::new();
    for r in rows {
        cells
            .entry((
                r.key.strategy.clone(),
                r.key.robots,
                r.key.grid.clone(),
                r.key.challenge.clone(),
            ))
            .or_default()
            .entry(r.key.topology.clone())
            .or_default()
            .insert(
                r.key.rep,
                (r.delivered, r.mean_degree * f64::from(r.key.robots) / 2.0),
            );
        all_reps.push(r.key.rep);
    }
    all_reps.sort_unstable();
    all_reps.dedup();
    cells.retain(|_, c| c.len() >= 2);
    let mut out_cells = Vec::new();
    for ((strategy, robots, grid, challenge), cands) in &cells {
        let e = entries(cands, None, &all_reps);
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
            let common: Vec<u64> = ra.keys().filter(|k| rb.contains_key(k)).copied().collect();
            let xa: Vec<f64> = common.iter().map(|k| ra[k].0).collect();
            let xb: Vec<f64> = common.iter().map(|k| rb[k].0).collect();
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
    let standings =
        |filter: &dyn Fn(&CellKey) -> bool, sample: Option<&[usize]>| -> Vec<Standing> {
            let cs: Vec<Vec<Entry>> = cells
                .iter()
                .filter(|(k, _)| filter(k))
                .map(|(_, c)| entries(c, sample, &all_reps))
                .collect();
            let pts = match points {
                Some(p) => p.to_vec(),
                None => default_points(cs.first().map(|c| c.len()).unwrap_or(0)),
            };
            borda(&cs, &pts, order)
        };
    let stability = |filter: &dyn Fn(&CellKey) -> bool, winner: Option<String>| -> f64 {
        let Some(w) = winner else { return 0.0 };
        bootstrap_share(all_reps.len(), resamples, seed, |idx| {
            standings(filter, Some(idx))
                .first()
                .map(|s| s.candidate == w)
                .unwrap_or(false)
        })
    };
    let strategies: Vec<String> = {
        let mut v: Vec<String> = cells.keys().map(|k| k.0.clone()).collect();
        v.dedup();
        v
    };
    let per_strategy = strategies
        .into_iter()
        .map(|s| {
            let f = |k: &CellKey| k.0 == s;
            let t = standings(&f, None);
            let share = stability(&f, t.first().map(|w| w.candidate.clone()));
            (s.clone(), t, share)
        })
        .collect();
    let all = |_: &CellKey| true;
    let t = standings(&all, None);
    let share = stability(&all, t.first().map(|w| w.candidate.clone()));
    BordaReport {
        cells: out_cells,
        per_strategy,
        overall: (t, share),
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
