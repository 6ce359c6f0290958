//! The crate's error type: every error names the offending key and what is allowed.

use thiserror::Error;

/// Errors from building media and topologies or parsing their configuration.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CommsError {
    /// A topology name that is not one of the known ones.
    #[error("unknown topology \"{given}\"; allowed: {}", crate::TopologySpec::NAMES.join(", "))]
    UnknownTopology {
        /// The text that was given.
        given: String,
    },
    /// A known topology with an invalid parameter (`regular:0`, `small-world:1.5`, ...).
    #[error("invalid topology \"{given}\": {allowed}")]
    InvalidTopology {
        /// The text that was given.
        given: String,
        /// What is allowed instead.
        allowed: &'static str,
    },
    /// A numeric parameter outside its allowed range.
    #[error("invalid `{key}` = {value}; allowed: {allowed}")]
    InvalidParam {
        /// The configuration key, e.g. `comms.loss` or `gama.lambda`.
        key: &'static str,
        /// The value that was given, as text.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// `regular:K` asked for more links per robot than there are other robots.
    #[error("topology regular:{k} on {n} robots: K must be at most n - 1 = {max}")]
    RegularTooDense {
        /// The requested degree.
        k: u32,
        /// The number of robots.
        n: usize,
        /// The largest allowed degree (`n - 1`, saturating at 0).
        max: usize,
    },
    /// No connected small-world rewiring was found within the allowed number of draws.
    #[error(
        "topology small-world:{p} on {n} robots: no connected rewiring in {draws} draws; allowed: a lower P (or another seed)"
    )]
    NotConnected {
        /// The rewiring probability.
        p: f64,
        /// The number of robots.
        n: usize,
        /// How many draws were tried.
        draws: u32,
    },
    /// More robots than a [`crate::NodeId`] can address.
    #[error("invalid `n` = {n}; allowed: at most {max} robots")]
    TooManyRobots {
        /// The number of robots asked for.
        n: usize,
        /// The largest number allowed.
        max: u64,
    },
}

/// Checks that `n` robots can be addressed by a [`crate::NodeId`].
pub(crate) fn check_n(n: usize) -> Result<(), CommsError> {
    let max = u64::from(crate::NodeId::MAX);
    if n as u64 > max {
        return Err(CommsError::TooManyRobots { n, max });
    }
    Ok(())
}
