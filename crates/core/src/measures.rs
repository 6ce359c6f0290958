//! Measures of an episode (MODEL.md §2.9): event counters, the run summary and time-series rows.

use serde::Serialize;

use crate::RobotId;

/// Counters accumulated during an episode.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Counters {
    /// Completed nest visits.
    pub delivered: u64,
    /// Objects taken from sources.
    pub picked: u64,
    /// Cache activities that ended by leaving for the path (G? or an abandon).
    pub give_ups: u64,
    /// Abandon transitions after failed searches (cache ones are also give-ups).
    pub abandons: u64,
    /// Path traversals.
    pub path_trips: u64,
    /// Objects taken out of a cache by a nest-region robot.
    pub cache_transfers: u64,
    /// Looks at a wanted element in range and view but hidden by a robot.
    pub blocked_sightings: u64,
    /// Robot-steps searching (exploring or approaching).
    pub steps_searching: u64,
    /// Robot-steps waiting at a busy TAM (source, nest, cache side).
    pub steps_queueing_tam: u64,
    /// Robot-steps waiting at a busy path landmark.
    pub steps_queueing_landmark: u64,
    /// Robot-steps inside TAMs.
    pub steps_in_tam: u64,
    /// Robot-steps at a landmark or on the path.
    pub steps_on_path: u64,
    /// Cache activities (DC, PC) that ended.
    pub cache_activities: u64,
    /// Their summed duration.
    pub cache_activity_steps: u64,
    /// Uses of Eq. 14 (own and heard).
    pub learning_events: u64,
    /// Activity ends (own experience).
    pub activity_ends: u64,
    /// t_M at each give-up.
    pub give_up_times: Vec<u32>,
    /// Learning events from heard "updating" messages.
    pub heard_learning_events: u64,
    /// Gama detections (up or down).
    pub detections: u64,
}

impl Counters {
    /// Robot-steps waiting at a busy TAM or landmark (the two queueing counts together).
    pub fn steps_queueing(&self) -> u64 {
        self.steps_queueing_tam + self.steps_queueing_landmark
    }
}

/// The summary of one episode (the JSON object of `forage-cli run --json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Delivered objects.
    pub delivered: u64,
    /// Delivered objects per robot.
    pub delivered_per_robot: f64,
    /// Team size.
    pub robots: u32,
    /// Episode length.
    pub steps: u64,
    /// Scenario name.
    pub scenario: String,
    /// Strategy name.
    pub strategy: String,
    /// Challenge name.
    pub challenge: String,
    /// Communication structure.
    pub topology: String,
    /// Messages sent (a broadcast to k neighbours counts k).
    pub messages_sent: u64,
    /// Messages received.
    pub messages_received: u64,
    /// Links held per robot, averaged over robots and steps.
    pub mean_degree: f64,
    /// Gama detections (up or down).
    pub detections: u64,
    /// Standard deviation across robots of the cache-drop estimate t_DC, averaged over the episode.
    pub estimate_spread: f64,
    /// Episode seed.
    pub seed: u64,
    /// See [`Counters::give_ups`].
    pub give_ups: u64,
    /// See [`Counters::abandons`].
    pub abandons: u64,
    /// See [`Counters::path_trips`].
    pub path_trips: u64,
    /// See [`Counters::cache_transfers`].
    pub cache_transfers: u64,
    /// Robot-robot contact starts.
    pub contacts: u64,
    /// See [`Counters::blocked_sightings`].
    pub blocked_sightings: u64,
    /// See [`Counters::steps_searching`].
    pub steps_searching: u64,
    /// Robot-steps waiting at a busy TAM or landmark: `steps_queueing_tam` +
    /// `steps_queueing_landmark`.
    pub steps_queueing: u64,
    /// See [`Counters::steps_queueing_tam`].
    pub steps_queueing_tam: u64,
    /// See [`Counters::steps_queueing_landmark`].
    pub steps_queueing_landmark: u64,
    /// See [`Counters::steps_in_tam`].
    pub steps_in_tam: u64,
    /// See [`Counters::steps_on_path`].
    pub steps_on_path: u64,
    /// See [`Counters::cache_activities`].
    pub cache_activities: u64,
    /// Share of cache activities that ended in a give-up.
    pub give_up_share: f64,
    /// Median t_M of the give-ups (0 when none).
    pub median_give_up_steps: f64,
    /// Mean duration of the cache activities.
    pub mean_cache_activity_steps: f64,
    /// Mean share of the team partitioning (PS, DC, PC, DN) over the episode.
    pub partitioning_share: f64,
    /// Re-adaptation (MODEL.md §2.9): per change of the cache delay, the steps until the
    /// share partitioning (mean over 100 steps) has moved half way from where it was at the
    /// change to its new level (the mean of the piece's last 1,000 steps); `null` when the two
    /// differ by less than 0.05 or the mark is not reached before the next change.
    pub readaptation_steps: Vec<Option<u64>>,
    /// Uses of Eq. 14 (own and heard).
    pub learning_events: u64,
    /// Activity ends (own experience).
    pub activity_ends: u64,
    /// Physics substeps per model step.
    pub substeps: u32,
    /// Wall-clock seconds of the episode (not reproducible; kept out of sweep result files).
    pub wall_s: f64,
    /// Robot-steps per wall-clock second.
    pub robot_steps_per_s: f64,
}

/// One time-series row (every K steps); also the `forage.TimeRow` message of a recording,
/// whose JSON schema is derived from it.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TimeRow {
    /// Step.
    pub step: u64,
    /// Cache delay in force.
    pub cache_delay: u64,
    /// Delivered so far.
    pub delivered: u64,
    /// Robots partitioning (PS, DC, PC or DN).
    pub partitioning: u32,
    /// Robots per activity, in the order PS, DC, PC, DN, S, H.
    pub by_task: [u32; 6],
    /// A model with rooms (task allocation): the rooms now (absent for a model without
    /// rooms, as task partitioning).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rooms: Option<RoomsRow>,
}

/// The team's learning at one step (beside each time-series row, so a sweep keeps the
/// learning as well as the behaviour): what the robots estimate and how they are linked.
#[derive(Clone, Debug, PartialEq)]
pub struct LearningRow {
    /// Step.
    pub step: u64,
    /// The team-mean estimate of each activity (steps), in task order PS, DC, PC, DN, S, H,
    /// over the robots that have learned it ([`team_mean_estimates`]).
    pub mean_estimates: [f64; 6],
    /// Standard deviation across the team of the cache-drop estimate t_DC (steps).
    pub dc_spread: f64,
    /// Mean degree held (links per robot).
    pub degree: f64,
    /// Mean degree aimed for (the held degree for a static structure).
    pub aimed_degree: f64,
}

/// Each activity's team-mean estimate over the robots that learned it (a source-region robot
/// under `always` never learns PC or DN; its initial draw says nothing); over the whole team
/// for an activity none has learned yet.
pub fn team_mean_estimates(robots: &[crate::robot::Robot]) -> [f64; 6] {
    let mut means = [0.0; 6];
    for (i, m) in means.iter_mut().enumerate() {
        let (mut sum, mut n) = (0.0, 0usize);
        for r in robots.iter().filter(|r| r.learned & (1 << i) != 0) {
            sum += r.est.t[i];
            n += 1;
        }
        if n == 0 {
            sum = robots.iter().map(|r| r.est.t[i]).sum();
            n = robots.len();
        }
        *m = sum / n.max(1) as f64;
    }
    means
}

/// Standard deviation across robots of the cache-drop estimate t_DC.
pub fn dc_estimate_spread(robots: &[crate::robot::Robot]) -> f64 {
    let n = robots.len().max(1) as f64;
    let dc = forage_decision::Task::DC.index();
    let m = robots.iter().map(|r| r.est.t[dc]).sum::<f64>() / n;
    let v = robots
        .iter()
        .map(|r| (r.est.t[dc] - m).powi(2))
        .sum::<f64>()
        / n;
    v.sqrt()
}

/// The rooms of a room-based model at one step (a time-series row's and a frame's), one entry
/// per room in the arena's order of regions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RoomsRow {
    /// Robots in each room (their floor; robots past their door in a hallway not counted).
    pub robots: Vec<u32>,
    /// Robots in each room as its TAMs count them (Hi / Bye).
    pub tam_robots: Vec<i64>,
    /// Robots in a hallway.
    pub in_hallways: u32,
    /// Full sources in each room.
    pub full_sources: Vec<u32>,
}

/// What an episode hands [`Summary::from_counters`] besides its counters: its names, its
/// clock and the totals the engine, the medium and the world kept.
pub struct RunTotals<'a> {
    /// The scenario's name.
    pub scenario: &'a str,
    /// The strategy's name.
    pub strategy: &'a str,
    /// The challenge's name.
    pub challenge: &'a str,
    /// The communication structure's name.
    pub topology: String,
    /// The episode seed.
    pub seed: u64,
    /// Team size.
    pub robots: u32,
    /// Steps simulated.
    pub steps: u64,
    /// Messages sent and received by the medium.
    pub messages: (u64, u64),
    /// The team's degree summed over the steps.
    pub degree_sum: f64,
    /// The estimate spread summed over its samples, and the number of samples.
    pub spread: (f64, u64),
    /// Robot-steps partitioning.
    pub partitioning_sum: u64,
    /// Share of the team partitioning after each step.
    pub partitioning_series: &'a [f32],
    /// The steps at which the cache delay changes.
    pub change_steps: &'a [u64],
    /// Robot-robot contacts started.
    pub contacts: u64,
    /// Physics substeps per step.
    pub substeps: u32,
    /// Wall-clock seconds of the run.
    pub wall_s: f64,
}

impl Summary {
    /// The summary of an episode from its counters `c` and its totals `run`.
    pub fn from_counters(c: &Counters, run: &RunTotals<'_>) -> Summary {
        let n = run.robots;
        let t = run.steps;
        let robot_steps = f64::from(n) * t as f64;
        let (spread_sum, spread_samples) = run.spread;
        Summary {
            delivered: c.delivered,
            delivered_per_robot: c.delivered as f64 / f64::from(n),
            robots: n,
            steps: t,
            scenario: run.scenario.to_string(),
            strategy: run.strategy.to_string(),
            challenge: run.challenge.to_string(),
            topology: run.topology.clone(),
            messages_sent: run.messages.0,
            messages_received: run.messages.1,
            mean_degree: if t > 0 {
                run.degree_sum / t as f64
            } else {
                0.0
            },
            detections: c.detections,
            estimate_spread: if spread_samples > 0 {
                spread_sum / spread_samples as f64
            } else {
                0.0
            },
            seed: run.seed,
            give_ups: c.give_ups,
            abandons: c.abandons,
            path_trips: c.path_trips,
            cache_transfers: c.cache_transfers,
            contacts: run.contacts,
            blocked_sightings: c.blocked_sightings,
            steps_searching: c.steps_searching,
            steps_queueing: c.steps_queueing(),
            steps_queueing_tam: c.steps_queueing_tam,
            steps_queueing_landmark: c.steps_queueing_landmark,
            steps_in_tam: c.steps_in_tam,
            steps_on_path: c.steps_on_path,
            cache_activities: c.cache_activities,
            give_up_share: if c.cache_activities > 0 {
                c.give_ups as f64 / c.cache_activities as f64
            } else {
                0.0
            },
            median_give_up_steps: median(&c.give_up_times),
            mean_cache_activity_steps: if c.cache_activities > 0 {
                c.cache_activity_steps as f64 / c.cache_activities as f64
            } else {
                0.0
            },
            partitioning_share: if robot_steps > 0.0 {
                run.partitioning_sum as f64 / robot_steps
            } else {
                0.0
            },
            readaptation_steps: readaptation_steps(
                run.partitioning_series,
                run.change_steps,
                READAPT_LEVEL_WINDOW,
                READAPT_SMOOTH,
                READAPT_MIN_MOVE,
            ),
            learning_events: c.learning_events,
            activity_ends: c.activity_ends,
            substeps: run.substeps,
            wall_s: run.wall_s,
            robot_steps_per_s: if run.wall_s > 0.0 {
                robot_steps / run.wall_s
            } else {
                0.0
            },
        }
    }
}

/// The median of a list (0 for an empty one).
pub fn median(values: &[u32]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    v.sort_unstable();
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        f64::from(v[m])
    } else {
        (f64::from(v[m - 1]) + f64::from(v[m])) / 2.0
    }
}

/// One row of the per-robot trace (the thesis's Fig. 33): one learning event of one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotTraceRow {
    /// Step.
    pub step: u64,
    /// Robot.
    pub robot: RobotId,
    /// PnP after the event (Eq. 15).
    pub pnp: f64,
    /// Gama's gamma after the event (gama only).
    pub gamma: Option<f64>,
    /// Detection at this event (gama only).
    pub detection: Option<forage_comms::Detection>,
    /// Degree aimed for (gama only).
    pub aimed_degree: Option<u32>,
    /// Links held at that moment.
    pub degree: usize,
    /// The task code the event updated.
    pub task: forage_decision::Task,
    /// The measured time `t_M` it applied (Eq. 14).
    pub t_m: f64,
    /// The robot whose activity it was (`robot` itself for an own activity end).
    pub emitter: RobotId,
    /// The step that activity began (its end minus `t_M`; for a heard event, the delivery
    /// step minus the medium's latency minus `t_M`).
    pub began: u64,
    /// Whether that activity was completed (false: given up or abandoned; `t_M` is then a
    /// lower bound).
    pub completed: bool,
    /// The robot's estimates after the event (Eq. 14), in task order PS, DC, PC, DN, S, H.
    pub estimates: [f64; 6],
}

/// The team's degrees after one step, for the tracking measures of an adaptive structure
/// (MODEL.md §2.8: the degree should follow the condition).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DegreeSample {
    /// Mean degree held (links per robot).
    pub realised: f32,
    /// Mean degree aimed for (the realised degree for a static structure).
    pub aimed: f32,
    /// Share of the team aiming high: aimed degree >= 0.7 (n - 1).
    pub aims_high: f32,
    /// Share of the team aiming low: aimed degree <= 3.5.
    pub aims_low: f32,
}

/// Steps over which the new level of the share partitioning is averaged (the end of a piece).
pub const READAPT_LEVEL_WINDOW: usize = 1000;
/// Trailing window (steps) of the smoothed share that has to cross the half-way mark.
pub const READAPT_SMOOTH: usize = 100;
/// Smallest move of the level (share of the team) that counts as a re-adaptation.
pub const READAPT_MIN_MOVE: f64 = 0.05;

/// Re-adaptation (MODEL.md §2.9). `share[i]` is the share of the team partitioning after step
/// `i`; `changes` are the steps at which the cache delay changes (ascending). For each change
/// `c`: the level at the change is the mean share over the `smooth` steps before `c` (where
/// the share was, even if it was still moving), the new level the mean over the last
/// `level_window` steps before the next change or the end; the answer is the number of steps from `c` until the mean share
/// over the trailing `smooth` steps (which reach back before `c`, so it lags by about
/// `smooth / 2`) has reached half way from the old level to the new one. `None` when the two
/// levels differ by less than `min_move`, or the mark is not reached before the next change.
pub fn readaptation_steps(
    share: &[f32],
    changes: &[u64],
    level_window: usize,
    smooth: usize,
    min_move: f64,
) -> Vec<Option<u64>> {
    let mean = |xs: &[f32]| {
        if xs.is_empty() {
            f64::NAN
        } else {
            xs.iter().map(|&x| f64::from(x)).sum::<f64>() / xs.len() as f64
        }
    };
    let len = share.len();
    let at = |s: u64| usize::try_from(s).unwrap_or(usize::MAX).min(len);
    changes
        .iter()
        .enumerate()
        .map(|(k, &c)| {
            let c = at(c);
            let prev = if k == 0 { 0 } else { at(changes[k - 1]) };
            let end = changes.get(k + 1).map_or(len, |&n| at(n));
            if c >= end || c == 0 {
                return None;
            }
            let old = mean(&share[c.saturating_sub(smooth).max(prev)..c]);
            let new = mean(&share[end.saturating_sub(level_window).max(c)..end]);
            // NaN levels (an empty piece) compare false and end here too.
            let moved = (new - old).abs();
            if moved.is_nan() || moved < min_move {
                return None;
            }
            let mark = old + (new - old) / 2.0;
            let mut sum: f64 = share[c.saturating_sub(smooth)..c]
                .iter()
                .map(|&x| f64::from(x))
                .sum();
            for t in c..end {
                sum += f64::from(share[t]);
                if t >= smooth {
                    sum -= f64::from(share[t - smooth]);
                }
                let m = sum / (t + 1).min(smooth) as f64;
                if (new > old && m >= mark) || (new < old && m <= mark) {
                    return Some((t + 1 - c) as u64);
                }
            }
            None
        })
        .collect()
}

#[cfg(test)]
mod tests;
