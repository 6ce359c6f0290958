//! Robot identity, the per-robot state the solvers and queries read, and (under rapier's solver) a robot's rapier handles.

use rapier2d::prelude::{ColliderHandle, RigidBodyHandle};

use crate::Vec2;

/// Identifier of a robot: its index in insertion order (`0..n`). This is the one id type of
/// a robot across the simulator: the model (`forage-core`) names its robots by it too, and a
/// table of per-robot values is a `Vec` indexed by [`RobotId::index`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RobotId(pub u32);

impl RobotId {
    /// The index of this robot in a per-robot table (the world's, or a team's `Vec`).
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The robot at index `i` of a team (`i < 2^32`: a team's size is a `u32`).
    #[inline]
    pub fn from_index(i: usize) -> RobotId {
        debug_assert!(u32::try_from(i).is_ok(), "robot index {i} out of range");
        RobotId(i as u32)
    }

    /// The robots `0..n` of a team of `n`, in order.
    pub fn all(n: u32) -> impl Iterator<Item = RobotId> + Clone {
        (0..n).map(RobotId)
    }
}

impl From<RobotId> for u32 {
    #[inline]
    fn from(id: RobotId) -> u32 {
        id.0
    }
}

impl From<RobotId> for u64 {
    #[inline]
    fn from(id: RobotId) -> u64 {
        u64::from(id.0)
    }
}

impl std::fmt::Display for RobotId {
    /// The robot's number, as a user writes it (`3`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// What a collider stands for, decoded from its `user_data`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tag {
    /// A static wall.
    Wall,
    /// A robot disc, by index.
    Robot(u32),
    /// A door (task allocation), by index.
    Door(u32),
}

/// The `user_data` bit that marks a door.
const DOOR_BIT: u128 = 1 << 64;

impl Tag {
    /// Encodes the tag into collider `user_data` (0 = wall, i + 1 = robot i, 2^64 + i =
    /// door i).
    pub(crate) fn encode(self) -> u128 {
        match self {
            Tag::Wall => 0,
            Tag::Robot(i) => u128::from(i) + 1,
            Tag::Door(i) => DOOR_BIT | u128::from(i),
        }
    }

    /// Decodes collider `user_data` written by [`Tag::encode`].
    pub(crate) fn decode(user_data: u128) -> Tag {
        if user_data == 0 {
            Tag::Wall
        } else if user_data & DOOR_BIT != 0 {
            Tag::Door((user_data & u128::from(u32::MAX)) as u32)
        } else {
            // Robot ids are u32, so user_data - 1 always fits.
            Tag::Robot((user_data - 1) as u32)
        }
    }
}

/// One robot's rapier body and disc (`contacts = "rapier"` only).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Body {
    /// The dynamic rigid body.
    pub body: RigidBodyHandle,
    /// The disc collider attached to `body`.
    pub collider: ColliderHandle,
}

/// One robot's state as the solvers and the queries read it (20 bytes: the passes of a step
/// over a large team read no more than they need).
#[derive(Clone, Debug)]
pub(crate) struct RobotEntry {
    /// Current centre (the bodies' after a rapier step; parked robots keep their last one).
    pub pos: Vec2,
    /// Commanded velocity (m per model step), re-applied before every pipeline step.
    pub velocity: Vec2,
    /// Whether the robot is taken out of the simulation.
    pub parked: bool,
    /// Whether doors let this robot through.
    pub crossing: bool,
}
