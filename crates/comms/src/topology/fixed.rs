//! A topology whose links never change (none, ring, regular, small-world).

use super::Topology;
use crate::links::Links;
use crate::message::RobotIndex;

/// A named, fixed set of undirected links. `Hi` / `Bye` deliveries are ignored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedTopology {
    name: String,
    links: Links,
}

impl FixedTopology {
    /// A fixed topology called `name` with `links`.
    pub fn new(name: String, links: Links) -> FixedTopology {
        FixedTopology { name, links }
    }

    /// The links.
    pub fn links(&self) -> &Links {
        &self.links
    }
}

impl Topology for FixedTopology {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn n(&self) -> usize {
        self.links.n()
    }

    fn degree(&self, robot: RobotIndex) -> usize {
        self.links.degree(robot)
    }

    fn for_each_neighbour(&self, robot: RobotIndex, f: &mut dyn FnMut(RobotIndex)) {
        self.links.neighbours(robot).iter().for_each(|&m| f(m));
    }

    fn is_linked(&self, a: RobotIndex, b: RobotIndex) -> bool {
        self.links.contains(a, b)
    }

    fn links_held(&self) -> u64 {
        self.links.count()
    }
}
