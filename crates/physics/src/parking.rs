//! Parking: taking robots out of the simulation (out of the grid, their rigid body disabled under rapier), putting them back, and teleporting.

use crate::Vec2;
use crate::robot::RobotId;
use crate::world::World;

impl World {
    /// Takes the robot out of the simulation: its rigid body is disabled (no contacts, not seen
    /// by queries, not hit by rays, no per-step cost) and its velocity is zeroed.
    pub fn park(&mut self, id: RobotId) {
        let entry = &mut self.robots[id.index()];
        if entry.parked {
            return;
        }
        entry.parked = true;
        entry.velocity = Vec2::ZERO;
        if let Some(b) = self.bodies.get(id.index()) {
            let rb = &mut self.rapier.bodies[b.body];
            rb.set_linvel(Vec2::ZERO, false);
            rb.set_enabled(false);
        }
        let i = id.0;
        self.near.retain(|p| p.a != i && p.b != i);
        self.grid.remove(i);
    }

    /// Whether the robot is parked.
    #[inline]
    pub fn is_parked(&self, id: RobotId) -> bool {
        self.robots[id.index()].parked
    }

    /// Puts a parked robot back at `pos` if a disc there overlaps no wall and no active robot;
    /// otherwise returns `false` and the robot stays parked. Returns `true` for a robot that
    /// is already active only if it could be moved to `pos` the same way.
    pub fn unpark(&mut self, id: RobotId, pos: Vec2) -> bool {
        if !self.can_unpark(id, pos) {
            return false;
        }
        let entry = &mut self.robots[id.index()];
        entry.parked = false;
        entry.velocity = Vec2::ZERO;
        entry.pos = pos;
        self.grid.place(id.0, pos);
        if let Some(b) = self.bodies.get(id.index()) {
            let rb = &mut self.rapier.bodies[b.body];
            rb.set_enabled(true);
            rb.set_translation(pos, true);
            rb.set_linvel(Vec2::ZERO, true);
            self.refresh_query_aabb(id);
        }
        true
    }

    /// Whether [`World::unpark`] would put the robot back at `pos` now: a finite point where
    /// its disc overlaps no wall and no other active robot.
    pub fn can_unpark(&self, id: RobotId, pos: Vec2) -> bool {
        pos.is_finite() && self.is_free(pos, Some(id))
    }

    /// Moves a parked or active robot to `pos` without any check (non-finite positions are
    /// ignored). Queries see the new position immediately.
    pub fn teleport(&mut self, id: RobotId, pos: Vec2) {
        if !pos.is_finite() {
            return;
        }
        let entry = &mut self.robots[id.index()];
        entry.pos = pos;
        let active = !entry.parked;
        if active {
            self.grid.place(id.0, pos);
        }
        if let Some(b) = self.bodies.get(id.index()) {
            self.rapier.bodies[b.body].set_translation(pos, active);
            self.refresh_query_aabb(id);
        }
    }
}
