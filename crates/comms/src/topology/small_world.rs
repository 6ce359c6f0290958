//! The `small-world:P` topology: Watts–Strogatz rewiring of the degree-2 ring.
//!
//! Start from the ring (`i`–`i+1 mod n`). For each ring edge in order `i = 0..n`, with
//! probability `P` its far end `i+1` is replaced by a robot chosen uniformly among those
//! not linked to `i` (and not `i`); if there is none, the edge is kept. The number of links
//! is preserved (`n` for `n >= 3`). A rewiring that leaves the swarm disconnected is
//! redrawn, from the same seeded generator, at most 100 times in all; after that
//! [`build`](crate::build) returns [`CommsError::NotConnected`]. Note that with degree 2,
//! a rewiring cuts the ring into about `n·P` paths joined by random links, which is
//! connected with a probability of roughly `sqrt(π / (2 n P))` only (about 3% per draw for
//! `n·P = 2000`), so for very large `n·P` the error becomes possible.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::FixedTopology;
use super::ring::ring_links;
use crate::error::CommsError;
use crate::links::Links;
use crate::message::NodeId;
use crate::spec::TopologySpec;

/// The most draws tried before giving up on finding a connected rewiring.
pub(crate) const MAX_DRAWS: u32 = 100;

/// Rejection-sampling attempts before falling back to an exact scan of non-neighbours.
const REJECTION_TRIES: u32 = 64;

/// The small-world links on `n` robots with rewiring probability `p`, from `seed`.
pub(crate) fn small_world_links(n: usize, p: f64, seed: u64) -> Result<Links, CommsError> {
    small_world_links_within(n, p, seed, MAX_DRAWS)
}

/// As [`small_world_links`], with at most `max_draws` draws.
pub(crate) fn small_world_links_within(
    n: usize,
    p: f64,
    seed: u64,
    max_draws: u32,
) -> Result<Links, CommsError> {
    if !(0.0..=1.0).contains(&p) {
        return Err(CommsError::InvalidTopology {
            given: TopologySpec::SmallWorld(p).to_string(),
            allowed: "P must be a number in [0, 1] (small-world[:P])",
        });
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    for _ in 0..max_draws {
        let links = draw(n, p, &mut rng);
        if links.is_connected() {
            return Ok(links);
        }
    }
    Err(CommsError::NotConnected {
        p,
        n,
        draws: max_draws,
    })
}

/// The `small-world:P` topology on `n` robots.
pub(crate) fn small_world(n: usize, p: f64, seed: u64) -> Result<FixedTopology, CommsError> {
    Ok(FixedTopology::new(
        TopologySpec::SmallWorld(p).to_string(),
        small_world_links(n, p, seed)?,
    ))
}

fn draw(n: usize, p: f64, rng: &mut Pcg64Mcg) -> Links {
    let mut links = ring_links(n);
    if n < 4 {
        // The ring is already complete: no non-neighbour to rewire to.
        return links;
    }
    for i in 0..n {
        let a = i as NodeId;
        let b = ((i + 1) % n) as NodeId;
        if !rng.random_bool(p) {
            continue;
        }
        if let Some(c) = pick_non_neighbour(&links, a, rng) {
            links.remove(a, b);
            links.add(a, c);
        }
    }
    links
}

/// A robot chosen uniformly among those not linked to `a` (and not `a`), if any.
fn pick_non_neighbour(links: &Links, a: NodeId, rng: &mut Pcg64Mcg) -> Option<NodeId> {
    let n = links.n() as NodeId;
    let free = (n as usize) - 1 - links.degree(a);
    if free == 0 {
        return None;
    }
    for _ in 0..REJECTION_TRIES {
        let c = rng.random_range(0..n);
        if c != a && !links.contains(a, c) {
            return Some(c);
        }
    }
    let k = rng.random_range(0..free as NodeId);
    (0..n)
        .filter(|&c| c != a && !links.contains(a, c))
        .nth(k as usize)
}
