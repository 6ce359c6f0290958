//! The robot controller: the hierarchical state machine of MODEL.md §2.2 (activities PS, DC, PC,
//! DN, S, H over the sub-states search, approach, queue, enter/wait/leave, path), with the
//! decisions P?, G? and the abandon transitions of §2.4-2.6.
//!
//! Every activity end (completed, given up or abandoned) passes through [`StepCx::end_activity`]:
//! the single place where own learning happens and where the communication layer picks up the
//! event to broadcast it.

use forage_decision::{CacheSide, GiveUpCtx, PartitionCtx, Strategy, Task};
use forage_physics::{RobotId, Vec2, World};
use rand::Rng;

use super::navigation::{angle_of, levy_run_steps, uniform_angle};
use super::sensing::{is_wrong_clue, look};
use super::{Mode, Robot, wanted_kind};
use crate::arena::{Arena, ElementKind, EntranceWall, Region};
use crate::measures::Counters;
use crate::scenario::{BodyMode, Scenario};
use crate::tam::{TamDelays, Tams};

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
    pub robot: u32,
    /// The activity's task code.
    pub task: Task,
    /// Steps it took (t_M).
    pub t_m: f64,
    /// The step it ended.
    pub step: u64,
    /// How it ended.
    pub kind: EndKind,
}

/// Everything a robot's step may touch besides its own state.
pub struct StepCx<'a> {
    /// The physics world.
    pub world: &'a mut World,
    /// The arena.
    pub arena: &'a Arena,
    /// The TAMs.
    pub tams: &'a mut Tams,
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
    /// The cache delay in force.
    pub cache_delay: u64,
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
    pub fn end_activity(&mut self, r: &mut Robot, kind: EndKind) {
        let t_m = (self.t - r.task_start) as f64;
        r.est.learn(r.task, t_m, self.scenario.decision.alpha);
        if kind == EndKind::Completed {
            r.measured.learn(r.task, t_m, self.scenario.decision.alpha);
        }
        r.learned |= 1 << r.task.index();
        self.counters.learning_events += 1;
        self.counters.activity_ends += 1;
        if r.task.is_cache() {
            self.counters.cache_activities += 1;
            self.counters.cache_activity_steps += t_m as u64;
            if kind != EndKind::Completed {
                self.counters.give_ups += 1;
                self.counters.give_up_times.push(t_m as u32);
            }
        }
        self.events.push(ActivityEnd {
            robot: r.id,
            task: r.task,
            t_m,
            step: self.t,
            kind,
        });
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
            true_cache_delay: self.cache_delay as f64,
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
    fn arrive(&mut self, r: &mut Robot, e: usize) {
        let el = self.arena.elements[e];
        let id = RobotId(r.id);
        if el.kind == ElementKind::Landmark {
            if self.tams.landmark_occupant[e].is_none() {
                self.tams.landmark_occupant[e] = Some(r.id);
                self.world.set_velocity(id, Vec2::ZERO);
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
        let d = &self.scenario.delays;
        let delays = TamDelays {
            source: d.source,
            nest: d.nest,
            cache: self.cache_delay,
        };
        match self.tams.enter(self.arena, e, r.id, self.t, delays) {
            Some(until) => {
                if self.scenario.physics.tam_robots == BodyMode::Parked {
                    self.world.park(id);
                } else {
                    self.world.set_velocity(id, Vec2::ZERO);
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

    /// One control step of robot `r`.
    pub fn step(&mut self, r: &mut Robot) {
        let id = RobotId(r.id);
        match r.mode {
            Mode::InTam { element, until } => {
                self.counters.steps_in_tam += 1;
                if self.t >= until {
                    let el = self.arena.elements[element];
                    let out = if self.world.is_parked(id) {
                        self.world.unpark(id, el.spot)
                    } else {
                        true
                    };
                    if out {
                        self.tams.leave(self.arena, element);
                        r.heading = angle_of(el.outward) + uniform_angle(&mut r.rng, 0.6);
                        r.mode = Mode::Explore;
                        self.new_run(r);
                        self.finish_visit(r, el.kind);
                    }
                }
                return;
            }
            Mode::AtLandmark { element, until } => {
                self.counters.steps_on_path += 1;
                if self.t >= until {
                    let Some((j, region)) = self.arena.entrance_of_landmark(element) else {
                        return;
                    };
                    if self.scenario.physics.path_robots == BodyMode::Bodies {
                        // The fidelity reference: the robot rides a physical lane (one per
                        // direction) and may enter it only when its start is clear.
                        let wall = self.arena.entrances[j].wall;
                        let start = lane_point(self.arena, wall, region, 0.0);
                        if !self.world.is_free(start, Some(id)) {
                            return;
                        }
                        self.world.teleport(id, start);
                        let v =
                            (self.scenario.robot.speed * self.scenario.path.speed_factor) as f32;
                        self.world.set_velocity(id, Vec2::new(v, 0.0));
                    } else {
                        self.world.park(id);
                    }
                    self.tams.landmark_occupant[element] = None;
                    r.mode = Mode::OnPath {
                        entrance: j,
                        to: region.other(),
                        until: self.t + self.arena.path_steps,
                    };
                }
                return;
            }
            Mode::OnPath {
                entrance,
                to,
                until,
            } => {
                self.counters.steps_on_path += 1;
                if self.t >= until {
                    let spot = self.arena.entrances[entrance].exit_spot[to.side()];
                    let out = if self.world.is_parked(id) {
                        self.world.unpark(id, spot)
                    } else {
                        self.world.set_velocity(id, Vec2::ZERO);
                        let free = self.world.is_free(spot, Some(id));
                        if free {
                            self.world.teleport(id, spot);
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
                }
                return;
            }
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
        let pos = self.world.position(id);
        if (self.t + u64::from(r.id)).is_multiple_of(u64::from(p.look_interval)) {
            self.look_and_choose(r, pos);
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
        if r.pause_left > 0 {
            r.pause_left -= 1;
            self.world.set_velocity(id, Vec2::ZERO);
            return;
        }
        self.move_robot(r, pos);
    }

    fn look_and_choose(&mut self, r: &mut Robot, pos: Vec2) {
        let p = &self.scenario.robot;
        let want = wanted_kind(r.task, r.path_done);
        let target = match r.mode {
            Mode::Approach { element, .. } | Mode::Queue { element, .. } => Some(element),
            _ => None,
        };
        let s = look(
            self.world,
            self.arena,
            self.tams,
            r.id,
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
                    r.heading += std::f32::consts::PI + uniform_angle(&mut r.rng, 0.6);
                    r.wrong_clue_until = self.t + 50;
                    self.new_run(r);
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
    /// run when this one is over, cruise speed along the heading.
    pub(crate) fn explore(&mut self, r: &mut Robot) {
        let p = &self.scenario.robot;
        let id = RobotId(r.id);
        if (self.t + u64::from(r.id)).is_multiple_of(u64::from(p.touch_interval))
            && let Some(o) = self.world.nearest_obstacle(id, p.proximity_range as f32)
            && o.direction.dot(r.forward()) > 0.2
        {
            r.heading = angle_of(-o.direction) + uniform_angle(&mut r.rng, 1.2);
            self.new_run(r);
        }
        if r.run_left == 0 {
            r.heading += uniform_angle(&mut r.rng, std::f32::consts::PI);
            self.new_run(r);
        }
        r.run_left = r.run_left.saturating_sub(1);
        self.world.set_velocity(id, r.forward() * p.speed as f32);
    }

    /// Steers robot `r` at `pos` toward `spot`, faster when far and slower when near; returns
    /// `true` (and stops it) once its centre is within the reach tolerance.
    pub(crate) fn steer_to(&mut self, r: &mut Robot, pos: Vec2, spot: Vec2) -> bool {
        let p = &self.scenario.robot;
        let id = RobotId(r.id);
        let dv = spot - pos;
        let dist = dv.length();
        if dist <= p.reach_tolerance as f32 {
            self.world.set_velocity(id, Vec2::ZERO);
            return true;
        }
        r.heading = angle_of(dv);
        let slow = (p.slow_radius as f32).max(1e-6);
        let sp = (p.speed as f32 * (dist / slow).clamp(0.35, 1.0)).min(dist);
        self.world.set_velocity(id, dv / dist * sp);
        false
    }

    /// A new Lévy run for robot `r` (after a turn it made itself).
    pub(crate) fn start_run(&self, r: &mut Robot) {
        self.new_run(r);
    }

    fn move_robot(&mut self, r: &mut Robot, pos: Vec2) {
        let p = &self.scenario.robot;
        let id = RobotId(r.id);
        let speed = p.speed as f32;
        match r.mode {
            Mode::Explore => self.explore(r),
            Mode::Approach { element, .. } => {
                let spot = self.arena.elements[element].spot;
                if self.steer_to(r, pos, spot) {
                    self.arrive(r, element);
                }
            }
            Mode::Queue { element, .. } => {
                let el = self.arena.elements[element];
                let away = pos - el.spot;
                let dist = away.length();
                r.heading = angle_of(-away);
                if dist < p.queue_offset as f32 + p.radius as f32 {
                    let out = if dist > 1e-4 { away / dist } else { el.outward };
                    self.world.set_velocity(id, out * (speed * 0.5));
                } else {
                    self.world.set_velocity(id, Vec2::ZERO);
                }
            }
            _ => {}
        }
    }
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
