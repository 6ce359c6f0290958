//! The models over the one engine (MODEL.md §2 and §3). The engine (`crate::episode`) owns the
//! world, the arena, the TAMs, the robots and their controller, the medium, the topology and
//! the observers, and runs one step loop; a [`Model`] is what differs: it builds its arena,
//! places its team, acts before and after the robots' controls, steps its robots'
//! model-specific parts, hears its own messages, and contributes to the summary and to what
//! observers see ([`ModelView`]).
//!
//! Order within a step (the engine's): the medium delivers what is due; the model's
//! [`Model::before_controls`]; every robot reads its inbox (a heard "updating" is the engine's
//! social learning, the rest the model's [`Model::robot_hears`]); every robot's control step
//! in id order ([`Model::step_robot`]); the activity ends go to the observers (and, where the
//! model shares them, to the robots' neighbours); the physics step; the model's
//! [`Model::after_physics`] (clock not yet advanced) and [`Model::after_step`] (clock
//! advanced); the observers.
//!
//! Which model a scenario runs is the model table's (`registry.rs`): forage's two, and any a
//! user crate adds with [`register`].

pub mod allocation;
pub mod partition;
mod registry;

pub use crate::observer::ModelView;
pub use registry::{Factory, StrategyFamily, factory, lookup, models, names, register};

use forage_comms::{CommsError, Medium, Message, ModelPayload, Topology};
use forage_decision::{Strategy, StrategySpec, Task};

use crate::arena::{Arena, Region};
use crate::challenge::Schedule;
use crate::episode::outcome::EpisodeResult;
use crate::error::CoreError;
use crate::robot::{Action, Cycle, Percepts, Robot, RobotId, StepCx};
use crate::scenario::Scenario;
use crate::tam::Tams;

/// What a model is handed when it is made: the scenario (`src`: its file or name, for
/// errors), the strategy and the team size.
pub struct Setup<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The scenario's file or name (errors name it).
    pub src: &'a str,
    /// The strategy the episode runs.
    pub strategy: &'a StrategySpec,
    /// Team size.
    pub robots: u32,
    /// Episode length.
    pub steps: u64,
    /// The episode seed.
    pub seed: u64,
}

/// What a model is handed once the team is placed.
pub struct Placed<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The arena.
    pub arena: &'a Arena,
    /// The robots at step 0.
    pub robots: &'a [Robot],
    /// The episode seed.
    pub seed: u64,
    /// The links a robot of the communication structure holds (its nominal degree).
    pub nominal_degree: usize,
}

/// How the robots' controllers run in one step.
#[derive(Clone, Copy, Debug)]
pub struct Controls {
    /// The foraging cycle.
    pub cycle: Cycle,
    /// The cache delay in force.
    pub cache_delay: u64,
    /// Whether G? is drawn per look.
    pub per_look_give_up: bool,
}

/// What the model adds to the summary's partition measures (estimate spread, partitioning
/// share, re-adaptation); zero for a model that keeps none.
#[derive(Clone, Copy, Debug, Default)]
pub struct Shares<'a> {
    /// The estimate spread summed over its samples, and the number of samples.
    pub spread: (f64, u64),
    /// Robot-steps partitioning.
    pub partitioning_sum: u64,
    /// Share of the team partitioning after each step.
    pub partitioning_series: &'a [f32],
}

/// One model over the engine. The engine is generic over it: no call of the step loop goes
/// through a trait object or a downcast.
pub trait Model: ModelView + Send + Sized + 'static {
    /// The model's own messages (what the medium carries besides "updating" and the links).
    type Msg: ModelPayload + Send;
    /// The name a scenario's `model` gives (lower-case letters, digits and `-`).
    const NAME: &'static str;
    /// The strategies it runs.
    const STRATEGIES: StrategyFamily;
    /// The scenario sections only this model reads (an override of another model's section
    /// is refused).
    const SECTIONS: &'static [&'static str] = &[];

    /// Checks that the strategy and the team are of this model and makes the model (before
    /// the arena and the team).
    fn new(setup: &Setup<'_>) -> Result<Self, CoreError>;
    /// The model's arena for a team of `n` robots.
    fn arena(scenario: &Scenario, n: u32) -> Result<Arena, CoreError>;
    /// The region robot `robot` of a team of `n` starts in.
    fn start_region(&self, scenario: &Scenario, n: u32, robot: RobotId) -> Region;
    /// The first activity of a robot starting in `region`.
    fn first_task(&self, region: Region, strategy: &dyn Strategy) -> Task;
    /// Whether the sources hold a finite stock (production refills them).
    fn finite_sources(&self) -> bool {
        false
    }
    /// The communication structure the model runs (the scenario's, or a variant of it).
    fn topology(&self, base: Box<dyn Topology>) -> Result<Box<dyn Topology>, CommsError> {
        Ok(base)
    }
    /// Medium nodes the model needs besides the robots.
    fn extra_nodes(&self) -> usize {
        0
    }
    /// The team is placed.
    fn placed(&mut self, _placed: &Placed<'_>) {}
    /// How the controllers run at step `t` (`per_look`: the strategy's per-look reading).
    fn controls(&self, schedule: &Schedule, t: u64, per_look: bool) -> Controls;
    /// Whether a robot's activity ends are learning events its neighbours hear (MODEL.md
    /// §2.8).
    fn shares_activity_ends(&self) -> bool {
        false
    }
    /// Before the control steps (the messages due are delivered).
    fn before_controls(&mut self, _t: u64, _medium: &mut Medium<Self::Msg>) {}
    /// Robot `r` reads one message of its inbox that is not an "updating".
    fn robot_hears(
        &mut self,
        _r: &Robot,
        _m: &Message<Self::Msg>,
        _t: u64,
        _medium: &mut Medium<Self::Msg>,
        _topology: &dyn Topology,
    ) {
    }
    /// Robot `r`'s control step from its percepts: the action the engine then applies.
    fn step_robot(
        &mut self,
        cx: &mut StepCx<'_>,
        percepts: &Percepts<'_>,
        r: &mut Robot,
        _medium: &mut Medium<Self::Msg>,
    ) -> Action {
        cx.step(r, percepts)
    }
    /// After the physics step, the clock still at the step just simulated (`t`).
    fn after_physics(&mut self, _t: u64, _robots: &[Robot]) {}
    /// After the step, the clock advanced to `t`.
    fn after_step(&mut self, _cx: AfterStep<'_, Self::Msg>) {}
    /// What the model adds to the summary's partition measures.
    fn shares(&self) -> Shares<'_> {
        Shares::default()
    }
    /// What the model adds to the episode's result (after the engine has filled it).
    fn complete(&self, _result: &mut EpisodeResult, _arena: &Arena, _robots: &[Robot]) {}
}

/// What a model's [`Model::after_step`] may read and change.
pub struct AfterStep<'a, X> {
    /// The clock (steps simulated).
    pub t: u64,
    /// The robots.
    pub robots: &'a [Robot],
    /// The TAMs.
    pub tams: &'a mut Tams,
    /// The arena.
    pub arena: &'a Arena,
    /// The medium.
    pub medium: &'a mut Medium<X>,
    /// The communication structure.
    pub topology: &'a dyn Topology,
}
