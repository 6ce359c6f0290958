//! Measures of an episode (MODEL.md §2.9): event counters, the run summary and time-series rows.

use serde::Serialize;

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
    /// Robot-steps waiting at a busy TAM or landmark.
    pub steps_queueing: u64,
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
    /// See [`Counters::steps_queueing`].
    pub steps_queueing: u64,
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

/// One time-series row (every K steps).
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    pub robot: u32,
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
    pub emitter: u32,
    /// The step that activity began (its end minus `t_M`; for a heard event, the delivery
    /// step minus the medium's latency minus `t_M`).
    pub began: u64,
}
