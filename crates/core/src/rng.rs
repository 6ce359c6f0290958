//! Seeds and random streams: one seed per episode, independent sub-streams per purpose and per robot.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// The random generator used everywhere in the simulation path.
pub type SimRng = Pcg64Mcg;

/// SplitMix64 finaliser: a well-mixed 64-bit hash of `x`.
pub fn mix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Combines a seed with a stream label (order-sensitive).
pub fn derive(seed: u64, label: u64) -> u64 {
    mix64(seed ^ mix64(label.wrapping_add(0x5851_F42D_4C95_7F2D)))
}

/// Hashes a string label (FNV-1a, then mixed), for seeds derived from names.
pub fn label_hash(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    mix64(h)
}

/// The seed of replicate `rep` of (challenge, team size): common to all strategies.
pub fn paired_seed(base: u64, scenario: &str, challenge: &str, robots: u32, rep: u64) -> u64 {
    derive(
        derive(
            derive(base, label_hash(scenario)),
            label_hash(challenge) ^ u64::from(robots),
        ),
        rep,
    )
}

/// Sub-stream labels of an episode.
pub mod stream {
    /// Initial positions, headings and estimates.
    pub const SETUP: u64 = 1;
    /// The topology's construction (small-world rewiring, gama choices).
    pub const TOPOLOGY: u64 = 2;
    /// Message loss.
    pub const MEDIUM: u64 = 3;
    /// Task allocation: the sources' production draws.
    pub const PRODUCTION: u64 = 4;
    /// Base of the per-robot dynamics streams (robot i uses ROBOT + i).
    pub const ROBOT: u64 = 1 << 32;
    /// Base of the per-robot give-up streams of the per-look reading (robot i uses
    /// GIVE_UP + i), so that a give-up draw never shifts a robot's dynamics stream.
    pub const GIVE_UP: u64 = 2 << 32;
    /// Task allocation: base of the per-robot decision streams (robot i uses DECIDE + i), so
    /// that a T? draw never shifts a robot's dynamics stream.
    pub const DECIDE: u64 = 3 << 32;
}

/// A generator for one stream of one episode.
pub fn stream_rng(seed: u64, label: u64) -> SimRng {
    SimRng::seed_from_u64(derive(seed, label))
}
