//! Arena geometry: axis-aligned static wall rectangles and their rapier colliders.

use rapier2d::prelude::*;

use crate::Vec2;
use crate::robot::Tag;

/// An axis-aligned static wall box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallRect {
    /// Centre of the box (m).
    pub center: Vec2,
    /// Half widths along x and y (m).
    pub half_extents: Vec2,
}

impl WallRect {
    /// A wall box spanning the corners `min` and `max` (any order).
    pub fn from_corners(a: Vec2, b: Vec2) -> WallRect {
        let min = a.min(b);
        let max = a.max(b);
        WallRect {
            center: (min + max) * 0.5,
            half_extents: (max - min) * 0.5,
        }
    }
}

/// Inserts one fixed body carrying a frictionless cuboid collider per wall, and puts the walls
/// into the broad phase right away so queries see them before the first step.
pub(crate) fn insert_walls(world: &mut PhysicsWorld, walls: &[WallRect]) {
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    for w in walls {
        let collider = ColliderBuilder::cuboid(w.half_extents.x.abs(), w.half_extents.y.abs())
            .translation(w.center)
            .friction(0.0)
            .restitution(0.0)
            .user_data(Tag::Wall.encode());
        let handle = world
            .colliders
            .insert_with_parent(collider, ground, &mut world.bodies);
        let aabb = world.colliders[handle]
            .compute_broad_phase_aabb(&world.integration_parameters, &world.bodies);
        world
            .broad_phase
            .set_aabb(&world.integration_parameters, handle, aabb);
    }
}
