//! The topology spec: a topology's name and parameter as written in a scenario
//! (`"ring"`, `"regular:3"`, `"small-world:0.2"`, ...), parsed and displayed canonically.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::CommsError;
use crate::topology::TopologyFactory;

/// Which topology to build, with its parameter. Serialized as its canonical name.
///
/// The built-in ones parse from their names; [`Custom`](TopologySpec::Custom) is a user
/// crate's topology, made by its factory (two custom specs are equal when their names are).
#[derive(Clone, Debug)]
pub enum TopologySpec {
    /// `none`: no links.
    None,
    /// `ring`: robot `i` linked to `i ± 1 mod n`.
    Ring,
    /// `regular:K`: every robot linked to `K >= 1` others (circulant construction).
    Regular(u32),
    /// `small-world[:P]`: the ring with each link rewired with probability `P` in `[0, 1]`
    /// (default 0.2), redrawn until connected.
    SmallWorld(f64),
    /// `full`: everyone linked to everyone.
    Full,
    /// `gama`: adaptive; each robot changes its own degree.
    Gama,
    /// A topology from outside forage, named and built by its factory.
    Custom(Arc<dyn TopologyFactory>),
}

impl PartialEq for TopologySpec {
    fn eq(&self, other: &TopologySpec) -> bool {
        use TopologySpec::*;
        match (self, other) {
            (None, None) | (Ring, Ring) | (Full, Full) | (Gama, Gama) => true,
            (Regular(a), Regular(b)) => a == b,
            (SmallWorld(a), SmallWorld(b)) => a == b,
            (Custom(a), Custom(b)) => a.name() == b.name(),
            _ => false,
        }
    }
}

impl TopologySpec {
    /// The default rewiring probability of `small-world`.
    pub const DEFAULT_SMALL_WORLD_P: f64 = 0.2;

    /// The structures as they are written, with their parameters' forms.
    pub const NAMES: [&'static str; 6] = [
        "none",
        "ring",
        "regular:K",
        "small-world[:P]",
        "full",
        "gama",
    ];
}

impl FromStr for TopologySpec {
    type Err = CommsError;

    fn from_str(s: &str) -> Result<TopologySpec, CommsError> {
        let t = s.trim();
        let (name, arg) = match t.split_once(':') {
            Some((name, arg)) => (name, Some(arg)),
            None => (t, None),
        };
        let invalid = |allowed| CommsError::InvalidTopology {
            given: s.to_string(),
            allowed,
        };
        match (name, arg) {
            ("none", None) => Ok(TopologySpec::None),
            ("ring", None) => Ok(TopologySpec::Ring),
            ("full", None) => Ok(TopologySpec::Full),
            ("gama", None) => Ok(TopologySpec::Gama),
            ("regular", arg) => {
                const ALLOWED: &str = "K must be an integer >= 1 (regular:K)";
                match arg.map(|a| a.trim().parse::<u32>()) {
                    Some(Ok(k)) if k >= 1 => Ok(TopologySpec::Regular(k)),
                    _ => Err(invalid(ALLOWED)),
                }
            }
            ("small-world", None) => Ok(TopologySpec::SmallWorld(Self::DEFAULT_SMALL_WORLD_P)),
            ("small-world", Some(arg)) => {
                const ALLOWED: &str = "P must be a number in [0, 1] (small-world[:P])";
                match arg.trim().parse::<f64>() {
                    Ok(p) if (0.0..=1.0).contains(&p) => Ok(TopologySpec::SmallWorld(p)),
                    _ => Err(invalid(ALLOWED)),
                }
            }
            _ => Err(CommsError::UnknownTopology {
                given: s.to_string(),
            }),
        }
    }
}

impl fmt::Display for TopologySpec {
    /// The canonical name; `small-world` always carries its `:P`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TopologySpec::None => f.write_str("none"),
            TopologySpec::Ring => f.write_str("ring"),
            TopologySpec::Regular(k) => write!(f, "regular:{k}"),
            TopologySpec::SmallWorld(p) => write!(f, "small-world:{p}"),
            TopologySpec::Full => f.write_str("full"),
            TopologySpec::Gama => f.write_str("gama"),
            TopologySpec::Custom(factory) => f.write_str(&factory.name()),
        }
    }
}

impl Serialize for TopologySpec {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for TopologySpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<TopologySpec, D::Error> {
        let s = String::deserialize(deserializer)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests;
