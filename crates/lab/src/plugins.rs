//! A user crate's strategies (task-partitioning and task-allocation ones) and topologies, by
//! name: what a sweep grid's names resolve to besides forage's own. (A user crate's model is
//! added to core's model table, `forage_core::model::register`.)
//!
//! ```
//! # use forage_lab::plugins::Plugins;
//! let plugins = Plugins::new();
//! assert_eq!(plugins.strategy("m-agu").unwrap().name(), "m-agu");
//! assert_eq!(plugins.topology("small-world").unwrap().to_string(), "small-world:0.2");
//! ```

use std::fmt;
use std::sync::Arc;

use forage_comms::{TopologyFactory, TopologySpec};
use forage_decision::allocation::AllocationFactory;
use forage_decision::{AllocationKind, StrategyFactory, StrategyKind, StrategySpec};

/// Custom strategies and topologies, in the order they were added. Names are unique, never a
/// built-in's, and free of commas (they are `episodes.csv` fields).
#[derive(Clone, Default)]
pub struct Plugins {
    strategies: Vec<Arc<dyn StrategyFactory>>,
    allocation_strategies: Vec<Arc<dyn AllocationFactory>>,
    topologies: Vec<Arc<dyn TopologyFactory>>,
}

/// A plugin that cannot be added: its name is taken or not a valid field.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("plugin {kind} `{name}`: {reason}")]
pub struct PluginError {
    /// `strategy` or `topology`.
    pub kind: &'static str,
    /// The name given.
    pub name: String,
    /// Why it is refused.
    pub reason: &'static str,
}

impl Plugins {
    /// No plugins: only forage's own strategies and topologies.
    pub fn new() -> Plugins {
        Plugins::default()
    }

    /// Adds a task-partitioning strategy. Refused: an empty name, one with a comma, quote or
    /// line break, a built-in's name (of either model), a name already added.
    pub fn add_strategy(&mut self, f: impl StrategyFactory + 'static) -> Result<(), PluginError> {
        self.check_strategy_name(f.name())?;
        self.strategies.push(Arc::new(f));
        Ok(())
    }

    /// Adds a task-allocation strategy, with the same rules as
    /// [`add_strategy`](Plugins::add_strategy) (the two kinds share one set of names).
    pub fn add_allocation_strategy(
        &mut self,
        f: impl AllocationFactory + 'static,
    ) -> Result<(), PluginError> {
        self.check_strategy_name(f.name())?;
        self.allocation_strategies.push(Arc::new(f));
        Ok(())
    }

    /// The rules of a new strategy's name, of either kind (one set of names for both).
    fn check_strategy_name(&self, name: &str) -> Result<(), PluginError> {
        check_name("strategy", name, builtin_strategy(name), self.taken(name))
    }

    /// Whether a plugin strategy of either kind has this name.
    fn taken(&self, name: &str) -> bool {
        self.strategies.iter().any(|s| s.name() == name)
            || self.allocation_strategies.iter().any(|s| s.name() == name)
    }

    /// Adds a topology, with the same rules as [`add_strategy`](Plugins::add_strategy)
    /// (a built-in's name, with or without a parameter, is refused).
    pub fn add_topology(&mut self, f: impl TopologyFactory + 'static) -> Result<(), PluginError> {
        let name = f.name();
        let base = name.split(':').next().unwrap_or_default();
        // forage's structures by their names without parameters (comms' one list of them).
        let builtin = TopologySpec::NAMES
            .iter()
            .any(|n| n.split([':', '[']).next() == Some(base));
        let taken = self.topologies.iter().any(|t| t.name() == name);
        check_name("topology", &name, builtin, taken)?;
        self.topologies.push(Arc::new(f));
        Ok(())
    }

    /// The strategy named `name` (of either model): a plugin's, else a built-in one. The
    /// error lists both.
    pub fn strategy(&self, name: &str) -> Result<StrategySpec, String> {
        if let Some(f) = self.strategies.iter().find(|s| s.name() == name) {
            return Ok(StrategySpec::Custom(f.clone()));
        }
        if let Some(f) = self.allocation_strategies.iter().find(|s| s.name() == name) {
            return Ok(StrategySpec::AllocationCustom(f.clone()));
        }
        name.parse::<StrategySpec>().map_err(|e| {
            let mut msg = e.to_string();
            for s in self.strategy_names() {
                msg.push_str(", ");
                msg.push_str(s);
            }
            msg
        })
    }

    /// The plugin strategies' names, task-partitioning ones first.
    fn strategy_names(&self) -> impl Iterator<Item = &str> {
        self.strategies
            .iter()
            .map(|s| s.name())
            .chain(self.allocation_strategies.iter().map(|s| s.name()))
    }

    /// The topology named `name`: a plugin's, else a built-in one (with its parameter).
    pub fn topology(&self, name: &str) -> Result<TopologySpec, String> {
        if let Some(f) = self.topologies.iter().find(|t| t.name() == name) {
            return Ok(TopologySpec::Custom(f.clone()));
        }
        name.parse::<TopologySpec>().map_err(|e| {
            let names: Vec<String> = self.topologies.iter().map(|t| t.name()).collect();
            if names.is_empty() {
                e.to_string()
            } else {
                format!("{e} (plugins: {})", names.join(", "))
            }
        })
    }

    /// Whether no plugin was added.
    pub fn is_empty(&self) -> bool {
        self.strategies.is_empty()
            && self.allocation_strategies.is_empty()
            && self.topologies.is_empty()
    }
}

/// Whether `name` is one of forage's strategies, of either model.
fn builtin_strategy(name: &str) -> bool {
    name.parse::<StrategyKind>().is_ok() || name.parse::<AllocationKind>().is_ok()
}

fn check_name(
    kind: &'static str,
    name: &str,
    builtin: bool,
    taken: bool,
) -> Result<(), PluginError> {
    let reason = if name.trim().is_empty() {
        Some("the name is empty")
    } else if name.contains([',', '"', '\n', '\r']) {
        Some("a name may not hold a comma, a quote or a line break (it is a CSV field)")
    } else if builtin {
        Some("the name is a built-in one")
    } else if taken {
        Some("a plugin of that name was already added")
    } else {
        None
    };
    match reason {
        Some(reason) => Err(PluginError {
            kind,
            name: name.to_string(),
            reason,
        }),
        None => Ok(()),
    }
}

impl fmt::Debug for Plugins {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s: Vec<&str> = self.strategy_names().collect();
        let t: Vec<String> = self.topologies.iter().map(|t| t.name()).collect();
        f.debug_struct("Plugins")
            .field("strategies", &s)
            .field("topologies", &t)
            .finish()
    }
}

/// Two registries are equal when they hold the same names in the same order.
impl PartialEq for Plugins {
    fn eq(&self, other: &Plugins) -> bool {
        format!("{self:?}") == format!("{other:?}")
    }
}

#[cfg(test)]
mod tests {
    use forage_comms::{CommsError, Topology, TopologyFactory};

    use super::Plugins;

    #[derive(Debug)]
    struct Named(&'static str);

    impl TopologyFactory for Named {
        fn name(&self) -> String {
            self.0.to_string()
        }
        fn build(&self, _n: usize, _seed: u64) -> Result<Box<dyn Topology>, CommsError> {
            Err(CommsError::UnknownTopology {
                given: self.0.to_string(),
            })
        }
    }

    /// A plugin topology may not take a built-in's name, with or without a parameter (the
    /// names come from comms' one list); any other name is added once.
    #[test]
    fn a_plugin_topology_may_not_take_a_builtin_name() {
        let mut p = Plugins::new();
        for taken in [
            "none",
            "ring",
            "regular:5",
            "small-world:0.3",
            "full",
            "gama",
        ] {
            assert!(p.add_topology(Named(taken)).is_err(), "{taken}");
        }
        assert!(p.add_topology(Named("star")).is_ok());
        assert!(p.add_topology(Named("star")).is_err(), "added twice");
    }
}
