//! The models by name: the one table that maps a scenario's `model` to the model that runs it.
//! forage's two models are in it from the start; a user crate adds its own with
//! [`register`] (once, before it loads a scenario that names it), and the scenario, the
//! episode and the sweep then treat it as they treat the built-in ones.
//!
//! ```
//! use forage_core::model::{factory, names};
//! use forage_core::scenario::ModelKind;
//! assert_eq!(names(), vec!["partition", "allocation"]);
//! assert_eq!(factory(ModelKind::ALLOCATION).name, "allocation");
//! ```

use std::any::TypeId;
use std::sync::{LazyLock, PoisonError, RwLock};

use super::Model;
use super::allocation::AllocationModel;
use super::partition::Partition;
use crate::arena::Arena;
pub use crate::catalog::StrategyFamily;
use crate::episode::{Episode, EpisodeConfig};
use crate::error::CoreError;
use crate::scenario::{ModelKind, Scenario};

/// A model's entry: its name, what its scenarios hold, how its arena is built and how an
/// episode of it is made.
#[derive(Clone, Copy, Debug)]
pub struct Factory {
    /// The name a scenario's `model` gives.
    pub name: &'static str,
    /// The strategies it runs.
    pub strategies: StrategyFamily,
    /// The scenario sections only this model reads (`allocation`); an override of another
    /// model's section is refused.
    pub sections: &'static [&'static str],
    /// The model's arena for a team.
    pub arena: fn(&Scenario, u32) -> Result<Arena, CoreError>,
    /// An episode of the model.
    pub episode: fn(EpisodeConfig) -> Result<Episode, CoreError>,
    model: TypeId,
}

impl Factory {
    /// The entry of model `M`.
    pub fn of<M: Model>() -> Factory {
        Factory {
            name: M::NAME,
            strategies: M::STRATEGIES,
            sections: M::SECTIONS,
            arena: M::arena,
            episode: Episode::of_model::<M>,
            model: TypeId::of::<M>(),
        }
    }
}

/// The table, forage's models first.
static MODELS: LazyLock<RwLock<Vec<Factory>>> = LazyLock::new(|| {
    RwLock::new(vec![
        Factory::of::<Partition>(),
        Factory::of::<AllocationModel>(),
    ])
});

/// The entries now, forage's first (a poisoned lock still holds a whole table: entries are
/// only appended).
pub fn models() -> Vec<Factory> {
    MODELS
        .read()
        .unwrap_or_else(PoisonError::into_inner)
        .clone()
}

/// Adds model `M` under its [`Model::NAME`]. Adding the same model again does nothing; a name
/// another model holds, or one that is not lower-case letters, digits and `-`, is refused.
pub fn register<M: Model>() -> Result<(), CoreError> {
    let entry = Factory::of::<M>();
    let name_ok = !entry.name.is_empty()
        && entry
            .name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
    if !name_ok {
        return Err(CoreError::option(
            "model",
            format!("= {:?} is not a model name", entry.name),
            vec!["lower-case letters, digits and '-'".into()],
        ));
    }
    let mut models = MODELS.write().unwrap_or_else(PoisonError::into_inner);
    match models.iter().find(|m| m.name == entry.name) {
        Some(m) if m.model == entry.model => Ok(()),
        Some(_) => Err(CoreError::option(
            "model",
            format!("= {} is taken by another model", entry.name),
            vec!["a name no other model has".into()],
        )),
        None => {
            models.push(entry);
            crate::catalog::add(crate::catalog::Card {
                name: entry.name,
                strategies: entry.strategies,
                sections: entry.sections,
            });
            Ok(())
        }
    }
}

/// The names of the models, forage's first, then in the order they were added.
pub fn names() -> Vec<&'static str> {
    models().iter().map(|m| m.name).collect()
}

/// The entry of the model named `name`, if there is one.
pub fn lookup(name: &str) -> Option<Factory> {
    models().into_iter().find(|m| m.name == name)
}

impl Arena {
    /// Builds the arena of `scenario` for a team of `n` robots, as the model the scenario names
    /// builds it (here, so that `arena` needs nothing of the models); a scenario error when it
    /// does not fit (e.g. `arena.entrance_layout = "spread"` for too many path entrances).
    pub fn build(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
        (factory(scenario.model).arena)(scenario, n)
    }
}

impl ModelKind {
    /// The model's entry in the table.
    pub fn entry(self) -> Factory {
        factory(self)
    }
}

/// The entry of the model a scenario names (a [`ModelKind`] is only ever made from an entry's
/// name, and entries are never removed).
pub fn factory(kind: ModelKind) -> Factory {
    lookup(kind.name()).unwrap_or_else(Factory::of::<Partition>)
}

#[cfg(test)]
mod tests {
    use std::any::Any;

    use forage_comms::NoModel;
    use forage_decision::{Strategy, Task};

    use super::*;
    use crate::arena::Region;
    use crate::challenge::Schedule;
    use crate::model::{Controls, ModelView, Setup};
    use crate::robot::{Cycle, RobotId};

    /// A model that claims the name `N`, built on the partition arena.
    #[derive(Debug)]
    struct Named<const N: u8>;

    impl<const N: u8> Named<N> {
        const NAMES: [&'static str; 3] = ["partition", "Not A Name", "registry-test"];
    }

    impl<const N: u8> ModelView for Named<N> {
        fn name(&self) -> &'static str {
            Self::NAME
        }
        fn as_any(&self) -> &dyn Any {
            self
        }
        fn as_any_mut(&mut self) -> &mut dyn Any {
            self
        }
    }

    impl<const N: u8> Model for Named<N> {
        type Msg = NoModel;
        const NAME: &'static str = Self::NAMES[N as usize];
        const STRATEGIES: StrategyFamily = StrategyFamily::Partition;
        fn new(_setup: &Setup<'_>) -> Result<Self, CoreError> {
            Ok(Named)
        }
        fn arena(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
            Arena::build_partition(scenario, n)
        }
        fn start_region(&self, _scenario: &Scenario, _n: u32, _robot: RobotId) -> Region {
            Region(0)
        }
        fn first_task(&self, _region: Region, _strategy: &dyn Strategy) -> Task {
            Task::PS
        }
        fn controls(&self, _schedule: &Schedule, _t: u64, _per_look: bool) -> Controls {
            Controls {
                cycle: Cycle::Direct,
                cache_delay: 0,
                per_look_give_up: false,
            }
        }
    }

    /// The scenario's cards and the model table agree: every card has its model, with the same
    /// strategies and sections, forage's two first. (Other tests register models meanwhile: the
    /// table adds a model before its card, so the cards are read first.)
    #[test]
    fn every_card_has_its_model() {
        let cards = crate::catalog::cards();
        let models = models();
        for c in &cards {
            let m = models.iter().find(|m| m.name == c.name).expect("its model");
            assert_eq!(
                (c.strategies, c.sections),
                (m.strategies, m.sections),
                "{}",
                c.name
            );
        }
        assert_eq!(
            cards[..2],
            [crate::catalog::PARTITION, crate::catalog::ALLOCATION]
        );
        assert_eq!(names()[..2], ["partition", "allocation"]);
    }

    #[test]
    fn a_name_is_taken_once_and_must_be_a_name() {
        let e = register::<Named<0>>().expect_err("partition is forage's");
        assert!(e.to_string().contains("taken by another model"), "{e}");
        let e = register::<Named<1>>().expect_err("not a name");
        assert!(e.to_string().contains("not a model name"), "{e}");
        register::<Named<2>>().expect("a new name");
        register::<Named<2>>().expect("the same model again: nothing happens");
        assert_eq!(names()[..2], ["partition", "allocation"]);
        assert!(names().contains(&"registry-test"));
        assert_eq!(
            factory(ModelKind::ALLOCATION).strategies,
            StrategyFamily::Allocation
        );
        assert_eq!(factory(ModelKind::ALLOCATION).sections, ["allocation"]);
        assert!(factory(ModelKind::PARTITION).sections.is_empty());
    }

    #[test]
    fn a_scenario_names_a_model_of_the_table() {
        let e = Scenario::from_toml("t.toml", "model = \"three-rooms\"", &[])
            .expect_err("no such model");
        let text = e.to_string();
        assert!(text.contains("model"), "{text}");
        assert!(text.contains("three-rooms"), "{text}");
        assert!(
            text.contains("partition") && text.contains("allocation"),
            "{text}"
        );
    }
}
