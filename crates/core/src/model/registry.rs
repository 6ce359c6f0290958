//! The models by name: the one place that maps a scenario's `model` to the model that runs it.

use super::Model;
use super::allocation::AllocationModel;
use super::partition::Partition;
use crate::arena::Arena;
use crate::episode::{Episode, EpisodeConfig};
use crate::error::CoreError;
use crate::scenario::{ModelKind, Scenario};

/// A model's entry: how its arena is built and how an episode of it is made.
pub struct Factory {
    /// The model's arena for a team.
    pub arena: fn(&Scenario, u32) -> Result<Arena, CoreError>,
    /// An episode of the model.
    pub episode: fn(EpisodeConfig) -> Result<Episode, CoreError>,
}

impl Factory {
    /// The entry of model `M`.
    pub fn of<M: Model>() -> Factory {
        Factory {
            arena: M::arena,
            episode: Episode::of_model::<M>,
        }
    }
}

/// The entry of the model a scenario names.
pub fn factory(kind: ModelKind) -> Factory {
    match kind {
        ModelKind::Partition => Factory::of::<Partition>(),
        ModelKind::Allocation => Factory::of::<AllocationModel>(),
    }
}
