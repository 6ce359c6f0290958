//! A robot's id: one type across the simulator, the physics world's [`RobotId`] (robot i is
//! the world's i-th body, the team's i-th robot). Comms speaks of nodes ([`NodeId`]): robot i
//! is node i, and a model's own nodes (the allocation model's TAMs) follow the team; the model
//! converts here, where it hands a robot to comms and where a message's `from` / `to` is a
//! robot.

use forage_comms::NodeId;

/// The id of a robot: its index in the team (`0..n`), also its body in the physics world.
pub use forage_physics::RobotId;

/// The medium's node of robot `id` (robot i is node i).
pub fn node(id: RobotId) -> NodeId {
    id.into()
}

/// The robot at node `node` of the medium, a node of the team (`node < n`; a model's own
/// nodes, numbered from `n`, are not robots).
pub fn robot_at(node: NodeId) -> RobotId {
    RobotId(node)
}
