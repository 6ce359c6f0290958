//! What a scenario needs to know of the models, below both: each model's name, the strategies
//! it runs and the scenario sections only it reads (its [`Card`]). The model table
//! (`model::register`) adds the card of every model it adds, so a scenario names and checks a
//! user's model as it does forage's two; `scenario` reads this table, never the models.

use std::sync::{LazyLock, PoisonError, RwLock};

/// Which strategies a model runs: task partitioning's ([`forage_decision::StrategyKind`] and
/// their plugins) or task allocation's ([`forage_decision::AllocationKind`] and theirs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrategyFamily {
    /// P?, G? and the abandon rule (MODEL.md §2.4-2.6).
    Partition,
    /// Moves between rooms (MODEL.md §3.4).
    Allocation,
}

impl StrategyFamily {
    /// The built-in strategies' names of the family.
    pub fn builtin_names(self) -> Vec<String> {
        match self {
            StrategyFamily::Partition => forage_decision::StrategyKind::ALL
                .map(|k| k.name().to_string())
                .into(),
            StrategyFamily::Allocation => forage_decision::AllocationKind::ALL
                .map(|k| k.name().to_string())
                .into(),
        }
    }

    /// Whether `name` is a built-in strategy of the family.
    pub fn knows(self, name: &str) -> bool {
        match self {
            StrategyFamily::Partition => name.parse::<forage_decision::StrategyKind>().is_ok(),
            StrategyFamily::Allocation => name.parse::<forage_decision::AllocationKind>().is_ok(),
        }
    }

    /// The family's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            StrategyFamily::Partition => "task-partitioning",
            StrategyFamily::Allocation => "task-allocation",
        }
    }
}

/// What a scenario knows of a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Card {
    /// The name a scenario's `model` gives.
    pub name: &'static str,
    /// The strategies it runs.
    pub strategies: StrategyFamily,
    /// The scenario sections only this model reads (`allocation`); an override of another
    /// model's section is refused.
    pub sections: &'static [&'static str],
}

/// Task partitioning (MODEL.md §2): the card its model is built from.
pub const PARTITION: Card = Card {
    name: "partition",
    strategies: StrategyFamily::Partition,
    sections: &[],
};

/// Task allocation (MODEL.md §3).
pub const ALLOCATION: Card = Card {
    name: "allocation",
    strategies: StrategyFamily::Allocation,
    sections: &["allocation"],
};

/// The cards, forage's first, in the model table's order.
static CARDS: LazyLock<RwLock<Vec<Card>>> =
    LazyLock::new(|| RwLock::new(vec![PARTITION, ALLOCATION]));

/// The cards now, forage's first (entries are only appended, so a poisoned lock still holds a
/// whole table).
pub fn cards() -> Vec<Card> {
    CARDS.read().unwrap_or_else(PoisonError::into_inner).clone()
}

/// The card of the model named `name`, if there is one.
pub fn card(name: &str) -> Option<Card> {
    cards().into_iter().find(|c| c.name == name)
}

/// Adds `card` unless its name is there: the model table's, after its own checks.
pub(crate) fn add(card: Card) {
    let mut cards = CARDS.write().unwrap_or_else(PoisonError::into_inner);
    if cards.iter().all(|c| c.name != card.name) {
        cards.push(card);
    }
}
