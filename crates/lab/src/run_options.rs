//! One builder from a front end's run options to an `EpisodeConfig`, for `forage-cli run` and
//! `forage.run` alike: names as the user gave them, unset options take the scenario's value.

use forage_core::scenario::ModelKind;
use forage_core::{
    AllocationKind, CoreError, EpisodeConfig, Scenario, StrategyKind, StrategySpec, TopologySpec,
};

/// The options of one episode (`forage-cli run`'s flags, `forage.run`'s keywords).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Built-in scenario name or path.
    pub scenario: String,
    /// `key=value` overrides of the scenario.
    pub set: Vec<String>,
    /// Strategy name (the scenario's when `None`).
    pub strategy: Option<String>,
    /// Challenge name (the scenario's when `None`).
    pub challenge: Option<String>,
    /// Team size (the scenario's when `None`).
    pub robots: Option<u32>,
    /// Episode seed.
    pub seed: u64,
    /// Episode length (the scenario's when `None`).
    pub steps: Option<u64>,
    /// Communication structure (the scenario's when `None`).
    pub topology: Option<String>,
    /// A time-series row every this many steps (>= 1).
    pub timeseries_every: Option<u64>,
    /// Trace the learning events of these robots (empty: every robot).
    pub robot_trace: Option<Vec<u32>>,
    /// A recorded frame every this many steps (>= 1).
    pub record_every: Option<u64>,
}

/// A run option that cannot be used; `option` is its keyword (`strategy`, `topology`,
/// `timeseries_every`, `record_every`), which each front end names its own way.
#[derive(Debug, thiserror::Error)]
pub enum RunOptionError {
    /// The scenario (its file, a `set` override, a value).
    #[error(transparent)]
    Scenario(#[from] CoreError),
    /// One option.
    #[error("{option}: {message}")]
    Option {
        /// The option's keyword.
        option: &'static str,
        /// What is wrong and what is allowed.
        message: String,
        /// The allowed values (names, or the one rule such as `an integer >= 1`).
        allowed: Vec<String>,
    },
}

fn bad(option: &'static str, message: impl ToString, allowed: Vec<String>) -> RunOptionError {
    RunOptionError::Option {
        option,
        message: message.to_string(),
        allowed,
    }
}

/// The one rule of a step interval.
const STEPS_RULE: &str = "a number of steps >= 1";

impl RunOptions {
    /// The episode these options describe (not yet built: `Episode::new` checks the rest).
    pub fn build(&self) -> Result<EpisodeConfig, RunOptionError> {
        let sc = Scenario::load(&self.scenario, &self.set)?;
        // A name of either model; whether it fits the scenario's model is the episode's check.
        let strategy: StrategySpec = self
            .strategy
            .as_deref()
            .unwrap_or(sc.strategy.as_str())
            .parse()
            .map_err(|e| {
                let allowed = match sc.model {
                    ModelKind::Partition => StrategyKind::ALL.map(|k| k.name().to_string()).into(),
                    ModelKind::Allocation => {
                        AllocationKind::ALL.map(|k| k.name().to_string()).into()
                    }
                };
                bad("strategy", e, allowed)
            })?;
        for (option, every) in [
            ("timeseries_every", self.timeseries_every),
            ("record_every", self.record_every),
        ] {
            if every == Some(0) {
                return Err(bad(
                    option,
                    format!("0 is not allowed ({STEPS_RULE})"),
                    vec![STEPS_RULE.to_string()],
                ));
            }
        }
        let topology: TopologySpec = match &self.topology {
            Some(t) => t.parse().map_err(|e| {
                bad(
                    "topology",
                    e,
                    TopologySpec::NAMES.map(str::to_string).into(),
                )
            })?,
            None => sc.topology.clone(),
        };
        let challenge = self
            .challenge
            .clone()
            .unwrap_or_else(|| sc.challenge.clone());
        let mut cfg = EpisodeConfig::new(sc, strategy, &challenge, self.seed);
        if let Some(n) = self.robots {
            cfg.robots = n;
        }
        cfg.steps = self.steps;
        cfg.topology = topology;
        cfg.timeseries_every = self.timeseries_every;
        cfg.robot_trace = self.robot_trace.clone();
        cfg.record_every = self.record_every;
        Ok(cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_come_from_the_scenario_and_options_override_them() {
        let o = RunOptions {
            scenario: "partition-small".into(),
            ..RunOptions::default()
        };
        let cfg = o.build().expect("build");
        assert_eq!(cfg.robots, cfg.scenario.robots);
        assert_eq!(cfg.strategy.name(), cfg.scenario.strategy);
        assert_eq!(cfg.challenge, cfg.scenario.challenge);
        let o = RunOptions {
            scenario: "partition-sweep".into(),
            strategy: Some("greedy".into()),
            challenge: Some("step-up".into()),
            robots: Some(12),
            topology: Some("ring".into()),
            steps: Some(50),
            seed: 3,
            set: vec!["robot.speed=0.02".into()],
            ..RunOptions::default()
        };
        let cfg = o.build().expect("build");
        assert_eq!(
            (cfg.strategy, cfg.challenge.as_str(), cfg.robots, cfg.steps),
            (StrategyKind::Greedy.into(), "step-up", 12, Some(50))
        );
        assert_eq!((cfg.topology, cfg.seed), (TopologySpec::Ring, 3));
        assert_eq!(cfg.scenario.robot.speed, 0.02);
    }

    #[test]
    fn bad_options_name_their_keyword() {
        let base = RunOptions {
            scenario: "partition-sweep".into(),
            ..RunOptions::default()
        };
        for (o, key) in [
            (
                RunOptions {
                    strategy: Some("m2011".into()),
                    ..base.clone()
                },
                "strategy",
            ),
            (
                RunOptions {
                    topology: Some("star".into()),
                    ..base.clone()
                },
                "topology",
            ),
            (
                RunOptions {
                    timeseries_every: Some(0),
                    ..base.clone()
                },
                "timeseries_every",
            ),
            (
                RunOptions {
                    record_every: Some(0),
                    ..base.clone()
                },
                "record_every",
            ),
        ] {
            match o.build() {
                Err(RunOptionError::Option { option, .. }) => assert_eq!(option, key),
                other => panic!("{key}: {other:?}"),
            }
        }
    }
}
