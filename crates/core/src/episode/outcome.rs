//! What an episode is ([`EpisodeConfig`]) and what it gives ([`EpisodeResult`]).

use forage_comms::TopologySpec;
use forage_decision::StrategySpec;

use crate::frame::Frame;
use crate::measures::{Counters, DegreeSample, RobotTraceRow, Summary, TimeRow};
use crate::model::allocation::summary::AllocationSummary;
use crate::scenario::Scenario;

/// What an episode is: scenario, team size, strategy, challenge, seed.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeConfig {
    /// The scenario (already loaded and validated).
    pub scenario: Scenario,
    /// Team size.
    pub robots: u32,
    /// Decision strategy (built in, or a user's through its factory).
    pub strategy: StrategySpec,
    /// Challenge name (built in or a schedule of the scenario).
    pub challenge: String,
    /// Episode seed.
    pub seed: u64,
    /// Episode length (the scenario's when `None`).
    pub steps: Option<u64>,
    /// Record a time-series row every this many steps.
    pub timeseries_every: Option<u64>,
    /// Hash a state trace every this many steps (golden digests).
    pub trace_every: Option<u64>,
    /// Communication structure.
    pub topology: TopologySpec,
    /// Record every learning event of these robots (empty = all robots).
    pub robot_trace: Option<Vec<u32>>,
    /// Record a frame (poses, sub-states, caches) every this many steps, for MCAP.
    pub record_every: Option<u64>,
    /// Record the team's realised and aimed degrees after every step (tracking measures).
    pub degree_series: bool,
}

impl EpisodeConfig {
    /// A configuration with the scenario's defaults.
    pub fn new(
        scenario: Scenario,
        strategy: impl Into<StrategySpec>,
        challenge: &str,
        seed: u64,
    ) -> Self {
        let robots = scenario.robots;
        let topology = scenario.topology.clone();
        EpisodeConfig {
            topology,
            robot_trace: None,
            record_every: None,
            degree_series: false,
            scenario,
            robots,
            strategy: strategy.into(),
            challenge: challenge.to_string(),
            seed,
            steps: None,
            timeseries_every: None,
            trace_every: None,
        }
    }
}

/// The outcome of an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeResult {
    /// The run summary.
    pub summary: Summary,
    /// Time-series rows (empty unless asked for).
    pub timeseries: Vec<TimeRow>,
    /// Digest of the state trace (when asked for).
    pub trace_digest: Option<u64>,
    /// The raw counters.
    pub counters: Counters,
    /// The team's mean estimate of each activity at the end, indexed by `Task::index`.
    pub mean_estimates: [f64; 6],
    /// Per-robot learning-event trace (when asked for).
    pub robot_trace: Vec<RobotTraceRow>,
    /// Recorded frames (empty unless `record_every` was set).
    pub frames: Vec<Frame>,
    /// The team's degrees after every step (empty unless `degree_series` was set).
    pub degree_series: Vec<DegreeSample>,
    /// Task allocation: rooms, travels and periods (`None` for task partitioning).
    pub allocation: Option<AllocationSummary>,
}
