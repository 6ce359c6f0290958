//! What an episode is ([`EpisodeConfig`]) and what it gives ([`EpisodeResult`]).

use std::any::Any;
use std::fmt;
use std::sync::Arc;

use forage_comms::TopologySpec;
use forage_decision::StrategySpec;

use crate::frame::Frame;
use crate::measures::{Counters, DegreeSample, LearningRow, RobotTraceRow, Summary, TimeRow};
use crate::scenario::Scenario;

/// What an episode is: scenario, team size, strategy, challenge, seed.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeConfig {
    /// The scenario (already loaded and validated), shared: the episodes of a sweep cell hold
    /// one copy (`Arc::make_mut` to change one episode's).
    pub scenario: Arc<Scenario>,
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
        scenario: impl Into<Arc<Scenario>>,
        strategy: impl Into<StrategySpec>,
        challenge: &str,
        seed: u64,
    ) -> Self {
        let scenario = scenario.into();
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
    /// The team's learning beside each time-series row (empty unless asked for).
    pub learning: Vec<LearningRow>,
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
    /// What the model adds beyond the shared measures, by its type (the allocation model's
    /// rooms, travels and periods: `EpisodeResult::allocation`); `None` for a model that adds
    /// nothing.
    pub model: Option<ModelOutcome>,
}

/// A model's own part of an episode's result, read back by its type ([`ModelOutcome::get`]).
/// Two are equal when they hold equal values of one type.
#[derive(Clone)]
pub struct ModelOutcome(Arc<dyn OutcomeValue>);

/// A value a model can put in its [`ModelOutcome`].
trait OutcomeValue: Send + Sync {
    fn as_any(&self) -> &dyn Any;
    fn same(&self, other: &dyn OutcomeValue) -> bool;
    fn show(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result;
}

impl<T: Any + fmt::Debug + PartialEq + Send + Sync> OutcomeValue for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn same(&self, other: &dyn OutcomeValue) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
    fn show(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl ModelOutcome {
    /// Wraps a model's value.
    pub fn new<T: Any + fmt::Debug + PartialEq + Send + Sync>(value: T) -> ModelOutcome {
        ModelOutcome(Arc::new(value))
    }

    /// The value, if it is a `T`.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref::<T>()
    }
}

impl PartialEq for ModelOutcome {
    fn eq(&self, other: &ModelOutcome) -> bool {
        self.0.same(other.0.as_ref())
    }
}

impl fmt::Debug for ModelOutcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.show(f)
    }
}
