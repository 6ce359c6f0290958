//! The plane the model lives in: core's own name for the 2-D vector, so that the robot's
//! controller (`robot/controller.rs`, `robot/action.rs`, `robot/navigation.rs`) can compute
//! headings and velocities without naming the physics crate (`tests/controller_imports.rs`).

/// A 2-D vector of `f32` (metres, or metres per step): the physics world's own type.
pub use forage_physics::Vec2;
