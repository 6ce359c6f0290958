//! The source TAM: `available` -> (robot enters) `busy` for the source delay -> robot leaves
//! carrying an object -> `available` (task partitioning: endless).

/// A source TAM.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Source {
    /// The robot inside and the step its service ends.
    pub busy: Option<(u32, u64)>,
}

impl Source {
    /// Shows "source with an object".
    pub fn is_available(&self) -> bool {
        self.busy.is_none()
    }
    /// A robot enters; returns the end of its service.
    pub fn enter(&mut self, robot: u32, now: u64, delay: u64) -> Option<u64> {
        if self.busy.is_some() {
            return None;
        }
        self.busy = Some((robot, now + delay));
        Some(now + delay)
    }
    /// The robot leaves (with an object).
    pub fn leave(&mut self) {
        self.busy = None;
    }
}
