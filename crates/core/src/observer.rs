//! Observers: what watches an episode without changing it. The episode hands each observer a
//! read-only [`StepView`] after every step, every learning event of the robots it traces, every
//! activity end, and the final state; the time series, the robot trace, the trace digest, the
//! recorded frames and the degree series are observers of this kind ([`crate::recorders`]),
//! and so is the streaming MCAP writer of `forage-lab`.
//!
//! **Invariant:** observing does not change the run: an observer sees shared references only,
//! so an episode's trace digest is the same whatever observers are attached
//! (`recorders::tests::every_observer_leaves_the_digest_unchanged`).

use std::any::Any;

use forage_comms::Topology;
use forage_decision::Task;
use forage_physics::World;

use crate::arena::Arena;
use crate::frame::{Frame, FrameRooms, RobotPose};
use crate::measures::{Counters, DegreeSample, LearningRow, RobotTraceRow, RoomsRow, TimeRow};
use crate::robot::{ActivityEnd, Robot, RobotId, node};
use crate::tam::Tams;

/// The episode as an observer sees it after a step (read-only).
pub struct StepView<'a> {
    /// Steps simulated so far (the step just done, 1-based).
    pub t: u64,
    /// The cache delay that was in force during that step.
    pub cache_delay: u64,
    /// The robots.
    pub robots: &'a [Robot],
    /// The physics world.
    pub world: &'a World,
    /// The arena.
    pub arena: &'a Arena,
    /// The TAMs.
    pub tams: &'a Tams,
    /// The communication structure.
    pub topology: &'a dyn Topology,
    /// The event counters so far.
    pub counters: &'a Counters,
    /// The model, as observers see it (its rooms, if any; its state by its type).
    pub model: &'a dyn ModelView,
}

impl StepView<'_> {
    /// The time-series row of this step.
    pub fn time_row(&self) -> TimeRow {
        let mut by_task = [0u32; 6];
        for r in self.robots {
            by_task[r.task.index()] += 1;
        }
        let partitioning = Task::ALL
            .iter()
            .filter(|t| t.is_partitioning())
            .map(|t| by_task[t.index()])
            .sum();
        TimeRow {
            step: self.t,
            cache_delay: self.cache_delay,
            delivered: self.counters.delivered,
            partitioning,
            by_task,
            rooms: self.rooms_row(),
        }
    }

    /// The team's learning now: mean estimates, the spread of t_DC, degrees held and aimed.
    pub fn learning_row(&self) -> LearningRow {
        let d = self.degree_sample();
        LearningRow {
            step: self.t,
            mean_estimates: crate::measures::team_mean_estimates(self.robots),
            dc_spread: crate::measures::dc_estimate_spread(self.robots),
            degree: f64::from(d.realised),
            aimed_degree: f64::from(d.aimed),
        }
    }

    /// The rooms now (`None`: the model has no rooms).
    pub fn rooms_row(&self) -> Option<RoomsRow> {
        self.model.rooms_row(self)
    }

    /// The swarm now, for a recording.
    pub fn frame(&self) -> Frame {
        Frame {
            step: self.t,
            cache_delay: self.cache_delay,
            delivered: self.counters.delivered,
            robots: self
                .robots
                .iter()
                .map(|r| {
                    let p = self.world.position(r.id);
                    RobotPose {
                        id: r.id.into(),
                        x: p.x,
                        y: p.y,
                        heading: r.heading,
                        task: r.task,
                        mode: (&r.mode).into(),
                        carrying: r.carrying,
                        degree: self.topology.degree(node(r.id)) as u32,
                    }
                })
                .collect(),
            caches: self.tams.caches.iter().map(|c| (&c.state).into()).collect(),
            rooms: self.model.frame_rooms(self),
        }
    }

    /// The team's realised and aimed degrees now (MODEL.md §2.8 tracking).
    pub fn degree_sample(&self) -> DegreeSample {
        let n = self.robots.len();
        let realised = 2.0 * self.topology.links_held() as f64 / n.max(1) as f64;
        let high_at = 0.7 * n.saturating_sub(1) as f64;
        let (mut sum, mut high, mut low) = (0.0, 0usize, 0usize);
        for r in self.robots {
            let i = node(r.id);
            let aimed = self
                .topology
                .aimed_degree(i)
                .map_or(self.topology.degree(i) as f64, f64::from);
            sum += aimed;
            high += usize::from(aimed >= high_at);
            low += usize::from(aimed <= 3.5);
        }
        let n = n.max(1) as f64;
        DegreeSample {
            realised: realised as f32,
            aimed: (sum / n) as f32,
            aims_high: (high as f64 / n) as f32,
            aims_low: (low as f64 / n) as f32,
        }
    }
}

/// What observers see of a model (read-only): the rooms' counts of a room-based model, and
/// the model's state by its type.
pub trait ModelView {
    /// The model's name (`partition`, `allocation`).
    fn name(&self) -> &'static str;
    /// The rooms now, for a time-series row (`None`: the model has no rooms).
    fn rooms_row(&self, _view: &StepView<'_>) -> Option<RoomsRow> {
        None
    }
    /// The rooms now, for a frame (`None`: the model has no rooms).
    fn frame_rooms(&self, _view: &StepView<'_>) -> Option<FrameRooms> {
        None
    }
    /// The model's state, to read by its type.
    fn as_any(&self) -> &dyn Any;
    /// The model's state, to change by its type (tests).
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

/// Watches an episode (every method does nothing by default).
pub trait Observer {
    /// After every step.
    fn on_step(&mut self, _view: &StepView<'_>) {}
    /// Whether this observer wants robot `robot`'s learning events (the episode builds a
    /// [`RobotTraceRow`] only for robots someone traces).
    fn traces(&self, _robot: RobotId) -> bool {
        false
    }
    /// A learning event (own or heard) of a traced robot.
    fn on_learning_event(&mut self, _row: &RobotTraceRow) {}
    /// An activity ended (completed, given up or abandoned).
    fn on_activity_end(&mut self, _end: &ActivityEnd) {}
    /// The episode is over; `view` is its final state.
    fn on_finish(&mut self, _view: &StepView<'_>) {}
}
