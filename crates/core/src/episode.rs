//! One episode: the engine that runs one model (`crate::model`) over the world, the TAMs, the
//! team, its strategy, the medium and the topology, for `steps` steps.
//!
//! Order within a step: the messages due are delivered; the model's work before the controls;
//! every robot reads its inbox (a heard "updating" is a learning event); every robot's control
//! step in id order (each draws only from its own random stream): its percepts, its controller's
//! `Action`, the action applied before the next robot senses; the activity ends (shared with
//! the neighbours where the model shares them); one physics step; the model's work after the
//! step; the observers. How the engine is built is `episode/build.rs`.

use forage_comms::{
    FilterFeed, LearningEvent, Medium, Message, Outbox, Payload, PnpSource, Topology,
};
use forage_decision::{Strategy, Task};
use forage_physics::World;

use crate::arena::Arena;
use crate::challenge::Schedule;
use crate::error::CoreError;
use crate::measures::{Counters, RobotTraceRow, RunTotals, Summary};
use crate::model::{AfterStep, Controls, Model, ModelView, Placed};
use crate::observer::{Observer, StepView};
use crate::recorders::Recorders;
use crate::robot::{
    ActivityEnd, Actuators, EndKind, Percepts, Robot, RobotId, StepCx, node, robot_at,
};
use crate::tam::{TamDelays, Tams};

mod build;
pub(crate) mod outcome;
#[cfg(test)]
mod tests;

pub use outcome::{EpisodeConfig, EpisodeResult, ModelOutcome};

/// What a learning event applied: the activity's task code and measured time, whose activity
/// it was, when it began, and whether it was completed.
#[derive(Clone, Copy, Debug)]
struct Learned {
    task: Task,
    t_m: f64,
    emitter: RobotId,
    began: u64,
    completed: bool,
}

/// A running episode (of any model).
pub struct Episode {
    run: Box<dyn Run + Send>,
}

/// What the engine of one model does for [`Episode`] (the one dynamic call of a step).
trait Run {
    fn step_with(&mut self, extra: &mut [&mut dyn Observer]);
    fn show_finish(&self, extra: &mut [&mut dyn Observer]);
    fn finish(self: Box<Self>, wall_s: f64) -> EpisodeResult;
    fn t(&self) -> u64;
    fn steps(&self) -> u64;
    fn robots(&self) -> &[Robot];
    fn world(&self) -> &World;
    fn arena(&self) -> &Arena;
    fn tams(&self) -> &Tams;
    fn counters(&self) -> &Counters;
    fn last_events(&self) -> &[ActivityEnd];
    fn topology(&self) -> &dyn Topology;
    fn model(&self) -> &dyn ModelView;
    fn model_mut(&mut self) -> &mut dyn ModelView;
}

/// The engine running model `M`.
struct Engine<M: Model> {
    cfg: EpisodeConfig,
    steps: u64,
    arena: Arena,
    world: World,
    tams: Tams,
    robots: Vec<Robot>,
    strategy: Box<dyn Strategy>,
    schedule: Schedule,
    counters: Counters,
    events: Vec<ActivityEnd>,
    t: u64,
    cos_half_fov: f32,
    /// G? is drawn per look (the per-look reading and a strategy with an Eq. 18-19 P_g).
    per_look_give_up: bool,
    topology: Box<dyn Topology>,
    medium: Medium<M::Msg>,
    inbox: Vec<Message<M::Msg>>,
    /// The topology's link messages of one learning event, handed to the medium at once.
    outbox: Outbox,
    degree_sum: f64,
    /// The built-in observers the configuration asked for.
    recorders: Recorders,
    /// The cache delay of the last step simulated (what observers see at the end).
    last_delay: u64,
    /// The model.
    model: M,
}

impl Episode {
    /// Builds the episode of the scenario's model: arena for the team size, world, TAMs,
    /// robots at random places.
    pub fn new(cfg: EpisodeConfig) -> Result<Episode, CoreError> {
        (crate::model::factory(cfg.scenario.model).episode)(cfg)
    }

    /// Builds an episode of model `M`.
    pub fn of_model<M: Model>(cfg: EpisodeConfig) -> Result<Episode, CoreError> {
        Ok(Episode {
            run: Box::new(Engine::<M>::new(cfg)?),
        })
    }

    /// Advances one step.
    pub fn step(&mut self) {
        self.run.step_with(&mut []);
    }

    /// Advances one step, showing it to `extra` observers as well as the built-in ones.
    pub fn step_with(&mut self, extra: &mut [&mut dyn Observer]) {
        self.run.step_with(extra);
    }

    /// Runs to the end and summarises.
    pub fn run(self) -> EpisodeResult {
        self.run_with(&mut [])
    }

    /// Runs to the end, showing every step to `extra` observers as well as the built-in ones,
    /// and summarises.
    pub fn run_with(mut self, extra: &mut [&mut dyn Observer]) -> EpisodeResult {
        let start = std::time::Instant::now();
        while self.run.t() < self.run.steps() {
            self.run.step_with(extra);
        }
        let wall_s = start.elapsed().as_secs_f64();
        self.run.show_finish(extra);
        self.finish(wall_s)
    }

    /// Summarises the episode as it stands (the built-in observers see its end).
    pub fn finish(self, wall_s: f64) -> EpisodeResult {
        self.run.finish(wall_s)
    }

    /// The current step.
    pub fn t(&self) -> u64 {
        self.run.t()
    }
    /// Episode length.
    pub fn steps(&self) -> u64 {
        self.run.steps()
    }
    /// The robots.
    pub fn robots(&self) -> &[Robot] {
        self.run.robots()
    }
    /// The physics world.
    pub fn world(&self) -> &World {
        self.run.world()
    }
    /// The arena.
    pub fn arena(&self) -> &Arena {
        self.run.arena()
    }
    /// The TAMs.
    pub fn tams(&self) -> &Tams {
        self.run.tams()
    }
    /// The counters so far.
    pub fn counters(&self) -> &Counters {
        self.run.counters()
    }
    /// The activity ends of the last step.
    pub fn last_events(&self) -> &[ActivityEnd] {
        self.run.last_events()
    }
    /// The communication structure.
    pub fn topology(&self) -> &dyn Topology {
        self.run.topology()
    }
    /// The model, as observers see it (its state by its type: [`ModelView::as_any`]).
    pub fn model(&self) -> &dyn ModelView {
        self.run.model()
    }
    /// The model, to change by its type (tests).
    pub fn model_mut(&mut self) -> &mut dyn ModelView {
        self.run.model_mut()
    }
    /// Objects carried by robots now.
    pub fn objects_carried(&self) -> u64 {
        self.run.robots().iter().filter(|r| r.carrying).count() as u64
    }
}

impl<M: Model> Run for Engine<M> {
    fn step_with(&mut self, extra: &mut [&mut dyn Observer]) {
        Engine::step_with(self, extra);
    }
    fn show_finish(&self, extra: &mut [&mut dyn Observer]) {
        let view = self.view(self.last_delay);
        for o in extra.iter_mut() {
            o.on_finish(&view);
        }
    }
    fn finish(self: Box<Self>, wall_s: f64) -> EpisodeResult {
        Engine::finish(*self, wall_s)
    }
    fn t(&self) -> u64 {
        self.t
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn robots(&self) -> &[Robot] {
        &self.robots
    }
    fn world(&self) -> &World {
        &self.world
    }
    fn arena(&self) -> &Arena {
        &self.arena
    }
    fn tams(&self) -> &Tams {
        &self.tams
    }
    fn counters(&self) -> &Counters {
        &self.counters
    }
    fn last_events(&self) -> &[ActivityEnd] {
        &self.events
    }
    fn topology(&self) -> &dyn Topology {
        self.topology.as_ref()
    }
    fn model(&self) -> &dyn ModelView {
        &self.model
    }
    fn model_mut(&mut self) -> &mut dyn ModelView {
        &mut self.model
    }
}

impl<M: Model> Engine<M> {
    /// Builds the engine (`episode/build.rs`, step by step): the checks of the configuration,
    /// the model, its arena for the team size, the world, the strategy, the team at random
    /// places, the TAMs, the communication structure and the medium, the recorders, and the
    /// model's look at the placed team.
    fn new(cfg: EpisodeConfig) -> Result<Engine<M>, CoreError> {
        let sc = &cfg.scenario;
        let src = build::source_of(sc);
        let steps = build::checked_steps(&cfg, src)?;
        let schedule = Schedule::from_name(&cfg.challenge, sc, steps)?;
        let mut model = build::model::<M>(&cfg, src, steps)?;
        let arena = M::arena(sc, cfg.robots)?;
        let mut world = build::world(sc, &arena);
        let strategy = cfg.strategy.build(&sc.decision);
        let per_look_give_up = build::per_look_give_up(sc, strategy.as_ref());
        let robots = build::place_team(&cfg, src, &model, &arena, &mut world, strategy.as_ref())?;
        let mut tams = Tams::new(&arena);
        tams.finite_sources = model.finite_sources();
        let (topology, nominal_degree) = build::topology(&cfg, src, &model)?;
        let medium = build::medium(&cfg, src, &model)?;
        let recorders = build::recorders(&cfg)?;
        let cos_half_fov = libm::cos((sc.robot.field_of_view_deg / 2.0).to_radians()) as f32;
        model.placed(&Placed {
            scenario: sc,
            arena: &arena,
            robots: &robots,
            seed: cfg.seed,
            nominal_degree,
        });
        Ok(Engine {
            model,
            steps,
            arena,
            world,
            tams,
            robots,
            strategy,
            last_delay: schedule.delay_at(0),
            schedule,
            counters: Counters::default(),
            events: Vec::new(),
            t: 0,
            cos_half_fov,
            per_look_give_up,
            topology,
            medium,
            inbox: Vec::new(),
            outbox: Outbox::new(),
            degree_sum: 0.0,
            recorders,
            cfg,
        })
    }

    /// Advances one step, showing it to `extra` observers as well as the built-in ones.
    fn step_with(&mut self, extra: &mut [&mut dyn Observer]) {
        let controls = self
            .model
            .controls(&self.schedule, self.t, self.per_look_give_up);
        self.hear(extra);
        self.events.clear();
        self.control(controls);
        self.speak(extra);
        self.world.step();
        self.degree_sum += 2.0 * self.topology.links_held() as f64 / self.robots.len() as f64;
        self.model.after_physics(self.t, &self.robots);
        self.t += 1;
        self.model.after_step(AfterStep {
            t: self.t,
            robots: &self.robots,
            tams: &mut self.tams,
            arena: &self.arena,
            medium: &mut self.medium,
            topology: self.topology.as_ref(),
        });
        self.show_step(controls.cache_delay, extra);
    }

    /// Every robot's control step in id order: its percepts (the world and the TAMs as the
    /// robots before it left them), the model's controller, and the engine applying the
    /// action it returned.
    fn control(&mut self, controls: Controls) {
        let d = &self.cfg.scenario.delays;
        let delays = TamDelays {
            source: d.source,
            nest: d.nest,
            cache: controls.cache_delay,
        };
        let mut cx = StepCx {
            arena: &self.arena,
            strategy: self.strategy.as_ref(),
            scenario: &self.cfg.scenario,
            counters: &mut self.counters,
            events: &mut self.events,
            t: self.t,
            oracle_cache_delay: controls.cache_delay,
            cos_half_fov: self.cos_half_fov,
            per_look_give_up: controls.per_look_give_up,
            cycle: controls.cycle,
        };
        for r in self.robots.iter_mut() {
            let percepts =
                Percepts::new(&self.world, &self.arena, &self.tams, r.id, self.t, delays);
            let action = self
                .model
                .step_robot(&mut cx, &percepts, r, &mut self.medium);
            Actuators {
                world: &mut self.world,
                tams: &mut self.tams,
                arena: &self.arena,
                t: self.t,
                delays,
            }
            .apply(r.id, &action);
        }
    }

    /// The step just simulated (with `cache_delay` in force) shown to the built-in and
    /// `extra` observers.
    fn show_step(&mut self, cache_delay: u64, extra: &mut [&mut dyn Observer]) {
        self.last_delay = cache_delay;
        let mut rec = std::mem::take(&mut self.recorders);
        {
            let view = self.view(cache_delay);
            rec.each(|o| o.on_step(&view));
            for o in extra.iter_mut() {
                o.on_step(&view);
            }
        }
        self.recorders = rec;
    }

    /// The episode as observers see it now.
    fn view(&self, cache_delay: u64) -> StepView<'_> {
        StepView {
            t: self.t,
            cache_delay,
            robots: &self.robots,
            world: &self.world,
            arena: &self.arena,
            tams: &self.tams,
            topology: self.topology.as_ref(),
            counters: &self.counters,
            model: &self.model,
        }
    }

    /// Delivers the messages due now; the model's work before the controls; every robot reads
    /// its inbox (MODEL.md §2.8): each heard "updating" is a learning event (Eq. 14 on that
    /// task code, as if it were its own), any other message is the model's.
    fn hear(&mut self, extra: &mut [&mut dyn Observer]) {
        self.medium.deliver(self.t, self.topology.as_mut());
        self.model.before_controls(self.t, &mut self.medium);
        let alpha = self.cfg.scenario.decision.alpha;
        for i in 0..self.robots.len() {
            let id = RobotId::from_index(i);
            self.medium.drain_inbox(node(id), &mut self.inbox);
            for k in 0..self.inbox.len() {
                let Payload::Updating {
                    task,
                    t_m,
                    completed,
                } = self.inbox[k].payload
                else {
                    let m = self.inbox[k];
                    self.model.robot_hears(
                        &self.robots[i],
                        &m,
                        self.t,
                        &mut self.medium,
                        self.topology.as_ref(),
                    );
                    continue;
                };
                let Some(task) = Task::from_index(task) else {
                    continue;
                };
                let from = robot_at(self.inbox[k].from);
                let r = &mut self.robots[i];
                r.est.learn(task, t_m, alpha);
                if completed {
                    r.measured.learn(task, t_m, alpha);
                }
                r.learned |= 1 << task.index();
                self.counters.learning_events += 1;
                self.counters.heard_learning_events += 1;
                let began = self
                    .t
                    .saturating_sub(u64::from(self.cfg.scenario.comms.latency) + t_m as u64);
                let learned = Learned {
                    task,
                    t_m,
                    emitter: from,
                    began,
                    completed,
                };
                self.after_learning(id, learned, extra);
            }
        }
    }

    /// Shows this step's activity ends to the observers; where the model shares them,
    /// broadcasts them to the emitters' neighbours, after the emitter's own learning event has
    /// reached the topology (Gama).
    fn speak(&mut self, extra: &mut [&mut dyn Observer]) {
        let shares = self.model.shares_activity_ends();
        for k in 0..self.events.len() {
            let ev = self.events[k];
            self.recorders.each(|o| o.on_activity_end(&ev));
            for o in extra.iter_mut() {
                o.on_activity_end(&ev);
            }
            if !shares {
                continue;
            }
            let began = ev.step.saturating_sub(ev.t_m as u64);
            let completed = ev.kind == EndKind::Completed;
            let learned = Learned {
                task: ev.task,
                t_m: ev.t_m,
                emitter: ev.robot,
                began,
                completed,
            };
            self.after_learning(ev.robot, learned, extra);
            let payload = Payload::Updating {
                task: ev.task.index() as u8,
                t_m: ev.t_m,
                completed,
            };
            self.medium
                .broadcast(self.t, node(ev.robot), self.topology.as_ref(), payload);
        }
    }

    /// After any learning event of robot `robot` (`learned`: what it applied): the topology's
    /// hook (Gama's filter and link policy) and the observers that trace the robot.
    fn after_learning(
        &mut self,
        robot: RobotId,
        learned: Learned,
        extra: &mut [&mut dyn Observer],
    ) {
        let Learned {
            task,
            t_m,
            emitter,
            began,
            completed,
        } = learned;
        let g = &self.cfg.scenario.gama;
        let r = &self.robots[robot.index()];
        let (pnp, fed) = match g.pnp_from {
            PnpSource::Estimates => (r.est.pnp(), true),
            PnpSource::Completed => (r.measured.pnp(), completed),
        };
        let feed = fed && (g.feed == FilterFeed::All || emitter == robot);
        let event = LearningEvent {
            robot: node(robot),
            pnp,
            feed,
            step: self.t,
        };
        let note = self.topology.on_learning_event(&event, &mut self.outbox);
        self.medium.send_all(self.t, &mut self.outbox);
        if note.detection.is_some() {
            self.counters.detections += 1;
        }
        if self.recorders.traces(robot) || extra.iter().any(|o| o.traces(robot)) {
            let row = RobotTraceRow {
                step: self.t,
                robot,
                pnp,
                gamma: note.gamma,
                detection: note.detection,
                aimed_degree: self.topology.aimed_degree(node(robot)),
                degree: self.topology.degree(node(robot)),
                task,
                t_m,
                emitter,
                began,
                completed,
                estimates: self.robots[robot.index()].est.t,
            };
            if let Some(t) = self.recorders.robot_trace.as_mut()
                && t.traces(robot)
            {
                t.on_learning_event(&row);
            }
            for o in extra.iter_mut().filter(|o| o.traces(robot)) {
                o.on_learning_event(&row);
            }
        }
    }

    /// Summarises the episode as it stands (the built-in observers see its end).
    fn finish(mut self, wall_s: f64) -> EpisodeResult {
        let mut rec = std::mem::take(&mut self.recorders);
        {
            let view = self.view(self.last_delay);
            rec.each(|o| o.on_finish(&view));
        }
        let change_steps = self.schedule.change_steps();
        let shares = self.model.shares();
        let summary = Summary::from_counters(
            &self.counters,
            &RunTotals {
                scenario: &self.cfg.scenario.name,
                strategy: self.cfg.strategy.name(),
                challenge: &self.cfg.challenge,
                topology: self.topology.name(),
                seed: self.cfg.seed,
                robots: self.cfg.robots,
                steps: self.t,
                messages: (self.medium.counters().sent, self.medium.counters().received),
                degree_sum: self.degree_sum,
                spread: shares.spread,
                partitioning_sum: shares.partitioning_sum,
                partitioning_series: shares.partitioning_series,
                change_steps: &change_steps,
                contacts: self.world.contacts_started(),
                substeps: self.world.substeps(),
                wall_s,
            },
        );
        let trace_digest = rec.digest.as_ref().map(|d| d.value);
        let mean_estimates = crate::measures::team_mean_estimates(&self.robots);
        let (timeseries, learning) = rec
            .timeseries
            .map(|t| (t.rows, t.learning))
            .unwrap_or_default();
        let mut result = EpisodeResult {
            summary,
            timeseries,
            learning,
            trace_digest,
            counters: self.counters,
            mean_estimates,
            robot_trace: rec.robot_trace.map(|t| t.rows).unwrap_or_default(),
            frames: rec.frames.map(|f| f.frames).unwrap_or_default(),
            degree_series: rec.degrees.map(|d| d.samples).unwrap_or_default(),
            model: None,
        };
        self.model.complete(&mut result, &self.arena, &self.robots);
        result
    }
}
