//! The task-allocation rows of the calibration table (MODEL.md §3.5, CALIBRATION.md): the world
//! is calibrated on its curves alone (each room alone, doors shut, no strategy running), and a
//! row is a team over rooms of given rates whose optimum on forage's measured curves must lie
//! within a distance of the thesis's, with few distributions within one SE of the best.
//!
//! One curves run serves every row of a scenario: each rate runs up to the largest team that
//! needs it, `reps` replicates per team size, seeded as `forage-cli curves` seeds them (so the
//! same scenario, reps and seed give the same curves there).

use std::collections::BTreeMap;

use forage_core::scenario::{CalibrationRow, Scenario};

use super::{CalOptions, Target};
use crate::allocation::curves::{Curve, CurveKey, Curves};
use crate::allocation::optimum::{Optimum, optimum, regions_for};
use crate::allocation::run::{CurvesPlan, run_curves};
use crate::error::LabError;

/// One allocation row, measured.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimumRow {
    /// The team size.
    pub robots: u32,
    /// Each room's rate, percent.
    pub rates: Vec<u32>,
    /// The target (always [`Target::Optimum`]).
    pub target: Target,
    /// The thesis's distribution.
    pub thesis: [u32; 3],
    /// The optimum of the measured curves: best, its SE, the distributions within one SE.
    pub optimum: Optimum,
    /// The Euclidean distance from the best to the thesis's distribution.
    pub distance: f64,
    /// The rooms' production cap per period, sum_i 25 Op_i (MODEL.md §3.2).
    pub cap: f64,
    /// The row's start distribution and its total per period, when it has one.
    pub start: Option<(Vec<u32>, f64)>,
    /// The thesis's distribution's total per period on the measured curves.
    pub thesis_total: f64,
    /// On target (`None`: reported only).
    pub pass: Option<bool>,
}

impl OptimumRow {
    /// The share of the cap delivered at the optimum.
    pub fn share_of_cap(&self) -> f64 {
        self.optimum.best.total / self.cap
    }
}

/// One rate's curve at a glance: what one robot alone delivers against the cap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateLine {
    /// The rate, percent.
    pub rate: u32,
    /// f(1), objects per period, and its SE.
    pub f1: (f64, f64),
    /// The cap 25 Op_i per period.
    pub cap: f64,
    /// The largest team size run at this rate.
    pub robots: u32,
}

/// The allocation calibration of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimaReport {
    /// Scenario name.
    pub scenario: String,
    /// The calibrated values and their reasons, from the scenario file.
    pub notes: Vec<(String, String)>,
    /// The forward move between two looks, speed x `look_interval` (m; MODEL.md §3.1:
    /// 0.10-0.30).
    pub forward_move: f64,
    /// Each rate the rows use.
    pub rates: Vec<RateLine>,
    /// The rows, in the scenario file's order.
    pub rows: Vec<OptimumRow>,
    /// The curves measured.
    pub curves: Curves,
    /// Episodes run.
    pub episodes: usize,
    /// Replicates per rate and team size.
    pub reps: usize,
}

/// The production cap of a room at `rate` percent per period: sources x (period /
/// production interval) x Op (25 Op_i with the thesis's 5 sources, 1,000 and 200 steps).
pub fn cap(sc: &Scenario, rate: u32) -> f64 {
    let a = &sc.allocation;
    f64::from(a.sources) * a.period as f64 / a.production_interval.max(1) as f64 * f64::from(rate)
        / 100.0
}

/// Each rate the rows of `sc` use, with the largest team that needs it.
pub fn rates_needed(sc: &Scenario) -> BTreeMap<u32, u32> {
    let mut need = BTreeMap::new();
    for row in &sc.calibration_rows {
        let team = row.robots.unwrap_or(sc.robots);
        for &rate in row.rates.as_deref().unwrap_or(&sc.allocation.rates) {
            let r = need.entry(rate).or_insert(0);
            *r = team.max(*r);
        }
    }
    need
}

/// The rows of `sc` scored on `curves` (the pure part of [`calibrate_allocation`]).
pub fn score_rows(sc: &Scenario, curves: &Curves) -> Result<Vec<OptimumRow>, LabError> {
    sc.calibration_rows
        .iter()
        .map(|row| score_row(sc, row, curves))
        .collect()
}

fn score_row(sc: &Scenario, row: &CalibrationRow, curves: &Curves) -> Result<OptimumRow, LabError> {
    let robots = row.robots.unwrap_or(sc.robots);
    let rates = row
        .rates
        .clone()
        .unwrap_or_else(|| sc.allocation.rates.clone());
    let Target::Optimum { thesis, .. } = row.target else {
        return Err(LabError::invalid(
            "target",
            format!("of an allocation row is {:?}", row.target),
            "an optimum target (the scenario's checks refuse any other)",
        ));
    };
    let keys: Vec<CurveKey> = rates.iter().map(|&r| CurveKey::Rate(r)).collect();
    let regions = regions_for(curves, &keys, robots)?;
    let opt = optimum(&regions, robots)?;
    let total_of = |d: &[u32]| -> f64 {
        regions
            .iter()
            .zip(d)
            .map(|(r, &n)| r.f.get(n as usize).copied().unwrap_or(f64::NAN))
            .sum()
    };
    let distance = crate::allocation::optimum::distance(&opt.best.distribution, &[thesis.to_vec()]);
    let pass = row.target.pass_optimum(distance, opt.near.len());
    Ok(OptimumRow {
        robots,
        cap: rates.iter().map(|&r| cap(sc, r)).sum(),
        start: row.start.as_ref().map(|s| (s.clone(), total_of(s))),
        thesis_total: total_of(&thesis),
        rates,
        target: row.target,
        thesis,
        distance,
        optimum: opt,
        pass,
    })
}

/// Runs the curves the allocation rows of scenario `name` (with `set` applied) need and scores
/// the rows on them; `o.reps` replicates, `o.seed`, `o.jobs` threads. A scenario without rows
/// is refused naming the file and the key.
pub fn calibrate_allocation(
    name: &str,
    set: &[String],
    o: &CalOptions,
) -> Result<OptimaReport, LabError> {
    let sc = Scenario::load(name, set)?;
    if sc.calibration_rows.is_empty() {
        return Err(forage_core::CoreError::scenario(
            &sc.source,
            "calibration_rows",
            "is missing: calibrate runs a scenario's [[calibration_rows]] tables",
            vec![
                "[[calibration_rows]] tables of robots, rates and an optimum target (see scenarios/allocation-small.toml)"
                    .into(),
            ],
        )
        .into());
    }
    let need = rates_needed(&sc);
    // One run per largest team size (a rate's seeds do not depend on the run it is in).
    let mut by_team: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for (&rate, &team) in &need {
        by_team.entry(team).or_default().push(rate);
    }
    let mut all: Vec<Curve> = Vec::new();
    let mut first_period = 2;
    let mut episodes = 0;
    for (team, rates) in by_team {
        let plan = CurvesPlan {
            scenario: name.to_string(),
            set: set.to_vec(),
            rates,
            max_robots: team,
            reps: o.reps as u64,
            seed: o.seed,
            strategy: None,
            challenge: None,
            steps: None,
            first_period: 2,
        };
        let run = run_curves(&plan, o.jobs, |_, _| {})?;
        episodes += run.episodes;
        first_period = run.curves.first_period;
        all.extend(run.curves.curves);
    }
    all.sort_by(|a, b| a.key.cmp(&b.key));
    let curves = Curves {
        first_period,
        curves: all,
    };
    let rows = score_rows(&sc, &curves)?;
    let rates = need
        .iter()
        .map(|(&rate, &robots)| {
            let p = curves
                .get(&CurveKey::Rate(rate))
                .and_then(|c| c.point(1))
                .map_or((f64::NAN, f64::NAN), |p| (p.f_mean, p.f_se));
            RateLine {
                rate,
                f1: p,
                cap: cap(&sc, rate),
                robots,
            }
        })
        .collect();
    Ok(OptimaReport {
        scenario: sc.name.clone(),
        notes: super::notes(&sc),
        forward_move: sc.robot.speed * f64::from(sc.robot.look_interval),
        rates,
        rows,
        curves,
        episodes,
        reps: o.reps,
    })
}

/// Whether two runs' within-one-SE sets share a distribution (the stability check of
/// MODEL.md §3.5).
pub fn near_sets_overlap(a: &Optimum, b: &Optimum) -> bool {
    a.near
        .iter()
        .any(|x| b.near.iter().any(|y| y.distribution == x.distribution))
}
