//! The `full` topology: everyone linked to everyone, implicitly (no edge list is stored).

use super::Topology;
use crate::message::NodeId;

/// Every robot linked to every other. Stored implicitly: only `n` is held, so memory is
/// `O(1)` whatever `n` (10,000 robots are fine).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Full {
    n: usize,
}

impl Full {
    /// The complete topology on `n` robots.
    pub fn new(n: usize) -> Full {
        Full { n }
    }

    fn in_range(&self, r: NodeId) -> bool {
        (r as usize) < self.n
    }
}

impl Topology for Full {
    fn name(&self) -> String {
        "full".to_string()
    }

    fn n(&self) -> usize {
        self.n
    }

    fn degree(&self, robot: NodeId) -> usize {
        if self.in_range(robot) { self.n - 1 } else { 0 }
    }

    fn for_each_neighbour(&self, robot: NodeId, f: &mut dyn FnMut(NodeId)) {
        if !self.in_range(robot) {
            return;
        }
        (0..self.n as NodeId).filter(|&m| m != robot).for_each(f);
    }

    fn is_linked(&self, a: NodeId, b: NodeId) -> bool {
        a != b && self.in_range(a) && self.in_range(b)
    }

    fn links_held(&self) -> u64 {
        let n = self.n as u64;
        n * n.saturating_sub(1) / 2
    }
}
