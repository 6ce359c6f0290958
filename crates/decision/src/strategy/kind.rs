//! `StrategyKind`: the strategy names, parsing them, and the unknown-name error.

use std::fmt;
use std::str::FromStr;

/// The eight strategies. Serialised as their kebab-case names ("m-2011", ...).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Deserialize, serde::Serialize,
)]
#[serde(try_from = "String", into = "&'static str")]
pub enum StrategyKind {
    /// `always`: always partition, never give up.
    Always,
    /// `never`: never partition.
    Never,
    /// `m-2011`: Eq. 17; Eq. 18-19 with M = 1.
    M2011,
    /// `m-2013`: Eq. 17; threshold give-up.
    M2013,
    /// `m-sgu`: Eq. 17; Eq. 18-19 with static M = 5; abandons everywhere.
    MSgu,
    /// `m-agu`: Eq. 17; Eq. 18-19 with adaptive M (Eq. 20); abandons everywhere.
    MAgu,
    /// `greedy`: lower estimate with probability 1 - eps; threshold give-up.
    Greedy,
    /// `oracle`: knows the true cache delay; m-agu give-up.
    Oracle,
}

impl StrategyKind {
    /// All kinds, in declaration order.
    pub const ALL: [StrategyKind; 8] = [
        StrategyKind::Always,
        StrategyKind::Never,
        StrategyKind::M2011,
        StrategyKind::M2013,
        StrategyKind::MSgu,
        StrategyKind::MAgu,
        StrategyKind::Greedy,
        StrategyKind::Oracle,
    ];

    /// The name used in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::Always => "always",
            StrategyKind::Never => "never",
            StrategyKind::M2011 => "m-2011",
            StrategyKind::M2013 => "m-2013",
            StrategyKind::MSgu => "m-sgu",
            StrategyKind::MAgu => "m-agu",
            StrategyKind::Greedy => "greedy",
            StrategyKind::Oracle => "oracle",
        }
    }

    /// The allowed names, comma-separated, for error messages.
    pub fn allowed() -> String {
        StrategyKind::ALL.map(StrategyKind::name).join(", ")
    }
}

impl fmt::Display for StrategyKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A strategy name that is not one of [`StrategyKind::ALL`]'s names.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown strategy \"{0}\"; allowed: {allowed}", allowed = StrategyKind::allowed())]
pub struct UnknownStrategy(pub String);

impl FromStr for StrategyKind {
    type Err = UnknownStrategy;

    /// Exact (case-sensitive) match on [`StrategyKind::name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StrategyKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownStrategy(s.to_owned()))
    }
}

impl TryFrom<String> for StrategyKind {
    type Error = UnknownStrategy;

    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<StrategyKind> for &'static str {
    fn from(k: StrategyKind) -> Self {
        k.name()
    }
}
