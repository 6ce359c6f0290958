//! The switching variant of a structure (MODEL.md §1.5 "-S", §3.4): the base structure's links
//! held explicitly, changed by every delivered `Hi` / `Bye`. A robot that arrives in a new
//! region says "bye" over all its links and "hi" to robots of its new region (the allocation
//! model chooses whom); receivers do not trim. The links are stored as an explicit set, so a
//! switching `full` over n robots holds up to n(n-1)/2 links: [`MAX_SWITCHING_ROBOTS`].

use super::Topology;
use crate::error::CommsError;
use crate::links::Links;
use crate::message::{Message, Payload, RobotIndex};

/// The largest team a switching structure is built for (its links are explicit).
pub const MAX_SWITCHING_ROBOTS: usize = 5_000;

/// A structure whose links change with delivered `Hi` / `Bye`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Switching {
    name: String,
    links: Links,
}

impl Switching {
    /// The switching variant of `base` (its current links, its name).
    pub fn from_base(base: &dyn Topology) -> Result<Switching, CommsError> {
        let n = base.n();
        if n > MAX_SWITCHING_ROBOTS {
            return Err(CommsError::InvalidParam {
                key: "robots",
                value: n.to_string(),
                allowed: "at most 5000 robots for a switching structure (its links are explicit)",
            });
        }
        let mut links = Links::new(n);
        for a in 0..n as RobotIndex {
            base.for_each_neighbour(a, &mut |b| {
                if a < b {
                    links.add(a, b);
                }
            });
        }
        Ok(Switching {
            name: base.name(),
            links,
        })
    }
}

impl Topology for Switching {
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

    fn apply_link(&mut self, msg: &Message) {
        if (msg.from as usize) >= self.links.n() || (msg.to as usize) >= self.links.n() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topology::ring;

    #[test]
    fn a_switching_ring_starts_as_the_ring_and_follows_hi_and_bye() {
        let base = ring(6);
        let mut s = Switching::from_base(&base).expect("switching");
        assert_eq!(s.links_held(), 6);
        assert!(s.is_linked(0, 1) && s.is_linked(0, 5));
        s.apply_link(&Message {
            from: 0,
            to: 1,
            payload: Payload::Bye,
        });
        s.apply_link(&Message {
            from: 0,
            to: 3,
            payload: Payload::Hi,
        });
        assert!(!s.is_linked(0, 1) && s.is_linked(3, 0));
        assert_eq!(s.degree(0), 2);
        assert_eq!(s.name(), "ring");
    }
}
