//! forage-physics: the rapier2d world of the foraging simulator (arena walls, robot discs, motion, sensing queries).
//!
//! Robots are e-puck-sized discs driven by velocities set per model step (metres per step,
//! `dt = 1`), colliding with axis-aligned static walls and with each other. See [`World`].

mod arena;
mod contacts;
mod discs;
mod doors;
mod grid;
mod params;
mod parking;
mod robot;
mod sensing;
mod sensing_grid;
mod shapes;
mod world;

pub use arena::WallRect;
pub use params::{Contacts, ParamsError, PhysicsParams, Queries, SubstepMode};
pub use robot::RobotId;
pub use sensing::{Obstacle, Sight};
pub use world::World;

/// 2D vector type used throughout the API (glam `Vec2`, `f32`), re-exported from rapier.
pub use rapier2d::math::Vector as Vec2;

#[cfg(test)]
mod tests;
