//! A robot's travel to another room (MODEL.md §3.1, §3.3 "Doors"): it searches its room for
//! the switch of the door toward the chosen room (seen as any element: vision range, field of
//! view, line of sight; a robot standing at the switch hides it), waits there while the door
//! opens (`allocation.door_open_steps`; one robot per opening), drives through the hallway on
//! its lane (a physical corridor: it meets the robots in it), passes the far door (which opens
//! for it when nobody else is passing it), and arrives. "Bye" to the old room's TAMs when it
//! has passed its door, "Hi" to the new room's on arrival. A robot that has not arrived within
//! `allocation.hallway_timeout` steps of leaving the switch turns back (a failed travel) and
//! returns to its room ("Hi" again if it had said "Bye").

use forage_comms::{Medium, Payload};
use forage_decision::Task;
use rand::Rng;

use super::{Allocation, RoomMsg};
use crate::arena::Region;
use crate::geom::Vec2;
use crate::robot::{Action, Body, Mode, Percepts, Robot, StepCx, TamAct, node};
use crate::scenario::SearchLearning;

/// Where a travelling robot is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stage {
    /// Exploring its room for the switch.
    Seek,
    /// Steering to the switch it saw at `last_seen`.
    Approach {
        /// The step it last saw the switch.
        last_seen: u64,
    },
    /// At the switch: waiting for the door (held by someone else: `opens` is `None`) or for it
    /// to open at step `opens`.
    AtSwitch {
        /// The step the door is open for it.
        opens: Option<u64>,
    },
    /// Through the door and along the hallway.
    Hall {
        /// The step it left the switch (or turned back).
        since: u64,
        /// Whether it is past its own door (it said "Bye").
        passed: bool,
        /// Whether it holds the door it is heading for (the far one; its own when back).
        holds_target: bool,
        /// Whether it turned back.
        back: bool,
        /// 0: heading for the point in front of its own door; 1: for the point past the
        /// target door.
        leg: u8,
    },
}

/// One travel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Travel {
    /// The room it left.
    pub from: Region,
    /// The room it is going to.
    pub to: Region,
    /// Its own door (in `from`).
    pub door: usize,
    /// Where it is.
    pub stage: Stage,
    /// The step it set off (its door search began).
    pub since: u64,
}

impl Travel {
    /// Whether the robot is out of its room (past its door, in the hallway).
    pub fn left_room(&self) -> bool {
        matches!(self.stage, Stage::Hall { passed: true, .. })
    }

    /// The stage's name in recordings: "seek", "approach", "at-switch", "hall", "back".
    pub fn stage_name(&self) -> &'static str {
        match self.stage {
            Stage::Seek => "seek",
            Stage::Approach { .. } => "approach",
            Stage::AtSwitch { .. } => "at-switch",
            Stage::Hall { back: false, .. } => "hall",
            Stage::Hall { back: true, .. } => "back",
        }
    }
}

/// How far into a room the travel's end points are, beyond the robot's radius.
const INTO_ROOM: f32 = 0.08;
/// How far from a door's face a robot in the hallway asks for it.
const ASK_DOOR: f32 = 0.1;

impl Allocation {
    /// Robot `r` sets off for room `to`.
    pub(super) fn set_off(&mut self, cx: &mut StepCx<'_>, r: &mut Robot, to: Region) {
        let Some(door) = cx.arena.door_toward(r.region, to) else {
            return;
        };
        r.mode = Mode::Explore;
        cx.start_run(r);
        self.set_offs += 1;
        let set_off_leaves = self.set_off_leaves();
        let l = &mut self.learn[r.id.index()];
        if set_off_leaves {
            l.whole_period_in = None;
        }
        l.door_search = 0;
        l.give_up_draw = None;
        self.travel[r.id.index()] = Some(Travel {
            from: r.region,
            to,
            door,
            stage: Stage::Seek,
            since: cx.t,
        });
    }

    /// Whether setting off ends the period's wholeness (`door_search.learning = "set-off"`).
    pub(super) fn set_off_leaves(&self) -> bool {
        self.params.door_search.learning == SearchLearning::SetOff
    }

    /// Leaves the steps of robot `i`'s travel, from its set-off at `since` to step `t`
    /// (both included), out of the pick-and-drop cycle it resumes after them (Eq. 13's t_hat
    /// is the time to pick and drop one object; a robot sets off only when not carrying).
    fn leave_out_of_cycle(&mut self, i: usize, since: u64, t: u64) {
        let l = &mut self.learn[i];
        l.cycle_start = l.cycle_start.saturating_add(t + 1 - since.min(t));
    }

    /// One control step of a travelling robot: the action the engine applies.
    pub(super) fn travel_step(
        &mut self,
        cx: &mut StepCx<'_>,
        percepts: &Percepts<'_>,
        r: &mut Robot,
        medium: &mut Medium<RoomMsg>,
    ) -> Action {
        let mut act = Action::default();
        let i = r.id.index();
        let Some(mut tr) = self.travel[i] else {
            return act;
        };
        let pos = percepts.position();
        let door = cx.arena.doors[tr.door];
        let switch = door.switch;
        let spot = cx.arena.elements[switch].spot;
        let p = &cx.scenario.robot;
        let looks = (cx.t + u64::from(r.id)).is_multiple_of(u64::from(p.look_interval));
        match tr.stage {
            Stage::Seek | Stage::Approach { .. } => {
                cx.counters.steps_searching += 1;
                let sight = if looks {
                    let range = p.vision_range as f32;
                    percepts.sees(
                        pos,
                        r.forward(),
                        cx.arena.elements[switch].view_point,
                        range * range,
                        cx.cos_half_fov,
                    )
                } else {
                    None
                };
                if sight == Some(false) {
                    cx.counters.blocked_sightings += 1;
                }
                let seen = sight == Some(true);
                let free = percepts.landmark_occupant(switch).is_none();
                // Eq. 13 (the learning strategies): t_i counts the steps without the switch in
                // view; at each look a fresh draw below P_g gives the door up.
                if self.learns() && matches!(tr.stage, Stage::Seek) {
                    let l = &mut self.learn[i];
                    if !seen {
                        l.door_search += 1;
                    }
                    if looks && !seen {
                        let pg = forage_decision::allocation::door_give_up_probability(
                            l.door_search as f64,
                            l.t_hat,
                            &self.params.decision.give_up,
                        );
                        let rng = &mut self.decision_rng[i];
                        if forage_decision::allocation::door_give_up(
                            self.params.decision.give_up.draw,
                            pg,
                            &mut l.give_up_draw,
                            &mut || rng.random::<f64>(),
                        ) {
                            self.door_give_ups += 1;
                            if !self.set_off_leaves() {
                                self.leave_out_of_cycle(i, tr.since, cx.t);
                            }
                            self.travel[i] = None;
                            r.mode = Mode::Explore;
                            if self.strategy.tams_order() {
                                // "Negative": the TAMs order another.
                                medium.send(
                                    cx.t,
                                    forage_comms::Message {
                                        from: node(r.id),
                                        to: self.tam_node(r.region.index()),
                                        payload: Payload::Model(RoomMsg::Answer {
                                            positive: false,
                                        }),
                                    },
                                );
                            }
                            return act;
                        }
                    }
                }
                if seen && free {
                    tr.stage = Stage::Approach { last_seen: cx.t };
                } else if looks
                    && !seen
                    && matches!(tr.stage, Stage::Seek)
                    && cx.scenario.allocation.door_search.wrong_clue
                    && cx.t >= r.wrong_clue_until
                    && self.sees_other_switch(cx, percepts, r, tr.door)
                {
                    // The wrong-clue rule (MODEL.md §1.2, §3.1): turn about and explore on.
                    cx.turn_from_wrong_clue(r);
                    self.wrong_clue_turns += 1;
                }
                match tr.stage {
                    Stage::Approach { last_seen } => {
                        if cx.t - last_seen > p.approach_memory.max(u64::from(p.look_interval)) {
                            tr.stage = Stage::Seek;
                            act.velocity = Some(cx.explore(r, percepts));
                        } else {
                            let steer = cx.steer_to(r, pos, spot);
                            act.velocity = Some(steer.velocity);
                            if steer.arrived {
                                if percepts.landmark_occupant(switch).is_none() {
                                    act.tam = Some(TamAct::TakeLandmark(switch));
                                    tr.stage = Stage::AtSwitch { opens: None };
                                    self.door_searches.push(cx.t - tr.since);
                                } else {
                                    tr.stage = Stage::Seek;
                                    r.heading += std::f32::consts::PI;
                                    cx.start_run(r);
                                }
                            }
                        }
                    }
                    _ => act.velocity = Some(cx.explore(r, percepts)),
                }
            }
            Stage::AtSwitch { opens } => {
                act.velocity = Some(Vec2::ZERO);
                match opens {
                    None => {
                        if self.door_holder[tr.door].is_none() {
                            self.door_holder[tr.door] = Some(r.id);
                            tr.stage = Stage::AtSwitch {
                                opens: Some(cx.t + cx.scenario.allocation.door_open_steps),
                            };
                        }
                    }
                    Some(at) if cx.t >= at => {
                        act.tam = Some(TamAct::FreeLandmark(switch));
                        act.body = Some(Body::Crossing(true));
                        tr.stage = Stage::Hall {
                            since: cx.t,
                            passed: false,
                            holds_target: false,
                            back: false,
                            leg: 0,
                        };
                    }
                    Some(_) => {}
                }
            }
            Stage::Hall { .. } => {
                act = self.hall_step(cx, r, medium, &mut tr, pos);
                if self.travel[i].is_none() {
                    return act;
                }
            }
        }
        self.travel[i] = Some(tr);
        act
    }

    /// Whether robot `r`, looking for the switch of door `door`, sees the switch of another
    /// door of its room (a wrong clue).
    fn sees_other_switch(
        &self,
        cx: &StepCx<'_>,
        percepts: &Percepts<'_>,
        r: &mut Robot,
        door: usize,
    ) -> bool {
        let range = cx.scenario.robot.vision_range as f32;
        let (room, forward) = (r.region, r.forward());
        cx.arena
            .doors
            .iter()
            .enumerate()
            .filter(|&(d, other)| d != door && other.room == room)
            .any(|(_, other)| {
                percepts.sees(
                    percepts.position(),
                    forward,
                    cx.arena.elements[other.switch].view_point,
                    range * range,
                    cx.cos_half_fov,
                ) == Some(true)
            })
    }

    /// A step in the hallway: the action the engine applies.
    fn hall_step(
        &mut self,
        cx: &mut StepCx<'_>,
        r: &mut Robot,
        medium: &mut Medium<RoomMsg>,
        tr: &mut Travel,
        pos: Vec2,
    ) -> Action {
        let mut act = Action::default();
        let i = r.id.index();
        let Stage::Hall {
            mut since,
            mut passed,
            mut holds_target,
            mut back,
            mut leg,
        } = tr.stage
        else {
            return act;
        };
        cx.counters.steps_on_path += 1;
        let near = cx.arena.doors[tr.door];
        let h = cx.arena.hallways[near.hallway];
        let end = usize::from(h.doors[1] == tr.door);
        let far_index = h.doors[1 - end];
        let far = cx.arena.doors[far_index];
        let radius = cx.scenario.robot.radius as f32;
        let wall = cx.scenario.arena.wall_thickness as f32;
        let axis = if end == 0 { h.axis } else { -h.axis };
        // Distance travelled along the hallway from its own door's face.
        let s = (pos - near.mouth).dot(axis);
        if !back && cx.t - since > cx.scenario.allocation.hallway_timeout {
            // Turn back: give up the far door, head for its own.
            back = true;
            since = cx.t;
            if holds_target {
                self.door_holder[far_index] = None;
            }
            holds_target = self.door_holder[tr.door] == Some(r.id);
            leg = 1;
        }
        if !passed && !back && s > radius + wall + 0.01 {
            passed = true;
            // Out of its room: this period is not whole in it.
            self.learn[i].whole_period_in = None;
            if self.door_holder[tr.door] == Some(r.id) {
                self.door_holder[tr.door] = None;
            }
            self.tell_tams(medium, cx.t, r.id, tr.from, false);
        }
        // The door it heads for, and the point past it.
        let (target_index, target, lane, dist_to_target) = if back {
            (tr.door, near, h.lane_offset(1 - end), s)
        } else {
            (far_index, far, h.lane_offset(end), h.length - s)
        };
        let goal = if leg == 0 {
            near.mouth + near.inward * (radius + 0.02) + lane
        } else {
            target.mouth + target.inward * (radius + INTO_ROOM) + lane
        };
        let mut wait = false;
        if !holds_target && leg == 1 && dist_to_target < radius + ASK_DOOR && (passed || !back) {
            match self.door_holder[target_index] {
                None => {
                    self.door_holder[target_index] = Some(r.id);
                    holds_target = true;
                }
                Some(x) if x == r.id => holds_target = true,
                Some(_) => wait = true,
            }
        }
        if back && !passed {
            // It never left its room: it still holds its own door.
            holds_target = true;
        }
        let arrived = if wait {
            act.velocity = Some(Vec2::ZERO);
            false
        } else {
            let steer = cx.steer_to(r, pos, goal);
            act.velocity = Some(steer.velocity);
            steer.arrived
        };
        if arrived {
            if leg == 0 {
                leg = 1;
            } else {
                // Arrived (in the new room, or back in its own).
                if self.door_holder[target_index] == Some(r.id) {
                    self.door_holder[target_index] = None;
                }
                act.body = Some(Body::Crossing(false));
                let room = if back { tr.from } else { tr.to };
                if back {
                    self.failed_travels += 1;
                    if passed {
                        self.tell_tams(medium, cx.t, r.id, room, true);
                    } else if self.strategy.tams_order() {
                        // It never left: "Negative", as for a door given up.
                        medium.send(
                            cx.t,
                            forage_comms::Message {
                                from: node(r.id),
                                to: self.tam_node(room.index()),
                                payload: Payload::Model(RoomMsg::Answer { positive: false }),
                            },
                        );
                    }
                } else {
                    self.travels += 1;
                    self.tell_tams(medium, cx.t, r.id, room, true);
                    if self.strategy.switching() {
                        self.arrived.push((r.id, room));
                    }
                }
                r.region = room;
                if back && !passed && !self.set_off_leaves() {
                    // It never left its room: its period stays whole, and its travel is no
                    // part of its pick-and-drop time.
                    self.leave_out_of_cycle(i, tr.since, cx.t);
                } else {
                    let l = &mut self.learn[r.id.index()];
                    l.cycle_start = cx.t;
                    l.whole_period_in = None;
                }
                r.mode = Mode::Explore;
                r.heading = libm::atan2f(target.inward.y, target.inward.x);
                cx.start_run(r);
                cx.start_activity(r, Task::PS);
                self.travel[r.id.index()] = None;
                return act;
            }
        }
        tr.stage = Stage::Hall {
            since,
            passed,
            holds_target,
            back,
            leg,
        };
        act
    }
}
