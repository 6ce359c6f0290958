//! Frames: the state of the swarm at one step (each robot's pose, task, sub-state, load and
//! degree; each cache's state), as an episode records them for recordings. A frame is the
//! `forage.Frame` message of a recording as it serialises, and its JSON schema is derived from
//! these types (`schemars`).

use schemars::JsonSchema;
use serde::Serialize;

use forage_decision::Task;

use crate::robot::Mode;
use crate::tam::CacheState;

/// One robot in a frame.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RobotPose {
    /// Robot index.
    pub id: u32,
    /// Centre x (m); a robot inside a TAM or on the path keeps the spot it left from.
    pub x: f32,
    /// Centre y (m).
    pub y: f32,
    /// Heading (rad).
    pub heading: f32,
    /// Current activity (serialised as its task code: PS, DC, PC, DN, S, H).
    #[serde(serialize_with = "task_code")]
    #[schemars(schema_with = "task_code_schema")]
    pub task: Task,
    /// Sub-state (serialised as explore, approach, queue, in-tam, at-landmark, on-path).
    pub mode: ModeKind,
    /// Whether it carries an object.
    pub carrying: bool,
    /// Links held.
    pub degree: u32,
}

/// The state of the swarm at one step.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Frame {
    /// Step (after it was simulated).
    pub step: u64,
    /// Cache delay in force.
    pub cache_delay: u64,
    /// Objects delivered so far.
    pub delivered: u64,
    /// Every robot.
    pub robots: Vec<RobotPose>,
    /// Every cache (serialised as receiver-free, receiving, object-ready or delivering).
    pub caches: Vec<CacheKind>,
    /// A model with rooms (task allocation): rooms, doors and each robot's room (absent for a
    /// model without rooms, as task partitioning).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rooms: Option<FrameRooms>,
}

/// The rooms' part of a frame (a room-based model's).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct FrameRooms {
    /// The counts of the rooms.
    pub counts: crate::measures::RoomsRow,
    /// Each robot's room (by index into the arena's rooms; its floor).
    pub robot_room: Vec<u8>,
    /// Each robot's travel stage: "" (not travelling), "seek", "approach", "at-switch", "hall",
    /// "back".
    pub travel: Vec<String>,
    /// The robot passing each door, if any.
    pub door_holder: Vec<Option<u32>>,
}

/// The JSON schema of a task as recordings write it: one of the codes of [`Task::ALL`].
pub fn task_code_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    schemars::json_schema!({
        "type": "string",
        "enum": Task::ALL.map(Task::code),
    })
}

fn task_code<S: serde::Serializer>(t: &Task, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(t.code())
}

/// A robot's sub-state in a frame (`Mode` without its data).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// Searching.
    Explore,
    /// Steering toward a seen element.
    Approach,
    /// Waiting near a busy element.
    Queue,
    /// Inside a TAM.
    InTam,
    /// At a path landmark.
    AtLandmark,
    /// Travelling the path.
    OnPath,
}

impl From<&Mode> for ModeKind {
    fn from(mode: &Mode) -> ModeKind {
        match mode {
            Mode::Explore => ModeKind::Explore,
            Mode::Approach { .. } => ModeKind::Approach,
            Mode::Queue { .. } => ModeKind::Queue,
            Mode::InTam { .. } => ModeKind::InTam,
            Mode::AtLandmark { .. } => ModeKind::AtLandmark,
            Mode::OnPath { .. } => ModeKind::OnPath,
        }
    }
}

/// A cache's state in a frame (`CacheState` without its data).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CacheKind {
    /// Empty; the receiver side accepts a robot.
    ReceiverFree,
    /// A robot is inside the receiver side.
    Receiving,
    /// The cache holds an object.
    ObjectReady,
    /// A robot is inside the deliverer side.
    Delivering,
}

impl CacheKind {
    /// Whether the cache holds an object in this state.
    pub fn holds_object(self) -> bool {
        matches!(self, CacheKind::ObjectReady | CacheKind::Delivering)
    }
}

impl From<&CacheState> for CacheKind {
    fn from(state: &CacheState) -> CacheKind {
        match state {
            CacheState::ReceiverFree => CacheKind::ReceiverFree,
            CacheState::Receiving { .. } => CacheKind::Receiving,
            CacheState::ObjectReady => CacheKind::ObjectReady,
            CacheState::Delivering { .. } => CacheKind::Delivering,
        }
    }
}
