//! The source TAM: `available` -> (robot enters) `busy` for the source delay -> robot leaves
//! carrying an object -> `available` (task partitioning: endless) or `empty` until it produces
//! again (task allocation, MODEL.md §3.2).

use crate::RobotId;

/// A source TAM.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Source {
    /// The robot inside and the step its service ends.
    pub busy: Option<(RobotId, u64)>,
    /// No object (task allocation: emptied by a pick, until it produces).
    pub empty: bool,
}

impl Source {
    /// Shows "source with an object".
    pub fn is_available(&self) -> bool {
        self.busy.is_none() && !self.empty
    }
    /// A robot enters; returns the end of its service.
    pub fn enter(&mut self, robot: RobotId, now: u64, delay: u64) -> Option<u64> {
        if !self.is_available() {
            return None;
        }
        self.busy = Some((robot, now + delay));
        Some(now + delay)
    }
    /// The robot leaves (with an object); a `finite` source is then empty.
    pub fn leave(&mut self, finite: bool) {
        self.busy = None;
        self.empty = finite;
    }

    /// A production tick: an empty source that is not being served produces when `draw` is
    /// below `rate` (MODEL.md §3.2). Returns whether it produced.
    pub fn produce(&mut self, draw: f64, rate: f64) -> bool {
        if self.empty && self.busy.is_none() && draw < rate {
            self.empty = false;
            return true;
        }
        false
    }
}
