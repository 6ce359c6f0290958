//! One builder from a front end's run options to an `EpisodeConfig`, for `forage-cli run` and
//! `forage.run` alike: names as the user gave them, unset options take the scenario's value.

use forage_core::scenario::ModelKind;
use forage_core::{
    AllocationKind, CoreError, EpisodeConfig, Origin, OverrideKind, Refusal, Scenario,
    StrategySpec, TopologySpec,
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
    /// The hash ([`crate::folder::journal::text_hash`]) of the scenario text the episode must
    /// run: a sweep's cell run elsewhere (an executor's worker, which reads `scenario` again)
    /// refuses a scenario file that is not the one its folder recorded.
    pub scenario_hash: Option<String>,
}

/// A refused name (`strategy`, `topology`, ... or a sweep's `strategies`) from a parser's
/// message "unknown strategy \"x\"; allowed: a, b (plugins: c)" or "invalid topology \"x\":
/// RULE": the value in `message`, the names (or the rule) in `allowed`.
pub fn name_refusal(key: &str, name: &str, parser_message: &str) -> Refusal {
    let split_names = |list: &str| -> Vec<String> {
        let (list, plugins) = match list.split_once(" (plugins: ") {
            Some((l, p)) => (l, p.trim_end_matches(')')),
            None => (list, ""),
        };
        list.split(", ")
            .chain(plugins.split(", "))
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .map(str::to_string)
            .collect()
    };
    let (head, allowed) = match parser_message.split_once("; allowed: ") {
        Some((head, list)) => (head, split_names(list)),
        None => match parser_message.split_once("\": ") {
            Some((head, rule)) => (head, vec![rule.to_string()]),
            None => (parser_message, Vec::new()),
        },
    };
    let message = match head.split_whitespace().next() {
        Some("unknown") => format!(
            "= {name:?} is not a known {}",
            head.split_whitespace().nth(1).unwrap_or("name")
        ),
        Some("invalid") => format!("= {name:?} is malformed"),
        _ => format!("= {name:?}: {head}"),
    };
    Refusal::option(key, message, allowed)
}

/// The scenario keys that a run's or a sweep's own options set: (scenario key, the option's
/// keyword, the sweep's flag). An override of one of them would be overruled by the option
/// (a row labelled with a value that did not run), so it is refused, naming the option.
pub const OPTION_KEYS: [(&str, &str, &str); 5] = [
    ("robots", "robots", "--robots"),
    ("steps", "steps", "--steps"),
    ("strategy", "strategy", "--strategies"),
    ("topology", "topology", "--topologies"),
    ("challenge", "challenge", "--challenge"),
];

/// The dotted key of a `key=value` override, as the scenario reads it (parts trimmed).
pub fn override_key(o: &str) -> String {
    let k = o.split_once('=').map_or(o, |(k, _)| k);
    k.split('.').map(str::trim).collect::<Vec<_>>().join(".")
}

/// Whether two dotted keys name one value (equal, or one a table holding the other).
pub(crate) fn overlap(a: &str, b: &str) -> bool {
    let within = |x: &str, y: &str| x.strip_prefix(y).is_some_and(|r| r.starts_with('.'));
    a == b || within(a, b) || within(b, a)
}

/// Refuses two sources of one scenario key: an override of a key that an option sets
/// (`given`: the option keywords given; a sweep gives every axis but `steps` always), one key
/// set twice by `--set`, a `--grid` key given twice or also set by `--set`. Refusals name the
/// override and its scenario (`source`); the allowed value names the option to use instead.
pub fn check_sources(
    source: &str,
    set: &[String],
    grid: &[(String, Vec<String>)],
    given: &dyn Fn(&str) -> bool,
    sweep: bool,
) -> Result<(), CoreError> {
    let origin = |kind: OverrideKind, text: &str| Origin::Override {
        kind,
        text: text.to_string(),
        source: source.to_string(),
    };
    let grid_texts: Vec<String> = grid
        .iter()
        .map(|(k, v)| format!("{k}={}", v.join(",")))
        .collect();
    let all: Vec<(OverrideKind, &str)> = set
        .iter()
        .map(|o| (OverrideKind::Set, o.as_str()))
        .chain(grid_texts.iter().map(|t| (OverrideKind::Grid, t.as_str())))
        .collect();
    for (i, (kind, text)) in all.iter().enumerate() {
        let key = override_key(text);
        for (skey, option, flag) in OPTION_KEYS {
            let takes = *kind == OverrideKind::Grid || given(option);
            if takes && overlap(&key, skey) {
                let what = if *kind == OverrideKind::Grid {
                    format!(
                        "is not a --grid dimension: the {option} of each episode is {}'s, so rows \
                         would be labelled with values that did not run",
                        if sweep { flag } else { option }
                    )
                } else {
                    format!(
                        "sets `{skey}`, which {} sets too (the option would overrule it)",
                        if sweep {
                            flag.to_string()
                        } else {
                            format!("`{option}`")
                        }
                    )
                };
                let use_instead = if sweep {
                    format!("{flag} V1,V2,... in place of the override")
                } else {
                    format!("the `{option}` option alone")
                };
                return Err(Refusal::new(origin(*kind, text), key, what, vec![use_instead]).into());
            }
        }
        for (kind2, text2) in &all[..i] {
            let key2 = override_key(text2);
            if overlap(&key, &key2) {
                let f = |k: &OverrideKind| match k {
                    OverrideKind::Set => "--set",
                    OverrideKind::Grid => "--grid",
                };
                return Err(Refusal::new(
                    origin(*kind, text),
                    key,
                    format!(
                        "is given again: {} {text2} gives `{key2}` already",
                        f(kind2)
                    ),
                    vec!["each scenario key once, by --set or by --grid".into()],
                )
                .into());
            }
        }
    }
    Ok(())
}

/// The one rule of a step interval.
const STEPS_RULE: &str = "a number of steps >= 1";

impl RunOptions {
    /// The episode these options describe (not yet built: `Episode::new` checks the rest). A
    /// bad option is a [`CoreError::Refused`] with `Origin::Option` and the option's keyword
    /// (`strategy`, `topology`, `robots`, `steps`, `timeseries_every`, `record_every`); a bad
    /// scenario or override, one with the scenario's or the override's origin.
    pub fn build(&self) -> Result<EpisodeConfig, CoreError> {
        let given = |option: &str| match option {
            "robots" => self.robots.is_some(),
            "steps" => self.steps.is_some(),
            "strategy" => self.strategy.is_some(),
            "topology" => self.topology.is_some(),
            "challenge" => self.challenge.is_some(),
            _ => false,
        };
        check_sources(&self.scenario, &self.set, &[], &given, false)?;
        let mut sc = match &self.scenario_hash {
            None => Scenario::load(&self.scenario, &self.set)?,
            Some(want) => {
                let (source, text) = forage_core::scenario::resolve(&self.scenario)?;
                if crate::folder::journal::text_hash(&text) != *want {
                    return Err(CoreError::Parse {
                        source_name: source,
                        message: "is not the scenario its sweep recorded when it began (edited \
                                  since, or another file where this cell runs); the sweep runs \
                                  the one it recorded: restore that file, or run the cell where \
                                  it is"
                            .into(),
                    });
                }
                Scenario::from_toml(&source, &text, &self.set)?
            }
        };
        // `estimator = "curve"` and `phi = "range-max"` read the built-in reference curves
        // unless the scenario has its own.
        if sc.model == ModelKind::ALLOCATION
            && crate::allocation::reads_reference(&sc.allocation.decision)
        {
            let curves = crate::allocation::reference_curves().map_err(|e| CoreError::Parse {
                source_name: "built-in:allocation-curves".into(),
                message: e.to_string(),
            })?;
            crate::allocation::apply_reference(&mut sc, &curves).map_err(|e| CoreError::Parse {
                source_name: self.scenario.clone(),
                message: e.to_string(),
            })?;
        }
        let strategy_name = self.strategy.as_deref().unwrap_or(sc.strategy.as_str());
        // A name of either model; whether it fits the scenario's model is the episode's check.
        let strategy: StrategySpec =
            strategy_name
                .parse()
                .map_err(|e: forage_decision::UnknownStrategy| {
                    let mut r = name_refusal("strategy", strategy_name, &e.to_string());
                    if sc.model == ModelKind::ALLOCATION {
                        r.allowed = AllocationKind::ALL.map(|k| k.name().to_string()).into();
                    }
                    r
                })?;
        if let Some(n) = self.robots {
            forage_core::limits::check_robots(n).map_err(|m| {
                CoreError::option("robots", m, forage_core::limits::allowed_robots())
            })?;
        }
        if let Some(steps) = self.steps {
            forage_core::limits::check_steps(steps)
                .map_err(|m| CoreError::option("steps", m, forage_core::limits::allowed_steps()))?;
        }
        for (option, every) in [
            ("timeseries_every", self.timeseries_every),
            ("record_every", self.record_every),
        ] {
            if every == Some(0) {
                return Err(CoreError::option(
                    option,
                    "= 0 must be at least 1",
                    vec![STEPS_RULE.to_string()],
                ));
            }
        }
        let topology: TopologySpec = match &self.topology {
            Some(t) => t
                .parse::<TopologySpec>()
                .map_err(|e| name_refusal("topology", t, &e.to_string()))?,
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
    use forage_core::StrategyKind;

    /// A cell of a sweep run elsewhere runs the scenario its folder recorded, or none.
    #[test]
    fn a_scenario_hash_refuses_another_scenario_text() {
        let (_, text) = forage_core::scenario::resolve("partition-small").expect("built-in");
        let mut o = RunOptions {
            scenario: "partition-small".into(),
            scenario_hash: Some(crate::folder::journal::text_hash(&text)),
            ..RunOptions::default()
        };
        let same = o.build().expect("the recorded text");
        let plain = RunOptions {
            scenario_hash: None,
            ..o.clone()
        };
        assert_eq!(same.scenario, plain.build().expect("build").scenario);
        o.scenario_hash = Some(crate::folder::journal::text_hash(&format!(
            "{text}\n# edited\n"
        )));
        let e = o.build().expect_err("another text").to_string();
        assert!(
            e.contains("partition-small") && e.contains("not the scenario its sweep recorded"),
            "{e}"
        );
    }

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
                Err(CoreError::Refused(r)) => {
                    assert_eq!(
                        (&r.origin, r.key.as_str()),
                        (&forage_core::Origin::Option, key)
                    );
                    assert!(!r.allowed.is_empty(), "{key}: {r}");
                }
                other => panic!("{key}: {other:?}"),
            }
        }
    }
}
