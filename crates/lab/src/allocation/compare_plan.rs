//! The task-allocation comparison as a sweep grid (MODEL.md §3.5, §4): a [`ComparePlan`] is
//! what `forage-cli sweep --scenario allocation-small` runs in a sweep folder (its
//! `grid.json`), one `episodes.csv` row per episode (delivered, travels, final distance,
//! settling period, messages), and the [`Comparison`] is read back from those rows
//! (`allocation.md` / `allocation.csv`), so that a resumed, sharded or merged run reports the
//! same bytes as an uninterrupted one. Seeds are paired: replicate k has the same seed in
//! every configuration.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use forage_core::{Episode, EpisodeConfig, EpisodeResult, Scenario, StrategySpec, TopologySpec};
use serde::{Deserialize, Serialize};

use super::compare::{Comparison, ConfigRow, final_distance, settling_period};
use super::curve_files::parse_curves;
use super::curves::{CurveKey, Curves};
use super::optimum::{
    Distribution, EnvelopeBest, Optimum, envelope_best, envelope_regions_for, optimum, regions_for,
};
use super::{REFERENCE_CURVES, REFERENCE_CURVES_NAME, apply_reference};
use crate::error::LabError;
use crate::folder::grid::SweepKey;
use crate::folder::grid::{FinishedRow, RowMaker, SweepGrid};
use crate::folder::journal::Ranking;
use crate::folder::{Folder, join};
use crate::io::output::write_atomic;
use crate::io::table::Table;
use crate::partition::rows::timing_record;
use crate::plugins::Plugins;

/// What to compare (saved as a sweep folder's `grid.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComparePlan {
    /// Built-in allocation scenario name or path.
    pub scenario: String,
    /// `key=value` overrides.
    pub set: Vec<String>,
    /// Strategy names (allocation strategies).
    pub strategies: Vec<String>,
    /// Structure names.
    pub topologies: Vec<String>,
    /// Replicates per configuration.
    pub reps: u64,
    /// Base seed.
    pub seed: u64,
    /// Episode length (the scenario's when `None`).
    pub steps: Option<u64>,
    /// The curves CSV whose optimum the distances are measured to (`None`: the built-in
    /// reference curves, [`REFERENCE_CURVES`]).
    pub curves: Option<PathBuf>,
    /// The scenario text to run instead of loading `scenario` (source name, text): a resumed
    /// sweep runs from the copy its folder recorded. Not saved in `grid.json`.
    #[serde(skip)]
    pub scenario_text: Option<(String, String)>,
    /// The curves text to use instead of reading `curves` (source name, text): a resumed sweep
    /// uses the copy its folder recorded. Not saved in `grid.json`.
    #[serde(skip)]
    pub curves_text: Option<(String, String)>,
    /// A user crate's strategies and structures the names may also be (not saved in
    /// `grid.json`: a folder of a plugin sweep is opened with the same plugins).
    #[serde(skip)]
    pub plugins: Plugins,
}

/// The allocation comparison's sweep folder.
pub type AllocationFolder = Folder<ComparePlan>;

/// The measure columns of an allocation sweep's `episodes.csv` (after the key and the seed).
/// `distance` is `-` for an episode shorter than one period, `settling` `-` when the
/// marginal utilities never settled.
pub const ALLOCATION_COLUMNS: [&str; 8] = [
    "steps",
    "delivered",
    "travels",
    "set_offs",
    "door_give_ups",
    "distance",
    "settling",
    "messages_sent",
];

/// The scenario, the optimum and the curves a plan measures against.
#[derive(Clone, Debug)]
pub struct Target {
    /// The scenario in force (reference curves applied for `estimator = "curve"`).
    pub scenario: Scenario,
    /// The optimum of the curves at the scenario's rates.
    pub optimum: Optimum,
    /// Every distribution within one SE of the best.
    pub near: Vec<Distribution>,
    /// The optimum of the curves' concave envelopes, where D's gain rule rests under
    /// `estimator = "curve"` (scored on the measured curves).
    pub envelope: EnvelopeBest,
    /// Where the curves came from.
    pub curves_source: String,
}

impl ComparePlan {
    /// The strategy named `s`: a plugin's, else a built-in one.
    fn strategy(&self, s: &str) -> Result<StrategySpec, LabError> {
        self.plugins
            .strategy(s)
            .map_err(|e| LabError::invalid("strategies", e, forage_core::AllocationKind::allowed()))
    }

    /// The structure named `t`: a plugin's, else a built-in one.
    fn topology(&self, t: &str) -> Result<TopologySpec, LabError> {
        self.plugins
            .topology(t)
            .map_err(|e| LabError::invalid("topologies", e, TopologySpec::NAMES.join(", ")))
    }
}

impl ComparePlan {
    /// The comparison of the finished folder `dir`, with `allocation.csv` and `allocation.md`
    /// written beside its `episodes.csv` (each atomically).
    pub fn write_comparison(&self, dir: &Path) -> Result<Comparison, LabError> {
        let p = dir.join(EPISODES);
        let cmp = self.comparison(&Table::read(&p)?, &p)?;
        let csv = cmp.csv().map_err(|e| LabError::io(&p, e))?;
        write_atomic(&dir.join("allocation.csv"), &csv)?;
        write_atomic(&dir.join("allocation.md"), cmp.markdown().as_bytes())?;
        Ok(cmp)
    }

    /// The curves (source name, text): the recorded copy, the file, or the built-in ones.
    fn curves_source_text(&self) -> Result<(String, String), LabError> {
        if let Some(st) = &self.curves_text {
            return Ok(st.clone());
        }
        match &self.curves {
            Some(p) => {
                let text = forage_core::files::read_text(p, forage_core::files::TABLE_CAP)
                    .map_err(|e| LabError::read(p, e))?;
                Ok((p.display().to_string(), text))
            }
            None => Ok((
                REFERENCE_CURVES_NAME.to_string(),
                REFERENCE_CURVES.to_string(),
            )),
        }
    }

    /// The curves.
    pub fn read_curves(&self) -> Result<Curves, LabError> {
        let (source, text) = self.curves_source_text()?;
        parse_curves(&source, &text)
    }

    /// The scenario (from the recorded text when there is one) with the reference curves
    /// applied; refused when it is not an allocation scenario.
    fn scenario_with(&self, curves: &Curves) -> Result<Scenario, LabError> {
        let (source, text) = match &self.scenario_text {
            Some(st) => st.clone(),
            None => forage_core::scenario::resolve(&self.scenario)?,
        };
        let mut sc = Scenario::from_toml(&source, &text, &self.set)?;
        apply_reference(&mut sc, curves)?;
        if sc.model != forage_core::scenario::ModelKind::ALLOCATION {
            return Err(LabError::invalid(
                "scenario",
                format!("{} is a task-partitioning scenario", self.scenario),
                "an allocation scenario (allocation-small, allocation-large)",
            ));
        }
        Ok(sc)
    }

    /// The scenario, the optimum and the curves the distances are measured against.
    pub fn target(&self) -> Result<Target, LabError> {
        let (source, text) = self.curves_source_text()?;
        let curves = parse_curves(&source, &text)?;
        let sc = self.scenario_with(&curves)?;
        let keys: Vec<CurveKey> = sc
            .allocation
            .rates
            .iter()
            .map(|&r| CurveKey::Rate(r))
            .collect();
        let regions = regions_for(&curves, &keys, sc.robots)?;
        let opt = optimum(&regions, sc.robots)?;
        let envelopes = envelope_regions_for(&curves, &keys, sc.robots)?;
        let envelope = envelope_best(&regions, &envelopes, sc.robots, &opt)?;
        let near = opt.near.iter().map(|s| s.distribution.clone()).collect();
        let curves_source = if source == REFERENCE_CURVES_NAME {
            format!("{source} (docs/data/allocation-curves.csv)")
        } else {
            source
        };
        Ok(Target {
            scenario: sc,
            optimum: opt,
            near,
            envelope,
            curves_source,
        })
    }

    /// The configurations (strategy, structure) by canonical name, in plan order
    /// (strategy-major), each once.
    pub fn labels(&self) -> Result<Vec<(String, String)>, LabError> {
        let mut out: Vec<(String, String)> = Vec::new();
        for s in &self.strategies {
            let spec = self.strategy(s)?;
            for t in &self.topologies {
                let label = (spec.name().to_string(), self.topology(t)?.to_string());
                if !out.contains(&label) {
                    out.push(label);
                }
            }
        }
        Ok(out)
    }

    /// The fields in which `self` and `other` differ, by name (`scenario`, `set`,
    /// `strategies`, `topologies`, `reps`, `seed`, `steps`, `curves`): what a resume given
    /// other values would change.
    pub fn differing_fields(&self, other: &ComparePlan) -> Vec<&'static str> {
        [
            ("scenario", self.scenario == other.scenario),
            ("set", self.set == other.set),
            ("strategies", self.strategies == other.strategies),
            ("topologies", self.topologies == other.topologies),
            ("reps", self.reps == other.reps),
            ("seed", self.seed == other.seed),
            ("steps", self.steps == other.steps),
            ("curves", self.curves == other.curves),
        ]
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
    }

    /// The comparison of the finished rows `table` (an `episodes.csv` of this plan): per
    /// configuration in plan order, its replicates in order. Every replicate must be there.
    pub fn comparison(&self, table: &Table, path: &Path) -> Result<Comparison, LabError> {
        let target = self.target()?;
        let col = |name: &str| {
            table.column(name).ok_or_else(|| {
                LabError::folder(path, format!("not an allocation episodes.csv: no `{name}`"))
            })
        };
        let (is, it, ir) = (col("strategy")?, col("topology")?, col("rep")?);
        let [_, id, itr, ioff, igu, idist, iset, imsg] = ALLOCATION_COLUMNS.map(col);
        let (id, itr, ioff, igu, idist, iset, imsg) =
            (id?, itr?, ioff?, igu?, idist?, iset?, imsg?);
        let mut by: BTreeMap<(&str, &str, u64), &csv::StringRecord> = BTreeMap::new();
        for r in &table.rows {
            let rep = r[ir].parse::<u64>().map_err(|_| {
                LabError::folder(path, format!("`rep` = {:?} is not a replicate", &r[ir]))
            })?;
            by.insert((&r[is], &r[it], rep), r);
        }
        let num = |r: &csv::StringRecord, i: usize| -> f64 {
            match &r[i] {
                "-" => f64::NAN,
                f => f.parse().unwrap_or(f64::NAN),
            }
        };
        let mut rows = Vec::new();
        for (strategy, topology) in self.labels()? {
            let mut row = ConfigRow {
                strategy: strategy.clone(),
                topology: topology.clone(),
                delivered: Vec::new(),
                travels: Vec::new(),
                set_offs: Vec::new(),
                door_give_ups: Vec::new(),
                distance: Vec::new(),
                settling: Vec::new(),
                messages: Vec::new(),
            };
            for rep in 0..self.reps {
                let r = by
                    .get(&(strategy.as_str(), topology.as_str(), rep))
                    .ok_or_else(|| {
                        LabError::folder(
                            path,
                            format!("no row for {strategy} / {topology} replicate {rep}"),
                        )
                    })?;
                row.delivered.push(num(r, id));
                row.travels.push(num(r, itr));
                row.set_offs.push(num(r, ioff));
                row.door_give_ups.push(num(r, igu));
                row.distance.push(num(r, idist));
                row.settling.push(r[iset].parse::<u64>().ok());
                row.messages.push(num(r, imsg));
            }
            rows.push(row);
        }
        let sc = &target.scenario;
        let range_max = forage_core::allocation::range_max(sc, sc.robots);
        let d = &sc.allocation.decision;
        Ok(Comparison {
            cooperation: (d.phi.resolve(range_max), d.phi_l.resolve(range_max)),
            scenario: sc.name.clone(),
            robots: sc.robots,
            rates: sc.allocation.rates.clone(),
            optimum: target.optimum,
            envelope: target.envelope,
            curves_source: target.curves_source,
            rows,
        })
    }
}

/// The comparison's rows: the allocation measures of [`ALLOCATION_COLUMNS`].
impl SweepGrid for ComparePlan {
    fn scenario(&self) -> &str {
        &self.scenario
    }

    fn scenario_text(&self) -> Option<&(String, String)> {
        self.scenario_text.as_ref()
    }

    fn set_scenario_text(&mut self, source_text: (String, String)) {
        self.scenario_text = Some(source_text);
    }

    fn scenario_in_force(&self) -> Result<Scenario, LabError> {
        self.scenario_with(&self.read_curves()?)
    }

    fn validate_cells(&self) -> Result<(), LabError> {
        self.target()?;
        for (key, cfg) in self.episodes()? {
            if key.rep == 0 {
                Episode::new(cfg)?;
            }
        }
        Ok(())
    }

    fn episodes(&self) -> Result<Vec<(SweepKey, EpisodeConfig)>, LabError> {
        crate::limits::check_reps(self.reps)?;
        let sc = std::sync::Arc::new(self.scenario_with(&self.read_curves()?)?);
        let mut pairs = Vec::new();
        for s in &self.strategies {
            let spec = self.strategy(s)?;
            for t in &self.topologies {
                pairs.push((spec.clone(), self.topology(t)?));
            }
        }
        crate::limits::check_grid_size(pairs.len() as u128, self.reps)?;
        let mut out = Vec::new();
        for (spec, topology) in pairs {
            for rep in 0..self.reps {
                let seed = forage_core::rng::paired_seed(
                    self.seed,
                    &sc.name,
                    "allocation",
                    sc.robots,
                    rep,
                );
                let mut cfg = EpisodeConfig::new(sc.clone(), spec.clone(), &sc.challenge, seed);
                cfg.topology = topology.clone();
                cfg.steps = self.steps;
                let key = SweepKey {
                    challenge: sc.challenge.clone(),
                    robots: sc.robots,
                    grid: Vec::new(),
                    strategy: spec.name().to_string(),
                    topology: topology.to_string(),
                    rep,
                };
                out.push((key, cfg));
            }
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out.dedup_by(|a, b| a.0 == b.0);
        Ok(out)
    }

    fn episode_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = [
            "scenario",
            "challenge",
            "robots",
            "strategy",
            "topology",
            "rep",
            "seed",
        ]
        .map(String::from)
        .to_vec();
        c.extend(ALLOCATION_COLUMNS.map(String::from));
        c
    }

    fn timing_columns(&self) -> Vec<String> {
        [
            "challenge",
            "robots",
            "strategy",
            "topology",
            "rep",
            "wall_s",
            "robot_steps_per_s",
        ]
        .map(String::from)
        .to_vec()
    }

    fn key_len(&self) -> usize {
        5
    }

    fn row_maker(&self) -> Result<RowMaker<'_>, LabError> {
        let near = self.target()?.near;
        Ok(Box::new(move |k: &SweepKey, r: &EpisodeResult| {
            let s = &r.summary;
            let al = r.allocation();
            let distance = al.map_or(f64::NAN, |a| final_distance(&a.periods, &near));
            let settling = al.and_then(|a| settling_period(&a.periods));
            let mut episode = vec![s.scenario.clone()];
            episode.extend(k.fields());
            episode.extend([
                s.seed.to_string(),
                s.steps.to_string(),
                s.delivered.to_string(),
                al.map_or(0, |a| a.travels).to_string(),
                al.map_or(0, |a| a.set_offs).to_string(),
                al.map_or(0, |a| a.door_give_ups).to_string(),
                if distance.is_finite() {
                    distance.to_string()
                } else {
                    "-".to_string()
                },
                settling.map_or_else(|| "-".to_string(), |p| p.to_string()),
                s.messages_sent.to_string(),
            ]);
            FinishedRow {
                episode,
                timing: timing_record(k, r),
                series: Vec::new(),
            }
        }))
    }

    fn check_measures(&self, steps: u64, measures: &[&str]) -> Result<(), &'static str> {
        use crate::measure::Measure::{Count, CountOrNone, NonNegativeOrNone, Steps};
        // steps, delivered, travels, set_offs, door_give_ups, distance, settling, messages_sent.
        crate::measure::check_kinds(
            &[
                Steps,
                Count,
                Count,
                Count,
                Count,
                NonNegativeOrNone,
                CountOrNone,
                Count,
            ],
            steps,
            measures,
        )
    }

    fn defining_file(&self) -> Result<Option<(String, String)>, LabError> {
        self.curves_source_text().map(Some)
    }

    fn set_defining_file(&mut self, source_text: (String, String)) {
        self.curves_text = Some(source_text);
    }

    fn report(&self, dir: &Path, _ranking: &Ranking) -> Result<String, LabError> {
        self.write_comparison(dir).map(|c| c.markdown())
    }
}

const EPISODES: &str = "episodes.csv";

impl AllocationFolder {
    /// The comparison of the finished folder, with `allocation.csv` and `allocation.md`
    /// written beside `episodes.csv` (each atomically).
    pub fn report(&self) -> Result<Comparison, LabError> {
        self.spec().write_comparison(self.dir())
    }
}

/// Joins the finished shard folders `dirs` of one allocation sweep into the folder `out` (as
/// `partition::merge` does for the partition sweep) and writes its report; returns the
/// `allocation.md` text.
pub fn merge_allocation(dirs: &[PathBuf], out: &Path) -> Result<String, LabError> {
    join(
        dirs,
        out,
        |d| AllocationFolder::open(d, None),
        |f| f.report().map(|c| c.markdown()),
    )
}

#[cfg(test)]
mod tests;

impl AllocationFolder {
    /// The same folder with `plugins` to resolve its strategy and topology names, as
    /// [`crate::SweepFolder::with_plugins`].
    pub fn with_plugins(mut self, plugins: Plugins) -> crate::allocation::AllocationFolder {
        self.spec.plugins = plugins;
        self
    }
}
