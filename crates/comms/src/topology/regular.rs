//! The `regular:K` topology: a circulant graph where every robot has K links.
//!
//! Construction on `n` robots (requires `1 <= K <= n - 1`):
//! * robot `i` is linked to `i ± 1, …, i ± ⌊K/2⌋` (mod n);
//! * for odd `K` and even `n`, also to the "opposite" robot `i + n/2`: every degree is `K`;
//! * for odd `K` and odd `n`, `n·K` is odd so no K-regular graph exists. The nearest
//!   construction is used: the even circulant part above plus the matching
//!   `i`–`i + (n-1)/2` for `i in 0..(n-1)/2`, which covers every robot but the last.
//!   Robots `0..n-1` have degree `K`; robot `n - 1` has degree `K - 1`.

use super::FixedTopology;
use crate::error::CommsError;
use crate::links::Links;
use crate::message::NodeId;
use crate::spec::TopologySpec;

/// The `regular:K` links on `n` robots (see the module docs for odd `K` with odd `n`).
pub(crate) fn regular_links(n: usize, k: u32) -> Result<Links, CommsError> {
    if k == 0 {
        return Err(CommsError::InvalidTopology {
            given: TopologySpec::Regular(k).to_string(),
            allowed: "K must be an integer >= 1 (regular:K)",
        });
    }
    let max = n.saturating_sub(1);
    if k as usize > max {
        return Err(CommsError::RegularTooDense { k, n, max });
    }
    let mut links = Links::new(n);
    let half = (k / 2) as usize;
    for i in 0..n {
        for d in 1..=half {
            links.add(i as NodeId, ((i + d) % n) as NodeId);
        }
    }
    if k % 2 == 1 {
        if n.is_multiple_of(2) {
            for i in 0..n / 2 {
                links.add(i as NodeId, (i + n / 2) as NodeId);
            }
        } else {
            let m = (n - 1) / 2;
            for i in 0..m {
                links.add(i as NodeId, (i + m) as NodeId);
            }
        }
    }
    Ok(links)
}

/// The `regular:K` topology on `n` robots.
pub(crate) fn regular(n: usize, k: u32) -> Result<FixedTopology, CommsError> {
    Ok(FixedTopology::new(
        TopologySpec::Regular(k).to_string(),
        regular_links(n, k)?,
    ))
}
