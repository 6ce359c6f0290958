//! The built-in observers against the episode: observing never changes the run, and an
//! external observer sees what the built-in ones see.

use crate::observer::{Observer, StepView};
use crate::robot::ActivityEnd;
use crate::{Episode, EpisodeConfig, Scenario, StrategyKind, TopologySpec};

fn config(record: bool) -> EpisodeConfig {
    let sc = Scenario::load("partition-sweep", &[]).expect("scenario");
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "reoccurring", 4);
    cfg.robots = 8;
    cfg.steps = Some(1_500);
    cfg.topology = TopologySpec::Gama;
    cfg.trace_every = Some(50);
    if record {
        cfg.timeseries_every = Some(10);
        cfg.record_every = Some(5);
        cfg.robot_trace = Some(Vec::new());
        cfg.degree_series = true;
    }
    cfg
}

/// Counts what it is shown.
#[derive(Default)]
struct Counting {
    steps: u64,
    last_t: u64,
    events: usize,
    ends: usize,
    finished: bool,
}

impl Observer for Counting {
    fn on_step(&mut self, v: &StepView<'_>) {
        self.steps += 1;
        self.last_t = v.t;
    }
    fn traces(&self, _robot: crate::RobotId) -> bool {
        true
    }
    fn on_learning_event(&mut self, _row: &crate::measures::RobotTraceRow) {
        self.events += 1;
    }
    fn on_activity_end(&mut self, _end: &ActivityEnd) {
        self.ends += 1;
    }
    fn on_finish(&mut self, v: &StepView<'_>) {
        self.finished = v.t == 1_500;
    }
}

#[test]
fn every_observer_leaves_the_digest_unchanged() {
    let bare = Episode::new(config(false)).expect("episode").run();
    let mut counting = Counting::default();
    let all = Episode::new(config(true))
        .expect("episode")
        .run_with(&mut [&mut counting]);
    assert_eq!(bare.trace_digest, all.trace_digest);
    assert_eq!(bare.counters, all.counters);
    assert_eq!(bare.summary.delivered, all.summary.delivered);
    // The built-in recorders recorded, and the external observer saw the same run.
    assert_eq!(all.timeseries.len(), 1 + 150);
    assert_eq!(all.frames.len(), 1 + 300);
    assert_eq!(all.degree_series.len(), 1_500);
    assert_eq!((counting.steps, counting.last_t), (1_500, 1_500));
    assert!(counting.finished);
    assert_eq!(counting.events, all.robot_trace.len());
    assert_eq!(counting.events as u64, all.summary.learning_events);
    assert_eq!(counting.ends as u64, all.summary.activity_ends);
}
