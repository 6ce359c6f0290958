//! The switching variant of a structure (MODEL.md §1.5 "-S", §3.4): the base structure's links
//! held explicitly, changed by every delivered `Hi` / `Bye`. A robot that arrives in a new
//! region says "bye" over all its links and "hi" to robots of its new region (the allocation
//! model chooses whom); receivers do not trim. The links are stored as an explicit set, so a
//! switching `full` over n robots holds up to n(n-1)/2 links: [`MAX_SWITCHING_ROBOTS`].

use super::{FixedTopology, Topology};
use crate::error::CommsError;
use crate::links::Links;
use crate::message::NodeId;

/// The largest team a switching structure is built for (its links are explicit).
pub const MAX_SWITCHING_ROBOTS: usize = 5_000;

/// The switching variant of a structure: a [`FixedTopology`] that follows every delivered
/// `Hi` / `Bye`.
pub struct Switching;

impl Switching {
    /// The switching variant of `base` (its current links, its name).
    pub fn from_base(base: &dyn Topology) -> Result<FixedTopology, CommsError> {
        let n = base.n();
        if n > MAX_SWITCHING_ROBOTS {
            return Err(CommsError::InvalidParam {
                key: "robots",
                value: n.to_string(),
                allowed: "at most 5000 robots for a switching structure (its links are explicit)",
            });
        }
        let mut links = Links::new(n);
        for a in 0..n as NodeId {
            base.for_each_neighbour(a, &mut |b| {
                if a < b {
                    links.add(a, b);
                }
            });
        }
        Ok(FixedTopology::following(base.name(), links))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::{Message, Payload};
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
