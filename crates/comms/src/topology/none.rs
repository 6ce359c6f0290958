//! The `none` topology: no links at all, so nobody hears anybody.

use super::FixedTopology;
use crate::links::Links;

/// `n` robots with no links.
pub(crate) fn none(n: usize) -> FixedTopology {
    FixedTopology::new("none".to_string(), Links::new(n))
}
