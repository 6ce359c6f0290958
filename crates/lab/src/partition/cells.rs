//! The partition sweep's episodes made by index ([`GridCells`]): the grid's cells in key
//! order without listing them, so that a sweep of a million episodes holds its dimensions,
//! one scenario per combination of the extra dimensions, and nothing per episode.
//!
//! Key order is challenge, team size, the extra dimensions' values, strategy, topology,
//! replicate (`SweepKey`'s `Ord`). Each dimension's values are sorted and kept once, so episode
//! i is a mixed-radix number: the challenges (each with its own strategy-topology pairs: the
//! baselines add theirs under `constant-short`) are blocks, and inside a block
//! `i = ((robots * combos + combo) * pairs + pair) * reps + rep`.

use std::sync::Arc;

use forage_comms::TopologySpec;
use forage_core::episode::{Episode, EpisodeConfig};
use forage_core::rng::{derive, label_hash, paired_seed};
use forage_core::scenario::Scenario;
use forage_decision::{StrategyKind, StrategySpec};

use crate::error::LabError;
use crate::folder::grid::{Cells, SweepKey};
use crate::partition::grid::GridSpec;

impl GridSpec {
    /// Every episode of the grid with its key, sorted by key (baselines included), listed
    /// whole: [`GridCells`] makes them one at a time.
    pub fn episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        let cells = GridCells::new(self)?;
        Ok((0..cells.len()).map(|i| cells.get(i)).collect())
    }

    /// Checks every cell of the grid as an episode (its first replicate is built, not run):
    /// every value of every dimension and every scenario key for every topology, so that a
    /// bad value is refused before a sweep folder is made.
    ///
    /// Only the first replicates are built, one at a time (nothing is listed); the grid's size
    /// and its time series are checked for all its replicates.
    pub fn validate_cells(&self) -> Result<(), LabError> {
        let cells = GridCells::new(self)?;
        // The replicate is the last key field: every `reps`-th episode is a replicate 0.
        for i in (0..cells.len()).step_by(self.reps as usize) {
            Episode::new(cells.get(i).1)?;
        }
        Ok(())
    }
}

/// One challenge's block of the grid.
struct Block {
    challenge: String,
    /// The strategy-topology pairs, sorted and kept once by their key names.
    pairs: Vec<Pair>,
    /// The index of the block's first episode.
    start: usize,
}

struct Pair {
    strategy: String,
    topology: String,
    spec: StrategySpec,
    structure: TopologySpec,
}

/// A [`GridSpec`]'s episodes by index (see the module docs).
pub struct GridCells {
    blocks: Vec<Block>,
    robots: Vec<u32>,
    /// Each extra dimension's values, sorted and kept once.
    dims: Vec<Vec<String>>,
    /// The scenario of each combination of the extra dimensions, in combination order.
    scenarios: Vec<Arc<Scenario>>,
    reps: u64,
    seed: u64,
    steps: Option<u64>,
    timeseries_every: Option<u64>,
    len: usize,
}

fn sorted_once<T: Ord>(mut v: Vec<T>) -> Vec<T> {
    v.sort();
    v.dedup();
    v
}

impl GridCells {
    /// The cells of `grid` (checked as [`GridSpec::episodes`] checks it: every name resolves,
    /// every challenge schedules in every combination's scenario).
    pub fn new(grid: &GridSpec) -> Result<GridCells, LabError> {
        grid.check()?;
        grid.check_size()?;
        let bad = |key: &str, name: &str, e: String| {
            LabError::from(crate::run_options::name_refusal(key, name, &e))
        };
        let strategies = grid
            .strategies
            .iter()
            .map(|s| {
                grid.plugins
                    .strategy(s)
                    .map_err(|e| bad("strategies", s, e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let topologies = grid
            .topologies
            .iter()
            .map(|s| {
                grid.plugins
                    .topology(s)
                    .map_err(|e| bad("topologies", s, e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let dims: Vec<Vec<String>> = grid
            .grid
            .iter()
            .map(|(_, values)| sorted_once(values.clone()))
            .collect();
        let mut scenarios = Vec::new();
        for_each_combo(&dims, &mut |combo| {
            let sc = Arc::new(grid.scenario_for(combo)?);
            let steps = grid.steps.unwrap_or(sc.steps);
            for ch in &grid.challenges {
                forage_core::challenge::Schedule::from_name(ch, &sc, steps)?;
            }
            scenarios.push(sc);
            Ok(())
        })?;
        let pair = |spec: &StrategySpec, structure: &TopologySpec| Pair {
            strategy: spec.name().to_string(),
            topology: structure.to_string(),
            spec: spec.clone(),
            structure: structure.clone(),
        };
        let mut by_challenge: Vec<(String, Vec<Pair>)> = Vec::new();
        fn block_of<'a>(blocks: &'a mut Vec<(String, Vec<Pair>)>, ch: &str) -> &'a mut Vec<Pair> {
            let i = match blocks.iter().position(|(c, _)| c == ch) {
                Some(i) => i,
                None => {
                    blocks.push((ch.to_string(), Vec::new()));
                    blocks.len() - 1
                }
            };
            &mut blocks[i].1
        }
        for ch in &grid.challenges {
            let pairs = block_of(&mut by_challenge, ch);
            for s in &strategies {
                for t in &topologies {
                    pairs.push(pair(s, t));
                }
            }
        }
        if grid.baselines {
            let pairs = block_of(&mut by_challenge, "constant-short");
            for s in [StrategyKind::Always, StrategyKind::Never] {
                pairs.push(pair(&s.into(), &TopologySpec::None));
            }
        }
        by_challenge.sort_by(|a, b| a.0.cmp(&b.0));
        let robots = sorted_once(grid.robots.clone());
        let per_pair = robots.len() * scenarios.len() * grid.reps as usize;
        let mut blocks = Vec::new();
        let mut start = 0usize;
        for (challenge, mut pairs) in by_challenge {
            // Stable: of two pairs with one key, the first listed is kept.
            pairs.sort_by(|a, b| (&a.strategy, &a.topology).cmp(&(&b.strategy, &b.topology)));
            pairs.dedup_by(|a, b| a.strategy == b.strategy && a.topology == b.topology);
            let n = pairs.len() * per_pair;
            blocks.push(Block {
                challenge,
                pairs,
                start,
            });
            start += n;
        }
        let cells = GridCells {
            blocks,
            robots,
            dims,
            scenarios,
            reps: grid.reps,
            seed: grid.seed,
            steps: grid.steps,
            timeseries_every: grid.timeseries_every,
            len: start,
        };
        cells.check_series()?;
        Ok(cells)
    }

    /// The time-series rows of every episode against the cap of a sweep folder.
    fn check_series(&self) -> Result<(), LabError> {
        let Some(every) = self.timeseries_every else {
            return Ok(());
        };
        let per_scenario: u64 = self
            .blocks
            .iter()
            .map(|b| b.pairs.len() as u64)
            .sum::<u64>()
            * self.robots.len() as u64
            * self.reps;
        let rows = self.scenarios.iter().fold(0u64, |n, sc| {
            let steps = self.steps.unwrap_or(sc.steps);
            let per = forage_core::recorders::samples(every, steps);
            n.saturating_add(per.saturating_mul(per_scenario))
        });
        crate::limits::check_series_rows(rows, every)
    }

    /// Where episode `i` sits: (block, team size, combination, pair, replicate) indices.
    fn place(&self, i: usize) -> (usize, usize, usize, usize, u64) {
        let b = self.blocks.partition_point(|b| b.start <= i) - 1;
        let block = &self.blocks[b];
        let mut rest = i - block.start;
        let reps = self.reps as usize;
        let rep = rest % reps;
        rest /= reps;
        let pair = rest % block.pairs.len();
        rest /= block.pairs.len();
        let combo = rest % self.scenarios.len();
        (b, rest / self.scenarios.len(), combo, pair, rep as u64)
    }

    /// The key of the episode at `place` ([`GridCells::place`]).
    fn key_at(&self, (b, r, c, p, rep): (usize, usize, usize, usize, u64)) -> SweepKey {
        let block = &self.blocks[b];
        SweepKey {
            challenge: block.challenge.clone(),
            robots: self.robots[r],
            grid: self.combo(c),
            strategy: block.pairs[p].strategy.clone(),
            topology: block.pairs[p].topology.clone(),
            rep,
        }
    }

    /// The values of combination `c`, in the grid's dimension order.
    fn combo(&self, mut c: usize) -> Vec<String> {
        let mut out = vec![String::new(); self.dims.len()];
        for (d, values) in self.dims.iter().enumerate().rev() {
            out[d] = values[c % values.len()].clone();
            c /= values.len();
        }
        out
    }
}

/// Calls `f` with every combination of `dims`' values, the last dimension fastest (key order).
fn for_each_combo(
    dims: &[Vec<String>],
    f: &mut dyn FnMut(&[String]) -> Result<(), LabError>,
) -> Result<(), LabError> {
    fn go(
        dims: &[Vec<String>],
        at: &mut Vec<String>,
        f: &mut dyn FnMut(&[String]) -> Result<(), LabError>,
    ) -> Result<(), LabError> {
        let Some((first, rest)) = dims.split_first() else {
            return f(at);
        };
        for v in first {
            at.push(v.clone());
            go(rest, at, f)?;
            at.pop();
        }
        Ok(())
    }
    go(dims, &mut Vec::new(), f)
}

impl Cells for GridCells {
    fn len(&self) -> usize {
        self.len
    }

    fn key(&self, i: usize) -> SweepKey {
        self.key_at(self.place(i))
    }

    fn get(&self, i: usize) -> (SweepKey, EpisodeConfig) {
        let at = self.place(i);
        let (b, _, c, p, _) = at;
        let key = self.key_at(at);
        let sc = &self.scenarios[c];
        let mut seed = paired_seed(self.seed, &sc.name, &key.challenge, key.robots, key.rep);
        if !key.grid.is_empty() {
            seed = derive(seed, label_hash(&key.grid.join(";")));
        }
        let pair = &self.blocks[b].pairs[p];
        let mut cfg = EpisodeConfig::new(Arc::clone(sc), pair.spec.clone(), &key.challenge, seed);
        cfg.robots = key.robots;
        cfg.steps = self.steps;
        cfg.topology = pair.structure.clone();
        cfg.timeseries_every = self.timeseries_every;
        (key, cfg)
    }

    fn index_of(&self, fields: &[&[u8]]) -> Option<usize> {
        let key = SweepKey::from_fields(fields)?;
        if key.grid.len() != self.dims.len() || key.rep >= self.reps {
            return None;
        }
        let b = self
            .blocks
            .binary_search_by(|b| b.challenge.as_str().cmp(&key.challenge))
            .ok()?;
        let block = &self.blocks[b];
        let r = self.robots.binary_search(&key.robots).ok()?;
        let mut c = 0;
        for (values, v) in self.dims.iter().zip(&key.grid) {
            c = c * values.len() + values.binary_search(v).ok()?;
        }
        let p = block
            .pairs
            .binary_search_by(|p| {
                (p.strategy.as_str(), p.topology.as_str())
                    .cmp(&(key.strategy.as_str(), key.topology.as_str()))
            })
            .ok()?;
        let within = ((r * self.scenarios.len() + c) * block.pairs.len() + p) * self.reps as usize;
        Some(block.start + within + key.rep as usize)
    }
}

#[cfg(test)]
mod tests;
