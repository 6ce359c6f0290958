//! Doors (the task-allocation model's hallways, MODEL.md §3.3): static boxes that stop every
//! robot except the ones crossing. A door is physically shut for everyone; a robot the model
//! lets through (it pressed the switch and the door opened for it) is switched to the
//! "crossing" collision group, which doors ignore, until it has passed. It still collides with
//! walls and other robots. Sensing queries see doors as walls.

use rapier2d::prelude::*;

use crate::arena::WallRect;
use crate::robot::{RobotId, Tag};
use crate::shapes::Wall;
use crate::world::World;

/// Robots that are not crossing a door.
const ROBOTS: Group = Group::GROUP_1;
/// Doors.
const DOORS: Group = Group::GROUP_2;
/// Robots crossing a door.
const CROSSING: Group = Group::GROUP_3;

/// A door's groups: it meets robots that are not crossing.
fn door_groups() -> InteractionGroups {
    InteractionGroups::new(DOORS, ROBOTS, InteractionTestMode::And)
}

/// A robot's groups: every robot meets walls and robots; a crossing one is not met by doors
/// (a robot that is not crossing has rapier's default groups, as in a world without doors).
fn robot_groups(crossing: bool) -> InteractionGroups {
    if crossing {
        InteractionGroups::new(CROSSING, Group::ALL, InteractionTestMode::And)
    } else {
        InteractionGroups::default()
    }
}

impl World {
    /// Adds the doors (index = position in `doors`), shut for every robot that is not crossing.
    pub fn add_doors(&mut self, doors: &[WallRect]) {
        let w = &mut self.rapier;
        let ground = w.bodies.insert(RigidBodyBuilder::fixed());
        for (i, d) in doors.iter().enumerate() {
            let collider = ColliderBuilder::cuboid(d.half_extents.x.abs(), d.half_extents.y.abs())
                .translation(d.center)
                .friction(0.0)
                .restitution(0.0)
                .collision_groups(door_groups())
                .user_data(Tag::Door(i as u32).encode());
            self.walls.add(Wall::new(d, Some(i as u32)));
            self.sight_walls.add(Wall::new(d, Some(i as u32)));
            let handle = w
                .colliders
                .insert_with_parent(collider, ground, &mut w.bodies);
            let aabb =
                w.colliders[handle].compute_broad_phase_aabb(&w.integration_parameters, &w.bodies);
            w.broad_phase
                .set_aabb(&w.integration_parameters, handle, aabb);
        }
    }

    /// Lets the robot through doors (`true`) or shuts them for it again (`false`).
    pub fn set_crossing(&mut self, id: RobotId, crossing: bool) {
        self.robots[id.index()].crossing = crossing;
        if let Some(b) = self.bodies.get(id.index())
            && let Some(co) = self.rapier.colliders.get_mut(b.collider)
        {
            co.set_collision_groups(robot_groups(crossing));
        }
    }
}
