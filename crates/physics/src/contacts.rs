//! Robot-robot contacts: counting touch starts (rapier collision events give the candidate pairs, a touch test with hysteresis counts them), and the reach and buffers of forage's own solver.
//!
//! With the large contact prediction distance of [`crate::SubstepMode::Solver`], rapier reports a
//! collision `Started` as soon as two discs come within the prediction distance (several
//! centimetres), not when they touch. So the event handler only maintains the set of robot pairs
//! rapier considers in contact, and after each model step the pairs whose discs actually touch
//! (gap <= [`TOUCH_ON`]) are counted once until they separate again (gap > [`TOUCH_OFF`]).

use std::sync::Mutex;
use std::sync::PoisonError;

use rapier2d::prelude::*;

use crate::robot::Tag;

/// Surface gap (m) at or below which two robot discs count as touching.
pub(crate) const TOUCH_ON: f32 = 0.0005;
/// Surface gap (m) above which a touching pair counts as separated again.
pub(crate) const TOUCH_OFF: f32 = 0.002;

/// A robot pair rapier has an active contact for (`a < b`), and whether the discs touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct NearPair {
    /// Lower robot index.
    pub a: u32,
    /// Higher robot index.
    pub b: u32,
    /// Whether the discs were touching at the last check.
    pub touching: bool,
}

/// Rapier event handler collecting robot-robot collision start/stop events into a reused buffer.
#[derive(Debug, Default)]
pub(crate) struct ContactEvents {
    /// `(a, b, started)` with `a < b`, in rapier's event order.
    events: Mutex<Vec<(u32, u32, bool)>>,
}

impl ContactEvents {
    /// Moves the buffered events into `near` (sorted by `(a, b)`), leaving the buffer empty.
    pub(crate) fn drain_into(&mut self, near: &mut Vec<NearPair>) {
        let events = self
            .events
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner);
        for &(a, b, started) in events.iter() {
            match near.binary_search_by_key(&(a, b), |p| (p.a, p.b)) {
                Ok(i) if !started => {
                    near.remove(i);
                }
                Err(i) if started => near.insert(
                    i,
                    NearPair {
                        a,
                        b,
                        touching: false,
                    },
                ),
                _ => {}
            }
        }
        events.clear();
    }
}

impl EventHandler for ContactEvents {
    fn handle_collision_event(
        &self,
        _bodies: &RigidBodySet,
        colliders: &ColliderSet,
        event: CollisionEvent,
        _contact_pair: Option<&ContactPair>,
    ) {
        let tag = |h: ColliderHandle| colliders.get(h).map(|c| Tag::decode(c.user_data));
        if let (Some(Tag::Robot(i)), Some(Tag::Robot(j))) =
            (tag(event.collider1()), tag(event.collider2()))
        {
            let mut events = self.events.lock().unwrap_or_else(PoisonError::into_inner);
            events.push((i.min(j), i.max(j), event.started()));
        }
    }

    fn handle_contact_force_event(
        &self,
        _dt: Real,
        _bodies: &RigidBodySet,
        _colliders: &ColliderSet,
        _contact_pair: &ContactPair,
        _total_force_magnitude: Real,
    ) {
    }

    fn handle_soft_body_tear_event(&self, _soft_bodies: &SoftBodySet, _event: &SoftBodyTearEvent) {}
}

/// Extra reach beyond two robots' step lengths (m): covers a robot pushed a little further
/// than its own speed.
pub(crate) const MARGIN: f32 = 0.01;
/// Projection passes per substep.
pub(crate) const PASSES: usize = 2;

/// The centre distance within which two robots may touch during one step at `max_speed`.
pub(crate) fn reach(radius: f32, max_speed: f32) -> f32 {
    2.0 * radius + 2.0 * max_speed + MARGIN
}

/// Reused buffers of forage's own solver (`World::step_discs`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    /// Robot pairs `(a, b)`, `a < b`, within reach at the step's start, sorted.
    pub pairs: Vec<(u32, u32)>,
    /// `(robot, wall)` within reach at the step's start, sorted.
    pub walls: Vec<(u32, u32)>,
    /// The robots with a pair or a wall, ascending.
    pub bound: Vec<u32>,
    /// Whether each robot has a pair or a wall (by robot index).
    pub marked: Vec<bool>,
    /// Robot pairs touching at the end of the last step, sorted.
    pub touching: Vec<(u32, u32)>,
    /// The same, being rebuilt.
    pub next_touching: Vec<(u32, u32)>,
}
