//! Frames: the state of the swarm at one step (each robot's pose, task, sub-state, load and
//! degree; each cache's state), as an episode records them for recordings.

use serde::Serialize;

use crate::robot::Mode;
use crate::tam::CacheState;

/// One robot in a frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotPose {
    /// Robot index.
    pub id: u32,
    /// Centre x (m); a robot inside a TAM or on the path keeps the spot it left from.
    pub x: f32,
    /// Centre y (m).
    pub y: f32,
    /// Heading (rad).
    pub heading: f32,
    /// Current activity's task code (PS, DC, PC, DN, S, H).
    pub task: &'static str,
    /// Sub-state: explore, approach, queue, in-tam, at-landmark, on-path.
    pub mode: &'static str,
    /// Whether it carries an object.
    pub carrying: bool,
    /// Links held.
    pub degree: u32,
}

/// The state of the swarm at one step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Frame {
    /// Step (after it was simulated).
    pub step: u64,
    /// Cache delay in force.
    pub cache_delay: u64,
    /// Objects delivered so far.
    pub delivered: u64,
    /// Every robot.
    pub robots: Vec<RobotPose>,
    /// Every cache: receiver-free, receiving, object-ready or delivering.
    pub caches: Vec<&'static str>,
}

/// The name of a sub-state in recordings.
pub fn mode_name(mode: &Mode) -> &'static str {
    match mode {
        Mode::Explore => "explore",
        Mode::Approach { .. } => "approach",
        Mode::Queue { .. } => "queue",
        Mode::InTam { .. } => "in-tam",
        Mode::AtLandmark { .. } => "at-landmark",
        Mode::OnPath { .. } => "on-path",
    }
}

/// The name of a cache state in recordings.
pub fn cache_state_name(state: &CacheState) -> &'static str {
    match state {
        CacheState::ReceiverFree => "receiver-free",
        CacheState::Receiving { .. } => "receiving",
        CacheState::ObjectReady => "object-ready",
        CacheState::Delivering { .. } => "delivering",
    }
}
