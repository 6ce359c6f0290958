//! Which strategy an episode runs: a built-in one by kind, or a user crate's by its factory.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use super::{Strategy, StrategyKind, UnknownStrategy, build};
use crate::DecisionParams;

/// Makes a user-defined strategy: the plugin point for a strategy that is not built into
/// forage ([`StrategySpec::Custom`]). The strategy must be deterministic (no RNG of its
/// own: the episode draws every random number).
pub trait StrategyFactory: Send + Sync + fmt::Debug {
    /// The strategy's name, as it appears in result files (must not contain a comma).
    fn name(&self) -> &str;

    /// Builds the strategy with the scenario's decision constants.
    fn build(&self, params: &DecisionParams) -> Box<dyn Strategy>;
}

/// A strategy to run: built in, or made by a user's factory. Two custom specs are equal when
/// their names are.
#[derive(Clone, Debug)]
pub enum StrategySpec {
    /// One of forage's strategies.
    Builtin(StrategyKind),
    /// A strategy from outside forage.
    Custom(Arc<dyn StrategyFactory>),
}

impl StrategySpec {
    /// The name (a built-in's canonical name, or the factory's).
    pub fn name(&self) -> &str {
        match self {
            StrategySpec::Builtin(k) => k.name(),
            StrategySpec::Custom(f) => f.name(),
        }
    }

    /// The built-in kind, or `None` for a custom strategy.
    pub fn builtin(&self) -> Option<StrategyKind> {
        match self {
            StrategySpec::Builtin(k) => Some(*k),
            StrategySpec::Custom(_) => None,
        }
    }

    /// Builds the strategy with `params`' constants.
    pub fn build(&self, params: &DecisionParams) -> Box<dyn Strategy> {
        match self {
            StrategySpec::Builtin(k) => build(*k, params),
            StrategySpec::Custom(f) => f.build(params),
        }
    }
}

impl PartialEq for StrategySpec {
    fn eq(&self, other: &StrategySpec) -> bool {
        match (self, other) {
            (StrategySpec::Builtin(a), StrategySpec::Builtin(b)) => a == b,
            (StrategySpec::Custom(a), StrategySpec::Custom(b)) => a.name() == b.name(),
            _ => false,
        }
    }
}

impl PartialEq<StrategyKind> for StrategySpec {
    fn eq(&self, other: &StrategyKind) -> bool {
        self.builtin() == Some(*other)
    }
}

impl From<StrategyKind> for StrategySpec {
    fn from(k: StrategyKind) -> StrategySpec {
        StrategySpec::Builtin(k)
    }
}

/// Parses a built-in strategy's name (custom ones are resolved by their front end).
impl FromStr for StrategySpec {
    type Err = UnknownStrategy;

    fn from_str(s: &str) -> Result<StrategySpec, UnknownStrategy> {
        s.parse::<StrategyKind>().map(StrategySpec::Builtin)
    }
}

impl fmt::Display for StrategySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
