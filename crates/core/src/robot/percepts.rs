//! What one robot senses in one control step: a read-only view of the world and the TAMs,
//! from that robot, which its controller queries on demand (ARGoS's sensors). Nothing is
//! computed before it is asked: a look happens on look steps only, the proximity sensor on
//! touch steps only.
//!
//! The engine makes the percepts of robot i after robots 0..i have acted in the same step, so
//! robot i sees a TAM robot i - 1 entered and a body robot i - 1 moved or parked.
//!
//! Two of the controller's questions were once answered by a write (unparking returned
//! whether it could; entering a TAM returned when its phase would end). Here they are asked
//! first, by the same test the write makes: [`Percepts::can_unpark`] is the physics world's
//! own `World::can_unpark`, which `World::unpark` checks; [`Percepts::tam_admits`] is
//! `Tams::admits`, which `Tams::enter` checks. The controller asks for the write only when
//! the answer was yes, so the action cannot fail.

use forage_physics::{RobotId, World};

use super::sensing::{Sighting, look, sees};
use crate::arena::{Arena, ElementKind};
use crate::geom::Vec2;
use crate::tam::{TamDelays, Tams};

/// Robot `id`'s view of the world at step `t`.
#[derive(Clone, Copy)]
pub struct Percepts<'a> {
    world: &'a World,
    arena: &'a Arena,
    tams: &'a Tams,
    id: RobotId,
    t: u64,
    delays: TamDelays,
}

impl<'a> Percepts<'a> {
    /// The percepts of robot `id` at step `t`, with the TAM delays in force.
    #[inline]
    pub fn new(
        world: &'a World,
        arena: &'a Arena,
        tams: &'a Tams,
        id: RobotId,
        t: u64,
        delays: TamDelays,
    ) -> Percepts<'a> {
        Percepts {
            world,
            arena,
            tams,
            id,
            t,
            delays,
        }
    }

    /// Where its centre is (odometry, in arena coordinates).
    #[inline]
    pub fn position(&self) -> Vec2 {
        self.world.position(self.id)
    }

    /// Whether its body is out of the world (parked inside a TAM or on the path).
    #[inline]
    pub fn is_parked(&self) -> bool {
        self.world.is_parked(self.id)
    }

    /// Whether a disc of its size at `point` would overlap no wall and no other active robot.
    #[inline]
    pub fn is_free(&self, point: Vec2) -> bool {
        self.world.is_free(point, Some(self.id))
    }

    /// Whether its parked body could come back at `point` now (the test unparking makes).
    #[inline]
    pub fn can_unpark(&self, point: Vec2) -> bool {
        self.world.can_unpark(self.id, point)
    }

    /// The proximity sensor: the direction (a unit vector) of the nearest wall or robot
    /// within `range` of its disc, if any.
    #[inline]
    pub fn nearest_obstacle(&self, range: f32) -> Option<Vec2> {
        self.world
            .nearest_obstacle(self.id, range)
            .map(|o| o.direction)
    }

    /// One look (MODEL.md §1.1) from `pos` facing `fwd` (a unit vector) over region
    /// `region`'s elements, for kind `want` (`wrong`: which other kinds are wrong clues),
    /// reporting on `target` too; `range` in metres, `cos_half_fov` the cosine of half the
    /// field of view.
    #[expect(
        clippy::too_many_arguments,
        reason = "one look's geometry, as sensing::look"
    )]
    #[inline]
    pub fn look(
        &self,
        pos: Vec2,
        fwd: Vec2,
        region: usize,
        want: ElementKind,
        wrong: fn(ElementKind, ElementKind) -> bool,
        target: Option<usize>,
        range: f32,
        cos_half_fov: f32,
    ) -> Sighting {
        look(
            self.world,
            self.arena,
            self.tams,
            self.id,
            pos,
            fwd,
            region,
            want,
            wrong,
            target,
            range,
            cos_half_fov,
        )
    }

    /// What it sees of one point from `pos` facing `fwd` (MODEL.md §1.1, as
    /// `sensing::sees`): `None` out of range (`range2`, squared) or view or behind a wall,
    /// `Some(false)` hidden by a robot, `Some(true)` in sight.
    #[inline]
    pub fn sees(
        &self,
        pos: Vec2,
        fwd: Vec2,
        point: Vec2,
        range2: f32,
        cos_half_fov: f32,
    ) -> Option<bool> {
        sees(self.world, self.id, pos, fwd, point, range2, cos_half_fov)
    }

    /// Who stands at landmark (or door switch) `e`, if anyone.
    #[inline]
    pub fn landmark_occupant(&self, e: usize) -> Option<RobotId> {
        self.tams.landmark_occupant[e]
    }

    /// Whether TAM `e` would admit it now, and then the step its phase would end (what the
    /// TAM's display tells a robot at its entrance).
    #[inline]
    pub fn tam_admits(&self, e: usize) -> Option<u64> {
        self.tams.admits(self.arena, e, self.t, self.delays)
    }
}
