//! Which strategy an episode runs: a built-in one by kind, or a user crate's by its factory.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use super::{Strategy, StrategyKind, UnknownStrategy, build};
use crate::DecisionParams;
use crate::allocation::{AllocationFactory, AllocationKind, AllocationSetup, AllocationStrategy};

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
    /// A task-allocation strategy (MODEL.md §3.4): it moves robots between rooms; inside a
    /// room the robots forage without partitioning.
    Allocation(AllocationKind),
    /// A task-allocation strategy from outside forage.
    AllocationCustom(Arc<dyn AllocationFactory>),
}

impl StrategySpec {
    /// The name (a built-in's canonical name, or the factory's).
    pub fn name(&self) -> &str {
        match self {
            StrategySpec::Builtin(k) => k.name(),
            StrategySpec::Custom(f) => f.name(),
            StrategySpec::Allocation(k) => k.name(),
            StrategySpec::AllocationCustom(f) => f.name(),
        }
    }

    /// The built-in allocation kind, or `None` for a task-partitioning or a user's strategy.
    pub fn allocation(&self) -> Option<AllocationKind> {
        match self {
            StrategySpec::Allocation(k) => Some(*k),
            _ => None,
        }
    }

    /// Whether this is a task-allocation strategy (built in or a user's).
    pub fn is_allocation(&self) -> bool {
        matches!(
            self,
            StrategySpec::Allocation(_) | StrategySpec::AllocationCustom(_)
        )
    }

    /// The task-allocation strategy, built with `setup`'s constants (`None` for a
    /// task-partitioning strategy).
    pub fn build_allocation(
        &self,
        setup: &AllocationSetup<'_>,
    ) -> Option<Box<dyn AllocationStrategy>> {
        match self {
            StrategySpec::Allocation(k) => Some(k.build(setup)),
            StrategySpec::AllocationCustom(f) => Some(f.build(setup)),
            _ => None,
        }
    }

    /// The built-in kind, or `None` for a custom strategy.
    pub fn builtin(&self) -> Option<StrategyKind> {
        match self {
            StrategySpec::Builtin(k) => Some(*k),
            StrategySpec::Custom(_)
            | StrategySpec::Allocation(_)
            | StrategySpec::AllocationCustom(_) => None,
        }
    }

    /// Builds the strategy with `params`' constants. For an allocation strategy this is the
    /// foraging cycle inside a room, which never partitions: `never`'s decisions (the
    /// allocation episode takes no P? or G? decision from it).
    pub fn build(&self, params: &DecisionParams) -> Box<dyn Strategy> {
        match self {
            StrategySpec::Builtin(k) => build(*k, params),
            StrategySpec::Custom(f) => f.build(params),
            StrategySpec::Allocation(_) | StrategySpec::AllocationCustom(_) => {
                build(StrategyKind::Never, params)
            }
        }
    }
}

impl PartialEq for StrategySpec {
    fn eq(&self, other: &StrategySpec) -> bool {
        match (self, other) {
            (StrategySpec::Builtin(a), StrategySpec::Builtin(b)) => a == b,
            (StrategySpec::Custom(a), StrategySpec::Custom(b)) => a.name() == b.name(),
            (StrategySpec::Allocation(a), StrategySpec::Allocation(b)) => a == b,
            (StrategySpec::AllocationCustom(a), StrategySpec::AllocationCustom(b)) => {
                a.name() == b.name()
            }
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

impl From<AllocationKind> for StrategySpec {
    fn from(k: AllocationKind) -> StrategySpec {
        StrategySpec::Allocation(k)
    }
}

/// Parses a built-in strategy's name, of either model (custom ones are resolved by their front
/// end; whether the strategy fits the scenario's model is the episode's check).
impl FromStr for StrategySpec {
    type Err = UnknownStrategy;

    fn from_str(s: &str) -> Result<StrategySpec, UnknownStrategy> {
        match s.parse::<AllocationKind>() {
            Ok(k) => Ok(StrategySpec::Allocation(k)),
            Err(_) => s.parse::<StrategyKind>().map(StrategySpec::Builtin),
        }
    }
}

impl fmt::Display for StrategySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
