//! The nest TAM: `free` -> (robot enters) `busy` for the nest delay -> robot leaves empty ->
//! `free`. Each completed visit is one delivered object.

use crate::RobotId;

/// A nest TAM.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Nest {
    /// The robot inside and the step its service ends.
    pub busy: Option<(RobotId, u64)>,
}

impl Nest {
    /// Shows "nest free".
    pub fn is_free(&self) -> bool {
        self.busy.is_none()
    }
    /// A robot enters; returns the end of its service.
    pub fn enter(&mut self, robot: RobotId, now: u64, delay: u64) -> Option<u64> {
        if self.busy.is_some() {
            return None;
        }
        self.busy = Some((robot, now + delay));
        Some(now + delay)
    }
    /// The robot leaves (empty).
    pub fn leave(&mut self) {
        self.busy = None;
    }
}
