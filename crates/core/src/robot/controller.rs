//! The robot controller: the hierarchical state machine of MODEL.md §2.2 (activities PS, DC, PC,
//! DN, S, H over the sub-states search, approach, queue, enter/wait/leave, path), with the
//! decisions P?, G? and the abandon transitions of §2.4-2.6.
//!
//! The contract is ARGoS's control step: [`Controller::step`] reads the robot's [`Percepts`]
//! (queried on demand: a look only on look steps) and its own state, and returns an
//! [`Action`], which the engine applies (`robot/actuate.rs`) before the next robot senses. The
//! controller names neither the physics world nor the TAMs' state it may not change
//! (`tests/controller_imports.rs`). Where it needs to know whether an action would succeed
//! (unparking at a busy spot, entering a TAM), it asks its percepts the very test the action
//! makes, and asks for the action only when the answer was yes (`robot/percepts.rs`).
//!
//! A robot's inbox is not an argument: the engine reads every robot's inbox before the first
//! control step of a step (social learning, MODEL.md §2.8), as it always has, so that the
//! messages, their learning events and the topology's answers keep their order.
//!
//! Every activity end (completed, given up or abandoned) passes through [`StepCx::end_activity`]:
//! the single place where own learning happens and where the communication layer picks up the
//! event to broadcast it.

use forage_decision::{CacheSide, GiveUpCtx, LearnGiveUps, PartitionCtx, Strategy, Task};
use rand::Rng;

use super::action::{Action, Body, TamAct};
use super::navigation::{angle_of, levy_run_steps, uniform_angle};
use super::percepts::Percepts;
use super::sensing::is_wrong_clue;
use super::{Mode, Robot, RobotId, wanted_kind};
use crate::arena::{Arena, ElementKind, EntranceWall, Region};
use crate::geom::Vec2;
use crate::measures::Counters;
use crate::scenario::{BodyMode, Scenario};

/// The controller contract: one control step of a robot from its percepts and its own state
/// (`robot`), returning what it asks of its actuators.
pub trait Controller {
    /// One control step of `robot`.
    fn step(&mut self, robot: &mut Robot, percepts: &Percepts<'_>) -> Action;
}

/// How an activity ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndKind {
    /// It was completed.
    Completed,
    /// A cache activity given up (G?).
    GaveUp,
    /// Abandoned after a failed search.
    Abandoned,
}

/// One activity end: what a robot learns from and broadcasts ("Robot-Robot updating").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivityEnd {
    /// The robot.
    pub robot: RobotId,
    /// The activity's task code.
    pub task: Task,
    /// Steps it took (t_M).
    pub t_m: f64,
    /// The step it ended.
    pub step: u64,
    /// How it ended.
    pub kind: EndKind,
}

/// The team's controller in one step: what a robot's step reads besides its percepts and its
/// own state (the arena's map, the strategy, the parameters, the clock), and where it reports
/// (the counters, the activity ends). It holds neither the world nor the TAMs.
pub struct StepCx<'a> {
    /// The arena (the map every robot knows).
    pub arena: &'a Arena,
    /// The decision strategy.
    pub strategy: &'a dyn Strategy,
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Event counters.
    pub counters: &'a mut Counters,
    /// Activity ends of this step (drained by the episode: social learning hooks here).
    pub events: &'a mut Vec<ActivityEnd>,
    /// The current step.
    pub t: u64,
    /// The cache delay in force, for the oracle strategy alone: it is passed to P? as
    /// [`PartitionCtx::oracle_cache_delay`], which only `oracle` reads. Nothing else of the
    /// controller reads it (the TAMs apply the delay; the percepts tell when a phase ends).
    pub oracle_cache_delay: u64,
    /// Cosine of half the field of view.
    pub cos_half_fov: f32,
    /// G? is drawn at each look without a cache (MODEL.md §2.5): `decision.give_up.draw =
    /// "per-look"` and a strategy with an Eq. 18-19 P_g; otherwise the per-activity draw.
    pub per_look_give_up: bool,
    /// The foraging cycle: with caches and the path (task partitioning), or straight from a
    /// source to a nest of the same room (task allocation).
    pub cycle: Cycle,
}

/// What follows a pick and a drop (the upper level of the state machine).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cycle {
    /// Task partitioning (MODEL.md §2.2): after a pick P? chooses DC or S, after a nest drop
    /// PC or H.
    Partitioned,
    /// Task allocation (MODEL.md §3): pick (PS), then drop in a nest of the room (DN), again.
    Direct,
}

impl StepCx<'_> {
    /// Ends robot `r`'s current activity with measured time `t_m`: own learning (Eq. 14) and
    /// the event for the communication layer.
    /// Under `decision.learn_give_ups = "ignored"` a give-up or abandon is counted but teaches
    /// nothing and is not broadcast (MODEL.md §2.3).
    pub fn end_activity(&mut self, r: &mut Robot, kind: EndKind) {
        let t_m = (self.t - r.task_start) as f64;
        let teaches = kind == EndKind::Completed
            || self.scenario.decision.learn_give_ups == LearnGiveUps::AsMeasured;
        if teaches {
            r.est.learn(r.task, t_m, self.scenario.decision.alpha);
            r.learned |= 1 << r.task.index();
            self.counters.learning_events += 1;
        }
        if kind == EndKind::Completed {
            r.measured.learn(r.task, t_m, self.scenario.decision.alpha);
        }
        self.counters.activity_ends += 1;
        if r.task.is_cache() {
            self.counters.cache_activities += 1;
            self.counters.cache_activity_steps += t_m as u64;
            if kind != EndKind::Completed {
                self.counters.give_ups += 1;
                self.counters.give_up_times.push(t_m as u32);
            }
        }
        if teaches {
            self.events.push(ActivityEnd {
                robot: r.id,
                task: r.task,
                t_m,
                step: self.t,
                kind,
            });
        }
    }

    /// Starts activity `task` now.
    pub fn start_activity(&mut self, r: &mut Robot, task: Task) {
        r.task = task;
        r.task_start = self.t;
        r.search_start = self.t;
        r.path_done = false;
        if task.is_cache() {
            r.give_up_u = r.rng.random::<f64>();
        }
    }

    fn partition(&self, r: &mut Robot, est: &forage_decision::Estimates) -> bool {
        let p = self.strategy.partition_probability(&PartitionCtx {
            est,
            oracle_cache_delay: self.oracle_cache_delay as f64,
        });
        r.rng.random::<f64>() < p
    }

    fn give_up_ctx<'r>(&self, r: &'r Robot) -> GiveUpCtx<'r> {
        let side = match r.task {
            Task::DC => CacheSide::Dropping,
            _ => CacheSide::Picking,
        };
        GiveUpCtx {
            est: &r.est,
            side,
            t_m: (self.t - r.task_start) as f64,
        }
    }

    fn give_up_cdf(&self, r: &Robot) -> f64 {
        self.strategy.give_up_cdf(&self.give_up_ctx(r))
    }

    /// P_g(t_M) unrescaled when G? is drawn per look; `None` when the per-activity draw of the
    /// CDF applies.
    fn per_look_probability(&self, r: &Robot) -> Option<f64> {
        if self.per_look_give_up {
            self.strategy.give_up_probability(&self.give_up_ctx(r))
        } else {
            None
        }
    }

    /// G? after a look, under the per-look reading (MODEL.md §2.5): a robot in a cache
    /// activity with no free receiver or ready deliverer in view (Explore or Queue mode, not
    /// approaching one) draws a fresh u from its give-up stream and gives up when u < P_g.
    pub(crate) fn give_up_after_look(&mut self, r: &mut Robot) {
        if !r.task.is_cache() || !matches!(r.mode, Mode::Explore | Mode::Queue { .. }) {
            return;
        }
        if let Some(p) = self.per_look_probability(r)
            && r.give_up_rng.random::<f64>() < p
        {
            self.give_up(r, EndKind::GaveUp);
        }
    }

    fn new_run(&self, r: &mut Robot) {
        let p = &self.scenario.robot;
        r.run_left = levy_run_steps(
            &mut r.rng,
            p.levy_exponent,
            p.levy_min_run,
            p.levy_max_run,
            p.speed,
        );
    }

    /// The decision after picking (carrying, source region): DC or S.
    fn after_pick(&mut self, r: &mut Robot) {
        if self.cycle == Cycle::Direct {
            self.start_activity(r, Task::DN);
            return;
        }
        let est = r.est;
        let next = if self.partition(r, &est) {
            Task::DC
        } else {
            Task::S
        };
        self.start_activity(r, next);
    }

    /// The decision after dropping in a nest (empty, nest region): PC or H.
    fn after_nest(&mut self, r: &mut Robot) {
        if self.cycle == Cycle::Direct {
            self.start_activity(r, Task::PS);
            return;
        }
        let est = r.est;
        let next = if self.partition(r, &est) {
            Task::PC
        } else {
            Task::H
        };
        self.start_activity(r, next);
    }

    /// Leaves the cache activity for the path (G? said give up, or an abandon).
    fn give_up(&mut self, r: &mut Robot, kind: EndKind) {
        self.end_activity(r, kind);
        let next = if r.task == Task::DC { Task::S } else { Task::H };
        self.start_activity(r, next);
        r.mode = Mode::Explore;
        r.heading += std::f32::consts::PI + uniform_angle(&mut r.rng, 0.5);
        self.new_run(r);
    }

    /// A search failed (search timeout): the abandon transitions of MODEL.md §2.6.
    fn failed_search(&mut self, r: &mut Robot) {
        if !self.strategy.abandons(r.task) {
            return;
        }
        let t_m = (self.t - r.task_start) as f64;
        match r.task {
            Task::S | Task::H if !r.path_done => {
                let est = r.est.with_override(r.task, t_m);
                if self.partition(r, &est) {
                    self.counters.abandons += 1;
                    self.end_activity(r, EndKind::Abandoned);
                    let next = if r.task == Task::S {
                        Task::DC
                    } else {
                        Task::PC
                    };
                    self.start_activity(r, next);
                    r.mode = Mode::Explore;
                }
            }
            Task::DC | Task::PC => {
                let gives_up = match self.per_look_probability(r) {
                    Some(p) => r.give_up_rng.random::<f64>() < p,
                    None => {
                        let u = r.rng.random::<f64>();
                        self.give_up_cdf(r) >= u
                    }
                };
                if gives_up {
                    self.counters.abandons += 1;
                    self.give_up(r, EndKind::Abandoned);
                }
            }
            _ => {}
        }
    }

    /// The robot has left TAM element `e`: the activity step that visit completes.
    fn finish_visit(&mut self, r: &mut Robot, kind: ElementKind) {
        match kind {
            ElementKind::Source => {
                r.carrying = true;
                self.counters.picked += 1;
                self.end_activity(r, EndKind::Completed);
                self.after_pick(r);
            }
            ElementKind::CacheReceiver => {
                r.carrying = false;
                self.end_activity(r, EndKind::Completed);
                self.start_activity(r, Task::PS);
            }
            ElementKind::CacheDeliverer => {
                r.carrying = true;
                self.counters.cache_transfers += 1;
                self.end_activity(r, EndKind::Completed);
                self.start_activity(r, Task::DN);
            }
            ElementKind::Nest => {
                r.carrying = false;
                self.counters.delivered += 1;
                self.end_activity(r, EndKind::Completed);
                self.after_nest(r);
            }
            ElementKind::Landmark | ElementKind::DoorSwitch => {}
        }
    }

    /// The robot's centre reached element `e`'s spot: enter it, or queue if it is taken.
    fn arrive(&mut self, r: &mut Robot, e: usize, percepts: &Percepts<'_>, act: &mut Action) {
        let el = self.arena.elements[e];
        if el.kind == ElementKind::Landmark {
            if percepts.landmark_occupant(e).is_none() {
                act.tam = Some(TamAct::TakeLandmark(e));
                act.velocity = Some(Vec2::ZERO);
                r.mode = Mode::AtLandmark {
                    element: e,
                    until: self.t + self.scenario.path.landmark_dwell,
                };
            } else {
                r.mode = Mode::Queue {
                    element: e,
                    since: self.t,
                };
            }
            return;
        }
        match percepts.tam_admits(e) {
            Some(until) => {
                act.tam = Some(TamAct::Enter(e));
                if self.scenario.physics.tam_robots == BodyMode::Parked {
                    act.body = Some(Body::Park);
                } else {
                    act.velocity = Some(Vec2::ZERO);
                }
                r.mode = Mode::InTam { element: e, until };
            }
            None => {
                r.mode = Mode::Queue {
                    element: e,
                    since: self.t,
                }
            }
        }
    }

    /// Inside a TAM: once its phase is over, out at the entrance spot as soon as it is free.
    fn in_tam(
        &mut self,
        r: &mut Robot,
        element: usize,
        until: u64,
        percepts: &Percepts<'_>,
    ) -> Action {
        let mut act = Action::default();
        self.counters.steps_in_tam += 1;
        if self.t < until {
            return act;
        }
        let el = self.arena.elements[element];
        if percepts.is_parked() {
            if !percepts.can_unpark(el.spot) {
                return act;
            }
            act.body = Some(Body::Unpark(el.spot));
        }
        act.tam = Some(TamAct::Leave(element));
        r.heading = angle_of(el.outward) + uniform_angle(&mut r.rng, 0.6);
        r.mode = Mode::Explore;
        self.new_run(r);
        self.finish_visit(r, el.kind);
        act
    }

    /// At a path landmark: once the dwell is over, onto the path (parked, or riding the
    /// physical lane when its start is clear).
    fn at_landmark(
        &mut self,
        r: &mut Robot,
        element: usize,
        until: u64,
        percepts: &Percepts<'_>,
    ) -> Action {
        let mut act = Action::default();
        self.counters.steps_on_path += 1;
        if self.t < until {
            return act;
        }
        let Some((j, region)) = self.arena.entrance_of_landmark(element) else {
            return act;
        };
        if self.scenario.physics.path_robots == BodyMode::Bodies {
            // The fidelity reference: the robot rides a physical lane (one per direction) and
            // may enter it only when its start is clear.
            let wall = self.arena.entrances[j].wall;
            let start = lane_point(self.arena, wall, region, 0.0);
            if !percepts.is_free(start) {
                return act;
            }
            act.body = Some(Body::Teleport(start));
            let v = (self.scenario.robot.speed * self.scenario.path.speed_factor) as f32;
            act.velocity = Some(Vec2::new(v, 0.0));
        } else {
            act.body = Some(Body::Park);
        }
        act.tam = Some(TamAct::FreeLandmark(element));
        r.mode = Mode::OnPath {
            entrance: j,
            to: region.other(),
            until: self.t + self.arena.path_steps,
        };
        act
    }

    /// On the path: at its end, out at the exit spot as soon as it is free.
    fn on_path(
        &mut self,
        r: &mut Robot,
        (entrance, to, until): (usize, Region, u64),
        percepts: &Percepts<'_>,
    ) -> Action {
        let mut act = Action::default();
        self.counters.steps_on_path += 1;
        if self.t < until {
            return act;
        }
        let spot = self.arena.entrances[entrance].exit_spot[to.side()];
        let out = if percepts.is_parked() {
            let out = percepts.can_unpark(spot);
            if out {
                act.body = Some(Body::Unpark(spot));
            }
            out
        } else {
            act.velocity = Some(Vec2::ZERO);
            let free = percepts.is_free(spot);
            if free {
                act.body = Some(Body::Teleport(spot));
            }
            free
        };
        if out {
            r.region = to;
            r.path_done = true;
            r.search_start = self.t;
            self.counters.path_trips += 1;
            // Into the region from the wall the exit is on.
            let inward = match self.arena.entrances[entrance].wall {
                EntranceWall::Bottom => std::f32::consts::FRAC_PI_2,
                EntranceWall::Top => -std::f32::consts::FRAC_PI_2,
            };
            r.heading = inward + uniform_angle(&mut r.rng, 0.5);
            r.mode = Mode::Explore;
            self.new_run(r);
        }
        act
    }

    /// One control step of robot `r` (the [`Controller`] contract's, callable without the
    /// trait in scope).
    pub fn step(&mut self, r: &mut Robot, percepts: &Percepts<'_>) -> Action {
        match r.mode {
            Mode::InTam { element, until } => return self.in_tam(r, element, until, percepts),
            Mode::AtLandmark { element, until } => {
                return self.at_landmark(r, element, until, percepts);
            }
            Mode::OnPath {
                entrance,
                to,
                until,
            } => return self.on_path(r, (entrance, to, until), percepts),
            Mode::Explore | Mode::Approach { .. } | Mode::Queue { .. } => {}
        }

        // G? by the per-activity draw: a robot in a cache activity that has not got a cache
        // yet (the threshold reading, and strategies without an Eq. 18-19 P_g).
        if r.task.is_cache() && !self.per_look_give_up && self.give_up_cdf(r) >= r.give_up_u {
            self.give_up(r, EndKind::GaveUp);
        }
        // Search timeout: a failed search.
        if self.t - r.search_start >= self.scenario.robot.search_timeout {
            r.search_start = self.t;
            self.failed_search(r);
        }
        let p = &self.scenario.robot;
        let pos = percepts.position();
        if (self.t + u64::from(r.id)).is_multiple_of(u64::from(p.look_interval)) {
            self.look_and_choose(r, pos, percepts);
            self.give_up_after_look(r);
            if p.look_pause > 0 && matches!(r.mode, Mode::Explore) {
                r.pause_left = p.look_pause;
            }
        }
        match r.mode {
            Mode::Queue { element, .. }
                if self.arena.elements[element].kind == ElementKind::Landmark =>
            {
                self.counters.steps_queueing_landmark += 1;
            }
            Mode::Queue { .. } => self.counters.steps_queueing_tam += 1,
            _ => self.counters.steps_searching += 1,
        }
        let mut act = Action::default();
        if r.pause_left > 0 {
            r.pause_left -= 1;
            act.velocity = Some(Vec2::ZERO);
            return act;
        }
        self.move_robot(r, pos, percepts, &mut act);
        act
    }

    fn look_and_choose(&mut self, r: &mut Robot, pos: Vec2, percepts: &Percepts<'_>) {
        let p = &self.scenario.robot;
        let want = wanted_kind(r.task, r.path_done);
        let target = match r.mode {
            Mode::Approach { element, .. } | Mode::Queue { element, .. } => Some(element),
            _ => None,
        };
        let s = percepts.look(
            pos,
            r.forward(),
            r.region.index(),
            want,
            is_wrong_clue,
            target,
            p.vision_range as f32,
            self.cos_half_fov,
        );
        self.counters.blocked_sightings += u64::from(s.blocked_by_robot);
        let queue_range = p.queue_range as f32;
        match r.mode {
            Mode::Explore => {
                if let Some((e, _)) = s.available {
                    r.mode = Mode::Approach {
                        element: e,
                        last_seen: self.t,
                    };
                } else if let Some((e, _)) = s.busy.filter(|&(_, d)| d <= queue_range) {
                    r.mode = Mode::Queue {
                        element: e,
                        since: self.t,
                    };
                } else if s.wrong_clue && self.t >= r.wrong_clue_until {
                    self.turn_from_wrong_clue(r);
                }
            }
            Mode::Approach { element, last_seen } => match s.target {
                Some(true) => {
                    r.mode = Mode::Approach {
                        element,
                        last_seen: self.t,
                    }
                }
                Some(false) => {
                    let d = (self.arena.elements[element].spot - pos).length();
                    if let Some((e, _)) = s.available {
                        r.mode = Mode::Approach {
                            element: e,
                            last_seen: self.t,
                        };
                    } else if d <= queue_range {
                        r.mode = Mode::Queue {
                            element,
                            since: self.t,
                        };
                    } else {
                        r.mode = Mode::Explore;
                    }
                }
                None => {
                    if let Some((e, _)) = s.available {
                        r.mode = Mode::Approach {
                            element: e,
                            last_seen: self.t,
                        };
                    } else if self.t - last_seen > p.approach_memory {
                        r.mode = Mode::Explore;
                        self.new_run(r);
                    }
                }
            },
            Mode::Queue { element, since } => {
                if s.target == Some(true) {
                    r.mode = Mode::Approach {
                        element,
                        last_seen: self.t,
                    };
                } else if let Some((e, _)) = s.available {
                    r.mode = Mode::Approach {
                        element: e,
                        last_seen: self.t,
                    };
                } else if self.t - since > p.queue_patience {
                    r.mode = Mode::Explore;
                    r.heading += std::f32::consts::PI + uniform_angle(&mut r.rng, 0.6);
                    self.new_run(r);
                }
            }
            _ => {}
        }
    }

    /// One step of the Lévy walk (MODEL.md §1.2): turn away from a touched obstacle, a new
    /// run when this one is over; returns the cruise velocity along the heading.
    pub(crate) fn explore(&mut self, r: &mut Robot, percepts: &Percepts<'_>) -> Vec2 {
        let p = &self.scenario.robot;
        if (self.t + u64::from(r.id)).is_multiple_of(u64::from(p.touch_interval))
            && let Some(direction) = percepts.nearest_obstacle(p.proximity_range as f32)
            && direction.dot(r.forward()) > 0.2
        {
            r.heading = angle_of(-direction) + uniform_angle(&mut r.rng, 1.2);
            self.new_run(r);
        }
        if r.run_left == 0 {
            r.heading += uniform_angle(&mut r.rng, std::f32::consts::PI);
            self.new_run(r);
        }
        r.run_left = r.run_left.saturating_sub(1);
        r.forward() * p.speed as f32
    }

    /// Steers robot `r` at `pos` toward `spot`, faster when far and slower when near; once its
    /// centre is within the reach tolerance it has arrived (and stops).
    pub(crate) fn steer_to(&self, r: &mut Robot, pos: Vec2, spot: Vec2) -> Steer {
        let p = &self.scenario.robot;
        let dv = spot - pos;
        let dist = dv.length();
        if dist <= p.reach_tolerance as f32 {
            return Steer {
                velocity: Vec2::ZERO,
                arrived: true,
            };
        }
        r.heading = angle_of(dv);
        let slow = (p.slow_radius as f32).max(1e-6);
        let sp = (p.speed as f32 * (dist / slow).clamp(0.35, 1.0)).min(dist);
        Steer {
            velocity: dv / dist * sp,
            arrived: false,
        }
    }

    /// The wrong-clue rule (MODEL.md §1.2): robot `r` turns about (180 degrees, ±0.6 rad),
    /// ignores wrong clues for the next 50 steps (one turn per clue) and starts a new run.
    pub(crate) fn turn_from_wrong_clue(&self, r: &mut Robot) {
        r.heading += std::f32::consts::PI + uniform_angle(&mut r.rng, 0.6);
        r.wrong_clue_until = self.t + 50;
        self.new_run(r);
    }

    /// A new Lévy run for robot `r` (after a turn it made itself).
    pub(crate) fn start_run(&self, r: &mut Robot) {
        self.new_run(r);
    }

    fn move_robot(&mut self, r: &mut Robot, pos: Vec2, percepts: &Percepts<'_>, act: &mut Action) {
        let p = &self.scenario.robot;
        let speed = p.speed as f32;
        match r.mode {
            Mode::Explore => act.velocity = Some(self.explore(r, percepts)),
            Mode::Approach { element, .. } => {
                let spot = self.arena.elements[element].spot;
                let s = self.steer_to(r, pos, spot);
                act.velocity = Some(s.velocity);
                if s.arrived {
                    self.arrive(r, element, percepts, act);
                }
            }
            Mode::Queue { element, .. } => {
                let el = self.arena.elements[element];
                let away = pos - el.spot;
                let dist = away.length();
                r.heading = angle_of(-away);
                act.velocity = Some(if dist < p.queue_offset as f32 + p.radius as f32 {
                    let out = if dist > 1e-4 { away / dist } else { el.outward };
                    out * (speed * 0.5)
                } else {
                    Vec2::ZERO
                });
            }
            _ => {}
        }
    }
}

impl Controller for StepCx<'_> {
    fn step(&mut self, robot: &mut Robot, percepts: &Percepts<'_>) -> Action {
        StepCx::step(self, robot, percepts)
    }
}

/// Where steering toward a spot got: the velocity to command, and whether it has arrived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steer {
    /// The velocity (zero once arrived).
    pub velocity: Vec2,
    /// Whether its centre is within the reach tolerance of the spot.
    pub arrived: bool,
}

/// A point of the physical path lanes (used when `physics.path_robots = "bodies"`): one straight
/// lane per direction, below the arena for the entrances on the bottom wall and above it for
/// those on the top wall, `x` metres from its start.
fn lane_point(arena: &Arena, wall: EntranceWall, from: Region, x: f32) -> Vec2 {
    let off = if from.is_source() { 0.5 } else { 0.8 };
    let y = match wall {
        EntranceWall::Bottom => -off,
        EntranceWall::Top => arena.bounds[from.index()].3 + off,
    };
    Vec2::new(x, y)
}

/// The region a robot starts in and its first activity (MODEL.md §2.2).
pub fn first_task(region: Region, strategy: &dyn Strategy) -> Task {
    if region.is_source() {
        Task::PS
    } else {
        strategy.first_nest_task()
    }
}
