//! The `ring` topology: robot `i` linked to `i - 1` and `i + 1` (mod n).

use super::FixedTopology;
use crate::links::Links;
use crate::message::NodeId;

/// The ring links: `i`–`i+1 mod n` for every `i`. Degree 2 for `n >= 3`; `n = 2` gives a
/// single link; `n <= 1` gives none.
pub(crate) fn ring_links(n: usize) -> Links {
    let mut links = Links::new(n);
    for i in 0..n {
        links.add(i as NodeId, ((i + 1) % n) as NodeId);
    }
    links
}

/// The `ring` topology on `n` robots.
pub(crate) fn ring(n: usize) -> FixedTopology {
    FixedTopology::new("ring".to_string(), ring_links(n))
}
