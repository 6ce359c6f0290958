//! Running the diminishing-returns curves (MODEL.md §3.5): episodes of one room alone for every
//! production rate and team size 1..R (the doors stay shut: the `stay` strategy, the other
//! rooms empty and producing nothing), or, for a task-partitioning scenario, its whole arena for
//! every team size (the thesis's team-size sweep: delivered per episode and the marginal
//! delivered per robot added). Replicate k of team size r has the same seed at every rate
//! (common random numbers), so the rates' curves are paired.

use forage_core::scenario::ModelKind;
use forage_core::{EpisodeConfig, Scenario, StrategySpec};

use super::curves::{CurveKey, Curves, PeriodCounts, curves};
use crate::error::LabError;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvesPlan {
    /// Built-in scenario name or path.
    pub scenario: String,
    /// `key=value` overrides of the scenario.
    pub set: Vec<String>,
    /// Production rates in percent (task allocation; ignored for task partitioning).
    pub rates: Vec<u32>,
    /// The largest team size R: teams 1..R run.
    pub max_robots: u32,
    /// Replicates per (rate, team size).
    pub reps: u64,
    /// The base seed.
    pub seed: u64,
    /// Task partitioning: the strategy (the scenario's when `None`).
    pub strategy: Option<String>,
    /// Task partitioning: the challenge (the scenario's when `None`).
    pub challenge: Option<String>,
    /// Episode length (the scenario's when `None`).
    pub steps: Option<u64>,
    /// Task allocation: f(r) averages periods `first_period..` (MODEL.md §3.5: 2).
    pub first_period: usize,
}

/// The curves and what running them took.
#[derive(Clone, Debug)]
pub struct CurvesRun {
    /// The curves.
    pub curves: Curves,
    /// Episodes run.
    pub episodes: usize,
    /// Robot-steps simulated.
    pub robot_steps: f64,
}

fn invalid(key: &'static str, message: String, allowed: impl Into<String>) -> LabError {
    LabError::invalid(key, message, allowed)
}

/// Checks the curves' episodes (team sizes x `curves` x replicates) against the bound of a
/// grid, naming `robots` (the curves' options, not a sweep grid).
fn check_size(plan: &CurvesPlan, curves: usize) -> Result<(), LabError> {
    let max = crate::limits::MAX_GRID_EPISODES as u128;
    let episodes = u128::from(plan.max_robots) * curves as u128 * u128::from(plan.reps);
    if episodes > max {
        return Err(invalid(
            "robots",
            format!(
                "1..{} with {curves} curve(s) of {} replicates makes {episodes} episodes",
                plan.max_robots, plan.reps
            ),
            format!("at most {max} episodes: fewer team sizes, rates or replicates"),
        ));
    }
    crate::limits::check_grid_size(episodes, 1)
}

/// The configurations of `plan`, each with its curve key, team size and replicate.
pub fn curve_configs(plan: &CurvesPlan) -> Result<Vec<(CurveKey, u32, EpisodeConfig)>, LabError> {
    crate::limits::check_reps(plan.reps)?;
    if plan.reps < 2 {
        return Err(invalid(
            "reps",
            format!(
                "= {}: a standard error needs at least 2 replicates",
                plan.reps
            ),
            format!("2 to {}", crate::limits::MAX_REPS),
        ));
    }
    forage_core::limits::check_robots(plan.max_robots)
        .map_err(|m| invalid("robots", m, "1 to 100000"))?;
    // The values each point sets itself: a `--set` of one would be overridden, unsaid (checked
    // before the set is applied: a team the start does not add up to is refused there).
    let model = Scenario::load(&plan.scenario, &[])?.model;
    let own: &[&str] = if model == ModelKind::ALLOCATION {
        &["robots", "allocation.rates", "allocation.start"]
    } else {
        &["robots"]
    };
    for o in &plan.set {
        let k = crate::run_options::override_key(o);
        if let Some(x) = own.iter().find(|x| crate::run_options::overlap(&k, x)) {
            return Err(invalid(
                "set",
                format!("`{o}`: the curves set `{x}` at each point themselves"),
                "--robots and --rates in place of the override",
            ));
        }
    }
    let base = Scenario::load(&plan.scenario, &plan.set)?;
    let mut out = Vec::new();
    let seed_of = |sc: &Scenario, r: u32, rep: u64| {
        forage_core::rng::paired_seed(plan.seed, &sc.name, "curves", r, rep)
    };
    match base.model {
        ModelKind::ALLOCATION => {
            // Each room runs alone under `stay`, through its scenario's own challenge.
            for (key, given) in [
                ("strategy", plan.strategy.is_some()),
                ("challenge", plan.challenge.is_some()),
            ] {
                if given {
                    return Err(invalid(
                        key,
                        "has no effect on an allocation scenario's curves (each room runs \
                         alone, without a strategy)"
                            .into(),
                        "leave it out, or give a partition scenario",
                    ));
                }
            }
            if plan.rates.is_empty() {
                return Err(invalid("rates", "are none".into(), "percentages 0 to 100"));
            }
            if let Some(r) = plan.rates.iter().find(|r| **r > 100) {
                return Err(invalid(
                    "rates",
                    format!("hold {r}"),
                    "percentages 0 to 100",
                ));
            }
            let steps = plan.steps.unwrap_or(base.steps);
            let periods = steps / base.allocation.period.max(1);
            if periods < plan.first_period as u64 {
                return Err(invalid(
                    "steps",
                    format!(
                        "= {steps} gives {periods} whole period(s) of {} steps; the curves \
                         average periods {} on",
                        base.allocation.period, plan.first_period
                    ),
                    format!(
                        "at least {} steps",
                        base.allocation
                            .period
                            .saturating_mul(plan.first_period as u64)
                    ),
                ));
            }
            // A rate given twice (two rooms at one rate) is one curve, its replicates once.
            let mut rates: Vec<u32> = Vec::with_capacity(plan.rates.len());
            for &r in &plan.rates {
                if !rates.contains(&r) {
                    rates.push(r);
                }
            }
            check_size(plan, rates.len())?;
            for rate in rates {
                for r in 1..=plan.max_robots {
                    let mut set = plan.set.clone();
                    set.push(format!("robots={r}"));
                    set.push(format!("allocation.rates=[{rate},0,0]"));
                    set.push(format!("allocation.start=[{r},0,0]"));
                    let sc = Scenario::load(&plan.scenario, &set)?;
                    for rep in 0..plan.reps {
                        let seed = seed_of(&sc, r, rep);
                        let mut cfg = EpisodeConfig::new(
                            sc.clone(),
                            forage_core::AllocationKind::Stay,
                            &sc.challenge,
                            seed,
                        );
                        cfg.steps = plan.steps;
                        out.push((CurveKey::Rate(rate), r, cfg));
                    }
                }
            }
        }
        // Task partitioning, and a user model: the scenario's strategy at each team size.
        _ => {
            check_size(plan, 1)?;
            let name = plan.strategy.as_deref().unwrap_or(&base.strategy);
            let strategy: StrategySpec =
                name.parse()
                    .map_err(|e: forage_decision::UnknownStrategy| {
                        LabError::from(crate::run_options::name_refusal(
                            "strategy",
                            name,
                            &e.to_string(),
                        ))
                    })?;
            let challenge = plan
                .challenge
                .clone()
                .unwrap_or_else(|| base.challenge.clone());
            for r in 1..=plan.max_robots {
                for rep in 0..plan.reps {
                    let mut cfg = EpisodeConfig::new(
                        base.clone(),
                        strategy.clone(),
                        &challenge,
                        seed_of(&base, r, rep),
                    );
                    cfg.robots = r;
                    cfg.steps = plan.steps;
                    out.push((CurveKey::Label(base.name.clone()), r, cfg));
                }
            }
        }
    }
    Ok(out)
}

/// Runs `plan` on `jobs` threads (0 = all cores), calling `done(k, total)` as episodes finish.
pub fn run_curves(
    plan: &CurvesPlan,
    jobs: usize,
    done: impl Fn(usize, usize) + Sync,
) -> Result<CurvesRun, LabError> {
    let cells = curve_configs(plan)?;
    let total = cells.len();
    let model = cells.first().map(|c| c.2.scenario.model);
    let keys: Vec<(CurveKey, u32)> = cells.iter().map(|(k, r, _)| (k.clone(), *r)).collect();
    let configs: Vec<EpisodeConfig> = cells.into_iter().map(|(_, _, c)| c).collect();
    let results = crate::batch::run_all_with(configs, jobs, |k| done(k, total))?;
    let mut counts = PeriodCounts::new();
    let mut robot_steps = 0.0;
    for ((key, r), res) in keys.into_iter().zip(&results) {
        robot_steps += f64::from(res.summary.robots) * res.summary.steps as f64;
        let periods = match res.allocation() {
            // Room 0 is the room that runs alone.
            Some(al) => al.periods.iter().map(|p| p.delivered[0]).collect(),
            None => vec![res.summary.delivered],
        };
        counts.add(key, r, periods);
    }
    let first = if model == Some(ModelKind::ALLOCATION) {
        plan.first_period
    } else {
        1
    };
    Ok(CurvesRun {
        curves: curves(&counts, first)?,
        episodes: total,
        robot_steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Curves of `scenario` at `rates` for one robot, two replicates of 2,000 steps.
    fn plan_of(scenario: &str, rates: Vec<u32>) -> CurvesPlan {
        CurvesPlan {
            scenario: scenario.into(),
            set: Vec::new(),
            rates,
            max_robots: 1,
            reps: 2,
            seed: 1,
            strategy: None,
            challenge: None,
            steps: Some(2000),
            first_period: 2,
        }
    }

    /// A `--set` of a value each point of the curves sets itself (the team, the rates, the
    /// start) is refused, naming `set`: it was overridden without a word.
    #[test]
    fn a_set_of_what_the_curves_set_is_refused() {
        for (scenario, o) in [
            ("allocation-small", "allocation.rates=[100,100,100]"),
            ("allocation-small", "robots=5"),
            ("allocation-small", "allocation.start = [1,1,1]"),
            ("partition-small", "robots=7"),
        ] {
            let plan = CurvesPlan {
                set: vec![o.into()],
                max_robots: 2,
                ..plan_of(scenario, vec![40])
            };
            let e = curve_configs(&plan).expect_err(o);
            assert!(
                matches!(&e, LabError::Invalid(r) if r.key == "set")
                    && e.to_string().contains("at each point themselves"),
                "{o}: {e}"
            );
        }
    }

    /// Two rooms at one rate (`forage-cli optimum --rates 40,40,20` runs its curves so): the
    /// rate's curve has `reps` replicates per team size, not twice as many copies of them.
    #[test]
    fn a_rate_given_twice_has_its_replicates_once() {
        let plan = plan_of("allocation-small", vec![40, 40]);
        let run = run_curves(&plan, 1, |_, _| {}).expect("curves");
        assert_eq!(run.episodes, 2, "one rate, one team size, two replicates");
        let c = run.curves.get(&CurveKey::Rate(40)).expect("rate 40");
        assert_eq!(c.points[0].n, 2, "{:?}", c.points[0]);
    }
}
