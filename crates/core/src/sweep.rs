//! Sweeps (MODEL.md §4): the grid strategy x topology x team size x challenge x replicate,
//! run in parallel with each finished episode streamed to a callback (nothing piles up), and
//! the episode rows read back for the Borda ranking.
//!
//! Seeds are paired: an episode's seed derives from (sweep seed, scenario, challenge, team size,
//! replicate), never from the strategy or the structure, so every structure meets the same
//! starting positions and initial estimates.

use std::fmt::Write as _;

use forage_comms::TopologySpec;
use forage_decision::StrategyKind;
use rayon::prelude::*;

use crate::borda::{Entry, Standing, borda, default_points};
use crate::calibrate::paired_seed;
use crate::episode::{Episode, EpisodeConfig, EpisodeResult};
use crate::error::CoreError;
use crate::scenario::Scenario;

/// The grid of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// The scenario (overrides applied).
    pub scenario: Scenario,
    /// Strategies.
    pub strategies: Vec<StrategyKind>,
    /// Communication structures.
    pub topologies: Vec<TopologySpec>,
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
}

/// Where an episode sits in the grid; orders the result files.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SweepKey {
    /// Challenge.
    pub challenge: String,
    /// Team size.
    pub robots: u32,
    /// Strategy name.
    pub strategy: String,
    /// Topology name.
    pub topology: String,
    /// Replicate.
    pub rep: u64,
}

/// The fixed tie-break order of structures (after cost).
pub const TOPOLOGY_ORDER: &[&str] = &["none", "ring", "small-world:0.2", "full", "gama"];

impl SweepSpec {
    /// Every episode of the grid with its key, in key order.
    pub fn episodes(&self) -> Vec<(SweepKey, EpisodeConfig)> {
        let mut out = Vec::new();
        for challenge in &self.challenges {
            for &robots in &self.robots {
                for rep in 0..self.reps {
                    let seed = paired_seed(self.seed, &self.scenario.name, challenge, robots, rep);
                    for &strategy in &self.strategies {
                        for topology in &self.topologies {
                            let mut c = EpisodeConfig::new(
                                self.scenario.clone(),
                                strategy,
                                challenge,
                                seed,
                            );
                            c.robots = robots;
                            c.steps = self.steps;
                            c.topology = topology.clone();
                            let key = SweepKey {
                                challenge: challenge.clone(),
                                robots,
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
        out
    }
}

/// Runs the episodes on `jobs` threads (0 = all cores), calling `done` as each one finishes
/// (from the worker thread). Stops at the first error.
pub fn run_streaming<F>(
    episodes: Vec<(SweepKey, EpisodeConfig)>,
    jobs: usize,
    done: F,
) -> Result<(), CoreError>
where
    F: Fn(&SweepKey, &EpisodeResult) + Sync,
{
    let work = || {
        episodes
            .into_par_iter()
            .try_for_each(|(key, cfg)| -> Result<(), CoreError> {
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
        .map_err(|e| CoreError::Io {
            path: "thread pool".into(),
            message: e.to_string(),
        })?
        .install(work)
}

/// The columns of `episodes.csv` (configuration, seed, every reproducible measure).
pub const EPISODE_COLUMNS: &str = "scenario,challenge,robots,strategy,topology,rep,seed,steps,delivered,give_ups,abandons,path_trips,cache_transfers,contacts,blocked_sightings,steps_searching,steps_queueing,steps_in_tam,steps_on_path,cache_activities,give_up_share,median_give_up_steps,mean_cache_activity_steps,partitioning_share,learning_events,activity_ends,messages_sent,messages_received,mean_degree,detections,estimate_spread";

/// The columns of `timings.csv`.
pub const TIMING_COLUMNS: &str = "challenge,robots,strategy,topology,rep,wall_s,robot_steps_per_s";

/// One `episodes.csv` line (no newline).
pub fn episode_line(k: &SweepKey, r: &EpisodeResult) -> String {
    let s = &r.summary;
    let mut l = String::new();
    let _ = write!(
        l,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        s.scenario,
        k.challenge,
        k.robots,
        k.strategy,
        k.topology,
        k.rep,
        s.seed,
        s.steps,
        s.delivered,
        s.give_ups,
        s.abandons,
        s.path_trips,
        s.cache_transfers,
        s.contacts,
        s.blocked_sightings,
        s.steps_searching,
        s.steps_queueing,
        s.steps_in_tam,
        s.steps_on_path,
        s.cache_activities,
        s.give_up_share,
        s.median_give_up_steps,
        s.mean_cache_activity_steps,
        s.partitioning_share,
        s.learning_events,
        s.activity_ends,
        s.messages_sent,
        s.messages_received,
        s.mean_degree,
        s.detections,
        s.estimate_spread
    );
    l
}

/// One `timings.csv` line (no newline).
pub fn timing_line(k: &SweepKey, r: &EpisodeResult) -> String {
    format!(
        "{},{},{},{},{},{},{}",
        k.challenge,
        k.robots,
        k.strategy,
        k.topology,
        k.rep,
        r.summary.wall_s,
        r.summary.robot_steps_per_s
    )
}

/// What the Borda ranking needs of one episode row.
#[derive(Clone, Debug, PartialEq)]
pub struct RankRow {
    /// Challenge.
    pub challenge: String,
    /// Team size.
    pub robots: u32,
    /// Strategy.
    pub strategy: String,
    /// Topology.
    pub topology: String,
    /// Delivered objects.
    pub delivered: f64,
    /// Mean degree (links held = mean_degree * robots / 2).
    pub mean_degree: f64,
}

/// Reads `episodes.csv` text (named `path` in errors): a clear error for a foreign or
/// malformed file; a torn last line (no newline at the end) is dropped.
pub fn read_rank_rows(path: &str, text: &str) -> Result<Vec<RankRow>, CoreError> {
    let err = |m: String| CoreError::Io {
        path: path.to_string(),
        message: m,
    };
    let mut lines: Vec<&str> = text.split('\n').collect();
    // The last piece is "" after a final newline, or a torn line of an interrupted write.
    lines.pop();
    let header = lines
        .first()
        .ok_or_else(|| err("empty file: expected the episodes.csv header".into()))?;
    let cols: Vec<&str> = header.split(',').collect();
    let find = |name: &str| {
        cols.iter()
            .position(|c| *c == name)
            .ok_or_else(|| err(format!("not a forage episodes.csv: no `{name}` column (expected the header {EPISODE_COLUMNS})")))
    };
    let (ic, ir, is, it, id, im) = (
        find("challenge")?,
        find("robots")?,
        find("strategy")?,
        find("topology")?,
        find("delivered")?,
        find("mean_degree")?,
    );
    let mut out = Vec::new();
    for (n, line) in lines.iter().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != cols.len() {
            return Err(err(format!(
                "line {}: {} fields, the header has {}",
                n + 1,
                f.len(),
                cols.len()
            )));
        }
        let num = |i: usize| {
            f[i].parse::<f64>().map_err(|_| {
                err(format!(
                    "line {}: `{}` = {:?} is not a number",
                    n + 1,
                    cols[i],
                    f[i]
                ))
            })
        };
        out.push(RankRow {
            challenge: f[ic].to_string(),
            robots: num(ir)? as u32,
            strategy: f[is].to_string(),
            topology: f[it].to_string(),
            delivered: num(id)?,
            mean_degree: num(im)?,
        });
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
    /// Challenge.
    pub challenge: String,
    /// (topology, mean delivered, mean links held, replicates), best first.
    pub ranked: Vec<(String, f64, f64, usize)>,
}

/// A Borda cell: (strategy, team size, challenge).
type CellKey = (String, u32, String);
/// Summed delivered, summed links held, replicates.
type Sums = (f64, f64, usize);

/// The Borda ranking of a sweep: per strategy and over all strategies.
#[derive(Clone, Debug, PartialEq)]
pub struct BordaReport {
    /// Every cell.
    pub cells: Vec<CellResult>,
    /// Per strategy: its standings.
    pub per_strategy: Vec<(String, Vec<Standing>)>,
    /// Over all cells of all strategies.
    pub overall: Vec<Standing>,
}

/// Ranks the structures in every (strategy, team size, challenge) cell and sums Borda points.
pub fn borda_report(rows: &[RankRow]) -> BordaReport {
    use std::collections::BTreeMap;
    let mut cells: BTreeMap<CellKey, BTreeMap<String, Sums>> = BTreeMap::new();
    for r in rows {
        let e = cells
            .entry((r.strategy.clone(), r.robots, r.challenge.clone()))
            .or_default()
            .entry(r.topology.clone())
            .or_insert((0.0, 0.0, 0));
        e.0 += r.delivered;
        e.1 += r.mean_degree * f64::from(r.robots) / 2.0;
        e.2 += 1;
    }
    let mut out_cells = Vec::new();
    let mut by_strategy: BTreeMap<String, Vec<Vec<Entry>>> = BTreeMap::new();
    let mut all = Vec::new();
    for ((strategy, robots, challenge), cands) in cells {
        let entries: Vec<Entry> = cands
            .iter()
            .map(|(t, (sum, cost, n))| Entry {
                candidate: t.clone(),
                mean: sum / *n as f64,
                cost: cost / *n as f64,
            })
            .collect();
        let order = crate::borda::rank_cell(&entries, TOPOLOGY_ORDER);
        let ranked = order
            .iter()
            .map(|&i| {
                (
                    entries[i].candidate.clone(),
                    entries[i].mean,
                    entries[i].cost,
                    cands[&entries[i].candidate].2,
                )
            })
            .collect();
        out_cells.push(CellResult {
            strategy: strategy.clone(),
            robots,
            challenge,
            ranked,
        });
        by_strategy
            .entry(strategy)
            .or_default()
            .push(entries.clone());
        all.push(entries);
    }
    let points = |cells: &[Vec<Entry>]| default_points(cells.first().map(|c| c.len()).unwrap_or(0));
    let per_strategy = by_strategy
        .into_iter()
        .map(|(s, c)| (s, borda(&c, &points(&c), TOPOLOGY_ORDER)))
        .collect();
    let overall = borda(&all, &points(&all), TOPOLOGY_ORDER);
    BordaReport {
        cells: out_cells,
        per_strategy,
        overall,
    }
}
