//! A topology of explicit links: fixed (none, ring, regular, small-world), or following every
//! delivered `Hi` / `Bye` (the `-s` switching variant of a structure, `switching.rs`).

use super::Topology;
use crate::links::Links;
use crate::message::{Message, NodeId, Payload};

/// A named set of undirected links. `Hi` / `Bye` deliveries are ignored unless it was built
/// as a switching structure ([`crate::Switching`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedTopology {
    name: String,
    links: Links,
    /// Whether delivered `Hi` / `Bye` add and remove links.
    follows_links: bool,
}

impl FixedTopology {
    /// A fixed topology called `name` with `links`.
    pub fn new(name: String, links: Links) -> FixedTopology {
        FixedTopology {
            name,
            links,
            follows_links: false,
        }
    }

    /// A topology called `name` with `links` that follows every delivered `Hi` / `Bye`.
    pub(crate) fn following(name: String, links: Links) -> FixedTopology {
        FixedTopology {
            name,
            links,
            follows_links: true,
        }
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

    fn degree(&self, robot: NodeId) -> usize {
        self.links.degree(robot)
    }

    fn for_each_neighbour(&self, robot: NodeId, f: &mut dyn FnMut(NodeId)) {
        self.links.neighbours(robot).iter().for_each(|&m| f(m));
    }

    fn is_linked(&self, a: NodeId, b: NodeId) -> bool {
        self.links.contains(a, b)
    }

    fn links_held(&self) -> u64 {
        self.links.count()
    }

    fn apply_link(&mut self, msg: &Message) {
        if !self.follows_links
            || (msg.from as usize) >= self.links.n()
            || (msg.to as usize) >= self.links.n()
        {
            return;
        }
        match msg.payload {
            Payload::Hi => {
                self.links.add(msg.from, msg.to);
            }
            Payload::Bye => {
                self.links.remove(msg.from, msg.to);
            }
            _ => {}
        }
    }
}
