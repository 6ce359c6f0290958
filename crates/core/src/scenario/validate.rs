//! Range checks of a scenario: each failure names the file, the key and what is allowed.

use forage_decision::StrategySpec;

use super::{CalibrationTarget, Contacts, Queries, Scenario};
use crate::catalog::StrategyFamily;
use crate::challenge::BUILTIN_CHALLENGES;
use crate::error::CoreError;

/// The allowed values of a count that must be at least 1.
const AT_LEAST_ONE: &str = "an integer >= 1";

/// The most schedules a scenario holds, and the most pieces in one: a schedule is read whole
/// before an episode starts (a million entries took 683 MB).
pub const MAX_SCHEDULES: usize = 64;
/// See [`MAX_SCHEDULES`].
pub const MAX_SCHEDULE_PIECES: usize = 10_000;

/// The longest path (m): with the slowest robot (1e-4 m/step at speed factor 0.01) its transit
/// is 10^9 steps, well inside the step counter.
pub const MAX_PATH_LENGTH: f64 = 1_000.0;

struct Checker<'a> {
    source: &'a str,
}

impl Checker<'_> {
    fn positive(&self, key: &str, v: f64) -> Result<(), CoreError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(CoreError::scenario(
                self.source,
                key,
                format!("= {v} is not > 0"),
                vec!["a finite number > 0".into()],
            ))
        }
    }
    /// A step count or interval: at most `crate::limits::MAX_STEPS`, and at least `lo`.
    fn steps(&self, key: &str, v: u64, lo: u64) -> Result<(), CoreError> {
        self.whole(key, v, lo, crate::limits::MAX_STEPS, " (steps)")
    }
    /// A count of things in `[lo, hi]`.
    fn count(&self, key: &str, v: u64, lo: u64, hi: u64) -> Result<(), CoreError> {
        self.whole(key, v, lo, hi, "")
    }
    /// A whole number in `[lo, hi]`; `unit` follows the allowed range in the refusal.
    fn whole(&self, key: &str, v: u64, lo: u64, hi: u64, unit: &str) -> Result<(), CoreError> {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(CoreError::scenario(
                self.source,
                key,
                format!("= {v} is outside the allowed range"),
                vec![format!("an integer in [{lo}, {hi}]{unit}")],
            ))
        }
    }
    fn range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<(), CoreError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(CoreError::scenario(
                self.source,
                key,
                format!("= {v} is outside the allowed range"),
                vec![format!("[{lo}, {hi}]")],
            ))
        }
    }
}

impl Scenario {
    /// Checks every value against its allowed range.
    pub fn validate(&self, source: &str) -> Result<(), CoreError> {
        let c = Checker { source };
        if self.steps == 0 {
            return Err(CoreError::scenario(
                source,
                "steps",
                "= 0 must be at least 1",
                vec![AT_LEAST_ONE.into()],
            ));
        }
        crate::limits::check_robots(self.robots).map_err(|m| {
            CoreError::scenario(source, "robots", m, crate::limits::allowed_robots())
        })?;
        c.steps("steps", self.steps, 1)?;
        c.range("seconds_per_step", self.seconds_per_step, 1e-6, 3600.0)?;
        for (key, v) in [
            ("delays.source", self.delays.source),
            ("delays.nest", self.delays.nest),
            ("delays.short", self.delays.short),
            ("delays.long", self.delays.long),
            ("delays.change_step", self.delays.change_step),
            ("robot.queue_patience", self.robot.queue_patience),
            ("robot.approach_memory", self.robot.approach_memory),
            ("path.landmark_dwell", self.path.landmark_dwell),
        ] {
            c.steps(key, v, 0)?;
        }
        c.steps("robot.search_timeout", self.robot.search_timeout, 1)?;
        for (key, v) in [
            ("robot.look_interval", self.robot.look_interval),
            ("robot.touch_interval", self.robot.touch_interval),
        ] {
            c.count(key, u64::from(v), 1, 1_000_000)?;
        }
        c.count(
            "robot.look_pause",
            u64::from(self.robot.look_pause),
            0,
            1_000_000,
        )?;
        // 0 means "derived from the team" for these three.
        c.count("arena.sources", u64::from(self.arena.sources), 0, 10_000)?;
        c.count("arena.caches", u64::from(self.arena.caches), 0, 10_000)?;
        c.count(
            "arena.robots_per_entrance",
            u64::from(self.arena.robots_per_entrance),
            0,
            u64::from(crate::limits::MAX_ROBOTS),
        )?;
        c.count(
            "arena.tile_robots",
            u64::from(self.arena.tile_robots),
            0,
            u64::from(crate::limits::MAX_ROBOTS),
        )?;
        if self.schedules.len() > MAX_SCHEDULES {
            return Err(CoreError::scenario(
                source,
                "schedules",
                format!("holds {} schedules", self.schedules.len()),
                vec![format!("at most {MAX_SCHEDULES} schedules")],
            ));
        }
        let a = &self.arena;
        c.range("arena.region_depth", a.region_depth, 0.3, 100.0)?;
        c.range("arena.height_per_source", a.height_per_source, 0.15, 100.0)?;
        c.range("arena.wall_thickness", a.wall_thickness, 0.005, 1.0)?;
        c.range(
            "arena.entrance_offset",
            a.entrance_offset,
            0.05,
            a.region_depth - 0.05,
        )?;
        c.range("arena.entrance_spacing", a.entrance_spacing, 0.2, 100.0)?;
        c.range("arena.spread_spacing", a.spread_spacing, 0.2, 100.0)?;
        c.range("arena.exit_lane_offset", a.exit_lane_offset, 0.09, 1.0)?;
        c.range("arena.tile_gap", a.tile_gap, 0.0, 100.0)?;
        if a.tile_robots > 0 && self.physics.path_robots == super::BodyMode::Bodies {
            return Err(CoreError::scenario(
                source,
                "arena.tile_robots",
                format!(
                    "= {}: tiled arenas have no room for the physical path lanes of \
                     physics.path_robots = \"bodies\"",
                    a.tile_robots
                ),
                vec!["0 (one arena) with path_robots = \"bodies\"".into()],
            ));
        }
        let r = &self.robot;
        c.range("robot.radius", r.radius, 0.005, 0.2)?;
        c.range("robot.speed", r.speed, 1e-4, 0.2)?;
        c.range("robot.vision_range", r.vision_range, 1e-3, 100.0)?;
        c.range("robot.field_of_view_deg", r.field_of_view_deg, 1.0, 360.0)?;
        c.range("robot.proximity_range", r.proximity_range, 0.0, 1.0)?;
        if r.look_interval == 0 {
            return Err(CoreError::scenario(
                source,
                "robot.look_interval",
                "= 0 must be at least 1",
                vec![AT_LEAST_ONE.into()],
            ));
        }
        if r.touch_interval == 0 {
            return Err(CoreError::scenario(
                source,
                "robot.touch_interval",
                "= 0 must be at least 1",
                vec![AT_LEAST_ONE.into()],
            ));
        }
        c.range("robot.levy_exponent", r.levy_exponent, 1.01, 3.0)?;
        c.positive("robot.levy_min_run", r.levy_min_run)?;
        c.range("robot.levy_max_run", r.levy_max_run, r.levy_min_run, 1000.0)?;
        if r.search_timeout == 0 {
            return Err(CoreError::scenario(
                source,
                "robot.search_timeout",
                "= 0 must be at least 1",
                vec![AT_LEAST_ONE.into()],
            ));
        }
        c.range("robot.queue_range", r.queue_range, 0.0, 10.0)?;
        c.range("robot.queue_offset", r.queue_offset, 0.0, 1.0)?;
        c.range("robot.reach_tolerance", r.reach_tolerance, 1e-4, 0.1)?;
        c.range("robot.slow_radius", r.slow_radius, 0.0, 10.0)?;
        c.range("path.length", self.path.length, 1e-3, MAX_PATH_LENGTH)?;
        c.range("path.speed_factor", self.path.speed_factor, 0.01, 10.0)?;
        for (name, sched) in &self.schedules {
            if sched.len() > MAX_SCHEDULE_PIECES {
                return Err(CoreError::scenario(
                    source,
                    &format!("schedules.{name}"),
                    format!("holds {} pieces", sched.len()),
                    vec![format!(
                        "at most {MAX_SCHEDULE_PIECES} [start step, delay] pieces"
                    )],
                ));
            }
            for (i, (start, delay)) in sched.iter().enumerate() {
                c.steps(&format!("schedules.{name}[{i}][0]"), *start, 0)?;
                c.steps(&format!("schedules.{name}[{i}][1]"), *delay, 0)?;
            }
            if sched.is_empty() {
                return Err(CoreError::scenario(
                    source,
                    &format!("schedules.{name}"),
                    "is empty",
                    vec!["a list of [start step, delay], the first at step 0".into()],
                ));
            }
            if crate::challenge::BUILTIN_CHALLENGES.contains(&name.as_str()) {
                return Err(CoreError::scenario(
                    source,
                    &format!("schedules.{name}"),
                    "is a built-in challenge's name",
                    vec![format!(
                        "a name of its own (not {})",
                        crate::challenge::BUILTIN_CHALLENGES.join(", ")
                    )],
                ));
            }
            if sched[0].0 != 0 {
                return Err(CoreError::scenario(
                    source,
                    &format!("schedules.{name}[0]"),
                    format!("starts at step {}", sched[0].0),
                    vec!["a first [start step, delay] at step 0".into()],
                ));
            }
            let mut last: Option<u64> = None;
            for (i, (start, _)) in sched.iter().enumerate() {
                if last.is_some_and(|l| *start <= l) {
                    return Err(CoreError::scenario(
                        source,
                        &format!("schedules.{name}[{i}]"),
                        "start steps must increase",
                        vec!["a start step after the one before".into()],
                    ));
                }
                last = Some(*start);
            }
        }
        let family = self.model.card().strategies;
        if !family.knows(&self.strategy) {
            let allowed = family.builtin_names();
            return Err(CoreError::scenario(
                source,
                "strategy",
                format!("= {:?} is not a known strategy", self.strategy),
                allowed,
            ));
        }
        self.validate_allocation(source)?;
        if let Err(allowed) = self.challenge_known() {
            return Err(CoreError::scenario(
                source,
                "challenge",
                format!("= {:?} is not a known challenge", self.challenge),
                allowed,
            ));
        }
        self.validate_calibration_rows(&c)?;
        c.range(
            "physics.max_substep_travel",
            self.physics.max_substep_travel,
            1e-4,
            0.05,
        )?;
        if self.physics.queries == Queries::Rapier && self.physics.contacts != Contacts::Rapier {
            return Err(CoreError::scenario(
                source,
                "physics.queries",
                "= \"rapier\" needs physics.contacts = \"rapier\" (rapier's BVH moves only with \
                 rapier's own step)",
                vec!["\"grid\" with contacts = \"discs\" or \"none\"".into()],
            ));
        }
        // A refused decision value names its key, so that the override that set it is blamed.
        self.decision.validate().map_err(|e| {
            CoreError::scenario(
                source,
                e.key,
                format!("= {}", e.value),
                vec![e.allowed.to_string()],
            )
        })?;
        // Gama's and the medium's keys are checked whatever the topology, so that a sweep
        // refuses them before it starts, not when its first gama episode is built.
        for checked in [self.gama.validate(), self.comms.validate()] {
            if let Err(forage_comms::CommsError::InvalidParam {
                key,
                value,
                allowed,
            }) = checked
            {
                return Err(CoreError::scenario(
                    source,
                    key,
                    format!("= {value}"),
                    vec![allowed.to_string()],
                ));
            }
        }
        Ok(())
    }

    /// `[[calibration_rows]]`: a partition row names a strategy and a known challenge and no
    /// rates; an allocation row has rates (one per room, percentages) and an optimum target,
    /// and no strategy or challenge; every row a team of at least one robot, a target whose
    /// values are finite and in range.
    fn validate_calibration_rows(&self, c: &Checker<'_>) -> Result<(), CoreError> {
        let allocation = self.model.reads("allocation");
        for (i, row) in self.calibration_rows.iter().enumerate() {
            let key = |k: &str| format!("calibration_rows[{i}].{k}");
            let refuse = |k: &str, m: &str, allowed: &str| {
                Err(CoreError::scenario(
                    c.source,
                    &key(k),
                    m,
                    vec![allowed.to_string()],
                ))
            };
            if allocation {
                self.validate_optimum_row(c, row, &key)?;
            } else {
                if row.strategy.is_none() {
                    return refuse(
                        "strategy",
                        "is missing",
                        "a task-partitioning strategy, e.g. \"greedy\"",
                    );
                }
                if row.rates.is_some() || row.start.is_some() {
                    let k = if row.rates.is_some() {
                        "rates"
                    } else {
                        "start"
                    };
                    return refuse(
                        k,
                        "is for task-allocation rows only",
                        "leave it out of a partition scenario's row",
                    );
                }
                if matches!(row.target, CalibrationTarget::Optimum { .. }) {
                    return refuse(
                        "target.kind",
                        "= \"optimum\" is for task-allocation rows only",
                        "per-robot, total, per-robot-range or record",
                    );
                }
                let challenge = row.challenge.as_deref().unwrap_or_default();
                if !BUILTIN_CHALLENGES.contains(&challenge)
                    && !self.schedules.contains_key(challenge)
                {
                    let mut allowed: Vec<&str> = BUILTIN_CHALLENGES.to_vec();
                    allowed.extend(self.schedules.keys().map(String::as_str));
                    let what = match &row.challenge {
                        Some(ch) => format!("= {ch:?} is not a known challenge"),
                        None => "is missing".into(),
                    };
                    return Err(CoreError::scenario(
                        c.source,
                        &key("challenge"),
                        what,
                        allowed.iter().map(|s| (*s).to_string()).collect(),
                    ));
                }
            }
            if row.robots == Some(0) {
                return Err(CoreError::scenario(
                    c.source,
                    &key("robots"),
                    "= 0 must be at least 1",
                    vec![AT_LEAST_ONE.into()],
                ));
            }
            match row.target {
                CalibrationTarget::PerRobot { value, tolerance }
                | CalibrationTarget::Total { value, tolerance } => {
                    c.positive(&key("target.value"), value)?;
                    c.range(&key("target.tolerance"), tolerance, 0.0, 1.0)?;
                }
                CalibrationTarget::PerRobotRange { lo, hi } => {
                    c.range(&key("target.lo"), lo, 0.0, f64::MAX)?;
                    c.range(&key("target.hi"), hi, lo, f64::MAX)?;
                }
                CalibrationTarget::Optimum {
                    distance, max_near, ..
                } => {
                    if let Some(d) = distance {
                        c.range(&key("target.distance"), d, 0.0, 1000.0)?;
                    }
                    if distance.is_some() != max_near.is_some() {
                        let k = if distance.is_some() {
                            "max_near"
                        } else {
                            "distance"
                        };
                        return Err(CoreError::scenario(
                            c.source,
                            &key(&format!("target.{k}")),
                            "is missing",
                            vec![
                                "both `distance` and `max_near` (a target), or neither (reported only)"
                                    .into(),
                            ],
                        ));
                    }
                }
                CalibrationTarget::Record => {}
            }
        }
        Ok(())
    }

    /// An allocation scenario's calibration row (see [`Self::validate_calibration_rows`]).
    fn validate_optimum_row(
        &self,
        c: &Checker<'_>,
        row: &super::CalibrationRow,
        key: &dyn Fn(&str) -> String,
    ) -> Result<(), CoreError> {
        let refuse = |k: &str, m: String, allowed: &str| {
            Err(CoreError::scenario(
                c.source,
                &key(k),
                m,
                vec![allowed.to_string()],
            ))
        };
        if row.strategy.is_some() || row.challenge.is_some() {
            let k = if row.strategy.is_some() {
                "strategy"
            } else {
                "challenge"
            };
            return refuse(
                k,
                "has no place in a task-allocation row (the curves run with no strategy, doors shut)"
                    .into(),
                "robots, rates, start and an optimum target",
            );
        }
        let rooms = super::ROOMS;
        let rates = row.rates.as_deref().unwrap_or(&self.allocation.rates);
        if rates.len() != rooms || rates.iter().any(|&r| r > 100) {
            return refuse(
                "rates",
                format!("= {rates:?}"),
                "3 percentages 0 to 100, one per room",
            );
        }
        if let Some(start) = &row.start {
            let team = row.robots.unwrap_or(self.robots);
            let sum: u64 = start.iter().map(|&s| u64::from(s)).sum();
            if start.len() != rooms || sum != u64::from(team) {
                return refuse(
                    "start",
                    format!("= {start:?} for a team of {team}"),
                    "3 counts, one per room, adding up to the row's team",
                );
            }
        }
        if !matches!(row.target, CalibrationTarget::Optimum { .. }) {
            return refuse(
                "target.kind",
                "is not \"optimum\"".into(),
                "{ kind = \"optimum\", thesis = [..], distance = .., max_near = .. }",
            );
        }
        Ok(())
    }
}

impl Scenario {
    /// Whether the scenario's own `challenge` is a built-in one or one of its schedules; the
    /// error lists what is allowed.
    fn challenge_known(&self) -> Result<(), Vec<String>> {
        let known = crate::challenge::BUILTIN_CHALLENGES.contains(&self.challenge.as_str())
            || self.schedules.contains_key(&self.challenge);
        if known {
            return Ok(());
        }
        let mut allowed: Vec<String> = crate::challenge::BUILTIN_CHALLENGES
            .iter()
            .map(|s| (*s).to_string())
            .collect();
        allowed.extend(self.schedules.keys().cloned());
        Err(allowed)
    }
}

/// The strategy must be of the family the scenario's model runs (MODEL.md §2.5 or §3.4): the
/// engine's check, for every model.
pub(crate) fn check_model(sc: &Scenario, strategy: &StrategySpec) -> Result<(), CoreError> {
    let family = sc.model.card().strategies;
    let given = if strategy.is_allocation() {
        StrategyFamily::Allocation
    } else {
        StrategyFamily::Partition
    };
    if given != family {
        return Err(CoreError::option(
            "strategy",
            format!(
                "= {} is a {} strategy but the scenario's model is {}",
                strategy.name(),
                given.name(),
                sc.model
            ),
            family.builtin_names(),
        ));
    }
    Ok(())
}

/// An allocation team is the sum of `allocation.start`, and `estimator = "curve"` has a
/// finite reference curve per room.
pub(crate) fn check_allocation_team(sc: &Scenario, src: &str, n: u32) -> Result<(), CoreError> {
    let total: u64 = sc.allocation.start.iter().map(|&s| u64::from(s)).sum();
    if total != u64::from(n) {
        return Err(CoreError::scenario(
            src,
            "allocation.start",
            format!(
                "= {:?} adds up to {total} robots but the team is {n}",
                sc.allocation.start
            ),
            vec![format!("a start that adds up to the team ({n} robots)")],
        ));
    }
    let a = &sc.allocation;
    if a.decision.estimator == forage_decision::allocation::Estimator::Curve
        && (a.reference.len() != super::ROOMS || a.reference.iter().any(|c| c.is_empty()))
    {
        return Err(CoreError::scenario(
            src,
            "allocation.reference",
            format!(
                "holds {} curves; estimator = \"curve\" needs one per room",
                a.reference.len()
            ),
            vec![
                "3 lists of f(1), f(2), ... (filled from a curves file by `run` and `sweep`)"
                    .into(),
            ],
        ));
    }
    if let Some((i, j, x)) = a.reference.iter().enumerate().find_map(|(i, c)| {
        c.iter()
            .enumerate()
            .find(|(_, x)| !x.is_finite())
            .map(|(j, &x)| (i, j, x))
    }) {
        return Err(CoreError::scenario(
            src,
            &format!("allocation.reference[{i}][{j}]"),
            format!("= {x}"),
            vec!["finite objects per period".into()],
        ));
    }
    Ok(())
}
